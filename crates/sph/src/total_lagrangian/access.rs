//! What the total-Lagrangian solver offers besides the core's: prescribed configurations (for checks and static
//! solutions), rigid rolls of a body, and its state (reference configuration, deformation, accelerations,
//! energies, contact surfaces).

use super::{TlSettings, TotalLagrangianSolver};
use crate::contact::ContactInput;
use crate::core::Formulation;
use crate::equations::momentum::Acceleration;
use crate::equations::surface_contact::SurfaceContact;
use crate::kernel::Kernel;
use crate::math::{Matrix, Real, Vector};
use rayon::prelude::*;

use super::reference::ReferencePairs;

impl<K: Kernel, const D: usize> TotalLagrangianSolver<K, D> {
    /// Places every particle (fixed ones too) at `motion(X)` of its reference position `X`, keeps the
    /// velocities, and recomputes the deformation, stresses and accelerations: a prescribed deformation, to check
    /// the kinematics and the constitutive law in isolation.
    pub fn prescribe_positions(&mut self, motion: impl Fn(&Vector<D>) -> Vector<D> + Sync) {
        self.core
            .particles
            .position
            .par_iter_mut()
            .zip(self.formulation.reference.par_iter())
            .for_each(|(x, x0)| *x = motion(x0));
        self.refresh();
    }

    /// Places every particle at `positions` (solver order) at rest, the hub rings where their angles say, and
    /// recomputes the deformation, the contact and the accelerations: one evaluation of the forces of a
    /// configuration, for static solutions.
    pub fn place_particles(&mut self, positions: &[Vector<D>]) {
        let p = &mut self.core.particles;
        p.position.copy_from_slice(positions);
        p.velocity.fill(Vector::<D>::zeros());
        self.core.place_hubs();
        self.refresh();
    }

    /// Turns body `body` rigidly by `angle` (rad, about +z) about `centre`, as it is deformed now, and its hub
    /// with it (without work): a prescribed rigid roll. The stresses are unchanged by the rotation (the
    /// formulation is objective); the contact and accelerations are recomputed.
    pub fn turn_body(&mut self, body: usize, centre: [Real; 2], angle: Real) {
        let (s, c) = angle.sin_cos();
        let p = &mut self.core.particles;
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
        for hub in self.core.hubs.iter_mut().filter(|h| h.body() == body) {
            hub.turn(angle);
        }
        self.core.place_hubs();
        self.refresh();
    }

    /// Reference positions X (the initial positions, in the particles' order), m.
    pub fn reference_positions(&self) -> &[Vector<D>] {
        &self.formulation.reference
    }

    /// Reference volumes V0, m^D.
    pub fn reference_volumes(&self) -> &[Real] {
        &self.formulation.volume0
    }

    /// Deformation gradient of each particle from the last step.
    pub fn deformation_gradients(&self) -> &[Matrix<D>] {
        &self.formulation.deformation
    }

    /// The reference pairs (fixed neighbourhoods).
    pub fn reference_pairs(&self) -> &ReferencePairs<D> {
        &self.formulation.pairs
    }

    /// Acceleration of each particle from the last step: total, and the part from other bodies (contact).
    pub fn accelerations(&self) -> Vec<Acceleration<D>> {
        let f = &self.formulation;
        f.internal
            .iter()
            .zip(&f.contact)
            .map(|(a, c)| Acceleration {
                total: a + c,
                contact: *c,
            })
            .collect()
    }

    /// St Venant-Kirchhoff strain energy of each body, `sum_i V0_i w(F_i)`, J (J/m in 2D): with the kinetic and the
    /// hourglass energy, the energy the scheme conserves when viscosity and contact damping are off.
    pub fn strain_energy(&self) -> Vec<Real> {
        self.formulation.strain_energies(&self.core)
    }

    /// Energy of the hourglass control of each body, J (J/m in 2D), `U_hg` of [`super::hourglass`]: with
    /// viscosity and contact damping off, kinetic + [`TotalLagrangianSolver::strain_energy`] + this (+ the contact
    /// energy) is conserved. Zero with the hourglass control off.
    pub fn hourglass_energy(&self) -> Vec<Real> {
        self.formulation.hourglass_energy_per_body(&self.core)
    }

    /// Potential energy of the contact between bodies, J (J/m in 2D): of the penalty springs
    /// ([`crate::equations::penalty::penalty_contact_energy`]) or of the surface contact.
    pub fn contact_energy(&self) -> Real {
        let f = &self.formulation;
        let input = ContactInput {
            fields: self.core.fields(),
            candidates: &f.contact_list,
            reference: &f.reference,
            deformation: &f.deformation,
        };
        self.core.contact.energy(&input)
    }

    /// The surface contact's surfaces and state; `None` with the particle-pair contact.
    pub fn contact_surfaces(&self) -> Option<&SurfaceContact<D>> {
        self.core.contact.surfaces()
    }

    /// The TL settings.
    pub fn tl_settings(&self) -> &TlSettings {
        &self.formulation.tl
    }

    /// How often the contact search ran.
    pub fn contact_list_rebuilds(&self) -> u64 {
        self.formulation.rebuilds
    }
}
