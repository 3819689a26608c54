//! Graded surface-fitted particle models: layers from a fine surface spacing to the lattice spacing.

use gear::{graded_layer_spacings, Gear, GearSpec, Pose, Teeth};

const M: f64 = 4e-3;
const DX: f64 = 0.2e-3;

fn gear(z: u32) -> Gear {
    Gear::new(GearSpec::new(M, z)).unwrap()
}

fn pose() -> Pose {
    Pose {
        centre: [0.013, -0.002],
        rotation: 0.7,
    }
}

#[test]
fn layer_spacings_grow_by_at_most_the_grading_and_end_at_the_spacing() {
    let s = graded_layer_spacings(20e-6, DX, 1.2, 2).unwrap();
    // ln(10) / ln(1.2) = 12.6: 13 graded layers, then 2 at dx.
    assert_eq!(s.len(), 15);
    assert_eq!(s[0], 20e-6);
    for w in s.windows(2) {
        let r = w[1] / w[0];
        assert!((1.0..=1.2 + 1e-12).contains(&r), "{r}");
    }
    assert!((s[12] * 10f64.powf(1.0 / 13.0) - DX).abs() < 1e-15);
    assert_eq!(&s[13..], &[DX, DX]);
    assert_eq!(graded_layer_spacings(DX, DX, 1.2, 3).unwrap(), vec![DX; 3]);
    for (surface, grading, key) in [
        (0.0, 1.2, "surface_spacing"),
        (-1e-6, 1.2, "surface_spacing"),
        (f64::NAN, 1.2, "surface_spacing"),
        (0.3e-3, 1.2, "surface_spacing"),
        (20e-6, 1.0, "grading"),
        (20e-6, 2.5, "grading"),
        (20e-6, f64::NAN, "grading"),
    ] {
        let e = graded_layer_spacings(surface, DX, grading, 2).unwrap_err();
        assert!(e.to_string().contains(key), "{e}");
    }
}

/// The particle volumes add up to the exact area of the outline: whole gears and one-tooth sectors, two surface
/// spacings.
#[test]
fn graded_volumes_add_up_to_the_exact_area() {
    for (z, teeth) in [
        (21, Teeth::All),
        (42, Teeth::All),
        (21, Teeth::Sector(1)),
        (42, Teeth::Sector(3)),
    ] {
        let g = gear(z);
        let area = g.outline(teeth, M).unwrap().area();
        for surface in [40e-6, 20e-6] {
            let start = std::time::Instant::now();
            let p = g
                .particles_graded(teeth, M, 0.5e-3, DX, &pose(), surface, 1.2, 2, &[])
                .unwrap();
            let total: f64 = p.volumes.iter().sum();
            let rel = (total - area) / area;
            let fine = p.spacings.iter().filter(|&&s| s < DX).count();
            println!(
                "z = {z}, {teeth:?}, surface {surface:e}: {} particles ({fine} graded), area error {rel:+.2e}, {:.2} s",
                p.positions.len(),
                start.elapsed().as_secs_f64()
            );
            assert_eq!(p.volumes.len(), p.positions.len());
            assert_eq!(p.spacings.len(), p.positions.len());
            assert!(
                rel.abs() < 5e-3,
                "z = {z}, {teeth:?}: area error {rel:+.3e}"
            );
        }
    }
}
