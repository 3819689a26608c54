//! Runs from Python: a case, a resume, the loaded mesh analysis and the paper's study, each with the GIL
//! released, its own thread count, and a clean stop on Ctrl-C.

use crate::case_calls::parse;
use crate::errors::{guarded, to_py};
use crate::progress::Watch;
use crate::threads::with_threads;
use gearsph::cli::{Cli, Command};
use gearsph::commands::resume::resume_dir;
use gearsph::run::{run_case_with, RunControl, RunOptions, RunResult};
use gearsph::{AppError, AppResult};
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use std::path::PathBuf;

/// The summary of a finished run as JSON text; a stopped one raises what stopped it.
fn finish(watch: &Watch, outcome: AppResult<RunResult>) -> PyResult<String> {
    match outcome {
        Ok(r) => Ok(r.summary.to_string()),
        Err(AppError::Interrupted) => Err(watch.take_raised().unwrap_or_else(|| {
            PyKeyboardInterrupt::new_err("the run was stopped; its checkpoint is written")
        })),
        Err(e) => Err(watch.take_raised().unwrap_or_else(|| to_py(e))),
    }
}

/// Runs `work` with a watch on `progress` and a Ctrl-C, on `threads` threads; returns the summary as JSON text.
fn watched(
    py: Python<'_>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
    work: impl FnOnce(&RunControl) -> AppResult<RunResult> + Send,
) -> PyResult<String> {
    let watch = Watch::new(progress);
    let control = watch.control();
    let outcome = watch.watch(py, || guarded(|| with_threads(threads, || work(&control))));
    finish(&watch, outcome)
}

/// The options of a run from Python: no progress bar of the command line's (the package draws its own).
fn options(out: PathBuf, force: bool, figures: bool, command_line: String) -> RunOptions {
    RunOptions {
        out_dir: out,
        force,
        progress: false,
        figures,
        command_line,
    }
}

/// Runs a case into `out`; returns its summary.json as JSON text.
#[pyfunction]
#[pyo3(signature = (text, origin, overrides, out, threads=None, force=false, figures=true, progress=None,
                    command_line=String::new()))]
#[allow(clippy::too_many_arguments)]
pub fn run(
    py: Python<'_>,
    text: &str,
    origin: &str,
    overrides: Vec<String>,
    out: PathBuf,
    threads: Option<usize>,
    force: bool,
    figures: bool,
    progress: Option<Py<PyAny>>,
    command_line: String,
) -> PyResult<String> {
    let case = parse(text, origin, &overrides).map_err(to_py)?;
    let opts = options(out, force, figures, command_line);
    watched(py, threads, progress, |control| {
        run_case_with(&case, &opts, control)
    })
}

/// Continues the run in `out` from its checkpoint; returns its summary.json as JSON text.
#[pyfunction]
#[pyo3(signature = (out, threads=None, figures=true, progress=None, command_line=String::new()))]
pub fn resume(
    py: Python<'_>,
    out: PathBuf,
    threads: Option<usize>,
    figures: bool,
    progress: Option<Py<PyAny>>,
    command_line: String,
) -> PyResult<String> {
    let opts = options(out, false, figures, command_line);
    watched(py, threads, progress, |control| resume_dir(&opts, control))
}

/// Parses the arguments of one subcommand as the command line does (`args` without the program name).
pub fn parse_command(args: &[String]) -> AppResult<Command> {
    let argv = std::iter::once("gearsph".to_string()).chain(args.iter().cloned());
    <Cli as clap::Parser>::try_parse_from(argv)
        .map(|cli| cli.command)
        .map_err(|e| AppError::bad_input(e.render().to_string().trim_end().to_string()))
}

/// The loaded mesh analysis of a case: `args` are `gearsph mesh`'s flags (its case and `--set` aside), `out`
/// the output directory. Returns (output directory, summary.json as JSON text).
#[pyfunction]
#[pyo3(signature = (text, origin, overrides, args, out, threads=None))]
pub fn mesh(
    py: Python<'_>,
    text: &str,
    origin: &str,
    overrides: Vec<String>,
    args: Vec<String>,
    out: PathBuf,
    threads: Option<usize>,
) -> PyResult<(PathBuf, String)> {
    let case = parse(text, origin, &overrides).map_err(to_py)?;
    let argv: Vec<String> = std::iter::once("mesh".to_string()).chain(args).collect();
    let Command::Mesh(a) = parse_command(&argv).map_err(to_py)? else {
        unreachable!("the arguments begin with `mesh`")
    };
    py.detach(|| {
        guarded(|| {
            with_threads(threads, || {
                gearsph::commands::mesh_cmd::mesh_case(&case, &a, &out, None)
                    .map(|s| (s.out, s.summary.to_string()))
            })
        })
    })
    .map_err(to_py)
}

/// The paper's study, `args` being `gearsph reproduce`'s flags; returns the path of report.md.
#[pyfunction]
#[pyo3(signature = (args, threads=None))]
pub fn reproduce(py: Python<'_>, args: Vec<String>, threads: Option<usize>) -> PyResult<PathBuf> {
    let argv: Vec<String> = std::iter::once("reproduce".to_string())
        .chain(args)
        .collect();
    let Command::Reproduce(a) = parse_command(&argv).map_err(to_py)? else {
        unreachable!("the arguments begin with `reproduce`")
    };
    py.detach(|| {
        guarded(|| {
            with_threads(threads, || {
                gearsph::commands::reproduce::reproduce_command(&a)
                    .map(|()| a.out.join("report.md"))
            })
        })
    })
    .map_err(to_py)
}
