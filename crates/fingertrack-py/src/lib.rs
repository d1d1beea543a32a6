//! `fingertrack._fingertrack`: thin pyo3 bindings of `fingertrack-core`.
//!
//! Only `python/fingertrack/*.py` imports this module; users see `fingertrack`.
//! Conventions: shape and dtype checks in [`convert`], core errors mapped in [`errors`],
//! every binding body inside [`errors::guard`] (no panic reaches Python), the GIL released
//! around real work (`py.detach`; not for a small polygon's validation or analysis, where
//! releasing and re-acquiring it, about 0.15 us, would cost as much as the work).
//!
//! `fingertrack.Polygon` is a stateless Python subclass of [`polygon::PyPolygon`] (its
//! constructor is the extension's), and `fingertrack.Analysis` is [`cycle::PyAnalysis`]
//! itself: `fingertrack.analyze(coords)` runs no Python code per call beyond its own frame.

mod batch;
mod convert;
mod cycle;
mod errors;
mod grip;
mod pairing;
mod polygon;
mod random;
mod shadow;

use pyo3::prelude::*;

/// Panics on purpose, inside the panic guard: lets the tests check that a Rust panic
/// arrives in Python as `fingertrack.errors.InternalError`. Not part of the API.
#[pyfunction]
fn _debug_panic(message: &str) -> PyResult<()> {
    errors::guard(|| -> PyResult<()> { panic!("{message}") })
}

/// The extension module.
#[pymodule]
fn _fingertrack(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<polygon::PyPolygon>()?;
    random::register(m)?;
    shadow::register(m)?;
    pairing::register(m)?;
    cycle::register(m)?;
    batch::register(m)?;
    grip::register(m)?;
    m.add_function(wrap_pyfunction!(_debug_panic, m)?)?;
    m.add_function(wrap_pyfunction!(convert::nested_coords, m)?)?;
    Ok(())
}
