//! `gearsph run`, `gearsph check`, `gearsph cases`, `gearsph init`.

use crate::case::{embedded, load_case, Case};
use crate::run::{describe_case, run_case, RunOptions};
use crate::{AppError, AppResult};
use std::path::PathBuf;

/// Arguments of `gearsph run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Case file, or the name of an embedded case (`gearsph cases`); default: the paper at 60 rpm.
    pub case: Option<PathBuf>,
    /// Output directory (default: the case's output.dir, or out/<case file stem>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a case key: --set solver.end_time=5e-6 (dotted path = TOML value); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Overwrite an existing output directory.
    #[arg(long)]
    pub force: bool,
    /// Do not render the PNG figures.
    #[arg(long)]
    pub no_figures: bool,
}

/// Arguments of `gearsph check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// Case file or embedded case name; default: the paper at 60 rpm.
    pub case: Option<PathBuf>,
    /// Override a case key (dotted path = TOML value); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// Arguments of `gearsph init`.
#[derive(Debug, clap::Args)]
pub struct InitArgs {
    /// Name of an embedded case (`gearsph cases`).
    pub name: String,
    /// Where to write it (default: <name>.toml).
    #[arg(long)]
    pub output: Option<PathBuf>,
}

/// Sets the worker thread count once for the process.
pub fn set_threads(threads: Option<usize>) -> AppResult<()> {
    if let Some(n) = threads {
        if n == 0 {
            return Err(AppError::bad_input(
                "--threads 0: the thread count must be at least 1",
            ));
        }
        // A second initialisation (tests calling run twice) keeps the first pool; that is harmless.
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global();
    }
    Ok(())
}

/// The process's command line, for provenance.
pub fn command_line() -> String {
    std::env::args().collect::<Vec<_>>().join(" ")
}

/// Runs a case.
pub fn run_command(a: &RunArgs) -> AppResult<()> {
    set_threads(a.threads)?;
    let (case, stem) = load_case(a.case.as_deref(), &a.set)?;
    let out_dir = a.out.clone().unwrap_or_else(|| case.output_dir(&stem));
    let opts = RunOptions {
        out_dir: out_dir.clone(),
        force: a.force,
        progress: true,
        figures: !a.no_figures,
        command_line: command_line(),
    };
    let r = run_case(&case, &opts)?;
    print_result_line(&out_dir, &r.summary);
    Ok(())
}

/// One line about a finished run.
pub fn print_result_line(dir: &std::path::Path, s: &serde_json::Value) {
    println!(
        "{}: {} particles, {} steps in {:.1} s ({:.3e} particle-steps/s), peak von Mises {:.2} MPa at t = {:.3} us",
        dir.display(),
        s["particles"],
        s["steps"],
        s["wall_time_s"].as_f64().unwrap_or(0.0),
        s["particle_steps_per_second"].as_f64().unwrap_or(0.0),
        s["peak_von_mises_pa"].as_f64().unwrap_or(0.0) * 1e-6,
        s["peak_time_s"].as_f64().unwrap_or(0.0) * 1e6
    );
}

/// Validates a case and prints the model and the run's cost.
pub fn check_command(a: &CheckArgs) -> AppResult<()> {
    let (case, _) = load_case(a.case.as_deref(), &a.set)?;
    for w in case.warnings() {
        println!("warning: {w}");
    }
    print!("{}", describe_case(&case)?);
    println!("ok");
    Ok(())
}

/// Lists the embedded cases.
pub fn cases_command() -> AppResult<()> {
    for c in embedded::all() {
        println!("{:<24} {}", c.name, c.description);
    }
    Ok(())
}

/// Writes an embedded case out for editing.
pub fn init_command(a: &InitArgs) -> AppResult<()> {
    let c = embedded::get(&a.name).ok_or_else(|| {
        AppError::bad_input(format!(
            "init {}: no such embedded case; allowed: {}",
            a.name,
            embedded::names().join(", ")
        ))
    })?;
    let path = a
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.toml", c.name)));
    if path.exists() {
        return Err(AppError::bad_input(format!(
            "{} exists; choose another --output",
            path.display()
        )));
    }
    std::fs::write(&path, c.text).map_err(|e| AppError::io(&path, e))?;
    println!("wrote {}", path.display());
    Ok(())
}

/// Loads an embedded case by name with overrides (used by `reproduce`).
pub fn embedded_case(name: &str, overrides: &[String]) -> AppResult<Case> {
    let c = embedded::get(name)
        .ok_or_else(|| AppError::bad_input(format!("no embedded case `{name}`")))?;
    Case::from_toml(c.text, name, overrides).map_err(AppError::from)
}
