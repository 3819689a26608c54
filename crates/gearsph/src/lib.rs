//! gearsph: SPH simulation of gear meshing impact (Imin & Geni 2014 and beyond).
//!
//! The library holds the whole application so that tests call it directly; `main` is one call to [`cli::main`].
#![warn(missing_docs)]

pub mod case;
pub mod checkpoint;
pub mod cli;
pub mod commands;
pub mod error;
pub mod face_load;
pub mod failure;
pub mod field_frame;
pub mod figures;
pub mod gear_stress;
pub mod mesh;
pub mod model;
pub mod output;
pub mod probes;
pub mod provenance;
pub mod record;
pub mod report;
pub mod run;
pub mod solver_choice;
pub mod surfaces;
pub mod threads;
pub mod vtk;

pub use error::{AppError, AppResult};
