//! Consistency of the discrete operators: lattice sums, CSPM on linear fields, objectivity of the stress update.

mod common;

use common::block;
use sph::interpolate::interpolate;
use sph::{CubicSpline, Matrix, SolverSettings, UpdatedLagrangianSolver, Vector};

const DX: f64 = 1e-3;

fn linear_field(a: &Matrix<2>, b: &Vector<2>, x: &Vector<2>) -> Vector<2> {
    a * x + b
}

#[test]
fn lattice_sum_of_kernel_is_one_inside() {
    let solver = UpdatedLagrangianSolver::<CubicSpline, 2>::new(
        SolverSettings::paper(DX),
        vec![block("b", [0.0, 0.0], 20, 20, DX, [0.0; 2])],
    )
    .unwrap();
    let p = solver.particles();
    // Particles at least one support (2.4 dx) from every face.
    let inner: Vec<Vector<2>> = p
        .position
        .iter()
        .filter(|x| x.iter().all(|&c| c > 3.0 * DX && c < 17.0 * DX))
        .cloned()
        .collect();
    assert!(!inner.is_empty());
    let worst = interpolate(&solver, &inner, None)
        .into_iter()
        .map(|s| (s.unwrap().shepard - 1.0).abs())
        .fold(0.0, f64::max);
    println!("lattice sum: max |sum V W - 1| = {worst:.3e}");
    assert!(worst < 1e-2, "{worst}");
}

fn gradient_errors(correction: bool) -> (f64, f64) {
    let a = Matrix::<2>::new(0.3, -1.1, 2.0, 0.7);
    let b = Vector::<2>::new(0.5, -0.2);
    let mut body = block("b", [0.0, 0.0], 15, 9, DX, [0.0; 2]);
    body.velocities = body
        .positions
        .iter()
        .map(|x| linear_field(&a, &b, x))
        .collect();
    let mut settings = SolverSettings::paper(DX);
    settings.correction = correction;
    let solver = UpdatedLagrangianSolver::<CubicSpline, 2>::new(settings, vec![body]).unwrap();
    let p = solver.particles();
    let mut interior = 0.0f64;
    let mut surface = 0.0f64;
    for (i, l) in solver.velocity_gradients().enumerate() {
        let err = (l - a).norm() / a.norm();
        let x = p.position[i];
        let inside = x[0] > 3.0 * DX && x[0] < 12.0 * DX && x[1] > 3.0 * DX && x[1] < 6.0 * DX;
        if inside {
            interior = interior.max(err);
        } else {
            surface = surface.max(err);
        }
    }
    (interior, surface)
}

#[test]
fn cspm_reproduces_linear_velocity_gradient_everywhere() {
    let (interior, surface) = gradient_errors(true);
    println!(
        "CSPM: relative gradient error interior {interior:.2e}, surface and corners {surface:.2e}"
    );
    assert!(interior < 1e-10 && surface < 1e-10, "{interior} {surface}");
    let (interior0, surface0) = gradient_errors(false);
    println!("no correction: interior {interior0:.2e}, surface and corners {surface0:.2e}");
    // Without correction the truncated support at surfaces loses a large part of the gradient.
    assert!(surface0 > 0.3, "{surface0}");
    assert!(interior0 < 2e-2, "{interior0}");
}

/// A uniformly stressed block in rigid rotation by 90 degrees: with the Jaumann rate its stress tensor turns with
/// it (sigma = R sigma0 R^T); without it the stress stays fixed in space.
fn rotated_stress_error(jaumann: bool) -> f64 {
    let mut settings = SolverSettings::paper(DX);
    settings.jaumann = jaumann;
    let body = block("b", [-10.5 * DX, -5.5 * DX], 21, 11, DX, [0.0; 2]);
    let mut solver = UpdatedLagrangianSolver::<CubicSpline, 2>::new(settings, vec![body]).unwrap();
    let sigma0 = Matrix::<2>::new(100e6, 30e6, 30e6, -50e6);
    for s in solver.particles_mut().stress.iter_mut() {
        *s = sigma0;
    }
    let omega = 1000.0;
    let quarter_turn = std::f64::consts::FRAC_PI_2 / omega;
    let steps = 1000;
    let dt = quarter_turn / steps as f64;
    let (sin, cos) = (omega * dt).sin_cos();
    for _ in 0..steps {
        solver.prescribed_step(dt, |x| {
            Vector::<2>::new(cos * x[0] - sin * x[1], sin * x[0] + cos * x[1])
        });
    }
    let rot = Matrix::<2>::new(0.0, -1.0, 1.0, 0.0);
    let expected = rot * sigma0 * rot.transpose();
    solver
        .particles()
        .stress
        .iter()
        .map(|s| (s - expected).norm() / sigma0.norm())
        .fold(0.0, f64::max)
}

#[test]
fn jaumann_rate_rotates_stress_with_the_body() {
    let err = rotated_stress_error(true);
    println!("Jaumann: max relative error of the rotated stress after 90 degrees = {err:.3e}");
    assert!(err < 1e-2, "{err}");
    let err_none = rotated_stress_error(false);
    println!("no objective rate: error = {err_none:.3e}");
    assert!(err_none > 0.5, "{err_none}");
}
