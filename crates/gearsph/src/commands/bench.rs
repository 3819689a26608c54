//! `gearsph bench`: solver throughput in particle-steps per second on steel blocks (two touching blocks closing
//! at 1 m/s, the paper's settings: cubic spline, h = 1.2 dx, CSPM, Jaumann, viscosity, artificial stress).

use crate::AppResult;
use sph::{BodySetup, CubicSpline, ElasticMaterial, Solver, SolverSettings, StressState, Vector};
use std::time::Instant;

/// Arguments of `gearsph bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Steps per measurement.
    #[arg(long, default_value_t = 50)]
    pub steps: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

fn blocks<const D: usize>(per_block: [usize; 3], dx: f64) -> Vec<BodySetup<D>> {
    (0..2)
        .map(|b| {
            let mut positions = Vec::new();
            for k in 0..if D == 3 { per_block[2] } else { 1 } {
                for j in 0..per_block[1] {
                    for i in 0..per_block[0] {
                        let x = if b == 0 {
                            -((i as f64) + 0.5) * dx
                        } else {
                            (i as f64 + 0.5) * dx
                        };
                        let p = [x, (j as f64 + 0.5) * dx, (k as f64 + 0.5) * dx];
                        positions.push(Vector::<D>::from_fn(|a, _| p[a]));
                    }
                }
            }
            let n = positions.len();
            let v = if b == 0 { 0.5 } else { -0.5 };
            BodySetup {
                name: format!("block{b}"),
                material: ElasticMaterial::STEEL,
                positions,
                particle_volume: dx.powi(D as i32),
                velocities: vec![Vector::<D>::from_fn(|a, _| if a == 0 { v } else { 0.0 }); n],
                fixed: Vec::new(),
                surface: Vec::new(),
            }
        })
        .collect()
}

fn measure<const D: usize>(label: &str, per_block: [usize; 3], steps: u64) -> AppResult<()> {
    let dx = 1e-4;
    let mut settings = SolverSettings::paper(dx);
    if D == 3 {
        settings.stress_state = StressState::ThreeD;
    }
    let mut solver = Solver::<CubicSpline, D>::new(settings, blocks::<D>(per_block, dx))
        .map_err(|e| crate::AppError::bad_input(e.to_string()))?;
    let n = solver.particles().len();
    solver
        .step()
        .map_err(|e| crate::AppError::SimulationFailed(e.to_string()))?;
    let t0 = Instant::now();
    for _ in 0..steps {
        solver
            .step()
            .map_err(|e| crate::AppError::SimulationFailed(e.to_string()))?;
    }
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "{label:<12} {n:>8} particles {steps:>5} steps {wall:>8.2} s {:>12.3e} particle-steps/s ({} threads)",
        n as f64 * steps as f64 / wall,
        rayon::current_num_threads()
    );
    Ok(())
}

/// Runs the benchmark.
pub fn bench_command(a: &BenchArgs) -> AppResult<()> {
    super::run_cmd::set_threads(a.threads)?;
    measure::<2>("2D 10k", [50, 100, 1], a.steps)?;
    measure::<2>("2D 100k", [160, 313, 1], a.steps)?;
    measure::<3>("3D 100k", [23, 46, 46], a.steps)?;
    Ok(())
}
