//! End-to-end runs through the command line: outputs and their columns, bad input, the gear case.

mod common;

use common::{run_lib, temp_dir};

#[test]
fn block_impact_writes_every_output_with_the_contract_columns() {
    let out = temp_dir("run", "blocks");
    let code = run_lib(&[
        "run",
        "block-impact",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "solver.end_time=0.5e-6",
        "--set",
        "discretization.spacing=0.5e-3",
        "--set",
        "output.profile_times=[]",
        "--no-figures",
    ]);
    assert_eq!(code, 0);
    for f in [
        "case.toml",
        "history.csv",
        "probes.csv",
        "snapshots.pvd",
        "summary.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let header = history.lines().next().unwrap();
    for c in [
        "time_s",
        "max_von_mises_pa",
        "max_sigma_xx_pa",
        "min_sigma_xx_pa",
        "kinetic_energy_j",
        "strain_energy_j",
        "contact_force_n",
    ] {
        assert!(
            header.split(',').any(|h| h == c),
            "history.csv lacks {c}: {header}"
        );
    }
    assert!(history.lines().count() > 5);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for k in [
        "particles",
        "steps",
        "wall_time_s",
        "particle_steps_per_second",
        "peak_von_mises_pa",
        "peak_time_s",
        "peak_position_m",
    ] {
        assert!(summary.get(k).is_some(), "summary.json lacks {k}");
    }
    // The blocks meet at 1 m/s: the peak stress is of the order of rho c v / 2 = 23 MPa.
    let peak = summary["peak_von_mises_pa"].as_f64().unwrap();
    assert!(peak > 5e6 && peak < 1e8, "{peak}");
    // The resolved case parses back.
    let resolved = std::fs::read_to_string(out.join("case.toml")).unwrap();
    assert!(gearsph::case::Case::from_toml(&resolved, "case.toml", &[]).is_ok());
    // An existing output directory is not overwritten without --force.
    assert_eq!(
        run_lib(&[
            "run",
            "block-impact",
            "--out",
            out.to_str().unwrap(),
            "--set",
            "solver.end_time=1e-7"
        ]),
        2
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn gear_case_writes_the_tooth_profile_and_gear_data() {
    let out = temp_dir("run", "gears");
    let code = run_lib(&[
        "run",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "solver.end_time=0.3e-6",
        "--set",
        "discretization.spacing=0.4e-3",
        "--set",
        "output.profile_times=[0.2e-6]",
    ]);
    assert_eq!(code, 0);
    let profile = std::fs::read_to_string(out.join("profile_0.2us.csv")).unwrap();
    assert!(profile.starts_with(
        "radius_m,arc_length_m,von_mises_pa,sigma_xx_pa,sigma_normal_pa,sigma_tangential_pa"
    ));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let g = &summary["gear_pair"];
    assert!((g["center_distance_m"].as_f64().unwrap() - 0.126).abs() < 1e-9);
    assert!((g["driven_working_pitch_radius_m"].as_f64().unwrap() - 0.084).abs() < 1e-9);
    assert_eq!(summary["profiles"].as_array().unwrap().len(), 1);
    assert!(out.join("figures/max_stress.png").is_file());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_input_exits_with_code_2() {
    let out = temp_dir("run", "bad");
    assert_eq!(
        run_lib(&["run", "no-such-case.toml", "--out", out.to_str().unwrap()]),
        2
    );
    assert_eq!(
        run_lib(&[
            "run",
            "--set",
            "solver.cfl=2",
            "--out",
            out.to_str().unwrap()
        ]),
        2
    );
    assert_eq!(
        run_lib(&[
            "run",
            "--set",
            "solver.formulation=\"total_lagrangian\"",
            "--set",
            "solver.contact=\"kernel_radius\"",
            "--out",
            out.to_str().unwrap()
        ]),
        2
    );
    for bad in [
        "solver.scheme=\"fast\"",
        "solver.friction=-0.1",
        "solver.friction=\"high\"",
        "solver.contact=\"glue\"",
    ] {
        assert_eq!(
            run_lib(&["run", "--set", bad, "--out", out.to_str().unwrap()]),
            2,
            "{bad}"
        );
    }
    assert_eq!(run_lib(&["check", "--set", "gear_pair.driver.teeth=3"]), 2);
    assert_eq!(run_lib(&["run", "--threads", "0"]), 2);
    assert!(!out.exists(), "nothing is written for bad input");
    assert_eq!(run_lib(&["check"]), 0);
    assert_eq!(
        run_lib(&["check", "--set", "gear_pair.surface_layers=9"]),
        2
    );
    assert_eq!(
        run_lib(&["check", "--set", "gear_pair.surface_layers=1.5"]),
        2
    );
    assert_eq!(
        run_lib(&["check", "--set", "gear_pair.surface_layers=3"]),
        0
    );
}

/// `reproduce --3d` (a 1.6 mm face, 0-3 us) with the recommended scheme writes the load along the face: the figure
/// and report.md's table, one row per speed. The impact is linear in the speed, so the face load factor is the same
/// at every speed (within 1e-3) and the line load at mid face scales with it (within 2%).
#[test]
fn reproduce_in_3d_reports_the_load_along_the_face() {
    let out = temp_dir("run", "reproduce-3d");
    let code = run_lib(&[
        "reproduce",
        "--3d",
        "--scheme",
        "recommended",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "gear_pair.face_width=1.6e-3",
        "--set",
        "solver.end_time=3e-6",
        "--set",
        "output.profile_times=[3e-6]",
    ]);
    assert_eq!(code, 0);
    assert!(out.join("recommended/figures/face_load_3us.png").is_file());
    assert!(out
        .join("recommended/paper-240rpm/face_load_3us.csv")
        .is_file());
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("`recommended/figures/face_load_3us.png`"),
        "{report}"
    );
    assert!(report.contains("peak contact force [N]"), "{report}");
    let table = &report[report
        .find("Load along the face width")
        .expect("no face-load table")..];
    let rows: Vec<Vec<f64>> = table
        .lines()
        .take_while(|l| !l.starts_with("The field figures"))
        .filter(|l| l.starts_with("| ") && l.contains(" rpm |"))
        .map(|l| {
            l.split('|')
                .skip(2)
                .take(3)
                .map(|c| c.trim().parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 3, "{report}");
    println!("face load rows (factor, centroid mm, mid-face N/mm): {rows:?}");
    for (k, ratio) in [(1, 2.0), (2, 4.0)] {
        assert!((rows[k][0] / rows[0][0] - 1.0).abs() < 1e-3, "{rows:?}");
        assert!(
            (rows[k][2] / (ratio * rows[0][2]) - 1.0).abs() < 0.02,
            "{rows:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// `reproduce` (coarse and short through `--set`) runs both schemes at the three speeds and writes each run's
/// outputs, each scheme's overlaid figures and one report with a section per scheme, and the impact on axes.
#[test]
fn reproduce_writes_both_schemes_and_one_report() {
    let out = temp_dir("run", "reproduce");
    let code = run_lib(&[
        "reproduce",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "discretization.spacing=0.4e-3",
        "--set",
        "solver.end_time=10e-6",
    ]);
    assert_eq!(code, 0);
    for scheme in ["", "recommended"] {
        let root = out.join(scheme);
        for rpm in [60, 120, 240] {
            let run = root.join(format!("paper-{rpm}rpm"));
            for f in ["history.csv", "summary.json", "profile_10us.csv"] {
                assert!(run.join(f).is_file(), "{}", run.join(f).display());
            }
        }
        for f in [
            "max_stress_vs_time.png",
            "von_mises_waves.png",
            "fields_10us.png",
            "profile_10us.png",
        ] {
            assert!(
                root.join("figures").join(f).is_file(),
                "{scheme}/figures/{f}"
            );
        }
    }
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("recommended/paper-60rpm/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["formulation"], "total_lagrangian");
    assert_eq!(summary["contact"], "surface");
    assert_eq!(summary["scheme"], "recommended");
    let paper: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("paper-60rpm/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(paper["scheme"], "paper");
    assert_eq!(paper["contact"], "kernel_radius");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## The paper's scheme"), "{report}");
    assert!(report.contains("## The recommended scheme"), "{report}");
    assert_eq!(report.matches("Linearity of the peak von Mises").count(), 2);
    // The impact on axes, with the recommended scheme: its section, its run and its figure.
    assert!(report.contains("## Gears on their axes"), "{report}");
    assert!(report.contains("| lumped model"), "{report}");
    let axes = out.join("gears-on-axes");
    assert!(axes.join("history.csv").is_file());
    assert!(axes.join("figures/contact_force_on_axes.png").is_file());
    // Every path in report.md is relative to the report and names a file beside it; none is absolute.
    assert!(!report.contains(out.to_str().unwrap()), "{report}");
    let absolute: Vec<&str> = report
        .split(|c: char| c.is_whitespace() || c == '`' || c == '(' || c == ')')
        .filter(|w| w.starts_with('/') && w.len() > 1)
        .collect();
    assert!(
        absolute.is_empty(),
        "absolute paths in report.md: {absolute:?}"
    );
    let files: Vec<&str> = report
        .split('`')
        .skip(1)
        .step_by(2)
        .filter(|t| t.ends_with(".png") || t.ends_with(".csv"))
        .collect();
    assert!(files.len() >= 9, "{files:?}");
    for f in files {
        assert!(std::path::Path::new(f).is_relative(), "{f}");
        assert!(
            out.join(f).is_file(),
            "report.md names `{f}`, which is not beside it"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}
