//! Tooth outlines: involute points on the involute, fillet tangent to flank and root, simple polygons.

use gear::{polygon, Gear, GearSpec, PointKind, Sampling, Teeth};
use proptest::prelude::*;

const M: f64 = 4e-3;

fn gear(z: u32, x: f64) -> Gear {
    Gear::new(GearSpec::new(M, z).with_profile_shift(x)).expect("valid gear")
}

/// Largest deviation (m) of the outline's involute vertices from psi(r) = s/(2r) + inv a - inv a_r, formula
/// written out here.
fn involute_deviation(g: &Gear, teeth: Teeth) -> f64 {
    let o = g.outline(teeth, M).unwrap();
    let a = g.pressure_angle();
    let r = g.reference_radius();
    let s = g.tooth_thickness_reference();
    let tau = 2.0 * std::f64::consts::PI / g.teeth() as f64;
    let mut worst: f64 = 0.0;
    for (p, k) in o.outer.iter().zip(&o.kinds) {
        if *k != PointKind::Involute {
            continue;
        }
        let rho = p[0].hypot(p[1]);
        let ar = (g.base_radius() / rho).acos();
        let psi = s / (2.0 * r) + (a.tan() - a) - (ar.tan() - ar);
        // Angle from the nearest tooth centreline (tooth k at polar angle pi/2 + k tau).
        let polar = p[1].atan2(p[0]) - std::f64::consts::FRAC_PI_2;
        let off = polar - (polar / tau).round() * tau;
        worst = worst.max(rho * (off.abs() - psi).abs());
    }
    worst
}

#[test]
fn involute_vertices_lie_on_the_involute() {
    for (z, x) in [
        (21, 0.0),
        (42, 0.0),
        (12, 0.0),
        (21, 0.5),
        (30, -0.4),
        (200, 0.0),
    ] {
        let g = gear(z, x);
        let dev = involute_deviation(&g, Teeth::All);
        println!("z = {z}, x = {x}: largest involute deviation {dev:.3e} m");
        assert!(dev < 1e-6 * M, "z = {z}, x = {x}: {dev}");
    }
}

/// Direction change (degrees) at the fillet-to-involute junction of the right flank of tooth 0, sampled finely.
fn junction_kink_deg(g: &Gear) -> f64 {
    let o = g
        .outline_with(
            Teeth::Sector(1),
            M,
            &Sampling {
                points_per_flank: 4000,
            },
        )
        .unwrap();
    let i = o
        .kinds
        .iter()
        .position(|k| *k == PointKind::Involute)
        .unwrap();
    let (a, b, c) = (o.outer[i - 1], o.outer[i], o.outer[i + 1]);
    let t1 = (b[1] - a[1]).atan2(b[0] - a[0]);
    let t2 = (c[1] - b[1]).atan2(c[0] - b[0]);
    (t2 - t1).to_degrees().abs()
}

#[test]
fn fillet_meets_the_flank_tangentially_and_touches_the_root_circle() {
    for (z, x) in [
        (21, 0.0),
        (42, 0.0),
        (17, 0.1),
        (21, 0.5),
        (60, -0.5),
        (100, 0.0),
    ] {
        let g = gear(z, x);
        assert!(!g.is_undercut());
        let kink = junction_kink_deg(&g);
        let o = g
            .outline_with(
                Teeth::Sector(1),
                M,
                &Sampling {
                    points_per_flank: 4000,
                },
            )
            .unwrap();
        let first = o
            .kinds
            .iter()
            .position(|k| *k == PointKind::Fillet)
            .unwrap();
        let p = o.outer[first];
        let root_err = (p[0].hypot(p[1]) - g.root_radius()).abs();
        // Tangent to the root circle: the first fillet chord is perpendicular to the radius.
        let q = o.outer[first + 1];
        let (tx, ty) = (q[0] - p[0], q[1] - p[1]);
        let cos = (tx * p[0] + ty * p[1]) / (tx.hypot(ty) * p[0].hypot(p[1]));
        let root_angle = 90.0 - cos.acos().to_degrees();
        println!("z = {z}, x = {x}: kink {kink:.4} deg, root radius error {root_err:.2e} m, root tangency {root_angle:.4} deg");
        assert!(kink < 0.5, "kink {kink} deg");
        assert!(root_err < 1e-12, "root {root_err}");
        assert!(root_angle.abs() < 0.5, "root tangency {root_angle} deg");
    }
}

#[test]
fn undercut_fillet_cuts_into_the_involute() {
    let g = gear(12, 0.0);
    assert!(g.is_undercut());
    // The remaining involute starts above the base circle, with a corner where the trochoid crosses it.
    assert!(g.form_radius() > g.base_radius());
    let kink = junction_kink_deg(&g);
    println!(
        "z = 12 undercut: r_Ff - r_b = {:.4e} m, corner {kink:.2} deg",
        g.form_radius() - g.base_radius()
    );
    assert!(kink > 0.5);
    // Below the form radius the fillet lies inside the involute's extension (closer to the tooth centreline).
    let o = g
        .outline_with(
            Teeth::Sector(1),
            M,
            &Sampling {
                points_per_flank: 400,
            },
        )
        .unwrap();
    let mut inside = 0;
    for (p, k) in o.outer.iter().zip(&o.kinds) {
        let rho = p[0].hypot(p[1]);
        if *k == PointKind::Fillet && rho > g.base_radius() && p[0] > 0.0 {
            assert!(p[0].atan2(p[1]) < g.involute_half_angle(rho) + 1e-12);
            inside += 1;
        }
    }
    assert!(inside > 0);
    assert!(polygon::is_simple(&o.outer));
}

#[test]
fn whole_gear_and_sectors_are_simple_and_counter_clockwise() {
    let g = gear(21, 0.0);
    for teeth in [
        Teeth::All,
        Teeth::Sector(1),
        Teeth::Sector(2),
        Teeth::Sector(3),
        Teeth::Sector(20),
    ] {
        let o = g.outline(teeth, M).unwrap();
        assert!(polygon::is_simple(&o.outer), "{teeth:?}");
        assert!(polygon::signed_area(&o.outer) > 0.0);
        if let Some(b) = &o.bore {
            assert!(polygon::signed_area(b) < 0.0);
        }
    }
    assert!(g.outline(Teeth::Sector(21), M).is_err());
    assert!(g.outline(Teeth::Sector(0), M).is_err());
    assert!(g.outline(Teeth::All, g.root_radius()).is_err());
}

#[test]
fn sector_area_is_its_share_of_the_whole() {
    let g = gear(21, 0.0);
    let all = g.outline(Teeth::All, M).unwrap().area();
    let three = g.outline(Teeth::Sector(3), M).unwrap().area();
    let rel = (three * 7.0 - all).abs() / all;
    println!("3-tooth sector x 7 vs whole gear: relative difference {rel:.2e}");
    assert!(rel < 1e-4);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, max_global_rejects: 4096, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn outlines_are_simple_polygons(z in 6u32..=200, x in -0.6f64..1.2, sector in 1u32..4) {
        let made = Gear::new(GearSpec::new(M, z).with_profile_shift(x));
        prop_assume!(made.is_ok());
        let g = made.unwrap();
        let all = g.outline(Teeth::All, M).unwrap();
        prop_assert!(polygon::is_simple(&all.outer), "z = {}, x = {}", z, x);
        if sector < z {
            let s = g.outline(Teeth::Sector(sector), M).unwrap();
            prop_assert!(polygon::is_simple(&s.outer), "z = {}, x = {}, sector {}", z, x, sector);
        }
        prop_assert!(involute_deviation(&g, Teeth::Sector(1)) < 1e-6 * M);
    }
}

#[test]
fn flank_line_runs_from_root_to_tip_with_unit_frames() {
    use gear::Flank;
    for (z, x) in [(42, 0.0), (12, 0.0), (21, 0.4)] {
        let g = gear(z, x);
        let inset = 0.1e-3;
        let line = g.flank_line(Flank::Left, 201, inset);
        let right = g.flank_line(Flank::Right, 201, inset);
        assert_eq!(line.len(), 201);
        assert!((line[0].radius - g.root_radius()).abs() < 1e-12);
        assert!((line[200].radius - g.tip_radius()).abs() < 1e-12);
        let mut length = 0.0;
        for k in 0..line.len() {
            let p = &line[k];
            assert!((p.normal[0].hypot(p.normal[1]) - 1.0).abs() < 1e-12);
            assert!((p.tangent[0].hypot(p.tangent[1]) - 1.0).abs() < 1e-12);
            assert!((p.normal[0] * p.tangent[0] + p.normal[1] * p.tangent[1]).abs() < 1e-9);
            let d = (p.point[0] - p.surface[0]).hypot(p.point[1] - p.surface[1]);
            assert!((d - inset).abs() < 1e-15);
            // Left flank of tooth 0 is the mirror image of the right one.
            assert!(
                (p.surface[0] + right[k].surface[0]).abs() < 1e-15
                    && (p.surface[1] - right[k].surface[1]).abs() < 1e-15
            );
            // The inset point is inside the tooth.
            let o = g.outline(Teeth::Sector(1), M).unwrap();
            if k % 50 == 0 {
                assert!(o.contains(p.point), "z = {z}: {:?}", p.point);
            }
            if k > 0 {
                length += (p.surface[0] - line[k - 1].surface[0])
                    .hypot(p.surface[1] - line[k - 1].surface[1]);
                assert!(p.arc_length > line[k - 1].arc_length);
            }
        }
        // Chord sum of 200 steps against the arc length: equal to the chord error of the steps.
        let rel = (length - line[200].arc_length).abs() / length;
        println!(
            "z = {z}, x = {x}: flank length {:.6e} m, chord-sum difference {rel:.1e}",
            line[200].arc_length
        );
        assert!(rel < 1e-4);
        // On the involute part the surface point is the involute at its radius.
        for p in line.iter().filter(|p| p.radius > g.form_radius() + 1e-9) {
            let q = g.flank_point(Flank::Left, p.radius).unwrap();
            assert!((q[0] - p.surface[0]).hypot(q[1] - p.surface[1]) < 1e-12);
        }
    }
}
