//! Step graphs, robust cycles and the verdict (SPEC 6) for `fingertrack.analysis`.
//!
//! Certificates go out as dicts of numpy arrays (a few per polygon); the step graph as numpy
//! columns. Every decision is the core's; the GIL is released while it works.

use std::sync::Arc;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyInt, PyList, PyString, PyType};

use fingertrack_core::analysis::{
    analyze as core_analyze, Analysis as CoreAnalysis, AnalysisOptions, Reason, Verdict,
};
use fingertrack_core::cycle::{
    search_cycles as core_search, step_graph as core_step_graph, Contact, LapMap, Proof,
    RobustCycle, SearchOptions, SearchStats,
};
use fingertrack_core::geometry::Point;
use fingertrack_core::Polygon;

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
    d.set_item(intern!(py, "compat_checked"), s.compat_checked)?;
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

/// Polygons with more vertices than this are analysed with the GIL released (for fewer,
/// releasing and re-acquiring it would cost about as much as the analysis).
const DETACH_VERTICES: usize = 16;

static POLYGON_CLASS: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static CHECK_SEARCH: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static ROBUST_CYCLE: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static STEP_GRAPH: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static PAIRING_GRAPH: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// `max_length` and `budget` as the core takes them: plain ints in range directly, anything
/// else through `fingertrack.analysis._check_search` (its typed errors name the bad value).
fn search_options(
    max_length: &Bound<'_, PyAny>,
    budget: &Bound<'_, PyAny>,
) -> PyResult<(usize, Option<u64>)> {
    let plain = |x: &Bound<'_, PyAny>| x.downcast_exact::<PyInt>().is_ok();
    if plain(max_length) && (budget.is_none() || plain(budget)) {
        if let Ok(m) = max_length.extract::<usize>() {
            let b = if budget.is_none() {
                Some(None)
            } else {
                budget.extract::<u64>().ok().map(Some)
            };
            if let (1..=64, Some(b)) = (m, b) {
                return Ok((m, b));
            }
        }
    }
    let check = CHECK_SEARCH.import(max_length.py(), "fingertrack.analysis", "_check_search")?;
    check.call1((max_length, budget))?.extract()
}

/// The core polygon of `polygon`, validated as `fingertrack.Polygon(polygon)` validates it
/// (not again for a polygon), and `polygon` itself when it is a `fingertrack.Polygon`. For
/// anything else the `fingertrack.Polygon` object is built only when asked for
/// ([`PyAnalysis::polygon`]).
fn core_polygon(polygon: &Bound<'_, PyAny>) -> PyResult<(Arc<Polygon>, Option<Py<PyAny>>)> {
    match polygon.downcast::<PyPolygon>() {
        Ok(p) => {
            let cls = POLYGON_CLASS.import(polygon.py(), "fingertrack.geometry", "Polygon")?;
            let given = p.is_instance(cls)?.then(|| polygon.clone().unbind());
            Ok((p.get().inner.clone(), given))
        }
        Err(_) => Ok((
            PyPolygon::validate(polygon.py(), polygon, false)?.inner,
            None,
        )),
    }
}

/// The verdict of `fingertrack.analyze` with its certificate or proof (SPEC 6 "Verdict").
///
/// The fields are read from the core's answer when accessed; the certificate, the cost dict
/// and the graphs are built on first access (then the same objects are returned), so that
/// :func:`analyze` costs little more than the core's work.
///
/// Attributes
/// ----------
/// verdict : {"rotatable", "not_rotatable", "unknown"}
///     ``"rotatable"`` only with a certificate (:attr:`cycle`), ``"not_rotatable"`` only
///     with a proof, ``"unknown"`` otherwise.
/// reason : str
///     A code of :data:`REASONS`.
/// reason_text : str
///     One sentence explaining the reason.
/// cycle : RobustCycle or None
///     The certificate when rotatable.
/// n_pairs, n_nodes, n_arcs : int
///     Strict pairs, step graph nodes (ordered strict pairs) and arcs.
/// cost : dict
///     What the decision really cost (expansions, exact fallbacks, fixed-point updates...).
/// polygon : Polygon
///     The part analysed.
/// max_length : int
///     The length bound of the search.
/// graph : networkx.Graph
///     The strict pairing graph (:func:`fingertrack.pairing_graph`), built on first access.
/// step_graph : networkx.DiGraph
///     The step graph (:func:`fingertrack.step_graph`), built on first access.
#[pyclass(name = "Analysis", module = "fingertrack.analysis", frozen)]
pub struct PyAnalysis {
    inner: Arc<Polygon>,
    polygon: PyOnceLock<Py<PyAny>>,
    max_length: usize,
    result: CoreAnalysis,
    reason_text: PyOnceLock<Py<PyString>>,
    cycle: PyOnceLock<Py<PyAny>>,
    cost: PyOnceLock<Py<PyDict>>,
    graph: PyOnceLock<Py<PyAny>>,
    step_graph: PyOnceLock<Py<PyAny>>,
    /// The number of step-graph arcs when the search did not build the step graph.
    n_arcs: std::sync::OnceLock<usize>,
}

#[pymethods]
impl PyAnalysis {
    /// ``"rotatable"``, ``"not_rotatable"`` or ``"unknown"``.
    #[getter]
    fn verdict<'py>(&self, py: Python<'py>) -> &Bound<'py, PyString> {
        match self.result.verdict {
            Verdict::Rotatable => intern!(py, "rotatable"),
            Verdict::NotRotatable => intern!(py, "not_rotatable"),
            Verdict::Unknown => intern!(py, "unknown"),
        }
    }

    /// A code of :data:`REASONS`.
    #[getter]
    fn reason<'py>(&self, py: Python<'py>) -> &Bound<'py, PyString> {
        match self.result.reason {
            Reason::CycleFound => intern!(py, "cycle_found"),
            Reason::NoStrictPairs => intern!(py, "no_strict_pairs"),
            Reason::AcyclicStepGraph => intern!(py, "acyclic_step_graph"),
            Reason::EmptyFixedPoint => intern!(py, "empty_fixed_point"),
            Reason::SearchBound { .. } => intern!(py, "search_bound"),
            Reason::BudgetExhausted { .. } => intern!(py, "budget_exhausted"),
            Reason::ExactBudgetExhausted => intern!(py, "exact_budget_exhausted"),
        }
    }

    /// One sentence explaining :attr:`reason`.
    #[getter]
    fn reason_text<'py>(&self, py: Python<'py>) -> Bound<'py, PyString> {
        self.reason_text
            .get_or_init(py, || {
                PyString::new(py, &self.result.reason.sentence()).unbind()
            })
            .bind(py)
            .clone()
    }

    /// Number of strict pairs.
    #[getter]
    fn n_pairs(&self) -> usize {
        self.result.n_pairs
    }

    /// Step graph nodes (ordered strict pairs).
    #[getter]
    fn n_nodes(&self) -> usize {
        self.result.n_nodes
    }

    /// Step graph arcs (compatible same-sense continuations, as in :attr:`step_graph`).
    /// When the same-sense continuations alone form no closed walk, the search proves
    /// ``acyclic_step_graph`` without testing compatibility (``cost["compat_checked"]`` is
    /// False and ``cost["n_arcs"]`` counts the continuations); the arcs are then counted here
    /// on first access.
    #[getter]
    fn n_arcs(&self, py: Python<'_>) -> PyResult<usize> {
        if self.result.cost.compat_checked || self.result.n_nodes == 0 {
            return Ok(self.result.n_arcs);
        }
        if let Some(&k) = self.n_arcs.get() {
            return Ok(k);
        }
        let count = || core_step_graph(&self.inner).map(|g| g.arcs.len());
        let k = if self.inner.n() > DETACH_VERTICES {
            core(py.detach(count))?
        } else {
            core(count())?
        };
        Ok(*self.n_arcs.get_or_init(|| k))
    }

    /// The part analysed: the :class:`Polygon` given, or the one built from the input (on
    /// first access; it shares the validated core polygon).
    #[getter]
    fn polygon<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let p = self
                .polygon
                .get_or_try_init(py, || -> PyResult<Py<PyAny>> {
                    let cls = POLYGON_CLASS.import(py, "fingertrack.geometry", "Polygon")?;
                    let core = Bound::new(py, PyPolygon::from_core(self.inner.clone()))?;
                    Ok(cls.call1((core,))?.unbind())
                })?;
            Ok(p.bind(py).clone())
        })
    }

    /// The length bound of the search.
    #[getter]
    fn max_length(&self) -> usize {
        self.max_length
    }

    /// The certificate (a :class:`RobustCycle`) when rotatable, else None; built on first
    /// access.
    #[getter]
    fn cycle<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let c = self.cycle.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
                match &self.result.cycle {
                    None => Ok(py.None()),
                    Some(c) => {
                        let cls = ROBUST_CYCLE.import(py, "fingertrack.analysis", "RobustCycle")?;
                        let d = cycle_dict(py, c)?;
                        Ok(cls.call_method1(intern!(py, "_from_core"), (d,))?.unbind())
                    }
                }
            })?;
            Ok(c.bind(py).clone())
        })
    }

    /// What the decision really cost (a new dict on first access, then the same one).
    #[getter]
    fn cost<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let d = self
                .cost
                .get_or_try_init(py, || stats_dict(py, &self.result.cost).map(Bound::unbind))?;
            Ok(d.bind(py).clone())
        })
    }

    /// The strict pairing graph (:func:`fingertrack.pairing_graph`), built on first access
    /// (so that analysing a huge polygon creates no per-edge Python objects).
    #[getter]
    fn graph<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let g = self.graph.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
                let f = PAIRING_GRAPH.import(py, "fingertrack.graph", "pairing_graph")?;
                Ok(f.call1((self.polygon(py)?,))?.unbind())
            })?;
            Ok(g.bind(py).clone())
        })
    }

    /// The step graph (:func:`step_graph`), built on first access.
    #[getter]
    fn step_graph<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let g = self
                .step_graph
                .get_or_try_init(py, || -> PyResult<Py<PyAny>> {
                    let f = STEP_GRAPH.import(py, "fingertrack.analysis", "step_graph")?;
                    Ok(f.call1((self.polygon(py)?,))?.unbind())
                })?;
            Ok(g.bind(py).clone())
        })
    }

    /// The pairing graph if it was built, else None (lets the tests see the laziness).
    #[getter]
    fn _graph<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyAny>> {
        self.graph.get(py).map(|g| g.bind(py).clone())
    }

    /// The step graph if it was built, else None (lets the tests see the laziness).
    #[getter]
    fn _step_graph<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyAny>> {
        self.step_graph.get(py).map(|g| g.bind(py).clone())
    }

    /// The analysis as a JSON-friendly dict (without the graphs).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let d = PyDict::new(py);
            d.set_item(intern!(py, "verdict"), self.verdict(py))?;
            d.set_item(intern!(py, "reason"), self.reason(py))?;
            d.set_item(intern!(py, "reason_text"), self.reason_text(py))?;
            let cycle = self.cycle(py)?;
            if cycle.is_none() {
                d.set_item(intern!(py, "cycle"), py.None())?;
            } else {
                d.set_item(
                    intern!(py, "cycle"),
                    cycle.call_method0(intern!(py, "to_dict"))?,
                )?;
            }
            d.set_item(intern!(py, "n_pairs"), self.result.n_pairs)?;
            d.set_item(intern!(py, "n_nodes"), self.result.n_nodes)?;
            d.set_item(intern!(py, "n_arcs"), self.n_arcs(py)?)?;
            d.set_item(intern!(py, "max_length"), self.max_length)?;
            d.set_item(intern!(py, "cost"), self.cost(py)?.copy()?)?;
            Ok(d)
        })
    }

    /// The analysis itself (its fields are immutable).
    fn __copy__<'py>(slf: &Bound<'py, Self>) -> Bound<'py, Self> {
        slf.clone()
    }

    /// The analysis itself (its fields are immutable).
    fn __deepcopy__<'py>(slf: &Bound<'py, Self>, _memo: &Bound<'py, PyAny>) -> Bound<'py, Self> {
        slf.clone()
    }

    fn __repr__(&self) -> String {
        let cycle = match &self.result.cycle {
            None => String::new(),
            Some(c) => format!(", cycle={:?}", c.edges),
        };
        format!(
            "<Analysis {} ({}){cycle}>",
            self.result.verdict.as_str(),
            self.result.reason.code()
        )
    }
}

/// An optional argument that keeps whatever the caller passed (None included), so that it
/// can be checked as the Python layer checks it.
pub enum Arg<'py> {
    /// Not passed: the default.
    Default,
    /// Passed (possibly None).
    Given(Bound<'py, PyAny>),
}

impl<'py> FromPyObject<'py> for Arg<'py> {
    fn extract_bound(ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        Ok(Arg::Given(ob.clone()))
    }
}

/// A once-cell holding `value` if there is one.
fn known<T>(py: Python<'_>, value: Option<T>) -> PyOnceLock<T> {
    let cell = PyOnceLock::new();
    if let Some(v) = value {
        let _ = cell.set(py, v);
    }
    cell
}

/// `fingertrack.analyze`: the verdict (SPEC 6) as an :class:`Analysis`. `polygon` is a
/// `fingertrack.Polygon` (used as it is) or anything `Polygon` accepts; `max_length` and
/// `budget` are checked as `fingertrack.analysis._check_search` does (before the polygon).
#[pyfunction]
#[pyo3(
    signature = (polygon, max_length = Arg::Default, budget = Arg::Default),
    text_signature = "(polygon, max_length=9, budget=None)"
)]
fn analyze<'py>(
    py: Python<'py>,
    polygon: &Bound<'py, PyAny>,
    max_length: Arg<'py>,
    budget: Arg<'py>,
) -> PyResult<Bound<'py, PyAnalysis>> {
    guard(|| {
        let (max_length, budget) = match (max_length, budget) {
            (Arg::Default, Arg::Default) => (9, None),
            (m, b) => {
                let m = match m {
                    Arg::Default => 9usize.into_pyobject(py)?.into_any(),
                    Arg::Given(m) => m,
                };
                let b = match b {
                    Arg::Default => py.None().into_bound(py),
                    Arg::Given(b) => b,
                };
                search_options(&m, &b)?
            }
        };
        let (inner, given) = core_polygon(polygon)?;
        let opts = AnalysisOptions { max_length, budget };
        let result = if inner.n() > DETACH_VERTICES {
            core(py.detach(|| core_analyze(&inner, &opts)))?
        } else {
            core(core_analyze(&inner, &opts))?
        };
        Bound::new(
            py,
            PyAnalysis {
                inner,
                polygon: known(py, given),
                max_length,
                result,
                reason_text: PyOnceLock::new(),
                cycle: PyOnceLock::new(),
                cost: PyOnceLock::new(),
                graph: PyOnceLock::new(),
                step_graph: PyOnceLock::new(),
                n_arcs: std::sync::OnceLock::new(),
            },
        )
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
    m.add_class::<PyAnalysis>()?;
    m.add_function(wrap_pyfunction!(step_graph_columns, m)?)?;
    Ok(())
}
