//! Ending a run: a failed run put back into its last good state, an interrupted one checkpointed, the final
//! snapshot and tables, summary.json, case.toml with the status, the figures, and the result or the error.

use super::state::Run;
use super::stepping::Outcome;
use super::RunSolver;
use crate::output::{face_load_file_name, profile_file_name, write_atomic, CHECKPOINT_FILE};
use crate::provenance::write_case_toml;
use crate::record::RunResult;
use crate::{AppError, AppResult};

impl<S: RunSolver<D>, const D: usize> Run<'_, S, D> {
    /// Ends the run that the step loop ended with `outcome`; `last_good` is the loop's last in-memory copy of a
    /// good state.
    pub(super) fn finish(mut self, outcome: Outcome, last_good: S::State) -> AppResult<RunResult> {
        let status = outcome.status();
        let failure_note = self.settle(&outcome, last_good)?;
        self.write_final_outputs(&outcome, &failure_note)?;
        let provenance = self.provenance_now();
        let (summary, driven_pitch_radius) = self.summary(&provenance, &outcome);
        let opts = self.opts;
        let dir = &opts.out_dir;
        let text = serde_json::to_string_pretty(&summary).unwrap_or_default();
        write_atomic(&dir.join("summary.json"), text.as_bytes())?;
        write_case_toml(dir, &self.case, &provenance, Some(status))?;
        let ending = Ending {
            steps: self.solver.step_count(),
            time: self.solver.time(),
            last_snapshot: self.st.rec.pvd.last().map(|e| e.1.clone()),
            pvd_len: self.st.rec.pvd.len(),
            failure_note,
        };
        let figures = self.st.figures;
        let result = RunResult {
            history: self.st.rec.history,
            profiles: self.st.rec.profiles,
            frames: self.st.rec.frames,
            summary,
            driven_pitch_radius,
            spacing: self.case.discretization.spacing,
        };
        if figures && !matches!(outcome, Outcome::Interrupted) {
            crate::report::run_figures(&result, &dir.join("figures"))?;
        }
        ending.result(outcome, result, opts.progress, dir)
    }

    /// Checkpoints an interrupted run; puts a failed one back into its last good state where the failure asks
    /// for it. Returns a note for the failure message when that recomputation fails (empty otherwise).
    fn settle(&mut self, outcome: &Outcome, last_good: S::State) -> AppResult<String> {
        let mut failure_note = String::new();
        match outcome {
            Outcome::Completed => {}
            Outcome::Interrupted => self.write_checkpoint()?,
            Outcome::Failed(f) => {
                if let Some(good_step) = f.recompute_to {
                    if let Err(e) = recompute_last_good(&mut self.solver, last_good, good_step) {
                        failure_note =
                            format!("; the last good state could not be recomputed ({e})");
                    }
                }
            }
        }
        Ok(failure_note)
    }

    /// The snapshot of the final state of a run that did not complete (unless it is already written, or the
    /// state is not the last good one), the tables, and the tooth profiles.
    fn write_final_outputs(&mut self, outcome: &Outcome, failure_note: &str) -> AppResult<()> {
        let dir = &self.opts.out_dir;
        let snapshot_is_current = self
            .st
            .rec
            .pvd
            .last()
            .is_some_and(|(t, _)| t.to_bits() == self.solver.time().to_bits());
        if !snapshot_is_current && failure_note.is_empty() && !matches!(outcome, Outcome::Completed)
        {
            self.st.rec.write_snapshot(&self.solver, dir)?;
        }
        self.st.rec.write_tables(&self.model, dir)?;
        for p in &self.st.rec.profiles {
            write_atomic(
                &dir.join(profile_file_name(p.time)),
                p.table.to_csv().as_bytes(),
            )?;
            if let Some(f) = &p.face_load {
                write_atomic(
                    &dir.join(face_load_file_name(p.time)),
                    f.table().to_csv().as_bytes(),
                )?;
            }
        }
        Ok(())
    }
}

/// Where a run ended, for the messages of a stop or a failure.
struct Ending {
    steps: u64,
    time: f64,
    last_snapshot: Option<String>,
    pvd_len: usize,
    failure_note: String,
}

impl Ending {
    /// The result of a completed run; for an interrupted one, how to continue it (with `progress`) and
    /// [`AppError::Interrupted`]; for a failed one, the failure and where its outputs are.
    fn result(
        self,
        outcome: Outcome,
        result: RunResult,
        progress: bool,
        dir: &std::path::Path,
    ) -> AppResult<RunResult> {
        let Ending {
            steps,
            time,
            last_snapshot,
            pvd_len,
            failure_note,
        } = self;
        match outcome {
            Outcome::Completed => Ok(result),
            Outcome::Interrupted => {
                if progress {
                    eprintln!(
                        "stopped at t = {:.6e} s (step {steps}); outputs so far and {CHECKPOINT_FILE} are in {}; \
                         continue with: gearsph resume {}",
                        time,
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
                time,
                last_snapshot.unwrap_or_else(|| "not written".into()),
                dir.display()
            ))),
        }
    }
}

/// Puts the solver back into its state after `good_step` steps: restores the in-memory copy `last_good`
/// (taken at most [`super::LAST_GOOD_EVERY_STEPS`] steps before) and takes the steps after it again. The solver is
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
