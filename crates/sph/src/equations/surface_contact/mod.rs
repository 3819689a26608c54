//! Surface-to-surface penalty contact between bodies (2D and 3D): contact at the bodies' surfaces, not at the
//! particle lattice. The 2D law is described first; the 3D one (triangles) after it, under **3D**.
//!
//! **Surfaces.** Each body's contact surface is a set of polylines ([`SurfaceChain`]) through surface points
//! attached to surface particles: vertex `v` of particle `p` lies at `y_v = x_p + F_p d_v`, with `d_v` the
//! reference vector from the particle to the exact surface (the gear outline, a block's face), carried by the
//! particle's deformation gradient `F_p`; its outward normal is `n_v ~ F_p^-T N_v`. A chain runs with the body on
//! its left (counter-clockwise around the body). With the total-Lagrangian `F_p = I + [sum_j V0_j (u_j - u_p)
//! (x) g_pj] B0_p` the vertex is an affine function of the displacements, `y_v = Y_v + sum_k c_vk u_k`
//! (`c_vj = V0_j g_pj . B0_p d_v`, `c_vp = 1 - sum_j c_vj`): its velocity is `sum_k c_vk v_k`, and a force on
//! it acts on the particles as `c_vk f` (its exact virtual work; linear momentum is kept).
//!
//! **Gap.** Each vertex of one body (the slave) is projected onto the nearest segment of every other body's
//! surface (the master): closest point `c` at parameter `eta` of segment `a b`, the segment's outward normal
//! `n`, and the gap `g = (y_v - c) . n` (negative: penetration), the distance to the segment's line, whose
//! gradient gives the forces `f n` on the slave and `-(1 - eta) f n`, `-eta f n` on `a` and `b` exactly (Wriggers
//! 2006, sec. 8.3). Vertex-to-vertex at first touch (the gears' surfaces are sampled with a vertex on
//! each side exactly at the contact point) this is the exact distance of the two outlines along the normal, so
//! contact begins when the exact surfaces meet.
//!
//! **Law.** Normal force on the slave vertex `f_n = max(0, eps A_v (-g) - c_d A_v dg/dt)`, with the penalty
//! per unit area `eps = s M / dx` (dx the slave vertex's particle spacing, M the P-wave modulus, `s` the
//! stiffness scale: a contact layer as stiff in compression as a layer dx of the bulk), `A_v` the vertex's
//! tributary length (half of each adjacent segment),
//! and the dashpot `c_d = 2 zeta sqrt(eps rho dx / 2)` (`zeta` the fraction of critical damping of a surface
//! layer of half a spacing); never pulling. Coulomb friction (`mu`) as an elastic-slip law: a tangential force
//! `T` kept per slave vertex, `T <- T - eps A_v w_t dt` with `w_t` the tangential slip velocity measured on the
//! surfaces, capped at `mu f_n` (slip) and zero out of contact.
//!
//! **Reaction.** The slave vertex stands for its tributary piece of surface; its force is spread, opposite, over
//! the image of that piece on the master surface, with the master's linear shape functions integrated exactly
//! over it. A uniform pressure between flat faces with unlike spacings therefore loads both faces uniformly
//! (the contact patch test), and linear momentum is exact (each force has its equal and opposite reaction).
//! The spread differs from the exact gradient of the contact energy (`-(1 - eta) f n`, `-eta f n` on the
//! master's vertices) by forces that sum to zero but have a small moment, so energy and angular momentum are
//! conserved only up to it: 0.2% of the energy on discs sliding through an impact (docs/validation.md).
//!
//! **Symmetry.** Every body is slave and master in turn; the two passes are averaged (each with weight 1/2), so
//! neither surface is privileged.
//!
//! **Stable time step.** A vertex of tributary length `A` on a particle of mass `m` oscillates against the other
//! body at most at `omega^2 = 2 eps A / m`; leapfrog needs `dt omega < 2`. With `s = 1`, `A = dx`,
//! `m = rho dx^2`: `omega = sqrt(2) c_p / dx`, below the bulk lattice's `2 c_p / dx`. Both `eps` and the time
//! step scale as 1/dx and dx: the contact is refined with the particles.
//!
//! **3D.** A body's surface is a set of triangles ([`SurfaceMesh`]) through vertices carried exactly as in 2D.
//! Each vertex of one body is projected on the nearest triangle of another (closest point `c` on the triangle,
//! barycentric weights `w`), which gives the contact's normal `n` (the triangle's own, outward), the
//! pass-through and reach checks with `(y_v - c) . n`; no contact beyond an open edge of the master surface. The
//! gap itself is taken to the master's image point `c_I = sum_j W_j y_j`, with the weights `W_j` that spread the
//! reaction (below): `g = (y_v - c_I) . n`. Between flat faces `c_I` lies in the triangles' plane and `g` is the
//! distance to it, as with `c`; with `c_I` the spread reactions are the gradient of the energy (up to the weights'
//! own variation), which the barycentric closest point `c` would not make them: through a face-to-face impact of
//! boxes the energy is kept within 0.46%, against 1.26% with the gap to `c` (0.12% with barycentric reactions,
//! which fail the patch test). The law is the
//! 2D one with `A_v` the vertex's tributary area, a third of each adjacent triangle's area, and the friction's
//! slip the relative velocity's part in the tangent plane. The reaction is spread over the image of the vertex's
//! tributary cell (its third of each triangle: the quadrilateral vertex - edge midpoint - centroid - edge
//! midpoint) on the master surface: each quadrilateral is projected along every facing master triangle's normal
//! onto its plane, clipped to the triangle, and the triangle's linear shape functions are integrated exactly over
//! the clipped piece. Between flat faces the cells tile the master exactly, so a uniform pressure loads both faces
//! uniformly (the patch test, exactly); the barycentric point load `-w f` on the master's three vertices does not:
//! 21% deviation from the mean pressure on boxes of spacings dx and 0.7 dx, against 0.04% with the spread. A vertex found straight inside a triangle deeper than half its size
//! `sqrt(2 A_T)` is reported as passed through. The stable step is the 2D expression with the tributary area: for
//! `s = 1`, `A = dx^2` and one carrier of mass `rho dx^3`, again `omega = sqrt(2) c_p / dx`, as in 2D below the
//! lattice's `2 c_p / dx`. Linear momentum is exact (every force has its equal and opposite reaction).
//!
//! References: node-to-segment penalty contact with two passes (Wriggers, "Computational Contact Mechanics",
//! 2006, ch. 8; Hallquist et al., LS-DYNA's penalty contact); the reaction spread over the tributary image as in
//! segment-to-segment (mortar) methods (Puso & Laursen 2004), which pass the patch test; in 3D the mortar
//! integrals by clipping the projected cells against the master triangles (Puso & Laursen 2004, sec. 3).

mod diagnostics;
mod facet_image;
mod facet_pass;
mod facet_projection;
mod mesh;
mod pass;
mod projection;
mod settings;
mod state;

use crate::math::{Matrix, Real, Vector};
pub use mesh::SurfaceMesh;
use rayon::prelude::*;
pub use settings::SurfaceContactSettings;
pub use state::SurfaceContactState;

/// No vertex (end of an open chain).
const NONE: u32 = u32::MAX;

/// Segments searched on either side of the slave's closest segment for the image of its tributary piece.
const IMAGE_SEARCH: usize = 6;

/// Depth of penetration, in master segment lengths, beyond which a vertex is not taken to be in contact (it is on
/// the far side of a thin part, or the bodies have passed through each other).
const MAX_PENETRATION: Real = 0.5;

/// A contact surface of a body: a polyline through surface points carried by surface particles.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceChain<const D: usize> {
    /// The particle of each vertex, as an index into the body's particles.
    pub particles: Vec<usize>,
    /// Reference vector from each vertex's particle to its surface point, m.
    pub offsets: Vec<Vector<D>>,
    /// Outward unit normal of the surface at each vertex, reference configuration.
    pub normals: Vec<Vector<D>>,
    /// The last vertex joins the first.
    pub closed: bool,
}

/// The contact surfaces of all bodies and the state of the contact between them.
#[derive(Clone, Debug, Default)]
pub struct SurfaceContact<const D: usize> {
    particle: Vec<u32>,
    /// Reference positions Y of the vertices, m.
    reference: Vec<Vector<D>>,
    /// Start of each vertex's particle weights in `carriers`.
    carrier_start: Vec<u32>,
    /// The particles `k` that carry each vertex and their weights `c_vk` (summing to 1).
    carriers: Vec<(u32, Real)>,
    body: Vec<u16>,
    offset0: Vec<Vector<D>>,
    normal0: Vec<Vector<D>>,
    /// The chains' neighbours of each vertex (2D; empty in 3D).
    prev: Vec<u32>,
    next: Vec<u32>,
    /// The triangles of the surfaces (3D; empty in 2D).
    facets: mesh::Facets,
    /// Tributary length of each vertex, reference configuration, m (m^2 in 3D).
    area: Vec<Real>,
    /// Longest segment (triangle edge in 3D), reference configuration, m.
    longest: Real,
    /// Particle spacing dx at each vertex (its particle's), m: sets the penalty `s M / dx`.
    spacing: Vec<Real>,
    position: Vec<Vector<D>>,
    normal: Vec<Vector<D>>,
    velocity: Vec<Vector<D>>,
    /// Tangential (friction) force of each vertex as slave, N (N/m in 2D), weight 1/2 not included.
    friction: Vec<Vector<D>>,
    /// Total contact force on each vertex from the last evaluation, N (N/m in 2D).
    force: Vec<Vector<D>>,
    /// Penetration of each vertex as slave from the last evaluation (0 out of contact), m.
    penetration: Vec<Real>,
    /// Depth of each vertex that lies inside a facing segment of another body beyond the contact's reach in the
    /// last evaluation (it passed through; 0 for the others), m.
    passed_through: Vec<Real>,
}

/// Outward normal of a 2D segment direction `t` (body on the left).
fn right_normal<const D: usize>(t: &Vector<D>) -> Vector<D> {
    let mut n = Vector::<D>::zeros();
    n[0] = t[1];
    n[1] = -t[0];
    n
}

impl<const D: usize> SurfaceContact<D> {
    /// Builds the contact surfaces: `chains[b]` are body `b`'s chains, with particle indices already mapped to the
    /// solver's particle order; `carriers(p, d)` gives the particles and weights `c_k` that carry the point
    /// `X_p + d` (`y = X_p + d + sum_k c_k u_k`, weights summing to 1); `spacing[p]` is particle p's spacing, the
    /// dx of the penalty at its vertex. Positions and normals are set from the reference state.
    pub fn new(
        chains: &[Vec<SurfaceChain<D>>],
        reference: &[Vector<D>],
        spacing: &[Real],
        carriers: impl Fn(usize, &Vector<D>) -> Vec<(u32, Real)>,
    ) -> Self {
        assert_eq!(
            D, 2,
            "polyline contact surfaces are 2D; 3D ones are built by `from_meshes`"
        );
        let mut s = SurfaceContact::<D>::default();
        for (b, body_chains) in chains.iter().enumerate() {
            for chain in body_chains {
                let n = chain.particles.len();
                let first = s.particle.len() as u32;
                for k in 0..n {
                    let v = first + k as u32;
                    s.particle.push(chain.particles[k] as u32);
                    s.body.push(b as u16);
                    s.offset0.push(chain.offsets[k]);
                    s.normal0.push(chain.normals[k].normalize());
                    let prev = if k > 0 {
                        v - 1
                    } else if chain.closed && n > 1 {
                        first + n as u32 - 1
                    } else {
                        NONE
                    };
                    let next = if k + 1 < n {
                        v + 1
                    } else if chain.closed && n > 1 {
                        first
                    } else {
                        NONE
                    };
                    s.prev.push(prev);
                    s.next.push(next);
                }
            }
        }
        let carried = s.offset0.clone();
        s.set_up_vertices(reference, spacing, &carried, carriers);
        let n = s.particle.len();
        s.area = (0..n)
            .map(|v| {
                let half = |u: u32| {
                    if u == NONE {
                        0.0
                    } else {
                        0.5 * (s.position[u as usize] - s.position[v]).norm()
                    }
                };
                half(s.prev[v]) + half(s.next[v])
            })
            .collect();
        s.longest = (0..n)
            .filter(|&v| s.next[v] != NONE)
            .map(|v| (s.position[s.next[v] as usize] - s.position[v]).norm())
            .fold(0.0, Real::max);
        s
    }

    /// Sets the vertices' reference and current geometry, spacings, carriers and zero state from the vertices'
    /// particles, offsets and normals pushed so far; `carried[v]` is the offset of the point whose motion vertex
    /// `v` follows.
    fn set_up_vertices(
        &mut self,
        reference: &[Vector<D>],
        spacing: &[Real],
        carried: &[Vector<D>],
        carriers: impl Fn(usize, &Vector<D>) -> Vec<(u32, Real)>,
    ) {
        let s = self;
        let n = s.particle.len();
        s.position = (0..n)
            .map(|v| reference[s.particle[v] as usize] + s.offset0[v])
            .collect();
        s.reference = s.position.clone();
        s.spacing = s.particle.iter().map(|&p| spacing[p as usize]).collect();
        for (&p, d) in s.particle.iter().zip(carried) {
            s.carrier_start.push(s.carriers.len() as u32);
            s.carriers.extend(carriers(p as usize, d));
        }
        s.carrier_start.push(s.carriers.len() as u32);
        s.normal = s.normal0.clone();
        s.velocity = vec![Vector::<D>::zeros(); n];
        s.friction = vec![Vector::<D>::zeros(); n];
        s.force = vec![Vector::<D>::zeros(); n];
        s.penetration = vec![0.0; n];
        s.passed_through = vec![0.0; n];
    }

    /// Number of surface vertices.
    pub fn len(&self) -> usize {
        self.particle.len()
    }

    /// True without vertices.
    pub fn is_empty(&self) -> bool {
        self.particle.is_empty()
    }

    /// The contact force on each vertex from the last evaluation (its passes as slave and its share of the
    /// reactions as master), N (N/m in 2D).
    pub fn forces(&self) -> &[Vector<D>] {
        &self.force
    }

    /// The particles carrying vertex `v` and their weights.
    fn carriers_of(&self, v: usize) -> &[(u32, Real)] {
        &self.carriers[self.carrier_start[v] as usize..self.carrier_start[v + 1] as usize]
    }

    /// Moves the surface points with their particles: `y = Y + sum_k c_k u_k` (`= x_p + F_p d`),
    /// `w = sum_k c_k v_k`, `n ~ F_p^-T N`.
    pub fn update_geometry(
        &mut self,
        position: &[Vector<D>],
        reference: &[Vector<D>],
        velocity: &[Vector<D>],
        deformation: &[Matrix<D>],
    ) {
        let mut geometry = std::mem::take(&mut self.position);
        let mut normals = std::mem::take(&mut self.normal);
        let mut velocities = std::mem::take(&mut self.velocity);
        geometry
            .par_iter_mut()
            .zip(normals.par_iter_mut())
            .zip(velocities.par_iter_mut())
            .enumerate()
            .for_each(|(v, ((y, n), w))| {
                let (mut u, mut vel) = (Vector::<D>::zeros(), Vector::<D>::zeros());
                for &(k, c) in self.carriers_of(v) {
                    let k = k as usize;
                    u += (position[k] - reference[k]) * c;
                    vel += velocity[k] * c;
                }
                *y = self.reference[v] + u;
                *w = vel;
                let f = &deformation[self.particle[v] as usize];
                let cof = f.try_inverse().map(|inv| inv.transpose() * self.normal0[v]);
                *n = match cof {
                    Some(c) if c.norm() > 0.0 => c.normalize(),
                    _ => self.normal0[v],
                };
            });
        self.position = geometry;
        self.normal = normals;
        self.velocity = velocities;
    }

    /// Time step of the contact: `2 cfl / omega` with `omega^2 = max_v 2 eps A_v sum_k c_vk^2 / m_k`, s (infinite
    /// without vertices or stiffness).
    pub fn stable_time_step(
        &self,
        settings: &SurfaceContactSettings,
        mass: &[Real],
        cfl: Real,
    ) -> Real {
        let omega2 = (0..self.len())
            .map(|v| {
                let inertia: Real = self
                    .carriers_of(v)
                    .iter()
                    .map(|&(k, c)| c * c / mass[k as usize])
                    .sum();
                2.0 * settings.penalty(self.spacing[v]) * self.area[v] * inertia
            })
            .fold(0.0, Real::max);
        if omega2 > 0.0 {
            2.0 * cfl / omega2.sqrt()
        } else {
            Real::INFINITY
        }
    }

    /// Current surface points, m.
    pub fn positions(&self) -> &[Vector<D>] {
        &self.position
    }

    /// The particle of each vertex.
    pub fn particles(&self) -> &[u32] {
        &self.particle
    }

    /// The body of each vertex.
    pub fn bodies(&self) -> &[u16] {
        &self.body
    }
}

/// The outward normal of the polyline `a -> b` (body on the left), unit.
pub fn segment_normal<const D: usize>(a: &Vector<D>, b: &Vector<D>) -> Vector<D> {
    right_normal(&(b - a)).normalize()
}

#[cfg(test)]
mod facet_tests;
#[cfg(test)]
mod tests;
