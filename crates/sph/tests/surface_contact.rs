//! The surface-to-surface contact (total-Lagrangian, 2D): the contact patch test with unlike spacings, energy
//! through an impact, Coulomb friction against rigid-body impact theory, thread-count independence.
//!
//! Known limit (docs/validation.md): a vertex sliding past a corner of the other body's polyline (block edges)
//! changes its closest segment abruptly, and the energy with it (1.7% on a block sliding past another's corner);
//! curved and face-to-face contacts conserve energy.

mod common;

use common::{block_with_surface, disc_with_surface, with_threads};
use sph::diagnostics::body_stats;
use sph::equations::penalty::PenaltySettings;
use sph::equations::surface_contact::SurfaceContactSettings;
use sph::total_lagrangian::{TlSettings, TotalLagrangianSolver};
use sph::Contact;
use sph::{CubicSpline, ElasticMaterial, SolverSettings, StressState};

type Tl = TotalLagrangianSolver<CubicSpline, 2>;

const DX: f64 = 0.2e-3;

/// The paper's settings at `dx` with the surface contact of `damping` and `friction`.
fn surface_settings(dx: f64, damping: f64, friction: f64) -> SolverSettings {
    SolverSettings {
        contact: Contact::new(SurfaceContactSettings {
            damping,
            friction,
            ..SurfaceContactSettings::default()
        }),
        ..SolverSettings::paper(dx)
    }
}

/// Two blocks, 20 mm wide, meeting on y = 0 at `v` each: the lower one of spacing DX and 25 rows (5 mm), the
/// upper one of spacing `ratio` DX and as many rows as fill 5 mm.
fn blocks(ratio: f64, v: [f64; 2], settings: SolverSettings) -> Tl {
    let width = 20e-3;
    let depth = 5e-3;
    let d2 = ratio * DX;
    let lower = block_with_surface(
        "lower",
        [-0.5 * width, -depth],
        (width / DX).round() as usize,
        (depth / DX).round() as usize,
        DX,
        [v[0], v[1]],
    );
    let (nx2, ny2) = ((width / d2).round() as usize, (depth / d2).round() as usize);
    let upper = block_with_surface(
        "upper",
        [-0.5 * nx2 as f64 * d2, 0.0],
        nx2,
        ny2,
        d2,
        [-v[0], -v[1]],
    );
    Tl::new(settings, vec![lower, upper], TlSettings::default()).unwrap()
}

/// The contact patch test: flat blocks with spacings dx and 0.7 dx, impact at 1 m/s (0.5 m/s each). While the
/// waves are plane (the release waves from the free sides have not reached the middle), the normal contact
/// pressure at every surface vertex of either body in the middle 6 mm of the interface is within 2% of their
/// mean (no checkerboard), and the mean is rho c_p v_rel / 2 (plane strain) within 3%.
#[test]
fn contact_patch_test_unlike_spacings_uniform_pressure_at_rho_c_v_over_2() {
    let v_rel: f64 = 1.0;
    let mut solver = blocks(0.7, [0.0, 0.5 * v_rel], surface_settings(DX, 1.0, 0.0));
    let m = ElasticMaterial::STEEL;
    let c = m.p_wave_speed(StressState::PlaneStrain);
    let expected = m.density * c * v_rel / 2.0;
    let mut worst_spread: f64 = 0.0;
    let mut worst_mean: f64 = 0.0;
    let mut samples = 0;
    while solver.time() < 1.0e-6 {
        solver.step().unwrap();
        if solver.time() < 0.4e-6 {
            continue;
        }
        let surfaces = solver.contact_surfaces().expect("surface contact");
        let pressures = surfaces.pressures();
        let middle: Vec<f64> = surfaces
            .positions()
            .iter()
            .zip(&pressures)
            .filter(|(y, _)| y[0].abs() < 3e-3 && y[1].abs() < 0.5 * DX)
            .map(|(_, p)| *p)
            .collect();
        let mean = middle.iter().sum::<f64>() / middle.len() as f64;
        let spread = middle
            .iter()
            .map(|p| (p / mean - 1.0).abs())
            .fold(0.0, f64::max);
        worst_spread = worst_spread.max(spread);
        worst_mean = worst_mean.max((mean / expected - 1.0).abs());
        samples += 1;
        assert!(middle.len() > 60, "{} vertices in the middle", middle.len());
    }
    println!(
        "patch test (dx and 0.7 dx), 0.4-1.0 us over {samples} steps: largest deviation from the mean along the \
         interface {:.3}%, mean pressure within {:.3}% of rho c v / 2 = {:.3} MPa",
        100.0 * worst_spread,
        100.0 * worst_mean,
        expected * 1e-6
    );
    assert!(worst_spread < 0.02, "{worst_spread}");
    assert!(worst_mean < 0.03, "{worst_mean}");
}

/// Kinetic + strain (St Venant-Kirchhoff) + hourglass + contact energy of a run, J/m.
fn total_energy(s: &Tl) -> f64 {
    let kinetic: f64 = body_stats(s).iter().map(|b| b.kinetic_energy).sum();
    kinetic
        + s.strain_energy().iter().sum::<f64>()
        + s.hourglass_energy().iter().sum::<f64>()
        + s.contact_energy()
}

/// Runs to `end` and returns the largest relative deviation of the total energy, whether the bodies touched
/// and whether they are apart at the end.
fn energy_deviation(mut solver: Tl, end: f64) -> (f64, bool, bool) {
    let e0 = total_energy(&solver);
    let (mut worst, mut touched): (f64, bool) = (0.0, false);
    while solver.time() < end {
        solver.step().unwrap();
        touched |= solver.contact_energy() > 0.0;
        worst = worst.max((total_energy(&solver) / e0 - 1.0).abs());
    }
    (worst, touched, solver.contact_energy() == 0.0)
}

/// With viscosity, contact damping and friction off the contact is conservative: kinetic + strain (St
/// Venant-Kirchhoff) + hourglass + contact energy stays within 0.5% of its initial value through an impact, from
/// first touch to after the bodies separate: two discs (radius 3 mm) meeting off-centre, so that their surfaces
/// also slide, and two blocks with unlike spacings (dx, 0.8 dx) meeting face to face.
#[test]
fn energy_is_conserved_through_a_surface_contact() {
    let mut settings = surface_settings(DX, 0.0, 0.0);
    settings.viscosity = None;
    let tl = TlSettings::default();
    let (r, offset): (f64, f64) = (3e-3, 1e-3);
    let cx = (r * r - offset * offset).sqrt();
    let discs = vec![
        disc_with_surface("a", [-cx, -offset], r, DX, [2.0, 0.0]),
        disc_with_surface("b", [cx, offset], r, DX, [-2.0, 0.0]),
    ];
    let (worst_discs, touched, apart) =
        energy_deviation(Tl::new(settings.clone(), discs, tl).unwrap(), 8e-6);
    println!(
        "discs off-centre: largest energy deviation {:.4}% (touched {touched}, apart after {apart})",
        100.0 * worst_discs
    );
    assert!(touched && apart);
    let d2 = 0.8 * DX;
    let blocks = vec![
        block_with_surface("lower", [-2e-3, -3e-3], 20, 15, DX, [0.0, 2.0]),
        block_with_surface("upper", [-2e-3, 0.0], 25, 19, d2, [0.0, -2.0]),
    ];
    let (worst_blocks, touched, apart) =
        energy_deviation(Tl::new(settings, blocks, tl).unwrap(), 2e-6);
    println!(
        "blocks (dx, 0.8 dx) face to face: largest energy deviation {:.4}% (touched {touched}, apart after {apart})",
        100.0 * worst_blocks
    );
    assert!(touched && apart);
    assert!(worst_discs < 0.005, "{worst_discs}");
    assert!(worst_blocks < 0.005, "{worst_blocks}");
}

/// Coulomb friction against rigid-body impact theory: a block strikes a plate obliquely (normal 1 m/s,
/// tangential 4 m/s), sliding throughout, so the tangential impulse is mu times the normal one and the block's
/// change of tangential velocity is mu times its change of normal velocity, whatever the force history; within
/// 5%.
#[test]
fn friction_impulse_is_mu_times_the_normal_impulse_while_sliding() {
    let mu = 0.3;
    let mut settings = surface_settings(DX, 0.0, mu);
    settings.viscosity = None;
    let plate = block_with_surface("plate", [-6e-3, -2e-3], 60, 10, DX, [0.0, 0.0]);
    let striker = block_with_surface("striker", [-2e-3, 0.0], 20, 10, DX, [4.0, -1.0]);
    let mut solver = Tl::new(settings, vec![plate, striker], TlSettings::default()).unwrap();
    let v0 = body_stats(&solver)[1].com_velocity();
    let mut touched = false;
    while solver.time() < 3.0e-6 {
        solver.step().unwrap();
        touched |= solver.contact_energy() > 0.0;
        if touched && solver.contact_energy() == 0.0 && solver.time() > 1.0e-6 {
            break;
        }
    }
    let v1 = body_stats(&solver)[1].com_velocity();
    let (dvt, dvn) = (v1[0] - v0[0], v1[1] - v0[1]);
    let ratio = -dvt / dvn;
    println!(
        "oblique impact: dv_n = {dvn:.4} m/s, dv_t = {dvt:.4} m/s, ratio {ratio:.4} (mu = {mu}), still sliding: \
         {:.3} m/s",
        v1[0]
    );
    assert!(touched && dvn > 0.5, "{dvn}");
    assert!((ratio / mu - 1.0).abs() < 0.05, "{ratio}");
}

#[test]
fn surface_contact_results_do_not_depend_on_the_thread_count() {
    let run = |threads| {
        with_threads(threads, || {
            let mut s = blocks(0.7, [0.2, 0.5], surface_settings(DX, 1.0, 0.2));
            for _ in 0..60 {
                s.step().unwrap();
            }
            let p = s.particles();
            p.position
                .iter()
                .chain(&p.velocity)
                .flat_map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
                .collect::<Vec<u64>>()
        })
    };
    assert_eq!(run(1), run(2));
}

/// Two blocks overlapping by a fifth of a spacing, with the surface or the particle-pair contact.
fn pressed_blocks(surface: bool) -> TotalLagrangianSolver<sph::WendlandC2, 2> {
    let dx = 0.5e-3;
    let contact = match surface {
        true => Contact::new(SurfaceContactSettings::default()),
        false => Contact::new(PenaltySettings::default()),
    };
    let settings = SolverSettings {
        contact,
        ..SolverSettings::paper(dx)
    };
    let tl = TlSettings::default();
    let lower = block_with_surface("lower", [-5e-3, -4e-3], 20, 8, dx, [0.0, 0.0]);
    let upper = block_with_surface("upper", [-3e-3, -0.2 * dx], 12, 6, dx, [0.0, 0.0]);
    TotalLagrangianSolver::new(settings, vec![lower, upper], tl).unwrap()
}

/// The contact accelerations of trial positions alone (`contact_accelerations_at`, for static solutions): at the
/// solver's own positions those of its last evaluation, and at moved positions those of placing the particles
/// there.
#[test]
fn contact_accelerations_at_trial_positions_match_a_full_evaluation() {
    let dx = 0.5e-3;
    for surface in [true, false] {
        let mut solver = pressed_blocks(surface);
        let x: Vec<sph::Vector<2>> = solver.particles().position.clone();
        let mut out = vec![sph::Vector::<2>::zeros(); x.len()];
        solver.contact_accelerations_at(&x, &mut out);
        let own: Vec<sph::Vector<2>> = solver.accelerations().iter().map(|a| a.contact).collect();
        let scale = own.iter().map(|a| a.norm()).fold(0.0, f64::max);
        assert!(scale > 0.0);
        for (a, b) in out.iter().zip(&own) {
            assert!((a - b).norm() <= 1e-12 * scale, "{a} {b}");
        }
        let mut moved = x.clone();
        for (i, y) in moved.iter_mut().enumerate() {
            y[1] += 1e-3 * dx * ((i % 7) as f64 - 3.0);
        }
        solver.contact_accelerations_at(&moved, &mut out);
        solver.place_particles(&moved);
        let placed: Vec<sph::Vector<2>> =
            solver.accelerations().iter().map(|a| a.contact).collect();
        for (a, b) in out.iter().zip(&placed) {
            assert!((a - b).norm() <= 1e-9 * scale, "surface {surface}: {a} {b}");
        }
    }
}
