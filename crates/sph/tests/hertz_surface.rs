//! Line contact against Hertz with the surface contact (total-Lagrangian): two steel cylinder caps with the radii
//! of curvature of the paper's flanks at the pitch point (rho = 14.365 mm and 28.730 mm), pressed together by an
//! impact, as in `hertz.rs`, but meeting at their exact surfaces. At every instant whose Hertz half-width
//! b = sqrt(4 F R / (pi E*)) spans at least eight spacings, the largest normal contact pressure on the surface is
//! compared with p0 = sqrt(F E* / (pi R)) for that instant's contact force per unit width F (1/R = 1/rho_1 +
//! 1/rho_2, E* = E / (2 (1 - nu^2))); the force-approach curve is printed.
//!
//! The resolution study: `cargo test --release -p sph --test hertz_surface -- --ignored --nocapture`.

mod common;

use common::cylinder_cap;
use sph::equations::surface_contact::SurfaceContactSettings;
use sph::total_lagrangian::{TlSettings, TotalLagrangianSolver};
use sph::{CubicSpline, ElasticMaterial, SolverSettings};

const RHO_1: f64 = 14.365e-3;
const RHO_2: f64 = 28.730e-3;
/// Half the width of each cap, m.
const HALF_WIDTH: f64 = 1.2e-3;
/// Depth of each cap, m.
const DEPTH: f64 = 1.2e-3;

struct HertzRun {
    /// Mean and largest deviation of p_max / p0 over the instants with b >= 8 dx.
    mean: f64,
    worst: f64,
    samples: usize,
    widest_b_dx: f64,
}

fn study(dx: f64, speed: f64, end: f64, print_curve: bool) -> HertzRun {
    let m = ElasticMaterial::STEEL;
    let e_star = m.youngs_modulus / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
    let r = 1.0 / (1.0 / RHO_1 + 1.0 / RHO_2);
    let tl = TlSettings::default();
    let settings = SolverSettings {
        // Hertz is elastic: the contact dashpot (a pressure proportional to the closing rate) is off.
        contact: sph::Contact::new(SurfaceContactSettings {
            damping: 0.0,
            ..SurfaceContactSettings::default()
        }),
        ..SolverSettings::paper(dx)
    };
    let mut solver = TotalLagrangianSolver::<CubicSpline, 2>::new(
        settings,
        vec![
            cylinder_cap("pinion", RHO_1, -1.0, dx, speed, HALF_WIDTH, DEPTH),
            cylinder_cap("wheel", RHO_2, 1.0, dx, speed, HALF_WIDTH, DEPTH),
        ],
        tl,
    )
    .unwrap();
    let bottom = |s: &TotalLagrangianSolver<CubicSpline, 2>, body: u16| {
        // Mean vertical displacement of a body's deepest particles (the far side of the cap).
        let p = s.particles();
        let x0 = s.reference_positions();
        let deep: Vec<f64> = (0..p.len())
            .filter(|&i| p.body[i] == body && (x0[i][1].abs() - DEPTH).abs() < 1.5 * dx)
            .map(|i| p.position[i][1] - x0[i][1])
            .collect();
        deep.iter().sum::<f64>() / deep.len() as f64
    };
    let (mut ratios, mut widest) = (Vec::new(), 0.0f64);
    let mut next_print = 0.0;
    while solver.time() < end {
        solver.step().unwrap();
        let force = -solver.contact_forces()[0][1];
        if force <= 0.0 {
            continue;
        }
        let p_max = solver
            .contact_surfaces()
            .expect("surface contact")
            .max_pressure();
        let b = (4.0 * force * r / (std::f64::consts::PI * e_star)).sqrt();
        widest = widest.max(b);
        let p0 = (force * e_star / (std::f64::consts::PI * r)).sqrt();
        if b >= 8.0 * dx {
            ratios.push(p_max / p0);
        }
        if print_curve && solver.time() >= next_print {
            let approach = bottom(&solver, 0) - bottom(&solver, 1);
            println!(
                "  t = {:.3} us: F = {:.4e} N/m, approach {:.4e} m, b = {:.2} dx, p_max / p0 = {:.4}",
                solver.time() * 1e6,
                force,
                approach,
                b / dx,
                p_max / p0
            );
            next_print += end / 10.0;
        }
    }
    let mean = ratios.iter().sum::<f64>() / ratios.len().max(1) as f64;
    let worst = ratios.iter().map(|q| (q - 1.0).abs()).fold(0.0, f64::max);
    HertzRun {
        mean,
        worst,
        samples: ratios.len(),
        widest_b_dx: widest / dx,
    }
}

fn report(dx: f64, h: &HertzRun) {
    println!(
        "dx = {:.1} um: widest b = {:.2} dx; over {} steps with b >= 8 dx p_max / p0 = {:.4} on average, largest \
         deviation {:.2}%",
        dx * 1e6,
        h.widest_b_dx,
        h.samples,
        h.mean,
        100.0 * h.worst
    );
}

/// An impact at 2 x 8 m/s over 1.5 us, caps 2.4 mm wide and 1.2 mm deep (about 7 Hertz half-widths: the caps
/// barely bend). At the instants with b >= 8 dx the largest contact pressure is within 5% of p0 on average and
/// within 10% at every instant. Measured (docs/validation.md): dx = 14 um, mean 0.958, largest deviation 7.9%;
/// while the force rises the ratio is 0.96-0.99, while it falls 0.92-0.95 at either resolution, a dynamic effect
/// of the unloading, not of the spacing.
#[test]
fn peak_contact_pressure_matches_hertz_with_the_surface_contact() {
    let dx = 14e-6;
    let h = study(dx, 8.0, 1.5e-6, true);
    report(dx, &h);
    assert!(h.samples > 100, "{} samples with b >= 8 dx", h.samples);
    assert!((h.mean - 1.0).abs() < 0.05, "{}", h.mean);
    assert!(h.worst < 0.10, "{}", h.worst);
}

/// The resolution study: dx = 14 and 10 um; the mean deviation falls with the spacing.
#[test]
#[ignore]
fn hertz_with_the_surface_contact_converges() {
    let runs: Vec<(f64, HertzRun)> = [14e-6, 10e-6]
        .iter()
        .map(|&dx| (dx, study(dx, 8.0, 1.5e-6, false)))
        .collect();
    for (dx, h) in &runs {
        report(*dx, h);
        assert!((h.mean - 1.0).abs() < 0.05 && h.worst < 0.10);
    }
    assert!((runs[1].1.mean - 1.0).abs() < (runs[0].1.mean - 1.0).abs());
}
