//! The gear meshing impact of the paper, end to end at a coarse resolution: contact onset, linearity in speed,
//! no interpenetration, the profile maximum near the pitch circle.

mod common;

use common::temp_dir;

use gearsph::case::Case;
use gearsph::run::{run_case, RunOptions, RunResult};
use sph::diagnostics::min_interbody_distance;
use sph::{CubicSpline, Simulation, UpdatedLagrangianSolver};

const COARSE: &str = "discretization.spacing=0.4e-3";

fn run(name: &str, overrides: &[&str]) -> RunResult {
    let mut o: Vec<String> = vec![COARSE.to_string()];
    o.extend(overrides.iter().map(|s| s.to_string()));
    let case = Case::from_toml("", name, &o).unwrap();
    let dir = temp_dir("gear", name);
    let r = run_case(&case, &RunOptions::new(&dir)).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    r
}

fn peak(r: &RunResult) -> f64 {
    r.summary["peak_von_mises_pa"].as_f64().unwrap()
}

/// The paper's scheme, known to fail (docs/validation.md): with the flanks put exactly in touch, the discrete
/// contact engages pair by pair as the flanks approach by fractions of the lattice roughness, so the contact
/// stiffens with the load; the Hertz contact width at these loads is a tenth of the spacing. Run with
/// `--ignored` to see the ratios.
#[test]
#[ignore]
fn peak_stress_is_linear_in_speed_with_the_papers_scheme() {
    let p: Vec<f64> = [60, 120, 240]
        .iter()
        .map(|rpm| {
            peak(&run(
                &format!("lin{rpm}"),
                &[
                    &format!("gear_pair.driver.speed_rpm={rpm}"),
                    "solver.scheme=\"paper\"",
                ],
            ))
        })
        .collect();
    let (r2, r4) = (p[1] / p[0], p[2] / p[0]);
    println!(
        "peak von Mises {:.3e} / {:.3e} / {:.3e} Pa: ratios {r2:.4} and {r4:.4} (ideal 2 and 4)",
        p[0], p[1], p[2]
    );
    assert!((r2 / 2.0 - 1.0).abs() < 0.05 && (r4 / 4.0 - 1.0).abs() < 0.05);
}

/// With the particle-pair penalty contact on the square lattice (updated-Lagrangian and total-Lagrangian; the
/// paper's scheme otherwise) the contact is as stiff as the bulk from the first touch and the peak stress is
/// linear in the impact speed (docs/validation.md, "Formulations compared").
#[test]
fn peak_stress_is_linear_in_speed_with_penalty_contact() {
    for formulation in ["updated_lagrangian", "total_lagrangian"] {
        let p: Vec<f64> = [60, 120, 240]
            .iter()
            .map(|rpm| {
                peak(&run(
                    &format!("pen-{formulation}-{rpm}"),
                    &[
                        &format!("gear_pair.driver.speed_rpm={rpm}"),
                        &format!("solver.formulation={formulation}"),
                        "solver.contact=penalty",
                        "solver.scheme=\"paper\"",
                    ],
                ))
            })
            .collect();
        let (r2, r4) = (p[1] / p[0], p[2] / p[0]);
        println!(
            "{formulation} + penalty: peak von Mises ratios {r2:.4} and {r4:.4} (ideal 2 and 4)"
        );
        assert!(
            (r2 / 2.0 - 1.0).abs() < 0.05 && (r4 / 4.0 - 1.0).abs() < 0.05,
            "{r2} {r4}"
        );
    }
}

/// The paper's scheme.
#[test]
fn profile_maximum_lies_near_the_pitch_circle() {
    let r = run(
        "profile",
        &["gear_pair.driver.speed_rpm=240", "solver.scheme=\"paper\""],
    );
    let prof = &r.summary["profiles"][0];
    let radius = prof["max_radius_m"].as_f64().unwrap();
    let pitch = r.driven_pitch_radius.unwrap();
    let module = 4e-3;
    println!(
        "profile maximum at r = {:.3} mm, working pitch radius {:.3} mm",
        radius * 1e3,
        pitch * 1e3
    );
    assert!((radius - pitch).abs() < module, "{radius} vs {pitch}");
}

/// The paper's scheme: its flanks are put in touch at the particle level, then opened by the gap.
#[test]
fn contact_starts_when_the_gap_closes() {
    // At 2400 rpm the driver's flank closes a gap g along the line of action at omega r_b1.
    let gap = 20e-6;
    let rpm: f64 = 2400.0;
    let t_close = common::paper_gap_closing_time(gap, rpm);
    let case = Case::from_toml(
        "",
        "gap",
        &[
            COARSE.to_string(),
            format!("gear_pair.driver.speed_rpm={rpm}"),
            format!("gear_pair.initial_gap={gap}"),
            format!("solver.end_time={}", 1.5 * t_close),
            "output.profile_times=[]".to_string(),
            "solver.artificial_viscosity={ alpha = 0.0, beta = 0.0, epsilon = 0.01 }".to_string(),
            "solver.scheme=\"paper\"".to_string(),
        ],
    )
    .unwrap();
    let model = gearsph::model::build::<2>(&case).unwrap();
    let mut s = UpdatedLagrangianSolver::<CubicSpline, 2>::new(
        model.settings.clone(),
        model.bodies.clone(),
    )
    .unwrap();
    let mut onset = None;
    let mut dt = 0.0;
    while s.time() < case.solver.end_time {
        let f = s.contact_forces()[1].norm();
        if f > 0.0 {
            onset = Some(s.time());
            break;
        }
        dt = Simulation::step(&mut s).unwrap();
    }
    let onset = onset.expect("the gears never touched");
    println!(
        "contact onset at {:.4e} s, gap closing time {:.4e} s, difference {:.2} steps of {:.3e} s",
        onset,
        t_close,
        (onset - t_close) / dt,
        dt
    );
    // Within two time steps of the gap closing (docs/validation.md), and so not before.
    assert!(
        (onset - t_close).abs() < 2.0 * dt,
        "{onset} vs {t_close}, dt {dt}"
    );
}

/// The paper's scheme.
#[test]
fn gears_never_interpenetrate() {
    let case = Case::from_toml(
        "",
        "pen",
        &[
            COARSE.to_string(),
            "gear_pair.driver.speed_rpm=240".to_string(),
            "solver.scheme=\"paper\"".to_string(),
        ],
    )
    .unwrap();
    let model = gearsph::model::build::<2>(&case).unwrap();
    let dx = case.discretization.spacing;
    let mut s = UpdatedLagrangianSolver::<CubicSpline, 2>::new(
        model.settings.clone(),
        model.bodies.clone(),
    )
    .unwrap();
    let mut closest = f64::INFINITY;
    while s.time() < case.solver.end_time {
        Simulation::step(&mut s).unwrap();
        closest = closest.min(min_interbody_distance(&s, 2.0 * dx));
    }
    println!(
        "closest particles of different gears over 20 us at 240 rpm: {:.4} dx",
        closest / dx
    );
    assert!(closest > 0.5 * dx);
    // They did meet: the search radius (2 dx) is what comes back when no pair is that close.
    assert!(closest < 1.5 * dx, "the gears never came into contact");
}

/// One tooth pair in 3D (face width 10 mm) against plane strain, total-Lagrangian with penalty contact, 240 rpm,
/// dx = 0.6 mm, at 10 us: the largest von Mises stress on the driven flank at mid face width and the contact
/// force per unit face width agree within 15% (docs/validation.md, "3D against plane strain").
#[test]
fn three_d_mid_face_stress_matches_plane_strain() {
    let common = [
        "discretization.spacing=0.6e-3",
        "gear_pair.driver.speed_rpm=240",
        "solver.end_time=10e-6",
        "output.profile_times=[10e-6]",
        "solver.formulation=total_lagrangian",
        "solver.contact=penalty",
        "gear_pair.surface_layers=0",
    ];
    let result = |name: &str, dimension: usize| {
        let mut o: Vec<String> = common.iter().map(|s| s.to_string()).collect();
        o.push(format!("domain.dimension={dimension}"));
        let case = Case::from_toml("", name, &o).unwrap();
        let dir = temp_dir("gear", name);
        let r = run_case(&case, &RunOptions::new(&dir)).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        let flank = r.summary["profiles"][0]["max_von_mises_pa"]
            .as_f64()
            .unwrap();
        let force = *r.history.column("contact_force_n").unwrap().last().unwrap();
        (flank, force)
    };
    let (flank_2d, force_per_width_2d) = result("plane-strain", 2);
    let (flank_3d, force_3d) = result("solid", 3);
    let force_per_width_3d = force_3d / 10e-3;
    println!(
        "mid-face flank von Mises {:.2} MPa (3D) vs {:.2} MPa (plane strain), {:+.1}%; contact force per width \
         {:.0} vs {:.0} N/m, {:+.1}%",
        flank_3d * 1e-6,
        flank_2d * 1e-6,
        100.0 * (flank_3d / flank_2d - 1.0),
        force_per_width_3d,
        force_per_width_2d,
        100.0 * (force_per_width_3d / force_per_width_2d - 1.0)
    );
    assert!((flank_3d / flank_2d - 1.0).abs() < 0.15);
    assert!((force_per_width_3d / force_per_width_2d - 1.0).abs() < 0.15);
}
