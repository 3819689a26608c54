//! What the application reads from a running simulation, whatever its formulation ([`Simulation`]); the
//! solver core ([`crate::core::SphSolver`]) implements it once for every formulation.

use crate::equations::pair::KernelRadii;
use crate::error::SphError;
use crate::kernel::Kernel;
use crate::math::{Real, Vector};
use crate::particles::Particles;
use crate::setup::BodyInfo;

/// What the application reads from a running simulation, whatever its formulation: the state, the step, and
/// the contact forces. Diagnostics, interpolation and outputs work on any implementation.
pub trait Simulation<const D: usize> {
    /// The smoothing kernel.
    type Kernel: Kernel;
    /// The particles; `stress` is the Cauchy stress.
    fn particles(&self) -> &Particles<D>;
    /// The bodies.
    fn bodies(&self) -> &[BodyInfo];
    /// Kernel radii (h is used for interpolation).
    fn radii(&self) -> &KernelRadii;
    /// The smoothing length of each particle where they differ (graded particles), m; `None`: `radii().h` for
    /// all.
    fn smoothing_lengths(&self) -> Option<&[Real]> {
        None
    }
    /// Simulated time, s.
    fn time(&self) -> Real;
    /// Steps taken.
    fn step_count(&self) -> u64;
    /// Advances one step; returns its size.
    fn step(&mut self) -> Result<Real, SphError>;
    /// Contact force on each body, N (N/m in 2D).
    fn contact_forces(&self) -> Vec<Vector<D>>;
    /// The time step without particle motion, s.
    fn nominal_dt(&self) -> Real;
    /// Which particles felt a force from another body in the last step.
    fn in_contact(&self) -> Vec<bool>;
    /// Strain energy of each body as the formulation defines it, J (J/m in 2D): the linear elastic
    /// `sum_i V_i w(sigma_i)` of the particles' stresses (the updated-Lagrangian formulation's Hooke law), or
    /// the total-Lagrangian St Venant-Kirchhoff energy `sum_i V0_i w(F_i)`.
    fn strain_energies(&self) -> Vec<Real>;
    /// Energy held by a formulation's stabilisation (the total-Lagrangian hourglass control), J (J/m in 2D): part
    /// of the conserved total where the stabilisation has a potential; 0 for a formulation without one.
    fn stabilisation_energy(&self) -> Real;
    /// Largest normal contact pressure of the last evaluation, Pa: the surface contact's traction, or for the
    /// particle contacts the largest contact force on one particle over dx^(D-1); 0 without contact.
    fn max_contact_pressure(&self) -> Real;
    /// With a surface contact: the deepest penetration of one body's surface into another's in the last
    /// evaluation (m) and the particle carrying that surface point; `None` for contacts between particles.
    fn surface_penetration(&self) -> Option<(Real, usize)>;
    /// Whether the contact between bodies keeps them apart ([`crate::contact::ContactModel::separates_bodies`]).
    fn contact_separates_bodies(&self) -> bool;
    /// The rigid hubs on their axes ([`crate::motion`]).
    fn hubs(&self) -> &[crate::motion::Hub<D>];
    /// The surface contact's surfaces and their last forces; `None` for the contacts between particles.
    fn contact_surfaces(&self) -> Option<&crate::equations::surface_contact::SurfaceContact<D>>;
}
