//! Rigid hubs on fixed axes: an elastic ring driven by a torque on its hub keeps the balance of energy (kinetic,
//! lumped, strain and hourglass against the work of the torque) and of angular momentum (against the torque's
//! impulse); a held hub measures the torque that holds the ring; a restored solver continues bit for bit. In 3D
//! (an annulus extruded along z) a hub turns about the z axis through its centre: a rigid ring spun up by a torque
//! gains the torque's impulse as angular momentum with its particles on their circles and their z unchanged, and
//! a held hub measures the z component of the torque that stops a spinning ring.

mod common;

use common::steel_body;
use sph::motion::HubSetup;
use sph::total_lagrangian::checkpoint::TlCheckpoint;
use sph::total_lagrangian::{TlSettings, TotalLagrangianSolver};
use sph::{BodySetup, CubicSpline, SolverSettings, StressState, Vector};

type Tl = TotalLagrangianSolver<CubicSpline, 2>;
type Tl3 = TotalLagrangianSolver<CubicSpline, 3>;

const DX: f64 = 0.25e-3;
const OUTER: f64 = 6e-3;
const BORE: f64 = 2e-3;
/// The hub ring: the particles within this many spacings of the bore.
const HUB_DEPTH: f64 = 3.0;

/// A steel annulus on a square lattice about the origin, its hub ring turning about the origin.
fn ring(torque: f64, added_inertia: f64, omega: f64, locked: bool) -> BodySetup<2> {
    let n = (OUTER / DX).ceil() as i64;
    let mut positions = Vec::new();
    for j in -n..=n {
        for i in -n..=n {
            let p = Vector::<2>::new(i as f64 * DX, j as f64 * DX);
            if (BORE..OUTER).contains(&p.norm()) {
                positions.push(p);
            }
        }
    }
    let members = positions
        .iter()
        .map(|p| p.norm() < BORE + HUB_DEPTH * DX)
        .collect();
    let velocities = positions
        .iter()
        .map(|p| Vector::<2>::new(-omega * p[1], omega * p[0]))
        .collect();
    let mut body = steel_body("ring", positions, DX * DX, Vector::<2>::zeros());
    body.velocities = velocities;
    body.hub = Some(HubSetup {
        members,
        centre: Vector::<2>::zeros(),
        added_inertia,
        torque,
        angular_velocity: omega,
        locked,
    });
    body
}

fn solver(body: BodySetup<2>) -> Tl {
    let mut settings = SolverSettings::paper(DX);
    settings.viscosity = None;
    Tl::new(settings, vec![body], TlSettings::default()).unwrap()
}

/// Moment of inertia of all the ring's particles about the axis, kg m (per metre of thickness).
fn particle_inertia(s: &Tl) -> f64 {
    let p = s.particles();
    (0..p.len())
        .map(|i| p.mass[i] * p.position[i].norm_squared())
        .sum()
}

fn angular_momentum(s: &Tl) -> f64 {
    let p = s.particles();
    let own: f64 = (0..p.len())
        .map(|i| {
            let (x, v) = (p.position[i], p.velocity[i]);
            p.mass[i] * (x[0] * v[1] - x[1] * v[0])
        })
        .sum();
    let hub = &s.hubs()[0];
    own + hub.added_inertia() * hub.state().omega
}

fn mechanical_energy(s: &Tl) -> f64 {
    let p = s.particles();
    let kinetic: f64 = (0..p.len())
        .map(|i| 0.5 * p.mass[i] * p.velocity[i].norm_squared())
        .sum();
    kinetic
        + s.hubs()[0].lumped_kinetic_energy()
        + s.strain_energy().iter().sum::<f64>()
        + s.hourglass_energy().iter().sum::<f64>()
}

/// A torque on the hub spins the ring up: the work of the torque goes into kinetic, lumped and strain energy,
/// and the angular momentum grows by the torque's impulse. Tolerances: energy 0.5% of the work, angular
/// momentum 1% of the impulse (the corrected SPH forces are not exactly central, so angular momentum is kept to
/// the discretisation's accuracy).
#[test]
fn torque_on_the_hub_balances_energy_and_angular_momentum() {
    let torque = 2.0e3;
    let inertia = particle_inertia(&solver(ring(torque, 0.0, 0.0, false)));
    // The lumped part as large as the ring's own: the hub is heavy, the ring lags behind and strains.
    let mut s = solver(ring(torque, inertia, 0.0, false));
    let (mut worst_energy, mut worst_momentum) = (0.0_f64, 0.0_f64);
    let end = 20e-6;
    while s.time() < end {
        s.step().unwrap();
        let work = s.hubs()[0].state().work;
        let impulse = torque * s.time();
        if s.time() > 0.25 * end {
            worst_energy = worst_energy.max((mechanical_energy(&s) - work).abs() / work);
            worst_momentum = worst_momentum.max((angular_momentum(&s) - impulse).abs() / impulse);
        }
    }
    let hub = s.hubs()[0].state();
    let rigid = torque * s.time() / (inertia + s.hubs()[0].added_inertia());
    let strain: f64 = s.strain_energy().iter().sum();
    println!(
        "hub spun up by {torque} N m/m for {:.1} us: omega {:.4} rad/s (rigid body {:.4}), work {:.4e} J/m, strain \
         energy {:.3e} J/m; largest deviation of the energy balance {:.4}% of the work, of the angular momentum \
         {:.4}% of the impulse",
        1e6 * s.time(),
        hub.omega,
        rigid,
        hub.work,
        strain,
        100.0 * worst_energy,
        100.0 * worst_momentum
    );
    assert!(strain > 1e-3 * hub.work, "the ring must strain: {strain}");
    // Measured 1e-6 and 1e-7 (docs/validation.md); the bounds leave a factor 10.
    assert!(worst_energy < 1e-5, "{worst_energy}");
    assert!(worst_momentum < 1e-6, "{worst_momentum}");
}

/// A ring spinning against a held hub is stopped by it: the reaction torque on the hub equals the rate of
/// change of the ring's angular momentum (1% of its largest), and the hub does not turn.
#[test]
fn held_hub_takes_the_torque_that_stops_the_ring() {
    let mut s = solver(ring(0.0, 0.0, 50.0, true));
    let mut previous = (s.time(), angular_momentum(&s));
    let mut previous_reaction = -s.hubs()[0].state().reaction_torque;
    let mut worst = 0.0_f64;
    let mut largest = 0.0_f64;
    for _ in 0..400 {
        s.step().unwrap();
        let now = (s.time(), angular_momentum(&s));
        let rate = (now.1 - previous.1) / (now.0 - previous.0);
        // The hub's torque on the ring is minus the ring's on the hub; the leapfrog's momentum change over a
        // step is the mean of the torques at its ends.
        let reaction = -s.hubs()[0].state().reaction_torque;
        largest = largest.max(rate.abs());
        worst = worst.max((rate - 0.5 * (reaction + previous_reaction)).abs());
        previous = now;
        previous_reaction = reaction;
    }
    let state = s.hubs()[0].state();
    println!(
        "held hub: largest |dL/dt| {largest:.4e} N m/m, largest difference from the hub's torque {:.3}% of it",
        100.0 * worst / largest
    );
    assert_eq!(state.angle, 0.0);
    assert_eq!(state.omega, 0.0);
    assert!(largest > 0.0);
    // Measured 1e-5 of the largest rate (docs/validation.md); the bound leaves a factor 10.
    assert!(worst < 1e-4 * largest, "{worst} of {largest}");
}

/// A solver restored from a checkpoint of a run with a hub continues bit for bit: particles and hub state.
#[test]
fn restored_hub_continues_bit_for_bit() {
    let body = ring(1.0e3, 1e-6, 20.0, false);
    let mut a = solver(body.clone());
    for _ in 0..30 {
        a.step().unwrap();
    }
    let bytes = a.checkpoint().to_bytes();
    let mut b = solver(body);
    b.restore(TlCheckpoint::from_bytes(&bytes).unwrap())
        .unwrap();
    for _ in 0..30 {
        a.step().unwrap();
        b.step().unwrap();
    }
    let (pa, pb) = (a.particles(), b.particles());
    assert!(pa
        .position
        .iter()
        .zip(&pb.position)
        .all(|(x, y)| x[0].to_bits() == y[0].to_bits() && x[1].to_bits() == y[1].to_bits()));
    let (ha, hb) = (a.hubs()[0].state(), b.hubs()[0].state());
    assert_eq!(ha.angle.to_bits(), hb.angle.to_bits());
    assert_eq!(ha.omega.to_bits(), hb.omega.to_bits());
    assert_eq!(ha.work.to_bits(), hb.work.to_bits());
    // A different torque is a different model.
    let mut c = solver(ring(2.0e3, 1e-6, 20.0, false));
    assert!(c
        .restore(TlCheckpoint::from_bytes(&bytes).unwrap())
        .is_err());
}

/// The 3D ring's spacing, radii, layers along z and axis point (off the origin, at a height of its own: the axis is
/// parallel to z, so that only its x and y matter).
const DX3: f64 = 0.5e-3;
const OUTER3: f64 = 4e-3;
const BORE3: f64 = 1.5e-3;
const LAYERS3: usize = 4;
const CENTRE3: [f64; 3] = [1.0e-3, -0.5e-3, 0.7e-3];

/// A steel annulus about the axis through [`CENTRE3`] extruded along z on a cubic lattice; its hub is the
/// particles within `hub_depth` spacings of the bore (all of them for an infinite depth).
fn ring_3d(torque: f64, omega: f64, locked: bool, hub_depth: f64) -> BodySetup<3> {
    let n = (OUTER3 / DX3).ceil() as i64;
    let mut positions = Vec::new();
    for k in 0..LAYERS3 {
        for j in -n..=n {
            for i in -n..=n {
                let (x, y) = (i as f64 * DX3, j as f64 * DX3);
                if (BORE3..OUTER3).contains(&x.hypot(y)) {
                    let z = (k as f64 + 0.5) * DX3;
                    positions.push(Vector::<3>::new(CENTRE3[0] + x, CENTRE3[1] + y, z));
                }
            }
        }
    }
    let centre = Vector::<3>::from(CENTRE3);
    let arm = |p: &Vector<3>| (p[0] - centre[0]).hypot(p[1] - centre[1]);
    let members = positions
        .iter()
        .map(|p| arm(p) < BORE3 + hub_depth * DX3)
        .collect();
    let velocities = positions
        .iter()
        .map(|p| Vector::<3>::new(-omega * (p[1] - centre[1]), omega * (p[0] - centre[0]), 0.0))
        .collect();
    let mut body = steel_body("ring", positions, DX3.powi(3), Vector::<3>::zeros());
    body.velocities = velocities;
    body.hub = Some(HubSetup {
        members,
        centre,
        added_inertia: 0.0,
        torque,
        angular_velocity: omega,
        locked,
    });
    body
}

fn solver_3d(body: BodySetup<3>) -> Tl3 {
    let mut settings = SolverSettings::paper(DX3);
    settings.viscosity = None;
    settings.stress_state = StressState::ThreeD;
    Tl3::new(settings, vec![body], TlSettings::default()).unwrap()
}

/// The z component of the 3D ring's angular momentum about the axis, with the hub's lumped part.
fn angular_momentum_3d(s: &Tl3) -> f64 {
    let p = s.particles();
    let own: f64 = (0..p.len())
        .map(|i| {
            let (x, v) = (p.position[i], p.velocity[i]);
            p.mass[i] * ((x[0] - CENTRE3[0]) * v[1] - (x[1] - CENTRE3[1]) * v[0])
        })
        .sum();
    let hub = &s.hubs()[0];
    own + hub.added_inertia() * hub.state().omega
}

/// A 3D ring turned by a torque on a hub of all its particles turns rigidly about z: the angular momentum gained
/// is the torque's impulse (1e-6 of it: the rigid ring is not strained, so the reaction torque is rounding), each
/// particle stays on its circle about the axis (1e-9 of its radius) at its own height (bit for bit).
#[test]
fn torque_turns_a_3d_ring_about_the_z_axis() {
    let torque = 60.0;
    let mut s = solver_3d(ring_3d(torque, 0.0, false, f64::INFINITY));
    let start = s.particles().position.clone();
    let radius = |x: &Vector<3>| (x[0] - CENTRE3[0]).hypot(x[1] - CENTRE3[1]);
    while s.time() < 10e-6 {
        s.step().unwrap();
    }
    let (angle, impulse) = (s.hubs()[0].state().angle, torque * s.time());
    let momentum = angular_momentum_3d(&s);
    let p = s.particles();
    let worst_radius = (0..p.len())
        .map(|i| (radius(&p.position[i]) / radius(&start[i]) - 1.0).abs())
        .fold(0.0, f64::max);
    println!(
        "3D ring of {} particles turned by {angle:.3} rad in {:.1} us: angular momentum {momentum:.6e}, impulse \
         {impulse:.6e} N m s ({:.2e}); largest radius change {worst_radius:.2e}",
        p.len(),
        1e6 * s.time(),
        momentum / impulse - 1.0
    );
    assert!(angle > 0.1, "{angle}");
    assert!((momentum / impulse - 1.0).abs() < 1e-6);
    assert!(worst_radius < 1e-9, "{worst_radius}");
    assert!((0..p.len()).all(|i| p.position[i][2].to_bits() == start[i][2].to_bits()));
}

/// A 3D ring spinning against a held hub at its bore is stopped by it: the z component of the reaction torque
/// equals the rate of change of the ring's angular momentum about z (1% of its largest).
#[test]
fn held_hub_stops_a_3d_ring() {
    let mut s = solver_3d(ring_3d(0.0, 50.0, true, HUB_DEPTH));
    let mut previous = (s.time(), angular_momentum_3d(&s));
    let mut previous_reaction = -s.hubs()[0].state().reaction_torque;
    let (mut worst, mut largest) = (0.0_f64, 0.0_f64);
    for _ in 0..200 {
        s.step().unwrap();
        let now = (s.time(), angular_momentum_3d(&s));
        let rate = (now.1 - previous.1) / (now.0 - previous.0);
        let reaction = -s.hubs()[0].state().reaction_torque;
        largest = largest.max(rate.abs());
        worst = worst.max((rate - 0.5 * (reaction + previous_reaction)).abs());
        previous = now;
        previous_reaction = reaction;
    }
    println!(
        "held hub in 3D: largest |dL/dt| {largest:.4e} N m, largest difference from the hub's torque {:.3}% of it",
        100.0 * worst / largest
    );
    assert_eq!(s.hubs()[0].state().angle, 0.0);
    assert!(largest > 0.0);
    // Measured 1e-5 of the largest rate (docs/validation.md); the bound leaves a factor 10.
    assert!(worst < 1e-4 * largest, "{worst} of {largest}");
}
