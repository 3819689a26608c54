//! What an application's run loop needs of any solver, one trait for every formulation ([`Restartable`]):
//! building it from the settings and bodies, and its complete state at a step boundary (checkpoints, resume,
//! recomputing the last good state after a failure) in the formulation's own checkpoint format.

use crate::checkpoint::{CheckpointError, SolverCheckpoint};
use crate::core::{Formulation, SphSolver};
use crate::error::SphError;
use crate::kernel::Kernel;
use crate::setup::{BodySetup, SolverSettings};
use crate::solver::{UpdatedLagrangian, UpdatedLagrangianSolver};
use crate::total_lagrangian::checkpoint::TlCheckpoint;
use crate::total_lagrangian::{TlSettings, TotalLagrangian, TotalLagrangianSolver};

/// A formulation whose solver can be built and restarted.
pub trait Restartable<const D: usize>: Formulation<D> {
    /// The formulation's name (`solver.formulation` in a case).
    const NAME: &'static str;
    /// The solver's complete state at a step boundary.
    type Checkpoint: Clone;
    /// The solver of `settings` and `bodies`; `tl` are the total-Lagrangian settings, which only that
    /// formulation reads.
    fn build(
        settings: SolverSettings,
        bodies: Vec<BodySetup<D>>,
        tl: TlSettings,
    ) -> Result<SphSolver<Self, D>, SphError>;
    /// The state at the current step boundary.
    fn checkpoint(solver: &SphSolver<Self, D>) -> Self::Checkpoint;
    /// Puts the solver into a saved state (of a solver built from the same settings and bodies).
    fn restore(
        solver: &mut SphSolver<Self, D>,
        ck: Self::Checkpoint,
    ) -> Result<(), CheckpointError>;
    /// The step count of a saved state.
    fn checkpoint_step(ck: &Self::Checkpoint) -> u64;
    /// A saved state in the formulation's byte format.
    fn checkpoint_to_bytes(ck: &Self::Checkpoint) -> Vec<u8>;
    /// Reads a saved state written by [`Restartable::checkpoint_to_bytes`].
    fn checkpoint_from_bytes(bytes: &[u8]) -> Result<Self::Checkpoint, CheckpointError>;
}

/// The checkpoint methods of a formulation whose solver has its own `checkpoint` and `restore`, and whose
/// checkpoint type keeps the core's state and has its own byte format: alike for every formulation.
macro_rules! checkpoint_through_the_solver {
    ($ck:ident<D>) => {
        fn checkpoint(solver: &SphSolver<Self, D>) -> Self::Checkpoint {
            solver.checkpoint()
        }
        fn restore(
            solver: &mut SphSolver<Self, D>,
            ck: Self::Checkpoint,
        ) -> Result<(), CheckpointError> {
            solver.restore(ck)
        }
        fn checkpoint_step(ck: &Self::Checkpoint) -> u64 {
            ck.core.step
        }
        fn checkpoint_to_bytes(ck: &Self::Checkpoint) -> Vec<u8> {
            ck.to_bytes()
        }
        fn checkpoint_from_bytes(bytes: &[u8]) -> Result<Self::Checkpoint, CheckpointError> {
            $ck::from_bytes(bytes)
        }
    };
}

impl<K: Kernel, const D: usize> Restartable<D> for UpdatedLagrangian<K, D> {
    const NAME: &'static str = "updated_lagrangian";
    type Checkpoint = SolverCheckpoint<D>;
    fn build(
        settings: SolverSettings,
        bodies: Vec<BodySetup<D>>,
        _tl: TlSettings,
    ) -> Result<SphSolver<Self, D>, SphError> {
        UpdatedLagrangianSolver::new(settings, bodies)
    }
    checkpoint_through_the_solver!(SolverCheckpoint<D>);
}

impl<K: Kernel, const D: usize> Restartable<D> for TotalLagrangian<K, D> {
    const NAME: &'static str = "total_lagrangian";
    type Checkpoint = TlCheckpoint<D>;
    fn build(
        settings: SolverSettings,
        bodies: Vec<BodySetup<D>>,
        tl: TlSettings,
    ) -> Result<SphSolver<Self, D>, SphError> {
        TotalLagrangianSolver::new(settings, bodies, tl)
    }
    checkpoint_through_the_solver!(TlCheckpoint<D>);
}
