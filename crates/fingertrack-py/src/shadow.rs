//! Edge shadows and the extended shadow polygon (SPEC 4; Defs 3.1, 3.2) as numpy columns.

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use fingertrack_core::geometry::Point;
use fingertrack_core::shadow::{
    edge_shadows_with, extended_shadow_polygon as core_extended, ExitMethod, NormalExit,
};

use crate::convert;
use crate::errors::{core, guard, invalid_input};
use crate::polygon::PyPolygon;

fn method_of(name: &str) -> PyResult<ExitMethod> {
    match name {
        "auto" => Ok(ExitMethod::Auto),
        "binary_search" => Ok(ExitMethod::BinarySearch),
        "sweep" => Ok(ExitMethod::Sweep),
        "bvh" => Ok(ExitMethod::Bvh),
        "scan" => Ok(ExitMethod::Scan),
        other => Err(invalid_input(format!(
            "method must be \"auto\", \"binary_search\", \"sweep\", \"bvh\" or \"scan\", got \
             {other:?}"
        ))),
    }
}

fn exit_columns<'py>(
    py: Python<'py>,
    d: &Bound<'py, PyDict>,
    side: &str,
    exits: &[NormalExit],
) -> PyResult<()> {
    let points: Vec<Point> = exits.iter().map(|e| e.point).collect();
    d.set_item(
        format!("{side}_point"),
        convert::points_to_array(py, &points),
    )?;
    let edge: Vec<i64> = exits.iter().map(|e| e.edge as i64).collect();
    d.set_item(format!("{side}_edge"), PyArray1::from_vec(py, edge))?;
    let vertex: Vec<i64> = exits
        .iter()
        .map(|e| e.at_vertex.map_or(-1, |v| v as i64))
        .collect();
    d.set_item(format!("{side}_vertex"), PyArray1::from_vec(py, vertex))?;
    let dist: Vec<f64> = exits.iter().map(|e| e.distance).collect();
    d.set_item(format!("{side}_distance"), PyArray1::from_vec(py, dist))?;
    Ok(())
}

/// Every edge's shadow, as columns: `outline` (N, 2) and `offsets` (n + 1,) (CSR: shadow `i`
/// is `outline[offsets[i]:offsets[i+1]]`), and per side (`left`: the normal at `v_i`,
/// `right`: at `v_{i+1}`) `*_point` (n, 2), `*_edge`, `*_vertex` (-1: not at a vertex),
/// `*_distance`.
#[pyfunction]
#[pyo3(signature = (polygon, method = "auto"))]
fn shadow_columns<'py>(
    py: Python<'py>,
    polygon: PyRef<'py, PyPolygon>,
    method: &str,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let m = method_of(method)?;
        let p = polygon.inner.clone();
        let shadows = core(py.detach(|| edge_shadows_with(&p, m)))?;
        let mut outline: Vec<Point> = Vec::new();
        let mut offsets: Vec<i64> = Vec::with_capacity(shadows.len() + 1);
        offsets.push(0);
        for s in &shadows {
            outline.extend_from_slice(&s.vertices);
            offsets.push(outline.len() as i64);
        }
        let d = PyDict::new(py);
        d.set_item("outline", convert::points_to_array(py, &outline))?;
        d.set_item("offsets", PyArray1::from_vec(py, offsets))?;
        let left: Vec<NormalExit> = shadows.iter().map(|s| s.exit_left).collect();
        let right: Vec<NormalExit> = shadows.iter().map(|s| s.exit_right).collect();
        exit_columns(py, &d, "left", &left)?;
        exit_columns(py, &d, "right", &right)?;
        Ok(d)
    })
}

/// The extended shadow polygon: `vertices` (m, 2), `parent_edge`, `original` (-1 for an
/// inserted point) (int64), `inserted`, `flagged` (bool).
#[pyfunction]
fn extended_shadow_columns<'py>(
    py: Python<'py>,
    polygon: PyRef<'py, PyPolygon>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let p = polygon.inner.clone();
        let x = py.detach(|| core_extended(&p));
        let d = PyDict::new(py);
        let vertices: Bound<'py, PyArray2<f64>> = convert::points_to_array(py, &x.vertices);
        d.set_item("vertices", vertices)?;
        d.set_item("parent_edge", convert::usize_to_array(py, &x.parent_edge))?;
        let original: Vec<i64> = x
            .original
            .iter()
            .map(|o| o.map_or(-1, |v| v as i64))
            .collect();
        d.set_item("original", PyArray1::from_vec(py, original))?;
        d.set_item("inserted", PyArray1::from_vec(py, x.inserted))?;
        d.set_item("flagged", PyArray1::from_vec(py, x.flagged))?;
        Ok(d)
    })
}

/// Registers the shadow functions in the extension module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(shadow_columns, m)?)?;
    m.add_function(wrap_pyfunction!(extended_shadow_columns, m)?)?;
    Ok(())
}
