//! `exoforge._native`: the Python package's compiled half. Each function turns Python arguments
//! into the study's inputs, makes the same `exoforge-study` (and `exoforge-catalog`) call as the
//! CLI and returns the result as JSON text (the package's Python half parses it into dicts,
//! NumPy arrays and result objects). No physics here: front ends parse, call and present
//! (/work/shared/ARCHITECTURE.md). Bad input raises `InputError` (a `ValueError`) with the
//! study's message — the text the CLI prints after `error: `.

mod catalog;
mod control;
mod design;
mod hydraulic;
mod population;
mod study_args;

use exoforge_study::StudyError;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use serde::Serialize;

create_exception!(
    _native,
    InputError,
    PyValueError,
    "Bad input: the message names the file or field, the value and what is allowed (the CLI's exit code 2)."
);
create_exception!(
    _native,
    InternalError,
    PyRuntimeError,
    "Exoforge's own failure (the CLI's exit code 1)."
);

/// A study error as the Python exception of its kind, with the message as the CLI prints it
/// (trailing line breaks of a TOML parser's message dropped).
pub(crate) fn py_err(e: StudyError) -> PyErr {
    match e {
        StudyError::Input(m) => InputError::new_err(m.trim_end().to_string()),
        StudyError::Internal(m) => InternalError::new_err(m.trim_end().to_string()),
    }
}

/// A bad-input exception with `message`.
pub(crate) fn input_err(message: impl Into<String>) -> PyErr {
    InputError::new_err(message.into())
}

/// `value` as JSON text (non-finite numbers become `null`, as in the CLI's JSON).
pub(crate) fn to_json(value: &impl Serialize) -> PyResult<String> {
    serde_json::to_string(value)
        .map_err(|e| InternalError::new_err(format!("serialising the result: {e}")))
}

/// A result of the study, or its error as a Python exception, computed without the GIL (other
/// Python threads run meanwhile).
pub(crate) fn detached<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, StudyError> + Send,
) -> PyResult<T> {
    py.detach(f).map_err(py_err)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("InternalError", m.py().get_type::<InternalError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<study_args::StudyArgs>()?;
    m.add_function(wrap_pyfunction!(study_args::torques, m)?)?;
    m.add_function(wrap_pyfunction!(study_args::motion_load, m)?)?;
    m.add_function(wrap_pyfunction!(study_args::motion_list, m)?)?;
    m.add_function(wrap_pyfunction!(design::design, m)?)?;
    m.add_function(wrap_pyfunction!(hydraulic::hydraulic, m)?)?;
    m.add_function(wrap_pyfunction!(control::control_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(catalog::catalog_list, m)?)?;
    m.add_function(wrap_pyfunction!(catalog::catalog_add, m)?)?;
    m.add_function(wrap_pyfunction!(catalog::catalog_import, m)?)?;
    m.add_function(wrap_pyfunction!(catalog::catalog_export, m)?)?;
    population::register(m)?;
    Ok(())
}
