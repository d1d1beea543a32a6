//! `analyze_batch` (SPEC 9): many rings in flat numpy arrays, analysed in parallel (rayon),
//! one row per ring; a bad ring (or even a panic) gives an error row, never a failed batch.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

use numpy::PyArray1;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use fingertrack_core::analysis::{analyze, AnalysisOptions};
use fingertrack_core::Polygon;

use crate::convert;
use crate::errors::{guard, invalid_input};

/// The batch error code of `fingertrack.errors.InternalError` (after the core's codes).
const INTERNAL_ERROR_CODE: u8 = 10;

/// Largest number of worker threads (as `fingertrack.analysis.MAX_WORKERS`).
const MAX_WORKERS: i64 = 4096;

/// One analysed ring.
struct Row {
    n: i64,
    convex: bool,
    seconds: f64,
    verdict: u8,
    cycle: Vec<usize>,
    rotation_per_lap: f64,
    slack: f64,
    n_pairs: i64,
    error: Option<(u8, &'static str, String)>,
}

fn error_row(code: u8, class: &'static str, message: String) -> Row {
    Row {
        n: -1,
        convex: false,
        seconds: 0.0,
        verdict: 255,
        cycle: Vec::new(),
        rotation_per_lap: f64::NAN,
        slack: f64::NAN,
        n_pairs: -1,
        error: Some((code, class, message)),
    }
}

/// Rings per work item at most: each item fills its own columns (cache-friendly, no
/// per-ring row objects to gather afterwards), concatenated in order at the end.
const RINGS_PER_CHUNK: usize = 4096;

/// Vertices per work item at most (so that a batch of large rings still spreads over the
/// workers); a ring counts as [`RING_COST`] vertices more than it has.
const VERTICES_PER_CHUNK: usize = 1 << 15;

/// The fixed cost of a ring, in vertices, when rings are grouped into work items.
const RING_COST: usize = 8;

/// Ring indices where the work items start, and `rings` at the end: at most
/// [`RINGS_PER_CHUNK`] rings and about [`VERTICES_PER_CHUNK`] vertices each (one ring at least).
fn chunk_bounds(off: &[usize]) -> Vec<usize> {
    let rings = off.len() - 1;
    let mut bounds = vec![0];
    let (mut count, mut work) = (0usize, 0usize);
    for r in 0..rings {
        count += 1;
        work += off[r + 1] - off[r] + RING_COST;
        if count == RINGS_PER_CHUNK || work >= VERTICES_PER_CHUNK {
            bounds.push(r + 1);
            (count, work) = (0, 0);
        }
    }
    if count > 0 {
        bounds.push(rings);
    }
    bounds
}

/// The result columns of a run of consecutive rings (`cycle_offsets` relative to the run).
struct Columns {
    n: Vec<i64>,
    convex: Vec<bool>,
    seconds: Vec<f64>,
    verdict: Vec<u8>,
    cycle_offsets: Vec<i64>,
    cycle_edges: Vec<i64>,
    rotation: Vec<f64>,
    slack: Vec<f64>,
    n_pairs: Vec<i64>,
    code: Vec<u8>,
    /// `(ring index, class name, message)` of the rings that failed.
    errors: Vec<(usize, &'static str, String)>,
}

impl Columns {
    fn with_capacity(k: usize) -> Columns {
        let mut cycle_offsets = Vec::with_capacity(k + 1);
        cycle_offsets.push(0);
        Columns {
            n: Vec::with_capacity(k),
            convex: Vec::with_capacity(k),
            seconds: Vec::with_capacity(k),
            verdict: Vec::with_capacity(k),
            cycle_offsets,
            cycle_edges: Vec::new(),
            rotation: Vec::with_capacity(k),
            slack: Vec::with_capacity(k),
            n_pairs: Vec::with_capacity(k),
            code: Vec::with_capacity(k),
            errors: Vec::new(),
        }
    }

    /// Appends ring `r`'s row.
    fn push(&mut self, r: usize, row: Row) {
        self.n.push(row.n);
        self.convex.push(row.convex);
        self.seconds.push(row.seconds);
        self.verdict.push(row.verdict);
        self.cycle_edges.extend(row.cycle.iter().map(|&e| e as i64));
        self.cycle_offsets.push(self.cycle_edges.len() as i64);
        self.rotation.push(row.rotation_per_lap);
        self.slack.push(row.slack);
        self.n_pairs.push(row.n_pairs);
        self.code.push(row.error.as_ref().map_or(0, |e| e.0));
        if let Some((_, class, msg)) = row.error {
            self.errors.push((r, class, msg));
        }
    }

    /// The columns of consecutive runs, in order.
    fn concat(mut parts: Vec<Columns>, rings: usize) -> Columns {
        if parts.len() == 1 {
            return parts.pop().unwrap_or_else(|| Columns::with_capacity(0));
        }
        let mut all = Columns::with_capacity(rings);
        for part in parts {
            let base = *all.cycle_offsets.last().unwrap_or(&0);
            all.n.extend(part.n);
            all.convex.extend(part.convex);
            all.seconds.extend(part.seconds);
            all.verdict.extend(part.verdict);
            all.cycle_offsets
                .extend(part.cycle_offsets[1..].iter().map(|&o| base + o));
            all.cycle_edges.extend(part.cycle_edges);
            all.rotation.extend(part.rotation);
            all.slack.extend(part.slack);
            all.n_pairs.extend(part.n_pairs);
            all.code.extend(part.code);
            all.errors.extend(part.errors);
        }
        all
    }
}

/// Analyses one ring and times it with one clock reading: `last` is the reading at the end
/// of the previous ring of the same worker (or at the worker's start), and becomes this
/// ring's end.
fn analyse_ring(ring: &[[f64; 2]], opts: &AnalysisOptions, last: &mut Instant) -> Row {
    let mut row = analyse_ring_untimed(ring, opts);
    let now = Instant::now();
    row.seconds = now.duration_since(*last).as_secs_f64();
    *last = now;
    row
}

fn analyse_ring_untimed(ring: &[[f64; 2]], opts: &AnalysisOptions) -> Row {
    let run = || -> fingertrack_core::Result<Row> {
        let p = Polygon::new(ring)?;
        let a = analyze(&p, opts)?;
        let (cycle, rotation, slack) = match &a.cycle {
            Some(c) => (c.edges.clone(), c.rotation_per_lap, c.slack.value),
            None => (Vec::new(), f64::NAN, f64::NAN),
        };
        Ok(Row {
            n: p.n() as i64,
            convex: p.is_convex(),
            seconds: 0.0,
            verdict: a.verdict.code(),
            cycle,
            rotation_per_lap: rotation,
            slack,
            n_pairs: a.n_pairs as i64,
            error: None,
        })
    };
    match catch_unwind(AssertUnwindSafe(run)) {
        Ok(Ok(row)) => row,
        Ok(Err(e)) => error_row(e.code(), e.class_name(), e.to_string()),
        Err(_) => error_row(
            INTERNAL_ERROR_CODE,
            "InternalError",
            "internal error in fingertrack (this is a bug; please report it together with the \
             ring that triggered it): Rust panic"
                .to_string(),
        ),
    }
}

/// Analyses rings `coords[offsets[r]:offsets[r+1]]`; returns numpy columns (see
/// `fingertrack.BatchResult`).
#[pyfunction]
#[pyo3(signature = (coords, offsets, max_length = 9, budget = None, workers = None))]
fn analyze_batch<'py>(
    py: Python<'py>,
    coords: &Bound<'py, PyAny>,
    offsets: &Bound<'py, PyAny>,
    max_length: usize,
    budget: Option<u64>,
    workers: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let rows = convert::coord_rows(coords, "coords")?;
        let xy = rows.as_rows();
        let off = convert::indices(offsets, "offsets")?;
        if off.is_empty() {
            return Err(invalid_input(
                "offsets must have at least one entry (M + 1 entries for M rings)",
            ));
        }
        if let Some(k) = (1..off.len()).find(|&k| off[k] < off[k - 1]) {
            return Err(invalid_input(format!(
                "offsets must be non-decreasing, but offsets[{k}] = {} < offsets[{}] = {}",
                off[k],
                k - 1,
                off[k - 1]
            )));
        }
        if off[off.len() - 1] > xy.len() {
            return Err(invalid_input(format!(
                "offsets[-1] = {} exceeds the {} coordinate rows",
                off[off.len() - 1],
                xy.len()
            )));
        }
        if max_length > 64 {
            return Err(invalid_input(format!(
                "max_length must be at most 64, got {max_length}"
            )));
        }
        let workers = match workers {
            Some(w) if w < 1 => {
                return Err(invalid_input(format!(
                    "workers must be at least 1, got {w}"
                )))
            }
            Some(w) if w > MAX_WORKERS => {
                return Err(invalid_input(format!(
                    "workers must be at most {MAX_WORKERS}, got {w}"
                )))
            }
            w => w.map(|w| w as usize),
        };
        let opts = AnalysisOptions { max_length, budget };
        let rings = off.len() - 1;
        let bounds = chunk_bounds(&off);
        let fill = |cols: &mut Columns, rings: std::ops::Range<usize>| {
            let mut last = Instant::now();
            for r in rings {
                cols.push(r, analyse_ring(&xy[off[r]..off[r + 1]], &opts, &mut last));
            }
        };
        let chunk = |c: usize| -> Columns {
            let range = bounds[c]..bounds[c + 1];
            let mut cols = Columns::with_capacity(range.len());
            fill(&mut cols, range);
            cols
        };
        let chunks = bounds.len() - 1;
        let parts: Vec<Columns> = py.detach(|| -> PyResult<Vec<Columns>> {
            match workers {
                // one worker: straight into the final columns (no parts to concatenate)
                Some(1) => {
                    let mut cols = Columns::with_capacity(rings);
                    fill(&mut cols, 0..rings);
                    Ok(vec![cols])
                }
                Some(w) => {
                    let pool = rayon::ThreadPoolBuilder::new()
                        .num_threads(w)
                        .build()
                        .map_err(|e| invalid_input(format!("cannot start {w} workers: {e}")))?;
                    Ok(pool.install(|| (0..chunks).into_par_iter().map(chunk).collect()))
                }
                None => Ok((0..chunks).into_par_iter().map(chunk).collect()),
            }
        })?;
        let Columns {
            n,
            convex,
            seconds,
            verdict,
            cycle_offsets,
            cycle_edges,
            rotation,
            slack,
            n_pairs,
            code,
            errors,
        } = Columns::concat(parts, rings);
        let d = PyDict::new(py);
        d.set_item(intern!(py, "n"), PyArray1::from_vec(py, n))?;
        d.set_item(intern!(py, "convex"), PyArray1::from_vec(py, convex))?;
        d.set_item(intern!(py, "seconds"), PyArray1::from_vec(py, seconds))?;
        d.set_item(intern!(py, "verdict"), PyArray1::from_vec(py, verdict))?;
        d.set_item(
            intern!(py, "cycle_offsets"),
            PyArray1::from_vec(py, cycle_offsets),
        )?;
        d.set_item(
            intern!(py, "cycle_edges"),
            PyArray1::from_vec(py, cycle_edges),
        )?;
        d.set_item(
            intern!(py, "rotation_per_lap"),
            PyArray1::from_vec(py, rotation),
        )?;
        d.set_item(intern!(py, "slack"), PyArray1::from_vec(py, slack))?;
        d.set_item(intern!(py, "n_pairs"), PyArray1::from_vec(py, n_pairs))?;
        d.set_item(intern!(py, "error_code"), PyArray1::from_vec(py, code))?;
        d.set_item(intern!(py, "errors"), errors)?;
        Ok(d)
    })
}

/// Registers the batch function in the extension module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(analyze_batch, m)?)?;
    Ok(())
}
