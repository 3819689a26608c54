//! The run loop: builds the model, steps the solver, has the outputs recorded ([`crate::record`]) and written,
//! and writes checkpoints, the summary and the figures (docs/architecture.md, "Outputs").

mod describe;
mod finish;
mod start;
mod state;
mod stepping;
mod summary;

use crate::case::Case;
use crate::model::{self, Model};
use crate::probes::{self, Probe};
pub use crate::solver_choice::RunSolver;
use crate::solver_choice::{with_solver, WithSolver};
use crate::{AppError, AppResult};
use state::Run;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

pub use crate::record::{FieldFrame, Profile, RunResult};
pub use describe::{check_facts, describe_case};

/// Distance up to which `min_body_distance_m` of history.csv is looked for, in spacings (the value written
/// when no pair of particles of different bodies is closer).
pub const BODY_DISTANCE_SEARCH_SPACINGS: f64 = 2.0;

/// Particle-steps above which `gearsph check` (and `gearsph run`) warn that a run will be long.
pub const LONG_RUN_PARTICLE_STEPS: f64 = 1e10;

/// Throughput assumed for the wall-time estimate of a long run, particle-steps per second.
pub const ASSUMED_PARTICLE_STEPS_PER_SECOND: f64 = 1e6;

/// Steps between the in-memory copies of the solver state from which the last good state is recomputed when
/// a step fails (at most this many steps are recomputed, and only after a failure).
const LAST_GOOD_EVERY_STEPS: u64 = 100;

/// Slack of the output-time comparisons, s: an output is due at the first step at or after its time.
const TIME_SLACK: f64 = 1e-15;

/// How to run a case.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output directory.
    pub out_dir: PathBuf,
    /// Overwrite an existing output directory.
    pub force: bool,
    /// Show a progress bar.
    pub progress: bool,
    /// Render the PNG figures of this run.
    pub figures: bool,
    /// The command line, recorded for provenance.
    pub command_line: String,
}

impl RunOptions {
    /// Options for a quiet run into `out_dir` (no progress bar, no figures, no overwrite).
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        RunOptions {
            out_dir: out_dir.into(),
            force: false,
            progress: false,
            figures: false,
            command_line: String::new(),
        }
    }
}

/// How a run is steered beyond [`RunOptions`]: checkpoints, stopping, and faults injected on purpose.
#[derive(Debug, Clone, Default)]
pub struct RunControl {
    /// Write `checkpoint.bin` (atomically, replacing the previous one) every this much simulated time, s.
    /// `None`: only when the run is interrupted. A resumed run keeps the interval of the run it continues.
    pub checkpoint_interval: Option<f64>,
    /// When set (by the Ctrl-C handler), the run stops at the next step boundary as interrupted: it writes
    /// its outputs and a checkpoint and returns [`AppError::Interrupted`].
    pub stop: Option<Arc<AtomicBool>>,
    /// Stop as interrupted at the first step boundary at or after this simulated time, s.
    pub stop_at_time: Option<f64>,
    /// A fault to inject, to exercise the failure path (tests).
    pub fault: Option<Fault>,
    /// Called every [`PROGRESS_EVERY_STEPS`] steps with how far the run has got (the Python package's
    /// progress bar, which also sets [`RunControl::stop`] on a Ctrl-C). Called from the thread that runs the case.
    pub progress: Option<ProgressHook>,
}

/// Steps between two progress reports (the progress bar's and [`RunControl::progress`]'s).
pub const PROGRESS_EVERY_STEPS: u64 = 20;

/// How far a run has got, for a progress report.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunProgress {
    /// Simulated time, s.
    pub time: f64,
    /// The case's end time, s.
    pub end_time: f64,
    /// Steps taken since the run began (a resumed run counts those before its checkpoint too).
    pub steps: u64,
    /// Throughput of this segment (the run, or the resume) so far, particle-steps per second.
    pub particle_steps_per_second: f64,
}

/// A callback that receives [`RunProgress`] reports.
#[derive(Clone)]
pub struct ProgressHook(pub Arc<dyn Fn(RunProgress) + Send + Sync>);

impl std::fmt::Debug for ProgressHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ProgressHook")
    }
}

/// A fault injected into a run through the solver's `particles_mut`, to exercise the failure path.
/// `particle` is the index in the model's order (as failure messages give it). The total-Lagrangian solver
/// computes its stress from the deformation gradient at every step, so `NanStress` only spoils that step's
/// outputs there; `Displace` acts on both formulations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fault {
    /// Sets sigma_xx of `particle` to NaN just before step `step + 1` is taken (after `step` steps).
    NanStress {
        /// Steps taken before the fault.
        step: u64,
        /// Particle index in the model's order.
        particle: usize,
    },
    /// Moves `particle` by `by` (m; padded to 3 components) at the step boundary after `step` steps, before
    /// the outputs of that boundary are recorded.
    Displace {
        /// Steps taken before the fault.
        step: u64,
        /// Particle index in the model's order.
        particle: usize,
        /// Displacement, m.
        by: [f64; 3],
    },
}

/// Runs a case.
pub fn run_case(case: &Case, opts: &RunOptions) -> AppResult<RunResult> {
    run_case_with(case, opts, &RunControl::default())
}

/// Runs a case with checkpoints, stopping and faults as `control` says.
pub fn run_case_with(case: &Case, opts: &RunOptions, control: &RunControl) -> AppResult<RunResult> {
    dispatch(case, opts, control, None)
}

/// Continues the run in `opts.out_dir` from `checkpoint` (the bytes of its `checkpoint.bin`), `case` being
/// the case of its `case.toml`. The outputs are those of the uninterrupted run, bit for bit. `opts.force` is
/// not needed: the directory is the run's own. Refuses, with [`AppError::BadInput`], a checkpoint of another
/// program version or another case. `control.checkpoint_interval` is ignored: the run keeps its own.
pub fn resume_case(
    case: &Case,
    checkpoint: &[u8],
    opts: &RunOptions,
    control: &RunControl,
) -> AppResult<RunResult> {
    dispatch(case, opts, control, Some(checkpoint))
}

/// Runs, or resumes from `checkpoint`, with the solver the case chooses ([`with_solver`]).
fn dispatch(
    case: &Case,
    opts: &RunOptions,
    control: &RunControl,
    checkpoint: Option<&[u8]>,
) -> AppResult<RunResult> {
    struct Run<'a> {
        case: &'a Case,
        opts: &'a RunOptions,
        control: &'a RunControl,
        checkpoint: Option<&'a [u8]>,
    }
    impl WithSolver for Run<'_> {
        type Output = RunResult;
        fn with<S: RunSolver<D>, const D: usize>(self) -> AppResult<RunResult> {
            run_model::<S, D>(self.case, self.opts, self.control, self.checkpoint)
        }
    }
    let run = Run {
        case,
        opts,
        control,
        checkpoint,
    };
    with_solver(case, run)
}

/// The case-file name of the contact between bodies (`solver.contact`).
fn contact_name(case: &Case) -> &'static str {
    case.solver.contact.name()
}

/// The model, its solver in the initial configuration, and the probes set up from it.
fn build_solver<S: RunSolver<D>, const D: usize>(
    case: &Case,
) -> AppResult<(Model<D>, S, Vec<Probe<D>>)> {
    let model = model::build::<D>(case)?;
    let solver = S::build(&model).map_err(AppError::Setup)?;
    let probes = probes::set_up(&model, &solver)?;
    Ok((model, solver, probes))
}

/// The warning for a run of `particle_steps` particle-steps if it is long (above [`LONG_RUN_PARTICLE_STEPS`]),
/// with a wall-time estimate at [`ASSUMED_PARTICLE_STEPS_PER_SECOND`].
pub fn long_run_warning(particle_steps: f64) -> Option<String> {
    if particle_steps <= LONG_RUN_PARTICLE_STEPS {
        return None;
    }
    let seconds = particle_steps / ASSUMED_PARTICLE_STEPS_PER_SECOND;
    Some(format!(
        "a long run: {particle_steps:.3e} particle-steps, about {} at {ASSUMED_PARTICLE_STEPS_PER_SECOND:.0e} \
         particle-steps/s (`gearsph bench` measures this machine); a coarser discretization.spacing or a shorter \
         solver.end_time costs less, and --checkpoint-interval lets the run be resumed",
        human_duration(seconds)
    ))
}

/// A duration for people: `42 s`, `12.5 min`, `3.4 h`, `2.1 days`.
fn human_duration(seconds: f64) -> String {
    if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("{:.1} min", seconds / 60.0)
    } else if seconds < 172_800.0 {
        format!("{:.1} h", seconds / 3600.0)
    } else {
        format!("{:.1} days", seconds / 86_400.0)
    }
}

/// Runs a model with solver `S`: set-up (or resume), the step loop, the end.
fn run_model<S: RunSolver<D>, const D: usize>(
    case: &Case,
    opts: &RunOptions,
    control: &RunControl,
    checkpoint: Option<&[u8]>,
) -> AppResult<RunResult> {
    let mut run = Run::<S, D>::start(case, opts, control, checkpoint)?;
    let (outcome, last_good) = run.step_loop()?;
    run.finish(outcome, last_good)
}
