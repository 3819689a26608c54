//! The one place that turns a case's choices into a solver type: the dimension, the kernel and the formulation
//! (the contact between bodies rides in the solver settings, [`sph::SolverSettings::contact`]). `run`,
//! `resume`, `check`, `bench --case` and `mesh` all reach their solver through it.

use crate::case::{Case, Dimension, FormulationChoice, KernelChoice};
use crate::model::Model;
use crate::AppResult;
use sph::checkpoint::CheckpointError;
use sph::particles::Particles;
use sph::solver::UpdatedLagrangian;
use sph::total_lagrangian::TotalLagrangian;
use sph::{CubicSpline, Kernel, Restartable, Simulation, SphError, SphSolver, WendlandC2};

/// What the run loop needs of a solver besides [`Simulation`]: building it from a model, its complete state
/// (checkpoints, resume, recomputing the last good state after a failure) and the particles, for injected
/// faults. Implemented once, for the solver of every formulation ([`sph::Restartable`]).
pub trait RunSolver<const D: usize>: Simulation<D> + Sized {
    /// The solver's complete state at a step boundary.
    type State: Clone;
    /// The formulation's name (`solver.formulation`).
    const FORMULATION_NAME: &'static str;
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

impl<F: Restartable<D>, const D: usize> RunSolver<D> for SphSolver<F, D> {
    type State = F::Checkpoint;
    const FORMULATION_NAME: &'static str = F::NAME;
    fn build(model: &Model<D>) -> Result<Self, SphError> {
        F::build(
            model.settings.clone(),
            model.bodies.clone(),
            model.total_lagrangian.unwrap_or_default(),
        )
    }
    fn save(&self) -> Self::State {
        F::checkpoint(self)
    }
    fn saved_step(state: &Self::State) -> u64 {
        F::checkpoint_step(state)
    }
    fn load(&mut self, state: Self::State) -> Result<(), CheckpointError> {
        F::restore(self, state)
    }
    fn state_to_bytes(state: &Self::State) -> Vec<u8> {
        F::checkpoint_to_bytes(state)
    }
    fn state_from_bytes(bytes: &[u8]) -> Result<Self::State, CheckpointError> {
        F::checkpoint_from_bytes(bytes)
    }
    fn particles_mut(&mut self) -> &mut Particles<D> {
        SphSolver::particles_mut(self)
    }
}

/// Work generic over a solver type, done by [`with_solver`] with the case's.
pub trait WithSolver {
    /// What the work gives.
    type Output;
    /// The work with solver `S` of dimension `D`.
    fn with<S: RunSolver<D>, const D: usize>(self) -> AppResult<Self::Output>;
}

/// Work generic over a kernel, done by [`with_kernel`] with the case's.
pub trait WithKernel {
    /// What the work gives.
    type Output;
    /// The work with kernel `K`.
    fn with<K: Kernel>(self) -> AppResult<Self::Output>;
}

/// Does `work` with the case's kernel (`discretization.kernel`).
pub fn with_kernel<W: WithKernel>(case: &Case, work: W) -> AppResult<W::Output> {
    match case.discretization.kernel {
        KernelChoice::CubicSpline => work.with::<CubicSpline>(),
        KernelChoice::WendlandC2 => work.with::<WendlandC2>(),
    }
}

/// Does `work` with the solver of the case's dimension, kernel and formulation.
pub fn with_solver<W: WithSolver>(case: &Case, work: W) -> AppResult<W::Output> {
    struct ByKernel<W> {
        dimension: Dimension,
        formulation: FormulationChoice,
        work: W,
    }
    impl<W: WithSolver> WithKernel for ByKernel<W> {
        type Output = W::Output;
        fn with<K: Kernel>(self) -> AppResult<W::Output> {
            use FormulationChoice::{TotalLagrangian as Tl, UpdatedLagrangian as Ul};
            match (self.dimension, self.formulation) {
                (Dimension::Two, Ul) => {
                    self.work.with::<SphSolver<UpdatedLagrangian<K, 2>, 2>, 2>()
                }
                (Dimension::Two, Tl) => self.work.with::<SphSolver<TotalLagrangian<K, 2>, 2>, 2>(),
                (Dimension::Three, Ul) => {
                    self.work.with::<SphSolver<UpdatedLagrangian<K, 3>, 3>, 3>()
                }
                (Dimension::Three, Tl) => {
                    self.work.with::<SphSolver<TotalLagrangian<K, 3>, 3>, 3>()
                }
            }
        }
    }
    let by_kernel = ByKernel {
        dimension: case.domain.dimension,
        formulation: case.solver.formulation,
        work,
    };
    with_kernel(case, by_kernel)
}
