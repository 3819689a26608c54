//! Shared set-ups of the validation tests.
#![allow(dead_code)]

use sph::{BodySetup, ElasticMaterial, Vector};

/// A rectangle of nx x ny particles of spacing dx whose lower-left particle centre is at `origin + dx/2`.
pub fn block(
    name: &str,
    origin: [f64; 2],
    nx: usize,
    ny: usize,
    dx: f64,
    velocity: [f64; 2],
) -> BodySetup<2> {
    let mut positions = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            positions.push(Vector::<2>::new(
                origin[0] + (i as f64 + 0.5) * dx,
                origin[1] + (j as f64 + 0.5) * dx,
            ));
        }
    }
    let n = positions.len();
    BodySetup {
        name: name.to_string(),
        material: ElasticMaterial::STEEL,
        positions,
        particle_volume: dx * dx,
        velocities: vec![Vector::<2>::new(velocity[0], velocity[1]); n],
        fixed: Vec::new(),
        surface: Vec::new(),
        contact_surface: Vec::new(),
    }
}

/// A box of nx x ny x nz particles of spacing dx.
pub fn block3(
    name: &str,
    origin: [f64; 3],
    n: [usize; 3],
    dx: f64,
    velocity: [f64; 3],
) -> BodySetup<3> {
    let mut positions = Vec::new();
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                positions.push(Vector::<3>::new(
                    origin[0] + (i as f64 + 0.5) * dx,
                    origin[1] + (j as f64 + 0.5) * dx,
                    origin[2] + (k as f64 + 0.5) * dx,
                ));
            }
        }
    }
    let count = positions.len();
    BodySetup {
        name: name.to_string(),
        material: ElasticMaterial::STEEL,
        positions,
        particle_volume: dx * dx * dx,
        velocities: vec![Vector::<3>::new(velocity[0], velocity[1], velocity[2]); count],
        fixed: Vec::new(),
        surface: Vec::new(),
        contact_surface: Vec::new(),
    }
}

/// Runs `f` on a pool of exactly `threads` worker threads.
pub fn with_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}
