//! The application's errors as Python exceptions, and the guard that keeps panics out of Python.

use gearsph::error::{EXIT_BAD_INPUT, EXIT_INTERRUPTED};
use gearsph::AppError;
use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

create_exception!(
    gearsph,
    CaseError,
    PyValueError,
    "Bad input: a case file, a key, a value or an argument that cannot be used (the command line's exit 2). \
     The message names the key, the value and what is allowed; `keys` lists the case keys at fault."
);
create_exception!(
    gearsph,
    SimulationError,
    PyRuntimeError,
    "A simulation or a solve that failed (the command line's exit 3): the message says where and when, and \
     where the outputs it kept are."
);

/// The Python exception of an application error, with the message the command line prints after `error: `.
pub fn to_py(e: AppError) -> PyErr {
    let message = gearsph::cli::error_message(&e);
    match e.exit_code() {
        EXIT_BAD_INPUT => {
            let keys: Vec<String> = match &e {
                AppError::Case(c) => c.problems.iter().map(|p| p.key.clone()).collect(),
                _ => Vec::new(),
            };
            let err = CaseError::new_err(message);
            Python::attach(|py| {
                // Setting an attribute on a fresh exception cannot fail but for memory; the message holds the keys.
                let _ = err.value(py).setattr("keys", keys);
            });
            err
        }
        EXIT_INTERRUPTED => PyKeyboardInterrupt::new_err(message),
        _ => SimulationError::new_err(message),
    }
}

/// Runs `f`, turning a panic into [`AppError::SimulationFailed`] (a bug, reported as such) so that it never
/// unwinds into the interpreter.
pub fn guarded<T>(f: impl FnOnce() -> gearsph::AppResult<T>) -> gearsph::AppResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(AppError::SimulationFailed(format!(
                "internal error (a bug in gearsph; please report it with the case): {what}"
            )))
        }
    }
}
