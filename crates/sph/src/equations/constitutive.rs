//! Hypoelastic linear elasticity: Hooke's law in rate form with the Jaumann rate, and stress measures.
//!
//! Imin & Geni (2014) eq. (8) is Hooke's law `sigma = lambda tr(eps) I + 2 mu eps` (the printed
//! "eps^{ab} delta_ab" is the trace), and the third line of eq. (9) is the strain *rate*. The stress is therefore
//! integrated in time: `d sigma/dt = lambda tr(D) I + 2 mu D + Omega sigma - sigma Omega` with
//! `D = (L + L^T)/2`, `Omega = (L - L^T)/2`, `L_ab = d v_a / d x_b`. The spin terms (Jaumann rate) make the update
//! objective: a rigid rotation rotates the stress and creates none.

use crate::material::{ElasticMaterial, StressState};
use crate::math::{Matrix, Real};

/// Elastic constants used by the stress update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HookeConstants {
    /// The in-plane lambda (reduced in plane stress), Pa.
    pub lambda: Real,
    /// Shear modulus mu, Pa.
    pub mu: Real,
    /// Lame lambda of the material itself (for sigma_zz in plane strain), Pa.
    pub lambda_3d: Real,
    /// How the out-of-plane direction is treated.
    pub state: StressState,
}

impl HookeConstants {
    /// The constants of material `m` in stress state `state`.
    pub fn of(m: &ElasticMaterial, state: StressState) -> Self {
        HookeConstants {
            lambda: m.effective_lambda(state),
            mu: m.shear_modulus(),
            lambda_3d: m.lame_lambda(),
            state,
        }
    }
}

/// Rate of the stress tensor and of sigma_zz for a velocity gradient `l` at stress `sigma`.
///
/// With `jaumann = false` the spin terms are left out, as printed in the paper (not objective).
#[inline]
pub fn stress_rate<const D: usize>(
    l: &Matrix<D>,
    sigma: &Matrix<D>,
    k: &HookeConstants,
    jaumann: bool,
) -> (Matrix<D>, Real) {
    let d = (l + l.transpose()) * 0.5;
    let tr = d.trace();
    let mut rate = d * (2.0 * k.mu) + Matrix::<D>::identity() * (k.lambda * tr);
    if jaumann {
        let omega = (l - l.transpose()) * 0.5;
        rate += omega * sigma - sigma * omega;
    }
    let rate_zz = match k.state {
        StressState::PlaneStrain => k.lambda_3d * tr,
        _ => 0.0,
    };
    (rate, rate_zz)
}

/// von Mises equivalent stress of `sigma` (with `sigma_zz` as the out-of-plane normal stress in 2D).
#[inline]
pub fn von_mises<const D: usize>(sigma: &Matrix<D>, sigma_zz: Real) -> Real {
    let (s, _) = full_3d(sigma, sigma_zz);
    let (xx, yy, zz) = (s[0], s[1], s[2]);
    let (xy, yz, zx) = (s[3], s[4], s[5]);
    (0.5 * ((xx - yy).powi(2) + (yy - zz).powi(2) + (zz - xx).powi(2))
        + 3.0 * (xy * xy + yz * yz + zx * zx))
        .sqrt()
}

/// `(sigma:sigma, tr sigma)` of the full 3D stress (for the strain energy).
#[inline]
pub fn invariants<const D: usize>(sigma: &Matrix<D>, sigma_zz: Real) -> (Real, Real) {
    let (s, tr) = full_3d(sigma, sigma_zz);
    let ss =
        s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]);
    (ss, tr)
}

/// Voigt components `[xx, yy, zz, xy, yz, zx]` of the full 3D stress, and its trace.
#[inline]
pub fn full_3d<const D: usize>(sigma: &Matrix<D>, sigma_zz: Real) -> ([Real; 6], Real) {
    let v = match D {
        1 => [sigma[(0, 0)], 0.0, 0.0, 0.0, 0.0, 0.0],
        2 => [
            sigma[(0, 0)],
            sigma[(1, 1)],
            sigma_zz,
            sigma[(0, 1)],
            0.0,
            0.0,
        ],
        _ => [
            sigma[(0, 0)],
            sigma[(1, 1)],
            sigma[(2, 2)],
            sigma[(0, 1)],
            sigma[(1, 2)],
            sigma[(2, 0)],
        ],
    };
    (v, v[0] + v[1] + v[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel(state: StressState) -> HookeConstants {
        HookeConstants::of(&ElasticMaterial::STEEL, state)
    }

    #[test]
    fn uniaxial_strain_rate_gives_p_wave_modulus() {
        let k = steel(StressState::PlaneStrain);
        let mut l = Matrix::<2>::zeros();
        l[(0, 0)] = 1.0;
        let (r, rzz) = stress_rate(&l, &Matrix::<2>::zeros(), &k, true);
        assert!((r[(0, 0)] - (k.lambda + 2.0 * k.mu)).abs() < 1e-3);
        assert!((r[(1, 1)] - k.lambda).abs() < 1e-3);
        assert!((rzz - k.lambda).abs() < 1e-3);
    }

    #[test]
    fn rigid_spin_rotates_stress_without_straining() {
        let k = steel(StressState::PlaneStrain);
        let w = 3.0;
        let l = Matrix::<2>::new(0.0, -w, w, 0.0);
        let sigma = Matrix::<2>::new(1e8, 0.0, 0.0, -2e7);
        let (r, rzz) = stress_rate(&l, &sigma, &k, true);
        // d sigma/dt = Omega sigma - sigma Omega: off-diagonal w (sxx - syy).
        assert!((r[(0, 1)] - w * (1e8 + 2e7)).abs() < 1e-3);
        assert!(r[(0, 0)].abs() < 1e-6 && rzz == 0.0);
        let (r0, _) = stress_rate(&l, &sigma, &k, false);
        assert!(r0.norm() < 1e-6);
    }

    #[test]
    fn von_mises_of_pure_shear_and_uniaxial() {
        let s = Matrix::<2>::new(0.0, 1.0, 1.0, 0.0);
        assert!((von_mises(&s, 0.0) - 3f64.sqrt()).abs() < 1e-14);
        let u = Matrix::<3>::new(2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        assert!((von_mises(&u, 0.0) - 2.0).abs() < 1e-14);
    }
}
