//! The pose of a gripped object as a function of its rotation (the reduced model), and
//! Prop 2.4's closed form in its corrected version (SPEC 3, FINDINGS 1-2).

use super::{per_len2_dot, Grip, Role};
use crate::geometry::{det, rot, Point, Vector};

/// Object pose `(phi, t)`: `x_world = rot(phi) x_obj + t` (SPEC 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Rotation, counter-clockwise positive.
    pub phi: f64,
    /// Translation.
    pub t: Vector,
}

impl Pose {
    /// The identity pose `(0, 0)`.
    pub const IDENTITY: Pose = Pose {
        phi: 0.0,
        t: Vector::new(0.0, 0.0),
    };

    /// Maps an object-frame point to the world.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{geometry::{Point, Vector}, grip::Pose};
    /// let p = Pose { phi: std::f64::consts::FRAC_PI_2, t: Vector::new(1.0, 0.0) };
    /// assert!((p.apply(&Point::new(1.0, 0.0)) - Point::new(1.0, 1.0)).norm() < 1e-15);
    /// ```
    pub fn apply(&self, x: &Point) -> Point {
        Point::from(rot(self.phi, &x.coords) + self.t)
    }

    /// `self ∘ other`: first `other`, then `self`.
    pub fn compose(&self, other: &Pose) -> Pose {
        Pose {
            phi: self.phi + other.phi,
            t: rot(self.phi, &other.t) + self.t,
        }
    }

    /// Maps a world point back to the object frame.
    pub fn inverse_apply(&self, x: &Point) -> Point {
        Point::from(rot(-self.phi, &(x.coords - self.t)))
    }
}

impl Grip {
    /// The object-frame grip centre `g(phi) = V + rot(phi)(G - V)` (reduced model: `g`
    /// turns about the apex by the object's own signed rotation).
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{Polygon, geometry::Point, grip::Grip};
    /// let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    /// let g = Grip::new(&tri, [(0, Point::new(2.5, 0.0)), (2, Point::new(0.9, 2.25))], 1).unwrap();
    /// // TV1: clockwise by pi/2 - angle AQP the grip centre lands on AB at |AP| = 2r
    /// let g1 = g.g_object(-0.5721457237473444);
    /// assert!(g1.y.abs() < 1e-12 && (g1.x - 2.973566881709574).abs() < 1e-12);
    /// ```
    pub fn g_object(&self, phi: f64) -> Point {
        if phi == 0.0 {
            return self.centre;
        }
        self.centre + self.centre_shift(phi)
    }

    /// `g(phi) - G = (rot(phi) - I)(G - V)`, evaluated with the versine so that a tiny
    /// rotation about a far apex (nearly parallel fixed edges) keeps full relative accuracy.
    pub(crate) fn centre_shift(&self, phi: f64) -> Vector {
        let (s, c) = phi.sin_cos();
        let h = (0.5 * phi).sin();
        let vers = if c > 0.0 { 2.0 * h * h } else { 1.0 - c };
        let w = self.w0;
        Vector::new(-vers * w.x - s * w.y, s * w.x - vers * w.y)
    }

    /// The contact of `role` at pose 0 (object frame): the fixed point, or the tracker's foot.
    pub(crate) fn contact0(&self, role: Role) -> Point {
        match role {
            Role::Fixed0 => self.fixed[0].point,
            Role::Fixed1 => self.fixed[1].point,
            Role::Tracker => self.foot(self.tracker, &self.centre),
        }
    }

    /// The parameter `s` (0 at `v_e`, 1 at `v_{e+1}`) of the foot of `g(phi)` on the line of
    /// the role's edge: the contact is on its closed edge iff `0 <= s <= 1`.
    pub fn foot_parameter(&self, role: Role, phi: f64) -> f64 {
        let e = self.edge_of(role);
        let (a, _) = self.polygon.edge(e);
        let d = self.dir(e);
        let s0 = per_len2_dot(&(self.contact0(role) - a), &d);
        if phi == 0.0 {
            return s0;
        }
        s0 + per_len2_dot(&self.centre_shift(phi), &d)
    }

    /// The three contacts in the object frame at rotation `phi`: the feet of `g(phi)` on the
    /// fixed edges' lines and on the tracker's line (rows: fixed, fixed, tracker).
    pub fn contacts_object(&self, phi: f64) -> [Point; 3] {
        let c = Role::ALL.map(|r| self.contact0(r));
        if phi == 0.0 {
            return c;
        }
        let dg = self.centre_shift(phi);
        let mv = |r: Role| {
            let d = self.dir(self.edge_of(r));
            c[r.index()] + super::project_on(&dg, &d)
        };
        [mv(Role::Fixed0), mv(Role::Fixed1), mv(Role::Tracker)]
    }

    /// The object pose at rotation `phi` (signed, counter-clockwise positive) from the
    /// reduced model: `t = F - rot(phi) x(phi)` for each fixed contact (averaged over the
    /// two, which agree exactly in real arithmetic).
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{Polygon, geometry::{Point, Vector}, grip::Grip};
    /// let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    /// let g = Grip::new(&tri, [(0, Point::new(2.5, 0.0)), (2, Point::new(0.9, 2.25))], 1).unwrap();
    /// let p = g.pose(0.3); // TV1, Prop 2.4 at phi = 0.3
    /// assert!((p.t - Vector::new(0.6728676724459055, -0.5651982617460852)).norm() < 1e-12);
    /// ```
    pub fn pose(&self, phi: f64) -> Pose {
        if phi == 0.0 {
            return Pose::IDENTITY;
        }
        let x = self.contacts_object(phi);
        let t0 = self.fixed[0].point.coords - rot(phi, &x[0].coords);
        let t1 = self.fixed[1].point.coords - rot(phi, &x[1].coords);
        Pose {
            phi,
            t: (t0 + t1) * 0.5,
        }
    }

    /// The three contacts in the world at rotation `phi` (rows: fixed, fixed, tracker). The
    /// fixed rows are the fixed fingers' world points; the tracker row is the world image of
    /// the foot of `g(phi)` on the tracker's edge.
    pub fn contacts(&self, phi: f64) -> [Point; 3] {
        let pose = self.pose(phi);
        let x = self.contacts_object(phi);
        [self.fixed[0].point, self.fixed[1].point, pose.apply(&x[2])]
    }

    /// Prop 2.4, corrected (FINDINGS 1-2), as an independent closed form of the translation:
    /// with `q1 = F_i - V`, `q2 = F_j - V` at pose 0, the apex's world position is
    /// `V + sin(phi)/det(q1,q2) rot(phi)(|q2|^2 q1 - |q1|^2 q2)`, and
    /// `t = A_w - rot(phi) V`.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{Polygon, geometry::Point, grip::Grip};
    /// let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    /// let g = Grip::new(&tri, [(0, Point::new(2.5, 0.0)), (2, Point::new(0.9, 2.25))], 1).unwrap();
    /// assert!((g.prop24_translation(0.7) - g.pose(0.7).t).norm() < 1e-12);
    /// ```
    pub fn prop24_translation(&self, phi: f64) -> Vector {
        let v = self.apex.coords;
        let q1 = self.fixed[0].point.coords - v;
        let q2 = self.fixed[1].point.coords - v;
        let k = phi.sin() / det(&q1, &q2);
        let aw = v + rot(phi, &(q1 * q2.norm_squared() - q2 * q1.norm_squared())) * k;
        aw - rot(phi, &v)
    }

    /// Prop 2.4's `u(R)` in its corrected form (FINDINGS 2): the translation block of
    /// `S = T^{-1}` (world to object, `x_obj = R x_world + u`, `R = rot(-phi)`), in the
    /// paper's frame (apex at the origin): `u = -det(Rq2,q2)/det(q1,q2) q1 +
    /// det(Rq1,q1)/det(q1,q2) q2`.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{Polygon, geometry::{Point, Vector}, grip::Grip};
    /// let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    /// let g = Grip::new(&tri, [(0, Point::new(2.5, 0.0)), (2, Point::new(0.9, 2.25))], 1).unwrap();
    /// let u = g.prop24_u(0.3); // TV1: (-0.4757875327247566, 0.7388005166533489)
    /// assert!((u - Vector::new(-0.4757875327247566, 0.7388005166533489)).norm() < 1e-12);
    /// ```
    pub fn prop24_u(&self, phi: f64) -> Vector {
        let v = self.apex.coords;
        let q1 = self.fixed[0].point.coords - v;
        let q2 = self.fixed[1].point.coords - v;
        let d = det(&q1, &q2);
        let r = |q: &Vector| rot(-phi, q);
        q1 * (-det(&r(&q2), &q2) / d) + q2 * (det(&r(&q1), &q1) / d)
    }
}
