//! Geometry types shared by every module: nalgebra points and vectors in f64, and the
//! small vector helpers of SPEC section 1 (`det`, `perp`, `rot`).
//!
//! These helpers compute metric quantities in plain f64. No left/right/collinear decision
//! is made with them: those go through [`crate::predicates`].

/// A point of the plane (object or world frame), f64.
pub type Point = nalgebra::Point2<f64>;
/// A vector of the plane, f64.
pub type Vector = nalgebra::Vector2<f64>;

/// Builds a point from an `[x, y]` array.
///
/// # Examples
/// ```
/// let p = fingertrack_core::geometry::pt([1.0, 2.0]);
/// assert_eq!(p.y, 2.0);
/// ```
#[inline]
pub fn pt(a: [f64; 2]) -> Point {
    Point::new(a[0], a[1])
}

/// `det(a, b) = a.x*b.y - a.y*b.x` (f64, not exact).
///
/// # Examples
/// ```
/// use fingertrack_core::geometry::{det, Vector};
/// assert_eq!(det(&Vector::new(1.0, 0.0), &Vector::new(0.0, 1.0)), 1.0);
/// ```
#[inline]
pub fn det(a: &Vector, b: &Vector) -> f64 {
    a.x * b.y - a.y * b.x
}

/// `perp(v) = (-v.y, v.x)`, the counter-clockwise quarter turn.
///
/// # Examples
/// ```
/// use fingertrack_core::geometry::{perp, Vector};
/// assert_eq!(perp(&Vector::new(1.0, 0.0)), Vector::new(0.0, 1.0));
/// ```
#[inline]
pub fn perp(v: &Vector) -> Vector {
    Vector::new(-v.y, v.x)
}

/// `rot(phi) v`: the vector turned counter-clockwise by `phi`.
///
/// # Examples
/// ```
/// use fingertrack_core::geometry::{rot, Vector};
/// let w = rot(std::f64::consts::FRAC_PI_2, &Vector::new(1.0, 0.0));
/// assert!((w - Vector::new(0.0, 1.0)).norm() < 1e-15);
/// ```
#[inline]
pub fn rot(phi: f64, v: &Vector) -> Vector {
    let (s, c) = phi.sin_cos();
    Vector::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Intersection of the lines `p + s u` and `q + t w` (None when parallel in f64).
///
/// # Examples
/// ```
/// use fingertrack_core::geometry::{line_intersection, Point, Vector};
/// let x = line_intersection(&Point::new(0.0, 0.0), &Vector::new(1.0, 0.0),
///                           &Point::new(2.0, -1.0), &Vector::new(0.0, 1.0)).unwrap();
/// assert_eq!(x, Point::new(2.0, 0.0));
/// ```
#[inline]
pub fn line_intersection(p: &Point, u: &Vector, q: &Point, w: &Vector) -> Option<Point> {
    let d = det(u, w);
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    let s = det(&(q - p), w) / d;
    Some(p + u * s)
}
