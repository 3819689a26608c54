//! Gear and gear-pair data from Python: the `--json` of `gearsph gear` and `gearsph pair`, from the same flags.

use crate::errors::{guarded, to_py};
use crate::runs::parse_command;
use gearsph::cli::Command;
use gearsph::commands::gear_cmd::{gear_data, pair_data};
use pyo3::prelude::*;

/// `gearsph gear ARGS --json` as JSON text.
#[pyfunction]
pub fn gear(args: Vec<String>) -> PyResult<String> {
    let argv: Vec<String> = std::iter::once("gear".to_string()).chain(args).collect();
    guarded(|| match parse_command(&argv)? {
        Command::Gear(a) => gear_data(&a).map(|v| v.to_string()),
        _ => unreachable!("the arguments begin with `gear`"),
    })
    .map_err(to_py)
}

/// `gearsph pair ARGS --json` as JSON text.
#[pyfunction]
pub fn pair(args: Vec<String>) -> PyResult<String> {
    let argv: Vec<String> = std::iter::once("pair".to_string()).chain(args).collect();
    guarded(|| match parse_command(&argv)? {
        Command::Pair(a) => pair_data(&a).map(|v| v.to_string()),
        _ => unreachable!("the arguments begin with `pair`"),
    })
    .map_err(to_py)
}
