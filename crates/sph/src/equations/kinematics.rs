//! Stage 1: kernel-gradient correction (CSPM), velocity gradient and density rate.
//!
//! Velocity gradient (Imin & Geni 2014 eq. 9, third line, as the rate it is):
//! `L_i = sum_j V_j (v_j - v_i) (x) grad_i W_ij`.
//! Corrective SPH (Chen, Beraun & Carney 1999), in the matrix form that reproduces linear fields exactly in any
//! dimension: with `M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij`, a linear field `v = A x` gives
//! `sum_j V_j (v_j - v_i) (x) grad_i W_ij = A M_i`, so `L_i = [sum_j V_j (v_j - v_i) (x) grad_i W_ij] M_i^-1`
//! is exact at every particle with an invertible `M_i`, surfaces and corners included. Equivalently the corrected
//! gradient is `B_i^T grad_i W_ij` with `B_i = M_i^-1`, which the momentum equation reuses.
//! Density: without correction the paper's continuity sum `drho_i/dt = sum_j m_j (v_i - v_j) . grad_i W_ij`;
//! with it `drho_i/dt = -rho_i tr(L_i)`, the same equation with the corrected divergence.

use super::eq9::{continuity_term, correction_moment_term, velocity_gradient_term};
use super::kernel_radius::KernelRadiusFilter;
use super::pair_cache::PairCache;
use super::FieldsView;
use crate::kernel::Kernel;
use crate::math::{try_inverse, Matrix, Real};
use crate::neighbours::NeighbourList;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Below this determinant (of `M_i`, which is the identity for a full support) the correction is not applied:
/// the particle has too few neighbours for `M_i` to be inverted reliably.
pub const MIN_CORRECTION_DETERMINANT: Real = 1e-2;

/// Outputs of stage 1 for one particle.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct Kinematics<const D: usize> {
    /// Correction matrix B_i = M_i^-1 (identity when the correction is off or M_i is singular).
    pub correction: Matrix<D>,
    /// Velocity gradient L_i, 1/s.
    pub velocity_gradient: Matrix<D>,
    /// Density rate, kg/m^3/s.
    pub density_rate: Real,
}

/// Stage 1 for particle `i`.
#[inline]
pub fn kinematics_of<K: Kernel, const D: usize>(
    i: usize,
    f: &FieldsView<'_, D>,
    neighbours: &NeighbourList,
    pairs: &PairCache<D>,
    correct: bool,
) -> Kinematics<D> {
    let (x_i, v_i, b_i) = (f.position[i], f.velocity[i], f.body[i]);
    let mut m = Matrix::<D>::zeros();
    let mut g = Matrix::<D>::zeros();
    let mut continuity = 0.0;
    for p in pairs.of(neighbours, i) {
        let j = p.j;
        let x_ij = x_i - f.position[j];
        let v_ij = v_i - f.velocity[j];
        if f.body[j] != b_i
            && !KernelRadiusFilter::pair_active(&x_ij, &v_ij, &f.stress[i], &f.stress[j])
        {
            continue;
        }
        let v_j = f.mass[j] / f.density[j];
        m += correction_moment_term(v_j, &x_ij, &p.grad_w);
        g += velocity_gradient_term(v_j, &v_ij, &p.grad_w);
        continuity += continuity_term(f.mass[j], &v_ij, &p.grad_w);
    }
    if correct {
        if let Some(b) = try_inverse(&m, MIN_CORRECTION_DETERMINANT) {
            let l = g * b;
            return Kinematics {
                correction: b,
                velocity_gradient: l,
                density_rate: -f.density[i] * l.trace(),
            };
        }
    }
    Kinematics {
        correction: Matrix::<D>::identity(),
        velocity_gradient: g,
        density_rate: continuity,
    }
}

/// Stage 1 for every particle, in parallel; writes `out[i]`.
pub fn kinematics<K: Kernel, const D: usize>(
    f: &FieldsView<'_, D>,
    neighbours: &NeighbourList,
    pairs: &PairCache<D>,
    correct: bool,
    out: &mut [Kinematics<D>],
) {
    out.par_iter_mut()
        .enumerate()
        .for_each(|(i, o)| *o = kinematics_of::<K, D>(i, f, neighbours, pairs, correct));
}
