//! 3D particle models: the extrusion between exact end planes, and the triangulated contact surface of a
//! surface-fitted model (the swept outline and the two end faces).

use gear::{
    extrude, extrude_fitted, Gear, GearParticles, GearParticles3, GearSpec, Pose, SurfaceMesh3,
    Teeth,
};
use std::collections::HashMap;

const M: f64 = 4e-3;
const DX: f64 = 0.4e-3;

fn gear(z: u32) -> Gear {
    Gear::new(GearSpec::new(M, z)).unwrap()
}

fn pose() -> Pose {
    Pose {
        centre: [0.013, -0.002],
        rotation: 0.7,
    }
}

fn fitted(g: &Gear, teeth: Teeth) -> GearParticles {
    g.particles_fitted(teeth, M, 0.5e-3, DX, &pose(), 2)
        .unwrap()
}

fn solid(g: &Gear, teeth: Teeth, face: f64) -> (GearParticles, GearParticles3) {
    let p2 = fitted(g, teeth);
    let outline = g.outline(teeth, M).unwrap().transformed(&pose());
    let p3 = extrude_fitted(&p2, face, DX, &outline).unwrap();
    (p2, p3)
}

/// How many triangles hold each edge.
fn edge_counts(mesh: &SurfaceMesh3) -> HashMap<(usize, usize), usize> {
    let mut count = HashMap::new();
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    count
}

fn radius(p: [f64; 3]) -> f64 {
    (p[0] - pose().centre[0]).hypot(p[1] - pose().centre[1])
}

/// Length of the plane model's surface lines, m.
fn line_length(p2: &GearParticles) -> f64 {
    p2.surface_lines
        .iter()
        .map(|l| {
            let n = l.points.len();
            let segments = if l.closed { n } else { n - 1 };
            (0..segments)
                .map(|i| {
                    let (a, b) = (l.points[i], l.points[(i + 1) % n]);
                    (b[0] - a[0]).hypot(b[1] - a[1])
                })
                .sum::<f64>()
        })
        .sum()
}

#[test]
fn the_end_faces_are_the_exact_planes_of_the_face_width() {
    let g = gear(21);
    let p2 = g
        .particles(Teeth::Sector(1), M, 0.5e-3, DX, &Pose::default())
        .unwrap();
    // 10.1 mm over 0.4 mm: 25 layers of 0.404 mm.
    let face = 10.1e-3;
    let p3 = extrude(&p2, face, DX).unwrap();
    assert_eq!(p3.layers, 25);
    assert!((p3.layer_spacing - face / 25.0).abs() < 1e-18);
    let zmin = p3
        .positions
        .iter()
        .map(|q| q[2])
        .fold(f64::INFINITY, f64::min);
    let zmax = p3
        .positions
        .iter()
        .map(|q| q[2])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!((zmin - p3.layer_spacing / 2.0 + face / 2.0).abs() < 1e-15);
    assert!((zmax + p3.layer_spacing / 2.0 - face / 2.0).abs() < 1e-15);
    let ends = p3.end_face.iter().filter(|&&e| e).count();
    assert_eq!(ends, 2 * p2.positions.len());
    assert!(p3
        .end_face
        .iter()
        .zip(&p3.on_surface)
        .all(|(e, s)| !e || *s));
    let volume = p3.volume_per_particle * p3.positions.len() as f64;
    let expected = p2.volume_per_particle * p2.positions.len() as f64 * face;
    assert!((volume - expected).abs() < 1e-12 * expected);
}

#[test]
fn a_whole_gear_surface_is_closed_but_at_the_unfitted_rim() {
    let g = gear(21);
    let face = 4e-3;
    let (p2, p3) = solid(&g, Teeth::All, face);
    let mesh = p3.surface.as_ref().unwrap();
    println!(
        "{} particles, {} vertices, {} triangles",
        p3.positions.len(),
        mesh.points.len(),
        mesh.triangles.len()
    );
    // One vertex per particle, two for the particles of the end layers' surface lines (their layer's row and the
    // end plane's).
    let mut carried: HashMap<usize, usize> = HashMap::new();
    for &p in &mesh.particles {
        *carried.entry(p).or_insert(0) += 1;
    }
    let n2 = p2.positions.len();
    for (&p, &count) in &carried {
        let layer = p / n2;
        let end = layer == 0 || layer + 1 == p3.layers;
        assert!(
            count == 1 || (count == 2 && end),
            "particle {p} carries {count}"
        );
    }
    // Every edge is held by two triangles, but along the rim's inner circle, which no surface line fits: there the
    // end faces end on their lattice particles, within two spacings of the rim radius.
    let r_i = g.root_radius() - M;
    let mut open = 0;
    for (&(a, b), &n) in &edge_counts(mesh) {
        assert!(n <= 2, "edge held by {n} triangles");
        if n == 1 {
            open += 1;
            for v in [a, b] {
                let r = radius(mesh.points[v]);
                assert!(r < r_i + 2.0 * DX, "open edge at r = {r}");
                assert!((mesh.points[v][2].abs() - 0.5 * face).abs() < 1e-15);
            }
        }
    }
    assert!(open > 0);
    // The swept surface's triangles come first; the rest are the end faces', all on the end planes.
    for t in &mesh.triangles[mesh.swept_triangles..] {
        assert!(t
            .iter()
            .all(|&v| (mesh.points[v][2].abs() - 0.5 * face).abs() < 1e-15));
    }
    for t in &mesh.triangles[..mesh.swept_triangles] {
        assert!(t.iter().any(|&v| mesh.points[v][2].abs() < 0.5 * face));
    }
    // The swept surface is the outline's length times the face width; each end face the outline's area less the
    // strip between the rim circle and its lattice particles (at most a spacing deep).
    let side: f64 = (0..mesh.triangles.len())
        .filter(|&t| {
            mesh.triangles[t]
                .iter()
                .any(|&v| mesh.normals[v][2].abs() < 0.99)
        })
        .map(|t| mesh.triangle_area(t))
        .sum();
    let total: f64 = (0..mesh.triangles.len())
        .map(|t| mesh.triangle_area(t))
        .sum();
    let swept = line_length(&p2) * face;
    let area = g.outline(Teeth::All, M).unwrap().area();
    let end = 0.5 * (total - swept);
    let strip = std::f64::consts::TAU * r_i * DX;
    println!(
        "swept {swept:.6e} (sum of side triangles {side:.6e}), end face {end:.6e} of outline area {area:.6e}"
    );
    assert!(end < area && end > area - strip, "end face {end} of {area}");
    assert!((side - swept).abs() < 1e-9 * swept || side > swept);
}

#[test]
fn vertices_lie_on_the_outline_or_the_end_planes_with_outward_normals() {
    let g = gear(21);
    let face = 3.2e-3;
    let (p2, p3) = solid(&g, Teeth::Sector(3), face);
    let mesh = p3.surface.as_ref().unwrap();
    let n2 = p2.positions.len();
    let on_line: HashMap<usize, ([f64; 2], [f64; 2])> = p2
        .surface_lines
        .iter()
        .flat_map(|l| {
            l.particles
                .iter()
                .zip(l.points.iter().zip(&l.normals))
                .map(|(&k, (&p, &n))| (k, (p, n)))
        })
        .collect();
    for v in 0..mesh.points.len() {
        let (q, nv) = (mesh.points[v], mesh.normals[v]);
        let particle = mesh.particles[v];
        let (layer, k) = (particle / n2, particle % n2);
        let x = p3.positions[particle];
        // Every vertex moves as its point in its particle's layer does.
        assert_eq!(mesh.carried[v], [q[0], q[1], x[2]]);
        assert!((nv[0].powi(2) + nv[1].powi(2) + nv[2].powi(2) - 1.0).abs() < 1e-12);
        let end = layer == 0 || layer + 1 == p3.layers;
        match on_line.get(&k) {
            Some(&(p, n)) => {
                assert_eq!([q[0], q[1]], p);
                // A row in the plane of its particle's layer, or on an end plane beside an end layer.
                let on_end_plane = (q[2].abs() - 0.5 * face).abs() < 1e-15;
                assert!(
                    on_end_plane || (q[2] - x[2]).abs() < 1e-15,
                    "row at {}",
                    q[2]
                );
                if on_end_plane {
                    assert!(end);
                    assert!((q[2] - x[2]).abs() <= 0.5 * p3.layer_spacing + 1e-15);
                    assert!((nv[2].abs() - 0.5f64.sqrt()).abs() < 1e-12);
                } else {
                    assert_eq!([nv[0], nv[1], nv[2]], [n[0], n[1], 0.0]);
                }
            }
            None => {
                assert!(end, "vertex of an inner particle off the end faces");
                assert_eq!([q[0], q[1]], [x[0], x[1]]);
                assert_eq!(q[2], 0.5 * face * nv[2]);
                assert_eq!(nv[2].abs(), 1.0);
            }
        }
    }
    // Each triangle faces the way its vertices' normals do (within 60 degrees: at the corners of the tip the
    // outline turns through up to 90 degrees between two vertices); the end faces' lie within the outline.
    let outline = g.outline(Teeth::Sector(3), M).unwrap().transformed(&pose());
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|v| mesh.points[v]);
        let (u, w) = (
            [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
            [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
        );
        let n = [
            u[1] * w[2] - u[2] * w[1],
            u[2] * w[0] - u[0] * w[2],
            u[0] * w[1] - u[1] * w[0],
        ];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        assert!(len > 0.0, "degenerate triangle");
        let mean = t.iter().fold([0.0; 3], |m, &v| {
            [
                m[0] + mesh.normals[v][0],
                m[1] + mesh.normals[v][1],
                m[2] + mesh.normals[v][2],
            ]
        });
        let mlen = (mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]).sqrt();
        let cos = (n[0] * mean[0] + n[1] * mean[1] + n[2] * mean[2]).abs() / (len * mlen);
        assert!(
            cos > 0.5,
            "triangle {t:?} at {cos} to its vertices' normals"
        );
        // An end-face triangle (the swept ones join two rows of different z).
        if a[2] == b[2] && b[2] == c[2] {
            let centroid = [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0];
            assert!(outline.contains(centroid));
            assert_eq!(a[2].abs(), 0.5 * face);
        }
    }
}

#[test]
fn refusals_name_the_surface_layers_and_the_face_width() {
    let g = gear(21);
    let outline = g.outline(Teeth::Sector(1), M).unwrap().transformed(&pose());
    let lattice = g
        .particles(Teeth::Sector(1), M, 0.5e-3, DX, &pose())
        .unwrap();
    let e = extrude_fitted(&lattice, 4e-3, DX, &outline).unwrap_err();
    println!("{e}");
    assert_eq!(e.name(), "surface_layers");
    let e = extrude_fitted(&fitted(&g, Teeth::Sector(1)), 0.5e-3, DX, &outline).unwrap_err();
    println!("{e}");
    assert_eq!(e.name(), "face_width");
}
