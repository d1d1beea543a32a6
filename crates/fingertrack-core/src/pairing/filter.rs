//! Fast certified filters in front of the exact pairing predicates.
//!
//! The exact tests of [`crate::predicates`] and [`crate::wedge`] evaluate every sign in
//! interval arithmetic first (about 70 ns for a dot-product sign, 200 ns for a strict-pair
//! test), which is too slow for the 10^6-edge pairing graphs of SPEC 12. The functions here
//! return exactly the same answers, faster:
//! - [`dot_sign`] and [`cross_sign`] use the static error bound of Shewchuk's `orient2d`
//!   stage A (the same two products of differences): the f64 value's sign is certified when
//!   `|value| > (3 + 16 eps) eps (|p1| + |p2|)`, `eps = 2^-53` (Shewchuk, "Adaptive precision
//!   floating-point arithmetic and fast robust geometric predicates", 1997, section 4.3);
//!   products of magnitude below `2^-900` skip the filter (underflow is outside that bound).
//!   Otherwise they call [`crate::predicates::dot_sign`] / [`crate::predicates::cross_sign`].
//! - [`Ef`] is f64 with a running error bound (Wilkinson's running error analysis): each
//!   operation adds its own rounding error `u |result|` (`u = 2^-53`), products also the
//!   propagated errors and the underflow allowance `2^-1074`; the final bound is inflated by
//!   `1 + 2^-40` for the rounding of the bound itself. A sign is certified when the value
//!   exceeds the bound, and never otherwise.
//! - [`strict_pairable`] and [`literal_pairable`] follow [`crate::wedge::strict_pairable`] and
//!   [`crate::wedge::literal_pairable`] step by step with these filters, and call the exact
//!   function of `wedge` whenever a filter cannot decide a step.
//!
//! Orientation tests go straight to [`crate::predicates::orient`] (Shewchuk's adaptive
//! `orient2d`, already fast).

use crate::geometry::Point;
use crate::polygon::Polygon;
use crate::predicates::orient;

/// The unit roundoff `u = 2^-53`.
const U: f64 = f64::EPSILON / 2.0;
/// The absolute error allowance of an underflowing product (smallest subnormal, 2^-1074).
const ETA: f64 = f64::from_bits(1);
/// Inflation of a final running error bound for the rounding of the bound itself.
const BOUND_INFLATION: f64 = 1.0 + f64::from_bits((1023 - 40) << 52); // 1 + 2^-40

pub(crate) use crate::predicates::static_bound_decides;

/// Exact sign of `(b - a) · (d - c)`, equal to [`crate::predicates::dot_sign`].
#[inline]
pub(crate) fn dot_sign(a: &Point, b: &Point, c: &Point, d: &Point) -> i8 {
    let p1 = (b.x - a.x) * (d.x - c.x);
    let p2 = (b.y - a.y) * (d.y - c.y);
    let s = p1 + p2;
    if static_bound_decides(s, p1.abs() + p2.abs()) {
        return if s > 0.0 { 1 } else { -1 };
    }
    exact_dot_sign(a, b, c, d)
}

/// The exact fallback of [`dot_sign`], out of line (keeps the callers' loops small).
#[cold]
#[inline(never)]
fn exact_dot_sign(a: &Point, b: &Point, c: &Point, d: &Point) -> i8 {
    crate::predicates::dot_sign(a, b, c, d)
}

/// Exact sign of `det(b - a, d - c)`, equal to [`crate::predicates::cross_sign`].
#[inline]
pub(crate) fn cross_sign(a: &Point, b: &Point, c: &Point, d: &Point) -> i8 {
    let p1 = (b.x - a.x) * (d.y - c.y);
    let p2 = (b.y - a.y) * (d.x - c.x);
    let s = p1 - p2;
    if static_bound_decides(s, p1.abs() + p2.abs()) {
        return if s > 0.0 { 1 } else { -1 };
    }
    exact_cross_sign(a, b, c, d)
}

/// The exact fallback of [`cross_sign`], out of line.
#[cold]
#[inline(never)]
fn exact_cross_sign(a: &Point, b: &Point, c: &Point, d: &Point) -> i8 {
    crate::predicates::cross_sign(a, b, c, d)
}

/// An f64 value `v` with a certified bound `e` on its distance from the exact value of the
/// expression it was computed from (running error analysis).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ef {
    v: f64,
    e: f64,
}

impl Ef {
    /// The exact difference `a - b` of two floats, rounded, with its error bound.
    #[inline]
    pub(crate) fn diff(a: f64, b: f64) -> Ef {
        let v = a - b;
        Ef { v, e: U * v.abs() }
    }

    /// The certified sign, or None when the bound does not exclude zero (or overflowed).
    #[inline]
    pub(crate) fn sign(self) -> Option<i8> {
        let bound = self.e * BOUND_INFLATION;
        if !(self.v.is_finite() && bound.is_finite()) {
            return None;
        }
        if self.v > bound {
            Some(1)
        } else if -self.v > bound {
            Some(-1)
        } else {
            None
        }
    }
}

impl std::ops::Add for Ef {
    type Output = Ef;
    #[inline]
    fn add(self, o: Ef) -> Ef {
        let v = self.v + o.v;
        Ef {
            v,
            e: self.e + o.e + U * v.abs(),
        }
    }
}

impl std::ops::Sub for Ef {
    type Output = Ef;
    #[inline]
    fn sub(self, o: Ef) -> Ef {
        let v = self.v - o.v;
        Ef {
            v,
            e: self.e + o.e + U * v.abs(),
        }
    }
}

impl std::ops::Mul for Ef {
    type Output = Ef;
    #[inline]
    fn mul(self, o: Ef) -> Ef {
        let v = self.v * o.v;
        Ef {
            v,
            e: self.v.abs() * o.e + o.v.abs() * self.e + self.e * o.e + U * v.abs() + ETA,
        }
    }
}

impl Ef {
    /// Absolute value (the same error bound).
    #[inline]
    fn abs(self) -> Ef {
        Ef {
            v: self.v.abs(),
            e: self.e,
        }
    }

    /// Square root of an expression whose exact value is `>= 0`: `|sqrt(X) - sqrt(v)|` is at
    /// most `|X - v| / sqrt(v)` and at most `sqrt(|X - v|)`, plus the rounding of the root.
    #[inline]
    fn sqrt(self) -> Ef {
        if self.v > 0.0 {
            let r = self.v.sqrt();
            Ef {
                v: r,
                e: (self.e / r).min(self.e.sqrt()) + U * r,
            }
        } else {
            Ef {
                v: 0.0,
                e: self.e.sqrt(),
            }
        }
    }
}

/// Signs of `b_i cos(theta) - a_i` and `b_j cos(theta) - a_j` (the same-ray conditions of
/// the strict rule) for edges `a b` and `c d` with near and far ends `ni, fi`, `nj, fj` along
/// their rays, given `theta < pi/2`, non-parallel edges and both on their closed rays. None
/// where the filters cannot decide, or where the other edge's sign is already `-1`.
///
/// For edge `x` against edge `y`: with `D = det(d_x, d_y)`, `dot = d_x·d_y`, `L = |d|^2` and
/// `F_x = det(y0 - far_x, d_y)`, `A_x = det(y0 - near_x, d_y)` (the far and near apex
/// distances are `|F_x| |d_x| / |D|` and `|A_x| |d_x| / |D|`, and
/// `cos theta = |dot| / sqrt(L_x L_y)`):
/// - first the well-conditioned form `L_x L_y + |dot| sqrt(L_x L_y) - |F_x| |D|`, which is
///   `b_x cos theta - a_x` times a positive factor (from `b - a = |d_x|`,
///   `1 - cos theta = D^2 / (P (P + |dot|))` with `P^2 = L_x L_y = D^2 + dot^2`); its
///   conditioning does not degrade for nearly parallel edges with a far apex, where the
///   squared form cancels catastrophically; `D`, `dot` and `L_x L_y` are shared by both edges;
/// - then the squared form `F_x^2 dot^2 - A_x^2 L_x L_y` (the degree-10 polynomial of `wedge`
///   divided by the positive `L_x`).
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn same_ray_signs_ef(
    a: &Point,
    b: &Point,
    c: &Point,
    d: &Point,
    ni: &Point,
    fi: &Point,
    nj: &Point,
    fj: &Point,
) -> (Option<i8>, Option<i8>) {
    let (dix, diy) = (Ef::diff(b.x, a.x), Ef::diff(b.y, a.y));
    let (djx, djy) = (Ef::diff(d.x, c.x), Ef::diff(d.y, c.y));
    let dd = (dix * djy - diy * djx).abs();
    let dot = dix * djx + diy * djy;
    let lilj = (dix * dix + diy * diy) * (djx * djx + djy * djy);
    let base = lilj + dot.abs() * lilj.sqrt();
    // det(y0 - w, d_y) for a point w of edge x
    let det_j = |w: &Point| Ef::diff(c.x, w.x) * djy - Ef::diff(c.y, w.y) * djx;
    let det_i = |w: &Point| Ef::diff(a.x, w.x) * diy - Ef::diff(a.y, w.y) * dix;
    let side = |f: Ef, near: &dyn Fn() -> Ef| {
        (base - f.abs() * dd).sign().or_else(|| {
            let a = near();
            (f * f * (dot * dot) - a * a * lilj).sign()
        })
    };
    let side_i = || side(det_j(fi), &|| det_j(ni));
    let side_j = || side(det_i(fj), &|| det_i(nj));
    // the shorter edge fails more often: test it first, and stop at a certain failure
    if (djx * djx + djy * djy).v < (dix * dix + diy * diy).v {
        let sj = side_j();
        if sj == Some(-1) {
            return (None, sj);
        }
        (side_i(), sj)
    } else {
        let si = side_i();
        if si == Some(-1) {
            return (si, None);
        }
        (si, side_j())
    }
}

/// The factor `40u` of the static bound of [`same_ray_static`].
pub(super) const SAME_RAY_FACTOR: f64 = 40.0 * U;

/// Below this magnitude the static bound of [`same_ray_static`] is not used (underflow).
const SAME_RAY_MIN_MAGNITUDE: f64 = f64::from_bits((1023 - 900) << 52); // 2^-900

/// The well-conditioned same-ray form of [`same_ray_signs_ef`] for one edge,
/// `V = L_x L_y + |dot| sqrt(L_x L_y) - |F_x| |D|`, evaluated in plain f64 with a static
/// error bound instead of a running one: its sign when `|V| > 40 u (L_x L_y + F_m sqrt(L_x
/// L_y))`, None otherwise (or on overflow, or below `2^-900`).
///
/// The bound: with every difference of inputs rounded once (relative error `u`), the
/// computed `L_x L_y` is within `9u` of its value (relative), `dot` and `D` within `4u S`
/// (`S = sqrt(L_x L_y)`; `|d_x·d_y|`, `|det| <= S` by Cauchy-Schwarz), the root within `6u`,
/// `F = det(y0 - w, d_y)` within `4u F_m` with `F_m = |y0.x - w.x||d_y.y| + |y0.y - w.y||d_y.x|`
/// `>= |F|`; so `|dot| S` is within `11u S^2`, `|F||D|` within `9u F_m S`, the two final
/// roundings add `u (2 S^2 + |V|)`, in all at most `24u S^2 + 10u F_m S` plus terms of order
/// `u^2`, below the `40u` bound by a margin far above any underflow error once the bound is
/// at least `2^-900`.
#[inline(always)]
pub(super) fn same_ray_static(
    lilj: f64,
    root: f64,
    dot: f64,
    dd: f64,
    f: f64,
    fm: f64,
) -> Option<i8> {
    let v = lilj + dot.abs() * root - f.abs() * dd;
    let bound = SAME_RAY_FACTOR * (lilj + fm * root);
    if !(v.is_finite() && bound.is_finite() && bound >= SAME_RAY_MIN_MAGNITUDE) {
        return None;
    }
    if v > bound {
        Some(1)
    } else if -v > bound {
        Some(-1)
    } else {
        None
    }
}

/// The plain f64 stage ([`same_ray_static`]) of both same-ray signs, for edges `a b`, `c d`
/// with far ends `fi`, `fj` along their rays; the shorter edge first, and a certain failure
/// (`Some(-1)`) stops it (the other sign is then None).
#[inline]
pub(super) fn same_ray_static_signs(
    a: &Point,
    b: &Point,
    c: &Point,
    d: &Point,
    fi: &Point,
    fj: &Point,
) -> (Option<i8>, Option<i8>) {
    let (dix, diy) = (b.x - a.x, b.y - a.y);
    let (djx, djy) = (d.x - c.x, d.y - c.y);
    let dd = (dix * djy - diy * djx).abs();
    let dot = dix * djx + diy * djy;
    let (li, lj) = (dix * dix + diy * diy, djx * djx + djy * djy);
    let lilj = li * lj;
    let root = lilj.sqrt();
    // det(y0 - w, d_y) for the far end w of edge x, and its magnitude bound
    let side_i = || {
        let (ex, ey) = (c.x - fi.x, c.y - fi.y);
        same_ray_static(
            lilj,
            root,
            dot,
            dd,
            ex * djy - ey * djx,
            (ex * djy).abs() + (ey * djx).abs(),
        )
    };
    let side_j = || {
        let (ex, ey) = (a.x - fj.x, a.y - fj.y);
        same_ray_static(
            lilj,
            root,
            dot,
            dd,
            ex * diy - ey * dix,
            (ex * diy).abs() + (ey * dix).abs(),
        )
    };
    // the shorter edge fails more often: test it first, and stop at a certain failure
    if lj < li {
        let sj = side_j();
        if sj == Some(-1) {
            return (None, sj);
        }
        (side_i(), sj)
    } else {
        let si = side_i();
        if si == Some(-1) {
            return (si, None);
        }
        (si, side_j())
    }
}

/// [`same_ray_signs_ef`] with a plain f64 first stage ([`same_ray_static_signs`]); the
/// running-error stage runs only when that one cannot decide.
#[allow(clippy::too_many_arguments)]
#[inline]
fn same_ray_signs(
    a: &Point,
    b: &Point,
    c: &Point,
    d: &Point,
    ni: &Point,
    fi: &Point,
    nj: &Point,
    fj: &Point,
) -> (Option<i8>, Option<i8>) {
    let (si, sj) = same_ray_static_signs(a, b, c, d, fi, fj);
    if (si.is_some() && sj.is_some()) || si == Some(-1) || sj == Some(-1) {
        return (si, sj);
    }
    same_ray_signs_ef(a, b, c, d, ni, fi, nj, fj)
}

/// The strict rule of SPEC 5, equal to [`crate::wedge::strict_pairable`] (the same steps,
/// each through a filter; the exact function decides whenever a filter cannot).
#[inline]
pub(crate) fn strict_pairable(p: &Polygon, i: usize, j: usize) -> bool {
    if i == j {
        return false;
    }
    if !p.is_well_scaled() {
        // the running error bounds below assume no underflow or overflow
        return crate::wedge::strict_pairable(p, i, j);
    }
    let (a, b) = p.edge(i);
    let (c, d) = p.edge(j);
    // theta < pi/2 first: it rejects most pairs of a fine polygon at once
    if dot_sign(a, b, c, d) >= 0 {
        return false;
    }
    let det = cross_sign(a, b, c, d);
    if det == 0 {
        return false;
    }
    // each edge on its closed ray: both ends in the other's closed inner half-plane, which
    // holds for every pair of edges of a convex polygon (every vertex is left of or on every
    // edge line, decided exactly when the polygon was validated)
    if !p.is_convex() {
        let on_rays = orient(c, d, a) >= 0
            && orient(c, d, b) >= 0
            && orient(a, b, c) >= 0
            && orient(a, b, d) >= 0;
        if !on_rays {
            return false;
        }
    }
    // rays u_i = -sign(det) t_i, u_j = sign(det) t_j; near end first along the ray
    let (ni, fi) = if det < 0 { (a, b) } else { (b, a) };
    let (nj, fj) = if det > 0 { (c, d) } else { (d, c) };
    let (si, sj) = (-det, det);
    // far end of e_y projects on u_x at or beyond the near end of e_x
    if si * dot_sign(a, b, ni, fj) < 0 || sj * dot_sign(c, d, nj, fi) < 0 {
        return false;
    }
    match same_ray_signs(a, b, c, d, ni, fi, nj, fj) {
        (Some(x), Some(y)) => x >= 0 && y >= 0,
        (Some(x), None) if x < 0 => false,
        (None, Some(y)) if y < 0 => false,
        _ => crate::wedge::strict_pairable(p, i, j),
    }
}

/// Does the projection of segment `c d` on the line of `a b` meet the closed segment `a b`?
#[inline]
fn projection_meets(a: &Point, b: &Point, c: &Point, d: &Point) -> bool {
    let reaches_start = dot_sign(a, b, a, c) >= 0 || dot_sign(a, b, a, d) >= 0;
    reaches_start && (dot_sign(a, b, b, c) <= 0 || dot_sign(a, b, b, d) <= 0)
}

/// Def 3.3 by projection, equal to [`crate::wedge::literal_pairable`].
#[inline]
pub(crate) fn literal_pairable(p: &Polygon, i: usize, j: usize) -> bool {
    if i == j {
        return false;
    }
    let (a, b) = p.edge(i);
    let (c, d) = p.edge(j);
    if cross_sign(a, b, c, d) == 0 && dot_sign(a, b, c, d) >= 0 {
        return false;
    }
    projection_meets(a, b, c, d) && projection_meets(c, d, a, b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;

    fn pt(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn filtered_signs_equal_exact_signs() {
        let mut r = SplitMix64::new(11);
        // small integers (many exact ties), decimals, huge and tiny magnitudes
        let scales = [1.0, 0.1, 1e-300, 1e300, 1e-160, 3.0e15];
        for k in 0..12_000 {
            let s = scales[k % scales.len()];
            let mut c = || (r.below(9) as f64 - 4.0) * s + if k % 3 == 0 { 0.1 * s } else { 0.0 };
            let (a, b, e, f) = (pt(c(), c()), pt(c(), c()), pt(c(), c()), pt(c(), c()));
            assert_eq!(
                dot_sign(&a, &b, &e, &f),
                crate::predicates::dot_sign(&a, &b, &e, &f)
            );
            assert_eq!(
                cross_sign(&a, &b, &e, &f),
                crate::predicates::cross_sign(&a, &b, &e, &f)
            );
        }
    }

    /// Quadrilaterals with a long bottom edge and a nearly parallel facing top edge (far
    /// apex, where the squared same-ray form cancels), and small lattice ones (exact ties):
    /// the filtered strict and literal rules equal `wedge`'s exact ones on every pair.
    #[test]
    fn filtered_rules_equal_exact_rules_on_nearly_parallel_pairs() {
        let mut r = SplitMix64::new(23);
        let mut checked = 0;
        for k in 0..3000 {
            let big = k % 2 == 0;
            let c = |r: &mut SplitMix64, m: u64| r.below(m) as f64;
            let v = if big {
                let len = 1e6 + c(&mut r, 1_000_000);
                let h = 1e9 + c(&mut r, 1000);
                let x0 = c(&mut r, 2_000_000) - 500_000.0;
                let x1 = x0 + 1.0 + c(&mut r, 3000);
                let dh = c(&mut r, 3) - 1.0;
                vec![[0.0, 0.0], [len, 0.0], [x1, h], [x0, h + dh]]
            } else {
                let mut q = || c(&mut r, 7) - 3.0;
                vec![[q(), q()], [q(), q()], [q(), q()], [q(), q()]]
            };
            let Ok(p) = Polygon::new(&v) else { continue };
            for i in 0..4 {
                for j in 0..4 {
                    assert_eq!(
                        strict_pairable(&p, i, j),
                        crate::wedge::strict_pairable(&p, i, j),
                        "{v:?} {i} {j}"
                    );
                    assert_eq!(
                        literal_pairable(&p, i, j),
                        crate::wedge::literal_pairable(&p, i, j)
                    );
                }
            }
            checked += 1;
        }
        assert!(checked > 2000);
    }

    #[test]
    fn running_error_bound_is_certified() {
        // (0.1 * 3 - 0.3) is 5.55e-17 in binary: the filter must not call it zero or negative
        let x = Ef::diff(0.1, 0.0) * Ef::diff(3.0, 0.0) - Ef::diff(0.3, 0.0);
        assert!(x.sign() != Some(-1));
        // (1e200 - 0)^2 overflows: undecided, not a wrong sign
        let y = Ef::diff(1e200, 0.0) * Ef::diff(1e200, 0.0);
        assert_eq!(y.sign(), None);
        let z = Ef::diff(2.0, 0.5) * Ef::diff(3.0, 1.0) - Ef::diff(1.0, 0.0);
        assert_eq!(z.sign(), Some(1));
    }

    /// The plain-f64 same-ray stage: on every pair of arcs over a long edge, pizza slices and
    /// random polygons (many nearly parallel facing pairs with far apexes), also scaled by
    /// 2^-200 and 2^200 and translated far from the origin, the filtered strict rule equals
    /// `wedge`'s exact one.
    #[test]
    fn static_same_ray_stage_equals_the_exact_rule() {
        use crate::random::{arc_over_long_edge, pizza_slice, random_convex_polygon};
        let polys = [
            arc_over_long_edge(40).unwrap(),
            pizza_slice(45).unwrap(),
            random_convex_polygon(40, 3).unwrap(),
            random_convex_polygon(12, 8).unwrap(),
        ];
        let mut strict = 0;
        for v in polys {
            for (s, t) in [
                (1.0, 0.0),
                (2f64.powi(-200), 0.0),
                (2f64.powi(200), 0.0),
                (1.0, 1e9),
            ] {
                let w: Vec<[f64; 2]> = v.iter().map(|c| [c[0] * s + t, c[1] * s - t]).collect();
                let p = Polygon::new(&w).unwrap();
                for i in 0..p.n() {
                    for j in 0..p.n() {
                        let want = crate::wedge::strict_pairable(&p, i, j);
                        assert_eq!(strict_pairable(&p, i, j), want, "{i} {j} x{s} +{t}");
                        strict += want as usize;
                    }
                }
            }
        }
        assert!(strict > 50, "{strict}");
    }
}
