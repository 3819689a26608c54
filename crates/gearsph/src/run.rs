//! The run loop: builds the model, steps the solver, writes history, probes, snapshots, tooth profiles,
//! the summary and the figures (DESIGN.md, "Outputs").

use crate::case::{Case, Dimension, KernelChoice};
use crate::model::{self, GearModel, Model};
use crate::output::{prepare_dir, write_atomic, Table};
use crate::vtk::{write_pvd, write_vtu, Field, FieldData};
use crate::{AppError, AppResult};
use serde_json::json;
use sph::diagnostics::{body_stats, von_mises_field};
use sph::interpolate::interpolate;
use sph::{CubicSpline, Kernel, Simulation, Solver, Vector, WendlandC2};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run a case.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output directory.
    pub out_dir: PathBuf,
    /// Overwrite an existing output directory.
    pub force: bool,
    /// Show a progress bar.
    pub progress: bool,
    /// Render the PNG figures of this run.
    pub figures: bool,
    /// The command line, recorded for provenance.
    pub command_line: String,
}

impl RunOptions {
    /// Options for a quiet run into `out_dir` (no progress bar, no figures, no overwrite).
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        RunOptions {
            out_dir: out_dir.into(),
            force: false,
            progress: false,
            figures: false,
            command_line: String::new(),
        }
    }
}

/// The state of a 2D run at one time, kept for figures.
#[derive(Debug, Clone)]
pub struct FieldFrame {
    /// Simulated time, s.
    pub time: f64,
    /// Particle positions, m.
    pub positions: Vec<[f64; 2]>,
    /// von Mises stress, Pa.
    pub von_mises: Vec<f64>,
    /// sigma_xx, Pa.
    pub sigma_xx: Vec<f64>,
}

/// Stress along the driven tooth's flank at one time.
#[derive(Debug, Clone)]
pub struct Profile {
    /// The requested profile time (output.profile_times), s.
    pub time: f64,
    /// The simulated time of the step it was taken at (the first at or after `time`), s.
    pub sampled_time: f64,
    /// Columns `radius_m, arc_length_m, von_mises_pa, sigma_xx_pa, sigma_normal_pa, sigma_tangential_pa`.
    pub table: Table,
}

/// What a run produced, for callers that post-process several runs (`reproduce`).
#[derive(Debug, Clone)]
pub struct RunResult {
    /// history.csv as a table.
    pub history: Table,
    /// Tooth profiles at the profile times.
    pub profiles: Vec<Profile>,
    /// Field snapshots (2D runs).
    pub frames: Vec<FieldFrame>,
    /// summary.json.
    pub summary: serde_json::Value,
    /// Working pitch radius of the driven gear, m (gear cases).
    pub driven_pitch_radius: Option<f64>,
    /// Particle spacing, m.
    pub spacing: f64,
}

/// Runs a case: dimension and kernel are chosen here, once.
pub fn run_case(case: &Case, opts: &RunOptions) -> AppResult<RunResult> {
    match (case.domain.dimension, case.discretization.kernel) {
        (Dimension::Two, KernelChoice::CubicSpline) => run_model::<CubicSpline, 2>(case, opts),
        (Dimension::Two, KernelChoice::WendlandC2) => run_model::<WendlandC2, 2>(case, opts),
        (Dimension::Three, KernelChoice::CubicSpline) => run_model::<CubicSpline, 3>(case, opts),
        (Dimension::Three, KernelChoice::WendlandC2) => run_model::<WendlandC2, 3>(case, opts),
    }
}

/// A short description of a model and its cost, for `gearsph check`.
pub fn describe_case(case: &Case) -> AppResult<String> {
    match (case.domain.dimension, case.discretization.kernel) {
        (Dimension::Two, KernelChoice::CubicSpline) => describe::<CubicSpline, 2>(case),
        (Dimension::Two, KernelChoice::WendlandC2) => describe::<WendlandC2, 2>(case),
        (Dimension::Three, KernelChoice::CubicSpline) => describe::<CubicSpline, 3>(case),
        (Dimension::Three, KernelChoice::WendlandC2) => describe::<WendlandC2, 3>(case),
    }
}

fn build_solver<K: Kernel, const D: usize>(case: &Case) -> AppResult<(Model<D>, Solver<K, D>)> {
    let model = model::build::<D>(case)?;
    let solver = Solver::<K, D>::new(model.settings.clone(), model.bodies.clone())
        .map_err(|e| AppError::bad_input(e.to_string()))?;
    Ok((model, solver))
}

fn describe<K: Kernel, const D: usize>(case: &Case) -> AppResult<String> {
    let (model, solver) = build_solver::<K, D>(case)?;
    let mut s = String::new();
    s.push_str(&format!(
        "case: {}\n",
        if case.title.is_empty() {
            "(untitled)"
        } else {
            &case.title
        }
    ));
    s.push_str(&format!(
        "dimension: {D}, kernel: {}, spacing: {:.4} mm\n",
        K::NAME,
        case.discretization.spacing * 1e3
    ));
    for (b, setup) in model.bodies.iter().enumerate() {
        let fixed = setup.fixed.iter().filter(|&&f| f).count();
        s.push_str(&format!(
            "body {b} `{}`: {} particles ({} held), c_p = {:.1} m/s\n",
            setup.name,
            setup.positions.len(),
            fixed,
            solver.bodies()[b].sound_speed
        ));
    }
    if let Some(g) = &model.gear {
        let (r1, r2) = g.pair.working_pitch_radii();
        s.push_str(&format!(
            "gear pair: a_w = {:.4} mm, alpha_w = {:.4} deg, eps_alpha = {:.4}, working pitch radii {:.4} / {:.4} mm, \
             driver omega = {:.4} rad/s\n",
            g.pair.centre_distance() * 1e3,
            g.pair.working_pressure_angle().to_degrees(),
            g.pair.contact_ratio(),
            r1 * 1e3,
            r2 * 1e3,
            g.driver_omega
        ));
    }
    let n = solver.particles().len();
    let dt = solver.nominal_dt();
    let steps = (case.solver.end_time / dt).ceil();
    s.push_str(&format!(
        "particles: {n}, dt = {:.3e} s, steps = {:.0}, particle-steps = {:.3e}\n",
        dt,
        steps,
        steps * n as f64
    ));
    Ok(s)
}

struct Recorder<const D: usize> {
    history: Table,
    probes: Table,
    pvd: Vec<(f64, String)>,
    frames: Vec<FieldFrame>,
    profiles: Vec<Profile>,
    peak: (f64, f64, Vector<D>),
}

fn history_columns(names: &[String], dim: usize) -> Vec<String> {
    let mut c: Vec<String> = [
        "time_s",
        "max_von_mises_pa",
        "max_sigma_xx_pa",
        "min_sigma_xx_pa",
        "kinetic_energy_j",
        "strain_energy_j",
        "contact_force_n",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for n in names {
        for q in [
            "max_von_mises_pa",
            "max_sigma_xx_pa",
            "min_sigma_xx_pa",
            "kinetic_energy_j",
            "vx_m_s",
            "vy_m_s",
        ] {
            c.push(format!("{n}.{q}"));
        }
        if dim == 3 {
            c.push(format!("{n}.vz_m_s"));
        }
    }
    c
}

fn probe_columns(dim: usize) -> Vec<String> {
    let mut c: Vec<&str> = vec![
        "time_s",
        "probe",
        "sigma_xx_pa",
        "sigma_yy_pa",
        "sigma_zz_pa",
        "sigma_xy_pa",
    ];
    if dim == 3 {
        c.extend(["sigma_xz_pa", "sigma_yz_pa"]);
    }
    c.extend(["von_mises_pa", "vx_m_s", "vy_m_s"]);
    if dim == 3 {
        c.push("vz_m_s");
    }
    c.into_iter().map(String::from).collect()
}

impl<const D: usize> Recorder<D> {
    fn record_history(&mut self, solver: &impl Simulation<D>, model: &Model<D>) {
        let stats = body_stats(solver);
        let forces = solver.contact_forces();
        let mut row = vec![solver.time()];
        let max_vm = stats.iter().map(|b| b.max_von_mises).fold(0.0, f64::max);
        row.push(max_vm);
        row.push(
            stats
                .iter()
                .map(|b| b.max_sigma_xx)
                .fold(f64::NEG_INFINITY, f64::max),
        );
        row.push(
            stats
                .iter()
                .map(|b| b.min_sigma_xx)
                .fold(f64::INFINITY, f64::min),
        );
        row.push(stats.iter().map(|b| b.kinetic_energy).sum());
        row.push(stats.iter().map(|b| b.strain_energy).sum());
        // Equal and opposite forces act on the bodies in contact: half the sum of magnitudes.
        row.push(0.5 * forces.iter().map(|f| f.norm()).sum::<f64>());
        for b in &stats {
            row.extend([
                b.max_von_mises,
                b.max_sigma_xx,
                b.min_sigma_xx,
                b.kinetic_energy,
            ]);
            let v = b.com_velocity();
            row.extend(v.iter().copied());
        }
        for b in &stats {
            if b.max_von_mises > self.peak.0 {
                self.peak = (b.max_von_mises, solver.time(), b.max_von_mises_position);
            }
        }
        self.history.rows.push(row);
        if model.probes.is_empty() {
            return;
        }
        let points: Vec<Vector<D>> = model.probes.iter().map(|p| p.1).collect();
        for (k, s) in interpolate(solver, &points, None).into_iter().enumerate() {
            let mut r = vec![solver.time(), k as f64];
            match s {
                Some(s) => {
                    let st = s.stress;
                    r.extend([
                        st[(0, 0)],
                        st[(1, 1)],
                        if D == 3 { st[(2, 2)] } else { s.stress_zz },
                        st[(0, 1)],
                    ]);
                    if D == 3 {
                        r.extend([st[(0, 2)], st[(1, 2)]]);
                    }
                    r.push(s.von_mises);
                    r.extend(s.velocity.iter().copied());
                }
                None => r.extend(std::iter::repeat_n(f64::NAN, self.probes.columns.len() - 2)),
            }
            self.probes.rows.push(r);
        }
    }

    fn write_snapshot(&mut self, solver: &impl Simulation<D>, dir: &Path) -> AppResult<()> {
        let p = solver.particles();
        let n = p.len();
        let points: Vec<[f64; 3]> = p.position.iter().map(pad3).collect();
        let velocity: Vec<f64> = p.velocity.iter().flat_map(pad3).collect();
        let mut stress = Vec::with_capacity(9 * n);
        for i in 0..n {
            let s = &p.stress[i];
            for r in 0..3 {
                for c in 0..3 {
                    stress.push(if r < D && c < D {
                        s[(r, c)]
                    } else if r == 2 && c == 2 {
                        p.stress_zz[i]
                    } else {
                        0.0
                    });
                }
            }
        }
        let vm = von_mises_field(solver);
        let body: Vec<i32> = p.body.iter().map(|&b| b as i32).collect();
        let fixed: Vec<u8> = p.fixed.iter().map(|&f| f as u8).collect();
        let name = format!("snapshots/snapshot_{:04}.vtu", self.pvd.len());
        write_vtu(
            &dir.join(&name),
            &points,
            &[
                Field {
                    name: "velocity",
                    components: 3,
                    data: FieldData::F64(&velocity),
                },
                Field {
                    name: "stress",
                    components: 9,
                    data: FieldData::F64(&stress),
                },
                Field {
                    name: "von_mises",
                    components: 1,
                    data: FieldData::F64(&vm),
                },
                Field {
                    name: "density",
                    components: 1,
                    data: FieldData::F64(&p.density),
                },
                Field {
                    name: "body",
                    components: 1,
                    data: FieldData::I32(&body),
                },
                Field {
                    name: "fixed",
                    components: 1,
                    data: FieldData::U8(&fixed),
                },
            ],
        )?;
        self.pvd.push((solver.time(), name));
        write_pvd(&dir.join("snapshots.pvd"), &self.pvd)?;
        if D == 2 {
            self.frames.push(FieldFrame {
                time: solver.time(),
                positions: p.position.iter().map(|x| [x[0], x[1]]).collect(),
                von_mises: vm,
                sigma_xx: p.stress.iter().map(|s| s[(0, 0)]).collect(),
            });
        }
        Ok(())
    }

    fn record_profile(&mut self, solver: &impl Simulation<D>, gear: &GearModel, requested: f64) {
        let points: Vec<Vector<D>> = gear
            .driven_flank
            .iter()
            .map(|f| Vector::<D>::from_fn(|k, _| if k < 2 { f.point[k] } else { 0.0 }))
            .collect();
        let mut table = Table::new(
            [
                "radius_m",
                "arc_length_m",
                "von_mises_pa",
                "sigma_xx_pa",
                "sigma_normal_pa",
                "sigma_tangential_pa",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        );
        for (f, s) in gear
            .driven_flank
            .iter()
            .zip(interpolate(solver, &points, Some(1)))
        {
            let Some(s) = s else { continue };
            let n = Vector::<D>::from_fn(|k, _| if k < 2 { f.normal[k] } else { 0.0 });
            let t = Vector::<D>::from_fn(|k, _| if k < 2 { f.tangent[k] } else { 0.0 });
            table.rows.push(vec![
                f.radius,
                f.arc_length,
                s.von_mises,
                s.stress[(0, 0)],
                n.dot(&(s.stress * n)),
                t.dot(&(s.stress * t)),
            ]);
        }
        self.profiles.push(Profile {
            time: requested,
            sampled_time: solver.time(),
            table,
        });
    }
}

fn pad3<const D: usize>(x: &Vector<D>) -> [f64; 3] {
    let mut p = [0.0; 3];
    for (k, c) in x.iter().take(3).enumerate() {
        p[k] = *c;
    }
    p
}

fn run_model<K: Kernel, const D: usize>(case: &Case, opts: &RunOptions) -> AppResult<RunResult> {
    let started = Instant::now();
    let started_at = unix_seconds();
    let (model, mut solver) = build_solver::<K, D>(case)?;
    let dir = &opts.out_dir;
    prepare_dir(dir, opts.force)?;
    let header = format!(
        "gearsph {} resolved case; command: {}",
        env!("CARGO_PKG_VERSION"),
        opts.command_line.replace('\n', " ")
    );
    write_atomic(
        &dir.join("case.toml"),
        case.to_resolved_toml(&header).as_bytes(),
    )?;
    let names: Vec<String> = model.bodies.iter().map(|b| b.name.clone()).collect();
    let mut rec = Recorder::<D> {
        history: Table::new(history_columns(&names, D)),
        probes: Table::new(probe_columns(D)),
        pvd: Vec::new(),
        frames: Vec::new(),
        profiles: Vec::new(),
        peak: (0.0, 0.0, Vector::<D>::zeros()),
    };
    let out = &case.output;
    let end = case.solver.end_time;
    let n = solver.particles().len();
    let bar = progress_bar(opts.progress, end);
    let mut next_history = 0.0;
    let mut next_snapshot = 0.0;
    let mut profile_times: Vec<f64> = out.profile_times.clone();
    profile_times.sort_by(f64::total_cmp);
    let mut next_profile = 0;
    let mut failure = None;
    // Each output is taken at the first step at or after its time; the dt is not shortened to hit it exactly.
    loop {
        let t = solver.time();
        if t >= next_history - 1e-15 {
            rec.record_history(&solver, &model);
            next_history += out.history_interval;
        }
        if t >= next_snapshot - 1e-15 {
            rec.write_snapshot(&solver, dir)?;
            next_snapshot += out.snapshot_interval;
        }
        while next_profile < profile_times.len() && t >= profile_times[next_profile] - 1e-15 {
            if let Some(g) = &model.gear {
                rec.record_profile(&solver, g, profile_times[next_profile]);
            }
            next_profile += 1;
        }
        if t >= end * (1.0 - 1e-12) {
            break;
        }
        if let Err(e) = solver.step() {
            failure = Some(e);
            break;
        }
        if solver.step_count() % 20 == 0 {
            if let Some(b) = &bar {
                b.set_position((solver.time() / end * 1000.0) as u64);
                let rate = n as f64 * solver.step_count() as f64 / started.elapsed().as_secs_f64();
                b.set_message(format!(
                    "t = {:.2} us, {:.2e} particle-steps/s",
                    solver.time() * 1e6,
                    rate
                ));
            }
        }
    }
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let wall = started.elapsed().as_secs_f64();
    write_atomic(&dir.join("history.csv"), rec.history.to_csv().as_bytes())?;
    write_probes(&rec.probes, &model, dir)?;
    for p in &rec.profiles {
        write_atomic(
            &dir.join(profile_file_name(p.time)),
            p.table.to_csv().as_bytes(),
        )?;
    }
    let steps = solver.step_count();
    let mut summary = json!({
        "program": "gearsph",
        "version": env!("CARGO_PKG_VERSION"),
        "command_line": opts.command_line,
        "threads": rayon::current_num_threads(),
        "started_unix_s": started_at,
        "ended_unix_s": unix_seconds(),
        "title": case.title,
        "dimension": D,
        "kernel": K::NAME,
        "spacing_m": case.discretization.spacing,
        "particles": n,
        "steps": steps,
        "simulated_time_s": solver.time(),
        "wall_time_s": wall,
        "particle_steps_per_second": n as f64 * steps as f64 / wall.max(1e-9),
        "peak_von_mises_pa": rec.peak.0,
        "peak_time_s": rec.peak.1,
        "peak_position_m": pad3(&rec.peak.2),
        "bodies": model.bodies.iter().map(|b| json!({"name": b.name, "particles": b.positions.len(),
            "held": b.fixed.iter().filter(|&&f| f).count()})).collect::<Vec<_>>(),
        "failed": failure.as_ref().map(|e| e.to_string()),
    });
    let mut driven_pitch_radius = None;
    if let Some(g) = &model.gear {
        let (r1, r2) = g.pair.working_pitch_radii();
        driven_pitch_radius = Some(r2);
        summary["gear_pair"] = json!({
            "center_distance_m": g.pair.centre_distance(),
            "working_pressure_angle_deg": g.pair.working_pressure_angle().to_degrees(),
            "contact_ratio": g.pair.contact_ratio(),
            "backlash_m": g.pair.backlash(),
            "driver_working_pitch_radius_m": r1,
            "driven_working_pitch_radius_m": r2,
            "driver_angular_velocity_rad_s": g.driver_omega,
            "held_particles": g.held_particles,
        });
        summary["profiles"] = rec
            .profiles
            .iter()
            .map(|p| {
                let vm = p.table.column("von_mises_pa").unwrap_or_default();
                let r = p.table.column("radius_m").unwrap_or_default();
                let (k, max) = vm.iter().enumerate().fold((0, 0.0), |acc, (k, &v)| if v > acc.1 { (k, v) } else { acc });
                json!({"time_s": p.time, "sampled_time_s": p.sampled_time, "max_von_mises_pa": max, "max_radius_m": r.get(k).copied().unwrap_or(f64::NAN),
                       "file": profile_file_name(p.time)})
            })
            .collect::<Vec<_>>()
            .into();
    }
    let text = serde_json::to_string_pretty(&summary).unwrap_or_default();
    write_atomic(&dir.join("summary.json"), text.as_bytes())?;
    let result = RunResult {
        history: rec.history,
        profiles: rec.profiles,
        frames: rec.frames,
        summary,
        driven_pitch_radius,
        spacing: case.discretization.spacing,
    };
    if opts.figures {
        crate::report::run_figures(&result, &dir.join("figures"))?;
    }
    if let Some(e) = failure {
        return Err(AppError::SimulationFailed(format!(
            "{e}; history, probes and {} snapshots up to t = {:.4e} s are in {}",
            rec.pvd.len(),
            solver.time(),
            dir.display()
        )));
    }
    Ok(result)
}

fn write_probes<const D: usize>(probes: &Table, model: &Model<D>, dir: &Path) -> AppResult<()> {
    let mut s = probes.columns.join(",");
    s.push('\n');
    for r in &probes.rows {
        let name = &model.probes[r[1] as usize].0;
        let mut line = vec![format!("{:e}", r[0]), name.clone()];
        line.extend(r[2..].iter().map(|v| format!("{v:e}")));
        s.push_str(&line.join(","));
        s.push('\n');
    }
    write_atomic(&dir.join("probes.csv"), s.as_bytes())
}

/// File name of the tooth profile at time `t`: `profile_<t in us>us.csv`.
pub fn profile_file_name(t: f64) -> String {
    format!("profile_{}us.csv", format_us(t))
}

/// A time in microseconds for file names: `10`, `2.5`.
pub fn format_us(t: f64) -> String {
    let us = (t * 1e6 * 1000.0).round() / 1000.0;
    let s = format!("{us}");
    s.trim_end_matches(".0").to_string()
}

fn unix_seconds() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0)
}

fn progress_bar(show: bool, _end: f64) -> Option<indicatif::ProgressBar> {
    if !show {
        return None;
    }
    let bar = indicatif::ProgressBar::new(1000);
    let style = indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}% ETA {eta} {msg}")
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    Some(bar)
}
