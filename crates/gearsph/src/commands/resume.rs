//! `gearsph resume DIR`: continues a run from the `checkpoint.bin` in its output directory, with the case of
//! its `case.toml`; the outputs are those of the uninterrupted run, bit for bit.

use super::run_cmd::{command_line, interrupt_flag, print_result_line};
use crate::case::Case;
use crate::checkpoint::read_checkpoint_file;
use crate::run::{resume_case, RunControl, RunOptions, RunResult};
use crate::{AppError, AppResult};
use std::path::PathBuf;

/// Arguments of `gearsph resume`.
#[derive(Debug, clap::Args)]
pub struct ResumeArgs {
    /// Output directory of the run: it holds case.toml and checkpoint.bin.
    pub dir: PathBuf,
    /// Worker threads (default: all cores); the results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Do not render the PNG figures.
    #[arg(long)]
    pub no_figures: bool,
}

/// Resumes a run.
pub fn resume_command(a: &ResumeArgs) -> AppResult<()> {
    crate::threads::in_pool(a.threads, || resume_in_pool(a))
}

fn resume_in_pool(a: &ResumeArgs) -> AppResult<()> {
    let opts = RunOptions {
        out_dir: a.dir.clone(),
        force: false,
        progress: true,
        figures: !a.no_figures,
        command_line: command_line(),
    };
    let control = RunControl {
        stop: Some(interrupt_flag()),
        ..RunControl::default()
    };
    let r = resume_dir(&opts, &control)?;
    print_result_line(&a.dir, &r.summary);
    Ok(())
}

/// Continues the run in `opts.out_dir` from its checkpoint, reading the case from its case.toml.
pub fn resume_dir(opts: &RunOptions, control: &RunControl) -> AppResult<RunResult> {
    let dir = &opts.out_dir;
    if !dir.is_dir() {
        return Err(AppError::bad_input(format!(
            "resume {}: no such directory; give the output directory of a run",
            dir.display()
        )));
    }
    let case_path = dir.join("case.toml");
    if !case_path.is_file() {
        return Err(AppError::bad_input(format!(
            "resume {}: not the output directory of a run (it has no case.toml)",
            dir.display()
        )));
    }
    let text = std::fs::read_to_string(&case_path).map_err(|e| AppError::io(&case_path, e))?;
    let case = Case::from_toml(&text, &case_path.display().to_string(), &[])?;
    let bytes = read_checkpoint_file(dir)?;
    resume_case(&case, &bytes, opts, control)
}
