//! An SPH solver for linear elastic solids, generic over dimension (2, 3), that knows nothing of gears.
//!
//! One solver core ([`core`]: the shared state, the kick-drift-kick leapfrog) with three plug-in points:
//! - the formulation ([`Formulation`]): the updated-Lagrangian scheme of Imin & Geni (2014) with its printing
//!   errors corrected ([`solver`]: corrective SPH, the Jaumann stress rate, Monaghan artificial viscosity and
//!   artificial stress), or total-Lagrangian SPH ([`total_lagrangian`]);
//! - the contact between bodies ([`contact`]): the paper's per-body-pair kernel radii (eq. 13, a filter of the
//!   pairs across bodies), particle-pair penalty springs, surface-to-surface penalty contact, or none;
//! - rigid motions ([`motion`]): hubs on fixed axes.
//!
//! Set up bodies with [`BodySetup`] and the settings with [`SolverSettings`] (its `contact` a [`Contact`]),
//! create an [`UpdatedLagrangianSolver`] or a [`total_lagrangian::TotalLagrangianSolver`], call `step`, read
//! the fields with `particles` and the helpers in [`diagnostics`] and [`interpolate`].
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
pub mod restart;
mod setup;
pub mod simulation;
pub mod solver;
pub mod statics;
pub mod timestep;
pub mod total_lagrangian;

pub use contact::Contact;
pub use core::{Formulation, SphSolver};
pub use error::SphError;
pub use kernel::{CubicSpline, Kernel, WendlandC2};
pub use material::{ElasticMaterial, StressState};
pub use math::{Matrix, Real, Vector};
pub use restart::Restartable;
pub use simulation::Simulation;
pub use solver::{BodySetup, SolverSettings, UpdatedLagrangianSolver};
