//! The pusher's circle (Prop 2.6, Cor 2.7).

use super::Grip;
use crate::geometry::Point;

impl Grip {
    /// **Prop 2.6**: the tracking finger's world point moves on the circle with centre `D`
    /// and radius `h`, returned as `(D, h)`. `D` is the second intersection of the circle of
    /// Prop 2.1 with the line through the apex parallel to the tracker's edge (`D = V` when
    /// that line is tangent), and `h` the distance from the apex to the tracker's line.
    /// **Cor 2.7**: the tracker's angle about `D` advances by exactly the object's rotation:
    /// `M(phi) - D = rot(phi)(M(0) - D)`.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{Polygon, geometry::{rot, Point}, grip::Grip};
    /// let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    /// let g = Grip::new(&tri, [(0, Point::new(2.5, 0.0)), (2, Point::new(0.9, 2.25))], 1).unwrap();
    /// let (d, h) = g.pusher_circle(); // TV1: D = (0.1902..., -0.2378...), h = h_A
    /// assert!((d - Point::new(0.19024390243902456, -0.23780487804878092)).norm() < 1e-12);
    /// assert!((h - 4.685212856658182).abs() < 1e-12);
    /// let m0 = g.contacts(0.0)[2];
    /// let m = g.contacts(0.5)[2];
    /// assert!(((m - d) - rot(0.5, &(m0 - d))).norm() < 1e-12);
    /// ```
    pub fn pusher_circle(&self) -> (Point, f64) {
        let m0 = self.foot(self.tracker, &self.centre);
        let fv = self.foot(self.tracker, &self.apex);
        let h = (fv - self.apex).x.hypot((fv - self.apex).y);
        (m0 - (fv - self.apex), h)
    }
}
