//! The general method of SPEC 5: every pair of edges of a simple polygon, pruned by a
//! bounding-volume hierarchy over the boundary.
//!
//! The hierarchy is implicit: a complete binary tree over the edge indices, each node holding
//! the bounding box of its contiguous chain of edges (consecutive edges are close, so chains
//! are tight). For each edge `e_i` the tree is searched for the edges `j > i` whose box meets
//! the band of `e_i` (the strip `0 <= (x - v_i)·d_i <= |d_i|^2`); the box test is a
//! conservative f64 test (it prunes only boxes certainly outside, with a margin far above the
//! rounding error), then the leaf test checks the two segments both ways conservatively, and
//! only the survivors get the exact Def 3.3 test. O(n^2) tests in the worst case (the pizza
//! slice of SPEC 5 makes each crust edge meet the whole tip); O(n log n + k) when every band
//! meets few edges.

use super::filter;
use crate::geometry::Point;
use crate::polygon::Polygon;
use rayon::prelude::*;

/// Relative margin of the conservative band tests: the computed projections are within about
/// `10 u` (`u = 2^-53`) of the exact ones; this margin is a million times larger.
const BAND_MARGIN: f64 = 1e-10;
/// Absolute margin for underflow (far above any sum of subnormal rounding errors).
const BAND_TINY: f64 = 1e-300;

#[derive(Clone, Copy)]
struct Aabb {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
}

impl Aabb {
    fn of_segment(a: &Point, b: &Point) -> Aabb {
        Aabb {
            x0: a.x.min(b.x),
            y0: a.y.min(b.y),
            x1: a.x.max(b.x),
            y1: a.y.max(b.y),
        }
    }
    fn union(&self, o: &Aabb) -> Aabb {
        Aabb {
            x0: self.x0.min(o.x0),
            y0: self.y0.min(o.y0),
            x1: self.x1.max(o.x1),
            y1: self.y1.max(o.y1),
        }
    }
}

/// The band of edge `i` in f64: origin `v_i`, direction `d_i`, squared length.
#[derive(Clone, Copy)]
struct Band {
    ox: f64,
    oy: f64,
    dx: f64,
    dy: f64,
    dd: f64,
}

impl Band {
    fn of(a: &Point, b: &Point) -> Band {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        Band {
            ox: a.x,
            oy: a.y,
            dx,
            dy,
            dd: dx * dx + dy * dy,
        }
    }

    /// False only when the box is certainly disjoint from the band (NaN or overflow: true).
    #[inline]
    fn may_meet_box(&self, b: &Aabb) -> bool {
        let (px0, px1) = ((b.x0 - self.ox) * self.dx, (b.x1 - self.ox) * self.dx);
        let (py0, py1) = ((b.y0 - self.oy) * self.dy, (b.y1 - self.oy) * self.dy);
        let lo = px0.min(px1) + py0.min(py1);
        let hi = px0.max(px1) + py0.max(py1);
        let mag = px0.abs().max(px1.abs()) + py0.abs().max(py1.abs()) + self.dd;
        let m = mag * BAND_MARGIN + BAND_TINY;
        !(hi < -m || lo > self.dd + m)
    }

    /// False only when the segment is certainly disjoint from the band.
    #[inline]
    fn may_meet_segment(&self, a: &Point, b: &Point) -> bool {
        let va = (a.x - self.ox) * self.dx + (a.y - self.oy) * self.dy;
        let vb = (b.x - self.ox) * self.dx + (b.y - self.oy) * self.dy;
        let mag = ((a.x - self.ox) * self.dx).abs()
            + ((a.y - self.oy) * self.dy).abs()
            + ((b.x - self.ox) * self.dx).abs()
            + ((b.y - self.oy) * self.dy).abs()
            + self.dd;
        let m = mag * BAND_MARGIN + BAND_TINY;
        !(va.max(vb) < -m || va.min(vb) > self.dd + m)
    }
}

/// Edges `i` per parallel work item.
const CHUNK: usize = 1 << 10;

/// The literal pairs (Def 3.3 by projection, exact) `i < j` of a simple polygon, each passed
/// through `keep` (the record to list, or None), in increasing `(i, j)` order. Chunks of `i`
/// run in parallel.
pub(crate) fn literal_pairs<T: Send>(
    p: &Polygon,
    keep: impl Fn(usize, usize) -> Option<T> + Sync,
) -> Vec<T> {
    literal_pairs_chunked(p, keep, CHUNK)
}

/// [`literal_pairs`] with chunks of `size` edges (any `size >= 1` gives the same list).
fn literal_pairs_chunked<T: Send>(
    p: &Polygon,
    keep: impl Fn(usize, usize) -> Option<T> + Sync,
    size: usize,
) -> Vec<T> {
    let n = p.n();
    let leaves = n.next_power_of_two();
    let empty = Aabb {
        x0: f64::INFINITY,
        y0: f64::INFINITY,
        x1: f64::NEG_INFINITY,
        y1: f64::NEG_INFINITY,
    };
    let mut boxes = vec![empty; 2 * leaves];
    for j in 0..n {
        let (a, b) = p.edge(j);
        boxes[leaves + j] = Aabb::of_segment(a, b);
    }
    for k in (1..leaves).rev() {
        boxes[k] = boxes[2 * k].union(&boxes[2 * k + 1]);
    }
    let bands: Vec<Band> = (0..n)
        .map(|j| {
            let (a, b) = p.edge(j);
            Band::of(a, b)
        })
        .collect();
    let chunk = |c: usize| -> Vec<T> {
        let mut out = Vec::new();
        // stack of (node, first index, end index)
        let mut stack: Vec<(usize, usize, usize)> = Vec::with_capacity(64);
        for i in c * size..((c + 1) * size).min(n) {
            let band = bands[i];
            let (ai, bi) = p.edge(i);
            stack.clear();
            stack.push((1, 0, leaves));
            while let Some((node, first, end)) = stack.pop() {
                if end <= i + 1 || first >= n || !band.may_meet_box(&boxes[node]) {
                    continue;
                }
                if end - first == 1 {
                    let j = first;
                    let (aj, bj) = p.edge(j);
                    if band.may_meet_segment(aj, bj)
                        && bands[j].may_meet_segment(ai, bi)
                        && filter::literal_pairable(p, i, j)
                    {
                        if let Some(t) = keep(i, j) {
                            out.push(t);
                        }
                    }
                    continue;
                }
                let mid = first + (end - first) / 2;
                // right child first so that the left one (smaller indices) is searched first
                stack.push((2 * node + 1, mid, end));
                stack.push((2 * node, first, mid));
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
    parts.into_iter().flatten().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::{pizza_slice, SplitMix64};

    #[test]
    fn chunking_does_not_change_the_result() {
        let mut r = SplitMix64::new(8);
        // a non-convex star polygon and a convex pizza slice
        let star: Vec<[f64; 2]> = (0..200)
            .map(|k| {
                let t = k as f64 / 200.0 * std::f64::consts::TAU;
                let rad = 50.0 + r.below(50) as f64;
                [(rad * t.cos()).round(), (rad * t.sin()).round()]
            })
            .collect();
        for v in [star, pizza_slice(150).unwrap()] {
            let Ok(p) = Polygon::new(&v) else { continue };
            let whole = literal_pairs_chunked(&p, |i, j| Some((i, j)), p.n());
            let mut brute = vec![];
            for i in 0..p.n() {
                for j in i + 1..p.n() {
                    if crate::wedge::literal_pairable(&p, i, j) {
                        brute.push((i, j));
                    }
                }
            }
            assert_eq!(whole, brute);
            for size in [1usize, 3, 64] {
                assert_eq!(literal_pairs_chunked(&p, |i, j| Some((i, j)), size), whole);
            }
        }
    }
}
