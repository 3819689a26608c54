//! The run loop: builds the model, steps the solver, has the outputs recorded ([`crate::record`]) and written,
//! and writes checkpoints, the summary and the figures (docs/architecture.md, "Outputs").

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
use sph::Kernel;
use state::Run;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

pub use crate::record::{FieldFrame, Profile, RunResult};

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

/// A short description of a model and its cost, for `gearsph check`.
pub fn describe_case(case: &Case) -> AppResult<String> {
    struct Describe<'a>(&'a Case);
    impl WithSolver for Describe<'_> {
        type Output = String;
        fn with<S: RunSolver<D>, const D: usize>(self) -> AppResult<String> {
            describe::<S, D>(self.0)
        }
    }
    with_solver(case, Describe(case))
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

fn describe<S: RunSolver<D>, const D: usize>(case: &Case) -> AppResult<String> {
    let (model, solver, probes) = build_solver::<S, D>(case)?;
    let mut s = String::new();
    s.push_str(&format!(
        "case: {}\n",
        if case.title.is_empty() {
            "(untitled)"
        } else {
            &case.title
        }
    ));
    s.push_str(&format!(
        "dimension: {D}, kernel: {}, spacing: {:.4} mm\n",
        <S::Kernel as Kernel>::NAME,
        case.discretization.spacing * 1e3
    ));
    s.push_str(&format!(
        "formulation: {}, contact: {}\n",
        S::FORMULATION_NAME,
        contact_name(case)
    ));
    for (b, setup) in model.bodies.iter().enumerate() {
        let fixed = setup.fixed.iter().filter(|&&f| f).count();
        s.push_str(&format!(
            "body {b} `{}`: {} particles ({} held), c_p = {:.1} m/s\n",
            setup.name,
            setup.positions.len(),
            fixed,
            solver.bodies()[b].sound_speed
        ));
    }
    for hub in solver.hubs() {
        let (c, p) = (hub.centre(), solver.particles());
        let mut member = vec![false; p.len()];
        hub.members()
            .iter()
            .for_each(|&i| member[i as usize] = true);
        // The elastic particles turn with the hub too: with them, the whole body's moment of inertia.
        let elastic: f64 = (0..p.len())
            .filter(|&i| p.body[i] as usize == hub.body() && !member[i])
            .map(|i| {
                p.mass[i] * ((p.position[i][0] - c[0]).powi(2) + (p.position[i][1] - c[1]).powi(2))
            })
            .sum();
        let hub_inertia = hub.own_inertia() + hub.added_inertia();
        let per_m = if D == 2 { " per m" } else { "" };
        s.push_str(&format!(
            "body {} on its axis at ({:.4}, {:.4}) mm: hub of {} particles, inertia {:.4e} kg m^2{per_m} (hub and \
             lumped {:.4e}), torque {:.4e} N m{per_m}{}\n",
            hub.body(),
            c[0] * 1e3,
            c[1] * 1e3,
            hub.member_count(),
            hub_inertia + elastic,
            hub_inertia,
            hub.torque(),
            if hub.is_locked() { ", held" } else { "" }
        ));
    }
    if let Some(g) = &model.gear {
        let (r1, r2) = g.pair.working_pitch_radii();
        s.push_str(&format!(
            "gear pair: a_w = {:.4} mm, alpha_w = {:.4} deg, eps_alpha = {:.4}, working pitch radii {:.4} / {:.4} mm, \
             driver omega = {:.4} rad/s\n",
            g.pair.centre_distance() * 1e3,
            g.pair.working_pressure_angle().to_degrees(),
            g.pair.contact_ratio(),
            r1 * 1e3,
            r2 * 1e3,
            g.driver_omega
        ));
    }
    s.push_str(&probes::describe(&probes, &model));
    let n = solver.particles().len();
    let dt = solver.nominal_dt();
    let steps = (case.solver.end_time / dt).ceil();
    s.push_str(&format!(
        "particles: {n}, dt = {:.3e} s, steps = {:.0}, particle-steps = {:.3e}\n",
        dt,
        steps,
        steps * n as f64
    ));
    if let Some(w) = long_run_warning(steps * n as f64) {
        s.push_str(&format!("warning: {w}\n"));
    }
    Ok(s)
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
