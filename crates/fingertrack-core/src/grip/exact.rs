//! The exact sign tests of a grip (SPEC 8): every decision about a grip (parallel fixed
//! edges aside, which [`crate::predicates::cross_sign`] decides) is the sign of a
//! polynomial in the input floats, evaluated by [`crate::numeric::filtered_sign`].
//!
//! A contact on edge `e = (a, b)` is represented exactly as `base + s (b - a)` with `base`
//! and `s` floats: either the caller's point itself (`base = p`, `s = 0`, when `p` lies on the
//! closed segment exactly) or its projection (`base = a`, `s` the clamped parameter).
//! The grip centre and the apex are rational functions of these inputs with the common
//! denominator `D = det(d_i, d_j)`; each test below is multiplied through by `D` and its sign
//! corrected by `sign(D)`.

use crate::geometry::Point;
use crate::numeric::{filtered_sign, Interval, Rational, Scalar};

/// Number of float inputs of a grip query.
pub(crate) const N_INPUTS: usize = 25;

/// An exact contact: `base + s (b - a)` on the edge `(a, b)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ExactPoint {
    pub base: Point,
    pub s: f64,
}

/// The float inputs of every grip query, in a fixed layout:
/// `0..4` edge i (a, b), `4..6` base of F_i, `6` s_i, `7..11` edge j, `11..13` base of F_j,
/// `13` s_j, `14..18` edge k, `18..22` edge of a probe point X, `22..24` base of X, `24`
/// its parameter.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Inputs(pub [f64; N_INPUTS]);

impl Inputs {
    pub(crate) fn new(
        ei: (&Point, &Point),
        fi: ExactPoint,
        ej: (&Point, &Point),
        fj: ExactPoint,
        ek: (&Point, &Point),
    ) -> Self {
        let mut x = [0.0; N_INPUTS];
        x[0..4].copy_from_slice(&[ei.0.x, ei.0.y, ei.1.x, ei.1.y]);
        x[4..7].copy_from_slice(&[fi.base.x, fi.base.y, fi.s]);
        x[7..11].copy_from_slice(&[ej.0.x, ej.0.y, ej.1.x, ej.1.y]);
        x[11..14].copy_from_slice(&[fj.base.x, fj.base.y, fj.s]);
        x[14..18].copy_from_slice(&[ek.0.x, ek.0.y, ek.1.x, ek.1.y]);
        Inputs(x)
    }

    /// The same inputs with a probe edge and an exact probe point (for [`Query::Sense`]).
    pub(crate) fn with_probe(mut self, e: (&Point, &Point), x: ExactPoint) -> Self {
        self.0[18..25].copy_from_slice(&[e.0.x, e.0.y, e.1.x, e.1.y, x.base.x, x.base.y, x.s]);
        self
    }

    /// The exact sign of `q`.
    pub(crate) fn sign(&self, q: Query) -> i8 {
        filtered_sign(
            &self.0,
            |x: &[Interval]| eval::<Interval>(x, q),
            |x: &[Rational]| eval::<Rational>(x, q),
        )
    }
}

/// Which edge of the grip a query is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Which {
    I,
    J,
    K,
}

/// The polynomial whose sign is wanted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Query {
    /// `(G - V).x`, `(G - V).y` times `D` (both zero iff `rho = 0`).
    WX,
    WY,
    /// `(foot of G on line_e - a_e) . d_e` sign: the foot's side of the edge's start.
    FootFromStart(Which),
    /// `(foot of G on line_e - b_e) . d_e` sign: the foot's side of the edge's end.
    FootFromEnd(Which),
    /// `det(G - V, d_e)`: the rate of the foot's parameter at phi = 0 (ccw), and zero iff
    /// `g` lies on `line_e` (for a fixed edge: `G` sits on that contact).
    Rate(Which),
    /// `(G - V) . d_e`: minus the second derivative of the foot's parameter at phi = 0.
    Curvature(Which),
    /// `(X - G) . d_X` for the probe point X on the probe edge: Prop 2.8's sense.
    Sense,
}

fn p<T: Scalar>(x: &[T], at: usize) -> (T, T) {
    (x[at].clone(), x[at + 1].clone())
}

fn sub<T: Scalar>(a: &(T, T), b: &(T, T)) -> (T, T) {
    (a.0.clone() - b.0.clone(), a.1.clone() - b.1.clone())
}

fn dot<T: Scalar>(a: &(T, T), b: &(T, T)) -> T {
    a.0.clone() * b.0.clone() + a.1.clone() * b.1.clone()
}

fn det<T: Scalar>(a: &(T, T), b: &(T, T)) -> T {
    a.0.clone() * b.1.clone() - a.1.clone() * b.0.clone()
}

fn scale<T: Scalar>(a: &(T, T), s: &T) -> (T, T) {
    (a.0.clone() * s.clone(), a.1.clone() * s.clone())
}

fn add<T: Scalar>(a: &(T, T), b: &(T, T)) -> (T, T) {
    (a.0.clone() + b.0.clone(), a.1.clone() + b.1.clone())
}

/// Evaluates the query polynomial, already multiplied by `sign(D)` where needed
/// (multiplication by `D` itself, a polynomial, keeps the value polynomial).
fn eval<T: Scalar>(x: &[T], q: Query) -> T {
    let ai = p(x, 0);
    let bi = p(x, 2);
    let di = sub(&bi, &ai);
    let fi = add(&p(x, 4), &scale(&di, &x[6]));
    let aj = p(x, 7);
    let bj = p(x, 9);
    let dj = sub(&bj, &aj);
    let fj = add(&p(x, 11), &scale(&dj, &x[13]));
    let ak = p(x, 14);
    let bk = p(x, 16);
    let dk = sub(&bk, &ak);
    let d = det(&di, &dj);
    // G = NG / D from (G - F_i).d_i = 0, (G - F_j).d_j = 0
    let r1 = dot(&fi, &di);
    let r2 = dot(&fj, &dj);
    let ng = (
        r1.clone() * dj.1.clone() - r2.clone() * di.1.clone(),
        r2 * di.0.clone() - r1 * dj.0.clone(),
    );
    // V = NV / D, V = a_i + lambda d_i, lambda = det(a_j - a_i, d_j) / D
    let lam = det(&sub(&aj, &ai), &dj);
    let nv = add(&scale(&ai, &d), &scale(&di, &lam));
    let w = sub(&ng, &nv);
    // multiply a value of degree one in 1/D by D^2 (= D times D): sign(value) = sign(result)
    let times_d = |v: T| v * d.clone();
    let edge = |e: Which| match e {
        Which::I => (ai.clone(), di.clone()),
        Which::J => (aj.clone(), dj.clone()),
        Which::K => (ak.clone(), dk.clone()),
    };
    match q {
        Query::WX => times_d(w.0),
        Query::WY => times_d(w.1),
        Query::FootFromStart(e) => {
            let (a, de) = edge(e);
            times_d(dot(&sub(&ng, &scale(&a, &d)), &de))
        }
        Query::FootFromEnd(e) => {
            let (a, de) = edge(e);
            let b = add(&a, &de);
            times_d(dot(&sub(&ng, &scale(&b, &d)), &de))
        }
        Query::Rate(e) => times_d(det(&w, &edge(e).1)),
        Query::Curvature(e) => times_d(dot(&w, &edge(e).1)),
        Query::Sense => {
            let ea = p(x, 18);
            let eb = p(x, 20);
            let dx = sub(&eb, &ea);
            let xp = add(&p(x, 22), &scale(&dx, &x[24]));
            times_d(dot(&sub(&scale(&xp, &d), &ng), &dx))
        }
    }
}

/// Exact sign of `(x - a) . (b - a)` style tests for a contact: is the exact contact at the
/// start (`at_end = false`) or the end of its edge? Returns the sign of
/// `(F - a).d` or `(F - b).d`.
pub(crate) fn contact_side(a: &Point, b: &Point, f: ExactPoint, at_end: bool) -> i8 {
    let x = [
        a.x,
        a.y,
        b.x,
        b.y,
        f.base.x,
        f.base.y,
        f.s,
        if at_end { 1.0 } else { 0.0 },
    ];
    fn side<T: Scalar>(x: &[T]) -> T {
        let a = (x[0].clone(), x[1].clone());
        let b = (x[2].clone(), x[3].clone());
        let d = sub(&b, &a);
        let f = add(&(x[4].clone(), x[5].clone()), &scale(&d, &x[6]));
        // reference point a + t d with t = 0 or 1
        let r = add(&a, &scale(&d, &x[7]));
        dot(&sub(&f, &r), &d)
    }
    crate::exact_sign!(side, &x)
}
