//! The run loop: builds the model, steps the solver, has the outputs recorded ([`crate::record`]) and written,
//! and writes checkpoints, the summary and the figures (docs/architecture.md, "Outputs").

use crate::case::choices::CaseChoice;
use crate::case::{Case, Dimension, FormulationChoice, KernelChoice};
use crate::checkpoint as ckpt;
use crate::failure::{
    interpenetration, solver_failure, surface_interpenetration, Failure, INTERPENETRATION_SPACINGS,
};
use crate::gear_stress::{contact_curvature, fillet_storage, GEAR_NAMES};
use crate::model::{self, Model};
use crate::output::{prepare_dir, profile_file_name, write_atomic, Table, CHECKPOINT_FILE};
use crate::probes::{self, Probe};
use crate::provenance::{unix_seconds, utc_string, write_case_toml, Provenance, Segment};
use crate::record::{history_columns, pad3, probe_columns, Peak, Recorder, RunState};
use crate::{AppError, AppResult};
use serde_json::json;
use sph::checkpoint::{CheckpointError, SolverCheckpoint};
use sph::diagnostics::{contact_width, min_interbody_distance};
use sph::particles::Particles;
use sph::total_lagrangian::checkpoint::TlCheckpoint;
use sph::total_lagrangian::TotalLagrangianSolver;
use sph::{CubicSpline, Kernel, Simulation, SphError, UpdatedLagrangianSolver, WendlandC2};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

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

/// Dimension, kernel and formulation are chosen here, once.
fn dispatch(
    case: &Case,
    opts: &RunOptions,
    control: &RunControl,
    checkpoint: Option<&[u8]>,
) -> AppResult<RunResult> {
    match (case.domain.dimension, case.discretization.kernel) {
        (Dimension::Two, KernelChoice::CubicSpline) => {
            run_formulation::<CubicSpline, 2>(case, opts, control, checkpoint)
        }
        (Dimension::Two, KernelChoice::WendlandC2) => {
            run_formulation::<WendlandC2, 2>(case, opts, control, checkpoint)
        }
        (Dimension::Three, KernelChoice::CubicSpline) => {
            run_formulation::<CubicSpline, 3>(case, opts, control, checkpoint)
        }
        (Dimension::Three, KernelChoice::WendlandC2) => {
            run_formulation::<WendlandC2, 3>(case, opts, control, checkpoint)
        }
    }
}

fn run_formulation<K: Kernel, const D: usize>(
    case: &Case,
    opts: &RunOptions,
    control: &RunControl,
    checkpoint: Option<&[u8]>,
) -> AppResult<RunResult> {
    match case.solver.formulation {
        FormulationChoice::UpdatedLagrangian => {
            run_model::<UpdatedLagrangianSolver<K, D>, D>(case, opts, control, checkpoint)
        }
        FormulationChoice::TotalLagrangian => {
            run_model::<TotalLagrangianSolver<K, D>, D>(case, opts, control, checkpoint)
        }
    }
}

/// A short description of a model and its cost, for `gearsph check`.
pub fn describe_case(case: &Case) -> AppResult<String> {
    match (case.domain.dimension, case.discretization.kernel) {
        (Dimension::Two, KernelChoice::CubicSpline) => describe_formulation::<CubicSpline, 2>(case),
        (Dimension::Two, KernelChoice::WendlandC2) => describe_formulation::<WendlandC2, 2>(case),
        (Dimension::Three, KernelChoice::CubicSpline) => {
            describe_formulation::<CubicSpline, 3>(case)
        }
        (Dimension::Three, KernelChoice::WendlandC2) => describe_formulation::<WendlandC2, 3>(case),
    }
}

fn describe_formulation<K: Kernel, const D: usize>(case: &Case) -> AppResult<String> {
    match case.solver.formulation {
        FormulationChoice::UpdatedLagrangian => describe::<UpdatedLagrangianSolver<K, D>, D>(case),
        FormulationChoice::TotalLagrangian => describe::<TotalLagrangianSolver<K, D>, D>(case),
    }
}

/// What the run loop needs of a solver besides [`Simulation`]: building it from a model, its complete state
/// (checkpoints, resume, recomputing the last good state after a failure) and the particles, for injected
/// faults. Implemented by the updated-Lagrangian [`UpdatedLagrangianSolver`] and the [`TotalLagrangianSolver`].
pub trait RunSolver<const D: usize>: Simulation<D> + Sized {
    /// The solver's complete state at a step boundary.
    type State: Clone;
    /// The formulation (`solver.formulation`).
    const FORMULATION: FormulationChoice;
    /// The solver for `model`.
    fn build(model: &Model<D>) -> Result<Self, SphError>;
    /// The state at the current step boundary.
    fn save(&self) -> Self::State;
    /// The step count of a saved state.
    fn saved_step(state: &Self::State) -> u64;
    /// Puts the solver into a saved state (of a solver built from the same model).
    fn load(&mut self, state: Self::State) -> Result<(), CheckpointError>;
    /// A saved state in the solver's byte format.
    fn state_to_bytes(state: &Self::State) -> Vec<u8>;
    /// Reads a saved state written by [`RunSolver::state_to_bytes`].
    fn state_from_bytes(bytes: &[u8]) -> Result<Self::State, CheckpointError>;
    /// Mutable access to the particles (fault injection).
    fn particles_mut(&mut self) -> &mut Particles<D>;
}

impl<K: Kernel, const D: usize> RunSolver<D> for UpdatedLagrangianSolver<K, D> {
    type State = SolverCheckpoint<D>;
    const FORMULATION: FormulationChoice = FormulationChoice::UpdatedLagrangian;
    fn build(model: &Model<D>) -> Result<Self, SphError> {
        UpdatedLagrangianSolver::new(model.settings.clone(), model.bodies.clone())
    }
    fn save(&self) -> Self::State {
        self.checkpoint()
    }
    fn saved_step(state: &Self::State) -> u64 {
        state.core.step
    }
    fn load(&mut self, state: Self::State) -> Result<(), CheckpointError> {
        self.restore(state)
    }
    fn state_to_bytes(state: &Self::State) -> Vec<u8> {
        state.to_bytes()
    }
    fn state_from_bytes(bytes: &[u8]) -> Result<Self::State, CheckpointError> {
        SolverCheckpoint::from_bytes(bytes)
    }
    fn particles_mut(&mut self) -> &mut Particles<D> {
        UpdatedLagrangianSolver::particles_mut(self)
    }
}

impl<K: Kernel, const D: usize> RunSolver<D> for TotalLagrangianSolver<K, D> {
    type State = TlCheckpoint<D>;
    const FORMULATION: FormulationChoice = FormulationChoice::TotalLagrangian;
    fn build(model: &Model<D>) -> Result<Self, SphError> {
        TotalLagrangianSolver::new(
            model.settings.clone(),
            model.bodies.clone(),
            model.total_lagrangian.unwrap_or_default(),
        )
    }
    fn save(&self) -> Self::State {
        self.checkpoint()
    }
    fn saved_step(state: &Self::State) -> u64 {
        state.core.step
    }
    fn load(&mut self, state: Self::State) -> Result<(), CheckpointError> {
        self.restore(state)
    }
    fn state_to_bytes(state: &Self::State) -> Vec<u8> {
        state.to_bytes()
    }
    fn state_from_bytes(bytes: &[u8]) -> Result<Self::State, CheckpointError> {
        TlCheckpoint::from_bytes(bytes)
    }
    fn particles_mut(&mut self) -> &mut Particles<D> {
        TotalLagrangianSolver::particles_mut(self)
    }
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
        S::FORMULATION.name(),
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

/// How a run loop ended.
enum Outcome {
    /// The end time was reached.
    Completed,
    /// Stopped by the user (Ctrl-C) or by [`RunControl::stop_at_time`].
    Interrupted,
    /// The simulation failed.
    Failed(Failure),
}

fn run_model<S: RunSolver<D>, const D: usize>(
    case: &Case,
    opts: &RunOptions,
    control: &RunControl,
    checkpoint: Option<&[u8]>,
) -> AppResult<RunResult> {
    let segment = Instant::now();
    let started_at = unix_seconds();
    let threads = rayon::current_num_threads();
    if let Some(iv) = control.checkpoint_interval {
        if !(iv > 0.0 && iv.is_finite()) {
            return Err(AppError::bad_input(format!(
                "--checkpoint-interval {iv}: give a positive number of seconds of simulated time"
            )));
        }
    }
    let (model, mut solver, mut probes) = build_solver::<S, D>(case)?;
    // From here on the case says what each probe follows, as case.toml and the checkpoint's fingerprint do.
    let case = &probes::with_choices(case, &probes);
    let kernel_name = <S::Kernel as Kernel>::NAME;
    let dir = &opts.out_dir;
    let fingerprint = ckpt::case_fingerprint(case);
    let names: Vec<String> = model.bodies.iter().map(|b| b.name.clone()).collect();
    let out = &case.output;
    let end = case.solver.end_time;
    let dx = case.discretization.spacing;
    let n = solver.particles().len();
    let mut profile_times: Vec<f64> = out.profile_times.clone();
    profile_times.sort_by(f64::total_cmp);
    let resumed = checkpoint.is_some();
    let mut st = match checkpoint {
        None => {
            prepare_dir(dir, opts.force)?;
            RunState::<D> {
                rec: Recorder {
                    history: Table::new(history_columns(&names, D, model.gear.as_ref())),
                    probes: Table::new(probe_columns(D)),
                    pvd: Vec::new(),
                    frames: Vec::new(),
                    profiles: Vec::new(),
                    peak: Peak::none(),
                },
                next_history: 0.0,
                next_snapshot: 0.0,
                next_profile: 0,
                next_checkpoint: control.checkpoint_interval.unwrap_or(f64::INFINITY),
                checkpoint_interval: control.checkpoint_interval,
                figures: opts.figures,
                provenance: Provenance {
                    command_line: opts.command_line.clone(),
                    threads,
                    started_unix_s: started_at,
                    wall_time_s: 0.0,
                    resumed: Vec::new(),
                },
            }
        }
        Some(bytes) => {
            let path = dir.join(CHECKPOINT_FILE);
            let (mut state, saved) = ckpt::decode::<D>(bytes, &path, fingerprint, kernel_name)?;
            let saved = S::state_from_bytes(&saved).map_err(|e| {
                AppError::bad_input(format!("{}: {e}; rerun the case", path.display()))
            })?;
            solver
                .load(saved)
                .map_err(|e| AppError::bad_input(format!("{}: {e}", path.display())))?;
            state.provenance.resumed.push(Segment {
                command_line: opts.command_line.clone(),
                threads,
                started_unix_s: started_at,
                ended_unix_s: started_at,
                from_time_s: solver.time(),
                from_step: solver.step_count(),
            });
            state.figures &= opts.figures;
            clean_for_resume(dir, state.rec.pvd.len())?;
            state
        }
    };
    if opts.progress && !resumed {
        let estimate = (end / solver.nominal_dt()).ceil() * n as f64;
        if let Some(w) = long_run_warning(estimate) {
            eprintln!("warning: {w}");
        }
    }
    write_case_toml(dir, case, &provenance_now(&st, &segment), None)?;
    let bar = progress_bar(opts.progress, end);
    let fillets = fillet_storage(&solver, &model);
    let search = BODY_DISTANCE_SEARCH_SPACINGS * dx;
    // On resuming, the outputs of the checkpoint's step boundary were recorded before it was written.
    let mut skip_record = resumed;
    let mut last_good = solver.save();
    let first_step = solver.step_count();
    // Each output is taken at the first step at or after its time; the dt is not shortened to hit it exactly.
    let outcome = loop {
        let t = solver.time();
        if let Some(Fault::Displace { step, particle, by }) = control.fault {
            if solver.step_count() == step {
                let i = storage_index(&solver, particle)?;
                let x = &mut solver.particles_mut().position[i];
                for (k, c) in x.iter_mut().enumerate() {
                    *c += by[k];
                }
            }
        }
        if !skip_record {
            if t >= st.next_history - TIME_SLACK {
                let distance = if solver.bodies().len() > 1 {
                    min_interbody_distance(&solver, search)
                } else {
                    search
                };
                let width = contact_width(&solver, 1, dx);
                st.rec.record_history(
                    &solver,
                    &mut probes,
                    model.gear.as_ref(),
                    distance,
                    width,
                    &fillets,
                );
                st.next_history += out.history_interval;
                // With the surface contact the surfaces, not the particles, must not pass through each other:
                // particles of lattice bodies may lie closer to their exact surface than dx/2.
                match solver.surface_penetration() {
                    Some((depth, particle)) if depth > INTERPENETRATION_SPACINGS * dx => {
                        break Outcome::Failed(surface_interpenetration(
                            &solver, &names, dx, depth, particle,
                        ));
                    }
                    None if distance < INTERPENETRATION_SPACINGS * dx => {
                        break Outcome::Failed(interpenetration(&solver, &names, dx, search));
                    }
                    _ => {}
                }
            }
            if t >= st.next_snapshot - TIME_SLACK {
                st.rec.write_snapshot(&solver, dir)?;
                st.next_snapshot += out.snapshot_interval;
                st.rec.write_tables(&model, dir)?;
            }
            while st.next_profile < profile_times.len()
                && t >= profile_times[st.next_profile] - TIME_SLACK
            {
                if let Some(g) = &model.gear {
                    st.rec
                        .record_profile(&solver, g, profile_times[st.next_profile]);
                }
                st.next_profile += 1;
            }
        }
        skip_record = false;
        if t >= end * (1.0 - 1e-12) {
            break Outcome::Completed;
        }
        if let Some(iv) = st.checkpoint_interval {
            if t >= st.next_checkpoint - TIME_SLACK {
                while st.next_checkpoint <= t + TIME_SLACK {
                    st.next_checkpoint += iv;
                }
                write_checkpoint(&st, &segment, &solver, fingerprint, dir)?;
                st.rec.write_tables(&model, dir)?;
            }
        }
        let stop = control
            .stop
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
            || control.stop_at_time.is_some_and(|ts| t >= ts - TIME_SLACK);
        if stop {
            break Outcome::Interrupted;
        }
        if solver.step_count() % LAST_GOOD_EVERY_STEPS == 0
            && solver.step_count() != S::saved_step(&last_good)
        {
            last_good = solver.save();
        }
        if let Some(Fault::NanStress { step, particle }) = control.fault {
            if solver.step_count() == step {
                let i = storage_index(&solver, particle)?;
                solver.particles_mut().stress[i][(0, 0)] = f64::NAN;
            }
        }
        let good = (solver.step_count(), solver.time());
        if let Err(e) = solver.step() {
            break Outcome::Failed(solver_failure(&e, good, &names));
        }
        if solver.step_count() % 20 == 0 {
            if let Some(b) = &bar {
                b.set_position((solver.time() / end * 1000.0) as u64);
                let rate = n as f64 * (solver.step_count() - first_step) as f64
                    / segment.elapsed().as_secs_f64();
                b.set_message(format!(
                    "t = {:.2} us, {:.2e} particle-steps/s",
                    solver.time() * 1e6,
                    rate
                ));
            }
        }
    };
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let status = match &outcome {
        Outcome::Completed => "completed",
        Outcome::Interrupted => "interrupted",
        Outcome::Failed(_) => "failed",
    };
    let mut failure_note = String::new();
    match &outcome {
        Outcome::Completed => {}
        Outcome::Interrupted => write_checkpoint(&st, &segment, &solver, fingerprint, dir)?,
        Outcome::Failed(f) => {
            if let Some(good_step) = f.recompute_to {
                if let Err(e) = recompute_last_good(&mut solver, last_good, good_step) {
                    failure_note = format!("; the last good state could not be recomputed ({e})");
                }
            }
        }
    }
    let snapshot_is_current = st
        .rec
        .pvd
        .last()
        .is_some_and(|(t, _)| t.to_bits() == solver.time().to_bits());
    if !snapshot_is_current && failure_note.is_empty() && !matches!(outcome, Outcome::Completed) {
        st.rec.write_snapshot(&solver, dir)?;
    }
    st.rec.write_tables(&model, dir)?;
    for p in &st.rec.profiles {
        write_atomic(
            &dir.join(profile_file_name(p.time)),
            p.table.to_csv().as_bytes(),
        )?;
    }
    let provenance = provenance_now(&st, &segment);
    let steps = solver.step_count();
    let wall = provenance.wall_time_s;
    let mut summary = json!({
        "program": "gearsph",
        "version": env!("CARGO_PKG_VERSION"),
        "command_line": provenance.command_line,
        "threads": provenance.threads,
        "started_unix_s": provenance.started_unix_s,
        "started_utc": utc_string(provenance.started_unix_s),
        "ended_unix_s": unix_seconds(),
        "ended_utc": utc_string(unix_seconds()),
        "resumed": provenance.resumed.iter().map(|s| json!({
            "command_line": s.command_line,
            "threads": s.threads,
            "started_unix_s": s.started_unix_s,
            "started_utc": utc_string(s.started_unix_s),
            "ended_unix_s": s.ended_unix_s,
            "from_time_s": s.from_time_s,
            "from_step": s.from_step,
        })).collect::<Vec<_>>(),
        "status": status,
        "title": case.title,
        "dimension": D,
        "kernel": kernel_name,
        "scheme": case.solver.scheme.name(),
        "formulation": S::FORMULATION.name(),
        "contact": contact_name(case),
        "spacing_m": case.discretization.spacing,
        "particles": n,
        "steps": steps,
        "simulated_time_s": solver.time(),
        "wall_time_s": wall,
        "particle_steps_per_second": n as f64 * steps as f64 / wall.max(1e-9),
        "peak_von_mises_pa": st.rec.peak.value,
        "peak_time_s": st.rec.peak.time,
        "peak_position_m": pad3(&st.rec.peak.position),
        "bodies": model.bodies.iter().map(|b| json!({"name": b.name, "particles": b.positions.len(),
            "held": b.fixed.iter().filter(|&&f| f).count()})).collect::<Vec<_>>(),
        "snapshots": st.rec.pvd.len(),
        "last_snapshot": st.rec.pvd.last().map(|e| e.1.clone()),
        "interrupted": matches!(outcome, Outcome::Interrupted),
        "checkpoint": dir.join(CHECKPOINT_FILE).is_file().then_some(CHECKPOINT_FILE),
        "failed": match &outcome { Outcome::Failed(f) => Some(f.message.clone()), _ => None },
        "failure": match &outcome { Outcome::Failed(f) => f.details.clone(), _ => serde_json::Value::Null },
    });
    let column_peak = |name: &str| {
        st.rec
            .history
            .column(name)
            .unwrap_or_default()
            .into_iter()
            .fold(0.0, f64::max)
    };
    summary["peak_contact_force_n"] = column_peak("contact_force_n").into();
    summary["peak_contact_pressure_pa"] = column_peak("max_contact_pressure_pa").into();
    let mut driven_pitch_radius = None;
    if let Some(g) = &model.gear {
        let (r1, r2) = g.pair.working_pitch_radii();
        driven_pitch_radius = Some(r2);
        let roots: Vec<f64> = GEAR_NAMES
            .iter()
            .map(|n| column_peak(&format!("{n}.root_stress_pa")))
            .collect();
        summary["peak_root_stress_pa"] = roots.iter().cloned().fold(0.0, f64::max).into();
        summary["peak_root_stress_by_gear_pa"] = json!({"driver": roots[0], "driven": roots[1]});
        let (contact_radius, reduced) = contact_curvature(g);
        summary["gear_pair"] = json!({
            "contact_radius_driven_m": contact_radius,
            "reduced_radius_m": reduced,
            "center_distance_m": g.pair.centre_distance(),
            "working_pressure_angle_deg": g.pair.working_pressure_angle().to_degrees(),
            "contact_ratio": g.pair.contact_ratio(),
            "backlash_m": g.pair.backlash(),
            "driver_working_pitch_radius_m": r1,
            "driven_working_pitch_radius_m": r2,
            "driver_angular_velocity_rad_s": g.driver_omega,
            "held_particles": g.held_particles,
        });
        summary["profiles"] = st.rec
            .profiles
            .iter()
            .map(|p| {
                let vm = p.table.column("von_mises_pa").unwrap_or_default();
                let r = p.table.column("radius_m").unwrap_or_default();
                let (k, max) = vm.iter().enumerate().fold((0, 0.0), |acc, (k, &v)| if v > acc.1 { (k, v) } else { acc });
                json!({"time_s": p.time, "sampled_time_s": p.sampled_time, "max_von_mises_pa": max, "max_radius_m": r.get(k).copied().unwrap_or(f64::NAN),
                       "file": profile_file_name(p.time)})
            })
            .collect::<Vec<_>>()
            .into();
    }
    let text = serde_json::to_string_pretty(&summary).unwrap_or_default();
    write_atomic(&dir.join("summary.json"), text.as_bytes())?;
    write_case_toml(dir, case, &provenance, Some(status))?;
    let last_snapshot = st.rec.pvd.last().map(|e| e.1.clone());
    let pvd_len = st.rec.pvd.len();
    let result = RunResult {
        history: st.rec.history,
        profiles: st.rec.profiles,
        frames: st.rec.frames,
        summary,
        driven_pitch_radius,
        spacing: case.discretization.spacing,
    };
    if st.figures && !matches!(outcome, Outcome::Interrupted) {
        crate::report::run_figures(&result, &dir.join("figures"))?;
    }
    match outcome {
        Outcome::Completed => Ok(result),
        Outcome::Interrupted => {
            if opts.progress {
                eprintln!(
                    "stopped at t = {:.6e} s (step {steps}); outputs so far and {CHECKPOINT_FILE} are in {}; \
                     continue with: gearsph resume {}",
                    solver.time(),
                    dir.display(),
                    dir.display()
                );
            }
            Err(AppError::Interrupted)
        }
        Outcome::Failed(f) => Err(AppError::SimulationFailed(format!(
            "{}{failure_note}; {} (step {}, t = {:.6e} s) is {} ({pvd_len} snapshots in snapshots.pvd), \
             with history.csv, probes.csv and summary.json, in {}",
            f.message,
            if f.recompute_to.is_some() {
                "the last good state"
            } else {
                "the state it was found in"
            },
            steps,
            solver.time(),
            last_snapshot.unwrap_or_else(|| "not written".into()),
            dir.display()
        ))),
    }
}

/// The run's provenance as of now: wall time including this segment, the current segment's end time.
fn provenance_now<const D: usize>(st: &RunState<D>, segment: &Instant) -> Provenance {
    let mut p = st.provenance.clone();
    p.wall_time_s += segment.elapsed().as_secs_f64();
    if let Some(s) = p.resumed.last_mut() {
        s.ended_unix_s = unix_seconds();
    }
    p
}

/// Writes `checkpoint.bin` atomically: the run state, its provenance as of now, and the solver's state.
fn write_checkpoint<S: RunSolver<D>, const D: usize>(
    st: &RunState<D>,
    segment: &Instant,
    solver: &S,
    fingerprint: u32,
    dir: &Path,
) -> AppResult<()> {
    let bytes = ckpt::encode(
        st,
        &provenance_now(st, segment),
        &S::state_to_bytes(&solver.save()),
        fingerprint,
        <S::Kernel as Kernel>::NAME,
    );
    write_atomic(&dir.join(CHECKPOINT_FILE), &bytes)
}

/// Before resuming in `dir`: removes temporary files of writes that a killed process did not finish, and
/// snapshots beyond the `pvd_len` listed at the checkpoint (written after it, or on stopping), which the
/// resumed run writes again.
fn clean_for_resume(dir: &Path, pvd_len: usize) -> AppResult<()> {
    let snapshots = dir.join("snapshots");
    std::fs::create_dir_all(&snapshots).map_err(|e| AppError::io(&snapshots, e))?;
    for d in [dir, snapshots.as_path()] {
        let entries = std::fs::read_dir(d).map_err(|e| AppError::io(d, e))?;
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            let stale_snapshot = d == snapshots.as_path()
                && name
                    .strip_prefix("snapshot_")
                    .and_then(|s| s.strip_suffix(".vtu"))
                    .and_then(|k| k.parse::<usize>().ok())
                    .is_some_and(|k| k >= pvd_len);
            if name.ends_with(".tmp") || stale_snapshot {
                let path = entry.path();
                std::fs::remove_file(&path).map_err(|e| AppError::io(&path, e))?;
            }
        }
    }
    Ok(())
}

/// The storage index of the particle with model index `particle`.
fn storage_index<const D: usize>(solver: &impl Simulation<D>, particle: usize) -> AppResult<usize> {
    solver
        .particles()
        .original_index
        .iter()
        .position(|&k| k as usize == particle)
        .ok_or_else(|| {
            AppError::bad_input(format!(
                "fault particle {particle}: the model has {} particles",
                solver.particles().len()
            ))
        })
}

/// Puts the solver back into its state after `good_step` steps: restores the in-memory copy `last_good`
/// (taken at most [`LAST_GOOD_EVERY_STEPS`] steps before) and takes the steps after it again. The solver is
/// deterministic, so this is the state it had.
fn recompute_last_good<S: RunSolver<D>, const D: usize>(
    solver: &mut S,
    last_good: S::State,
    good_step: u64,
) -> Result<(), String> {
    solver.load(last_good).map_err(|e| e.to_string())?;
    while solver.step_count() < good_step {
        solver.step().map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn progress_bar(show: bool, _end: f64) -> Option<indicatif::ProgressBar> {
    if !show {
        return None;
    }
    let bar = indicatif::ProgressBar::new(1000);
    let style = indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}% ETA {eta} {msg}")
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    Some(bar)
}
