//! Linear elastic material constants and the wave speeds derived from them.

use crate::math::Real;
use serde::{Deserialize, Serialize};

/// How a 2D model treats the out-of-plane direction; 3D models use [`StressState::ThreeD`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum StressState {
    /// eps_zz = 0; sigma_zz = lambda tr(eps) is carried (von Mises uses it).
    PlaneStrain,
    /// sigma_zz = 0; the in-plane law uses the reduced Lame constant 2 lambda mu / (lambda + 2 mu).
    PlaneStress,
    /// Full three-dimensional stress.
    ThreeD,
}

/// An isotropic linear elastic material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElasticMaterial {
    /// Reference density rho_0, kg/m^3.
    pub density: Real,
    /// Young's modulus E, Pa.
    pub youngs_modulus: Real,
    /// Poisson's ratio nu, in (0, 0.5).
    pub poisson_ratio: Real,
}

impl ElasticMaterial {
    /// The paper's steel: E = 206 GPa, nu = 0.3, rho = 7870 kg/m^3 (Imin & Geni 2014, sec. 3.5).
    pub const STEEL: ElasticMaterial = ElasticMaterial {
        density: 7870.0,
        youngs_modulus: 206e9,
        poisson_ratio: 0.3,
    };

    /// Shear modulus mu = E / (2 (1 + nu)).
    pub fn shear_modulus(&self) -> Real {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Lame's first parameter lambda = E nu / ((1 + nu)(1 - 2 nu)).
    pub fn lame_lambda(&self) -> Real {
        let nu = self.poisson_ratio;
        self.youngs_modulus * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    }

    /// The lambda of the in-plane law: lambda itself, or 2 lambda mu / (lambda + 2 mu) in plane stress.
    pub fn effective_lambda(&self, state: StressState) -> Real {
        let (l, m) = (self.lame_lambda(), self.shear_modulus());
        match state {
            StressState::PlaneStress => 2.0 * l * m / (l + 2.0 * m),
            _ => l,
        }
    }

    /// Longitudinal (P) wave speed c_p = sqrt((lambda_eff + 2 mu) / rho); in plane stress sqrt(E / (rho (1 - nu^2))).
    pub fn p_wave_speed(&self, state: StressState) -> Real {
        ((self.effective_lambda(state) + 2.0 * self.shear_modulus()) / self.density).sqrt()
    }

    /// Shear wave speed c_s = sqrt(mu / rho).
    pub fn s_wave_speed(&self) -> Real {
        (self.shear_modulus() / self.density).sqrt()
    }

    /// Strain energy density of a stress state (sigma with its zz component), J/m^3:
    /// `w = ((1 + nu) sigma:sigma - nu tr(sigma)^2) / (2E)`.
    pub fn strain_energy_density(&self, sigma_dot_sigma: Real, trace: Real) -> Real {
        ((1.0 + self.poisson_ratio) * sigma_dot_sigma - self.poisson_ratio * trace * trace)
            / (2.0 * self.youngs_modulus)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steel_wave_speeds() {
        let s = ElasticMaterial::STEEL;
        // c_p = sqrt(E (1 - nu) / (rho (1 + nu)(1 - 2 nu))) = 5936 m/s for the paper's steel.
        let cp = s.p_wave_speed(StressState::PlaneStrain);
        assert!((cp - 5936.0).abs() < 1.0, "{cp}");
        assert_eq!(cp, s.p_wave_speed(StressState::ThreeD));
        let cps = s.p_wave_speed(StressState::PlaneStress);
        let expected = (206e9_f64 / (7870.0 * (1.0 - 0.09))).sqrt();
        assert!((cps - expected).abs() < 1e-9 * expected);
    }

    #[test]
    fn uniaxial_strain_energy() {
        // Uniaxial stress s: w = s^2 / (2E).
        let s = ElasticMaterial::STEEL;
        let w = s.strain_energy_density(1e8 * 1e8, 1e8);
        assert!((w - 1e16 / (2.0 * 206e9)).abs() < 1e-9 * w);
    }
}
