//! The settings of the surface contact: penalty stiffness, damping, friction, and the bulk modulus and density
//! they scale with.

use crate::math::Real;
use serde::{Deserialize, Serialize};

/// Settings of the surface contact (see the module documentation for the law).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SurfaceContactSettings {
    /// Stiffness scale `s`: the penalty per unit area is `s M / dx`. Default 1.
    pub stiffness_scale: Real,
    /// Fraction of critical damping `zeta` of a surface layer. Default 1 (as the particle-pair penalty contact).
    pub damping: Real,
    /// Coulomb friction coefficient `mu`. Default 0.
    pub friction: Real,
    /// P-wave modulus M, Pa; 0 (the default) stands for the largest of the bodies', filled in at set-up.
    pub modulus: Real,
    /// Density of the dashpot's layer, kg/m^3; 0 (the default) stands for the largest of the bodies'.
    pub density: Real,
}

impl Default for SurfaceContactSettings {
    fn default() -> Self {
        SurfaceContactSettings {
            stiffness_scale: 1.0,
            damping: crate::equations::penalty::DEFAULT_DAMPING,
            friction: 0.0,
            modulus: 0.0,
            density: 0.0,
        }
    }
}

impl SurfaceContactSettings {
    /// These settings with the modulus and the density filled in (where 0) from the bodies'
    /// `(P-wave modulus, density)`.
    pub fn with_bodies(&self, bodies: impl IntoIterator<Item = (Real, Real)>) -> Self {
        let mut s = *self;
        let (m, rho) = bodies.into_iter().fold((0.0, 0.0), |(m, r), (bm, br)| {
            (Real::max(m, bm), Real::max(r, br))
        });
        if s.modulus == 0.0 {
            s.modulus = m;
        }
        if s.density == 0.0 {
            s.density = rho;
        }
        s
    }

    /// Penalty per unit area `eps = s M / dx`, Pa/m.
    pub fn penalty(&self, spacing: Real) -> Real {
        self.stiffness_scale * self.modulus / spacing
    }

    /// Dashpot per unit area `c_d = 2 zeta sqrt(eps rho dx / 2)`, Pa s/m.
    pub fn dashpot(&self, spacing: Real) -> Real {
        2.0 * self.damping * (self.penalty(spacing) * self.density * spacing / 2.0).sqrt()
    }

    /// Whether every coefficient is finite and non-negative.
    pub fn is_valid(&self) -> bool {
        [
            self.stiffness_scale,
            self.damping,
            self.friction,
            self.modulus,
            self.density,
        ]
        .iter()
        .all(|v| v.is_finite() && *v >= 0.0)
    }
}
