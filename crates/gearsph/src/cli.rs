//! The command line: parses arguments, dispatches to the subcommands, prints errors with their cause chain.

use clap::{Parser, Subcommand};

/// gearsph: SPH simulation of gear meshing impact.
#[derive(Debug, Parser)]
#[command(name = "gearsph", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a case (default: the paper at 60 rpm) and write its outputs.
    Run(crate::commands::run_cmd::RunArgs),
    /// Continue an interrupted run from the checkpoint.bin in its output directory.
    Resume(crate::commands::resume::ResumeArgs),
    /// Run the paper's study (60, 120, 240 rpm) and write the paper's figures and a report.
    Reproduce(crate::commands::reproduce::ReproduceArgs),
    /// Validate a case and print the model and the run's cost without running it.
    Check(crate::commands::run_cmd::CheckArgs),
    /// List the embedded cases.
    Cases,
    /// Measure solver throughput (particle-steps per second) on 2D and 3D blocks.
    Bench(crate::commands::bench::BenchArgs),
    /// Write an embedded case to a file for editing.
    Init(crate::commands::run_cmd::InitArgs),
    /// Print a gear's ISO 21771 data, or export its outline or particles.
    Gear(crate::commands::gear_cmd::GearArgs),
    /// Print the data of a gear pair in mesh.
    Pair(crate::commands::gear_cmd::PairArgs),
    /// Loaded tooth contact analysis through one mesh cycle: transmission error, mesh stiffness, load share and
    /// root stress at roll positions over one base pitch.
    Mesh(crate::commands::mesh_cmd::MeshArgs),
}

/// Runs the program on the process arguments and returns the exit code.
pub fn main() -> i32 {
    let args: Vec<String> = std::env::args().collect();
    run_args(&args)
}

/// Runs the program on the given arguments (the first is the program name) and returns the exit code.
pub fn run_args(args: &[String]) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() {
                crate::error::EXIT_BAD_INPUT
            } else {
                0
            };
            let _ = e.print();
            return code;
        }
    };
    match dispatch(cli) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {}", error_message(&e));
            e.exit_code()
        }
    }
}

/// The message of an error with the causes it does not already spell out (a typed cause is often quoted in
/// full), one `caused by:` line each: what the command line prints after `error: `.
pub fn error_message(e: &crate::AppError) -> String {
    let mut message = e.to_string();
    let mut printed = message.clone();
    let mut source = std::error::Error::source(e);
    while let Some(s) = source {
        let text = s.to_string();
        if !printed.contains(&text) {
            message.push_str(&format!("\n  caused by: {text}"));
            printed.push_str(&text);
        }
        source = s.source();
    }
    message
}

fn dispatch(cli: Cli) -> crate::AppResult<()> {
    use crate::commands::{reproduce, run_cmd};
    match cli.command {
        Command::Run(a) => run_cmd::run_command(&a),
        Command::Resume(a) => crate::commands::resume::resume_command(&a),
        Command::Reproduce(a) => reproduce::reproduce_command(&a),
        Command::Check(a) => run_cmd::check_command(&a),
        Command::Cases => run_cmd::cases_command(),
        Command::Bench(a) => crate::commands::bench::bench_command(&a),
        Command::Init(a) => run_cmd::init_command(&a),
        Command::Gear(a) => crate::commands::gear_cmd::gear_command(&a),
        Command::Pair(a) => crate::commands::gear_cmd::pair_command(&a),
        Command::Mesh(a) => crate::commands::mesh_cmd::mesh_command(&a),
    }
}
