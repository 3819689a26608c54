//! The contact law, one slave vertex at a time: its gap to the nearest master segment, the normal penalty and
//! dashpot force, the elastic-slip friction, and the reactions spread over the master surface; and the sum of
//! all passes as accelerations of the particles.

use super::{right_normal, SurfaceContact, SurfaceContactSettings, MAX_PENETRATION, NONE};
use crate::math::{Real, Vector};
use crate::neighbours::CellGrid;
use rayon::prelude::*;

/// What one slave vertex's pass finds: its contribution, its new friction force, its penetration (0 out of
/// contact), and the depth by which it lies beyond the contact's reach inside a facing segment (it passed through).
pub(super) struct PassResult<const D: usize> {
    pub(super) contribution: Option<Contribution<D>>,
    pub(super) friction: Vector<D>,
    pub(super) penetration: Real,
    pub(super) passed_through: Real,
}

/// What one slave vertex's pass does: its force (weight 1/2 included) and the opposite forces on master vertices.
pub(super) struct Contribution<const D: usize> {
    pub(super) slave: u32,
    pub(super) force: Vector<D>,
    pub(super) reactions: Vec<(u32, Vector<D>)>,
}

impl<const D: usize> PassResult<D> {
    /// No contact.
    pub(super) fn none() -> Self {
        PassResult {
            contribution: None,
            friction: Vector::<D>::zeros(),
            penetration: 0.0,
            passed_through: 0.0,
        }
    }
}

impl<const D: usize> SurfaceContact<D> {
    /// The law at slave vertex `v`, in 2D and 3D alike: penalty per unit area and dashpot at its particle's
    /// spacing, and the friction coefficient.
    pub(super) fn law(&self, v: usize, settings: &SurfaceContactSettings) -> (Real, Real, Real) {
        (
            settings.penalty(self.spacing[v]),
            settings.dashpot(self.spacing[v]),
            settings.friction,
        )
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
        let (eps, dashpot, mu) = self.law(v, settings);
        let none = PassResult::none();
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
        let tangential = self.friction_force(v, &n, &w_rel, f_n, eps * area * dt, mu);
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

    /// The elastic-slip Coulomb friction of slave vertex `v` with normal `n`, slip velocity `w_rel`, normal force
    /// `f_n`, tangential stiffness times step `k_dt` (`eps A_v dt`) and coefficient `mu`: its old tangential force
    /// (turned into the tangent plane) less `k_dt w_t`, capped at `mu f_n`.
    pub(super) fn friction_force(
        &self,
        v: usize,
        n: &Vector<D>,
        w_rel: &Vector<D>,
        f_n: Real,
        k_dt: Real,
        mu: Real,
    ) -> Vector<D> {
        let mut tangential = Vector::<D>::zeros();
        if mu > 0.0 && f_n > 0.0 {
            let t_old = self.friction[v] - n * self.friction[v].dot(n);
            let w_t = w_rel - n * w_rel.dot(n);
            let trial = t_old - w_t * k_dt;
            let limit = mu * f_n;
            let size = trial.norm();
            tangential = if size > limit {
                trial * (limit / size)
            } else {
                trial
            };
        }
        tangential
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
        // Far enough to find the segment (triangle) of a vertex that passed through it (up to 2.5 segments deep).
        let radius = 3.0 * self.longest;
        let grid = CellGrid::new(&self.position, radius);
        let results: Vec<_> = (0..n)
            .into_par_iter()
            .map(|v| match self.facets.is_empty() {
                true => self.pass(v, &grid, radius, settings, dt),
                false => self.facet_pass(v, &grid, radius, settings, dt),
            })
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
}
