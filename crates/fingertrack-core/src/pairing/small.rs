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

/// Largest number of edges handled here (beyond it the band ranges are cheaper).
pub(super) const SMALL_N: usize = 24;
// (rows of candidates are `u32` bit masks)
const _: () = assert!(SMALL_N <= 32);

/// The strict pairs `(i, j)`, `i < j`, sorted, of a convex, well-scaled polygon with at most
/// [`SMALL_N`] edges (the caller checks).
#[inline(never)]
pub(super) fn strict_pairs_small(p: &Polygon) -> Vec<(usize, usize)> {
    debug_assert!(p.n() <= SMALL_N && p.is_convex() && p.is_well_scaled());
    if p.n() <= 8 {
        strict_pairs_n::<8>(p)
    } else if p.n() <= 16 {
        strict_pairs_n::<16>(p)
    } else {
        strict_pairs_n::<32>(p)
    }
}

/// The factor `16u` (`u = 2^-53`) of the static error bounds `h_k = 16u m_k W` of
/// [`strict_pairs_n`].
const H_FACTOR: f64 = 16.0 * (f64::EPSILON / 2.0);

/// [`strict_pairs_small`] with buffers of `N >= n` entries.
///
/// # The static error bound
/// Let `x_k, y_k` be the computed components of `d_k = v_{k+1} - v_k` (each one rounded
/// difference of two coordinates), `W` the larger of the computed extents `max x - min x`,
/// `max y - min y` of the vertices, `m_k = |x_k| + |y_k|` and `h_k = 16u m_k W` (computed;
/// `u = 2^-53`). Rounding is monotone, so every computed difference of two coordinates of
/// the polygon (an edge component, or `v_j - v_i`) has magnitude at most `W`. The
/// polygon is well scaled: every coordinate is 0 or of magnitude in `[2^-300, 2^300]`, so a
/// nonzero difference of two of them is a multiple of `2^-352`, every nonzero product of
/// two differences is at least `2^-704` (normal: relative rounding error at most `u`) and
/// nothing overflows. Each quantity below is a dot or cross product of two vectors of
/// rounded differences, `p1 ± p2`, whose computed value is within
/// `(3u + 16u^2)(|p1| + |p2|)` of the exact value for the exact differences (Shewchuk 1997,
/// section 4.3, the bound of [`super::filter::dot_sign`]), and
/// `|p1| + |p2| <= (1 + u) m_k W` when one factor is `d_k`:
/// - `g = d_i . d_j`, `t = det(d_i, d_j)`: error at most `3.01u m_i W` and at most
///   `3.01u m_j W` (both `|x_i x_j| + |y_i y_j|` and `|x_i y_j| + |y_i x_j|` are at most
///   `m_i max(|x_j|, |y_j|)` and at most `m_j max(|x_i|, |y_i|)`);
/// - `a = (v_j - v_i) . d_i`: at most `3.01u m_i W`; `b = (v_j - v_i) . d_j`: `3.01u m_j W`;
///   `L_k = d_k . d_k`: `3.01u m_k W`;
/// - `s = (a + g) - L_i` (exactly `(v_{j+1} - v_{i+1}) . d_i`): the three errors above plus
///   the roundings of two sums of magnitude at most `2.01 m_i W` and `3.01 m_i W`, in all
///   below `14.1u m_i W`; the same for `g - (b + L_j)` with `m_j` (exactly
///   `(v_{i+1} - v_{j+1}) . d_j`).
///
/// Every computed `h_k` is at least `16u (1 - u)^2 m_k W`, above each of these bounds, so a
/// computed value of magnitude above `h_i` (or `h_j` for the `m_j` ones) has the sign of the
/// exact value. A sum `s + h` or `s - h` is computed with a correct sign (rounding is
/// monotone and keeps zero), so `s + h < 0` certifies `s < -h`.
#[inline(always)]
fn strict_pairs_n<const N: usize>(p: &Polygon) -> Vec<(usize, usize)> {
    debug_assert!(N.is_power_of_two());
    let v = p.vertices();
    let n = v.len();
    // structure of arrays: vertices (v_n = v_0 at the end), edge vectors, |d|^2, bounds
    let mut px = [0.0f64; 33];
    let mut py = [0.0f64; 33];
    let mut dx = [0.0f64; N];
    let mut dy = [0.0f64; N];
    let mut ll = [0.0f64; N];
    let mut h = [0.0f64; N];
    let (mut x0, mut x1, mut y0, mut y1) = (v[0].x, v[0].x, v[0].y, v[0].y);
    for (k, a) in v.iter().enumerate() {
        px[k] = a.x;
        py[k] = a.y;
        x0 = if a.x < x0 { a.x } else { x0 };
        x1 = if a.x > x1 { a.x } else { x1 };
        y0 = if a.y < y0 { a.y } else { y0 };
        y1 = if a.y > y1 { a.y } else { y1 };
    }
    px[n] = v[0].x;
    py[n] = v[0].y;
    let (wx, wy) = (x1 - x0, y1 - y0);
    let c = H_FACTOR * if wx > wy { wx } else { wy };
    for k in 0..n {
        let (x, y) = (px[k + 1] - px[k], py[k + 1] - py[k]);
        dx[k] = x;
        dy[k] = y;
        ll[k] = x * x + y * y;
        h[k] = c * (x.abs() + y.abs());
    }
    let mut rows = [0u32; N];
    let mut total = 0usize;
    for i in 0..n {
        let (xi, yi, hi, li) = (dx[i], dy[i], h[i], ll[i]);
        let (pi, pi1) = ((px[i], py[i]), (px[i + 1], py[i + 1]));
        // first, branch-free over the row: the sign bits of d_i . d_j, j > i, certified when
        // the smallest magnitude exceeds h_i (else the exact signs of the others)
        let mut neg = 0u32;
        let mut least = f64::INFINITY;
        for j in i + 1..n {
            let g = xi * dx[j] + yi * dy[j];
            neg |= ((g.to_bits() >> 63) as u32) << j;
            let ag = g.abs();
            least = if ag < least { ag } else { least };
        }
        if least <= hi {
            neg = exact_negative_dots(v, &dx[..n], &dy[..n], i, hi);
        }
        // neighbours: strict exactly at an acute vertex (d_i . d_j < 0, decided)
        let nb = (1u32 << (i + 1)) | (u32::from(i == 0) << (n - 1));
        let mut row = neg & nb;
        total += usize::from(row != 0) + usize::from(row & row.wrapping_sub(1) != 0);
        let mut cand = neg & !nb;
        // second, the projections (the far end of each edge projects on the other's ray at
        // or beyond its near end), certified by h; `pass` collects the certain passes,
        // `pos` the sign of det(d_i, d_j), `undecided` the others that are not certain
        // failures
        let (mut pass, mut pos, mut undecided) = (0u32, 0u32, 0u32);
        while cand != 0 {
            let j = cand.trailing_zeros() as usize & (N - 1);
            cand &= cand - 1;
            let (xj, yj, hj, lj) = (dx[j], dy[j], h[j], ll[j]);
            let t = xi * yj - yi * xj;
            let (ax, ay) = (px[j] - pi.0, py[j] - pi.1);
            let a = ax * xi + ay * yi;
            let b = ax * xj + ay * yj;
            let g = xi * xj + yi * yj;
            let tp = t > 0.0;
            // det > 0: (v_{j+1} - v_{i+1}) . d_i <= 0 and (v_j - v_i) . d_j <= 0;
            // det < 0: (v_j - v_i) . d_i >= 0 and (v_{i+1} - v_{j+1}) . d_j <= 0
            let s1 = if tp { (a + g) - li } else { -a };
            let s2 = if tp { b } else { g - (b + lj) };
            let (u1, u2) = (s1 + hi, s2 + hj);
            let ok = (u1 < 0.0) & (u2 < 0.0) & (t.abs() > hi);
            let fails = ((s1 - hi > 0.0) | (s2 - hj > 0.0)) & (t.abs() > hi);
            pass |= u32::from(ok) << j;
            pos |= u32::from(tp) << j;
            undecided |= u32::from(!ok & !fails) << j;
        }
        while undecided != 0 {
            let j = undecided.trailing_zeros() as usize;
            undecided &= undecided - 1;
            if filter::strict_pairable(p, i, j) {
                row |= 1u32 << j;
                total += 1;
            }
        }
        // last, the same-ray conditions by the static stage of `filter`'s same-ray test
        // (`filter::same_ray_static` on the values `filter::same_ray_static_signs` computes,
        // by the same operations: the same certified bound), the complete filtered rule
        // when it cannot decide
        while pass != 0 {
            let j = pass.trailing_zeros() as usize & (N - 1);
            pass &= pass - 1;
            let (xj, yj, lj) = (dx[j], dy[j], ll[j]);
            let (pj, pj1) = ((px[j], py[j]), (px[j + 1], py[j + 1]));
            let t = xi * yj - yi * xj;
            let g = xi * xj + yi * yj;
            let (dd, lilj) = (t.abs(), li * lj);
            let root = lilj.sqrt();
            // far ends: det > 0: v_i and v_{j+1}; det < 0: v_{i+1} and v_j
            let (fi, fj) = if pos >> j & 1 != 0 {
                (pi, pj1)
            } else {
                (pi1, pj)
            };
            let (ex, ey) = (pj.0 - fi.0, pj.1 - fi.1);
            let (p1, p2) = (ex * yj, ey * xj);
            let side_i = filter::same_ray_static(lilj, root, g, dd, p1 - p2, p1.abs() + p2.abs());
            let (ex, ey) = (pi.0 - fj.0, pi.1 - fj.1);
            let (p1, p2) = (ex * yi, ey * xi);
            let side_j = filter::same_ray_static(lilj, root, g, dd, p1 - p2, p1.abs() + p2.abs());
            let ok = match (side_i, side_j) {
                (Some(-1), _) | (_, Some(-1)) => false,
                (Some(_), Some(_)) => true,
                _ => filter::strict_pairable(p, i, j),
            };
            row |= u32::from(ok) << j;
            total += usize::from(ok);
        }
        rows[i] = row;
    }
    let mut out = Vec::with_capacity(total);
    for (i, &r) in rows.iter().enumerate() {
        let mut r = r;
        while r != 0 {
            out.push((i, r.trailing_zeros() as usize));
            r &= r - 1;
        }
    }
    out
}

/// The `j > i` with `d_i . d_j < 0`, exactly: the static bound `h_i` where it decides, the
/// exact sign otherwise (a row with a tie or a nearly perpendicular pair).
#[cold]
#[inline(never)]
fn exact_negative_dots(v: &[Point], dx: &[f64], dy: &[f64], i: usize, hi: f64) -> u32 {
    let n = v.len();
    let mut neg = 0u32;
    for j in i + 1..n {
        let g = dx[i] * dx[j] + dy[i] * dy[j];
        let negative = if g.abs() > hi {
            g < 0.0
        } else {
            let (b, d) = (&v[(i + 1) % n], &v[(j + 1) % n]);
            filter::dot_sign(&v[i], b, &v[j], d) < 0
        };
        neg |= u32::from(negative) << j;
    }
    neg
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
