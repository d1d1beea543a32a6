//! numpy <-> core conversion: every shape and dtype check of the bindings lives here.
//!
//! Inputs are numpy arrays (the Python layer converts lists with
//! `numpy.asarray(x, dtype=numpy.float64)` first), except for the vertices of a polygon
//! ([`vertices`]), which also reads nested lists and tuples of floats and ints directly and
//! hands anything else to the Python layer's conversion. An `(n, 2)` array of any real dtype
//! is accepted (non-`float64` ones are converted, on a copy), any memory layout is read
//! through its strides, and the caller's array is never modified.

use numpy::ndarray::Array2;
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyReadonlyArray1,
    PyReadonlyArray2, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyFloat, PyInt, PyList, PyTuple};

use fingertrack_core::geometry::Point;

use crate::errors::{invalid_input, invalid_input_type};

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Checks that `obj` is a numpy array of real numbers and returns it as `float64`
/// (the same object when it already is, a converted copy otherwise).
fn as_float_array<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
) -> PyResult<Bound<'py, PyUntypedArray>> {
    let arr = obj.downcast::<PyUntypedArray>().map_err(|_| {
        invalid_input_type(format!(
            "{what} must be a numpy array, got {}",
            obj.get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_else(|_| "an unknown type".into())
        ))
    })?;
    let dtype = arr.dtype();
    match dtype.kind() {
        b'f' if dtype.is_equiv_to(&numpy::dtype::<f64>(obj.py())) => Ok(arr.clone()),
        b'f' | b'i' | b'u' => {
            let converted = arr.call_method1("astype", ("float64",))?;
            Ok(converted.downcast_into::<PyUntypedArray>()?)
        }
        _ => Err(invalid_input_type(format!(
            "{what} must hold real numbers, got an array of dtype {}",
            dtype.str().map(|s| s.to_string()).unwrap_or_default()
        ))),
    }
}

/// Reads an `(n, 2)` array of coordinates into `[x, y]` rows.
///
/// A one-dimensional empty array (from `[]`) is read as zero vertices, so that the core
/// reports the polygon error ("needs at least 3 vertices, got 0").
///
/// # Errors
/// `InvalidInputTypeError` for a non-array or a non-numeric dtype; `InvalidInputError`
/// naming the shape for any shape other than `(n, 2)`.
pub fn coords(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<[f64; 2]>> {
    if let Some(rows) = native_f64_rows(obj) {
        return Ok(rows);
    }
    let arr = as_float_array(obj, what)?;
    let shape = arr.shape().to_vec();
    if shape == [0] {
        return Ok(Vec::new());
    }
    if shape.len() != 2 || shape[1] != 2 {
        return Err(invalid_input(format!(
            "{what} must have shape (n, 2), got shape {}",
            shape_text(&shape)
        )));
    }
    let typed: PyReadonlyArray2<'_, f64> = arr.extract()?;
    let view = typed.as_array();
    Ok(view.rows().into_iter().map(|r| [r[0], r[1]]).collect())
}

/// [`coords`] without a copy where possible: a C-contiguous native `float64` `(n, 2)` array
/// is borrowed read-only (a batch of 10^6 octagons is 128 MB); anything else is converted
/// by [`coords`].
pub fn coord_rows<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Rows<'py>> {
    if let Ok(arr) = obj.downcast::<PyArray2<f64>>() {
        if arr.shape()[1] == 2 && arr.is_c_contiguous() {
            if let Ok(view) = arr.try_readonly() {
                if view.as_slice().is_ok() {
                    return Ok(Rows::Borrowed(view));
                }
            }
        }
    }
    coords(obj, what).map(Rows::Owned)
}

/// The `(n, 2)` rows of [`coord_rows`]: the caller's array itself, borrowed read-only, or a
/// converted copy.
pub enum Rows<'py> {
    /// The caller's array, read in place.
    Borrowed(PyReadonlyArray2<'py, f64>),
    /// A copy (other dtypes, layouts or strides).
    Owned(Vec<[f64; 2]>),
}

impl Rows<'_> {
    /// The rows as `[x, y]` pairs.
    pub fn as_rows(&self) -> &[[f64; 2]] {
        match self {
            // a C-contiguous (n, 2) array: the flat slice has even length
            Rows::Borrowed(view) => view.as_slice().map_or(&[], |flat| flat.as_chunks().0),
            Rows::Owned(rows) => rows,
        }
    }
}

/// The rows of a C-contiguous numpy array of shape `(n, 2)` and native-endian `float64`
/// dtype, copied in one pass; None for any other object (read by the general path).
fn native_f64_rows(obj: &Bound<'_, PyAny>) -> Option<Vec<[f64; 2]>> {
    let arr = obj.downcast::<PyArray2<f64>>().ok()?;
    if arr.shape()[1] != 2 || !arr.is_c_contiguous() {
        return None;
    }
    let rows = |flat: &[f64]| flat.chunks_exact(2).map(|r| [r[0], r[1]]).collect();
    if arr.shape()[0] <= 64 {
        // a copy without the borrow bookkeeping (cheaper for a few vertices)
        return Some(rows(&arr.to_vec().ok()?));
    }
    let view = arr.try_readonly().ok()?;
    Some(rows(view.as_slice().ok()?))
}

/// One coordinate of a nested list: a `float` or an `int` (not a subclass such as `bool`),
/// as `numpy.asarray(..., dtype=float64)` converts it; None for anything else (or an `int`
/// too large for a float).
fn list_number(x: &Bound<'_, PyAny>) -> Option<f64> {
    if let Ok(f) = x.downcast_exact::<PyFloat>() {
        return Some(f.value());
    }
    if x.downcast_exact::<PyInt>().is_ok() {
        return x.extract::<f64>().ok();
    }
    None
}

fn list_row(row: &Bound<'_, PyAny>) -> Option<[f64; 2]> {
    if let Ok(l) = row.downcast_exact::<PyList>() {
        if l.len() == 2 {
            return Some([
                list_number(&l.get_item(0).ok()?)?,
                list_number(&l.get_item(1).ok()?)?,
            ]);
        }
    } else if let Ok(t) = row.downcast_exact::<PyTuple>() {
        if t.len() == 2 {
            return Some([
                list_number(&t.get_item(0).ok()?)?,
                list_number(&t.get_item(1).ok()?)?,
            ]);
        }
    }
    None
}

/// The rows of a list or tuple of 2-element lists or tuples of floats and ints (the plain
/// types, exactly); None for anything else, which the general conversion handles.
fn nested_rows(obj: &Bound<'_, PyAny>) -> Option<Vec<[f64; 2]>> {
    if let Ok(l) = obj.downcast_exact::<PyList>() {
        l.iter().map(|r| list_row(&r)).collect()
    } else if let Ok(t) = obj.downcast_exact::<PyTuple>() {
        t.iter().map(|r| list_row(&r)).collect()
    } else {
        None
    }
}

/// `fingertrack.geometry._vertices_array`: the general conversion of the Python layer
/// (`__geo_interface__`, `numpy.asarray` with its typed errors).
static VERTICES_ARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// The vertices of a polygon as `[x, y]` rows: a numpy `float64` array or nested lists and
/// tuples of floats and ints are read directly; anything else goes through the Python
/// layer's conversion (`fingertrack.geometry._vertices_array`: `__geo_interface__`,
/// `numpy.asarray`, the typed errors naming the bad value) and then [`coords`]. Both ways give
/// the same rows.
///
/// # Errors
/// As [`coords`], and the Python layer's conversion errors.
pub fn vertices(obj: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; 2]>> {
    if let Some(rows) = native_f64_rows(obj) {
        return Ok(rows);
    }
    if let Some(rows) = nested_rows(obj) {
        return Ok(rows);
    }
    let py = obj.py();
    let convert = VERTICES_ARRAY.import(py, "fingertrack.geometry", "_vertices_array")?;
    let arr = convert.call1((obj,))?;
    coords(&arr, "vertices")
}

/// `fingertrack._fingertrack.nested_coords(obj)`: a non-empty list or tuple of 2-element
/// lists or tuples of plain floats and ints (not `bool`, not an `int` beyond the float64
/// range) as a new `(n, 2)` float64 array, read without numpy (as
/// `numpy.asarray(obj, dtype=numpy.float64)` would convert it); None for anything else,
/// which the caller converts the general way (`fingertrack.geometry.as_coordinates`).
///
/// # Examples
/// ```text
/// >>> from fingertrack import _fingertrack
/// >>> _fingertrack.nested_coords([[0, 0], (1.5, 2)]).tolist()
/// [[0.0, 0.0], [1.5, 2.0]]
/// >>> _fingertrack.nested_coords([[0, 0], [1, True]]) is None
/// True
/// ```
#[pyfunction]
pub fn nested_coords<'py>(obj: &Bound<'py, PyAny>) -> Option<Bound<'py, PyArray2<f64>>> {
    match nested_rows(obj) {
        Some(rows) if !rows.is_empty() => Some(pairs_to_array(obj.py(), &rows)),
        _ => None,
    }
}

/// Reads a one-dimensional array of non-negative integers (e.g. ring offsets).
///
/// # Errors
/// `InvalidInputTypeError` for a non-array or a non-integer dtype; `InvalidInputError` for
/// another shape or a negative entry.
pub fn indices(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<usize>> {
    let arr = obj
        .downcast::<PyUntypedArray>()
        .map_err(|_| invalid_input_type(format!("{what} must be a numpy array of integers")))?;
    if !matches!(arr.dtype().kind(), b'i' | b'u') {
        return Err(invalid_input_type(format!(
            "{what} must hold integers, got dtype {}",
            arr.dtype().str().map(|s| s.to_string()).unwrap_or_default()
        )));
    }
    if arr.ndim() != 1 {
        return Err(invalid_input(format!(
            "{what} must be one-dimensional, got shape {}",
            shape_text(arr.shape())
        )));
    }
    let as_i64 = arr.call_method1("astype", ("int64",))?;
    let typed: PyReadonlyArray1<'_, i64> = as_i64.extract()?;
    typed
        .as_array()
        .iter()
        .enumerate()
        .map(|(k, &v)| {
            usize::try_from(v)
                .map_err(|_| invalid_input(format!("{what}[{k}] must be non-negative, got {v}")))
        })
        .collect()
}

/// Points as a new `(n, 2)` float64 array.
pub fn points_to_array<'py>(py: Python<'py>, points: &[Point]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y]).collect();
    rows_to_array(py, flat)
}

/// `[x, y]` rows as a new `(n, 2)` float64 array.
pub fn pairs_to_array<'py>(py: Python<'py>, rows: &[[f64; 2]]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.iter().flat_map(|r| [r[0], r[1]]).collect();
    rows_to_array(py, flat)
}

fn rows_to_array(py: Python<'_>, flat: Vec<f64>) -> Bound<'_, PyArray2<f64>> {
    let n = flat.len() / 2;
    // the length is 2n by construction
    let arr = Array2::from_shape_vec((n, 2), flat).unwrap_or_else(|_| Array2::zeros((0, 2)));
    arr.into_pyarray(py)
}

/// Integers as a new int64 array.
pub fn usize_to_array<'py>(py: Python<'py>, values: &[usize]) -> Bound<'py, PyArray1<i64>> {
    let v: Vec<i64> = values.iter().map(|&x| x as i64).collect();
    PyArray1::from_vec(py, v)
}

/// Floats as a new float64 array.
pub fn f64_to_array<'py>(py: Python<'py>, values: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, values)
}
