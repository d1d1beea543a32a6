//! The step graph (SPEC 6, Defs 3.5, 3.6): a node per ordered strict pair, an arc per
//! compatible same-sense continuation.
//!
//! Internally every node keeps certified f64 enclosures of its interval ends and apex
//! positions; every decision (sense, compatibility) is exact: a certified f64 filter first,
//! then the radical forms of [`super::quantity`]. On well-scaled polygons the step graph's
//! nodes are computed in plain f64 with a running error bound ([`Ev`], [`Frame`]; exact
//! level-1 quantities on lattice coordinates) and compatibility compares the deciding bounds
//! as coordinates along the shared edge line; otherwise the rounded interval arithmetic of
//! [`NodeData::new_without_theta`] gives the enclosures.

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

// ---------------------------------------------------------------------------------------
// Plain-f64 enclosures with a running error bound (the fast path of the step graph)
// ---------------------------------------------------------------------------------------

/// Unit roundoff of f64 (round to nearest), `u = 2^-53`.
const U: f64 = f64::EPSILON / 2.0;
/// Absolute slack added to the bound of every rounded operation of [`Ev`] whose result is
/// not known to be exact: `2^-900`, far above any underflow error (`2^-1074` per rounded
/// operation, in the value or in the bound's own terms).
const TINY: f64 = f64::from_bits((1023 - 900) << 52);
/// Factor applied to a computed bound where it is used (`1 + 2^-30`): it covers the
/// rounding of the bound computations themselves (see [`Ev`]).
const INFLATE: f64 = 1.0 + 1.0 / 1_073_741_824.0;
/// Bound constant of a level-1 quantity, `4u (1 + 2u)` (see [`Frame`]).
const C1: f64 = 4.0 * U * (1.0 + 2.0 * U);

/// A plain f64 value `v` with a bound `e` of its distance from an exact real number.
///
/// Contract: the exact value `x` of the quantity satisfies `|x - v| <= e (1 + 2^-39)`, and
/// `e == 0` means `x == v` exactly. The operations keep it:
/// - `a + b`: `|x_a + x_b - fl(v_a + v_b)| <= e_a + e_b + u |v|` (the rounding of a sum is
///   at most `u |v|` of the rounded sum, and zero when the sum is subnormal); when both
///   inputs are exact the rounding error is computed exactly (TwoSum) and is the bound;
/// - `a * b`: `x_a x_b - v_a v_b = (x_a - v_a) v_b + v_a (x_b - v_b) + (x_a - v_a)(x_b - v_b)`,
///   so `e = |v_a| e_b + |v_b| e_a + e_a e_b + u |v|`; a product with an exact zero is an
///   exact zero;
/// - `a / b` (only when `4 e_b <= |v_b|`, so `x_b != 0`):
///   `|x_a / x_b - v_a / v_b| <= (e_a + |v_a / v_b| e_b) / (|v_b| - e_b)`, plus `u |q|` for
///   the rounding of `q = fl(v_a / v_b)` (`|v_a / v_b| <= |q| (1 + u)`); exact inputs with
///   `v_a = 0` or `v_a = ±v_b` give the exact `0`, `±1`;
/// - `sqrt(a)` (only when `4 e_a < v_a`): `|sqrt x_a - sqrt v_a| = |x_a - v_a| /
///   (sqrt x_a + sqrt v_a) <= e_a / sqrt v_a <= e_a (1 + u) / s`, plus `u s` for the
///   rounding of `s = fl(sqrt v_a)`.
///
/// Every rounded (inexact) operation adds [`TINY`] to its bound. Each bound is computed in
/// f64 from the terms above, dropping only factors `(1 + u)`; every term is a nonnegative
/// product or sum (the one difference, `|v_b| - e_b >= 3|v_b|/4`, is relatively as accurate),
/// so a computed bound falls short of the exact evaluation of its formula by at most a factor
/// `(1 + u)^k` per operation, `k <= 8`, or, on underflow, by at most `2^-1072` in absolute
/// terms, which the `TINY` in that same bound makes relatively `2^-172` (the exact TwoSum
/// bound has no shortfall). A
/// formula is at most quadratic in the input bounds, so over the at most 8 levels of
/// operations a quantity here goes through, the total shortfall is below
/// `(1 + u)^(2^8 * 16) <= 1 + 2^-40`: hence the contract's `1 + 2^-39`, which [`INFLATE`]
/// (applied, and rounded, where a bound is used) covers. Overflow gives infinite or NaN
/// values or bounds, which every user treats as "undecided".
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ev {
    pub(crate) v: f64,
    pub(crate) e: f64,
}

impl Ev {
    /// An exactly known value.
    #[inline(always)]
    pub(crate) const fn exact(v: f64) -> Ev {
        Ev { v, e: 0.0 }
    }

    #[inline(always)]
    fn is_exact(&self) -> bool {
        self.e == 0.0
    }

    #[inline(always)]
    pub(crate) fn neg(self) -> Ev {
        Ev {
            v: -self.v,
            e: self.e,
        }
    }

    #[inline(always)]
    pub(crate) fn add(self, o: Ev) -> Ev {
        let v = self.v + o.v;
        if self.is_exact() && o.is_exact() {
            // TwoSum (Knuth): the rounding error of v, exactly (NaN on overflow)
            let bb = v - self.v;
            let err = (self.v - (v - bb)) + (o.v - bb);
            return Ev { v, e: err.abs() };
        }
        Ev {
            v,
            e: self.e + o.e + U * v.abs() + TINY,
        }
    }

    #[inline(always)]
    pub(crate) fn sub(self, o: Ev) -> Ev {
        self.add(o.neg())
    }

    #[inline(always)]
    pub(crate) fn mul(self, o: Ev) -> Ev {
        if (self.v == 0.0 && self.is_exact()) || (o.v == 0.0 && o.is_exact()) {
            return Ev::exact(0.0);
        }
        let v = self.v * o.v;
        Ev {
            v,
            e: self.v.abs() * o.e + o.v.abs() * self.e + self.e * o.e + U * v.abs() + TINY,
        }
    }

    /// `None` when the divisor is not certified away from zero (by a factor 4).
    #[inline(always)]
    pub(crate) fn div(self, o: Ev) -> Option<Ev> {
        let b = o.v.abs();
        if !(4.0 * o.e <= b && b > 0.0) {
            return None;
        }
        if self.is_exact() {
            if self.v == 0.0 {
                return Some(Ev::exact(0.0));
            }
            if o.is_exact() && self.v == o.v {
                return Some(Ev::exact(1.0));
            }
            if o.is_exact() && self.v == -o.v {
                return Some(Ev::exact(-1.0));
            }
        }
        let q = self.v / o.v;
        Some(Ev {
            v: q,
            e: (self.e + q.abs() * o.e) / (b - o.e) + U * q.abs() + TINY,
        })
    }

    /// `None` when the radicand is not certified positive (by a factor 4).
    #[inline(always)]
    fn sqrt(self) -> Option<Ev> {
        // (false for NaN too)
        let certified = 4.0 * self.e < self.v;
        if !certified {
            return None;
        }
        let s = self.v.sqrt();
        Some(Ev {
            v: s,
            e: self.e / s + U * s + TINY,
        })
    }

    /// The bound as used: `e (1 + 2^-30)` rounded (at least the contract's bound).
    #[inline(always)]
    fn used_bound(&self) -> f64 {
        self.e * INFLATE
    }

    /// The exact sign when the bound decides it (`Some(0)` only for an exact zero).
    #[inline(always)]
    pub(crate) fn sign(&self) -> Option<i8> {
        if self.is_exact() {
            return if self.v > 0.0 {
                Some(1)
            } else if self.v < 0.0 {
                Some(-1)
            } else if self.v == 0.0 {
                Some(0)
            } else {
                None
            };
        }
        let b = self.used_bound();
        if self.v > b {
            Some(1)
        } else if -self.v > b {
            Some(-1)
        } else {
            None
        }
    }

    /// A float at most the exact value (NaN when undecided).
    #[inline(always)]
    pub(crate) fn lower(&self) -> f64 {
        if self.is_exact() {
            self.v
        } else {
            (self.v - self.used_bound()).next_down()
        }
    }

    /// A float at least the exact value (NaN when undecided).
    #[inline(always)]
    pub(crate) fn upper(&self) -> f64 {
        if self.is_exact() {
            self.v
        } else {
            (self.v + self.used_bound()).next_up()
        }
    }

    /// The enclosure as an [`Interval`].
    #[inline(always)]
    pub(crate) fn interval(&self) -> Interval {
        Interval {
            lo: self.lower(),
            hi: self.upper(),
        }
    }

    /// An `Ev` of an exact value enclosed by `iv` (NaN parts for an undecided interval).
    #[inline]
    fn from_interval(iv: Interval) -> Ev {
        if iv.is_point() {
            return Ev::exact(iv.lo);
        }
        // |x - lo| <= hi - lo <= next_up(fl(hi - lo)); NaN or infinite ends stay NaN/inf
        Ev {
            v: iv.lo,
            e: (iv.hi - iv.lo).next_up(),
        }
    }
}

/// One edge in plain f64: its start vertex, its vector (rounded differences), `D = |d|^2`
/// and `sqrt(D)`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct EdgeF {
    x: f64,
    y: f64,
    dx: f64,
    dy: f64,
    big: Ev,
    len: Ev,
}

/// Per-polygon data of the plain-f64 path ([`Frame::node`], [`Frame::step_set_enc`]).
///
/// A *level-1* quantity is `p1 ± p2` with `p1, p2` rounded products of two rounded
/// differences of coordinates (`det(d_i, d_j)`, `dot(d_i, d_j)`, `det(v_j - v_i, d_j)`,
/// `|d|^2`, ...). With `fl(a - b) = (a - b)/(1 + d)`, `|d| <= u`, each exact product is the
/// rounded one times three factors `(1 + d)`, and the final sum rounds by `u` of its result, so
/// `|exact - computed| <= (3u + 3u^2 + u^3)(|p1| + |p2|) + u |p1 ± p2| <= 4u (1 + 2u)(|p1| + |p2|)`
/// ([`C1`]). On a well-scaled polygon (coordinates 0 or in `[2^-300, 2^300]`) nonzero
/// differences are at least `2^-352` and products at most `2^602`: no underflow, no overflow.
/// When every coordinate involved is `k 2^m` for one `m` with `|k| < 2^25` ("lattice"
/// coordinates, as the random polygons of [`crate::random`]), differences are below
/// `2^26 2^m`, products below `2^52 2^(2m)` and sums of two below `2^53 2^(2m)`: every
/// level-1 quantity is exact (bound 0).
pub(crate) struct Frame {
    /// `C1`, or 0 when the level-1 quantities are exact.
    c1: f64,
    /// Every edge's data (polygons of at most [`FRAME_CACHE_EDGES`] edges), else empty.
    cache: Vec<EdgeF>,
    /// The data of the edges of the pairs, sorted by edge (larger polygons), else empty.
    sparse: Vec<(u32, EdgeF)>,
}

/// Largest polygon whose edges [`Frame`] precomputes (larger ones compute them per use).
const FRAME_CACHE_EDGES: usize = 64;

impl Frame {
    /// The frame of `p` for the edges of `ordered`; `None` when `p` is not well scaled (the
    /// interval path then decides).
    pub(crate) fn new(p: &Polygon, ordered: &[(u32, u32)]) -> Option<Frame> {
        if !p.is_well_scaled() {
            return None;
        }
        let n = p.n();
        let v = p.vertices();
        // lattice test over the vertices of the edges involved (all of them when cached)
        let (mut hi_e, mut lo_e) = (i32::MIN, i32::MAX);
        let mut scan = |x: f64| {
            if x != 0.0 {
                let bits = x.to_bits();
                let be = ((bits >> 52) & 0x7ff) as i32;
                // a normal float: |x| = mant 2^(be - 1075), mant in [2^52, 2^53)
                let mant = (bits & ((1u64 << 52) - 1)) | (1u64 << 52);
                lo_e = lo_e.min(be - 1075 + mant.trailing_zeros() as i32);
                hi_e = hi_e.max(be - 1022);
            }
        };
        if n <= FRAME_CACHE_EDGES {
            for q in v {
                scan(q.x);
                scan(q.y);
            }
        } else {
            for &(i, j) in ordered {
                for e in [i as usize, j as usize] {
                    let (a, b) = (&v[e], &v[if e + 1 == n { 0 } else { e + 1 }]);
                    scan(a.x);
                    scan(a.y);
                    scan(b.x);
                    scan(b.y);
                }
            }
        }
        // (well scaled: no subnormal coordinates, so `be >= 1`)
        let exact = hi_e == i32::MIN || hi_e - lo_e <= 25;
        let c1 = if exact { 0.0 } else { C1 };
        let mut f = Frame {
            c1,
            cache: Vec::new(),
            sparse: Vec::new(),
        };
        if n <= FRAME_CACHE_EDGES {
            f.cache = (0..n).map(|e| f.compute_edge(p, e)).collect();
        } else {
            let mut es: Vec<u32> = ordered.iter().flat_map(|&(i, j)| [i, j]).collect();
            es.sort_unstable();
            es.dedup();
            f.sparse = es
                .into_iter()
                .map(|e| (e, f.compute_edge(p, e as usize)))
                .collect();
        }
        Some(f)
    }

    /// The level-1 `a1 b2 - a2 b1` of rounded differences.
    #[inline(always)]
    fn det1(&self, a1: f64, a2: f64, b1: f64, b2: f64) -> Ev {
        let t1 = a1 * b2;
        let t2 = a2 * b1;
        Ev {
            v: t1 - t2,
            e: self.c1 * (t1.abs() + t2.abs()),
        }
    }

    /// The level-1 `a1 b1 + a2 b2` of rounded differences.
    #[inline(always)]
    fn dot1(&self, a1: f64, a2: f64, b1: f64, b2: f64) -> Ev {
        let t1 = a1 * b1;
        let t2 = a2 * b2;
        Ev {
            v: t1 + t2,
            e: self.c1 * (t1.abs() + t2.abs()),
        }
    }

    fn compute_edge(&self, p: &Polygon, e: usize) -> EdgeF {
        let v = p.vertices();
        let n = v.len();
        let (a, b) = (&v[e], &v[if e + 1 == n { 0 } else { e + 1 }]);
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let big = self.dot1(dx, dy, dx, dy);
        // D > 0 exactly (a valid edge), and certified so by a factor 4 (4 c1 < 1)
        let mut len = big.sqrt().unwrap_or(Ev {
            v: f64::NAN,
            e: f64::NAN,
        });
        if big.is_exact() && len.v.mul_add(len.v, -big.v) == 0.0 {
            len = Ev::exact(len.v); // a perfect square (the fma residual is exact)
        }
        EdgeF {
            x: a.x,
            y: a.y,
            dx,
            dy,
            big,
            len,
        }
    }

    /// The data of edge `e`, which must be an edge of the pairs the frame was made for.
    #[inline(always)]
    fn edge(&self, e: usize) -> &EdgeF {
        if !self.cache.is_empty() {
            return &self.cache[e];
        }
        let k = self.sparse.partition_point(|x| (x.0 as usize) < e);
        &self.sparse[k].1
    }

    /// Exact `sign det(d_a, d_b)` ([`det_sign`] when the bound does not decide).
    #[inline(always)]
    fn det_sign(&self, p: &Polygon, a: &EdgeF, b: &EdgeF, ia: usize, ib: usize) -> i8 {
        match self.det1(a.dx, a.dy, b.dx, b.dy).sign() {
            Some(s) => s,
            None => det_sign(p, ia, ib),
        }
    }

    /// The node `(i, j)` in plain f64 ([`NodeData::new_without_theta`]'s values, enclosed
    /// with [`Ev`] bounds); `None` when a divisor or radicand is not certified (the interval
    /// path then computes it).
    pub(crate) fn node(&self, p: &Polygon, i: usize, j: usize) -> Option<(NodeData, NodeF)> {
        let (ei, ej) = (self.edge(i), self.edge(j));
        let dd = self.det1(ei.dx, ei.dy, ej.dx, ej.dy);
        let sgn = dd.sign()?;
        if sgn == 0 {
            return None;
        }
        let (sig_i, sig_j) = (-sgn, sgn);
        let dot_ij = self.dot1(ei.dx, ei.dy, ej.dx, ej.dy);
        // fl(v_i - v_j) = -fl(v_j - v_i): both are rounded differences
        let (wx, wy) = (ej.x - ei.x, ej.y - ei.y);
        let n_i = self.det1(wx, wy, ej.dx, ej.dy); // det(v_j - v_i, d_j)
        let n_j = self.det1(-wx, -wy, ei.dx, ei.dy); // det(v_i - v_j, d_i)
        let lam_i = n_i.div(dd)?;
        let lam_j = n_j.div(dd.neg())?;
        let pos_i = lam_i.mul(ei.len);
        let pos_j = lam_j.mul(ej.len);
        // an endpoint of e_i on line j: v_i iff det(v_i - v_j, d_j) = -n_i = 0, v_{i+1} iff
        // det(v_i + d_i - v_j, d_j) = dd - n_i = 0 (exact values; the same for e_j on line i:
        // -n_j = 0 or -n_j - dd = 0)
        let touch_i = if n_i.is_exact() && dd.is_exact() {
            n_i.v == 0.0 || n_i.v == dd.v
        } else {
            match (n_i.sign(), n_i.sub(dd).sign()) {
                (Some(a), Some(b)) => a == 0 || b == 0,
                _ => touches_line(p, i, j),
            }
        };
        let touch_j = if n_j.is_exact() && dd.is_exact() {
            n_j.v == 0.0 || n_j.v == -dd.v
        } else {
            match (n_j.sign(), n_j.add(dd).sign()) {
                (Some(a), Some(b)) => a == 0 || b == 0,
                _ => touches_line(p, j, i),
            }
        };
        let one = Ev::exact(1.0);
        let near = |sig: i8, lam: Ev| if sig > 0 { lam.neg() } else { lam.sub(one) };
        let ndot = dot_ij.neg();
        let lo_i = if touch_i {
            None
        } else {
            Some(near(sig_i, lam_i).mul(ei.big.div(ndot)?).mul(ej.len))
        };
        let lo_j = if touch_j {
            None
        } else {
            Some(near(sig_j, lam_j).mul(ej.big.div(ndot)?).mul(ei.len))
        };
        let b = |sig: i8, len: Ev, pos: Ev| if sig > 0 { len.sub(pos) } else { pos };
        let hi = [b(sig_i, ei.len, pos_i), b(sig_j, ej.len, pos_j)];
        let lo = [lo_i, lo_j];
        // one sum: infinite or NaN iff some term is (or the sum overflows: then rejected too)
        let mut total = lam_i.v + lam_i.e + pos_i.v + pos_i.e + pos_j.v + pos_j.e;
        total += hi[0].v + hi[0].e + hi[1].v + hi[1].e;
        if let Some(x) = lo_i {
            total += x.v + x.e;
        }
        if let Some(x) = lo_j {
            total += x.v + x.e;
        }
        if !total.is_finite() {
            return None;
        }
        // the intervals are filled by `Graph::fill_intervals` (unbounded until then)
        let whole = Interval {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
        };
        let nd = NodeData {
            i: i as u32,
            j: j as u32,
            sense: -sgn,
            sig_i,
            sig_j,
            lo: [lo_i.map(|_| whole), lo_j.map(|_| whole)],
            hi: [whole; 2],
            pos_i: whole,
            pos_j: whole,
            lam_i: whole,
            theta: f64::NAN,
        };
        let (rl, rh) = reduce_bounds(lo, hi);
        let nf = NodeF {
            lam_i,
            pos_i,
            pos_j,
            lo,
            hi,
            land: Coords::new(pos_j, sig_j, rl, rh),
            start: Coords::new(pos_i, sig_i, rl, rh),
            from_intervals: false,
        };
        Some((nd, nf))
    }

    /// [`step_set_enc`] in plain f64 (the same outer enclosure up to rounding: a bound whose
    /// divisor is not certified is left out, which only widens it).
    pub(crate) fn step_set_enc(
        &self,
        ctx: &Ctx,
        nd: &NodeData,
        nf: &NodeF,
        k: usize,
    ) -> Option<(f64, f64)> {
        let p = ctx.p;
        let (i, j) = (nd.i as usize, nd.j as usize);
        let (ei, ej, ek) = (self.edge(i), self.edge(j), self.edge(k));
        // tracker_dirs with the frame's signs
        let det_ik = self.det_sign(p, ei, ek, i, k);
        let det_jk = self.det_sign(p, ej, ek, j, k);
        let mu_i = self.dot1(ei.dx, ei.dy, ek.dx, ek.dy); // d_i . d_k
        let mu_j = self.dot1(ej.dx, ej.dy, ek.dx, ek.dy);
        let sgn_of = |m: Ev, a: usize| match m.sign() {
            Some(x) => x,
            None => dot_sgn(p, a, k),
        };
        let (dirs, count) =
            tracker_dirs_of(nd, det_ik, det_jk, || (sgn_of(mu_i, i), sgn_of(mu_j, j)))?;
        let mut lo = nd.lo_enc();
        let mut hi = nd.hi_enc();
        // tau = (dot(v_i - v_k, d_k) + lambda dot(d_i, d_k)) / D_k
        let c = self.dot1(ei.x - ek.x, ei.y - ek.y, ek.dx, ek.dy);
        let t = c.add(nf.lam_i.mul(mu_i)).div(ek.big);
        for &(wd, m) in &dirs[..count] {
            if m == 0 {
                if !tau_on_edge(ctx, i, j, k) {
                    return None;
                }
                continue;
            }
            let Some(t) = t else { continue };
            // rho = (b - tau) * factor
            let factor = match wd {
                0 | 1 => {
                    let (mu, sig, len) = if wd == 0 {
                        (mu_i, nd.sig_i, ei.len)
                    } else {
                        (mu_j, nd.sig_j, ej.len)
                    };
                    let mu = if sig > 0 { mu } else { mu.neg() };
                    match ek.big.div(mu) {
                        Some(q) => q.mul(len),
                        None => continue,
                    }
                }
                2 => ek.len,
                _ => ek.len.neg(),
            };
            for b in [0u8, 1] {
                let v = Ev::exact(f64::from(b)).sub(t).mul(factor);
                if (m > 0) == (b == 0) {
                    lo = lo.max(v.lower());
                } else {
                    hi = hi.min(v.upper());
                }
            }
        }
        Some((lo, hi))
    }
}

/// The bounds of `I_ij` that decide it: the lower ends `lo` (both `None`: the open 0) and the
/// upper ends `hi`, with a bound left out (`None`) where the other one of its kind certainly
/// dominates it (a larger lower end, a smaller upper end): `max(l0, l1) <= x` iff
/// `l0 <= x` when `l0 > l1`, and so on, so the decisions are the same.
fn reduce_bounds(lo: [Option<Ev>; 2], hi: [Ev; 2]) -> ([Option<Ev>; 2], [Option<Ev>; 2]) {
    let mut rl = lo;
    if let (Some(a), Some(b)) = (lo[0], lo[1]) {
        match a.sub(b).sign() {
            Some(1) => rl[1] = None,
            Some(-1) => rl[0] = None,
            _ => {}
        }
    }
    let mut rh = [Some(hi[0]), Some(hi[1])];
    match hi[0].sub(hi[1]).sign() {
        Some(1) => rh[0] = None,
        Some(-1) => rh[1] = None,
        _ => {}
    }
    (rl, rh)
}

/// The deciding bounds of a node's interval as coordinates along one of its lines:
/// `X = pos + sig rho` for `rho` in `I_ij` (`pos` the apex's position on that line).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Coords {
    /// Lower bounds `lo[..n_lo]`.
    lo: [Ev; 2],
    /// Upper bounds `hi[..n_hi]`.
    hi: [Ev; 2],
    n_lo: u8,
    n_hi: u8,
    /// Is the (only) lower bound open (the open 0 of `rho`)?
    open_lo: bool,
    /// Is the (only) upper bound open?
    open_hi: bool,
}

impl Coords {
    /// From the apex position `pos`, the ray's sign `sig` and the deciding lower ends `lo`
    /// and upper ends `hi` ([`reduce_bounds`]; both lower ends `None`: the open 0).
    #[inline(always)]
    fn new(pos: Ev, sig: i8, lo: [Option<Ev>; 2], hi: [Option<Ev>; 2]) -> Coords {
        let zero = Ev::exact(0.0);
        let mut a = [zero; 2]; // images of the lower ends of rho
        let mut na = 0usize;
        let image = |r: Ev| if sig > 0 { pos.add(r) } else { pos.sub(r) };
        let open = lo[0].is_none() && lo[1].is_none();
        if open {
            a[0] = pos;
            na = 1;
        } else {
            if let Some(r) = lo[0] {
                a[0] = image(r);
                na = 1;
            }
            if let Some(r) = lo[1] {
                a[na] = image(r);
                na += 1;
            }
        }
        let mut b = [zero; 2]; // images of the upper ends
        let mut nb = 0usize;
        if let Some(r) = hi[0] {
            b[0] = image(r);
            nb = 1;
        }
        if let Some(r) = hi[1] {
            b[nb] = image(r);
            nb += 1;
        }
        if sig > 0 {
            Coords {
                lo: a,
                hi: b,
                n_lo: na as u8,
                n_hi: nb as u8,
                open_lo: open,
                open_hi: false,
            }
        } else {
            Coords {
                lo: b,
                hi: a,
                n_lo: nb as u8,
                n_hi: na as u8,
                open_lo: false,
                open_hi: open,
            }
        }
    }
}

/// Plain-f64 data of a node beside its [`NodeData`]: the enclosures of `lambda(i, j)`, the
/// apex positions, the interval's ends, and the interval as coordinates along line `j`
/// (where the step lands) and line `i` (where it starts).
#[derive(Debug, Clone, Copy)]
pub(crate) struct NodeF {
    lam_i: Ev,
    pos_i: Ev,
    pos_j: Ev,
    lo: [Option<Ev>; 2],
    hi: [Ev; 2],
    land: Coords,
    start: Coords,
    /// Derived from the node's own intervals (which stay as they are).
    from_intervals: bool,
}

impl NodeF {
    /// From the interval enclosures of a node.
    fn from_node(nd: &NodeData) -> NodeF {
        let lo = [
            nd.lo[0].map(Ev::from_interval),
            nd.lo[1].map(Ev::from_interval),
        ];
        let hi = [Ev::from_interval(nd.hi[0]), Ev::from_interval(nd.hi[1])];
        let (pos_i, pos_j) = (Ev::from_interval(nd.pos_i), Ev::from_interval(nd.pos_j));
        let (rl, rh) = reduce_bounds(lo, hi);
        NodeF {
            lam_i: Ev::from_interval(nd.lam_i),
            pos_i,
            pos_j,
            lo,
            hi,
            land: Coords::new(pos_j, nd.sig_j, rl, rh),
            start: Coords::new(pos_i, nd.sig_i, rl, rh),
            from_intervals: true,
        }
    }

    /// Writes the enclosures into the node's intervals.
    fn fill(&self, nd: &mut NodeData) {
        if self.from_intervals {
            return;
        }
        nd.lam_i = self.lam_i.interval();
        nd.pos_i = self.pos_i.interval();
        nd.pos_j = self.pos_j.interval();
        nd.hi = [self.hi[0].interval(), self.hi[1].interval()];
        for (l, f) in nd.lo.iter_mut().zip(self.lo) {
            *l = f.map(|x| x.interval());
        }
    }
}

/// Compatibility of the arc `a -> b` (Def 3.5) from the coordinates along the shared line:
/// `Some(answer)` when every comparison is decided, `None` otherwise. The landing set of `a`
/// and the start set of `b` are intervals of that line; they meet iff each lower bound of
/// one is at most each upper bound of the other (strictly when one of the two is open).
/// The comparisons within one node always hold for a strict pair (`max(a)/cos theta <=
/// min(b)`, `b > 0`), so only the cross comparisons are made.
#[inline]
fn compat_coords(a: &NodeF, b: &NodeF) -> Option<bool> {
    let mut undecided = false;
    for (l, u) in [(&a.land, &b.start), (&b.start, &a.land)] {
        let open = l.open_lo || u.open_hi;
        for x in &l.lo[..l.n_lo as usize] {
            for y in &u.hi[..u.n_hi as usize] {
                match y.sub(*x).sign() {
                    Some(1) => {}
                    Some(0) if !open => {}
                    Some(_) => return Some(false),
                    None => undecided = true,
                }
            }
        }
    }
    if undecided {
        None
    } else {
        Some(true)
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
    /// Plain-f64 data of every node (beside `nodes`).
    pub(crate) nf: Vec<NodeF>,
    /// The plain-f64 frame (`None`: the polygon is not well scaled).
    pub(crate) frame: Option<Frame>,
    /// Are the nodes' intervals filled ([`Graph::fill_intervals`])? Until then the nodes of
    /// the plain-f64 path carry unbounded (valid, useless) enclosures.
    pub(crate) filled: bool,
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

    /// Fills the nodes' interval enclosures from their plain-f64 data (before anything reads
    /// `lo`, `hi`, `pos_i`, `pos_j` or `lam_i` as numbers).
    pub(crate) fn fill_intervals(&mut self) {
        if !self.filled {
            for (nd, f) in self.nodes.iter_mut().zip(&self.nf) {
                f.fill(nd);
            }
            self.filled = true;
        }
    }

    /// [`Graph::fill_intervals`] for the nodes `v` with `which(v)` only.
    pub(crate) fn fill_nodes(&mut self, which: impl Fn(usize) -> bool) {
        if !self.filled {
            for (v, (nd, f)) in self.nodes.iter_mut().zip(&self.nf).enumerate() {
                if which(v) {
                    f.fill(nd);
                }
            }
        }
    }

    /// [`step_set_enc`] of node `v` with the tracker on `e_k` (plain f64 when the polygon is
    /// well scaled).
    pub(crate) fn step_set_enc(&self, ctx: &Ctx, v: usize, k: usize) -> Option<(f64, f64)> {
        match &self.frame {
            Some(f) => f.step_set_enc(ctx, &self.nodes[v], &self.nf[v], k),
            None => step_set_enc(ctx, &self.nodes[v], k),
        }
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
/// pair of bounds is decided, `None` otherwise (the former filter; tests compare with it).
#[cfg(test)]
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
/// (an over-approximation, sound for every later proof). The former filter, kept for tests.
#[cfg(test)]
pub(crate) fn compatible(ctx: &Ctx, a: &NodeData, b: &NodeData, exact_count: &mut u64) -> bool {
    if let Some(ans) = compat_fast(a, b) {
        return ans;
    }
    *exact_count += 1;
    let (lows, ups) = compat_bounds(ctx, a, b);
    nonempty(ctx, &lows, &ups).unwrap_or(true)
}

/// Is the arc `a -> b` compatible (Def 3.5)? Exact: the plain-f64 coordinates of both nodes
/// ([`compat_coords`]) decide when they can, else the exact radical forms; an undecided
/// exact sign keeps the arc (an over-approximation, sound for every later proof).
fn compatible_f(
    ctx: &Ctx,
    a: &NodeData,
    b: &NodeData,
    fa: &NodeF,
    fb: &NodeF,
    exact_count: &mut u64,
) -> bool {
    if let Some(ans) = compat_coords(fa, fb) {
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
    g.fill_intervals();
    g.fill_thetas(ctx.p);
    g
}

/// Largest step graph (nodes) whose arcs are found by trying every same-sense continuation
/// (a double loop over the in- and out-nodes of each edge); larger ones sweep the landing
/// intervals along each edge.
const SMALL_SWEEP: usize = 64;

/// [`build_graph`] from the ordered pairs ([`ordered_pairs`] of the strict pairs), with the
/// nodes' `theta` not yet computed (NaN: call [`Graph::fill_thetas`] before using them).
pub(crate) fn build_graph_ordered(ctx: &Ctx, ordered: &[(u32, u32)]) -> Graph {
    let p = ctx.p;
    let frame = Frame::new(p, ordered);
    let mut nodes: Vec<NodeData> = Vec::with_capacity(ordered.len());
    let mut nf: Vec<NodeF> = Vec::with_capacity(ordered.len());
    for &(i, j) in ordered {
        let (i, j) = (i as usize, j as usize);
        match frame.as_ref().and_then(|f| f.node(p, i, j)) {
            Some((nd, f)) => {
                nodes.push(nd);
                nf.push(f);
            }
            None => {
                let nd = NodeData::new_without_theta(p, i, j);
                nf.push(NodeF::from_node(&nd));
                nodes.push(nd);
            }
        }
    }
    let mut exact_compat = 0u64;
    let mut g = Graph {
        nodes,
        out: Vec::new(),
        arcs: Vec::new(),
        exact_compat: 0,
        nf,
        frame,
        filled: false,
    };
    let (out, arcs) = if g.nodes.len() <= SMALL_SWEEP {
        arcs_by_pairs(ctx, ordered, &g.nodes, &g.nf, &mut exact_compat)
    } else {
        g.fill_intervals(); // (the sweep reads them)
        arcs_by_sweep(ctx, ordered, &g.nodes, &g.nf, &mut exact_compat)
    };
    g.out = out;
    g.arcs = arcs;
    g.exact_compat = exact_compat;
    g
}

/// The arcs (CSR) by trying, for each node `(i, j)` in order, every out-node `(j, k)` (a run of
/// the sorted list, in increasing `k`): already sorted by `(from, to)`.
fn arcs_by_pairs(
    ctx: &Ctx,
    ordered: &[(u32, u32)],
    nodes: &[NodeData],
    nf: &[NodeF],
    exact_compat: &mut u64,
) -> (Vec<u32>, Vec<ArcData>) {
    let m = nodes.len();
    let mut out = Vec::with_capacity(m + 1);
    let mut arcs: Vec<ArcData> = Vec::with_capacity(2 * m);
    out.push(0u32);
    for (a, na) in nodes.iter().enumerate() {
        let j = na.j;
        let first = ordered.partition_point(|&(x, _)| x < j);
        for (b, &(x, k)) in ordered.iter().enumerate().skip(first) {
            if x != j {
                break;
            }
            let nb = &nodes[b];
            if k == na.i || nb.sense != na.sense {
                continue;
            }
            if compatible_f(ctx, na, nb, &nf[a], &nf[b], exact_compat) {
                arcs.push(ArcData {
                    to: b as u32,
                    sigma: na.sig_j * nb.sig_i,
                });
            }
        }
        out.push(arcs.len() as u32);
    }
    (out, arcs)
}

/// The arcs (CSR): per middle edge `j`, sweep the landing intervals (in-nodes `(i, j)`)
/// against the start intervals (out-nodes `(j, k)`) along line `j`, per sense; exact check
/// of the candidates.
fn arcs_by_sweep(
    ctx: &Ctx,
    ordered: &[(u32, u32)],
    nodes: &[NodeData],
    nf: &[NodeF],
    exact_compat: &mut u64,
) -> (Vec<u32>, Vec<ArcData>) {
    // arcs as (from, arc), sorted into CSR at the end (one buffer, not one per node)
    let mut arc_list: Vec<(u32, ArcData)> = Vec::new();
    let mut events: Vec<(f64, u8, u32)> = Vec::new();
    let mut act_in: Vec<u32> = Vec::new();
    let mut act_out: Vec<u32> = Vec::new();
    let mut try_arc = |a: u32, b: u32, list: &mut Vec<(u32, ArcData)>| {
        let (na, nb) = (&nodes[a as usize], &nodes[b as usize]);
        if nb.j == na.i || nb.sense != na.sense {
            return;
        }
        if compatible_f(ctx, na, nb, &nf[a as usize], &nf[b as usize], exact_compat) {
            list.push((
                a,
                ArcData {
                    to: b,
                    sigma: na.sig_j * nb.sig_i,
                },
            ));
        }
    };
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
                            try_arc(a, id, &mut arc_list);
                        }
                        act_out.push(id);
                    } else {
                        for &b in &act_out {
                            try_arc(id, b, &mut arc_list);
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
    (out, arcs)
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
    tracker_dirs_of(nd, det_sign(p, i, k), det_sign(p, j, k), || {
        (dot_sgn(p, i, k), dot_sgn(p, j, k))
    })
}

/// [`tracker_dirs`] from the signs `det_ik = sign det(d_i, d_k)`, `det_jk` and, asked only
/// when the normals span, `dots() = (sign d_i . d_k, sign d_j . d_k)`.
fn tracker_dirs_of(
    nd: &NodeData,
    det_ik: i8,
    det_jk: i8,
    dots: impl FnOnce() -> (i8, i8),
) -> Option<([(u8, i8); 4], usize)> {
    let s = nd.sense;
    let det_ij = -s;
    // normals positively span: det(d_i,d_j), det(d_j,d_k), det(d_k,d_i) one strict sign
    if det_ij == 0 || det_jk != det_ij || -det_ik != det_ij {
        return None;
    }
    let (dot_ik, dot_jk) = dots();
    let mut v = [(0u8, 0i8); 4];
    let mut n = 0;
    v[n] = (0, nd.sig_i * dot_ik);
    n += 1;
    v[n] = (1, nd.sig_j * dot_jk);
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

    /// Is the exact rational `x` inside the `Ev`'s enclosure?
    fn ev_contains(x: &Rational, e: &Ev) -> bool {
        let (lo, hi) = (e.lower(), e.upper());
        lo.is_finite()
            && hi.is_finite()
            && rational_from_f64(lo) <= *x
            && *x <= rational_from_f64(hi)
    }

    /// Chains of `Ev` operations on random floats of all magnitudes (down to `2^-1070`, into
    /// the subnormal range, and cancellations) enclose the exact rational results; an exact
    /// `Ev` is the exact value; the sign is the exact sign when decided.
    #[test]
    fn ev_operations_enclose_exact_results() {
        let mut r = crate::random::SplitMix64::new(91);
        let unit =
            |r: &mut crate::random::SplitMix64| (r.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let mut checked = 0;
        for _ in 0..4000 {
            let scale = [1.0, 1e-300, 2f64.powi(-1000), 1e250, 3.0][r.below(5) as usize];
            let mut vals: Vec<(Ev, Rational)> = (0..4)
                .map(|_| {
                    let x = (unit(&mut r) - 0.5) * scale;
                    let x = if r.below(4) == 0 { x.round() } else { x };
                    (Ev::exact(x), rational_from_f64(x))
                })
                .collect();
            for _ in 0..8 {
                let a = r.below(vals.len() as u64) as usize;
                let b = r.below(vals.len() as u64) as usize;
                let (ea, xa) = vals[a].clone();
                let (eb, xb) = vals[b].clone();
                let out = match r.below(4) {
                    0 => Some((ea.add(eb), xa + xb)),
                    1 => Some((ea.sub(eb), xa - xb)),
                    2 => Some((ea.mul(eb), xa * xb)),
                    _ => ea.div(eb).map(|q| (q, xa / xb)),
                };
                let Some((e, x)) = out else { continue };
                if !(e.v.is_finite() && e.e.is_finite()) {
                    continue;
                }
                assert!(ev_contains(&x, &e), "{e:?} {x}");
                if e.e == 0.0 {
                    assert_eq!(rational_from_f64(e.v), x);
                }
                if let Some(sg) = e.sign() {
                    assert_eq!(sg, crate::numeric::rational_sign(&x));
                }
                checked += 1;
                vals.push((e, x));
            }
        }
        assert!(checked > 20000, "{checked}");
        // square roots: sqrt(x) in [lower, upper] iff lower^2 <= x <= upper^2 (lower >= 0)
        for _ in 0..2000 {
            let x = unit(&mut r) * [1.0, 1e-280, 1e280][r.below(3) as usize];
            let d = Ev { v: x, e: x * 1e-15 };
            let Some(s) = d.sqrt() else { continue };
            let lo = rational_from_f64(s.lower().max(0.0));
            let hi = rational_from_f64(s.upper());
            let (xl, xh) = (
                rational_from_f64(x - x * 1e-15),
                rational_from_f64(x + x * 1e-15),
            );
            assert!(lo.clone() * lo <= xl && xh <= hi.clone() * hi);
        }
    }

    /// Random, lattice and skewed polygons: float coordinates (general mode), integer ones
    /// (exact level 1), axis-parallel edges (perfect squares), one-ulp perturbations.
    fn frame_polygons() -> Vec<Polygon> {
        let mut out = Vec::new();
        let mut r = crate::random::SplitMix64::new(23);
        while out.len() < 600 {
            let n = 3 + r.below(7) as usize;
            let kind = r.below(4);
            let v: Vec<[f64; 2]> = (0..n)
                .map(|_| {
                    let (x, y) = (r.below(2001) as f64, r.below(2001) as f64);
                    match kind {
                        0 => [x * 0.37 - 300.0, y * 0.11 - 90.0],
                        1 => [x - 1000.0, y],
                        2 => [(x / 200.0).round(), (y / 200.0).round()],
                        _ => [x * 1e-7 + 1.0, y * 3e5],
                    }
                })
                .collect();
            let mut v = if kind == 2 {
                let pts: Vec<(i64, i64)> = v.iter().map(|q| (q[0] as i64, q[1] as i64)).collect();
                crate::random::lattice_hull(&pts)
                    .into_iter()
                    .map(|(x, y)| [x as f64, y as f64])
                    .collect()
            } else {
                v
            };
            if r.below(5) == 0 && !v.is_empty() {
                let i = r.below(v.len() as u64) as usize;
                v[i][0] = v[i][0].next_up();
            }
            if let Ok(p) = Polygon::new(&v) {
                out.push(p);
            }
        }
        for n in 3..=12 {
            for seed in 0..30 {
                out.push(
                    Polygon::new(&crate::random::random_convex_polygon(n, seed).unwrap()).unwrap(),
                );
            }
        }
        out
    }

    /// [`Frame::node`]'s enclosures contain the exact values (against exact rationals), its
    /// signs and touch flags are the exact ones, and [`Frame::step_set_enc`] is an outer
    /// enclosure of the exact step set (as [`step_set_enc`]).
    #[test]
    fn frame_enclosures_contain_the_exact_values() {
        let (mut nodes, mut exact_mode, mut steps) = (0, 0, 0);
        for p in frame_polygons() {
            let pairs = strict_pairs_of(&p).unwrap();
            let ordered = ordered_pairs(&pairs);
            let Some(frame) = Frame::new(&p, &ordered) else {
                continue;
            };
            exact_mode += usize::from(frame.c1 == 0.0);
            let ctx = Ctx::new(&p, crate::numeric::radical::DEFAULT_WORK_BUDGET);
            for &(a, b) in &ordered {
                let (a, b) = (a as usize, b as usize);
                let Some((mut nd, nf)) = frame.node(&p, a, b) else {
                    continue;
                };
                nodes += 1;
                nf.fill(&mut nd);
                let old = NodeData::new_without_theta(&p, a, b);
                assert_eq!(
                    (nd.sense, nd.sig_i, nd.sig_j),
                    (old.sense, old.sig_i, old.sig_j)
                );
                assert_eq!(nd.lo_open(), old.lo_open());
                assert_eq!(
                    (nd.lo[0].is_some(), nd.lo[1].is_some()),
                    (old.lo[0].is_some(), old.lo[1].is_some())
                );
                let (au, bu) = (a as u32, b as u32);
                let lam = crate::cycle::quantity::lambda::<Rational>(&p, a, b);
                assert!(ev_contains(&lam, &nf.lam_i));
                assert!(contains(&p, nd.pos_i, coeff(&p, Prim::Pos(au, bu)), a));
                assert!(contains(&p, nd.pos_j, coeff(&p, Prim::Pos(bu, au)), b));
                if let Some(iv) = nd.lo[0] {
                    assert!(contains(&p, iv, coeff(&p, Prim::LowCos(au, bu)), b));
                }
                if let Some(iv) = nd.lo[1] {
                    assert!(contains(&p, iv, coeff(&p, Prim::LowCos(bu, au)), a));
                }
                for (h, x, y, sig) in [(nd.hi[0], a, b, nd.sig_i), (nd.hi[1], b, a, nd.sig_j)] {
                    let l = crate::cycle::quantity::lambda::<Rational>(&p, x, y);
                    let q = if sig > 0 {
                        Rational::from_i64(1) - l
                    } else {
                        l
                    };
                    assert!(contains(&p, h, q, x));
                }
                for k in 0..p.n() {
                    if k == a || k == b {
                        continue;
                    }
                    let set = step_set(&ctx, &nd, k);
                    let enc = frame.step_set_enc(&ctx, &nd, &nf, k);
                    assert_eq!(set.empty, enc.is_none());
                    let Some((lo, hi)) = enc else { continue };
                    steps += 1;
                    let exact = |bd: &Bound| ctx.radical_sum(&bd.form);
                    let max_low = set
                        .lows
                        .iter()
                        .map(|(bd, _)| crate::cycle::quantity::precise_value(&exact(bd)))
                        .fold(0.0f64, f64::max);
                    let min_up = set
                        .ups
                        .iter()
                        .map(|(bd, _)| crate::cycle::quantity::precise_value(&exact(bd)))
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        lo <= max_low + 1e-12 * (1.0 + max_low.abs()),
                        "{lo} {max_low}"
                    );
                    assert!(hi >= min_up - 1e-12 * (1.0 + min_up.abs()), "{hi} {min_up}");
                }
            }
        }
        assert!(
            nodes > 2000 && exact_mode > 200 && steps > 2000,
            "{nodes} {exact_mode} {steps}"
        );
    }

    /// The coordinate filter decides compatibility as the exact test does (whenever it
    /// decides), and the small graphs' arcs equal the sweep's.
    #[test]
    fn coordinate_compatibility_equals_exact() {
        let mut decided = 0;
        for p in frame_polygons() {
            let ctx = Ctx::new(&p, crate::numeric::radical::DEFAULT_WORK_BUDGET);
            let pairs = strict_pairs_of(&p).unwrap();
            let ordered = ordered_pairs(&pairs);
            let g = build_graph_ordered(&ctx, &ordered);
            for (a, na) in g.nodes.iter().enumerate() {
                for (b, nb) in g.nodes.iter().enumerate() {
                    if nb.i != na.j || nb.j == na.i || nb.sense != na.sense {
                        continue;
                    }
                    let (lows, ups) = compat_bounds(&ctx, na, nb);
                    let want = nonempty(&ctx, &lows, &ups).unwrap();
                    if let Some(got) = compat_coords(&g.nf[a], &g.nf[b]) {
                        assert_eq!(got, want);
                        decided += 1;
                    }
                    let mut c = 0;
                    assert_eq!(compatible(&ctx, na, nb, &mut c), want);
                    let arc = g.out_arcs(a).any(|(_, x)| x.to as usize == b);
                    assert_eq!(arc, want);
                }
            }
            let mut c = 0;
            let (o1, a1) = arcs_by_pairs(&ctx, &ordered, &g.nodes, &g.nf, &mut c);
            let mut filled = build_graph_ordered(&ctx, &ordered);
            filled.fill_intervals();
            let (o2, a2) = arcs_by_sweep(&ctx, &ordered, &filled.nodes, &filled.nf, &mut c);
            assert_eq!(o1, o2);
            let key = |a: &[ArcData]| a.iter().map(|x| (x.to, x.sigma)).collect::<Vec<_>>();
            assert_eq!(key(&a1), key(&a2));
        }
        assert!(decided > 1000, "{decided}");
    }
}
