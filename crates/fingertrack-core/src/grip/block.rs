//! Robust termination, "blocking" (Prop 2.12, Cor 2.13 as corrected in SPEC 3): a step ends
//! when the grip centre reaches the leading fixed contact, i.e. when `g` (object frame)
//! reaches that contact's edge line. Since `|V g| = rho` is constant, this happens when `g`
//! turns onto the line through the apex; the angle is the signed angle between `G - V` and
//! the edge direction, taken modulo `pi` in the direction of rotation.

use super::exact::Query;
use super::{Direction, Grip, Role};

/// The blocking event of a step: the rotation magnitude at which the grip centre reaches
/// the fixed contact of `role` (on `edge`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockEvent {
    /// Rotation magnitude (radians, `> 0` unless the centre starts within rounding of it).
    pub angle: f64,
    /// The fixed contact reached (`Fixed0` or `Fixed1`): the leading contact.
    pub role: Role,
    /// Its edge.
    pub edge: usize,
}

impl Grip {
    /// Does the grip centre sit on the fixed contact of `role` at pose 0? Exactly, or within
    /// [`super::GripOptions::on_edge_tol`] times the contact's edge length (a contact placed
    /// at the rounded foot of the intended grip centre, as at the start of every robust step,
    /// puts `G` within rounding of it).
    pub fn sits_on(&self, role: Role) -> bool {
        if role == Role::Tracker {
            return false;
        }
        if self.sign_of(Query::Rate(role.which())) == 0 {
            return true;
        }
        let c = &self.fixed()[role.index()];
        (self.centre() - c.point)
            .x
            .hypot((self.centre() - c.point).y)
            <= self.options().on_edge_tol * self.polygon().edge_length(c.edge)
    }

    /// The first rotation in direction `dir` at which the grip centre reaches a fixed
    /// contact other than one it sits on at pose 0, ignoring the edges' ends.
    pub fn block_candidate(&self, dir: Direction) -> Option<BlockEvent> {
        let w0 = self.w0();
        let mut best: Option<BlockEvent> = None;
        for role in [Role::Fixed0, Role::Fixed1] {
            if self.sits_on(role) {
                continue;
            }
            let s = self.sign_of(Query::Rate(role.which()));
            let e = self.edge_of(role);
            // det(G - V, d) = det(G - F, d): small and accurate even for a far apex; with
            // the unit direction where the raw products over- or underflow (near 1e160: NaN;
            // near 2^-1000: 0; only the ratio of the two terms matters)
            let raw = self.dir(e);
            let gf = self.centre() - self.contact0(role);
            let (d, rate) = {
                let r = crate::geometry::det(&gf, &raw);
                if r.is_normal() && w0.dot(&raw).is_normal() {
                    (raw, r)
                } else {
                    let u = super::unit(&raw);
                    (u, crate::geometry::det(&gf, &u))
                }
            };
            // the unsigned angle from G - V to the line of d, towards +d or towards -d; each
            // is an atan2 of its own (pi - atan2(y, x) = atan2(y, -x): no cancellation for
            // the tiny turns about the far apex of nearly parallel edges)
            let (y, x) = (rate.abs(), w0.dot(&d));
            let u = match (dir, s > 0) {
                (Direction::Ccw, true) | (Direction::Cw, false) => y.atan2(x),
                _ => y.atan2(-x),
            };
            if best.is_none_or(|b| u < b.angle) {
                best = Some(BlockEvent {
                    angle: u,
                    role,
                    edge: e,
                });
            }
        }
        best
    }

    /// **Robust termination angle** (SPEC 3, 9 `block_angle`): the first rotation magnitude
    /// in direction `dir` at which the grip centre reaches a fixed contact other than one it
    /// sits on at pose 0, or None if a contact leaves its edge first
    /// ([`Grip::limit`] smaller than the event by more than
    /// [`super::GripOptions::angle_tol`] relative).
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{Polygon, geometry::Point, grip::{Grip, Direction, Role}};
    /// let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    /// let g = Grip::new(&tri, [(0, Point::new(2.5, 0.0)), (2, Point::new(0.9, 2.25))], 1).unwrap();
    /// let ccw = g.block_angle(Direction::Ccw).unwrap(); // TV1: pi/2 - angle APQ, G reaches Q
    /// assert!((ccw.angle - 0.6181442259351871).abs() < 1e-12);
    /// assert_eq!(ccw.role, Role::Fixed1);
    /// ```
    pub fn block_angle(&self, dir: Direction) -> Option<BlockEvent> {
        let ev = self.block_candidate(dir)?;
        let lim = self.limit(dir).angle;
        // events within angle_tol (relative) of each other are simultaneous: the contact is
        // then at the end of its edge, still on it
        if ev.angle <= lim || ev.angle - lim <= self.options().angle_tol * ev.angle {
            Some(ev)
        } else {
            None
        }
    }
}
