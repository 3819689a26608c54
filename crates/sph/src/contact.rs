//! Contact models between bodies: what a formulation calls to get the contact accelerations, the contact's
//! stable time step, its energy and what the outputs report of it.
//!
//! - [`PenaltyContact`]: penalty springs between particles of different bodies
//!   ([`crate::equations::penalty`]); both formulations. It reads a list of candidate pairs that the formulation
//!   keeps (the updated-Lagrangian neighbour list, or the total-Lagrangian contact list of
//!   [`ContactModel::search_radius`]).
//! - [`SurfaceContactModel`]: surface-to-surface penalty contact with Coulomb friction
//!   ([`crate::equations::surface_contact`]); total-Lagrangian, 2D.
//! - The paper's kernel-radius contact (eq. 13) is not a model of its own: it is the updated-Lagrangian pair sums
//!   across bodies ([`crate::equations::pair::KernelRadii`]), inside that formulation's stages.

use crate::equations::penalty::{penalty_accelerations, penalty_contact_energy, PenaltySettings};
use crate::equations::surface_contact::{SurfaceContact, SurfaceContactSettings};
use crate::equations::FieldsView;
use crate::kernel::Kernel;
use crate::math::{Matrix, Real, Vector};
use crate::neighbours::NeighbourList;
use std::marker::PhantomData;

/// The configuration a contact model reads.
pub struct ContactInput<'a, const D: usize> {
    /// The particle fields.
    pub fields: FieldsView<'a, D>,
    /// Candidate pairs of particles (for the particle-pair contact; others ignore it).
    pub candidates: &'a NeighbourList,
    /// Reference positions X (total-Lagrangian; empty otherwise).
    pub reference: &'a [Vector<D>],
    /// Deformation gradients F (total-Lagrangian; empty otherwise).
    pub deformation: &'a [Matrix<D>],
}

/// A contact between bodies.
pub trait ContactModel<const D: usize> {
    /// The stable time step of the contact, s, from the particles' masses and the Courant number.
    fn stable_time_step(&self, mass: &[Real], cfl: Real) -> Real;
    /// The radius of the search for candidate pairs this contact needs, m; `None`: it needs none.
    fn search_radius(&self) -> Option<Real>;
    /// Writes the contact acceleration of every particle into `out` (zero where there is none); `dt` is the step
    /// just taken (0 outside a step), over which a friction measures the slip.
    fn accelerations(&mut self, input: &ContactInput<'_, D>, dt: Real, out: &mut [Vector<D>]);
    /// Potential energy stored in the contact, J (J/m in 2D).
    fn energy(&self, input: &ContactInput<'_, D>) -> Real;
    /// Largest normal contact pressure of the last evaluation, Pa, given the contact accelerations `contact`.
    fn max_pressure(&self, mass: &[Real], contact: &[Vector<D>]) -> Real;
    /// Which particles touched another body in the last evaluation.
    fn in_contact(&self, contact: &[Vector<D>]) -> Vec<bool>;
    /// The deepest penetration of one body's surface into another's (m) and the particle carrying it; `None`
    /// for a contact without surfaces.
    fn surface_penetration(&self) -> Option<(Real, usize)> {
        None
    }
    /// A surface point found past the far side of another body (m, particle): the step has gone wrong.
    fn passed_through(&self) -> Option<(Real, usize)> {
        None
    }
}

/// The largest contact force on one particle over `dx^(D-1)`, Pa: the pressure of the particle-pair contacts.
pub fn particle_contact_pressure<'a, const D: usize>(
    spacing: Real,
    contact: impl Iterator<Item = &'a Vector<D>>,
    mass: &[Real],
) -> Real {
    let area = spacing.powi(D as i32 - 1);
    contact
        .zip(mass)
        .map(|(a, m)| a.norm() * m / area)
        .fold(0.0, Real::max)
}

/// Penalty springs between particles of different bodies, of kernel `K`.
#[derive(Clone, Copy, Debug)]
pub struct PenaltyContact<K> {
    settings: PenaltySettings,
    spacing: Real,
    kernel: PhantomData<K>,
}

impl<K: Kernel> PenaltyContact<K> {
    /// The contact of `settings` (modulus filled in) on particles of spacing `spacing`.
    pub fn new(settings: PenaltySettings, spacing: Real) -> Self {
        PenaltyContact {
            settings,
            spacing,
            kernel: PhantomData,
        }
    }
}

impl<K: Kernel, const D: usize> ContactModel<D> for PenaltyContact<K> {
    fn stable_time_step(&self, mass: &[Real], cfl: Real) -> Real {
        let min_mass = mass.iter().cloned().fold(Real::INFINITY, Real::min);
        self.settings
            .stable_time_step::<D>(self.spacing, min_mass, cfl)
    }
    fn search_radius(&self) -> Option<Real> {
        Some(self.settings.contact_distance(self.spacing))
    }
    fn accelerations(&mut self, input: &ContactInput<'_, D>, _dt: Real, out: &mut [Vector<D>]) {
        penalty_accelerations::<K, D>(
            &input.fields,
            input.candidates,
            &self.settings,
            self.spacing,
            out,
        );
    }
    fn energy(&self, input: &ContactInput<'_, D>) -> Real {
        penalty_contact_energy(
            &input.fields,
            input.candidates,
            &self.settings,
            self.spacing,
        )
    }
    fn max_pressure(&self, mass: &[Real], contact: &[Vector<D>]) -> Real {
        particle_contact_pressure(self.spacing, contact.iter(), mass)
    }
    fn in_contact(&self, contact: &[Vector<D>]) -> Vec<bool> {
        contact.iter().map(|c| *c != Vector::<D>::zeros()).collect()
    }
}

/// Surface-to-surface contact: the surfaces of every body and the settings.
#[derive(Clone, Debug)]
pub struct SurfaceContactModel<const D: usize> {
    /// The settings, modulus and density filled in.
    pub settings: SurfaceContactSettings,
    /// The surfaces and their state (empty for a model of one body).
    pub surfaces: SurfaceContact<D>,
}

impl<const D: usize> ContactModel<D> for SurfaceContactModel<D> {
    fn stable_time_step(&self, mass: &[Real], cfl: Real) -> Real {
        self.surfaces.stable_time_step(&self.settings, mass, cfl)
    }
    fn search_radius(&self) -> Option<Real> {
        None
    }
    fn accelerations(&mut self, input: &ContactInput<'_, D>, dt: Real, out: &mut [Vector<D>]) {
        let f = &input.fields;
        self.surfaces
            .update_geometry(f.position, input.reference, f.velocity, input.deformation);
        out.fill(Vector::<D>::zeros());
        self.surfaces
            .add_accelerations(&self.settings, f.mass, dt, out);
    }
    fn energy(&self, _input: &ContactInput<'_, D>) -> Real {
        self.surfaces.energy(&self.settings)
    }
    fn max_pressure(&self, _mass: &[Real], _contact: &[Vector<D>]) -> Real {
        self.surfaces.max_pressure()
    }
    fn in_contact(&self, contact: &[Vector<D>]) -> Vec<bool> {
        // The particles beside the contact, not every carrier of their surface points.
        self.surfaces.particles_in_contact(contact.len())
    }
    fn surface_penetration(&self) -> Option<(Real, usize)> {
        let (depth, particle) = self.surfaces.deepest_penetration();
        Some((depth, particle as usize))
    }
    fn passed_through(&self) -> Option<(Real, usize)> {
        self.surfaces
            .passed_through()
            .map(|(depth, particle)| (depth, particle as usize))
    }
}

/// The contact model a solver was set up with: one of the models above, dispatched by value so that its state
/// goes into the checkpoint.
#[derive(Clone, Debug)]
pub enum BodyContact<K, const D: usize> {
    /// Particle-pair penalty springs.
    Penalty(PenaltyContact<K>),
    /// Surface-to-surface contact (boxed: it is much larger than the particle-pair contact).
    Surface(Box<SurfaceContactModel<D>>),
}

impl<K: Kernel, const D: usize> BodyContact<K, D> {
    fn model(&self) -> &dyn ContactModel<D> {
        match self {
            BodyContact::Penalty(m) => m,
            BodyContact::Surface(m) => m.as_ref(),
        }
    }

    fn model_mut(&mut self) -> &mut dyn ContactModel<D> {
        match self {
            BodyContact::Penalty(m) => m,
            BodyContact::Surface(m) => m.as_mut(),
        }
    }

    /// The surfaces of the surface contact; `None` for the particle-pair contact.
    pub fn surfaces(&self) -> Option<&SurfaceContact<D>> {
        match self {
            BodyContact::Surface(m) => Some(&m.surfaces),
            BodyContact::Penalty(_) => None,
        }
    }
}

impl<K: Kernel, const D: usize> ContactModel<D> for BodyContact<K, D> {
    fn stable_time_step(&self, mass: &[Real], cfl: Real) -> Real {
        self.model().stable_time_step(mass, cfl)
    }
    fn search_radius(&self) -> Option<Real> {
        self.model().search_radius()
    }
    fn accelerations(&mut self, input: &ContactInput<'_, D>, dt: Real, out: &mut [Vector<D>]) {
        self.model_mut().accelerations(input, dt, out)
    }
    fn energy(&self, input: &ContactInput<'_, D>) -> Real {
        self.model().energy(input)
    }
    fn max_pressure(&self, mass: &[Real], contact: &[Vector<D>]) -> Real {
        self.model().max_pressure(mass, contact)
    }
    fn in_contact(&self, contact: &[Vector<D>]) -> Vec<bool> {
        self.model().in_contact(contact)
    }
    fn surface_penetration(&self) -> Option<(Real, usize)> {
        self.model().surface_penetration()
    }
    fn passed_through(&self) -> Option<(Real, usize)> {
        self.model().passed_through()
    }
}
