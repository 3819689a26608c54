//! The formulations and contacts selectable from case files, end to end: each combination runs the embedded
//! equal-block impact through the command line and transmits the analytical interface traction; a
//! total-Lagrangian run interrupted and resumed gives the uninterrupted run's outputs bit for bit.

mod common;

use common::{run_lib, temp_dir};

use gearsph::case::Case;
use gearsph::commands::resume::resume_dir;
use gearsph::run::{run_case_with, RunControl, RunOptions};
use gearsph::AppError;
use std::path::Path;

/// Height of the embedded block-impact case's blocks, m.
const BLOCK_HEIGHT: f64 = 0.01;

/// Relative impact speed of the embedded block-impact case, m/s.
const IMPACT_SPEED: f64 = 1.0;

/// The contact traction must be within this fraction of rho c_p v / 2.
const TRACTION_TOLERANCE: f64 = 0.10;

/// The traction is the mean over history rows in this window, s: after the first rows of contact onset,
/// before the release waves from the free lateral faces have lowered the mean over the height by more than a few
/// percent (measured at dx = 0.125 mm in docs/validation.md, "Formulations compared").
const TRACTION_WINDOW: (f64, f64) = (0.2e-6, 0.6e-6);

/// The combinations of `solver.formulation` and `solver.contact`.
const COMBINATIONS: [(&str, &str); 4] = [
    ("updated_lagrangian", "kernel_radius"),
    ("updated_lagrangian", "penalty"),
    ("total_lagrangian", "penalty"),
    ("total_lagrangian", "surface"),
];

/// Columns and rows of a CSV file of numbers.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let columns = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (columns, rows)
}

/// rho c_p v / 2 for the paper's steel in plane strain, Pa.
fn analytical_traction() -> f64 {
    let (rho, e, nu): (f64, f64, f64) = (7870.0, 206e9, 0.3);
    let p_wave_modulus = e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
    rho * (p_wave_modulus / rho).sqrt() * IMPACT_SPEED / 2.0
}

/// Mean contact force per height over [`TRACTION_WINDOW`] from history.csv, Pa.
fn contact_traction(dir: &Path) -> f64 {
    let (columns, rows) = read_csv(&dir.join("history.csv"));
    let t = columns.iter().position(|c| c == "time_s").unwrap();
    let f = columns.iter().position(|c| c == "contact_force_n").unwrap();
    let window: Vec<f64> = rows
        .iter()
        .filter(|r| r[t] >= TRACTION_WINDOW.0 && r[t] <= TRACTION_WINDOW.1)
        .map(|r| r[f])
        .collect();
    assert!(!window.is_empty());
    window.iter().sum::<f64>() / window.len() as f64 / BLOCK_HEIGHT
}

#[test]
fn every_combination_transmits_the_impact_traction() {
    let target = analytical_traction();
    let mut failures = Vec::new();
    for (formulation, contact) in COMBINATIONS {
        let out = temp_dir("formulations", &format!("{formulation}-{contact}"));
        let f = format!("solver.formulation=\"{formulation}\"");
        let c = format!("solver.contact=\"{contact}\"");
        let code = run_lib(&[
            "run",
            "block-impact",
            "--out",
            out.to_str().unwrap(),
            "--set",
            &f,
            "--set",
            &c,
            "--set",
            "discretization.spacing=0.25e-3",
            "--set",
            "solver.end_time=0.8e-6",
            "--set",
            "output.snapshot_interval=1e-6",
        ]);
        assert_eq!(code, 0, "{formulation} + {contact}");
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
        assert_eq!(summary["formulation"], formulation);
        assert_eq!(summary["contact"], contact);
        let traction = contact_traction(&out);
        let error = traction / target - 1.0;
        println!(
            "{formulation} + {contact}: contact traction {:.3} MPa, rho c v / 2 = {:.3} MPa, error {:+.2}%",
            traction / 1e6,
            target / 1e6,
            100.0 * error
        );
        if error.abs() > TRACTION_TOLERANCE {
            failures.push(format!("{formulation} + {contact}: {:+.2}%", 100.0 * error));
        }
        let _ = std::fs::remove_dir_all(&out);
    }
    assert!(failures.is_empty(), "{failures:?}");
}

#[test]
fn total_lagrangian_with_kernel_radius_contact_is_refused() {
    let text = gearsph::case::embedded::get("block-impact").unwrap().text;
    let err = Case::from_toml(
        text,
        "block-impact",
        &[
            "solver.formulation=\"total_lagrangian\"".to_string(),
            "solver.contact=\"kernel_radius\"".to_string(),
        ],
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("solver.contact") && err.contains("total_lagrangian"),
        "{err}"
    );
}

#[test]
fn interrupted_and_resumed_total_lagrangian_run_matches_bit_for_bit() {
    // The particle-pair penalty contact, and the surface contact with friction and sliding (its friction state
    // is part of the checkpoint).
    for (label, contact) in [
        ("penalty", vec!["solver.contact=\"penalty\""]),
        (
            "surface",
            vec![
                "solver.contact=\"surface\"",
                "solver.friction=0.3",
                "body[left].velocity=[0.5, 0.3]",
            ],
        ),
    ] {
        resumed_run_matches(label, &contact);
    }
}

fn resumed_run_matches(label: &str, contact: &[&str]) {
    let text = gearsph::case::embedded::get("block-impact").unwrap().text;
    let overrides: Vec<String> = [
        "solver.formulation=\"total_lagrangian\"",
        "discretization.spacing=0.5e-3",
        "solver.end_time=2e-6",
        "output.snapshot_interval=0.5e-6",
    ]
    .iter()
    .chain(contact)
    .map(|s| s.to_string())
    .collect();
    let case = Case::from_toml(text, "block-impact", &overrides).unwrap();
    let whole = temp_dir("formulations", &format!("tl-whole-{label}"));
    run_case_with(&case, &RunOptions::new(&whole), &RunControl::default()).unwrap();
    let parts = temp_dir("formulations", &format!("tl-parts-{label}"));
    let stopping = RunControl {
        stop_at_time: Some(0.9e-6),
        ..RunControl::default()
    };
    let err = run_case_with(&case, &RunOptions::new(&parts), &stopping).unwrap_err();
    assert!(matches!(err, AppError::Interrupted));
    assert!(parts.join("checkpoint.bin").is_file());
    let resumed = resume_dir(&RunOptions::new(&parts), &RunControl::default()).unwrap();
    assert_eq!(resumed.summary["status"], "completed");
    assert_eq!(resumed.summary["formulation"], "total_lagrangian");
    for f in [
        "history.csv",
        "probes.csv",
        "snapshots.pvd",
        "snapshots/snapshot_0002.vtu",
        "snapshots/snapshot_0004.vtu",
    ] {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(parts.join(f)).unwrap(),
            "{label}: {f}"
        );
    }
    for d in [whole, parts] {
        let _ = std::fs::remove_dir_all(d);
    }
}
