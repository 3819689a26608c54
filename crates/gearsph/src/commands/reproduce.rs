//! `gearsph reproduce`: the paper's study at 60, 120 and 240 rpm, its figures overlaid, and `report.md`; by
//! default run twice, with the paper's scheme and with the scheme docs/validation.md recommends; with the
//! recommended scheme, also the impact of the gears on their axes (`reproduce_axes`).

use super::reproduce_axes::axes_section;
use super::run_cmd::{command_line, embedded_case, print_result_line};
use crate::figures::SCALE_PERCENTILE;
use crate::gear_stress::hertz_deviation;
use crate::report::{ordinal, relative_to, study_figures, FieldScale, GearOutlines, StudyRun};
use crate::run::{run_case, RunOptions, RunResult};
use crate::AppResult;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `gearsph reproduce`.
#[derive(Debug, clap::Args)]
pub struct ReproduceArgs {
    /// Output directory.
    #[arg(long, default_value = "out/paper")]
    pub out: PathBuf,
    /// Finer runs: the paper's scheme at half the default spacing (about four times the cost), the recommended
    /// one with graded gear surfaces of 20 um spacing, and a convergence table of the surface spacing (80, 40,
    /// 20 um; 240 rpm, 0-10 us) in report.md. About half an hour on 2 cores.
    #[arg(long)]
    pub fine: bool,
    /// The 3D variant (one tooth pair extruded over the face width); much more costly.
    #[arg(long = "3d")]
    pub three_d: bool,
    /// Which scheme to run: the paper's (updated-Lagrangian, kernel-radius contact, square lattice), the
    /// recommended one (total-Lagrangian, surface contact, surface-fitted particles; docs/validation.md), or both.
    #[arg(long, value_enum, default_value_t = SchemeSelection::Both)]
    pub scheme: SchemeSelection,
    /// Override a key of every run's case (dotted path = TOML value); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// The colour scales of each scheme's `fields_<t>us.png` across the three speeds: one per quantity for all
    /// speeds (`shared`: the speeds compare by colour), or each panel its own (`per-panel`: each speed's pattern
    /// in full contrast); both clipped at the 99th percentile of the values by area. Fig. 8 always shares one.
    #[arg(long, value_enum, default_value_t = FieldScale::Shared)]
    pub field_scale: FieldScale,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Overwrite existing outputs.
    #[arg(long)]
    pub force: bool,
}

/// The schemes `reproduce` can run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SchemeSelection {
    /// The paper's: updated-Lagrangian SPH with the kernel-radius contact (eq. 13).
    Paper,
    /// Total-Lagrangian SPH, surface contact, surface-fitted gear particles (docs/validation.md).
    Recommended,
    /// Both, the paper's first.
    Both,
}

/// One scheme's runs: where they go, what they set, how the report names them.
struct SchemeRuns {
    title: &'static str,
    /// What the progress lines call it.
    label: &'static str,
    /// Relative to `--out`.
    subdir: &'static str,
    overrides: &'static [&'static str],
    /// What `--fine` sets besides.
    fine: &'static [&'static str],
}

const PAPER: SchemeRuns = SchemeRuns {
    title:
        "The paper's scheme: updated-Lagrangian SPH, kernel-radius contact (eq. 13), square lattice",
    label: "paper's scheme",
    subdir: "",
    overrides: &["solver.scheme=\"paper\""],
    fine: &["discretization.spacing=0.1e-3"],
};

const RECOMMENDED: SchemeRuns = SchemeRuns {
    title:
        "The recommended scheme: total-Lagrangian SPH, surface contact, surface-fitted particles",
    label: "recommended scheme",
    subdir: "recommended",
    overrides: &["solver.scheme=\"recommended\""],
    fine: &["discretization.surface_spacing=20e-6"],
};

/// The surface spacings of the convergence table of `reproduce --fine`, m, coarsest first.
pub const CONVERGENCE_SURFACE_SPACINGS: [f64; 3] = [80e-6, 40e-6, 20e-6];

impl SchemeSelection {
    fn runs(self) -> Vec<SchemeRuns> {
        match self {
            SchemeSelection::Paper => vec![PAPER],
            SchemeSelection::Recommended => vec![RECOMMENDED],
            SchemeSelection::Both => vec![PAPER, RECOMMENDED],
        }
    }
}

/// The window of the row-by-row linearity in report.md, s (the paper's Figs. 9-10 are at 10 us).
const LINEARITY_WINDOW_S: f64 = 10e-6;

/// The driver speed of a run, rpm.
fn speed_of(r: &RunResult) -> f64 {
    r.summary["gear_pair"]["driver_angular_velocity_rad_s"]
        .as_f64()
        .unwrap_or(f64::NAN)
        .abs()
}

fn percent(x: Option<f64>) -> String {
    x.map_or_else(|| "n/a".to_string(), |v| format!("{:.3}%", 100.0 * v))
}

/// The largest relative deviation of `column` of `scaled` from `factor` times `base` over the history rows
/// within [`LINEARITY_WINDOW_S`] where `base` exceeds `threshold` of its peak there; `None` if the column is
/// missing or zero.
fn row_deviation(
    base: &RunResult,
    scaled: &RunResult,
    column: &str,
    factor: f64,
    threshold: f64,
) -> Option<f64> {
    let t = base.history.column("time_s")?;
    let a = base.history.column(column)?;
    let b = scaled.history.column(column)?;
    let rows = t
        .iter()
        .take_while(|&&t| t <= LINEARITY_WINDOW_S * (1.0 + 1e-9))
        .count();
    let rows = rows.min(a.len()).min(b.len());
    let peak = a[..rows].iter().cloned().fold(0.0, f64::max);
    (peak > 0.0).then(|| {
        a[..rows]
            .iter()
            .zip(&b[..rows])
            .filter(|(x, _)| **x > threshold * peak)
            .map(|(x, y)| (y / (factor * x) - 1.0).abs())
            .fold(0.0, f64::max)
    })
}

/// The three speeds of the paper.
pub const SPEEDS_RPM: [f64; 3] = [60.0, 120.0, 240.0];

/// Runs the study.
pub fn reproduce_command(a: &ReproduceArgs) -> AppResult<()> {
    crate::threads::in_pool(a.threads, || reproduce_in_pool(a))
}

fn reproduce_in_pool(a: &ReproduceArgs) -> AppResult<()> {
    let mut report = String::from("# gearsph: Imin & Geni (2014) gear meshing impact study\n\n");
    for (k, scheme) in a.scheme.runs().into_iter().enumerate() {
        let out = a.out.join(scheme.subdir);
        let study = run_speeds(a, &scheme, &out)?;
        let runs: Vec<(String, &RunResult)> =
            study.iter().map(|r| (r.label.clone(), &r.result)).collect();
        if k == 0 {
            report.push_str(&gear_pair_line(&runs));
        }
        study_figures(&study, &out.join("figures"), a.field_scale)?;
        report.push_str(&report_section(
            &scheme,
            &runs,
            &out.join("figures"),
            &a.out,
            a.field_scale,
        ));
        if a.fine && !a.three_d && scheme.subdir == RECOMMENDED.subdir {
            report.push_str(&convergence_section(a, &out.join("convergence"))?);
        }
        if !a.three_d && scheme.subdir == RECOMMENDED.subdir {
            let sector = study.last().map(|r| &r.result);
            report.push_str(&axes_section(
                &a.set,
                a.fine,
                a.force,
                &a.out.join("gears-on-axes"),
                sector,
            )?);
        }
    }
    if a.scheme == SchemeSelection::Both {
        report.push_str(SCHEMES_NOTE);
    }
    crate::output::write_atomic(&a.out.join("report.md"), report.as_bytes())?;
    println!("{report}");
    println!("report in {}", a.out.join("report.md").display());
    Ok(())
}

const SCHEMES_NOTE: &str = "\nWhich to read: the paper's scheme reproduces the paper's method; its contact stiffens as \
more particle pairs engage, so its stresses grow faster than the speed. The recommended scheme makes contact at \
the gears' exact surfaces from the first step: its contact force and the stresses away from the contact are \
linear in the speed at every instant, and it resists the tensile instability (docs/validation.md).\n";

/// The three speeds with one scheme, each run's outputs in `out/paper-<rpm>rpm/`.
fn run_speeds(
    a: &ReproduceArgs,
    scheme: &SchemeRuns,
    out: &std::path::Path,
) -> AppResult<Vec<StudyRun>> {
    let mut runs = Vec::new();
    for rpm in SPEEDS_RPM {
        let name = format!("paper-{rpm:.0}rpm");
        let mut overrides: Vec<String> = scheme.overrides.iter().map(|s| s.to_string()).collect();
        if a.three_d {
            overrides.push("domain.dimension=3".to_string());
            overrides.push("discretization.spacing=0.4e-3".to_string());
        } else if a.fine {
            overrides.extend(scheme.fine.iter().map(|s| s.to_string()));
        }
        overrides.extend(a.set.iter().cloned());
        let case = embedded_case(&name, &overrides)?;
        let dir = out.join(&name);
        println!("running {name} ({}) ...", scheme.label);
        let r = run_one(a, &case, &dir, true)?;
        runs.push(StudyRun {
            label: format!("{rpm:.0} rpm"),
            result: r,
            gears: GearOutlines::of_case(&case)?,
        });
    }
    Ok(runs)
}

/// Runs one case of the study into `dir`, with a progress bar, and prints its result line.
fn run_one(
    a: &ReproduceArgs,
    case: &crate::case::Case,
    dir: &std::path::Path,
    figures: bool,
) -> AppResult<RunResult> {
    let opts = RunOptions {
        out_dir: dir.to_path_buf(),
        force: a.force,
        progress: true,
        figures,
        command_line: command_line(),
    };
    let r = run_case(case, &opts)?;
    print_result_line(dir, &r.summary);
    Ok(r)
}

/// The convergence table of `reproduce --fine`: the paper's pair at 240 rpm over 0-10 us with the recommended
/// scheme and graded gear surfaces of each of [`CONVERGENCE_SURFACE_SPACINGS`]; peak contact force, peak
/// contact pressure against Hertz, peak root stress, and the observed order of convergence.
fn convergence_section(a: &ReproduceArgs, out: &std::path::Path) -> AppResult<String> {
    let mut rows = Vec::new();
    for surface in CONVERGENCE_SURFACE_SPACINGS {
        let name = format!("surface-{:.0}um", surface * 1e6);
        let mut overrides: Vec<String> = RECOMMENDED
            .overrides
            .iter()
            .map(|s| s.to_string())
            .collect();
        overrides.push(format!("discretization.surface_spacing={surface:e}"));
        overrides.push("solver.end_time=10e-6".to_string());
        overrides.push("output.profile_times=[]".to_string());
        overrides.extend(a.set.iter().cloned());
        let case = embedded_case("paper-240rpm", &overrides)?;
        let dir = out.join(&name);
        println!("running {name} (convergence, 240 rpm, 0-10 us) ...");
        let r = run_one(a, &case, &dir, false)?;
        let material = case
            .gear_pair
            .as_ref()
            .and_then(|g| case.material(&g.material))
            .map(|m| m.elastic());
        let hertz = material.map(|m| {
            hertz_deviation(
                &r.history.column("contact_force_n").unwrap_or_default(),
                &r.history
                    .column("max_contact_pressure_pa")
                    .unwrap_or_default(),
                r.summary["gear_pair"]["reduced_radius_m"]
                    .as_f64()
                    .unwrap_or(f64::NAN),
                &m,
            )
            .0
        });
        let peak = |key: &str| r.summary[key].as_f64().unwrap_or(f64::NAN);
        rows.push((
            surface,
            r.summary["particles"].clone(),
            r.summary["steps"].clone(),
            peak("peak_contact_force_n"),
            peak("peak_contact_pressure_pa"),
            hertz,
            peak("peak_root_stress_pa"),
        ));
    }
    let mut s = String::from(
        "\n### Convergence with the surface spacing (240 rpm, 0-10 us, graded gear surfaces)\n\n| surface spacing \
         [um] | particles | steps | peak contact force [N/m] | peak contact pressure [MPa] | largest deviation from \
         Hertz (rows above half the peak force) | peak root stress [MPa] |\n|---|---|---|---|---|---|---|\n",
    );
    for (surface, n, steps, force, pressure, hertz, root) in &rows {
        let _ = writeln!(
            s,
            "| {:.0} | {n} | {steps} | {force:.0} | {:.1} | {} | {:.2} |",
            surface * 1e6,
            pressure * 1e-6,
            percent(*hertz),
            root * 1e-6
        );
    }
    // The observed order log2(e1 / e2) of the changes e1, e2 between successive spacings; none unless they
    // shrink without changing sign.
    let order = |f: &dyn Fn(usize) -> f64| -> String {
        let (e1, e2) = (f(1) - f(0), f(2) - f(1));
        if e1 * e2 > 0.0 && e2.abs() < e1.abs() {
            format!("{:.2}", (e1 / e2).log2())
        } else {
            format!(
                "none (changes of {:+.2}% and {:+.2}%)",
                100.0 * e1 / f(0),
                100.0 * e2 / f(1)
            )
        }
    };
    let _ = writeln!(
        s,
        "\nObserved order of convergence (spacings halved): peak contact force {}, peak root stress {}.",
        order(&|k| rows[k].3),
        order(&|k| rows[k].6)
    );
    s.push_str(
        "\nWith graded surfaces the contact is resolved, and it stiffens with the load as a 2D Hertz contact does \
         (the approach grows as F ln(1/b), the half-width b as sqrt(F)): the contact force and the root stress \
         rise faster than the speed, and their rows are not expected to scale with it as they do on the uniform \
         lattice (docs/validation.md, \"Graded gear surfaces\").\n",
    );
    Ok(s)
}

/// One scheme's section of report.md: title, where its files are, the table.
fn report_section(
    scheme: &SchemeRuns,
    runs: &[(String, &RunResult)],
    figures: &std::path::Path,
    root: &std::path::Path,
    field_scale: FieldScale,
) -> String {
    let mut s = format!("## {}\n\n", scheme.title);
    if !scheme.overrides.is_empty() {
        let _ = writeln!(s, "Case keys set: `{}`.\n", scheme.overrides.join("`, `"));
    }
    s.push_str(&report_text(runs));
    let f = relative_to(root, figures);
    let _ = writeln!(s, "\nFigures: `{f}/max_stress_vs_time.png` (Fig. 7), `{f}/von_mises_waves.png` (Fig. 8), `{f}/fields_10us.png` (Fig. 9), `{f}/profile_10us.png` (Fig. 10).");
    s.push_str(&face_load_text(runs, &f));
    let fig9 = match field_scale {
        FieldScale::Shared => "Fig. 9's three speeds share one per quantity",
        FieldScale::PerPanel => "each panel of Fig. 9 has its own",
    };
    let _ = writeln!(
        s,
        "The field figures interpolate the stress with the SPH kernel, each particle at its own spacing, inside \
         each gear's exact outline. Their colour scales end at the {} percentile of the values by area, and a \
         triangle at the end of the colour bar gives each panel's peak above it; Fig. 8's panels share one scale, \
         {fig9}.\n",
        ordinal(SCALE_PERCENTILE)
    );
    s
}

/// In 3D, the load along the face width at each profile time: each speed's face load factor (ISO 6336-1's
/// K_H-beta: the largest over the mean line load) and the contact's force-weighted axial position, and the
/// figure. Empty in 2D.
fn face_load_text(runs: &[(String, &RunResult)], figures: &str) -> String {
    let Some((_, first)) = runs.first() else {
        return String::new();
    };
    let mut s = String::new();
    for (k, p) in first.profiles.iter().enumerate() {
        if p.face_load.is_none() {
            continue;
        }
        let t = crate::output::format_us(p.time);
        let _ = writeln!(
            s,
            "\nLoad along the face width at {t} us (`{figures}/face_load_{t}us.png`):\n\n| speed | face load factor | \
             contact centroid z [mm] | line load at mid face [N/mm] |\n|---|---|---|---|"
        );
        for (label, r) in runs {
            let Some(f) = r.profiles.get(k).and_then(|p| p.face_load.as_ref()) else {
                continue;
            };
            let mid = f.line_load_at(0.0);
            let _ = writeln!(
                s,
                "| {label} | {:.3} | {:.3} | {:.1} |",
                f.factor(),
                f.centroid_z() * 1e3,
                mid * 1e-3
            );
        }
        s.push('\n');
    }
    s
}

/// The gear pair's data, from the first run's summary.
fn gear_pair_line(runs: &[(String, &RunResult)]) -> String {
    let mut s = String::new();
    if let Some(g) = runs.first().map(|r| &r.1.summary["gear_pair"]) {
        let _ = writeln!(
            s,
            "Gear pair: centre distance {:.3} mm, working pressure angle {:.3} deg, contact ratio {:.4}, working pitch radii {:.3} / {:.3} mm.\n",
            g["center_distance_m"].as_f64().unwrap_or(f64::NAN) * 1e3,
            g["working_pressure_angle_deg"].as_f64().unwrap_or(f64::NAN),
            g["contact_ratio"].as_f64().unwrap_or(f64::NAN),
            g["driver_working_pitch_radius_m"].as_f64().unwrap_or(f64::NAN) * 1e3,
            g["driven_working_pitch_radius_m"].as_f64().unwrap_or(f64::NAN) * 1e3
        );
    }
    s
}

fn report_text(runs: &[(String, &RunResult)]) -> String {
    let mut s = String::new();
    // 2D forces are per metre of face width, 3D ones totals.
    let three_d = runs
        .first()
        .is_some_and(|r| r.1.summary["dimension"].as_u64() == Some(3));
    let force_unit = if three_d { "N" } else { "N/m" };
    let _ = writeln!(s, "| speed | particles | steps | peak von Mises [MPa] | at [us] | peak contact force [{force_unit}] | profile max [MPa] | at radius [mm] | distance from pitch circle [mm] |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    let base = runs.first().map(|r| {
        r.1.summary["peak_von_mises_pa"]
            .as_f64()
            .unwrap_or(f64::NAN)
    });
    for (label, r) in runs {
        let sm = &r.summary;
        let force = r
            .history
            .column("contact_force_n")
            .unwrap_or_default()
            .into_iter()
            .fold(0.0, f64::max);
        let prof = &sm["profiles"][0];
        let pr = prof["max_radius_m"].as_f64().unwrap_or(f64::NAN);
        let pitch = r.driven_pitch_radius.unwrap_or(f64::NAN);
        let _ = writeln!(
            s,
            "| {label} | {} | {} | {:.3} | {:.3} | {:.4e} | {:.3} | {:.3} | {:.3} |",
            sm["particles"],
            sm["steps"],
            sm["peak_von_mises_pa"].as_f64().unwrap_or(f64::NAN) * 1e-6,
            sm["peak_time_s"].as_f64().unwrap_or(f64::NAN) * 1e6,
            force,
            prof["max_von_mises_pa"].as_f64().unwrap_or(f64::NAN) * 1e-6,
            pr * 1e3,
            (pr - pitch) * 1e3
        );
    }
    let _ = writeln!(
        s,
        "\n| speed | peak contact pressure [MPa] | peak root stress, driven [MPa] | peak root stress, driver [MPa] |"
    );
    let _ = writeln!(s, "|---|---|---|---|");
    for (label, r) in runs {
        let sm = &r.summary;
        let _ = writeln!(
            s,
            "| {label} | {:.3} | {:.3} | {:.3} |",
            sm["peak_contact_pressure_pa"].as_f64().unwrap_or(f64::NAN) * 1e-6,
            sm["peak_root_stress_by_gear_pa"]["driven"]
                .as_f64()
                .unwrap_or(f64::NAN)
                * 1e-6,
            sm["peak_root_stress_by_gear_pa"]["driver"]
                .as_f64()
                .unwrap_or(f64::NAN)
                * 1e-6,
        );
    }
    if let Some((_, first)) = runs.first() {
        let _ = writeln!(
            s,
            "\nLinearity row by row over 0-{:.0} us, against the first speed times the speed ratio: the largest \
             deviation of `contact_force_n` (rows above 2% of its peak) and of `driven.root_stress_pa` (rows above \
             5%):",
            LINEARITY_WINDOW_S * 1e6
        );
        let base_rpm = speed_of(first);
        for (label, r) in runs.iter().skip(1) {
            let factor = speed_of(r) / base_rpm;
            let _ = writeln!(
                s,
                "- {label}: contact force {}, driven root stress {}",
                percent(row_deviation(first, r, "contact_force_n", factor, 0.02)),
                percent(row_deviation(
                    first,
                    r,
                    "driven.root_stress_pa",
                    factor,
                    0.05
                ))
            );
        }
    }
    if let Some(b) = base {
        let _ = writeln!(
            s,
            "\nLinearity of the peak von Mises stress in the impact speed (ideal: 1, 2, 4; the contact stress itself \
             is Hertzian and grows as the square root of the force where the contact is resolved):"
        );
        for (label, r) in runs {
            let _ = writeln!(
                s,
                "- {label}: {:.3}",
                r.summary["peak_von_mises_pa"].as_f64().unwrap_or(f64::NAN) / b
            );
        }
    }
    s
}
