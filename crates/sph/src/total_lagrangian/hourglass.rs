//! Hourglass control of the total-Lagrangian formulation, derived from a potential so that it conserves energy.
//!
//! The corrected deformation gradient `F_i` is exact for affine motion but blind to the zero-energy
//! (hourglass) modes: particle patterns whose pair separations `x_ji` deviate from the `F_i X_ji` that `F_i`
//! predicts, with no change of `F`. Ganzenmueller (2015, "An hourglass control algorithm for Lagrangian Smooth
//! Particle Hydrodynamics", Comput. Methods Appl. Mech. Engrg. 286, 87-106) penalises that deviation with a
//! pair spring. Written as a force it has no potential (it depends on `F`, which depends on the neighbours), so
//! the scheme drifts in energy (1.3% over the oscillating plate's first period at 8 layers). Here the same
//! deviation is the argument of an energy,
//!
//! `U_hg = 1/2 sum_i sum_j c_ij |gamma_ij|^2`, `gamma_ij = (F_i + F_j)/2 X_ji - x_ji`,
//! `c_ij = alpha E V0_i V0_j W0_ij / |X_ji|^2`,
//!
//! and the force is its exact negative gradient. The mean of the two gradients, as in Ganzenmueller's spring,
//! predicts `x_ji` exactly for any quadratic displacement field where the gradients are exact, so that bending
//! is not stiffened to first order (with `F_i` alone the plate's period shortened by 2.8% at 8 layers).
//! With `F_i = I + sum_k V0_k u_ki (x) gt_ik` (`gt_ik = B0_i^T g_ik`, the corrected reference gradient; see
//! [`super::deformation`]) every `gamma_ij` is linear in the displacements, `gamma_ji = -gamma_ij`, and
//!
//! `dU/du_m = sum_{i in N(m)} V0_m G_i gt_im - G_m s_m + 2 h_m`,
//!
//! with the per-particle moments `G_i = sum_j c_ij gamma_ij (x) X_ji`, `h_i = sum_j c_ij gamma_ij` and the
//! constant `s_i = sum_k V0_k gt_ik`. Two gathers over the reference pairs: the moments (kept as
//! `G_i B0_i^T` and `2 h_i - G_i s_i`), then the forces, `f_m = -(2 h_m - G_m s_m) + V0_m sum_i G_i B0_i^T g_mi`
//! (`g_mi = -g_im`), which the stress pass of [`super::forces`] adds in its own loop over the pairs.
//! `U_hg` is zero and the force vanishes for every affine motion (rigid rotation of any size included); `U_hg`
//! is invariant under translations and rotations of the current configuration, so linear and angular momentum
//! are conserved; with viscosity off the total energy, elastic + hourglass + kinetic, is conserved to the
//! integrator's accuracy.

use super::reference::{ReferencePair, ReferencePairs};
use crate::math::{Matrix, Real, Vector};
use rayon::prelude::*;

/// What the hourglass control reads, per particle unless said otherwise.
pub struct HourglassInputs<'a, const D: usize> {
    /// Reference positions X, m.
    pub reference: &'a [Vector<D>],
    /// Current positions x, m.
    pub position: &'a [Vector<D>],
    /// Reference volumes V0, m^D.
    pub volume0: &'a [Real],
    /// Deformation gradients F.
    pub deformation: &'a [Matrix<D>],
    /// Reference corrections B0.
    pub correction: &'a [Matrix<D>],
    /// `s_i = sum_k V0_k B0_i^T g_ik` ([`corrected_gradient_sums`]), 1/m.
    pub gradient_sum: &'a [Vector<D>],
    /// Body index.
    pub body: &'a [u16],
    /// `alpha E` of each body, Pa.
    pub stiffness: &'a [Real],
}

/// The per-particle moments of the deviations, in the form the force needs: `G_i B0_i^T` and
/// `2 h_i - G_i s_i`, with `G_i = sum_j c_ij gamma_ij (x) X_ji`, `h_i = sum_j c_ij gamma_ij`.
#[derive(Clone, Debug, Default)]
pub struct HourglassMoments<const D: usize> {
    /// `G_i B0_i^T`, N (N/m in 2D).
    pub corrected: Vec<Matrix<D>>,
    /// `2 h_i - G_i s_i`, N (N/m in 2D).
    pub own: Vec<Vector<D>>,
    /// `1/2 sum_j c_ij |gamma_ij|^2`, particle i's share of `U_hg`, J (J/m in 2D).
    pub energy: Vec<Real>,
}

impl<const D: usize> HourglassMoments<D> {
    /// The part of the hourglass force on `m` from its pair with neighbour `i`, where `grad_w` is `g_mi` and
    /// `volume_m` is `V0_m`: `V0_m G_i B0_i^T g_mi`.
    #[inline]
    pub fn pair_force(&self, i: usize, grad_w: &Vector<D>, volume_m: Real) -> Vector<D> {
        self.corrected[i] * grad_w * volume_m
    }

    /// The part of the hourglass force on `m` from its own moments: `-(2 h_m - G_m s_m)`.
    #[inline]
    pub fn own_force(&self, m: usize) -> Vector<D> {
        -self.own[m]
    }

    /// `U_hg` of each of `bodies` bodies, J (J/m in 2D), summed in particle order.
    pub fn energy_per_body(&self, body: &[u16], bodies: usize) -> Vec<Real> {
        let mut e = vec![0.0; bodies];
        for (u, b) in self.energy.iter().zip(body) {
            e[*b as usize] += u;
        }
        e
    }
}

/// `s_i = sum_k V0_k B0_i^T g_ik` for every particle (constant: reference quantities only).
pub fn corrected_gradient_sums<const D: usize>(
    volume0: &[Real],
    pairs: &ReferencePairs<D>,
    correction: &[Matrix<D>],
) -> Vec<Vector<D>> {
    (0..pairs.len())
        .into_par_iter()
        .map(|i| {
            let sum = pairs.of(i).iter().fold(Vector::<D>::zeros(), |s, p| {
                s + p.grad_w * volume0[p.j as usize]
            });
            correction[i].transpose() * sum
        })
        .collect()
}

impl<'a, const D: usize> HourglassInputs<'a, D> {
    /// `c_ij = alpha E V0_i V0_j W0_ij / |X_ji|^2` of particle `i`'s pair `p`.
    #[inline]
    fn coefficient(&self, i: usize, p: &ReferencePair<D>) -> Real {
        self.stiffness[self.body[i] as usize] * p.hourglass_weight
    }

    /// `gamma_ij = (F_i + F_j)/2 X_ji - x_ji`, written as `((F_i - I) + (F_j - I))/2 X_ji - (u_j - u_i)` so
    /// that no digits are lost to the cancellation of `F X_ji` against `x_ji` at small strains.
    #[inline]
    fn deviation(&self, i: usize, j: usize, reference_ji: &Vector<D>) -> Vector<D> {
        let u_ji = (self.position[j] - self.reference[j]) - (self.position[i] - self.reference[i]);
        let strain = self.deformation[i] + self.deformation[j] - Matrix::<D>::identity() * 2.0;
        strain * reference_ji * 0.5 - u_ji
    }

    /// The moments of every particle, in parallel.
    pub fn moments(&self, pairs: &ReferencePairs<D>, out: &mut HourglassMoments<D>) {
        let n = pairs.len();
        out.corrected.resize(n, Matrix::<D>::zeros());
        out.own.resize(n, Vector::<D>::zeros());
        out.energy.resize(n, 0.0);
        out.corrected
            .par_iter_mut()
            .zip(out.own.par_iter_mut())
            .zip(out.energy.par_iter_mut())
            .enumerate()
            .for_each(|(i, ((corrected, own), energy))| {
                let mut g = Matrix::<D>::zeros();
                let mut h = Vector::<D>::zeros();
                let mut u = 0.0;
                let x_i = self.reference[i];
                for p in pairs.of(i) {
                    let j = p.j as usize;
                    let x_ji = pairs.reference_offset(&x_i, self.reference, p);
                    let gamma = self.deviation(i, j, &x_ji);
                    let cg = gamma * self.coefficient(i, p);
                    g += cg * x_ji.transpose();
                    h += cg;
                    u += 0.5 * cg.dot(&gamma);
                }
                *corrected = g * self.correction[i].transpose();
                *own = h * 2.0 - g * self.gradient_sum[i];
                *energy = u;
            });
    }

    /// Hourglass force on particle `m`, `-dU_hg/dx_m`, N (N/m in 2D), from the moments of this configuration
    /// (what the stress pass adds, written out on its own).
    pub fn force_on(
        &self,
        m: usize,
        pairs: &ReferencePairs<D>,
        moments: &HourglassMoments<D>,
    ) -> Vector<D> {
        pairs.of(m).iter().fold(moments.own_force(m), |f, p| {
            f + moments.pair_force(p.j as usize, &p.grad_w, self.volume0[m])
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::CubicSpline;
    use crate::total_lagrangian::deformation::deformation_gradient_of;
    use crate::total_lagrangian::reference::reference_corrections;

    /// A 5 x 4 block of particles (surfaces and corners included) with a wobbly displacement field.
    struct Block {
        reference: Vec<Vector<2>>,
        volume: Vec<Real>,
        pairs: ReferencePairs<2>,
        correction: Vec<Matrix<2>>,
        gradient_sum: Vec<Vector<2>>,
        body: Vec<u16>,
    }

    fn block() -> Block {
        let dx = 1e-3;
        let reference: Vec<Vector<2>> = (0..20)
            .map(|k| Vector::<2>::new((k % 5) as Real * dx, (k / 5) as Real * dx))
            .collect();
        let volume = vec![dx * dx; 20];
        let body = vec![0u16; 20];
        let pairs = ReferencePairs::build::<CubicSpline>(
            &reference,
            &body,
            &volume,
            &vec![1.3 * dx; reference.len()],
        );
        let correction = reference_corrections(&reference, &volume, &pairs);
        let gradient_sum = corrected_gradient_sums(&volume, &pairs, &correction);
        Block {
            reference,
            volume,
            pairs,
            correction,
            gradient_sum,
            body,
        }
    }

    /// Energy and forces of the block at `position`.
    fn evaluate(b: &Block, position: &[Vector<2>]) -> (Real, Vec<Vector<2>>) {
        let deformation: Vec<Matrix<2>> = (0..position.len())
            .map(|i| {
                deformation_gradient_of(
                    i,
                    position,
                    &b.reference,
                    &b.volume,
                    &b.pairs,
                    &b.correction[i],
                )
            })
            .collect();
        let stiffness = [2.0e11];
        let inp = HourglassInputs {
            reference: &b.reference,
            position,
            volume0: &b.volume,
            deformation: &deformation,
            correction: &b.correction,
            gradient_sum: &b.gradient_sum,
            body: &b.body,
            stiffness: &stiffness,
        };
        let mut moments = HourglassMoments::default();
        inp.moments(&b.pairs, &mut moments);
        let forces = (0..position.len())
            .map(|m| inp.force_on(m, &b.pairs, &moments))
            .collect();
        (moments.energy_per_body(&b.body, 1)[0], forces)
    }

    fn wobbly(b: &Block, amplitude: Real) -> Vec<Vector<2>> {
        b.reference
            .iter()
            .enumerate()
            .map(|(k, x)| {
                let s = (k as Real * 1.7).sin();
                let c = (k as Real * 0.9).cos();
                x + Vector::<2>::new(s, c) * amplitude
            })
            .collect()
    }

    #[test]
    fn force_is_the_negative_gradient_of_the_energy() {
        let b = block();
        let x = wobbly(&b, 2e-5);
        let (_, forces) = evaluate(&b, &x);
        let eps = 1e-9;
        let scale = forces.iter().map(|f| f.norm()).fold(0.0, Real::max);
        assert!(scale > 0.0);
        for m in [0, 2, 7, 12, 19] {
            for a in 0..2 {
                let mut plus = x.clone();
                plus[m][a] += eps;
                let mut minus = x.clone();
                minus[m][a] -= eps;
                let fd = -(evaluate(&b, &plus).0 - evaluate(&b, &minus).0) / (2.0 * eps);
                assert!(
                    (fd - forces[m][a]).abs() < 1e-6 * scale,
                    "particle {m}, axis {a}: {fd} vs {}",
                    forces[m][a]
                );
            }
        }
    }

    #[test]
    fn affine_motion_has_no_energy_and_no_force() {
        let b = block();
        let (sn, cs) = 0.6f64.sin_cos();
        let a = Matrix::<2>::new(cs, -sn, sn, cs) * Matrix::<2>::new(1.01, 0.02, 0.0, 0.99);
        let x: Vec<Vector<2>> = b
            .reference
            .iter()
            .map(|x| a * x + Vector::<2>::new(0.3, -0.1))
            .collect();
        let (u, forces) = evaluate(&b, &x);
        let (_, wobbly_forces) = evaluate(&b, &wobbly(&b, 2e-5));
        let scale = wobbly_forces.iter().map(|f| f.norm()).fold(0.0, Real::max);
        assert!(u.abs() < 1e-12, "{u}");
        assert!(forces.iter().all(|f| f.norm() < 1e-9 * scale));
    }

    #[test]
    fn conserves_linear_and_angular_momentum() {
        let b = block();
        let x = wobbly(&b, 2e-5);
        let (_, forces) = evaluate(&b, &x);
        let scale = forces.iter().map(|f| f.norm()).fold(0.0, Real::max);
        let total: Vector<2> = forces.iter().sum();
        let torque: Real = x
            .iter()
            .zip(&forces)
            .map(|(x, f)| x[0] * f[1] - x[1] * f[0])
            .sum();
        assert!(total.norm() < 1e-12 * scale, "{total}");
        assert!(torque.abs() < 1e-12 * scale * 5e-3, "{torque}");
    }
}
