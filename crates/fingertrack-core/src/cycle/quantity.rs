//! Cycle quantities as exact radical linear forms (internal).
//!
//! Every length a robust cycle compares is `q sqrt(|d_e|^2)` for one edge `e` with `q`
//! rational in the input coordinates. A [`Prim`] names one such quantity by its recipe; a
//! [`Form`] is an integer combination of prims. Its sign is decided by the interval filter
//! (each prim's f64 enclosure) and, only when that cannot decide, exactly: every prim's
//! rational coefficient is computed in [`Rational`] from the same generic formula and the sum
//! goes to [`RadicalSum`].
//!
//! Notation (SPEC 5): `d_e = v_{e+1} - v_e`, `D_e = |d_e|^2`; the apex of a non-parallel pair
//! is `V = v_x + lambda(x, y) d_x`; the ray of edge `x` in the pair `{x, y}` is
//! `u = sigma(x; y) t_x` with `sigma(x; y) = -sign det(d_x, d_y)`. Positions along line `x`
//! are measured from `v_x` along `t_x`: `Pos(x, y) = lambda(x, y) sqrt(D_x)` is the apex,
//! `Len(x) = sqrt(D_x)` is `v_{x+1}`.

use crate::numeric::ddouble::Dd;
use crate::numeric::radical::{Field, RadicalSum};
use crate::numeric::unreduced::Unreduced;
use crate::numeric::{Interval, Rational, Scalar};
use crate::polygon::Polygon;
use crate::predicates::{cross_sign, dot_sign, orient};
use std::cell::{Cell, RefCell};
use std::collections::hash_map::DefaultHasher;
use std::collections::HashMap;
use std::hash::BuildHasherDefault;

/// One radical quantity `coefficient * sqrt(D_radicand)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum Prim {
    /// `sqrt(D_e)`: the position of `v_{e+1}` along line `e`.
    Len(u32),
    /// `lambda(e, o) sqrt(D_e)`: the position of the apex of `{e, o}` along line `e`.
    Pos(u32, u32),
    /// `a_x / cos theta_xy` (the near end of `e_x`, `a_x > 0`): radicand `D_y`.
    LowCos(u32, u32),
    /// Tracker bound of the step on node `(i, j)` with the tracker on `e_k`: the apex distance
    /// at which the foot of `V + rho w` on line `k` has parameter `b` (0 or 1), for the
    /// direction `w` = `u_i` (0), `u_j` (1), `+t_k` (2), `-t_k` (3).
    Track {
        i: u32,
        j: u32,
        k: u32,
        w: u8,
        b: u8,
    },
}

impl Prim {
    /// The edge whose squared length is the radicand.
    pub(crate) fn radicand(&self) -> u32 {
        match *self {
            Prim::Len(e) | Prim::Pos(e, _) => e,
            Prim::LowCos(_, y) => y,
            Prim::Track { i, j, k, w, .. } => match w {
                0 => i,
                1 => j,
                _ => k,
            },
        }
    }
}

#[inline(always)]
pub(crate) fn vtx<T: Field>(p: &Polygon, e: usize) -> (T, T) {
    let v = p.vertex(e);
    (T::from_f64(v.x), T::from_f64(v.y))
}

#[inline(always)]
pub(crate) fn dvec<T: Field>(p: &Polygon, e: usize) -> (T, T) {
    let (a, b) = p.edge(e);
    (
        T::from_f64(b.x) - T::from_f64(a.x),
        T::from_f64(b.y) - T::from_f64(a.y),
    )
}

#[inline(always)]
pub(crate) fn dot<T: Field>(a: &(T, T), b: &(T, T)) -> T {
    a.0.clone() * b.0.clone() + a.1.clone() * b.1.clone()
}

#[inline(always)]
pub(crate) fn det<T: Field>(a: &(T, T), b: &(T, T)) -> T {
    a.0.clone() * b.1.clone() - a.1.clone() * b.0.clone()
}

/// The unit direction of `v` computed without under- or overflow (scaled by its largest
/// component first); metric only.
pub(crate) fn unit(v: &crate::geometry::Vector) -> crate::geometry::Vector {
    let m = v.x.abs().max(v.y.abs());
    if m == 0.0 || !m.is_finite() {
        return *v;
    }
    let w = v / m;
    w / w.x.hypot(w.y)
}

/// `D_e = |d_e|^2`.
#[inline]
pub(crate) fn sq_len<T: Field>(p: &Polygon, e: usize) -> T {
    let d = dvec::<T>(p, e);
    dot(&d, &d)
}

/// `lambda(e, o)`: the apex of `{e, o}` is `v_e + lambda d_e`.
pub(crate) fn lambda<T: Field>(p: &Polygon, e: usize, o: usize) -> T {
    let ve = vtx::<T>(p, e);
    let vo = vtx::<T>(p, o);
    let de = dvec::<T>(p, e);
    let d_o = dvec::<T>(p, o);
    let w = (vo.0 - ve.0, vo.1 - ve.1);
    det(&w, &d_o).div(det(&de, &d_o))
}

/// `tau = s_k(V_ij)`: the parameter on edge `k` of the foot of the apex of `{i, j}`.
pub(crate) fn tau<T: Field>(p: &Polygon, i: usize, j: usize, k: usize) -> T {
    tau_with_lambda(p, lambda::<T>(p, i, j), i, k)
}

/// [`tau`] from `l = lambda(i, j)` (the same operations in the same order: with `l` from
/// [`lambda`] the same value, bit for bit in [`Interval`]).
#[inline]
pub(crate) fn tau_with_lambda<T: Field>(p: &Polygon, l: T, i: usize, k: usize) -> T {
    let vi = vtx::<T>(p, i);
    let di = dvec::<T>(p, i);
    let vk = vtx::<T>(p, k);
    let dk = dvec::<T>(p, k);
    let w = (vi.0 + l.clone() * di.0 - vk.0, vi.1 + l * di.1 - vk.1);
    dot(&w, &dk).div(dot(&dk, &dk))
}

/// Shewchuk's `ccwerrboundA`, `(3 + 16 eps) eps` with `eps = 2^-53`: the static error bound
/// of two rounded products of rounded differences of floats, added or subtracted (his
/// `orient2d` stage A; "Adaptive precision floating-point arithmetic and fast robust
/// geometric predicates", 1997, section 4.3). It assumes no overflow and no underflow,
/// which [`Polygon::is_well_scaled`] guarantees: nonzero coordinates in `[2^-300, 2^300]`
/// make every nonzero difference at least `2^-352` and every product at most `2^602`.
const ERRBOUND_2X2: f64 = (3.0 + 16.0 * f64::EPSILON / 2.0) * (f64::EPSILON / 2.0);

/// The certified sign of `s = p1 ± p2` (`mag = |p1| + |p2|`) under [`ERRBOUND_2X2`], or 0 when
/// the bound does not decide. Exact zeros (`mag == 0`: a zero difference, which is exact)
/// are not decided here either.
#[inline]
fn static_sign(s: f64, mag: f64) -> i8 {
    if s > ERRBOUND_2X2 * mag {
        1
    } else if -s > ERRBOUND_2X2 * mag {
        -1
    } else {
        0
    }
}

/// Exact `sign det(d_a, d_b)`: the static filter on well-scaled polygons, the exact
/// predicate ([`cross_sign`]) when it cannot decide.
#[inline(always)]
pub(crate) fn det_sign(p: &Polygon, a: usize, b: usize) -> i8 {
    let v = p.vertices();
    let n = v.len();
    if a < n && b < n && p.is_well_scaled() {
        // the same endpoints as `p.edge`, indexed directly
        let (a0, a1) = (&v[a], &v[if a + 1 == n { 0 } else { a + 1 }]);
        let (b0, b1) = (&v[b], &v[if b + 1 == n { 0 } else { b + 1 }]);
        let t1 = (a1.x - a0.x) * (b1.y - b0.y);
        let t2 = (a1.y - a0.y) * (b1.x - b0.x);
        let s = static_sign(t1 - t2, t1.abs() + t2.abs());
        if s != 0 {
            return s;
        }
    }
    det_sign_exact(p, a, b)
}

/// The exact fallback of [`det_sign`] (out of line).
#[inline(never)]
fn det_sign_exact(p: &Polygon, a: usize, b: usize) -> i8 {
    let (a0, a1) = p.edge(a);
    let (b0, b1) = p.edge(b);
    cross_sign(a0, a1, b0, b1)
}

/// Exact `sign (d_a . d_b)` (static filter first, as [`det_sign`]).
#[inline(always)]
pub(crate) fn dot_sgn(p: &Polygon, a: usize, b: usize) -> i8 {
    let v = p.vertices();
    let n = v.len();
    if a < n && b < n && p.is_well_scaled() {
        let (a0, a1) = (&v[a], &v[if a + 1 == n { 0 } else { a + 1 }]);
        let (b0, b1) = (&v[b], &v[if b + 1 == n { 0 } else { b + 1 }]);
        let t1 = (a1.x - a0.x) * (b1.x - b0.x);
        let t2 = (a1.y - a0.y) * (b1.y - b0.y);
        let s = static_sign(t1 + t2, t1.abs() + t2.abs());
        if s != 0 {
            return s;
        }
    }
    dot_sgn_exact(p, a, b)
}

/// The exact fallback of [`dot_sgn`] (out of line).
#[inline(never)]
fn dot_sgn_exact(p: &Polygon, a: usize, b: usize) -> i8 {
    let (a0, a1) = p.edge(a);
    let (b0, b1) = p.edge(b);
    dot_sign(a0, a1, b0, b1)
}

/// `sigma(x; y) = -sign det(d_x, d_y)`: the ray of `e_x` in the wedge of `{x, y}` is
/// `sigma t_x`.
#[inline]
pub(crate) fn ray_sigma(p: &Polygon, x: usize, y: usize) -> i8 {
    -det_sign(p, x, y)
}

/// Does an endpoint of `e_x` lie on line `y` (exactly)? For an edge on its closed ray this
/// means `a_x = 0` (the apex is its near end).
pub(crate) fn touches_line(p: &Polygon, x: usize, y: usize) -> bool {
    let (y0, y1) = p.edge(y);
    let (x0, x1) = p.edge(x);
    orient(y0, y1, x0) == 0 || orient(y0, y1, x1) == 0
}

/// The rational coefficient of a prim, from the same formula in any field.
pub(crate) fn coeff<T: Field>(p: &Polygon, prim: Prim) -> T {
    match prim {
        Prim::Len(_) => T::from_i64(1),
        Prim::Pos(e, o) | Prim::LowCos(e, o) => coeff_with(
            p,
            prim,
            lambda::<T>(p, e as usize, o as usize),
            T::from_i64(0),
        ),
        Prim::Track { i, j, k, .. } => coeff_with(
            p,
            prim,
            T::from_i64(0),
            tau::<T>(p, i as usize, j as usize, k as usize),
        ),
    }
}

/// [`coeff`] from `lam = lambda(e, o)` of the prim's pair (`(e, o)` = `(x, y)` for
/// [`Prim::Pos`] and [`Prim::LowCos`]; unused otherwise) and, for [`Prim::Track`],
/// `tau = tau(i, j, k)` (unused otherwise): the operations of
/// [`coeff`] in the same order, so the same value (bit for bit in [`Interval`]) when `lam`
/// and `tau` are.
pub(crate) fn coeff_with<T: Field>(p: &Polygon, prim: Prim, lam: T, tau: T) -> T {
    match prim {
        Prim::Len(_) => T::from_i64(1),
        Prim::Pos(..) => lam,
        Prim::LowCos(x, y) => {
            let (x, y) = (x as usize, y as usize);
            let l = lam;
            let near = if ray_sigma(p, x, y) > 0 {
                -l
            } else {
                l - T::from_i64(1)
            };
            let dx = dvec::<T>(p, x);
            let dy = dvec::<T>(p, y);
            near * dot(&dx, &dx) * T::from_i64(-1).div(dot(&dx, &dy))
        }
        Prim::Track { i, j, k, w, b } => {
            let bt = T::from_i64(i64::from(b)) - tau;
            match w {
                0 | 1 => bt * track_factor::<T>(p, i, j, k, w),
                2 => bt,
                _ => -bt,
            }
        }
    }
}

/// The factor `D_k / (sigma(x; y) d_x . d_k)` of a [`Prim::Track`] coefficient with `w` 0
/// (`(x, y) = (i, j)`) or 1 (`(j, i)`): the coefficient is `(b - tau) * factor`.
#[inline]
pub(crate) fn track_factor<T: Field>(p: &Polygon, i: u32, j: u32, k: u32, w: u8) -> T {
    let (i, j, k) = (i as usize, j as usize, k as usize);
    let (x, y) = if w == 0 { (i, j) } else { (j, i) };
    let dx = dvec::<T>(p, x);
    let dk = dvec::<T>(p, k);
    let mu = dot(&dx, &dk) * T::from_i64(i64::from(ray_sigma(p, x, y)));
    dot(&dk, &dk).div(mu)
}

/// A certified enclosure of a prim's value ([`Ctx::form`] computes the same enclosure with
/// cached subexpressions; this is its reference).
#[cfg(test)] // the reference the tests compare the in-place code with
#[inline]
pub(crate) fn prim_iv(p: &Polygon, prim: Prim) -> Interval {
    let c = coeff::<Interval>(p, prim);
    match prim {
        Prim::Len(e) => sq_len::<Interval>(p, e as usize).sqrt(),
        _ => c * sq_len::<Interval>(p, prim.radicand() as usize).sqrt(),
    }
}

/// One term of a [`Form`]: `(prim, multiplier, enclosure of the prim)`.
pub(crate) type Term = (Prim, i64, Interval);

/// Terms a [`Terms`] list holds without a heap allocation.
const INLINE_TERMS: usize = 2;

/// The list of a form's terms: up to [`INLINE_TERMS`] inline, more on the heap (most forms
/// of a walk check have few terms; a heap list costs an allocation per form and per copy).
/// It dereferences to a slice of its terms, in order.
#[derive(Clone)]
#[allow(clippy::large_enum_variant)] // inline on purpose: the point is to avoid the heap
pub(crate) enum Terms {
    /// `buf[..len]`.
    Inline { len: u32, buf: [Term; INLINE_TERMS] },
    /// More than [`INLINE_TERMS`] terms at some point.
    Heap(Vec<Term>),
}

const NO_TERM: Term = (Prim::Len(0), 0, Interval { lo: 0.0, hi: 0.0 });

impl Terms {
    /// The empty list.
    #[inline]
    pub(crate) fn new() -> Self {
        Terms::Inline {
            len: 0,
            buf: [NO_TERM; INLINE_TERMS],
        }
    }

    /// An empty list with room for `n` terms.
    #[inline]
    fn with_capacity(n: usize) -> Self {
        if n <= INLINE_TERMS {
            Terms::new()
        } else {
            Terms::Heap(Vec::with_capacity(n))
        }
    }

    /// Appends a term.
    #[inline]
    pub(crate) fn push(&mut self, t: Term) {
        match self {
            Terms::Inline { len, buf } => {
                let n = *len as usize;
                if n < INLINE_TERMS {
                    buf[n] = t;
                    *len += 1;
                } else {
                    let mut v = Vec::with_capacity(2 * INLINE_TERMS);
                    v.extend_from_slice(&buf[..]);
                    v.push(t);
                    *self = Terms::Heap(v);
                }
            }
            Terms::Heap(v) => v.push(t),
        }
    }

    /// Removes and returns the last term.
    #[inline]
    pub(crate) fn pop(&mut self) -> Option<Term> {
        match self {
            Terms::Inline { len, buf } => {
                if *len == 0 {
                    None
                } else {
                    *len -= 1;
                    Some(buf[*len as usize])
                }
            }
            Terms::Heap(v) => v.pop(),
        }
    }

    /// Removes the term at `pos`, replacing it by the last one (as `Vec::swap_remove`).
    #[inline]
    fn swap_remove(&mut self, pos: usize) -> Term {
        let last = self.len() - 1;
        self.swap(pos, last);
        self.pop().unwrap_or(NO_TERM)
    }

    /// Removes every term.
    #[inline]
    fn clear(&mut self) {
        match self {
            Terms::Inline { len, .. } => *len = 0,
            Terms::Heap(v) => v.clear(),
        }
    }

    /// Makes room for `n` more terms.
    #[inline]
    fn reserve(&mut self, n: usize) {
        match self {
            Terms::Inline { len, buf } => {
                let k = *len as usize;
                if k + n > INLINE_TERMS {
                    let mut v = Vec::with_capacity(k + n);
                    v.extend_from_slice(&buf[..k]);
                    *self = Terms::Heap(v);
                }
            }
            Terms::Heap(v) => v.reserve(n),
        }
    }
}

impl Default for Terms {
    fn default() -> Self {
        Terms::new()
    }
}

impl std::ops::Deref for Terms {
    type Target = [Term];
    #[inline]
    fn deref(&self) -> &[Term] {
        match self {
            Terms::Inline { len, buf } => &buf[..*len as usize],
            Terms::Heap(v) => v,
        }
    }
}

impl std::ops::DerefMut for Terms {
    #[inline]
    fn deref_mut(&mut self) -> &mut [Term] {
        match self {
            Terms::Inline { len, buf } => &mut buf[..*len as usize],
            Terms::Heap(v) => v,
        }
    }
}

impl PartialEq for Terms {
    fn eq(&self, o: &Terms) -> bool {
        **self == **o
    }
}

impl std::fmt::Debug for Terms {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        (**self).fmt(f)
    }
}

/// An integer combination of prims (terms with equal prims merged).
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Form {
    /// `(prim, multiplier, enclosure of the prim)`.
    pub(crate) terms: Terms,
}

impl Form {
    pub(crate) fn zero() -> Self {
        Form {
            terms: Terms::new(),
        }
    }

    pub(crate) fn add_prim(&mut self, prim: Prim, mult: i64, iv: Interval) {
        if mult == 0 {
            return;
        }
        if let Some(pos) = self.terms.iter().position(|t| t.0 == prim) {
            self.terms[pos].1 += mult;
            if self.terms[pos].1 == 0 {
                self.terms.swap_remove(pos);
            }
        } else {
            self.terms.push((prim, mult, iv));
        }
    }

    /// `self += mult * other`.
    pub(crate) fn add_form(&mut self, other: &Form, mult: i64) {
        if mult == 0 {
            return;
        }
        if self.terms.is_empty() {
            // the terms of a form have distinct prims and nonzero multipliers: nothing to
            // merge (the same terms, in the same order, as adding them one by one)
            self.terms.reserve(other.terms.len());
            for &(prim, m, iv) in other.terms.iter() {
                self.terms.push((prim, m * mult, iv));
            }
            return;
        }
        self.terms.reserve(other.terms.len());
        for &(prim, m, iv) in other.terms.iter() {
            self.add_prim(prim, m * mult, iv);
        }
    }

    /// `a * self + b * other`.
    pub(crate) fn combine(&self, a: i64, other: &Form, b: i64) -> Form {
        let mut f = Form {
            terms: Terms::with_capacity(self.terms.len() + other.terms.len()),
        };
        f.add_form(self, a);
        f.add_form(other, b);
        f
    }

    /// [`Form::combine`] into `out` (its old terms are dropped; its buffer is reused).
    pub(crate) fn combine_into(&self, a: i64, other: &Form, b: i64, out: &mut Form) {
        out.terms.clear();
        out.add_form(self, a);
        out.add_form(other, b);
    }

    pub(crate) fn scaled(&self, k: i64) -> Form {
        if k == 0 {
            return Form::zero();
        }
        Form {
            terms: {
                let mut t = self.terms.clone();
                for x in t.iter_mut() {
                    x.1 *= k;
                }
                t
            },
        }
    }

    pub(crate) fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Certified enclosure of the value.
    pub(crate) fn iv(&self) -> Interval {
        let mut acc = Interval::point(0.0);
        for &(_, m, iv) in self.terms.iter() {
            acc = match m {
                1 => acc + iv,
                -1 => acc - iv,
                _ => acc + Interval::point(m as f64) * iv,
            };
        }
        acc
    }
}

/// Cost counters of the exact path.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct ExactStats {
    /// Signs the filter could not decide (sent to the exact path).
    pub(crate) fallbacks: u64,
    /// Work spent by the exact path (word products).
    pub(crate) work: u64,
    /// Exact signs abandoned because the work budget was exceeded.
    pub(crate) undecided: u64,
}

/// Polygon plus caches and counters for exact decisions.
pub(crate) struct Ctx<'a> {
    pub(crate) p: &'a Polygon,
    /// Work budget of one exact sign.
    pub(crate) exact_budget: u64,
    stats: Cell<ExactStats>,
    /// The polygon's size (largest bounding-box extent), computed on first use.
    scale: Cell<f64>,
    coeffs: RefCell<Option<ExactCache<Prim>>>,
    radicands: RefCell<Option<ExactCache<u32>>>,
    /// Enclosures of the prims used so far (at most [`IV_CACHE`]).
    ivs: RefCell<KeyCache<Interval>>,
    /// Enclosures of the shared subexpressions of prims used so far (at most [`IV_CACHE`]):
    /// `lambda(e, o)`, `tau(i, j, k)`, `sqrt(D_e)` and [`track_factor`].
    subs: RefCell<KeyCache<Interval>>,
    /// The polygon's diameter ([`Polygon::diameter`]), computed on first use.
    diameter: Cell<f64>,
    /// Double-double values of the prims used by [`Ctx::precise_fast`] (at most
    /// [`IV_CACHE`]).
    dds: RefCell<KeyCache<Dd>>,
}

/// A cache of exact values (made on first use: most contexts never take the exact path); its
/// hasher has fixed keys (`RandomState::new` reads thread-local keys: about 60 instructions
/// per context).
type ExactCache<K> = HashMap<K, Rational, BuildHasherDefault<DefaultHasher>>;

/// Prim enclosures [`Ctx::form`] remembers.
const IV_CACHE: usize = 128;

/// Looks `key` up in a short cache list, or computes, remembers (while the list is shorter
/// than [`IV_CACHE`]) and returns its value.
#[inline]
fn cached<V: Copy>(cache: &RefCell<KeyCache<V>>, key: u128, compute: impl FnOnce() -> V) -> V {
    {
        let c = cache.borrow();
        if let Some(pos) = c.keys.iter().position(|&k| k == key) {
            return c.vals[pos];
        }
    }
    let v = compute();
    let mut c = cache.borrow_mut();
    if c.keys.len() < IV_CACHE {
        if c.keys.is_empty() {
            c.keys.reserve(16);
            c.vals.reserve(16);
        }
        c.keys.push(key);
        c.vals.push(v);
    }
    v
}

/// A short cache: keys (packed into `u128`, searched linearly) and values.
#[derive(Debug)]
struct KeyCache<V> {
    keys: Vec<u128>,
    vals: Vec<V>,
}

impl<V> Default for KeyCache<V> {
    fn default() -> Self {
        KeyCache {
            keys: Vec::new(),
            vals: Vec::new(),
        }
    }
}

impl Prim {
    /// An injective packing of the prim into 128 bits (the key of [`Ctx`]'s caches).
    #[inline]
    fn key(&self) -> u128 {
        let w = |x: u32| u128::from(x);
        match *self {
            Prim::Len(e) => w(e),
            Prim::Pos(e, o) => 1 << 124 | w(e) << 32 | w(o),
            Prim::LowCos(x, y) => 2 << 124 | w(x) << 32 | w(y),
            Prim::Track { i, j, k, w: d, b } => {
                3 << 124
                    | (u128::from(d) << 8 | u128::from(b)) << 96
                    | w(i) << 64
                    | w(j) << 32
                    | w(k)
            }
        }
    }
}

/// The key of a pair `(e, o)` or a triple `(i, j, k)` (with a tag).
#[inline]
fn key3(tag: u8, a: u32, b: u32, c: u32) -> u128 {
    u128::from(tag) << 96 | u128::from(a) << 64 | u128::from(b) << 32 | u128::from(c)
}

impl<'a> Ctx<'a> {
    pub(crate) fn new(p: &'a Polygon, exact_budget: u64) -> Self {
        Ctx {
            p,
            exact_budget,
            stats: Cell::new(ExactStats::default()),
            scale: Cell::new(f64::NAN),
            coeffs: RefCell::new(None),
            radicands: RefCell::new(None),
            ivs: RefCell::default(),
            subs: RefCell::default(),
            diameter: Cell::new(f64::NAN),
            dds: RefCell::default(),
        }
    }

    /// The prim's value as a [`Dd`] (its formula of [`coeff`] times the square root of its
    /// radicand, evaluated in [`Dd`]), computed once per context.
    fn prim_dd(&self, prim: Prim) -> Dd {
        cached(&self.dds, prim.key(), || {
            let p = self.p;
            let root = sq_len::<Dd>(p, prim.radicand() as usize).sqrt();
            match prim {
                Prim::Len(_) => root,
                _ => coeff::<Dd>(p, prim) * root,
            }
        })
    }

    /// `precise_value_pow2(&self.radical_sum(f), k)` (for `k` in `-4..=4`), bit for bit,
    /// without the exact numbers when a double-double evaluation decides it; `None` when it
    /// does not (then only the exact path knows the answer).
    ///
    /// # Why the answer is the same
    /// Let `V = sum_t q_t sqrt(r_t)` be the exact value (the terms of
    /// [`Ctx::radical_sum`]; `T_t = |q_t| sqrt(r_t)` is `|m|` times the prim's value, so
    /// `T_t <= Tmax` computed from the prims' enclosures). [`precise_value_pow2`] computes
    /// `acc = sum_t trunc(qn_t isqrt(rn_t rd_t 4^S) / (qd_t rd_t))` with
    /// `S = max(180 - emax, 0)`, then `top = floor(acc / 2^drop)` (`drop = max(bits(acc) -
    /// 64, 0)`; `>>` of a negative `BigInt` rounds down, so `|top - acc/2^drop| < 1`),
    /// converts `top` (at most 64 bits, or exactly `-2^64`) to f64 by round-to-nearest-even
    /// (`RN`) and multiplies by `2^(drop - S + k)` in two exact power-of-two steps. So its
    /// result is `RN(X) 2^k` with `X = top 2^(drop - S)`, as long as that is a normal float
    /// (checked below: `2^-899 <= |hi| <= 2^899`). Now:
    /// - each term of `acc` is within `1 + |q_t| / rd_t <= 1 + T_t` of `q_t sqrt(r_t) 2^S`
    ///   (`isqrt` is below the root by less than 1, times `|qn_t| / (qd_t rd_t) = |q_t| /
    ///   rd_t = T_t / sqrt(rn_t rd_t) <= T_t`; `trunc` adds less than 1): so
    ///   `|acc 2^-S - V| <= E 2^-S` with `E = n (1 + Tmax)` for `n` terms;
    /// - `emax = max_t (bits(qn_t) - bits(qd_t) + trunc((bits(rn_t) - bits(rd_t)) / 2) + 1)`
    ///   and `bits(a) - bits(b) < log2(a/b) + 1`, `trunc(x/2) <= (x + 1)/2`, so
    ///   `emax < log2 Tmax + 3`; with `Tmax <= 2^177`, `S = 180 - emax > 0` and
    ///   `2^-S < 8 Tmax 2^-180`: `E 2^-S <= n (1 + Tmax) Tmax 2^-177`;
    /// - `|X - acc 2^-S| < 2^(drop - S) <= |acc| 2^(-S-63) <= (|V| + E 2^-S) 2^-63`
    ///   (0 when `drop = 0`).
    ///
    /// Hence `|X - V| <= delta = E 2^-S + (|V| + E 2^-S) 2^-63`, and `|V - (hi + lo)| <= err`
    /// from the [`Dd`] sum of the prims. If the interval `hi + lo +- (err + delta)` lies
    /// strictly inside the rounding cell of `hi = RN(hi + lo)` (closer to `hi` than half
    /// the gap to either neighbour), `RN(X) = hi`, and the result is `hi 2^k`.
    pub(crate) fn precise_fast(&self, f: &Form, k: i32) -> Option<f64> {
        if !(-4..=4).contains(&k) {
            return None;
        }
        let mut acc = Dd::from_f64(0.0);
        let mut tmax = 0.0f64;
        for &(prim, m, iv) in f.terms.iter() {
            if iv.lo.is_nan() || iv.hi.is_nan() {
                return None;
            }
            let v = self.prim_dd(prim);
            acc = acc + Dd::from_i64(m) * v;
            // |m| < 2^53 (else from_i64 poisons the sum), so `m as f64` is exact
            tmax = tmax.max((m as f64).abs() * iv.lo.abs().max(iv.hi.abs()));
        }
        const UP: f64 = 1.0 + 1.0 / 281_474_976_710_656.0; // 1 + 2^-48
        let tmax = tmax * UP;
        let (hi, lo) = (acc.hi, acc.lo);
        let a = hi.abs();
        if !(acc.valid()
            && tmax <= 2f64.powi(177)
            && (2f64.powi(-899)..=2f64.powi(899)).contains(&a))
        {
            return None;
        }
        let n = f.terms.len() as f64;
        let e2s = n * (1.0 + tmax) * tmax * 2f64.powi(-177) * UP;
        let v_mag = (a + lo.abs() + acc.err + e2s) * UP;
        let delta = (acc.err + e2s + v_mag * 2f64.powi(-63)) * UP;
        // distance of hi + lo to the ends of hi's rounding cell (gaps: exact differences)
        let gap_up = hi.next_up() - hi;
        let gap_down = hi - hi.next_down();
        let room = (0.5 * gap_up - lo).min(0.5 * gap_down + lo);
        // `room` is rounded by at most u |room|
        let bound = room * (1.0 - 1.0 / 281_474_976_710_656.0);
        if delta.partial_cmp(&bound) != Some(std::cmp::Ordering::Less) {
            return None;
        }
        Some(hi * 2f64.powi(k))
    }

    /// [`Polygon::diameter`], computed once per context.
    pub(crate) fn diameter(&self) -> f64 {
        let d = self.diameter.get();
        if !d.is_nan() {
            return d;
        }
        let d = self.p.diameter();
        self.diameter.set(d);
        d
    }

    /// The enclosure of `lambda(e, o)` ([`lambda`] in [`Interval`]), computed once per
    /// context.
    pub(crate) fn lambda_iv(&self, e: u32, o: u32) -> Interval {
        cached(&self.subs, key3(0, e, o, 0), || {
            lambda::<Interval>(self.p, e as usize, o as usize)
        })
    }

    /// The enclosure of `tau(i, j, k)` ([`tau`] in [`Interval`], bit for bit), computed once
    /// per context.
    pub(crate) fn tau_iv(&self, i: u32, j: u32, k: u32) -> Interval {
        cached(&self.subs, key3(1, i, j, k), || {
            tau_with_lambda(self.p, self.lambda_iv(i, j), i as usize, k as usize)
        })
    }

    /// The enclosure of `sqrt(D_e)` (`sq_len` in [`Interval`], then `sqrt`), computed once
    /// per context.
    fn root_iv(&self, e: u32) -> Interval {
        cached(&self.subs, key3(2, e, 0, 0), || {
            sq_len::<Interval>(self.p, e as usize).sqrt()
        })
    }

    /// The enclosure of [`track_factor`], computed once per context.
    fn track_factor_iv(&self, i: u32, j: u32, k: u32, w: u8) -> Interval {
        cached(&self.subs, key3(3 + w, i, j, k), || {
            track_factor::<Interval>(self.p, i, j, k, w)
        })
    }

    /// [`prim_iv`] with the shared subexpressions (`lambda`, `tau`, `sqrt(D_e)`,
    /// [`track_factor`]) taken from this context's caches: the same operations on the same
    /// values, so the same enclosure bit for bit (a step's tracker prims share one `tau`,
    /// its node's prims one `lambda`).
    fn prim_iv_cached(&self, prim: Prim) -> Interval {
        let p = self.p;
        let c = match prim {
            Prim::Len(e) => return self.root_iv(e),
            Prim::Pos(e, o) | Prim::LowCos(e, o) => {
                coeff_with::<Interval>(p, prim, self.lambda_iv(e, o), Interval::point(0.0))
            }
            Prim::Track { i, j, k, w, b } => {
                let bt = Interval::from_i64(i64::from(b)) - self.tau_iv(i, j, k);
                match w {
                    0 | 1 => bt * self.track_factor_iv(i, j, k, w),
                    2 => bt,
                    _ => -bt,
                }
            }
        };
        c * self.root_iv(prim.radicand())
    }

    pub(crate) fn stats(&self) -> ExactStats {
        self.stats.get()
    }

    /// The form `mult * prim`; the prim's enclosure is computed once per context (a short
    /// list searched linearly: a search touches few prims per walk).
    pub(crate) fn form(&self, prim: Prim, mult: i64) -> Form {
        if mult == 0 {
            return Form::zero();
        }
        let iv = cached(&self.ivs, prim.key(), || self.prim_iv_cached(prim));
        Form {
            terms: {
                let mut t = Terms::new();
                t.push((prim, mult, iv));
                t
            },
        }
    }

    fn exact_coeff(&self, prim: Prim) -> Rational {
        if let Some(c) = self.coeffs.borrow().as_ref().and_then(|m| m.get(&prim)) {
            return c.clone();
        }
        // (one reduction at the end instead of one per operation: the same rational)
        let c = coeff::<Unreduced>(self.p, prim).reduced();
        self.coeffs
            .borrow_mut()
            .get_or_insert_with(HashMap::default)
            .insert(prim, c.clone());
        c
    }

    fn exact_radicand(&self, e: u32) -> Rational {
        if let Some(r) = self.radicands.borrow().as_ref().and_then(|m| m.get(&e)) {
            return r.clone();
        }
        let r = sq_len::<Unreduced>(self.p, e as usize).reduced();
        self.radicands
            .borrow_mut()
            .get_or_insert_with(HashMap::default)
            .insert(e, r.clone());
        r
    }

    /// The exact value of a form as a radical sum.
    pub(crate) fn radical_sum(&self, f: &Form) -> RadicalSum {
        let mut s = RadicalSum::new();
        for &(prim, m, _) in f.terms.iter() {
            let q = self.exact_coeff(prim) * Rational::from_i64(m);
            // radicands are squared lengths: never negative
            let _ = s.push(q, self.exact_radicand(prim.radicand()));
        }
        s
    }

    /// The sign of a form: filter, then exact. `None` when the exact work budget ran out.
    pub(crate) fn sign(&self, f: &Form) -> Option<i8> {
        if f.is_empty() {
            return Some(0);
        }
        if let Some(s) = f.iv().sign() {
            return Some(s);
        }
        self.exact_form_sign(f)
    }

    /// The sign of `a - b`.
    pub(crate) fn cmp(&self, a: &Form, b: &Form) -> Option<i8> {
        if let Some(s) = (a.iv() - b.iv()).sign() {
            return Some(s);
        }
        self.sign(&a.combine(1, b, -1))
    }

    fn exact_form_sign(&self, f: &Form) -> Option<i8> {
        let s = self.radical_sum(f);
        let out = s.sign_with_budget(self.exact_budget);
        let mut st = self.stats.get();
        if out.exact_path {
            st.fallbacks += 1;
            st.work = st.work.saturating_add(out.work);
        }
        if out.sign.is_none() {
            st.undecided += 1;
        }
        self.stats.set(st);
        out.sign
    }

    /// Exact sign of a rational quantity given by a generic formula (filter first).
    pub(crate) fn rational_sign(&self, iv: Interval, exact: impl FnOnce() -> Rational) -> i8 {
        if let Some(s) = iv.sign() {
            return s;
        }
        let mut st = self.stats.get();
        st.fallbacks += 1;
        self.stats.set(st);
        crate::numeric::rational_sign(&exact())
    }

    /// The polygon's size: its largest bounding-box extent.
    fn scale(&self) -> f64 {
        let s = self.scale.get();
        if !s.is_nan() {
            return s;
        }
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for v in self.p.vertices() {
            x0 = x0.min(v.x);
            x1 = x1.max(v.x);
            y0 = y0.min(v.y);
            y1 = y1.max(v.y);
        }
        let s = (x1 - x0).max(y1 - y0);
        self.scale.set(s);
        s
    }

    /// An f64 value of a form for metric outputs: the midpoint of its enclosure when that is
    /// within `1e-14` of the polygon's size (or of the value), otherwise (far apexes, huge
    /// cancellations) evaluated from the exact coefficients with square roots to about 180
    /// bits.
    pub(crate) fn value(&self, f: &Form) -> f64 {
        let iv = f.iv();
        let w = iv.hi - iv.lo;
        if iv.lo.is_finite() && iv.hi.is_finite() && w <= 1e-12 * iv.mid().abs().max(self.scale()) {
            return iv.mid();
        }
        self.precise_fast(f, 0)
            .unwrap_or_else(|| precise_value(&self.radical_sum(f)))
    }

    /// Half the value of `f` (the certificate's forms are doubled): like [`Ctx::value`], but
    /// halved before rounding to f64, so that a doubled form near `f64::MAX` stays finite.
    pub(crate) fn half_value(&self, f: &Form) -> f64 {
        self.half_value_iv(f, f.iv())
    }

    /// [`Ctx::half_value`] with `iv = f.iv()` already computed.
    pub(crate) fn half_value_iv(&self, f: &Form, iv: Interval) -> f64 {
        let w = iv.hi - iv.lo;
        if iv.lo.is_finite() && iv.hi.is_finite() && w <= 1e-12 * iv.mid().abs().max(self.scale()) {
            return 0.5 * iv.mid();
        }
        self.precise_fast(f, -1)
            .unwrap_or_else(|| precise_value_pow2(&self.radical_sum(f), -1))
    }
}

/// `sum q sqrt(r)` with about 180 significant bits: each term is computed in fixed point,
/// `floor(q sqrt(r) 2^S)` in big integers (no rational normalisation), with `S` chosen from
/// the largest term's magnitude.
pub(crate) fn precise_value(s: &RadicalSum) -> f64 {
    precise_value_pow2(s, 0)
}

/// `2^k sum q sqrt(r)`, rounded once (see [`precise_value`]).
pub(crate) fn precise_value_pow2(s: &RadicalSum, k: i64) -> f64 {
    use num_bigint::BigInt;
    use num_traits::{Signed, ToPrimitive, Zero};
    // magnitude of the largest term (binary exponent), from the exact numbers
    let mut emax: i64 = i64::MIN;
    for (q, r) in s.terms() {
        if q.is_zero() || r.is_zero() {
            continue;
        }
        let eq = q.numer().bits() as i64 - q.denom().bits() as i64;
        let er = (r.numer().bits() as i64 - r.denom().bits() as i64) / 2;
        emax = emax.max(eq + er + 1);
    }
    if emax == i64::MIN {
        return 0.0;
    }
    let shift = (180 - emax).max(0) as u64; // fixed point: value * 2^shift
    let mut acc = BigInt::zero();
    for (q, r) in s.terms() {
        if q.is_zero() || r.is_zero() {
            continue;
        }
        // q sqrt(n/d) 2^S = q_n isqrt(n d 4^S) / (q_d d)
        let (qn, qd) = (q.numer(), q.denom());
        let (n, d) = (r.numer(), r.denom());
        let root = ((n * d) << (2 * shift) as usize).sqrt();
        let den = qd * d;
        let num = qn * root;
        let t = if num.is_negative() {
            -((-num) / &den)
        } else {
            num / &den
        };
        acc += t;
    }
    // acc / 2^S, rounded once: split into a float mantissa and an exponent
    let bits = acc.bits() as i64;
    let drop = (bits - 64).max(0);
    let top = (&acc >> drop as usize).to_f64().unwrap_or(f64::NAN);
    let e = (drop - shift as i64 + k).clamp(-4000, 4000) as i32;
    // scale in two steps so that neither factor under- or overflows on its own
    let half = e / 2;
    top * 2f64.powi(half) * 2f64.powi(e - half)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The prims of a polygon (every recipe the cycle code can form, with non-parallel
    /// pairs).
    fn all_prims(p: &Polygon) -> Vec<Prim> {
        let n = p.n() as u32;
        let mut prims = Vec::new();
        for e in 0..n {
            prims.push(Prim::Len(e));
            for o in 0..n {
                if o == e || det_sign(p, e as usize, o as usize) == 0 {
                    continue;
                }
                prims.push(Prim::Pos(e, o));
                prims.push(Prim::LowCos(e, o));
                for k in (0..n).filter(|&k| k != e && k != o) {
                    for w in 0..4 {
                        for b in 0..2 {
                            let (i, j) = (e, o);
                            prims.push(Prim::Track { i, j, k, w, b });
                        }
                    }
                }
            }
        }
        prims
    }

    /// The fast path of the precise values equals [`precise_value_pow2`] bit for bit
    /// whenever it answers, on random integer combinations of 1 to 8 prims (with
    /// cancellations: a prim and its negative plus a small remainder) of random convex
    /// polygons (far apexes for larger `n`), lattice polygons and rescaled copies (`2^-300`
    /// and `2^200`), and it answers on nearly all of those of scale 1.
    #[test]
    fn fast_precise_values_equal_the_exact_ones() {
        let mut r = crate::random::SplitMix64::new(29);
        let (mut tried, mut answered) = (0usize, 0usize);
        for s in 0..120u64 {
            let mut ring: Vec<[f64; 2]> = if s % 3 != 2 {
                crate::random::random_convex_polygon(3 + (s % 30) as usize, s).unwrap()
            } else {
                let pts: Vec<(i64, i64)> = (0..9)
                    .map(|_| (r.below(9) as i64, r.below(9) as i64))
                    .collect();
                let h = crate::random::lattice_hull(&pts);
                h.iter().map(|&(x, y)| [x as f64, y as f64]).collect()
            };
            let scale = [1.0, 2f64.powi(-300), 2f64.powi(200)][(s % 5 % 3) as usize];
            for v in &mut ring {
                v[0] *= scale;
                v[1] *= scale;
            }
            let Ok(p) = Polygon::new(&ring) else { continue };
            let prims = all_prims(&p);
            let ctx = Ctx::new(&p, crate::numeric::radical::DEFAULT_WORK_BUDGET);
            for _ in 0..40 {
                let mut f = Form::zero();
                for _ in 0..1 + r.below(8) {
                    let prim = prims[r.below(prims.len() as u64) as usize];
                    let m = r.below(7) as i64 - 3;
                    f.add_form(&ctx.form(prim, m), 1);
                }
                if r.coin() && !f.is_empty() {
                    // near cancellation: f - f' where f' is f without its last term
                    let mut g = f.clone();
                    let last = g.terms.pop().unwrap();
                    f.add_form(&g, -1);
                    f.add_prim(last.0, 1, last.2);
                }
                if f.is_empty() {
                    continue;
                }
                for k in [0i32, -1] {
                    tried += usize::from(scale == 1.0);
                    if let Some(v) = ctx.precise_fast(&f, k) {
                        answered += usize::from(scale == 1.0);
                        let want = precise_value_pow2(&ctx.radical_sum(&f), i64::from(k));
                        assert_eq!(v.to_bits(), want.to_bits(), "{f:?} {ring:?}");
                    }
                }
            }
        }
        // (the rescaled copies are mostly outside the double-double model: exact path)
        assert!(
            tried > 2000 && answered * 10 > tried * 9,
            "{answered} / {tried}"
        );
    }

    /// Exact ties and one-ulp neighbours: `1 + h` with `h = 2^-53` (exactly halfway between
    /// 1 and its successor) and `h` one ulp above or below, as the sum of two edge
    /// lengths: the fast path declines (or agrees with the exact path); far from a tie it
    /// answers, with the exact path's result.
    #[test]
    fn fast_precise_values_at_rounding_ties() {
        let h0 = 2f64.powi(-53);
        let mut declined = 0;
        for h in [h0, h0.next_up(), h0.next_down(), 2f64.powi(-60), 3.0 * h0] {
            let p = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, h]]).unwrap();
            let ctx = Ctx::new(&p, crate::numeric::radical::DEFAULT_WORK_BUDGET);
            let mut f = ctx.form(Prim::Len(0), 1);
            f.add_form(&ctx.form(Prim::Len(1), 1), 1);
            for k in [0i32, -1] {
                let want = precise_value_pow2(&ctx.radical_sum(&f), i64::from(k));
                match ctx.precise_fast(&f, k) {
                    Some(v) => assert_eq!(v.to_bits(), want.to_bits(), "h = {h:e}"),
                    None => declined += 1,
                }
                if h == 2f64.powi(-60) {
                    assert_eq!(ctx.precise_fast(&f, k), Some(2f64.powi(k)));
                }
            }
            // exact zero: Len(0) - Len(0) of a square's equal edges
            let q = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
            let cq = Ctx::new(&q, crate::numeric::radical::DEFAULT_WORK_BUDGET);
            let mut z = cq.form(Prim::Len(0), 1);
            z.add_form(&cq.form(Prim::Len(1), -1), 1);
            assert_eq!(cq.precise_fast(&z, 0), None);
        }
        assert!(declined >= 6, "{declined}");
    }

    /// Every prim of random convex polygons and lattice polygons (ties: parallel and
    /// perpendicular edges): the enclosure of [`Ctx::form`] (cached `lambda` and `tau`) is
    /// bit for bit that of [`prim_iv`], and a second lookup returns it again.
    #[test]
    fn cached_prim_enclosures_equal_the_direct_ones() {
        let mut r = crate::random::SplitMix64::new(3);
        let mut checked = 0;
        for s in 0..400u64 {
            let ring: Vec<[f64; 2]> = if s % 2 == 0 {
                crate::random::random_convex_polygon(3 + (s % 11) as usize, s).unwrap()
            } else {
                let pts: Vec<(i64, i64)> = (0..9)
                    .map(|_| (r.below(6) as i64, r.below(6) as i64))
                    .collect();
                let h = crate::random::lattice_hull(&pts);
                h.iter().map(|&(x, y)| [x as f64, y as f64]).collect()
            };
            let Ok(p) = Polygon::new(&ring) else { continue };
            let ctx = Ctx::new(&p, crate::numeric::radical::DEFAULT_WORK_BUDGET);
            let prims = all_prims(&p);
            for &prim in &prims {
                let want = prim_iv(&p, prim);
                for _ in 0..2 {
                    let got = ctx.form(prim, 1).terms[0].2;
                    let same =
                        |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
                    assert!(
                        same(got.lo, want.lo) && same(got.hi, want.hi),
                        "{prim:?} {ring:?}"
                    );
                }
                checked += 1;
            }
        }
        assert!(checked > 10_000, "{checked}");
    }

    #[test]
    fn precise_value_matches_known_numbers() {
        let q = |n: i64, d: i64| Rational::new(n.into(), d.into());
        let mut s = RadicalSum::new();
        s.push(q(1, 1), q(2, 1)).unwrap();
        assert_eq!(precise_value(&s), std::f64::consts::SQRT_2);
        s.push(q(-1, 1), q(2, 1)).unwrap();
        assert_eq!(precise_value(&s), 0.0);
        // huge cancellation: (1e16 + sqrt 2) - 1e16
        let mut t = RadicalSum::new();
        t.push_rational(q(10_000_000_000_000_000, 1));
        t.push(q(1, 1), q(2, 1)).unwrap();
        t.push_rational(q(-10_000_000_000_000_000, 1));
        assert!((precise_value(&t) - std::f64::consts::SQRT_2).abs() < 1e-15);
        // tiny and huge scales
        let tiny = Rational::new(1.into(), num_bigint::BigInt::from(1) << 1100usize);
        let mut u = RadicalSum::new();
        u.push(tiny.clone(), q(9, 1)).unwrap();
        assert_eq!(precise_value(&u), 3.0 * 2f64.powi(-550) * 2f64.powi(-550));
        let mut w = RadicalSum::new();
        w.push(
            Rational::from_integer(num_bigint::BigInt::from(1) << 1000usize),
            q(1, 4),
        )
        .unwrap();
        assert_eq!(precise_value(&w), 2f64.powi(999));
        // a third
        let mut x = RadicalSum::new();
        x.push(q(1, 3), q(1, 1)).unwrap();
        assert_eq!(precise_value(&x), 1.0 / 3.0);
    }
}
