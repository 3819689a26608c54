//! Monaghan's artificial stress against the tensile instability (Monaghan 2000; Gray, Monaghan & Swift 2001).
//!
//! In the principal frame of sigma each tensile component s > 0 gets `R = -epsilon s / rho^2`; rotated back it
//! enters the momentum equation as `m_j f_ij^n (R_i + R_j) grad_i W_ij` with `f_ij = W(r_ij) / W(dx)`: a short-range
//! repulsion between particles in tension that stops them clumping.

use crate::math::{symmetric_eigen, Matrix, Real};
use serde::{Deserialize, Serialize};

/// Settings of the artificial stress.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArtificialStress {
    /// epsilon, typically 0.3.
    pub epsilon: Real,
    /// Exponent n of f_ij^n, typically 4.
    pub exponent: Real,
}

impl ArtificialStress {
    /// Monaghan's (2000) values, the default: epsilon = 0.3, n = 4.
    pub const MONAGHAN: ArtificialStress = ArtificialStress {
        epsilon: 0.3,
        exponent: 4.0,
    };
}

/// The artificial stress tensor R of a particle (already divided by rho^2).
#[inline]
pub fn artificial_stress_tensor<const D: usize>(
    sigma: &Matrix<D>,
    rho: Real,
    epsilon: Real,
) -> Matrix<D> {
    let (l, q) = symmetric_eigen(sigma);
    if l.iter().all(|&s| s <= 0.0) {
        return Matrix::<D>::zeros();
    }
    let r = l.map(|s| {
        if s > 0.0 {
            -epsilon * s / (rho * rho)
        } else {
            0.0
        }
    });
    q * Matrix::<D>::from_diagonal(&r) * q.transpose()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_tensile_principal_stresses_are_opposed() {
        let sigma = Matrix::<2>::new(2e8, 0.0, 0.0, -1e8);
        let r = artificial_stress_tensor(&sigma, 7870.0, 0.3);
        assert!((r[(0, 0)] + 0.3 * 2e8 / (7870.0f64 * 7870.0)).abs() < 1e-12 * r[(0, 0)].abs());
        assert!(r[(1, 1)].abs() < 1e-9 * r[(0, 0)].abs());
        assert_eq!(
            artificial_stress_tensor(&(-sigma.abs()), 7870.0, 0.3),
            Matrix::<2>::zeros()
        );
    }
}
