//! Feasibility of a closed walk (SPEC 6 "Feasibility", the exact form of Theorem 3.7) and
//! its certificate.
//!
//! Along the walk the apex distance of step `k` is an affine isometry of the first one,
//! `rho_k = s_k rho_0 + C_k` (`s_k = +-1`, `C_k` a radical form): the transfer along line
//! `E_{k+1}` is `rho' = sigma rho + c` with `sigma = -1` when the two apexes lie on opposite
//! sides of the landing point's ray (always for convex polygons: `x_k + x_{k+1} = l_k`) and
//! `+1` when on the same side. Every step's conditions are bounds on `rho_k`, hence on
//! `rho_0`: their intersection `J` is an interval with radical ends. One lap maps
//! `rho_0 -> s_m rho_0 + C_m`: a reflection about `x* = C_m / 2` (then an endless run exists
//! iff `x*` lies in `J`) or a translation by `C_m` (then it exists iff `C_m = 0` exactly and
//! `J` is not empty, a one-parameter family).

use super::certificate::{Contact, LapMap, RobustCycle, ScheduleStep, Slack, StepSlack};
use super::quantity::{lambda, Ctx, Form, Prim};
use super::step_graph::{step_set, Bound, NodeData, StepFailure, StepSet};
use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::grip::Direction;
use crate::numeric::Interval;
use crate::polygon::Polygon;
use num_traits::ToPrimitive;

/// The running state of a walk prefix: `rho_t = s rho_0 + c`, and the set `J` of `rho_0`
/// satisfying every step so far, as the lists of its lower and upper bounds (empty lists:
/// unbounded). A bound that the interval filter proves dominated is dropped; bounds it cannot
/// order (typically exact ties: the tracker reaching an edge end is the same event as the next
/// step's fixed finger there) are all kept, so that no exact comparison is spent on them.
#[derive(Debug, Clone)]
pub(crate) struct WalkState {
    pub(crate) s: i8,
    pub(crate) c: Form,
    pub(crate) lows: Vec<Bound>,
    pub(crate) ups: Vec<Bound>,
}

/// Result of constraining a walk state.
pub(crate) enum Adv<T = WalkState> {
    Ok(T),
    Empty,
    Unknown,
}

/// Result of closing a walk.
#[allow(clippy::large_enum_variant)] // one per walk check: boxing would cost more
pub(crate) enum Closure {
    /// Feasible; `rho0x2` is twice the certified start `rho_0`.
    Feasible { lap: LapMap, rho0x2: Form },
    /// Translation lap with `C_m != 0`: every lap drifts.
    Drift,
    /// Reflection lap whose fixed point is outside `J`.
    NoFixedPoint,
    /// An exact sign ran out of budget.
    Unknown,
}

/// `cur <- max(cur, cand)` (`lower`) or `min` (upper), exactly; equal ends merge their open
/// flags (an intersection). False when an exact sign was undecided.
pub(crate) fn insert(ctx: &Ctx, cur: &mut Option<Bound>, cand: Bound, lower: bool) -> bool {
    match cur {
        None => {
            *cur = Some(cand);
            true
        }
        Some(b) => match ctx.cmp(&cand.form, &b.form) {
            Some(0) => {
                b.open |= cand.open;
                true
            }
            Some(s) => {
                if (s > 0) == lower {
                    *cur = Some(cand);
                }
                true
            }
            None => false,
        },
    }
}

/// Adds `cand` to a list of lower (or upper) bounds, dropping what the filter proves
/// dominated (an equal closed bound is dominated by an equal open one).
#[cfg(test)] // the reference the tests compare the in-place code with
fn add_bound(list: &mut Vec<Bound>, cand: Bound, lower: bool) {
    if add_bound_keeps(list, &cand, lower) {
        list.push(cand);
    }
}

/// [`add_bound`] without the push: drops what `cand` dominates and tells whether `cand`
/// itself is to be added (the caller pushes it).
#[cfg(test)] // the reference the tests compare the in-place code with
fn add_bound_keeps(list: &mut Vec<Bound>, cand: &Bound, lower: bool) -> bool {
    let civ = cand.form.iv();
    let mut keep = true;
    list.retain(|b| {
        if !keep {
            return true;
        }
        // d = cand - b, oriented so that d > 0 means cand is the tighter bound
        let d = if lower {
            civ - b.form.iv()
        } else {
            b.form.iv() - civ
        };
        match d.sign() {
            Some(1) => false, // b dominated
            Some(-1) => {
                keep = false; // cand dominated
                true
            }
            sign => {
                if sign == Some(0) || cand.form == b.form {
                    // the same value: keep the open one (an intersection)
                    if b.open || !cand.open {
                        keep = false;
                        true
                    } else {
                        false
                    }
                } else {
                    true // not separated by the filter: keep both
                }
            }
        }
    });
    keep
}

/// [`add_bound_keeps`] on a list and the enclosures of its forms (`ivs[t] =
/// list[t].form.iv()`, kept in step), with `civ = cand.form.iv()`: the same decisions
/// from the same enclosures, without recomputing them.
fn add_bound_keeps_iv(
    list: &mut Vec<Bound>,
    ivs: &mut Vec<Interval>,
    cand: &Bound,
    civ: Interval,
    lower: bool,
) -> bool {
    let mut keep = true;
    let mut w = 0;
    for r in 0..list.len() {
        let mut retain = true;
        if keep {
            let biv = ivs[r];
            let d = if lower { civ - biv } else { biv - civ };
            let b = &list[r];
            match d.sign() {
                Some(1) => retain = false, // b dominated
                Some(-1) => keep = false,  // cand dominated
                sign => {
                    if sign == Some(0) || cand.form == b.form {
                        // the same value: keep the open one (an intersection)
                        if b.open || !cand.open {
                            keep = false;
                        } else {
                            retain = false;
                        }
                    }
                }
            }
        }
        if retain {
            list.swap(w, r);
            ivs.swap(w, r);
            w += 1;
        }
    }
    list.truncate(w);
    ivs.truncate(w);
    keep
}

/// `ctx.cmp(a, b)` with `ai = a.iv()` and `bi = b.iv()` already known (the same filter,
/// then the same exact sign).
#[inline]
fn cmp_iv(ctx: &Ctx, a: &Form, ai: Interval, b: &Form, bi: Interval) -> Option<i8> {
    if let Some(s) = (ai - bi).sign() {
        return Some(s);
    }
    ctx.sign(&a.combine(1, b, -1))
}

/// Is `lo <= up` (strict if either is open)? Exact; `None` when undecided.
fn ordered(ctx: &Ctx, lo: &Bound, up: &Bound, scale_lo: i64, up_form: &Form) -> Option<bool> {
    let l = lo.form.scaled(scale_lo);
    let s = ctx.cmp(up_form, &l)?;
    Some(s > 0 || (s == 0 && !lo.open && !up.open))
}

impl WalkState {
    pub(crate) fn start() -> Self {
        WalkState {
            s: 1,
            c: Form::zero(),
            lows: Vec::new(),
            ups: Vec::new(),
        }
    }

    /// Intersects `J` with the conditions `set` of the current step (bounds on `rho_t`).
    /// (The walk checks use [`WalkState::constrain_in_place`]; this copying form stays for
    /// other callers and as the reference of the tests.)
    #[cfg(test)] // the reference the tests compare the in-place code with
    pub(crate) fn constrain(&self, ctx: &Ctx, set: &StepSet, with_tracker: bool) -> Adv {
        if set.empty {
            return Adv::Empty;
        }
        let mut st = self.clone();
        let s = i64::from(self.s);
        let mut added: Vec<(Bound, bool)> = Vec::new();
        for (bounds, is_lower) in [(&set.lows, true), (&set.ups, false)] {
            for (b, tracker) in bounds {
                if *tracker && !with_tracker {
                    continue;
                }
                // rho_0 = s (rho_t - C)
                let form = b.form.combine(s, &self.c, -s);
                let lower = is_lower == (self.s > 0);
                let cand = Bound { form, open: b.open };
                added.push((cand.clone(), lower));
                add_bound(if lower { &mut st.lows } else { &mut st.ups }, cand, lower);
            }
        }
        // non-empty iff every lower bound is below every upper bound; only pairs involving
        // a new bound can fail
        let mut unknown = false;
        for (b, lower) in &added {
            let (ls, us): (Vec<&Bound>, Vec<&Bound>) = if *lower {
                (vec![b], st.ups.iter().collect())
            } else {
                (st.lows.iter().collect(), vec![b])
            };
            for l in &ls {
                for u in &us {
                    match ordered(ctx, l, u, 1, &u.form) {
                        Some(true) => {}
                        Some(false) => return Adv::Empty,
                        None => unknown = true,
                    }
                }
            }
        }
        if unknown {
            return Adv::Unknown;
        }
        Adv::Ok(st)
    }

    /// [`WalkState::constrain`] in place (`self` is left unspecified unless the answer is
    /// `Ok`): the same bounds, kept and dropped in the same order, and the same comparisons,
    /// without copying the state. `added` is scratch space.
    ///
    /// `ivs` holds the enclosures of the forms of `self.lows` and `self.ups` (kept in step
    /// by this function; empty for the start state).
    fn constrain_in_place(
        &mut self,
        ctx: &Ctx,
        set: &StepSet,
        with_tracker: bool,
        added: &mut Vec<(Bound, Interval, bool)>,
        ivs: &mut [Vec<Interval>; 2],
    ) -> Adv<()> {
        if set.empty {
            return Adv::Empty;
        }
        let s = i64::from(self.s);
        added.clear();
        for (bounds, is_lower) in [(&set.lows, true), (&set.ups, false)] {
            for (b, tracker) in bounds {
                if *tracker && !with_tracker {
                    continue;
                }
                // rho_0 = s (rho_t - C)
                let form = b.form.combine(s, &self.c, -s);
                let lower = is_lower == (self.s > 0);
                let cand = Bound { form, open: b.open };
                let civ = cand.form.iv();
                let (list, liv) = if lower {
                    (&mut self.lows, &mut ivs[0])
                } else {
                    (&mut self.ups, &mut ivs[1])
                };
                if add_bound_keeps_iv(list, liv, &cand, civ, lower) {
                    list.push(cand.clone());
                    liv.push(civ);
                }
                added.push((cand, civ, lower));
            }
        }
        // non-empty iff every lower bound is below every upper bound; only pairs involving
        // a new bound can fail ([`ordered`] with scale 1 is `ctx.cmp(up, lo)`)
        let mut unknown = false;
        for (b, biv, lower) in added.iter() {
            let other = if *lower {
                (&self.ups, &ivs[1])
            } else {
                (&self.lows, &ivs[0])
            };
            for (o, &oiv) in other.0.iter().zip(other.1.iter()) {
                let (l, liv, u, uiv) = if *lower {
                    (b, *biv, o, oiv)
                } else {
                    (o, oiv, b, *biv)
                };
                match cmp_iv(ctx, &u.form, uiv, &l.form, liv) {
                    Some(x) if x > 0 || (x == 0 && !l.open && !u.open) => {}
                    Some(_) => return Adv::Empty,
                    None => unknown = true,
                }
            }
        }
        if unknown {
            return Adv::Unknown;
        }
        Adv::Ok(())
    }

    /// [`WalkState::moved`] in place.
    fn move_in_place(&mut self, sigma: i8, shift: &Form) {
        let k = i64::from(sigma);
        for t in self.c.terms.iter_mut() {
            t.1 *= k;
        }
        self.c.add_form(shift, 1);
        self.s *= sigma;
    }

    /// Moves to the next step through the transfer `rho' = sigma rho + shift` (the walk
    /// checks use [`WalkState::move_in_place`]).
    #[cfg(test)] // the reference the tests compare the in-place code with
    pub(crate) fn moved(&self, sigma: i8, shift: &Form) -> WalkState {
        let mut c = self.c.scaled(i64::from(sigma));
        c.add_form(shift, 1);
        WalkState {
            s: self.s * sigma,
            c,
            lows: self.lows.clone(),
            ups: self.ups.clone(),
        }
    }

    /// The exact `max` of the lower bounds and `min` of the upper bounds (`None` when a
    /// comparison is undecided or a side is unbounded).
    pub(crate) fn ends(&self, ctx: &Ctx) -> Option<(Bound, Bound)> {
        let (mut lo, mut hi) = (None, None);
        for b in &self.lows {
            if !insert(ctx, &mut lo, b.clone(), true) {
                return None;
            }
        }
        for b in &self.ups {
            if !insert(ctx, &mut hi, b.clone(), false) {
                return None;
            }
        }
        Some((lo?, hi?))
    }

    /// The lap condition once the walk is back at its first node (`self` is the state of
    /// the next lap's step 0).
    pub(crate) fn close(&self, ctx: &Ctx) -> Closure {
        if self.lows.is_empty() || self.ups.is_empty() {
            return Closure::NoFixedPoint;
        }
        if self.s < 0 {
            // x* = C / 2 must lie in J: 2 lo <= C <= 2 hi for every bound
            let c_bound = Bound {
                form: self.c.clone(),
                open: false,
            };
            let mut unknown = false;
            for l in &self.lows {
                match ordered(ctx, l, &c_bound, 2, &self.c) {
                    Some(true) => {}
                    Some(false) => return Closure::NoFixedPoint,
                    None => unknown = true,
                }
            }
            for u in &self.ups {
                let u2 = u.form.scaled(2);
                match ordered(ctx, &c_bound, u, 1, &u2) {
                    Some(true) => {}
                    Some(false) => return Closure::NoFixedPoint,
                    None => unknown = true,
                }
            }
            if unknown {
                return Closure::Unknown;
            }
            Closure::Feasible {
                lap: LapMap::Reflection,
                rho0x2: self.c.clone(),
            }
        } else {
            match ctx.sign(&self.c) {
                Some(0) => match self.ends(ctx) {
                    Some((lo, hi)) => Closure::Feasible {
                        lap: LapMap::Identity,
                        rho0x2: lo.form.combine(1, &hi.form, 1),
                    },
                    None => Closure::Unknown,
                },
                Some(_) => Closure::Drift,
                None => Closure::Unknown,
            }
        }
    }
}

/// Why a closed walk is not a robust cycle (SPEC 6 feasibility, checked in this order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WalkFailure {
    /// Fewer than 3 edges.
    TooShort,
    /// An edge index is out of range.
    BadEdge {
        /// Position in the walk.
        step: usize,
    },
    /// `(E_k, E_{k+1})` is not a strict pair.
    NotStrictPair {
        /// The step `k`.
        step: usize,
    },
    /// `E_{k+2} = E_k`: the tracker would sit on a fixed finger's edge (no arc `k != i`).
    Backtrack {
        /// The step `k`.
        step: usize,
    },
    /// Step `k` turns the other way than step 0.
    MixedSense {
        /// The step `k`.
        step: usize,
    },
    /// The inward normals of `E_k, E_{k+1}, E_{k+2}` do not positively span the plane.
    NormalsNotSpanning {
        /// The step `k`.
        step: usize,
    },
    /// The tracker edge is perpendicular to a ray of step `k` and the apex's foot on its
    /// line is off the edge.
    TrackerPerpendicular {
        /// The step `k`.
        step: usize,
    },
    /// Even type (translation lap) with a nonzero alternating sum: every lap drifts by it.
    Drift {
        /// The drift per lap of `rho_0` (f64; Theorem 3.7's `-sum (-1)^i l_i` for convex
        /// polygons).
        per_lap: f64,
    },
    /// The fixed fingers' interval conditions (`x_{k+1} in I_k`, `rho > 0`) admit no
    /// periodic landing (for odd type: `x*` outside the feasible set).
    Intervals,
    /// The interval conditions hold, but the tracker's foot leaves its edge during some step
    /// (the regular pentagon's star cycle).
    Tracker,
    /// An exact sign ran out of its work budget: nothing is claimed.
    Unknown,
}

/// One evaluated step of a walk.
pub(crate) struct StepEval {
    pub(crate) nd: NodeData,
    pub(crate) set: StepSet,
    /// `rho_k = s rho_0 + c`.
    pub(crate) s: i8,
    pub(crate) c: Form,
}

/// A feasible walk and its certificate data.
pub(crate) struct Found {
    pub(crate) cycle: RobustCycle,
}

fn structural(p: &Polygon, edges: &[usize]) -> std::result::Result<Vec<NodeData>, WalkFailure> {
    let m = edges.len();
    if m < 3 {
        return Err(WalkFailure::TooShort);
    }
    if let Some(step) = edges.iter().position(|&e| e >= p.n()) {
        return Err(WalkFailure::BadEdge { step });
    }
    let mut nodes = Vec::with_capacity(m);
    for k in 0..m {
        let (a, b) = (edges[k], edges[(k + 1) % m]);
        if a == b || !crate::wedge::strict_pairable(p, a, b) {
            return Err(WalkFailure::NotStrictPair { step: k });
        }
        nodes.push(NodeData::new(p, a, b));
    }
    for k in 0..m {
        if edges[(k + 2) % m] == edges[k] {
            return Err(WalkFailure::Backtrack { step: k });
        }
        if nodes[k].sense != nodes[0].sense {
            return Err(WalkFailure::MixedSense { step: k });
        }
    }
    Ok(nodes)
}

/// Evaluates the closed walk `edges` (exact). `Ok(steps, closure)` or the failure.
pub(crate) fn evaluate(
    ctx: &Ctx,
    edges: &[usize],
    with_tracker: bool,
) -> std::result::Result<(Vec<StepEval>, WalkState, Closure), WalkFailure> {
    let nodes = structural(ctx.p, edges)?;
    evaluate_nodes(ctx, &nodes, with_tracker)
}

/// [`evaluate`] on the walk's step nodes, already known to be strict pairs of one sense
/// without backtracking (the step graph's nodes along a closed walk of it).
fn evaluate_nodes(
    ctx: &Ctx,
    nodes: &[NodeData],
    with_tracker: bool,
) -> std::result::Result<(Vec<StepEval>, WalkState, Closure), WalkFailure> {
    let m = nodes.len();
    let mut steps = Vec::with_capacity(m);
    let mut st = WalkState::start();
    let mut added = Vec::new();
    let mut ivs = [Vec::new(), Vec::new()];
    for k in 0..m {
        let nd = nodes[k];
        let next = nodes[(k + 1) % m];
        let set = step_set(ctx, &nd, next.j as usize);
        if set.empty {
            return Err(match set.empty_reason {
                Some(StepFailure::TrackerPerpendicular) => {
                    WalkFailure::TrackerPerpendicular { step: k }
                }
                _ => WalkFailure::NormalsNotSpanning { step: k },
            });
        }
        let (s, c) = (st.s, st.c.clone());
        match st.constrain_in_place(ctx, &set, with_tracker, &mut added, &mut ivs) {
            Adv::Ok(()) => {}
            Adv::Empty => {
                return Err(if with_tracker {
                    WalkFailure::Tracker
                } else {
                    WalkFailure::Intervals
                })
            }
            Adv::Unknown => return Err(WalkFailure::Unknown),
        };
        let sigma = nd.sig_j * next.sig_i;
        let shift = super::step_graph::shift_form(ctx, &nd, &next);
        steps.push(StepEval { nd, set, s, c });
        st.move_in_place(sigma, &shift);
    }
    let closure = st.close(ctx);
    Ok((steps, st, closure))
}

/// Full check of a closed walk with the failure classified (intervals first, then the
/// tracker), or the certificate.
pub(crate) fn check(ctx: &Ctx, edges: &[usize]) -> std::result::Result<Found, WalkFailure> {
    // the fixed fingers' conditions alone
    let (_, st, closure) = evaluate(ctx, edges, false)?;
    match closure {
        Closure::Feasible { .. } => {}
        Closure::Drift => {
            return Err(WalkFailure::Drift {
                per_lap: ctx.value(&st.c),
            })
        }
        Closure::NoFixedPoint => return Err(WalkFailure::Intervals),
        Closure::Unknown => return Err(WalkFailure::Unknown),
    }
    let (steps, st, closure) = evaluate(ctx, edges, true)?;
    match closure {
        Closure::Feasible { lap, rho0x2 } => certify(ctx, edges, &steps, &st, lap, &rho0x2),
        Closure::Drift => Err(WalkFailure::Drift {
            per_lap: ctx.value(&st.c),
        }),
        Closure::NoFixedPoint => Err(WalkFailure::Tracker),
        Closure::Unknown => Err(WalkFailure::Unknown),
    }
}

/// The decision of [`check`] for a closed walk of the step graph (its nodes in order):
/// feasible with its certificate, or not. Only the failure's class may differ from
/// [`check`]'s (the fixed fingers' conditions are not evaluated alone first: with the
/// tracker's conditions added the feasible set only shrinks, so the feasibility is the
/// same); `Err(WalkFailure::Unknown)` when an exact sign ran out of budget.
pub(crate) fn check_graph_walk(
    ctx: &Ctx,
    edges: &[usize],
    nodes: &[NodeData],
) -> std::result::Result<Found, WalkFailure> {
    let (steps, st, closure) = evaluate_nodes(ctx, nodes, true)?;
    match closure {
        Closure::Feasible { lap, rho0x2 } => certify(ctx, edges, &steps, &st, lap, &rho0x2),
        Closure::Drift => Err(WalkFailure::Drift { per_lap: f64::NAN }),
        Closure::NoFixedPoint => Err(WalkFailure::Tracker),
        Closure::Unknown => Err(WalkFailure::Unknown),
    }
}

fn lambda_f64(ctx: &Ctx, i: usize, j: usize) -> f64 {
    let p = ctx.p;
    let iv = ctx.lambda_iv(i as u32, j as u32);
    if iv.lo.is_finite() && iv.hi - iv.lo <= 1e-15 * iv.mid().abs().max(1e-300) {
        iv.mid()
    } else {
        lambda::<crate::numeric::unreduced::Unreduced>(p, i, j)
            .reduced()
            .to_f64()
            .unwrap_or(f64::NAN)
    }
}

fn foot(p: &Polygon, g: &Point, e: usize) -> Point {
    let v = p.vertex(e);
    let d = p.edge_vector(e);
    let u = super::quantity::unit(&d);
    let t = (g - v).dot(&u);
    v + u * t
}

/// Builds the certificate of a feasible walk (`rho0x2` = twice the start `rho_0`).
pub(crate) fn certify(
    ctx: &Ctx,
    edges: &[usize],
    steps: &[StepEval],
    last: &WalkState,
    lap: LapMap,
    rho0x2: &Form,
) -> std::result::Result<Found, WalkFailure> {
    let p = ctx.p;
    let m = edges.len();
    // 2 rho_k as forms
    let rho2: Vec<Form> = steps
        .iter()
        .map(|st| rho0x2.combine(i64::from(st.s), &st.c, 2))
        .collect();
    let rho: Vec<f64> = rho2.iter().map(|f| ctx.half_value(f)).collect();
    let mut apexes = Vec::with_capacity(m);
    let mut grip = Vec::with_capacity(m);
    let mut angles = Vec::with_capacity(m);
    for (k, st) in steps.iter().enumerate() {
        let (i, j) = (st.nd.i as usize, st.nd.j as usize);
        let l = lambda_f64(ctx, i, j);
        let v = p.vertex(i);
        let d = p.edge_vector(i);
        apexes.push(Point::new(v.x + l * d.x, v.y + l * d.y));
        // F_k on line E_k at coordinate Pos(i,j) + sig_i rho_k
        let mut coord2 = ctx.form(Prim::Pos(i as u32, j as u32), 2);
        coord2.add_form(&rho2[k], i64::from(st.nd.sig_i));
        let coord = ctx.half_value(&coord2);
        let t = super::quantity::unit(&d);
        grip.push(v + t * coord);
        angles.push(st.nd.theta);
    }
    // margins (doubled forms): f64 values (precise where the enclosure is wide), exactly 0
    // for an exact tie
    let mut min_margin = f64::INFINITY;
    let mut slack_steps = Vec::with_capacity(m);
    let mut margin2 = Form::zero();
    for (k, st) in steps.iter().enumerate() {
        let mut ss = StepSlack {
            fixed_lower: f64::INFINITY,
            fixed_upper: f64::INFINITY,
            tracker_lower: f64::INFINITY,
            tracker_upper: f64::INFINITY,
        };
        for (bounds, lower) in [(&st.set.lows, true), (&st.set.ups, false)] {
            for (b, tracker) in bounds {
                if lower {
                    rho2[k].combine_into(1, &b.form, -2, &mut margin2);
                } else {
                    b.form.combine_into(2, &rho2[k], -1, &mut margin2);
                }
                let iv = margin2.iv();
                let mut v = ctx.half_value_iv(&margin2, iv);
                if iv.sign().is_none() && ctx.sign(&margin2) == Some(0) {
                    v = 0.0;
                }
                let slot = match (lower, *tracker) {
                    (true, false) => &mut ss.fixed_lower,
                    (false, false) => &mut ss.fixed_upper,
                    (true, true) => &mut ss.tracker_lower,
                    (false, true) => &mut ss.tracker_upper,
                };
                // a certified walk has no negative margin: a negative f64 is rounding noise
                let v = v.max(0.0);
                *slot = slot.min(v);
                min_margin = min_margin.min(v);
            }
        }
        slack_steps.push(ss);
    }
    if !min_margin.is_finite() {
        min_margin = 0.0;
    }
    let diameter = ctx.diameter();
    let fingers = if m == 3 { 3 } else { 4 };
    let mut schedule = Vec::with_capacity(m);
    for k in 0..m {
        let e = |r: usize| edges[(k + r) % m];
        let g = grip[k];
        let g_next = grip[(k + 1) % m];
        let f = |r: usize| (k + r) % fingers;
        schedule.push(ScheduleStep {
            step: k,
            fixed: [
                Contact {
                    finger: f(0),
                    edge: e(0),
                    point: g,
                },
                Contact {
                    finger: f(1),
                    edge: e(1),
                    point: foot(p, &g, e(1)),
                },
            ],
            tracker: Contact {
                finger: f(2),
                edge: e(2),
                point: foot(p, &g, e(2)),
            },
            place: Contact {
                finger: f(3),
                edge: e(3),
                point: foot(p, &g_next, e(3)),
            },
            release: f(0),
        });
    }
    let free_range = match lap {
        LapMap::Reflection => None,
        LapMap::Identity => {
            // x_0 = rho_{m-1} = s rho_0 + C over rho_0 in J
            let st = &steps[m - 1];
            match last.ends(ctx) {
                Some((lo, hi)) => {
                    let s = i64::from(st.s);
                    let a = ctx.half_value(&lo.form.combine(2 * s, &st.c, 2));
                    let b = ctx.half_value(&hi.form.combine(2 * s, &st.c, 2));
                    Some((a.min(b), a.max(b)))
                }
                _ => None,
            }
        }
    };
    let direction = if steps[0].nd.sense > 0 {
        Direction::Ccw
    } else {
        Direction::Cw
    };
    let landing: Vec<f64> = (0..m).map(|k| rho[(k + m - 1) % m]).collect();
    let cycle = RobustCycle {
        edges: edges.to_vec(),
        direction,
        apexes,
        rotation_per_lap: angles.iter().sum(),
        step_angles: angles,
        apex_distances: rho,
        landing_distances: landing,
        grip_centres: grip,
        slack: Slack {
            value: if diameter > 0.0 {
                min_margin / diameter
            } else {
                0.0
            },
            min_margin,
            steps: slack_steps,
        },
        schedule,
        fingers,
        lap,
        free_range,
    };
    Ok(Found { cycle })
}

/// The outcome of [`check_walk`].
#[derive(Debug, Clone, PartialEq)]
pub enum WalkCheck {
    /// Feasible: the certificate (edges as given, not rotated).
    Feasible(Box<RobustCycle>),
    /// Not a robust cycle, and why.
    Infeasible(WalkFailure),
}

impl WalkCheck {
    /// Is the walk a robust cycle?
    pub fn is_feasible(&self) -> bool {
        matches!(self, WalkCheck::Feasible(_))
    }
}

/// Decides whether the closed walk `E_0 .. E_{m-1}` (`edges`) is a robust cycle (SPEC 6),
/// exactly, and classifies the failure: structure (strict pairs, one sense, no
/// backtracking), the normals' positive span, the lap condition (drift for a translation
/// lap), the fixed fingers' interval conditions, then the tracker condition.
///
/// # Errors
/// None for a valid polygon; failures of the walk are in [`WalkCheck::Infeasible`].
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, cycle::{check_walk, WalkCheck, WalkFailure}};
/// let t = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
/// let WalkCheck::Feasible(c) = check_walk(&t, &[0, 2, 1]).unwrap() else { panic!() };
/// assert!((c.rotation_per_lap - std::f64::consts::PI).abs() < 1e-12);
/// assert!((c.landing_distances[1] - 2.491020284850828).abs() < 1e-12);
/// assert_eq!(check_walk(&t, &[0, 1]).unwrap(), WalkCheck::Infeasible(WalkFailure::TooShort));
/// ```
pub fn check_walk(p: &Polygon, edges: &[usize]) -> Result<WalkCheck> {
    if edges.len() > 4096 {
        return Err(Error::InvalidInput(format!(
            "a walk of {} edges is too long to check (at most 4096)",
            edges.len()
        )));
    }
    let ctx = Ctx::new(p, crate::numeric::radical::DEFAULT_WORK_BUDGET);
    Ok(match check(&ctx, edges) {
        Ok(found) => WalkCheck::Feasible(Box::new(found.cycle)),
        Err(f) => WalkCheck::Infeasible(f),
    })
}

/// The landing system of Theorem 3.7 for a convex cycle, `x_k + x_{k+1} = l_k`
/// (indices mod m), solved in f64 (SPEC 6; TV6).
#[derive(Debug, Clone, PartialEq)]
pub enum LandingSolution {
    /// Odd `m`: the unique solution `x_j = 1/2 sum_i (-1)^i l_{(j+i) mod m}`.
    Unique(Vec<f64>),
    /// Even `m` with `sum (-1)^i l_i = 0`: the family `base + s (1, -1, 1, ...)`; `base` is
    /// the member with `x_0 = 0`.
    Family {
        /// The solution with `x_0 = 0`.
        base: Vec<f64>,
    },
    /// Even `m` with a nonzero alternating sum: no solution; each lap drifts by
    /// `-alternating_sum`.
    Inconsistent {
        /// `sum (-1)^i l_i`.
        alternating_sum: f64,
    },
}

/// Solves `x_k + x_{k+1} = l_k`, `k = 0..m-1` (indices mod m): Theorem 3.7's system with the
/// `1/2` over the whole sum, for odd and even `m` (the paper covers odd `m` only).
///
/// # Errors
/// [`Error::InvalidInput`] for an empty `l`.
///
/// # Examples
/// ```
/// use fingertrack_core::cycle::{landing_solution, LandingSolution};
/// assert_eq!(landing_solution(&[3.0, 4.0, 5.0]).unwrap(), LandingSolution::Unique(vec![2.0, 1.0, 3.0]));
/// assert_eq!(landing_solution(&[1.0, 2.0, 3.0, 5.0]).unwrap(),
///            LandingSolution::Inconsistent { alternating_sum: -3.0 });
/// ```
pub fn landing_solution(l: &[f64]) -> Result<LandingSolution> {
    let m = l.len();
    if m == 0 {
        return Err(Error::InvalidInput(
            "the landing system needs at least one length".to_string(),
        ));
    }
    let alt = |start: usize| -> f64 {
        (0..m)
            .map(|i| {
                let v = l[(start + i) % m];
                if i % 2 == 0 {
                    v
                } else {
                    -v
                }
            })
            .sum()
    };
    if m % 2 == 1 {
        return Ok(LandingSolution::Unique(
            (0..m).map(|j| 0.5 * alt(j)).collect(),
        ));
    }
    let a = alt(0);
    if a != 0.0 {
        return Ok(LandingSolution::Inconsistent { alternating_sum: a });
    }
    let mut base = vec![0.0; m];
    for k in 0..m - 1 {
        base[k + 1] = l[k] - base[k];
    }
    Ok(LandingSolution::Family { base })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle::step_graph::{build_graph, strict_pairs_of};
    use crate::random::{random_convex_polygon, SplitMix64};

    /// The evaluation of a walk with the copying [`WalkState::constrain`] and
    /// [`WalkState::moved`] (the code before the in-place forms): the reference.
    fn evaluate_reference(
        ctx: &Ctx,
        nodes: &[NodeData],
        with_tracker: bool,
    ) -> std::result::Result<(Vec<(i8, Form)>, WalkState), WalkFailure> {
        let m = nodes.len();
        let mut steps = Vec::new();
        let mut st = WalkState::start();
        for k in 0..m {
            let nd = nodes[k];
            let next = nodes[(k + 1) % m];
            let set = step_set(ctx, &nd, next.j as usize);
            if set.empty {
                return Err(WalkFailure::NormalsNotSpanning { step: k });
            }
            let (s, c) = (st.s, st.c.clone());
            st = match st.constrain(ctx, &set, with_tracker) {
                Adv::Ok(x) => x,
                Adv::Empty => return Err(WalkFailure::Tracker),
                Adv::Unknown => return Err(WalkFailure::Unknown),
            };
            let shift = super::super::step_graph::shift_form(ctx, &nd, &next);
            steps.push((s, c));
            st = st.moved(nd.sig_j * next.sig_i, &shift);
        }
        Ok((steps, st))
    }

    fn same_bounds(a: &[Bound], b: &[Bound]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| x.open == y.open && x.form == y.form)
    }

    /// Random convex polygons, lattice hulls (ties) and their closed walks of length 3 to 6
    /// in the step graph: the in-place evaluation keeps and drops the same bounds (as the
    /// same forms, term for term) and reaches the same outcome as the copying reference.
    #[test]
    fn in_place_walk_states_equal_the_copying_ones() {
        let mut r = SplitMix64::new(17);
        let mut rings: Vec<Vec<[f64; 2]>> = (0..300u64)
            .map(|s| random_convex_polygon(3 + (s % 9) as usize, s).unwrap())
            .collect();
        for _ in 0..300 {
            let pts: Vec<(i64, i64)> = (0..8)
                .map(|_| (r.below(7) as i64, r.below(7) as i64))
                .collect();
            let h = crate::random::lattice_hull(&pts);
            rings.push(h.iter().map(|&(x, y)| [x as f64, y as f64]).collect());
        }
        let (mut walks, mut feasible) = (0usize, 0usize);
        for ring in &rings {
            let Ok(p) = Polygon::new(ring) else { continue };
            let ctx = Ctx::new(&p, crate::numeric::radical::DEFAULT_WORK_BUDGET);
            let Ok(pairs) = strict_pairs_of(&p) else {
                continue;
            };
            let g = build_graph(&ctx, &pairs);
            // closed walks from every node, depth-first, at most 6 steps and 40 walks
            let mut budget = 40;
            for v0 in 0..g.nodes.len() {
                let mut stack: Vec<(usize, Vec<usize>)> = vec![(v0, vec![v0])];
                while let Some((v, path)) = stack.pop() {
                    for (_, arc) in g.out_arcs(v) {
                        let w = arc.to as usize;
                        if w == v0 && path.len() >= 3 && budget > 0 {
                            budget -= 1;
                            let nodes: Vec<NodeData> = path.iter().map(|&x| g.nodes[x]).collect();
                            for tracker in [false, true] {
                                walks += 1;
                                let new = evaluate_nodes(&ctx, &nodes, tracker);
                                let old = evaluate_reference(&ctx, &nodes, tracker);
                                match (new, old) {
                                    (Ok((steps, st, closure)), Ok((rsteps, rst))) => {
                                        feasible += usize::from(matches!(
                                            closure,
                                            Closure::Feasible { .. }
                                        ));
                                        assert_eq!(steps.len(), rsteps.len());
                                        for (a, b) in steps.iter().zip(&rsteps) {
                                            assert!(a.s == b.0 && a.c == b.1);
                                        }
                                        assert!(st.s == rst.s && st.c == rst.c);
                                        assert!(same_bounds(&st.lows, &rst.lows));
                                        assert!(same_bounds(&st.ups, &rst.ups));
                                    }
                                    (Err(a), Err(b)) => {
                                        let class = |f: WalkFailure| match f {
                                            WalkFailure::Unknown => 0,
                                            WalkFailure::Tracker | WalkFailure::Intervals => 1,
                                            _ => 2,
                                        };
                                        assert_eq!(class(a), class(b), "{ring:?}");
                                    }
                                    _ => panic!("outcomes differ on {ring:?} {path:?}"),
                                }
                            }
                        }
                        if path.len() < 6 && w != v0 && !path.contains(&w) {
                            let mut q = path.clone();
                            q.push(w);
                            stack.push((w, q));
                        }
                    }
                }
            }
        }
        assert!(
            walks > 500 && feasible > 20,
            "{walks} walks, {feasible} feasible"
        );
    }
}
