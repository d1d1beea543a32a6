//! The strict pairs of a small convex polygon (at most [`SMALL_N`] edges) by all pairs,
//! without the band ranges of [`super::convex`] and without allocation beyond the output.
//!
//! The steps of [`super::filter::strict_pairable`] for a convex polygon, each certified by a
//! static error bound `h_k = 16u |d_k|_1 W` derived once from the coordinate extent `W` (the
//! derivation is on [`strict_pairs_n`]), with the exact rule wherever a bound does not decide:
//! 1. per row `i`, branch-free over `j > i`: the sign bits of `d_i . d_j` (`theta < pi/2`
//!    exactly when negative), certified when the smallest magnitude of the row exceeds `h_i`
//!    (else the exact signs); neighbours are strict exactly at an acute vertex, i.e. when
//!    that sign is negative (as [`super::convex`]'s `acute` flags);
//! 2. per other candidate (about 1.9 per edge of a random octagon): `det(d_i, d_j) != 0`
//!    and its sign, and the two projection conditions (the far end of each edge projects on
//!    the other's ray at or beyond its near end), from the dot products of `v_j - v_i` with
//!    `d_i` and `d_j` and `d_i . d_j`, `|d_i|^2`, `|d_j|^2`; a row in which some candidate
//!    is not decided goes through the complete filtered rule candidate by candidate;
//! 3. per survivor (about 0.6 per edge, most of them strict): both same-ray conditions by the
//!    static stage of the filter's same-ray test (the same operations, so the same certified
//!    bound; without its range checks at moderate scale, where they cannot fail), the
//!    complete filtered rule when it does not decide.
//!
//! So the output is the strict pairs, sorted, exactly as the band-range method lists them
//! (and as `wedge`'s exact rule decides them).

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
        strict_pairs_n::<8, 9>(p)
    } else if p.n() <= 16 {
        strict_pairs_n::<16, 17>(p)
    } else {
        strict_pairs_n::<32, 33>(p)
    }
}

/// The factor `16u` (`u = 2^-53`) of the static error bounds `h_k = 16u m_k W` of
/// [`strict_pairs_n`].
const H_FACTOR: f64 = 16.0 * (f64::EPSILON / 2.0);

/// Largest extent `W` of a moderate-scale polygon (`2^200`).
const MODERATE_MAX: f64 = f64::from_bits((1023 + 200) << 52);
/// Smallest `|d_k|^2` of a moderate-scale polygon (`2^-400`).
const MODERATE_MIN_L: f64 = f64::from_bits((1023 - 400) << 52);

/// Both same-ray signs by [`filter::same_ray_static`]'s test on the same values, for a
/// polygon of moderate scale, where that test never gives up for overflow or underflow, so
/// that its range checks can be left out: with `W <= 2^200` and every `L_k >= 2^-400`, every
/// coordinate difference is at most `2^200`, `L_i L_j` lies in `[2^-800, 2^802]`, its root
/// and `|dot|`, `|D|` are at most `2^402`, `F` and `F_m` at most `2^401`, so `V` and its
/// bound are finite and the bound is at least `40u 2^-800 > 2^-900`. `Some(false)` when a
/// sign is certainly negative, `Some(true)` when both are certainly positive, else None
/// (exactly the answers the two `same_ray_static` calls combine to).
#[inline(always)]
fn same_ray_moderate(
    lilj: f64,
    root: f64,
    dot: f64,
    dd: f64,
    (fa, fma): (f64, f64),
    (fb, fmb): (f64, f64),
) -> Option<bool> {
    let base = lilj + dot.abs() * root;
    let (va, vb) = (base - fa.abs() * dd, base - fb.abs() * dd);
    let ba = filter::SAME_RAY_FACTOR * (lilj + fma * root);
    let bb = filter::SAME_RAY_FACTOR * (lilj + fmb * root);
    if (-va > ba) | (-vb > bb) {
        Some(false)
    } else if (va > ba) & (vb > bb) {
        Some(true)
    } else {
        None
    }
}

/// `max(a, b)` of two numbers that are not NaN (one `maxsd`).
#[inline(always)]
fn max(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// `min(a, b)` of two numbers that are not NaN (one `minsd`).
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// [`strict_pairs_small`] with buffers of `N >= n` entries (`N` a power of two, `M = N + 1`).
///
/// # The static error bound
/// Let `x_k, y_k` be the computed components of `d_k = v_{k+1} - v_k` (each one rounded
/// difference of two coordinates), `W` the larger of the computed extents `max x - min x`,
/// `max y - min y` of the vertices ([`Polygon::extents`]), `m_k = |x_k| + |y_k|` and `h_k = 16u m_k W` (computed;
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
fn strict_pairs_n<const N: usize, const M: usize>(p: &Polygon) -> Vec<(usize, usize)> {
    debug_assert!(N.is_power_of_two() && M == N + 1);
    let v = p.vertices();
    let n = v.len();
    // structure of arrays: vertices (v_n = v_0, then copies of it up to N), edge vectors
    // (zero beyond n), |d|^2, bounds; fixed-length loops (vectorised)
    let mut px = [0.0f64; M];
    let mut py = [0.0f64; M];
    for (k, a) in v.iter().enumerate() {
        px[k] = a.x;
        py[k] = a.y;
    }
    for k in n..=N {
        px[k] = v[0].x;
        py[k] = v[0].y;
    }
    // the extents found by validation (`fl(max - min)` per axis)
    let (ex, ey) = p.extents();
    let w = max(ex, ey);
    let c = H_FACTOR * w;
    let mut dx = [0.0f64; N];
    let mut dy = [0.0f64; N];
    let mut ll = [0.0f64; N];
    let mut h = [0.0f64; N];
    for k in 0..N {
        let (x, y) = (px[k + 1] - px[k], py[k + 1] - py[k]);
        dx[k] = x;
        dy[k] = y;
        ll[k] = x * x + y * y;
        h[k] = c * (x.abs() + y.abs());
    }
    // moderate scale (`W <= 2^200`, every `|d_k|^2 >= 2^-400`): the static same-ray stage
    // can neither overflow nor underflow (see `same_ray_moderate`)
    let mut lmin = f64::INFINITY;
    for &l in &ll[..n] {
        lmin = min(lmin, l);
    }
    let moderate = w <= MODERATE_MAX && lmin >= MODERATE_MIN_L;
    let mut rows = [0u32; N];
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
            least = min(least, g.abs());
        }
        if least <= hi {
            neg = exact_negative_dots(v, &dx[..n], &dy[..n], i, hi);
        }
        // neighbours: strict exactly at an acute vertex (d_i . d_j < 0, decided)
        let nb = (1u32 << (i + 1)) | (u32::from(i == 0) << (n - 1));
        let mut row = neg & nb;
        let mut cand = neg & !nb;
        // second, the projections (the far end of each edge projects on the other's ray at
        // or beyond its near end), certified by h: `pass` collects the certain passes; a
        // pair is decided when it passes (m1 < 0) or certainly fails (m2 > 0, which implies
        // m1 > 0; m1 < 0 implies m2 < 0), so `m1 * m2 > 0` on every candidate of the row
        // means all are decided, else the complete rule decides each candidate of the row
        let mut pass = 0u32;
        let mut least = f64::INFINITY;
        while cand != 0 {
            let j = cand.trailing_zeros() as usize & (N - 1);
            cand &= cand - 1;
            let (xj, yj, hj, lj) = (dx[j], dy[j], h[j], ll[j]);
            let t = xi * yj - yi * xj;
            let (ax, ay) = (px[j] - pi.0, py[j] - pi.1);
            let a = ax * xi + ay * yi;
            let b = ax * xj + ay * yj;
            let g = xi * xj + yi * yj;
            // det > 0: (v_{j+1} - v_{i+1}) . d_i <= 0 and (v_j - v_i) . d_j <= 0;
            // det < 0: (v_j - v_i) . d_i >= 0 and (v_{i+1} - v_{j+1}) . d_j <= 0
            let (s1, s2) = if t > 0.0 {
                ((a + g) - li, b)
            } else {
                (-a, g - (b + lj))
            };
            let at = t.abs();
            let m1 = max(max(s1 + hi, s2 + hj), hi - at);
            let m2 = min(max(s1 - hi, s2 - hj), at - hi);
            pass |= ((m1.to_bits() >> 63) as u32) << j;
            let m = m1 * m2;
            least = min(least, m);
        }
        if least <= 0.0 {
            // a tie or a nearly parallel pair: every candidate of the row by the complete
            // filtered rule (exact)
            pass = 0;
            let mut c = neg & !nb;
            while c != 0 {
                let j = c.trailing_zeros() as usize;
                c &= c - 1;
                if filter::strict_pairable(p, i, j) {
                    row |= 1u32 << j;
                }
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
            let (fi, fj) = if t > 0.0 { (pi, pj1) } else { (pi1, pj) };
            let (ex, ey) = (pj.0 - fi.0, pj.1 - fi.1);
            let (p1, p2) = (ex * yj, ey * xj);
            let (fa, fma) = (p1 - p2, p1.abs() + p2.abs());
            let (ex, ey) = (pi.0 - fj.0, pi.1 - fj.1);
            let (p1, p2) = (ex * yi, ey * xi);
            let (fb, fmb) = (p1 - p2, p1.abs() + p2.abs());
            let ok = if moderate {
                same_ray_moderate(lilj, root, g, dd, (fa, fma), (fb, fmb))
            } else {
                match (
                    filter::same_ray_static(lilj, root, g, dd, fa, fma),
                    filter::same_ray_static(lilj, root, g, dd, fb, fmb),
                ) {
                    (Some(-1), _) | (_, Some(-1)) => Some(false),
                    (Some(_), Some(_)) => Some(true),
                    _ => None,
                }
            };
            let ok = match ok {
                Some(x) => x,
                None => filter::strict_pairable(p, i, j),
            };
            row |= u32::from(ok) << j;
        }
        rows[i] = row;
    }
    // (at most about 2.2 n pairs in searches, SPEC 5; more only reallocates)
    let mut out = Vec::with_capacity(2 * n + 2);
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
