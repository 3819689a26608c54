//! Total-Lagrangian formulation: exact deformation gradient of affine motions, the St Venant-Kirchhoff stress of
//! a uniaxial stretch (and the sign of the forces it creates), objectivity, equal-block impact through the
//! penalty contact, energy, thread-count independence.

mod common;

use common::{block, with_threads};
use sph::diagnostics::body_stats;
use sph::equations::penalty::PenaltySettings;
use sph::interpolate::interpolate;
use sph::total_lagrangian::deformation::st_venant_kirchhoff;
use sph::total_lagrangian::{TlSettings, TotalLagrangianSolver};
use sph::Contact;
use sph::{CubicSpline, ElasticMaterial, Matrix, SolverSettings, StressState, Vector};

type Tl = TotalLagrangianSolver<CubicSpline, 2>;

const DX: f64 = 1e-3;
/// Particles this many spacings from every face see only neighbours whose supports are full (two supports).
const INTERIOR: f64 = 5.0;

fn single_block(nx: usize, ny: usize) -> Tl {
    let body = block(
        "b",
        [-0.5 * nx as f64 * DX, -0.5 * ny as f64 * DX],
        nx,
        ny,
        DX,
        [0.0; 2],
    );
    Tl::new(SolverSettings::paper(DX), vec![body], TlSettings::default()).unwrap()
}

fn rotation(theta: f64) -> Matrix<2> {
    let (s, c) = theta.sin_cos();
    Matrix::<2>::new(c, -s, s, c)
}

#[test]
fn deformation_gradient_of_affine_motion_is_exact_everywhere() {
    let mut solver = single_block(15, 9);
    let a = Matrix::<2>::new(1.1, -0.3, 0.25, 0.8);
    let b = Vector::<2>::new(0.4e-3, -1.3e-3);
    solver.prescribe_positions(|x| a * x + b);
    let worst = solver
        .deformation_gradients()
        .iter()
        .map(|f| (f - a).norm() / a.norm())
        .fold(0.0, f64::max);
    println!("affine motion: largest relative error of F over every particle (corners included) {worst:.2e}");
    assert!(worst < 1e-10, "{worst}");
}

/// The stress force is the exact negative gradient of the discrete strain energy `U = sum_k V0_k w(F_k)`
/// (docs/total-lagrangian.md, "Momentum"), surfaces and corners included: central differences of U against
/// `m a` on a 5 x 4 block with a wobbly displacement (strain about 1e-3), viscosity and hourglass control off.
#[test]
fn stress_force_is_the_negative_gradient_of_the_strain_energy() {
    let body = block("b", [0.0, 0.0], 5, 4, DX, [0.0; 2]);
    let mut settings = SolverSettings::paper(DX);
    settings.viscosity = None;
    let tl = TlSettings {
        hourglass: 0.0,
        ..TlSettings::default()
    };
    let mut solver = Tl::new(settings, vec![body], tl).unwrap();
    let wobble = |x: &Vector<2>| {
        let k = (x[0] / DX * 7.0 + x[1] / DX * 3.0).sin();
        x + Vector::<2>::new(k, (x[0] / DX * 2.0 - x[1] / DX).cos()) * 1e-6
    };
    solver.prescribe_positions(wobble);
    let forces: Vec<Vector<2>> = solver
        .accelerations()
        .iter()
        .zip(&solver.particles().mass)
        .map(|(a, m)| a.total * *m)
        .collect();
    let scale = forces.iter().map(|f| f.norm()).fold(0.0, f64::max);
    assert!(scale > 0.0);
    let total: Vector<2> = forces.iter().sum();
    assert!(total.norm() < 1e-10 * scale, "net force {total}");
    let reference = solver.reference_positions().to_vec();
    let eps = 1e-10;
    for m in [0, 3, 9, 14, 19] {
        for axis in 0..2 {
            let mut energy = |sign: f64| {
                let x_m = reference[m];
                solver.prescribe_positions(|x| {
                    let mut y = wobble(x);
                    if *x == x_m {
                        y[axis] += sign * eps;
                    }
                    y
                });
                solver.strain_energy()[0]
            };
            let fd = -(energy(1.0) - energy(-1.0)) / (2.0 * eps);
            assert!(
                (fd - forces[m][axis]).abs() < 1e-6 * scale,
                "particle {m}, axis {axis}: {fd} vs {}",
                forces[m][axis]
            );
        }
    }
}

#[test]
fn uniaxial_stretch_gives_the_st_venant_kirchhoff_stress_and_pulls_the_ends_in() {
    let mut solver = single_block(20, 10);
    let stretch = 1.01;
    solver.prescribe_positions(|x| Vector::<2>::new(stretch * x[0], x[1]));
    let m = ElasticMaterial::STEEL;
    let (lambda, mu) = (m.lame_lambda(), m.shear_modulus());
    // Plane strain, F = diag(s, 1): E_xx = (s^2 - 1)/2, S_xx = (lambda + 2 mu) E_xx, S_yy = S_zz = lambda E_xx;
    // sigma = F S F^T / J with J = s: sigma_xx = s S_xx, sigma_yy = sigma_zz = S_yy / s.
    let e_xx = 0.5 * (stretch * stretch - 1.0);
    let sxx = stretch * (lambda + 2.0 * mu) * e_xx;
    let syy = lambda * e_xx / stretch;
    let p = solver.particles();
    let mut worst: f64 = 0.0;
    for i in 0..p.len() {
        let s = p.stress[i];
        let err = ((s[(0, 0)] - sxx).abs() + (s[(1, 1)] - syy).abs() + s[(0, 1)].abs())
            .max((p.stress_zz[i] - syy).abs())
            / sxx;
        worst = worst.max(err);
        assert!((p.density[i] - m.density / stretch).abs() < 1e-10 * m.density);
    }
    println!(
        "uniaxial stretch 1%: sigma_xx = {sxx:.5e} Pa, sigma_yy = sigma_zz = {syy:.5e} Pa; largest relative error {worst:.2e}"
    );
    assert!(worst < 1e-10, "{worst}");
    // Released, the stretched block contracts: the end faces are pulled inwards, the interior is in equilibrium.
    let acc = solver.accelerations();
    let x = solver.particles().position.clone();
    let (x_min, x_max) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v[0]), hi.max(v[0]))
        });
    let mut end_pull = f64::INFINITY;
    let mut interior: f64 = 0.0;
    for (xi, a) in x.iter().zip(&acc) {
        if xi[0] > x_max - 0.5 * DX {
            end_pull = end_pull.min(-a.total[0]);
        } else if xi[0] < x_min + 0.5 * DX {
            end_pull = end_pull.min(a.total[0]);
        } else if xi[0] > x_min + INTERIOR * DX
            && xi[0] < x_max - INTERIOR * DX
            && xi[1].abs() < 1.5 * DX
        {
            interior = interior.max(a.total.norm());
        }
    }
    println!("end faces accelerate inwards by at least {end_pull:.3e} m/s^2; interior at most {interior:.3e} m/s^2");
    assert!(end_pull > 0.0);
    assert!(interior < 1e-6 * end_pull, "{interior} vs {end_pull}");
    let near: f64 = x
        .iter()
        .zip(&acc)
        .filter(|(xi, _)| {
            xi[0] > x_min + 0.5 * DX && xi[0] < x_min + 3.0 * DX && xi[1].abs() < 1.5 * DX
        })
        .map(|(_, a)| a.total.norm())
        .fold(0.0, f64::max);
    println!(
        "within two supports of an end face (their neighbours' corrections differ) up to {:.2e} of the end pull",
        near / end_pull
    );
    let length0 = x_max - x_min;
    for _ in 0..20 {
        solver.step().unwrap();
    }
    let x = &solver.particles().position;
    let length = x.iter().map(|v| v[0]).fold(f64::NEG_INFINITY, f64::max)
        - x.iter().map(|v| v[0]).fold(f64::INFINITY, f64::min);
    println!("length {length0:.6e} m -> {length:.6e} m after 20 steps");
    assert!(length < length0);
}

#[test]
fn rigid_rotation_of_a_stretched_block_keeps_pk2_and_rotates_cauchy() {
    let mut solver = single_block(21, 11);
    let f0 = Matrix::<2>::new(1.02, 0.004, -0.003, 0.99);
    solver.prescribe_positions(|x| f0 * x);
    let hooke = solver.bodies()[0].hooke;
    let s0 = st_venant_kirchhoff(&f0, &hooke);
    let mut worst_pk2: f64 = 0.0;
    let mut worst_cauchy: f64 = 0.0;
    for theta in [0.3, std::f64::consts::FRAC_PI_2, 2.5] {
        let r = rotation(theta);
        solver.prescribe_positions(|x| r * f0 * x);
        let expected = r * s0.cauchy * r.transpose();
        let p = solver.particles();
        for (i, f) in solver.deformation_gradients().iter().enumerate() {
            let s = st_venant_kirchhoff(f, &hooke);
            worst_pk2 = worst_pk2.max((s.pk2 - s0.pk2).norm() / s0.pk2.norm());
            worst_cauchy = worst_cauchy.max((p.stress[i] - expected).norm() / s0.cauchy.norm());
            worst_cauchy =
                worst_cauchy.max((p.stress_zz[i] - s0.cauchy_zz).abs() / s0.cauchy.norm());
        }
    }
    println!(
        "rigid rotation of a pre-stretched block: PK2 relative change {worst_pk2:.2e}, Cauchy vs R sigma0 R^T {worst_cauchy:.2e}"
    );
    assert!(worst_pk2 < 1e-10 && worst_cauchy < 1e-10);
}

const BLOCK_DX: f64 = 0.125e-3;
const NX: usize = 40;
const NY: usize = 80;
const V_REL: f64 = 1.0;

/// Two equal blocks meeting through the contact of `settings`.
fn equal_blocks(settings: SolverSettings, tl: TlSettings, nx: usize, ny: usize) -> Tl {
    Tl::new(settings, common::equal_blocks(nx, ny, BLOCK_DX, V_REL), tl).unwrap()
}

/// The paper's settings at the blocks' spacing with the particle-pair penalty contact of `penalty`.
fn penalty_settings(penalty: PenaltySettings) -> SolverSettings {
    SolverSettings {
        contact: Contact::new(penalty),
        ..SolverSettings::paper(BLOCK_DX)
    }
}

struct Impact {
    /// Mean contact traction along the centre line, -(contact force of a facing pair)/dx, Pa.
    traction: f64,
    /// Mean of the particles' sigma_xx interpolated at -/+ 1.5 dx on the centre line (as tests/impact.rs), Pa.
    plateau: f64,
    max_tension: f64,
    com_velocity: [f64; 2],
    energy_deviation: f64,
    steps: u64,
}

/// Where the wave is still plane at 0.4 of its return time (the release from the free faces at y = -/+ 5 mm has
/// travelled 4 mm): |y| < 1 mm.
const CENTRE_BAND: f64 = 1e-3;

/// The normal stress the contact transmits on the centre line: minus the mean contact force on the left body's
/// touching particles with |y| < CENTRE_BAND, per spacing (each stands for a face dx long), Pa.
fn centre_line_traction(solver: &Tl) -> f64 {
    let p = solver.particles();
    let acc = solver.accelerations();
    let (mut sum, mut n) = (0.0, 0usize);
    for (i, a) in acc.iter().enumerate() {
        if p.body[i] == 0 && p.position[i][1].abs() < CENTRE_BAND && a.contact[0] != 0.0 {
            sum += a.contact[0] * p.mass[i] / BLOCK_DX;
            n += 1;
        }
    }
    if n == 0 {
        0.0
    } else {
        sum / n as f64
    }
}

fn run_impact(settings: SolverSettings, tl: TlSettings, end_time: f64, t_return: f64) -> Impact {
    let mut solver = equal_blocks(settings, tl, NX, NY);
    let probe = [
        Vector::<2>::new(-1.5 * BLOCK_DX, 0.0),
        Vector::<2>::new(1.5 * BLOCK_DX, 0.0),
    ];
    let energy = |s: &Tl| {
        body_stats(s).iter().map(|b| b.kinetic_energy).sum::<f64>()
            + s.strain_energy().iter().sum::<f64>()
            + s.hourglass_energy().iter().sum::<f64>()
            + s.contact_energy()
    };
    let e0 = energy(&solver);
    let mut plateau = Vec::new();
    let mut traction = Vec::new();
    let mut max_tension = f64::NEG_INFINITY;
    let mut energy_deviation: f64 = 0.0;
    while solver.time() < end_time {
        solver.step().unwrap();
        let t = solver.time();
        if t > 0.1 * t_return && t < 0.4 * t_return {
            let a = interpolate(&solver, &probe[..1], Some(0))[0].unwrap();
            let b = interpolate(&solver, &probe[1..], Some(1))[0].unwrap();
            plateau.push(0.5 * (a.stress[(0, 0)] + b.stress[(0, 0)]));
            traction.push(centre_line_traction(&solver));
        }
        // A force on the left body along +x would be a pull across the contact.
        max_tension = max_tension.max(solver.contact_forces()[0][0]);
        energy_deviation = energy_deviation.max((energy(&solver) / e0 - 1.0).abs());
    }
    let st = body_stats(&solver);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    Impact {
        traction: mean(&traction),
        plateau: mean(&plateau),
        max_tension,
        com_velocity: [st[0].com_velocity()[0], st[1].com_velocity()[0]],
        energy_deviation,
        steps: solver.step_count(),
    }
}

#[test]
fn equal_block_impact_through_penalty_contact() {
    let m = ElasticMaterial::STEEL;
    let c = m.p_wave_speed(StressState::PlaneStrain);
    let t_return = 2.0 * NX as f64 * BLOCK_DX / c;
    let expected = -m.density * c * V_REL / 2.0;
    let impact_force = expected.abs() * NY as f64 * BLOCK_DX;
    let rec = run_impact(
        penalty_settings(PenaltySettings::default()),
        TlSettings::default(),
        2.2 * t_return,
        t_return,
    );
    println!(
        "TL + penalty, paper settings (viscosity 1, 1, 0.01), {} steps: contact traction on the centre line {:.4e} Pa, \
         analytical {:.4e} Pa, error {:.2}%; particle sigma_xx at -/+ 1.5 dx {:.4e} Pa ({:.2}%)",
        rec.steps,
        rec.traction,
        expected,
        100.0 * (rec.traction / expected - 1.0),
        rec.plateau,
        100.0 * (rec.plateau / expected - 1.0)
    );
    println!(
        "centre-of-mass velocities after separation {:?} (v_rel/2 = {}); largest pull across the contact {:.3e} N/m \
         (impact force {:.3e} N/m)",
        rec.com_velocity,
        0.5 * V_REL,
        rec.max_tension,
        impact_force
    );
    assert!((rec.traction / expected - 1.0).abs() < 0.05);
    assert!(rec.com_velocity[0] < -0.35 * V_REL && rec.com_velocity[1] > 0.35 * V_REL);
    assert!(rec.max_tension <= 0.0);

    let mut plain = penalty_settings(PenaltySettings::default());
    plain.viscosity = None;
    let rec = run_impact(
        plain.clone(),
        TlSettings::default(),
        2.2 * t_return,
        t_return,
    );
    println!(
        "viscosity off: traction error {:.2}%, sigma_xx at 1.5 dx {:.2}%, rebound {:?}, largest energy deviation \
         {:.3}% (hourglass and contact damping on)",
        100.0 * (rec.traction / expected - 1.0),
        100.0 * (rec.plateau / expected - 1.0),
        rec.com_velocity,
        100.0 * rec.energy_deviation
    );
    assert!((rec.traction / expected - 1.0).abs() < 0.05);
    let conservative = TlSettings {
        hourglass: 0.0,
        ..TlSettings::default()
    };
    plain.contact = Contact::new(PenaltySettings {
        damping: 0.0,
        ..PenaltySettings::default()
    });
    let rec = run_impact(plain, conservative, 2.2 * t_return, t_return);
    println!(
        "viscosity, hourglass control and contact damping off: traction error {:.2}%, rebound {:?}, largest \
         deviation of kinetic + strain + contact energy {:.3}%",
        100.0 * (rec.traction / expected - 1.0),
        rec.com_velocity,
        100.0 * rec.energy_deviation
    );
    assert!(rec.energy_deviation < 0.02, "{}", rec.energy_deviation);
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let run = |threads: usize| {
        with_threads(threads, || {
            let mut solver = equal_blocks(
                penalty_settings(PenaltySettings::default()),
                TlSettings::default(),
                12,
                10,
            );
            for _ in 0..50 {
                solver.step().unwrap();
            }
            let p = solver.particles();
            (
                p.position.clone(),
                p.stress.clone(),
                solver.contact_forces(),
            )
        })
    };
    let a = run(1);
    let b = run(2);
    assert!(a == b, "1 and 2 threads differ");
}
