//! Gear pairs in mesh: flanks touching at the contact, backlash and gap measured on the placed geometry.

use gear::{
    polygon, ContactPoint, Flank, Gear, GearPair, GearSpec, PairSpec, Placement, Pose, Sampling,
    Teeth,
};

const M: f64 = 4e-3;

fn gear(z: u32, x: f64) -> Gear {
    Gear::new(GearSpec::new(M, z).with_profile_shift(x)).unwrap()
}

fn pair(x1: f64, x2: f64, spec: PairSpec) -> GearPair {
    GearPair::new(gear(21, x1), gear(42, x2), spec).unwrap()
}

/// Exact involute points of `flank` of tooth `tooth` within `half_width` (m) of radius `around`, placed by `pose`.
fn flank_samples(
    g: &Gear,
    flank: Flank,
    tooth: i32,
    around: f64,
    half_width: f64,
    n: usize,
    pose: &Pose,
) -> Vec<[f64; 2]> {
    let lo = (around - half_width).max(g.form_radius());
    let hi = (around + half_width).min(g.tip_radius());
    let turn = Pose {
        centre: [0.0, 0.0],
        rotation: tooth as f64 * 2.0 * std::f64::consts::PI / g.teeth() as f64,
    };
    (0..n)
        .map(|k| {
            pose.apply(
                turn.apply(
                    g.flank_point(flank, lo + (hi - lo) * k as f64 / (n - 1) as f64)
                        .unwrap(),
                ),
            )
        })
        .collect()
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Deepest penetration of any vertex of `a` into polygon `b` (0 if none is inside).
fn penetration(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let mut worst: f64 = 0.0;
    for &p in a {
        if polygon::contains(b, p) {
            let d = (0..b.len())
                .map(|i| polygon::point_segment_distance(p, b[i], b[(i + 1) % b.len()]))
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(d);
        }
    }
    worst
}

fn placed_outline(g: &Gear, teeth: Teeth, sampling: &Sampling, pose: &Pose) -> Vec<[f64; 2]> {
    g.outline_with(teeth, M, sampling)
        .unwrap()
        .transformed(pose)
        .outer
}

#[test]
fn flanks_touch_at_the_pitch_point_without_overlap() {
    for (x1, x2) in [(0.0, 0.0), (0.3, -0.1), (0.5, 0.2)] {
        let p = pair(x1, x2, PairSpec::default());
        let pl = p.place(ContactPoint::Pitch, 0.0).unwrap();
        let c = pl.contact_point;
        let r1 = c[0].hypot(c[1]);
        let r2 = (c[0] - p.centre_distance()).hypot(c[1]);
        assert!(
            (r1 - p.working_pitch_radii().0).abs() < 1e-12 && c[1].abs() < 1e-12,
            "pitch point {c:?}"
        );
        // Exact flank points 1e-7 m apart around the contact: chord errors are below 1e-13 m there.
        let a = flank_samples(p.driver(), pl.driver_flank, 0, r1, 5e-5, 1001, &pl.driver);
        let b = flank_samples(p.driven(), pl.driven_flank, 0, r2, 5e-5, 1001, &pl.driven);
        let d = polygon::polyline_distance(&a, &b);
        let on1 = dist(
            pl.driver
                .apply(p.driver().flank_point(Flank::Left, r1).unwrap()),
            c,
        );
        let on2 = dist(
            pl.driven
                .apply(p.driven().flank_point(Flank::Left, r2).unwrap()),
            c,
        );
        let s = Sampling::default();
        let oa = placed_outline(p.driver(), Teeth::Sector(3), &s, &pl.driver);
        let ob = placed_outline(p.driven(), Teeth::Sector(3), &s, &pl.driven);
        let pen = penetration(&oa, &ob).max(penetration(&ob, &oa));
        println!("x = {x1}/{x2}: flank distance {d:.2e} m, contact on flanks {on1:.1e}/{on2:.1e} m, penetration {pen:.2e} m");
        assert!(d < 1e-9, "distance {d}");
        assert!(on1 < 1e-12 && on2 < 1e-12);
        assert!(pen <= 1e-9, "penetration {pen}");
    }
}

#[test]
fn flanks_touch_anywhere_on_the_path_of_contact() {
    let p = pair(0.0, 0.0, PairSpec::default());
    let (lo, hi) = p.roll_angle_range();
    for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
        let pl = p
            .place(ContactPoint::RollAngle(lo + (hi - lo) * t), 0.0)
            .unwrap();
        let s = Sampling::default();
        let oa = placed_outline(p.driver(), Teeth::Sector(3), &s, &pl.driver);
        let ob = placed_outline(p.driven(), Teeth::Sector(3), &s, &pl.driven);
        let pen = penetration(&oa, &ob).max(penetration(&ob, &oa));
        assert!(pen <= 1e-9, "t = {t}: penetration {pen}");
        // Inside the path (away from the tips) the exact flanks meet at the contact point.
        if (0.1..0.9).contains(&t) {
            let c = pl.contact_point;
            let r1 = dist(c, pl.driver.centre);
            let r2 = dist(c, pl.driven.centre);
            let a = flank_samples(p.driver(), pl.driver_flank, 0, r1, 5e-5, 1001, &pl.driver);
            let b = flank_samples(p.driven(), pl.driven_flank, 0, r2, 5e-5, 1001, &pl.driven);
            let d = polygon::polyline_distance(&a, &b);
            assert!(d < 1e-9, "t = {t}: flank distance {d}");
        }
    }
    assert!(p.place(ContactPoint::RollAngle(hi + 1e-3), 0.0).is_err());
    assert!(p.place(ContactPoint::RollAngle(lo - 1e-3), 0.0).is_err());
    // The path of contact runs from the driven's tip circle to the driver's.
    let loa = p.line_of_action();
    let o2 = [p.centre_distance(), 0.0];
    assert!((dist(loa.start, o2) - p.driven().tip_radius()).abs() < 1e-12);
    assert!((dist(loa.end, [0.0, 0.0]) - p.driver().tip_radius()).abs() < 1e-12);
}

/// Where the line through `c` along `dir` crosses the exact flank (bisection on the radius).
fn crossing(g: &Gear, flank: Flank, pose: &Pose, c: [f64; 2], dir: [f64; 2]) -> [f64; 2] {
    let f = |r: f64| {
        let q = pose.apply(g.flank_point(flank, r).unwrap());
        dir[0] * (q[1] - c[1]) - dir[1] * (q[0] - c[0])
    };
    let (mut lo, mut hi) = (g.form_radius(), g.tip_radius());
    let flo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (flo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    pose.apply(g.flank_point(flank, lo).unwrap())
}

#[test]
fn gap_is_the_flank_distance_along_the_line_of_action() {
    let p = pair(0.0, 0.0, PairSpec::default());
    for g in [0.0, 1e-6, 2e-5, 1e-4] {
        let pl = p.place(ContactPoint::Pitch, g).unwrap();
        let (c, n) = (pl.contact_point, pl.line_of_action);
        let a = crossing(p.driver(), Flank::Left, &pl.driver, c, n);
        let b = crossing(p.driven(), Flank::Left, &pl.driven, c, n);
        let measured = (b[0] - a[0]) * n[0] + (b[1] - a[1]) * n[1];
        println!(
            "gap {g:e}: measured {measured:.6e} m, error {:.1e}",
            (measured - g).abs()
        );
        assert!((measured - g).abs() < 1e-12, "gap {g}: measured {measured}");
    }
}

/// Whether the driver, turned back by `delta`, overlaps the driven on the coast side: exact samples of the driver's
/// tooth-1 right flank inside the driven tooth-0 polygon, or of the driven's tooth-0 right flank inside the driver's.
fn coast_overlap(
    p: &GearPair,
    pl: &Placement,
    delta: f64,
    polys: &(Vec<[f64; 2]>, Vec<[f64; 2]>),
) -> bool {
    let driver_pose = Pose {
        rotation: pl.driver.rotation - delta,
        ..pl.driver
    };
    let (g1, g2) = (p.driver(), p.driven());
    let mid1 = 0.5 * (g1.form_radius() + g1.tip_radius());
    let mid2 = 0.5 * (g2.form_radius() + g2.tip_radius());
    let a = flank_samples(g1, Flank::Right, 1, mid1, 1.0, 1500, &driver_pose);
    let b = flank_samples(g2, Flank::Right, 0, mid2, 1.0, 1500, &pl.driven);
    let inv = Pose {
        centre: [0.0, 0.0],
        rotation: -delta,
    };
    let driver_poly: Vec<[f64; 2]> = polys.0.iter().map(|&q| inv.apply(q)).collect();
    a.iter().any(|&q| polygon::contains(&polys.1, q))
        || b.iter().any(|&q| polygon::contains(&driver_poly, q))
}

/// Driver rotation (times the working pitch radius) that closes the coast side, by bisection on overlap.
fn measured_backlash(p: &GearPair) -> f64 {
    let pl = p.place(ContactPoint::Pitch, 0.0).unwrap();
    let s = Sampling {
        points_per_flank: 1500,
    };
    let polys = (
        placed_outline(p.driver(), Teeth::Sector(3), &s, &pl.driver),
        placed_outline(p.driven(), Teeth::Sector(1), &s, &pl.driven),
    );
    let r_w1 = p.working_pitch_radii().0;
    let (mut lo, mut hi) = (0.0, 3.0 * p.backlash().max(1e-6) / r_w1);
    assert!(!coast_overlap(p, &pl, lo, &polys) || p.backlash() == 0.0);
    assert!(coast_overlap(p, &pl, hi, &polys));
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if coast_overlap(p, &pl, mid, &polys) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi) * r_w1
}

#[test]
fn requested_backlash_opens_the_coast_side_by_that_much() {
    let j = 1e-4;
    let p = pair(
        0.0,
        0.0,
        PairSpec {
            centre_distance: None,
            backlash: j,
        },
    );
    assert!((p.backlash() - j).abs() < 1e-15, "{}", p.backlash());
    let m = measured_backlash(&p);
    println!(
        "requested {j:e} m: measured {m:.6e} m, error {:.2e} m",
        (m - j).abs()
    );
    assert!((m - j).abs() < 1e-8);
}

#[test]
fn larger_centre_distance_adds_backlash() {
    let base = pair(0.0, 0.0, PairSpec::default());
    let a = base.centre_distance() + 50e-6;
    let p = pair(
        0.0,
        0.0,
        PairSpec {
            centre_distance: Some(a),
            backlash: 2e-5,
        },
    );
    // Small-change estimate: j ~ requested + 2 da tan a_w.
    let estimate = 2e-5 + 2.0 * 50e-6 * 20f64.to_radians().tan();
    assert!(
        (p.backlash() - estimate).abs() < 1e-6,
        "{} vs {estimate}",
        p.backlash()
    );
    let m = measured_backlash(&p);
    println!(
        "a_w + 50 um, j 20 um: backlash() {:.6e} m, measured {m:.6e} m, error {:.2e} m",
        p.backlash(),
        (m - p.backlash()).abs()
    );
    assert!((m - p.backlash()).abs() < 1e-8);
}

#[test]
fn impossible_pairs_are_refused() {
    let g = |z, x| gear(z, x);
    let other = Gear::new(GearSpec::new(5e-3, 42)).unwrap();
    assert_eq!(
        GearPair::new(g(21, 0.0), other, PairSpec::default())
            .unwrap_err()
            .name(),
        "module"
    );
    let too_close = PairSpec {
        centre_distance: Some(125.9e-3),
        backlash: 0.0,
    };
    assert_eq!(
        GearPair::new(g(21, 0.0), g(42, 0.0), too_close)
            .unwrap_err()
            .name(),
        "center_distance"
    );
    let far = PairSpec {
        centre_distance: Some(132e-3),
        backlash: 0.0,
    };
    assert_eq!(
        GearPair::new(g(21, 0.0), g(42, 0.0), far)
            .unwrap_err()
            .name(),
        "contact_ratio"
    );
    // A 12-tooth undercut pinion against a large wheel: the wheel's tip reaches below the pinion's form radius.
    let e = GearPair::new(g(12, 0.0), g(80, 0.0), PairSpec::default()).unwrap_err();
    println!("{e}");
    assert_eq!(e.name(), "profile_shift");
    assert_eq!(
        GearPair::new(
            g(21, 0.0),
            g(42, 0.0),
            PairSpec {
                centre_distance: None,
                backlash: -1e-6
            }
        )
        .unwrap_err()
        .name(),
        "backlash"
    );
}
