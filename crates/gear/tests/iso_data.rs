//! ISO 21771 quantities against tabulated values and against the formulas evaluated independently here.

use gear::{inv, BasicRack, Gear, GearPair, GearSpec, PairSpec};

const M: f64 = 4e-3;

/// Root rounding used at 25 degrees: the ISO 53 value 0.38 makes the cutter's tip roundings overlap above about
/// 23.9 degrees (largest rho_fP* = (pi/4 - h_fP* tan a) / (1/cos a - tan a) = 0.318 at 25 degrees).
const RHO_25: f64 = 0.25;

fn gear(z: u32, x: f64, alpha_deg: f64) -> Gear {
    let rho = if alpha_deg > 23.0 { RHO_25 } else { 0.38 };
    let rack = BasicRack {
        root_radius: rho,
        ..BasicRack::default()
    };
    let spec = GearSpec {
        rack,
        ..GearSpec::new(M, z)
            .with_profile_shift(x)
            .with_pressure_angle_deg(alpha_deg)
    };
    Gear::new(spec).expect("valid gear")
}

/// Tolerance of a value printed to `digits` decimals of a millimetre: half a unit of its last digit, relative.
fn printed(want_m: f64, digits: i32) -> f64 {
    0.5 * 10f64.powi(-digits) * 1e-3 / want_m.abs()
}

fn assert_rel(name: &str, got: f64, want: f64, tol: f64) {
    let err = ((got - want) / want).abs();
    println!(
        "{name}: got {got:.9e}, want {want:.9e}, relative error {err:.2e} (tolerance {tol:.0e})"
    );
    assert!(
        err <= tol,
        "{name}: got {got}, want {want}, relative error {err:.3e} > {tol:e}"
    );
}

/// The tabulated values are printed to 3 or 4 decimals of a millimetre; each is checked to half a unit of its
/// last printed digit (the exact values are checked against the formulas in `shifted_and_25_degree_...`).
#[test]
fn pinion_z21_matches_the_tabulated_values() {
    let g = gear(21, 0.0, 20.0);
    assert_rel(
        "z21 d_b",
        2.0 * g.base_radius(),
        78.934e-3,
        printed(78.934e-3, 3),
    );
    assert_rel("z21 d_a", 2.0 * g.tip_radius(), 92e-3, 1e-6);
    assert_rel("z21 d_f", 2.0 * g.root_radius(), 74e-3, 1e-6);
    assert_rel(
        "z21 s",
        g.tooth_thickness_reference(),
        6.2832e-3,
        printed(6.2832e-3, 4),
    );
    assert_rel("z21 s_a", g.tip_thickness(), 2.803e-3, printed(2.803e-3, 3));
    assert_rel(
        "z21 d_Ff",
        2.0 * g.form_radius(),
        79.115e-3,
        printed(79.115e-3, 3),
    );
    assert!(!g.is_undercut());
}

/// s_a = 3.057 mm as tabulated is 0.52 um above the exact 3.05648 mm (which prints as 3.056), so it is checked
/// to one unit of its last digit.
#[test]
fn wheel_z42_matches_the_tabulated_values() {
    let g = gear(42, 0.0, 20.0);
    assert_rel(
        "z42 d_b",
        2.0 * g.base_radius(),
        157.868e-3,
        printed(157.868e-3, 3),
    );
    assert_rel("z42 d_a", 2.0 * g.tip_radius(), 176e-3, 1e-6);
    assert_rel("z42 d_f", 2.0 * g.root_radius(), 158e-3, 1e-6);
    assert_rel(
        "z42 s_a",
        g.tip_thickness(),
        3.057e-3,
        2.0 * printed(3.057e-3, 3),
    );
    assert_rel(
        "z42 d_Ff",
        2.0 * g.form_radius(),
        161.503e-3,
        printed(161.503e-3, 3),
    );
}

#[test]
fn pair_21_42_has_the_tabulated_centre_distance_and_contact_ratio() {
    let p = GearPair::new(
        gear(21, 0.0, 20.0),
        gear(42, 0.0, 20.0),
        PairSpec::default(),
    )
    .unwrap();
    assert_rel("a", p.centre_distance(), 126e-3, 1e-12);
    // Printed to four decimals: half a unit of the last one.
    assert_rel("eps_alpha", p.contact_ratio(), 1.6460, 0.5e-4 / 1.6460);
    assert!(p.backlash().abs() < 1e-15);
    assert!((p.working_pressure_angle() - 20f64.to_radians()).abs() < 1e-12);
}

/// The formulas written out here, independently of the library's arrangement of them.
fn check_against_formulas(z: u32, x: f64, alpha_deg: f64) {
    let g = gear(z, x, alpha_deg);
    let a = alpha_deg.to_radians();
    let r = M * z as f64 / 2.0;
    let rb = r * a.cos();
    let ra = r + M * (1.0 + x);
    let rf = r - M * (1.25 - x);
    let s = M * (std::f64::consts::PI / 2.0 + 2.0 * x * a.tan());
    let aa = (rb / ra).acos();
    let sa = 2.0 * ra * (s / (2.0 * r) + (a.tan() - a) - (aa.tan() - aa));
    let rho = if alpha_deg > 23.0 { RHO_25 } else { 0.38 };
    let h_ff = 1.25 - rho * (1.0 - a.sin());
    let tag = format!("z{z} x{x:+} a{alpha_deg}");
    assert_rel(&format!("{tag} r_b"), g.base_radius(), rb, 1e-12);
    assert_rel(&format!("{tag} r_a"), g.tip_radius(), ra, 1e-12);
    assert_rel(&format!("{tag} r_f"), g.root_radius(), rf, 1e-12);
    assert_rel(&format!("{tag} s"), g.tooth_thickness_reference(), s, 1e-12);
    assert_rel(&format!("{tag} s_a"), g.tip_thickness(), sa, 1e-10);
    assert_rel(
        &format!("{tag} p_b"),
        g.base_pitch(),
        std::f64::consts::PI * M * a.cos(),
        1e-12,
    );
    let undercut = h_ff - x > z as f64 * a.sin().powi(2) / 2.0;
    assert_eq!(g.is_undercut(), undercut, "{tag}");
    if !undercut {
        let d = r * a.sin() - (h_ff - x) * M / a.sin();
        assert_rel(
            &format!("{tag} r_Ff"),
            g.form_radius(),
            (rb * rb + d * d).sqrt(),
            1e-12,
        );
    }
    // Thickness at the reference circle via the involute function is s itself.
    assert_rel(
        &format!("{tag} s(r)"),
        g.tooth_thickness_at(r).unwrap(),
        s,
        1e-12,
    );
}

#[test]
fn shifted_and_25_degree_gears_follow_the_iso_formulas() {
    for &(z, x, a) in &[
        (21, 0.3, 20.0),
        (21, -0.3, 20.0),
        (42, 0.3, 20.0),
        (30, -0.3, 20.0),
        (21, 0.0, 25.0),
        (13, 0.4, 25.0),
        (60, -0.5, 25.0),
        (9, 0.5, 20.0),
    ] {
        check_against_formulas(z, x, a);
    }
}

#[test]
fn shifted_pair_has_the_iso_working_pressure_angle() {
    let (x1, x2) = (0.3, -0.1);
    let p = GearPair::new(gear(21, x1, 20.0), gear(42, x2, 20.0), PairSpec::default()).unwrap();
    let a = 20f64.to_radians();
    let inv_w = inv(a) + 2.0 * a.tan() * (x1 + x2) / 63.0;
    assert_rel("inv a_w", inv(p.working_pressure_angle()), inv_w, 1e-12);
    let aw = 126e-3 * a.cos() / p.working_pressure_angle().cos();
    assert_rel("a_w", p.centre_distance(), aw, 1e-12);
    assert!(p.backlash().abs() < 1e-12 * M, "backlash {}", p.backlash());
    let (rw1, rw2) = p.working_pitch_radii();
    assert_rel("r_w1 + r_w2", rw1 + rw2, aw, 1e-12);
    assert_rel("r_w2 / r_w1", rw2 / rw1, 2.0, 1e-12);
}

#[test]
fn twelve_teeth_are_undercut_and_twenty_one_are_not() {
    let g12 = gear(12, 0.0, 20.0);
    assert!(g12.is_undercut());
    assert!(!gear(21, 0.0, 20.0).is_undercut());
    // Shift that just avoids undercut for z = 12: x = h_FfP* - z sin^2 a / 2.
    let a = 20f64.to_radians();
    let x_min = BasicRack::default().form_height(a) - 12.0 * a.sin().powi(2) / 2.0;
    assert!(!gear(12, x_min + 1e-9, 20.0).is_undercut());
    assert!(gear(12, x_min - 1e-3, 20.0).is_undercut());
    // The undercut form radius lies above the base circle and below the form radius the uncut rack flank would give.
    assert!(g12.form_radius() > g12.base_radius());
    println!(
        "z12 undercut: r_b = {:.6} mm, r_Ff = {:.6} mm",
        g12.base_radius() * 1e3,
        g12.form_radius() * 1e3
    );
}

#[test]
fn impossible_gears_are_refused_naming_the_parameter() {
    let cases: Vec<(GearSpec, &str)> = vec![
        (GearSpec::new(0.0, 21), "module"),
        (GearSpec::new(f64::NAN, 21), "module"),
        (GearSpec::new(M, 3), "teeth"),
        (
            GearSpec::new(M, 21).with_pressure_angle_deg(9.0),
            "pressure_angle_deg",
        ),
        (
            GearSpec::new(M, 21).with_pressure_angle_deg(36.0),
            "pressure_angle_deg",
        ),
        (
            GearSpec::new(M, 10).with_profile_shift(1.2),
            "profile_shift",
        ),
        (
            GearSpec::new(M, 6).with_profile_shift(-1.0),
            "profile_shift",
        ),
        (
            GearSpec {
                rack: BasicRack {
                    root_radius: 0.9,
                    ..BasicRack::default()
                },
                ..GearSpec::new(M, 21)
            },
            "root_radius",
        ),
    ];
    for (spec, name) in cases {
        let e = Gear::new(spec).expect_err(name);
        println!("{e}");
        assert_eq!(e.name(), name);
        assert!(e.to_string().starts_with(name), "{e}");
    }
    assert_eq!(
        Gear::new(GearSpec::new(M, 3)).unwrap_err().to_string(),
        "teeth = 3: a spur gear needs at least 5 teeth"
    );
}

#[test]
fn thickness_outside_the_involute_is_refused() {
    let g = gear(21, 0.0, 20.0);
    assert!(g.tooth_thickness_at(g.base_radius() * 0.99).is_err());
    assert!(g.tooth_thickness_at(g.tip_radius() * 1.01).is_err());
    assert!((g.tooth_thickness_at(g.tip_radius()).unwrap() - g.tip_thickness()).abs() < 1e-15);
}
