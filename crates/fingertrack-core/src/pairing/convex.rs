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
//! Edges are processed in parallel chunks (rayon) of 2^15: the ranges chunk by chunk, the
//! pairs chunk by chunk (each pair passing the caller's filter, such as the strict test),
//! concatenated in order.

use crate::error::{Error, Result};
use crate::geometry::Point;
use rayon::prelude::*;

/// Stripped band ranges of every edge: edge `i`'s non-neighbour band edges are
/// `i + lo[i] ..= i + hi[i]` (mod n), empty when `lo[i] > hi[i]`.
pub(crate) struct BandRanges {
    pub(crate) lo: Vec<u32>,
    pub(crate) hi: Vec<u32>,
    /// `acute[i] == 1` when `d_i · d_{i+1} < 0` (exact): the angle at `v_{i+1}` is acute, so
    /// the neighbours `e_i`, `e_{i+1}` are a strict pair.
    pub(crate) acute: Vec<u8>,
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

/// Shewchuk's `ccwerrboundA`: `(3 + 16 eps) eps`, `eps = 2^-53`.
const CCW_ERRBOUND_A: f64 = (3.0 + 16.0 * f64::EPSILON / 2.0) * (f64::EPSILON / 2.0);

/// The exact fallback, kept out of the search loops.
#[cold]
#[inline(never)]
fn exact_dot_sign(a: &Point, b: &Point, o: &Point, w: &Point) -> i8 {
    crate::predicates::dot_sign(a, b, o, w)
}

/// Edges per parallel work item (and the size below which everything runs on one thread).
pub(crate) const CHUNK: usize = 1 << 15;

/// The stripped band range of every edge of a strictly convex polygon (counter-clockwise).
/// Chunks of [`CHUNK`] edges run in parallel (rayon); each chunk's first search starts from
/// the middle, the others from the previous edge's answers.
pub(crate) fn band_ranges(v: &[Point], well_scaled: bool) -> Result<BandRanges> {
    band_ranges_chunked(v, CHUNK, well_scaled)
}

/// [`band_ranges`] with chunks of `chunk` edges (any `chunk >= 1` gives the same ranges).
fn band_ranges_chunked(v: &[Point], chunk: usize, well_scaled: bool) -> Result<BandRanges> {
    let n = v.len();
    if n > u32::MAX as usize / 2 {
        return Err(Error::InvalidInput(format!(
            "the convex pairing method supports at most 2^31 edges, got {n}"
        )));
    }
    let mut lo = vec![0u32; n];
    let mut hi = vec![0u32; n];
    let mut acute = vec![0u8; n];
    if n > chunk {
        lo.par_chunks_mut(chunk)
            .zip(hi.par_chunks_mut(chunk))
            .zip(acute.par_chunks_mut(chunk))
            .enumerate()
            .for_each(|(c, ((lo, hi), acute))| {
                ranges_of_chunk(v, c * chunk, lo, hi, acute, well_scaled)
            });
    } else {
        ranges_of_chunk(v, 0, &mut lo, &mut hi, &mut acute, well_scaled);
    }
    Ok(BandRanges { lo, hi, acute })
}

/// The stripped ranges of edges `first .. first + lo.len()`.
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
) {
    if well_scaled {
        ranges_of_chunk_impl::<true>(v, first, lo, hi, acute)
    } else {
        ranges_of_chunk_impl::<false>(v, first, lo, hi, acute)
    }
}

fn ranges_of_chunk_impl<const WELL_SCALED: bool>(
    v: &[Point],
    first: usize,
    lo: &mut [u32],
    hi: &mut [u32],
    acute: &mut [u8],
) {
    let n = v.len();
    let m = lo.len();
    let wrap = |k: usize| if k >= n { k - n } else { k };
    let at = |k: usize| &v[wrap(k)];
    let mut prev: Option<(usize, usize)> = None;
    let mut d_prev = (0.0, 0.0);
    for k in 0..m {
        let i = first + k;
        let (a, b) = (&v[i], at(i + 1));
        let d = (b.x - a.x, b.y - a.y);
        if k > 0 {
            acute[k - 1] = acute_between::<WELL_SCALED>(v, i - 1, d_prev, d);
        }
        d_prev = d;
        // val(v_{i+o}) <= D, i.e. (v_{i+o} - v_{i+1})·d_i <= 0
        let within_end = |o: usize| edge_dot_sign::<WELL_SCALED>(a, b, d, b, at(i + o)) <= 0;
        // val(v_{i+o}) < 0
        let behind_start = |o: usize| edge_dot_sign::<WELL_SCALED>(a, b, d, a, at(i + o)) < 0;
        let (sigma, tau1) = match prev {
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
        };
        // R_i = offsets [sigma - 1, tau1 - 1]; strip the neighbours (offsets 1 and n - 1)
        lo[k] = (sigma - 1).max(2) as u32;
        hi[k] = (tau1 - 1).min(n - 2) as u32;
        prev = Some((sigma, tau1));
    }
    if m > 0 {
        let i = first + m; // the edge after the chunk
        let (a, b) = (at(i), at(i + 1));
        acute[m - 1] = acute_between::<WELL_SCALED>(v, i - 1, d_prev, (b.x - a.x, b.y - a.y));
    }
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
/// increasing `(i, j)` order. Chunks of edges run in
/// parallel; long queries (more than [`SCAN_LIMIT`] candidates, as on the pizza slice) are
/// answered first by one sequential sweep over the ordered set, and their pairs filtered in
/// the chunks.
pub(crate) fn literal_pairs<T: Send>(
    r: &BandRanges,
    adjacent: impl Fn(usize, usize) -> Option<T> + Sync,
    keep: impl Fn(usize, usize) -> Option<T> + Sync,
) -> Vec<T> {
    literal_pairs_chunked(r, adjacent, keep, CHUNK)
}

/// [`literal_pairs`] with chunks of `size` edges (any `size >= 1` gives the same list).
fn literal_pairs_chunked<T: Send>(
    r: &BandRanges,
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
    let long: Vec<(u32, u32)> = if (0..n).any(|i| unwrapped(i).is_some_and(is_long)) {
        long_queries(r, &unwrapped, &is_long)
    } else {
        Vec::new()
    };
    let (lo, hi) = (&r.lo[..], &r.hi[..]);
    let chunk = |c: usize| -> Vec<T> {
        let mut out = Vec::new();
        let end = ((c + 1) * size).min(n);
        // the long queries' pairs are sorted by i: one binary search per chunk, then a cursor
        let mut cursor = long.partition_point(|x| (x.0 as usize) < c * size);
        for i in c * size..end {
            if i + 1 < n {
                if let Some(t) = adjacent(i, i + 1) {
                    out.push(t);
                }
            }
            let (l, h) = (lo[i] as usize, hi[i] as usize);
            if l <= h && i + l < n {
                let (first, last) = (i + l, (i + h).min(n - 1));
                if last - first >= SCAN_LIMIT {
                    while cursor < long.len() && (long[cursor].0 as usize) < i {
                        cursor += 1;
                    }
                    while cursor < long.len() && long[cursor].0 as usize == i {
                        if let Some(t) = keep(i, long[cursor].1 as usize) {
                            out.push(t);
                        }
                        cursor += 1;
                    }
                } else {
                    // i < j is in the wrapped part of R'_j
                    for (o, (&lj, &hj)) in
                        lo[first..=last].iter().zip(&hi[first..=last]).enumerate()
                    {
                        let j = first + o;
                        if j + lj as usize <= i + n && i + n <= j + hj as usize {
                            if let Some(t) = keep(i, j) {
                                out.push(t);
                            }
                        }
                    }
                }
            }
            if i == 0 && n >= 3 {
                if let Some(t) = adjacent(0, n - 1) {
                    out.push(t);
                }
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
                literal_pairs_chunked(r, |i, j| Some((i, j)), |i, j| Some((i, j)), size)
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
                let f = |i: usize, j: usize| ((i + j) % 3 == 0).then_some((i, j));
                literal_pairs_chunked(&whole, f, f, 5)
            };
            let want: Vec<_> = reference
                .iter()
                .copied()
                .filter(|&(i, j)| (i + j) % 3 == 0)
                .collect();
            assert_eq!(third, want);
        }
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
