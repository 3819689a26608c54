//! Particle models: lattice fill against the outline area, regions, surface flags, extrusion, exports.

use gear::export::{outline_csv, outline_svg, write_pdb};
use gear::{extrude, Gear, GearSpec, Pose, Region, Teeth};

const M: f64 = 4e-3;

fn gear(z: u32, x: f64) -> Gear {
    Gear::new(GearSpec::new(M, z).with_profile_shift(x)).unwrap()
}

#[test]
fn particle_area_matches_the_outline_area() {
    let pose = Pose {
        centre: [0.013, -0.002],
        rotation: 0.7,
    };
    for (z, x, teeth, dx) in [
        (21, 0.0, Teeth::Sector(1), 0.1e-3),
        (42, 0.0, Teeth::Sector(3), 0.2e-3),
        (21, 0.0, Teeth::All, 0.2e-3),
        (12, 0.0, Teeth::Sector(1), 0.05e-3),
        (21, 0.5, Teeth::Sector(2), 0.1e-3),
    ] {
        let g = gear(z, x);
        let area = g.outline(teeth, M).unwrap().area();
        let p = g.particles(teeth, M, 0.5e-3, dx, &pose).unwrap();
        let rel = (p.positions.len() as f64 * p.volume_per_particle - area).abs() / area;
        println!(
            "z = {z}, x = {x}, {teeth:?}, dx = {dx:e}: {} particles, area error {rel:.2e}",
            p.positions.len()
        );
        assert!(rel < 0.01, "{rel}");
        // Regions follow the radius from the placed centre.
        for (q, r) in p.positions.iter().zip(&p.region) {
            let rad = (q[0] - pose.centre[0]).hypot(q[1] - pose.centre[1]);
            match r {
                Region::Tooth => assert!(rad > g.root_radius()),
                Region::RimCut => assert!(rad < g.root_radius() - M + 0.5e-3),
                Region::Rim => assert!(
                    rad <= g.root_radius() + 1e-12 && rad >= g.root_radius() - M + 0.5e-3 - 1e-12
                ),
            }
        }
        assert!(
            p.region.contains(&Region::Tooth)
                && p.region.contains(&Region::Rim)
                && p.region.contains(&Region::RimCut)
        );
    }
}

#[test]
fn lattice_has_a_node_at_the_centre_and_surface_flags_mark_missing_neighbours() {
    let g = gear(21, 0.0);
    let dx = 0.25e-3;
    let pose = Pose {
        centre: [0.001, 0.002],
        rotation: 0.0,
    };
    let p = g.particles(Teeth::All, M, 0.0, dx, &pose).unwrap();
    let key = |q: &[f64; 2]| {
        (
            ((q[0] - pose.centre[0]) / dx).round() as i64,
            ((q[1] - pose.centre[1]) / dx).round() as i64,
        )
    };
    let set: std::collections::HashSet<(i64, i64)> = p.positions.iter().map(key).collect();
    for (k, q) in p.positions.iter().enumerate() {
        let (i, j) = key(q);
        assert!(((q[0] - pose.centre[0]) / dx - i as f64).abs() < 1e-9);
        assert!(((q[1] - pose.centre[1]) / dx - j as f64).abs() < 1e-9);
        let missing = [(i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)]
            .iter()
            .any(|k| !set.contains(k));
        assert_eq!(p.on_surface[k], missing, "particle {k}");
    }
    assert!(!p.region.contains(&Region::RimCut));
    // The bore is empty: no particle inside r_i.
    let r_i = g.root_radius() - M;
    assert!(p
        .positions
        .iter()
        .all(|q| (q[0] - pose.centre[0]).hypot(q[1] - pose.centre[1]) >= r_i - 1e-12));
}

#[test]
fn surface_flags_follow_the_lattice_neighbours_everywhere() {
    let g = gear(21, 0.0);
    let dx = 0.1e-3;
    let p = g
        .particles(Teeth::Sector(1), M, 1e-3, dx, &Pose::default())
        .unwrap();
    let key = |q: &[f64; 2]| ((q[0] / dx).round() as i64, (q[1] / dx).round() as i64);
    let set: std::collections::HashSet<(i64, i64)> = p.positions.iter().map(key).collect();
    for (q, s) in p.positions.iter().zip(&p.on_surface) {
        let (i, j) = key(q);
        let missing = [(i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)]
            .iter()
            .any(|k| !set.contains(k));
        assert_eq!(*s, missing);
    }
}

#[test]
fn coarse_spacing_is_refused_naming_spacing() {
    let g = gear(21, 0.0);
    let e = g
        .particles(Teeth::Sector(1), M, 0.0, 1e-3, &Pose::default())
        .unwrap_err();
    println!("{e}");
    assert_eq!(e.name(), "spacing");
    assert!(e.to_string().contains("0.7007 mm"));
    assert!(g
        .particles(
            Teeth::Sector(1),
            M,
            0.0,
            g.tip_thickness() / 4.0,
            &Pose::default()
        )
        .is_ok());
    assert_eq!(
        g.particles(Teeth::Sector(1), M, 2.0 * M, 0.2e-3, &Pose::default())
            .unwrap_err()
            .name(),
        "hold_depth"
    );
}

#[test]
fn extruded_volume_matches_area_times_face_width() {
    let g = gear(21, 0.0);
    let dx = 0.25e-3;
    let face = 10e-3;
    let p2 = g
        .particles(Teeth::Sector(1), M, 0.5e-3, dx, &Pose::default())
        .unwrap();
    let p3 = extrude(&p2, face, dx).unwrap();
    let volume = g.outline(Teeth::Sector(1), M).unwrap().area() * face;
    let rel = (p3.positions.len() as f64 * p3.volume_per_particle - volume).abs() / volume;
    println!(
        "3D: {} particles, volume error {rel:.2e}",
        p3.positions.len()
    );
    assert!(rel < 0.01);
    assert_eq!(p3.positions.len(), 40 * p2.positions.len());
    let zs: Vec<f64> = p3.positions.iter().map(|q| q[2]).collect();
    let (zmin, zmax) = zs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &z| {
            (a.min(z), b.max(z))
        });
    assert!(
        (zmin + face / 2.0 - dx / 2.0).abs() < 1e-15
            && (zmax - face / 2.0 + dx / 2.0).abs() < 1e-15
    );
    assert!(p3
        .positions
        .iter()
        .zip(&p3.on_surface)
        .all(|(q, s)| (q[2] - zmin).abs() >= 1e-12 || *s));
    assert!(extrude(&p2, 0.0, dx).is_err());
}

#[test]
fn csv_is_a_closed_counter_clockwise_polygon() {
    let g = gear(21, 0.0);
    let o = g.outline(Teeth::All, M).unwrap();
    let csv = outline_csv(&o);
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("x_m,y_m"));
    let pts: Vec<[f64; 2]> = lines
        .map(|l| {
            let mut it = l.split(',').map(|v| v.parse::<f64>().unwrap());
            [it.next().unwrap(), it.next().unwrap()]
        })
        .collect();
    assert_eq!(pts.first(), pts.last());
    assert!(gear::polygon::is_simple(&pts[..pts.len() - 1]));
    assert!(gear::polygon::signed_area(&pts) > 0.0);
}

#[test]
fn svg_has_the_outline_and_labelled_circles() {
    let g = gear(21, 0.0);
    let svg = outline_svg(&g, &g.outline(Teeth::All, M).unwrap());
    assert!(svg.starts_with("<?xml"));
    assert_eq!(svg.matches("<circle").count(), 4);
    for label in [
        "reference d = 84.000 mm",
        "base d = 78.934 mm",
        "tip d = 92.000 mm",
        "root d = 74.000 mm",
    ] {
        assert!(svg.contains(label), "{label}");
    }
    assert!(svg.contains("viewBox"));
}

#[test]
fn pdb_records_have_the_fixed_columns() {
    let g = gear(21, 0.0);
    let p = g
        .particles(Teeth::Sector(1), M, 0.5e-3, 0.2e-3, &Pose::default())
        .unwrap();
    let pos: Vec<[f64; 3]> = p.positions.iter().map(|q| [q[0], q[1], 0.0]).collect();
    let mut buf = Vec::new();
    write_pdb(&mut buf, "test", &pos, &p.region, &p.on_surface).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let atoms: Vec<&str> = text.lines().filter(|l| l.starts_with("HETATM")).collect();
    assert_eq!(atoms.len(), pos.len());
    assert!(text.contains("REMARK") && text.contains("MILLIMETRES"));
    for (k, l) in atoms.iter().enumerate().take(500) {
        assert_eq!(l.len(), 80, "{l:?}");
        assert_eq!(l[6..11].trim().parse::<usize>().unwrap(), k + 1);
        let x: f64 = l[30..38].trim().parse().unwrap();
        let y: f64 = l[38..46].trim().parse().unwrap();
        assert!((x - pos[k][0] * 1e3).abs() < 6e-4 && (y - pos[k][1] * 1e3).abs() < 6e-4);
        let el = l[76..78].trim();
        assert_eq!(el, gear::export::pdb_element(p.region[k]));
    }
    let far = vec![[20.0, 0.0, 0.0]];
    assert!(write_pdb(Vec::new(), "far", &far, &[Region::Rim], &[false]).is_err());
}
