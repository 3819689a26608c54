//! The 3D contact surfaces: the input ([`SurfaceMesh`], triangles through surface points carried by surface
//! particles), their topology ([`Facets`]: each vertex's triangles, the open edges) and the building of the
//! contact's vertices from them (tributary areas a third of each adjacent triangle's area).

use super::SurfaceContact;
use crate::math::{Real, Vector};

/// A contact surface of a body in 3D: triangles through surface points carried by surface particles. Vertex `k`
/// lies at `X_p + offsets[k]` of particle `p = particles[k]`, with the outward reference normal `normals[k]`; each
/// triangle names three vertices of this mesh. The triangles' winding is free: each one's outward side is the side
/// of its vertices' normals. A closed surface has every edge shared by two triangles; an open one ends at the
/// edges that are not.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceMesh<const D: usize> {
    /// The particle of each vertex, as an index into the body's particles.
    pub particles: Vec<usize>,
    /// Reference vector from each vertex's particle to its surface point, m.
    pub offsets: Vec<Vector<D>>,
    /// Reference vector from each vertex's particle to the point whose motion the vertex follows, m; empty: the
    /// surface point itself (`offsets`). A vertex on an end plane half a layer beyond its particle's layer
    /// follows its layer's point, so that the rows of vertices load the layers of particles evenly (linear
    /// extrapolation over the half layer overloads the end layers: +38% on a plane-strain slice).
    pub carried_offsets: Vec<Vector<D>>,
    /// Outward unit normal of the surface at each vertex, reference configuration.
    pub normals: Vec<Vector<D>>,
    /// The triangles, as indices into this mesh's vertices.
    pub triangles: Vec<[usize; 3]>,
}

/// The triangles of all 3D contact surfaces, by the contact's vertex indices, and their adjacency.
#[derive(Clone, Debug, Default)]
pub(super) struct Facets {
    /// The three vertices of each triangle.
    pub(super) triangles: Vec<[u32; 3]>,
    /// Start of each vertex's triangles in `incident`.
    incident_start: Vec<u32>,
    /// The triangles of each vertex.
    incident: Vec<u32>,
    /// Edge `k` of a triangle (from its vertex `k` to vertex `k + 1`) belongs to no other triangle.
    pub(super) open_edge: Vec<[bool; 3]>,
    /// The vertex lies on an open edge.
    pub(super) open_vertex: Vec<bool>,
}

impl Facets {
    /// The topology of `triangles` over `vertices` vertices.
    fn new(triangles: Vec<[u32; 3]>, vertices: usize) -> Self {
        let mut count = vec![0u32; vertices + 1];
        for t in &triangles {
            for &v in t {
                count[v as usize + 1] += 1;
            }
        }
        for v in 0..vertices {
            count[v + 1] += count[v];
        }
        let incident_start = count.clone();
        let mut incident = vec![0u32; triangles.len() * 3];
        let mut fill = count;
        for (f, t) in triangles.iter().enumerate() {
            for &v in t {
                incident[fill[v as usize] as usize] = f as u32;
                fill[v as usize] += 1;
            }
        }
        // Each edge as (lower vertex, higher vertex, triangle, edge); an edge met once is open.
        let mut edges: Vec<(u32, u32, u32, u8)> = Vec::with_capacity(triangles.len() * 3);
        for (f, t) in triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                edges.push((a.min(b), a.max(b), f as u32, k as u8));
            }
        }
        edges.sort_unstable();
        let mut open_edge = vec![[false; 3]; triangles.len()];
        let mut open_vertex = vec![false; vertices];
        let mut i = 0;
        while i < edges.len() {
            let mut j = i + 1;
            while j < edges.len() && edges[j].0 == edges[i].0 && edges[j].1 == edges[i].1 {
                j += 1;
            }
            if j == i + 1 {
                let (a, b, f, k) = edges[i];
                open_edge[f as usize][k as usize] = true;
                open_vertex[a as usize] = true;
                open_vertex[b as usize] = true;
            }
            i = j;
        }
        Facets {
            triangles,
            incident_start,
            incident,
            open_edge,
            open_vertex,
        }
    }

    /// No triangles (the 2D contact).
    pub(super) fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// The triangles of vertex `v`.
    pub(super) fn of_vertex(&self, v: usize) -> &[u32] {
        &self.incident[self.incident_start[v] as usize..self.incident_start[v + 1] as usize]
    }

    /// The vertices of triangle `f`.
    pub(super) fn vertices(&self, f: u32) -> [usize; 3] {
        self.triangles[f as usize].map(|v| v as usize)
    }

    /// The triangle's lowest vertex, through which a search over vertices visits it once.
    pub(super) fn owner(&self, f: u32) -> u32 {
        let t = self.triangles[f as usize];
        t[0].min(t[1]).min(t[2])
    }
}

/// `a x b` of 3-vectors.
pub(super) fn cross<const D: usize>(a: &Vector<D>, b: &Vector<D>) -> Vector<D> {
    let mut c = Vector::<D>::zeros();
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
    c
}

impl<const D: usize> SurfaceContact<D> {
    /// Builds the 3D contact surfaces: `meshes[b]` are body `b`'s triangulated surfaces, with particle indices
    /// already mapped to the solver's particle order; `carriers` and `spacing` as for [`SurfaceContact::new`].
    /// Each vertex's tributary area is a third of the area of each of its triangles.
    pub fn from_meshes(
        meshes: &[Vec<SurfaceMesh<D>>],
        reference: &[Vector<D>],
        spacing: &[Real],
        carriers: impl Fn(usize, &Vector<D>) -> Vec<(u32, Real)>,
    ) -> Self {
        assert_eq!(D, 3, "triangulated contact surfaces are 3D");
        let mut s = SurfaceContact::<D>::default();
        let mut triangles = Vec::new();
        let mut carried = Vec::new();
        for (b, body_meshes) in meshes.iter().enumerate() {
            for mesh in body_meshes {
                let first = s.particle.len() as u32;
                for k in 0..mesh.particles.len() {
                    s.particle.push(mesh.particles[k] as u32);
                    s.body.push(b as u16);
                    s.offset0.push(mesh.offsets[k]);
                    s.normal0.push(mesh.normals[k].normalize());
                    carried.push(*mesh.carried_offsets.get(k).unwrap_or(&mesh.offsets[k]));
                }
                triangles.extend(mesh.triangles.iter().map(|t| t.map(|v| first + v as u32)));
            }
        }
        s.set_up_vertices(reference, spacing, &carried, carriers);
        s.facets = Facets::new(triangles, s.particle.len());
        s.area = vec![0.0; s.particle.len()];
        for t in &s.facets.triangles {
            let [a, b, c] = t.map(|v| s.position[v as usize]);
            let third = cross(&(b - a), &(c - a)).norm() / 6.0;
            for &v in t {
                s.area[v as usize] += third;
            }
            for (p, q) in [(a, b), (b, c), (c, a)] {
                s.longest = s.longest.max((q - p).norm());
            }
        }
        s
    }
}
