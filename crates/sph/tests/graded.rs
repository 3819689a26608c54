//! Graded particles in the total-Lagrangian solver: a smoothing length per particle (pairs at the mean), volumes
//! per particle. A uniform stress state stays uniform across a grading, and a plane wave crosses one with little
//! reflection.

mod common;

use common::steel_body;
use sph::total_lagrangian::{TlSettings, TotalLagrangianSolver};
use sph::{CubicSpline, Matrix, SolverSettings, Vector};

type Tl = TotalLagrangianSolver<CubicSpline, 2>;

const DX: f64 = 1e-3;

/// Spacings of graded rows from `fine` up to `DX`, each `grading` or less times the one before (the same rule
/// as the gear models' graded layers), finest first.
fn graded_spacings(fine: f64, grading: f64) -> Vec<f64> {
    let ratio = DX / fine;
    let n = (ratio.ln() / grading.ln() - 1e-9).ceil() as usize;
    let step = ratio.powf(1.0 / n as f64);
    (0..n).map(|k| fine * step.powi(k as i32)).collect()
}

/// Columns of particles across a strip of height `height` from x = 0: `columns[k]` is the spacing of column
/// k (round(height / s) particles evenly across), each column `s` wide. Returns positions, volumes and spacings.
fn strip(columns: &[f64], height: f64) -> (Vec<Vector<2>>, Vec<f64>, Vec<f64>) {
    let (mut x, mut volumes, mut spacings) = (Vec::new(), Vec::new(), Vec::new());
    let mut left = 0.0;
    for &s in columns {
        let n = (height / s).round() as usize;
        let dy = height / n as f64;
        for j in 0..n {
            x.push(Vector::<2>::new(left + 0.5 * s, (j as f64 + 0.5) * dy));
            volumes.push(s * dy);
            spacings.push(s);
        }
        left += s;
    }
    (x, volumes, spacings)
}

fn graded_solver(columns: &[f64], height: f64, hold_within: f64) -> Tl {
    let (x, volumes, spacings) = strip(columns, height);
    let width: f64 = columns.iter().sum();
    let mut body = steel_body("b", x, DX * DX, Vector::<2>::zeros());
    body.fixed = body
        .positions
        .iter()
        .map(|p| {
            p[0] < hold_within
                || p[0] > width - hold_within
                || p[1] < hold_within
                || p[1] > height - hold_within
        })
        .collect();
    body.particle_volumes = volumes;
    body.particle_spacings = spacings;
    Tl::new(SolverSettings::paper(DX), vec![body], TlSettings::default()).unwrap()
}

/// The volumes and spacings reach the solver: masses are rho V, and every pair's kernel gradient uses the mean
/// smoothing length (checked through the exact deformation gradient of an affine motion, which the corrected
/// gradient reproduces with any consistent pair weights).
#[test]
fn graded_particles_reproduce_affine_motion_exactly() {
    let mut columns = vec![DX; 6];
    columns.extend(graded_spacings(0.25 * DX, 1.2).iter().rev());
    columns.extend(vec![0.25 * DX; 16]);
    let mut solver = graded_solver(&columns, 8.0 * DX, 0.0);
    let a = Matrix::<2>::new(1.01, -0.003, 0.002, 0.995);
    solver.prescribe_positions(|x| a * x);
    let worst = solver
        .deformation_gradients()
        .iter()
        .map(|f| (f - a).norm() / a.norm())
        .fold(0.0, f64::max);
    assert!(worst < 1e-10, "{worst}");
    let mass: f64 = solver.particles().mass.iter().sum();
    let area = columns.iter().sum::<f64>() * 8.0 * DX;
    assert!((mass / (7870.0 * area) - 1.0).abs() < 1e-12, "{mass}");
}

/// A uniform stress state in a block with a grading from dx to dx/4: the block is stretched affinely, its
/// frame (two supports of the coarse particles deep: the particles next to it see full supports) is held there, and the inside is let go. Over the time a
/// wave takes to cross the block 4 times, the stress of every free particle stays within 1% of the exact one.
///
/// Measured: 1.0e-11 with the consistency correction ([`sph::total_lagrangian::consistency`]); without it 3.9%
/// at grading 1.2 (2.4% at 1.1, 4.9% at 1.3), the largest in the graded columns, where the neighbouring columns'
/// particles do not line up.
#[test]
fn uniform_stress_stays_uniform_across_a_grading() {
    let mut columns = vec![DX; 10];
    columns.extend(graded_spacings(0.25 * DX, 1.2).iter().rev());
    columns.extend(vec![0.25 * DX; 40]);
    let height = 20.0 * DX;
    let hold = 5.0 * DX;
    let mut solver = graded_solver(&columns, height, hold);
    let strain = Matrix::<2>::new(1e-3, 0.4e-3, 0.4e-3, -0.5e-3);
    solver.prescribe_positions(|x| x + strain * x);
    let exact = solver.particles().stress[0];
    let width: f64 = columns.iter().sum();
    let crossing = width / 5936.0;
    let mut worst: f64 = 0.0;
    while solver.time() < 4.0 * crossing {
        solver.step().unwrap();
        for (i, s) in solver.particles().stress.iter().enumerate() {
            if !solver.particles().fixed[i] {
                worst = worst.max((s - exact).norm() / exact.norm());
            }
        }
    }
    println!(
        "uniform stress across a grading dx -> dx/4: {} particles, {} steps, largest deviation {worst:.3e}",
        solver.particles().len(),
        solver.step_count()
    );
    assert!(worst < 0.01, "largest deviation of the stress {worst:.4}");
}

/// The velocity history of a bar wave at a probe in the coarse part of a bar: `columns` as in [`strip`], a
/// sin^2 velocity pulse of length `pulse` centred at `centre`, the mean x velocity of the particles within half
/// a spacing of `probe`, sampled every step up to `end`.
fn bar_wave(
    columns: &[f64],
    height: f64,
    centre: f64,
    pulse: f64,
    probe: f64,
    end: f64,
) -> Vec<(f64, f64)> {
    let (x, volumes, spacings) = strip(columns, height);
    let mut body = steel_body("bar", x, DX * DX, Vector::<2>::zeros());
    body.velocities = body
        .positions
        .iter()
        .map(|p| {
            let s = (p[0] - centre) / pulse;
            let v = if s.abs() < 0.5 {
                (std::f64::consts::PI * (s + 0.5)).sin().powi(2)
            } else {
                0.0
            };
            Vector::<2>::new(0.1 * v, 0.0)
        })
        .collect();
    body.particle_volumes = volumes;
    body.particle_spacings = spacings;
    let mut solver = Tl::new(SolverSettings::paper(DX), vec![body], TlSettings::default()).unwrap();
    let at: Vec<usize> = (0..solver.particles().len())
        .filter(|&i| (solver.reference_positions()[i][0] - probe).abs() < 0.5 * DX)
        .collect();
    let mut out = Vec::new();
    while solver.time() < end {
        solver.step().unwrap();
        let v: f64 = at
            .iter()
            .map(|&i| solver.particles().velocity[i][0])
            .sum::<f64>()
            / at.len() as f64;
        out.push((solver.time(), v));
    }
    out
}

/// A bar wave running from coarse particles (dx) through a grading (1.2) into fine ones (dx/4) and the same bar
/// all coarse: the difference of the velocity histories at a probe between the pulse and the grading is the
/// wave the grading reflects. Less than 2% of the incident amplitude.
#[test]
fn a_bar_wave_crosses_a_grading_with_little_reflection() {
    let (height, pulse, centre, probe) = (6.0 * DX, 20.0 * DX, 30.0 * DX, 45.0 * DX);
    let mut graded = vec![DX; 60];
    graded.extend(graded_spacings(0.25 * DX, 1.2).iter().rev());
    graded.extend(vec![0.25 * DX; 160]);
    let length: f64 = graded.iter().sum();
    let coarse = vec![DX; (length / DX).round() as usize];
    // Until the half of the pulse that runs left comes back from the left end.
    let c_bar = (206e9_f64 / (7870.0 * (1.0 - 0.09))).sqrt();
    let end = (centre + probe - 0.5 * pulse) / c_bar;
    let a = bar_wave(&graded, height, centre, pulse, probe, end);
    let b = bar_wave(&coarse, height, centre, pulse, probe, end);
    let amplitude = b.iter().map(|s| s.1.abs()).fold(0.0, f64::max);
    // The two runs take different steps (the fine particles set the graded one's): compare at the coarse run's
    // times, interpolating the graded history linearly.
    let at = |t: f64| -> f64 {
        let k = a.partition_point(|s| s.0 < t).clamp(1, a.len() - 1);
        let (s0, s1) = (a[k - 1], a[k]);
        s0.1 + (s1.1 - s0.1) * (t - s0.0) / (s1.0 - s0.0)
    };
    let reflected = b
        .iter()
        .filter(|s| s.0 > a[0].0)
        .map(|s| (at(s.0) - s.1).abs())
        .fold(0.0, f64::max);
    println!(
        "bar wave through a grading dx -> dx/4: incident amplitude {amplitude:.4e} m/s, largest difference from \
         the all-coarse bar {reflected:.4e} m/s ({:.2}%)",
        100.0 * reflected / amplitude
    );
    assert!(amplitude > 0.04, "{amplitude}");
    assert!(
        reflected < 0.02 * amplitude,
        "reflection {:.4}",
        reflected / amplitude
    );
}

/// [`strip`] turned a quarter: rows graded in y from `y = 0` upwards, the last row at the top.
fn rows(rows: &[f64], width: f64) -> (Vec<Vector<2>>, Vec<f64>, Vec<f64>) {
    let (x, v, s) = strip(rows, width);
    (
        x.iter().map(|p| Vector::<2>::new(p[1], p[0])).collect(),
        v,
        s,
    )
}

/// A uniaxial stress parallel to a free face, with the particles graded towards that face as at a gear flank
/// (dx at the bottom, dx/4 in the top rows): the face is traction free, so the uniform stress is an
/// equilibrium. The block is stretched by the exact strain of uniaxial plane-strain stress, its sides and bottom
/// (two coarse supports deep) are held, and over 4 wave crossings every free particle's stress, the graded rows
/// at the free face included, stays within 1% of the exact one. Measured: 0.31% (2.1% without the consistency
/// correction, which leaves the rows within two supports of the face as they are).
#[test]
fn uniaxial_stress_along_a_graded_free_face_stays_uniform() {
    let mut layers = vec![DX; 12];
    layers.extend(graded_spacings(0.25 * DX, 1.2).iter().rev());
    layers.extend(vec![0.25 * DX; 8]);
    let width = 24.0 * DX;
    let height: f64 = layers.iter().sum();
    let hold = 5.0 * DX;
    let (x, volumes, spacings) = rows(&layers, width);
    let mut body = steel_body("b", x, DX * DX, Vector::<2>::zeros());
    body.fixed = body
        .positions
        .iter()
        .map(|p| p[0] < hold || p[0] > width - hold || p[1] < hold)
        .collect();
    body.particle_volumes = volumes;
    body.particle_spacings = spacings;
    let mut solver = Tl::new(SolverSettings::paper(DX), vec![body], TlSettings::default()).unwrap();
    let nu = 0.3;
    let strain = Matrix::<2>::new(1e-3, 0.0, 0.0, -nu / (1.0 - nu) * 1e-3);
    solver.prescribe_positions(|x| x + strain * x);
    let exact = 206e9 / (1.0 - nu * nu) * 1e-3;
    let crossing = width / 5936.0;
    let (mut worst, mut at) = (0.0_f64, Vector::<2>::zeros());
    while solver.time() < 4.0 * crossing {
        solver.step().unwrap();
        let p = solver.particles();
        for i in 0..p.len() {
            if !p.fixed[i] {
                let e = (p.stress[i] - Matrix::<2>::new(exact, 0.0, 0.0, 0.0)).norm() / exact;
                if e > worst {
                    worst = e;
                    at = solver.reference_positions()[i];
                }
            }
        }
    }
    println!(
        "uniaxial stress along a graded free face: {} particles, {} steps, largest deviation {worst:.3e} at \
         {:.3?} dx (height {:.2} dx)",
        solver.particles().len(),
        solver.step_count(),
        at / DX,
        height / DX
    );
    assert!(worst < 0.01, "largest deviation of the stress {worst:.4}");
}

/// Kinetic + strain + hourglass energy of a free graded block (dx to dx/4 by 1.2, no viscosity) set vibrating
/// in its bending and stretching modes. The consistency correction is not the gradient of the strain energy, so
/// this measures what it costs in energy over 8 wave crossings: less than 0.5% of the initial energy. Measured:
/// 0.286%, the same over 64 crossings (it oscillates, it does not drift); 0.005% without the correction.
#[test]
fn a_free_graded_block_keeps_its_energy() {
    let mut columns = vec![DX; 10];
    columns.extend(graded_spacings(0.25 * DX, 1.2).iter().rev());
    columns.extend(vec![0.25 * DX; 20]);
    let (height, width) = (10.0 * DX, columns.iter().sum::<f64>());
    let (x, volumes, spacings) = strip(&columns, height);
    let mut body = steel_body("b", x, DX * DX, Vector::<2>::zeros());
    body.velocities = body
        .positions
        .iter()
        .map(|p| {
            let (sx, sy) = (p[0] / width - 0.5, p[1] / height - 0.5);
            Vector::<2>::new(0.2 * sx + 0.1 * sy, 0.3 * sx * sx - 0.1 * sy)
        })
        .collect();
    body.particle_volumes = volumes;
    body.particle_spacings = spacings;
    let mut settings = SolverSettings::paper(DX);
    settings.viscosity = None;
    let mut solver = Tl::new(settings, vec![body], TlSettings::default()).unwrap();
    let energy = |s: &Tl| -> f64 {
        let p = s.particles();
        let kinetic: f64 = (0..p.len())
            .map(|i| 0.5 * p.mass[i] * p.velocity[i].norm_squared())
            .sum();
        kinetic + s.strain_energy().iter().sum::<f64>() + s.hourglass_energy().iter().sum::<f64>()
    };
    let e0 = energy(&solver);
    let crossing = width / 5936.0;
    let mut worst: f64 = 0.0;
    while solver.time() < 8.0 * crossing {
        solver.step().unwrap();
        worst = worst.max((energy(&solver) / e0 - 1.0).abs());
    }
    println!(
        "free graded block: {} particles, {} steps, largest energy change {:.3}%",
        solver.particles().len(),
        solver.step_count(),
        100.0 * worst
    );
    assert!(worst < 0.005, "energy changed by {worst:.4}");
}
