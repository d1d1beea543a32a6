//! Exact one-step limits (Sec. 2.4, FINDINGS 6, SPEC 3): the largest rotation in each
//! direction that keeps all three feet of the grip centre on their closed edges, with the
//! reason it stops (which finger leaves which edge at which end).
//!
//! With `g(u) = V + rot(±u)(G - V)`, the parameter of the foot on edge `e = (a, b)` is
//! `s(u) = s0 + B (cos u - 1) ± C sin u` (`s0` its value at pose 0, `B = (G-V).d/|d|^2`,
//! `C = det(G-V, d)/|d|^2`): the six conditions `s = 0`, `s = 1` are linear in `cos` and
//! `sin`. Each is solved with the half-angle substitution `tau = tan(u/2)` (a quadratic,
//! solved in its numerically stable form); the limit is the first exiting root. Whether a
//! contact starts exactly at a vertex, and which way it then moves, is decided exactly.

use super::exact::Query;
use super::{Direction, Grip, Role};
use std::f64::consts::{PI, TAU};

/// Which end of an edge a contact leaves through.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EdgeEnd {
    /// The edge's start vertex `v_e` (parameter 0).
    Start,
    /// The edge's end vertex `v_{e+1}` (parameter 1).
    End,
}

impl EdgeEnd {
    /// `"start"` or `"end"`.
    pub fn as_str(self) -> &'static str {
        match self {
            EdgeEnd::Start => "start",
            EdgeEnd::End => "end",
        }
    }
}

/// Why a one-step rotation has to stop: the contact of `role` reaches the `end` of its
/// `edge`, the polygon vertex `vertex`, and would leave the edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct LimitReason {
    /// The finger's role in the grip.
    pub role: Role,
    /// The edge it leaves.
    pub edge: usize,
    /// Which end of the edge.
    pub end: EdgeEnd,
    /// The polygon vertex at that end.
    pub vertex: usize,
}

/// The one-step limit in one direction: a non-negative rotation magnitude and its reason
/// (`reason` is None, and `angle` infinite, only if no foot ever leaves its edge, which a
/// grip of a simple polygon cannot do).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneStepLimit {
    /// Magnitude of the largest rotation (radians, `>= 0`).
    pub angle: f64,
    /// Which finger leaves which edge at which end.
    pub reason: Option<LimitReason>,
}

/// The one-step limits in both directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Counter-clockwise (`phi` increasing).
    pub ccw: OneStepLimit,
    /// Clockwise (`phi` decreasing).
    pub cw: OneStepLimit,
}

/// The first `u` in `(0, 2 pi)` at which `h(u) = c0 + ... ` leaves, given the quadratic
/// `a2 tau^2 + 2 b tau + c0 = 0` in `tau = tan(u/2)`, with `c0` strictly inside.
fn first_exit_inside(a2: f64, b: f64, c0: f64) -> Option<f64> {
    let disc = b * b - a2 * c0;
    if disc.is_nan() || disc <= 0.0 {
        return None; // no crossing, or a tangency (touching the end is still on the edge)
    }
    let sq = disc.sqrt();
    let roots: [f64; 2] = if a2 == 0.0 {
        [PI, angle_of_tau(-c0 / (2.0 * b))]
    } else {
        let q = -(b + if b >= 0.0 { sq } else { -sq });
        [angle_of_tau(q / a2), angle_of_tau(c0 / q)]
    };
    Some(roots[0].min(roots[1]))
}

/// `u = 2 atan(tau)` moved into `[0, 2 pi)`.
fn angle_of_tau(tau: f64) -> f64 {
    let u = 2.0 * tau.atan();
    if u < 0.0 {
        u + TAU
    } else {
        u
    }
}

impl Grip {
    /// The exact one-step limit in direction `dir`: the largest rotation magnitude keeping
    /// the three feet of the grip centre on their closed edges, and the reason.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{Polygon, geometry::Point, grip::{Grip, Direction, Role, EdgeEnd}};
    /// let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    /// let g = Grip::new(&tri, [(0, Point::new(2.5, 0.0)), (2, Point::new(0.9, 2.25))], 1).unwrap();
    /// let ccw = g.limit(Direction::Ccw); // TV1: angle AQP, P reaches A
    /// assert!((ccw.angle - 0.9986506030475524).abs() < 1e-12);
    /// let r = ccw.reason.unwrap();
    /// assert_eq!((r.role, r.edge, r.end, r.vertex), (Role::Fixed0, 0, EdgeEnd::Start, 0));
    /// let cw = g.limit(Direction::Cw); // angle APQ, Q reaches A (the end of edge CA)
    /// assert!((cw.angle - 0.9526521008597091).abs() < 1e-12);
    /// assert_eq!(cw.reason.unwrap().vertex, 0);
    /// ```
    pub fn limit(&self, dir: Direction) -> OneStepLimit {
        let sigma = dir.sign();
        let n = self.polygon().n();
        let mut best = OneStepLimit {
            angle: f64::INFINITY,
            reason: None,
        };
        for role in Role::ALL {
            let e = self.edge_of(role);
            let d = self.dir(e);
            let w0 = self.w0();
            // s(u) = s0 + B (cos u - 1) + C sin u (C signed by the direction)
            let s0 = self.foot_parameter(role, 0.0);
            let big_b = super::per_len2_dot(&w0, &d);
            let rate_vec = match role {
                // det(G - V, d) = det(G - F, d) for a fixed contact (V and F on its line)
                Role::Fixed0 | Role::Fixed1 => self.centre() - self.contact0(role),
                Role::Tracker => w0,
            };
            let big_c = sigma * super::per_len2_det(&rate_vec, &d);
            let rate = dir.sign_i8() * self.sign_of(Query::Rate(role.which()));
            let curv = self.sign_of(Query::Curvature(role.which()));
            for (end, level) in [(EdgeEnd::Start, 0.0), (EdgeEnd::End, 1.0)] {
                // +1 when "outward" at this end means increasing s
                let out: i8 = if level == 0.0 { -1 } else { 1 };
                let side = self.side_at_zero(role, level == 1.0);
                let c0 = s0 - level;
                let a2 = s0 - 2.0 * big_b - level;
                let inside_f64 = if level == 0.0 { c0 > 0.0 } else { c0 < 0.0 };
                let exit = if side == 0 || !inside_f64 {
                    // at the vertex (exactly, or within rounding of it)
                    if rate == out {
                        Some(0.0)
                    } else if rate == 0 {
                        // tangent start: h''(0) = -B decides
                        let second = -curv;
                        if second == out {
                            Some(0.0)
                        } else {
                            None
                        }
                    } else if a2 == 0.0 {
                        Some(PI)
                    } else {
                        Some(angle_of_tau(-2.0 * big_c / a2))
                    }
                } else {
                    first_exit_inside(a2, big_c, c0)
                };
                if let Some(u) = exit {
                    if u < best.angle {
                        let vertex = match end {
                            EdgeEnd::Start => e,
                            EdgeEnd::End => (e + 1) % n,
                        };
                        best = OneStepLimit {
                            angle: u,
                            reason: Some(LimitReason {
                                role,
                                edge: e,
                                end,
                                vertex,
                            }),
                        };
                    }
                }
            }
        }
        best
    }

    /// The one-step limits in both directions (SPEC 9 `limits()`).
    pub fn limits(&self) -> Limits {
        Limits {
            ccw: self.limit(Direction::Ccw),
            cw: self.limit(Direction::Cw),
        }
    }
}
