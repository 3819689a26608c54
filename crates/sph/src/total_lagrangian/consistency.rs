//! The zeroth-order consistency correction of graded particles.
//!
//! Under a uniform first Piola-Kirchhoff stress P the stress force of [`super::forces`] on particle i is
//! `P R_i`, `R_i = sum_j V0_i V0_j (B0_i^T + B0_j^T) g_ij`. On a regular lattice R_i vanishes wherever i and its
//! neighbours have full supports. Where the particles do not line up, across the layers of a grading, it does
//! not: there a uniform stress pushes the particles about (4% of the stress in a block graded by 1.2, 3% by
//! 1.1, docs/graded-particles.md).
//!
//! The correction subtracts `P_i R_i` from the force of every particle deeper than two supports inside its body
//! (two pair hops from the surface), where the exact `R_i` is zero. It is the linear variationally consistent
//! integration of Chen, Hillman & Rueter (2013, Int. J. Numer. Meth. Engng 95, 387-418) with nodal integration:
//! the test-function gradient of each particle at itself gains the constant that makes the divergence
//! constraint hold. Nearer the surface R_i also carries the surface traction and is kept as it is.
//!
//! Cost: the correction is not the gradient of the strain energy, so momentum and energy are conserved only up
//! to its size (measured in docs/validation.md). It is applied to graded models only: uniform models keep the
//! conservative scheme bit for bit.

use super::reference::ReferencePairs;
use crate::math::{try_inverse, Matrix, Real, Vector};
use rayon::prelude::*;

/// Above this `|sum_j V0_j g_ij| h_i` a particle counts as on the surface: 0.52-0.62 on the faces of a graded
/// block, at most 0.28 inside it (the uncorrected sum is not small where h varies).
pub const SURFACE_INDICATOR: Real = 0.4;

/// Pair hops from the surface within which the residual is kept: two supports.
const KEPT_HOPS: usize = 2;

/// The vectors `c_i = B0_i^-T R_i` of particles deeper than [`KEPT_HOPS`] supports and zero elsewhere, so that
/// `P_i B0_i^T c_i = P_i R_i`. `on_surface[i]`: the particle is known to lie on its body's surface;
/// particles whose uncorrected kernel-gradient sum exceeds [`SURFACE_INDICATOR`] count as on it too.
pub fn consistency_vectors<const D: usize>(
    volume: &[Real],
    smoothing: &[Real],
    pairs: &ReferencePairs<D>,
    correction: &[Matrix<D>],
    on_surface: &[bool],
) -> Vec<Vector<D>> {
    let n = volume.len();
    let mut hops: Vec<usize> = (0..n)
        .into_par_iter()
        .map(|i| {
            let sum = pairs.of(i).iter().fold(Vector::<D>::zeros(), |s, p| {
                s + p.grad_w * volume[p.j as usize]
            });
            if on_surface[i] || sum.norm() * smoothing[i] > SURFACE_INDICATOR {
                0
            } else {
                usize::MAX
            }
        })
        .collect();
    for level in 1..=KEPT_HOPS {
        let next: Vec<usize> = (0..n)
            .into_par_iter()
            .map(|i| {
                let near = pairs.of(i).iter().any(|p| hops[p.j as usize] == level - 1);
                if hops[i] == usize::MAX && near {
                    level
                } else {
                    hops[i]
                }
            })
            .collect();
        hops = next;
    }
    (0..n)
        .into_par_iter()
        .map(|i| {
            if hops[i] != usize::MAX {
                return Vector::<D>::zeros();
            }
            let b_i = correction[i].transpose();
            let residual = pairs.of(i).iter().fold(Vector::<D>::zeros(), |r, p| {
                let j = p.j as usize;
                r + (b_i + correction[j].transpose()) * p.grad_w * (volume[i] * volume[j])
            });
            try_inverse(&b_i, 1e-300).map_or(Vector::<D>::zeros(), |inv| inv * residual)
        })
        .collect()
}
