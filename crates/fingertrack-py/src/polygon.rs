//! The validated polygon (SPEC 2), as `fingertrack._fingertrack.Polygon`.

use std::sync::Arc;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use fingertrack_core::{Polygon, PolygonOptions};

use crate::convert;
use crate::errors::{core, guard, invalid_input};

/// A validated, counter-clockwise polygon of the core (wrapped by `fingertrack.Polygon`).
#[pyclass(name = "Polygon", module = "fingertrack._fingertrack", frozen)]
pub struct PyPolygon {
    /// The core polygon (shared, immutable).
    pub inner: Arc<Polygon>,
}

#[pymethods]
impl PyPolygon {
    /// Validates an `(n, 2)` float array (SPEC 2).
    #[new]
    #[pyo3(signature = (vertices, merge_collinear = false))]
    fn new(py: Python<'_>, vertices: &Bound<'_, PyAny>, merge_collinear: bool) -> PyResult<Self> {
        guard(|| {
            let coords = convert::coords(vertices, "vertices")?;
            let opts = PolygonOptions { merge_collinear };
            let polygon = core(py.detach(|| Polygon::with_options(&coords, opts)))?;
            Ok(PyPolygon {
                inner: Arc::new(polygon),
            })
        })
    }

    /// The canonical counter-clockwise vertices, a new `(n, 2)` float64 array.
    fn vertices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| Ok(convert::points_to_array(py, self.inner.vertices())))
    }

    /// Number of vertices (and edges).
    #[getter]
    fn n(&self) -> usize {
        self.inner.n()
    }

    /// Exact convexity.
    #[getter]
    fn is_convex(&self) -> bool {
        self.inner.is_convex()
    }

    /// Was the input clockwise (and reversed)?
    #[getter]
    fn input_reversed(&self) -> bool {
        self.inner.input_reversed()
    }

    /// Area (positive).
    #[getter]
    fn area(&self) -> f64 {
        self.inner.area()
    }

    /// Largest distance between two vertices.
    fn diameter(&self, py: Python<'_>) -> PyResult<f64> {
        guard(|| Ok(py.detach(|| self.inner.diameter())))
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

    /// `input_index(i)` for every canonical edge, an int64 array of length n.
    fn input_indices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<i64>>> {
        guard(|| {
            let idx: Vec<usize> = (0..self.inner.n())
                .map(|i| self.inner.input_index(i))
                .collect();
            Ok(convert::usize_to_array(py, &idx))
        })
    }

    /// Edge lengths `|e_i|`, a float64 array of length n.
    fn edge_lengths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let lengths = (0..self.inner.n())
                .map(|i| self.inner.edge_length(i))
                .collect();
            Ok(convert::f64_to_array(py, lengths))
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "<fingertrack._fingertrack.Polygon n={} convex={}>",
            self.inner.n(),
            self.inner.is_convex()
        )
    }
}
