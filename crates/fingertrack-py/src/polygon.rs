//! The validated polygon (SPEC 2), as `fingertrack._fingertrack.Polygon`, the base class of
//! `fingertrack.Polygon`.
//!
//! `fingertrack.Polygon` is a Python subclass of this class with no state and no constructor
//! of its own (`__slots__ = ()`): constructing one runs [`PyPolygon::new`] directly (input
//! conversion, validation), so that no Python code runs per polygon. The Python subclass adds
//! the documented properties and the input and output formats.

use std::sync::{Arc, OnceLock};

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;

use fingertrack_core::{Polygon, PolygonOptions};

use crate::convert;
use crate::errors::{core, guard, invalid_input};

/// Polygons with more vertices than this are validated with the GIL released (for fewer, the
/// release and re-acquisition would cost more than the validation).
const DETACH_VERTICES: usize = 512;

/// A validated, counter-clockwise polygon of the core (the base of `fingertrack.Polygon`).
#[pyclass(
    name = "Polygon",
    module = "fingertrack._fingertrack",
    frozen,
    subclass
)]
pub struct PyPolygon {
    /// The core polygon (shared, immutable).
    pub inner: Arc<Polygon>,
    vertices: PyOnceLock<Py<PyArray2<f64>>>,
    edge_lengths: PyOnceLock<Py<PyArray1<f64>>>,
    input_indices: PyOnceLock<Py<PyArray1<i64>>>,
    diameter: OnceLock<f64>,
}

impl PyPolygon {
    /// A new Python-side polygon around a validated core polygon.
    pub fn from_core(inner: Arc<Polygon>) -> Self {
        PyPolygon {
            inner,
            vertices: PyOnceLock::new(),
            edge_lengths: PyOnceLock::new(),
            input_indices: PyOnceLock::new(),
            diameter: OnceLock::new(),
        }
    }

    /// Validates `vertices` (any input `fingertrack.Polygon` accepts other than a polygon).
    pub fn validate(
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        merge_collinear: bool,
    ) -> PyResult<Self> {
        let coords = convert::vertices(vertices)?;
        let opts = PolygonOptions { merge_collinear };
        let polygon = if coords.len() > DETACH_VERTICES {
            core(py.detach(|| Polygon::with_options(&coords, opts)))?
        } else {
            core(Polygon::with_options(&coords, opts))?
        };
        Ok(PyPolygon::from_core(Arc::new(polygon)))
    }
}

/// Marks a new array read-only (it is shared by every later access).
fn read_only<T: numpy::Element, D: numpy::ndarray::Dimension>(a: &Bound<'_, numpy::PyArray<T, D>>) {
    // a new array has no other borrow; if it had, it would stay writeable (never the case)
    if let Ok(rw) = a.try_readwrite() {
        let _ = rw.make_nonwriteable();
    }
}

#[pymethods]
impl PyPolygon {
    /// Validates the vertices (SPEC 2): an `(n, 2)` array_like of real numbers (numpy array,
    /// nested lists or tuples), an object with `__geo_interface__`, or a polygon (taken as it
    /// is, not validated again).
    #[new]
    #[classmethod]
    #[pyo3(
        signature = (vertices, merge_collinear = None),
        text_signature = "(vertices, merge_collinear=False)"
    )]
    fn new(
        cls: &Bound<'_, PyType>,
        vertices: &Bound<'_, PyAny>,
        merge_collinear: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        guard(|| {
            if let Ok(p) = vertices.downcast::<PyPolygon>() {
                if p.get_type().is(cls) {
                    // immutable: the same object
                    return Ok(PyClassInitializer::from(p.clone()));
                }
                let q = p.get();
                let shared = PyPolygon::from_core(q.inner.clone());
                if let Some(d) = q.diameter.get() {
                    let _ = shared.diameter.set(*d);
                }
                return Ok(shared.into());
            }
            // bool(merge_collinear), as the Python layer always took it (None: False)
            let merge = match merge_collinear {
                Some(m) => m.is_truthy()?,
                None => false,
            };
            Ok(PyPolygon::validate(cls.py(), vertices, merge)?.into())
        })
    }

    /// The polygon itself (for code written when the polygon wrapped a core object).
    #[getter]
    fn _core<'py>(slf: &Bound<'py, Self>) -> Bound<'py, Self> {
        slf.clone()
    }

    /// The canonical counter-clockwise vertices, a read-only `(n, 2)` float64 array (the same
    /// one at every call).
    fn _vertices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let a = self.vertices.get_or_init(py, || {
                let a = convert::points_to_array(py, self.inner.vertices());
                read_only(&a);
                a.unbind()
            });
            Ok(a.bind(py).clone())
        })
    }

    /// Number of vertices (and edges).
    #[getter]
    fn n(&self) -> usize {
        self.inner.n()
    }

    /// Whether the polygon is convex, decided exactly (robust orientation tests).
    #[getter]
    fn is_convex(&self) -> bool {
        self.inner.is_convex()
    }

    /// Whether the input was clockwise and has been reversed to counter-clockwise.
    #[getter]
    fn input_reversed(&self) -> bool {
        self.inner.input_reversed()
    }

    /// The area (positive; shoelace formula in float64).
    #[getter]
    fn area(&self) -> f64 {
        self.inner.area()
    }

    /// Largest distance between two vertices (computed once).
    fn _diameter(&self, py: Python<'_>) -> PyResult<f64> {
        guard(|| {
            if let Some(d) = self.diameter.get() {
                return Ok(*d);
            }
            let d = if self.inner.n() > DETACH_VERTICES {
                py.detach(|| self.inner.diameter())
            } else {
                self.inner.diameter()
            };
            Ok(*self.diameter.get_or_init(|| d))
        })
    }

    /// The caller's edge index of canonical edge `i` (`0 <= i < n`).
    fn input_index(&self, i: i64) -> PyResult<usize> {
        guard(|| {
            let n = self.inner.n();
            match usize::try_from(i) {
                Ok(k) if k < n => Ok(self.inner.input_index(k)),
                _ => Err(invalid_input(format!(
                    "edge index {i} is out of range for a polygon with {n} edges"
                ))),
            }
        })
    }

    /// `input_index(i)` for every canonical edge, a read-only int64 array of length n (the
    /// same one at every call).
    fn _input_indices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<i64>>> {
        guard(|| {
            let a = self.input_indices.get_or_init(py, || {
                let idx: Vec<usize> = (0..self.inner.n())
                    .map(|i| self.inner.input_index(i))
                    .collect();
                let a = convert::usize_to_array(py, &idx);
                read_only(&a);
                a.unbind()
            });
            Ok(a.bind(py).clone())
        })
    }

    /// Edge lengths `|e_i|`, a read-only float64 array of length n (the same one at every
    /// call).
    fn _edge_lengths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let a = self.edge_lengths.get_or_init(py, || {
                let lengths = (0..self.inner.n())
                    .map(|i| self.inner.edge_length(i))
                    .collect();
                let a = convert::f64_to_array(py, lengths);
                read_only(&a);
                a.unbind()
            });
            Ok(a.bind(py).clone())
        })
    }

    /// The polygon itself: it is immutable.
    fn __copy__<'py>(slf: &Bound<'py, Self>) -> Bound<'py, Self> {
        slf.clone()
    }

    /// The polygon itself: it is immutable.
    fn __deepcopy__<'py>(slf: &Bound<'py, Self>, _memo: &Bound<'py, PyAny>) -> Bound<'py, Self> {
        slf.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "<fingertrack._fingertrack.Polygon n={} convex={}>",
            self.inner.n(),
            self.inner.is_convex()
        )
    }
}
