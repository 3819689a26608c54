//! The 3D contact law, one slave vertex at a time: the nearest master triangle, the gap to its closest point
//! along its normal, the normal penalty and dashpot force, the elastic-slip friction in the tangent plane,
//! and the reactions spread over the image of the vertex's tributary cell on the master surface.

use super::pass::{Contribution, PassResult};
use super::{SurfaceContact, SurfaceContactSettings, MAX_PENETRATION};
use crate::math::Real;
use crate::neighbours::CellGrid;

impl<const D: usize> SurfaceContact<D> {
    /// The pass of slave vertex `v` in 3D: its gap to the nearest master triangle, its force and the reactions;
    /// also its new friction force and its penetration.
    pub(super) fn facet_pass(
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
        let Some(at) = self.closest_facet(grid, &y, self.body[v], radius) else {
            return none;
        };
        if at.beyond_edge {
            return none;
        }
        // The triangle's own normal, so that inside it the gap is the distance to its plane.
        let Some((n, size)) = self.facet_frame(at.facet) else {
            return none;
        };
        let gap = (y - self.facet_point(&at, &self.position)).dot(&n);
        // Deeper than the contact's reach, straight inside a triangle: passed through.
        if -gap > MAX_PENETRATION * size && at.inside {
            return PassResult {
                passed_through: -gap,
                ..none
            };
        }
        if self.normal[v].dot(&n) >= 0.0 || gap >= 0.0 || -gap > MAX_PENETRATION * size {
            return none;
        }
        // The gap to the closest point, as in 2D: the image point averaged over the vertex's tributary cell would
        // lie inside a curved master surface by the cell's sag (about a^2 / (6 R), 0.5 um on a gear flank at
        // 0.4 mm) and hold convex surfaces apart by it. The reactions are spread over that image.
        let weights = self.facet_image_weights(v, &at, grid, -gap);
        let w_rel = self.velocity[v] - self.facet_point(&at, &self.velocity);
        let area = self.area[v];
        let f_n = (eps * area * (-gap) - dashpot * area * w_rel.dot(&n)).max(0.0);
        let tangential = self.friction_force(v, &n, &w_rel, f_n, eps * area * dt, mu);
        let force = (n * f_n + tangential) * 0.5;
        let reactions = weights.into_iter().map(|(u, w)| (u, -force * w)).collect();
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
}
