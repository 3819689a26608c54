//! Finding a case by path or embedded name and reading it.

use super::{embedded, Case, DEFAULT_CASE};
use std::path::Path;

/// Loads a case: the file at `path`; if no such file exists, the embedded case of that name; without a path, the
/// embedded [`DEFAULT_CASE`]. Returns the case and its stem (the file stem or the embedded name), which names the
/// default output directory.
pub fn load_case(path: Option<&Path>, overrides: &[String]) -> crate::AppResult<(Case, String)> {
    let Some(path) = path else {
        return load_embedded(DEFAULT_CASE, overrides);
    };
    if path.is_file() {
        let text = std::fs::read_to_string(path).map_err(|e| crate::AppError::io(path, e))?;
        let stem = path.file_stem().map_or_else(
            || DEFAULT_CASE.to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        let case = Case::from_toml(&text, &path.display().to_string(), overrides)?;
        return Ok((case, stem));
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
        return load_embedded(name, overrides);
    }
    Err(crate::AppError::bad_input(format!(
        "case file `{}` not found, and it is not the name of an embedded case ({})",
        path.display(),
        embedded::names().join(", ")
    )))
}

fn load_embedded(name: &str, overrides: &[String]) -> crate::AppResult<(Case, String)> {
    let e = embedded::get(name)
        .ok_or_else(|| crate::AppError::bad_input(format!("no embedded case `{name}`")))?;
    let case = Case::from_toml(e.text, &format!("embedded case {}", e.name), overrides)?;
    Ok((case, e.name.to_string()))
}
