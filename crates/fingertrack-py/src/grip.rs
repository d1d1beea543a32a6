//! Grips and one-step tracking (SPEC 3, 9) as `fingertrack._fingertrack.Grip`, wrapped by
//! `fingertrack.Grip` (python/fingertrack/grip.py). Angles come in as float64 arrays and the
//! results go back as numpy arrays; every decision is made by the core.

use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray2, PyArray3, PyReadonlyArray1};
use pyo3::prelude::*;

use fingertrack_core::geometry::Point;
use fingertrack_core::grip::{
    BlockEvent, Direction, Grip, GripOptions, OneStepLimit, Role, DEFAULT_ANGLE_TOL,
    DEFAULT_ON_EDGE_TOL,
};

use crate::errors::{core, guard, invalid_input};
use crate::polygon::PyPolygon;

/// A validated grip of the core (wrapped by `fingertrack.Grip`).
#[pyclass(name = "Grip", module = "fingertrack._fingertrack", frozen)]
pub struct PyGrip {
    inner: Grip,
}

type LimitTuple = (f64, Option<(&'static str, usize, &'static str, usize)>);
type BlockTuple = Option<(f64, &'static str, usize)>;

fn direction(s: &str) -> PyResult<Direction> {
    core(s.parse::<Direction>())
}

fn limit_tuple(l: OneStepLimit) -> LimitTuple {
    (
        l.angle,
        l.reason
            .map(|r| (r.role.as_str(), r.edge, r.end.as_str(), r.vertex)),
    )
}

fn block_tuple(b: Option<BlockEvent>) -> BlockTuple {
    b.map(|b| (b.angle, b.role.as_str(), b.edge))
}

fn xy(p: Point) -> (f64, f64) {
    (p.x, p.y)
}

fn role_of(name: &str) -> PyResult<Role> {
    match name {
        "fixed0" => Ok(Role::Fixed0),
        "fixed1" => Ok(Role::Fixed1),
        "tracker" => Ok(Role::Tracker),
        other => Err(invalid_input(format!(
            "role must be \"fixed0\", \"fixed1\" or \"tracker\", got {other:?}"
        ))),
    }
}

impl PyGrip {
    /// Maps each angle through `f` into `k` floats per angle (GIL released).
    fn map_angles<const K: usize>(
        &self,
        py: Python<'_>,
        phi: &PyReadonlyArray1<'_, f64>,
        f: impl Fn(&Grip, f64) -> [f64; K] + Send + Sync,
    ) -> PyResult<Vec<f64>> {
        let phis: Vec<f64> = phi.as_array().iter().copied().collect();
        if let Some(bad) = phis.iter().find(|x| !x.is_finite()) {
            return Err(invalid_input(format!(
                "rotation angles must be finite, got {bad}"
            )));
        }
        let g = &self.inner;
        Ok(py.detach(|| {
            let mut out = Vec::with_capacity(phis.len() * K);
            for &p in &phis {
                out.extend_from_slice(&f(g, p));
            }
            out
        }))
    }
}

#[pymethods]
impl PyGrip {
    /// Validates a grip (SPEC 3, 7): `fixed` is `[(i, (x, y)), (j, (x, y))]`, world points
    /// at pose 0; `tracker` the tracker's edge.
    #[new]
    #[pyo3(signature = (polygon, fixed, tracker, on_edge_tol = DEFAULT_ON_EDGE_TOL, angle_tol = DEFAULT_ANGLE_TOL))]
    fn new(
        polygon: PyRef<'_, PyPolygon>,
        fixed: Vec<(usize, (f64, f64))>,
        tracker: usize,
        on_edge_tol: f64,
        angle_tol: f64,
    ) -> PyResult<Self> {
        guard(|| {
            if fixed.len() != 2 {
                return Err(invalid_input(format!(
                    "fixed must list exactly two (edge, point) contacts, got {}",
                    fixed.len()
                )));
            }
            let f = [
                (fixed[0].0, Point::new(fixed[0].1 .0, fixed[0].1 .1)),
                (fixed[1].0, Point::new(fixed[1].1 .0, fixed[1].1 .1)),
            ];
            let inner = core(Grip::with_options(
                polygon.inner.clone(),
                f,
                tracker,
                GripOptions {
                    on_edge_tol,
                    angle_tol,
                },
            ))?;
            Ok(PyGrip { inner })
        })
    }

    /// A grip given by its grip centre (pose 0) and its edges: the fixed contacts are the
    /// centre's feet on `fixed_edges`, the tracker sits at its foot on `tracker`.
    #[staticmethod]
    #[pyo3(signature = (polygon, centre, fixed_edges, tracker, on_edge_tol = DEFAULT_ON_EDGE_TOL, angle_tol = DEFAULT_ANGLE_TOL))]
    fn from_centre(
        polygon: PyRef<'_, PyPolygon>,
        centre: (f64, f64),
        fixed_edges: (usize, usize),
        tracker: usize,
        on_edge_tol: f64,
        angle_tol: f64,
    ) -> PyResult<Self> {
        guard(|| {
            let inner = core(Grip::with_centre(
                polygon.inner.clone(),
                Point::new(centre.0, centre.1),
                [fixed_edges.0, fixed_edges.1],
                tracker,
                GripOptions {
                    on_edge_tol,
                    angle_tol,
                },
            ))?;
            Ok(PyGrip { inner })
        })
    }

    /// `(i, j, k)`: the fixed edges and the tracker's edge.
    fn edges(&self) -> (usize, usize, usize) {
        let e = self.inner.edges();
        (e[0], e[1], e[2])
    }

    /// The validated fixed contact points (projected onto their edges), `(2, 2)`.
    fn fixed_points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let f = self.inner.fixed();
        let a = Array2::from_shape_vec(
            (2, 2),
            vec![f[0].point.x, f[0].point.y, f[1].point.x, f[1].point.y],
        )
        .unwrap_or_else(|_| Array2::zeros((2, 2)));
        a.into_pyarray(py)
    }

    /// The grip centre G at pose 0.
    fn centre(&self) -> (f64, f64) {
        xy(self.inner.centre())
    }

    /// The apex V of the fixed edges.
    fn apex(&self) -> (f64, f64) {
        xy(self.inner.apex())
    }

    /// `rho = |VG|`.
    fn rho(&self) -> f64 {
        self.inner.rho()
    }

    /// The angle of the fixed edges' wedge at the apex.
    fn apex_angle(&self) -> f64 {
        self.inner.apex_angle()
    }

    /// Prop 2.1's circle: `((x, y), r)`.
    fn circle(&self) -> ((f64, f64), f64) {
        let (c, r) = self.inner.circle();
        (xy(c), r)
    }

    /// Prop 2.6's pusher circle: `((x, y), h)`.
    fn pusher_circle(&self) -> ((f64, f64), f64) {
        let (d, h) = self.inner.pusher_circle();
        (xy(d), h)
    }

    /// Prop 2.5's `c = G - A` at pose 0.
    fn prop25_c(&self) -> (f64, f64) {
        let c = self.inner.prop25_c();
        (c.x, c.y)
    }

    /// Translations `t(phi)`, `(N, 2)`, of the reduced model.
    fn translations<'py>(
        &self,
        py: Python<'py>,
        phi: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let v = self.map_angles::<2>(py, &phi, |g, p| {
                let t = g.pose(p).t;
                [t.x, t.y]
            })?;
            to2(py, v, 2)
        })
    }

    /// Prop 2.4's corrected closed form of `t(phi)`, `(N, 2)`.
    fn prop24_translations<'py>(
        &self,
        py: Python<'py>,
        phi: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let v = self.map_angles::<2>(py, &phi, |g, p| {
                let t = g.prop24_translation(p);
                [t.x, t.y]
            })?;
            to2(py, v, 2)
        })
    }

    /// Prop 2.4's corrected `u(R)` (translation block of `S = T^-1`, apex frame), `(N, 2)`.
    fn prop24_u<'py>(
        &self,
        py: Python<'py>,
        phi: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let v = self.map_angles::<2>(py, &phi, |g, p| {
                let u = g.prop24_u(p);
                [u.x, u.y]
            })?;
            to2(py, v, 2)
        })
    }

    /// Contacts at each angle, `(N, 3, 2)`: rows fixed, fixed, tracker; `frame` is
    /// `"world"` or `"object"`.
    #[pyo3(signature = (phi, frame = "world"))]
    fn contacts<'py>(
        &self,
        py: Python<'py>,
        phi: PyReadonlyArray1<'py, f64>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        guard(|| {
            let world = match frame {
                "world" => true,
                "object" => false,
                other => {
                    return Err(invalid_input(format!(
                        "frame must be \"world\" or \"object\", got {other:?}"
                    )))
                }
            };
            let v = self.map_angles::<6>(py, &phi, |g, p| {
                let c = if world {
                    g.contacts(p)
                } else {
                    g.contacts_object(p)
                };
                [c[0].x, c[0].y, c[1].x, c[1].y, c[2].x, c[2].y]
            })?;
            let n = v.len() / 6;
            let a = Array3::from_shape_vec((n, 3, 2), v)
                .map_err(|e| invalid_input(format!("internal shape error: {e}")))?;
            Ok(a.into_pyarray(py))
        })
    }

    /// The world grip centre (instantaneous centre, Prop 2.5) at each angle, `(N, 2)`.
    fn icr<'py>(
        &self,
        py: Python<'py>,
        phi: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let v = self.map_angles::<2>(py, &phi, |g, p| {
                let c = g.icr(p);
                [c.x, c.y]
            })?;
            to2(py, v, 2)
        })
    }

    /// The object-frame grip centre `g(phi)`, `(N, 2)`.
    fn g_object<'py>(
        &self,
        py: Python<'py>,
        phi: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let v = self.map_angles::<2>(py, &phi, |g, p| {
                let c = g.g_object(p);
                [c.x, c.y]
            })?;
            to2(py, v, 2)
        })
    }

    /// Edge parameters (0 at the start vertex, 1 at the end) of the three feet, `(N, 3)`.
    fn foot_parameters<'py>(
        &self,
        py: Python<'py>,
        phi: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let v = self.map_angles::<3>(py, &phi, |g, p| {
                [
                    g.foot_parameter(Role::Fixed0, p),
                    g.foot_parameter(Role::Fixed1, p),
                    g.foot_parameter(Role::Tracker, p),
                ]
            })?;
            to2(py, v, 3)
        })
    }

    /// Prop 2.8's sense (+1 ccw, -1 cw, 0 none) of a push at the boundary point `x`.
    #[pyo3(signature = (x, edge = None))]
    fn sense(&self, x: (f64, f64), edge: Option<usize>) -> PyResult<i8> {
        guard(|| core(self.inner.sense(&Point::new(x.0, x.1), edge)))
    }

    /// The one-step limit in a direction: `(angle, (role, edge, end, vertex) | None)`.
    fn limit(&self, direction: &str) -> PyResult<LimitTuple> {
        guard(|| Ok(limit_tuple(self.inner.limit(self::direction(direction)?))))
    }

    /// The robust termination: `(angle, role, edge)` or None.
    fn block_angle(&self, direction: &str) -> PyResult<BlockTuple> {
        guard(|| {
            Ok(block_tuple(
                self.inner.block_angle(self::direction(direction)?),
            ))
        })
    }

    /// The blocking event ignoring the edges' ends: `(angle, role, edge)` or None.
    fn block_candidate(&self, direction: &str) -> PyResult<BlockTuple> {
        guard(|| {
            Ok(block_tuple(
                self.inner.block_candidate(self::direction(direction)?),
            ))
        })
    }

    /// Does the grip centre sit on the fixed contact of `role` at pose 0?
    fn sits_on(&self, role: &str) -> PyResult<bool> {
        guard(|| Ok(self.inner.sits_on(role_of(role)?)))
    }
}

fn to2<'py>(py: Python<'py>, v: Vec<f64>, k: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = v.len() / k;
    let a = Array2::from_shape_vec((n, k), v)
        .map_err(|e| invalid_input(format!("internal shape error: {e}")))?;
    Ok(a.into_pyarray(py))
}

/// Registers the grip classes in the extension module (called by the module init).
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyGrip>()?;
    Ok(())
}
