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
//! per pair.

use super::filter::dot_sign;
use crate::error::{Error, Result};
use crate::geometry::Point;

/// Stripped band ranges of every edge: edge `i`'s non-neighbour band edges are
/// `i + lo[i] ..= i + hi[i]` (mod n), empty when `lo[i] > hi[i]`.
pub(crate) struct BandRanges {
    pub(crate) lo: Vec<u32>,
    pub(crate) hi: Vec<u32>,
}

/// First `o` in `[lo, hi]` with `pred(o)`, for `pred` monotone (false then true); `hi + 1`
/// when there is none. Starts at `hint` and gallops: O(log |answer - hint|) evaluations.
#[inline]
fn gallop_first(lo: usize, hi: usize, hint: usize, mut pred: impl FnMut(usize) -> bool) -> usize {
    if lo > hi {
        return lo;
    }
    let h = hint.clamp(lo, hi);
    // invariant of the final search: every o < a is false, b is true or hi + 1
    let (mut a, mut b);
    if pred(h) {
        b = h;
        a = lo;
        let mut step = 1usize;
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
        b = hi + 1;
        let mut step = 1usize;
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

/// The stripped band range of every edge of a strictly convex polygon (counter-clockwise).
pub(crate) fn band_ranges(v: &[Point]) -> Result<BandRanges> {
    let n = v.len();
    if n > u32::MAX as usize / 2 {
        return Err(Error::InvalidInput(format!(
            "the convex pairing method supports at most 2^31 edges, got {n}"
        )));
    }
    let at = |k: usize| &v[if k >= n { k - n } else { k }];
    let mut lo = vec![0u32; n];
    let mut hi = vec![0u32; n];
    // hints: offsets of the previous edge's answers, shifted by one
    let (mut hint_s, mut hint_t) = (n / 2, n / 2);
    for i in 0..n {
        let (a, b) = (&v[i], at(i + 1));
        // sigma: first o in [2, n-1] with val(v_{i+o}) <= D, i.e. (v_{i+o} - v_{i+1})·d_i <= 0
        let sigma = gallop_first(2, n - 1, hint_s, |o| dot_sign(a, b, b, at(i + o)) <= 0);
        // tau + 1: first o in [2, n-1] with val(v_{i+o}) < 0
        let tau1 = gallop_first(2, n - 1, hint_t, |o| dot_sign(a, b, a, at(i + o)) < 0);
        // R_i = offsets [sigma - 1, tau1 - 1]; strip the neighbours (offsets 1 and n - 1)
        lo[i] = (sigma - 1).max(2) as u32;
        hi[i] = (tau1 - 1).min(n - 2) as u32;
        hint_s = sigma.saturating_sub(1);
        hint_t = tau1.saturating_sub(1);
    }
    Ok(BandRanges { lo, hi })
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

/// Calls `emit(i, j)` for every literal pair `i < j` of a strictly convex polygon with the
/// given band ranges, in increasing `(i, j)` order: neighbours and mutual band pairs.
pub(crate) fn for_each_literal_pair(r: &BandRanges, mut emit: impl FnMut(usize, usize)) {
    let n = r.lo.len();
    // wrapped part of R'_j: positions max(j + lo_j, n) - n ..= j + hi_j - n (all < j)
    let mut start_count = vec![0u32; n + 1];
    let mut end_count = vec![0u32; n + 1];
    let wrapped = |j: usize| -> Option<(usize, usize)> {
        let (lo, hi) = (r.lo[j] as usize, r.hi[j] as usize);
        if lo > hi || j + hi < n {
            return None;
        }
        Some(((j + lo).max(n) - n, j + hi - n))
    };
    for j in 0..n {
        if let Some((s, e)) = wrapped(j) {
            start_count[s] += 1;
            end_count[e + 1] += 1;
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
    prefix(&mut start_count);
    prefix(&mut end_count);
    let total = start_count[n] as usize;
    let mut start_list = vec![0u32; total];
    let mut end_list = vec![0u32; total];
    {
        let mut sfill = start_count.clone();
        let mut efill = end_count.clone();
        for j in 0..n {
            if let Some((s, e)) = wrapped(j) {
                start_list[sfill[s] as usize] = j as u32;
                sfill[s] += 1;
                end_list[efill[e + 1] as usize] = j as u32;
                efill[e + 1] += 1;
            }
        }
    }
    let mut set = BitTree::new(n);
    for i in 0..n {
        for &j in &end_list[end_count[i] as usize..end_count[i + 1] as usize] {
            set.remove(j as usize);
        }
        for &j in &start_list[start_count[i] as usize..start_count[i + 1] as usize] {
            set.insert(j as usize);
        }
        if i + 1 < n {
            emit(i, i + 1);
        }
        let (lo, hi) = (r.lo[i] as usize, r.hi[i] as usize);
        if lo <= hi && i + lo < n {
            let last = (i + hi).min(n - 1);
            let mut x = i + lo;
            while let Some(j) = set.next(x) {
                if j > last {
                    break;
                }
                emit(i, j);
                x = j + 1;
            }
        }
        if i == 0 && n >= 3 {
            emit(0, n - 1);
        }
    }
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
