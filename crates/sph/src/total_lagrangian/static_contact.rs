//! The contact forces of a trial configuration on their own, for static solutions: a static solver builds the
//! contact's part of its tangent stiffness by finite differences of these alone, which costs a small part of a
//! full force evaluation (no deformation gradients, stresses or internal forces).
//!
//! With the surface contact the surface points are affine in the carriers' displacements, `y_v = Y_v +
//! sum_k c_vk u_k`, with weights fixed in the reference configuration, so the gaps and the forces at the trial
//! positions are exact. The deformation gradients enter only the vertex normals `n_v ~ F_p^-T N_v`, which the
//! contact uses for two sign tests (which side of a segment faces out, and whether a vertex faces the master
//! surface); those are taken from the last full evaluation, which for trial positions a small distance away
//! changes nothing but at a test's exact threshold. The friction's elastic slip is measured over no time (as in
//! a static placement), and the solver's own contact state is not touched. Tested in
//! `tests/surface_contact.rs` against full evaluations.

use super::TotalLagrangianSolver;
use crate::contact::ContactInput;
use crate::equations::FieldsView;
use crate::kernel::Kernel;
use crate::math::Vector;

impl<K: Kernel, const D: usize> TotalLagrangianSolver<K, D> {
    /// The contact accelerations of every particle with the particles at `positions` (solver order) at rest,
    /// written to `out` (zeroed first), m/s^2: the contact part of the accelerations [`Self::place_particles`]
    /// would give, with the vertex normals of the surface contact and the contact list of the particle-pair
    /// penalty contact kept from the last evaluation. Changes none of the solver's state. Zero with one body.
    pub fn contact_accelerations_at(&self, positions: &[Vector<D>], out: &mut [Vector<D>]) {
        let (core, tl) = (&self.core, &self.formulation);
        assert_eq!(positions.len(), core.particles.len());
        assert_eq!(out.len(), core.particles.len());
        out.fill(Vector::<D>::zeros());
        if !core.contact.exerts_forces() {
            return;
        }
        let at_rest = vec![Vector::<D>::zeros(); positions.len()];
        let input = ContactInput {
            fields: FieldsView {
                position: positions,
                velocity: &at_rest,
                ..core.fields()
            },
            candidates: &tl.contact_list,
            reference: &tl.reference,
            deformation: &tl.deformation,
        };
        core.contact.trial_accelerations(&input, out);
    }
}
