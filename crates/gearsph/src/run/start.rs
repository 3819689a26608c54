//! Setting a run up: the model and its solver, and the run state, either fresh (in a prepared output directory)
//! or continued from a checkpoint.

use super::state::Run;
use super::{build_solver, long_run_warning, RunControl, RunOptions, RunSolver};
use crate::case::Case;
use crate::checkpoint as ckpt;
use crate::model::Model;
use crate::output::{prepare_dir, Table, CHECKPOINT_FILE};
use crate::probes;
use crate::provenance::{unix_seconds, write_case_toml, Provenance, Segment};
use crate::record::{history_columns, probe_columns, Peak, Recorder, RunState};
use crate::{AppError, AppResult};
use sph::Kernel;
use std::path::Path;
use std::time::Instant;

/// When this segment starts, and with how many worker threads.
#[derive(Clone, Copy)]
struct SegmentStart {
    unix_s: f64,
    threads: usize,
}

impl<'a, S: RunSolver<D>, const D: usize> Run<'a, S, D> {
    /// Builds the model and its solver and sets up the run state: fresh, or from `checkpoint` (the bytes of
    /// the output directory's `checkpoint.bin`); writes case.toml.
    pub(super) fn start(
        case: &Case,
        opts: &'a RunOptions,
        control: &'a RunControl,
        checkpoint: Option<&[u8]>,
    ) -> AppResult<Self> {
        let segment = Instant::now();
        let start = SegmentStart {
            unix_s: unix_seconds(),
            threads: rayon::current_num_threads(),
        };
        if let Some(iv) = control.checkpoint_interval {
            if !(iv > 0.0 && iv.is_finite()) {
                return Err(AppError::bad_input(format!(
                    "--checkpoint-interval {iv}: give a positive number of seconds of simulated time"
                )));
            }
        }
        let (model, mut solver, probes) = build_solver::<S, D>(case)?;
        let case = probes::with_choices(case, &probes);
        let fingerprint = ckpt::case_fingerprint(&case);
        let names: Vec<String> = model.bodies.iter().map(|b| b.name.clone()).collect();
        let particles = solver.particles().len();
        let mut profile_times: Vec<f64> = case.output.profile_times.clone();
        profile_times.sort_by(f64::total_cmp);
        let st = match checkpoint {
            None => fresh_state(opts, control, &model, &names, start)?,
            Some(bytes) => resume_state(&mut solver, bytes, opts, fingerprint, start)?,
        };
        let run = Run {
            case,
            opts,
            control,
            model,
            solver,
            probes,
            st,
            segment,
            fingerprint,
            names,
            particles,
            profile_times,
            resumed: checkpoint.is_some(),
        };
        if opts.progress && !run.resumed {
            let estimate =
                (run.case.solver.end_time / run.solver.nominal_dt()).ceil() * particles as f64;
            if let Some(w) = long_run_warning(estimate) {
                eprintln!("warning: {w}");
            }
        }
        write_case_toml(run.dir(), &run.case, &run.provenance_now(), None)?;
        Ok(run)
    }
}

/// The state of a new run, in a prepared output directory: empty tables, every output due at time 0.
fn fresh_state<const D: usize>(
    opts: &RunOptions,
    control: &RunControl,
    model: &Model<D>,
    names: &[String],
    start: SegmentStart,
) -> AppResult<RunState<D>> {
    prepare_dir(&opts.out_dir, opts.force)?;
    Ok(RunState::<D> {
        rec: Recorder {
            history: Table::new(history_columns(names, D, model.gear.as_ref())),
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
            threads: start.threads,
            started_unix_s: start.unix_s,
            wall_time_s: 0.0,
            resumed: Vec::new(),
        },
    })
}

/// The state of the run a checkpoint continues: the solver put into its saved state, this segment added to
/// the provenance, and the output directory cleaned of what was written after the checkpoint.
fn resume_state<S: RunSolver<D>, const D: usize>(
    solver: &mut S,
    bytes: &[u8],
    opts: &RunOptions,
    fingerprint: u32,
    start: SegmentStart,
) -> AppResult<RunState<D>> {
    let dir = &opts.out_dir;
    let path = dir.join(CHECKPOINT_FILE);
    let kernel_name = <S::Kernel as Kernel>::NAME;
    let (mut state, saved) = ckpt::decode::<D>(bytes, &path, fingerprint, kernel_name)?;
    let saved = S::state_from_bytes(&saved)
        .map_err(|e| AppError::bad_input(format!("{}: {e}; rerun the case", path.display())))?;
    solver
        .load(saved)
        .map_err(|e| AppError::bad_input(format!("{}: {e}", path.display())))?;
    state.provenance.resumed.push(Segment {
        command_line: opts.command_line.clone(),
        threads: start.threads,
        started_unix_s: start.unix_s,
        ended_unix_s: start.unix_s,
        from_time_s: solver.time(),
        from_step: solver.step_count(),
    });
    state.figures &= opts.figures;
    clean_for_resume(dir, state.rec.pvd.len())?;
    Ok(state)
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
