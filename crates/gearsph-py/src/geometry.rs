//! Gear and gear-pair data from Python: the `--json` of `gearsph gear` and `gearsph pair`, from the same flags.

use crate::errors::{guarded, to_py};
use crate::runs::parse_command;
use gearsph::cli::Command;
use gearsph::commands::gear_cmd::{gear_data, pair_data};
use gearsph::{AppError, AppResult};
use pyo3::prelude::*;

/// The JSON text of `gearsph SUBCOMMAND ARGS --json`.
fn json_of(subcommand: &str, args: Vec<String>) -> PyResult<String> {
    let argv: Vec<String> = std::iter::once(subcommand.to_string())
        .chain(args)
        .collect();
    guarded(|| {
        let data: AppResult<serde_json::Value> = match parse_command(&argv)? {
            Command::Gear(a) => gear_data(&a),
            Command::Pair(a) => pair_data(&a),
            _ => Err(AppError::bad_input(format!(
                "{subcommand}: not a gear data command"
            ))),
        };
        data.map(|v| v.to_string())
    })
    .map_err(to_py)
}

/// `gearsph gear ARGS --json` as JSON text.
#[pyfunction]
pub fn gear(args: Vec<String>) -> PyResult<String> {
    json_of("gear", args)
}

/// `gearsph pair ARGS --json` as JSON text.
#[pyfunction]
pub fn pair(args: Vec<String>) -> PyResult<String> {
    json_of("pair", args)
}
