//! Core errors -> Python exceptions, and the panic guard of every binding.
//!
//! Each [`fingertrack_core::Error`] becomes an instance of the `fingertrack.errors` class
//! named by [`fingertrack_core::Error::class_name`] (imported from Python, so the classes
//! have one definition, in `python/fingertrack/errors.py`). A Rust panic never reaches
//! Python as a panic: [`guard`] turns it into `fingertrack.errors.InternalError`.

use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;

/// The Python module that defines the exception classes.
const ERRORS_MODULE: &str = "fingertrack.errors";

/// Builds an exception of the `fingertrack.errors` class `class` with `message`.
///
/// Falls back to `fallback` (a builtin) only if the Python module cannot be imported, which
/// happens when the extension is loaded outside its package.
fn error_of_class(class: &str, message: String, fallback: fn(String) -> PyErr) -> PyErr {
    Python::attach(|py| {
        let cls = py.import(ERRORS_MODULE).and_then(|m| m.getattr(class));
        match cls {
            Ok(cls) => match cls.call1((message.clone(),)) {
                Ok(instance) => PyErr::from_value(instance),
                Err(e) => e,
            },
            Err(_) => fallback(message),
        }
    })
}

/// Maps a core error to its `fingertrack.errors` class (by [`fingertrack_core::Error::class_name`]),
/// with the core's message.
pub fn to_py_err(e: fingertrack_core::Error) -> PyErr {
    // every core error is the input's fault: a ValueError if the classes are unavailable
    error_of_class(e.class_name(), e.to_string(), PyValueError::new_err)
}

/// `fingertrack.errors.InvalidInputError(message)`: a bad shape or value of an argument.
pub fn invalid_input(message: impl Into<String>) -> PyErr {
    error_of_class("InvalidInputError", message.into(), PyValueError::new_err)
}

/// `fingertrack.errors.InvalidInputTypeError(message)`: an argument of the wrong type
/// (non-numeric data).
pub fn invalid_input_type(message: impl Into<String>) -> PyErr {
    error_of_class(
        "InvalidInputTypeError",
        message.into(),
        PyTypeError::new_err,
    )
}

/// `fingertrack.errors.InternalError(message)`: a bug in fingertrack.
pub fn internal_error(message: impl Into<String>) -> PyErr {
    error_of_class("InternalError", message.into(), PyRuntimeError::new_err)
}

fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic with a non-string payload".to_string()
    }
}

/// Runs the body of a binding, turning a Rust panic into `fingertrack.errors.InternalError`
/// (with a request for a bug report) instead of letting it cross into Python.
pub fn guard<T>(body: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(result) => result,
        Err(payload) => Err(internal_error(format!(
            "internal error in fingertrack (this is a bug; please report it together with the \
             input that triggered it): Rust panic: {}",
            panic_message(payload.as_ref())
        ))),
    }
}

/// Converts a core result, mapping its error with [`to_py_err`].
pub fn core<T>(r: fingertrack_core::Result<T>) -> PyResult<T> {
    r.map_err(to_py_err)
}
