//! Line contact against Hertz: two steel cylinders with the radii of curvature of the paper's flanks at the
//! pitch point (rho_i = r_bi tan alpha_w: 14.365 mm and 28.730 mm for m = 4 mm, z = 21 / 42, alpha_w = 20 deg)
//! pressed together by an impact at 2 x 4 m/s. The contact zone is quasi-static (the wave crosses it in nanoseconds,
//! the force builds over a microsecond), so at every instant the peak contact pressure is compared with Hertz's
//! p0 = sqrt(F E* / (pi R)) for the instantaneous contact force per unit width F, with 1/R = 1/rho_1 + 1/rho_2,
//! E* = E / (2 (1 - nu^2)) and half-width b = sqrt(4 F R / (pi E*)). The comparison is made while b spans at
//! least four spacings. Only caps of the cylinders near the contact are modelled (2 mm wide, 0.3 mm deep).
//!
//! A resolution study, run with `cargo test --release -p sph --test hertz -- --ignored --nocapture`.

mod common;

use common::cylinder_cap;
use sph::{CubicSpline, ElasticMaterial, SolverSettings, UpdatedLagrangianSolver};

const RHO_1: f64 = 14.365e-3;
const RHO_2: f64 = 28.730e-3;
const HALF_WIDTH: f64 = 1.0e-3;
const DEPTH: f64 = 0.3e-3;
/// Speed of each cap towards the other, m/s.
const IMPACT_SPEED: f64 = 4.0;

fn study(dx: f64) -> (f64, usize, f64) {
    let m = ElasticMaterial::STEEL;
    let e_star = m.youngs_modulus / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
    let r = 1.0 / (1.0 / RHO_1 + 1.0 / RHO_2);
    let mut solver = UpdatedLagrangianSolver::<CubicSpline, 2>::new(
        SolverSettings::paper(dx),
        vec![
            cylinder_cap("pinion", RHO_1, -1.0, dx, IMPACT_SPEED, HALF_WIDTH, DEPTH),
            cylinder_cap("wheel", RHO_2, 1.0, dx, IMPACT_SPEED, HALF_WIDTH, DEPTH),
        ],
    )
    .unwrap();
    let (mut ratios, mut widest) = (Vec::new(), 0.0f64);
    while solver.time() < 1.5e-6 {
        solver.step().unwrap();
        let p = solver.particles();
        let acc = solver.accelerations();
        // Contact force on the lower cap, and the contact pressure as the force per unit width carried by each
        // column of particles (all rows of a column share the force across the contact) over its width dx.
        let mut force = 0.0;
        let n = (HALF_WIDTH / dx) as i64;
        let mut columns = vec![0.0; (2 * n + 1) as usize];
        for (i, a) in acc.iter().enumerate() {
            if p.body[i] == 0 {
                let f = a.contact[1] * p.mass[i];
                force -= f;
                let k = ((p.position[i][0] / dx).round() as i64 + n).clamp(0, 2 * n) as usize;
                columns[k] -= f;
            }
        }
        let p_max = columns.iter().cloned().fold(0.0, f64::max) / dx;
        if force <= 0.0 {
            continue;
        }
        let b = (4.0 * force * r / (std::f64::consts::PI * e_star)).sqrt();
        widest = widest.max(b);
        if b >= 4.0 * dx {
            let p0 = (force * e_star / (std::f64::consts::PI * r)).sqrt();
            ratios.push(p_max / p0);
        }
    }
    let mean = if ratios.is_empty() {
        f64::NAN
    } else {
        ratios.iter().sum::<f64>() / ratios.len() as f64
    };
    (mean, ratios.len(), widest / dx)
}

/// The coarsest resolution of the study, run in CI.
#[test]
fn peak_contact_pressure_matches_hertz_coarse() {
    let (ratio, samples, b_dx) = study(14e-6);
    println!("dx = 14 um: widest b = {b_dx:.2} dx; p_max / p0 = {ratio:.4} over {samples} steps with b >= 4 dx");
    assert!(samples > 0 && (ratio - 1.0).abs() < 0.15, "{ratio}");
}

#[test]
#[ignore]
fn peak_contact_pressure_matches_hertz() {
    let mut ratios = Vec::new();
    for dx in [14e-6, 10e-6, 7e-6] {
        let (ratio, samples, b_dx) = study(dx);
        println!("dx = {:.0} um: widest b = {b_dx:.2} dx; p_max / p0 = {ratio:.4} over {samples} steps with b >= 4 dx", dx * 1e6);
        // Every resolution within 15%, each over steps that resolve the contact.
        assert!(
            samples > 0 && (ratio - 1.0).abs() < 0.15,
            "dx = {dx}: {ratio}"
        );
        ratios.push(ratio);
    }
    // Converging: the finest is closer to Hertz than the coarsest.
    assert!(
        (ratios[2] - 1.0).abs() < (ratios[0] - 1.0).abs(),
        "{ratios:?}"
    );
}
