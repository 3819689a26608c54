//! The gear pair in 3D at its exact surfaces (the recommended scheme: total-Lagrangian SPH, the surface contact on
//! the triangulated gear surfaces): contact onset, linearity in speed, and the face-width keys' bad input.

mod common;

use common::{run_lib, temp_dir};
use gearsph::case::Case;
use gearsph::run::{run_case, RunOptions, RunResult};

/// The paper's pair in 3D at 0.4 mm over a 1.6 mm face (4 layers), with `overrides`.
fn run(name: &str, overrides: &[&str]) -> RunResult {
    let mut o: Vec<String> = [
        "domain.dimension=3",
        "discretization.spacing=0.4e-3",
        "gear_pair.face_width=1.6e-3",
        "output.profile_times=[]",
        "output.snapshot_interval=1.0",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    o.extend(overrides.iter().map(|s| s.to_string()));
    let case = Case::from_toml("", name, &o).unwrap();
    let dir = temp_dir("gears3d", name);
    let r = run_case(&case, &RunOptions::new(&dir)).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    r
}

fn column(r: &RunResult, name: &str) -> Vec<f64> {
    r.history.column(name).unwrap()
}

/// With `initial_gap = 2 um` at 240 rpm the flanks first touch when the driver has closed the gap along the line
/// of action, g / (omega r_b1) = 2.02 us: the first history row with a contact force lies within 0.1 us of it.
#[test]
fn contact_in_3d_begins_when_the_gap_closes() {
    let gap = 2e-6;
    let t_close = common::paper_gap_closing_time(gap, 240.0);
    let r = run(
        "onset",
        &[
            "gear_pair.driver.speed_rpm=240",
            &format!("gear_pair.initial_gap={gap}"),
            &format!("solver.end_time={}", t_close + 0.4e-6),
            "output.history_interval=10e-9",
        ],
    );
    let (t, f) = (column(&r, "time_s"), column(&r, "contact_force_n"));
    let first = t
        .iter()
        .zip(&f)
        .find(|(_, &f)| f > 0.0)
        .map(|(&t, _)| t)
        .expect("the flanks never touched");
    println!(
        "3D contact onset at {:.4} us, gap closing time {:.4} us ({:+.4} us)",
        first * 1e6,
        t_close * 1e6,
        (first - t_close) * 1e6
    );
    assert!((first - t_close).abs() < 0.1e-6, "{first} vs {t_close}");
}

/// Linear elasticity with a contact that is exact at the surfaces: at 60 rpm every history row of the contact
/// force and of the driven gear's root stress is a quarter of the 240 rpm run's, within 2% (rows above 2% and 5% of
/// their peaks), over 0-5 us.
#[test]
fn the_3d_response_scales_with_the_speed_row_by_row() {
    let common = ["solver.end_time=5e-6"];
    let fast = run("240rpm", &[common[0], "gear_pair.driver.speed_rpm=240"]);
    let slow = run("60rpm", &[common[0], "gear_pair.driver.speed_rpm=60"]);
    for (name, floor) in [("contact_force_n", 0.02), ("driven.root_stress_pa", 0.05)] {
        let (a, b) = (column(&fast, name), column(&slow, name));
        assert_eq!(a.len(), b.len());
        let peak = a.iter().cloned().fold(0.0, f64::max);
        let (mut worst, mut rows) = (0.0f64, 0);
        for (x, y) in a.iter().zip(&b) {
            if *x > floor * peak {
                rows += 1;
                worst = worst.max((4.0 * y / x - 1.0).abs());
            }
        }
        println!(
            "{name}: 60 rpm x 4 against 240 rpm over {rows} rows: largest deviation {:.3}%",
            100.0 * worst
        );
        assert!(rows > 10 && worst < 0.02, "{name}: {worst}");
    }
}

/// Plane strain in 3D (`faces = "plane_strain"`: every particle held along z, the end planes joined) against the
/// 2D run at the same spacing, layers and scheme, 240 rpm, 0-10 us: the contact force per metre of face width
/// within 3% of the 2D row (rows above 20% of its peak), the driven gear's root stress peak within 5%, and the load
/// uniform along the face (face load factor at 10 us at most 1.01). A 1.6 mm slice (4 layers) gives the 10 mm
/// face's numbers: the joined slice is a gear that goes on along its axis.
#[test]
fn plane_strain_in_3d_is_the_2d_run_row_by_row() {
    let common = [
        "gear_pair.driver.speed_rpm=240",
        "solver.end_time=10e-6",
        "output.profile_times=[10e-6]",
    ];
    let mut o: Vec<&str> = common.to_vec();
    o.push("gear_pair.faces=\"plane_strain\"");
    let solid = run("plane-strain-3d", &o);
    let plane_sets: Vec<String> = common
        .iter()
        .chain(&[
            "discretization.spacing=0.4e-3",
            "output.snapshot_interval=1.0",
        ])
        .map(|s| s.to_string())
        .collect();
    let case = Case::from_toml("", "plane-strain-2d", &plane_sets).unwrap();
    let dir = temp_dir("gears3d", "plane-strain-2d");
    let plane = run_case(&case, &RunOptions::new(&dir)).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let face = 1.6e-3;
    let (f3, f2) = (
        column(&solid, "contact_force_n"),
        column(&plane, "contact_force_n"),
    );
    let (t3, t2) = (column(&solid, "time_s"), column(&plane, "time_s"));
    assert_eq!(f3.len(), f2.len());
    let peak = f2.iter().cloned().fold(0.0, f64::max);
    let (mut worst, mut at, mut rows) = (0.0f64, 0.0, 0);
    for k in 0..f2.len() {
        assert!(
            (t3[k] - t2[k]).abs() < 50e-9,
            "row {k}: {} vs {}",
            t3[k],
            t2[k]
        );
        if f2[k] > 0.2 * peak {
            rows += 1;
            let d = f3[k] / face / f2[k] - 1.0;
            if d.abs() > worst.abs() {
                (worst, at) = (d, t2[k]);
            }
        }
    }
    let root = |r: &RunResult| {
        column(r, "driven.root_stress_pa")
            .into_iter()
            .fold(0.0, f64::max)
    };
    let (root3, root2) = (root(&solid), root(&plane));
    let factor = profile_number(&solid, "face_load_factor");
    println!(
        "plane strain in 3D against 2D: contact force per metre over {rows} rows, largest deviation {:+.2}% at \
         {:.2} us; driven root stress peak {:.2} against {:.2} MPa ({:+.2}%); face load factor {factor:.4}",
        100.0 * worst,
        at * 1e6,
        root3 * 1e-6,
        root2 * 1e-6,
        100.0 * (root3 / root2 - 1.0)
    );
    assert!(rows > 100 && worst.abs() < 0.03, "{worst} at {at}");
    assert!((root3 / root2 - 1.0).abs() < 0.05, "{root3} vs {root2}");
    assert!(factor <= 1.01, "{factor}");
}

/// The face width's own keys: malformed values and 3D-only keys in a 2D case exit with code 2, naming the key,
/// and nothing is written.
#[test]
fn face_width_keys_in_bad_form_are_refused_naming_the_key() {
    let out = temp_dir("gears3d", "refused");
    let three_d = "domain.dimension=3";
    for (sets, key) in [
        (
            vec![three_d, "gear_pair.misalignment=-1e-6"],
            "gear_pair.misalignment",
        ),
        (
            vec![three_d, "gear_pair.misalignment=inf"],
            "gear_pair.misalignment",
        ),
        (
            vec![three_d, "gear_pair.driver.crowning=-2e-6"],
            "gear_pair.driver.crowning",
        ),
        (
            vec![three_d, "gear_pair.driven.crowning=nan"],
            "gear_pair.driven.crowning",
        ),
        (
            vec![three_d, "gear_pair.faces=\"clamped\""],
            "gear_pair.faces",
        ),
        (
            vec![
                three_d,
                "solver.contact=\"penalty\"",
                "gear_pair.driven.crowning=5e-6",
            ],
            "gear_pair.driven.crowning",
        ),
        (
            vec![
                three_d,
                "gear_pair.faces=\"plane_strain\"",
                "gear_pair.misalignment=20e-6",
            ],
            "gear_pair.misalignment",
        ),
        (
            vec![
                three_d,
                "gear_pair.faces=\"plane_strain\"",
                "gear_pair.driven.crowning=5e-6",
            ],
            "gear_pair.driven.crowning",
        ),
        (vec!["gear_pair.faces=\"plane_strain\""], "gear_pair.faces"),
        (vec!["gear_pair.misalignment=0"], "gear_pair.misalignment"),
        (
            vec!["gear_pair.driver.crowning=1e-6"],
            "gear_pair.driver.crowning",
        ),
    ] {
        let case = Case::from_toml(
            "",
            "refused",
            &sets.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
        );
        let message = case.expect_err(&format!("{sets:?} accepted")).to_string();
        assert!(message.contains(key), "{sets:?}: {message}");
        let mut args = vec!["run", "--out", out.to_str().unwrap()];
        for s in &sets {
            args.extend(["--set", s]);
        }
        assert_eq!(run_lib(&args), 2, "{sets:?}");
    }
    assert!(!out.exists(), "nothing is written for bad input");
    // Accepted in 3D.
    let ok = [
        three_d,
        "gear_pair.misalignment=20e-6",
        "gear_pair.driver.crowning=5e-6",
    ];
    assert!(Case::from_toml("", "ok", &ok.map(String::from)).is_ok());
    let plane_strain = [three_d, "gear_pair.faces=\"plane_strain\""];
    assert!(Case::from_toml("", "ok", &plane_strain.map(String::from)).is_ok());
}

/// The face-width study at reduced size: a 4 mm face (10 layers) at 240 rpm over 0-3 us, the profile (and face
/// load) at 3 us.
fn face_run(name: &str, overrides: &[&str]) -> RunResult {
    let mut o = vec![
        "gear_pair.driver.speed_rpm=240",
        "gear_pair.face_width=4e-3",
        "solver.end_time=3e-6",
        "output.profile_times=[3e-6]",
        "output.history_interval=50e-9",
    ];
    o.extend(overrides);
    run(name, &o)
}

fn profile_number(r: &RunResult, key: &str) -> f64 {
    r.summary["profiles"][0][key].as_f64().unwrap()
}

/// Misalignment F_beta = 8 um over the 4 mm face (the tilt of 20 um over the paper's 10 mm) with no initial gap:
/// the contact begins at the end face of smallest z (its force-weighted axial position within 2 dx of that face
/// over the first microsecond of contact) and the load piles up there (face load factor above 1.5 at 3 us).
/// Aligned, with free faces, the load is nearly uniform (factor at most 1.15); with the same crowning on the
/// driver's flank the contact stays at mid face (within 1 dx).
#[test]
fn misalignment_loads_one_end_of_the_face_and_crowning_centres_the_contact() {
    let dx = 0.4e-3;
    let half = 2e-3;
    let tilted = face_run("misaligned", &["gear_pair.misalignment=8e-6"]);
    let (t, z, f) = (
        column(&tilted, "time_s"),
        column(&tilted, "contact_centroid_z_m"),
        column(&tilted, "contact_force_n"),
    );
    let start = t
        .iter()
        .zip(&f)
        .find(|(_, &f)| f > 0.0)
        .map(|(&t, _)| t)
        .expect("no contact");
    let early: Vec<f64> = t
        .iter()
        .zip(&z)
        .filter(|(&t, _)| t >= start && t <= start + 1e-6)
        .map(|(_, &z)| z)
        .collect();
    let farthest = early.iter().map(|z| z + half).fold(0.0, f64::max);
    let factor = profile_number(&tilted, "face_load_factor");
    println!(
        "misaligned: contact from {:.3} us, centroid within {:.3} dx of the end face over its first us; face load \
         factor {factor:.3} at 3 us",
        start * 1e6,
        farthest / dx
    );
    assert!(!early.is_empty() && farthest < 2.0 * dx, "{farthest}");
    assert!(factor > 1.5, "{factor}");

    let aligned = face_run("aligned", &[]);
    let factor = profile_number(&aligned, "face_load_factor");
    let centre = profile_number(&aligned, "face_load_centroid_z_m");
    println!(
        "aligned: face load factor {factor:.4}, centroid {:.4} dx",
        centre / dx
    );
    assert!(factor <= 1.15, "{factor}");

    let crowned = face_run("crowned", &["gear_pair.driver.crowning=5e-6"]);
    let z = column(&crowned, "contact_centroid_z_m");
    let worst = z
        .iter()
        .filter(|z| z.is_finite())
        .map(|z| z.abs())
        .fold(0.0, f64::max);
    let factor = profile_number(&crowned, "face_load_factor");
    println!(
        "crowned: centroid within {:.4} dx of mid face over the run; face load factor {factor:.3}",
        worst / dx
    );
    assert!(worst < dx, "{worst}");
    assert!(factor > 1.15, "{factor}");
}
