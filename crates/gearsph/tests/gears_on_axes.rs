//! Gears on their axes: the energy balance of an impact with torques on both hubs (kinetic, lumped, strain,
//! hourglass and contact energy against the work of the torques), a resumed run identical bit for bit, the
//! whole gear's moment of inertia, and the refusals of bad axis input.

mod common;

use common::{run_bin, temp_dir};
use gearsph::case::Case;
use gearsph::commands::resume::resume_dir;
use gearsph::model;
use gearsph::run::{run_case_with, RunControl, RunOptions};
use gearsph::AppError;
use sph::total_lagrangian::TotalLagrangianSolver;
use sph::CubicSpline;

/// The embedded gears-on-axes case with these overrides.
fn axes_case(overrides: &[&str]) -> Case {
    let text = gearsph::case::embedded::get("gears-on-axes").unwrap().text;
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Case::from_toml(text, "gears-on-axes", &o).unwrap()
}

/// How long the impacts on axes run, in lumped quarter periods: just past the 15% the peak's time may be late by,
/// so that a later peak still fails the test (its largest force is then at the run's end, beyond the 15%).
const RUN_QUARTERS: f64 = 1.16;

/// The coarse model of the CI tests: 0.4 mm spacing (4400 particles).
const COARSE: &str = "discretization.spacing=0.4e-3";

/// The conservative settings of the energy tests: viscosity, contact damping and friction off, 3-tooth sectors.
const CONSERVATIVE: [&str; 5] = [
    "solver.artificial_viscosity.alpha=0",
    "solver.artificial_viscosity.beta=0",
    "solver.penalty.damping=0",
    "solver.friction=0",
    "gear_pair.teeth=3",
];

/// The energy balance of `case` over 0-25 us: the energy (kinetic energy of the particles and of the hubs'
/// lumped inertia, strain, hourglass and contact energy) against its initial value plus the torques' work.
struct EnergyBalance {
    /// Initial energy, J (J/m in 2D).
    initial: f64,
    /// Largest |energy - initial - work|.
    worst: f64,
    /// Largest energy stored in the impact (strain, hourglass, contact).
    most_stored: f64,
    /// Largest |work of the torques|.
    most_work: f64,
    /// Contact force at the end, N (N/m in 2D).
    final_force: f64,
}

fn energy_balance<const D: usize>(case: &Case) -> EnergyBalance {
    let m = model::build::<D>(case).unwrap();
    let mut s = TotalLagrangianSolver::<CubicSpline, D>::new(
        m.settings.clone(),
        m.bodies.clone(),
        m.total_lagrangian.unwrap(),
    )
    .unwrap();
    let energy = |s: &TotalLagrangianSolver<CubicSpline, D>| {
        let p = s.particles();
        let kinetic: f64 = (0..p.len())
            .map(|i| 0.5 * p.mass[i] * p.velocity[i].norm_squared())
            .sum();
        let hubs = s.hubs();
        let lumped: f64 = hubs.iter().map(|h| h.lumped_kinetic_energy()).sum();
        let work: f64 = hubs.iter().map(|h| h.state().work).sum();
        let stored = s.strain_energy().iter().sum::<f64>()
            + s.hourglass_energy().iter().sum::<f64>()
            + s.contact_energy();
        (kinetic + lumped + stored, work, stored)
    };
    let (initial, _, _) = energy(&s);
    let (mut worst, mut most_stored, mut most_work) = (0.0_f64, 0.0_f64, 0.0_f64);
    while s.time() < 25e-6 {
        s.step().unwrap();
        let (e, work, stored) = energy(&s);
        worst = worst.max((e - initial - work).abs());
        most_stored = most_stored.max(stored);
        most_work = most_work.max(work.abs());
    }
    EnergyBalance {
        initial,
        worst,
        most_stored,
        most_work,
        final_force: s.contact_forces()[0].norm(),
    }
}

/// With viscosity and contact damping off, the energy of the pair (kinetic energy of the particles and of the
/// hubs' lumped inertia, strain, hourglass and contact energy) changes by the work of the driving and load
/// torques, within 2% of the largest energy stored in the impact (strain, hourglass, contact); 3-tooth sectors.
#[test]
fn energy_of_gears_on_axes_balances_the_work_of_the_torques() {
    let mut sets = vec![
        COARSE,
        "gear_pair.driver.torque=400",
        "gear_pair.driven.torque=300",
    ];
    sets.extend(CONSERVATIVE);
    let b = energy_balance::<2>(&axes_case(&sets));
    let (e0, worst, most_stored, most_work, f) = (
        b.initial,
        b.worst,
        b.most_stored,
        b.most_work,
        b.final_force,
    );
    println!(
        "gears on axes, 25 us: initial energy {e0:.4} J/m, largest stored (strain, hourglass, contact) \
         {most_stored:.4e} J/m, largest |work of the torques| {most_work:.4e} J/m, contact force at the end \
         {f:.3e} N/m; largest deviation of the balance {worst:.4e} J/m: {:.4}% of the initial energy, {:.4}% of \
         the largest stored",
        100.0 * worst / e0,
        100.0 * worst / most_stored
    );
    assert!(most_stored > 1e-3 * e0, "the impact must strain the gears");
    assert!(most_work > 0.0);
    // Against the energy the impact stores, not the initial kinetic energy (three times more, most of it the
    // rigid rotation): measured 1.76% (0.60% of the initial energy); docs/validation.md.
    assert!(
        worst < 0.02 * most_stored,
        "{worst} J/m of {most_stored} J/m stored"
    );
}

/// The energy balance of [`energy_of_gears_on_axes_balances_the_work_of_the_torques`] in 3D, free faces: 3-tooth
/// sectors over a 1.6 mm face (4 layers) at 0.4 mm, torques of the 2D test times the face width. Reported, and held
/// to the 2D test's 2% of the largest stored energy (`--ignored`: 17 600 particles through 25 us).
#[test]
#[ignore]
fn energy_of_gears_on_axes_in_3d_balances_the_work_of_the_torques() {
    let face = 1.6e-3;
    let width = format!("gear_pair.face_width={face}");
    let (t1, t2) = (
        format!("gear_pair.driver.torque={}", 400.0 * face),
        format!("gear_pair.driven.torque={}", 300.0 * face),
    );
    let mut sets = vec![
        COARSE,
        "domain.dimension=3",
        width.as_str(),
        t1.as_str(),
        t2.as_str(),
    ];
    sets.extend(CONSERVATIVE);
    let b = energy_balance::<3>(&axes_case(&sets));
    let (e0, worst, most_stored) = (b.initial, b.worst, b.most_stored);
    println!(
        "gears on axes in 3D, 25 us: initial energy {e0:.4e} J, largest stored {most_stored:.4e} J; largest \
         deviation of the balance {worst:.4e} J: {:.4}% of the initial energy, {:.4}% of the largest stored",
        100.0 * worst / e0,
        100.0 * worst / most_stored
    );
    assert!(most_stored > 1e-3 * e0, "the impact must strain the gears");
    assert!(
        worst < 0.02 * most_stored,
        "{worst} J of {most_stored} J stored"
    );
}

/// A run of gears on their axes stopped at 3 us and resumed from its checkpoint ends with the history of the
/// uninterrupted run, byte for byte.
#[test]
fn resumed_gears_on_axes_match_the_uninterrupted_run() {
    let case = axes_case(&[
        COARSE,
        "solver.end_time=6e-6",
        "gear_pair.driver.torque=400",
        "gear_pair.driven.torque=300",
    ]);
    let control = RunControl {
        checkpoint_interval: Some(1e-6),
        ..RunControl::default()
    };
    let whole = temp_dir("axes", "whole");
    run_case_with(&case, &RunOptions::new(&whole), &control).unwrap();
    let parts = temp_dir("axes", "parts");
    let stopping = RunControl {
        stop_at_time: Some(3e-6),
        ..control
    };
    let err = run_case_with(&case, &RunOptions::new(&parts), &stopping).unwrap_err();
    assert!(matches!(err, AppError::Interrupted));
    resume_dir(&RunOptions::new(&parts), &RunControl::default()).unwrap();
    let history = |d: &std::path::Path| std::fs::read(d.join("history.csv")).unwrap();
    let text = String::from_utf8(history(&whole)).unwrap();
    let header = text.lines().next().unwrap();
    for column in [
        "driver.angle_rad",
        "driver.omega_rad_s",
        "driver.hub_torque_n_m",
        "driven.angle_rad",
        "driven.hub_torque_n_m",
        "transmission_error_m",
    ] {
        assert!(
            header.split(',').any(|c| c == column),
            "{column} in {header}"
        );
    }
    assert!(history(&whole) == history(&parts), "history.csv differs");
    for d in [whole, parts] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// `inertia = "gear"` gives the whole gear's moment of inertia: a whole gear's particles carry it themselves
/// (the lumped part is what the particles miss, 2.2% at 0.6 mm spacing; asserted below 5%), and a sector's hub carries the rest.
#[test]
fn the_gear_inertia_is_the_whole_gears() {
    for (teeth, at_most) in [("\"all\"", 0.05), ("1", 1.0)] {
        let case = axes_case(&[
            "discretization.spacing=0.6e-3",
            "solver.scheme=\"recommended\"",
            "gear_pair.surface_layers=1",
            &format!("gear_pair.teeth={teeth}"),
        ]);
        let m = model::build::<2>(&case).unwrap();
        let gm = m.gear.as_ref().unwrap();
        for (k, body) in m.bodies.iter().take(2).enumerate() {
            let hub = body.hub.as_ref().unwrap();
            let total = gm.hubs[k].unwrap().inertia;
            let g = if k == 0 {
                gm.pair.driver()
            } else {
                gm.pair.driven()
            };
            // A solid annulus from the bore to the reference circle and one to the tip bound the toothed gear.
            let annulus = |r: f64| {
                0.5 * std::f64::consts::PI
                    * 7870.0
                    * (r.powi(4) - (0.3 * g.reference_radius()).powi(4))
            };
            assert!(total > annulus(g.root_radius()) && total < annulus(g.tip_radius()));
            let share = hub.added_inertia / total;
            println!("teeth {teeth}, gear {k}: J = {total:.5e} kg m, lumped share {share:.4}");
            assert!(share <= at_most, "{share}");
        }
    }
}

/// `gearsph check` lists each hub: its body, the particles of its ring and the moment of inertia of everything
/// that turns with it (hub, lumped part and elastic particles), which for `inertia = "gear"` is the whole gear's.
#[test]
fn check_lists_the_hubs_with_their_inertia() {
    let (code, out, err) = run_bin(&["check", "gears-on-axes", "--set", COARSE]);
    assert_eq!(code, 0, "{err}");
    let m = model::build::<2>(&axes_case(&[COARSE])).unwrap();
    let gm = m.gear.as_ref().unwrap();
    for k in 0..2 {
        let line = out
            .lines()
            .find(|l| l.starts_with(&format!("body {k} on its axis")))
            .unwrap_or_else(|| panic!("no hub line for body {k} in:\n{out}"));
        let printed: f64 = line
            .split("inertia ")
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{line}"));
        let inertia = gm.hubs[k].unwrap().inertia;
        assert!((printed / inertia - 1.0).abs() < 1e-3, "{line}: {inertia}");
    }
}

/// Bad axis input exits with code 2 and names the key.
#[test]
fn bad_axis_input_is_refused_naming_the_key() {
    let cases: [(&[&str], &str); 6] = [
        (&["--set", "gear_pair.bore=0.95"], "gear_pair.bore"),
        (&["--set", "gear_pair.bore=1.5"], "gear_pair.bore"),
        (
            &["--set", "gear_pair.driver.torque=-5"],
            "gear_pair.driver.torque",
        ),
        (
            &["--set", "gear_pair.driven.inertia=0"],
            "gear_pair.driven.inertia",
        ),
        (
            &["--set", "gear_pair.driven.inertia=nan"],
            "gear_pair.driven.inertia",
        ),
        (
            &[
                "--set",
                "gear_pair.driven.fixed=\"rim\"",
                "--set",
                "gear_pair.driven.torque=5",
            ],
            "gear_pair.driven.torque",
        ),
    ];
    for (args, key) in cases {
        let mut all = vec!["check", "gears-on-axes"];
        all.extend_from_slice(args);
        let (code, _, err) = run_bin(&all);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(key), "{args:?}: {err}");
    }
    let (code, _, err) = run_bin(&["check", "gears-on-axes", "--set", "solver.scheme=\"paper\""]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("total_lagrangian"), "{err}");
}

/// The impact of the paper's pair on its axes (240 rpm, 3-tooth sectors, whole-gear inertias) against the
/// two-inertia lumped model with the mesh stiffness of `gearsph mesh` at the first contact (the pitch point):
/// peak force F = v_rel sqrt(k m_eq), m_eq = J1 J2 / (J1 r_b2^2 + J2 r_b1^2), within 15%, at the quarter period
/// (pi / 2) sqrt(m_eq / k) within 15%.
#[test]
fn impact_on_axes_matches_the_two_inertia_model() {
    let overrides = [COARSE, "gear_pair.teeth=3"];
    let case = axes_case(&overrides);
    let m = model::build::<2>(&case).unwrap();
    let gm = m.gear.clone().unwrap();
    let (j1, j2) = (gm.hubs[0].unwrap().inertia, gm.hubs[1].unwrap().inertia);
    let (rb1, rb2) = (
        gm.pair.driver().base_radius(),
        gm.pair.driven().base_radius(),
    );
    let m_eq = j1 * j2 / (j1 * rb2 * rb2 + j2 * rb1 * rb1);
    let v_rel = gm.driver_omega.abs() * rb1;
    // The mesh stiffness at the first contact, at about the load of the impact's peak.
    let pitch_roll = gm.pair.working_pressure_angle().tan();
    let opts = gearsph::mesh::MeshOptions {
        load: gearsph::mesh::MeshLoad::LineLoad(5e5),
        positions: 1,
        roll_angles: Some(vec![pitch_roll]),
        max_iterations: 50,
        progress: None,
        tangent: sph::statics::TangentMode::Split,
    };
    let k = gearsph::mesh::run_mesh(&case, &opts).unwrap().points[0].mesh_stiffness;
    let lumped_force = v_rel * (k * m_eq).sqrt();
    let quarter = 0.5 * std::f64::consts::PI * (m_eq / k).sqrt();

    let mut s = TotalLagrangianSolver::<CubicSpline, 2>::new(
        m.settings.clone(),
        m.bodies.clone(),
        m.total_lagrangian.unwrap(),
    )
    .unwrap();
    let (mut peak, mut at) = (0.0_f64, 0.0);
    while s.time() < RUN_QUARTERS * quarter {
        s.step().unwrap();
        let f = s.contact_forces()[0].norm();
        if f > peak {
            (peak, at) = (f, s.time());
        }
    }
    println!(
        "impact on axes: J1 {j1:.4e}, J2 {j2:.4e} kg m, m_eq {m_eq:.3} kg/m, v_rel {v_rel:.4} m/s, mesh stiffness \
         {:.3} N/(mm um); lumped peak {lumped_force:.4e} N/m at {:.2} us, SPH {peak:.4e} N/m at {:.2} us \
         ({:+.1}%, {:+.1}%)",
        1e-9 * k,
        1e6 * quarter,
        1e6 * at,
        100.0 * (peak / lumped_force - 1.0),
        100.0 * (at / quarter - 1.0)
    );
    assert!((peak / lumped_force - 1.0).abs() < 0.15);
    assert!((at / quarter - 1.0).abs() < 0.15);
}

/// The same impact in 3D (a 1 mm face, 2 layers of 0.5 mm, held in plane strain as the 2D mesh stiffness is): the gears'
/// inertias are the whole gears' over the face width (kg m^2), the mesh stiffness the 2D one times the face width;
/// the peak force within 15% of the lumped model's and at its quarter period within 15%.
#[test]
fn impact_on_axes_in_3d_matches_the_two_inertia_model() {
    let face = 1.0e-3;
    // Coarser than the 2D test's: 0.5 mm, two layers, so that the 78 us stay short (76 s in the test profile).
    let spacing = "discretization.spacing=0.5e-3";
    let plane = [spacing, "gear_pair.teeth=3"];
    let width = format!("gear_pair.face_width={face}");
    let solid = [
        spacing,
        "gear_pair.teeth=3",
        "domain.dimension=3",
        width.as_str(),
        "gear_pair.faces=\"plane_strain\"",
    ];
    let m = model::build::<3>(&axes_case(&solid)).unwrap();
    let gm = m.gear.clone().unwrap();
    let (j1, j2) = (gm.hubs[0].unwrap().inertia, gm.hubs[1].unwrap().inertia);
    let plane_model = model::build::<2>(&axes_case(&plane)).unwrap();
    let j1_per_metre = plane_model.gear.unwrap().hubs[0].unwrap().inertia;
    assert!(
        (j1 / (j1_per_metre * face) - 1.0).abs() < 1e-9,
        "{j1} vs {j1_per_metre} x {face}"
    );
    let (rb1, rb2) = (
        gm.pair.driver().base_radius(),
        gm.pair.driven().base_radius(),
    );
    let m_eq = j1 * j2 / (j1 * rb2 * rb2 + j2 * rb1 * rb1);
    let v_rel = gm.driver_omega.abs() * rb1;
    let opts = gearsph::mesh::MeshOptions {
        load: gearsph::mesh::MeshLoad::LineLoad(5e5),
        positions: 1,
        roll_angles: Some(vec![gm.pair.working_pressure_angle().tan()]),
        max_iterations: 50,
        progress: None,
        tangent: sph::statics::TangentMode::Split,
    };
    let k = face
        * gearsph::mesh::run_mesh(&axes_case(&plane), &opts)
            .unwrap()
            .points[0]
            .mesh_stiffness;
    let lumped_force = v_rel * (k * m_eq).sqrt();
    let quarter = 0.5 * std::f64::consts::PI * (m_eq / k).sqrt();
    let mut s = TotalLagrangianSolver::<CubicSpline, 3>::new(
        m.settings.clone(),
        m.bodies.clone(),
        m.total_lagrangian.unwrap(),
    )
    .unwrap();
    let (mut peak, mut at) = (0.0_f64, 0.0);
    while s.time() < RUN_QUARTERS * quarter {
        s.step().unwrap();
        let f = s.contact_forces()[0].norm();
        if f > peak {
            (peak, at) = (f, s.time());
        }
    }
    println!(
        "impact on axes in 3D: J1 {j1:.4e}, J2 {j2:.4e} kg m^2, m_eq {m_eq:.4e} kg, k {:.3} N/um; lumped peak \
         {lumped_force:.4e} N at {:.2} us, SPH {peak:.4e} N at {:.2} us ({:+.1}%, {:+.1}%)",
        1e-6 * k,
        1e6 * quarter,
        1e6 * at,
        100.0 * (peak / lumped_force - 1.0),
        100.0 * (at / quarter - 1.0)
    );
    assert!((peak / lumped_force - 1.0).abs() < 0.15);
    assert!((at / quarter - 1.0).abs() < 0.15);
}
