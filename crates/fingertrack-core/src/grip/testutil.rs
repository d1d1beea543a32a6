//! An independent world-frame solver for tests: at each rotation, solve for the translation
//! that keeps the fixed world points on the moving edge lines (no reduced model).

use crate::geometry::{rot, Point, Vector};
use crate::polygon::Polygon;

pub(crate) struct WorldSolver<'a> {
    pub poly: &'a Polygon,
    pub fixed: [(usize, Point); 2],
    pub tracker: usize,
}

pub(crate) struct WorldState {
    pub t: Vector,
    /// object-frame contacts: fixed, fixed, tracker
    pub obj: [Point; 3],
    /// world grip centre
    pub g_world: Point,
}

impl WorldSolver<'_> {
    fn normal(&self, e: usize) -> Vector {
        let d = self.poly.edge_vector(e);
        Vector::new(-d.y, d.x) / d.norm()
    }

    pub fn solve(&self, phi: f64) -> WorldState {
        // n_m(phi) . t = n_m(phi) . (F_m - rot(phi) a_m)
        let rows: Vec<(Vector, f64)> = self
            .fixed
            .iter()
            .map(|&(e, f)| {
                let n = rot(phi, &self.normal(e));
                let a = self.poly.vertex(e).coords;
                (n, n.dot(&(f.coords - rot(phi, &a))))
            })
            .collect();
        let (n1, r1) = rows[0];
        let (n2, r2) = rows[1];
        let det = n1.x * n2.y - n1.y * n2.x;
        let t = Vector::new((r1 * n2.y - r2 * n1.y) / det, (n1.x * r2 - n2.x * r1) / det);
        let to_obj = |p: &Point| Point::from(rot(-phi, &(p.coords - t)));
        let x0 = to_obj(&self.fixed[0].1);
        let x1 = to_obj(&self.fixed[1].1);
        // object-frame grip centre: intersection of the normals at x0, x1
        let m0 = self.normal(self.fixed[0].0);
        let m1 = self.normal(self.fixed[1].0);
        let g = crate::geometry::line_intersection(&x0, &m0, &x1, &m1).unwrap_or(x0);
        let (a, b) = self.poly.edge(self.tracker);
        let d = b - a;
        let m = a + d * ((g - a).dot(&d) / d.norm_squared());
        WorldState {
            t,
            obj: [x0, x1, m],
            g_world: Point::from(rot(phi, &g.coords) + t),
        }
    }

    /// the edge parameters of the three object-frame contacts
    pub fn params(&self, phi: f64) -> [f64; 3] {
        let st = self.solve(phi);
        let edges = [self.fixed[0].0, self.fixed[1].0, self.tracker];
        let mut out = [0.0; 3];
        for ((o, &e), x) in out.iter_mut().zip(edges.iter()).zip(st.obj.iter()) {
            let (a, b) = self.poly.edge(e);
            let d = b - a;
            *o = (x - a).dot(&d) / d.norm_squared();
        }
        out
    }

    /// First angle magnitude in direction `sign` at which a contact leaves [0, 1] (scan +
    /// bisection), capped at `cap`.
    pub fn limit(&self, sign: f64, cap: f64) -> f64 {
        let ok = |u: f64| {
            self.params(sign * u)
                .iter()
                .all(|&s| (-1e-13..=1.0 + 1e-13).contains(&s))
        };
        let steps = 20000;
        let h = cap / steps as f64;
        let mut lo = 0.0;
        for k in 1..=steps {
            let u = k as f64 * h;
            if !ok(u) {
                let mut hi = u;
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if ok(mid) {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                return 0.5 * (lo + hi);
            }
            lo = u;
        }
        f64::INFINITY
    }

    /// First angle magnitude at which the world grip centre reaches fixed contact `r`
    /// (signed distance along the moving normal changes sign), skipping u near 0.
    pub fn reach(&self, sign: f64, r: usize, cap: f64) -> Option<f64> {
        let e = self.fixed[r].0;
        let f = self.fixed[r].1;
        let val = |u: f64| {
            let phi = sign * u;
            let st = self.solve(phi);
            let n = rot(phi, &self.normal(e));
            (st.g_world - f).dot(&n)
        };
        let steps = 20000;
        let h = cap / steps as f64;
        let mut prev = val(h * 0.5);
        let mut lo = h * 0.5;
        for k in 1..=steps {
            let u = k as f64 * h;
            let v = val(u);
            if v == 0.0 {
                return Some(u);
            }
            if v.signum() != prev.signum() && prev != 0.0 {
                let mut hi = u;
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if val(mid).signum() == prev.signum() {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                return Some(0.5 * (lo + hi));
            }
            prev = v;
            lo = u;
        }
        None
    }
}
