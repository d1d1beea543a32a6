//! The convex method of SPEC 5: band ranges by galloping binary search, and the mutual pairs
//! by an offline sweep over an ordered set. O(n log n + k) for k pairs, output-sensitive.
//!
//! For a strictly convex polygon, edge `e_j` meets the band of `e_i` (the points projecting
//! onto `e_i`) iff `e_j` is a neighbour of `e_i` or lies in one contiguous circular range
//! `R_i`: with `val(v) = (v - v_i)·d_i` and `D = |d_i|^2`, `R_i` runs from the edge entering
//! the first vertex `v_k` (k = i+2, ..., i) with `val(v_k) <= D` to the edge leaving the last
//! vertex `v_k` (k = i+1, ..., i-1) with `val(v_k) >= 0`. Along those sequences the tests are
//! monotone (`val` rises to its maximum, falls to its minimum and rises back to 0 at `v_i`),
//! so each end is found by a binary search; both tests are non-strict (an exit exactly at a
//! vertex belongs to both its edges). The search gallops from the previous edge's answer, so a
//! polygon whose ranges advance smoothly costs O(1) per edge, and any polygon O(log n).
//!
//! Literal pairs are the neighbours plus the mutual pairs `j in R_i, i in R_j`. Offsets are
//! stored with the neighbours stripped, as `R'_i = [i + lo_i, i + hi_i]` (mod n) with
//! `2 <= lo_i`, `hi_i <= n - 2`. A pair `i < j` has `j` in the unwrapped part of `R'_i`
//! (positions up to `n - 1`) and `i` in the wrapped part of `R'_j` (positions from `n` on, taken
//! mod n, all below `j`). The sweep over `i` keeps `{j : i in wrapped R'_j}` in an ordered set
//! of indices (a 64-ary bit tree: insert, remove and successor in O(log_64 n)) and lists the
//! members inside the unwrapped `R'_i`: n insertions, n removals, n successor queries plus one
//! per pair. Queries of at most 16 candidates are answered by testing each candidate directly
//! (O(1) each, and no sweep at all when every query is short, as on random polygons); the
//! sweep runs only when some band holds more, and answers only those long queries.
//!
//! On a well-scaled polygon ([`crate::Polygon::is_well_scaled`]) the two searches of an edge
//! are first answered by one branch-free window of [`WINDOW`] vertices from the previous
//! edge's answer, then by a wider window of [`WIDE_WINDOW`], then by two short walks, and
//! only then by the galloping searches: every evaluation there is the plain f64 value of
//! `(w - a)·(b - a)` compared with thresholds certified once per edge from the coordinate
//! extents (Shewchuk's static bound with the magnitude bounded by the extents; derivation at
//! [`walk_edge`]); a value between its thresholds hands the edge to the exact searches. The
//! answers are exactly those of the galloping searches. Each chunk is cut into [`LANES`] runs
//! of consecutive edges stepped in turn: an edge's window depends on its previous edge's
//! answer, and the lanes' independent chains overlap in the processor.
//!
//! Edges are processed in parallel chunks (rayon) of 2^15: the ranges chunk by chunk, the
//! pairs chunk by chunk (a branch-free first pass lists the candidates from the ranges alone,
//! then each passes the caller's filter, such as the strict test), concatenated in order.

use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::polygon::Polygon;
use crate::predicates::CCW_ERRBOUND_A;
use rayon::prelude::*;

/// Stripped band ranges of every edge: edge `i`'s non-neighbour band edges are
/// `i + lo[i] ..= i + hi[i]` (mod n), empty when `lo[i] > hi[i]`.
pub(crate) struct BandRanges {
    pub(crate) lo: Vec<u32>,
    pub(crate) hi: Vec<u32>,
    /// `acute[i] == 1` when `d_i · d_{i+1} < 0` (exact): the angle at `v_{i+1}` is acute, so
    /// the neighbours `e_i`, `e_{i+1}` are a strict pair.
    pub(crate) acute: Vec<u8>,
    /// False when every band has `hi[i] - lo[i] < SCAN_LIMIT` (then no query of the listing
    /// is long); true when some band may be longer.
    pub(crate) maybe_long: bool,
}

/// Steps probed one by one from the hint before the search starts galloping.
const LINEAR_PROBES: usize = 4;

/// First `o` in `[lo, hi]` with `pred(o)`, for `pred` monotone (false then true); `hi + 1`
/// when there is none. Probes the neighbours of `hint` one by one, then gallops: O(log
/// |answer - hint|) evaluations, and few unpredictable branches when the answer is near.
#[inline(always)]
fn gallop_first(lo: usize, hi: usize, hint: usize, mut pred: impl FnMut(usize) -> bool) -> usize {
    if lo > hi {
        return lo;
    }
    let h = hint.clamp(lo, hi);
    // invariant of the final search: every o < a is false, b is true or hi + 1
    let (mut a, mut b);
    if pred(h) {
        b = h;
        for _ in 0..LINEAR_PROBES {
            if b == lo || !pred(b - 1) {
                return b;
            }
            b -= 1;
        }
        a = lo;
        let mut step = 2usize;
        while b > lo {
            let c = b.saturating_sub(step).max(lo);
            if pred(c) {
                b = c;
                step = step.saturating_mul(2);
            } else {
                a = c + 1;
                break;
            }
        }
    } else {
        a = h + 1;
        for _ in 0..LINEAR_PROBES {
            if a > hi {
                return a;
            }
            if pred(a) {
                return a;
            }
            a += 1;
        }
        b = hi + 1;
        let mut step = 2usize;
        while a <= hi {
            let c = (a - 1).saturating_add(step).min(hi);
            if pred(c) {
                b = c;
                break;
            }
            a = c + 1;
            step = step.saturating_mul(2);
        }
    }
    while a < b {
        let mid = a + (b - a) / 2;
        if pred(mid) {
            b = mid;
        } else {
            a = mid + 1;
        }
    }
    a
}

/// Exact sign of `(w - o)·d` where `d = fl(b - a)` was computed from the edge `a b` exactly as
/// [`dot_sign`] computes it: the same certified filter, with the edge direction hoisted out of
/// the search loops; the exact fallback is [`crate::predicates::dot_sign`].
///
/// With `WELL_SCALED` (every nonzero coordinate in [`crate::polygon::WELL_SCALED_RANGE`]) the
/// magnitude checks are skipped: nonzero differences of such floats lie in `[2^-352, 2^301]`,
/// so no product can underflow or overflow and Shewchuk's bound holds as it stands.
#[inline(always)]
fn edge_dot_sign<const WELL_SCALED: bool>(
    a: &Point,
    b: &Point,
    d: (f64, f64),
    o: &Point,
    w: &Point,
) -> i8 {
    let p1 = d.0 * (w.x - o.x);
    let p2 = d.1 * (w.y - o.y);
    let s = p1 + p2;
    let mag = p1.abs() + p2.abs();
    let decided = if WELL_SCALED {
        s.abs() > CCW_ERRBOUND_A * mag
    } else {
        super::filter::static_bound_decides(s, mag)
    };
    if decided {
        return if s > 0.0 { 1 } else { -1 };
    }
    exact_dot_sign(a, b, o, w)
}

/// The exact fallback, kept out of the search loops.
#[cold]
#[inline(never)]
fn exact_dot_sign(a: &Point, b: &Point, o: &Point, w: &Point) -> i8 {
    crate::predicates::dot_sign(a, b, o, w)
}

/// Edges per parallel work item (and the size below which everything runs on one thread).
pub(crate) const CHUNK: usize = 1 << 15;

/// Edges from which a polygon's passes are split over two work items at least (below it one
/// thread does everything: the work, about 20 ns per edge, would not pay for the hand-off).
const PARALLEL_MIN: usize = 1 << 10;

/// The work-item size for `n` edges: [`CHUNK`], or half the edges between [`PARALLEL_MIN`]
/// and `2 CHUNK` (so that the two cores share mid-sized polygons too), or all of them.
fn chunk_size(n: usize) -> usize {
    if n < PARALLEL_MIN {
        n.max(1)
    } else {
        n.div_ceil(2).min(CHUNK)
    }
}

/// The stripped band range of every edge of a strictly convex polygon (counter-clockwise).
/// Chunks of [`chunk_size`] edges run in parallel (rayon); each chunk's first search starts from
/// the middle, the others from the previous edge's answers.
pub(crate) fn band_ranges(p: &Polygon) -> Result<BandRanges> {
    let ext = p.is_well_scaled().then(|| p.extents());
    band_ranges_with(p.vertices(), chunk_size(p.n()), ext)
}

/// [`band_ranges`] with chunks of `chunk` edges (any `chunk >= 1` gives the same ranges).
#[cfg(test)]
fn band_ranges_chunked(v: &[Point], chunk: usize, well_scaled: bool) -> Result<BandRanges> {
    band_ranges_with(v, chunk, well_scaled.then(|| extents(v)))
}

/// [`band_ranges`] of the vertices `v` with chunks of `chunk` edges; `ext` the extents of a
/// well-scaled polygon ([`Polygon::extents`]), None for the generic searches.
fn band_ranges_with(v: &[Point], chunk: usize, ext: Option<(f64, f64)>) -> Result<BandRanges> {
    let (well_scaled, ext) = (ext.is_some(), ext.unwrap_or((0.0, 0.0)));
    let n = v.len();
    if n > u32::MAX as usize / 2 {
        return Err(Error::InvalidInput(format!(
            "the convex pairing method supports at most 2^31 edges, got {n}"
        )));
    }
    let mut lo = vec![0u32; n];
    let mut hi = vec![0u32; n];
    let mut acute = vec![0u8; n];
    let maybe_long = if n > chunk {
        lo.par_chunks_mut(chunk)
            .zip(hi.par_chunks_mut(chunk))
            .zip(acute.par_chunks_mut(chunk))
            .enumerate()
            .map(|(c, ((lo, hi), acute))| {
                ranges_of_chunk(v, c * chunk, lo, hi, acute, well_scaled, ext)
            })
            .reduce(|| false, |a, b| a | b)
    } else {
        ranges_of_chunk(v, 0, &mut lo, &mut hi, &mut acute, well_scaled, ext)
    };
    Ok(BandRanges {
        lo,
        hi,
        acute,
        maybe_long,
    })
}

/// The stripped ranges of edges `first .. first + lo.len()`; returns whether some band of
/// the chunk may be long ([`BandRanges::maybe_long`]).
///
/// With offsets relative to edge `i`, `sigma_i` is the first `o` in `[2, n - 1]` with
/// `val_i(v_{i+o}) <= D_i` (`n` if none) and `tau_i + 1` the first with `val_i(v_{i+o}) < 0`.
/// The first edge of the chunk searches from the middle; each later search gallops from the
/// previous edge's answer (a band's ends move little from one edge to the next, even where
/// the band holds Θ(n) edges, as on the pizza slice) within bounds proven from it:
/// - `tau_i + 1 >= sigma_{i-1} - 1`: the vertices before `s_{i-1}` (absolute) lie beyond the
///   perpendicular of `e_{i-1}` at `v_i`, `(w - v_i)·d_{i-1} > 0`, and inside the polygon, left
///   of `e_i`; such a `w` makes an angle in `[alpha, pi/2)` with `d_{i-1}`, where `alpha` is the
///   exterior angle at `v_i`, so `(w - v_i)·d_i >= 0`: `val_i(w) >= 0`;
/// - `sigma_i <= tau_i + 1`: vertices before `s_i` have `val_i > D_i >= 0`.
///
/// (Searching from those bounds alone is slower on the pizza slice, whose crust edges have
/// bands of Θ(n) edges between the bound and the answer.)
fn ranges_of_chunk(
    v: &[Point],
    first: usize,
    lo: &mut [u32],
    hi: &mut [u32],
    acute: &mut [u8],
    well_scaled: bool,
    ext: (f64, f64),
) -> bool {
    if well_scaled {
        ranges_of_chunk_walk(v, first, lo, hi, acute, ext)
    } else {
        ranges_of_chunk_impl(v, first, lo, hi, acute)
    }
}

/// [`ranges_of_chunk`] for a well-scaled polygon: each edge after the chunk's first by
/// [`window_edge`], where it gives up by [`walk_or_search`] (the walks of [`walk_edge`], then
/// the galloping searches of [`search_edge`], which also answer the chunk's first edge).
///
/// The acute flags come from `sigma`: `sigma_i = 2` exactly when `val_i(v_{i+2}) <= D_i`,
/// i.e. `(v_{i+2} - v_{i+1})·d_i <= 0`, so `sigma_i > 2` proves `d_i·d_{i+1} > 0` (not
/// acute) and only edges with `sigma_i = 2` (at most 7: a convex polygon has at most 3 acute
/// and 4 right angles) evaluate [`acute_between`].
fn ranges_of_chunk_walk(
    v: &[Point],
    first: usize,
    lo: &mut [u32],
    hi: &mut [u32],
    acute: &mut [u8],
    ext: (f64, f64),
) -> bool {
    let n = v.len();
    let m = lo.len().min(hi.len()).min(acute.len());
    if m == 0 {
        return false;
    }
    // the lanes: LANES runs of consecutive edges, stepped in turn (each lane's answers depend
    // on its previous edge's only, so the lanes' dependency chains overlap in the core); the
    // last lane also takes the remainder
    let len = if m >= LANES * 2 { m / LANES } else { m };
    let lanes = if len < m { LANES } else { 1 };
    let wrap = |k: usize| if k >= n { k - n } else { k };
    let mut state = [(0usize, 0usize, Point::new(0.0, 0.0)); LANES];
    let mut long = false;
    for (l, st) in state.iter_mut().enumerate().take(lanes) {
        let k = l * len;
        let (sigma, tau1) = search_edge::<true>(v, first + k, None);
        long |= store_range(
            v,
            &mut lo[k],
            &mut hi[k],
            &mut acute[k],
            first + k,
            sigma,
            tau1,
        );
        *st = (sigma, tau1, v[wrap(first + k + 1)]);
    }
    let mut step = |k: usize, st: &mut (usize, usize, Point)| {
        long |= window_step(v, first, k, st, ext, lo, hi, acute)
    };
    if lanes == LANES {
        for t in 1..len {
            let [s0, s1, s2, s3] = &mut state;
            step(t, s0);
            step(len + t, s1);
            step(2 * len + t, s2);
            step(3 * len + t, s3);
        }
    } else {
        for (l, st) in state.iter_mut().enumerate().take(lanes) {
            for t in 1..len {
                step(l * len + t, st);
            }
        }
    }
    // the remainder, after the last lane's run
    let last = &mut state[lanes - 1];
    for k in lanes * len..m {
        step(k, last);
    }
    long
}

/// One edge (`first + k`) of a lane of [`ranges_of_chunk_walk`]: its range from the lane's
/// state `(sigma, tau1, start vertex)` of the previous edge, which it then replaces. Returns
/// whether the band may be long ([`BandRanges::maybe_long`]).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn window_step(
    v: &[Point],
    first: usize,
    k: usize,
    st: &mut (usize, usize, Point),
    ext: (f64, f64),
    lo: &mut [u32],
    hi: &mut [u32],
    acute: &mut [u8],
) -> bool {
    let n = v.len();
    let i = first + k;
    let (ps, pt, a) = *st;
    let b = v[if i + 1 == n { 0 } else { i + 1 }];
    let d = (b.x - a.x, b.y - a.y);
    let (sigma, tau1, long) =
        if let Some((sigma, tau1)) = window_edge::<WINDOW, 3>(v, i, &a, d, ext, ps, pt) {
            // the window gives 3 <= sigma <= tau1 <= n - 1 and tau1 - sigma < WINDOW <
            // SCAN_LIMIT: no neighbour to strip, not acute, not long
            lo[k] = (sigma - 1) as u32;
            hi[k] = (tau1 - 1) as u32;
            acute[k] = 0;
            (sigma, tau1, false)
        } else {
            let (sigma, tau1) = walk_or_search(v, i, &a, d, ext, ps, pt);
            let long = store_range(v, &mut lo[k], &mut hi[k], &mut acute[k], i, sigma, tau1);
            (sigma, tau1, long)
        };
    *st = (sigma, tau1, b);
    long
}

/// Lanes of [`ranges_of_chunk_walk`].
const LANES: usize = 4;

/// Stores edge `i`'s stripped range from `(sigma, tau1)`: `R_i` = offsets `[sigma - 1, tau1 -
/// 1]` without the neighbours (offsets 1 and n - 1), and its acute flag (see
/// [`ranges_of_chunk_walk`]); returns whether the band may be long.
#[inline(always)]
fn store_range(
    v: &[Point],
    lo: &mut u32,
    hi: &mut u32,
    acute: &mut u8,
    i: usize,
    sigma: usize,
    tau1: usize,
) -> bool {
    let n = v.len();
    *lo = (sigma - 1).max(2) as u32;
    *hi = (tau1 - 1).min(n - 2) as u32;
    *acute = if sigma == 2 { acute_at(v, i) } else { 0 };
    *hi >= *lo + SCAN_LIMIT as u32
}

/// The fallback of [`ranges_of_chunk_walk`] (out of line: it keeps the window loop small): a
/// wider window, the walks, the galloping searches.
#[inline(never)]
fn walk_or_search(
    v: &[Point],
    i: usize,
    a: &Point,
    d: (f64, f64),
    ext: (f64, f64),
    ps: usize,
    pt: usize,
) -> (usize, usize) {
    window_edge::<WIDE_WINDOW, 5>(v, i, a, d, ext, ps, pt)
        .or_else(|| walk_edge(v, i, a, d, ext, ps, pt))
        .unwrap_or_else(|| search_edge::<true>(v, i, Some((ps, pt))))
}

/// [`acute_between`] of edge `e` and the next (the rare edges with `sigma = 2`).
#[cold]
#[inline(never)]
fn acute_at(v: &[Point], e: usize) -> u8 {
    let n = v.len();
    let at = |k: usize| &v[k % n];
    let (p, q, r) = (at(e), at(e + 1), at(e + 2));
    acute_between::<true>(v, e, (q.x - p.x, q.y - p.y), (r.x - q.x, r.y - q.y))
}

fn ranges_of_chunk_impl(
    v: &[Point],
    first: usize,
    lo: &mut [u32],
    hi: &mut [u32],
    acute: &mut [u8],
) -> bool {
    let n = v.len();
    let m = lo.len();
    let wrap = |k: usize| if k >= n { k - n } else { k };
    let at = |k: usize| &v[wrap(k)];
    let mut long = false;
    let mut prev: Option<(usize, usize)> = None;
    let mut d_prev = (0.0, 0.0);
    for k in 0..m {
        let i = first + k;
        let (a, b) = (&v[i], at(i + 1));
        let d = (b.x - a.x, b.y - a.y);
        if k > 0 {
            acute[k - 1] = acute_between::<false>(v, i - 1, d_prev, d);
        }
        d_prev = d;
        let (sigma, tau1) = search_edge::<false>(v, i, prev);
        // R_i = offsets [sigma - 1, tau1 - 1]; strip the neighbours (offsets 1 and n - 1)
        lo[k] = (sigma - 1).max(2) as u32;
        hi[k] = (tau1 - 1).min(n - 2) as u32;
        long |= hi[k] >= lo[k] + SCAN_LIMIT as u32;
        prev = Some((sigma, tau1));
    }
    if m > 0 {
        let i = first + m; // the edge after the chunk
        let (a, b) = (at(i), at(i + 1));
        acute[m - 1] = acute_between::<false>(v, i - 1, d_prev, (b.x - a.x, b.y - a.y));
    }
    long
}

/// `(sigma_i, tau_i + 1)` of edge `i` by the galloping searches: from the middle for the
/// chunk's first edge (`prev` None), else from the previous edge's answers `prev` within the
/// bounds proven in [`ranges_of_chunk`].
#[inline(never)]
fn search_edge<const WELL_SCALED: bool>(
    v: &[Point],
    i: usize,
    prev: Option<(usize, usize)>,
) -> (usize, usize) {
    let n = v.len();
    let wrap = |k: usize| if k >= n { k - n } else { k };
    let at = |k: usize| &v[wrap(k)];
    let (a, b) = (&v[i], at(i + 1));
    let d = (b.x - a.x, b.y - a.y);
    // val(v_{i+o}) <= D, i.e. (v_{i+o} - v_{i+1})·d_i <= 0
    let within_end = |o: usize| edge_dot_sign::<WELL_SCALED>(a, b, d, b, at(i + o)) <= 0;
    // val(v_{i+o}) < 0
    let behind_start = |o: usize| edge_dot_sign::<WELL_SCALED>(a, b, d, a, at(i + o)) < 0;
    match prev {
        None => (
            gallop_first(2, n - 1, n / 2, within_end),
            gallop_first(2, n - 1, n / 2, behind_start),
        ),
        Some((ps, pt)) => {
            // first the static filter alone, with no branch on its verdict: an undecided
            // evaluation only sets `undecided`, and the search is then redone exactly
            let undecided = std::cell::Cell::new(false);
            let fast = |o: &Point, w: &Point| {
                let (s, ok) = filtered_dot::<WELL_SCALED>(d, o, w);
                undecided.set(undecided.get() | !ok);
                s
            };
            let low = (ps - 1).max(2);
            // tau1 >= ps - 1; the hint is the previous tau1
            let tau1 = gallop_first(low, n - 1, pt - 1, |o| fast(a, at(i + o)) < 0.0);
            // sigma <= tau1; the hint is the previous sigma
            let sigma = gallop_first(2, tau1 - 1, ps - 1, |o| fast(b, at(i + o)) <= 0.0);
            if undecided.get() {
                let tau1 = gallop_first(low, n - 1, pt - 1, behind_start);
                (gallop_first(2, tau1 - 1, ps - 1, within_end), tau1)
            } else {
                (sigma, tau1)
            }
        }
    }
}

/// Vertices of the window of [`window_edge`].
const WINDOW: usize = 12;

/// The certified thresholds of [`walk_edge`] for edge direction `d`: `[D_lo, D_hi, -B, B]`
/// (`fl(X) < D_lo` certifies `X < D`, `fl(X) > D_hi` certifies `X > D`, and `-B`, `B` the
/// same for 0).
#[inline(always)]
fn thresholds(d: (f64, f64), ext: (f64, f64)) -> [f64; 4] {
    let dd = d.0 * d.0 + d.1 * d.1;
    let bound = (2.0 * CCW_ERRBOUND_A) * (d.0.abs() * ext.0 + d.1.abs() * ext.1);
    let slack = 4.0 * f64::EPSILON; // 8u
    [
        (dd - slack * dd) - 2.0 * bound,
        (dd + slack * dd) + 2.0 * bound,
        -bound,
        bound,
    ]
}

/// `fl(X(w))` (as in [`walk_edge`]) for the vertices `w`, no branch.
#[inline(always)]
fn window_values<const W: usize>(w: &[Point; W], a: &Point, d: (f64, f64)) -> [f64; W] {
    let mut x = [0.0; W];
    for (x, p) in x.iter_mut().zip(w) {
        *x = d.0 * (p.x - a.x) + d.1 * (p.y - a.y);
    }
    x
}

/// How many of `x` are above `t[0]` and above `t[1]` (no branch; two lanes per threshold,
/// so the comparisons run on packed pairs of values).
#[inline(always)]
fn counts_above<const W: usize>(x: &[f64; W], t: [f64; 2]) -> [usize; 2] {
    let (mut cs, mut ct) = ([0u64; 2], [0u64; 2]);
    for pair in x.chunks_exact(2) {
        for l in 0..2 {
            cs[l] += (pair[l] > t[0]) as u64;
        }
        for l in 0..2 {
            ct[l] += (pair[l] > t[1]) as u64;
        }
    }
    [(cs[0] + cs[1]) as usize, (ct[0] + ct[1]) as usize]
}

/// `(sigma_i, tau_i + 1)` as [`walk_edge`] defines them, from one branch-free window of
/// `W` consecutive offsets starting `BACK` before the previous `sigma` (as an offset from
/// `i`), or None when the window does not certify both.
///
/// For each test the offsets whose values lie certainly on the false side (thresholds of
/// [`thresholds`]) are counted, `z`; when offset `z` of the window is certainly true, the
/// `z` certainly false offsets all precede it (the exact tests are monotone along the
/// window), so they are the offsets `0 .. z` and `z` is the first true offset, the first of
/// all when `z > 0` or the window starts at offset 2 (the first of the test). For `X < 0`
/// the offsets before `fs` are false (`X > D > 0`).
///
/// The window has `W` offsets from `s = ps - 1 - BACK` (`BACK` before the previous `sigma`);
/// `(W, BACK)` is `(WINDOW, 3)` first, then `(WIDE_WINDOW, 5)` where that gives up.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn window_edge<const W: usize, const BACK: usize>(
    v: &[Point],
    i: usize,
    a: &Point,
    d: (f64, f64),
    ext: (f64, f64),
    ps: usize,
    pt: usize,
) -> Option<(usize, usize)> {
    let n = v.len();
    // the window starts at offset s = ps - 1 - BACK >= 3 (the rare edges with ps < BACK + 4
    // take the fallback) and ends at s + W - 1 <= n - 1 without wrapping around vertex n - 1
    if ps < BACK + 4 {
        return None;
    }
    let s = ps - 1 - BACK;
    let k = if i + s >= n { i + s - n } else { i + s };
    if (pt - ps > SHORT_BAND) | (k + W > n) | (s + W > n) {
        return None;
    }
    let x = window_values::<W>(v[k..k + W].try_into().ok()?, a, d);
    let [end_yes, end_no, start_yes, start_no] = thresholds(d, ext);
    // the offsets certainly false for each test; with the offset right after them certainly
    // true, they are exactly the offsets before the first true (the exact tests are
    // monotone: every certainly false offset precedes every certainly true one); zs > 0
    // (one certainly false offset first) makes the first true of the window the first of all
    let [zs, zt] = counts_above(&x, [end_no, start_no]);
    if (zs == 0) | (zt >= W) {
        return None;
    }
    // zs <= zt (X > D implies X > 0, and the thresholds are ordered likewise)
    if !((x[zs] < end_yes) & (x[zt] < start_yes)) {
        return None;
    }
    let (fs, ft) = (s + zs, s + zt);
    let low = ps - 1;
    let tau1 = ft.max(low);
    Some((fs.min(tau1), tau1))
}

/// Vertices of the second window of [`window_edge`].
const WIDE_WINDOW: usize = 16;

/// Steps [`walk_first`] takes at most (then the galloping searches take over).
const MAX_STEPS: usize = 24;

/// Bands (previous edge's `tau1 - sigma`) up to this length: the second walk continues from
/// the first answer; longer bands (the pizza slice's crust): from the previous `tau1`.
const SHORT_BAND: usize = 8;

/// `(sigma_i, tau_i + 1)` of edge `i = a b` (`d = fl(b - a)`) of a well-scaled polygon by two
/// short walks from the previous edge's answers `(ps, pt)`, or None where a walk gives up.
///
/// With `X(w) = (w - a)·(b - a)` and `D = |b - a|^2` exactly, `sigma` is the first offset `o`
/// in `[2, n - 1]` with `X(v_{i+o}) <= D` (`fs`) and `tau1` the first with `X < 0` (`ft`, at
/// least `fs` since `X < 0` implies `X <= D`), at least the proven bound `max(ps - 1, 2)`
/// ([`ranges_of_chunk`]); along offsets `2 ..= n - 1` both tests are monotone, false then
/// true (`X` rises to its maximum, falls to its minimum and rises back to 0 at `v_i`; the one
/// exception, `X = 0` at `v_{i-1}` when the angle at `v_i` is right, is a false after the
/// trues and moves no first true). So [`walk_first`] certifies a first true by two
/// neighbouring offsets, one certainly false and one certainly true.
///
/// Values are finite (well-scaled coordinates, products below 2^602), so `x >= t` is the
/// negation of `x < t`. Each evaluation is `fl(X) = fl(fl(dx fl(wx - ax)) + fl(dy fl(wy -
/// ay)))` against
/// thresholds certified once per edge from the coordinate extents `ext = (fl(xmax - xmin),
/// fl(ymax - ymin))` ([`extents`]): every rounded difference has `|fl(wx - ax)| <= ext.0`
/// (rounding is monotone), so Shewchuk's magnitude `fl(|p1| + |p2|)` of every evaluation is
/// at most `M = fl(fl(|dx| ext.0) + fl(|dy| ext.1))`, and `|fl(X) - X| <= B = fl(2 C M)`
/// ([`CCW_ERRBOUND_A`] `= C`, with a factor 2 of slack; well-scaled input has no underflow or
/// overflow). With `D~ = fl(fl(dx^2) + fl(dy^2))`, `|D~ - D| <= ((1 + u)^4 - 1) D <= 4.02 u
/// D~`; the thresholds `fl(fl(D~ - 8u D~) - 2B) <= D~ - 4.02 u D~ - B` and `fl(fl(D~ + 8u
/// D~) + 2B) >= D~ + 4.02 u D~ + B` (each rounding moves them by at most `u` of their
/// magnitude, absorbed by the slack) certify `X < D` and `X > D`, and `-B`, `B` certify `X <
/// 0` and `X > 0`. A value between its thresholds stops the walk.
#[inline(always)]
fn walk_edge(
    v: &[Point],
    i: usize,
    a: &Point,
    d: (f64, f64),
    ext: (f64, f64),
    ps: usize,
    pt: usize,
) -> Option<(usize, usize)> {
    let n = v.len();
    let [end_lo, end_hi, _, bound] = thresholds(d, ext);
    let x_at = |k: usize| {
        let w = &v[k];
        d.0 * (w.x - a.x) + d.1 * (w.y - a.y)
    };
    let wrap = |k: usize| if k >= n { k - n } else { k };
    let low = (ps - 1).max(2);
    let k = wrap(i + low);
    // the common case: a window of vertices around the hint that needs no wrap-around and
    // no bounds checks (the same walks as below)
    if pt - ps <= SHORT_BAND
        && k >= MAX_STEPS
        && k + 2 * MAX_STEPS < n
        && low >= 2 + MAX_STEPS
        && low + 2 * MAX_STEPS < n
    {
        let w = &v[k - MAX_STEPS..=k + 2 * MAX_STEPS];
        let x_at = |j: usize| {
            let p = &w[j];
            d.0 * (p.x - a.x) + d.1 * (p.y - a.y)
        };
        let mut j = MAX_STEPS;
        let mut x = x_at(j);
        if x < end_lo {
            loop {
                if j == 0 {
                    return None;
                }
                let xp = x_at(j - 1);
                if xp > end_hi {
                    break;
                }
                if xp >= end_lo {
                    return None;
                }
                (j, x) = (j - 1, xp);
            }
        } else if x > end_hi {
            loop {
                j += 1;
                if j > 2 * MAX_STEPS {
                    return None;
                }
                x = x_at(j);
                if x < end_lo {
                    break;
                }
                if x <= end_hi {
                    return None;
                }
            }
        } else {
            return None;
        }
        let js = j;
        while x >= -bound {
            if x <= bound || j == 3 * MAX_STEPS {
                return None;
            }
            j += 1;
            x = x_at(j);
        }
        let (fs, ft) = (low + js - MAX_STEPS, low + j - MAX_STEPS);
        let tau1 = ft.max(low);
        return Some((fs.min(tau1), tau1));
    }
    let (fs, kf, xf) = walk_first(&x_at, n, low, k, x_at(k), 2, end_lo, end_hi)?;
    let (ft, _, _) = if pt - ps <= SHORT_BAND {
        walk_first(&x_at, n, fs, kf, xf, fs, -bound, bound)?
    } else {
        let o = (pt - 1).max(fs);
        let k = wrap(i + o);
        walk_first(&x_at, n, o, k, x_at(k), fs, -bound, bound)?
    };
    let tau1 = ft.max(low);
    Some((fs.min(tau1), tau1))
}

/// The first offset in `[floor, n - 1]` where a monotone test (false then true) is true,
/// walking from offset `o` (vertex `k`, value `x`): certainly true when the value is below
/// `yes`, certainly false above `no`. Returns the offset, its vertex and value; None when a
/// value is undecided, no offset up to `n - 1` is true, or after [`MAX_STEPS`] steps. The
/// offset before `floor` must be false (or `floor` the first offset of the test).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn walk_first(
    x_at: &impl Fn(usize) -> f64,
    n: usize,
    mut o: usize,
    mut k: usize,
    mut x: f64,
    floor: usize,
    yes: f64,
    no: f64,
) -> Option<(usize, usize, f64)> {
    if x < yes {
        for _ in 0..MAX_STEPS {
            if o <= floor {
                return Some((o, k, x));
            }
            let kp = if k == 0 { n - 1 } else { k - 1 };
            let xp = x_at(kp);
            if xp > no {
                return Some((o, k, x));
            }
            if xp >= yes {
                return None;
            }
            (o, k, x) = (o - 1, kp, xp);
        }
    } else if x > no {
        for _ in 0..MAX_STEPS {
            if o >= n - 1 {
                return None;
            }
            o += 1;
            k = if k + 1 == n { 0 } else { k + 1 };
            x = x_at(k);
            if x < yes {
                return Some((o, k, x));
            }
            if x <= no {
                return None;
            }
        }
    }
    None
}

/// `(fl(xmax - xmin), fl(ymax - ymin))` over the vertices (chunks in parallel): the tests'
/// reference for [`Polygon::extents`].
#[cfg(test)]
fn extents(v: &[Point]) -> (f64, f64) {
    let fold = |c: &[Point]| {
        let mut b = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for p in c {
            b.0 = if p.x < b.0 { p.x } else { b.0 };
            b.1 = if p.x > b.1 { p.x } else { b.1 };
            b.2 = if p.y < b.2 { p.y } else { b.2 };
            b.3 = if p.y > b.3 { p.y } else { b.3 };
        }
        b
    };
    let join = |a: (f64, f64, f64, f64), b: (f64, f64, f64, f64)| {
        (a.0.min(b.0), a.1.max(b.1), a.2.min(b.2), a.3.max(b.3))
    };
    let b = if v.len() > CHUNK {
        v.par_chunks(CHUNK).map(fold).reduce(|| fold(&[]), join)
    } else {
        fold(v)
    };
    (b.1 - b.0, b.3 - b.2)
}

/// Is `d_e · d_{e+1} < 0` (an acute angle at `v_{e+1}`)? Exact; `d`, `d_next` are the f64
/// differences `fl(v_{e+1} - v_e)`, `fl(v_{e+2} - v_{e+1})`, as [`super::filter::dot_sign`]
/// computes them.
#[inline(always)]
fn acute_between<const WELL_SCALED: bool>(
    v: &[Point],
    e: usize,
    d: (f64, f64),
    d_next: (f64, f64),
) -> u8 {
    let p1 = d.0 * d_next.0;
    let p2 = d.1 * d_next.1;
    let s = p1 + p2;
    let mag = p1.abs() + p2.abs();
    let decided = if WELL_SCALED {
        s.abs() > CCW_ERRBOUND_A * mag
    } else {
        super::filter::static_bound_decides(s, mag)
    };
    if decided {
        return (s < 0.0) as u8;
    }
    exact_acute(v, e)
}

/// The exact fallback of [`acute_between`].
#[cold]
#[inline(never)]
fn exact_acute(v: &[Point], e: usize) -> u8 {
    let n = v.len();
    let at = |k: usize| &v[k % n];
    (crate::predicates::dot_sign(at(e), at(e + 1), at(e + 1), at(e + 2)) < 0) as u8
}

/// `(fl((w - o)·d), decided)`: the f64 value of [`edge_dot_sign`]'s expression and whether
/// the static filter certifies its sign (then the sign of the value is the exact sign).
#[inline(always)]
fn filtered_dot<const WELL_SCALED: bool>(d: (f64, f64), o: &Point, w: &Point) -> (f64, bool) {
    let p1 = d.0 * (w.x - o.x);
    let p2 = d.1 * (w.y - o.y);
    let s = p1 + p2;
    let mag = p1.abs() + p2.abs();
    let decided = if WELL_SCALED {
        s.abs() > CCW_ERRBOUND_A * mag
    } else {
        super::filter::static_bound_decides(s, mag)
    };
    (s, decided)
}

/// An ordered set of indices `0..n`: a 64-ary tree of bit words.
pub(crate) struct BitTree {
    levels: Vec<Vec<u64>>,
}

impl BitTree {
    pub(crate) fn new(n: usize) -> Self {
        let mut levels = Vec::new();
        let mut len = n.max(1);
        loop {
            let words = len.div_ceil(64);
            levels.push(vec![0u64; words]);
            if words == 1 {
                break;
            }
            len = words;
        }
        BitTree { levels }
    }

    #[inline]
    pub(crate) fn insert(&mut self, mut x: usize) {
        for level in self.levels.iter_mut() {
            let w = &mut level[x >> 6];
            let was_empty = *w == 0;
            *w |= 1u64 << (x & 63);
            if !was_empty {
                break;
            }
            x >>= 6;
        }
    }

    #[inline]
    pub(crate) fn remove(&mut self, mut x: usize) {
        for level in self.levels.iter_mut() {
            let w = &mut level[x >> 6];
            *w &= !(1u64 << (x & 63));
            if *w != 0 {
                break;
            }
            x >>= 6;
        }
    }

    /// The smallest member `>= x`.
    #[inline]
    pub(crate) fn next(&self, x: usize) -> Option<usize> {
        let mut lvl = 0;
        let mut x = x;
        loop {
            let level = self.levels.get(lvl)?;
            let wi = x >> 6;
            if wi >= level.len() {
                return None;
            }
            let w = level[wi] & (u64::MAX << (x & 63));
            if w != 0 {
                x = (wi << 6) | w.trailing_zeros() as usize;
                break;
            }
            // the next word of this level is the next bit of the level above
            x = wi + 1;
            lvl += 1;
        }
        while lvl > 0 {
            lvl -= 1;
            let w = self.levels[lvl][x];
            x = (x << 6) | w.trailing_zeros() as usize;
        }
        Some(x)
    }
}

/// The first pass of [`literal_pairs_chunked`] over edges `start .. end`: the pairs to ask
/// about, in `(i, j)` order, from the ranges alone (no calls): neighbours (with `acute_only`
/// those at an acute vertex), mutual candidates, and a [`LONG_QUERY`] marker for each long
/// query.
#[inline(never)]
fn asks_of_chunk(
    lo: &[u32],
    hi: &[u32],
    acute: &[u8],
    acute_only: bool,
    start: usize,
    end: usize,
    asks: &mut Vec<(u32, u32)>,
) {
    let n = lo.len();
    let (hi, acute) = (&hi[..n], &acute[..n]);
    let end = end.min(n);
    let start = start.min(end);
    // asks go to a small buffer without a branch on their outcome (the slot is written, the
    // count advances by the outcome), flushed into `asks` when nearly full
    let mut buf = [(0u32, 0u32); ASK_BUFFER];
    let mut w = 0usize;
    for i in start..end {
        if w > ASK_BUFFER - SHORT_PROBES - 3 {
            asks.extend_from_slice(&buf[..w]);
            w = 0;
        }
        buf[w] = (i as u32, i as u32 + 1);
        w += ((i + 1 < n) & (!acute_only | (acute[i] != 0))) as usize;
        let (l, h) = (lo[i] as usize, hi[i] as usize);
        let first = i + l;
        if (l <= h) & (first < n) {
            let stop = (i + h + 1).min(n);
            // i < j is in the wrapped part of R'_j: j + lo_j <= i + n <= j + hi_j
            let q = i + n;
            if stop - first <= SHORT_PROBES {
                // a fixed number of probes, those past the query masked off
                for t in 0..SHORT_PROBES {
                    let j = (first + t).min(n - 1);
                    let hit =
                        (first + t < stop) & (j + lo[j] as usize <= q) & (q <= j + hi[j] as usize);
                    buf[w] = (i as u32, j as u32);
                    w += hit as usize;
                }
            } else if stop - first > SCAN_LIMIT {
                buf[w] = (i as u32, LONG_QUERY);
                w += 1;
            } else {
                asks.extend_from_slice(&buf[..w]);
                w = 0;
                for j in first..stop {
                    if (j + lo[j] as usize <= q) & (q <= j + hi[j] as usize) {
                        asks.push((i as u32, j as u32));
                    }
                }
            }
        }
        if i == 0 && n >= 3 && (!acute_only || acute[n - 1] != 0) {
            buf[w] = (0, n as u32 - 1);
            w += 1;
        }
    }
    asks.extend_from_slice(&buf[..w]);
}

/// Slots of the buffer of [`asks_of_chunk`].
const ASK_BUFFER: usize = 256;

/// Queries of at most this many candidates are probed without branches in [`asks_of_chunk`].
const SHORT_PROBES: usize = 3;

/// The marker of a long query in the listing's first pass (edge indices are below 2^31).
const LONG_QUERY: u32 = u32::MAX;

/// Queries of at most this many edges are answered by scanning them (each candidate `j` is
/// tested directly for `i` in its wrapped range); longer ones by the ordered set.
const SCAN_LIMIT: usize = 16;

/// The insertion and removal events of the sweep's ordered set (CSR lists by position).
struct Events {
    start_at: Vec<u32>,
    start_list: Vec<u32>,
    end_at: Vec<u32>,
    end_list: Vec<u32>,
}

impl Events {
    /// `wrapped(j)`: the positions `(first, last)` of the wrapped part of `R'_j`, if any.
    fn new(n: usize, wrapped: impl Fn(usize) -> Option<(usize, usize)>) -> Events {
        let mut start_at = vec![0u32; n + 1];
        let mut end_at = vec![0u32; n + 1];
        for j in 0..n {
            if let Some((s, e)) = wrapped(j) {
                start_at[s] += 1;
                end_at[e + 1] += 1;
            }
        }
        let prefix = |c: &mut Vec<u32>| {
            let mut acc = 0u32;
            for x in c.iter_mut() {
                let here = *x;
                *x = acc;
                acc += here;
            }
        };
        prefix(&mut start_at);
        prefix(&mut end_at);
        let total = start_at[n] as usize;
        let mut start_list = vec![0u32; total];
        let mut end_list = vec![0u32; total];
        let mut sfill = start_at.clone();
        let mut efill = end_at.clone();
        for j in 0..n {
            if let Some((s, e)) = wrapped(j) {
                start_list[sfill[s] as usize] = j as u32;
                sfill[s] += 1;
                end_list[efill[e + 1] as usize] = j as u32;
                efill[e + 1] += 1;
            }
        }
        Events {
            start_at,
            start_list,
            end_at,
            end_list,
        }
    }

    /// Brings `set` from position `i - 1` to `i`: `{j : i in wrapped R'_j}`.
    #[inline]
    fn advance(&self, set: &mut BitTree, i: usize) {
        let ends = self.end_at[i] as usize..self.end_at[i + 1] as usize;
        for &j in &self.end_list[ends] {
            set.remove(j as usize);
        }
        let starts = self.start_at[i] as usize..self.start_at[i + 1] as usize;
        for &j in &self.start_list[starts] {
            set.insert(j as usize);
        }
    }
}

/// The literal pairs `i < j` of a strictly convex polygon with the given band ranges
/// (neighbours and mutual band pairs), each passed through `adjacent` (pairs of neighbours) or
/// `keep` (the others), which return the record to list or None; the records come in
/// increasing `(i, j)` order. With `acute_only`, `adjacent` is asked only about neighbours
/// meeting at an acute vertex ([`BandRanges::acute`]) and must return None for the others.
/// Chunks of edges run in parallel; long queries (more than [`SCAN_LIMIT`] candidates, as on
/// the pizza slice) are answered first by one sequential sweep over the ordered set, and their
/// pairs filtered in the chunks.
pub(crate) fn literal_pairs<T: Send>(
    r: &BandRanges,
    acute_only: bool,
    adjacent: impl Fn(usize, usize) -> Option<T> + Sync,
    keep: impl Fn(usize, usize) -> Option<T> + Sync,
) -> Vec<T> {
    literal_pairs_chunked(r, acute_only, adjacent, keep, chunk_size(r.lo.len()))
}

/// [`literal_pairs`] with chunks of `size` edges (any `size >= 1` gives the same list).
fn literal_pairs_chunked<T: Send>(
    r: &BandRanges,
    acute_only: bool,
    adjacent: impl Fn(usize, usize) -> Option<T> + Sync,
    keep: impl Fn(usize, usize) -> Option<T> + Sync,
    size: usize,
) -> Vec<T> {
    let n = r.lo.len();
    // the unwrapped part of R'_i: positions first..=last (all > i)
    let unwrapped = |i: usize| -> Option<(usize, usize)> {
        let (lo, hi) = (r.lo[i] as usize, r.hi[i] as usize);
        if lo > hi || i + lo >= n {
            return None;
        }
        Some((i + lo, (i + hi).min(n - 1)))
    };
    let is_long = |q: (usize, usize)| q.1 - q.0 >= SCAN_LIMIT;
    // the long queries first (one sequential sweep), as pairs (i, j) sorted; their records
    // are made in the parallel chunks below
    let long: Vec<(u32, u32)> = if r.maybe_long && (0..n).any(|i| unwrapped(i).is_some_and(is_long))
    {
        long_queries(r, &unwrapped, &is_long)
    } else {
        Vec::new()
    };
    let (lo, hi, acute) = (&r.lo[..n], &r.hi[..n], &r.acute[..n]);
    let chunk = |c: usize| -> Vec<T> {
        let start = c * size;
        let end = ((c + 1) * size).min(n);
        let mut asks: Vec<(u32, u32)> = Vec::new();
        asks_of_chunk(lo, hi, acute, acute_only, start, end, &mut asks);
        let mut out = Vec::new();
        // the long queries' pairs are sorted by i: one binary search per chunk, then a cursor
        let mut cursor = long.partition_point(|x| (x.0 as usize) < start);
        for (i, j) in asks {
            let (i, j) = (i as usize, j);
            if j == LONG_QUERY {
                while cursor < long.len() && (long[cursor].0 as usize) < i {
                    cursor += 1;
                }
                while cursor < long.len() && long[cursor].0 as usize == i {
                    if let Some(t) = keep(i, long[cursor].1 as usize) {
                        out.push(t);
                    }
                    cursor += 1;
                }
                continue;
            }
            let j = j as usize;
            let record = if j == i + 1 || (i == 0 && j == n - 1) {
                adjacent(i, j)
            } else {
                keep(i, j)
            };
            if let Some(t) = record {
                out.push(t);
            }
        }
        out
    };
    let chunks = n.div_ceil(size);
    let parts: Vec<Vec<T>> = if chunks > 1 {
        (0..chunks).into_par_iter().map(chunk).collect()
    } else {
        (0..chunks).map(chunk).collect()
    };
    if parts.len() == 1 {
        return parts.into_iter().next().unwrap_or_default();
    }
    let mut out = Vec::with_capacity(parts.iter().map(Vec::len).sum());
    for part in parts {
        out.extend(part);
    }
    out
}

/// The sweep over the ordered set, answering the long queries only: their pairs `(i, j)`.
fn long_queries(
    r: &BandRanges,
    unwrapped: &impl Fn(usize) -> Option<(usize, usize)>,
    is_long: &impl Fn((usize, usize)) -> bool,
) -> Vec<(u32, u32)> {
    let n = r.lo.len();
    // the wrapped part of R'_j: positions max(j + lo_j, n) - n ..= j + hi_j - n (all < j)
    let wrapped = |j: usize| -> Option<(usize, usize)> {
        let (lo, hi) = (r.lo[j] as usize, r.hi[j] as usize);
        if lo > hi || j + hi < n {
            return None;
        }
        Some(((j + lo).max(n) - n, j + hi - n))
    };
    let events = Events::new(n, wrapped);
    let mut set = BitTree::new(n);
    let mut out = Vec::new();
    for i in 0..n {
        events.advance(&mut set, i);
        if let Some((first, last)) = unwrapped(i).filter(|&q| is_long(q)) {
            let mut x = first;
            while let Some(j) = set.next(x) {
                if j > last {
                    break;
                }
                out.push((i as u32, j as u32));
                x = j + 1;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gallop_finds_the_first_true_from_any_hint() {
        for lo in 0..6usize {
            for hi in lo.saturating_sub(1)..14 {
                for ans in lo..=hi + 1 {
                    for hint in 0..16 {
                        let mut calls = 0;
                        let got = gallop_first(lo, hi, hint, |o| {
                            calls += 1;
                            assert!((lo..=hi).contains(&o));
                            o >= ans
                        });
                        assert_eq!(got, ans.max(lo), "{lo} {hi} {ans} {hint}");
                        assert!(calls <= 10);
                    }
                }
            }
        }
    }

    /// Chunked (parallel) ranges and listings equal the one-chunk ones, with long queries
    /// (arc, pizza) merged into chunk output, and the pairs equal the exact brute force.
    #[test]
    fn chunking_does_not_change_the_result() {
        use crate::random::{arc_over_long_edge, pizza_slice, random_convex_polygon};
        use crate::Polygon;
        let polys = [
            random_convex_polygon(300, 4).unwrap(),
            arc_over_long_edge(257).unwrap(),
            pizza_slice(301).unwrap(),
        ];
        for v in polys {
            let p = Polygon::new(&v).unwrap();
            let n = p.n();
            let whole = band_ranges_chunked(p.vertices(), n, p.is_well_scaled()).unwrap();
            let list = |r: &BandRanges, size: usize| {
                literal_pairs_chunked(r, false, |i, j| Some((i, j)), |i, j| Some((i, j)), size)
            };
            let reference = list(&whole, n);
            for e in 0..n {
                let (a, b) = p.edge(e);
                let (c, d) = p.edge(e + 1);
                let want = crate::predicates::dot_sign(a, b, c, d) < 0;
                assert_eq!(whole.acute[e] != 0, want, "acute flag of edge {e}");
            }
            let mut brute = vec![];
            for i in 0..n {
                for j in i + 1..n {
                    if crate::wedge::literal_pairable(&p, i, j) {
                        brute.push((i, j));
                    }
                }
            }
            assert_eq!(reference, brute);
            // maybe_long is exactly "some band holds SCAN_LIMIT + 1 edges or more"
            let long = (0..n).any(|e| whole.hi[e] >= whole.lo[e] + SCAN_LIMIT as u32);
            assert_eq!(whole.maybe_long, long);
            // acute_only: neighbours are asked about only at acute vertices
            let acute_pair = |i: usize, j: usize| {
                let k = if j == i + 1 { i } else { n - 1 };
                whole.acute[k] != 0
            };
            let want: Vec<_> = reference
                .iter()
                .copied()
                .filter(|&(i, j)| {
                    let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                    !adjacent || acute_pair(i, j)
                })
                .collect();
            for size in [1usize, 7, 64, n] {
                let got = literal_pairs_chunked(
                    &whole,
                    true,
                    |i, j| {
                        assert!(acute_pair(i, j), "asked about ({i}, {j})");
                        Some((i, j))
                    },
                    |i, j| Some((i, j)),
                    size,
                );
                assert_eq!(got, want);
            }
            for size in [1usize, 7, 64] {
                let r = band_ranges_chunked(p.vertices(), size, p.is_well_scaled()).unwrap();
                assert_eq!(
                    (&r.lo, &r.hi, &r.acute),
                    (&whole.lo, &whole.hi, &whole.acute)
                );
                // the general (magnitude-checked) filters give the same ranges
                let g = band_ranges_chunked(p.vertices(), size, false).unwrap();
                assert_eq!(
                    (&g.lo, &g.hi, &g.acute),
                    (&whole.lo, &whole.hi, &whole.acute)
                );
                assert_eq!(list(&r, size), reference);
            }
            // a filter that keeps every third pair keeps the order
            let third = {
                let f = |i: usize, j: usize| (i + j).is_multiple_of(3).then_some((i, j));
                literal_pairs_chunked(&whole, false, f, f, 5)
            };
            let want: Vec<_> = reference
                .iter()
                .copied()
                .filter(|&(i, j)| (i + j) % 3 == 0)
                .collect();
            assert_eq!(third, want);
        }
    }

    /// Convex hull of lattice points (counter-clockwise, no collinear vertices).
    fn hull(pts: Vec<(i64, i64)>) -> Vec<[f64; 2]> {
        crate::random::lattice_hull(&pts)
            .iter()
            .map(|&(x, y)| [x as f64, y as f64])
            .collect()
    }

    /// The well-scaled fast paths (the branch-free window, the two walks, the extents-based
    /// thresholds) give exactly the ranges and acute flags of the generic searches (static
    /// filter with magnitude checks, exact fallback), on random polygons of many sizes,
    /// lattice hulls full of exact ties (vertices exactly on a band's perpendicular, right
    /// angles), axis-aligned octagons, rounded circles (nearly collinear vertices), thin
    /// needles with nearly parallel facing edges, the adversarial families, each also
    /// rotated by a quarter turn (exactly), translated far from the origin and scaled by
    /// 2^-250 and 2^250, and with the vertex order rotated (so the windows cross index n).
    #[test]
    fn fast_paths_equal_the_generic_searches() {
        use crate::random::SplitMix64;
        use crate::random::{arc_over_long_edge, pizza_slice, random_convex_polygon};
        use crate::Polygon;
        let mut r = SplitMix64::new(99);
        let mut polys: Vec<Vec<[f64; 2]>> = vec![];
        for n in [3usize, 4, 5, 7, 10, 17, 40, 100, 333, 1000, 4000] {
            for seed in 0..3 {
                polys.push(random_convex_polygon(n, seed + 7 * n as u64).unwrap());
            }
        }
        for n in [4usize, 9, 50, 257, 1500] {
            polys.push(arc_over_long_edge(n).unwrap());
            polys.push(pizza_slice(n).unwrap());
        }
        for k in 0..60 {
            let m = [6u64, 12, 40, 300][k % 4];
            let count = 8 + r.below(200) as usize;
            let pts = (0..count)
                .map(|_| (r.below(m) as i64, r.below(m) as i64))
                .collect();
            polys.push(hull(pts));
        }
        for k in 1..30i64 {
            // lattice points near a circle: long runs of nearly collinear vertices and
            // exact right angles at the axes
            let rad = 50 * k;
            let mut pts = vec![];
            for t in 0..(8 * k) {
                let a = t as f64 / (8 * k) as f64 * std::f64::consts::TAU;
                pts.push((
                    (rad as f64 * a.cos()).round() as i64,
                    (rad as f64 * a.sin()).round() as i64,
                ));
            }
            polys.push(hull(pts));
            // axis-aligned octagon (right angles everywhere) and a needle
            polys.push(vec![
                [k as f64, 0.0],
                [3.0 * k as f64, 0.0],
                [4.0 * k as f64, k as f64],
                [4.0 * k as f64, 3.0 * k as f64],
                [3.0 * k as f64, 4.0 * k as f64],
                [k as f64, 4.0 * k as f64],
                [0.0, 3.0 * k as f64],
                [0.0, k as f64],
            ]);
            polys.push(vec![
                [0.0, 0.0],
                [1e6 * k as f64, 1.0],
                [1e6 * k as f64 + 1.0, 3.0],
                [2.0, 2.0 + k as f64 * 1e-6],
            ]);
        }
        // right angles rotated in f64: the vertex across a right angle lies on an edge's
        // perpendicular up to rounding (near-ties that only the error bounds separate)
        for k in 0..400 {
            let phi = 0.001 + k as f64 * 0.0157;
            let (sn, cs) = phi.sin_cos();
            let (w, h) = (1.0 + (k % 7) as f64 * 0.31, 0.2 + (k % 5) as f64 * 0.77);
            let base: Vec<[f64; 2]> = if k % 2 == 0 {
                vec![[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]
            } else {
                vec![
                    [0.3, 0.0],
                    [w, 0.0],
                    [w + 0.3, 0.3],
                    [w + 0.3, h],
                    [w, h + 0.3],
                    [0.3, h + 0.3],
                    [0.0, h],
                    [0.0, 0.3],
                ]
            };
            polys.push(
                base.iter()
                    .map(|c| [0.1 + c[0] * cs - c[1] * sn, 0.7 + c[0] * sn + c[1] * cs])
                    .collect(),
            );
        }
        // regular polygons of even order in f64: the perpendicular at v_i of edge i meets
        // v_{i+n/2+1} exactly in exact geometry, so every edge has a near-tie
        for (k, n) in [8usize, 12, 16, 30, 64, 100, 200, 256, 1000, 2048]
            .into_iter()
            .enumerate()
        {
            for rot in 0..4 {
                let phi0 = 0.1 * rot as f64 + 0.013 * k as f64;
                let rad = [1.0, 3.7, 1e5, 0.01][rot];
                polys.push(
                    (0..n)
                        .map(|t| {
                            let a = phi0 + t as f64 * std::f64::consts::TAU / n as f64;
                            [rad * a.cos() + 0.25, rad * a.sin() - 0.5]
                        })
                        .collect(),
                );
            }
        }
        let mut checked = 0;
        for v in polys {
            let n = v.len();
            let variants: Vec<Vec<[f64; 2]>> = vec![
                v.clone(),
                v.iter().map(|c| [-c[1], c[0]]).collect(),
                v.iter().map(|c| [c[0] + 1e9, c[1] - 3e9]).collect(),
                v.iter()
                    .map(|c| [c[0] * 2f64.powi(-250), c[1] * 2f64.powi(-250)])
                    .collect(),
                v.iter()
                    .map(|c| [c[0] * 2f64.powi(250), c[1] * 2f64.powi(250)])
                    .collect(),
                (0..n).map(|k| v[(k + n / 3) % n]).collect(),
                // inexact decimals: near-ties that only the error bounds separate
                v.iter()
                    .map(|c| [c[0] * 0.1 + 0.3, c[1] * 0.7 - 0.1])
                    .collect(),
            ];
            for w in variants {
                let Ok(p) = Polygon::new(&w) else { continue };
                if !p.is_convex() || !p.is_well_scaled() {
                    continue;
                }
                // the extents found by validation are those of the canonical vertices
                assert_eq!(p.extents(), extents(p.vertices()));
                for size in [CHUNK, 37] {
                    let fast = band_ranges_chunked(p.vertices(), size, true).unwrap();
                    let generic = band_ranges_chunked(p.vertices(), size, false).unwrap();
                    assert_eq!(
                        (&fast.lo, &fast.hi, &fast.acute),
                        (&generic.lo, &generic.hi, &generic.acute),
                        "n = {}",
                        p.n()
                    );
                }
                checked += 1;
            }
        }
        assert!(checked > 600, "{checked}");
    }

    #[test]
    fn bit_tree_is_an_ordered_set() {
        let n = 70_000;
        let mut t = BitTree::new(n);
        let mut reference = std::collections::BTreeSet::new();
        let mut r = crate::random::SplitMix64::new(5);
        for step in 0..20_000 {
            let x = r.below(n as u64) as usize;
            if step % 3 == 2 {
                t.remove(x);
                reference.remove(&x);
            } else {
                t.insert(x);
                reference.insert(x);
            }
            let q = r.below(n as u64 + 10) as usize;
            assert_eq!(t.next(q), reference.range(q..).next().copied());
        }
    }
}
