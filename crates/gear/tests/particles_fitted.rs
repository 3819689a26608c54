//! Surface-fitted particle models: layers on the inward offsets of the exact outline over the square lattice.

use gear::polygon::point_segment_distance;
use gear::{extrude, Flank, Gear, GearParticles, GearSpec, Pose, Region, Teeth};
use std::collections::HashMap;
use std::f64::consts::PI;

const M: f64 = 4e-3;
const LAYERS: usize = 3;

fn gear(z: u32) -> Gear {
    Gear::new(GearSpec::new(M, z)).unwrap()
}

fn pose() -> Pose {
    Pose {
        centre: [0.013, -0.002],
        rotation: 0.7,
    }
}

fn rotate(v: [f64; 2], a: f64) -> [f64; 2] {
    let (s, c) = a.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// A placed point back in the gear frame.
fn to_gear(q: [f64; 2], pose: &Pose) -> [f64; 2] {
    rotate(
        [q[0] - pose.centre[0], q[1] - pose.centre[1]],
        -pose.rotation,
    )
}

/// The outer outline of tooth 0's cell (root land middle to root land middle), gear frame, counter-clockwise, from
/// the exact flank points of `flank_line` and the root and tip circles, all segments under 2 um.
fn fine_cell(g: &Gear) -> Vec<[f64; 2]> {
    let n = 6000;
    let tau = 2.0 * PI / g.teeth() as f64;
    let right: Vec<[f64; 2]> = g
        .flank_line(Flank::Right, n, 0.0)
        .iter()
        .map(|f| f.surface)
        .collect();
    let psi = |p: [f64; 2]| p[0].atan2(p[1]);
    let arc = |r: f64, a: f64, b: f64| -> Vec<[f64; 2]> {
        let k = ((r * (a - b).abs() / 0.5e-6).ceil() as usize).max(1);
        (0..k)
            .map(|i| {
                let t = a + (b - a) * i as f64 / k as f64;
                [r * t.sin(), r * t.cos()]
            })
            .collect()
    };
    let (root_psi, tip_psi) = (psi(right[0]), psi(right[n - 1]));
    let mut cell = arc(g.root_radius(), tau / 2.0, root_psi);
    cell.extend(&right);
    cell.extend(arc(g.tip_radius(), tip_psi, -tip_psi));
    cell.extend(right.iter().rev().map(|p| [-p[0], p[1]]));
    cell.extend(arc(g.root_radius(), -root_psi, -tau / 2.0));
    let r_f = g.root_radius();
    cell.push([-r_f * (tau / 2.0).sin(), r_f * (tau / 2.0).cos()]);
    cell
}

fn polyline_distance(q: [f64; 2], line: &[[f64; 2]]) -> f64 {
    line.windows(2)
        .map(|w| point_segment_distance(q, w[0], w[1]))
        .fold(f64::INFINITY, f64::min)
}

/// The layer-0 particles (gear frame): on the surface and less than dx below the root circle or above it.
fn layer0(g: &Gear, p: &GearParticles, pose: &Pose) -> Vec<[f64; 2]> {
    p.positions
        .iter()
        .zip(&p.on_surface)
        .filter(|(_, &s)| s)
        .map(|(&q, _)| to_gear(q, pose))
        .filter(|q| q[0].hypot(q[1]) > g.root_radius() - p.spacing)
        .collect()
}

/// Nearest-neighbour distance of every particle (cell list).
fn nearest(p: &[[f64; 2]], dx: f64) -> Vec<f64> {
    let key = |q: [f64; 2]| ((q[0] / dx).floor() as i64, (q[1] / dx).floor() as i64);
    let mut cells: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, &q) in p.iter().enumerate() {
        cells.entry(key(q)).or_default().push(i);
    }
    p.iter()
        .enumerate()
        .map(|(i, &q)| {
            let (cx, cy) = key(q);
            let mut best = f64::INFINITY;
            for ix in cx - 2..=cx + 2 {
                for iy in cy - 2..=cy + 2 {
                    for &j in cells.get(&(ix, iy)).map_or(&[][..], |v| v.as_slice()) {
                        if j != i {
                            best = best.min((p[j][0] - q[0]).hypot(p[j][1] - q[1]));
                        }
                    }
                }
            }
            best
        })
        .collect()
}

#[test]
fn particle_area_matches_the_outline_area() {
    for (z, dx) in [(21, 0.2e-3), (21, 0.1e-3), (42, 0.2e-3), (42, 0.1e-3)] {
        let g = gear(z);
        let area = g.outline(Teeth::All, M).unwrap().area();
        let start = std::time::Instant::now();
        let p = g
            .particles_fitted(Teeth::All, M, 0.5e-3, dx, &pose(), LAYERS)
            .unwrap();
        let time = start.elapsed().as_secs_f64();
        let lattice = g.particles(Teeth::All, M, 0.5e-3, dx, &pose()).unwrap();
        let rel = (p.positions.len() as f64 * dx * dx - area) / area;
        let rel_lattice = (lattice.positions.len() as f64 * dx * dx - area) / area;
        println!(
            "z = {z}, dx = {dx:e}: {} particles ({} on the lattice), area error {rel:+.2e} (lattice {rel_lattice:+.2e}), {time:.2} s",
            p.positions.len(),
            lattice.positions.len()
        );
        assert!(rel.abs() < 0.02, "{rel}");
        assert_eq!(p.volume_per_particle, dx * dx);
        assert_eq!(p.spacing, dx);
        for (q, r) in p.positions.iter().zip(&p.region) {
            let rad = (q[0] - pose().centre[0]).hypot(q[1] - pose().centre[1]);
            let (r_f, r_hold) = (g.root_radius(), g.root_radius() - M + 0.5e-3);
            match r {
                Region::Tooth => assert!(rad > r_f - 1e-12),
                Region::RimCut => assert!(rad < r_hold + 1e-12),
                Region::Rim => assert!(rad <= r_f + 1e-12 && rad >= r_hold - 1e-12),
            }
        }
    }
}

#[test]
fn layer_0_lies_half_a_spacing_inside_the_exact_outline() {
    // z = 12 is undercut: a concave corner where the fillet meets the involute.
    for (z, dx) in [(21, 0.2e-3), (42, 0.1e-3), (12, 0.1e-3)] {
        let g = gear(z);
        let tau = 2.0 * PI / z as f64;
        let cell = fine_cell(&g);
        let p = g
            .particles_fitted(Teeth::All, M, 0.5e-3, dx, &pose(), LAYERS)
            .unwrap();
        let outer = layer0(&g, &p, &pose());
        // Layer 0 comes first in the output.
        assert!(p.on_surface[..outer.len()].iter().all(|&s| s));
        let mut worst: f64 = 0.0;
        for &q in &outer {
            let j = (-(q[0].atan2(q[1])) / tau).round();
            let d = polyline_distance(rotate(q, -j * tau), &cell);
            worst = worst.max((d - dx / 2.0).abs());
        }
        println!(
            "z = {z}, dx = {dx:e}: {} layer-0 particles, largest |distance - dx/2| = {:.3e} dx",
            outer.len(),
            worst / dx
        );
        assert!(worst < 1e-3 * dx, "{}", worst / dx);
    }
}

#[test]
fn spacing_along_layer_0_is_the_lattice_spacing() {
    for (z, teeth, dx) in [
        (21, Teeth::All, 0.2e-3),
        (42, Teeth::All, 0.1e-3),
        (21, Teeth::Sector(3), 0.1e-3),
    ] {
        let g = gear(z);
        let p = g
            .particles_fitted(teeth, M, 0.5e-3, dx, &pose(), LAYERS)
            .unwrap();
        let outer = layer0(&g, &p, &pose());
        let mut steps: Vec<f64> = outer
            .windows(2)
            .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) / dx)
            .collect();
        if teeth == Teeth::All {
            let (a, b) = (outer[0], outer[outer.len() - 1]);
            steps.push((a[0] - b[0]).hypot(a[1] - b[1]) / dx);
        }
        let (lo, hi) = steps
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &s| (a.min(s), b.max(s)));
        let mean = steps.iter().sum::<f64>() / steps.len() as f64;
        println!("z = {z}, {teeth:?}, dx = {dx:e}: layer-0 steps {lo:.4} .. {hi:.4} dx, mean {mean:.4} dx");
        assert!(lo > 0.9 && hi < 1.1, "{lo} {hi}");
    }
}

#[test]
fn no_two_particles_are_closer_than_0_6_dx() {
    for (z, teeth, dx) in [
        (21, Teeth::All, 0.2e-3),
        (42, Teeth::Sector(3), 0.1e-3),
        (21, Teeth::Sector(1), 0.05e-3),
        (12, Teeth::Sector(2), 0.05e-3),
    ] {
        let g = gear(z);
        let p = g
            .particles_fitted(teeth, M, 0.5e-3, dx, &pose(), LAYERS)
            .unwrap();
        let nn = nearest(&p.positions, dx);
        let (lo, hi) = nn
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &s| (a.min(s), b.max(s)));
        let mean = nn.iter().sum::<f64>() / nn.len() as f64;
        let mut histogram = [0usize; 6];
        for d in &nn {
            let bin = (((d / dx - 0.6) / 0.1).floor().max(0.0) as usize).min(5);
            histogram[bin] += 1;
        }
        let below = nn.iter().filter(|&&d| d < 0.9 * dx).count() as f64 / nn.len() as f64;
        println!(
            "z = {z}, {teeth:?}, dx = {dx:e}: nearest neighbour min {:.4} dx, mean {:.4} dx, max {:.4} dx; \
             bins 0.6/0.7/0.8/0.9/1.0/1.1+ dx: {histogram:?}; below 0.9 dx: {:.2}%",
            lo / dx,
            mean / dx,
            hi / dx,
            below * 100.0
        );
        // 0.6 dx is guaranteed by the safeguard (FITTED_MIN_DISTANCE); the layout itself keeps 0.70 dx.
        assert!(lo >= 0.69 * dx, "{}", lo / dx);
        assert!(hi < 1.1 * dx, "{}", hi / dx);
        assert!((mean / dx - 1.0).abs() < 0.05, "{}", mean / dx);
        assert!(below < 0.05, "{below}");
    }
}

#[test]
fn outermost_particles_follow_the_flank_line() {
    let (g, dx) = (gear(21), 0.1e-3);
    let tau = 2.0 * PI / 21.0;
    let p = g
        .particles_fitted(Teeth::Sector(1), M, 0.5e-3, dx, &pose(), LAYERS)
        .unwrap();
    let outer = layer0(&g, &p, &pose());
    for flank in [Flank::Right, Flank::Left] {
        let line = g.flank_line(flank, 4000, dx / 2.0);
        let inset: Vec<[f64; 2]> = line.iter().map(|f| f.point).collect();
        let inside = |f: &&gear::FlankPoint| {
            let r = f.point[0].hypot(f.point[1]);
            r > g.root_radius() + dx && r < g.tip_radius() - dx
        };
        let first = line.iter().find(inside).unwrap().arc_length;
        let last = line.iter().rev().find(inside).unwrap().arc_length;
        let length = last - first;
        let side = if flank == Flank::Right { 1.0 } else { -1.0 };
        let on_flank: Vec<[f64; 2]> = outer
            .iter()
            .copied()
            .filter(|q| {
                let r = q[0].hypot(q[1]);
                q[0] * side > 0.0
                    && q[0].atan2(q[1]).abs() < tau / 2.0
                    && r > g.root_radius() + dx
                    && r < g.tip_radius() - dx
            })
            .collect();
        let worst = on_flank
            .iter()
            .map(|&q| polyline_distance(q, &inset))
            .fold(0.0f64, f64::max);
        println!(
            "{flank:?} flank: {} particles between r_f + dx and r_a - dx (flank length there {:.3} mm = {:.1} dx), \
             largest distance to the inset flank line {:.3e} dx",
            on_flank.len(),
            length * 1e3,
            length / dx,
            worst / dx
        );
        assert!(worst < 1e-3 * dx, "{}", worst / dx);
        assert!((on_flank.len() as f64 - length / dx).abs() < 3.0);
    }
}

#[test]
fn deterministic_and_layers_0_is_the_lattice() {
    let g = gear(42);
    let dx = 0.2e-3;
    for teeth in [Teeth::All, Teeth::Sector(3)] {
        let a = g
            .particles_fitted(teeth, M, 0.5e-3, dx, &pose(), LAYERS)
            .unwrap();
        let b = g
            .particles_fitted(teeth, M, 0.5e-3, dx, &pose(), LAYERS)
            .unwrap();
        assert_eq!(a, b);
        let lattice = g.particles(teeth, M, 0.5e-3, dx, &pose()).unwrap();
        assert_eq!(
            g.particles_fitted(teeth, M, 0.5e-3, dx, &pose(), 0)
                .unwrap(),
            lattice
        );
        assert_ne!(a, lattice);
    }
}

#[test]
fn sector_cuts_and_inner_arc_are_on_the_surface() {
    let (g, dx) = (gear(21), 0.1e-3);
    let tau = 2.0 * PI / 21.0;
    let p = g
        .particles_fitted(Teeth::Sector(3), M, 0.5e-3, dx, &Pose::default(), LAYERS)
        .unwrap();
    let r_i = g.root_radius() - M;
    let (c0, c1) = (
        rotate([0.0, 1.0], -1.5 * tau),
        rotate([0.0, 1.0], 1.5 * tau),
    );
    let cut = |q: [f64; 2]| {
        let ray = |c: [f64; 2]| (c[0] * q[1] - c[1] * q[0]).abs();
        ray(c0).min(ray(c1))
    };
    let mut flagged = 0;
    for (q, &s) in p.positions.iter().zip(&p.on_surface) {
        let r = q[0].hypot(q[1]);
        if cut(*q) < 0.4 * dx || r < r_i + 0.4 * dx {
            assert!(s, "{q:?}");
            flagged += 1;
        }
        if cut(*q) > 1.2 * dx && r > r_i + 1.2 * dx && r < g.root_radius() - dx {
            assert!(!s, "{q:?}");
        }
    }
    println!("{flagged} particles on the cuts and the inner arc");
    assert!(flagged > 0);
}

#[test]
fn extrusion_works_on_fitted_models() {
    let (g, dx, face) = (gear(21), 0.25e-3, 10e-3);
    let p2 = g
        .particles_fitted(Teeth::Sector(1), M, 0.5e-3, dx, &Pose::default(), 2)
        .unwrap();
    let p3 = extrude(&p2, face, dx).unwrap();
    let volume = g.outline(Teeth::Sector(1), M).unwrap().area() * face;
    let rel = (p3.positions.len() as f64 * p3.volume_per_particle - volume) / volume;
    println!(
        "3D: {} particles, volume error {rel:+.2e}",
        p3.positions.len()
    );
    assert_eq!(p3.positions.len(), 40 * p2.positions.len());
    assert!(rel.abs() < 0.02);
    assert_eq!(
        &p3.on_surface[p2.positions.len()..2 * p2.positions.len()],
        &p2.on_surface[..]
    );
}

#[test]
fn refusals_name_layers() {
    let g = gear(21);
    let dx = 0.2e-3;
    let e = g
        .particles_fitted(Teeth::Sector(1), M, 0.5e-3, dx, &Pose::default(), 9)
        .unwrap_err();
    println!("{e}");
    assert_eq!(e.name(), "layers");
    assert!(e.to_string().contains("at most 8"));
    // Tip land 2.80 mm at dx = s_a / 4: room for one layer only.
    let coarse = g.tip_thickness() / 4.0;
    let e = g
        .particles_fitted(Teeth::Sector(1), M, 0.5e-3, coarse, &Pose::default(), 2)
        .unwrap_err();
    println!("{e}");
    assert_eq!(e.name(), "layers");
    assert!(e.to_string().contains("at most 1 layers"));
    assert!(g
        .particles_fitted(Teeth::Sector(1), M, 0.5e-3, coarse, &Pose::default(), 1)
        .is_ok());
    // A rim of 0.6 mm holds two layers at 0.2 mm.
    let e = g
        .particles_fitted(Teeth::Sector(1), 0.6e-3, 0.0, dx, &Pose::default(), 3)
        .unwrap_err();
    println!("{e}");
    assert!(e.to_string().contains("at most 2 layers"));
    // What the lattice refuses is refused too.
    assert_eq!(
        g.particles_fitted(Teeth::Sector(1), M, 0.0, 1e-3, &Pose::default(), 1)
            .unwrap_err()
            .name(),
        "spacing"
    );
}

/// The contact surface of a fitted model: one vertex beside each particle of the outermost layer, on the exact
/// outline (within 1e-4 dx) with a unit normal pointing out of the gear, dx/2 from its particle (corners
/// excepted); a pinned flank point is a vertex exactly, beside a particle dx/2 inside; open for a sector.
#[test]
fn surface_lines_lie_on_the_outline_with_a_vertex_on_each_pin() {
    let g = gear(21);
    let dx = 0.2e-3;
    let pose = pose();
    let cell = fine_cell(&g);
    // A pin on tooth 0's right flank at the reference radius, placed.
    let r = g.reference_radius();
    let pin_gear = g.flank_point(Flank::Right, r).unwrap();
    let pin = pose.apply(pin_gear);
    let p = g
        .particles_fitted_pinned(Teeth::Sector(1), M, 0.5e-3, dx, &pose, 2, &[pin])
        .unwrap();
    assert_eq!(p.surface_lines.len(), 1);
    let line = &p.surface_lines[0];
    assert!(!line.closed);
    assert!(
        line.particles.len() > 100,
        "{} vertices",
        line.particles.len()
    );
    let (mut worst, mut pinned, mut off_half) = (0.0f64, false, 0usize);
    for ((&k, &y), &n) in line.particles.iter().zip(&line.points).zip(&line.normals) {
        let q = to_gear(y, &pose);
        // Only the vertices over the tooth's cell (the sector's root lands reach beyond the cell).
        if q[0].abs() < 0.45 * 2.0 * PI * g.root_radius() / 21.0 {
            worst = worst.max(polyline_distance(q, &cell) / dx);
        }
        assert!((n[0].hypot(n[1]) - 1.0).abs() < 1e-9);
        let x = p.positions[k];
        let out = [y[0] - x[0], y[1] - x[1]];
        // The normal points from the particle out to its vertex.
        assert!(out[0] * n[0] + out[1] * n[1] > 0.0);
        if (out[0].hypot(out[1]) / dx - 0.5).abs() > 1e-3 {
            off_half += 1;
        }
        if (y[0] - pin[0]).hypot(y[1] - pin[1]) < 1e-9 * dx {
            pinned = true;
            assert!((out[0].hypot(out[1]) / dx - 0.5).abs() < 1e-6);
        }
    }
    println!(
        "{} vertices: largest distance from the exact outline {worst:.2e} dx, {off_half} not dx/2 from their \
         particle (corners), pin found: {pinned}",
        line.particles.len()
    );
    assert!(pinned, "no vertex on the pin");
    assert!(worst < 1e-4, "{worst}");
    assert!(off_half <= 8, "{off_half}");
    // A whole gear: closed lines.
    let all = g
        .particles_fitted_pinned(Teeth::All, M, 0.5e-3, dx, &pose, 1, &[pin])
        .unwrap();
    assert!(!all.surface_lines.is_empty() && all.surface_lines.iter().all(|l| l.closed));
}
