//! Point contact against Hertz with the surface contact in 3D (total-Lagrangian, triangulated surfaces): a steel
//! spherical cap (particles in shells fitted to the sphere, its surface vertices on the exact sphere) strikes a
//! steel box. At every instant whose Hertz contact radius a = (3 F R / (4 E*))^(1/3) spans at least five spacings,
//! the largest normal contact pressure is compared with p0 = (6 F E*^2 / (pi^3 R^2))^(1/3) and the measured
//! contact radius with a, for that instant's contact force F (E* = E / (2 (1 - nu^2)), R the sphere's radius).
//! The contact radius is measured two ways on the box's surface: from the traction's second moment
//! (`sum p A r^2 / sum p A = 2 a^2 / 5` for Hertz's distribution; asserted) and from the area A of the penetrating
//! vertices' tributary cells, `sqrt(A / pi)` (printed: it moves in steps of whole cells).
//!
//! The larger run: `cargo test --release -p sph --test hertz_surface_3d -- --ignored --nocapture`.

mod common;

use common::{block3_with_surface, spherical_cap};
use sph::equations::surface_contact::SurfaceContactSettings;
use sph::total_lagrangian::{TlSettings, TotalLagrangianSolver};
use sph::{CubicSpline, ElasticMaterial, SolverSettings, StressState};

/// Sizes of a run, in spacings: the sphere's radius, the cap's radius and depth, the box's half width and depth.
struct Sizes {
    radius: f64,
    cap: f64,
    cap_layers: usize,
    half_width: usize,
    layers: usize,
}

struct HertzRun {
    /// Largest deviations of p_max / p0, of the radius of the contact area and of the traction's second-moment
    /// radius from a, over the instants with a >= 5 dx.
    pressure: f64,
    radius: f64,
    moment_radius: f64,
    samples: usize,
    widest_a_dx: f64,
}

fn study(dx: f64, s: &Sizes, speed: f64, end: f64) -> HertzRun {
    let m = ElasticMaterial::STEEL;
    let e_star = m.youngs_modulus / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
    let r = s.radius * dx;
    let settings = SolverSettings {
        // Hertz is elastic: the contact dashpot is off.
        contact: sph::Contact::new(SurfaceContactSettings {
            damping: 0.0,
            ..SurfaceContactSettings::default()
        }),
        stress_state: StressState::ThreeD,
        ..SolverSettings::paper(dx)
    };
    let w = s.half_width as f64 * dx;
    let plate = block3_with_surface(
        "box",
        [-w, -w, -(s.layers as f64) * dx],
        [2 * s.half_width, 2 * s.half_width, s.layers],
        dx,
        [0.0, 0.0, speed],
    );
    let cap = spherical_cap(r, dx, speed, s.cap * dx, s.cap_layers);
    let mut solver = TotalLagrangianSolver::<CubicSpline, 3>::new(
        settings,
        vec![plate, cap],
        TlSettings::default(),
    )
    .unwrap();
    let (mut worst_p, mut worst_a, mut worst_moment) = (0.0f64, 0.0f64, 0.0f64);
    let (mut samples, mut widest) = (0, 0.0f64);
    let mut next_print = 0.0;
    while solver.time() < end {
        solver.step().unwrap();
        let force = -solver.contact_forces()[0][2];
        if force <= 0.0 {
            continue;
        }
        let surfaces = solver.contact_surfaces().expect("surface contact");
        let p_max = surfaces.max_pressure();
        let touching: f64 = (0..surfaces.len())
            .filter(|&v| surfaces.bodies()[v] == 0 && surfaces.penetrations()[v] > 0.0)
            .map(|v| surfaces.areas()[v])
            .sum();
        let a_measured = (touching / std::f64::consts::PI).sqrt();
        // The second moment of the box's traction: 2 a^2 / 5 for Hertz's p0 sqrt(1 - r^2 / a^2).
        let (mut moment, mut load) = (0.0, 0.0);
        let pressures = surfaces.pressures();
        for v in (0..surfaces.len()).filter(|&v| surfaces.bodies()[v] == 0) {
            let y = surfaces.positions()[v];
            let f = pressures[v] * surfaces.areas()[v];
            moment += f * (y[0] * y[0] + y[1] * y[1]);
            load += f;
        }
        let a_moment = (2.5 * moment / load).sqrt();
        let a = (3.0 * force * r / (4.0 * e_star)).cbrt();
        let p0 = (6.0 * force * e_star * e_star / (std::f64::consts::PI.powi(3) * r * r)).cbrt();
        widest = widest.max(a);
        if a >= 5.0 * dx {
            worst_p = worst_p.max((p_max / p0 - 1.0).abs());
            worst_a = worst_a.max((a_measured / a - 1.0).abs());
            worst_moment = worst_moment.max((a_moment / a - 1.0).abs());
            samples += 1;
        }
        if solver.time() >= next_print {
            println!(
                "  t = {:.3} us: F = {:.4e} N, a = {:.2} dx, measured {:.2} dx (area), {:.2} dx (moment), p_max / \
                 p0 = {:.4}",
                solver.time() * 1e6,
                force,
                a / dx,
                a_measured / dx,
                a_moment / dx,
                p_max / p0
            );
            next_print += end / 20.0;
        }
    }
    HertzRun {
        pressure: worst_p,
        radius: worst_a,
        moment_radius: worst_moment,
        samples,
        widest_a_dx: widest / dx,
    }
}

fn report(dx: f64, h: &HertzRun) {
    println!(
        "dx = {:.1} um: widest a = {:.2} dx; over {} steps with a >= 5 dx: largest deviation of p_max from p0 \
         {:.2}%, of the contact radius from a {:.2}% (area) and {:.2}% (second moment)",
        dx * 1e6,
        h.widest_a_dx,
        h.samples,
        100.0 * h.pressure,
        100.0 * h.radius,
        100.0 * h.moment_radius
    );
}

/// The CI size: sphere radius 60 dx, cap 18 dx wide and 15 deep, box 42 x 42 x 15 spacings, 2 x 40 m/s, 0.7 us.
/// At the instants with a >= 5 dx (5.0-6.0 dx) the largest contact pressure is within 10% of p0 and the contact
/// radius from the traction's second moment within 10% of a. Measured: p_max / p0 0.929-0.950 (largest deviation
/// 7.1%), second-moment radius 5.5-6.8% above a (6.8%); the radius of the penetrating vertices' area, a staircase
/// of whole vertex cells, 2.7-10.5% above a (10.5%, printed, not asserted): the contact is slightly wider and
/// flatter than Hertz's, as a penalty layer of compliance dx / M makes it.
#[test]
fn point_contact_pressure_and_radius_match_hertz_with_the_surface_contact_3d() {
    let dx = 0.1e-3;
    let sizes = Sizes {
        radius: 60.0,
        cap: 18.0,
        cap_layers: 15,
        half_width: 21,
        layers: 15,
    };
    let h = study(dx, &sizes, 40.0, 0.7e-6);
    report(dx, &h);
    assert!(h.samples > 50, "{} samples with a >= 5 dx", h.samples);
    assert!(h.pressure < 0.10, "{}", h.pressure);
    assert!(h.moment_radius < 0.10, "{}", h.moment_radius);
}

/// The larger run: bodies about 1.3 times wider and deeper (cap 22 dx wide and 18 deep, box 48 x 48 x 18), the
/// same sphere, speed and spacing, to 0.8 us (a up to 6.5 dx). Measured (43 s): p_max / p0 0.94-0.95 (largest
/// deviation 5.9%), contact radius from the second moment 6.8% and from the area 10.1% above a.
#[test]
#[ignore]
fn point_contact_against_hertz_larger_bodies() {
    let dx = 0.1e-3;
    let sizes = Sizes {
        radius: 60.0,
        cap: 22.0,
        cap_layers: 18,
        half_width: 24,
        layers: 18,
    };
    let h = study(dx, &sizes, 40.0, 0.8e-6);
    report(dx, &h);
    assert!(h.samples > 50, "{} samples with a >= 5 dx", h.samples);
    assert!(h.pressure < 0.10, "{}", h.pressure);
    assert!(h.moment_radius < 0.10, "{}", h.moment_radius);
}
