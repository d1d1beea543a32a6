//! Seeded exact lattice polygons of the core (`fingertrack_core::random`): the random convex
//! polygon of SPEC 9 and the two adversarial families of SPEC 4-5.

use numpy::PyArray2;
use pyo3::prelude::*;

use fingertrack_core::random;

use crate::convert;
use crate::errors::{core, guard};

/// `random_convex_polygon(n, seed)`: `(n, 2)` integer coordinates (Valtr, SplitMix64).
#[pyfunction]
fn random_convex_polygon(
    py: Python<'_>,
    n: usize,
    seed: u64,
) -> PyResult<Bound<'_, PyArray2<f64>>> {
    guard(|| {
        let v = core(py.detach(|| random::random_convex_polygon(n, seed)))?;
        Ok(convert::pairs_to_array(py, &v))
    })
}

/// `arc_over_long_edge(n)`: one long edge under an arc of `n - 1` short edges.
#[pyfunction]
fn arc_over_long_edge(py: Python<'_>, n: usize) -> PyResult<Bound<'_, PyArray2<f64>>> {
    guard(|| {
        let v = core(py.detach(|| random::arc_over_long_edge(n)))?;
        Ok(convert::pairs_to_array(py, &v))
    })
}

/// `pizza_slice(n)`: a circular arc of long edges with a rounded tip of tiny edges.
#[pyfunction]
fn pizza_slice(py: Python<'_>, n: usize) -> PyResult<Bound<'_, PyArray2<f64>>> {
    guard(|| {
        let v = core(py.detach(|| random::pizza_slice(n)))?;
        Ok(convert::pairs_to_array(py, &v))
    })
}

/// Registers the generators in the extension module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(random_convex_polygon, m)?)?;
    m.add_function(wrap_pyfunction!(arc_over_long_edge, m)?)?;
    m.add_function(wrap_pyfunction!(pizza_slice, m)?)?;
    Ok(())
}
