//! Search for robust cycles and the proofs that there are none (SPEC 6).
//!
//! Pipeline (a polygon that is not [`Polygon::is_well_scaled`] runs on its exactly rescaled
//! copy, [`crate::analysis::rescaled`], and its certificates' lengths are scaled back):
//! 1. strict pairs; none: no step at all;
//! 2. the same-sense continuation graph (signs only: `(i, j) -> (j, k)`, `k != i`, equal
//!    senses; built while its size stays linear): it contains the step graph, so no closed
//!    walk there is already the proof, before any length is computed (polygons of up to 64
//!    edges: on the digraph of the edges with one arc per strict pair, oriented by its
//!    sense, which is acyclic exactly when the continuations are, as `u64` successor masks
//!    without allocation, acyclicity by peeling sinks; the common case of small polygons);
//! 3. the step graph (exact compatibility, a per-edge sweep of the landing intervals);
//! 4. Tarjan's strongly connected components: an endless run eventually stays inside one
//!    cyclic component, using its internal arcs only; no cyclic component: no cycle;
//! 5. the greatest fixed point of the feasibility map on (node, apex distance) states,
//!    `Z_v <- hull( union over arcs v->w of S_arc ∩ Z_v ∩ f_arc^{-1}(Z_w) )`, computed with
//!    outward-rounded f64 interval ends: every `Z_v` is at all times a certified
//!    over-approximation of the set of states from which an endless run starts, so an empty
//!    result is a proof, and the surviving states bound the search;
//! 6. a depth-first search over closed walks of the surviving graph, propagating an outer
//!    (certified f64) enclosure of the feasible start set `J` and pruning when it is empty,
//!    when the states leave the fixed point, or when the step angles cannot add up to `pi`
//!    (every closed walk turns by at least `pi` per lap); convex polygons skip closing at
//!    lengths 4 and 5 (impossible for them). A walk that may close is decided exactly
//!    (radical forms, [`super::check_walk`]'s conditions) and certified;
//! 7. if no cycle was found, the fixed point again on the residual with exact radical ends
//!    (every comparison exact, abandoned on an undecided sign or its bounds): empty is a
//!    proof even where the f64 ends could not separate an exact tie.

use super::certificate::RobustCycle;
use super::quantity::Ctx;
use super::step_graph::Bound;
use super::step_graph::{
    build_graph_ordered, continuation_graph, ordered_pairs, ordered_pairs_into, shift_form,
    shift_iv, step_set, strict_pairs_of, Graph,
};
use super::walk::{check_graph_walk, insert, Found};
use crate::error::{Error, Result};
use crate::numeric::Interval;
use crate::polygon::Polygon;
use std::collections::HashMap;

/// Default bound on the search's expansions (arcs followed by the depth-first search) when
/// no budget is given.
pub const DEFAULT_SEARCH_BUDGET: u64 = 2_000_000;

/// Relative safety margin of the angle pruning: a closed walk turns by at least `pi` per
/// lap, and walks whose f64 angle sum cannot reach `pi (1 - ANGLE_PRUNE_MARGIN)` are not
/// followed. The margin is far above the rounding error of the f64 angles, so no feasible
/// walk is lost; were it ever too small the only effect would be a missed cycle (a
/// `Unknown` verdict), never a wrong claim.
pub const ANGLE_PRUNE_MARGIN: f64 = 1e-9;

/// Bound on the fixed-point updates: `FIXED_POINT_UPDATES_PER_NODE` per node of the cyclic
/// components (plus 1000). Beyond it the fixed point is not proven empty, but the current
/// sets are still valid over-approximations for the search.
pub const FIXED_POINT_UPDATES_PER_NODE: u64 = 64;

/// Options of [`search_cycles`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Longest closed walk searched (SPEC default 9).
    pub max_length: usize,
    /// Bound on the expansions of the depth-first search (`None`: [`DEFAULT_SEARCH_BUDGET`]).
    pub budget: Option<u64>,
    /// Skip closing walks of length 4 and 5 on convex polygons (they cannot be feasible).
    /// Turned off only to test that claim.
    pub prune_convex_lengths: bool,
    /// Work budget of each exact sign ([`crate::numeric::radical::DEFAULT_WORK_BUDGET`]).
    pub exact_budget: u64,
    /// List powers of shorter walks (a 3-cycle run twice) as walks of their own (SPEC 6,
    /// the default). `analyze` turns it off: a power is feasible exactly when its root is
    /// and comes after it in SPEC order, so it never changes a verdict or the first cycle.
    pub powers: bool,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            max_length: 9,
            budget: None,
            prune_convex_lengths: true,
            exact_budget: crate::numeric::radical::DEFAULT_WORK_BUDGET,
            powers: true,
        }
    }
}

/// What a search established besides the cycles it found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Proof {
    /// Nothing proven (the search decides, within its bounds).
    None,
    /// The polygon has no strict pairs: not a single robust step exists.
    NoStrictPairs,
    /// The same-sense step graph (after compatibility pruning) has no closed walk.
    AcyclicStepGraph,
    /// The greatest fixed point of the feasibility map is empty: no endless run exists.
    EmptyFixedPoint,
}

/// Counters of a search: sizes and real cost.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SearchStats {
    /// Strict pairs (unordered).
    pub n_pairs: usize,
    /// Step graph nodes (ordered strict pairs).
    pub n_nodes: usize,
    /// Step graph arcs (compatible same-sense continuations). When even the same-sense
    /// continuations form no closed walk (`compat_checked` false), compatibility is never
    /// evaluated and this counts the continuations.
    pub n_arcs: usize,
    /// Was compatibility evaluated (the step graph built)?
    pub compat_checked: bool,
    /// Nodes in cyclic strongly connected components.
    pub n_cyclic_nodes: usize,
    /// Nodes whose fixed-point set is not empty (the searched part).
    pub n_residual_nodes: usize,
    /// Arcs followed by the depth-first search.
    pub expansions: u64,
    /// Signs the interval filter could not decide (exact path taken).
    pub exact_fallbacks: u64,
    /// Work of the exact path (word products).
    pub exact_work: u64,
    /// Exact signs abandoned (work budget exceeded).
    pub exact_undecided: u64,
    /// Updates of the fixed-point iteration.
    pub fixed_point_updates: u64,
    /// Did the fixed-point iteration converge within its bound?
    pub fixed_point_converged: bool,
    /// Closed walks whose lap condition was evaluated.
    pub walks_closed: u64,
    /// Candidate arcs whose compatibility needed the exact path.
    pub compat_exact: u64,
}

/// The result of [`search_cycles`].
#[derive(Debug, Clone, PartialEq)]
pub struct CycleSearch {
    /// Every feasible closed walk found (SPEC 6 order: length, decreasing slack, ccw before
    /// cw, edges), each once per edge sequence up to rotation (powers of shorter walks
    /// included: feasible exactly when their roots are).
    pub cycles: Vec<RobustCycle>,
    /// A proof of non-rotatability, if one was found (then `cycles` is empty).
    pub proof: Proof,
    /// Did the search stop at its expansion budget?
    pub budget_exhausted: bool,
    /// The expansion budget used.
    pub budget: u64,
    /// Was a walk left undecided because an exact sign ran out of work budget?
    pub exact_incomplete: bool,
    /// Sizes and cost.
    pub stats: SearchStats,
}

impl CycleSearch {
    /// Is `cycles` the complete list of feasible closed walks up to the length bound?
    pub fn complete(&self) -> bool {
        !self.budget_exhausted && !self.exact_incomplete
    }
}

/// Largest number of step graph nodes (ordered strict pairs) handled by the bitset fast path
/// of the continuation test ([`small_continuation_acyclic`]).
const SMALL_GRAPH: usize = 64;

/// The same-sense continuation graph of at most [`SMALL_GRAPH`] ordered pairs (sorted, as
/// [`ordered_pairs`]) as one `u64` successor mask per node, without allocation: is it
/// acyclic, and how many arcs has it? The same arcs as [`continuation_graph`]; acyclicity by
/// peeling sinks (a finite digraph is acyclic iff repeatedly deleting the nodes without
/// successors deletes every node).
fn small_continuation_acyclic(p: &Polygon, ordered: &[(u32, u32)]) -> (bool, usize) {
    let m = ordered.len();
    debug_assert!(m <= SMALL_GRAPH);
    let mut succ = [0u64; SMALL_GRAPH];
    let arcs = match continuation_masks(p, ordered, &mut succ) {
        Some(arcs) => arcs,
        None => continuation_masks_searched(p, ordered, &mut succ),
    };
    peel_sinks(m, &succ, arcs)
}

/// The successor masks of [`small_continuation_acyclic`] by edge-indexed masks (polygons
/// whose paired edges are below 64): the successors of `(i, j)` are the nodes `(j, k)` of
/// the same sense, i.e. `out_of[j] & of_sense[sense(i, j)]`. The excluded `(j, i)` has the
/// opposite sense (`sense(j, i) = -sense(i, j)`, never 0 for a strict pair: `None` if one
/// were 0), so the masks are the arcs of [`continuation_graph`]. Returns the arc count.
fn continuation_masks(
    p: &Polygon,
    ordered: &[(u32, u32)],
    succ: &mut [u64; SMALL_GRAPH],
) -> Option<usize> {
    if ordered.last().is_some_and(|&(i, _)| i >= 64) {
        return None; // (sorted: the last first edge is the largest edge of any node)
    }
    let mut sense = [0i8; SMALL_GRAPH];
    let mut out_of = [0u64; 64];
    let mut of_sense = [0u64; 2];
    // plus[i] bit j: sense(i, j) = +1, for i < j
    let mut plus = [0u64; 64];
    for (a, &(i, j)) in ordered.iter().enumerate() {
        // sense(i, j) = -sign det(d_i, d_j) = -sense(j, i): one exact sign per unordered
        // pair; (j, i), j < i, comes earlier in the sorted list (both orders are listed)
        let s = if i < j {
            let s = -super::quantity::det_sign(p, i as usize, j as usize);
            if s == 0 {
                return None;
            }
            if s > 0 {
                plus[i as usize] |= 1u64 << j;
            }
            s
        } else if (plus[j as usize] >> i) & 1 == 1 {
            -1
        } else {
            1
        };
        sense[a] = s;
        out_of[i as usize] |= 1u64 << a;
        of_sense[usize::from(s > 0)] |= 1u64 << a;
    }
    let mut arcs = 0usize;
    for (a, &(_, j)) in ordered.iter().enumerate() {
        let mask = out_of[j as usize] & of_sense[usize::from(sense[a] > 0)];
        arcs += mask.count_ones() as usize;
        succ[a] = mask;
    }
    Some(arcs)
}

/// The successor masks of [`small_continuation_acyclic`] by searching the sorted list (any
/// edge indices). Returns the arc count.
fn continuation_masks_searched(
    p: &Polygon,
    ordered: &[(u32, u32)],
    succ: &mut [u64; SMALL_GRAPH],
) -> usize {
    // sense(i, j) = -sign det(d_i, d_j) = -sense(j, i): one exact sign per unordered pair
    let mut sense = [0i8; SMALL_GRAPH];
    for (a, &(i, j)) in ordered.iter().enumerate() {
        if i < j {
            let s = -super::quantity::det_sign(p, i as usize, j as usize);
            sense[a] = s;
            // (j, i) is in the list (ordered pairs come in both orders)
            if let Ok(b) = ordered.binary_search(&(j, i)) {
                sense[b] = -s;
            }
        }
    }
    let mut arcs = 0usize;
    for (a, &(i, j)) in ordered.iter().enumerate() {
        let start = ordered.partition_point(|&(x, _)| x < j);
        let mut mask = 0u64;
        for (b, &(x, k)) in ordered.iter().enumerate().skip(start) {
            if x != j {
                break;
            }
            if k != i && sense[b] == sense[a] {
                mask |= 1u64 << b;
            }
        }
        arcs += mask.count_ones() as usize;
        succ[a] = mask;
    }
    arcs
}

/// The same-sense continuation test on the polygon's edges, without listing the ordered
/// pairs: `Some((cheap, acyclic, arcs))` with the same answers as the test on the ordered
/// pairs in [`search_scaled`] (`cheap`: the sum of the squared degrees is at most
/// `16 m + 1024`, `m` the number of ordered pairs; `acyclic` and `arcs` are those of the
/// continuation graph, meaningful when `cheap`). `None` when the pairs are not strictly
/// increasing `i < j` below [`SMALL_GRAPH`] or a sense is 0 (the caller then tests the ordered
/// pairs).
///
/// Why it is the same test: orient each strict pair `{i, j}` as the edge arc `x -> y` of the
/// ordered pair `(x, y)` of sense +1 (`sense(j, i) = -sense(i, j)`, never 0): the digraph `G`
/// on the edges. The nodes of sense +1 are the arcs of `G`, those of sense -1 the arcs of its
/// reverse, and a continuation `(i, j) -> (j, k)` (same sense, `k != i`) is two consecutive
/// arcs of one of them (`k = i` would need both `i -> j` and `j -> i`). So a closed walk of
/// continuations is a closed walk of `G` or of its reverse, and a cycle `e_0 -> ... -> e_0`
/// of `G` (length at least 3: no antiparallel arcs) is a closed walk of continuations: the
/// continuation graph is acyclic iff `G` is. The continuations from `(x, y)` number the
/// out-degree of `y` in the same digraph, so `arcs = 2 sum_v in(v) out(v)`; the degree of
/// edge `e` among the ordered pairs (its run length) is `in(e) + out(e)`.
fn edge_continuation(p: &Polygon, pairs: &[(usize, usize)]) -> Option<(bool, bool, usize)> {
    if p.n() <= 16 {
        edge_continuation_n::<16>(p, pairs)
    } else {
        edge_continuation_n::<SMALL_GRAPH>(p, pairs)
    }
}

/// [`edge_continuation`] for edges below `N` (at most 64).
fn edge_continuation_n<const N: usize>(
    p: &Polygon,
    pairs: &[(usize, usize)],
) -> Option<(bool, bool, usize)> {
    let mut succ = [0u64; N];
    let mut indeg = [0u32; N];
    let mut outdeg = [0u32; N];
    let mut prev: Option<(usize, usize)> = None;
    let mut top = 0usize;
    let (mut has_in, mut has_out) = (0u64, 0u64);
    for &(i, j) in pairs {
        if !(i < j && j < N) || prev.is_some_and(|q| q >= (i, j)) {
            return None;
        }
        prev = Some((i, j));
        // sense(i, j) = -sign det(d_i, d_j)
        let (x, y) = match super::quantity::det_sign(p, i, j) {
            -1 => (i, j),
            1 => (j, i),
            _ => return None,
        };
        succ[x] |= 1u64 << y;
        indeg[y] += 1;
        outdeg[x] += 1;
        has_out |= 1u64 << x;
        has_in |= 1u64 << y;
        top = top.max(j + 1);
    }
    let m = 2 * pairs.len();
    // vertices with arcs in and out (sources and sinks are on no cycle)
    let alive = has_in & has_out;
    // (below 16 edges a degree is at most 15, so sum deg^2 <= 15 m: always cheap)
    if N > 16 {
        let mut sq_deg = 0usize;
        for e in 0..top {
            let d = (outdeg[e] + indeg[e]) as usize;
            sq_deg += d * d;
        }
        if sq_deg > 16 * m + 1024 {
            return Some((false, false, 0));
        }
    }
    let mut arcs = 0usize;
    let mut rest = alive;
    while rest != 0 {
        let v = rest.trailing_zeros() as usize;
        rest &= rest - 1;
        arcs += 2 * (outdeg[v] * indeg[v]) as usize;
    }
    Some((true, remaining_after_peeling(alive, &succ) == 0, arcs))
}

/// Acyclicity of the `m`-node graph of successor masks `succ` by peeling sinks, with the
/// arc count passed through.
fn peel_sinks(m: usize, succ: &[u64; SMALL_GRAPH], arcs: usize) -> (bool, usize) {
    let alive: u64 = if m == 64 { u64::MAX } else { (1u64 << m) - 1 };
    (remaining_after_peeling(alive, succ) == 0, arcs)
}

/// The nodes of `alive` (a mask) left after repeatedly removing the sinks of the graph
/// they span (`succ[v]`: the successor mask of node `v`): empty exactly when that graph is
/// acyclic.
fn remaining_after_peeling(mut alive: u64, succ: &[u64]) -> u64 {
    loop {
        let mut peeled = 0u64;
        let mut rest = alive;
        while rest != 0 {
            let v = rest.trailing_zeros() as usize;
            rest &= rest - 1;
            if succ[v] & alive & !peeled == 0 {
                peeled |= 1u64 << v;
            }
        }
        if peeled == 0 {
            break;
        }
        alive &= !peeled;
    }
    alive
}

/// Is the step graph (at most [`SMALL_GRAPH`] nodes) acyclic? By peeling sinks on successor
/// masks. The graph has no self-loops (an arc `(i, j) -> (j, k)` joins different nodes), so
/// this is exactly "every strongly connected component has one node", Tarjan's test.
fn step_graph_acyclic_small(g: &Graph) -> bool {
    let nn = g.nodes.len();
    let mut succ = [0u64; SMALL_GRAPH];
    for (v, mask) in succ.iter_mut().enumerate().take(nn) {
        for (_, arc) in g.out_arcs(v) {
            *mask |= 1u64 << arc.to;
        }
    }
    peel_sinks(nn, &succ, 0).0
}

/// Tarjan's strongly connected components (iterative). Returns the component id of every
/// node and, per component, its size.
fn tarjan(n: usize, out: &[u32], to: &dyn Fn(usize) -> usize) -> (Vec<u32>, Vec<u32>) {
    const UNSEEN: u32 = u32::MAX;
    let mut index = vec![UNSEEN; n];
    let mut low = vec![0u32; n];
    let mut on_stack = vec![false; n];
    let mut comp = vec![UNSEEN; n];
    let mut sizes: Vec<u32> = Vec::new();
    let mut stack: Vec<u32> = Vec::new();
    let mut call: Vec<(u32, u32)> = Vec::new(); // (node, next arc position)
    let mut counter = 0u32;
    for root in 0..n {
        if index[root] != UNSEEN {
            continue;
        }
        call.push((root as u32, out[root]));
        index[root] = counter;
        low[root] = counter;
        counter += 1;
        stack.push(root as u32);
        on_stack[root] = true;
        while let Some(&mut (v, ref mut pos)) = call.last_mut() {
            let v = v as usize;
            if *pos < out[v + 1] {
                let w = to(*pos as usize);
                *pos += 1;
                if index[w] == UNSEEN {
                    index[w] = counter;
                    low[w] = counter;
                    counter += 1;
                    stack.push(w as u32);
                    on_stack[w] = true;
                    call.push((w as u32, out[w]));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
            } else {
                call.pop();
                if let Some(&(u, _)) = call.last() {
                    let u = u as usize;
                    low[u] = low[u].min(low[v]);
                }
                if low[v] == index[v] {
                    let id = sizes.len() as u32;
                    let mut size = 0;
                    while let Some(w) = stack.pop() {
                        on_stack[w as usize] = false;
                        comp[w as usize] = id;
                        size += 1;
                        if w as usize == v {
                            break;
                        }
                    }
                    sizes.push(size);
                }
            }
        }
    }
    (comp, sizes)
}

/// f64 outer interval `[lo, hi]`; empty when `lo > hi` or NaN-free check fails.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Z {
    lo: f64,
    hi: f64,
}

impl Z {
    const EMPTY: Z = Z {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
    };
    fn is_empty(&self) -> bool {
        self.lo > self.hi
    }
    fn meet(&self, o: &Z) -> Z {
        Z {
            lo: self.lo.max(o.lo),
            hi: self.hi.min(o.hi),
        }
    }
    fn hull(&self, o: &Z) -> Z {
        if self.is_empty() {
            return *o;
        }
        if o.is_empty() {
            return *self;
        }
        Z {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }
}

/// Outer preimage `{rho : sigma rho + c in z}`.
fn preimage(z: &Z, sigma: i8, c: Interval) -> Z {
    if z.is_empty() {
        return Z::EMPTY;
    }
    let r = if sigma > 0 {
        Z {
            lo: (Interval::point(z.lo) - c).lo,
            hi: (Interval::point(z.hi) - c).hi,
        }
    } else {
        Z {
            lo: (c - Interval::point(z.hi)).lo,
            hi: (c - Interval::point(z.lo)).hi,
        }
    };
    Z {
        lo: if r.lo.is_nan() {
            f64::NEG_INFINITY
        } else {
            r.lo
        },
        hi: if r.hi.is_nan() { f64::INFINITY } else { r.hi },
    }
}

/// The surviving part of the graph after the fixed point.
struct Residual {
    /// Per arc: is it alive (within a cyclic component, its step set not empty, and its
    /// states inside the fixed point)?
    alive: Vec<bool>,
    /// Per node: the fixed-point set.
    z: Vec<Z>,
    /// Per arc: the outer enclosure of its step set (in the source node's `rho`).
    sa: Vec<Option<Z>>,
    /// Per alive arc: the enclosure of its transfer constant `c`.
    shift: Vec<Interval>,
    /// Largest step angle among the surviving nodes.
    theta_max: f64,
    n_cyclic: usize,
    n_residual: usize,
    updates: u64,
    converged: bool,
}

/// The f64 greatest fixed point (the intervals of the nodes of cyclic components filled
/// first: nothing reads the others). With no cyclic node, only the counts are set.
fn fixed_point(ctx: &Ctx, g: &mut Graph) -> Residual {
    let nn = g.nodes.len();
    if nn <= SMALL_GRAPH && step_graph_acyclic_small(g) {
        // no cyclic component: every set is empty from the start (no arc of a cyclic
        // component has a step set), nothing is updated; the same result as below
        // (the caller reads nothing else when no node is cyclic)
        return Residual {
            alive: Vec::new(),
            z: Vec::new(),
            sa: Vec::new(),
            shift: Vec::new(),
            theta_max: 0.0,
            n_cyclic: 0,
            n_residual: 0,
            updates: 0,
            converged: true,
        };
    }
    // strongly connected components: Tarjan's, or for small graphs the transitive closure
    // of successor masks (`v` is on a cycle iff it reaches itself; the arc `v -> w` stays
    // inside a component iff `w` reaches `v`)
    let small = nn <= SMALL_GRAPH;
    let mut reach = [0u64; SMALL_GRAPH];
    let (comp, sizes) = if small {
        for (v, r) in reach.iter_mut().enumerate().take(nn) {
            for (_, arc) in g.out_arcs(v) {
                *r |= 1u64 << arc.to;
            }
        }
        for k in 0..nn {
            let (bit, rk) = (1u64 << k, reach[k]);
            for r in reach.iter_mut().take(nn) {
                if *r & bit != 0 {
                    *r |= rk;
                }
            }
        }
        (Vec::new(), Vec::new())
    } else {
        tarjan(nn, &g.out, &|a| g.arcs[a].to as usize)
    };
    let cyclic = |v: usize| {
        if small {
            (reach[v] >> v) & 1 == 1
        } else {
            sizes[comp[v] as usize] > 1
        }
    };
    let same_comp = |v: usize, w: usize| {
        if small {
            (reach[w] >> v) & 1 == 1
        } else {
            comp[w] == comp[v]
        }
    };
    let n_cyclic = (0..nn).filter(|&v| cyclic(v)).count();
    // the intervals of the cyclic nodes (the only ones read below and in the search)
    g.fill_nodes(cyclic);
    let g: &Graph = g;
    let na = g.arcs.len();
    let mut sa: Vec<Option<Z>> = vec![None; na];
    let mut shift: Vec<Interval> = vec![Interval::point(0.0); na];
    let mut alive = vec![false; na];
    for v in 0..nn {
        if !cyclic(v) {
            continue;
        }
        for (a, arc) in g.out_arcs(v) {
            let w = arc.to as usize;
            if !same_comp(v, w) {
                continue;
            }
            let nd = &g.nodes[v];
            if let Some((lo, hi)) = g.step_set_enc(ctx, v, g.nodes[w].j as usize) {
                let z = Z {
                    lo: if lo.is_nan() { 0.0 } else { lo },
                    hi: if hi.is_nan() { f64::INFINITY } else { hi },
                };
                if !z.is_empty() {
                    sa[a] = Some(z);
                    shift[a] = shift_iv(nd, &g.nodes[w]);
                    alive[a] = true;
                }
            }
        }
    }
    // predecessors of alive arcs
    let mut pred_start = vec![0u32; nn + 1];
    for (a, arc) in g.arcs.iter().enumerate() {
        if alive[a] {
            pred_start[arc.to as usize + 1] += 1;
        }
    }
    for v in 0..nn {
        pred_start[v + 1] += pred_start[v];
    }
    let mut fill = pred_start.clone();
    let mut preds = vec![0u32; pred_start[nn] as usize];
    for v in 0..nn {
        for (a, arc) in g.out_arcs(v) {
            if alive[a] {
                let w = arc.to as usize;
                preds[fill[w] as usize] = v as u32;
                fill[w] += 1;
            }
        }
    }
    let z0 = |v: usize| {
        g.out_arcs(v)
            .filter_map(|(a, _)| sa[a])
            .fold(Z::EMPTY, |acc, s| acc.hull(&s))
    };
    let mut z: Vec<Z> = (0..nn).map(z0).collect();
    let mut queue: std::collections::VecDeque<u32> = (0..nn as u32)
        .filter(|&v| !z[v as usize].is_empty())
        .collect();
    let mut queued = vec![false; nn];
    for &v in &queue {
        queued[v as usize] = true;
    }
    let bound = FIXED_POINT_UPDATES_PER_NODE * n_cyclic as u64 + 1000;
    let mut updates = 0u64;
    let mut converged = true;
    while let Some(v) = queue.pop_front() {
        let v = v as usize;
        queued[v] = false;
        let old = z[v];
        if old.is_empty() {
            continue;
        }
        let mut new = Z::EMPTY;
        for (a, arc) in g.out_arcs(v) {
            let Some(s) = sa[a] else { continue };
            let w = arc.to as usize;
            if z[w].is_empty() {
                continue;
            }
            let cand = s.meet(&old).meet(&preimage(&z[w], arc.sigma, shift[a]));
            if !cand.is_empty() {
                new = new.hull(&cand);
            }
        }
        let new = new.meet(&old);
        if new != old && (new.is_empty() || new.lo > old.lo || new.hi < old.hi) {
            z[v] = if new.is_empty() { Z::EMPTY } else { new };
            updates += 1;
            if updates > bound {
                converged = false;
                break;
            }
            for &u in &preds[pred_start[v] as usize..pred_start[v + 1] as usize] {
                if !queued[u as usize] && !z[u as usize].is_empty() {
                    queued[u as usize] = true;
                    queue.push_back(u);
                }
            }
        }
    }
    // surviving arcs
    let mut theta_max = 0.0f64;
    let mut n_residual = 0;
    for v in 0..nn {
        if z[v].is_empty() {
            for (a, _) in g.out_arcs(v) {
                alive[a] = false;
            }
            continue;
        }
        n_residual += 1;
        theta_max = theta_max.max(g.nodes[v].wedge_theta(ctx.p));
        for (a, arc) in g.out_arcs(v) {
            if !alive[a] {
                continue;
            }
            let w = arc.to as usize;
            let keep = match sa[a] {
                Some(s) if !z[w].is_empty() => {
                    let c = shift_iv(&g.nodes[v], &g.nodes[w]);
                    !s.meet(&z[v])
                        .meet(&preimage(&z[w], arc.sigma, c))
                        .is_empty()
                }
                _ => false,
            };
            alive[a] = keep;
        }
    }
    Residual {
        alive,
        z,
        sa,
        shift,
        theta_max,
        n_cyclic,
        n_residual,
        updates,
        converged,
    }
}

/// Largest residual (nodes) on which the exact fixed point is attempted.
const EXACT_FIXED_POINT_MAX_NODES: usize = 4096;
/// Largest number of terms of an interval end in the exact fixed point.
const EXACT_FIXED_POINT_MAX_TERMS: usize = 48;

type ExactZ = Option<(Bound, Bound)>;

/// The exact greatest fixed point on the residual of the f64 one (ends are radical forms,
/// every comparison exact). `Some(true)`: proven empty; `Some(false)`: converged and not
/// empty; `None`: abandoned (too large, an undecided sign, or the iteration bound).
fn exact_fixed_point(ctx: &Ctx, g: &Graph, fp: &Residual) -> Option<bool> {
    if fp.n_residual > EXACT_FIXED_POINT_MAX_NODES {
        return None;
    }
    let nn = g.nodes.len();
    let live: Vec<usize> = (0..nn).filter(|&v| !fp.z[v].is_empty()).collect();
    // exact step sets of the alive arcs, resolved to one interval each
    let mut sa: HashMap<usize, (Bound, Bound)> = HashMap::new();
    for &v in &live {
        for (a, arc) in g.out_arcs(v) {
            if !fp.alive[a] {
                continue;
            }
            let set = step_set(ctx, &g.nodes[v], g.nodes[arc.to as usize].j as usize);
            if set.empty {
                continue;
            }
            let (mut lo, mut hi) = (None, None);
            for (b, _) in set.lows {
                if !insert(ctx, &mut lo, b, true) {
                    return None;
                }
            }
            for (b, _) in set.ups {
                if !insert(ctx, &mut hi, b, false) {
                    return None;
                }
            }
            if let (Some(l), Some(h)) = (lo, hi) {
                if nonempty_exact(ctx, &l, &h)? {
                    sa.insert(a, (l, h));
                }
            }
        }
    }
    let mut z: Vec<ExactZ> = vec![None; nn];
    for &v in &live {
        let mut cur: ExactZ = None;
        for (a, _) in g.out_arcs(v) {
            if let Some(s) = sa.get(&a) {
                cur = hull_exact(ctx, cur, s.clone())?;
            }
        }
        z[v] = cur;
    }
    let mut pred: HashMap<usize, Vec<usize>> = HashMap::new();
    for &v in &live {
        for (a, arc) in g.out_arcs(v) {
            if sa.contains_key(&a) {
                pred.entry(arc.to as usize).or_default().push(v);
            }
        }
    }
    let mut queue: std::collections::VecDeque<usize> = live.iter().copied().collect();
    let mut queued = vec![false; nn];
    for &v in &live {
        queued[v] = true;
    }
    let bound = 16 * live.len() + 100;
    let mut updates = 0usize;
    while let Some(v) = queue.pop_front() {
        queued[v] = false;
        let Some(old) = z[v].clone() else { continue };
        let mut new: ExactZ = None;
        for (a, arc) in g.out_arcs(v) {
            let Some(s) = sa.get(&a) else { continue };
            let w = arc.to as usize;
            let Some(zw) = z[w].clone() else { continue };
            let c = shift_form(ctx, &g.nodes[v], &g.nodes[w]);
            let sig = i64::from(arc.sigma);
            // preimage of z_w under rho' = sigma rho + c: rho = sigma (rho' - c)
            let pa = Bound {
                form: zw.0.form.combine(sig, &c, -sig),
                open: zw.0.open,
            };
            let pb = Bound {
                form: zw.1.form.combine(sig, &c, -sig),
                open: zw.1.open,
            };
            let (plo, phi) = if sig > 0 { (pa, pb) } else { (pb, pa) };
            let (mut lo, mut hi) = (Some(s.0.clone()), Some(s.1.clone()));
            for (b, lower) in [
                (old.0.clone(), true),
                (plo, true),
                (old.1.clone(), false),
                (phi, false),
            ] {
                let slot = if lower { &mut lo } else { &mut hi };
                if !insert(ctx, slot, b, lower) {
                    return None;
                }
            }
            let (Some(l), Some(h)) = (lo, hi) else {
                continue;
            };
            if l.form.terms.len() > EXACT_FIXED_POINT_MAX_TERMS
                || h.form.terms.len() > EXACT_FIXED_POINT_MAX_TERMS
            {
                return None;
            }
            if nonempty_exact(ctx, &l, &h)? {
                new = hull_exact(ctx, new, (l, h))?;
            }
        }
        let changed = match &new {
            None => true,
            Some((l, h)) => {
                let a = ctx.cmp(&l.form, &old.0.form)?;
                let b = ctx.cmp(&h.form, &old.1.form)?;
                a > 0
                    || b < 0
                    || (a == 0 && l.open && !old.0.open)
                    || (b == 0 && h.open && !old.1.open)
            }
        };
        if changed {
            updates += 1;
            if updates > bound {
                return None;
            }
            z[v] = new;
            if let Some(ps) = pred.get(&v) {
                for &u in ps {
                    if !queued[u] && z[u].is_some() {
                        queued[u] = true;
                        queue.push_back(u);
                    }
                }
            }
        }
    }
    Some(live.iter().all(|&v| z[v].is_none()))
}

fn nonempty_exact(ctx: &Ctx, lo: &Bound, hi: &Bound) -> Option<bool> {
    let s = ctx.cmp(&hi.form, &lo.form)?;
    Some(s > 0 || (s == 0 && !lo.open && !hi.open))
}

/// The hull (smallest interval containing both), exactly; on equal ends the closed one wins.
fn hull_exact(ctx: &Ctx, cur: ExactZ, add: (Bound, Bound)) -> Option<ExactZ> {
    let Some((mut l, mut h)) = cur else {
        return Some(Some(add));
    };
    let (al, ah) = add;
    match ctx.cmp(&al.form, &l.form)? {
        s if s < 0 => l = al,
        0 => l.open &= al.open,
        _ => {}
    }
    match ctx.cmp(&ah.form, &h.form)? {
        s if s > 0 => h = ah,
        0 => h.open &= ah.open,
        _ => {}
    }
    Some(Some((l, h)))
}

/// Canonical rotation check: is `edges` its own lexicographically smallest rotation? A power
/// of a shorter walk (`(0, 2, 1, 0, 2, 1)`) is canonical when its root is: it is a closed walk
/// of its own (SPEC 6 lists each feasible closed walk once per edge sequence up to rotation),
/// feasible exactly when its root is (docs/conventions.md, "Powers of a cycle").
/// With `powers` false, a power is not canonical either.
fn canonical(edges: &[usize], powers: bool) -> bool {
    let m = edges.len();
    (1..m).all(|r| {
        let rotated = edges[r..].iter().chain(edges[..r].iter());
        match rotated.cmp(edges.iter()) {
            std::cmp::Ordering::Less => false,
            std::cmp::Ordering::Equal => powers,
            std::cmp::Ordering::Greater => true,
        }
    })
}

/// Outer f64 state of a walk prefix: `rho_t = s rho_0 + c` with `c` enclosed, and an outer
/// interval `[lo, hi]` of the feasible `rho_0` (a superset of the exact `J`).
#[derive(Debug, Clone, Copy)]
struct OuterState {
    s: i8,
    c: Interval,
    lo: f64,
    hi: f64,
}

impl OuterState {
    fn start() -> Self {
        OuterState {
            s: 1,
            c: Interval::point(0.0),
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
        }
    }

    /// The outer range of `rho_t` over the current set.
    fn range(&self) -> Z {
        let (lo, hi) = (Interval::point(self.lo), Interval::point(self.hi));
        let z = if self.s > 0 {
            Z {
                lo: (lo + self.c).lo,
                hi: (hi + self.c).hi,
            }
        } else {
            Z {
                lo: (self.c - hi).lo,
                hi: (self.c - lo).hi,
            }
        };
        Z {
            lo: if z.lo.is_nan() {
                f64::NEG_INFINITY
            } else {
                z.lo
            },
            hi: if z.hi.is_nan() { f64::INFINITY } else { z.hi },
        }
    }

    /// Intersects with `rho_t in set` (outer); `None` when provably empty.
    fn constrain(&self, set: &Z) -> Option<OuterState> {
        let (a, b) = (Interval::point(set.lo), Interval::point(set.hi));
        let (lo, hi) = if self.s > 0 {
            ((a - self.c).lo, (b - self.c).hi)
        } else {
            ((self.c - b).lo, (self.c - a).hi)
        };
        let lo = if lo.is_nan() {
            self.lo
        } else {
            self.lo.max(lo)
        };
        let hi = if hi.is_nan() {
            self.hi
        } else {
            self.hi.min(hi)
        };
        if lo > hi {
            return None;
        }
        Some(OuterState { lo, hi, ..*self })
    }

    fn moved(&self, sigma: i8, shift: Interval) -> OuterState {
        let c = if sigma > 0 { self.c } else { -self.c };
        OuterState {
            s: self.s * sigma,
            c: c + shift,
            ..*self
        }
    }

    /// Can the lap close (outer test)? Reflection: `c / 2` in `[lo, hi]`; translation:
    /// `0` in `c`.
    fn may_close(&self) -> bool {
        let (clo, chi) = (self.c.lo, self.c.hi);
        if clo.is_nan() || chi.is_nan() {
            return true;
        }
        if self.s < 0 {
            // halving is exact except for subnormals: widen by one ulp
            !(0.5 * chi).next_up().lt(&self.lo) && !(0.5 * clo).next_down().gt(&self.hi)
        } else {
            clo <= 0.0 && chi >= 0.0
        }
    }
}

struct Frame {
    v: usize,
    pos: usize,
    end: usize,
    state: OuterState,
    theta_sum: f64,
}

/// Searches for robust cycles of length at most `opts.max_length` (SPEC 6), with proofs of
/// non-existence where available.
///
/// # Errors
/// [`Error::InvalidInput`] when `max_length > 64`.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, cycle::{search_cycles, SearchOptions, Proof}};
/// let t = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
/// let s = search_cycles(&t, &SearchOptions::default()).unwrap();
/// // [0, 2, 1] ccw and [0, 1, 2] cw, then both run twice and three times (SPEC 6 lists
/// // each closed walk; a power is feasible exactly when its root is)
/// let lengths: Vec<usize> = s.cycles.iter().map(|c| c.len()).collect();
/// assert_eq!(lengths, [3, 3, 6, 6, 9, 9]);
/// assert_eq!(s.cycles[2].edges, [0, 2, 1, 0, 2, 1]);
/// assert!(s.complete());
/// let obtuse = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [-1.0, 1.0]]).unwrap();
/// assert_eq!(search_cycles(&obtuse, &SearchOptions::default()).unwrap().proof, Proof::AcyclicStepGraph);
/// ```
pub fn search_cycles(p: &Polygon, opts: &SearchOptions) -> Result<CycleSearch> {
    if opts.max_length > 64 {
        return Err(Error::InvalidInput(format!(
            "max_length must be at most 64, got {}",
            opts.max_length
        )));
    }
    // far from scale 1: the exactly rescaled copy (the same decisions; accurate metrics)
    if let Some((q, k)) = crate::analysis::rescaled(p) {
        let mut s = search_scaled(&q, opts)?;
        for c in &mut s.cycles {
            c.scale_lengths(-k);
        }
        return Ok(s);
    }
    search_scaled(p, opts)
}

fn search_scaled(p: &Polygon, opts: &SearchOptions) -> Result<CycleSearch> {
    let budget = opts.budget.unwrap_or(DEFAULT_SEARCH_BUDGET);
    let pairs = strict_pairs_of(p)?;
    let mut res = CycleSearch {
        cycles: Vec::new(),
        proof: Proof::None,
        budget_exhausted: false,
        budget,
        exact_incomplete: false,
        stats: SearchStats {
            n_pairs: pairs.len(),
            ..SearchStats::default()
        },
    };
    if pairs.is_empty() {
        res.proof = Proof::NoStrictPairs;
        res.stats.fixed_point_converged = true;
        return Ok(res);
    }
    // the same-sense continuations alone (signs only, no lengths): no closed walk there is
    // already the proof
    // (only while their number, sum of squared degrees, stays linear: high-degree edges go
    // straight to the compatibility sweep)
    // (the common small case on the edges themselves, without listing the ordered pairs)
    let early = edge_continuation(p, &pairs);
    if let Some((true, true, n_cont)) = early {
        res.proof = Proof::AcyclicStepGraph;
        res.stats.n_nodes = 2 * pairs.len();
        res.stats.n_arcs = n_cont;
        res.stats.compat_checked = false;
        res.stats.fixed_point_converged = true;
        return Ok(res);
    }
    // (the small ordered list in a stack buffer, without allocation)
    let mut small_buf = [(0u32, 0u32); SMALL_GRAPH];
    let owned: Vec<(u32, u32)>;
    let ordered: &[(u32, u32)] = if ordered_pairs_into(&pairs, &mut small_buf) {
        &small_buf[..2 * pairs.len()]
    } else {
        owned = ordered_pairs(&pairs);
        &owned
    };
    if early.is_none() {
        let mut sq_deg = 0usize;
        let mut run = 0usize;
        for (a, &(i, _)) in ordered.iter().enumerate() {
            run = if a > 0 && ordered[a - 1].0 == i {
                run + 1
            } else {
                1
            };
            sq_deg += 2 * run - 1; // adds up to deg^2 over each run
        }
        let cheap = sq_deg <= 16 * ordered.len() + 1024;
        let (acyclic, n_cont) = if cheap && ordered.len() <= SMALL_GRAPH {
            small_continuation_acyclic(p, ordered)
        } else if cheap {
            let (cout, cto) = continuation_graph(p, ordered);
            let (ccomp, csizes) = tarjan(ordered.len(), &cout, &|a| cto[a] as usize);
            let acyclic = (0..ordered.len()).all(|v| csizes[ccomp[v] as usize] <= 1);
            (acyclic, cto.len())
        } else {
            (false, 0)
        };
        if acyclic {
            res.proof = Proof::AcyclicStepGraph;
            res.stats.n_nodes = ordered.len();
            res.stats.n_arcs = n_cont;
            res.stats.compat_checked = false;
            res.stats.fixed_point_converged = true;
            return Ok(res);
        }
    }
    let ctx = Ctx::new(p, opts.exact_budget);
    let mut g = build_graph_ordered(&ctx, ordered);
    res.stats.compat_checked = true;
    res.stats.n_nodes = g.nodes.len();
    res.stats.n_arcs = g.arcs.len();
    res.stats.compat_exact = g.exact_compat;
    let fp = fixed_point(&ctx, &mut g);
    res.stats.n_cyclic_nodes = fp.n_cyclic;
    res.stats.n_residual_nodes = fp.n_residual;
    res.stats.fixed_point_updates = fp.updates;
    res.stats.fixed_point_converged = fp.converged;
    if fp.n_cyclic == 0 {
        res.proof = Proof::AcyclicStepGraph;
    } else if fp.n_residual == 0 {
        res.proof = Proof::EmptyFixedPoint;
    } else {
        // the angles (left out of the graph until now: most graphs end above)
        g.fill_thetas(p);
        let mut found = dfs(&ctx, &g, &fp, opts, budget, &mut res);
        if found.is_empty() {
            // no cycle up to the bound: try to prove that there is none at all (exact fixed
            // point on the f64 one's residual; ties of the f64 bounds are decided there)
            if exact_fixed_point(&ctx, &g, &fp) == Some(true) {
                res.proof = Proof::EmptyFixedPoint;
            }
        } else {
            sort_found(&mut found);
            res.cycles = found.into_iter().map(|f| f.cycle).collect();
        }
    }
    let st = ctx.stats();
    res.stats.exact_fallbacks = st.fallbacks;
    res.stats.exact_work = st.work;
    res.stats.exact_undecided = st.undecided;
    Ok(res)
}

/// Relative resolution of the slack order: slacks (smallest margin / diameter) are compared
/// on a grid of this step, so that cycles whose slacks agree to it (the two directions of a
/// symmetric cycle, typically) tie and are ordered ccw first. The order is presentation
/// only; no feasibility decision depends on it.
pub const SLACK_ORDER_RESOLUTION: f64 = 1e-12;

/// Sorts the cycles in the SPEC 6 order: length, decreasing slack (on the
/// [`SLACK_ORDER_RESOLUTION`] grid), ccw before cw, edges.
fn sort_found(found: &mut [Found]) {
    let key = |c: &RobustCycle| {
        let q = (c.slack.value / SLACK_ORDER_RESOLUTION).round();
        let q = if q.is_finite() { q as i64 } else { i64::MAX };
        (
            c.len(),
            std::cmp::Reverse(q),
            u8::from(c.direction != crate::grip::Direction::Ccw),
            c.edges.clone(),
        )
    };
    found.sort_by_cached_key(|f| key(&f.cycle));
}

fn dfs(
    ctx: &Ctx,
    g: &Graph,
    fp: &Residual,
    opts: &SearchOptions,
    budget: u64,
    res: &mut CycleSearch,
) -> Vec<Found> {
    let p = ctx.p;
    let max_len = opts.max_length;
    let mut found: Vec<Found> = Vec::new();
    if max_len < 3 {
        return found;
    }
    let pi_lo = std::f64::consts::PI * (1.0 - ANGLE_PRUNE_MARGIN);
    let theta_max = fp.theta_max;
    if theta_max * max_len as f64 * (1.0 + ANGLE_PRUNE_MARGIN) < pi_lo {
        return found; // no closed walk of this length can turn by pi
    }
    let convex_skip = opts.prune_convex_lengths && p.is_convex();
    let mut path: Vec<usize> = Vec::with_capacity(max_len);
    let mut node_path: Vec<super::step_graph::NodeData> = Vec::with_capacity(max_len);
    let mut expansions = 0u64;
    'starts: for v0 in 0..g.nodes.len() {
        if fp.z[v0].is_empty() {
            continue;
        }
        let e0 = g.nodes[v0].i;
        let (a0, a1) = (g.out[v0] as usize, g.out[v0 + 1] as usize);
        let mut stack = vec![Frame {
            v: v0,
            pos: a0,
            end: a1,
            state: OuterState::start(),
            theta_sum: 0.0,
        }];
        path.clear();
        path.push(e0 as usize);
        loop {
            let depth = stack.len(); // steps after taking the next arc
            let Some(top) = stack.last_mut() else { break };
            if top.pos >= top.end {
                stack.pop();
                path.pop();
                continue;
            }
            let a = top.pos;
            top.pos += 1;
            if !fp.alive[a] {
                continue;
            }
            let Some(set) = fp.sa[a] else { continue };
            let v = top.v;
            let w = g.arcs[a].to as usize;
            let nw = &g.nodes[w];
            if nw.i < e0 || fp.z[w].is_empty() {
                continue;
            }
            let theta_after = top.theta_sum + g.nodes[v].theta;
            let closing = w == v0 && depth >= 3;
            let can_continue = depth < max_len
                && theta_after + (max_len - depth) as f64 * theta_max * (1.0 + ANGLE_PRUNE_MARGIN)
                    >= pi_lo;
            let close_ok = closing
                && theta_after * (1.0 + ANGLE_PRUNE_MARGIN) >= pi_lo
                && !(convex_skip && (depth == 4 || depth == 5));
            if !can_continue && !close_ok {
                continue;
            }
            expansions += 1;
            if expansions > budget {
                res.budget_exhausted = true;
                break 'starts;
            }
            // the step's conditions, and the states inside the fixed point (outer tests:
            // a pruned prefix provably has no feasible completion)
            let Some(st) = top.state.constrain(&set.meet(&fp.z[v])) else {
                continue;
            };
            let moved = st.moved(g.arcs[a].sigma, fp.shift[a]);
            let Some(moved) = moved_within(&moved, &fp.z[w]) else {
                continue;
            };
            let theta_sum = theta_after;
            if close_ok && moved.may_close() && canonical(&path, opts.powers) {
                // a candidate: decide it exactly (and build its certificate)
                res.stats.walks_closed += 1;
                node_path.clear();
                node_path.extend(stack.iter().map(|f| g.nodes[f.v]));
                match check_graph_walk(ctx, &path, &node_path) {
                    Ok(f) => found.push(f),
                    Err(super::walk::WalkFailure::Unknown) => res.exact_incomplete = true,
                    Err(_) => {}
                }
            }
            if can_continue {
                let (b0, b1) = (g.out[w] as usize, g.out[w + 1] as usize);
                path.push(nw.i as usize);
                stack.push(Frame {
                    v: w,
                    pos: b0,
                    end: b1,
                    state: moved,
                    theta_sum,
                });
            }
        }
    }
    res.stats.expansions = expansions;
    found
}

/// Restricts the next state to `rho_w in z` (outer); `None` when provably empty.
fn moved_within(st: &OuterState, z: &Z) -> Option<OuterState> {
    let r = st.range();
    if r.hi < z.lo || r.lo > z.hi {
        return None;
    }
    st.constrain(z)
}

/// Every feasible closed walk of length at most `max_length` (SPEC 6), each once per edge
/// sequence up to rotation (rotated so that its smallest edge comes first; a power of a
/// shorter walk is a walk of its own), sorted by length, decreasing slack, ccw before cw,
/// then edges.
///
/// Uses [`DEFAULT_SEARCH_BUDGET`]; [`search_cycles`] reports whether the list is complete.
///
/// # Errors
/// [`Error::InvalidInput`] when `max_length > 64`.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, cycle::find_robust_cycles, grip::Direction};
/// let h = Polygon::new(&[[12.0, 0.0], [102.0, 0.0], [108.0, 15.0], [48.0, 90.0], [36.0, 90.0], [4.0, 10.0]]).unwrap();
/// let c = find_robust_cycles(&h, 9).unwrap();
/// assert_eq!((c[0].edges.clone(), c[0].direction), (vec![0, 4, 2], Direction::Ccw));
/// assert!((c[0].landing_distances[0] - 70.17959430298345).abs() < 1e-9);
/// ```
pub fn find_robust_cycles(p: &Polygon, max_length: usize) -> Result<Vec<RobustCycle>> {
    let opts = SearchOptions {
        max_length,
        ..SearchOptions::default()
    };
    Ok(search_cycles(p, &opts)?.cycles)
}

/// The first of [`find_robust_cycles`] (shortest, then most slack, ccw first), or `None`
/// (always `None` for obtuse and right triangles).
///
/// # Errors
/// As [`find_robust_cycles`].
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, cycle::find_robust_cycle};
/// let right = Polygon::new(&[[0.0, 0.0], [4.0, 0.0], [0.0, 3.0]]).unwrap();
/// assert!(find_robust_cycle(&right, 9).unwrap().is_none());
/// ```
pub fn find_robust_cycle(p: &Polygon, max_length: usize) -> Result<Option<RobustCycle>> {
    Ok(find_robust_cycles(p, max_length)?.into_iter().next())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn canonical_rotation_and_powers() {
        for powers in [true, false] {
            assert!(canonical(&[0, 4, 2], powers));
            assert!(!canonical(&[4, 2, 0], powers));
            // a power, listed as a walk of its own unless powers are off
            assert_eq!(canonical(&[0, 2, 1, 0, 2, 1], powers), powers);
            assert!(!canonical(&[2, 1, 0, 2, 1, 0], powers));
            assert!(canonical(&[0, 2, 0, 3], powers));
            assert!(!canonical(&[0, 3, 0, 2], powers));
        }
    }

    /// Small lattice polygons with ties: convex hulls of random points of a small grid
    /// (parallel edges, right angles, equal lengths) and star-shaped non-convex ones.
    pub(crate) fn lattice_polygons(count: usize, seed: u64) -> Vec<Polygon> {
        let mut rng = crate::random::SplitMix64::new(seed);
        let mut out = Vec::new();
        while out.len() < count {
            let g = 3 + rng.below(8) as i64;
            let k = 3 + rng.below(14) as usize;
            let pts: Vec<(i64, i64)> = (0..k)
                .map(|_| (rng.below(g as u64) as i64, rng.below(g as u64) as i64))
                .collect();
            let ring: Vec<(i64, i64)> = if rng.coin() {
                hull(pts)
            } else {
                // star-shaped around the centre of the grid, by exact angle order
                let c = (g - 1, g - 1); // doubled coordinates of the centre
                let mut q: Vec<(i64, i64)> = pts.iter().map(|&(x, y)| (2 * x, 2 * y)).collect();
                q.retain(|&v| v != c);
                q.sort_by(|&a, &b| {
                    let (a, b) = ((a.0 - c.0, a.1 - c.1), (b.0 - c.0, b.1 - c.1));
                    let half = |v: (i64, i64)| v.1 < 0 || (v.1 == 0 && v.0 < 0);
                    half(a).cmp(&half(b)).then((b.0 * a.1 - a.0 * b.1).cmp(&0))
                });
                q.dedup();
                q
            };
            let v: Vec<[f64; 2]> = ring.iter().map(|&(x, y)| [x as f64, y as f64]).collect();
            if let Ok(p) = Polygon::new(&v) {
                out.push(p);
            }
        }
        out
    }

    fn hull(pts: Vec<(i64, i64)>) -> Vec<(i64, i64)> {
        crate::random::lattice_hull(&pts)
    }

    #[test]
    fn small_continuation_test_equals_tarjan() {
        let mut polys = lattice_polygons(3000, 11);
        for n in 3..=16 {
            for seed in 0..100 {
                let v = crate::random::random_convex_polygon(n, seed).unwrap();
                polys.push(Polygon::new(&v).unwrap());
            }
        }
        let (mut cyclic, mut edge_checked) = (0, 0);
        for p in &polys {
            let pairs = strict_pairs_of(p).unwrap();
            let ordered = ordered_pairs(&pairs);
            if ordered.is_empty() || ordered.len() > SMALL_GRAPH {
                continue;
            }
            let (cout, cto) = continuation_graph(p, &ordered);
            let (comp, sizes) = tarjan(ordered.len(), &cout, &|a| cto[a] as usize);
            let acyclic = (0..ordered.len()).all(|v| sizes[comp[v] as usize] <= 1);
            assert_eq!(
                small_continuation_acyclic(p, &ordered),
                (acyclic, cto.len())
            );
            // the test on the edge digraph: the same answers, and the same cheapness
            let mut sq_deg = 0usize;
            for e in 0..p.n() {
                let d = ordered.iter().filter(|&&(i, _)| i as usize == e).count();
                sq_deg += d * d;
            }
            let cheap = sq_deg <= 16 * ordered.len() + 1024;
            let got = edge_continuation(p, &pairs).unwrap();
            assert_eq!(got.0, cheap);
            if cheap {
                assert_eq!(got, (true, acyclic, cto.len()));
            }
            edge_checked += 1;
            let (mut s1, mut s2) = ([0u64; SMALL_GRAPH], [0u64; SMALL_GRAPH]);
            let a2 = continuation_masks_searched(p, &ordered, &mut s2);
            if let Some(a1) = continuation_masks(p, &ordered, &mut s1) {
                assert_eq!((a1, s1), (a2, s2));
            }
            cyclic += usize::from(!acyclic);
        }
        assert!(
            cyclic > 100 && edge_checked > 3000,
            "{cyclic} {edge_checked}"
        );
    }

    /// The mask test of the step graph equals Tarjan's (some component of two or more
    /// nodes), on the step graphs of lattice and random polygons.
    #[test]
    fn small_step_graph_test_equals_tarjan() {
        let mut polys = lattice_polygons(2000, 17);
        for n in 3..=12 {
            for seed in 0..150 {
                let v = crate::random::random_convex_polygon(n, 500 + seed).unwrap();
                polys.push(Polygon::new(&v).unwrap());
            }
        }
        let (mut cyclic, mut acyclic) = (0, 0);
        for p in &polys {
            let ctx = Ctx::new(p, crate::numeric::radical::DEFAULT_WORK_BUDGET);
            let pairs = strict_pairs_of(p).unwrap();
            let g = super::super::step_graph::build_graph(&ctx, &pairs);
            if g.nodes.is_empty() || g.nodes.len() > SMALL_GRAPH {
                continue;
            }
            let (comp, sizes) = tarjan(g.nodes.len(), &g.out, &|a| g.arcs[a].to as usize);
            let want = (0..g.nodes.len()).all(|v| sizes[comp[v] as usize] <= 1);
            assert_eq!(step_graph_acyclic_small(&g), want);
            if want {
                acyclic += 1;
            } else {
                cyclic += 1;
            }
        }
        assert!(cyclic > 50 && acyclic > 50, "{cyclic} {acyclic}");
    }

    #[test]
    fn filtered_det_and_dot_signs_are_exact() {
        use crate::cycle::quantity::{det_sign, dot_sgn};
        use crate::predicates::{cross_sign, dot_sign};
        let mut polys = lattice_polygons(500, 5);
        // nearly parallel and nearly perpendicular edges one ulp off exact ties
        let e = f64::EPSILON;
        for v in [
            vec![[0.0, 0.0], [1.0, 0.0], [1.0 + e, 1.0], [0.0, 1.0 - e]],
            vec![[0.0, 0.0], [3.0, 1.0 + 2.0 * e], [3.0, 4.0], [0.1, 0.3]],
            vec![[1e-3, 0.0], [1.0, 1e-3 + e], [1.0, 1.0], [1e-3 + e, 1.0]],
        ] {
            polys.push(Polygon::new(&v).unwrap());
        }
        for p in &polys {
            for a in 0..p.n() {
                for b in 0..p.n() {
                    let (a0, a1) = p.edge(a);
                    let (b0, b1) = p.edge(b);
                    assert_eq!(det_sign(p, a, b), cross_sign(a0, a1, b0, b1));
                    assert_eq!(dot_sgn(p, a, b), dot_sign(a0, a1, b0, b1));
                }
            }
        }
    }

    #[test]
    fn tarjan_finds_cycles() {
        // 0 -> 1 -> 2 -> 0, 2 -> 3
        let out = [0u32, 1, 2, 4, 4];
        let to = [1usize, 2, 0, 3];
        let (comp, sizes) = tarjan(4, &out, &|a| to[a]);
        assert_eq!(comp[0], comp[1]);
        assert_eq!(comp[1], comp[2]);
        assert_ne!(comp[2], comp[3]);
        assert_eq!(sizes[comp[0] as usize], 3);
        assert_eq!(sizes[comp[3] as usize], 1);
    }
}
