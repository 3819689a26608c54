//! The static solver (`sph::statics`): a steel ring held at its hub, its free particles displaced from the
//! reference configuration, returns to it by Newton's method, in 2D and in 3D (the annulus extruded along z), with
//! the split and the full tangent; and after a rigid turn of the ring about the z axis the tangent assembled
//! before the turn, turned with it, still converges without being assembled again.

mod common;

use common::steel_body;
use sph::motion::HubSetup;
use sph::statics::{StaticProblem, TangentMode};
use sph::total_lagrangian::{TlSettings, TotalLagrangianSolver};
use sph::{BodySetup, CubicSpline, SolverSettings, StressState, Vector};

const DX: f64 = 0.5e-3;
const OUTER: f64 = 4e-3;
const BORE: f64 = 1.5e-3;
/// The hub: the particles within this many spacings of the bore.
const HUB_DEPTH: f64 = 2.0;
/// The axis point: off the origin.
const CENTRE: [f64; 3] = [1.0e-3, -0.5e-3, 0.0];
/// The largest displacement of the perturbation, m.
const AMPLITUDE: f64 = 1e-6;

/// A steel annulus about the axis through [`CENTRE`] (in 3D extruded along z by `layers` layers), its hub held.
fn ring<const D: usize>(layers: usize) -> BodySetup<D> {
    let n = (OUTER / DX).ceil() as i64;
    let mut positions = Vec::new();
    for k in 0..layers {
        for j in -n..=n {
            for i in -n..=n {
                let (x, y) = (i as f64 * DX, j as f64 * DX);
                if (BORE..OUTER).contains(&x.hypot(y)) {
                    let mut p = Vector::<D>::zeros();
                    p[0] = CENTRE[0] + x;
                    p[1] = CENTRE[1] + y;
                    if D == 3 {
                        p[2] = (k as f64 + 0.5) * DX;
                    }
                    positions.push(p);
                }
            }
        }
    }
    let members = positions
        .iter()
        .map(|p| (p[0] - CENTRE[0]).hypot(p[1] - CENTRE[1]) < BORE + HUB_DEPTH * DX)
        .collect();
    let mut body = steel_body("ring", positions, DX.powi(D as i32), Vector::<D>::zeros());
    body.hub = Some(HubSetup {
        members,
        centre: Vector::<D>::from_fn(|d, _| CENTRE[d]),
        added_inertia: 0.0,
        torque: 0.0,
        angular_velocity: 0.0,
        locked: true,
    });
    body
}

fn solver<const D: usize>() -> TotalLagrangianSolver<CubicSpline, D> {
    let mut settings = SolverSettings::paper(DX);
    settings.viscosity = None;
    if D == 3 {
        settings.stress_state = StressState::ThreeD;
    }
    let layers = if D == 3 { 3 } else { 1 };
    TotalLagrangianSolver::new(settings, vec![ring::<D>(layers)], TlSettings::default()).unwrap()
}

/// The current positions with every particle off the hub displaced by a smooth field of largest component
/// [`AMPLITUDE`].
fn perturbed<const D: usize>(s: &TotalLagrangianSolver<CubicSpline, D>) -> Vec<Vector<D>> {
    let mut member = vec![false; s.particles().len()];
    for &i in s.hubs()[0].members() {
        member[i as usize] = true;
    }
    let k = std::f64::consts::TAU / OUTER;
    s.particles()
        .position
        .iter()
        .zip(&member)
        .map(|(x, &m)| match m {
            true => *x,
            false => {
                x + Vector::<D>::from_fn(|d, _| AMPLITUDE * (k * x[(d + 1) % D] + d as f64).sin())
            }
        })
        .collect()
}

/// The largest distance of a particle from `target`, m.
fn largest_distance<const D: usize>(
    s: &TotalLagrangianSolver<CubicSpline, D>,
    target: &[Vector<D>],
) -> f64 {
    let x = &s.particles().position;
    x.iter()
        .zip(target)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max)
}

/// Perturbs the ring, solves, turns it rigidly by 0.4 rad, perturbs it again and solves again with the tangent
/// assembled before the turn; returns the largest distance from the equilibrium after each solve, over the
/// perturbation's amplitude.
fn returns_to_its_reference<const D: usize>(mode: TangentMode) -> [f64; 2] {
    let mut s = solver::<D>();
    let reference = s.particles().position.clone();
    let start = perturbed(&s);
    s.place_particles(&start);
    let mut problem = StaticProblem::new(&mut s, 0.0, mode);
    let load = problem.residual(1.0);
    let first = problem.solve(load, 1e-9, 30).unwrap();
    let after_first = largest_distance(problem.solver(), &reference) / AMPLITUDE;
    let centre = Vector::<D>::from_fn(|d, _| CENTRE[d]);
    problem.turn_body(0, &centre, 0.4);
    let turned = problem.solver().particles().position.clone();
    let start = perturbed(problem.solver());
    problem.place_particles(&start);
    let second = problem.solve(load, 1e-9, 30).unwrap();
    let after_second = largest_distance(problem.solver(), &turned) / AMPLITUDE;
    println!(
        "{D}D, {mode:?}: {} free particles; first solve {} iterations ({} assemblies), {after_first:.2e} of the \
         perturbation off; after the turn {} iterations ({} assemblies), {after_second:.2e} off",
        problem.solver().particles().len() - problem.solver().hubs()[0].member_count(),
        first.iterations,
        first.assemblies,
        second.iterations,
        second.assemblies
    );
    assert_eq!(first.assemblies, 1);
    assert_eq!(second.assemblies, 0, "the turned tangent serves");
    assert!(second.iterations <= 5, "{}", second.iterations);
    [after_first, after_second]
}

#[test]
fn perturbed_ring_returns_to_its_reference_in_2d() {
    for mode in [TangentMode::Split, TangentMode::Full] {
        let off = returns_to_its_reference::<2>(mode);
        assert!(off.iter().all(|&o| o < 1e-4), "{off:?}");
    }
}

#[test]
fn perturbed_ring_returns_to_its_reference_in_3d() {
    let off = returns_to_its_reference::<3>(TangentMode::Split);
    assert!(off.iter().all(|&o| o < 1e-4), "{off:?}");
}
