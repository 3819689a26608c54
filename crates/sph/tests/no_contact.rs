//! `solver.contact = "none"` ([`sph::contact::none`]): bodies pass through each other, each keeping its own
//! momentum and its own stress-free motion, in both formulations.

mod common;

use common::block;
use sph::contact::none::NoContactSettings;
use sph::total_lagrangian::{TlSettings, TotalLagrangianSolver};
use sph::{Contact, CubicSpline, Simulation, SolverSettings, UpdatedLagrangianSolver, Vector};

const DX: f64 = 0.5e-3;
/// Closing speed of the blocks, m/s: fast enough that they cross a third of their length in the steps run.
const SPEED: f64 = 200.0;

/// Two 10 x 8 blocks, one spacing apart, driven into each other at `SPEED` each.
fn blocks() -> Vec<sph::BodySetup<2>> {
    let (nx, ny) = (10, 8);
    let len = nx as f64 * DX;
    vec![
        block("left", [-len - 0.5 * DX, 0.0], nx, ny, DX, [SPEED, 0.0]),
        block("right", [0.5 * DX, 0.0], nx, ny, DX, [-SPEED, 0.0]),
    ]
}

fn settings() -> SolverSettings {
    SolverSettings {
        contact: Contact::new(NoContactSettings),
        ..SolverSettings::paper(DX)
    }
}

/// The momentum of each body, kg m/s (per metre in 2D).
fn momenta(s: &impl Simulation<2>) -> Vec<Vector<2>> {
    let p = s.particles();
    let mut out = vec![Vector::<2>::zeros(); s.bodies().len()];
    for i in 0..p.len() {
        out[p.body[i] as usize] += p.velocity[i] * p.mass[i];
    }
    out
}

/// Steps `s` until the blocks overlap by a third of their length, then checks that each body kept its momentum
/// (within 1e-9 of its own), that no particle felt a contact force, and that the blocks did overlap.
fn passes_through(mut s: impl Simulation<2>) {
    let before = momenta(&s);
    let overlap = 10.0 * DX / 3.0;
    let mut steps = 0;
    while 2.0 * SPEED * s.time() < overlap + DX {
        s.step().unwrap();
        steps += 1;
        assert!(steps < 10_000, "the blocks never overlapped");
    }
    let after = momenta(&s);
    for (b, (m0, m1)) in before.iter().zip(&after).enumerate() {
        assert!(
            (m1 - m0).norm() <= 1e-9 * m0.norm(),
            "body {b}: momentum {m0:?} -> {m1:?} after {steps} steps"
        );
    }
    assert!(s.contact_forces().iter().all(|f| f.norm() == 0.0));
    assert!(s.in_contact().iter().all(|&c| !c));
    assert_eq!(s.max_contact_pressure(), 0.0);
    // The right edge of the left block is past the left edge of the right one.
    let p = s.particles();
    let right_edge_left = (0..p.len())
        .filter(|&i| p.body[i] == 0)
        .map(|i| p.position[i][0])
        .fold(f64::NEG_INFINITY, f64::max);
    let left_edge_right = (0..p.len())
        .filter(|&i| p.body[i] == 1)
        .map(|i| p.position[i][0])
        .fold(f64::INFINITY, f64::min);
    assert!(
        right_edge_left - left_edge_right > overlap - DX,
        "{right_edge_left} {left_edge_right}"
    );
}

#[test]
fn blocks_pass_through_each_other_in_the_updated_lagrangian_formulation() {
    passes_through(UpdatedLagrangianSolver::<CubicSpline, 2>::new(settings(), blocks()).unwrap());
}

#[test]
fn blocks_pass_through_each_other_in_the_total_lagrangian_formulation() {
    passes_through(
        TotalLagrangianSolver::<CubicSpline, 2>::new(settings(), blocks(), TlSettings::default())
            .unwrap(),
    );
}

/// The same blocks with the particle-pair penalty contact do exchange momentum: the check above can fail.
#[test]
fn with_a_contact_the_same_blocks_exchange_momentum() {
    let mut settings = settings();
    settings.contact = Contact::new(sph::equations::penalty::PenaltySettings::default());
    let mut s =
        TotalLagrangianSolver::<CubicSpline, 2>::new(settings, blocks(), TlSettings::default())
            .unwrap();
    let before = momenta(&s);
    for _ in 0..200 {
        s.step().unwrap();
    }
    let after = momenta(&s);
    assert!((after[0] - before[0]).norm() > 0.1 * before[0].norm());
}
