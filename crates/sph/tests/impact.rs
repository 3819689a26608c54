//! Elastic waves and contact: wave-front speed, equal-block impact (interface stress, separation, no tension),
//! energy balance, thread-count independence.

mod common;

use common::{block, with_threads};
use sph::diagnostics::body_stats;
use sph::interpolate::interpolate;
use sph::{
    CubicSpline, ElasticMaterial, SolverSettings, StressState, UpdatedLagrangianSolver, Vector,
};

const DX: f64 = 0.125e-3;

/// Two identical steel blocks of nx x ny particles, touching at x = 0 and closing at `v_rel`.
fn equal_blocks(
    settings: SolverSettings,
    nx: usize,
    ny: usize,
    v_rel: f64,
) -> UpdatedLagrangianSolver<CubicSpline, 2> {
    UpdatedLagrangianSolver::new(settings, common::equal_blocks(nx, ny, DX, v_rel)).unwrap()
}

struct ImpactRecord {
    /// (time, interface sigma_xx at the centre line)
    interface: Vec<(f64, f64)>,
    max_tension_across_contact: f64,
    final_com_velocity: [f64; 2],
    energy: Vec<(f64, f64)>,
}

fn run_impact(
    settings: SolverSettings,
    nx: usize,
    ny: usize,
    v_rel: f64,
    end_time: f64,
) -> ImpactRecord {
    let mut solver = equal_blocks(settings, nx, ny, v_rel);
    let mut rec = ImpactRecord {
        interface: Vec::new(),
        max_tension_across_contact: 0.0,
        final_com_velocity: [0.0; 2],
        energy: Vec::new(),
    };
    let probe = [
        Vector::<2>::new(-1.5 * DX, 0.0),
        Vector::<2>::new(1.5 * DX, 0.0),
    ];
    while solver.time() < end_time {
        solver.step().unwrap();
        let s = interpolate(&solver, &probe[..1], Some(0))[0].unwrap();
        let s2 = interpolate(&solver, &probe[1..], Some(1))[0].unwrap();
        let sxx = 0.5 * (s.stress[(0, 0)] + s2.stress[(0, 0)]);
        rec.interface.push((solver.time(), sxx));
        let f = solver.contact_forces();
        // Force on the left body along +x is a pull across the contact (tension).
        rec.max_tension_across_contact = rec.max_tension_across_contact.max(f[0][0]);
        let st = body_stats(&solver);
        rec.energy.push((
            solver.time(),
            st.iter().map(|b| b.kinetic_energy + b.strain_energy).sum(),
        ));
    }
    let st = body_stats(&solver);
    rec.final_com_velocity = [st[0].com_velocity()[0], st[1].com_velocity()[0]];
    rec
}

const V_REL: f64 = 1.0;
const NX: usize = 40;
const NY: usize = 80;

fn return_time() -> f64 {
    2.0 * NX as f64 * DX / ElasticMaterial::STEEL.p_wave_speed(StressState::PlaneStrain)
}

#[test]
fn equal_block_impact_interface_stress_and_separation() {
    let c = ElasticMaterial::STEEL.p_wave_speed(StressState::PlaneStrain);
    let t_return = return_time();
    let rec = run_impact(SolverSettings::paper(DX), NX, NY, V_REL, 2.2 * t_return);
    let expected = -7870.0 * c * V_REL / 2.0;
    // While the wave is plane: mean interface stress between 10% and 40% of the wave's return time.
    let plateau: Vec<f64> = rec
        .interface
        .iter()
        .filter(|(t, _)| *t > 0.1 * t_return && *t < 0.4 * t_return)
        .map(|p| p.1)
        .collect();
    let mean = plateau.iter().sum::<f64>() / plateau.len() as f64;
    println!(
        "interface sigma_xx plateau {:.4e} Pa, analytical {:.4e} Pa, error {:.2}%",
        mean,
        expected,
        100.0 * (mean / expected - 1.0)
    );
    println!(
        "centre-of-mass velocities after separation: {:?} (v_rel/2 = {})",
        rec.final_com_velocity,
        0.5 * V_REL
    );
    let impact_force = expected.abs() * NY as f64 * DX;
    println!(
        "largest tension across the contact {:.3e} N/m, impact force {:.3e} N/m",
        rec.max_tension_across_contact, impact_force
    );
    assert!(
        (mean / expected - 1.0).abs() < 0.05,
        "plateau {mean} vs {expected}"
    );
    // The blocks separate: finite 2D blocks keep part of the energy as lateral vibration, so the rebound is
    // somewhat below v_rel/2 (docs/validation.md).
    assert!(rec.final_com_velocity[0] < -0.35 * V_REL && rec.final_com_velocity[1] > 0.35 * V_REL);
    assert!(rec.max_tension_across_contact < 0.05 * impact_force);
}

/// The largest relative deviation of a run's energy from its initial value.
fn energy_deviation(rec: &ImpactRecord) -> f64 {
    let e0 = rec.energy.first().unwrap().1;
    rec.energy
        .iter()
        .map(|(_, e)| (e / e0 - 1.0).abs())
        .fold(0.0, f64::max)
}

/// With the artificial stress on and the viscosity off, reported only (docs/validation.md: 2.26%): the
/// artificial stress does work that is not in the kinetic + strain energy.
#[test]
#[ignore = "reported, not asserted; run with --ignored"]
fn energy_with_artificial_stress_is_reported() {
    let mut settings = SolverSettings::paper(DX);
    settings.viscosity = None;
    let rec = run_impact(settings, NX, NY, V_REL, 2.2 * return_time());
    println!(
        "with artificial stress on (its work is not in the energy): largest deviation {:.3}%",
        100.0 * energy_deviation(&rec)
    );
}

#[test]
fn energy_is_conserved_without_artificial_viscosity() {
    let mut settings = SolverSettings::paper(DX);
    settings.viscosity = None;
    settings.artificial_stress = None;
    let plain = run_impact(settings, NX, NY, V_REL, 2.2 * return_time());
    let worst_plain = energy_deviation(&plain);
    println!(
        "kinetic + strain energy without artificial terms: largest deviation {:.3}%",
        100.0 * worst_plain
    );
    assert!(worst_plain < 0.02, "{worst_plain}");
    let with_av = run_impact(
        SolverSettings::paper(DX),
        NX,
        NY,
        V_REL,
        2.2 * return_time(),
    );
    let loss = 1.0 - with_av.energy.last().unwrap().1 / with_av.energy.first().unwrap().1;
    println!(
        "with artificial viscosity (1, 1, 0.01) the impact dissipates {:.1}% of the energy",
        100.0 * loss
    );
    // Dissipation of the order the viscosity gives (measured 17.1%), not round-off.
    assert!(loss > 0.05, "{loss}");
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let run = |threads: usize| {
        with_threads(threads, || {
            let mut solver = equal_blocks(SolverSettings::paper(DX), 12, 10, V_REL);
            for _ in 0..50 {
                solver.step().unwrap();
            }
            let p = solver.particles();
            (p.position.clone(), p.stress.clone())
        })
    };
    let (x1, s1) = run(1);
    let (x2, s2) = run(2);
    assert!(x1 == x2 && s1 == s2, "1 and 2 threads differ");
}

/// A plane-strain block at rest struck on its left face by a wall: the left layers are held and the block moves
/// against them at v. The compression front, half the plateau sigma_xx = rho c_p v, travels at c_p.
#[test]
fn wave_front_travels_at_the_p_wave_speed() {
    let (nx, ny) = (160, 120);
    let dx = 0.125e-3;
    let v = -1.0;
    let mut body = block("bar", [0.0, -0.5 * ny as f64 * dx], nx, ny, dx, [v, 0.0]);
    body.fixed = body.positions.iter().map(|x| x[0] < 3.0 * dx).collect();
    let mut settings = SolverSettings::paper(dx);
    settings.viscosity = Some(sph::equations::viscosity::ArtificialViscosity {
        alpha: 0.2,
        beta: 0.0,
        epsilon: 0.01,
    });
    let mut solver = UpdatedLagrangianSolver::<CubicSpline, 2>::new(settings, vec![body]).unwrap();
    let c = ElasticMaterial::STEEL.p_wave_speed(StressState::PlaneStrain);
    let plateau = 7870.0 * c * v.abs();
    let stations = [5e-3, 15e-3];
    let mut arrival = [f64::NAN; 2];
    let start = 3.0 * dx;
    while solver.time() < 1.2 * (stations[1] - start) / c {
        solver.step().unwrap();
        let s = interpolate(&solver, &stations.map(|x| Vector::<2>::new(x, 0.0)), None);
        for k in 0..2 {
            if arrival[k].is_nan() && -s[k].unwrap().stress[(0, 0)] > 0.5 * plateau {
                arrival[k] = solver.time();
            }
        }
    }
    let speed = (stations[1] - stations[0]) / (arrival[1] - arrival[0]);
    let first = (stations[1] - start) / arrival[1];
    println!(
        "front speed between stations {:.1} m/s, from the struck face {:.1} m/s, c_p = {:.1} m/s",
        speed, first, c
    );
    assert!((speed / c - 1.0).abs() < 0.03, "{speed}");
    assert!((first / c - 1.0).abs() < 0.03, "{first}");
}

/// The same impact with the penalty contact instead of the kernel-radius contact: the contact traction (contact
/// force over the block height) while the wave is plane, separation, no pull.
#[test]
fn equal_block_impact_with_penalty_contact() {
    let mut settings = SolverSettings::paper(DX);
    settings.penalty = Some(sph::equations::penalty::PenaltySettings::default());
    let mut solver = equal_blocks(settings, NX, NY, V_REL);
    let c = ElasticMaterial::STEEL.p_wave_speed(StressState::PlaneStrain);
    let t_return = return_time();
    let height = NY as f64 * DX;
    let mut tractions = Vec::new();
    let mut pull: f64 = 0.0;
    while solver.time() < 2.2 * t_return {
        solver.step().unwrap();
        let f = solver.contact_forces()[0][0];
        pull = pull.max(f);
        if solver.time() > 0.1 * t_return && solver.time() < 0.4 * t_return {
            tractions.push(f / height);
        }
    }
    let mean = tractions.iter().sum::<f64>() / tractions.len() as f64;
    let expected = -7870.0 * c * V_REL / 2.0;
    let v = body_stats(&solver)
        .iter()
        .map(|b| b.com_velocity()[0])
        .collect::<Vec<_>>();
    println!(
        "penalty contact: traction {mean:.4e} Pa vs {expected:.4e} Pa ({:.2}%), rebound {:?}, largest pull {pull:.3e} N/m",
        100.0 * (mean / expected - 1.0),
        v
    );
    assert!((mean / expected - 1.0).abs() < 0.05);
    assert!(v[0] < -0.35 * V_REL && v[1] > 0.35 * V_REL);
    assert!(pull <= 0.0);
}
