//! The strict pairs of a small convex polygon (at most [`SMALL_N`] edges) by all pairs,
//! without the band ranges of [`super::convex`] and without allocation beyond the output.
//!
//! Every pair `i < j` first goes through the first test of the strict rule, `theta < pi/2`,
//! i.e. `d_i . d_j < 0` (`d` the edge vectors), evaluated on edge vectors computed once and
//! certified by the same static filter as [`super::filter::dot_sign`] (identical
//! floating-point operations; the exact sign when the filter cannot decide). Neighbours are
//! strict exactly at an acute vertex, i.e. when that sign is negative (as
//! [`super::convex`]'s `acute` flags). Other pairs then go through the next rejecting steps of
//! [`super::filter::strict_pairable`] with the same certified signs (`det(d_i, d_j) != 0`, the
//! far end of each edge projecting at or beyond the other's near end), and only the
//! survivors (about one pair per edge of a random polygon) through that complete filtered
//! rule, which decides exactly. So the output is the strict pairs, sorted, exactly as the
//! band-range method lists them.

use super::filter;
use crate::geometry::Point;
use crate::polygon::Polygon;
use crate::predicates::{static_bound_decides, CCW_ERRBOUND_A, STATIC_MIN_MAGNITUDE};

/// Largest number of edges handled here (beyond it the band ranges are cheaper).
pub(super) const SMALL_N: usize = 24;
// (rows of candidates are `u32` bit masks)
const _: () = assert!(SMALL_N <= 32);

/// The strict pairs `(i, j)`, `i < j`, sorted, of a convex, well-scaled polygon with at most
/// [`SMALL_N`] edges (the caller checks).
#[inline(never)]
pub(super) fn strict_pairs_small(p: &Polygon) -> Vec<(usize, usize)> {
    let v = p.vertices();
    let n = v.len();
    debug_assert!(n <= SMALL_N && p.is_convex() && p.is_well_scaled());
    let mut dx = [0.0f64; SMALL_N];
    let mut dy = [0.0f64; SMALL_N];
    for k in 0..n {
        let (a, b) = (&v[k], &v[if k + 1 == n { 0 } else { k + 1 }]);
        dx[k] = b.x - a.x;
        dy[k] = b.y - a.y;
    }
    // the pairs found, then one allocation of the exact size
    let mut found = [(0u8, 0u8); SMALL_N * (SMALL_N - 1) / 2];
    let mut m = 0usize;
    for i in 0..n {
        let (xi, yi) = (dx[i], dy[i]);
        let (a, b) = (&v[i], &v[if i + 1 == n { 0 } else { i + 1 }]);
        // first, branch-free over the row: the j > i with a certified d_i . d_j < 0, and
        // those the static filter cannot decide (then the exact sign)
        let (mut neg, mut undecided) = (0u32, 0u32);
        for j in i + 1..n {
            let p1 = xi * dx[j];
            let p2 = yi * dy[j];
            let s = p1 + p2;
            let certain = decides_branchless(s, p1.abs() + p2.abs());
            neg |= u32::from(certain & (s < 0.0)) << j;
            undecided |= u32::from(!certain) << j;
        }
        while undecided != 0 {
            let j = undecided.trailing_zeros() as usize;
            undecided &= undecided - 1;
            let (c, d) = (&v[j], &v[if j + 1 == n { 0 } else { j + 1 }]);
            if filter::dot_sign(a, b, c, d) < 0 {
                neg |= 1u32 << j;
            }
        }
        // theta < pi/2 (d_i . d_j < 0) is the first condition of the strict rule
        while neg != 0 {
            let j = neg.trailing_zeros() as usize;
            neg &= neg - 1;
            let (c, d) = (&v[j], &v[if j + 1 == n { 0 } else { j + 1 }]);
            if j == i + 1 || (i == 0 && j == n - 1) {
                // neighbours: strict exactly at an acute vertex (d_i . d_j < 0, decided)
                found[m] = (i as u8, j as u8);
                m += 1;
                continue;
            }
            // the next steps of the strict rule that can reject a pair, with the same
            // certified signs (a convex polygon has every edge on its closed ray)
            let q1 = xi * dy[j];
            let q2 = yi * dx[j];
            let t = q1 - q2;
            let det = if decides(t, q1.abs() + q2.abs()) {
                if t > 0.0 {
                    1
                } else {
                    -1
                }
            } else {
                filter::cross_sign(a, b, c, d)
            };
            if det == 0 {
                continue;
            }
            let (ni, fi) = if det < 0 { (a, b) } else { (b, a) };
            let (nj, fj) = if det > 0 { (c, d) } else { (d, c) };
            if -det * filter::dot_sign(a, b, ni, fj) < 0 || det * filter::dot_sign(c, d, nj, fi) < 0
            {
                continue;
            }
            // the same-ray conditions by the static stage of `filter`'s same-ray test; the
            // complete filtered rule (which repeats every step) only when it cannot decide
            let pass = match same_ray_static_pair(a, b, c, d, fi, fj) {
                Some(x) => x,
                None => filter::strict_pairable(p, i, j),
            };
            if pass {
                found[m] = (i as u8, j as u8);
                m += 1;
            }
        }
    }
    found[..m]
        .iter()
        .map(|&(i, j)| (usize::from(i), usize::from(j)))
        .collect()
}

/// [`static_bound_decides`] with the finiteness test left out: it is implied (an infinite
/// or NaN `mag` fails `|s| > c mag`), so the answer is the same for every input.
#[inline(always)]
fn decides(s: f64, mag: f64) -> bool {
    let ok = s.abs() > CCW_ERRBOUND_A * mag && mag >= STATIC_MIN_MAGNITUDE;
    debug_assert_eq!(ok, static_bound_decides(s, mag));
    ok
}

/// [`decides`] without short-circuit (both comparisons evaluated), for branch-free loops.
#[inline(always)]
fn decides_branchless(s: f64, mag: f64) -> bool {
    (s.abs() > CCW_ERRBOUND_A * mag) & (mag >= STATIC_MIN_MAGNITUDE)
}

/// The last step of the strict rule (both same-ray conditions) by the static stage of
/// `filter`'s same-ray test, for edges `a b` and `c d` with far ends `fi`, `fj` along
/// their rays: `Some(answer)` when both signs are certified or one is certified negative
/// (exactly the cases in which `filter::strict_pairable` answers from that stage), None
/// otherwise (the caller runs the complete rule).
#[inline]
fn same_ray_static_pair(
    a: &Point,
    b: &Point,
    c: &Point,
    d: &Point,
    fi: &Point,
    fj: &Point,
) -> Option<bool> {
    match filter::same_ray_static_signs(a, b, c, d, fi, fj) {
        (Some(-1), _) | (_, Some(-1)) => Some(false),
        (Some(_), Some(_)) => Some(true),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::{random_convex_polygon, SplitMix64};

    /// The small path equals the definition: the literal pairs of the band-range method
    /// that pass `wedge`'s exact strict rule, on random convex polygons, lattice hulls
    /// (exact ties: parallel edges, right angles) and one-ulp perturbations of them.
    #[test]
    fn small_path_equals_exact_strict_rule() {
        let mut polys: Vec<Polygon> = Vec::new();
        for n in 3..=SMALL_N {
            for s in 0..60 {
                polys.push(Polygon::new(&random_convex_polygon(n, 7000 + s).unwrap()).unwrap());
            }
        }
        let mut r = SplitMix64::new(3);
        while polys.len() < 4000 {
            let g = 2 + r.below(6);
            let k = 3 + r.below(12) as usize;
            let pts: Vec<(i64, i64)> = (0..k)
                .map(|_| (r.below(g) as i64, r.below(g) as i64))
                .collect();
            let h = crate::random::lattice_hull(&pts);
            let mut hull: Vec<[f64; 2]> = h.iter().map(|&(x, y)| [x as f64, y as f64]).collect();
            if r.coin() && !hull.is_empty() {
                let i = r.below(hull.len() as u64) as usize;
                hull[i][1] = hull[i][1].next_up();
            }
            if let Ok(p) = Polygon::new(&hull) {
                if p.is_convex() && p.n() <= SMALL_N {
                    polys.push(p);
                }
            }
        }
        let mut strict = 0;
        for p in &polys {
            let want: Vec<(usize, usize)> = crate::pairing::literal_pairs_convex(p)
                .unwrap()
                .into_iter()
                .filter(|&(i, j)| crate::wedge::strict_pairable(p, i, j))
                .collect();
            // (a one-ulp step off 0 is subnormal: not well scaled, so not the small path)
            let got = if p.is_well_scaled() {
                strict_pairs_small(p)
            } else {
                crate::pairing::strict_pairs(p).unwrap()
            };
            assert_eq!(got, want, "{:?}", p.vertices());
            assert_eq!(crate::pairing::strict_pairs(p).unwrap(), want);
            strict += want.len();
        }
        assert!(strict > 10_000, "{strict}");
    }
}
