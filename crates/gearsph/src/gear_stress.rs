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
