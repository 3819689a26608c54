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
//! a static placement), and the solver's own contact state is not touched.

use super::TotalLagrangianSolver;
use crate::contact::{ContactInput, ContactModel};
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
        if !tl.multi_body {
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
        // A copy of the model: the trial evaluation must not change the contact's state (its friction slips).
        let mut model = tl.model.clone();
        model.accelerations(&input, 0.0, out);
    }
}

#[cfg(test)]
mod tests {
    use crate::equations::surface_contact::{SurfaceChain, SurfaceContactSettings};
    use crate::kernel::WendlandC2;
    use crate::math::Vector;
    use crate::solver::{BodySetup, SolverSettings};
    use crate::total_lagrangian::{TlContact, TlSettings, TotalLagrangianSolver};
    use crate::ElasticMaterial;

    const DX: f64 = 0.5e-3;

    /// A steel block of nx x ny particles of spacing DX, lower-left corner at `origin`, with its contact surface
    /// on its exact faces (a closed counter-clockwise chain through the boundary particles).
    fn block(name: &str, origin: [f64; 2], nx: usize, ny: usize) -> BodySetup<2> {
        let mut positions = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                positions.push(Vector::<2>::new(
                    origin[0] + (i as f64 + 0.5) * DX,
                    origin[1] + (j as f64 + 0.5) * DX,
                ));
            }
        }
        let mut ring: Vec<(usize, usize)> = (0..nx).map(|i| (i, 0)).collect();
        ring.extend((1..ny).map(|j| (nx - 1, j)));
        ring.extend((0..nx - 1).rev().map(|i| (i, ny - 1)));
        ring.extend((1..ny - 1).rev().map(|j| (0, j)));
        let mut chain = SurfaceChain {
            particles: Vec::new(),
            offsets: Vec::new(),
            normals: Vec::new(),
            closed: true,
        };
        for (i, j) in ring {
            let mut n = Vector::<2>::zeros();
            n[0] = (i == nx - 1) as u8 as f64 - (i == 0) as u8 as f64;
            n[1] = (j == ny - 1) as u8 as f64 - (j == 0) as u8 as f64;
            chain.particles.push(j * nx + i);
            chain.offsets.push(n * (0.5 * DX));
            chain.normals.push(n.normalize());
        }
        let n = positions.len();
        BodySetup {
            name: name.to_string(),
            material: ElasticMaterial::STEEL,
            positions,
            particle_volume: DX * DX,
            particle_volumes: Vec::new(),
            particle_spacings: Vec::new(),
            velocities: vec![Vector::<2>::zeros(); n],
            fixed: Vec::new(),
            surface: Vec::new(),
            contact_surface: vec![chain],
            hub: None,
        }
    }

    /// Two blocks overlapping by a fifth of a spacing, with the surface or the particle-pair contact.
    fn pressed_blocks(surface: bool) -> TotalLagrangianSolver<WendlandC2, 2> {
        let contact = if surface {
            TlContact::Surface(SurfaceContactSettings::default())
        } else {
            TlSettings::default().contact
        };
        let tl = TlSettings {
            contact,
            ..TlSettings::default()
        };
        let lower = block("lower", [-5e-3, -4e-3], 20, 8);
        let upper = block("upper", [-3e-3, -0.2 * DX], 12, 6);
        TotalLagrangianSolver::new(SolverSettings::paper(DX), vec![lower, upper], tl).unwrap()
    }

    /// The contact accelerations at the solver's own positions are those of its last evaluation, and at moved
    /// positions those of placing the particles there.
    #[test]
    fn contact_accelerations_at_trial_positions_match_a_full_evaluation() {
        for surface in [true, false] {
            let mut solver = pressed_blocks(surface);
            let x: Vec<Vector<2>> = solver.particles().position.clone();
            let mut out = vec![Vector::<2>::zeros(); x.len()];
            solver.contact_accelerations_at(&x, &mut out);
            let own: Vec<Vector<2>> = solver.accelerations().iter().map(|a| a.contact).collect();
            let scale = own.iter().map(|a| a.norm()).fold(0.0, f64::max);
            assert!(scale > 0.0);
            for (a, b) in out.iter().zip(&own) {
                assert!((a - b).norm() <= 1e-12 * scale, "{a} {b}");
            }
            let mut moved = x.clone();
            for (i, y) in moved.iter_mut().enumerate() {
                y[1] += 1e-3 * DX * ((i % 7) as f64 - 3.0);
            }
            solver.contact_accelerations_at(&moved, &mut out);
            solver.place_particles(&moved);
            let placed: Vec<Vector<2>> = solver.accelerations().iter().map(|a| a.contact).collect();
            for (a, b) in out.iter().zip(&placed) {
                assert!((a - b).norm() <= 1e-9 * scale, "surface {surface}: {a} {b}");
            }
        }
    }
}
