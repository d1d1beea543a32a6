//! The step graph (SPEC 6, Defs 3.5, 3.6): a node per ordered strict pair, an arc per
//! compatible same-sense continuation.
//!
//! Internally every node keeps certified f64 enclosures of its interval ends and apex
//! positions; every decision (sense, compatibility) is exact: interval filter first, then the
//! radical forms of [`super::quantity`].

use super::quantity::{det, det_sign, dot, dot_sgn, dvec, tau, touches_line, vtx, Ctx, Form, Prim};
use crate::error::Result;
use crate::geometry::Point;
use crate::grip::Direction;
use crate::numeric::radical::Field;
use crate::numeric::unreduced::Unreduced;
use crate::numeric::{Interval, Scalar};
use crate::polygon::Polygon;

/// A node of the step graph: the robust step that turns the grip centre about the apex
/// `V_ij` from edge `e_i` to edge `e_j` (fixed fingers on both).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepNode {
    /// `(i, j)`: the grip centre starts on `e_i` and lands on `e_j`.
    pub edges: (usize, usize),
    /// Sense of the object's rotation, `sign det(u_i, u_j)` (`Ccw`: +1).
    pub direction: Direction,
    /// Apex `V_ij = line_i ∩ line_j`.
    pub apex: Point,
    /// Wedge angle `theta_ij` (the rotation of one step), in `(0, pi/2)`.
    pub theta: f64,
    /// `I_ij = [max(a)/cos theta, min(b)]`: apex distances of the grip centre (Prop 3.2).
    pub rho_interval: (f64, f64),
    /// Is the lower end excluded (it is 0: a step needs `rho > 0`)?
    pub rho_lower_open: bool,
}

/// An arc `(i, j) -> (j, k)` of the step graph: step `(i, j)` with the tracker on `e_k`,
/// followed by step `(j, k)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepArc {
    /// Index of the node `(i, j)` in [`StepGraph::nodes`].
    pub from: usize,
    /// Index of the node `(j, k)`.
    pub to: usize,
    /// The tracker's edge `k` during step `(i, j)`.
    pub tracker: usize,
    /// The compatible landing range (Def 3.5): the apex distances from `V_ij` of the points
    /// of `e_j` whose distance from `V_ij` lies in `I_ij` and from `V_jk` in `I_jk`.
    pub landing_range: (f64, f64),
}

/// The step graph of a polygon (SPEC 6), in f64 for output. Nodes are sorted by `edges`,
/// arcs by `(from, to)`.
#[derive(Debug, Clone, PartialEq)]
pub struct StepGraph {
    /// One node per ordered strict pair.
    pub nodes: Vec<StepNode>,
    /// One arc per compatible same-sense continuation `(i, j) -> (j, k)`, `k != i`.
    pub arcs: Vec<StepArc>,
}

/// Internal node: exact signs and certified enclosures.
#[derive(Debug, Clone, Copy)]
pub(crate) struct NodeData {
    pub(crate) i: u32,
    pub(crate) j: u32,
    /// `+1`: the object turns counter-clockwise.
    pub(crate) sense: i8,
    /// `sigma(i; j)`: the ray of `e_i` is `sig_i t_i`.
    pub(crate) sig_i: i8,
    /// `sigma(j; i)`.
    pub(crate) sig_j: i8,
    /// Enclosures of `a_i / cos` (radicand `D_j`) and `a_j / cos`; `None` where `a = 0`.
    pub(crate) lo: [Option<Interval>; 2],
    /// Enclosures of `b_i`, `b_j`.
    pub(crate) hi: [Interval; 2],
    /// Enclosure of `Pos(i, j)` (the apex along line `i`).
    pub(crate) pos_i: Interval,
    /// Enclosure of `Pos(j, i)`.
    pub(crate) pos_j: Interval,
    /// Enclosure of `lambda(i, j)` (the apex is `v_i + lambda d_i`).
    pub(crate) lam_i: Interval,
    /// `theta_ij` (f64).
    pub(crate) theta: f64,
}

impl NodeData {
    pub(crate) fn new(p: &Polygon, i: usize, j: usize) -> Self {
        let mut nd = Self::new_without_theta(p, i, j);
        nd.theta = nd.wedge_theta(p);
        nd
    }

    /// `theta_ij` in f64 (metric; the search's angle pruning and the output).
    pub(crate) fn wedge_theta(&self, p: &Polygon) -> f64 {
        let (i, j) = (self.i as usize, self.j as usize);
        let ui = super::quantity::unit(&p.edge_vector(i)) * f64::from(self.sig_i);
        let uj = super::quantity::unit(&p.edge_vector(j)) * f64::from(self.sig_j);
        // a strict pair has 0 < theta < pi/2 exactly; keep the f64 inside that open range
        // (nearly parallel or nearly right wedges round to its ends)
        crate::geometry::det(&ui, &uj)
            .abs()
            .atan2(ui.dot(&uj))
            .clamp(f64::from_bits(1), std::f64::consts::FRAC_PI_2.next_down())
    }

    /// [`NodeData::new`] with `theta` left NaN (to be filled by [`NodeData::wedge_theta`]
    /// where it is needed: most step graphs are decided before any angle is used).
    pub(crate) fn new_without_theta(p: &Polygon, i: usize, j: usize) -> Self {
        let sgn = det_sign(p, i, j);
        let (sig_i, sig_j) = (-sgn, sgn);
        // the formulas of `quantity::coeff`, with the shared subexpressions computed once
        // (algebraically equal, so still certified enclosures of the same exact values)
        let (vi, di) = (vtx::<Interval>(p, i), dvec::<Interval>(p, i));
        let (vj, dj) = (vtx::<Interval>(p, j), dvec::<Interval>(p, j));
        let dd = det(&di, &dj);
        let dot_ij = dot(&di, &dj);
        let lam_i = det(&(vj.0 - vi.0, vj.1 - vi.1), &dj).div(dd);
        let lam_j = det(&(vi.0 - vj.0, vi.1 - vj.1), &di).div(-dd);
        let (big_i, big_j) = (dot(&di, &di), dot(&dj, &dj));
        let (si, sj) = (big_i.sqrt(), big_j.sqrt());
        let pos_i = lam_i * si;
        let pos_j = lam_j * sj;
        let one = Interval::point(1.0);
        let near = |sig: i8, lam: Interval| if sig > 0 { -lam } else { lam - one };
        let lo_i = (!touches_line(p, i, j)).then(|| near(sig_i, lam_i) * big_i.div(-dot_ij) * sj);
        let lo_j = (!touches_line(p, j, i)).then(|| near(sig_j, lam_j) * big_j.div(-dot_ij) * si);
        let b = |sig: i8, len: Interval, pos: Interval| if sig > 0 { len - pos } else { pos };
        NodeData {
            i: i as u32,
            j: j as u32,
            sense: -sgn,
            sig_i,
            sig_j,
            lo: [lo_i, lo_j],
            hi: [b(sig_i, si, pos_i), b(sig_j, sj, pos_j)],
            pos_i,
            pos_j,
            lam_i,
            theta: f64::NAN,
        }
    }

    /// A lower bound (f64) of the lower end of `I_ij` (0 when it is the open 0).
    pub(crate) fn lo_enc(&self) -> f64 {
        let mut l = 0.0f64;
        for c in self.lo.iter().flatten() {
            l = l.max(c.lo);
        }
        l
    }

    /// An upper bound (f64) of the upper end of `I_ij`.
    pub(crate) fn hi_enc(&self) -> f64 {
        self.hi[0].hi.min(self.hi[1].hi)
    }

    /// Is the lower end the open 0 (both edges touch the apex)?
    pub(crate) fn lo_open(&self) -> bool {
        self.lo[0].is_none() && self.lo[1].is_none()
    }

    /// The candidate lower ends as forms (empty: the open 0).
    pub(crate) fn lo_forms(&self, ctx: &Ctx) -> Vec<Form> {
        let mut v = Vec::with_capacity(2);
        if self.lo[0].is_some() {
            v.push(ctx.form(Prim::LowCos(self.i, self.j), 1));
        }
        if self.lo[1].is_some() {
            v.push(ctx.form(Prim::LowCos(self.j, self.i), 1));
        }
        v
    }

    /// The candidate upper ends `b_i`, `b_j` as forms.
    pub(crate) fn hi_forms(&self, ctx: &Ctx) -> [Form; 2] {
        let b = |x: u32, y: u32, sig: i8| {
            if sig > 0 {
                ctx.form(Prim::Len(x), 1)
                    .combine(1, &ctx.form(Prim::Pos(x, y), 1), -1)
            } else {
                ctx.form(Prim::Pos(x, y), 1)
            }
        };
        [b(self.i, self.j, self.sig_i), b(self.j, self.i, self.sig_j)]
    }

    /// f64 value of the interval (for output): `(lo, hi)` mids of the exact max / min.
    pub(crate) fn rho_interval(&self, ctx: &Ctx) -> (f64, f64) {
        let lo = self
            .lo_forms(ctx)
            .iter()
            .map(|f| ctx.value(f))
            .fold(0.0f64, f64::max);
        let [h0, h1] = self.hi_forms(ctx);
        (lo, ctx.value(&h0).min(ctx.value(&h1)))
    }
}

/// Internal arc: `to` is the node `(j, k)`; `sigma` the slope of the transfer
/// `rho' = sigma rho + c` along line `j`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ArcData {
    pub(crate) to: u32,
    pub(crate) sigma: i8,
}

/// Internal step graph (CSR).
pub(crate) struct Graph {
    pub(crate) nodes: Vec<NodeData>,
    /// Out-arcs of node `v` are `arcs[out[v]..out[v+1]]`.
    pub(crate) out: Vec<u32>,
    pub(crate) arcs: Vec<ArcData>,
    /// Candidate arcs whose compatibility needed the exact path.
    pub(crate) exact_compat: u64,
}

impl Graph {
    /// Computes every node's `theta` ([`NodeData::wedge_theta`]).
    pub(crate) fn fill_thetas(&mut self, p: &Polygon) {
        for nd in &mut self.nodes {
            nd.theta = nd.wedge_theta(p);
        }
    }

    /// Out-arcs of `v` as `(arc index, arc)`.
    pub(crate) fn out_arcs(&self, v: usize) -> impl Iterator<Item = (usize, &ArcData)> {
        let (a, b) = (self.out[v] as usize, self.out[v + 1] as usize);
        (a..b).map(move |k| (k, &self.arcs[k]))
    }
}

/// Transfer constant `c = sigma(j;k) (Pos(j,i) - Pos(j,k))` of the arc `(i,j) -> (j,k)`.
pub(crate) fn shift_iv(a: &NodeData, b: &NodeData) -> Interval {
    let d = a.pos_j - b.pos_i;
    if b.sig_i > 0 {
        d
    } else {
        -d
    }
}

/// The transfer constant as a form.
pub(crate) fn shift_form(ctx: &Ctx, a: &NodeData, b: &NodeData) -> Form {
    let (i, j, k) = (a.i, a.j, b.j);
    let m = i64::from(b.sig_i);
    ctx.form(Prim::Pos(j, i), m)
        .combine(1, &ctx.form(Prim::Pos(j, k), 1), -m)
}

/// A bound with an open flag (`form` is exact; `None` in a list means "no bound").
#[derive(Debug, Clone)]
pub(crate) struct Bound {
    pub(crate) form: Form,
    pub(crate) open: bool,
}

/// All lower and upper bounds, in the apex distance `rho` of node `a`, of the compatible
/// landing set of the arc `a -> b` (exact forms).
pub(crate) fn compat_bounds(ctx: &Ctx, a: &NodeData, b: &NodeData) -> (Vec<Bound>, Vec<Bound>) {
    let mut lows: Vec<Bound> = Vec::new();
    let mut ups: Vec<Bound> = Vec::new();
    let la = a.lo_forms(ctx);
    if la.is_empty() {
        lows.push(Bound {
            form: Form::zero(),
            open: true,
        });
    }
    for f in la {
        lows.push(Bound {
            form: f,
            open: false,
        });
    }
    for f in a.hi_forms(ctx) {
        ups.push(Bound {
            form: f,
            open: false,
        });
    }
    let sigma = i64::from(a.sig_j * b.sig_i);
    let c = shift_form(ctx, a, b);
    // rho' = sigma rho + c  =>  rho = sigma (rho' - c)
    let mut lb = b.lo_forms(ctx);
    let lb_open = lb.is_empty();
    if lb_open {
        lb.push(Form::zero());
    }
    for f in lb {
        let t = f.combine(sigma, &c, -sigma);
        let bd = Bound {
            form: t,
            open: lb_open,
        };
        if sigma > 0 {
            lows.push(bd);
        } else {
            ups.push(bd);
        }
    }
    for f in b.hi_forms(ctx) {
        let t = f.combine(sigma, &c, -sigma);
        let bd = Bound {
            form: t,
            open: false,
        };
        if sigma > 0 {
            ups.push(bd);
        } else {
            lows.push(bd);
        }
    }
    (lows, ups)
}

/// Is the set `{rho : rho >= every lower, rho <= every upper}` non-empty? Exact;
/// `None` when an exact sign ran out of budget.
pub(crate) fn nonempty(ctx: &Ctx, lows: &[Bound], ups: &[Bound]) -> Option<bool> {
    let mut unknown = false;
    for l in lows {
        for u in ups {
            match ctx.cmp(&u.form, &l.form) {
                Some(1) => {}
                Some(0) if !(l.open || u.open) => {}
                Some(_) => return Some(false),
                None => unknown = true,
            }
        }
    }
    if unknown {
        None
    } else {
        Some(true)
    }
}

/// Compatibility of `a -> b` through the interval filter only: `Some(answer)` when every
/// pair of bounds is decided, `None` otherwise.
fn compat_fast(a: &NodeData, b: &NodeData) -> Option<bool> {
    let mut lows: [(Interval, bool); 4] = [(Interval::point(0.0), false); 4];
    let mut ups: [(Interval, bool); 4] = [(Interval::point(0.0), false); 4];
    let (mut nl, mut nu) = (0usize, 0usize);
    let push = |arr: &mut [(Interval, bool); 4], n: &mut usize, v: Interval, open: bool| {
        arr[*n] = (v, open);
        *n += 1;
    };
    if a.lo_open() {
        push(&mut lows, &mut nl, Interval::point(0.0), true);
    }
    for c in a.lo.iter().flatten() {
        push(&mut lows, &mut nl, *c, false);
    }
    for c in a.hi {
        push(&mut ups, &mut nu, c, false);
    }
    let sigma = a.sig_j * b.sig_i;
    let c = shift_iv(a, b);
    let tr = |v: Interval| {
        if sigma > 0 {
            v - c
        } else {
            c - v
        }
    };
    let b_open = b.lo_open();
    let lb: [Option<Interval>; 2] = if b_open {
        [Some(Interval::point(0.0)), None]
    } else {
        b.lo
    };
    for v in lb.iter().flatten() {
        if sigma > 0 {
            push(&mut lows, &mut nl, tr(*v), b_open);
        } else {
            push(&mut ups, &mut nu, tr(*v), b_open);
        }
    }
    for v in b.hi {
        if sigma > 0 {
            push(&mut ups, &mut nu, tr(v), false);
        } else {
            push(&mut lows, &mut nl, tr(v), false);
        }
    }
    let mut undecided = false;
    for &(l, lo_open) in &lows[..nl] {
        for &(u, up_open) in &ups[..nu] {
            match (u - l).sign() {
                Some(1) => {}
                Some(0) if !(lo_open || up_open) => {}
                Some(_) => return Some(false),
                None => undecided = true,
            }
        }
    }
    if undecided {
        None
    } else {
        Some(true)
    }
}

/// Is the arc `a -> b` compatible (Def 3.5)? Exact; an undecided exact sign keeps the arc
/// (an over-approximation, sound for every later proof).
pub(crate) fn compatible(ctx: &Ctx, a: &NodeData, b: &NodeData, exact_count: &mut u64) -> bool {
    if let Some(ans) = compat_fast(a, b) {
        return ans;
    }
    *exact_count += 1;
    let (lows, ups) = compat_bounds(ctx, a, b);
    nonempty(ctx, &lows, &ups).unwrap_or(true)
}

/// The strict pairs `(i, j)`, `i < j`, of the polygon (exact; [`crate::pairing::strict_pairs`]).
pub(crate) fn strict_pairs_of(p: &Polygon) -> Result<Vec<(usize, usize)>> {
    crate::pairing::strict_pairs(p)
}

/// Builds the internal step graph from the strict pairs.
pub(crate) fn build_graph(ctx: &Ctx, pairs: &[(usize, usize)]) -> Graph {
    let mut g = build_graph_ordered(ctx, &ordered_pairs(pairs));
    g.fill_thetas(ctx.p);
    g
}

/// [`build_graph`] from the ordered pairs ([`ordered_pairs`] of the strict pairs), with the
/// nodes' `theta` not yet computed (NaN: call [`Graph::fill_thetas`] before using them).
pub(crate) fn build_graph_ordered(ctx: &Ctx, ordered: &[(u32, u32)]) -> Graph {
    let p = ctx.p;
    let nodes: Vec<NodeData> = ordered
        .iter()
        .map(|&(i, j)| NodeData::new_without_theta(p, i as usize, j as usize))
        .collect();
    // arcs: per middle edge j, sweep the landing intervals (in-nodes (i, j)) against the
    // start intervals (out-nodes (j, k)) along line j, per sense; exact check of candidates
    // arcs as (from, arc), sorted into CSR at the end (one buffer, not one per node)
    let mut arc_list: Vec<(u32, ArcData)> = Vec::new();
    let mut exact_compat = 0u64;
    let mut events: Vec<(f64, u8, u32)> = Vec::new();
    let mut act_in: Vec<u32> = Vec::new();
    let mut act_out: Vec<u32> = Vec::new();
    let mut o1 = 0usize;
    while o1 < nodes.len() {
        // the out-nodes (j, k) of one edge j: a run of the sorted list
        let o0 = o1;
        let j = nodes[o0].i as usize;
        while o1 < nodes.len() && nodes[o1].i as usize == j {
            o1 += 1;
        }
        for sense in [-1i8, 1] {
            events.clear();
            for (b, nb) in nodes.iter().enumerate().take(o1).skip(o0) {
                if nb.sense == sense {
                    // out-node (j, k): coordinate Pos(j,k) + sig_i rho'
                    let (lo, hi) = coord_range(nb.pos_i, nb.sig_i, nb.lo_enc(), nb.hi_enc());
                    events.push((lo, 0, b as u32 * 2 + 1));
                    events.push((hi, 1, b as u32 * 2 + 1));
                }
                // in-node (k, j): its landing on line j is Pos(j,k) + sig_j rho
                let k = nb.j as usize;
                let Some(a) = find_node(ordered, k, j) else {
                    continue;
                };
                let na = &nodes[a];
                if na.sense == sense {
                    let (lo, hi) = coord_range(na.pos_j, na.sig_j, na.lo_enc(), na.hi_enc());
                    events.push((lo, 0, a as u32 * 2));
                    events.push((hi, 1, a as u32 * 2));
                }
            }
            // starts before ends at equal coordinates (closed intervals); NaN sorts last
            events.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
            act_in.clear();
            act_out.clear();
            for &(_, kind, tag) in &events {
                let id = tag / 2;
                let is_out = tag % 2 == 1;
                if kind == 0 {
                    if is_out {
                        for &a in &act_in {
                            try_arc(ctx, &nodes, a, id, &mut arc_list, &mut exact_compat);
                        }
                        act_out.push(id);
                    } else {
                        for &b in &act_out {
                            try_arc(ctx, &nodes, id, b, &mut arc_list, &mut exact_compat);
                        }
                        act_in.push(id);
                    }
                } else {
                    let list = if is_out { &mut act_out } else { &mut act_in };
                    if let Some(pos) = list.iter().position(|&x| x == id) {
                        list.swap_remove(pos);
                    }
                }
            }
        }
    }
    arc_list.sort_unstable_by_key(|&(from, a)| (from, a.to));
    let mut out = vec![0u32; nodes.len() + 1];
    for &(from, _) in &arc_list {
        out[from as usize + 1] += 1;
    }
    for v in 0..nodes.len() {
        out[v + 1] += out[v];
    }
    let arcs: Vec<ArcData> = arc_list.into_iter().map(|(_, a)| a).collect();
    Graph {
        nodes,
        out,
        arcs,
        exact_compat,
    }
}

/// The ordered pairs `(i, j)` and `(j, i)` of the unordered pairs, sorted.
pub(crate) fn ordered_pairs(pairs: &[(usize, usize)]) -> Vec<(u32, u32)> {
    if let Some(v) = ordered_pairs_small(pairs) {
        return v;
    }
    let mut ordered: Vec<(u32, u32)> = Vec::with_capacity(2 * pairs.len());
    for &(i, j) in pairs {
        ordered.push((i as u32, j as u32));
        ordered.push((j as u32, i as u32));
    }
    ordered.sort_unstable();
    ordered.dedup();
    ordered
}

/// Largest edge index + 1 of [`ordered_pairs_small`].
const SMALL_EDGES: usize = 64;

/// [`ordered_pairs`] without sorting, for strictly increasing pairs `i < j` of edges below
/// [`SMALL_EDGES`] (the output of [`crate::pairing::strict_pairs`]); `None` otherwise. A
/// counting sort by the first edge, stable in the input order: bucket `x` receives the
/// reversed `(x, i)` of the pairs `(i, x)`, `i < x`, in increasing `i`, all before the
/// `(x, j)` of the pairs `(x, j)`, `x < j`, in increasing `j` (lexicographic input order),
/// so every bucket is sorted and the result equals the sorted list.
fn ordered_pairs_small(pairs: &[(usize, usize)]) -> Option<Vec<(u32, u32)>> {
    let mut out = vec![(0u32, 0u32); 2 * pairs.len()];
    ordered_pairs_into(pairs, &mut out).then_some(out)
}

/// [`ordered_pairs_small`] into `out[..2 * pairs.len()]` (`out` at least that long); false
/// (and `out` unspecified) when the input does not qualify.
pub(crate) fn ordered_pairs_into(pairs: &[(usize, usize)], out: &mut [(u32, u32)]) -> bool {
    if out.len() < 2 * pairs.len() {
        return false;
    }
    let mut count = [0u32; SMALL_EDGES + 1];
    let mut prev: Option<(usize, usize)> = None;
    let mut top = 0usize; // largest edge + 1
    for &(i, j) in pairs {
        if !(i < j && j < SMALL_EDGES) || prev.is_some_and(|q| q >= (i, j)) {
            return false;
        }
        prev = Some((i, j));
        count[i + 1] += 1;
        count[j + 1] += 1;
        top = top.max(j + 1);
    }
    for e in 0..top {
        count[e + 1] += count[e];
    }
    for &(i, j) in pairs {
        out[count[i] as usize] = (i as u32, j as u32);
        count[i] += 1;
        out[count[j] as usize] = (j as u32, i as u32);
        count[j] += 1;
    }
    true
}

/// Index of `(i, j)` in the sorted list.
fn find_node(ordered: &[(u32, u32)], i: usize, j: usize) -> Option<usize> {
    ordered.binary_search(&(i as u32, j as u32)).ok()
}

/// The same-sense continuation graph of the pairs, without compatibility: node `(i, j)`
/// (sorted as [`ordered_pairs`]) -> `(j, k)`, `k != i`, equal senses (exact). It contains the
/// step graph, so if it has no closed walk neither has the step graph. Returns the CSR offsets
/// and targets.
pub(crate) fn continuation_graph(p: &Polygon, ordered: &[(u32, u32)]) -> (Vec<u32>, Vec<u32>) {
    let sense: Vec<i8> = ordered
        .iter()
        .map(|&(i, j)| -det_sign(p, i as usize, j as usize))
        .collect();
    let mut out = Vec::with_capacity(ordered.len() + 1);
    let mut to = Vec::new();
    out.push(0u32);
    for (a, &(i, j)) in ordered.iter().enumerate() {
        let start = ordered.partition_point(|&(x, _)| x < j);
        for (b, &(x, k)) in ordered.iter().enumerate().skip(start) {
            if x != j {
                break;
            }
            if k != i && sense[b] == sense[a] {
                to.push(b as u32);
            }
        }
        out.push(to.len() as u32);
    }
    (out, to)
}

/// Outer f64 range of the coordinates `pos + sig rho`, `rho in [lo, hi]`.
fn coord_range(pos: Interval, sig: i8, lo: f64, hi: f64) -> (f64, f64) {
    let (a, b) = if sig > 0 {
        (
            (pos + Interval::point(lo)).lo,
            (pos + Interval::point(hi)).hi,
        )
    } else {
        (
            (pos - Interval::point(hi)).lo,
            (pos - Interval::point(lo)).hi,
        )
    };
    // an undecided (NaN) end covers everything: never lose a candidate
    (
        if a.is_nan() { f64::NEG_INFINITY } else { a },
        if b.is_nan() { f64::INFINITY } else { b },
    )
}

fn try_arc(
    ctx: &Ctx,
    nodes: &[NodeData],
    a: u32,
    b: u32,
    list: &mut Vec<(u32, ArcData)>,
    exact: &mut u64,
) {
    let (na, nb) = (&nodes[a as usize], &nodes[b as usize]);
    if nb.j == na.i || nb.sense != na.sense {
        return;
    }
    if compatible(ctx, na, nb, exact) {
        list.push((
            a,
            ArcData {
                to: b,
                sigma: na.sig_j * nb.sig_i,
            },
        ));
    }
}

/// The step graph of `p` (SPEC 6): nodes `(i, j)` for each ordered strict pair, arcs
/// `(i, j) -> (j, k)` for `k != i`, the same sense and compatible intervals (Def 3.5).
/// Every decision is exact; the numbers are f64.
///
/// # Errors
/// None for a valid polygon (the `Result` is kept for the pairing stage).
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, cycle::step_graph, grip::Direction};
/// // an acute triangle: 6 nodes (3 pairs, 2 orders), each continued by one arc
/// let t = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
/// let g = step_graph(&t).unwrap();
/// assert_eq!((g.nodes.len(), g.arcs.len()), (6, 6));
/// let n02 = g.nodes.iter().find(|n| n.edges == (0, 2)).unwrap();
/// assert_eq!(n02.direction, Direction::Ccw);
/// assert!(n02.rho_lower_open && (n02.rho_interval.1 - 5.385164807134504).abs() < 1e-12);
/// ```
pub fn step_graph(p: &Polygon) -> Result<StepGraph> {
    // far from scale 1: the exactly rescaled copy (the same graph; accurate metrics)
    if let Some((q, k)) = crate::analysis::rescaled(p) {
        let mut g = step_graph_scaled(&q)?;
        let f = |x: f64| crate::analysis::scale_pow2(x, -k);
        for nd in &mut g.nodes {
            nd.apex = Point::new(f(nd.apex.x), f(nd.apex.y));
            nd.rho_interval = (f(nd.rho_interval.0), f(nd.rho_interval.1));
        }
        for a in &mut g.arcs {
            a.landing_range = (f(a.landing_range.0), f(a.landing_range.1));
        }
        return Ok(g);
    }
    step_graph_scaled(p)
}

fn step_graph_scaled(p: &Polygon) -> Result<StepGraph> {
    let ctx = Ctx::new(p, crate::numeric::radical::DEFAULT_WORK_BUDGET);
    let pairs = strict_pairs_of(p)?;
    let g = build_graph(&ctx, &pairs);
    Ok(public_graph(&ctx, &g))
}

/// Converts the internal graph to the f64 output.
pub(crate) fn public_graph(ctx: &Ctx, g: &Graph) -> StepGraph {
    let p = ctx.p;
    let nodes: Vec<StepNode> = g
        .nodes
        .iter()
        .map(|nd| {
            let (i, j) = (nd.i as usize, nd.j as usize);
            let apex = crate::wedge::wedge_geometry(p, i, j)
                .map(|w| w.apex)
                .unwrap_or_else(|| Point::new(f64::NAN, f64::NAN));
            StepNode {
                edges: (i, j),
                direction: if nd.sense > 0 {
                    Direction::Ccw
                } else {
                    Direction::Cw
                },
                apex,
                theta: nd.theta,
                rho_interval: nd.rho_interval(ctx),
                rho_lower_open: nd.lo_open(),
            }
        })
        .collect();
    let mut arcs = Vec::with_capacity(g.arcs.len());
    for v in 0..g.nodes.len() {
        for (_, arc) in g.out_arcs(v) {
            let (a, b) = (&g.nodes[v], &g.nodes[arc.to as usize]);
            let (lows, ups) = compat_bounds(ctx, a, b);
            let lo = lows
                .iter()
                .map(|l| ctx.value(&l.form))
                .fold(f64::NEG_INFINITY, f64::max);
            let hi = ups
                .iter()
                .map(|u| ctx.value(&u.form))
                .fold(f64::INFINITY, f64::min);
            arcs.push(StepArc {
                from: v,
                to: arc.to as usize,
                tracker: b.j as usize,
                landing_range: (lo, hi),
            });
        }
    }
    StepGraph { nodes, arcs }
}

/// The exact step conditions of step `(i, j)` with the tracker on `e_k`, in `rho`.
#[derive(Debug, Clone)]
pub(crate) struct StepSet {
    /// Lower bounds: `(bound, is_tracker)`; the open 0 appears as an open zero form.
    pub(crate) lows: Vec<(Bound, bool)>,
    /// Upper bounds: `(bound, is_tracker)`.
    pub(crate) ups: Vec<(Bound, bool)>,
    /// Proven empty by a sign condition (normals, an edge-parallel direction off the edge).
    pub(crate) empty: bool,
    /// The reason when `empty`.
    pub(crate) empty_reason: Option<StepFailure>,
}

/// Why a step's condition set is empty independently of `rho`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StepFailure {
    /// The inward normals of the three edges do not positively span the plane.
    Normals,
    /// The tracker edge is perpendicular to a ray and the apex's foot is off it.
    TrackerPerpendicular,
}

/// The exact signs of step `nd` with the tracker on `e_k`: the normals' span and, for each
/// direction of the arc of `w` from `u_i` to `u_j` that must be checked, the sign of
/// `w . d_k` (`w` codes of [`Prim::Track`]). `None` when the normals do not span.
fn tracker_dirs(p: &Polygon, nd: &NodeData, k: usize) -> Option<([(u8, i8); 4], usize)> {
    let (i, j) = (nd.i as usize, nd.j as usize);
    let s = nd.sense;
    let det_ij = -s;
    let det_ik = det_sign(p, i, k);
    let det_jk = det_sign(p, j, k);
    // normals positively span: det(d_i,d_j), det(d_j,d_k), det(d_k,d_i) one strict sign
    if det_ij == 0 || det_jk != det_ij || -det_ik != det_ij {
        return None;
    }
    let mut v = [(0u8, 0i8); 4];
    let mut n = 0;
    v[n] = (0, nd.sig_i * dot_sgn(p, i, k));
    n += 1;
    v[n] = (1, nd.sig_j * dot_sgn(p, j, k));
    n += 1;
    // +t_k strictly inside the arc: det(u_i, t_k) and det(t_k, u_j) have the arc's sense
    let a = nd.sig_i * det_ik;
    let b = -nd.sig_j * det_jk;
    if a == s && b == s {
        v[n] = (2, 1);
        n += 1;
    }
    if a == -s && b == -s {
        v[n] = (3, -1);
        n += 1;
    }
    Some((v, n))
}

/// `0 <= tau <= 1` exactly (the foot of the apex on the tracker's line is on the edge).
fn tau_on_edge(ctx: &Ctx, i: usize, j: usize, k: usize) -> bool {
    let p = ctx.p;
    let t = tau::<Interval>(p, i, j, k);
    let s0 = ctx.rational_sign(t, || tau::<Unreduced>(p, i, j, k).reduced());
    let s1 = ctx.rational_sign(Interval::point(1.0) - t, || {
        (Unreduced::from_i64(1) - tau::<Unreduced>(p, i, j, k)).reduced()
    });
    s0 >= 0 && s1 >= 0
}

/// The exact condition set of step `nd` with the tracker on `e_k` (SPEC 6 feasibility:
/// the interval `I_ij` with `rho > 0`, the tracker's foot on its closed edge for every
/// direction of the step, the normals' positive span).
pub(crate) fn step_set(ctx: &Ctx, nd: &NodeData, k: usize) -> StepSet {
    let p = ctx.p;
    let (i, j) = (nd.i as usize, nd.j as usize);
    let mut set = StepSet {
        lows: Vec::new(),
        ups: Vec::new(),
        empty: false,
        empty_reason: None,
    };
    let Some((dirs, nd_count)) = tracker_dirs(p, nd, k) else {
        set.empty = true;
        set.empty_reason = Some(StepFailure::Normals);
        return set;
    };
    let lf = nd.lo_forms(ctx);
    if lf.is_empty() {
        set.lows.push((
            Bound {
                form: Form::zero(),
                open: true,
            },
            false,
        ));
    }
    for f in lf {
        set.lows.push((
            Bound {
                form: f,
                open: false,
            },
            false,
        ));
    }
    for f in nd.hi_forms(ctx) {
        set.ups.push((
            Bound {
                form: f,
                open: false,
            },
            false,
        ));
    }
    for &(w, m) in &dirs[..nd_count] {
        if m == 0 {
            if !tau_on_edge(ctx, i, j, k) {
                set.empty = true;
                set.empty_reason = Some(StepFailure::TrackerPerpendicular);
                return set;
            }
            continue;
        }
        for b in [0u8, 1] {
            let prim = Prim::Track {
                i: nd.i,
                j: nd.j,
                k: k as u32,
                w,
                b,
            };
            let f = ctx.form(prim, 1);
            let lower = (m > 0) == (b == 0);
            if lower {
                if f.iv().hi <= 0.0 {
                    continue; // vacuous: rho > 0 anyway
                }
                set.lows.push((
                    Bound {
                        form: f,
                        open: false,
                    },
                    true,
                ));
            } else {
                set.ups.push((
                    Bound {
                        form: f,
                        open: false,
                    },
                    true,
                ));
            }
        }
    }
    set
}

/// Outer f64 enclosure `(lo, hi)` of a step's condition set (`None`: empty by a sign
/// condition). Cheap: no exact comparisons of lengths.
pub(crate) fn step_set_enc(ctx: &Ctx, nd: &NodeData, k: usize) -> Option<(f64, f64)> {
    let p = ctx.p;
    let (i, j) = (nd.i as usize, nd.j as usize);
    let (dirs, count) = tracker_dirs(p, nd, k)?;
    let mut lo = nd.lo_enc();
    let mut hi = nd.hi_enc();
    // the Track formulas of `quantity::coeff` with shared subexpressions
    let (vi, di) = (vtx::<Interval>(p, i), dvec::<Interval>(p, i));
    let (vk, dk) = (vtx::<Interval>(p, k), dvec::<Interval>(p, k));
    let big_k = dot(&dk, &dk);
    let w = (vi.0 + nd.lam_i * di.0 - vk.0, vi.1 + nd.lam_i * di.1 - vk.1);
    let t = dot(&w, &dk).div(big_k);
    for &(wd, m) in &dirs[..count] {
        if m == 0 {
            if !tau_on_edge(ctx, i, j, k) {
                return None;
            }
            continue;
        }
        // rho = (b - tau) * factor
        let factor = match wd {
            0 | 1 => {
                let (x, sig) = if wd == 0 {
                    (i, nd.sig_i)
                } else {
                    (j, nd.sig_j)
                };
                let dx = dvec::<Interval>(p, x);
                let mu = dot(&dx, &dk) * Interval::point(f64::from(sig));
                big_k.div(mu) * dot(&dx, &dx).sqrt()
            }
            2 => big_k.sqrt(),
            _ => -big_k.sqrt(),
        };
        for b in [0u8, 1] {
            let v = (Interval::point(f64::from(b)) - t) * factor;
            if (m > 0) == (b == 0) {
                if !v.lo.is_nan() {
                    lo = lo.max(v.lo);
                }
            } else if !v.hi.is_nan() {
                hi = hi.min(v.hi);
            }
        }
    }
    Some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle::quantity::{coeff, sq_len};
    use crate::numeric::radical::RadicalSum;
    use crate::numeric::rational_from_f64;
    use crate::numeric::Rational;

    /// The counting-sort path of `ordered_pairs` equals sorting and deduplicating, on
    /// random sets of pairs; unsorted, repeated or large inputs take the sorting path.
    #[test]
    fn ordered_pairs_without_sorting_equals_sorted() {
        let mut r = crate::random::SplitMix64::new(5);
        let sorted = |pairs: &[(usize, usize)]| {
            let mut o: Vec<(u32, u32)> = pairs
                .iter()
                .flat_map(|&(i, j)| [(i as u32, j as u32), (j as u32, i as u32)])
                .collect();
            o.sort_unstable();
            o.dedup();
            o
        };
        let mut fast = 0;
        for _ in 0..3000 {
            let n = 3 + r.below(70) as usize;
            let k = r.below(40) as usize;
            let mut pairs: Vec<(usize, usize)> = (0..k)
                .map(|_| {
                    let i = r.below(n as u64) as usize;
                    let j = r.below(n as u64) as usize;
                    (i.min(j), i.max(j))
                })
                .filter(|&(i, j)| i < j)
                .collect();
            if r.below(4) != 0 {
                pairs.sort_unstable();
                pairs.dedup();
            }
            fast += usize::from(ordered_pairs_small(&pairs).is_some());
            assert_eq!(ordered_pairs(&pairs), sorted(&pairs), "{pairs:?}");
        }
        assert!(fast > 1000, "{fast}");
    }

    /// Is the exact value `q sqrt(D_e)` inside the f64 enclosure `iv` (decided exactly)?
    fn contains(p: &Polygon, iv: Interval, q: Rational, e: usize) -> bool {
        let r = sq_len::<Rational>(p, e);
        let side = |end: f64, sign: i64| {
            let mut s = RadicalSum::new();
            s.push(q.clone() * Rational::from_i64(sign), r.clone())
                .unwrap();
            s.push_rational(-rational_from_f64(end) * Rational::from_i64(sign));
            s.sign()
        };
        side(iv.lo, 1).is_some_and(|x| x >= 0) && side(iv.hi, -1).is_some_and(|x| x >= 0)
    }

    #[test]
    fn fast_enclosures_contain_the_exact_values() {
        let mut seed = 3u64;
        let mut next = |m: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) % m
        };
        let mut checked = 0;
        while checked < 300 {
            let n = 3 + next(6) as usize;
            let v: Vec<[f64; 2]> = (0..n)
                .map(|_| {
                    [
                        next(2001) as f64 * 0.37 - 300.0,
                        next(2001) as f64 * 0.11 - 90.0,
                    ]
                })
                .collect();
            let Ok(p) = Polygon::new(&v) else { continue };
            for (i, j) in strict_pairs_of(&p).unwrap() {
                for (a, b) in [(i, j), (j, i)] {
                    let nd = NodeData::new(&p, a, b);
                    let (au, bu) = (a as u32, b as u32);
                    assert!(contains(&p, nd.pos_i, coeff(&p, Prim::Pos(au, bu)), a));
                    assert!(contains(&p, nd.pos_j, coeff(&p, Prim::Pos(bu, au)), b));
                    if let Some(iv) = nd.lo[0] {
                        assert!(contains(&p, iv, coeff(&p, Prim::LowCos(au, bu)), b));
                    }
                    if let Some(iv) = nd.lo[1] {
                        assert!(contains(&p, iv, coeff(&p, Prim::LowCos(bu, au)), a));
                    }
                    let lam = crate::cycle::quantity::lambda::<Rational>(&p, a, b);
                    assert!(
                        rational_from_f64(nd.lam_i.lo) <= lam
                            && lam <= rational_from_f64(nd.lam_i.hi)
                    );
                    // tracker bounds of every continuation
                    let ctx = Ctx::new(&p, crate::numeric::radical::DEFAULT_WORK_BUDGET);
                    for k in 0..p.n() {
                        if k == a || k == b {
                            continue;
                        }
                        let set = step_set(&ctx, &nd, k);
                        let enc = step_set_enc(&ctx, &nd, k);
                        assert_eq!(set.empty, enc.is_none());
                        let Some((lo, hi)) = enc else { continue };
                        // the outer enclosure: at most the largest exact lower bound, at
                        // least the smallest exact upper bound
                        let max_low = set
                            .lows
                            .iter()
                            .map(|(bd, _)| {
                                crate::cycle::quantity::precise_value(&ctx.radical_sum(&bd.form))
                            })
                            .fold(0.0f64, f64::max);
                        let min_up = set
                            .ups
                            .iter()
                            .map(|(bd, _)| {
                                crate::cycle::quantity::precise_value(&ctx.radical_sum(&bd.form))
                            })
                            .fold(f64::INFINITY, f64::min);
                        assert!(
                            lo <= max_low + 1e-12 * (1.0 + max_low.abs()),
                            "{lo} {max_low}"
                        );
                        assert!(hi >= min_up - 1e-12 * (1.0 + min_up.abs()), "{hi} {min_up}");
                    }
                }
            }
            checked += 1;
        }
    }
}
