//! The updated-Lagrangian formulation (the paper's scheme, eq. 9): [`UpdatedLagrangian`] and its solver
//! [`UpdatedLagrangianSolver`], an instance of the core's [`SphSolver`].
//!
//! One step of the core's kick-drift-kick leapfrog ([`crate::core`]) with this formulation's evaluation:
//! 1. `v += dt/2 a`; `x += dt v` (with v at the half step),
//! 2. stage 1 at the new positions with the half-step velocities: correction, velocity gradient, density rate,
//! 3. `rho += dt drho/dt`, `sigma += dt dsigma/dt` (Jaumann), then stage 2: artificial stress from the new sigma,
//! 4. stage 3: accelerations; `v += dt/2 a`.
//!
//! Fixed particles keep zero velocity and their positions; their stress is computed like any other.

use crate::core::{Core, Formulation, SphSolver};
use crate::equations::artificial_stress::artificial_stress_tensor;
use crate::equations::constitutive::stress_rate;
use crate::equations::kinematics::{kinematics, Kinematics};
use crate::equations::momentum::{
    accelerations, scaled_stresses, Acceleration, MomentumInputs, MomentumSettings,
};
use crate::equations::pair_cache::PairCache;
use crate::error::SphError;
use crate::integrator;
use crate::kernel::Kernel;
use crate::math::{Matrix, Real, Vector};
use crate::neighbours::NeighbourList;
use crate::setup::{set_up, surface_normals, surface_state};
// The settings and bodies are the shared set-up's; the solver's API names them here.
pub use crate::setup::{BodyInfo, BodySetup, SolverSettings, DEFAULT_NEIGHBOUR_SKIN};
pub use crate::simulation::Simulation;
use rayon::prelude::*;
use std::marker::PhantomData;

/// The updated-Lagrangian SPH solver for dimension `D` and kernel `K`.
pub type UpdatedLagrangianSolver<K, const D: usize> = SphSolver<UpdatedLagrangian<K, D>, D>;

/// The state of the updated-Lagrangian formulation besides the core's: the neighbour list and the rates of the
/// last evaluation. Crate-visible for the checkpoint (crate::checkpoint).
pub struct UpdatedLagrangian<K, const D: usize> {
    pub(crate) neighbours: NeighbourList,
    pub(crate) list_positions: Vec<Vector<D>>,
    pub(crate) pairs: PairCache<D>,
    pub(crate) kin: Vec<Kinematics<D>>,
    pub(crate) acc: Vec<Acceleration<D>>,
    pub(crate) art: Vec<Matrix<D>>,
    /// Scratch for the contact model's accelerations (a model that exerts forces: the penalty contact).
    pub(crate) contact_acc: Vec<Vector<D>>,
    pub(crate) rebuilds: u64,
    kernel: PhantomData<K>,
}

impl<K: Kernel, const D: usize> UpdatedLagrangianSolver<K, D> {
    /// Sets up a solver; particles are reordered by cell for memory locality (see
    /// [`crate::particles::Particles::original_index`]).
    pub fn new(settings: SolverSettings, bodies: Vec<BodySetup<D>>) -> Result<Self, SphError> {
        if let Some(body) = bodies.iter().find(|b| b.hub.is_some()) {
            return Err(SphError::InvalidSetup(format!(
                "body `{}` has a rigid hub on an axis; hubs are coupled in the total-Lagrangian formulation only",
                body.name
            )));
        }
        let setup = set_up::<K, D>(settings, &bodies)?;
        if setup.graded {
            return Err(SphError::InvalidSetup(format!(
                "graded particles (spacings other than {} m); the updated-Lagrangian solver has one smoothing \
                 length: use the total-Lagrangian formulation",
                setup.settings.spacing
            )));
        }
        let given_surface = setup.given_surface.clone();
        let radii = setup.radii;
        let n = setup.particles.len();
        let body_sizes: Vec<usize> = bodies.iter().map(|b| b.positions.len()).collect();
        let core = Core::new(setup, &[], &[], &body_sizes, None, Vec::new())?;
        let zero_kin = Kinematics {
            correction: Matrix::<D>::identity(),
            velocity_gradient: Matrix::<D>::zeros(),
            density_rate: 0.0,
        };
        let zero_acc = Acceleration {
            total: Vector::<D>::zeros(),
            contact: Vector::<D>::zeros(),
        };
        let formulation = UpdatedLagrangian {
            neighbours: NeighbourList::default(),
            list_positions: Vec::new(),
            pairs: PairCache::default(),
            kin: vec![zero_kin; n],
            acc: vec![zero_acc; n],
            art: Vec::new(),
            contact_acc: Vec::new(),
            rebuilds: 0,
            kernel: PhantomData,
        };
        let mut solver = SphSolver { core, formulation };
        let (core, ul) = (&mut solver.core, &mut solver.formulation);
        ul.rebuild_neighbours(core);
        surface_state::<K, D>(
            &mut core.particles,
            &ul.neighbours,
            &radii,
            core.settings.spacing,
            &given_surface,
        );
        ul.stage_kinematics(core);
        ul.stage_artificial_stress(core);
        ul.stage_accelerations(core);
        Ok(solver)
    }

    /// Advances by `dt` with a prescribed motion instead of the momentum equation: `motion(x)` is the new position
    /// of a particle now at `x`. Density and stress are updated from the SPH velocity gradient as in
    /// [`SphSolver::step`], with the step's mean velocity `(x_new - x)/dt` evaluated at the midpoint positions,
    /// which makes the discrete velocity gradient of a rigid rotation exactly skew (Hughes & Winget 1980). Used to
    /// check the kinematics and the stress update (objectivity) in isolation.
    pub fn prescribed_step(&mut self, dt: Real, motion: impl Fn(&Vector<D>) -> Vector<D> + Sync) {
        let (core, ul) = (&mut self.core, &mut self.formulation);
        let p = &mut core.particles;
        let new_positions: Vec<Vector<D>> = p
            .position
            .par_iter_mut()
            .zip(p.velocity.par_iter_mut())
            .zip(p.fixed.par_iter())
            .map(|((x, v), &fixed)| {
                if fixed {
                    *v = Vector::<D>::zeros();
                    return *x;
                }
                let next = motion(x);
                *v = (next - *x) / dt;
                *x = (*x + next) * 0.5;
                next
            })
            .collect();
        if ul.needs_rebuild(core) {
            ul.rebuild_neighbours(core);
        }
        ul.stage_kinematics(core);
        ul.update_density_and_stress(core, dt);
        core.particles.position = new_positions;
        core.time += dt;
        core.step += 1;
    }

    /// How often the neighbour list was built.
    pub fn neighbour_rebuilds(&self) -> u64 {
        self.formulation.rebuilds
    }

    /// The current neighbour list.
    pub fn neighbours(&self) -> &NeighbourList {
        &self.formulation.neighbours
    }

    /// Velocity gradient of each particle from the last stage 1, 1/s.
    pub fn velocity_gradients(&self) -> impl Iterator<Item = &Matrix<D>> + '_ {
        self.formulation.kin.iter().map(|k| &k.velocity_gradient)
    }

    /// Acceleration of each particle from the last stage 3, m/s^2.
    pub fn accelerations(&self) -> &[Acceleration<D>] {
        &self.formulation.acc
    }
}

impl<K: Kernel, const D: usize> Formulation<D> for UpdatedLagrangian<K, D> {
    type Kernel = K;
    const NON_FINITE_DENSITY: &'static str = "density";

    fn acceleration(&self, i: usize) -> Vector<D> {
        self.acc[i].total
    }

    fn contact_acceleration(&self, i: usize) -> Vector<D> {
        self.acc[i].contact
    }

    fn displacement_limit(&self, core: &Core<D>) -> Real {
        core.radii.h
    }

    fn evaluate(&mut self, core: &mut Core<D>, dt: Real) -> Result<(), SphError> {
        if self.needs_rebuild(core) {
            self.rebuild_neighbours(core);
        }
        self.stage_kinematics(core);
        self.update_density_and_stress(core, dt);
        self.stage_artificial_stress(core);
        self.stage_accelerations(core);
        Ok(())
    }

    fn refresh(&mut self, core: &mut Core<D>) {
        self.rebuild_neighbours(core);
        self.stage_kinematics(core);
        self.stage_artificial_stress(core);
        self.stage_accelerations(core);
    }
}

impl<K: Kernel, const D: usize> UpdatedLagrangian<K, D> {
    fn needs_rebuild(&self, core: &Core<D>) -> bool {
        let half_skin = 0.5 * core.settings.neighbour_skin * core.settings.spacing;
        integrator::moved_beyond(&core.particles.position, &self.list_positions, half_skin)
    }

    fn rebuild_neighbours(&mut self, core: &mut Core<D>) {
        let radius =
            core.radii.max_support::<K>() + core.settings.neighbour_skin * core.settings.spacing;
        self.neighbours = NeighbourList::build(&core.particles.position, radius);
        self.list_positions = core.particles.position.clone();
        self.rebuilds += 1;
        if self.rebuilds > 1 {
            // Outward surface normals ([`surface_normals`]), recomputed whenever the neighbour list is rebuilt,
            // which follows the body's motion.
            core.particles.normal =
                surface_normals::<K, D>(&core.particles, &self.neighbours, core.radii.h);
        }
    }

    /// Stage 1, after evaluating this step's pairs (which stage 3 reuses at the same positions).
    fn stage_kinematics(&mut self, core: &Core<D>) {
        // Eq. (13): pairs across bodies enter the sums as the kernel-radius contact's filter admits them.
        let across = core.contact.pair_filter();
        self.pairs
            .update::<K>(&core.fields(), &self.neighbours, &core.radii, across);
        kinematics::<K, D>(
            &core.fields(),
            &self.neighbours,
            &self.pairs,
            core.settings.correction,
            &mut self.kin,
        );
    }

    fn update_density_and_stress(&self, core: &mut Core<D>, dt: Real) {
        let jaumann = core.settings.jaumann;
        let bodies = &core.bodies;
        let kin = &self.kin;
        let p = &mut core.particles;
        p.density
            .par_iter_mut()
            .zip(p.stress.par_iter_mut())
            .zip(p.stress_zz.par_iter_mut())
            .zip(p.body.par_iter())
            .zip(kin.par_iter())
            .for_each(|((((rho, sigma), szz), &b), k)| {
                let (rate, rate_zz) = stress_rate(
                    &k.velocity_gradient,
                    sigma,
                    &bodies[b as usize].hooke,
                    jaumann,
                );
                *rho += dt * k.density_rate;
                *sigma += rate * dt;
                *szz += rate_zz * dt;
            });
    }

    fn stage_artificial_stress(&mut self, core: &Core<D>) {
        let Some(art) = core.settings.artificial_stress else {
            self.art.clear();
            return;
        };
        let p = &core.particles;
        self.art.resize(p.len(), Matrix::<D>::zeros());
        self.art
            .par_iter_mut()
            .zip(p.stress.par_iter())
            .zip(p.density.par_iter())
            .for_each(|((r, s), &rho)| *r = artificial_stress_tensor(s, rho, art.epsilon));
    }

    fn stage_accelerations(&mut self, core: &mut Core<D>) {
        let p = &core.particles;
        let scaled = scaled_stresses(&p.stress, &p.density, &self.kin);
        let inputs = MomentumInputs {
            scaled_stress: &scaled,
            artificial_stress: &self.art,
            sound_speed: &core.sound_speed,
        };
        let settings = MomentumSettings {
            radii: core.radii,
            viscosity: core.settings.viscosity,
            artificial_stress: core.settings.artificial_stress,
            spacing: core.settings.spacing,
        };
        accelerations::<K, D>(
            &core.fields(),
            &inputs,
            &self.neighbours,
            &self.pairs,
            &settings,
            &mut self.acc,
        );
        if core.contact.exerts_forces() {
            self.contact_acc
                .resize(self.acc.len(), Vector::<D>::zeros());
            core.contact_accelerations(&self.neighbours, &[], &[], 0.0, &mut self.contact_acc);
            self.acc
                .par_iter_mut()
                .zip(self.contact_acc.par_iter())
                .for_each(|(a, c)| {
                    a.total += c;
                    a.contact += c;
                });
        }
    }
}
