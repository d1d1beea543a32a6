//! The certificate of a robust cycle (SPEC 6 "Certificate").

use crate::geometry::Point;
use crate::grip::Direction;

/// A finger in contact: its number, its edge and its point (polygon frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Finger number, `0..fingers`.
    pub finger: usize,
    /// Edge index (canonical CCW numbering).
    pub edge: usize,
    /// Contact point in the polygon's own frame.
    pub point: Point,
}

/// One step of the finger schedule of a robust cycle.
///
/// Fingers are numbered so that at global step `b` (counted from 0 over all laps) the finger
/// on `E_{b+r}` in role `r` is `(b + r) mod fingers` (`r = 0, 1`: fixed, `r = 2`: tracker,
/// `r = 3`: placed for the next step); the schedule lists the first lap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScheduleStep {
    /// Step index `k` in the lap.
    pub step: usize,
    /// The fixed fingers on `E_k` (at the blocked grip centre `F_k`) and on `E_{k+1}`
    /// (at the foot of `F_k`), at the start of the step.
    pub fixed: [Contact; 2],
    /// The tracker on `E_{k+2}` (at the foot of `F_k`), at the start of the step.
    pub tracker: Contact,
    /// The finger placed on `E_{k+3}` for the next step's tracker (at the foot of
    /// `F_{k+1}`). For `m = 3` it is the finger released, which already sits there.
    pub place: Contact,
    /// The finger released at the end of the step (the one on `E_k`).
    pub release: usize,
}

/// Margins of one step's conditions at the certified start (lengths; `f64::INFINITY` when
/// a condition has no bound on that side). Negative never occurs in a certificate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSlack {
    /// `rho_k - max(a)/cos theta` (or `rho_k` itself where the lower end is the open 0).
    pub fixed_lower: f64,
    /// `min(b) - rho_k`.
    pub fixed_upper: f64,
    /// Distance of `rho_k` from the tracker's lower bound (its foot reaching an end of
    /// `E_{k+2}` during the step).
    pub tracker_lower: f64,
    /// Distance of `rho_k` from the tracker's upper bound.
    pub tracker_upper: f64,
}

/// The slack of a certificate: per condition and as one number.
#[derive(Debug, Clone, PartialEq)]
pub struct Slack {
    /// The smallest margin divided by the polygon's diameter (`Polygon::diameter`); exactly
    /// 0 for an exact tie (still feasible: every end is closed except `rho > 0`).
    pub value: f64,
    /// The smallest margin (a length).
    pub min_margin: f64,
    /// The margins of every step.
    pub steps: Vec<StepSlack>,
}

/// How one lap acts on the landing distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LapMap {
    /// `x -> 2 x* - x` (odd `m` for convex polygons): the certificate starts at `x*`.
    Reflection,
    /// `x -> x` (even `m` with alternating sum 0): a one-parameter family; the certificate
    /// starts at the midpoint of the feasible range.
    Identity,
}

/// A certified robust cycle (SPEC 6): a feasible closed walk `E_0 .. E_{m-1}` of the step
/// graph and everything needed to run it.
///
/// Step `k` has fixed fingers on `E_k`, `E_{k+1}` and the tracker on `E_{k+2}`; the grip
/// centre starts at the blocked position `F_k` on `E_k` and turns about the apex
/// `V_k = line(E_k) ∩ line(E_{k+1})` by `theta_k` until it lands at `F_{k+1}` on `E_{k+1}`.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustCycle {
    /// `E_0 .. E_{m-1}`, rotated so that the smallest edge index comes first.
    pub edges: Vec<usize>,
    /// Sense of the object's rotation (`Ccw`: the cycle runs clockwise along the boundary).
    pub direction: Direction,
    /// `V_k`, `k = 0..m`.
    pub apexes: Vec<Point>,
    /// `theta_k` (positive magnitudes).
    pub step_angles: Vec<f64>,
    /// `rho_k = |V_k F_k|`: the grip centre's apex distance during step `k`.
    pub apex_distances: Vec<f64>,
    /// `x_k = |V_{k-1} F_k|` (TV4: 3.509, 2.491, 2.894).
    pub landing_distances: Vec<f64>,
    /// `F_k`, the blocked grip centre at the start of step `k` (polygon frame).
    pub grip_centres: Vec<Point>,
    /// `sum theta_k` (a positive magnitude; `m pi - 2 pi w` for convex polygons).
    pub rotation_per_lap: f64,
    /// Margins of the conditions.
    pub slack: Slack,
    /// Finger schedule of one lap.
    pub schedule: Vec<ScheduleStep>,
    /// Fingers needed: 3 for `m = 3`, 4 otherwise.
    pub fingers: usize,
    /// The lap map.
    pub lap: LapMap,
    /// For [`LapMap::Identity`]: the feasible range of `x_0` (the free parameter).
    pub free_range: Option<(f64, f64)>,
}

impl RobustCycle {
    /// The cycle length `m`.
    pub fn len(&self) -> usize {
        self.edges.len()
    }

    /// Never true (a cycle has at least 3 steps); for clippy's `len` convention.
    pub fn is_empty(&self) -> bool {
        self.edges.is_empty()
    }

    /// Multiplies every length and point of the certificate by `2^k` (angles, the slack
    /// ratio and the combinatorial fields are scale invariant): the certificate of the
    /// polygon scaled by `2^k`, from the certificate of the polygon itself.
    pub(crate) fn scale_lengths(&mut self, k: i32) {
        let f = |x: f64| crate::analysis::scale_pow2(x, k);
        let fp = |q: &mut Point| {
            q.x = f(q.x);
            q.y = f(q.y);
        };
        self.apexes.iter_mut().for_each(fp);
        self.grip_centres.iter_mut().for_each(fp);
        for x in self
            .apex_distances
            .iter_mut()
            .chain(self.landing_distances.iter_mut())
        {
            *x = f(*x);
        }
        self.slack.min_margin = f(self.slack.min_margin);
        for st in &mut self.slack.steps {
            st.fixed_lower = f(st.fixed_lower);
            st.fixed_upper = f(st.fixed_upper);
            st.tracker_lower = f(st.tracker_lower);
            st.tracker_upper = f(st.tracker_upper);
        }
        for st in &mut self.schedule {
            for c in st.fixed.iter_mut().chain([&mut st.tracker, &mut st.place]) {
                fp(&mut c.point);
            }
        }
        if let Some((a, b)) = self.free_range {
            self.free_range = Some((f(a), f(b)));
        }
    }
}
