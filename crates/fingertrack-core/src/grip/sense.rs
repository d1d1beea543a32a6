//! The sense of rotation of a push (Prop 2.8).

use super::exact::{ExactPoint, Query};
use super::Grip;
use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::predicates::on_segment;

impl Grip {
    /// **Prop 2.8**: the sense of rotation caused by a push at the boundary point `x` (pose
    /// 0) along the inward normal `n` of its edge: `sign det(x - G, n)`, +1 counter-clockwise,
    /// -1 clockwise, 0 when the push passes through the grip centre (no rotation). Exact.
    ///
    /// `edge` names the edge `x` is on; it is needed when `x` is a vertex (on two edges). A
    /// point within `on_edge_tol` of an edge is projected onto it.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] when `x` is on no edge (within the tolerance), when `x` is a
    /// vertex and `edge` is None, or when `edge` is out of range or does not carry `x`.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{Polygon, geometry::Point, grip::Grip};
    /// let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    /// let g = Grip::new(&tri, [(0, Point::new(2.5, 0.0)), (2, Point::new(0.9, 2.25))], 1).unwrap();
    /// // TV1: a push on BC one unit from B turns the object clockwise
    /// assert_eq!(g.sense(&Point::new(5.375304952445576, 0.7808688094430304), None).unwrap(), -1);
    /// assert_eq!(g.sense(&Point::new(2.5, 0.0), Some(0)).unwrap(), 0);
    /// assert!(g.sense(&Point::new(6.0, 0.0), None).is_err()); // vertex B: say which edge
    /// ```
    pub fn sense(&self, x: &Point, edge: Option<usize>) -> Result<i8> {
        let p = self.polygon();
        let n = p.n();
        let tol = self.opts.on_edge_tol;
        if !(x.x.is_finite() && x.y.is_finite()) {
            return Err(Error::InvalidInput(format!(
                "push point ({}, {}) is not finite",
                x.x, x.y
            )));
        }
        let (e, probe) = match edge {
            Some(e) => {
                if e >= n {
                    return Err(Error::InvalidInput(format!(
                        "edge index {e} is out of range (the polygon has {n} edges)"
                    )));
                }
                match project(p.edge(e), x, tol) {
                    Some(q) => (e, q),
                    None => {
                        return Err(Error::InvalidInput(format!(
                            "push point ({}, {}) is not on edge {e}",
                            x.x, x.y
                        )))
                    }
                }
            }
            None => {
                let exact: Vec<usize> = (0..n)
                    .filter(|&e| {
                        let (a, b) = p.edge(e);
                        on_segment(x, a, b)
                    })
                    .collect();
                match exact.len() {
                    1 => (exact[0], ExactPoint { base: *x, s: 0.0 }),
                    0 => {
                        let near: Vec<(usize, ExactPoint)> = (0..n)
                            .filter_map(|e| project(p.edge(e), x, tol).map(|q| (e, q)))
                            .collect();
                        match near.len() {
                            1 => near[0],
                            0 => {
                                return Err(Error::InvalidInput(format!(
                                    "push point ({}, {}) is on no edge of the polygon",
                                    x.x, x.y
                                )))
                            }
                            _ => {
                                return Err(Error::InvalidInput(format!(
                                    "push point ({}, {}) is within on_edge_tol of edges {:?}: pass edge=",
                                    x.x,
                                    x.y,
                                    near.iter().map(|q| q.0).collect::<Vec<_>>()
                                )))
                            }
                        }
                    }
                    _ => {
                        return Err(Error::InvalidInput(format!(
                            "push point ({}, {}) is a vertex (on edges {:?}): pass edge= to say which edge it pushes",
                            x.x, x.y, exact
                        )))
                    }
                }
            }
        };
        Ok(self
            .inputs()
            .with_probe(p.edge(e), probe)
            .sign(Query::Sense))
    }
}

/// Projects `x` onto the closed segment `e` when it is exactly on it or within `tol` of its
/// length; returns its exact representation.
fn project(e: (&Point, &Point), x: &Point, tol: f64) -> Option<ExactPoint> {
    let (a, b) = e;
    if on_segment(x, a, b) {
        return Some(ExactPoint { base: *x, s: 0.0 });
    }
    let (s, _) = super::near_segment(x, a, b, tol).ok()?;
    Some(if s == 0.0 {
        ExactPoint { base: *a, s: 0.0 }
    } else if s == 1.0 {
        ExactPoint { base: *b, s: 0.0 }
    } else {
        ExactPoint { base: *a, s }
    })
}
