//! Surface-to-surface penalty contact between bodies (2D): contact at the bodies' surfaces, not at the particle
//! lattice.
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
//! References: node-to-segment penalty contact with two passes (Wriggers, "Computational Contact Mechanics",
//! 2006, ch. 8; Hallquist et al., LS-DYNA's penalty contact); the reaction spread over the tributary image as in
//! segment-to-segment (mortar) methods (Puso & Laursen 2004), which pass the patch test.

use crate::math::{Matrix, Real, Vector};
use crate::neighbours::CellGrid;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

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

/// Settings of the surface contact (see the module documentation for the law).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SurfaceContactSettings {
    /// Stiffness scale `s`: the penalty per unit area is `s M / dx`. Default 1.
    pub stiffness_scale: Real,
    /// Fraction of critical damping `zeta` of a surface layer. Default 1 (as the particle-pair penalty contact).
    pub damping: Real,
    /// Coulomb friction coefficient `mu`. Default 0.
    pub friction: Real,
    /// P-wave modulus M, Pa; 0 (the default) stands for the largest of the bodies', filled in at set-up.
    pub modulus: Real,
    /// Density of the dashpot's layer, kg/m^3; 0 (the default) stands for the largest of the bodies'.
    pub density: Real,
}

impl Default for SurfaceContactSettings {
    fn default() -> Self {
        SurfaceContactSettings {
            stiffness_scale: 1.0,
            damping: super::penalty::DEFAULT_DAMPING,
            friction: 0.0,
            modulus: 0.0,
            density: 0.0,
        }
    }
}

impl SurfaceContactSettings {
    /// These settings with the modulus and the density filled in (where 0) from the bodies'
    /// `(P-wave modulus, density)`.
    pub fn with_bodies(&self, bodies: impl IntoIterator<Item = (Real, Real)>) -> Self {
        let mut s = *self;
        let (m, rho) = bodies.into_iter().fold((0.0, 0.0), |(m, r), (bm, br)| {
            (Real::max(m, bm), Real::max(r, br))
        });
        if s.modulus == 0.0 {
            s.modulus = m;
        }
        if s.density == 0.0 {
            s.density = rho;
        }
        s
    }

    /// Penalty per unit area `eps = s M / dx`, Pa/m.
    pub fn penalty(&self, spacing: Real) -> Real {
        self.stiffness_scale * self.modulus / spacing
    }

    /// Dashpot per unit area `c_d = 2 zeta sqrt(eps rho dx / 2)`, Pa s/m.
    pub fn dashpot(&self, spacing: Real) -> Real {
        2.0 * self.damping * (self.penalty(spacing) * self.density * spacing / 2.0).sqrt()
    }

    /// Whether every coefficient is finite and non-negative.
    pub fn is_valid(&self) -> bool {
        [
            self.stiffness_scale,
            self.damping,
            self.friction,
            self.modulus,
            self.density,
        ]
        .iter()
        .all(|v| v.is_finite() && *v >= 0.0)
    }
}

/// Where a point projects on a master surface: the segment (by its first vertex), the parameter along it, and the
/// squared distance.
#[derive(Clone, Copy, Debug)]
struct Projection {
    facet: u32,
    eta: Real,
    distance2: Real,
    /// The point lies beyond an open chain's end (its projection was clamped at the end vertex).
    beyond_end: bool,
}

/// What one slave vertex's pass finds: its contribution, its new friction force, its penetration (0 out of
/// contact), and the depth by which it lies beyond the contact's reach inside a facing segment (it passed through).
struct PassResult<const D: usize> {
    contribution: Option<Contribution<D>>,
    friction: Vector<D>,
    penetration: Real,
    passed_through: Real,
}

/// What one slave vertex's pass does: its force (weight 1/2 included) and the opposite forces on master vertices.
struct Contribution<const D: usize> {
    slave: u32,
    force: Vector<D>,
    reactions: Vec<(u32, Vector<D>)>,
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
    prev: Vec<u32>,
    next: Vec<u32>,
    /// Tributary length of each vertex, reference configuration, m (m^2 in 3D).
    area: Vec<Real>,
    /// Longest segment, reference configuration, m.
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
        assert_eq!(D, 2, "surface contact is implemented in 2D");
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
        let n = s.particle.len();
        s.position = (0..n)
            .map(|v| reference[s.particle[v] as usize] + s.offset0[v])
            .collect();
        s.reference = s.position.clone();
        s.spacing = s.particle.iter().map(|&p| spacing[p as usize]).collect();
        for v in 0..n {
            s.carrier_start.push(s.carriers.len() as u32);
            s.carriers
                .extend(carriers(s.particle[v] as usize, &s.offset0[v]));
        }
        s.carrier_start.push(s.carriers.len() as u32);
        s.normal = s.normal0.clone();
        s.velocity = vec![Vector::<D>::zeros(); n];
        s.friction = vec![Vector::<D>::zeros(); n];
        s.force = vec![Vector::<D>::zeros(); n];
        s.penetration = vec![0.0; n];
        s.passed_through = vec![0.0; n];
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

    /// Number of surface vertices.
    pub fn len(&self) -> usize {
        self.particle.len()
    }

    /// True without vertices.
    pub fn is_empty(&self) -> bool {
        self.particle.is_empty()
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

    /// The segment of master surface `facet` (its first vertex) as (start, end).
    fn segment(&self, facet: u32) -> (usize, usize) {
        (facet as usize, self.next[facet as usize] as usize)
    }

    /// Closest point of segment `facet` to `y`.
    fn project_on(&self, facet: u32, y: &Vector<D>) -> Projection {
        let (a, b) = self.segment(facet);
        let (ya, yb) = (self.position[a], self.position[b]);
        let t = yb - ya;
        let l2 = t.norm_squared();
        let free = if l2 > 0.0 { (y - ya).dot(&t) / l2 } else { 0.0 };
        let eta = free.clamp(0.0, 1.0);
        let beyond_end =
            (free < 0.0 && self.prev[a] == NONE) || (free > 1.0 && self.next[b] == NONE);
        Projection {
            facet,
            eta,
            distance2: (y - (ya + t * eta)).norm_squared(),
            beyond_end,
        }
    }

    /// The closest master segment of another body than `body` to `y`, among the segments of the vertices `grid`
    /// finds within `radius`.
    fn closest(
        &self,
        grid: &CellGrid<D>,
        y: &Vector<D>,
        body: u16,
        radius: Real,
    ) -> Option<Projection> {
        let mut best: Option<Projection> = None;
        grid.for_each_within(&self.position, *y, radius, |u| {
            if self.body[u] == body {
                return;
            }
            for facet in [self.prev[u], u as u32] {
                if facet == NONE || self.next[facet as usize] == NONE {
                    continue;
                }
                let p = self.project_on(facet, y);
                let better = match best {
                    None => true,
                    Some(b) => {
                        p.distance2 < b.distance2
                            || (p.distance2 == b.distance2 && p.facet < b.facet)
                    }
                };
                if better {
                    best = Some(p);
                }
            }
        });
        best
    }

    /// The closest segment to `y` within [`IMAGE_SEARCH`] segments of `start` along its chain.
    fn closest_along(&self, start: Projection, y: &Vector<D>) -> Projection {
        let mut best = self.project_on(start.facet, y);
        for forward in [true, false] {
            let mut f = start.facet;
            for _ in 0..IMAGE_SEARCH {
                f = if forward {
                    self.next[f as usize]
                } else {
                    self.prev[f as usize]
                };
                if f == NONE || self.next[f as usize] == NONE || f == start.facet {
                    break;
                }
                let p = self.project_on(f, y);
                if p.distance2 < best.distance2 {
                    best = p;
                }
            }
        }
        best
    }

    /// Weights of the master vertices for a force spread uniformly over the chain between `p` and `q` (the
    /// integrals of their linear shape functions, normalised); a point load at `at` if the piece is degenerate or
    /// its ends are not within reach along one chain.
    fn image_weights(&self, p: Projection, q: Projection, at: Projection) -> Vec<(u32, Real)> {
        let point = || {
            let (a, b) = self.segment(at.facet);
            vec![(a as u32, 1.0 - at.eta), (b as u32, at.eta)]
        };
        // Order p and q along the chain.
        let reaches = |from: Projection, to: Projection| -> Option<usize> {
            let mut f = from.facet;
            for steps in 0..=2 * IMAGE_SEARCH {
                if f == to.facet {
                    return (steps > 0 || from.eta <= to.eta).then_some(steps);
                }
                f = self.next[f as usize];
                if f == NONE || self.next[f as usize] == NONE {
                    return None;
                }
            }
            None
        };
        // The shorter way round (on a small closed chain both directions reach).
        let (lo, hi) = match (reaches(p, q), reaches(q, p)) {
            (Some(a), Some(b)) if b < a => (q, p),
            (Some(_), _) => (p, q),
            (None, Some(_)) => (q, p),
            (None, None) => return point(),
        };
        let mut weights: Vec<(u32, Real)> = Vec::new();
        let add = |facet: u32, e0: Real, e1: Real, weights: &mut Vec<(u32, Real)>| {
            let (a, b) = self.segment(facet);
            let length = (self.position[b] - self.position[a]).norm();
            let wb = 0.5 * (e1 * e1 - e0 * e0) * length;
            let wa = (e1 - e0) * length - wb;
            weights.push((a as u32, wa));
            weights.push((b as u32, wb));
        };
        if lo.facet == hi.facet {
            add(lo.facet, lo.eta, hi.eta, &mut weights);
        } else {
            add(lo.facet, lo.eta, 1.0, &mut weights);
            let mut f = self.next[lo.facet as usize];
            while f != hi.facet {
                add(f, 0.0, 1.0, &mut weights);
                f = self.next[f as usize];
            }
            add(hi.facet, 0.0, hi.eta, &mut weights);
        }
        let total: Real = weights.iter().map(|w| w.1).sum();
        if total.is_nan() || total <= 1e-9 * self.longest {
            return point();
        }
        for w in &mut weights {
            w.1 /= total;
        }
        weights
    }

    /// The pass of slave vertex `v`: its gap to the nearest master surface, its force and the reactions; also
    /// returns the vertex's new friction force and its penetration.
    #[allow(clippy::too_many_arguments)]
    fn pass(
        &self,
        v: usize,
        grid: &CellGrid<D>,
        radius: Real,
        settings: &SurfaceContactSettings,
        dt: Real,
    ) -> PassResult<D> {
        let (eps, dashpot, mu) = (
            settings.penalty(self.spacing[v]),
            settings.dashpot(self.spacing[v]),
            settings.friction,
        );
        let none = PassResult {
            contribution: None,
            friction: Vector::<D>::zeros(),
            penetration: 0.0,
            passed_through: 0.0,
        };
        let y = self.position[v];
        let Some(at) = self.closest(grid, &y, self.body[v], radius) else {
            return none;
        };
        if at.beyond_end {
            return none;
        }
        let (a, b) = self.segment(at.facet);
        let length = (self.position[b] - self.position[a]).norm();
        if length == 0.0 {
            return none;
        }
        // The segment's own normal (outward: on the side of its vertices' normals), so that the gap is the
        // distance to the segment's line and the forces below are its exact gradient.
        let mut n = right_normal(&(self.position[b] - self.position[a])) / length;
        if n.dot(&(self.normal[a] + self.normal[b])) < 0.0 {
            n = -n;
        }
        let c = self.position[a] + (self.position[b] - self.position[a]) * at.eta;
        let gap = (y - c).dot(&n);
        // Deeper than the contact's reach, straight inside a segment: passed through, whatever the vertex's own
        // normal says (a distorted neighbourhood can turn it).
        if -gap > MAX_PENETRATION * length && at.eta > 0.0 && at.eta < 1.0 {
            return PassResult {
                passed_through: -gap,
                ..none
            };
        }
        if self.normal[v].dot(&n) >= 0.0 || gap >= 0.0 || -gap > MAX_PENETRATION * length {
            return none;
        }
        let w_rel =
            self.velocity[v] - ((1.0 - at.eta) * self.velocity[a] + at.eta * self.velocity[b]);
        let area = self.area[v];
        let f_n = (eps * area * (-gap) - dashpot * area * w_rel.dot(&n)).max(0.0);
        let mut tangential = Vector::<D>::zeros();
        if mu > 0.0 && f_n > 0.0 {
            let t_old = self.friction[v] - n * self.friction[v].dot(&n);
            let w_t = w_rel - n * w_rel.dot(&n);
            let trial = t_old - w_t * (eps * area * dt);
            let limit = mu * f_n;
            let size = trial.norm();
            tangential = if size > limit {
                trial * (limit / size)
            } else {
                trial
            };
        }
        let force = (n * f_n + tangential) * 0.5;
        // The tributary piece's ends, projected on the master surface.
        let end = |u: u32| {
            if u == NONE {
                y
            } else {
                0.5 * (y + self.position[u as usize])
            }
        };
        let p = self.closest_along(at, &end(self.prev[v]));
        let q = self.closest_along(at, &end(self.next[v]));
        let reactions = self
            .image_weights(p, q, at)
            .into_iter()
            .map(|(u, w)| (u, -force * w))
            .collect();
        PassResult {
            contribution: Some(Contribution {
                slave: v as u32,
                force,
                reactions,
            }),
            friction: tangential,
            penetration: -gap,
            passed_through: 0.0,
        }
    }

    /// Contact accelerations: adds each vertex's contact force divided by its particle's mass to `out` (which the
    /// caller zeroes). `dt` is the step over which the friction's slip is measured (0: no slip, as at set-up).
    pub fn add_accelerations(
        &mut self,
        settings: &SurfaceContactSettings,
        mass: &[Real],
        dt: Real,
        out: &mut [Vector<D>],
    ) {
        let n = self.len();
        if n == 0 {
            return;
        }
        // Far enough to find the segment of a vertex that passed through it (up to 2.5 segments deep).
        let radius = 3.0 * self.longest;
        let grid = CellGrid::new(&self.position, radius);
        let results: Vec<_> = (0..n)
            .into_par_iter()
            .map(|v| self.pass(v, &grid, radius, settings, dt))
            .collect();
        for f in self.force.iter_mut() {
            *f = Vector::<D>::zeros();
        }
        for (v, r) in results.into_iter().enumerate() {
            self.friction[v] = r.friction;
            self.penetration[v] = r.penetration;
            self.passed_through[v] = r.passed_through;
            if let Some(c) = r.contribution {
                self.force[c.slave as usize] += c.force;
                for (u, f) in c.reactions {
                    self.force[u as usize] += f;
                }
            }
        }
        for (v, f) in self.force.iter().enumerate() {
            if *f == Vector::<D>::zeros() {
                continue;
            }
            for &(k, c) in self.carriers_of(v) {
                let k = k as usize;
                out[k] += f * (c / mass[k]);
            }
        }
    }

    /// Potential energy of the contact springs, `sum_v 1/2 (1/2 eps A_v g_v^2)` over the slave passes of the last
    /// evaluation, J (J/m in 2D); with damping and friction off, kinetic + strain + this is conserved.
    pub fn energy(&self, settings: &SurfaceContactSettings) -> Real {
        self.penetration
            .iter()
            .zip(&self.area)
            .zip(&self.spacing)
            .map(|((g, a), &dx)| 0.25 * settings.penalty(dx) * a * g * g)
            .sum()
    }

    /// Normal contact pressure at each vertex from the last evaluation: the compressive normal part of its total
    /// contact force over its tributary length, Pa.
    pub fn pressures(&self) -> Vec<Real> {
        (0..self.len())
            .map(|v| {
                let a = self.area[v];
                if a > 0.0 {
                    (-self.force[v].dot(&self.normal[v])).max(0.0) / a
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// The deepest penetration of a vertex into another body's surface in the last evaluation (m) and the particle
    /// carrying that vertex; `(0, 0)` without contact.
    pub fn deepest_penetration(&self) -> (Real, u32) {
        self.penetration
            .iter()
            .enumerate()
            .fold((0.0, 0), |best, (v, &g)| {
                if g > best.0 {
                    (g, self.particle[v])
                } else {
                    best
                }
            })
    }

    /// The deepest vertex that passed through another body's surface in the last evaluation (depth beyond the
    /// contact's reach of half a segment, m, and its particle), if any: the surfaces can no longer be separated.
    pub fn passed_through(&self) -> Option<(Real, u32)> {
        self.passed_through
            .iter()
            .enumerate()
            .filter(|(_, &d)| d > 0.0)
            .fold(None, |best: Option<(Real, u32)>, (v, &d)| match best {
                Some((b, _)) if b >= d => best,
                _ => Some((d, self.particle[v])),
            })
    }

    /// Which particles carry a surface point that had a contact force in the last evaluation.
    pub fn particles_in_contact(&self, particles: usize) -> Vec<bool> {
        let mut flags = vec![false; particles];
        for (v, f) in self.force.iter().enumerate() {
            if *f != Vector::<D>::zeros() {
                flags[self.particle[v] as usize] = true;
            }
        }
        flags
    }

    /// Largest normal contact pressure of the last evaluation, Pa.
    pub fn max_pressure(&self) -> Real {
        self.pressures().into_iter().fold(0.0, Real::max)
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

    /// The state a checkpoint keeps: each vertex's friction force as slave, its total contact force and its
    /// penetration from the last evaluation (the rest follows from the particles).
    pub fn saved_state(&self) -> SurfaceContactState<D> {
        SurfaceContactState {
            friction: self.friction.clone(),
            force: self.force.clone(),
            penetration: self.penetration.clone(),
        }
    }

    /// Restores a saved state and moves the surface points with the (restored) particles; false, and nothing
    /// changed, if its sizes do not match the surfaces.
    pub fn restore_state(
        &mut self,
        state: SurfaceContactState<D>,
        position: &[Vector<D>],
        reference: &[Vector<D>],
        velocity: &[Vector<D>],
        deformation: &[Matrix<D>],
    ) -> bool {
        let n = self.len();
        if state.friction.len() != n || state.force.len() != n || state.penetration.len() != n {
            return false;
        }
        self.friction = state.friction;
        self.force = state.force;
        self.penetration = state.penetration;
        self.update_geometry(position, reference, velocity, deformation);
        true
    }
}

/// The evolving state of the surface contact (see [`SurfaceContact::saved_state`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SurfaceContactState<const D: usize> {
    /// Friction force of each vertex as slave, N (N/m in 2D).
    pub friction: Vec<Vector<D>>,
    /// Total contact force on each vertex, N (N/m in 2D).
    pub force: Vec<Vector<D>>,
    /// Penetration of each vertex as slave, m.
    pub penetration: Vec<Real>,
}

/// The outward normal of the polyline `a -> b` (body on the left), unit.
pub fn segment_normal<const D: usize>(a: &Vector<D>, b: &Vector<D>) -> Vector<D> {
    right_normal(&(b - a)).normalize()
}

#[cfg(test)]
mod tests;
