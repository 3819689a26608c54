//! An SPH solver for linear elastic solids, generic over dimension (2, 3): the updated-Lagrangian scheme of
//! Imin & Geni (2014) with its printing errors corrected, corrective SPH, the Jaumann stress rate, Monaghan
//! artificial viscosity and artificial stress, and contact between bodies through per-body-pair kernel radii.
//!
//! It knows nothing of gears. Set up bodies with [`solver::BodySetup`], create a [`solver::Solver`], call
//! [`solver::Solver::step`], read the fields with [`solver::Solver::particles`] and the helpers in
//! [`diagnostics`] and [`interpolate`].
#![warn(missing_docs)]

pub mod checkpoint;
pub mod contact;
pub mod core;
pub mod diagnostics;
pub mod equations;
pub mod error;
mod integrator;
pub mod interpolate;
pub mod kernel;
pub mod material;
pub mod math;
pub mod motion;
pub mod neighbours;
pub mod particles;
mod setup;
pub mod simulation;
pub mod solver;
pub mod timestep;
pub mod total_lagrangian;

pub use core::{Formulation, SphSolver};
pub use error::SphError;
pub use kernel::{CubicSpline, Kernel, WendlandC2};
pub use material::{ElasticMaterial, StressState};
pub use math::{Matrix, Real, Vector};
pub use simulation::Simulation;
pub use solver::{BodySetup, SolverSettings, UpdatedLagrangianSolver};
