//! The potential-energy mesh stiffness against its own formulas, ISO 6336-1 and the geometry of the mesh.

use gear::mesh_stiffness::{
    fillet_foundations, mesh_cycle, mesh_stiffness, tooth_pair_stiffness, ContactCompliance,
    MeshStiffnessParams, PlaneModel, FILLET_ROOT_HALF_ANGLE_RANGE,
};
use gear::{Gear, GearPair, GearSpec, PairSpec};
use std::f64::consts::PI;

/// The paper's steel (Imin & Geni 2014).
const YOUNG: f64 = 206e9;
const POISSON: f64 = 0.3;
/// r_f / r_int of the bodies in these tests: a bore of half the root radius, inside Sainsot's 1.4..7.
const RIM_RATIO: f64 = 2.0;
/// 1 N/(mm um) in N/m per metre of face width.
const N_PER_MM_UM: f64 = 1e9;
/// The mesh analysis' line load W = F_t / b at the reference circle, N/m.
const LINE_LOAD: f64 = 200e3;

/// The normal load along the line of action per unit face width of `LINE_LOAD`: W r_1 / r_b1.
fn normal_load(p: &GearPair) -> f64 {
    LINE_LOAD * p.driver().reference_radius() / p.driver().base_radius()
}

fn pair(m: f64, z: [u32; 2], x: [f64; 2], alpha_deg: f64) -> GearPair {
    let gear = |k: usize| {
        Gear::new(
            GearSpec::new(m, z[k])
                .with_profile_shift(x[k])
                .with_pressure_angle_deg(alpha_deg),
        )
        .unwrap()
    };
    GearPair::new(gear(0), gear(1), PairSpec::default()).unwrap()
}

/// The paper's pair: m = 4 mm, z = 21 / 42, no shift, 20 deg, ISO 53 profile A (1, 1.25, 0.38).
fn paper_pair() -> GearPair {
    pair(4e-3, [21, 42], [0.0, 0.0], 20.0)
}

/// A shifted pair at 22.5 deg: m = 3 mm, z = 19 / 31, x = +0.25 / -0.1.
fn second_pair() -> GearPair {
    pair(3e-3, [19, 31], [0.25, -0.1], 22.5)
}

fn params(p: &GearPair) -> MeshStiffnessParams {
    MeshStiffnessParams::new(
        YOUNG,
        POISSON,
        [
            p.driver().root_radius() / RIM_RATIO,
            p.driven().root_radius() / RIM_RATIO,
        ],
        normal_load(p),
    )
}

fn pitch_point(p: &GearPair) -> f64 {
    p.working_pressure_angle().tan()
}

/// ISO 6336-1 theoretical single stiffness c'th = 1 / q', N/m^2, with q' = C1 + C2/z1 + C3/z2 + C4 x1 + C5 x1/z1
/// + C6 x2 + C7 x2/z2 + C8 x1^2 + C9 x2^2 in mm um / N (valid for x1 >= x2, -0.5 <= x1 + x2 <= 2).
fn iso_theoretical_single_stiffness(z: [u32; 2], x: [f64; 2]) -> f64 {
    let c = [
        0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182,
    ];
    let (z1, z2) = (z[0] as f64, z[1] as f64);
    let q = c[0]
        + c[1] / z1
        + c[2] / z2
        + c[3] * x[0]
        + c[4] * x[0] / z1
        + c[5] * x[1]
        + c[6] * x[1] / z2
        + c[7] * x[0] * x[0]
        + c[8] * x[1] * x[1];
    N_PER_MM_UM / q
}

#[test]
fn yang_and_suns_hertz_stiffness_is_pi_e_over_four_one_minus_nu_squared() {
    let p = paper_pair();
    let strain = MeshStiffnessParams {
        contact: ContactCompliance::YangSun,
        ..params(&p)
    };
    let k = tooth_pair_stiffness(&p, pitch_point(&p), &strain).unwrap();
    let want = PI * YOUNG / (4.0 * (1.0 - POISSON * POISSON));
    assert!((k.k_h - want).abs() <= 1e-15 * want, "{} vs {want}", k.k_h);
    let stress = MeshStiffnessParams {
        plane: PlaneModel::PlaneStress,
        ..strain
    };
    let want = PI * YOUNG / 4.0;
    assert!((stress.hertz_stiffness() - want).abs() <= 1e-15 * want);
}

#[test]
fn double_contact_lasts_the_contact_ratio_less_one_of_a_base_pitch() {
    for p in [paper_pair(), second_pair()] {
        let cycle = mesh_cycle(&p, 1000, &params(&p)).unwrap();
        let eps = p.contact_ratio();
        println!(
            "eps_alpha {eps:.4}: double contact {:.4}, mean pairs {:.4}",
            cycle.double_contact_fraction, cycle.mean_pairs_in_contact
        );
        assert!((cycle.double_contact_fraction - (eps - 1.0)).abs() < 0.01);
        assert!((cycle.mean_pairs_in_contact - eps).abs() < 0.01);
    }
}

#[test]
fn the_fillet_foundation_makes_the_pair_about_twice_as_compliant() {
    for p in [paper_pair(), second_pair()] {
        let with = params(&p);
        let without = MeshStiffnessParams {
            fillet_foundation: false,
            ..with
        };
        let k_with = tooth_pair_stiffness(&p, pitch_point(&p), &with).unwrap();
        let k_without = tooth_pair_stiffness(&p, pitch_point(&p), &without).unwrap();
        let ratio = k_without.k_total / k_with.k_total;
        println!("without / with the foundation at the pitch point: {ratio:.3}");
        assert!((1.6..2.6).contains(&ratio), "ratio {ratio}");
        assert!(k_without.driver.k_f.is_infinite() && !k_without.fillet_extrapolated);
    }
}

#[test]
fn single_pair_stiffness_at_the_pitch_point_is_within_30_percent_of_iso_theory() {
    for (p, z, x) in [
        (paper_pair(), [21, 42], [0.0, 0.0]),
        (second_pair(), [19, 31], [0.25, -0.1]),
    ] {
        let cycle = mesh_cycle(&p, 200, &params(&p)).unwrap();
        let iso = iso_theoretical_single_stiffness(z, x);
        let k = cycle.single_pair_at_pitch;
        println!(
            "z {z:?}: single pair at pitch {:.3}, ISO c'th {:.3} N/(mm um), {:+.1}%",
            k / N_PER_MM_UM,
            iso / N_PER_MM_UM,
            100.0 * (k / iso - 1.0)
        );
        assert!((k / iso - 1.0).abs() < 0.3);
        // Published Sainsot-type models of steel spur gears, module 3-5, z 20-40: 1.0-1.8e10 N/m^2.
        assert!((1.0e10..1.8e10).contains(&k), "{k}");
    }
}

#[test]
fn doubling_the_quadrature_points_changes_nothing_beyond_1e_6() {
    for p in [paper_pair(), second_pair()] {
        let (lo, hi) = p.roll_angle_range();
        let coarse = params(&p);
        let fine = MeshStiffnessParams {
            quadrature_points: 2 * coarse.quadrature_points,
            ..coarse
        };
        for phi in [lo, 0.5 * (lo + hi), pitch_point(&p), hi] {
            let a = tooth_pair_stiffness(&p, phi, &coarse).unwrap();
            let b = tooth_pair_stiffness(&p, phi, &fine).unwrap();
            let rel = |u: f64, v: f64| ((u - v) / v).abs();
            for (u, v) in [
                (a.k_total, b.k_total),
                (a.driver.k_b, b.driver.k_b),
                (a.driven.k_b, b.driven.k_b),
                (a.driver.k_s, b.driver.k_s),
                (a.driven.k_a, b.driven.k_a),
            ] {
                assert!(rel(u, v) < 1e-6, "roll {phi}: {u} vs {v}");
            }
        }
    }
}

#[test]
fn single_pair_stiffness_is_smooth_and_greatest_near_the_pitch_point() {
    for p in [paper_pair(), second_pair()] {
        let pr = params(&p);
        let (lo, hi) = p.roll_angle_range();
        let n = 200;
        let k: Vec<f64> = (0..=n)
            .map(|i| {
                let phi = lo + (hi - lo) * i as f64 / n as f64;
                tooth_pair_stiffness(&p, phi, &pr).unwrap().k_total
            })
            .collect();
        // Smooth: steps of 1/200 of the path change k by well under 1%, and so do the changes of the steps.
        for w in k.windows(3) {
            assert!((w[1] - w[0]).abs() < 0.01 * w[1]);
            assert!((w[2] - 2.0 * w[1] + w[0]).abs() < 1e-3 * w[1]);
        }
        let (argmax, _) =
            k.iter().enumerate().fold(
                (0, 0.0),
                |best, (i, &v)| if v > best.1 { (i, v) } else { best },
            );
        let at_max = lo + (hi - lo) * argmax as f64 / n as f64;
        let base_pitch = 2.0 * PI / p.driver().teeth() as f64;
        println!(
            "greatest single-pair stiffness at roll {at_max:.4}, pitch point {:.4} ({:+.3} base pitches)",
            pitch_point(&p),
            (at_max - pitch_point(&p)) / base_pitch
        );
        assert!((at_max - pitch_point(&p)).abs() < 0.25 * base_pitch);
        // The softest pairs are at the ends of the path, where one tooth is loaded at its tip.
        assert!(k[0] < 0.8 * k[argmax] && k[n] < 0.8 * k[argmax]);
    }
}

#[test]
fn identical_gears_stiffen_symmetrically_about_the_pitch_point() {
    // Exchanging driver and driven maps roll angle pitch + d onto pitch - d.
    let p = pair(4e-3, [30, 30], [0.1, 0.1], 20.0);
    let pr = params(&p);
    let (lo, hi) = p.roll_angle_range();
    let mid = pitch_point(&p);
    assert!((mid - 0.5 * (lo + hi)).abs() < 1e-12);
    for f in [0.1, 0.3, 0.5, 0.9] {
        let d = f * (hi - mid);
        let a = tooth_pair_stiffness(&p, mid + d, &pr).unwrap();
        let b = tooth_pair_stiffness(&p, mid - d, &pr).unwrap();
        let close = |u: f64, v: f64| (u - v).abs() < 1e-9 * v;
        assert!(
            close(a.k_total, b.k_total),
            "{} vs {}",
            a.k_total,
            b.k_total
        );
        assert!(close(a.driver.k_b, b.driven.k_b) && close(a.driver.k_f, b.driven.k_f));
        assert!(close(a.driver.k_s, b.driven.k_s) && close(a.driver.k_a, b.driven.k_a));
    }
}

/// Pairs in contact act in parallel: a position in double contact is stiffer than its first pair alone by more
/// than half again (the second pair is of like stiffness) and shares the load; in single contact the mesh is the
/// one pair. The least stiff position of the cycle is in single contact, the stiffest in double contact.
#[test]
fn pairs_in_contact_act_in_parallel() {
    let p = paper_pair();
    let pr = params(&p);
    let cycle = mesh_cycle(&p, 100, &pr).unwrap();
    for m in &cycle.positions {
        let single = tooth_pair_stiffness(&p, m.roll_angle, &pr).unwrap().k_total;
        if m.pairs_in_contact == 1 {
            assert_eq!(m.k_mesh, single);
        } else {
            assert!(m.load_share_first < 1.0 && m.k_mesh > 1.5 * single);
        }
    }
    let at = |k: f64| cycle.positions.iter().find(|m| m.k_mesh == k).unwrap();
    assert_eq!(at(cycle.min).pairs_in_contact, 1);
    assert_eq!(at(cycle.max).pairs_in_contact, 2);
}

#[test]
fn plane_stress_is_softer_than_plane_strain_by_less_than_one_minus_nu_squared() {
    // Every term but shear scales with E' = E / (1 - nu^2) in plane strain.
    let p = paper_pair();
    let strain = params(&p);
    let stress = MeshStiffnessParams {
        plane: PlaneModel::PlaneStress,
        ..strain
    };
    let a = tooth_pair_stiffness(&p, pitch_point(&p), &strain).unwrap();
    let b = tooth_pair_stiffness(&p, pitch_point(&p), &stress).unwrap();
    let ratio = b.k_total / a.k_total;
    assert!(ratio > 1.0 - POISSON * POISSON && ratio < 1.0, "{ratio}");
    assert_eq!(a.driver.k_s, b.driver.k_s);
    let scale = 1.0 - POISSON * POISSON;
    assert!((b.driver.k_b / a.driver.k_b - scale).abs() < 1e-14);
    assert!((b.driven.k_f / a.driven.k_f - scale).abs() < 1e-14);
}

#[test]
fn a_body_held_further_from_the_teeth_is_softer() {
    let p = paper_pair();
    let mut last = f64::INFINITY;
    for h_f in [1.4, 2.0, 3.0, 5.0, 7.0] {
        let pr = MeshStiffnessParams::new(
            YOUNG,
            POISSON,
            [
                p.driver().root_radius() / h_f,
                p.driven().root_radius() / h_f,
            ],
            normal_load(&p),
        );
        let k = tooth_pair_stiffness(&p, pitch_point(&p), &pr)
            .unwrap()
            .k_total;
        assert!(k < last, "h_f = {h_f}: {k} not below {last}");
        last = k;
    }
}

#[test]
fn a_root_half_angle_outside_sainsots_fit_is_flagged() {
    // z = 21: theta_f about 0.14 rad, above the fit's 0.12; z = 30 / 40 lie inside.
    let paper = paper_pair();
    let f = fillet_foundations(&paper, &params(&paper)).unwrap();
    assert!(f[0].root_half_angle > FILLET_ROOT_HALF_ANGLE_RANGE.1 && !f[0].within_fit);
    assert!(f[1].within_fit);
    let k = tooth_pair_stiffness(&paper, pitch_point(&paper), &params(&paper)).unwrap();
    assert!(k.fillet_extrapolated);
    let p = pair(4e-3, [30, 40], [0.0, 0.0], 20.0);
    let k = tooth_pair_stiffness(&p, pitch_point(&p), &params(&p)).unwrap();
    assert!(!k.fillet_extrapolated);
}

#[test]
fn inputs_outside_the_model_are_refused_with_their_name() {
    let p = paper_pair();
    let pr = params(&p);
    let (lo, hi) = p.roll_angle_range();
    for phi in [lo - 1e-3, hi + 1e-3, f64::NAN] {
        let e = tooth_pair_stiffness(&p, phi, &pr).unwrap_err();
        assert_eq!(e.name(), "roll_angle");
        assert_eq!(
            mesh_stiffness(&p, phi, &pr).unwrap_err().name(),
            "roll_angle"
        );
    }
    let named = |q: MeshStiffnessParams| tooth_pair_stiffness(&p, hi, &q).unwrap_err().name();
    assert_eq!(
        named(MeshStiffnessParams {
            young_modulus: 0.0,
            ..pr
        }),
        "young_modulus"
    );
    assert_eq!(
        named(MeshStiffnessParams {
            poisson_ratio: 0.5,
            ..pr
        }),
        "poisson_ratio"
    );
    assert_eq!(
        named(MeshStiffnessParams {
            inner_radii: [p.driver().root_radius(), 0.01],
            ..pr
        }),
        "inner_radius"
    );
    assert_eq!(
        named(MeshStiffnessParams {
            quadrature_points: 1,
            ..pr
        }),
        "quadrature_points"
    );
    for w in [0.0, -1.0, f64::INFINITY, f64::NAN] {
        assert_eq!(
            named(MeshStiffnessParams {
                contact: ContactCompliance::Flattening { line_load: w },
                ..pr
            }),
            "line_load"
        );
    }
    assert_eq!(mesh_cycle(&p, 0, &pr).unwrap_err().name(), "n_positions");
    // Without the foundation the inner radius plays no part.
    let rigid = MeshStiffnessParams {
        inner_radii: [0.0, 0.0],
        fillet_foundation: false,
        ..pr
    };
    assert!(tooth_pair_stiffness(&p, hi, &rigid).is_ok());
}

/// The flanks' flattening grows with ln(1 / a), a ~ sqrt(load): four times the load halves the Hertz half-width,
/// so the pair's compliance falls by 2 ln 2 per flank times 2 / (pi E'), the teeth's parts unchanged (Weber's
/// logarithm, h >> a: a few thousandths off).
#[test]
fn the_pair_stiffens_with_the_load_by_webers_logarithm() {
    for p in [paper_pair(), second_pair()] {
        let low = params(&p);
        let high = MeshStiffnessParams {
            contact: ContactCompliance::Flattening {
                line_load: 4.0 * normal_load(&p),
            },
            ..low
        };
        let a = tooth_pair_stiffness(&p, pitch_point(&p), &low).unwrap();
        let b = tooth_pair_stiffness(&p, pitch_point(&p), &high).unwrap();
        assert_eq!(a.driver, b.driver);
        assert_eq!(a.driven, b.driven);
        let drop = 1.0 / a.k_total - 1.0 / b.k_total;
        let e_plane = YOUNG / (1.0 - POISSON * POISSON);
        let weber = 2.0 / (PI * e_plane) * 2.0 * 2f64.ln();
        println!(
            "k {:.3} -> {:.3} N/(mm um); compliance drop {drop:e} against Weber {weber:e}",
            a.k_total / N_PER_MM_UM,
            b.k_total / N_PER_MM_UM
        );
        assert!((drop / weber - 1.0).abs() < 0.01, "{drop} vs {weber}");
    }
}

/// Pairs in contact at once deflect alike along the line of action: each pair, loaded alone by its own share
/// W k_j / k_mesh, has the stiffness the mesh gave it, and the shares add up to the mesh's load.
#[test]
fn pairs_in_contact_share_the_load_so_that_they_deflect_alike() {
    for p in [paper_pair(), second_pair()] {
        let pr = params(&p);
        let cycle = mesh_cycle(&p, 24, &pr).unwrap();
        let double: Vec<_> = cycle
            .positions
            .iter()
            .filter(|m| m.pairs_in_contact == 2)
            .collect();
        assert!(
            double.len() >= 8,
            "{} positions in double contact",
            double.len()
        );
        for m in double {
            let shares: Vec<f64> = m
                .pairs
                .iter()
                .map(|pair| normal_load(&p) * pair.stiffness / m.k_mesh)
                .collect();
            let (lo, hi) = p.roll_angle_range();
            for (pair, &w) in m.pairs.iter().zip(&shares) {
                let alone = MeshStiffnessParams {
                    contact: ContactCompliance::Flattening { line_load: w },
                    ..pr
                };
                let k = tooth_pair_stiffness(&p, pair.roll_angle.clamp(lo, hi), &alone)
                    .unwrap()
                    .k_total;
                assert!(
                    (k - pair.stiffness).abs() <= 1e-11 * k,
                    "roll {}: {k} vs {}",
                    pair.roll_angle,
                    pair.stiffness
                );
            }
            // Unequal pairs carry unequal loads, and a pair that carries less is softer than it would be alone.
            let alone = tooth_pair_stiffness(&p, m.roll_angle, &pr).unwrap().k_total;
            assert!(m.pairs[0].stiffness < alone);
        }
    }
}

/// The single-pair stiffness at the pitch point of whole gears held at bores of 0.3 r, against a converged
/// plane-strain finite-element model of the same gears, held and loaded alike (scripts/fe_mesh_stiffness.py:
/// whole gears from the exact outlines, P2 triangles down to a/40 at the contact, both flanks loaded by the Hertz
/// pressure of F_n / b = W / cos(alpha_w), W = 200 N/mm, at the pitch point, k = F_n / (u_1 + u_2) from the contact
/// points' displacements along the line of action; the last refinement changes k by under 1e-5): 11.453 N/(mm um)
/// for the paper's pair (212.84 N/mm), 12.301 for the second pair (217.76 N/mm). 5% asked; measured -2.3% and
/// -2.9%. With Yang & Sun's contact the model is +16.4% and +16.1%.
#[test]
fn single_pair_at_the_pitch_point_is_within_5_percent_of_a_whole_gear_finite_element_model() {
    for (p, load, fe) in [
        (paper_pair(), 212.84e3, 11.453),
        (second_pair(), 217.76e3, 12.301),
    ] {
        let bores = [
            0.3 * p.driver().reference_radius(),
            0.3 * p.driven().reference_radius(),
        ];
        let pr = MeshStiffnessParams::new(YOUNG, POISSON, bores, load);
        let at = |pr: &MeshStiffnessParams| {
            tooth_pair_stiffness(&p, pitch_point(&p), pr)
                .unwrap()
                .k_total
                / N_PER_MM_UM
        };
        let k = at(&pr);
        let yang_sun = at(&MeshStiffnessParams {
            contact: ContactCompliance::YangSun,
            ..pr
        });
        println!(
            "model {k:.3} N/(mm um) against FE {fe}: {:+.2}% (Yang & Sun's contact {:+.2}%)",
            100.0 * (k / fe - 1.0),
            100.0 * (yang_sun / fe - 1.0)
        );
        assert!((k / fe - 1.0).abs() < 0.05, "{k}");
    }
}
