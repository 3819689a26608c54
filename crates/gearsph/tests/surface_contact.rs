//! The recommended scheme (total-Lagrangian, surface contact, surface-fitted gear particles) on the gear impact,
//! at reduced resolution: the contact force and the root stress linear in the speed in every history row, for the
//! paper's pair and for another one; contact onset when the exact surfaces meet; no interpenetration.

mod common;

use common::temp_dir;

use gearsph::case::Case;
use gearsph::run::{run_case, RunOptions, RunResult};
use sph::total_lagrangian::TotalLagrangianSolver;
use sph::CubicSpline;

/// Runs the default case (the recommended scheme) with `overrides` for 10 us, without profiles or snapshots.
fn run(name: &str, overrides: &[String]) -> RunResult {
    let mut o = vec![
        "solver.scheme=\"recommended\"".to_string(),
        "solver.end_time=10e-6".to_string(),
        "output.profile_times=[]".to_string(),
        "output.snapshot_interval=1.0".to_string(),
    ];
    o.extend(overrides.iter().cloned());
    let case = Case::from_toml("", name, &o).unwrap();
    let dir = temp_dir("surface", name);
    let r = run_case(&case, &RunOptions::new(&dir)).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    r
}

/// The largest relative deviation of `column` of `scaled` from `factor` times `base`, over the rows where `base`
/// exceeds `threshold` of its maximum, and how many rows that is.
fn row_deviation(
    base: &RunResult,
    scaled: &RunResult,
    column: &str,
    factor: f64,
    threshold: f64,
) -> (f64, usize) {
    let a = base.history.column(column).unwrap();
    let b = scaled.history.column(column).unwrap();
    assert_eq!(
        a.len(),
        b.len(),
        "{column}: the runs have different history rows"
    );
    let max = a.iter().cloned().fold(0.0, f64::max);
    assert!(max > 0.0, "{column} is zero throughout");
    a.iter()
        .zip(&b)
        .filter(|(x, _)| **x > threshold * max)
        .fold((0.0, 0), |(worst, n), (x, y)| {
            (f64::max(worst, (y / (factor * x) - 1.0).abs()), n + 1)
        })
}

/// Every history row of `contact_force_n` (above 2% of its maximum) and of `driven.root_stress_pa` (above 5%)
/// at the scaled speeds is the same multiple of the base run's row within 2%.
fn assert_linear(label: &str, base: &RunResult, scaled: &[(f64, RunResult)]) {
    for (factor, r) in scaled {
        let (force, n_force) = row_deviation(base, r, "contact_force_n", *factor, 0.02);
        let (root, n_root) = row_deviation(base, r, "driven.root_stress_pa", *factor, 0.05);
        println!(
            "{label}, {factor}x the speed: contact force within {:.3}% over {n_force} rows, driven root stress \
             within {:.3}% over {n_root} rows",
            100.0 * force,
            100.0 * root
        );
        assert!(n_force > 100 && n_root > 100, "{n_force} {n_root}");
        assert!(force < 0.02, "{label} {factor}x: contact force {force}");
        assert!(root < 0.02, "{label} {factor}x: root stress {root}");
    }
}

/// The particles of the two gears never come closer than half a spacing, and they do meet.
fn assert_no_interpenetration(r: &RunResult, dx: f64) {
    let closest = r
        .history
        .column("min_body_distance_m")
        .unwrap()
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    println!("closest particles of the two gears: {:.3} dx", closest / dx);
    assert!(closest > 0.5 * dx && closest < 1.5 * dx, "{closest}");
}

#[test]
fn contact_force_and_root_stress_are_linear_in_speed_row_by_row() {
    let dx = 0.4e-3;
    let at = |rpm: f64| {
        run(
            &format!("paper-{rpm}"),
            &[
                format!("discretization.spacing={dx}"),
                format!("gear_pair.driver.speed_rpm={rpm}"),
            ],
        )
    };
    let base = at(60.0);
    assert_no_interpenetration(&base, dx);
    let scaled = [(2.0, at(120.0)), (4.0, at(240.0))];
    assert_no_interpenetration(&scaled[1].1, dx);
    assert_linear("paper pair", &base, &scaled);
}

/// Module 3 mm, z = 19 / 31, profile shifts +0.25 / -0.1, pressure angle 22.5 deg, first contact at a roll angle
/// of 22 deg (off the pitch point), at 100 and 300 rpm.
#[test]
fn another_pair_is_linear_in_speed_row_by_row() {
    let at = |rpm: f64| {
        run(
            &format!("other-{rpm}"),
            &[
                "discretization.spacing=0.3e-3".to_string(),
                "gear_pair.module=3e-3".to_string(),
                "gear_pair.pressure_angle_deg=22.5".to_string(),
                "gear_pair.contact=22.0".to_string(),
                "gear_pair.driver={ teeth = 19, profile_shift = 0.25 }".to_string(),
                "gear_pair.driven={ teeth = 31, profile_shift = -0.1 }".to_string(),
                format!("gear_pair.driver.speed_rpm={rpm}"),
            ],
        )
    };
    let base = at(100.0);
    assert_linear("m = 3 mm, z = 19 / 31", &base, &[(3.0, at(300.0))]);
}

/// With a gap g along the line of action the driver's surface reaches the driven's after g / (omega r_b1): the
/// first nonzero contact force comes then, within 0.1 us (240 rpm, g = 5 um: 5.04 us).
#[test]
fn contact_begins_when_the_exact_surfaces_meet() {
    let gap = 5e-6;
    let rpm: f64 = 240.0;
    let t_close = common::paper_gap_closing_time(gap, rpm);
    let case = Case::from_toml(
        "",
        "gap",
        &[
            "solver.scheme=\"recommended\"".to_string(),
            "discretization.spacing=0.4e-3".to_string(),
            format!("gear_pair.driver.speed_rpm={rpm}"),
            format!("gear_pair.initial_gap={gap}"),
        ],
    )
    .unwrap();
    let model = gearsph::model::build::<2>(&case).unwrap();
    let mut s = TotalLagrangianSolver::<CubicSpline, 2>::new(
        model.settings.clone(),
        model.bodies.clone(),
        model.total_lagrangian.unwrap(),
    )
    .unwrap();
    let mut onset = None;
    while s.time() < 2.0 * t_close {
        if s.contact_forces()[1].norm() > 0.0 {
            onset = Some(s.time());
            break;
        }
        s.step().unwrap();
    }
    let onset = onset.expect("the gears never touched");
    println!(
        "contact onset at {:.4} us, the surfaces meet at {:.4} us: {:+.4} us",
        onset * 1e6,
        t_close * 1e6,
        (onset - t_close) * 1e6
    );
    assert!((onset - t_close).abs() < 0.1e-6, "{onset} vs {t_close}");
}

/// The maximum of the stress along the driven flank at 10 us (summary.json `profiles`) lies at the first contact
/// point, wherever that is put: at the pitch point and at roll angles of 12 and 28 deg (contact radii 86.3 and
/// 82.4 mm on the driven gear), within 0.25 module (240 rpm, dx = 0.2 mm; at 0.4 mm the contact stress is too
/// smeared and the root's bending stress dominates the flank line: -0.95 module at the pitch point).
#[test]
fn flank_maximum_follows_the_contact_point() {
    let module = 4e-3;
    for contact in ["\"pitch\"", "12.0", "28.0"] {
        let o: Vec<String> = vec![
            "solver.scheme=\"recommended\"".to_string(),
            "discretization.spacing=0.2e-3".to_string(),
            "gear_pair.driver.speed_rpm=240".to_string(),
            format!("gear_pair.contact={contact}"),
            "solver.end_time=10e-6".to_string(),
            "output.profile_times=[10e-6]".to_string(),
            "output.snapshot_interval=1.0".to_string(),
        ];
        let case = Case::from_toml("", "follow", &o).unwrap();
        let dir = temp_dir("surface", &format!("follow-{}", contact.trim_matches('"')));
        let r = run_case(&case, &RunOptions::new(&dir)).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        let at = r.summary["gear_pair"]["contact_radius_driven_m"]
            .as_f64()
            .unwrap();
        let max = r.summary["profiles"][0]["max_radius_m"].as_f64().unwrap();
        println!(
            "contact {contact}: first contact at r = {:.3} mm on the driven gear, flank maximum at {:.3} mm ({:+.3} \
             module)",
            at * 1e3,
            max * 1e3,
            (max - at) / module
        );
        assert!((max - at).abs() < 0.25 * module, "{contact}: {max} vs {at}");
    }
}
