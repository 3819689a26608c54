//! `gearsph reproduce`: the paper's study at 60, 120 and 240 rpm, its figures overlaid, and `report.md`.

use super::run_cmd::{command_line, embedded_case, print_result_line, set_threads};
use crate::report::study_figures;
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
    /// Half the default particle spacing (about four times the cost in 2D).
    #[arg(long)]
    pub fine: bool,
    /// The 3D variant (one tooth pair extruded over the face width); much more costly.
    #[arg(long = "3d")]
    pub three_d: bool,
    /// Override a key of every run's case (dotted path = TOML value); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Overwrite existing outputs.
    #[arg(long)]
    pub force: bool,
}

/// The three speeds of the paper.
pub const SPEEDS_RPM: [f64; 3] = [60.0, 120.0, 240.0];

/// Runs the study.
pub fn reproduce_command(a: &ReproduceArgs) -> AppResult<()> {
    set_threads(a.threads)?;
    let mut runs: Vec<(String, RunResult)> = Vec::new();
    for rpm in SPEEDS_RPM {
        let name = format!("paper-{rpm:.0}rpm");
        let mut overrides = Vec::new();
        if a.three_d {
            overrides.push("domain.dimension=3".to_string());
            overrides.push("discretization.spacing=0.4e-3".to_string());
        } else if a.fine {
            overrides.push("discretization.spacing=0.1e-3".to_string());
        }
        overrides.extend(a.set.iter().cloned());
        let case = embedded_case(&name, &overrides)?;
        let dir = a.out.join(&name);
        println!("running {name} ...");
        let opts = RunOptions {
            out_dir: dir.clone(),
            force: a.force,
            progress: true,
            figures: true,
            command_line: command_line(),
        };
        let r = run_case(&case, &opts)?;
        print_result_line(&dir, &r.summary);
        runs.push((format!("{rpm:.0} rpm"), r));
    }
    study_figures(&runs, &a.out.join("figures"))?;
    let report = report_text(&runs);
    crate::output::write_atomic(&a.out.join("report.md"), report.as_bytes())?;
    println!("{}", report);
    println!("figures in {}", a.out.join("figures").display());
    Ok(())
}

fn report_text(runs: &[(String, RunResult)]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# gearsph: Imin & Geni (2014) gear meshing impact study\n"
    );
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
    let _ = writeln!(s, "| speed | particles | steps | peak von Mises [MPa] | at [us] | peak contact force [N/m] | profile max [MPa] | at radius [mm] | distance from pitch circle [mm] |");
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
    if let Some(b) = base {
        let _ = writeln!(
            s,
            "\nLinearity of the peak von Mises stress in the impact speed (ideal: 1, 2, 4):"
        );
        for (label, r) in runs {
            let _ = writeln!(
                s,
                "- {label}: {:.3}",
                r.summary["peak_von_mises_pa"].as_f64().unwrap_or(f64::NAN) / b
            );
        }
    }
    let _ = writeln!(s, "\nFigures: `figures/max_stress_vs_time.png` (Fig. 7), `figures/von_mises_waves.png` (Fig. 8), `figures/fields_10us.png` (Fig. 9), `figures/profile_10us.png` (Fig. 10).");
    s
}
