//! Stage 3: the momentum equation with artificial viscosity and artificial stress.
//!
//! Imin & Geni (2014) eq. (9), second line, with the viscous term's sign corrected so that it dissipates and with
//! the corrected kernel gradient of stage 1 in the symmetric, momentum-conserving form (Bonet & Lok 1999):
//! `dv_i/dt = sum_j m_j [ (sigma_i/rho_i^2) B_i^T + (sigma_j/rho_j^2) B_j^T - Pi_ij I + f_ij^n (R_i + R_j) ] grad_i W_ij`.
//! The pair force is antisymmetric, so linear momentum is conserved exactly, across contacts too.
//! Across bodies a pair's stress force is kept only while it pushes the particles apart (see
//! [`super::kernel_radius::KernelRadiusFilter`]): contact transmits compression and shear, never tension.

use super::artificial_stress::ArtificialStress;
use super::eq9::stress_term;
use super::kernel_radius::KernelRadiusFilter;
use super::kinematics::Kinematics;
use super::pair::KernelRadii;
use super::pair_cache::PairCache;
use super::viscosity::{monaghan_pi, ArtificialViscosity};
use super::FieldsView;
use crate::kernel::Kernel;
use crate::math::{Matrix, Real, Vector};
use crate::neighbours::NeighbourList;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Per-particle inputs of stage 3 besides the fields.
pub struct MomentumInputs<'a, const D: usize> {
    /// `(sigma_i / rho_i^2) B_i^T` of every particle (see [`scaled_stresses`]), computed once per step.
    pub scaled_stress: &'a [Matrix<D>],
    /// Artificial stress tensors R_i (empty when off).
    pub artificial_stress: &'a [Matrix<D>],
    /// P-wave speed of each body, m/s.
    pub sound_speed: &'a [Real],
}

/// Settings of stage 3.
#[derive(Clone, Copy, Debug)]
pub struct MomentumSettings {
    /// Smoothing lengths.
    pub radii: KernelRadii,
    /// Artificial viscosity, if on.
    pub viscosity: Option<ArtificialViscosity>,
    /// Artificial stress, if on.
    pub artificial_stress: Option<ArtificialStress>,
    /// Particle spacing dx (the reference distance of f_ij = W(r)/W(dx)), m.
    pub spacing: Real,
}

/// Outputs of stage 3 for one particle.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct Acceleration<const D: usize> {
    /// Total acceleration, m/s^2.
    pub total: Vector<D>,
    /// The part of it due to particles of other bodies (contact), m/s^2.
    pub contact: Vector<D>,
}

/// Stage 3 for particle `i`.
#[inline]
pub fn acceleration_of<K: Kernel, const D: usize>(
    i: usize,
    f: &FieldsView<'_, D>,
    inp: &MomentumInputs<'_, D>,
    neighbours: &NeighbourList,
    pairs: &PairCache<D>,
    s: &MomentumSettings,
) -> Acceleration<D> {
    let (x_i, v_i, b_i) = (f.position[i], f.velocity[i], f.body[i]);
    let rho_i = f.density[i];
    let s_i = inp.scaled_stress[i];
    let w_dx = K::w::<D>(s.spacing, s.radii.h);
    let mut total = Vector::<D>::zeros();
    let mut contact = Vector::<D>::zeros();
    for p in pairs.of(neighbours, i) {
        let j = p.j;
        let same = f.body[j] == b_i;
        let x_ij = x_i - f.position[j];
        let rho_j = f.density[j];
        let mut a = stress_term(&s_i, &inp.scaled_stress[j], &p.grad_w);
        if let (true, Some(art)) = (same, s.artificial_stress) {
            if !inp.artificial_stress.is_empty() {
                let fr = kernel_ratio_power(p.w / w_dx, art.exponent);
                a += (inp.artificial_stress[i] + inp.artificial_stress[j]) * p.grad_w * fr;
            }
        }
        let v_ij = v_i - f.velocity[j];
        if !same && !KernelRadiusFilter::transmits(&a, &x_ij) {
            // A tensile contact pair: the bodies are free to separate.
            a = Vector::<D>::zeros();
        }
        if let Some(av) = &s.viscosity {
            let c = 0.5 * (inp.sound_speed[b_i as usize] + inp.sound_speed[f.body[j] as usize]);
            let pi = monaghan_pi(&x_ij, &v_ij, s.radii.h, c, 0.5 * (rho_i + rho_j), av);
            a -= p.grad_w * pi;
        }
        let a = a * f.mass[j];
        total += a;
        if !same {
            contact += a;
        }
    }
    Acceleration { total, contact }
}

/// `(sigma_i / rho_i^2) B_i^T` for every particle, with `B_i` from stage 1: the per-particle factor of the momentum sum, formed once per
/// step instead of once per pair.
pub fn scaled_stresses<const D: usize>(
    stress: &[Matrix<D>],
    density: &[Real],
    kinematics: &[Kinematics<D>],
) -> Vec<Matrix<D>> {
    stress
        .par_iter()
        .zip(density.par_iter())
        .zip(kinematics.par_iter())
        .map(|((s, &rho), k)| (s / (rho * rho)) * k.correction.transpose())
        .collect()
}

/// `ratio^n` of the artificial stress, by repeated multiplication for the usual integral exponents.
#[inline]
fn kernel_ratio_power(ratio: Real, exponent: Real) -> Real {
    if exponent == exponent.trunc() && (0.0..=16.0).contains(&exponent) {
        ratio.powi(exponent as i32)
    } else {
        ratio.powf(exponent)
    }
}

/// Stage 3 for every particle, in parallel.
pub fn accelerations<K: Kernel, const D: usize>(
    f: &FieldsView<'_, D>,
    inp: &MomentumInputs<'_, D>,
    neighbours: &NeighbourList,
    pairs: &PairCache<D>,
    s: &MomentumSettings,
    out: &mut [Acceleration<D>],
) {
    out.par_iter_mut()
        .enumerate()
        .for_each(|(i, o)| *o = acceleration_of::<K, D>(i, f, inp, neighbours, pairs, s));
}
