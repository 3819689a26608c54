//! Where points lie on the 3D master surfaces: the closest point of a triangle (barycentric weights), a
//! triangle's outward normal and size, and the closest triangle of another body.

use super::mesh::cross;
use super::SurfaceContact;
use crate::math::{Real, Vector};
use crate::neighbours::CellGrid;

/// Where a point projects on a master triangle: the triangle, the barycentric weights of the closest point, and
/// the squared distance.
#[derive(Clone, Copy, Debug)]
pub(super) struct FacetPoint {
    pub(super) facet: u32,
    pub(super) weights: [Real; 3],
    pub(super) distance2: Real,
    /// The foot of the normal through the point lies inside the triangle (not clamped to an edge or a corner).
    pub(super) inside: bool,
    /// The closest point lies on an open edge of the surface (the point is beyond the surface's boundary).
    pub(super) beyond_edge: bool,
}

/// How far beyond an open edge of the master, in the triangle's size, a slave vertex is still in contact.
const EDGE_REACH: Real = 0.05;

/// Barycentric weights down to minus this count as inside a triangle.
const INSIDE_TOLERANCE: Real = 1e-9;

/// The closest point of triangle `t` to `y`: its barycentric weights, whether it is the foot of the normal
/// (inside), and else the edge `k` (from corner `k` to `k + 1`) and its parameter `s` along it that hold it.
pub(super) fn closest_on_triangle<const D: usize>(
    t: [Vector<D>; 3],
    y: &Vector<D>,
) -> ([Real; 3], Option<(usize, Real)>) {
    let (e1, e2, r) = (t[1] - t[0], t[2] - t[0], y - t[0]);
    let (d00, d01, d11) = (e1.dot(&e1), e1.dot(&e2), e2.dot(&e2));
    let denom = d00 * d11 - d01 * d01;
    if denom > 0.0 {
        let (d20, d21) = (r.dot(&e1), r.dot(&e2));
        let wb = (d11 * d20 - d01 * d21) / denom;
        let wc = (d00 * d21 - d01 * d20) / denom;
        let wa = 1.0 - wb - wc;
        // On an edge to round-off (a vertex at the open edge where a gear's flank ends): inside.
        let on = -INSIDE_TOLERANCE;
        if wa >= on && wb >= on && wc >= on {
            let w = [wa.max(0.0), wb.max(0.0), wc.max(0.0)];
            let sum = w[0] + w[1] + w[2];
            return (w.map(|x| x / sum), None);
        }
    }
    // Outside (or degenerate): the closest of the three edges.
    let mut best = (Real::INFINITY, 0, 0.0);
    for k in 0..3 {
        let (p, q) = (t[k], t[(k + 1) % 3]);
        let d = q - p;
        let l2 = d.norm_squared();
        let s = if l2 > 0.0 {
            ((y - p).dot(&d) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let dist2 = (y - (p + d * s)).norm_squared();
        if dist2 < best.0 {
            best = (dist2, k, s);
        }
    }
    let (_, k, s) = best;
    let mut w = [0.0; 3];
    w[k] = 1.0 - s;
    w[(k + 1) % 3] = s;
    (w, Some((k, s)))
}

impl<const D: usize> SurfaceContact<D> {
    /// The current corners of triangle `f`.
    pub(super) fn corners(&self, f: u32) -> [Vector<D>; 3] {
        self.facets.vertices(f).map(|v| self.position[v])
    }

    /// The outward unit normal of triangle `f` (its own, on the side of its vertices' normals) and its size
    /// `sqrt(2 A)` (the legs of a right isosceles triangle of its area); `None` for a degenerate one.
    pub(super) fn facet_frame(&self, f: u32) -> Option<(Vector<D>, Real)> {
        let [a, b, c] = self.corners(f);
        let m = cross(&(b - a), &(c - a));
        let twice_area = m.norm();
        if twice_area == 0.0 {
            return None;
        }
        let mut n = m / twice_area;
        let outward: Vector<D> = self
            .facets
            .vertices(f)
            .iter()
            .map(|&v| self.normal[v])
            .sum();
        if n.dot(&outward) < 0.0 {
            n = -n;
        }
        Some((n, twice_area.sqrt()))
    }

    /// Closest point of triangle `f` to `y`.
    fn project_on_facet(&self, f: u32, y: &Vector<D>) -> FacetPoint {
        let t = self.corners(f);
        let (weights, edge) = closest_on_triangle(t, y);
        let c: Vector<D> = (0..3).map(|k| t[k] * weights[k]).sum();
        let ids = self.facets.vertices(f);
        let open = self.facets.open_edge[f as usize];
        let on_open = match edge {
            None => false,
            Some((k, s)) if s > 0.0 && s < 1.0 => open[k],
            Some((k, s)) => self.facets.open_vertex[ids[if s <= 0.0 { k } else { (k + 1) % 3 }]],
        };
        // Beyond an open edge by more than a twentieth of the triangle: a vertex nearer to it still has most of its
        // tributary cell over the surface (two gears' flanks end in the same end plane; the deformation moves
        // their edge vertices a little out of it, one way or the other).
        let beyond_edge = on_open && {
            let m = cross(&(t[1] - t[0]), &(t[2] - t[0]));
            let n = m / m.norm().max(Real::MIN_POSITIVE);
            let d = y - c;
            (d - n * d.dot(&n)).norm() > EDGE_REACH * m.norm().sqrt()
        };
        FacetPoint {
            facet: f,
            weights,
            distance2: (y - c).norm_squared(),
            inside: edge.is_none(),
            beyond_edge,
        }
    }

    /// The point of a master triangle at `p`'s weights.
    pub(super) fn facet_point(&self, p: &FacetPoint, values: &[Vector<D>]) -> Vector<D> {
        let ids = self.facets.vertices(p.facet);
        (0..3).map(|k| values[ids[k]] * p.weights[k]).sum()
    }

    /// The closest triangle of another body than `body` to `y`, among the triangles of the vertices `grid` finds
    /// within `radius` (each visited through its lowest vertex; ties to the lower triangle). Only triangles with
    /// a vertex within the nearest vertex's distance plus the longest edge can hold the closest point.
    pub(super) fn closest_facet(
        &self,
        grid: &CellGrid<D>,
        y: &Vector<D>,
        body: u16,
        radius: Real,
    ) -> Option<FacetPoint> {
        let mut near: Vec<(usize, Real)> = Vec::new();
        grid.for_each_within(&self.position, *y, radius, |u| {
            if self.body[u] != body {
                near.push((u, (self.position[u] - y).norm()));
            }
        });
        let reach = near.iter().map(|n| n.1).fold(Real::INFINITY, Real::min) + self.longest;
        let mut best: Option<FacetPoint> = None;
        for &(u, _) in near.iter().filter(|n| n.1 <= reach) {
            for &f in self.facets.of_vertex(u) {
                if self.facets.owner(f) as usize != u {
                    continue;
                }
                let p = self.project_on_facet(f, y);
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
        }
        best
    }
}
