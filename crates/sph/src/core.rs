//! The solver core that every formulation shares: the particles, bodies, clock and rigid motions
//! ([`Core`]), the kick-drift-kick leapfrog ([`SphSolver::step`]) and the one implementation of
//! [`Simulation`] that the application reads.
//!
//! A formulation ([`Formulation`]: the updated-Lagrangian [`crate::solver::UpdatedLagrangian`], the
//! total-Lagrangian [`crate::total_lagrangian::TotalLagrangian`]) says how the accelerations follow from the
//! configuration; the core integrates them. One step:
//! 1. `v += dt/2 a` (hubs: `omega += dt/2 (T + T_r) / J`, their members get the rigid velocity),
//! 2. `x += dt v` for every particle not held (hubs: `theta += dt omega`, their members placed rigidly),
//! 3. the formulation's evaluation at the new positions ([`Formulation::evaluate`]), then the hubs' reaction
//!    torques from the new accelerations,
//! 4. `v += dt/2 a`, and the check that every field is finite.
//!
//! Kick-drift-kick is velocity Verlet: second order, time reversible and symplectic for the conservative part
//! of the equations, at one evaluation per step. The step size is the CFL and acceleration criteria of
//! [`TimeStepControl`], capped by the contact's stable step.

use crate::contact::{
    build_contact, ContactBody, ContactContext, ContactInput, ContactModel, NoContact,
    ReferenceGeometry,
};
use crate::equations::constitutive::invariants;
use crate::equations::pair::KernelRadii;
use crate::equations::surface_contact::{SurfaceChain, SurfaceMesh};
use crate::equations::FieldsView;
use crate::error::{FailureSite, SphError};
use crate::integrator;
use crate::kernel::Kernel;
use crate::math::{Matrix, Real, Vector};
use crate::motion::{Hub, Motion};
use crate::neighbours::NeighbourList;
use crate::particles::Particles;
use crate::setup::{BodyInfo, Setup, SolverSettings};
use crate::simulation::Simulation;
use crate::timestep::TimeStepControl;
use rayon::prelude::*;

/// The state every formulation shares. Crate-visible for the formulations and their checkpoints.
pub struct Core<const D: usize> {
    pub(crate) settings: SolverSettings,
    pub(crate) radii: KernelRadii,
    pub(crate) bodies: Vec<BodyInfo>,
    /// P-wave speed of each body, m/s.
    pub(crate) sound_speed: Vec<Real>,
    pub(crate) particles: Particles<D>,
    pub(crate) clock: TimeStepControl,
    /// The contact between bodies ([`crate::contact`]), built from the settings' [`crate::contact::Contact`];
    /// no contact for a model of one body.
    pub(crate) contact: Box<dyn ContactModel<D>>,
    /// The stable step of the contact between bodies (infinite without one), s; set once.
    pub(crate) contact_dt: Real,
    /// The rigid hubs on their axes ([`crate::motion`]); held particles are the particles' `fixed` flags.
    pub(crate) hubs: Vec<Hub<D>>,
    /// The particles whose velocity along z is held at zero ([`crate::BodySetup::held_along_z`]).
    pub(crate) held_along_z: Vec<u32>,
    pub(crate) time: Real,
    pub(crate) step: u64,
}

impl<const D: usize> Core<D> {
    /// The core of a set-up: its contact model built from the settings' contact, with the bodies' contact
    /// surfaces (`surfaces[b]`, 2D chains, and `meshes[b]`, 3D triangles, indices into body b's particles, of
    /// `body_sizes[b]`) and, for the
    /// total-Lagrangian formulation, its reference configuration; and the rigid hubs.
    pub(crate) fn new(
        setup: Setup<D>,
        surfaces: &[Vec<SurfaceChain<D>>],
        meshes: &[Vec<SurfaceMesh<D>>],
        body_sizes: &[usize],
        reference: Option<ReferenceGeometry<'_, D>>,
        hubs: Vec<Hub<D>>,
    ) -> Result<Self, SphError> {
        let contact: Box<dyn ContactModel<D>> = match setup.bodies.len() > 1 {
            true => {
                let bodies: Vec<ContactBody<'_>> = setup
                    .bodies
                    .iter()
                    .map(|b| ContactBody {
                        name: &b.name,
                        modulus: b.material.density * b.sound_speed * b.sound_speed,
                        density: b.material.density,
                    })
                    .collect();
                let ctx = ContactContext {
                    spacing: setup.settings.spacing,
                    radii: setup.radii,
                    bodies: &bodies,
                    particles: &setup.particles,
                    surfaces,
                    meshes,
                    body_sizes,
                    graded: setup.graded,
                    reference,
                };
                build_contact(setup.settings.contact.spec(), &ctx)?
            }
            false => Box::new(NoContact),
        };
        let contact_dt = match setup.bodies.len() > 1 {
            true => contact.stable_time_step(&setup.particles.mass, setup.settings.cfl),
            false => Real::INFINITY,
        };
        Ok(Core {
            settings: setup.settings,
            radii: setup.radii,
            bodies: setup.bodies,
            sound_speed: setup.sound_speed,
            particles: setup.particles,
            clock: setup.clock,
            contact,
            contact_dt,
            hubs,
            held_along_z: setup.held_along_z,
            time: 0.0,
            step: 0,
        })
    }

    /// The particle fields the equations read.
    pub(crate) fn fields(&self) -> FieldsView<'_, D> {
        FieldsView::of(&self.particles)
    }

    /// The contact accelerations of every particle at the current configuration into `out`, by the contact
    /// model; `candidates`, `reference` and `deformation` as the model's [`ContactInput`] takes them.
    pub(crate) fn contact_accelerations(
        &mut self,
        candidates: &NeighbourList,
        reference: &[Vector<D>],
        deformation: &[Matrix<D>],
        dt: Real,
        out: &mut [Vector<D>],
    ) {
        let input = ContactInput {
            fields: FieldsView::of(&self.particles),
            candidates,
            reference,
            deformation,
        };
        self.contact.accelerations(&input, dt, out);
    }

    /// Where and when particle `i` failed.
    pub(crate) fn site(&self, i: usize) -> FailureSite {
        integrator::failure_site(&self.particles, i, self.step, self.time)
    }

    /// Puts every hub's particles where its angle and angular velocity say.
    pub(crate) fn place_hubs(&mut self) {
        for hub in &self.hubs {
            hub.place(&mut self.particles);
        }
    }

    /// The reaction torque on every hub from the accelerations of the last evaluation.
    pub(crate) fn measure_hub_reactions(
        &mut self,
        acceleration: &(dyn Fn(usize) -> Vector<D> + Sync),
    ) {
        for hub in &mut self.hubs {
            hub.measure(&self.particles, acceleration);
        }
    }

    /// The largest P-wave speed, m/s.
    fn max_sound_speed(&self) -> Real {
        self.sound_speed.iter().cloned().fold(0.0, Real::max)
    }
}

/// How the accelerations follow from the configuration: the equations of one SPH formulation. The core
/// ([`SphSolver`]) owns the shared state and the contact model, and integrates; a formulation asks the core's
/// contact model for the contact accelerations of each evaluation ([`Core::contact_accelerations`]) and for
/// the pairs across bodies it may admit into its own sums ([`ContactModel::pair_filter`]).
pub trait Formulation<const D: usize>: Sized + Sync {
    /// The smoothing kernel.
    type Kernel: Kernel;
    /// What the check after a step reports when a density is not finite and positive.
    const NON_FINITE_DENSITY: &'static str;
    /// Total acceleration of particle `i` from the last evaluation, m/s^2.
    fn acceleration(&self, i: usize) -> Vector<D>;
    /// The part of it from other bodies (contact), m/s^2.
    fn contact_acceleration(&self, i: usize) -> Vector<D>;
    /// The largest displacement a particle may make in one step, m: its smallest smoothing length.
    fn displacement_limit(&self, core: &Core<D>) -> Real;
    /// The evaluation of a step at the drifted positions (half-step velocities): the neighbour or contact
    /// search when due, the formulation's stages and the accelerations; `dt` is the step being taken. An error
    /// stops the step before the second kick.
    fn evaluate(&mut self, core: &mut Core<D>, dt: Real) -> Result<(), SphError>;
    /// Recomputes the searches, stages and accelerations after the particles were changed directly.
    fn refresh(&mut self, core: &mut Core<D>);
    /// The smoothing length of each particle where they differ (graded particles), m.
    fn smoothing_lengths(&self) -> Option<&[Real]> {
        None
    }
    /// Strain energy of each body as the formulation defines it, J (J/m in 2D); by default the linear elastic
    /// energy of the particles' stresses ([`linear_strain_energies`]).
    fn strain_energies(&self, core: &Core<D>) -> Vec<Real> {
        linear_strain_energies(core)
    }
    /// Energy held by the formulation's stabilisation, J (J/m in 2D); 0 without one.
    fn stabilisation_energy(&self, _core: &Core<D>) -> Real {
        0.0
    }
}

/// `sum_i V_i w(sigma_i)` per body: the linear elastic strain energy of the particles' stresses, J (J/m in 2D).
pub fn linear_strain_energies<const D: usize>(core: &Core<D>) -> Vec<Real> {
    let p = &core.particles;
    let mut out = vec![0.0; core.bodies.len()];
    for i in 0..p.len() {
        let b = p.body[i] as usize;
        let (ss, tr) = invariants(&p.stress[i], p.stress_zz[i]);
        out[b] += p.volume(i) * core.bodies[b].material.strain_energy_density(ss, tr);
    }
    out
}

/// An SPH solver: the shared core and one formulation. [`crate::UpdatedLagrangianSolver`] and
/// [`crate::total_lagrangian::TotalLagrangianSolver`] are its two instances.
pub struct SphSolver<F, const D: usize> {
    pub(crate) core: Core<D>,
    pub(crate) formulation: F,
}

impl<F: Formulation<D>, const D: usize> SphSolver<F, D> {
    /// Advances one time step; returns the step size taken.
    pub fn step(&mut self) -> Result<Real, SphError> {
        let dt = self.next_dt();
        let core = &self.core;
        if dt.is_nan() || dt < core.clock.floor() {
            return Err(SphError::TimeStepCollapsed {
                dt,
                floor: core.clock.floor(),
                step: core.step,
                time: core.time,
            });
        }
        self.kick(0.5 * dt);
        self.drift(dt)?;
        self.evaluate(dt)?;
        self.kick(0.5 * dt);
        self.core.time += dt;
        self.core.step += 1;
        let core = &self.core;
        integrator::check_finite(&core.particles, core.step, core.time, F::NON_FINITE_DENSITY)?;
        Ok(dt)
    }

    /// The formulation's evaluation and the hubs' reaction torques.
    fn evaluate(&mut self, dt: Real) -> Result<(), SphError> {
        let result = self.formulation.evaluate(&mut self.core, dt);
        self.measure_hub_reactions();
        result
    }

    fn measure_hub_reactions(&mut self) {
        let f = &self.formulation;
        self.core.measure_hub_reactions(&|i| f.acceleration(i));
    }

    fn kick(&mut self, dt: Real) {
        let f = &self.formulation;
        let p = &mut self.core.particles;
        integrator::kick(p, dt, |i| f.acceleration(i));
        for &i in &self.core.held_along_z {
            p.velocity[i as usize][D - 1] = 0.0;
        }
        for hub in &mut self.core.hubs {
            hub.kick(dt, p);
        }
    }

    fn drift(&mut self, dt: Real) -> Result<(), SphError> {
        let h = self.formulation.displacement_limit(&self.core);
        let moved = integrator::drift(&mut self.core.particles, dt, h);
        for hub in &mut self.core.hubs {
            hub.drift(dt);
        }
        self.core.place_hubs();
        match moved {
            Some((i, d)) => Err(SphError::MovedTooFar {
                displacement: d,
                h,
                site: self.core.site(i),
            }),
            None => Ok(()),
        }
    }

    /// The time step the next call to [`SphSolver::step`] will take: the CFL and acceleration criteria of
    /// [`TimeStepControl`] on the particles not held, and the contact's stable step.
    pub fn next_dt(&self) -> Real {
        let (p, f) = (&self.core.particles, &self.formulation);
        let (v_max, a_max) = (0..p.len())
            .into_par_iter()
            .filter(|&i| !p.fixed[i])
            .map(|i| (p.velocity[i].norm(), f.acceleration(i).norm()))
            .reduce(|| (0.0, 0.0), |x, y| (x.0.max(y.0), x.1.max(y.1)));
        let core = &self.core;
        core.clock
            .dt(core.max_sound_speed(), v_max, a_max)
            .min(core.contact_dt)
    }

    /// A time-step estimate without particle motion: `min(cfl h / c_max, contact step)`, s.
    pub fn nominal_dt(&self) -> Real {
        let core = &self.core;
        core.clock
            .dt(core.max_sound_speed(), 0.0, 0.0)
            .min(core.contact_dt)
    }

    /// Recomputes the searches, stages and accelerations after the particles were changed directly
    /// ([`SphSolver::particles_mut`]).
    pub fn refresh(&mut self) {
        self.formulation.refresh(&mut self.core);
        self.measure_hub_reactions();
    }

    /// The particles (read-only); `stress` is the Cauchy stress.
    pub fn particles(&self) -> &Particles<D> {
        &self.core.particles
    }

    /// Mutable access to the particles, for setting initial states in tests; call [`SphSolver::refresh`] after.
    /// The total-Lagrangian formulation's positions must be changed through its `prescribe_positions`.
    pub fn particles_mut(&mut self) -> &mut Particles<D> {
        &mut self.core.particles
    }

    /// The bodies.
    pub fn bodies(&self) -> &[BodyInfo] {
        &self.core.bodies
    }

    /// The settings.
    pub fn settings(&self) -> &SolverSettings {
        &self.core.settings
    }

    /// Smoothing lengths.
    pub fn radii(&self) -> &KernelRadii {
        &self.core.radii
    }

    /// Simulated time, s.
    pub fn time(&self) -> Real {
        self.core.time
    }

    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.core.step
    }

    /// Contact force on each body (sum of m_i times the contact part of the acceleration), N (N/m in 2D).
    pub fn contact_forces(&self) -> Vec<Vector<D>> {
        let p = &self.core.particles;
        let mut f = vec![Vector::<D>::zeros(); self.core.bodies.len()];
        for i in 0..p.len() {
            f[p.body[i] as usize] += self.formulation.contact_acceleration(i) * p.mass[i];
        }
        f
    }

    /// The contact acceleration of every particle from the last evaluation, m/s^2.
    fn contact_accelerations(&self) -> Vec<Vector<D>> {
        let n = self.core.particles.len();
        (0..n)
            .map(|i| self.formulation.contact_acceleration(i))
            .collect()
    }

    /// Largest normal contact pressure of the last evaluation, Pa (see [`Simulation::max_contact_pressure`]).
    pub fn max_contact_pressure(&self) -> Real {
        let contact = self.contact_accelerations();
        self.core
            .contact
            .max_pressure(&self.core.particles.mass, &contact)
    }

    /// Which particles felt a force from another body in the last evaluation.
    pub fn in_contact(&self) -> Vec<bool> {
        self.core.contact.in_contact(&self.contact_accelerations())
    }

    /// The contact model between bodies.
    pub fn contact_model(&self) -> &dyn ContactModel<D> {
        self.core.contact.as_ref()
    }

    /// The rigid hubs on their axes.
    pub fn hubs(&self) -> &[Hub<D>] {
        &self.core.hubs
    }

    /// Sets the applied torque of the hub of `body`, N m (N m / m in 2D); false if the body has no hub.
    pub fn set_hub_torque(&mut self, body: usize, torque: Real) -> bool {
        match self.core.hubs.iter_mut().find(|h| h.body() == body) {
            Some(hub) => {
                hub.set_torque(torque);
                true
            }
            None => false,
        }
    }

    /// Holds (or frees) the hub of `body`; false if the body has no hub.
    pub fn set_hub_locked(&mut self, body: usize, locked: bool) -> bool {
        match self.core.hubs.iter_mut().find(|h| h.body() == body) {
            Some(hub) => {
                hub.set_locked(locked);
                true
            }
            None => false,
        }
    }
}

impl<F: Formulation<D>, const D: usize> Simulation<D> for SphSolver<F, D> {
    type Kernel = F::Kernel;
    fn particles(&self) -> &Particles<D> {
        SphSolver::particles(self)
    }
    fn bodies(&self) -> &[BodyInfo] {
        SphSolver::bodies(self)
    }
    fn radii(&self) -> &KernelRadii {
        SphSolver::radii(self)
    }
    fn smoothing_lengths(&self) -> Option<&[Real]> {
        self.formulation.smoothing_lengths()
    }
    fn time(&self) -> Real {
        SphSolver::time(self)
    }
    fn step_count(&self) -> u64 {
        SphSolver::step_count(self)
    }
    fn step(&mut self) -> Result<Real, SphError> {
        SphSolver::step(self)
    }
    fn contact_forces(&self) -> Vec<Vector<D>> {
        SphSolver::contact_forces(self)
    }
    fn nominal_dt(&self) -> Real {
        SphSolver::nominal_dt(self)
    }
    fn in_contact(&self) -> Vec<bool> {
        SphSolver::in_contact(self)
    }
    fn strain_energies(&self) -> Vec<Real> {
        self.formulation.strain_energies(&self.core)
    }
    fn stabilisation_energy(&self) -> Real {
        self.formulation.stabilisation_energy(&self.core)
    }
    fn max_contact_pressure(&self) -> Real {
        SphSolver::max_contact_pressure(self)
    }
    fn surface_penetration(&self) -> Option<(Real, usize)> {
        self.core.contact.surface_penetration()
    }
    fn contact_separates_bodies(&self) -> bool {
        self.core.contact.separates_bodies()
    }
    fn contact_surfaces(&self) -> Option<&crate::equations::surface_contact::SurfaceContact<D>> {
        self.core.contact.surfaces()
    }
    fn hubs(&self) -> &[Hub<D>] {
        SphSolver::hubs(self)
    }
}
