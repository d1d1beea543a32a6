//! Robust rotation cycles (SPEC 6; paper Defs 3.5, 3.6, Theorem 3.7 in its exact form).
//!
//! - [`step_graph`]: a node `(i, j)` per ordered strict pair (the grip centre turns about the
//!   apex `V_ij` from `e_i` to `e_j`, sense `sign det(u_i, u_j)`, apex distances in
//!   `I_ij`), an arc `(i, j) -> (j, k)` per compatible same-sense continuation (Def 3.5);
//! - [`check_walk`]: the exact feasibility of a closed walk (landing distances in the
//!   intervals, the tracker on its edge throughout every step, the normals' positive span,
//!   the lap map's fixed point or zero drift), with the failure classified;
//! - [`find_robust_cycles`] / [`find_robust_cycle`] / [`search_cycles`]: every feasible
//!   closed walk up to a length bound, with its [`RobustCycle`] certificate, and the proofs
//!   of non-existence ([`Proof`]) used by [`crate::analysis`].
//!
//! Every decision is exact: lengths are radical forms (see [`crate::numeric::radical`])
//! decided by an interval filter with an exact fallback; when an exact sign exceeds its
//! work budget nothing is claimed.
//!
//! # Examples
//! ```
//! use fingertrack_core::{Polygon, cycle::find_robust_cycle};
//! // TV4 (integer version): the corner-cut triangle rotates on the cycle [0, 4, 2]
//! let h = Polygon::new(&[[12.0, 0.0], [102.0, 0.0], [108.0, 15.0], [48.0, 90.0], [36.0, 90.0], [4.0, 10.0]]).unwrap();
//! let c = find_robust_cycle(&h, 9).unwrap().unwrap();
//! assert_eq!(c.edges, vec![0, 4, 2]);
//! assert!((c.rotation_per_lap - std::f64::consts::PI).abs() < 1e-12);
//! ```

mod certificate;
pub(crate) mod quantity;
mod search;
mod step_graph;
mod walk;

pub use certificate::{Contact, LapMap, RobustCycle, ScheduleStep, Slack, StepSlack};
pub use search::{
    find_robust_cycle, find_robust_cycles, search_cycles, CycleSearch, Proof, SearchOptions,
    SearchStats, ANGLE_PRUNE_MARGIN, DEFAULT_SEARCH_BUDGET, FIXED_POINT_UPDATES_PER_NODE,
    SLACK_ORDER_RESOLUTION,
};
pub use step_graph::{step_graph, StepArc, StepGraph, StepNode};
pub use walk::{check_walk, landing_solution, LandingSolution, WalkCheck, WalkFailure};
