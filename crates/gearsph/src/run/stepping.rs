//! The step loop: at each step boundary the outputs that are due (history row, snapshot, tooth profiles,
//! checkpoint), the checks that end a run (interpenetration, a stop, the end time), the in-memory copy of the
//! last good state, and the faults injected on purpose; then the step.

use super::state::Run;
use super::{
    Fault, RunProgress, RunSolver, BODY_DISTANCE_SEARCH_SPACINGS, LAST_GOOD_EVERY_STEPS,
    PROGRESS_EVERY_STEPS, TIME_SLACK,
};
use crate::failure::{
    interpenetration, solver_failure, surface_interpenetration, Failure, INTERPENETRATION_SPACINGS,
};
use crate::gear_stress::fillet_storage;
use crate::{AppError, AppResult};
use sph::diagnostics::{contact_width, min_interbody_distance};
use sph::Simulation;
use std::sync::atomic::Ordering;

/// How a run loop ended.
pub(super) enum Outcome {
    /// The end time was reached.
    Completed,
    /// Stopped by the user (Ctrl-C) or by [`super::RunControl::stop_at_time`].
    Interrupted,
    /// The simulation failed.
    Failed(Failure),
}

impl Outcome {
    /// The `status` of summary.json and case.toml.
    pub(super) fn status(&self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::Interrupted => "interrupted",
            Outcome::Failed(_) => "failed",
        }
    }
}

impl<S: RunSolver<D>, const D: usize> Run<'_, S, D> {
    /// Steps until the end time, a stop or a failure. Each output is taken at the first step at or after its
    /// time; the dt is not shortened to hit it exactly. Returns how the loop ended and the last in-memory copy
    /// of a good state (taken every [`LAST_GOOD_EVERY_STEPS`] steps), from which a failed run is recomputed.
    pub(super) fn step_loop(&mut self) -> AppResult<(Outcome, S::State)> {
        let end = self.case.solver.end_time;
        let bar = progress_bar(self.opts.progress, end);
        let fillets = fillet_storage(&self.solver, &self.model);
        // On resuming, the outputs of the checkpoint's step boundary were recorded before it was written.
        let mut skip_record = self.resumed;
        let mut last_good = self.solver.save();
        let first_step = self.solver.step_count();
        let outcome = loop {
            let t = self.solver.time();
            if let Some(Fault::Displace { step, particle, by }) = self.control.fault {
                if self.solver.step_count() == step {
                    let i = storage_index(&self.solver, particle)?;
                    let x = &mut self.solver.particles_mut().position[i];
                    for (k, c) in x.iter_mut().enumerate() {
                        *c += by[k];
                    }
                }
            }
            if !skip_record {
                if let Some(failure) = self.record_due(t, &fillets)? {
                    break Outcome::Failed(failure);
                }
            }
            skip_record = false;
            if t >= end * (1.0 - 1e-12) {
                break Outcome::Completed;
            }
            self.checkpoint_if_due(t)?;
            if self.stop_requested(t) {
                break Outcome::Interrupted;
            }
            if self.solver.step_count() % LAST_GOOD_EVERY_STEPS == 0
                && self.solver.step_count() != S::saved_step(&last_good)
            {
                last_good = self.solver.save();
            }
            if let Some(Fault::NanStress { step, particle }) = self.control.fault {
                if self.solver.step_count() == step {
                    let i = storage_index(&self.solver, particle)?;
                    self.solver.particles_mut().stress[i][(0, 0)] = f64::NAN;
                }
            }
            let good = (self.solver.step_count(), self.solver.time());
            if let Err(e) = self.solver.step() {
                break Outcome::Failed(solver_failure(&e, good, &self.names));
            }
            if self.solver.step_count() % PROGRESS_EVERY_STEPS == 0 {
                let progress = self.progress(first_step);
                if let Some(b) = &bar {
                    show_progress(b, &progress);
                }
                if let Some(hook) = &self.control.progress {
                    (hook.0)(progress);
                }
            }
        };
        if let Some(b) = &bar {
            b.finish_and_clear();
        }
        Ok((outcome, last_good))
    }

    /// Records the outputs due at time `t`: a history row, a snapshot, the tooth profiles. The interpenetration
    /// found with a history row ends the run: with the surface contact the surfaces, not the particles, must
    /// not pass through each other (particles of lattice bodies may lie closer to their exact surface than
    /// dx/2).
    fn record_due(&mut self, t: f64, fillets: &[Vec<usize>]) -> AppResult<Option<Failure>> {
        let dx = self.spacing();
        let dir = &self.opts.out_dir;
        let search = BODY_DISTANCE_SEARCH_SPACINGS * dx;
        if t >= self.st.next_history - TIME_SLACK {
            let distance = if self.solver.bodies().len() > 1 {
                min_interbody_distance(&self.solver, search)
            } else {
                search
            };
            let width = contact_width(&self.solver, 1, dx);
            self.st.rec.record_history(
                &self.solver,
                &mut self.probes,
                self.model.gear.as_ref(),
                distance,
                width,
                fillets,
            );
            self.st.next_history += self.case.output.history_interval;
            match self.solver.surface_penetration() {
                Some((depth, particle)) if depth > INTERPENETRATION_SPACINGS * dx => {
                    return Ok(Some(surface_interpenetration(
                        &self.solver,
                        &self.names,
                        dx,
                        depth,
                        particle,
                    )));
                }
                // Without a contact (`solver.contact = "none"`) bodies may pass through each other.
                None if self.solver.contact_separates_bodies()
                    && distance < INTERPENETRATION_SPACINGS * dx =>
                {
                    return Ok(Some(interpenetration(
                        &self.solver,
                        &self.names,
                        dx,
                        search,
                    )));
                }
                _ => {}
            }
        }
        if t >= self.st.next_snapshot - TIME_SLACK {
            self.st.rec.write_snapshot(&self.solver, dir)?;
            self.st.next_snapshot += self.case.output.snapshot_interval;
            self.st.rec.write_tables(&self.model, dir)?;
        }
        while self.st.next_profile < self.profile_times.len()
            && t >= self.profile_times[self.st.next_profile] - TIME_SLACK
        {
            if let Some(g) = &self.model.gear {
                self.st.rec.record_profile(
                    &self.solver,
                    g,
                    self.profile_times[self.st.next_profile],
                );
            }
            self.st.next_profile += 1;
        }
        Ok(None)
    }

    /// Writes a checkpoint (and the tables it refers to) when one is due at time `t`.
    fn checkpoint_if_due(&mut self, t: f64) -> AppResult<()> {
        if let Some(iv) = self.st.checkpoint_interval {
            if t >= self.st.next_checkpoint - TIME_SLACK {
                while self.st.next_checkpoint <= t + TIME_SLACK {
                    self.st.next_checkpoint += iv;
                }
                self.write_checkpoint()?;
                self.st.rec.write_tables(&self.model, self.dir())?;
            }
        }
        Ok(())
    }

    /// Whether the run is to stop at time `t`: the stop flag is set, or the stop time is reached.
    fn stop_requested(&self, t: f64) -> bool {
        self.control
            .stop
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
            || self
                .control
                .stop_at_time
                .is_some_and(|ts| t >= ts - TIME_SLACK)
    }

    /// How far the run has got, with the throughput since `first_step` (this segment's first).
    fn progress(&self, first_step: u64) -> RunProgress {
        RunProgress {
            time: self.solver.time(),
            end_time: self.case.solver.end_time,
            steps: self.solver.step_count(),
            particle_steps_per_second: self.particles as f64
                * (self.solver.step_count() - first_step) as f64
                / self.segment.elapsed().as_secs_f64(),
        }
    }
}

/// The simulated time and the throughput on the progress bar.
fn show_progress(b: &indicatif::ProgressBar, p: &RunProgress) {
    b.set_position((p.time / p.end_time * 1000.0) as u64);
    b.set_message(format!(
        "t = {:.2} us, {:.2e} particle-steps/s",
        p.time * 1e6,
        p.particle_steps_per_second
    ));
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

/// A progress bar over the simulated time, in thousandths of the end time, when `show`.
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
