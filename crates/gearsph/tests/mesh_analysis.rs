//! `gearsph mesh`, the loaded tooth contact analysis: at a position in double contact and one in single contact
//! the solver's static mesh stiffness against the potential-energy model of whole gears (Yang & Lin / Tian
//! bending, shear and axial compliance, Weber's contact flattening, Sainsot's fillet foundation,
//! `gear::mesh_stiffness`) held where the solver holds them, the pairs in contact against the model's, the
//! residual of the equilibrium, and the refusal of bad flags.

mod common;

use common::run_bin;
use gear::mesh_stiffness::{mesh_stiffness, MeshStiffnessParams};
use gearsph::case::Case;
use gearsph::mesh::{run_mesh, MeshLoad, MeshOptions, RESIDUAL_TOLERANCE};
use gearsph::model;
use sph::statics::TangentMode;

/// The CI analysis (3-tooth sectors held at their bores and radial cuts, 0.5 mm) over the potential-energy model
/// of whole gears held at the hub rings' radius, measured: the mean over its two positions, the position in
/// double contact and the one in single contact. The sectors are stiffer than the gears they stand for
/// (docs/validation.md, "Loaded mesh"); asserted within 2% of these values, so that a change to either shows.
const MEAN_OVER_MODEL: f64 = 1.2742;
const DOUBLE_OVER_MODEL: f64 = 1.2493;
const SINGLE_OVER_MODEL: f64 = 1.3182;

/// The embedded gears-on-axes case (the paper's pair on its axes) at 0.5 mm spacing, the CI size.
fn ci_case() -> Case {
    let text = gearsph::case::embedded::get("gears-on-axes").unwrap().text;
    let spacing = ["discretization.spacing=0.5e-3".to_string()];
    Case::from_toml(text, "gears-on-axes", &spacing).unwrap()
}

/// Where the solver holds the bodies: the hub rings reach hold_depth spacings beyond the bores.
fn held_radii(case: &Case, pair: &gear::GearPair) -> [f64; 2] {
    let gp = case.gear_pair.as_ref().unwrap();
    let hold = gp.hold_depth * case.discretization.spacing;
    [
        gp.bore * pair.driver().reference_radius() + hold,
        gp.bore * pair.driven().reference_radius() + hold,
    ]
}

/// The normal load along the line of action of the tests' line load, 200 N/mm at the reference circle.
fn normal_load(pair: &gear::GearPair) -> f64 {
    2e5 * pair.driver().reference_radius() / pair.driver().base_radius()
}

/// The paper's pair on its axes at 0.5 mm spacing (CI size), two positions: a quarter and three quarters of a
/// base pitch after the start of contact (double, then single contact for eps_alpha = 1.646).
#[test]
fn sector_mesh_stiffness_against_the_whole_gear_potential_energy_model() {
    let case = ci_case();
    let opts = MeshOptions {
        load: MeshLoad::LineLoad(2e5),
        positions: 2,
        roll_angles: None,
        max_iterations: 50,
        progress: None,
        tangent: TangentMode::Split,
    };
    let result = run_mesh(&case, &opts).unwrap();
    let gp = case.gear_pair.as_ref().unwrap();
    let (pair, _) = model::gear_pair(gp).unwrap();
    let params = MeshStiffnessParams::new(206e9, 0.3, held_radii(&case, &pair), normal_load(&pair));
    for p in &result.points {
        let reference = mesh_stiffness(&pair, p.roll_angle, &params).unwrap();
        let deviation = p.mesh_stiffness / reference.k_mesh - 1.0;
        println!(
            "roll {:.3} deg: SPH {:.3} N/(mm um) with {} pairs (load share {:.3}), potential-energy model {:.3} with \
             {}: {:+.1}%; residual {:.2e}; root stress {:.1} / {:.1} MPa",
            p.roll_angle.to_degrees(),
            1e-9 * p.mesh_stiffness,
            p.pairs_in_contact,
            p.load_share_first,
            1e-9 * reference.k_mesh,
            reference.pairs_in_contact,
            100.0 * deviation,
            p.residual,
            1e-6 * p.root_stress[0],
            1e-6 * p.root_stress[1]
        );
        assert_eq!(p.pairs_in_contact, reference.pairs_in_contact);
        let measured = if p.pairs_in_contact == 1 {
            SINGLE_OVER_MODEL
        } else {
            DOUBLE_OVER_MODEL
        };
        assert!(
            ((1.0 + deviation) / measured - 1.0).abs() < 0.02,
            "{deviation}"
        );
        let along_line = 2e5 * pair.driver().reference_radius() / pair.driver().base_radius();
        assert!((p.load / along_line - 1.0).abs() < 0.011);
    }
}

/// The second pair (m 3 mm, z 19 / 31, x +0.25 / -0.1, 22.5 deg, bores 0.3 r) on its axes at 0.3 mm, the
/// spacing its pinion's tip land allows, two positions (double, then single contact for eps_alpha = 1.466):
/// the pairs in contact as the potential-energy model has them, and the sectors' stiffness over the whole-gear
/// model's as measured (1.283 double, 1.274 single; asserted within 2%; docs/validation.md, "A second pair").
#[test]
fn second_pair_against_the_whole_gear_potential_energy_model() {
    let text = gearsph::case::embedded::get("gears-on-axes").unwrap().text;
    let overrides = [
        "gear_pair.module=3e-3",
        "gear_pair.pressure_angle_deg=22.5",
        "gear_pair.driver={ teeth = 19, profile_shift = 0.25, speed_rpm = 240.0, inertia = \"gear\" }",
        "gear_pair.driven={ teeth = 31, profile_shift = -0.1, fixed = \"axis\", inertia = \"gear\" }",
        "discretization.spacing=0.3e-3",
    ]
    .map(String::from);
    let case = Case::from_toml(text, "gears-on-axes", &overrides).unwrap();
    let opts = MeshOptions {
        load: MeshLoad::LineLoad(2e5),
        positions: 2,
        roll_angles: None,
        max_iterations: 50,
        progress: None,
        tangent: TangentMode::Split,
    };
    let result = run_mesh(&case, &opts).unwrap();
    let (pair, _) = model::gear_pair(case.gear_pair.as_ref().unwrap()).unwrap();
    let params = MeshStiffnessParams::new(206e9, 0.3, held_radii(&case, &pair), normal_load(&pair));
    for (p, measured) in result.points.iter().zip([1.283, 1.274]) {
        let reference = mesh_stiffness(&pair, p.roll_angle, &params).unwrap();
        let ratio = p.mesh_stiffness / reference.k_mesh;
        println!(
            "roll {:.3} deg: SPH {:.3} N/(mm um) with {} pairs, model {:.3} with {}: {ratio:.4}",
            p.roll_angle.to_degrees(),
            1e-9 * p.mesh_stiffness,
            p.pairs_in_contact,
            1e-9 * reference.k_mesh,
            reference.pairs_in_contact
        );
        assert_eq!(p.pairs_in_contact, reference.pairs_in_contact);
        assert!((ratio / measured - 1.0).abs() < 0.02, "{ratio}");
    }
}

/// The split tangent converges as the full-force tangent does on a sector large enough for the body tangent's
/// errors to show: 11 teeth per gear at 0.7 mm with one surface layer, one position in single contact. With the
/// body tangent's colouring at two kernel supports the residual fell by 0.57 per iteration (0.15 with the full
/// tangent) and whole gears did not converge; at the full coupling radius the two take the same iterations.
#[test]
fn a_large_sector_converges_with_the_split_tangent_as_with_the_full_one() {
    let text = gearsph::case::embedded::get("gears-on-axes").unwrap().text;
    let overrides = [
        "discretization.spacing=0.7e-3",
        "gear_pair.surface_layers=1",
        "gear_pair.teeth=11",
    ]
    .map(String::from);
    let case = Case::from_toml(text, "gears-on-axes", &overrides).unwrap();
    let iterations = |tangent| {
        let opts = MeshOptions {
            load: MeshLoad::LineLoad(2e5),
            positions: 1,
            roll_angles: Some(vec![18.94f64.to_radians()]),
            max_iterations: 50,
            progress: None,
            tangent,
        };
        run_mesh(&case, &opts).unwrap().cost.iterations
    };
    let (split, full) = (
        iterations(TangentMode::Split),
        iterations(TangentMode::Full),
    );
    println!("Newton iterations: split {split}, full {full}");
    assert!(split <= full + 2, "split {split}, full {full}");
}

/// The split tangent (the bodies' tangent assembled once, the contact's block apart) reaches the same equilibrium
/// as the whole tangent assembled by differences of the full forces at every stall (the reference), since both
/// stop on the same residual of the full forces: one position in single contact at 0.5 mm spacing (CI size).
#[test]
fn split_tangent_gives_the_equilibrium_of_the_full_tangent() {
    let case = ci_case();
    let run = |tangent| {
        let opts = MeshOptions {
            load: MeshLoad::LineLoad(2e5),
            positions: 1,
            roll_angles: Some(vec![18.94f64.to_radians()]),
            max_iterations: 50,
            progress: None,
            tangent,
        };
        run_mesh(&case, &opts).unwrap()
    };
    let (split, full) = (run(TangentMode::Split), run(TangentMode::Full));
    let (s, f) = (&split.points[0], &full.points[0]);
    let deviation = s.mesh_stiffness / f.mesh_stiffness - 1.0;
    println!(
        "split tangent: {:.4} N/(mm um), residual {:.2e}, {:.1} s; full tangent: {:.4}, residual {:.2e}, {:.1} s: \
         {:+.4}%; root stress {:.2} / {:.2} MPa against {:.2} / {:.2}",
        1e-9 * s.mesh_stiffness,
        s.residual,
        split.wall_time,
        1e-9 * f.mesh_stiffness,
        f.residual,
        full.wall_time,
        100.0 * deviation,
        1e-6 * s.root_stress[0],
        1e-6 * s.root_stress[1],
        1e-6 * f.root_stress[0],
        1e-6 * f.root_stress[1]
    );
    assert!(s.residual < RESIDUAL_TOLERANCE && f.residual < RESIDUAL_TOLERANCE);
    // Both are equilibria of the same forces to within the residual tolerance, so they may differ by twice it
    // (measured 2.5e-6, docs/validation.md), not by the 0.5% once asked.
    assert!(deviation.abs() < 2.0 * RESIDUAL_TOLERANCE, "{deviation}");
    for k in 0..2 {
        let d = s.root_stress[k] / f.root_stress[k] - 1.0;
        assert!(d.abs() < 2.0 * RESIDUAL_TOLERANCE, "root stress {k}: {d}");
    }
    assert_eq!(s.pairs_in_contact, f.pairs_in_contact);
    assert_eq!(split.cost.assemblies, 1);
}

/// Bad flags exit with code 2 and name the flag.
#[test]
fn bad_mesh_flags_are_refused_naming_the_flag() {
    let cases: [(&[&str], &str); 6] = [
        (&["--line-load", "-5"], "--line-load"),
        (&["--line-load", "0"], "--line-load"),
        (&["--line-load", "nan"], "--line-load"),
        (&["--torque", "0"], "--torque"),
        (&["--torque", "-3"], "--torque"),
        (
            &["--line-load", "200N/mm", "--positions", "0"],
            "--positions",
        ),
    ];
    for (args, flag) in cases {
        let mut all = vec!["mesh"];
        all.extend_from_slice(args);
        let (code, _, err) = run_bin(&all);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
    }
    let (code, _, err) = run_bin(&["mesh"]);
    assert_eq!(code, 2, "{err}");
}

/// summary.json compares the analysis with the potential-energy model at its own positions, the model held where
/// the solver holds the bodies (the hub rings' outer radius) and loaded as the analysis is, and flags Sainsot's
/// extrapolation: for the paper's pair the pinion's root half angle (0.1435 rad) lies beyond the fit's 0.12, the
/// wheel's (0.0717) inside.
#[test]
fn summary_compares_with_the_potential_energy_model() {
    let dir = common::temp_dir("mesh", "pe-summary");
    let out = dir.to_str().unwrap();
    let args = [
        "mesh",
        "gears-on-axes",
        "--line-load",
        "200N/mm",
        "--positions",
        "2",
        "--set",
        "discretization.spacing=0.5e-3",
        "--out",
        out,
    ];
    let (code, _, err) = run_bin(&args);
    assert_eq!(code, 0, "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let case = ci_case();
    let pair = model::build::<2>(&case).unwrap().gear.unwrap().pair;
    let pe = &summary["potential_energy"];
    let held = held_radii(&case, &pair);
    for (k, radius) in held.iter().enumerate() {
        let written = pe["held_radii_m"][k].as_f64().unwrap();
        assert!((written - radius).abs() < 1e-15, "{written} {radius}");
    }
    let load = pe["normal_line_load_n_per_m"].as_f64().unwrap();
    assert!((load / normal_load(&pair) - 1.0).abs() < 1e-12, "{load}");
    assert_eq!(pe["fillet_extrapolated"], serde_json::json!([true, false]));
    assert_eq!(pe["mesh_stiffness_n_per_m2"].as_array().unwrap().len(), 2);
    for (key, measured) in [
        ("mean_over_model", MEAN_OVER_MODEL),
        ("single_pair_over_model", SINGLE_OVER_MODEL),
    ] {
        let ratio = pe[key].as_f64().unwrap();
        println!("{key}: {ratio:.4} (documented {measured})");
        assert!((ratio / measured - 1.0).abs() < 0.02, "{key} {ratio}");
    }
    let iso = &summary["iso"];
    let without_c_m = iso["c_gamma_alpha_over_c_m_n_per_mm_um"].as_f64().unwrap();
    let with_c_m = iso["c_gamma_alpha_n_per_mm_um"].as_f64().unwrap();
    assert!((without_c_m * 0.8 / with_c_m - 1.0).abs() < 1e-12);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A static solve that does not converge is a failed analysis (exit code 3), saying where, with the residual
/// reached; never bad input (exit 2) nor an off-target point.
#[test]
fn a_solve_that_does_not_converge_fails_with_exit_3_and_says_where() {
    let case = ci_case();
    let opts = MeshOptions {
        load: MeshLoad::LineLoad(2e5),
        positions: 1,
        roll_angles: None,
        max_iterations: 1,
        progress: None,
        tangent: TangentMode::Split,
    };
    let err = run_mesh(&case, &opts).unwrap_err();
    assert_eq!(err.exit_code(), 3, "{err}");
    let msg = err.to_string();
    assert!(
        msg.contains("at roll angle") && msg.contains("residual"),
        "{msg}"
    );
}
