//! Deformation gradient and the St Venant-Kirchhoff law of the total-Lagrangian formulation.
//!
//! `F_i = I + [sum_j V0_j (u_j - u_i) (x) g_ij] B0_i`, `u = x - X` (exact for any affine motion `x = A X + b`,
//! where it gives `F = A`, see [`super::reference`]; `I` where the correction fell back to the identity); Green-Lagrange strain
//! `E = (F^T F - I)/2`; St Venant-Kirchhoff second Piola-Kirchhoff stress `S = lambda tr(E) I + 2 mu E`
//! (Bonet & Wood, "Nonlinear Continuum Mechanics for Finite Element Analysis", 2008, sec. 6.4.1); first
//! Piola-Kirchhoff `P = F S`; Cauchy `sigma = F S F^T / J`, `J = det F`.
//!
//! Plane strain (`E_zz = 0`): `lambda` is the material's, and `S_zz = lambda tr(E)`; with `F_zz = 1` its push
//! forward is `sigma_zz = S_zz / J`. Plane stress: the in-plane law with the reduced
//! `lambda' = 2 lambda mu / (lambda + 2 mu)` ([`crate::material::ElasticMaterial::effective_lambda`]), exact for
//! small strains, and `sigma_zz = 0`. In 3D the law is used as it stands.

use super::reference::ReferencePairs;
use crate::equations::constitutive::HookeConstants;
use crate::material::StressState;
use crate::math::{determinant, Matrix, Real, Vector};

/// `F_i = I + [sum_j V0_j (u_j - u_i) (x) g_ij] B0_i` with the displacements `u = x - X`.
///
/// Where `B0_i` is the inverse of `M0_i` this is `[sum_j V0_j (x_j - x_i) (x) g_ij] B0_i` exactly; written on
/// the displacements it also gives `F = I` in the reference configuration where `B0_i` fell back to the identity
/// (3D corners and edges with too few neighbours), which the position form would turn into a spurious initial
/// stress. It is also the better-conditioned form for small strains (F - I is summed directly).
#[inline]
pub fn deformation_gradient_of<const D: usize>(
    i: usize,
    position: &[Vector<D>],
    reference: &[Vector<D>],
    volume0: &[Real],
    pairs: &ReferencePairs<D>,
    correction: &Matrix<D>,
) -> Matrix<D> {
    let u_i = position[i] - reference[i];
    let sum = pairs.of(i).iter().fold(Matrix::<D>::zeros(), |m, p| {
        let j = p.j as usize;
        m + ((position[j] - reference[j] - u_i) * volume0[j]) * p.grad_w.transpose()
    });
    Matrix::<D>::identity() + sum * correction
}

/// Green-Lagrange strain `E = (F^T F - I) / 2`.
#[inline]
pub fn green_lagrange<const D: usize>(f: &Matrix<D>) -> Matrix<D> {
    (f.transpose() * f - Matrix::<D>::identity()) * 0.5
}

/// The stresses of one particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SvkStress<const D: usize> {
    /// Second Piola-Kirchhoff stress S (in-plane in 2D), Pa.
    pub pk2: Matrix<D>,
    /// S_zz of plane strain (0 otherwise), Pa.
    pub pk2_zz: Real,
    /// First Piola-Kirchhoff stress P = F S, Pa.
    pub pk1: Matrix<D>,
    /// Cauchy stress sigma = F S F^T / J, Pa.
    pub cauchy: Matrix<D>,
    /// sigma_zz = S_zz / J of plane strain (0 otherwise), Pa.
    pub cauchy_zz: Real,
    /// J = det F.
    pub jacobian: Real,
}

/// St Venant-Kirchhoff stresses for deformation gradient `f`: `S = lambda tr(E) I + 2 mu E`, `P = F S`,
/// `sigma = F S F^T / J`, with `lambda = k.lambda` (reduced in plane stress) and, in plane strain,
/// `S_zz = k.lambda_3d tr(E)`, `sigma_zz = S_zz / J`.
#[inline]
pub fn st_venant_kirchhoff<const D: usize>(f: &Matrix<D>, k: &HookeConstants) -> SvkStress<D> {
    let e = green_lagrange(f);
    let tr = e.trace();
    let pk2 = Matrix::<D>::identity() * (k.lambda * tr) + e * (2.0 * k.mu);
    let pk1 = f * pk2;
    let jacobian = determinant(f);
    let cauchy = pk1 * f.transpose() / jacobian;
    let pk2_zz = match k.state {
        StressState::PlaneStrain => k.lambda_3d * tr,
        _ => 0.0,
    };
    SvkStress {
        pk2,
        pk2_zz,
        pk1,
        cauchy,
        cauchy_zz: pk2_zz / jacobian,
        jacobian,
    }
}

/// St Venant-Kirchhoff strain energy per unit reference volume, `w = lambda tr(E)^2 / 2 + mu E:E`, J/m^3
/// (`S = dw/dE`; in plane strain `E_zz = 0`, in plane stress with the reduced lambda).
#[inline]
pub fn svk_energy_density<const D: usize>(f: &Matrix<D>, k: &HookeConstants) -> Real {
    let e = green_lagrange(f);
    let tr = e.trace();
    0.5 * k.lambda * tr * tr + k.mu * e.component_mul(&e).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::ElasticMaterial;

    fn steel(state: StressState) -> HookeConstants {
        HookeConstants::of(&ElasticMaterial::STEEL, state)
    }

    #[test]
    fn small_strain_limit_is_hooke() {
        let k = steel(StressState::PlaneStrain);
        let eps = 1e-7;
        let f = Matrix::<2>::new(1.0 + eps, 0.0, 0.0, 1.0);
        let s = st_venant_kirchhoff(&f, &k);
        let m = k.lambda + 2.0 * k.mu;
        assert!((s.cauchy[(0, 0)] / (m * eps) - 1.0).abs() < 1e-6);
        assert!((s.cauchy[(1, 1)] / (k.lambda * eps) - 1.0).abs() < 1e-6);
        assert!((s.cauchy_zz / (k.lambda * eps) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn rigid_rotation_creates_no_stress() {
        let k = steel(StressState::PlaneStrain);
        let (sn, cs) = 0.7f64.sin_cos();
        let r = Matrix::<2>::new(cs, -sn, sn, cs);
        let s = st_venant_kirchhoff(&r, &k);
        assert!(s.cauchy.norm() < 1e-3 && s.pk2.norm() < 1e-3);
        assert!(svk_energy_density(&r, &k).abs() < 1e-12);
    }

    #[test]
    fn energy_derivative_is_pk1() {
        let k = steel(StressState::PlaneStress);
        let f = Matrix::<2>::new(1.02, 0.01, -0.03, 0.97);
        let p = st_venant_kirchhoff(&f, &k).pk1;
        let d = 1e-7;
        for a in 0..2 {
            for b in 0..2 {
                let mut fp = f;
                fp[(a, b)] += d;
                let mut fm = f;
                fm[(a, b)] -= d;
                let fd = (svk_energy_density(&fp, &k) - svk_energy_density(&fm, &k)) / (2.0 * d);
                assert!((fd - p[(a, b)]).abs() < 1e-6 * p.norm(), "{a}{b}");
            }
        }
    }

    /// A particle whose neighbours all lie on one line has a singular M0; its correction falls back to the
    /// identity. It must still be unstrained in the reference configuration and under a translation (the
    /// position form `[sum_j V0_j x_ji (x) g_ij] B0` gives M0 there, a spurious strain of order one).
    #[test]
    fn reference_state_is_unstrained_where_the_correction_falls_back() {
        use crate::kernel::CubicSpline;
        use crate::total_lagrangian::reference::{reference_corrections, ReferencePairs};
        let dx = 1e-3;
        let reference: Vec<Vector<2>> = (0..5)
            .map(|k| Vector::<2>::new(k as Real * dx, 0.0))
            .collect();
        let volume = vec![dx * dx; 5];
        let pairs =
            ReferencePairs::build::<CubicSpline>(&reference, &[0; 5], &volume, &[1.2 * dx; 5]);
        let correction = reference_corrections(&reference, &volume, &pairs);
        assert_eq!(
            correction[2],
            Matrix::<2>::identity(),
            "expected the fallback"
        );
        let shifted: Vec<Vector<2>> = reference
            .iter()
            .map(|x| x + Vector::<2>::new(3e-4, -2e-4))
            .collect();
        for positions in [&reference, &shifted] {
            let f =
                deformation_gradient_of(2, positions, &reference, &volume, &pairs, &correction[2]);
            assert!((f - Matrix::<2>::identity()).norm() < 1e-12, "{f}");
        }
    }
}
