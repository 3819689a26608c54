//! Monaghan artificial viscosity, Imin & Geni (2014) eq. (10) with the quadratic term corrected to beta mu^2
//! (Monaghan 1992; Liu & Liu 2003 eq. 4.66).

use crate::math::{Real, Vector};
use serde::{Deserialize, Serialize};

/// Coefficients of the artificial viscosity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArtificialViscosity {
    /// Linear (bulk) coefficient alpha.
    pub alpha: Real,
    /// Quadratic (von Neumann-Richtmyer) coefficient beta.
    pub beta: Real,
    /// epsilon in the denominator r^2 + epsilon h^2, keeping mu finite as r -> 0.
    pub epsilon: Real,
}

impl ArtificialViscosity {
    /// The default: alpha = beta = 1, epsilon = 0.01 (Monaghan 1992).
    pub const DEFAULT: ArtificialViscosity = ArtificialViscosity {
        alpha: 1.0,
        beta: 1.0,
        epsilon: 0.01,
    };
}

/// Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij for approaching pairs (v_ij . x_ij < 0), else 0, with
/// `mu_ij = h v_ij . x_ij / (r^2 + epsilon h^2)`. Pi_ij >= 0: it enters the momentum equation as an extra pressure,
/// `dv_i/dt -= m_j Pi_ij grad_i W_ij`, and so only ever removes kinetic energy.
#[inline]
pub fn monaghan_pi<const D: usize>(
    x_ij: &Vector<D>,
    v_ij: &Vector<D>,
    h: Real,
    c_mean: Real,
    rho_mean: Real,
    av: &ArtificialViscosity,
) -> Real {
    let vx = v_ij.dot(x_ij);
    if vx >= 0.0 {
        return 0.0;
    }
    let mu = h * vx / (x_ij.norm_squared() + av.epsilon * h * h);
    (-av.alpha * c_mean * mu + av.beta * mu * mu) / rho_mean
}

#[cfg(test)]
mod tests {
    use super::*;

    const AV: ArtificialViscosity = ArtificialViscosity {
        alpha: 1.0,
        beta: 1.0,
        epsilon: 0.01,
    };

    #[test]
    fn zero_for_separating_pairs_positive_for_approaching() {
        let x = Vector::<2>::new(1e-3, 0.0);
        assert_eq!(
            monaghan_pi(&x, &Vector::<2>::new(1.0, 0.0), 1e-3, 5000.0, 7870.0, &AV),
            0.0
        );
        let pi = monaghan_pi(&x, &Vector::<2>::new(-1.0, 0.0), 1e-3, 5000.0, 7870.0, &AV);
        // mu = h v.x / (r^2 + 0.01 h^2) = -1e-6 / 1.01e-6
        let mu: f64 = -1.0 / 1.01;
        let expected = (-5000.0 * mu + mu * mu) / 7870.0;
        assert!((pi - expected).abs() < 1e-12 * expected);
    }
}
