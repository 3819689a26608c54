//! Gear quantities a run records besides the solver's fields: each gear's root stress (the largest maximum
//! principal stress in its fillets) and the curvature of the flanks at the first contact point.

use crate::model::{GearModel, Model};
use sph::Simulation;

/// Names of the gear bodies whose root stress the history records (empty without a gear pair).
pub const GEAR_NAMES: [&str; 2] = ["driver", "driven"];

/// The solver's indices of each gear's fillet particles (empty without a gear pair).
pub fn fillet_storage<const D: usize>(
    solver: &impl Simulation<D>,
    model: &Model<D>,
) -> Vec<Vec<usize>> {
    let Some(g) = &model.gear else {
        return Vec::new();
    };
    let p = solver.particles();
    let mut storage = vec![0usize; p.len()];
    for (i, &o) in p.original_index.iter().enumerate() {
        storage[o as usize] = i;
    }
    let mut first = 0;
    g.fillets
        .iter()
        .zip(&model.bodies)
        .map(|(fillet, body)| {
            let v = fillet.iter().map(|&k| storage[first + k]).collect();
            first += body.positions.len();
            v
        })
        .collect()
}

/// Largest maximum principal stress among `particles` (sigma_zz included in plane strain), Pa.
pub fn root_stress<const D: usize>(solver: &impl Simulation<D>, particles: &[usize]) -> f64 {
    let p = solver.particles();
    particles
        .iter()
        .map(|&i| {
            let (values, _) = sph::math::symmetric_eigen(&p.stress[i]);
            let top = values.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            if D == 2 {
                top.max(p.stress_zz[i])
            } else {
                top
            }
        })
        .fold(f64::NEG_INFINITY, f64::max)
        .max(0.0)
}

/// The radius of the first contact point on the driven gear and the reduced radius of curvature of the two
/// involutes there, `rho_red = rho_1 rho_2 / (rho_1 + rho_2)` with `rho_i = sqrt(r_i^2 - r_bi^2)`, m.
pub fn contact_curvature(g: &GearModel) -> (f64, f64) {
    let c = g.placement.contact_point;
    let radius = |centre: [f64; 2]| (c[0] - centre[0]).hypot(c[1] - centre[1]);
    let (r1, r2) = (
        radius(g.placement.driver.centre),
        radius(g.placement.driven.centre),
    );
    let rho = |r: f64, rb: f64| (r * r - rb * rb).max(0.0).sqrt();
    let rho1 = rho(r1, g.pair.driver().base_radius());
    let rho2 = rho(r2, g.pair.driven().base_radius());
    (r2, rho1 * rho2 / (rho1 + rho2))
}

/// Hertz's peak pressure of two cylinders of reduced radius `reduced_radius` under a line load `force` (N/m):
/// `p0 = sqrt(F' E* / (pi rho_red))`, with the contact modulus `E* = E / (2 (1 - nu^2))` of two bodies of one
/// material, Pa.
pub fn hertz_peak_pressure(
    force: f64,
    reduced_radius: f64,
    material: &sph::ElasticMaterial,
) -> f64 {
    let e_star = material.youngs_modulus / (2.0 * (1.0 - material.poisson_ratio.powi(2)));
    (force * e_star / (std::f64::consts::PI * reduced_radius)).sqrt()
}

/// The largest relative deviation of the contact pressure from [`hertz_peak_pressure`] of the same row's force,
/// over the history rows whose contact force exceeds half its peak, and how many rows that is; `force` and
/// `pressure` are the history's `contact_force_n` and `max_contact_pressure_pa`.
pub fn hertz_deviation(
    force: &[f64],
    pressure: &[f64],
    reduced_radius: f64,
    material: &sph::ElasticMaterial,
) -> (f64, usize) {
    let peak = force.iter().cloned().fold(0.0, f64::max);
    force
        .iter()
        .zip(pressure)
        .filter(|(f, _)| peak > 0.0 && **f > 0.5 * peak)
        .fold((0.0, 0), |(worst, n), (f, p)| {
            let p0 = hertz_peak_pressure(*f, reduced_radius, material);
            (f64::max(worst, (p / p0 - 1.0).abs()), n + 1)
        })
}
