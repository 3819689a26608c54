//! Particles held along z (`BodySetup::held_along_z`): a slab whose particles are all held along z is in plane
//! strain, sigma_zz = nu (sigma_xx + sigma_yy). Holding only its two end layers is not: the layers within a kernel
//! support of the faces still feel the missing neighbours beyond them as a free surface, and move along z.
//! A slab whose end planes are joined (`TlSettings::periodic_along_z`) is in plane strain without any hold, and
//! stays the same in every layer.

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
    let (ratio, vz, _) = slab_run(held, None, |x| {
        Vector::<3>::new(-200.0 * x[0], -200.0 * x[1], 0.0)
    });
    (ratio, vz)
}

/// The slab of [`centre_ratio`] under the initial velocity field `velocity`, with the end planes joined when
/// `period` is given: the ratio at the centre, the largest |v_z| of the held particles, and the largest in-plane
/// difference of any particle's displacement from that of the same particle in the middle layer, m.
fn slab_run(
    held: Held,
    period: Option<f64>,
    velocity: impl Fn(&Vector<3>) -> Vector<3>,
) -> (f64, f64, f64) {
    let mut b = block3(
        "slab",
        [-0.5 * N as f64 * DX, -0.5 * N as f64 * DX, 0.0],
        [N, N, LAYERS],
        DX,
        [0.0; 3],
    );
    b.velocities = b.positions.iter().map(&velocity).collect();
    let reference = b.positions.clone();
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
    let tl = TlSettings {
        periodic_along_z: period,
        ..TlSettings::default()
    };
    let mut s = TotalLagrangianSolver::<CubicSpline, 3>::new(settings, vec![b], tl).unwrap();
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
    // In-plane displacement of every particle by (column, layer) of the lattice.
    let mut by_column = std::collections::HashMap::new();
    for i in 0..p.len() {
        let x0 = reference[p.original_index[i] as usize];
        let column = ((x0[0] / DX).floor() as i64, (x0[1] / DX).floor() as i64);
        let layer = (x0[2] / DX).floor() as usize;
        let u = p.position[i] - x0;
        by_column
            .entry(column)
            .or_insert_with(|| vec![[0.0; 2]; LAYERS])[layer] = [u[0], u[1]];
    }
    let spread = by_column
        .values()
        .flat_map(|layers| {
            let mid = layers[LAYERS / 2];
            layers
                .iter()
                .map(move |u| (u[0] - mid[0]).hypot(u[1] - mid[1]))
        })
        .fold(0.0, f64::max);
    (
        sigma[(2, 2)] / (sigma[(0, 0)] + sigma[(1, 1)]),
        vz_held,
        spread,
    )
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

/// A slab whose end planes are joined: free along z, under the in-plane compression it is in plane strain
/// (sigma_zz = nu (sigma_xx + sigma_yy) within 1%); under an in-plane field that varies across the slab (a bump
/// of velocity), every layer moves as the middle one, to within 1e-9 of the largest displacement, where the slab
/// with open end planes does not (its end layers differ by more than 1e-3 of it).
#[test]
fn a_slab_with_joined_end_planes_is_the_same_in_every_layer() {
    let nu = ElasticMaterial::STEEL.poisson_ratio;
    let period = Some(LAYERS as f64 * DX);
    let compression = |x: &Vector<3>| Vector::<3>::new(-200.0 * x[0], -200.0 * x[1], 0.0);
    let (joined, _, _) = slab_run(Held::None, period, compression);
    let bump = |x: &Vector<3>| {
        let r2 = (x[0] * x[0] + x[1] * x[1]) / (3.0 * DX).powi(2);
        Vector::<3>::new(2.0 * (-r2).exp(), (-r2).exp(), 0.0)
    };
    let (_, _, spread_joined) = slab_run(Held::All, period, bump);
    let (_, _, spread_open) = slab_run(Held::All, None, bump);
    let c = ElasticMaterial::STEEL.p_wave_speed(StressState::ThreeD);
    // The largest displacement: the bump's peak speed over the run (6 dx / c_p), an upper bound.
    let scale = 2.0 * 6.0 * DX / c;
    println!(
        "joined end planes: sigma_zz / (sigma_xx + sigma_yy) {joined:.4} (nu = {nu}); layer spread {:.3e} \
         (open end planes {:.3e}) of {scale:.3e} m",
        spread_joined, spread_open
    );
    assert!((joined - nu).abs() < 0.01 * nu, "joined: {joined}");
    assert!(spread_joined < 1e-9 * scale, "joined: {spread_joined}");
    assert!(spread_open > 1e-3 * scale, "open: {spread_open}");
}
