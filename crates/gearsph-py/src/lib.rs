//! The native module of gearsph's Python package (`gearsph._native`). The pure-Python package `gearsph`
//! (python/gearsph) wraps it in `Case`, `run`, `Result` and friends; this module only carries the calls into the
//! application's library, so that Python runs the same code as the command line and gets the same results.
//!
//! Every call that runs the solver releases the GIL, honours its own thread count, turns the application's
//! errors into `CaseError` (the command line's exit 2) and `SimulationError` (exit 3), and stops cleanly on a
//! Ctrl-C, raising `KeyboardInterrupt` once the run has written its outputs and checkpoint. No Rust panic reaches
//! Python: one is raised as `SimulationError`.

mod case_calls;
mod errors;
mod geometry;
mod progress;
mod runs;
mod snapshot;
mod threads;

use pyo3::prelude::*;

/// The module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("CaseError", py.get_type::<errors::CaseError>())?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(case_calls::embedded_names, m)?)?;
    m.add_function(wrap_pyfunction!(case_calls::embedded_source, m)?)?;
    m.add_function(wrap_pyfunction!(case_calls::case_source, m)?)?;
    m.add_function(wrap_pyfunction!(case_calls::validate, m)?)?;
    m.add_function(wrap_pyfunction!(case_calls::resolved_toml, m)?)?;
    m.add_function(wrap_pyfunction!(case_calls::check, m)?)?;
    m.add_function(wrap_pyfunction!(case_calls::output_dir, m)?)?;
    m.add_function(wrap_pyfunction!(case_calls::toml_document, m)?)?;
    m.add_function(wrap_pyfunction!(case_calls::toml_value, m)?)?;
    m.add_function(wrap_pyfunction!(runs::run, m)?)?;
    m.add_function(wrap_pyfunction!(runs::resume, m)?)?;
    m.add_function(wrap_pyfunction!(runs::mesh, m)?)?;
    m.add_function(wrap_pyfunction!(runs::reproduce, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::gear, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::pair, m)?)?;
    m.add_function(wrap_pyfunction!(snapshot::read_snapshot, m)?)?;
    Ok(())
}
