//! Particles held along z (`BodySetup::held_along_z`): a slab whose particles are all held along z is in plane
//! strain, sigma_zz = nu (sigma_xx + sigma_yy). Holding only its two end layers is not: the layers within a kernel
//! support of the faces still feel the missing neighbours beyond them as a free surface, and move along z.

mod common;

use common::block3;
use sph::total_lagrangian::{TlSettings, TotalLagrangianSolver};
use sph::{CubicSpline, ElasticMaterial, SolverSettings, StressState, Vector};

const DX: f64 = 0.5e-3;
const N: usize = 24;
const LAYERS: usize = 8;

/// Which particles of the slab are held along z.
#[derive(Clone, Copy, PartialEq)]
enum Held {
    None,
    EndLayers,
    All,
}

/// sigma_zz / (sigma_xx + sigma_yy) at the slab's centre and the largest |v_z| of the held particles, after a
/// uniform in-plane compression rate has acted for 6 dx / c_p (before the release from the free sides, 12 dx
/// away, arrives there).
fn centre_ratio(held: Held) -> (f64, f64) {
    let mut b = block3(
        "slab",
        [-0.5 * N as f64 * DX, -0.5 * N as f64 * DX, 0.0],
        [N, N, LAYERS],
        DX,
        [0.0; 3],
    );
    let rate = 200.0;
    b.velocities = b
        .positions
        .iter()
        .map(|x| Vector::<3>::new(-rate * x[0], -rate * x[1], 0.0))
        .collect();
    b.held_along_z = b
        .positions
        .iter()
        .map(|x| match held {
            Held::None => false,
            Held::EndLayers => x[2] < DX || x[2] > (LAYERS - 1) as f64 * DX,
            Held::All => true,
        })
        .collect();
    let flags = b.held_along_z.clone();
    let settings = SolverSettings {
        stress_state: StressState::ThreeD,
        ..SolverSettings::paper(DX)
    };
    let mut s =
        TotalLagrangianSolver::<CubicSpline, 3>::new(settings, vec![b], TlSettings::default())
            .unwrap();
    let c = ElasticMaterial::STEEL.p_wave_speed(StressState::ThreeD);
    let end = 6.0 * DX / c;
    while s.time() < end {
        s.step().unwrap();
    }
    let p = s.particles();
    let mut centre = (0, f64::INFINITY);
    let mut vz_held: f64 = 0.0;
    for i in 0..p.len() {
        let x = p.position[i];
        let r = x[0].hypot(x[1]) + (x[2] - 0.5 * LAYERS as f64 * DX - 0.5 * DX).abs();
        if r < centre.1 {
            centre = (i, r);
        }
        if flags.get(p.original_index[i] as usize) == Some(&true) {
            vz_held = vz_held.max(p.velocity[i][2].abs());
        }
    }
    let sigma = p.stress[centre.0];
    (sigma[(2, 2)] / (sigma[(0, 0)] + sigma[(1, 1)]), vz_held)
}

#[test]
fn a_slab_held_along_z_is_in_plane_strain() {
    let nu = ElasticMaterial::STEEL.poisson_ratio;
    let (all, vz) = centre_ratio(Held::All);
    let (ends, _) = centre_ratio(Held::EndLayers);
    let (free, _) = centre_ratio(Held::None);
    println!(
        "sigma_zz / (sigma_xx + sigma_yy) at the centre: all held {all:.4}, end layers held {ends:.4}, free \
         {free:.4} (nu = {nu})"
    );
    assert_eq!(vz, 0.0);
    assert!((all - nu).abs() < 0.01 * nu, "all held: {all}");
    // Not plane strain: what a model held at its end layers only would report.
    assert!((ends - nu).abs() > 0.05 * nu, "end layers held: {ends}");
    // Plane stress is reached from the faces (4 dx away) by 6 dx / c_p: sigma_zz well below plane strain's.
    assert!(free.abs() < 0.5 * nu, "free faces: {free}");
}
