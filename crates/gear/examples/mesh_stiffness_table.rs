//! Prints the potential-energy mesh stiffness of the two reference pairs of docs/mesh-stiffness-model.md:
//! `cargo run -p gear --example mesh_stiffness_table`.

use gear::mesh_stiffness::{
    fillet_foundations, mesh_cycle, tooth_pair_stiffness, ContactCompliance, MeshStiffnessParams,
    PlaneModel,
};
use gear::{Gear, GearError, GearPair, GearSpec, PairSpec};

/// Steel of the paper (Imin & Geni 2014): E = 206 GPa, nu = 0.3.
const YOUNG: f64 = 206e9;
const POISSON: f64 = 0.3;
/// Positions through one base pitch.
const POSITIONS: usize = 2000;
/// 1 N/(mm um) in N/m per metre of face width.
const N_PER_MM_UM: f64 = 1e9;
/// Line load W = F_t / b at the reference circle, N/m (the mesh analysis' 200 N/mm).
const LINE_LOAD: f64 = 200e3;

/// The normal load along the line of action per unit face width of `LINE_LOAD`: W r_1 / r_b1.
fn normal_load(p: &GearPair) -> f64 {
    LINE_LOAD * p.driver().reference_radius() / p.driver().base_radius()
}

fn pair(m: f64, z: [u32; 2], x: [f64; 2], alpha_deg: f64) -> Result<GearPair, GearError> {
    let gear = |k: usize| {
        Gear::new(
            GearSpec::new(m, z[k])
                .with_profile_shift(x[k])
                .with_pressure_angle_deg(alpha_deg),
        )
    };
    GearPair::new(gear(0)?, gear(1)?, PairSpec::default())
}

/// ISO 6336-1 theoretical single stiffness c'th = 1 / q', N/(mm um).
fn iso_single_stiffness(z: [u32; 2], x: [f64; 2]) -> f64 {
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
    1.0 / q
}

fn report(
    name: &str,
    m: f64,
    z: [u32; 2],
    x: [f64; 2],
    alpha_deg: f64,
    rim_ratio: f64,
) -> Result<(), GearError> {
    let p = pair(m, z, x, alpha_deg)?;
    let radii = [
        p.driver().root_radius() / rim_ratio,
        p.driven().root_radius() / rim_ratio,
    ];
    let params = MeshStiffnessParams::new(YOUNG, POISSON, radii, normal_load(&p));
    let cycle = mesh_cycle(&p, POSITIONS, &params)?;
    let eps = p.contact_ratio();
    let pitch = p.working_pressure_angle().tan();
    let parts = tooth_pair_stiffness(&p, pitch, &params)?;
    let f = fillet_foundations(&p, &params)?;
    let no_fillet = MeshStiffnessParams {
        fillet_foundation: false,
        ..params
    };
    let stress = MeshStiffnessParams {
        plane: PlaneModel::PlaneStress,
        ..params
    };
    let g = |v: f64| v / N_PER_MM_UM;
    println!(
        "## {name}, h_f = {rim_ratio} (r_int = {:.3} / {:.3} mm)",
        radii[0] * 1e3,
        radii[1] * 1e3
    );
    println!(
        "eps_alpha {eps:.4}; theta_f {:.4} / {:.4} rad; Sainsot fit {}",
        f[0].root_half_angle,
        f[1].root_half_angle,
        if parts.fillet_extrapolated {
            "extrapolated"
        } else {
            "within range"
        }
    );
    println!(
        "single pair at pitch {:.3}, mean {:.3}, min {:.3}, max {:.3} N/(mm um); double contact {:.4} \
         (eps - 1 = {:.4}), mean pairs {:.4}",
        g(cycle.single_pair_at_pitch),
        g(cycle.mean),
        g(cycle.min),
        g(cycle.max),
        cycle.double_contact_fraction,
        eps - 1.0,
        cycle.mean_pairs_in_contact
    );
    println!(
        "at pitch: k_h {:.3}; driver k_b {:.3} k_s {:.3} k_a {:.1} k_f {:.3}; driven k_b {:.3} k_s {:.3} k_a {:.1} k_f {:.3}",
        g(parts.k_h),
        g(parts.driver.k_b),
        g(parts.driver.k_s),
        g(parts.driver.k_a),
        g(parts.driver.k_f),
        g(parts.driven.k_b),
        g(parts.driven.k_s),
        g(parts.driven.k_a),
        g(parts.driven.k_f)
    );
    let k_nf = tooth_pair_stiffness(&p, pitch, &no_fillet)?.k_total;
    let k_ps = tooth_pair_stiffness(&p, pitch, &stress)?.k_total;
    let yang_sun = MeshStiffnessParams {
        contact: ContactCompliance::YangSun,
        ..params
    };
    let k_ys = tooth_pair_stiffness(&p, pitch, &yang_sun)?.k_total;
    let mean_ys = mesh_cycle(&p, POSITIONS, &yang_sun)?.mean;
    println!(
        "without foundation {:.3} ({:.3}x); plane stress {:.3}; Yang & Sun's contact: single {:.3}, mean {:.3}",
        g(k_nf),
        k_nf / parts.k_total,
        g(k_ps),
        g(k_ys),
        g(mean_ys)
    );
    let c_th = iso_single_stiffness(z, x);
    let c_b = (1.0 + 0.5 * (1.2 - 1.25)) * (1.0 - 0.02 * (20.0 - alpha_deg));
    println!(
        "ISO c'th {c_th:.3}, C_B {c_b:.4}, c'th C_B {:.3}, c_gamma_alpha = c'th 0.8 C_B (0.75 eps + 0.25) {:.3}, \
         without C_M {:.3}",
        c_th * c_b,
        c_th * 0.8 * c_b * (0.75 * eps + 0.25),
        c_th * c_b * (0.75 * eps + 0.25)
    );
    println!();
    Ok(())
}

/// The single pair at the pitch point with both whole gears held at bores of 0.3 r, the set-up of the
/// finite-element reference (scripts/fe_mesh_stiffness.py), at normal loads from 100 to 800 N/mm.
fn whole_gears_at_bores(name: &str, p: &GearPair) -> Result<(), GearError> {
    let bores = [
        0.3 * p.driver().reference_radius(),
        0.3 * p.driven().reference_radius(),
    ];
    let pitch = p.working_pressure_angle().tan();
    println!("## {name}, bores at 0.3 r: single pair at the pitch point, N/(mm um)");
    for load in [normal_load(p), 1e5, 2e5, 4e5, 8e5] {
        let params = MeshStiffnessParams::new(YOUNG, POISSON, bores, load);
        let k = tooth_pair_stiffness(p, pitch, &params)?;
        let ys = MeshStiffnessParams {
            contact: ContactCompliance::YangSun,
            ..params
        };
        println!(
            "F_n / b {:.1} N/mm: {:.3} (flattening k_h {:.2}); with Yang & Sun's contact {:.3}",
            load / 1e3,
            k.k_total / N_PER_MM_UM,
            k.k_h / N_PER_MM_UM,
            tooth_pair_stiffness(p, pitch, &ys)?.k_total / N_PER_MM_UM
        );
    }
    println!();
    Ok(())
}

fn main() -> Result<(), GearError> {
    whole_gears_at_bores("paper pair", &pair(4e-3, [21, 42], [0.0, 0.0], 20.0)?)?;
    whole_gears_at_bores("second pair", &pair(3e-3, [19, 31], [0.25, -0.1], 22.5)?)?;
    for h_f in [1.4, 2.0, 3.0, 5.0] {
        report(
            "paper pair m 4, z 21/42, x 0/0, 20 deg",
            4e-3,
            [21, 42],
            [0.0, 0.0],
            20.0,
            h_f,
        )?;
        report(
            "second pair m 3, z 19/31, x 0.25/-0.1, 22.5 deg",
            3e-3,
            [19, 31],
            [0.25, -0.1],
            22.5,
            h_f,
        )?;
    }
    Ok(())
}
