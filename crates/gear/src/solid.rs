//! 3D particle models of gears: a plane model extruded along z in layers between two exact end planes, and, for a
//! surface-fitted plane model, its contact surface as triangles. The surface is the outline's polylines swept
//! across the face width (flanks, fillets, tip and root land), closed by the two end faces, each triangulated
//! through the particles of its layer.

use crate::error::{metres, mm, GearError};
use crate::outline::Outline;
use crate::particles::{GearParticles, Region, MAX_PARTICLES};
use spade::{ConstrainedDelaunayTriangulation, HasPosition, Point2, Triangulation};
use std::collections::HashMap;

/// A particle model extruded along z.
#[derive(Debug, Clone, PartialEq)]
pub struct GearParticles3 {
    /// Particle centres, metres.
    pub positions: Vec<[f64; 3]>,
    /// Region of each particle.
    pub region: Vec<Region>,
    /// On the surface: in the plane model, or in the first or last layer (the end faces).
    pub on_surface: Vec<bool>,
    /// In the first or the last layer: the particles whose outer side is an end face.
    pub end_face: Vec<bool>,
    /// The plane model's area per particle times the layer spacing, m^3.
    pub volume_per_particle: f64,
    /// Volume of each particle, m^3: the plane model's area times the layer spacing (empty where the plane model
    /// gives none).
    pub volumes: Vec<f64>,
    /// The plane model's spacing dx, metres.
    pub spacing: f64,
    /// Spacing of the layers along z, metres: the face width over the number of layers, within dx / 3 of dx.
    pub layer_spacing: f64,
    /// Number of layers.
    pub layers: usize,
    /// The contact surface of a surface-fitted model ([`extrude_fitted`]); `None` from [`extrude`].
    pub surface: Option<SurfaceMesh3>,
}

/// A triangulated surface through particles: vertex `k` lies at `points[k]`, beside particle `particles[k]`, with
/// the outward unit normal `normals[k]` (at an edge between the swept outline and an end face, the normalised sum
/// of both), and moves as the point `carried[k]` of its particle's layer does; each triangle names three
/// vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceMesh3 {
    /// The particle of each vertex, as an index into [`GearParticles3::positions`]. A particle of an end layer
    /// carries the vertex of its layer's row and that of the end plane.
    pub particles: Vec<usize>,
    /// The vertices, metres: points of the exact outline (z = +-face_width / 2 at the end faces) or of an end face.
    pub points: Vec<[f64; 3]>,
    /// The point whose motion each vertex follows, metres: the vertex itself, but on an end plane its point in
    /// the plane of its particle's layer, half a layer inside, so that the rows of vertices load the layers of
    /// particles evenly.
    pub carried: Vec<[f64; 3]>,
    /// Outward unit normal at each vertex.
    pub normals: Vec<[f64; 3]>,
    /// The triangles, as indices into the vertices: first the swept surface's (flanks, fillets, tip, root land),
    /// then the end faces'.
    pub triangles: Vec<[usize; 3]>,
    /// How many of the triangles are the swept surface's.
    pub swept_triangles: usize,
}

impl SurfaceMesh3 {
    /// Area of triangle `t`, m^2.
    pub fn triangle_area(&self, t: usize) -> f64 {
        let [a, b, c] = self.triangles[t].map(|v| self.points[v]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [
            u[1] * w[2] - u[2] * w[1],
            u[2] * w[0] - u[0] * w[2],
            u[0] * w[1] - u[1] * w[0],
        ];
        0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
    }
}

/// Extrudes a plane model into n = `round(face_width / dx)` layers (at least one) of spacing
/// dz = face_width / n at z = (k + 1/2) dz - face_width / 2, k = 0..n: the end faces, dz / 2 outside the first and
/// last layers, are the exact planes z = +-face_width / 2. Order: layer by layer, each in the plane model's order.
pub fn extrude(
    particles: &GearParticles,
    face_width: f64,
    dx: f64,
) -> Result<GearParticles3, GearError> {
    if !(dx.is_finite() && dx > 0.0) {
        return Err(GearError::parameter(
            "spacing",
            metres(dx),
            "must be above 0",
        ));
    }
    if !(face_width.is_finite() && face_width >= dx) {
        return Err(GearError::parameter(
            "face_width",
            metres(face_width),
            format!("must be at least one particle spacing ({})", mm(dx)),
        ));
    }
    let layers = ((face_width / dx).round() as usize).max(1);
    if layers.saturating_mul(particles.positions.len()) > MAX_PARTICLES {
        return Err(GearError::parameter(
            "spacing",
            metres(dx),
            format!(
                "{} layers of {} particles exceed {MAX_PARTICLES}",
                layers,
                particles.positions.len()
            ),
        ));
    }
    let dz = face_width / layers as f64;
    let n = layers * particles.positions.len();
    let mut out = GearParticles3 {
        positions: Vec::with_capacity(n),
        region: Vec::with_capacity(n),
        on_surface: Vec::with_capacity(n),
        end_face: Vec::with_capacity(n),
        volume_per_particle: particles.volume_per_particle * dz,
        volumes: Vec::new(),
        spacing: dx,
        layer_spacing: dz,
        layers,
        surface: None,
    };
    for k in 0..layers {
        let z = layer_z(k, dz, face_width);
        let end_face = k == 0 || k + 1 == layers;
        for (idx, p) in particles.positions.iter().enumerate() {
            out.positions.push([p[0], p[1], z]);
            out.region.push(particles.region[idx]);
            out.on_surface.push(end_face || particles.on_surface[idx]);
            out.end_face.push(end_face);
        }
        out.volumes.extend(particles.volumes.iter().map(|v| v * dz));
    }
    Ok(out)
}

/// Rows of surface vertices across the face of a model of `layers` layers ([`extrude_fitted`]): one at each end
/// plane and one in the plane of each layer.
pub fn surface_rows(layers: usize) -> usize {
    layers + 2
}

/// z of row `row` of [`surface_rows`]`(layers)` across `face_width`: -face_width / 2 for the first,
/// face_width / 2 for the last, and in between the planes of the layers.
pub fn row_z(row: usize, layers: usize, face_width: f64) -> f64 {
    if row == 0 {
        return -0.5 * face_width;
    }
    if row > layers {
        return 0.5 * face_width;
    }
    layer_z(row - 1, face_width / layers as f64, face_width)
}

/// The layer whose particles carry row `row` of [`surface_rows`]`(layers)`.
fn row_layer(row: usize, layers: usize) -> usize {
    row.saturating_sub(1).min(layers - 1)
}

/// z of layer `k` of spacing `dz` across `face_width`.
fn layer_z(k: usize, dz: f64, face_width: f64) -> f64 {
    (k as f64 + 0.5) * dz - 0.5 * face_width
}

/// [`extrude`] of a surface-fitted plane model, with its contact surface ([`GearParticles3::surface`]).
///
/// The surface lines of the plane model are swept across the face width: one row of vertices in the plane of each
/// layer, beside that layer's particle of the outermost fitted layer, and one on each end plane, carried by the
/// end layer's particles ([`row_z`]), so that the swept surface spans the whole face width and each layer's
/// particles carry the row in their own plane. Each end face is the constrained Delaunay
/// triangulation of its layer's particles (those of the surface lines at their outline points) with the surface
/// lines as edges, less the triangles outside `outline` (the placed outline of the model, which holds what the
/// lines leave open: the root spaces, a sector's cuts, the rim or bore) and the slivers along the unfitted
/// boundaries, where the end face then ends on its outermost lattice particles.
///
/// Refused: a plane model without surface lines, or fewer than 2 layers (the swept surface needs a row at each end
/// face).
pub fn extrude_fitted(
    particles: &GearParticles,
    face_width: f64,
    dx: f64,
    outline: &Outline,
) -> Result<GearParticles3, GearError> {
    if particles.surface_lines.is_empty() {
        return Err(GearError::parameter(
            "surface_layers",
            "0".to_string(),
            "a 3D contact surface is swept from the surface-fitted layers: at least 1",
        ));
    }
    let mut out = extrude(particles, face_width, dx)?;
    if out.layers < 2 {
        return Err(GearError::parameter(
            "face_width",
            metres(face_width),
            format!(
                "the contact surface needs at least two layers across the face: at least {}",
                mm(1.5 * dx)
            ),
        ));
    }
    out.surface = Some(SurfaceBuilder::new(particles, &out, face_width).build(outline));
    Ok(out)
}

/// Builds the contact surface of an extruded fitted model.
struct SurfaceBuilder<'a> {
    plane: &'a GearParticles,
    layers: usize,
    face_width: f64,
    mesh: SurfaceMesh3,
    /// The vertex of each (row, plane particle), where it has one.
    vertex: HashMap<(usize, usize), usize>,
}

impl<'a> SurfaceBuilder<'a> {
    fn new(plane: &'a GearParticles, solid: &GearParticles3, face_width: f64) -> Self {
        SurfaceBuilder {
            plane,
            layers: solid.layers,
            face_width,
            mesh: SurfaceMesh3 {
                particles: Vec::new(),
                points: Vec::new(),
                carried: Vec::new(),
                normals: Vec::new(),
                triangles: Vec::new(),
                swept_triangles: 0,
            },
            vertex: HashMap::new(),
        }
    }

    fn rows(&self) -> usize {
        surface_rows(self.layers)
    }

    fn build(mut self, outline: &Outline) -> SurfaceMesh3 {
        self.sweep_lines();
        self.mesh.swept_triangles = self.mesh.triangles.len();
        let faces = end_face_triangles(self.plane, outline, MAX_END_EDGE * self.plane.spacing);
        for row in [0, self.rows() - 1] {
            for t in &faces {
                let tri = t.map(|k| self.end_vertex(row, k));
                self.mesh.triangles.push(tri);
            }
        }
        self.mesh
    }

    /// Pushes the vertex of plane particle `k` in `row` at `(x, y)` of `point`, carried by the row's layer.
    fn push_vertex(&mut self, row: usize, k: usize, point: [f64; 2], normal: [f64; 3]) -> usize {
        let v = self.mesh.particles.len();
        let layer = row_layer(row, self.layers);
        let z = row_z(row, self.layers, self.face_width);
        let carried_z = layer_z(layer, self.face_width / self.layers as f64, self.face_width);
        self.mesh
            .particles
            .push(layer * self.plane.positions.len() + k);
        self.mesh.points.push([point[0], point[1], z]);
        self.mesh.carried.push([point[0], point[1], carried_z]);
        self.mesh.normals.push(normal);
        self.vertex.insert((row, k), v);
        v
    }

    /// The rows of the surface lines, joined into two triangles per quad.
    fn sweep_lines(&mut self) {
        let plane = self.plane;
        let rows_count = self.rows();
        for line in &plane.surface_lines {
            let n = line.particles.len();
            let mut rows = Vec::with_capacity(rows_count);
            for r in 0..rows_count {
                // At an end face the normal leans half-way towards the face's.
                let lean: f64 = if r == 0 {
                    -1.0
                } else if r + 1 == rows_count {
                    1.0
                } else {
                    0.0
                };
                let row: Vec<usize> = (0..n)
                    .map(|i| {
                        let (p, nv) = (line.points[i], line.normals[i]);
                        let norm = (1.0 + lean * lean).sqrt();
                        self.push_vertex(
                            r,
                            line.particles[i],
                            p,
                            [nv[0] / norm, nv[1] / norm, lean / norm],
                        )
                    })
                    .collect();
                rows.push(row);
            }
            let segments = if line.closed { n } else { n.saturating_sub(1) };
            for r in 0..rows_count - 1 {
                let (a, b) = (&rows[r], &rows[r + 1]);
                for i in 0..segments {
                    let j = (i + 1) % n;
                    self.mesh.triangles.push([a[i], a[j], b[j]]);
                    self.mesh.triangles.push([a[i], b[j], b[i]]);
                }
            }
        }
    }

    /// The vertex of plane particle `k` on the end face of `row` (the first or the last): its surface-line
    /// vertex, or a new one on the end plane.
    fn end_vertex(&mut self, row: usize, k: usize) -> usize {
        if let Some(&v) = self.vertex.get(&(row, k)) {
            return v;
        }
        let side = if row == 0 { -1.0 } else { 1.0 };
        let p = self.plane.positions[k];
        self.push_vertex(row, k, p, [0.0, 0.0, side])
    }
}

/// A point of the end-face triangulation: plane particle `k` at `at`.
#[derive(Clone, Copy, Debug)]
struct FacePoint {
    k: usize,
    at: Point2<f64>,
}

impl HasPosition for FacePoint {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.at
    }
}

/// Longest edge of an end face's triangles, in spacings: the lattice's diagonals (1.41) and the joints of the fitted
/// layers to the lattice are shorter; the slivers that the triangulation lays along the staircase of lattice
/// particles at a sector's cuts and the rim are longer, and would make the contact search reach far.
const MAX_END_EDGE: f64 = 2.0;

/// The triangles of an end face, as plane-particle indices: the constrained Delaunay triangulation of the plane
/// model's particles (those of the surface lines at their outline points), the surface lines its constraint
/// edges, less the triangles whose centroid lies outside `outline` or with an edge longer than `longest`.
fn end_face_triangles(plane: &GearParticles, outline: &Outline, longest: f64) -> Vec<[usize; 3]> {
    let mut at: Vec<[f64; 2]> = plane.positions.clone();
    for line in &plane.surface_lines {
        for (&k, p) in line.particles.iter().zip(&line.points) {
            at[k] = *p;
        }
    }
    let points: Vec<FacePoint> = at
        .iter()
        .enumerate()
        .map(|(k, p)| FacePoint {
            k,
            at: Point2::new(p[0], p[1]),
        })
        .collect();
    let mut edges = Vec::new();
    for line in &plane.surface_lines {
        let n = line.particles.len();
        let segments = if line.closed { n } else { n.saturating_sub(1) };
        edges.extend((0..segments).map(|i| [line.particles[i], line.particles[(i + 1) % n]]));
    }
    // A written triangulation would not be shorter or surer than spade's: it keeps the constraint edges (the
    // outline segments) and handles the nearly collinear points of the fitted layers robustly.
    let cdt = ConstrainedDelaunayTriangulation::<FacePoint>::bulk_load_cdt(points, edges)
        .unwrap_or_else(|_| {
            // The surface lines are simple polylines of distinct points; without them as constraints the end face
            // is still triangulated, through the same points.
            ConstrainedDelaunayTriangulation::<FacePoint>::bulk_load(
                at.iter()
                    .enumerate()
                    .map(|(k, p)| FacePoint {
                        k,
                        at: Point2::new(p[0], p[1]),
                    })
                    .collect(),
            )
            .expect("finite points")
        });
    cdt.inner_faces()
        .filter_map(|f| {
            let tri = f.vertices().map(|v| v.data().k);
            let c = tri.iter().fold([0.0, 0.0], |c, &k| {
                [c[0] + at[k][0] / 3.0, c[1] + at[k][1] / 3.0]
            });
            let short = (0..3).all(|e| {
                let (a, b) = (at[tri[e]], at[tri[(e + 1) % 3]]);
                (a[0] - b[0]).hypot(a[1] - b[1]) <= longest
            });
            (short && outline.contains(c)).then_some(tri)
        })
        .collect()
}
