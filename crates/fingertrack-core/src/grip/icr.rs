//! The instantaneous centre of rotation (Props 2.3, 2.5): the world grip centre.

use super::Grip;
use crate::geometry::{Point, Vector};

impl Grip {
    /// **Prop 2.3 / 2.5**: the instantaneous centre of rotation at rotation `phi`, in world
    /// coordinates. It is the world grip centre `G_w(phi) = rot(phi) g(phi) + t(phi)`, which
    /// moves on the circle of Prop 2.1 at twice the object's rate.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{Polygon, geometry::Point, grip::Grip};
    /// let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    /// let g = Grip::new(&tri, [(0, Point::new(2.5, 0.0)), (2, Point::new(0.9, 2.25))], 1).unwrap();
    /// let (c, r) = g.circle();
    /// assert!(((g.icr(0.4) - c).norm() - r).abs() < 1e-12);
    /// ```
    pub fn icr(&self, phi: f64) -> Point {
        if phi == 0.0 {
            return self.centre;
        }
        self.pose(phi).apply(&self.g_object(phi))
    }

    /// Prop 2.5's vector `c = G - A` at pose 0, from its convention-free definition: the
    /// solution of `c . q_m = |q_m|^2` with `q_m = F_m - V` (FINDINGS 3).
    ///
    /// When a fixed contact is the apex itself (`q_m = 0`) the system is singular: its
    /// equation `c . 0 = 0` holds for every `c` and the other one leaves a line of
    /// solutions, of which `G - A` is the one Prop 2.5 means. That value (as also when the
    /// f64 solve over- or underflows) is returned, never NaN.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{Polygon, geometry::Point, grip::Grip};
    /// let p = Polygon::new(&[[-1.0, 0.0], [0.0, 0.0], [0.0, 1.0]]).unwrap();
    /// // the second contact is the apex (0, 0)
    /// let g = Grip::new(&p, [(0, Point::new(-1.0, 0.0)), (1, Point::new(0.0, 0.0))], 2).unwrap();
    /// let c = g.prop25_c();
    /// assert_eq!((c.x, c.y), (-1.0, 0.0));
    /// ```
    pub fn prop25_c(&self) -> Vector {
        let v = self.apex.coords;
        let q1 = self.fixed[0].point.coords - v;
        let q2 = self.fixed[1].point.coords - v;
        let d = crate::geometry::det(&q1, &q2);
        let (r1, r2) = (q1.norm_squared(), q2.norm_squared());
        // [q1; q2] c = (r1, r2)
        let c = Vector::new((r1 * q2.y - r2 * q1.y) / d, (r2 * q1.x - r1 * q2.x) / d);
        if c.x.is_finite() && c.y.is_finite() {
            c
        } else {
            self.w0
        }
    }
}
