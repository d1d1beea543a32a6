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
pub(crate) const N_INPUTS: usize = 27;

/// An exact contact: `base + s (b - a)` on the edge `(a, b)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ExactPoint {
    pub base: Point,
    pub s: f64,
}

/// The float inputs of every grip query, in a fixed layout:
/// `0..4` edge i (a, b), `4..6` base of F_i, `6` s_i, `7..11` edge j, `11..13` base of F_j,
/// `13` s_j, `14..18` edge k, `18..22` edge of a probe point X, `22..24` base of X, `24`
/// its parameter, `25..27` the grip centre when it is given (centre mode).
///
/// In *contact mode* the grip centre is the meet of the normals at the two exact contacts;
/// in *centre mode* it is the given point and the contacts are its feet.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Inputs {
    pub x: [f64; N_INPUTS],
    pub centre_mode: bool,
}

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
        Inputs {
            x,
            centre_mode: false,
        }
    }

    /// Inputs of a grip given by its centre `g` (centre mode).
    pub(crate) fn with_centre(
        ei: (&Point, &Point),
        ej: (&Point, &Point),
        ek: (&Point, &Point),
        g: &Point,
    ) -> Self {
        let zero = ExactPoint {
            base: Point::new(0.0, 0.0),
            s: 0.0,
        };
        let mut inp = Inputs::new(ei, zero, ej, zero, ek);
        inp.x[25] = g.x;
        inp.x[26] = g.y;
        inp.centre_mode = true;
        inp
    }

    /// The grip centre and the apex, computed exactly and rounded to f64 (None if either is
    /// not finite in f64).
    pub(crate) fn centre_and_apex(&self) -> Option<(Point, Point)> {
        use num_traits::ToPrimitive;
        let x: Vec<Rational> = self
            .x
            .iter()
            .map(|&v| crate::numeric::rational_from_f64(v))
            .collect();
        let (ng, nv, d) = homogeneous::<Rational>(&x, self.centre_mode);
        if num_traits::Zero::is_zero(&d) {
            return None;
        }
        let f = |v: &Rational| (v / &d).to_f64().filter(|y| y.is_finite());
        Some((
            Point::new(f(&ng.0)?, f(&ng.1)?),
            Point::new(f(&nv.0)?, f(&nv.1)?),
        ))
    }

    /// The same inputs with a probe edge and an exact probe point (for [`Query::Sense`]).
    pub(crate) fn with_probe(mut self, e: (&Point, &Point), x: ExactPoint) -> Self {
        self.x[18..25].copy_from_slice(&[e.0.x, e.0.y, e.1.x, e.1.y, x.base.x, x.base.y, x.s]);
        self
    }

    /// The exact sign of `q`.
    pub(crate) fn sign(&self, q: Query) -> i8 {
        let m = self.centre_mode;
        filtered_sign(
            &self.x,
            |x: &[Interval]| eval::<Interval>(x, q, m),
            |x: &[Rational]| eval::<Rational>(x, q, m),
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

/// The grip centre `NG / D` and the apex `NV / D` in homogeneous form (`D = det(d_i, d_j)`).
#[allow(clippy::type_complexity)]
fn homogeneous<T: Scalar>(x: &[T], centre_mode: bool) -> ((T, T), (T, T), T) {
    let ai = p(x, 0);
    let bi = p(x, 2);
    let di = sub(&bi, &ai);
    let aj = p(x, 7);
    let bj = p(x, 9);
    let dj = sub(&bj, &aj);
    let d = det(&di, &dj);
    let ng = if centre_mode {
        scale(&p(x, 25), &d)
    } else {
        // G from (G - F_i).d_i = 0, (G - F_j).d_j = 0
        let fi = add(&p(x, 4), &scale(&di, &x[6]));
        let fj = add(&p(x, 11), &scale(&dj, &x[13]));
        let r1 = dot(&fi, &di);
        let r2 = dot(&fj, &dj);
        (
            r1.clone() * dj.1.clone() - r2.clone() * di.1.clone(),
            r2 * di.0.clone() - r1 * dj.0.clone(),
        )
    };
    // V = a_i + lambda d_i, lambda = det(a_j - a_i, d_j) / D
    let lam = det(&sub(&aj, &ai), &dj);
    let nv = add(&scale(&ai, &d), &scale(&di, &lam));
    (ng, nv, d)
}

/// Evaluates the query polynomial, scaled by `D^2 > 0` where it involves the grip centre
/// or the apex (so its sign is the geometric quantity's sign).
fn eval<T: Scalar>(x: &[T], q: Query, centre_mode: bool) -> T {
    let ai = p(x, 0);
    let di = sub(&p(x, 2), &ai);
    let aj = p(x, 7);
    let dj = sub(&p(x, 9), &aj);
    let ak = p(x, 14);
    let dk = sub(&p(x, 16), &ak);
    let (ng, nv, d) = homogeneous(x, centre_mode);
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
