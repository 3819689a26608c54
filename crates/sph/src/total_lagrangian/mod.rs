//! Total-Lagrangian (TL) SPH for elastic solids: every quantity is computed on the reference (initial)
//! configuration, whose neighbourhoods never change, so the tensile instability of updated-Lagrangian SPH cannot
//! arise (Belytschko et al. 2000; Ganzenmueller 2015), and the stress follows from the deformation gradient by a
//! hyperelastic law, objective by construction.
//!
//! The formulation [`TotalLagrangian`] and its solver [`TotalLagrangianSolver`], an instance of the core's
//! [`SphSolver`]. Per step (the core's kick-drift-kick leapfrog, [`crate::core`]):
//! 1. `v += dt/2 a`; `x += dt v` (fixed particles keep zero velocity and their positions),
//! 2. deformation: `F_i = I + [sum_j V0_j (u_j - u_i) (x) g_ij] B0_i`, `u = x - X` ([`deformation`], [`reference`]),
//!    St Venant-Kirchhoff `S = lambda tr(E) I + 2 mu E`, `P = F S`; the particles keep the Cauchy stress
//!    `sigma = P F^T / J` and `rho = rho0 / J`,
//! 3. forces: `m_i a_i = sum_j V0_i V0_j (P_i B0_i^T + P_j B0_j^T) g_ij` + artificial viscosity
//!    ([`forces`]) + hourglass control with a potential ([`hourglass`]) + the core's contact model ([`crate::contact`]); `v += dt/2 a`.
//!
//! With a conservative force (stress, hourglass control and contact without damping) the energy oscillates
//! about its initial value instead of drifting. Time step: `min(cfl h / (c_p + |v|max), cfl sqrt(h / |a|max))`
//! ([`crate::timestep::TimeStepControl`]) and, with more than one body, the contact model's stable step
//! ([`crate::contact::ContactModel::stable_time_step`]).
//!
//! The TL solver has no interaction between bodies besides the core's contact model ([`crate::contact`]): the
//! particle-pair penalty contact, the surface contact or none. The kernel-radius contact, which acts through the
//! updated-Lagrangian pair sums, is refused.

pub mod access;
pub mod checkpoint;
pub mod consistency;
pub mod deformation;
pub mod forces;
pub mod hourglass;
mod periodic;
pub mod reference;
pub mod settings;
mod static_contact;

use crate::contact::ReferenceGeometry;
use crate::core::{Core, Formulation, SphSolver};
use crate::error::SphError;
use crate::integrator;
use crate::kernel::Kernel;
use crate::math::{Matrix, Real, Vector};
use crate::motion::{build_hubs, Hub, HubSetup};
use crate::neighbours::NeighbourList;
use crate::setup::{set_up, surface_state, BodySetup, Setup, SolverSettings};
use crate::timestep::TimeStepControl;
use deformation::{deformation_gradient_of, st_venant_kirchhoff, svk_energy_density};
use forces::{internal_accelerations, ForceMatrices, TlForceInputs, TlForceSettings};
use hourglass::{corrected_gradient_sums, HourglassInputs, HourglassMoments};
use rayon::prelude::*;
use reference::{reference_corrections, ReferencePairs};
use settings::{check_periodic_along_z, check_tl_settings};
pub use settings::{TlSettings, DEFAULT_HOURGLASS};
use std::marker::PhantomData;

/// The total-Lagrangian SPH solver for dimension `D` and kernel `K`.
///
/// Of [`SolverSettings`] it uses the spacing, smoothing ratio, Courant number, stress state, artificial
/// viscosity and neighbour skin (of the contact search); `correction` is always on (the reference gradient is
/// corrected), and the Jaumann rate, artificial stress and kernel-radius contact belong to the
/// updated-Lagrangian [`crate::UpdatedLagrangianSolver`] only.
pub type TotalLagrangianSolver<K, const D: usize> = SphSolver<TotalLagrangian<K, D>, D>;

/// The state of the total-Lagrangian formulation besides the core's: the reference configuration and its
/// corrections, the deformation of the last evaluation, the accelerations and the contact model.
pub struct TotalLagrangian<K, const D: usize> {
    tl: TlSettings,
    /// `alpha E` of each body, Pa: the stiffness of the hourglass control.
    hourglass_stiffness: Vec<Real>,
    reference: Vec<Vector<D>>,
    volume0: Vec<Real>,
    /// Smoothing length of each particle, m: `smoothing_ratio` times its spacing (graded models), `radii.h`
    /// otherwise.
    smoothing: Vec<Real>,
    /// The smallest smoothing length, m: it sets the time step and the per-step displacement limit.
    smoothing_min: Real,
    /// Some smoothing length is below `radii.h`: the forces read the per-particle lengths.
    graded: bool,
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
    /// The candidate pairs of the particle-pair contact, and the positions at their search.
    contact_list: NeighbourList,
    list_positions: Vec<Vector<D>>,
    rebuilds: u64,
    kernel: PhantomData<K>,
}

impl<K: Kernel, const D: usize> TotalLagrangianSolver<K, D> {
    /// Sets up a solver from the same settings and bodies as [`crate::UpdatedLagrangianSolver::new`] (the shared set-up validates
    /// them, builds the bodies and orders the particles by cell), plus the TL settings. The initial positions are
    /// the reference configuration.
    pub fn new(
        settings: SolverSettings,
        bodies: Vec<BodySetup<D>>,
        tl: TlSettings,
    ) -> Result<Self, SphError> {
        check_tl_settings(&tl)?;
        let surfaces: Vec<_> = bodies.iter().map(|b| b.contact_surface.clone()).collect();
        let meshes: Vec<_> = bodies.iter().map(|b| b.contact_mesh.clone()).collect();
        let hub_setups: Vec<_> = bodies.iter().map(|b| b.hub.clone()).collect();
        let body_sizes: Vec<usize> = bodies.iter().map(|b| b.positions.len()).collect();
        let mut setup = set_up::<K, D>(settings, &bodies)?;
        initial_surface_layer::<K, D>(&mut setup);
        let reference = setup.particles.position.clone();
        let volume0: Vec<Real> = (0..setup.particles.len())
            .map(|i| setup.particles.volume(i))
            .collect();
        let spacing = setup.spacing.clone();
        let (dx, h) = (setup.settings.spacing, setup.radii.h);
        let smoothing: Vec<Real> = spacing
            .iter()
            .map(|&s| if s == dx { h } else { h * s / dx })
            .collect();
        let smoothing_min = smoothing.iter().cloned().fold(h, Real::min);
        if setup.graded {
            setup.clock = TimeStepControl::new(setup.settings.cfl, smoothing_min);
            setup
                .clock
                .set_floor_from(setup.sound_speed.iter().cloned().fold(0.0, Real::max));
        }
        let body = &setup.particles.body;
        let pairs = match tl.periodic_along_z {
            None => ReferencePairs::build::<K>(&reference, body, &volume0, &smoothing),
            Some(period) => {
                let (lo, hi) = periodic::z_extent(&reference);
                check_periodic_along_z(period, D, setup.graded, hi - lo, K::SUPPORT * h)?;
                ReferencePairs::build_periodic::<K>(&reference, body, &volume0, h, period)
            }
        };
        let correction = reference_corrections(&reference, &volume0, &pairs);
        let gradient_sum = corrected_gradient_sums(&volume0, &pairs, &correction);
        let consistency = match setup.graded {
            // The flags given; the lattice-based detection does not hold for graded particles (the correction
            // finds the rest by its kernel-gradient indicator).
            true => {
                let on_surface: Vec<bool> = setup
                    .given_surface
                    .iter()
                    .map(|g| g.unwrap_or(false))
                    .collect();
                consistency::consistency_vectors(
                    &volume0,
                    &smoothing,
                    &pairs,
                    &correction,
                    &on_surface,
                )
            }
            false => Vec::new(),
        };
        let hubs = build_tl_hubs(&hub_setups, &body_sizes, &setup, &reference);
        let hourglass_stiffness = setup
            .bodies
            .iter()
            .map(|b| tl.hourglass * b.material.youngs_modulus)
            .collect();
        // The weights of F_p d on the displacements (see the surface contact's module documentation).
        let carriers =
            |p: usize, d: &Vector<D>| displacement_carriers(p, d, &pairs, &correction, &volume0);
        let geometry = ReferenceGeometry {
            positions: &reference,
            spacing: &spacing,
            carriers: &carriers,
        };
        let graded = setup.graded;
        let core = Core::new(setup, &surfaces, &meshes, &body_sizes, Some(geometry), hubs)?;
        let n = core.particles.len();
        let formulation = TotalLagrangian {
            tl,
            hourglass_stiffness,
            reference,
            volume0,
            smoothing,
            smoothing_min,
            graded,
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
            rebuilds: 0,
            kernel: PhantomData,
        };
        let mut solver = SphSolver { core, formulation };
        solver.core.place_hubs();
        solver.refresh();
        Ok(solver)
    }
}

/// The surface layer of the initial configuration (depths and normals, which the particle-pair penalty
/// contact reads), from a list of the radius the updated-Lagrangian set-up uses.
fn initial_surface_layer<K: Kernel, const D: usize>(setup: &mut Setup<D>) {
    let (settings, radii) = (&setup.settings, &setup.radii);
    let list = NeighbourList::build(
        &setup.particles.position,
        radii.max_support::<K>() + settings.neighbour_skin * settings.spacing,
    );
    surface_state::<K, D>(
        &mut setup.particles,
        &list,
        radii,
        settings.spacing,
        &setup.given_surface,
    );
}

/// The rigid hubs of the bodies that have one, on the particles in solver order.
fn build_tl_hubs<const D: usize>(
    hub_setups: &[Option<HubSetup<D>>],
    body_sizes: &[usize],
    setup: &Setup<D>,
    reference: &[Vector<D>],
) -> Vec<Hub<D>> {
    let p = &setup.particles;
    let offsets: Vec<usize> = body_sizes
        .iter()
        .scan(0, |total, &n| {
            let first = *total;
            *total += n;
            Some(first)
        })
        .collect();
    let local_index: Vec<usize> = (0..p.len())
        .map(|i| p.original_index[i] as usize - offsets[p.body[i] as usize])
        .collect();
    build_hubs(
        &hub_setups.iter().map(|h| h.as_ref()).collect::<Vec<_>>(),
        &p.body,
        &local_index,
        reference,
        &p.mass,
    )
}

/// The particles and weights that carry the point `X_p + d`: `F_p d` in terms of the displacements,
/// `sum_j V0_j (u_j - u_p) (g_pj . B0_p d)`, plus the particle's own weight, so that the weights sum to 1.
fn displacement_carriers<const D: usize>(
    p: usize,
    d: &Vector<D>,
    pairs: &ReferencePairs<D>,
    correction: &[Matrix<D>],
    volume0: &[Real],
) -> Vec<(u32, Real)> {
    let bd = correction[p] * d;
    let mut w: Vec<(u32, Real)> = pairs
        .of(p)
        .iter()
        .map(|q| (q.j, volume0[q.j as usize] * q.grad_w.dot(&bd)))
        .collect();
    let own = 1.0 - w.iter().map(|x| x.1).sum::<Real>();
    w.push((p as u32, own));
    w
}

impl<K: Kernel, const D: usize> Formulation<D> for TotalLagrangian<K, D> {
    type Kernel = K;
    const NON_FINITE_DENSITY: &'static str =
        "density (det F <= 0: the particle's neighbourhood is inverted)";

    fn acceleration(&self, i: usize) -> Vector<D> {
        self.internal[i] + self.contact[i]
    }

    fn contact_acceleration(&self, i: usize) -> Vector<D> {
        self.contact[i]
    }

    fn displacement_limit(&self, _core: &Core<D>) -> Real {
        self.smoothing_min
    }

    fn evaluate(&mut self, core: &mut Core<D>, dt: Real) -> Result<(), SphError> {
        if self.needs_rebuild(core) {
            self.rebuild_contact_list(core);
        }
        self.stage_deformation(core);
        self.stage_accelerations(core, dt);
        match core.contact.passed_through() {
            Some((depth, particle)) => Err(SphError::SurfacePassedThrough {
                depth,
                site: core.site(particle),
            }),
            None => Ok(()),
        }
    }

    fn refresh(&mut self, core: &mut Core<D>) {
        self.rebuild_contact_list(core);
        self.stage_deformation(core);
        self.stage_accelerations(core, 0.0);
    }

    fn smoothing_lengths(&self) -> Option<&[Real]> {
        self.graded.then_some(&self.smoothing[..])
    }

    fn strain_energies(&self, core: &Core<D>) -> Vec<Real> {
        let mut e = vec![0.0; core.bodies.len()];
        for (i, f) in self.deformation.iter().enumerate() {
            let b = core.particles.body[i] as usize;
            e[b] += self.volume0[i] * svk_energy_density(f, &core.bodies[b].hooke);
        }
        e
    }

    fn stabilisation_energy(&self, core: &Core<D>) -> Real {
        self.hourglass_energy_per_body(core).iter().sum()
    }
}

impl<K: Kernel, const D: usize> TotalLagrangian<K, D> {
    /// The contact's search radius plus the skin, when the particle-pair contact is on (more than one body).
    fn pair_contact_radius(&self, core: &Core<D>) -> Option<Real> {
        let skin = core.settings.neighbour_skin * core.settings.spacing;
        core.contact.search_radius().map(|r| r + skin)
    }

    fn needs_rebuild(&self, core: &Core<D>) -> bool {
        let skin = core.settings.neighbour_skin * core.settings.spacing;
        self.pair_contact_radius(core).is_some()
            && integrator::moved_beyond(&core.particles.position, &self.list_positions, 0.5 * skin)
    }

    /// The contact search: every pair of different bodies closer than the contact distance plus the skin.
    fn rebuild_contact_list(&mut self, core: &Core<D>) {
        let Some(radius) = self.pair_contact_radius(core) else {
            return;
        };
        let p = &core.particles;
        self.contact_list = NeighbourList::build_between_bodies(&p.position, &p.body, radius);
        self.list_positions = p.position.clone();
        self.rebuilds += 1;
    }

    fn stage_deformation(&mut self, core: &mut Core<D>) {
        let bodies = &core.bodies;
        let (pairs, correction, volume0) = (&self.pairs, &self.correction, &self.volume0);
        let reference = &self.reference;
        let p = &mut core.particles;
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

    /// Internal and contact accelerations; `dt` is the step just taken (0 at set-up), over which the surface
    /// contact's friction measures the slip.
    fn stage_accelerations(&mut self, core: &mut Core<D>, dt: Real) {
        let mut moments = std::mem::take(&mut self.hourglass_moments);
        self.evaluate_hourglass_moments(core, &mut moments);
        let p = &core.particles;
        let inputs = TlForceInputs {
            position: &p.position,
            velocity: &p.velocity,
            mass: &p.mass,
            density: &p.density,
            volume0: &self.volume0,
            pk1_corrected: &self.pk1_corrected,
            body: &p.body,
            sound_speed: &core.sound_speed,
            smoothing: self.graded.then_some(&self.smoothing[..]),
            consistency: (!self.consistency.is_empty()).then_some(&self.consistency[..]),
            hourglass: (self.tl.hourglass > 0.0).then_some(&moments),
        };
        let settings = TlForceSettings {
            h: core.radii.h,
            viscosity: core.settings.viscosity,
        };
        internal_accelerations::<K, D>(
            &inputs,
            &self.pairs,
            &settings,
            &mut self.force_matrices,
            &mut self.internal,
        );
        self.hourglass_moments = moments;
        if core.contact.exerts_forces() {
            core.contact_accelerations(
                &self.contact_list,
                &self.reference,
                &self.deformation,
                dt,
                &mut self.contact,
            );
        }
    }

    /// The hourglass moments of the current configuration (nothing with the control off).
    fn evaluate_hourglass_moments(&self, core: &Core<D>, moments: &mut HourglassMoments<D>) {
        if self.tl.hourglass > 0.0 {
            self.hourglass_inputs(core).moments(&self.pairs, moments);
        }
    }

    fn hourglass_inputs<'a>(&'a self, core: &'a Core<D>) -> HourglassInputs<'a, D> {
        HourglassInputs {
            reference: &self.reference,
            position: &core.particles.position,
            volume0: &self.volume0,
            deformation: &self.deformation,
            correction: &self.correction,
            gradient_sum: &self.gradient_sum,
            body: &core.particles.body,
            stiffness: &self.hourglass_stiffness,
        }
    }

    /// Energy of the hourglass control of each body, J (J/m in 2D); zero with the control off.
    fn hourglass_energy_per_body(&self, core: &Core<D>) -> Vec<Real> {
        if self.tl.hourglass == 0.0 {
            return vec![0.0; core.bodies.len()];
        }
        self.hourglass_moments
            .energy_per_body(&core.particles.body, core.bodies.len())
    }
}
