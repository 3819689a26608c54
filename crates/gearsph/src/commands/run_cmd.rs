//! `gearsph run`, `gearsph check`, `gearsph cases`, `gearsph init`.

use crate::case::{embedded, load_case, Case};
use crate::error::EXIT_INTERRUPTED;
use crate::run::{check_facts, describe_case, run_case_with, RunControl, RunOptions};
use crate::threads::in_pool;
use crate::{AppError, AppResult};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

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
    /// Write checkpoint.bin every this many seconds of simulated time, so that `gearsph resume` can continue
    /// the run after a crash or a kill (Ctrl-C always writes one).
    #[arg(
        long = "checkpoint-interval",
        value_name = "SECONDS",
        value_parser = parse_interval,
        allow_negative_numbers = true
    )]
    pub checkpoint_interval: Option<f64>,
}

/// Parses a positive, finite number of seconds.
fn parse_interval(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v > 0.0 && v.is_finite() => Ok(v),
        _ => Err(format!(
            "'{text}' is not a positive number of seconds (e.g. 1e-6)"
        )),
    }
}

/// Arguments of `gearsph check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// Case file or embedded case name; default: the paper at 60 rpm.
    pub case: Option<PathBuf>,
    /// Override a case key (dotted path = TOML value); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Print the model and its cost as JSON (bodies, hubs, gear pair, probes, particles, dt, steps, warnings).
    #[arg(long)]
    pub json: bool,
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

/// The process's Ctrl-C flag; the handler is installed on first use, once per process. The first Ctrl-C sets
/// the flag, and a run stops at its next step boundary, writes its outputs and a checkpoint, and exits with
/// code 130; a second Ctrl-C ends the process at once with code 130 (files are written atomically, so none is
/// left half-written).
pub fn interrupt_flag() -> Arc<AtomicBool> {
    static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(false));
        let seen = flag.clone();
        let installed = ctrlc::set_handler(move || {
            if seen.swap(true, Ordering::SeqCst) {
                std::process::exit(EXIT_INTERRUPTED);
            }
            eprintln!(
                "\ninterrupted: stopping after this step to write the outputs and a checkpoint \
                 (Ctrl-C again quits at once)"
            );
        });
        if let Err(e) = installed {
            eprintln!("warning: Ctrl-C will not stop runs cleanly: {e}");
        }
        flag
    })
    .clone()
}

/// The process's command line, for provenance.
pub fn command_line() -> String {
    std::env::args().collect::<Vec<_>>().join(" ")
}

/// Runs a case.
pub fn run_command(a: &RunArgs) -> AppResult<()> {
    in_pool(a.threads, || run_in_pool(a))
}

fn run_in_pool(a: &RunArgs) -> AppResult<()> {
    let (case, stem) = load_case(a.case.as_deref(), &a.set)?;
    let out_dir = a.out.clone().unwrap_or_else(|| case.output_dir(&stem));
    let opts = RunOptions {
        out_dir: out_dir.clone(),
        force: a.force,
        progress: true,
        figures: !a.no_figures,
        command_line: command_line(),
    };
    let control = RunControl {
        checkpoint_interval: a.checkpoint_interval,
        stop: Some(interrupt_flag()),
        ..RunControl::default()
    };
    let r = run_case_with(&case, &opts, &control)?;
    print_result_line(&out_dir, &r.summary);
    Ok(())
}

/// One line about a finished run.
pub fn print_result_line(dir: &std::path::Path, s: &serde_json::Value) {
    let peak = s["peak_von_mises_pa"].as_f64().unwrap_or(0.0);
    // MPa and microseconds for the gear cases; the benchmarks run for milliseconds to seconds at kPa.
    let stress = if peak >= 1e5 {
        format!("{:.2} MPa", peak * 1e-6)
    } else {
        format!("{:.2} kPa", peak * 1e-3)
    };
    println!(
        "{}: {} particles, {} steps in {:.1} s ({:.3e} particle-steps/s), peak von Mises {stress} at t = {}",
        dir.display(),
        s["particles"],
        s["steps"],
        s["wall_time_s"].as_f64().unwrap_or(0.0),
        s["particle_steps_per_second"].as_f64().unwrap_or(0.0),
        time_label(s["peak_time_s"].as_f64().unwrap_or(0.0))
    );
}

/// A time in the unit that suits it: us below 1 ms, ms below 1 s, else s.
fn time_label(t: f64) -> String {
    if t < 1e-3 {
        format!("{:.3} us", t * 1e6)
    } else if t < 1.0 {
        format!("{:.3} ms", t * 1e3)
    } else {
        format!("{t:.3} s")
    }
}

/// Validates a case and prints the model and the run's cost.
pub fn check_command(a: &CheckArgs) -> AppResult<()> {
    let (case, _) = load_case(a.case.as_deref(), &a.set)?;
    if a.json {
        let facts = check_facts(&case)?;
        let text = serde_json::to_string_pretty(&facts)
            .map_err(|e| AppError::bad_input(format!("JSON output: {e}")))?;
        println!("{text}");
        return Ok(());
    }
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
