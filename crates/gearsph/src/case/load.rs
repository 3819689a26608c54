//! Finding a case by path or embedded name and reading it.

use super::{embedded, Case, DEFAULT_CASE};
use std::path::Path;

/// The text of a case and where it came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaseSource {
    /// The case file's TOML.
    pub text: String,
    /// Where it came from, for messages: the path, or "embedded case NAME".
    pub origin: String,
    /// The file stem or the embedded name, which names the default output directory.
    pub stem: String,
}

/// Finds a case: the file at `path`; if no such file exists, the embedded case of that name; without a path, the
/// embedded [`DEFAULT_CASE`].
pub fn case_source(path: Option<&Path>) -> crate::AppResult<CaseSource> {
    let Some(path) = path else {
        return embedded_source(DEFAULT_CASE);
    };
    if path.is_file() {
        let text = std::fs::read_to_string(path).map_err(|e| crate::AppError::io(path, e))?;
        let stem = path.file_stem().map_or_else(
            || DEFAULT_CASE.to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        return Ok(CaseSource {
            text,
            origin: path.display().to_string(),
            stem,
        });
    }
    if path.exists() {
        return Err(crate::AppError::bad_input(format!(
            "case `{}` is not a file",
            path.display()
        )));
    }
    let name = path.to_string_lossy();
    let name = name.strip_suffix(".toml").unwrap_or(&name);
    if embedded::get(name).is_some() {
        return embedded_source(name);
    }
    Err(crate::AppError::bad_input(format!(
        "case file `{}` not found, and it is not the name of an embedded case ({})",
        path.display(),
        embedded::names().join(", ")
    )))
}

/// The embedded case `name`.
pub fn embedded_source(name: &str) -> crate::AppResult<CaseSource> {
    let e = embedded::get(name).ok_or_else(|| {
        crate::AppError::bad_input(format!(
            "no embedded case `{name}`; allowed: {}",
            embedded::names().join(", ")
        ))
    })?;
    Ok(CaseSource {
        text: e.text.to_string(),
        origin: format!("embedded case {}", e.name),
        stem: e.name.to_string(),
    })
}

/// Loads a case ([`case_source`]) with `overrides` applied. Returns the case and its stem (the file stem or the
/// embedded name), which names the default output directory.
pub fn load_case(path: Option<&Path>, overrides: &[String]) -> crate::AppResult<(Case, String)> {
    let source = case_source(path)?;
    let case = Case::from_toml(&source.text, &source.origin, overrides)?;
    Ok((case, source.stem))
}
