//! Every orientation and side decision of fingertrack, in one place (SPEC 8).
//!
//! Orientation goes through Shewchuk's adaptive `orient2d` (the `robust` crate); the other
//! sign tests (dot-product signs, comparisons of squared distances with `cos theta`) are
//! polynomials evaluated by [`crate::numeric::filtered_sign`]: interval filter, exact
//! rational fallback. No other module decides left/right/collinear.

use crate::exact_sign;
use crate::geometry::Point;
use crate::numeric::Scalar;

/// Sign of the orientation of the triangle `a, b, c`: +1 counter-clockwise (c left of
/// a->b), -1 clockwise, 0 collinear. Exact.
///
/// # Examples
/// ```
/// use fingertrack_core::{geometry::Point, predicates::orient};
/// assert_eq!(orient(&Point::new(0.0, 0.0), &Point::new(1.0, 0.0), &Point::new(0.0, 1.0)), 1);
/// assert_eq!(orient(&Point::new(0.0, 0.0), &Point::new(1.0, 1.0), &Point::new(0.3, 0.3)), 0);
/// ```
#[inline]
pub fn orient(a: &Point, b: &Point, c: &Point) -> i8 {
    // Shewchuk's stage A, inline: the f64 determinant with his static error bound
    // `ccwerrboundA (|detleft| + |detright|)` decides almost every call; the bound also holds
    // when a product underflows as long as the magnitude is at least 2^-900 (an underflow
    // error of 2^-1075 is far below the bound's slack of about 10 eps^2 2^-900).
    let detleft = (a.x - c.x) * (b.y - c.y);
    let detright = (a.y - c.y) * (b.x - c.x);
    let det = detleft - detright;
    if static_bound_decides(det, detleft.abs() + detright.abs()) {
        return if det > 0.0 { 1 } else { -1 };
    }
    orient_adaptive(a, b, c)
}

/// Shewchuk's `ccwerrboundA`: `(3 + 16 eps) eps`, `eps = 2^-53`.
pub(crate) const CCW_ERRBOUND_A: f64 = (3.0 + 16.0 * f64::EPSILON / 2.0) * (f64::EPSILON / 2.0);
/// Below this sum of product magnitudes the static bound is not used (underflow).
pub(crate) const STATIC_MIN_MAGNITUDE: f64 = f64::from_bits((1023 - 900) << 52); // 2^-900

/// Does Shewchuk's static bound certify the sign of `s = p1 ± p2`, two rounded products of
/// rounded differences of floats, with `mag = |p1| + |p2|`? (False for NaN, infinities and
/// magnitudes below 2^-900.)
#[inline(always)]
pub(crate) fn static_bound_decides(s: f64, mag: f64) -> bool {
    mag >= STATIC_MIN_MAGNITUDE && mag.is_finite() && s.abs() > CCW_ERRBOUND_A * mag
}

/// The adaptive and exact stages of [`orient`] (out of line: rarely reached).
#[inline(never)]
fn orient_adaptive(a: &Point, b: &Point, c: &Point) -> i8 {
    if in_adaptive_range(a) && in_adaptive_range(b) && in_adaptive_range(c) {
        let o = robust::orient2d(
            robust::Coord { x: a.x, y: a.y },
            robust::Coord { x: b.x, y: b.y },
            robust::Coord { x: c.x, y: c.y },
        );
        return sign_f64(o);
    }
    // Shewchuk's adaptive predicate assumes no overflow or underflow; outside its range the
    // sign comes from the interval filter and, if needed, exact rationals.
    exact_sign!(orient_poly, &[a.x, a.y, b.x, b.y, c.x, c.y])
}

/// Magnitudes (besides exact zeros) for which `robust::orient2d` cannot overflow or
/// underflow: its products and error terms stay normal floats.
const ADAPTIVE_MIN: f64 = 4.909093465297727e-91; // 2^-300
const ADAPTIVE_MAX: f64 = 2.037035976334486e90; // 2^300

#[inline]
fn in_adaptive_range(p: &Point) -> bool {
    let ok = |x: f64| x == 0.0 || (ADAPTIVE_MIN..=ADAPTIVE_MAX).contains(&x.abs());
    ok(p.x) && ok(p.y)
}

fn orient_poly<T: Scalar>(x: &[T]) -> T {
    // det(b - a, c - a) with x = [ax, ay, bx, by, cx, cy]
    (x[2].clone() - x[0].clone()) * (x[5].clone() - x[1].clone())
        - (x[3].clone() - x[1].clone()) * (x[4].clone() - x[0].clone())
}

#[inline]
fn sign_f64(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

fn dot_diff<T: Scalar>(x: &[T]) -> T {
    // (b - a) . (d - c) with x = [ax, ay, bx, by, cx, cy, dx, dy]
    (x[2].clone() - x[0].clone()) * (x[6].clone() - x[4].clone())
        + (x[3].clone() - x[1].clone()) * (x[7].clone() - x[5].clone())
}

fn det_diff<T: Scalar>(x: &[T]) -> T {
    // det(b - a, d - c)
    (x[2].clone() - x[0].clone()) * (x[7].clone() - x[5].clone())
        - (x[3].clone() - x[1].clone()) * (x[6].clone() - x[4].clone())
}

#[inline]
fn pack(a: &Point, b: &Point, c: &Point, d: &Point) -> [f64; 8] {
    [a.x, a.y, b.x, b.y, c.x, c.y, d.x, d.y]
}

/// Exact sign of the dot product `(b - a) . (d - c)`.
///
/// # Examples
/// ```
/// use fingertrack_core::{geometry::Point, predicates::dot_sign};
/// let o = Point::new(0.0, 0.0);
/// assert_eq!(dot_sign(&o, &Point::new(1.0, 0.0), &o, &Point::new(0.0, 1.0)), 0);
/// assert_eq!(dot_sign(&o, &Point::new(1.0, 0.0), &o, &Point::new(-1.0, 1.0)), -1);
/// ```
#[inline]
pub fn dot_sign(a: &Point, b: &Point, c: &Point, d: &Point) -> i8 {
    exact_sign!(dot_diff, &pack(a, b, c, d))
}

/// Exact sign of `det(b - a, d - c)`: +1 when direction `d - c` is counter-clockwise of
/// `b - a` (less than a half turn), 0 when they are parallel.
///
/// # Examples
/// ```
/// use fingertrack_core::{geometry::Point, predicates::cross_sign};
/// let o = Point::new(0.0, 0.0);
/// assert_eq!(cross_sign(&o, &Point::new(1.0, 0.0), &o, &Point::new(0.0, 1.0)), 1);
/// assert_eq!(cross_sign(&o, &Point::new(1.0, 0.0), &Point::new(5.0, 5.0), &Point::new(7.0, 5.0)), 0);
/// ```
#[inline]
pub fn cross_sign(a: &Point, b: &Point, c: &Point, d: &Point) -> i8 {
    exact_sign!(det_diff, &pack(a, b, c, d))
}

/// Exact lexicographic comparison of two points (x first, then y): -1, 0, +1.
#[inline]
pub fn lex_cmp(a: &Point, b: &Point) -> i8 {
    match a.x.partial_cmp(&b.x) {
        Some(std::cmp::Ordering::Less) => -1,
        Some(std::cmp::Ordering::Greater) => 1,
        _ => match a.y.partial_cmp(&b.y) {
            Some(std::cmp::Ordering::Less) => -1,
            Some(std::cmp::Ordering::Greater) => 1,
            _ => 0,
        },
    }
}

/// Do the closed segments `p1 p2` and `q1 q2` share a point? Exact.
///
/// # Examples
/// ```
/// use fingertrack_core::{geometry::Point, predicates::segments_intersect};
/// let p = |x, y| Point::new(x, y);
/// assert!(segments_intersect(&p(0.0, 0.0), &p(2.0, 2.0), &p(0.0, 2.0), &p(2.0, 0.0)));
/// assert!(segments_intersect(&p(0.0, 0.0), &p(2.0, 0.0), &p(1.0, 0.0), &p(1.0, 5.0))); // touching
/// assert!(!segments_intersect(&p(0.0, 0.0), &p(1.0, 0.0), &p(2.0, 0.0), &p(3.0, 0.0)));
/// ```
pub fn segments_intersect(p1: &Point, p2: &Point, q1: &Point, q2: &Point) -> bool {
    let o1 = orient(p1, p2, q1);
    let o2 = orient(p1, p2, q2);
    let o3 = orient(q1, q2, p1);
    let o4 = orient(q1, q2, p2);
    if o1 == 0 && o2 == 0 {
        // collinear: overlap of the lexicographic ranges
        let (pa, pb) = if lex_cmp(p1, p2) <= 0 {
            (p1, p2)
        } else {
            (p2, p1)
        };
        let (qa, qb) = if lex_cmp(q1, q2) <= 0 {
            (q1, q2)
        } else {
            (q2, q1)
        };
        return lex_cmp(pa, qb) <= 0 && lex_cmp(qa, pb) <= 0;
    }
    o1 * o2 <= 0 && o3 * o4 <= 0
}

/// Is the point `x` on the closed segment `a b`? Exact.
///
/// # Examples
/// ```
/// use fingertrack_core::{geometry::Point, predicates::on_segment};
/// assert!(on_segment(&Point::new(0.5, 0.5), &Point::new(0.0, 0.0), &Point::new(1.0, 1.0)));
/// assert!(!on_segment(&Point::new(2.0, 2.0), &Point::new(0.0, 0.0), &Point::new(1.0, 1.0)));
/// ```
pub fn on_segment(x: &Point, a: &Point, b: &Point) -> bool {
    orient(a, b, x) == 0 && dot_sign(a, x, a, b) >= 0 && dot_sign(b, x, b, a) >= 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_collinear_is_decided_exactly() {
        // 0.1, 0.2, 0.3 are not collinear in binary
        let a = Point::new(0.1, 0.1);
        let b = Point::new(0.2, 0.2);
        let c = Point::new(0.3, 0.3);
        assert_eq!(orient(&a, &b, &c), orient(&a, &b, &c));
        let exact = {
            use crate::numeric::{rational_from_f64 as q, rational_sign};
            let (ax, ay, bx, by, cx, cy) = (q(0.1), q(0.1), q(0.2), q(0.2), q(0.3), q(0.3));
            rational_sign(&((bx - ax.clone()) * (cy - ay.clone()) - (by - ay) * (cx - ax)))
        };
        assert_eq!(orient(&a, &b, &c), exact);
    }

    #[test]
    fn orientation_is_exact_at_extreme_scales() {
        for k in [-1074, -1000, -540, -300, 0, 300, 900, 1000] {
            let s = 2f64.powi(k / 2) * 2f64.powi(k - k / 2); // powi(-1074) alone underflows
            let p = |x: f64, y: f64| Point::new(x * s, y * s);
            assert_eq!(orient(&p(0.0, 0.0), &p(6.0, 0.0), &p(2.0, 5.0)), 1, "2^{k}");
            assert_eq!(orient(&p(0.0, 0.0), &p(2.0, 0.0), &p(1.0, 0.0)), 0, "2^{k}");
            assert_eq!(
                orient(&p(0.0, 0.0), &p(0.0, 6.0), &p(5.0, 2.0)),
                -1,
                "2^{k}"
            );
        }
    }

    #[test]
    fn dot_sign_of_huge_coordinates_falls_back_to_exact() {
        let a = Point::new(1e300, 0.0);
        let b = Point::new(-1e300, 1e300);
        // (b - a) overflows to -inf in f64; the exact sign is still found
        assert_eq!(dot_sign(&a, &b, &a, &b), 1);
    }

    /// The inline static filter of `orient` equals the exact rational sign: near-degenerate
    /// lattice triples (many exact zeros), decimals and points on a line through large
    /// coordinates, at scales from subnormal to 2^1000.
    #[test]
    fn filtered_orient_equals_the_exact_sign() {
        use crate::numeric::{rational_from_f64 as q, rational_sign};
        let exact = |a: &Point, b: &Point, c: &Point| {
            let (ax, ay, bx, by, cx, cy) = (q(a.x), q(a.y), q(b.x), q(b.y), q(c.x), q(c.y));
            rational_sign(&((bx - ax.clone()) * (cy - ay.clone()) - (by - ay) * (cx - ax)))
        };
        let mut r = crate::random::SplitMix64::new(7);
        let scales = [
            1.0,
            f64::from_bits(1),
            1e-310,
            2f64.powi(-500),
            2f64.powi(-300),
            2f64.powi(300),
            2f64.powi(500),
            2f64.powi(1000),
        ];
        let mut zeros = 0;
        for k in 0..40_000 {
            let s = scales[k % scales.len()];
            let mut c = |m: u64| (r.below(m) as f64 - (m / 2) as f64) * s;
            let (a, b, p) = if k % 2 == 0 {
                (
                    Point::new(c(7), c(7)),
                    Point::new(c(7), c(7)),
                    Point::new(c(7), c(7)),
                )
            } else {
                // nearly collinear: c on the line a b up to one unit of the lattice
                let (x0, y0, dx, dy) = (c(1 << 20), c(1 << 20), c(1 << 10), c(1 << 10));
                let t = (k % 5) as f64 + 0.1;
                let e = c(3);
                (
                    Point::new(x0, y0),
                    Point::new(x0 + dx, y0 + dy),
                    Point::new(x0 + t * dx + e, y0 + t * dy),
                )
            };
            let o = orient(&a, &b, &p);
            assert_eq!(o, exact(&a, &b, &p), "{a:?} {b:?} {p:?}");
            zeros += (o == 0) as usize;
        }
        assert!(zeros > 1000, "{zeros}");
    }
}
