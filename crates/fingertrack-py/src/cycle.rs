//! Step graphs, robust cycles and the verdict (SPEC 6) for `fingertrack.analysis`.
//!
//! Certificates go out as dicts of numpy arrays (a few per polygon); the step graph as numpy
//! columns. Every decision is the core's; the GIL is released while it works.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use fingertrack_core::analysis::{analyze as core_analyze, AnalysisOptions};
use fingertrack_core::cycle::{
    search_cycles as core_search, step_graph as core_step_graph, Contact, LapMap, Proof,
    RobustCycle, SearchOptions, SearchStats,
};
use fingertrack_core::geometry::Point;

use crate::convert;
use crate::errors::{core, guard};
use crate::polygon::PyPolygon;

fn xy(p: &Point) -> (f64, f64) {
    (p.x, p.y)
}

fn contact(c: &Contact) -> (usize, usize, (f64, f64)) {
    (c.finger, c.edge, xy(&c.point))
}

fn cycle_dict<'py>(py: Python<'py>, c: &RobustCycle) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(intern!(py, "edges"), c.edges.clone())?;
    d.set_item(intern!(py, "direction"), c.direction.as_str())?;
    d.set_item(
        intern!(py, "apexes"),
        convert::points_to_array(py, &c.apexes),
    )?;
    d.set_item(
        intern!(py, "step_angles"),
        PyArray1::from_slice(py, &c.step_angles),
    )?;
    d.set_item(
        intern!(py, "apex_distances"),
        PyArray1::from_slice(py, &c.apex_distances),
    )?;
    d.set_item(
        intern!(py, "landing_distances"),
        PyArray1::from_slice(py, &c.landing_distances),
    )?;
    d.set_item(
        intern!(py, "grip_centres"),
        convert::points_to_array(py, &c.grip_centres),
    )?;
    d.set_item(intern!(py, "rotation_per_lap"), c.rotation_per_lap)?;
    d.set_item(intern!(py, "slack"), c.slack.value)?;
    d.set_item(intern!(py, "min_margin"), c.slack.min_margin)?;
    let margins: Vec<f64> = c
        .slack
        .steps
        .iter()
        .flat_map(|s| {
            [
                s.fixed_lower,
                s.fixed_upper,
                s.tracker_lower,
                s.tracker_upper,
            ]
        })
        .collect();
    let m = c.slack.steps.len();
    let margins = Array2::from_shape_vec((m, 4), margins)
        .unwrap_or_else(|_| Array2::zeros((0, 4)))
        .into_pyarray(py);
    d.set_item(intern!(py, "margins"), margins)?;
    let schedule = PyList::empty(py);
    for s in &c.schedule {
        let step = PyDict::new(py);
        step.set_item(intern!(py, "step"), s.step)?;
        step.set_item(
            intern!(py, "fixed"),
            (contact(&s.fixed[0]), contact(&s.fixed[1])),
        )?;
        step.set_item(intern!(py, "tracker"), contact(&s.tracker))?;
        step.set_item(intern!(py, "place"), contact(&s.place))?;
        step.set_item(intern!(py, "release"), s.release)?;
        schedule.append(step)?;
    }
    d.set_item(intern!(py, "schedule"), schedule)?;
    d.set_item(intern!(py, "fingers"), c.fingers)?;
    d.set_item(
        intern!(py, "lap_map"),
        match c.lap {
            LapMap::Reflection => "reflection",
            LapMap::Identity => "identity",
        },
    )?;
    d.set_item(intern!(py, "free_range"), c.free_range)?;
    Ok(d)
}

fn stats_dict<'py>(py: Python<'py>, s: &SearchStats) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(intern!(py, "n_pairs"), s.n_pairs)?;
    d.set_item(intern!(py, "n_nodes"), s.n_nodes)?;
    d.set_item(intern!(py, "n_arcs"), s.n_arcs)?;
    d.set_item(intern!(py, "n_cyclic_nodes"), s.n_cyclic_nodes)?;
    d.set_item(intern!(py, "n_residual_nodes"), s.n_residual_nodes)?;
    d.set_item(intern!(py, "expansions"), s.expansions)?;
    d.set_item(intern!(py, "exact_fallbacks"), s.exact_fallbacks)?;
    d.set_item(intern!(py, "exact_work"), s.exact_work)?;
    d.set_item(intern!(py, "exact_undecided"), s.exact_undecided)?;
    d.set_item(intern!(py, "fixed_point_updates"), s.fixed_point_updates)?;
    d.set_item(
        intern!(py, "fixed_point_converged"),
        s.fixed_point_converged,
    )?;
    d.set_item(intern!(py, "walks_closed"), s.walks_closed)?;
    d.set_item(intern!(py, "compat_exact"), s.compat_exact)?;
    Ok(d)
}

/// The cycle search: `{"cycles": [dict], "proof": str | None, "budget_exhausted": bool,
/// "budget": int, "exact_incomplete": bool, "complete": bool, "stats": dict}`.
#[pyfunction]
#[pyo3(signature = (polygon, max_length = 9, budget = None))]
fn search_cycles<'py>(
    py: Python<'py>,
    polygon: PyRef<'py, PyPolygon>,
    max_length: usize,
    budget: Option<u64>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let p = polygon.inner.clone();
        let opts = SearchOptions {
            max_length,
            budget,
            ..SearchOptions::default()
        };
        let s = core(py.detach(|| core_search(&p, &opts)))?;
        let d = PyDict::new(py);
        let cycles = PyList::empty(py);
        for c in &s.cycles {
            cycles.append(cycle_dict(py, c)?)?;
        }
        d.set_item(intern!(py, "cycles"), cycles)?;
        let proof = match s.proof {
            Proof::None => None,
            Proof::NoStrictPairs => Some("no_strict_pairs"),
            Proof::AcyclicStepGraph => Some("acyclic_step_graph"),
            Proof::EmptyFixedPoint => Some("empty_fixed_point"),
        };
        d.set_item(intern!(py, "proof"), proof)?;
        d.set_item(intern!(py, "budget_exhausted"), s.budget_exhausted)?;
        d.set_item(intern!(py, "budget"), s.budget)?;
        d.set_item(intern!(py, "exact_incomplete"), s.exact_incomplete)?;
        d.set_item(intern!(py, "complete"), s.complete())?;
        d.set_item(intern!(py, "stats"), stats_dict(py, &s.stats)?)?;
        Ok(d)
    })
}

/// The verdict: `{"verdict", "reason", "reason_text", "cycle" (dict | None), "n_pairs",
/// "n_nodes", "n_arcs", "cost" (dict)}`.
#[pyfunction]
#[pyo3(signature = (polygon, max_length = 9, budget = None))]
fn analyze<'py>(
    py: Python<'py>,
    polygon: PyRef<'py, PyPolygon>,
    max_length: usize,
    budget: Option<u64>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let p = polygon.inner.clone();
        let opts = AnalysisOptions { max_length, budget };
        let a = core(py.detach(|| core_analyze(&p, &opts)))?;
        let d = PyDict::new(py);
        d.set_item(intern!(py, "verdict"), a.verdict.as_str())?;
        d.set_item(intern!(py, "reason"), a.reason.code())?;
        d.set_item(intern!(py, "reason_text"), a.reason.sentence())?;
        match &a.cycle {
            Some(c) => d.set_item(intern!(py, "cycle"), cycle_dict(py, c)?)?,
            None => d.set_item(intern!(py, "cycle"), py.None())?,
        }
        d.set_item(intern!(py, "n_pairs"), a.n_pairs)?;
        d.set_item(intern!(py, "n_nodes"), a.n_nodes)?;
        d.set_item(intern!(py, "n_arcs"), a.n_arcs)?;
        d.set_item(intern!(py, "cost"), stats_dict(py, &a.cost)?)?;
        Ok(d)
    })
}

/// The step graph as columns: nodes `i`, `j`, `sense` (+1 ccw / -1 cw), `apex` (k, 2),
/// `theta`, `rho_interval` (k, 2), `rho_lower_open`; arcs `arc_from`, `arc_to` (node
/// indices), `arc_tracker`, `arc_landing_range` (a, 2).
#[pyfunction]
fn step_graph_columns<'py>(
    py: Python<'py>,
    polygon: PyRef<'py, PyPolygon>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let p = polygon.inner.clone();
        let g = core(py.detach(|| core_step_graph(&p)))?;
        let d = PyDict::new(py);
        let ni: Vec<i64> = g.nodes.iter().map(|n| n.edges.0 as i64).collect();
        let nj: Vec<i64> = g.nodes.iter().map(|n| n.edges.1 as i64).collect();
        let sense: Vec<i8> = g
            .nodes
            .iter()
            .map(|n| if n.direction.sign() > 0.0 { 1 } else { -1 })
            .collect();
        d.set_item(intern!(py, "i"), PyArray1::from_vec(py, ni))?;
        d.set_item(intern!(py, "j"), PyArray1::from_vec(py, nj))?;
        d.set_item(intern!(py, "sense"), PyArray1::from_vec(py, sense))?;
        let apex: Vec<[f64; 2]> = g.nodes.iter().map(|n| [n.apex.x, n.apex.y]).collect();
        let theta: Vec<f64> = g.nodes.iter().map(|n| n.theta).collect();
        let rho: Vec<[f64; 2]> = g
            .nodes
            .iter()
            .map(|n| [n.rho_interval.0, n.rho_interval.1])
            .collect();
        d.set_item(intern!(py, "apex"), convert::pairs_to_array(py, &apex))?;
        d.set_item(intern!(py, "theta"), PyArray1::from_vec(py, theta))?;
        d.set_item(
            intern!(py, "rho_interval"),
            convert::pairs_to_array(py, &rho),
        )?;
        d.set_item(
            intern!(py, "rho_lower_open"),
            PyArray1::from_vec(py, g.nodes.iter().map(|n| n.rho_lower_open).collect()),
        )?;
        let from: Vec<i64> = g.arcs.iter().map(|a| a.from as i64).collect();
        let to: Vec<i64> = g.arcs.iter().map(|a| a.to as i64).collect();
        let tracker: Vec<i64> = g.arcs.iter().map(|a| a.tracker as i64).collect();
        d.set_item(intern!(py, "arc_from"), PyArray1::from_vec(py, from))?;
        d.set_item(intern!(py, "arc_to"), PyArray1::from_vec(py, to))?;
        d.set_item(intern!(py, "arc_tracker"), PyArray1::from_vec(py, tracker))?;
        let landing: Vec<[f64; 2]> = g
            .arcs
            .iter()
            .map(|a| [a.landing_range.0, a.landing_range.1])
            .collect();
        d.set_item(
            intern!(py, "arc_landing_range"),
            convert::pairs_to_array(py, &landing),
        )?;
        Ok(d)
    })
}

/// Registers the cycle functions in the extension module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(search_cycles, m)?)?;
    m.add_function(wrap_pyfunction!(analyze, m)?)?;
    m.add_function(wrap_pyfunction!(step_graph_columns, m)?)?;
    Ok(())
}
