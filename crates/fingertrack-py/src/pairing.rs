//! Pairing graphs (SPEC 5) as numpy columns: one row per pair, no per-pair Python object.
//! `fingertrack.graph` turns them into a `networkx.Graph` when asked.

use numpy::PyArray1;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use fingertrack_core::pairing::{
    pairing_graph as core_pairing_graph, Method, PairingOptions, Rule,
};

use fingertrack_core::analysis::{rescaled, scale_pow2};

use crate::convert;
use crate::errors::{core, guard, invalid_input};
use crate::polygon::PyPolygon;

fn rule_of(name: &str) -> PyResult<Rule> {
    match name {
        "strict" => Ok(Rule::Strict),
        "literal" => Ok(Rule::Literal),
        other => Err(invalid_input(format!(
            "rule must be \"strict\" or \"literal\", got {other:?}"
        ))),
    }
}

fn method_of(name: &str) -> PyResult<Method> {
    match name {
        "auto" => Ok(Method::Auto),
        "binary_search" => Ok(Method::BinarySearch),
        "all_pairs" => Ok(Method::AllPairs),
        other => Err(invalid_input(format!(
            "method must be \"auto\", \"binary_search\" or \"all_pairs\", got {other:?}"
        ))),
    }
}

fn or_nan(v: Option<(f64, f64)>) -> [f64; 2] {
    v.map_or([f64::NAN; 2], |(a, b)| [a, b])
}

/// The pairing graph as a dict of numpy columns (`k` pairs): `i`, `j` (int64, `i < j`),
/// `adjacent`, `parallel`, `strict` (bool), `apex` (k, 2), `theta` (k,), `range_i`,
/// `range_j`, `rho_interval`, `length_interval` (k, 2); NaN where the value is None.
#[pyfunction]
#[pyo3(signature = (polygon, rule = "strict", method = "auto", restricted = false, min_theta = 0.0))]
pub fn pairing_columns<'py>(
    py: Python<'py>,
    polygon: PyRef<'py, PyPolygon>,
    rule: &str,
    method: &str,
    restricted: bool,
    min_theta: f64,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let opts = PairingOptions {
            rule: rule_of(rule)?,
            method: method_of(method)?,
            restricted,
            min_theta,
        };
        let p = polygon.inner.clone();
        // far from scale 1 the f64 metrics under- or overflow: compute on the exactly
        // rescaled copy (the same pairs) and scale the lengths back
        let (pairs, back) = core(py.detach(|| match rescaled(&p) {
            Some((q, k)) => core_pairing_graph(&q, &opts).map(|v| (v, Some(-k))),
            None => core_pairing_graph(&p, &opts).map(|v| (v, None)),
        }))?;
        let f = |x: f64| back.map_or(x, |k| scale_pow2(x, k));
        let f2 = |v: Option<(f64, f64)>| v.map(|(a, b)| (f(a), f(b)));
        let k = pairs.len();
        let mut i = Vec::with_capacity(k);
        let mut j = Vec::with_capacity(k);
        let mut adjacent = Vec::with_capacity(k);
        let mut parallel = Vec::with_capacity(k);
        let mut strict = Vec::with_capacity(k);
        let mut apex = Vec::with_capacity(k);
        let mut theta = Vec::with_capacity(k);
        let mut range_i = Vec::with_capacity(k);
        let mut range_j = Vec::with_capacity(k);
        let mut rho = Vec::with_capacity(k);
        let mut length = Vec::with_capacity(k);
        for q in pairs {
            i.push(q.i as i64);
            j.push(q.j as i64);
            adjacent.push(q.adjacent);
            parallel.push(q.parallel);
            strict.push(q.strict);
            apex.push(q.apex.map_or([f64::NAN; 2], |a| [f(a.x), f(a.y)]));
            theta.push(q.theta.unwrap_or(f64::NAN));
            range_i.push(or_nan(f2(q.range_i)));
            range_j.push(or_nan(f2(q.range_j)));
            rho.push(or_nan(f2(q.rho_interval)));
            length.push(or_nan(f2(q.length_interval)));
        }
        let d = PyDict::new(py);
        d.set_item(intern!(py, "i"), PyArray1::from_vec(py, i))?;
        d.set_item(intern!(py, "j"), PyArray1::from_vec(py, j))?;
        d.set_item(intern!(py, "adjacent"), PyArray1::from_vec(py, adjacent))?;
        d.set_item(intern!(py, "parallel"), PyArray1::from_vec(py, parallel))?;
        d.set_item(intern!(py, "strict"), PyArray1::from_vec(py, strict))?;
        d.set_item(intern!(py, "apex"), convert::pairs_to_array(py, &apex))?;
        d.set_item(intern!(py, "theta"), PyArray1::from_vec(py, theta))?;
        d.set_item(
            intern!(py, "range_i"),
            convert::pairs_to_array(py, &range_i),
        )?;
        d.set_item(
            intern!(py, "range_j"),
            convert::pairs_to_array(py, &range_j),
        )?;
        d.set_item(
            intern!(py, "rho_interval"),
            convert::pairs_to_array(py, &rho),
        )?;
        d.set_item(
            intern!(py, "length_interval"),
            convert::pairs_to_array(py, &length),
        )?;
        Ok(d)
    })
}

/// Registers the pairing functions in the extension module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(pairing_columns, m)?)?;
    Ok(())
}
