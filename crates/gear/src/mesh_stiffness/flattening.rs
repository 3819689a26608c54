//! The contact flattening of a tooth pair: how far each flank's contact point approaches its tooth's centreline
//! under the Hertz pressure of the pair's line load (Weber & Banaschek 1953).
//!
//! A line contact of half-width a carries the Hertz pressure p0 sqrt(1 - s^2 / a^2), P = pi a p0 / 2 per unit
//! face width. On the load axis of a half-plane the stresses are (McEwen 1949; Johnson, Contact Mechanics, 4.3)
//!
//!   sigma_n = -p0 a / sqrt(a^2 + d^2),   sigma_t = -p0 [(a^2 + 2 d^2) / (a sqrt(a^2 + d^2)) - 2 d / a]
//!
//! at depth d, and the strain along the axis is (sigma_n - nu' sigma_t) / E' (E', nu' of the plane model).
//! Integrated from the surface to depth h, the approach of the contact point to the point at depth h is
//!
//!   delta = (2 P / (pi E')) [asinh(h / a) - nu' h / (h + sqrt(h^2 + a^2))],
//!
//! which for h >> a is Weber's (2 P / (pi E')) [ln(2 h / a) - nu' / 2]. The cantilever model bends and shears
//! the tooth's centreline, so the depth is the distance from the contact point to the centreline along the load
//! line, h = x_c / cos(alpha_1); the flattening is the part of the flank's displacement the beam does not carry.
//! It grows with the logarithm of 1 / a, so the pair stiffens with the load (a ~ sqrt(P)), as a Hertzian
//! contact must; Yang & Sun's k_h = pi E' / 4 is the same compliance with the bracket fixed at 1 per flank.

use std::f64::consts::PI;

/// Where the flanks touch: their radii of curvature and their depths to the centreline, driver then driven, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ContactGeometry {
    /// Radii of curvature of the flanks at the contact (r_b tan a_y of each involute).
    pub curvature_radii: [f64; 2],
    /// Distance from each contact point to its tooth's centreline along the load line.
    pub depths: [f64; 2],
}

impl ContactGeometry {
    /// The reduced radius R = rho_1 rho_2 / (rho_1 + rho_2) of the two convex flanks.
    pub(crate) fn reduced_radius(&self) -> f64 {
        let [r1, r2] = self.curvature_radii;
        r1 * r2 / (r1 + r2)
    }

    /// Hertz half-width of the contact at `line_load` (N/m) between flanks of one material with plane modulus
    /// `modulus`: a = sqrt(4 P R / (pi E*)) with E* = E' / 2.
    pub(crate) fn half_width(&self, line_load: f64, modulus: f64) -> f64 {
        (8.0 * line_load * self.reduced_radius() / (PI * modulus)).sqrt()
    }

    /// Compliance of both flanks' flattening at `line_load`, delta / P (m^2/N): the secant compliance of the
    /// contact, which depends on the load through a.
    pub(crate) fn compliance(&self, line_load: f64, modulus: f64, poisson: f64) -> f64 {
        let a = self.half_width(line_load, modulus);
        let flank = |h: f64| (h / a).asinh() - poisson * h / (h + h.hypot(a));
        2.0 / (PI * modulus) * (flank(self.depths[0]) + flank(self.depths[1]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh_stiffness::quadrature::GaussLegendre;

    #[test]
    fn the_approach_is_the_integral_of_the_hertz_strain_on_the_axis() {
        // McEwen's stresses on the axis, integrated numerically (substituting d = a sinh t, which makes the
        // integrand smooth) against the closed form, for depths from a/10 to 100 a.
        let (modulus, poisson) = (226.4e9, 0.4286);
        let (load, radius) = (2.128e5, 9.57e-3);
        for depth in [1.5e-5, 1.5e-4, 1.0e-3, 1.5e-2] {
            let g = ContactGeometry {
                curvature_radii: [2.0 * radius, 2.0 * radius],
                depths: [depth, depth],
            };
            let a = g.half_width(load, modulus);
            let p0 = 2.0 * load / (PI * a);
            let strain = |d: f64| {
                let r = a.hypot(d);
                let normal = -p0 * a / r;
                let tangential = -p0 * ((a * a + 2.0 * d * d) / (a * r) - 2.0 * d / a);
                -(normal - poisson * tangential) / modulus
            };
            let rule = GaussLegendre::new(64);
            let t_max = (depth / a).asinh();
            let [integral] = rule.integrate(0.0, t_max, |t| [strain(a * t.sinh()) * a * t.cosh()]);
            let closed = g.compliance(load, modulus, poisson) * load / 2.0;
            assert!(
                (integral - closed).abs() <= 1e-10 * closed,
                "depth {depth}: {integral} vs {closed}"
            );
        }
    }

    #[test]
    fn far_from_the_contact_it_is_webers_logarithm() {
        // h >> a: (2 P / (pi E')) [ln(2 h / a) - nu' / 2] per flank; the terms left out are of order (a / h)^2 / 4
        // against a bracket of about 7 (here a / h = 1/30: 5.8e-5 relative measured).
        let (modulus, poisson, load) = (2.0e11, 0.3, 1.0e5);
        let g = ContactGeometry {
            curvature_radii: [0.01, 0.03],
            depths: [3e-3, 4e-3],
        };
        let a = g.half_width(load, modulus);
        let weber: f64 = g
            .depths
            .iter()
            .map(|h| (2.0 * h / a).ln() - poisson / 2.0)
            .sum::<f64>()
            * 2.0
            / (PI * modulus);
        let c = g.compliance(load, modulus, poisson);
        let bound = (a / g.depths[0]).powi(2) / 4.0;
        assert!((c - weber).abs() <= bound * c, "{c} vs {weber}");
    }
}
