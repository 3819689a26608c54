//! What a run holds while it goes: the case as run, the model, the solver, the probes, the recorder state, and
//! the wall clock of this segment; and what saving it takes (the provenance as of now, `checkpoint.bin`).

use super::{RunControl, RunOptions, RunSolver};
use crate::case::Case;
use crate::checkpoint as ckpt;
use crate::model::Model;
use crate::output::{write_atomic, CHECKPOINT_FILE};
use crate::probes::Probe;
use crate::provenance::{unix_seconds, Provenance};
use crate::record::RunState;
use crate::AppResult;
use sph::Kernel;
use std::path::Path;
use std::time::Instant;

/// A run in progress, from its set-up (or resume) to its end.
pub(super) struct Run<'a, S: RunSolver<D>, const D: usize> {
    /// The case, with what each probe follows chosen (as case.toml and the checkpoint's fingerprint say it).
    pub(super) case: Case,
    pub(super) opts: &'a RunOptions,
    pub(super) control: &'a RunControl,
    pub(super) model: Model<D>,
    pub(super) solver: S,
    pub(super) probes: Vec<Probe<D>>,
    /// Everything besides the solver that determines the later outputs.
    pub(super) st: RunState<D>,
    /// When this segment (the first run or a resume) started.
    pub(super) segment: Instant,
    /// The case's fingerprint, which a checkpoint must match.
    pub(super) fingerprint: u32,
    /// Body names, in the model's order.
    pub(super) names: Vec<String>,
    /// Particles of the model.
    pub(super) particles: usize,
    /// `output.profile_times`, sorted.
    pub(super) profile_times: Vec<f64>,
    /// Whether this segment continues from a checkpoint.
    pub(super) resumed: bool,
}

impl<S: RunSolver<D>, const D: usize> Run<'_, S, D> {
    /// The output directory.
    pub(super) fn dir(&self) -> &Path {
        &self.opts.out_dir
    }

    /// The particle spacing, m.
    pub(super) fn spacing(&self) -> f64 {
        self.case.discretization.spacing
    }

    /// The run's provenance as of now: wall time including this segment, the current segment's end time.
    pub(super) fn provenance_now(&self) -> Provenance {
        provenance_now(&self.st, &self.segment)
    }

    /// Writes `checkpoint.bin` atomically: the run state, its provenance as of now, and the solver's state.
    pub(super) fn write_checkpoint(&self) -> AppResult<()> {
        let bytes = ckpt::encode(
            &self.st,
            &self.provenance_now(),
            &S::state_to_bytes(&self.solver.save()),
            self.fingerprint,
            <S::Kernel as Kernel>::NAME,
        );
        write_atomic(&self.dir().join(CHECKPOINT_FILE), &bytes)
    }
}

/// The provenance of `st` as of now, `segment` being the start of the current segment.
fn provenance_now<const D: usize>(st: &RunState<D>, segment: &Instant) -> Provenance {
    let mut p = st.provenance.clone();
    p.wall_time_s += segment.elapsed().as_secs_f64();
    if let Some(s) = p.resumed.last_mut() {
        s.ended_unix_s = unix_seconds();
    }
    p
}
