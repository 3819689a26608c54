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

    /// Turns body `body` rigidly by `angle` (rad) about the z axis through `centre`, as it is deformed now, and its
    /// hub with it (without work): a prescribed rigid turn. The x and y components of the positions and
    /// velocities turn, their z components (in 3D) are kept. The stresses are unchanged by the rotation (the
    /// formulation is objective); the contact and accelerations are recomputed.
    pub fn turn_body(&mut self, body: usize, centre: &Vector<D>, angle: Real) {
        let (s, c) = angle.sin_cos();
        let p = &mut self.core.particles;
        let origin = Vector::<D>::zeros();
        let rotate = |x: &mut Vector<D>, about: &Vector<D>| {
            let (dx, dy) = (x[0] - about[0], x[1] - about[1]);
            x[0] = about[0] + c * dx - s * dy;
            x[1] = about[1] + s * dx + c * dy;
        };
        for i in 0..p.len() {
            if p.body[i] as usize == body {
                rotate(&mut p.position[i], centre);
                rotate(&mut p.velocity[i], &origin);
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

    /// The radius of the kernel's support, `K::SUPPORT h` with the largest smoothing length `h`, m. The internal
    /// force on a particle depends on the particles within two supports of it (its neighbours' deformation
    /// gradients read their own neighbours).
    pub fn support_radius(&self) -> Real {
        let h = self
            .formulation
            .smoothing
            .iter()
            .cloned()
            .fold(self.core.radii.h, Real::max);
        K::SUPPORT * h
    }

    /// The particle spacing of each particle (solver order), m: its smoothing length over the smoothing ratio,
    /// the spacing given to its body for graded particles, the solver's spacing otherwise (to rounding).
    pub fn particle_spacings(&self) -> Vec<Real> {
        let ratio = self.core.settings.smoothing_ratio;
        self.formulation
            .smoothing
            .iter()
            .map(|&h| h / ratio)
            .collect()
    }

    /// Whether the tangent stiffness of the forces (minus their derivative with respect to the positions) is
    /// symmetric: true for uniform particles, whose elastic, hourglass and contact forces derive from a
    /// potential (symmetric but for the kernel's and the contact's small asymmetries); false for graded
    /// particles, whose zeroth-order consistency correction ([`super::consistency`]) is not the gradient of an
    /// energy, so that the symmetric part of their tangent need not be positive definite.
    pub fn tangent_is_symmetric(&self) -> bool {
        !self.formulation.graded
    }

    /// The particles whose displacements change the contact forces of the last evaluation, ascending: the
    /// particles in contact and their reference neighbours (with the surface contact, the particles that carry
    /// the surface points in contact, whose positions are weighted sums over these). Empty without contact.
    pub fn contact_carriers(&self) -> Vec<usize> {
        let in_contact = self.in_contact();
        let n = in_contact.len();
        let mut carrier = vec![false; n];
        for i in (0..n).filter(|&i| in_contact[i]) {
            carrier[i] = true;
            for q in self.formulation.pairs.of(i) {
                carrier[q.j as usize] = true;
            }
        }
        (0..n).filter(|&i| carrier[i]).collect()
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
