//! The section of `gearsph reproduce` on the impact of gears on their axes: the paper's pair at 240 rpm with the
//! driver carrying its whole gear's moment of inertia and the driven gear on its axis against its own (the
//! embedded case `gears-on-axes`, with three teeth per gear), run through the first peak of the contact force,
//! against the two-inertia
//! lumped model with the potential-energy stiffness of the tooth pair at the first contact (docs/mesh.md):
//! `F = v_rel sqrt(k m_eq)`, `m_eq = J1 J2 / (J1 r_b2^2 + J2 r_b1^2)`, at a quarter period
//! `(pi / 2) sqrt(m_eq / k)`.

use super::run_cmd::{command_line, embedded_case, print_result_line};
use crate::case::{Case, ContactPointChoice};
use crate::figures::{plot_lines, LinePlot, Series};
use crate::report::relative_to;
use crate::run::{run_case, RunOptions, RunResult};
use crate::{model, AppError, AppResult};
use gear::mesh_stiffness::{tooth_pair_stiffness, MeshStiffnessParams};
use std::fmt::Write as _;
use std::path::Path;

/// How long the run goes, in lumped quarter periods: the SPH peak comes earlier (at 0.83 of it at 0.3 mm and at
/// 0.2 mm), since the 3-tooth sectors are stiffer than the whole gears of the model, so the run passes it by 17%
/// of its time, and the next ripple of the force (some 11 us later) is lower.
const RUN_QUARTER_PERIODS: f64 = 1.0;

/// A peak within this fraction of the run's end may not have been passed: the report says so.
const PEAK_AT_END: f64 = 0.05;

/// The spacing of the section's run, m, unless `reproduce --fine` (the case's own, 0.2 mm). Its peak contact
/// force and the time of the peak agree with the 0.2 mm run's within 1.3% and 0.4% (5.9828e5 against 6.0606e5
/// N/m, 53.06 against 52.86 us) at 30% of its particle-steps; 0.4 mm is 7.5% below (docs/performance.md).
pub const AXES_SPACING: f64 = 0.3e-3;

/// The load the lumped model's stiffness is first taken at, N/m (the mesh analysis' order of load).
const LUMPED_START_LOAD: f64 = 2e5;

/// Fixed-point steps of the lumped peak force: each shrinks its error some fiftyfold (k ~ ln F / 100), so 8
/// reach rounding.
const LUMPED_ITERATIONS: usize = 8;

/// The lumped model of an impact on axes.
struct LumpedImpact {
    /// Equivalent mass along the line of action, kg/m.
    m_eq: f64,
    /// Relative speed along the line of action, m/s.
    v_rel: f64,
    /// The tooth pair's stiffness at the first contact (potential-energy model, its secant stiffness at the
    /// peak force), N/m^2.
    stiffness: f64,
}

impl LumpedImpact {
    fn peak_force(&self) -> f64 {
        self.v_rel * (self.stiffness * self.m_eq).sqrt()
    }

    fn quarter_period(&self) -> f64 {
        0.5 * std::f64::consts::PI * (self.m_eq / self.stiffness).sqrt()
    }
}

/// The lumped model of `case` (a gear pair with both gears on their axes).
fn lumped_impact(case: &Case) -> AppResult<LumpedImpact> {
    let m = model::build::<2>(case)?;
    let g = m
        .gear
        .as_ref()
        .ok_or_else(|| AppError::bad_input("the axes section needs a gear pair"))?;
    let [Some(h1), Some(h2)] = g.hubs else {
        return Err(AppError::bad_input(
            "the axes section needs both gears on their axes",
        ));
    };
    let (rb1, rb2) = (h1.base_radius, h2.base_radius);
    let (j1, j2) = (h1.inertia, h2.inertia);
    let spec = case
        .gear_pair
        .as_ref()
        .expect("a gear model has a gear pair");
    let roll = match spec.contact {
        ContactPointChoice::Pitch => g.pair.working_pressure_angle().tan(),
        ContactPointChoice::RollAngleDeg(deg) => deg.to_radians(),
    };
    let material = case
        .material(&spec.material)
        .ok_or_else(|| AppError::bad_input("the gear pair's material is not defined"))?
        .elastic();
    // The bodies are held where their hub rings end, hold_depth spacings beyond the bores.
    let held = |r: f64| spec.bore * r + spec.hold_depth * case.discretization.spacing;
    let held_radii = [
        held(g.pair.driver().reference_radius()),
        held(g.pair.driven().reference_radius()),
    ];
    let m_eq = j1 * j2 / (j1 * rb2 * rb2 + j2 * rb1 * rb1);
    let v_rel = g.driver_omega.abs() * rb1;
    // The flattening stiffens the pair with the load: k is the secant stiffness at the peak force it gives,
    // F = v_rel sqrt(k(F) m_eq), found by iteration (k changes by some 2% per doubling of F, so a few steps).
    let stiffness_at = |load: f64| {
        let params = MeshStiffnessParams::new(
            material.youngs_modulus,
            material.poisson_ratio,
            held_radii,
            load,
        );
        tooth_pair_stiffness(&g.pair, roll, &params)
            .map(|c| c.k_total)
            .map_err(|e| AppError::bad_input(format!("the lumped model's stiffness: {e}")))
    };
    let mut stiffness = stiffness_at(LUMPED_START_LOAD)?;
    for _ in 0..LUMPED_ITERATIONS {
        stiffness = stiffness_at(v_rel * (stiffness * m_eq).sqrt())?;
    }
    Ok(LumpedImpact {
        m_eq,
        v_rel,
        stiffness,
    })
}

/// The largest contact force of a run and when, N/m and s.
fn force_peak(r: &RunResult) -> (f64, f64) {
    let t = r.history.column("time_s").unwrap_or_default();
    let f = r.history.column("contact_force_n").unwrap_or_default();
    t.iter()
        .zip(&f)
        .fold((0.0, f64::NAN), |(p, at), (&t, &f)| match f > p {
            true => (f, t),
            false => (p, at),
        })
}

/// Runs the gears-on-axes case into `out` and returns its report section; `set`: the `--set` overrides of every
/// run, `fine`: at the case's own spacing rather than [`AXES_SPACING`], `force`: overwrite existing outputs;
/// `sector` is the 240 rpm run of the free driver sector against the held rim (the recommended scheme), if it was
/// run, for comparison.
pub fn axes_section(
    set: &[String],
    fine: bool,
    force: bool,
    out: &Path,
    sector: Option<&RunResult>,
) -> AppResult<String> {
    // Three teeth per gear: a one-tooth sector held at its radial cuts is stiffer than a tooth of the whole gear.
    let mut overrides = vec!["gear_pair.teeth=3".to_string()];
    if !fine {
        overrides.push(format!("discretization.spacing={AXES_SPACING:e}"));
    }
    overrides.extend(set.iter().cloned());
    let probe = embedded_case("gears-on-axes", &overrides)?;
    let lumped = lumped_impact(&probe)?;
    let end = RUN_QUARTER_PERIODS * lumped.quarter_period();
    overrides.push(format!("solver.end_time={end:e}"));
    overrides.push("output.profile_times=[]".to_string());
    let case = embedded_case("gears-on-axes", &overrides)?;
    println!(
        "running gears-on-axes (240 rpm, both gears on their axes, 0-{:.0} us) ...",
        end * 1e6
    );
    let opts = RunOptions {
        out_dir: out.to_path_buf(),
        force,
        progress: true,
        figures: true,
        command_line: command_line(),
    };
    let r = run_case(&case, &opts)?;
    print_result_line(out, &r.summary);
    let (peak, at) = force_peak(&r);
    let (f_model, t_model) = (lumped.peak_force(), lumped.quarter_period());
    let unpassed = if at > (1.0 - PEAK_AT_END) * end {
        " (at the end of the run: the peak may not have been passed)"
    } else {
        ""
    };
    let mut s = String::from(
        "\n## Gears on their axes (240 rpm)\n\nThe driver carries its whole gear's moment of inertia and the \
         driven gear turns on its axis against its own (case `gears-on-axes`), instead of a free one-tooth sector \
         striking a held rim. Against the two-inertia lumped model F = v_rel sqrt(k m_eq), at a quarter period \
         (pi/2) sqrt(m_eq / k), with k the potential-energy stiffness of the tooth pair at the first contact, \
         its secant stiffness at the peak force (docs/mesh.md):\n\n| | peak contact force [N/m] | at [us] |\n|---|---|---|\n",
    );
    let _ = writeln!(
        s,
        "| lumped model (m_eq {:.3} kg/m, v_rel {:.4} m/s, k {:.2} N/(mm um)) | {f_model:.4e} | {:.2} |",
        lumped.m_eq,
        lumped.v_rel,
        lumped.stiffness * 1e-9,
        t_model * 1e6
    );
    let _ = writeln!(
        s,
        "| SPH, gears on their axes ({} particles, dx {} mm) | {peak:.4e} ({:+.1}%) | {:.2} ({:+.1}%){unpassed} |",
        r.summary["particles"],
        case.discretization.spacing * 1e3,
        100.0 * (peak / f_model - 1.0),
        at * 1e6,
        100.0 * (at / t_model - 1.0)
    );
    let mut series = vec![history_series(&r, "gears on their axes")];
    // The lumped model's force, F sin(pi t / (2 T_quarter)), at the run's rows.
    let mut model_curve = history_series(&r, "two-inertia lumped model");
    model_curve.y = model_curve
        .x
        .iter()
        .map(|t_us| f_model * (0.5 * std::f64::consts::PI * t_us * 1e-6 / t_model).sin())
        .collect();
    series.push(model_curve);
    if let Some(sector) = sector {
        let (p, t) = force_peak(sector);
        let _ = writeln!(
            s,
            "| SPH, free sector against the held rim (0-{:.0} us) | {p:.4e} | {:.2} |",
            sector
                .history
                .column("time_s")
                .unwrap_or_default()
                .last()
                .copied()
                .unwrap_or(f64::NAN)
                * 1e6,
            t * 1e6
        );
        series.push(history_series(sector, "free sector, held rim"));
    }
    let figure = out.join("figures").join("contact_force_on_axes.png");
    plot_lines(
        &figure,
        &LinePlot {
            title: "Contact force, 240 rpm: gears on their axes and the free sector".into(),
            x_label: "time [us]".into(),
            y_label: "contact force [N/m]".into(),
            series,
            vlines: vec![(t_model * 1e6, "lumped quarter period".into())],
        },
    )?;
    let _ = writeln!(
        s,
        "\nThe free sector's own small inertia sets its force history; on their axes the gears' inertias make the \
         impact slower and stronger. Figure: `{}`.",
        // report.md lies in the study's folder, the parent of this section's.
        relative_to(out.parent().unwrap_or(out), &figure)
    );
    Ok(s)
}

/// The contact force history of a run as a curve, time in us.
fn history_series(r: &RunResult, label: &str) -> Series {
    Series {
        label: label.into(),
        x: r.history
            .column("time_s")
            .unwrap_or_default()
            .iter()
            .map(|t| t * 1e6)
            .collect(),
        y: r.history.column("contact_force_n").unwrap_or_default(),
    }
}
