//! `gearsph bench`: solver throughput in particle-steps per second on steel blocks (two touching blocks closing
//! at 1 m/s, the paper's settings: cubic spline, h = 1.2 dx, CSPM, Jaumann, viscosity, artificial stress; or the
//! total-Lagrangian solver with its default hourglass control and penalty contact).
//!
//! `gearsph bench --case NAME` instead runs a whole case, outputs included, as `gearsph run` does: the peer
//! problems measured against LAMMPS MACHDYN (`rings`, `discs3d`: `scripts/peers/`, docs/performance.md), an
//! embedded case or a case file.

use crate::case::{load_case, Case};
use crate::run::{run_case, RunOptions};
use crate::{AppError, AppResult};
use sph::equations::penalty::PenaltySettings;
use sph::solver::UpdatedLagrangian;
use sph::total_lagrangian::{TlSettings, TotalLagrangian};
use sph::{
    BodySetup, Contact, CubicSpline, ElasticMaterial, Restartable, Simulation, SolverSettings,
    StressState, Vector,
};
use std::time::Instant;

/// The solver `gearsph bench` measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BenchFormulation {
    /// The paper's updated-Lagrangian solver with the kernel-radius contact.
    UpdatedLagrangian,
    /// The total-Lagrangian solver with the penalty contact.
    TotalLagrangian,
}

/// Arguments of `gearsph bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Steps per measurement.
    #[arg(long, default_value_t = 50)]
    pub steps: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Which solver to measure.
    #[arg(long, value_enum, default_value_t = BenchFormulation::UpdatedLagrangian)]
    pub formulation: BenchFormulation,
    /// Run a whole case instead of the blocks: a peer problem (`rings`, `discs3d`), an embedded case or a case
    /// file. `--steps` and `--formulation` do not apply.
    #[arg(long)]
    pub case: Option<String>,
    /// Override a case value, KEY=VALUE (with `--case`; repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// The peer problems measured against LAMMPS MACHDYN, with the inputs of both codes in `scripts/peers/`.
const PEER_CASES: [(&str, &str); 2] = [
    (
        "rings",
        include_str!("../../../../scripts/peers/rings.toml"),
    ),
    (
        "discs3d",
        include_str!("../../../../scripts/peers/discs3d.toml"),
    ),
];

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
                particle_volumes: Vec::new(),
                particle_spacings: Vec::new(),
                velocities: vec![Vector::<D>::from_fn(|a, _| if a == 0 { v } else { 0.0 }); n],
                fixed: Vec::new(),
                held_along_z: Vec::new(),
                surface: Vec::new(),
                contact_surface: Vec::new(),
                contact_mesh: Vec::new(),
                hub: None,
            }
        })
        .collect()
}

fn measure<const D: usize>(
    label: &str,
    per_block: [usize; 3],
    steps: u64,
    formulation: BenchFormulation,
) -> AppResult<()> {
    let dx = 1e-4;
    let mut settings = SolverSettings::paper(dx);
    if D == 3 {
        settings.stress_state = StressState::ThreeD;
    }
    let bodies = blocks::<D>(per_block, dx);
    match formulation {
        BenchFormulation::UpdatedLagrangian => {
            timed::<UpdatedLagrangian<CubicSpline, D>, D>(label, settings, bodies, steps)
        }
        BenchFormulation::TotalLagrangian => {
            // The total-Lagrangian formulation takes no kernel-radius contact: the particle-pair penalty one.
            settings.contact = Contact::new(PenaltySettings::default());
            timed::<TotalLagrangian<CubicSpline, D>, D>(label, settings, bodies, steps)
        }
    }
}

/// Builds the solver of formulation `F` and times it.
fn timed<F: Restartable<D>, const D: usize>(
    label: &str,
    settings: SolverSettings,
    bodies: Vec<BodySetup<D>>,
    steps: u64,
) -> AppResult<()> {
    let solver = F::build(settings, bodies, TlSettings::default()).map_err(AppError::Setup)?;
    time_steps(label, solver, steps)
}

/// One warm-up step, then `steps` timed ones.
fn time_steps<const D: usize>(
    label: &str,
    mut solver: impl Simulation<D>,
    steps: u64,
) -> AppResult<()> {
    let n = solver.particles().len();
    let failed = |e: sph::SphError| crate::AppError::SimulationFailed(e.to_string());
    solver.step().map_err(failed)?;
    let t0 = Instant::now();
    for _ in 0..steps {
        solver.step().map_err(failed)?;
    }
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "{label:<12} {n:>8} particles {steps:>5} steps {wall:>8.2} s {:>12.3e} particle-steps/s ({} threads)",
        n as f64 * steps as f64 / wall,
        rayon::current_num_threads()
    );
    Ok(())
}

/// A peer problem by name, else what `gearsph run` accepts.
fn bench_case(name: &str, overrides: &[String]) -> AppResult<Case> {
    match PEER_CASES.iter().find(|(peer, _)| *peer == name) {
        Some((peer, text)) => Case::from_toml(text, peer, overrides).map_err(AppError::from),
        None => Ok(load_case(Some(std::path::Path::new(name)), overrides)?.0),
    }
}

/// Runs a whole case into a scratch directory (removed after) and reports its throughput and the process's
/// peak memory per particle.
fn time_case(name: &str, overrides: &[String]) -> AppResult<()> {
    let case = bench_case(name, overrides)?;
    let label: String = name
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == '-')
        .collect();
    let dir = std::env::temp_dir().join(format!("gearsph-bench-{label}-{}", std::process::id()));
    let mut opts = RunOptions::new(&dir);
    opts.force = true;
    let result = run_case(&case, &opts);
    let _ = std::fs::remove_dir_all(&dir);
    let s = result?.summary;
    let particles = s["particles"].as_f64().unwrap_or(0.0);
    let memory = match peak_memory_bytes() {
        Some(b) => format!("{:.0} bytes/particle peak", b as f64 / particles.max(1.0)),
        None => "peak memory unknown".to_string(),
    };
    println!(
        "{name:<12} {particles:>8} particles {:>6} steps {:>8.2} s {:>12.3e} particle-steps/s ({} threads, {memory})",
        s["steps"],
        s["wall_time_s"].as_f64().unwrap_or(0.0),
        s["particle_steps_per_second"].as_f64().unwrap_or(0.0),
        rayon::current_num_threads()
    );
    Ok(())
}

/// The process's peak resident memory (Linux `VmHWM`), bytes; `None` where it cannot be read.
fn peak_memory_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Runs the benchmark.
pub fn bench_command(a: &BenchArgs) -> AppResult<()> {
    crate::threads::in_pool(a.threads, || bench_in_pool(a))
}

fn bench_in_pool(a: &BenchArgs) -> AppResult<()> {
    if let Some(name) = &a.case {
        return time_case(name, &a.set);
    }
    measure::<2>("2D 10k", [50, 100, 1], a.steps, a.formulation)?;
    measure::<2>("2D 100k", [160, 313, 1], a.steps, a.formulation)?;
    measure::<3>("3D 100k", [23, 46, 46], a.steps, a.formulation)?;
    Ok(())
}
