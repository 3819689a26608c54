//! Shared set-ups of the validation tests.
#![allow(dead_code)]

use sph::equations::surface_contact::{SurfaceChain, SurfaceMesh};
use sph::{BodySetup, ElasticMaterial, Vector};

/// A steel body of `positions`, each particle of volume `volume` moving at `velocity`, nothing held.
pub fn steel_body<const D: usize>(
    name: &str,
    positions: Vec<Vector<D>>,
    volume: f64,
    velocity: Vector<D>,
) -> BodySetup<D> {
    let n = positions.len();
    BodySetup {
        name: name.to_string(),
        material: ElasticMaterial::STEEL,
        positions,
        particle_volume: volume,
        particle_volumes: Vec::new(),
        particle_spacings: Vec::new(),
        velocities: vec![velocity; n],
        fixed: Vec::new(),
        held_along_z: Vec::new(),
        surface: Vec::new(),
        contact_surface: Vec::new(),
        contact_mesh: Vec::new(),
        hub: None,
    }
}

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
    steel_body(
        name,
        positions,
        dx * dx,
        Vector::<2>::new(velocity[0], velocity[1]),
    )
}

/// [`block`] with its contact surface: a closed counter-clockwise chain through the boundary particles, each
/// vertex on the block's exact face dx/2 outside its particle (the corners on the corners).
pub fn block_with_surface(
    name: &str,
    origin: [f64; 2],
    nx: usize,
    ny: usize,
    dx: f64,
    velocity: [f64; 2],
) -> BodySetup<2> {
    let mut b = block(name, origin, nx, ny, dx, velocity);
    let index = |i: usize, j: usize| j * nx + i;
    // Counter-clockwise: bottom row left to right, right column up, top row right to left, left column down.
    let mut ring: Vec<(usize, usize)> = (0..nx).map(|i| (i, 0)).collect();
    ring.extend((1..ny).map(|j| (nx - 1, j)));
    ring.extend((0..nx - 1).rev().map(|i| (i, ny - 1)));
    ring.extend((1..ny - 1).rev().map(|j| (0, j)));
    let mut chain = SurfaceChain {
        particles: Vec::new(),
        offsets: Vec::new(),
        normals: Vec::new(),
        closed: true,
    };
    for (i, j) in ring {
        let mut n = Vector::<2>::zeros();
        if i == 0 {
            n[0] -= 1.0;
        }
        if i == nx - 1 {
            n[0] += 1.0;
        }
        if j == 0 {
            n[1] -= 1.0;
        }
        if j == ny - 1 {
            n[1] += 1.0;
        }
        chain.particles.push(index(i, j));
        chain.offsets.push(n * (0.5 * dx));
        chain.normals.push(n.normalize());
    }
    b.contact_surface = vec![chain];
    b
}

/// A disc of steel with four surface-fitted rings (ring k at radius R - (k + 1/2) dx, round(2 pi r_k / dx)
/// particles equally spaced) over a square lattice inside (nodes at least 0.7 dx within the deepest ring), every
/// particle of volume dx^2; its contact surface is the circle, one vertex beside each particle of the outer ring.
pub fn disc_with_surface(
    name: &str,
    centre: [f64; 2],
    radius: f64,
    dx: f64,
    velocity: [f64; 2],
) -> BodySetup<2> {
    const RINGS: usize = 4;
    let mut positions = Vec::new();
    let mut chain = SurfaceChain {
        particles: Vec::new(),
        offsets: Vec::new(),
        normals: Vec::new(),
        closed: true,
    };
    for k in 0..RINGS {
        let r = radius - (k as f64 + 0.5) * dx;
        let n = (std::f64::consts::TAU * r / dx).round() as usize;
        for i in 0..n {
            let phi = std::f64::consts::TAU * i as f64 / n as f64;
            let u = Vector::<2>::new(phi.cos(), phi.sin());
            if k == 0 {
                chain.particles.push(positions.len());
                chain.offsets.push(u * (0.5 * dx));
                chain.normals.push(u);
            }
            positions.push(Vector::<2>::new(centre[0], centre[1]) + u * r);
        }
    }
    let inner = radius - (RINGS as f64 - 0.5 + 0.7) * dx;
    let m = (inner / dx).ceil() as i64;
    for j in -m..=m {
        for i in -m..=m {
            let p = Vector::<2>::new(i as f64 * dx, j as f64 * dx);
            if p.norm() <= inner {
                positions.push(Vector::<2>::new(centre[0], centre[1]) + p);
            }
        }
    }
    let mut b = steel_body(
        name,
        positions,
        dx * dx,
        Vector::<2>::new(velocity[0], velocity[1]),
    );
    b.contact_surface = vec![chain];
    b
}

/// A cap of a steel cylinder of radius `radius` touching the plane y = 0 from below (`side = -1`) or above
/// (`+1`), `half_width` wide on either side and `depth` deep, moving towards the plane at `v`: rings
/// r_k = radius - (k + 1/2) dx with particles dx apart along each, so the outermost layer lies dx/2 inside the
/// exact surface everywhere (a square lattice cannot resolve a line contact: its top row is a flat step
/// 2 sqrt(radius dx) wide, far wider than the Hertz contact). Its contact surface is the cylinder, one vertex
/// beside each particle of the outer ring; the surface flags mark the outer and inner rings and the sides.
pub fn cylinder_cap(
    name: &str,
    radius: f64,
    side: f64,
    dx: f64,
    v: f64,
    half_width: f64,
    depth: f64,
) -> BodySetup<2> {
    let centre = Vector::<2>::new(0.0, side * radius);
    let rows = (depth / dx) as usize;
    let mut positions = Vec::new();
    let mut surface = Vec::new();
    let mut chain = SurfaceChain {
        particles: Vec::new(),
        offsets: Vec::new(),
        normals: Vec::new(),
        closed: false,
    };
    for k in 0..rows {
        let r = radius - (k as f64 + 0.5) * dx;
        let dphi = dx / r;
        let n = (half_width / (r * dphi)) as i64;
        for i in -n..=n {
            let phi = i as f64 * dphi;
            let u = Vector::<2>::new(phi.sin(), -side * phi.cos());
            if k == 0 {
                chain.particles.push(positions.len());
                chain.offsets.push(u * (0.5 * dx));
                chain.normals.push(u);
            }
            positions.push(centre + u * r);
            surface.push(k == 0 || k + 1 == rows || i.abs() == n);
        }
    }
    let mut b = steel_body(name, positions, dx * dx, Vector::<2>::new(0.0, -side * v));
    b.surface = surface;
    b.contact_surface = vec![chain];
    b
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
    steel_body(
        name,
        positions,
        dx * dx * dx,
        Vector::<3>::new(velocity[0], velocity[1], velocity[2]),
    )
}

/// [`block3`] with its contact surface: a closed triangulated surface through the boundary particles, each
/// vertex on the box's exact face dx/2 outside its particle (edge particles on the edges, corner particles on the
/// corners), each face triangulated as the grid of its particles (every square split along a diagonal).
pub fn block3_with_surface(
    name: &str,
    origin: [f64; 3],
    n: [usize; 3],
    dx: f64,
    velocity: [f64; 3],
) -> BodySetup<3> {
    let mut b = block3(name, origin, n, dx, velocity);
    let index = |c: [usize; 3]| (c[2] * n[1] + c[1]) * n[0] + c[0];
    let mut vertex = vec![usize::MAX; b.positions.len()];
    let mut mesh = SurfaceMesh {
        particles: Vec::new(),
        offsets: Vec::new(),
        normals: Vec::new(),
        carried_offsets: Vec::new(),
        triangles: Vec::new(),
    };
    let mut vertex_of = |c: [usize; 3], mesh: &mut SurfaceMesh<3>| {
        let p = index(c);
        if vertex[p] == usize::MAX {
            let mut out = Vector::<3>::zeros();
            for d in 0..3 {
                if c[d] == 0 {
                    out[d] -= 1.0;
                }
                if c[d] + 1 == n[d] {
                    out[d] += 1.0;
                }
            }
            vertex[p] = mesh.particles.len();
            mesh.particles.push(p);
            mesh.offsets.push(out * (0.5 * dx));
            mesh.normals.push(out.normalize());
        }
        vertex[p]
    };
    for axis in 0..3 {
        let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
        for side in [0, n[axis] - 1] {
            for j in 0..n[w] - 1 {
                for i in 0..n[u] - 1 {
                    let corner = |di: usize, dj: usize| {
                        let mut c = [0; 3];
                        c[axis] = side;
                        c[u] = i + di;
                        c[w] = j + dj;
                        c
                    };
                    let q = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)]
                        .map(|c| vertex_of(c, &mut mesh));
                    mesh.triangles.push([q[0], q[1], q[2]]);
                    mesh.triangles.push([q[0], q[2], q[3]]);
                }
            }
        }
    }
    b.contact_mesh = vec![mesh];
    b
}

/// A spherical cap of steel over the plane z = 0, its lowest point at the origin: the shell of the sphere of
/// radius `radius` about (0, 0, radius) between `radius - layers dx` and `radius`, inside the cylinder of radius
/// `half_width` about the z axis, moving at `v` along -z. Shell k at r_k = radius - (k + 1/2) dx holds rings
/// dx apart along the meridian, each of round(2 pi rho / dx) particles (rho its distance from the axis; one at the
/// pole), so the outermost shell lies dx/2 inside the exact sphere. Its contact surface is the sphere: one vertex
/// beside each particle of the outer shell, the rings joined into triangles; the surface flags mark the outer and
/// inner shells and the outermost ring of each.
pub fn spherical_cap(radius: f64, dx: f64, v: f64, half_width: f64, layers: usize) -> BodySetup<3> {
    let centre = Vector::<3>::new(0.0, 0.0, radius);
    let (mut positions, mut surface) = (Vec::new(), Vec::new());
    let mut rings: Vec<Vec<usize>> = Vec::new();
    for k in 0..layers {
        let r = radius - (k as f64 + 0.5) * dx;
        let last = ((half_width / r).min(1.0).asin() * r / dx) as usize;
        for i in 0..=last {
            let theta = i as f64 * dx / r;
            let count = ((std::f64::consts::TAU * r * theta.sin() / dx).round() as usize).max(1);
            let mut ring = Vec::with_capacity(count);
            for j in 0..count {
                let phi = std::f64::consts::TAU * (j as f64 + 0.5 * (i % 2) as f64) / count as f64;
                let u = Vector::<3>::new(
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    -theta.cos(),
                );
                ring.push(positions.len());
                positions.push(centre + u * r);
                surface.push(k == 0 || k + 1 == layers || i == last);
            }
            if k == 0 {
                rings.push(ring);
            }
        }
    }
    let mut mesh = SurfaceMesh {
        particles: Vec::new(),
        offsets: Vec::new(),
        normals: Vec::new(),
        carried_offsets: Vec::new(),
        triangles: Vec::new(),
    };
    for ring in &rings {
        for &p in ring {
            let u = (positions[p] - centre).normalize();
            mesh.particles.push(p);
            mesh.offsets.push(u * (0.5 * dx));
            mesh.normals.push(u);
        }
    }
    // Consecutive rings joined by advancing along whichever ring's next vertex comes first in angle.
    for (i, w) in rings.windows(2).enumerate() {
        let (a, b) = (&w[0], &w[1]);
        let (ma, mb) = (a.len(), b.len());
        let angle =
            |j: usize, m: usize, ring: usize| (j as f64 + 0.5 * (ring % 2) as f64) / m as f64;
        // The pole (one vertex) only fans out.
        let (mut ia, mut ib) = (if ma > 1 { 0 } else { 1 }, 0);
        while ia < ma || ib < mb {
            if ia < ma && (ib == mb || angle(ia + 1, ma, i) < angle(ib + 1, mb, i + 1)) {
                mesh.triangles.push([a[ia], a[(ia + 1) % ma], b[ib % mb]]);
                ia += 1;
            } else {
                mesh.triangles.push([a[ia % ma], b[ib], b[(ib + 1) % mb]]);
                ib += 1;
            }
        }
    }
    // The mesh's vertices are the outer shell's particles in order: triangle indices are particle indices.
    let mut b = steel_body(
        "cap",
        positions,
        dx * dx * dx,
        Vector::<3>::new(0.0, 0.0, -v),
    );
    b.surface = surface;
    b.contact_mesh = vec![mesh];
    b
}

/// Runs `f` on a pool of exactly `threads` worker threads.
pub fn with_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// Two steel blocks of nx x ny particles of spacing dx, each as long (x) as its nx particles and centred on
/// y = 0, touching at x = 0 (their facing particle layers one spacing apart) and closing at `v_rel`.
pub fn equal_blocks(nx: usize, ny: usize, dx: f64, v_rel: f64) -> Vec<BodySetup<2>> {
    let len = nx as f64 * dx;
    let h = ny as f64 * dx;
    vec![
        block("left", [-len, -0.5 * h], nx, ny, dx, [0.5 * v_rel, 0.0]),
        block("right", [0.0, -0.5 * h], nx, ny, dx, [-0.5 * v_rel, 0.0]),
    ]
}

/// Spacing of [`drifting_blocks`], m.
pub const DRIFT_DX: f64 = 1e-3;

/// Two touching blocks of 6 x 8 particles of spacing [`DRIFT_DX`], `a` on the left, `b` on the right, that
/// drift at 300 m/s, so that the neighbour and contact lists are rebuilt every few steps, and close at 2 m/s, so
/// that they interact: the set-up of the checkpoint tests.
pub fn drifting_blocks() -> Vec<BodySetup<2>> {
    let dx = DRIFT_DX;
    vec![
        block("a", [-6e-3, -0.5 * dx], 6, 8, dx, [301.0, 0.0]),
        block("b", [0.0, -0.5 * dx], 6, 8, dx, [299.0, 0.0]),
    ]
}
