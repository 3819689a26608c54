//! Total-Lagrangian (TL) SPH for elastic solids: every quantity is computed on the reference (initial)
//! configuration, whose neighbourhoods never change, so the tensile instability of updated-Lagrangian SPH cannot
//! arise (Belytschko et al. 2000; Ganzenmueller 2015), and the stress follows from the deformation gradient by a
//! hyperelastic law, objective by construction.
//!
//! The scheme, per step (kick-drift-kick leapfrog, as [`crate::solver`]):
//! 1. `v += dt/2 a`; `x += dt v` (fixed particles keep zero velocity and their positions),
//! 2. deformation: `F_i = I + [sum_j V0_j (u_j - u_i) (x) g_ij] B0_i`, `u = x - X` ([`deformation`], [`reference`]),
//!    St Venant-Kirchhoff `S = lambda tr(E) I + 2 mu E`, `P = F S`; the particles keep the Cauchy stress
//!    `sigma = P F^T / J` and `rho = rho0 / J`,
//! 3. forces: `m_i a_i = sum_j V0_i V0_j (P_i B0_i^T + P_j B0_j^T) g_ij` + artificial viscosity
//!    ([`forces`]) + hourglass control with a potential ([`hourglass`]) + penalty contact with other bodies ([`crate::equations::penalty`]); `v += dt/2 a`.
//!
//! Kick-drift-kick is velocity Verlet: second order, time reversible and symplectic, so with a conservative
//! force (stress, hourglass control and contact without damping) the energy oscillates about its initial value instead of drifting;
//! one force evaluation per step. Time step: `min(cfl h / (c_p + |v|max), cfl sqrt(h / |a|max))`
//! ([`TimeStepControl`]) and, with more than one body, the contact step
//! [`PenaltySettings::stable_time_step`].
//!
//! The TL solver has no interaction between bodies besides the penalty contact.

pub mod checkpoint;
pub mod consistency;
pub mod deformation;
pub mod forces;
pub mod hourglass;
pub mod reference;
mod static_contact;

use crate::equations::momentum::Acceleration;
use crate::equations::pair::KernelRadii;
use crate::equations::penalty::{penalty_accelerations, penalty_contact_energy, PenaltySettings};
use crate::equations::surface_contact::{SurfaceChain, SurfaceContact, SurfaceContactSettings};
use crate::equations::FieldsView;
use crate::error::{FailureSite, SphError};
use crate::integrator;
use crate::kernel::Kernel;
use crate::math::{Matrix, Real, Vector};
use crate::motion::{build_hubs, Hub};
use crate::neighbours::NeighbourList;
use crate::particles::Particles;
use crate::setup::{set_up, surface_state, Setup};
use crate::solver::{BodyInfo, BodySetup, Simulation, SolverSettings};
use crate::timestep::TimeStepControl;
use deformation::{deformation_gradient_of, st_venant_kirchhoff, svk_energy_density};
use forces::{internal_accelerations, ForceMatrices, TlForceInputs, TlForceSettings};
use hourglass::{corrected_gradient_sums, HourglassInputs, HourglassMoments};
use rayon::prelude::*;
use reference::{reference_corrections, ReferencePairs};
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

/// Default hourglass coefficient alpha (see [`hourglass`]). Measured (docs/total-lagrangian.md): on the colliding
/// rubber rings it lowers the particle-scale roughness of the stress from 0.37 (off) to 0.26 (alpha = 10: 0.17);
/// it shortens the bending period of the oscillating plate by less than 1% (8 layers: +8.2% off, +7.4% on, against
/// thin-plate theory) and lowers the gear's contact peak by 10% (alpha = 10: 37%); it has a potential, so the
/// energy stays conserved.
pub const DEFAULT_HOURGLASS: Real = 1.0;

/// The contact between bodies of the total-Lagrangian solver.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TlContact {
    /// Penalty springs between particles of different bodies ([`crate::equations::penalty`]).
    Penalty(PenaltySettings),
    /// Surface-to-surface contact ([`crate::equations::surface_contact`]); every body of a multi-body model must
    /// have a contact surface ([`BodySetup::contact_surface`]).
    Surface(SurfaceContactSettings),
}

/// Settings of the total-Lagrangian formulation besides [`SolverSettings`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TlSettings {
    /// Hourglass coefficient alpha of [`hourglass`] (0: off). Default [`DEFAULT_HOURGLASS`].
    pub hourglass: Real,
    /// Contact between bodies. Default: the particle-pair penalty contact with its defaults.
    pub contact: TlContact,
}

impl Default for TlSettings {
    fn default() -> Self {
        TlSettings {
            hourglass: DEFAULT_HOURGLASS,
            contact: TlContact::Penalty(PenaltySettings::default()),
        }
    }
}

/// The total-Lagrangian SPH solver for dimension `D` and kernel `K`.
///
/// Of [`SolverSettings`] it uses the spacing, smoothing ratio, Courant number, stress state, artificial
/// viscosity and neighbour skin (of the contact search); `correction` is always on (the reference gradient is
/// corrected), and the Jaumann rate, artificial stress and kernel-radius contact belong to the
/// updated-Lagrangian [`crate::Solver`] only.
pub struct TotalLagrangianSolver<K: Kernel, const D: usize> {
    settings: SolverSettings,
    tl: TlSettings,
    radii: KernelRadii,
    bodies: Vec<BodyInfo>,
    sound_speed: Vec<Real>,
    /// `alpha E` of each body, Pa: the stiffness of the hourglass control.
    hourglass_stiffness: Vec<Real>,
    particles: Particles<D>,
    reference: Vec<Vector<D>>,
    volume0: Vec<Real>,
    /// Smoothing length of each particle, m: `smoothing_ratio` times its spacing (graded models), `radii.h`
    /// otherwise.
    smoothing: Vec<Real>,
    /// The smallest smoothing length, m: it sets the time step and the per-step displacement limit.
    smoothing_min: Real,
    /// The zeroth-order consistency vectors of graded models ([`consistency`]); empty for uniform ones.
    consistency: Vec<Vector<D>>,
    pairs: ReferencePairs<D>,
    correction: Vec<Matrix<D>>,
    gradient_sum: Vec<Vector<D>>,
    hourglass_moments: HourglassMoments<D>,
    deformation: Vec<Matrix<D>>,
    pk1_corrected: Vec<Matrix<D>>,
    /// Workspace of the internal-force stage ([`forces::ForceMatrices`]).
    force_matrices: ForceMatrices<D>,
    internal: Vec<Vector<D>>,
    contact: Vec<Vector<D>>,
    contact_list: NeighbourList,
    list_positions: Vec<Vector<D>>,
    surfaces: SurfaceContact<D>,
    /// The rigid hubs on their axes ([`crate::motion`]).
    hubs: Vec<Hub<D>>,
    clock: TimeStepControl,
    contact_dt: Real,
    time: Real,
    step: u64,
    rebuilds: u64,
    kernel: PhantomData<K>,
}

impl<K: Kernel, const D: usize> TotalLagrangianSolver<K, D> {
    /// Sets up a solver from the same settings and bodies as [`crate::Solver::new`] (the shared set-up validates
    /// them, builds the bodies and orders the particles by cell), plus the TL settings. The initial positions are
    /// the reference configuration.
    pub fn new(
        settings: SolverSettings,
        bodies: Vec<BodySetup<D>>,
        tl: TlSettings,
    ) -> Result<Self, SphError> {
        check_tl_settings(&tl)?;
        let chains: Vec<_> = bodies.iter().map(|b| b.contact_surface.clone()).collect();
        let hub_setups: Vec<_> = bodies.iter().map(|b| b.hub.clone()).collect();
        let body_sizes: Vec<usize> = bodies.iter().map(|b| b.positions.len()).collect();
        let dx = settings.spacing;
        let given_spacing: Vec<Real> = bodies
            .iter()
            .flat_map(|b| match b.particle_spacings.is_empty() {
                true => vec![dx; b.positions.len()],
                false => b.particle_spacings.clone(),
            })
            .collect();
        let graded = given_spacing.iter().any(|&s| s != dx);
        if graded && bodies.len() > 1 && matches!(tl.contact, TlContact::Penalty(_)) {
            return Err(SphError::InvalidSetup(
                "graded particles need the surface contact between bodies (the particle-pair penalty contact \
                 has one spacing)"
                    .into(),
            ));
        }
        let Setup {
            settings,
            radii,
            bodies,
            sound_speed,
            mut particles,
            mut clock,
            given_surface,
        } = set_up::<K, D>(settings, &bodies)?;
        // The surface layer (depths and normals, which the particle-pair penalty contact reads), from a list of
        // the radius the updated-Lagrangian set-up uses.
        let list = NeighbourList::build(
            &particles.position,
            radii.max_support::<K>() + settings.neighbour_skin * settings.spacing,
        );
        surface_state::<K, D>(
            &mut particles,
            &list,
            &radii,
            settings.spacing,
            &given_surface,
        );
        drop(list);
        let n = particles.len();
        let reference = particles.position.clone();
        let volume0: Vec<Real> = (0..n).map(|i| particles.volume(i)).collect();
        let spacing: Vec<Real> = particles
            .original_index
            .iter()
            .map(|&o| given_spacing[o as usize])
            .collect();
        let smoothing: Vec<Real> = spacing
            .iter()
            .map(|&s| if s == dx { radii.h } else { radii.h * s / dx })
            .collect();
        let smoothing_min = smoothing.iter().cloned().fold(radii.h, Real::min);
        if graded {
            clock = TimeStepControl::new(settings.cfl, smoothing_min);
            clock.set_floor_from(sound_speed.iter().cloned().fold(0.0, Real::max));
        }
        let pairs = ReferencePairs::build::<K>(&reference, &particles.body, &volume0, &smoothing);
        let correction = reference_corrections(&reference, &volume0, &pairs);
        let gradient_sum = corrected_gradient_sums(&volume0, &pairs, &correction);
        let consistency = if graded {
            // The flags given; the lattice-based detection does not hold for graded particles (the correction
            // finds the rest by its kernel-gradient indicator).
            let on_surface: Vec<bool> = given_surface.iter().map(|g| g.unwrap_or(false)).collect();
            consistency::consistency_vectors(&volume0, &smoothing, &pairs, &correction, &on_surface)
        } else {
            Vec::new()
        };
        let modulus = |b: &BodyInfo| b.material.density * b.sound_speed * b.sound_speed;
        let contact = match tl.contact {
            TlContact::Penalty(p) => {
                TlContact::Penalty(p.with_modulus_of(bodies.iter().map(modulus)))
            }
            TlContact::Surface(s) => TlContact::Surface(
                s.with_bodies(bodies.iter().map(|b| (modulus(b), b.material.density))),
            ),
        };
        let tl = TlSettings { contact, ..tl };
        let surfaces = match contact {
            TlContact::Surface(_) if bodies.len() > 1 => {
                let chains = mapped_chains(&chains, &body_sizes, &particles, &bodies)?;
                // The weights of F_p d on the displacements (see the surface contact's module documentation).
                let carriers = |p: usize, d: &Vector<D>| {
                    let bd = correction[p] * d;
                    let mut w: Vec<(u32, Real)> = pairs
                        .of(p)
                        .iter()
                        .map(|q| (q.j, volume0[q.j as usize] * q.grad_w.dot(&bd)))
                        .collect();
                    let own = 1.0 - w.iter().map(|x| x.1).sum::<Real>();
                    w.push((p as u32, own));
                    w
                };
                SurfaceContact::new(&chains, &reference, &spacing, carriers)
            }
            _ => SurfaceContact::default(),
        };
        let contact_dt = match contact {
            _ if bodies.len() < 2 => Real::INFINITY,
            TlContact::Surface(s) => surfaces.stable_time_step(&s, &particles.mass, settings.cfl),
            TlContact::Penalty(contact) => {
                let min_mass = particles
                    .mass
                    .iter()
                    .cloned()
                    .fold(Real::INFINITY, Real::min);
                contact.stable_time_step::<D>(settings.spacing, min_mass, settings.cfl)
            }
        };
        let offsets: Vec<usize> = body_sizes
            .iter()
            .scan(0, |total, &n| {
                let first = *total;
                *total += n;
                Some(first)
            })
            .collect();
        let local_index: Vec<usize> = (0..n)
            .map(|i| particles.original_index[i] as usize - offsets[particles.body[i] as usize])
            .collect();
        let hubs = build_hubs(
            &hub_setups.iter().map(|h| h.as_ref()).collect::<Vec<_>>(),
            &particles.body,
            &local_index,
            &reference,
            &particles.mass,
        );
        let hourglass_stiffness = bodies
            .iter()
            .map(|b| tl.hourglass * b.material.youngs_modulus)
            .collect();
        let mut solver = TotalLagrangianSolver {
            settings,
            tl,
            radii,
            bodies,
            sound_speed,
            hourglass_stiffness,
            particles,
            reference,
            volume0,
            smoothing,
            smoothing_min,
            consistency,
            pairs,
            correction,
            gradient_sum,
            hourglass_moments: HourglassMoments::default(),
            deformation: vec![Matrix::<D>::identity(); n],
            pk1_corrected: vec![Matrix::<D>::zeros(); n],
            force_matrices: ForceMatrices::default(),
            internal: vec![Vector::<D>::zeros(); n],
            contact: vec![Vector::<D>::zeros(); n],
            contact_list: NeighbourList::default(),
            list_positions: Vec::new(),
            surfaces,
            hubs,
            clock,
            contact_dt,
            time: 0.0,
            step: 0,
            rebuilds: 0,
            kernel: PhantomData,
        };
        solver.place_hubs();
        solver.refresh();
        Ok(solver)
    }

    /// Advances one time step; returns the step size taken.
    pub fn step(&mut self) -> Result<Real, SphError> {
        let dt = self.next_dt();
        if dt.is_nan() || dt < self.clock.floor() {
            return Err(SphError::TimeStepCollapsed {
                dt,
                floor: self.clock.floor(),
                step: self.step,
                time: self.time,
            });
        }
        self.kick(0.5 * dt);
        self.drift(dt)?;
        if self.needs_rebuild() {
            self.rebuild_contact_list();
        }
        self.stage_deformation();
        self.stage_accelerations(dt);
        if let Some((depth, particle)) = self.surfaces.passed_through() {
            return Err(SphError::SurfacePassedThrough {
                depth,
                site: self.site(particle as usize),
            });
        }
        self.kick(0.5 * dt);
        self.time += dt;
        self.step += 1;
        self.check_finite()?;
        Ok(dt)
    }

    /// Places every particle (fixed ones too) at `motion(X)` of its reference position `X`, keeps the
    /// velocities, and recomputes the deformation, stresses and accelerations: a prescribed deformation, to check
    /// the kinematics and the constitutive law in isolation.
    pub fn prescribe_positions(&mut self, motion: impl Fn(&Vector<D>) -> Vector<D> + Sync) {
        self.particles
            .position
            .par_iter_mut()
            .zip(self.reference.par_iter())
            .for_each(|(x, x0)| *x = motion(x0));
        self.refresh();
    }

    /// Places every particle at `positions` (solver order) at rest, the hub rings where their angles say, and
    /// recomputes the deformation, the contact and the accelerations: one evaluation of the forces of a
    /// configuration, for static solutions.
    pub fn place_particles(&mut self, positions: &[Vector<D>]) {
        let p = &mut self.particles;
        p.position.copy_from_slice(positions);
        p.velocity.fill(Vector::<D>::zeros());
        self.place_hubs();
        self.refresh();
    }

    /// Mutable access to the particles, for setting initial velocities in tests; positions must be changed
    /// through [`TotalLagrangianSolver::prescribe_positions`]. Call [`TotalLagrangianSolver::refresh`] after.
    pub fn particles_mut(&mut self) -> &mut Particles<D> {
        &mut self.particles
    }

    /// Recomputes the contact list, the deformation and the accelerations from the current state.
    pub fn refresh(&mut self) {
        self.rebuild_contact_list();
        self.stage_deformation();
        self.stage_accelerations(0.0);
    }

    /// The time step the next call to [`TotalLagrangianSolver::step`] will take: the CFL and acceleration
    /// criteria of [`TimeStepControl`] and, with more than one body, the contact step.
    pub fn next_dt(&self) -> Real {
        let c_max = self.sound_speed.iter().cloned().fold(0.0, Real::max);
        let (v_max, a_max) = (0..self.particles.len())
            .into_par_iter()
            .filter(|&i| !self.particles.fixed[i])
            .map(|i| {
                (
                    self.particles.velocity[i].norm(),
                    (self.internal[i] + self.contact[i]).norm(),
                )
            })
            .reduce(|| (0.0, 0.0), |x, y| (x.0.max(y.0), x.1.max(y.1)));
        self.clock.dt(c_max, v_max, a_max).min(self.contact_dt)
    }

    fn kick(&mut self, dt: Real) {
        let (internal, contact) = (&self.internal, &self.contact);
        integrator::kick(&mut self.particles, dt, |i| internal[i] + contact[i]);
        let p = &mut self.particles;
        for hub in &mut self.hubs {
            hub.kick(dt);
            hub.place_velocities(&p.position, &mut p.velocity);
        }
    }

    fn drift(&mut self, dt: Real) -> Result<(), SphError> {
        let h = self.smoothing_min;
        let moved = integrator::drift(&mut self.particles, dt, h);
        for hub in &mut self.hubs {
            hub.drift(dt);
        }
        self.place_hubs();
        match moved {
            Some((i, d)) => Err(SphError::MovedTooFar {
                displacement: d,
                h,
                site: self.site(i),
            }),
            None => Ok(()),
        }
    }

    /// Puts every hub's particles where its angle and angular velocity say.
    fn place_hubs(&mut self) {
        let p = &mut self.particles;
        for hub in &self.hubs {
            hub.place(&mut p.position, &mut p.velocity);
        }
    }

    /// The reaction torque on every hub from the accelerations of the last evaluation.
    fn measure_hub_reactions(&mut self) {
        let (internal, contact, p) = (&self.internal, &self.contact, &self.particles);
        for hub in &mut self.hubs {
            hub.measure_reaction(&p.position, &p.mass, |i| internal[i] + contact[i]);
        }
    }

    /// The rigid hubs on their axes.
    pub fn hubs(&self) -> &[Hub<D>] {
        &self.hubs
    }

    /// Sets the applied torque of the hub of `body`, N m (N m / m in 2D); false if the body has no hub.
    pub fn set_hub_torque(&mut self, body: usize, torque: Real) -> bool {
        match self.hubs.iter_mut().find(|h| h.body() == body) {
            Some(hub) => {
                hub.set_torque(torque);
                true
            }
            None => false,
        }
    }

    /// Holds (or frees) the hub of `body`; false if the body has no hub.
    pub fn set_hub_locked(&mut self, body: usize, locked: bool) -> bool {
        match self.hubs.iter_mut().find(|h| h.body() == body) {
            Some(hub) => {
                hub.set_locked(locked);
                true
            }
            None => false,
        }
    }

    /// Turns body `body` rigidly by `angle` (rad, about +z) about `centre`, as it is deformed now, and its hub
    /// with it (without work): a prescribed rigid roll. The stresses are unchanged by the rotation (the
    /// formulation is objective); the contact and accelerations are recomputed.
    pub fn turn_body(&mut self, body: usize, centre: [Real; 2], angle: Real) {
        let (s, c) = angle.sin_cos();
        let p = &mut self.particles;
        let rotate = |x: &mut Vector<D>, about: [Real; 2]| {
            let (dx, dy) = (x[0] - about[0], x[1] - about[1]);
            x[0] = about[0] + c * dx - s * dy;
            x[1] = about[1] + s * dx + c * dy;
        };
        for i in 0..p.len() {
            if p.body[i] as usize == body {
                rotate(&mut p.position[i], centre);
                rotate(&mut p.velocity[i], [0.0, 0.0]);
            }
        }
        for hub in self.hubs.iter_mut().filter(|h| h.body() == body) {
            hub.turn(angle);
        }
        self.place_hubs();
        self.refresh();
    }

    fn has_contact(&self) -> bool {
        self.bodies.len() > 1
    }

    /// The particle-pair penalty contact is on (more than one body, no surface contact): it needs the contact
    /// list.
    fn has_pair_contact(&self) -> bool {
        self.has_contact() && matches!(self.tl.contact, TlContact::Penalty(_))
    }

    fn skin(&self) -> Real {
        self.settings.neighbour_skin * self.settings.spacing
    }

    /// The search radius of the particle-pair penalty contact's list (contact distance + skin), if it is on.
    fn pair_contact_radius(&self) -> Option<Real> {
        match self.tl.contact {
            TlContact::Penalty(pc) if self.has_contact() => {
                Some(pc.contact_distance(self.settings.spacing) + self.skin())
            }
            _ => None,
        }
    }

    fn needs_rebuild(&self) -> bool {
        self.has_pair_contact()
            && integrator::moved_beyond(
                &self.particles.position,
                &self.list_positions,
                0.5 * self.skin(),
            )
    }

    /// The contact search: every pair closer than the contact distance plus the skin, at the current positions.
    fn rebuild_contact_list(&mut self) {
        let radius = match self.pair_contact_radius() {
            Some(r) => r,
            None => return,
        };
        self.contact_list = NeighbourList::build_between_bodies(
            &self.particles.position,
            &self.particles.body,
            radius,
        );
        self.list_positions = self.particles.position.clone();
        self.rebuilds += 1;
    }

    fn stage_deformation(&mut self) {
        let bodies = &self.bodies;
        let (pairs, correction, volume0) = (&self.pairs, &self.correction, &self.volume0);
        let reference = &self.reference;
        let p = &mut self.particles;
        let position = &p.position;
        let body = &p.body;
        self.deformation
            .par_iter_mut()
            .zip(self.pk1_corrected.par_iter_mut())
            .zip(p.stress.par_iter_mut())
            .zip(p.stress_zz.par_iter_mut())
            .zip(p.density.par_iter_mut())
            .enumerate()
            .for_each(|(i, ((((f, pb), sigma), szz), rho))| {
                let b = &bodies[body[i] as usize];
                *f =
                    deformation_gradient_of(i, position, reference, volume0, pairs, &correction[i]);
                let s = st_venant_kirchhoff(f, &b.hooke);
                *pb = s.pk1 * correction[i].transpose();
                *sigma = s.cauchy;
                *szz = s.cauchy_zz;
                *rho = b.material.density / s.jacobian;
            });
    }

    fn fields(&self) -> FieldsView<'_, D> {
        let p = &self.particles;
        FieldsView {
            position: &p.position,
            velocity: &p.velocity,
            mass: &p.mass,
            density: &p.density,
            stress: &p.stress,
            body: &p.body,
            depth: &p.depth,
            normal: &p.normal,
        }
    }

    /// Internal and contact accelerations; `dt` is the step just taken (0 at set-up), over which the surface
    /// contact's friction measures the slip.
    fn stage_accelerations(&mut self, dt: Real) {
        let mut moments = std::mem::take(&mut self.hourglass_moments);
        self.evaluate_hourglass_moments(&mut moments);
        let p = &self.particles;
        let inputs = TlForceInputs {
            position: &p.position,
            velocity: &p.velocity,
            mass: &p.mass,
            density: &p.density,
            volume0: &self.volume0,
            pk1_corrected: &self.pk1_corrected,
            body: &p.body,
            sound_speed: &self.sound_speed,
            smoothing: (self.smoothing_min < self.radii.h).then_some(&self.smoothing[..]),
            consistency: (!self.consistency.is_empty()).then_some(&self.consistency[..]),
            hourglass: (self.tl.hourglass > 0.0).then_some(&moments),
        };
        let settings = TlForceSettings {
            h: self.radii.h,
            viscosity: self.settings.viscosity,
        };
        internal_accelerations::<K, D>(
            &inputs,
            &self.pairs,
            &settings,
            &mut self.force_matrices,
            &mut self.internal,
        );
        self.hourglass_moments = moments;
        if self.has_contact() {
            self.stage_contact(dt);
        }
        self.measure_hub_reactions();
    }

    /// The contact accelerations between bodies.
    fn stage_contact(&mut self, dt: Real) {
        if let TlContact::Surface(surface) = self.tl.contact {
            let p = &self.particles;
            self.surfaces.update_geometry(
                &p.position,
                &self.reference,
                &p.velocity,
                &self.deformation,
            );
            self.contact.fill(Vector::<D>::zeros());
            self.surfaces
                .add_accelerations(&surface, &p.mass, dt, &mut self.contact);
        } else if let TlContact::Penalty(pc) = self.tl.contact {
            let mut contact = std::mem::take(&mut self.contact);
            penalty_accelerations::<K, D>(
                &self.fields(),
                &self.contact_list,
                &pc,
                self.settings.spacing,
                &mut contact,
            );
            self.contact = contact;
        }
    }

    fn check_finite(&self) -> Result<(), SphError> {
        integrator::check_finite(
            &self.particles,
            self.step,
            self.time,
            "density (det F <= 0: the particle's neighbourhood is inverted)",
        )
    }

    fn site(&self, i: usize) -> FailureSite {
        integrator::failure_site(&self.particles, i, self.step, self.time)
    }

    /// The particles (read-only); `stress` is the Cauchy stress, `density` is `rho0 / det F`.
    pub fn particles(&self) -> &Particles<D> {
        &self.particles
    }

    /// Reference positions X (the initial positions, in the particles' order), m.
    pub fn reference_positions(&self) -> &[Vector<D>] {
        &self.reference
    }

    /// Reference volumes V0, m^D.
    pub fn reference_volumes(&self) -> &[Real] {
        &self.volume0
    }

    /// Deformation gradient of each particle from the last step.
    pub fn deformation_gradients(&self) -> &[Matrix<D>] {
        &self.deformation
    }

    /// The reference pairs (fixed neighbourhoods).
    pub fn reference_pairs(&self) -> &ReferencePairs<D> {
        &self.pairs
    }

    /// Acceleration of each particle from the last step: total, and the part from other bodies (contact).
    pub fn accelerations(&self) -> Vec<Acceleration<D>> {
        self.internal
            .iter()
            .zip(&self.contact)
            .map(|(a, c)| Acceleration {
                total: a + c,
                contact: *c,
            })
            .collect()
    }

    /// St Venant-Kirchhoff strain energy of each body, `sum_i V0_i w(F_i)`, J (J/m in 2D): with the kinetic and the
    /// hourglass energy, the energy the scheme conserves when viscosity and contact damping are off.
    pub fn strain_energy(&self) -> Vec<Real> {
        let mut e = vec![0.0; self.bodies.len()];
        for (i, f) in self.deformation.iter().enumerate() {
            let b = self.particles.body[i] as usize;
            e[b] += self.volume0[i] * svk_energy_density(f, &self.bodies[b].hooke);
        }
        e
    }

    /// The hourglass moments of the current configuration (nothing with the control off).
    fn evaluate_hourglass_moments(&self, moments: &mut HourglassMoments<D>) {
        if self.tl.hourglass > 0.0 {
            self.hourglass_inputs().moments(&self.pairs, moments);
        }
    }

    fn hourglass_inputs(&self) -> HourglassInputs<'_, D> {
        HourglassInputs {
            reference: &self.reference,
            position: &self.particles.position,
            volume0: &self.volume0,
            deformation: &self.deformation,
            correction: &self.correction,
            gradient_sum: &self.gradient_sum,
            body: &self.particles.body,
            stiffness: &self.hourglass_stiffness,
        }
    }

    /// Energy of the hourglass control of each body, J (J/m in 2D), `U_hg` of [`hourglass`]: with viscosity and
    /// contact damping off, kinetic + [`TotalLagrangianSolver::strain_energy`] + this (+ the contact energy) is
    /// conserved. Zero with the hourglass control off.
    pub fn hourglass_energy(&self) -> Vec<Real> {
        if self.tl.hourglass == 0.0 {
            return vec![0.0; self.bodies.len()];
        }
        self.hourglass_moments
            .energy_per_body(&self.particles.body, self.bodies.len())
    }

    /// Potential energy of the penalty contact springs, J (J/m in 2D); see
    /// [`crate::equations::penalty::penalty_contact_energy`].
    pub fn contact_energy(&self) -> Real {
        if !self.has_contact() {
            return 0.0;
        }
        let pc = match &self.tl.contact {
            TlContact::Surface(surface) => return self.surfaces.energy(surface),
            TlContact::Penalty(pc) => pc,
        };
        penalty_contact_energy(
            &self.fields(),
            &self.contact_list,
            pc,
            self.settings.spacing,
        )
    }

    /// The surface contact's surfaces and state (empty without it).
    pub fn contact_surfaces(&self) -> &SurfaceContact<D> {
        &self.surfaces
    }

    /// Largest normal contact pressure of the last evaluation, Pa: of the surface contact, or for the
    /// particle-pair contact the largest normal contact force per particle over dx^(D-1).
    pub fn max_contact_pressure(&self) -> Real {
        if matches!(self.tl.contact, TlContact::Surface(_)) {
            return self.surfaces.max_pressure();
        }
        let area = self.settings.spacing.powi(D as i32 - 1);
        self.contact
            .iter()
            .zip(&self.particles.mass)
            .map(|(a, m)| a.norm() * m / area)
            .fold(0.0, Real::max)
    }

    /// The bodies.
    pub fn bodies(&self) -> &[BodyInfo] {
        &self.bodies
    }

    /// The solver settings.
    pub fn settings(&self) -> &SolverSettings {
        &self.settings
    }

    /// The TL settings, with the contact modulus filled in.
    pub fn tl_settings(&self) -> &TlSettings {
        &self.tl
    }

    /// Smoothing lengths.
    pub fn radii(&self) -> &KernelRadii {
        &self.radii
    }

    /// Simulated time, s.
    pub fn time(&self) -> Real {
        self.time
    }

    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }

    /// How often the contact search ran.
    pub fn contact_list_rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// Contact force on each body (sum of m_i times the contact acceleration), N (N/m in 2D).
    pub fn contact_forces(&self) -> Vec<Vector<D>> {
        let mut f = vec![Vector::<D>::zeros(); self.bodies.len()];
        for (i, c) in self.contact.iter().enumerate() {
            f[self.particles.body[i] as usize] += c * self.particles.mass[i];
        }
        f
    }

    /// A time-step estimate without particle motion: `min(cfl h / c_max, contact step)`, s.
    pub fn nominal_dt(&self) -> Real {
        let c_max = self.sound_speed.iter().cloned().fold(0.0, Real::max);
        self.clock.dt(c_max, 0.0, 0.0).min(self.contact_dt)
    }
}

impl<K: Kernel, const D: usize> Simulation<D> for TotalLagrangianSolver<K, D> {
    type Kernel = K;
    fn particles(&self) -> &Particles<D> {
        TotalLagrangianSolver::particles(self)
    }
    fn bodies(&self) -> &[BodyInfo] {
        TotalLagrangianSolver::bodies(self)
    }
    fn radii(&self) -> &KernelRadii {
        TotalLagrangianSolver::radii(self)
    }

    fn smoothing_lengths(&self) -> Option<&[Real]> {
        (self.smoothing_min < self.radii.h).then_some(&self.smoothing[..])
    }
    fn time(&self) -> Real {
        TotalLagrangianSolver::time(self)
    }
    fn step_count(&self) -> u64 {
        TotalLagrangianSolver::step_count(self)
    }
    fn step(&mut self) -> Result<Real, SphError> {
        TotalLagrangianSolver::step(self)
    }
    fn contact_forces(&self) -> Vec<Vector<D>> {
        TotalLagrangianSolver::contact_forces(self)
    }
    fn nominal_dt(&self) -> Real {
        TotalLagrangianSolver::nominal_dt(self)
    }
    fn in_contact(&self) -> Vec<bool> {
        if matches!(self.tl.contact, TlContact::Surface(_)) {
            // The particles beside the contact, not every carrier of their surface points.
            return self.surfaces.particles_in_contact(self.particles.len());
        }
        self.contact
            .iter()
            .map(|c| *c != Vector::<D>::zeros())
            .collect()
    }
    fn strain_energies(&self) -> Vec<Real> {
        self.strain_energy()
    }
    fn stabilisation_energy(&self) -> Real {
        self.hourglass_energy().iter().sum()
    }
    fn max_contact_pressure(&self) -> Real {
        TotalLagrangianSolver::max_contact_pressure(self)
    }
    fn hubs(&self) -> &[Hub<D>] {
        TotalLagrangianSolver::hubs(self)
    }
    fn surface_penetration(&self) -> Option<(Real, usize)> {
        matches!(self.tl.contact, TlContact::Surface(_)).then(|| {
            let (depth, particle) = self.surfaces.deepest_penetration();
            (depth, particle as usize)
        })
    }
}

/// The bodies' contact-surface chains with their particle indices mapped to the solver's order, checked.
fn mapped_chains<const D: usize>(
    chains: &[Vec<SurfaceChain<D>>],
    body_sizes: &[usize],
    particles: &Particles<D>,
    bodies: &[BodyInfo],
) -> Result<Vec<Vec<SurfaceChain<D>>>, SphError> {
    if D != 2 {
        return Err(SphError::InvalidSetup(
            "surface contact is implemented for 2D models; use the particle-pair penalty contact in 3D".into(),
        ));
    }
    let mut new_index = vec![0u32; particles.len()];
    for (i, &o) in particles.original_index.iter().enumerate() {
        new_index[o as usize] = i as u32;
    }
    let mut first = 0;
    let mut mapped = Vec::with_capacity(chains.len());
    for (b, body_chains) in chains.iter().enumerate() {
        if body_chains.is_empty() {
            return Err(SphError::InvalidSetup(format!(
                "body `{}` has no contact surface; the surface contact needs one on every body",
                bodies[b].name
            )));
        }
        let mut out = Vec::with_capacity(body_chains.len());
        for chain in body_chains {
            let n = chain.particles.len();
            if chain.offsets.len() != n || chain.normals.len() != n || n < 2 {
                return Err(SphError::InvalidSetup(format!(
                    "body `{}`: a contact surface needs at least 2 vertices, each with an offset and a normal \
                     ({n} vertices, {} offsets, {} normals)",
                    bodies[b].name,
                    chain.offsets.len(),
                    chain.normals.len()
                )));
            }
            if let Some(k) = chain
                .normals
                .iter()
                .position(|n| !(n.norm() > 0.0 && n.iter().all(|x| x.is_finite())))
            {
                return Err(SphError::InvalidSetup(format!(
                    "body `{}`: contact-surface vertex {k} has no outward normal (a part one particle thin?)",
                    bodies[b].name
                )));
            }
            if let Some(&k) = chain.particles.iter().find(|&&k| k >= body_sizes[b]) {
                return Err(SphError::InvalidSetup(format!(
                    "body `{}`: contact-surface vertex on particle {k} of {}",
                    bodies[b].name, body_sizes[b]
                )));
            }
            let mut c = chain.clone();
            for k in c.particles.iter_mut() {
                *k = new_index[first + *k] as usize;
            }
            out.push(c);
        }
        mapped.push(out);
        first += body_sizes[b];
    }
    Ok(mapped)
}

fn check_tl_settings(tl: &TlSettings) -> Result<(), SphError> {
    let finite_non_negative = |v: Real| v.is_finite() && v >= 0.0;
    if !finite_non_negative(tl.hourglass) {
        return Err(SphError::InvalidSetup(format!(
            "total-Lagrangian settings: hourglass {} must be finite and non-negative",
            tl.hourglass
        )));
    }
    match &tl.contact {
        TlContact::Surface(s) if !s.is_valid() => Err(SphError::InvalidSetup(format!(
            "surface contact: stiffness scale {}, damping {}, friction {}, modulus {} Pa and density {} \
             kg/m^3 must be finite and non-negative",
            s.stiffness_scale, s.damping, s.friction, s.modulus, s.density
        ))),
        TlContact::Penalty(c)
            if !([c.stiffness_scale, c.damping, c.modulus]
                .into_iter()
                .all(finite_non_negative)
                && c.distance > 0.0
                && c.distance.is_finite()) =>
        {
            Err(SphError::InvalidSetup(format!(
                "penalty contact: stiffness scale {}, damping {}, distance {} dx and modulus {} Pa must be finite \
                 and non-negative (the distance positive)",
                c.stiffness_scale, c.damping, c.distance, c.modulus
            )))
        }
        _ => Ok(()),
    }
}
