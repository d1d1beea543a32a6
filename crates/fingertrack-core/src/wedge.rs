//! The wedge of a pair of edges (SPEC 5): apex `V = line_i ∩ line_j`, the wedge
//! `W_ij` = intersection of the two closed inner half-planes, its angle `theta`, its rays
//! `u_i`, `u_j` and the apex-distance ranges `[a, b]` of the edges along them; and the exact
//! pairing predicates built on them (Def 3.3 "literal", the strict rule, Prop 3.2's interval).
//!
//! The exact tests need no apex: with `D = det(d_i, d_j)`,
//! - the rays are `u_i = -sign(D) t_i`, `u_j = sign(D) t_j` (the parts of each line inside the
//!   other edge's inner half-plane), so "edge i lies on its closed ray" is "both endpoints of
//!   `e_i` are on the inner side of `line_j` (closed)": two `orient2d` calls;
//! - `theta < pi/2` iff `d_i · d_j < 0`;
//! - `a_x <= b_y cos theta` (x != y) iff the far end of `e_y` projects on `u_x` at or beyond
//!   the near end of `e_x`: a dot-product sign;
//! - `a_x <= b_x cos theta` is squared into a polynomial of degree 10 (filtered, exact fallback).

use crate::exact_sign;
use crate::geometry::{line_intersection, Point, Vector};
use crate::numeric::{Rational, Scalar};
use crate::polygon::Polygon;
use crate::predicates::{cross_sign, dot_sign, orient};

/// Exact combinatorial facts of an (unordered) pair of distinct edges `i != j`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WedgeSigns {
    /// `sign det(d_i, d_j)`; 0 means parallel (or collinear) edges.
    pub det: i8,
    /// `sign (d_i · d_j)`; for non-parallel edges `-1` means `theta < pi/2`.
    pub dot: i8,
    /// `u_i = sigma_i t_i` (0 when parallel).
    pub sigma_i: i8,
    /// `u_j = sigma_j t_j` (0 when parallel).
    pub sigma_j: i8,
    /// Both endpoints of `e_i` in the closed inner half-plane of `line_j`, and vice versa:
    /// each edge lies on its closed ray of `W_ij`.
    pub on_rays: bool,
}

/// The exact signs of the pair `(i, j)`.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, wedge::wedge_signs};
/// let t = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
/// let w = wedge_signs(&t, 0, 2); // edges AB and CA meet at A, angle A < pi/2
/// assert_eq!((w.dot, w.sigma_i, w.sigma_j, w.on_rays), (-1, 1, -1, true));
/// ```
pub fn wedge_signs(p: &Polygon, i: usize, j: usize) -> WedgeSigns {
    let (pi0, pi1) = p.edge(i);
    let (pj0, pj1) = p.edge(j);
    let det = cross_sign(pi0, pi1, pj0, pj1);
    let dot = dot_sign(pi0, pi1, pj0, pj1);
    if det == 0 {
        return WedgeSigns {
            det,
            dot,
            sigma_i: 0,
            sigma_j: 0,
            on_rays: false,
        };
    }
    let on_rays = orient(pj0, pj1, pi0) >= 0
        && orient(pj0, pj1, pi1) >= 0
        && orient(pi0, pi1, pj0) >= 0
        && orient(pi0, pi1, pj1) >= 0;
    WedgeSigns {
        det,
        dot,
        sigma_i: -det,
        sigma_j: det,
        on_rays,
    }
}

/// Def 3.3 (literal rule), exact: the orthogonal projection of `e_j` on `line_i` meets the
/// closed `e_i` and vice versa; parallel edges only when they face each other
/// (`n_i · n_j < 0`). Adjacent edges are always literal pairs (through the shared vertex).
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, wedge::literal_pairable};
/// let sq = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
/// assert!(literal_pairable(&sq, 0, 2)); // facing parallel edges
/// assert!(literal_pairable(&sq, 0, 1)); // adjacent
/// ```
pub fn literal_pairable(p: &Polygon, i: usize, j: usize) -> bool {
    if i == j {
        return false;
    }
    let (pi0, pi1) = p.edge(i);
    let (pj0, pj1) = p.edge(j);
    if cross_sign(pi0, pi1, pj0, pj1) == 0 && dot_sign(pi0, pi1, pj0, pj1) >= 0 {
        return false; // parallel, not facing (or collinear in the same direction)
    }
    projection_meets(pi0, pi1, pj0, pj1) && projection_meets(pj0, pj1, pi0, pi1)
}

/// Does the projection of segment `c d` on the line of `a b` meet the closed segment `a b`?
fn projection_meets(a: &Point, b: &Point, c: &Point, d: &Point) -> bool {
    // parameter t(w) = (w - a)·(b - a) must reach [0, |b - a|^2] from [min, max] over {c, d}
    let reaches_start = dot_sign(a, b, a, c) >= 0 || dot_sign(a, b, a, d) >= 0;
    let reaches_end = dot_sign(a, b, b, c) <= 0 || dot_sign(a, b, b, d) <= 0;
    reaches_start && reaches_end
}

/// `(near, far)` endpoints of edge `e` along its ray `u = sigma t` from the apex: the ray
/// points from the near end to the far end when `sigma = +1` (edge direction).
#[inline]
fn near_far(p: &Polygon, e: usize, sigma: i8) -> (&Point, &Point) {
    let (a, b) = p.edge(e);
    if sigma > 0 {
        (a, b)
    } else {
        (b, a)
    }
}

/// `|D Q - D V|^2 (d_i·d_j)^2 - |D P - D V|^2 |d_i|^2 |d_j|^2` where `D V` is the apex times
/// `D = det(d_i, d_j)`; inputs `[vi, vi1, vj, vj1, P, Q]` (12 floats). Its sign is
/// `sign(b_x^2 cos^2 theta - a_x^2)` for P, Q the near and far ends of one edge.
fn same_ray_poly<T: Scalar>(x: &[T]) -> T {
    let c = |k: usize| x[k].clone();
    let (dix, diy) = (c(2) - c(0), c(3) - c(1));
    let (djx, djy) = (c(6) - c(4), c(7) - c(5));
    let d = dix.clone() * djy.clone() - diy.clone() * djx.clone();
    // N = det(v_j - v_i, d_j)
    let n = (c(4) - c(0)) * djy.clone() - (c(5) - c(1)) * djx.clone();
    // D V = D v_i + N d_i
    let dvx = d.clone() * c(0) + n.clone() * dix.clone();
    let dvy = d.clone() * c(1) + n * diy.clone();
    let (px, py) = (
        d.clone() * c(8) - dvx.clone(),
        d.clone() * c(9) - dvy.clone(),
    );
    let (qx, qy) = (d.clone() * c(10) - dvx, d * c(11) - dvy);
    let dot = dix.clone() * djx.clone() + diy.clone() * djy.clone();
    let li = dix.clone() * dix + diy.clone() * diy;
    let lj = djx.clone() * djx + djy.clone() * djy;
    (qx.clone() * qx + qy.clone() * qy) * dot.clone() * dot
        - (px.clone() * px + py.clone() * py) * li * lj
}

/// The strict rule of SPEC 5, exact: non-parallel, `theta_ij < pi/2`, each edge on its
/// closed ray of `W_ij`, and `max(a_i, a_j) <= min(b_i, b_j) cos theta_ij` (closed).
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, wedge::{strict_pairable, literal_pairable}};
/// // TV5 (Prop 3.2's counter-example): literal but not strict
/// let s = 3f64.sqrt() / 2.0;
/// let q = Polygon::new(&[[1.0, 0.0], [20.0, 0.0], [10.0 * s, 5.0], [9.0 * s, 4.5]]).unwrap();
/// assert!(literal_pairable(&q, 0, 2) && !strict_pairable(&q, 0, 2));
/// let t = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
/// assert!(strict_pairable(&t, 0, 2)); // adjacent at an acute vertex
/// ```
pub fn strict_pairable(p: &Polygon, i: usize, j: usize) -> bool {
    if i == j {
        return false;
    }
    let w = wedge_signs(p, i, j);
    if w.det == 0 || w.dot >= 0 || !w.on_rays {
        return false;
    }
    let (ni, fi) = near_far(p, i, w.sigma_i);
    let (nj, fj) = near_far(p, j, w.sigma_j);
    let (ti0, ti1) = p.edge(i);
    let (tj0, tj1) = p.edge(j);
    // cross conditions: far end of e_y projects on u_x at or beyond the near end of e_x:
    // sigma_x * (F_y - N_x)·d_x >= 0
    let cross_ok = |sigma: i8, d0: &Point, d1: &Point, near: &Point, far: &Point| {
        sigma * dot_sign(d0, d1, near, far) >= 0
    };
    if !cross_ok(w.sigma_i, ti0, ti1, ni, fj) || !cross_ok(w.sigma_j, tj0, tj1, nj, fi) {
        return false;
    }
    let base = [ti0.x, ti0.y, ti1.x, ti1.y, tj0.x, tj0.y, tj1.x, tj1.y];
    let same_ok = |near: &Point, far: &Point| {
        let mut x = [0.0; 12];
        x[..8].copy_from_slice(&base);
        x[8..].copy_from_slice(&[near.x, near.y, far.x, far.y]);
        exact_sign!(same_ray_poly, &x) >= 0
    };
    same_ok(ni, fi) && same_ok(nj, fj)
}

/// Metric description of a non-parallel pair (f64): the numbers of SPEC 5 and SPEC 9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WedgeGeometry {
    /// Apex `V = line_i ∩ line_j`.
    pub apex: Point,
    /// Wedge angle `theta_ij` in `(0, pi)`.
    pub theta: f64,
    /// Unit ray `u_i` from the apex along `line_i` (inside `W_ij`).
    pub u_i: Vector,
    /// Unit ray `u_j`.
    pub u_j: Vector,
    /// `(a_i, b_i)`: apex distances of the near and far ends of `e_i` along `u_i` (signed:
    /// negative where the edge is behind the apex).
    pub range_i: (f64, f64),
    /// `(a_j, b_j)`.
    pub range_j: (f64, f64),
}

/// The metric wedge of a non-parallel pair (None for parallel edges, decided exactly).
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, wedge::wedge_geometry};
/// let t = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
/// let g = wedge_geometry(&t, 0, 2).unwrap();
/// assert_eq!((g.apex.x, g.apex.y), (0.0, 0.0));
/// assert!((g.theta - 1.1902899496825317).abs() < 1e-15);
/// assert_eq!(g.range_i, (0.0, 6.0));
/// ```
pub fn wedge_geometry(p: &Polygon, i: usize, j: usize) -> Option<WedgeGeometry> {
    let w = wedge_signs(p, i, j);
    if w.det == 0 {
        return None;
    }
    let (a, _) = p.edge(i);
    let (c, _) = p.edge(j);
    let di = p.edge_vector(i);
    let dj = p.edge_vector(j);
    // the exact apex rounded once where the f64 intersection fails or overflows (NaN)
    let apex = line_intersection(a, &di, c, &dj)
        .filter(|v| v.x.is_finite() && v.y.is_finite())
        .unwrap_or_else(|| exact_apex_f64(p, i, j));
    // unit directions scaled by the largest component first (`normalize` gives NaN on a
    // subnormal edge such as (5e-324, 0)); halved when the difference overflows
    let unit = |e: usize| {
        let (x0, x1) = p.edge(e);
        let mut v = x1 - x0;
        if v.norm_squared().is_normal() {
            return v.normalize(); // the common case, rounded as before
        }
        if !(v.x.is_finite() && v.y.is_finite()) {
            v = x1.coords * 0.5 - x0.coords * 0.5;
        }
        let w: Vector = v / v.x.abs().max(v.y.abs());
        w / w.x.hypot(w.y)
    };
    let u_i = unit(i) * f64::from(w.sigma_i);
    let u_j = unit(j) * f64::from(w.sigma_j);
    // a non-parallel pair has 0 < theta < pi exactly: keep the f64 inside that open range
    // (it underflows to 0 for edges within 1e-308 of parallel: then sin(theta) * inf = NaN)
    let theta = crate::geometry::det(&u_i, &u_j)
        .abs()
        .atan2(u_i.dot(&u_j))
        .clamp(f64::from_bits(1), std::f64::consts::PI.next_down());
    // tau: the apex's parameter on each line (V = start + tau d); used when the apex
    // overflows f64 (then (x - V).u is inf - inf = NaN, while the distances are +-inf)
    let den = crate::geometry::det(&di, &dj);
    let ca = c - a;
    let tau = [
        crate::geometry::det(&ca, &dj) / den,
        crate::geometry::det(&ca, &di) / den,
    ];
    let range = |e: usize, u: &Vector, tau: f64| {
        let (x0, x1) = p.edge(e);
        let mut r0 = (x0 - apex).dot(u);
        let mut r1 = (x1 - apex).dot(u);
        if r0.is_nan() || r1.is_nan() {
            let du = (x1 - x0).dot(u);
            r0 = -tau * du;
            r1 = (1.0 - tau) * du;
        }
        (r0.min(r1), r0.max(r1))
    };
    Some(WedgeGeometry {
        apex,
        theta,
        u_i,
        u_j,
        range_i: range(i, &u_i, tau[0]),
        range_j: range(j, &u_j, tau[1]),
    })
}

/// Prop 3.2 (corrected) for a strict pair: the interval of grip-centre apex distances
/// `[max(a)/cos theta, min(b)]` and of mutual perpendicular lengths
/// `[max(a) tan theta, min(b) sin theta]`.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, wedge::{wedge_geometry, weight_intervals}};
/// let h = Polygon::new(&[[12.0, 0.0], [102.0, 0.0], [108.0, 15.0], [48.0, 90.0], [36.0, 90.0], [4.0, 10.0]]).unwrap();
/// let (rho, len) = weight_intervals(&wedge_geometry(&h, 0, 4).unwrap());
/// assert!((rho.0 - 32.310988842807035).abs() < 1e-9 && (len.1 - 90.0).abs() < 1e-9);
/// ```
pub fn weight_intervals(g: &WedgeGeometry) -> ((f64, f64), (f64, f64)) {
    let amax = g.range_i.0.max(g.range_j.0).max(0.0);
    let bmin = g.range_i.1.min(g.range_j.1);
    let (s, c) = g.theta.sin_cos();
    ((amax / c, bmin), (amax * s / c, bmin * s))
}

/// The apex in exact rationals: `V = v_i + (N / D) d_i` (None when parallel).
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, wedge::exact_apex, numeric::{Rational, Scalar}};
/// let t = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
/// let (x, y) = exact_apex(&t, 0, 1).unwrap();
/// assert_eq!((x, y), (Rational::from_i64(6), Rational::from_i64(0)));
/// ```
pub fn exact_apex(p: &Polygon, i: usize, j: usize) -> Option<(Rational, Rational)> {
    let q = |v: f64| <Rational as Scalar>::from_f64(v);
    let (a, b) = p.edge(i);
    let (c, d) = p.edge(j);
    let (ax, ay) = (q(a.x), q(a.y));
    let (dix, diy) = (q(b.x) - ax.clone(), q(b.y) - ay.clone());
    let (djx, djy) = (q(d.x) - q(c.x), q(d.y) - q(c.y));
    let den = dix.clone() * djy.clone() - diy.clone() * djx.clone();
    if den == Rational::from_i64(0) {
        return None;
    }
    let num = (q(c.x) - ax.clone()) * djy - (q(c.y) - ay.clone()) * djx;
    let s = num / den;
    Some((ax + s.clone() * dix, ay + s * diy))
}

fn exact_apex_f64(p: &Polygon, i: usize, j: usize) -> Point {
    use num_traits::ToPrimitive;
    match exact_apex(p, i, j) {
        Some((x, y)) => Point::new(
            x.to_f64().unwrap_or(f64::NAN),
            y.to_f64().unwrap_or(f64::NAN),
        ),
        None => Point::new(f64::NAN, f64::NAN),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::rational_sign;

    fn q(v: f64) -> Rational {
        <Rational as Scalar>::from_f64(v)
    }

    /// Plain exact reference of the strict rule: apex, ranges and the squared comparison
    /// in rationals, straight from the definitions.
    fn strict_reference(p: &Polygon, i: usize, j: usize) -> bool {
        let Some((vx, vy)) = exact_apex(p, i, j) else {
            return false;
        };
        let (a, b) = p.edge(i);
        let (c, d) = p.edge(j);
        let di = (q(b.x) - q(a.x), q(b.y) - q(a.y));
        let dj = (q(d.x) - q(c.x), q(d.y) - q(c.y));
        let dot = di.0.clone() * dj.0.clone() + di.1.clone() * dj.1.clone();
        if rational_sign(&dot) >= 0 {
            return false;
        }
        // signed parameter along the edge direction from the apex, per unit |d|^2
        let par = |w: &Point, dd: &(Rational, Rational)| {
            (q(w.x) - vx.clone()) * dd.0.clone() + (q(w.y) - vy.clone()) * dd.1.clone()
        };
        let li = di.0.clone() * di.0.clone() + di.1.clone() * di.1.clone();
        let lj = dj.0.clone() * dj.0.clone() + dj.1.clone() * dj.1.clone();
        // squared distances r^2 = par^2/|d|^2, with sign of par telling the ray side
        let (pa, pb) = (par(a, &di), par(b, &di));
        let (pc, pd) = (par(c, &dj), par(d, &dj));
        let same_side = |x: &Rational, y: &Rational| rational_sign(x) * rational_sign(y) >= 0;
        if !same_side(&pa, &pb) || !same_side(&pc, &pd) {
            return false;
        }
        // the ray must be the one inside the other half-plane: check with a far ray point
        let inside = |w: &Point, e0: &Point, e1: &Point| orient(e0, e1, w) >= 0;
        if !(inside(a, c, d) && inside(b, c, d) && inside(c, a, b) && inside(d, a, b)) {
            return false;
        }
        let sq = |x: &Rational, l: &Rational| x.clone() * x.clone() / l.clone();
        let (ai2, bi2) = {
            let (x, y) = (sq(&pa, &li), sq(&pb, &li));
            if x <= y {
                (x, y)
            } else {
                (y, x)
            }
        };
        let (aj2, bj2) = {
            let (x, y) = (sq(&pc, &lj), sq(&pd, &lj));
            if x <= y {
                (x, y)
            } else {
                (y, x)
            }
        };
        let cos2 = dot.clone() * dot / (li * lj);
        let amax2 = if ai2 >= aj2 { ai2 } else { aj2 };
        let bmin2 = if bi2 <= bj2 { bi2 } else { bj2 };
        amax2 <= bmin2 * cos2
    }

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 33) % 41) as f64 - 20.0
    }

    #[test]
    fn strict_rule_equals_rational_reference_on_small_lattice_polygons() {
        let mut seed = 7u64;
        let mut checked = 0;
        while checked < 400 {
            let n = 3 + (checked % 5);
            let pts: Vec<[f64; 2]> = (0..n).map(|_| [lcg(&mut seed), lcg(&mut seed)]).collect();
            let Ok(p) = Polygon::new(&pts) else { continue };
            for i in 0..p.n() {
                for j in 0..p.n() {
                    if i != j {
                        assert_eq!(
                            strict_pairable(&p, i, j),
                            strict_reference(&p, i, j),
                            "{pts:?} {i} {j}"
                        );
                        assert_eq!(strict_pairable(&p, i, j), strict_pairable(&p, j, i));
                        if strict_pairable(&p, i, j) {
                            assert!(literal_pairable(&p, i, j));
                        }
                    }
                }
            }
            checked += 1;
        }
    }

    #[test]
    fn tv4_integer_hexagon_strict_pairs() {
        let h = Polygon::new(&[
            [12.0, 0.0],
            [102.0, 0.0],
            [108.0, 15.0],
            [48.0, 90.0],
            [36.0, 90.0],
            [4.0, 10.0],
        ])
        .unwrap();
        let mut pairs = vec![];
        for i in 0..6 {
            for j in i + 1..6 {
                if strict_pairable(&h, i, j) {
                    pairs.push((i, j));
                }
            }
        }
        assert_eq!(pairs, vec![(0, 2), (0, 4), (2, 4)]);
        let mut lit = 0;
        for i in 0..6 {
            for j in i + 1..6 {
                lit += usize::from(literal_pairable(&h, i, j));
            }
        }
        assert_eq!(lit, 3 + 6 + 3); // strict + adjacent + parallel facing
    }

    #[test]
    fn right_angle_is_not_strict() {
        let sq = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
        assert!(!strict_pairable(&sq, 0, 1));
        let t = Polygon::new(&[[0.0, 0.0], [3.0, 0.0], [0.0, 4.0]]).unwrap();
        assert!(!strict_pairable(&t, 0, 2));
        assert!(strict_pairable(&t, 0, 1) && strict_pairable(&t, 1, 2));
    }
}

#[cfg(test)]
mod scale_tests {
    use super::*;

    #[test]
    fn strict_rule_is_scale_invariant_by_powers_of_two() {
        for k in [-1000, -540, -300, 0, 300, 900, 1000] {
            let s = 2f64.powi(k / 2) * 2f64.powi(k - k / 2);
            let t = Polygon::new(&[[0.0, 0.0], [6.0 * s, 0.0], [2.0 * s, 5.0 * s]]).unwrap();
            for (i, j) in [(0, 1), (0, 2), (1, 2)] {
                assert!(strict_pairable(&t, i, j), "2^{k}: ({i}, {j})");
                let g = crate::pairing::strict_pairs(&t).unwrap();
                assert!(g.contains(&(i, j)), "pairing 2^{k}: ({i}, {j})");
            }
        }
    }
}
