//! Contact surfaces of the simple shapes of a case (`[[body]]`), for the surface contact: a closed polyline per
//! boundary through points of the shape's exact surface beside its boundary particles (2D only).
//!
//! The boundary particles of a square lattice are those that miss one of their four lattice neighbours. Each one
//! gets a vertex on the exact surface: for a rectangle, the face of the lattice's own box (half a spacing outside
//! the outer rows, the corners on the corners), for a disc or annulus the circle, along the radius. The vertices
//! are ordered by their polar angle about the shape's centre, counter-clockwise around the outer boundary and
//! clockwise around a hole, so that the body lies on their left.

use crate::case::Shape;
use sph::equations::surface_contact::SurfaceChain;
use sph::Vector;
use std::collections::HashSet;

/// The contact surface of a 2D lattice body of `shape` with particles `positions` (lattice spacing `dx`): one
/// chain for a rectangle or disc, two for an annulus; empty in 3D.
pub fn shape_surface<const D: usize>(
    shape: &Shape,
    positions: &[[f64; 3]],
    dx: f64,
) -> Vec<SurfaceChain<D>> {
    if D != 2 {
        return Vec::new();
    }
    let (lo, hi) = positions.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    );
    // Lattice indices counted from the lowest node.
    let node = |p: &[f64; 3]| {
        (
            ((p[0] - lo[0]) / dx).round() as i64,
            ((p[1] - lo[1]) / dx).round() as i64,
        )
    };
    let nodes: HashSet<(i64, i64)> = positions.iter().map(node).collect();
    let missing = |p: &[f64; 3]| -> [f64; 2] {
        let (i, j) = node(p);
        let mut m = [0.0; 2];
        for (di, dj) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            if !nodes.contains(&(i + di, j + dj)) {
                m[0] += di as f64;
                m[1] += dj as f64;
            }
        }
        m
    };
    let boundary: Vec<usize> = (0..positions.len())
        .filter(|&k| {
            let (i, j) = node(&positions[k]);
            [(1, 0), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .any(|(di, dj)| !nodes.contains(&(i + di, j + dj)))
        })
        .collect();
    let chain = |centre: [f64; 2], members: Vec<(usize, [f64; 2], [f64; 2])>, hole: bool| {
        let mut members = members;
        let angle = |q: &[f64; 2]| (q[1] - centre[1]).atan2(q[0] - centre[0]);
        members.sort_by(|a, b| angle(&a.1).total_cmp(&angle(&b.1)).then(a.0.cmp(&b.0)));
        if hole {
            members.reverse();
        }
        SurfaceChain {
            particles: members.iter().map(|m| m.0).collect(),
            offsets: members
                .iter()
                .map(|(k, q, _)| {
                    let p = positions[*k];
                    vector::<D>([q[0] - p[0], q[1] - p[1]])
                })
                .collect(),
            normals: members.iter().map(|m| vector::<D>(m.2)).collect(),
            closed: true,
        }
    };
    match *shape {
        Shape::Rectangle { .. } => {
            let half = 0.5 * dx;
            let members = boundary
                .iter()
                .map(|&k| {
                    let p = positions[k];
                    let m = missing(&p);
                    let mut q = [p[0], p[1]];
                    for a in 0..2 {
                        if m[a] < 0.0 {
                            q[a] = lo[a] - half;
                        } else if m[a] > 0.0 {
                            q[a] = hi[a] + half;
                        }
                    }
                    let len = m[0].hypot(m[1]).max(f64::MIN_POSITIVE);
                    (k, q, [m[0] / len, m[1] / len])
                })
                .collect();
            let centre = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
            vec![chain(centre, members, false)]
        }
        Shape::Disc { center, radius } => {
            let c = [center[0], center[1]];
            vec![chain(
                c,
                on_circle(&boundary, positions, c, radius, 1.0),
                false,
            )]
        }
        Shape::Annulus {
            center,
            radius,
            inner_radius,
        } => {
            let c = [center[0], center[1]];
            let mid = 0.5 * (radius + inner_radius);
            let (outer, inner): (Vec<usize>, Vec<usize>) = boundary.iter().partition(|&&k| {
                let p = positions[k];
                (p[0] - c[0]).hypot(p[1] - c[1]) > mid
            });
            vec![
                chain(c, on_circle(&outer, positions, c, radius, 1.0), false),
                chain(c, on_circle(&inner, positions, c, inner_radius, -1.0), true),
            ]
        }
        _ => Vec::new(),
    }
}

/// Vertices on the circle of `radius` about `c` along each particle's radius; the normal points outward of the
/// body (`side` +1 for an outer boundary, -1 for a hole).
fn on_circle(
    members: &[usize],
    positions: &[[f64; 3]],
    c: [f64; 2],
    radius: f64,
    side: f64,
) -> Vec<(usize, [f64; 2], [f64; 2])> {
    members
        .iter()
        .map(|&k| {
            let p = positions[k];
            let (x, y) = (p[0] - c[0], p[1] - c[1]);
            let r = x.hypot(y).max(f64::MIN_POSITIVE);
            let u = [x / r, y / r];
            (
                k,
                [c[0] + radius * u[0], c[1] + radius * u[1]],
                [side * u[0], side * u[1]],
            )
        })
        .collect()
}

fn vector<const D: usize>(p: [f64; 2]) -> Vector<D> {
    Vector::<D>::from_fn(|k, _| p.get(k).copied().unwrap_or(0.0))
}
