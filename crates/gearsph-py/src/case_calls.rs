//! Cases: finding their text, validating them with overrides, their resolved TOML and what `check` says. A
//! Python `Case` is its text, its origin and its overrides (the `--set` texts); each call parses them anew.

use crate::errors::{guarded, to_py};
use gearsph::case::{self, embedded, Case};
use gearsph::{AppError, AppResult};
use pyo3::prelude::*;
use std::path::PathBuf;

/// Parses a case with its overrides.
pub fn parse(text: &str, origin: &str, overrides: &[String]) -> AppResult<Case> {
    Case::from_toml(text, origin, overrides).map_err(AppError::from)
}

/// The embedded cases: (name, description).
#[pyfunction]
pub fn embedded_names() -> Vec<(String, String)> {
    embedded::all()
        .iter()
        .map(|c| (c.name.to_string(), c.description.to_string()))
        .collect()
}

/// The embedded case `name`: (text, origin, stem).
#[pyfunction]
pub fn embedded_source(name: &str) -> PyResult<(String, String, String)> {
    let s = case::embedded_source(name).map_err(to_py)?;
    Ok((s.text, s.origin, s.stem))
}

/// The case at `path`, or the embedded case of that name, as the command line finds it: (text, origin, stem).
#[pyfunction]
pub fn case_source(path: PathBuf) -> PyResult<(String, String, String)> {
    let s = case::case_source(Some(&path)).map_err(to_py)?;
    Ok((s.text, s.origin, s.stem))
}

/// Raises `CaseError` unless the case with its overrides is valid.
#[pyfunction]
pub fn validate(text: &str, origin: &str, overrides: Vec<String>) -> PyResult<()> {
    guarded(|| parse(text, origin, &overrides).map(drop)).map_err(to_py)
}

/// The case as TOML with every default filled in.
#[pyfunction]
pub fn resolved_toml(text: &str, origin: &str, overrides: Vec<String>) -> PyResult<String> {
    guarded(|| parse(text, origin, &overrides).map(|c| c.to_resolved_toml(""))).map_err(to_py)
}

/// What `gearsph check --json` prints, as JSON text: the model and the run's cost.
#[pyfunction]
pub fn check(py: Python<'_>, text: &str, origin: &str, overrides: Vec<String>) -> PyResult<String> {
    let (text, origin) = (text.to_string(), origin.to_string());
    py.detach(move || {
        guarded(|| {
            let case = parse(&text, &origin, &overrides)?;
            let facts = gearsph::run::check_facts(&case)?;
            serde_json::to_string(&facts).map_err(|e| AppError::bad_input(e.to_string()))
        })
    })
    .map_err(to_py)
}

/// The output directory the command line would choose for the case (`output.dir`, or `out/<stem>`).
#[pyfunction]
pub fn output_dir(
    text: &str,
    origin: &str,
    overrides: Vec<String>,
    stem: &str,
) -> PyResult<PathBuf> {
    parse(text, origin, &overrides)
        .map(|c| c.output_dir(stem))
        .map_err(to_py)
}

/// A TOML document from JSON text (an object of tables and values), for `Case.from_dict`.
#[pyfunction]
pub fn toml_document(json: &str) -> PyResult<String> {
    let value: toml::Value = serde_json::from_str(json)
        .map_err(|e| to_py(AppError::bad_input(format!("case dictionary: {e}"))))?;
    if !value.is_table() {
        return Err(to_py(AppError::bad_input(
            "case dictionary: the case must be a dictionary of tables and keys",
        )));
    }
    toml::to_string(&value).map_err(|e| to_py(AppError::bad_input(format!("case dictionary: {e}"))))
}

/// The TOML text of one value given as JSON text, for `Case.set(key, value)`.
#[pyfunction]
pub fn toml_value(json: &str) -> PyResult<String> {
    let value: toml::Value = serde_json::from_str(json)
        .map_err(|e| to_py(AppError::bad_input(format!("value {json}: {e}"))))?;
    let mut text = String::new();
    serde::Serialize::serialize(&value, toml::ser::ValueSerializer::new(&mut text))
        .map_err(|e| to_py(AppError::bad_input(format!("value {json}: {e}"))))?;
    Ok(text)
}
