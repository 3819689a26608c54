//! The image of a 3D slave vertex's tributary cell on the master surface, and the master vertices' weights over
//! it: the cell (the vertex's third of each of its triangles, the quadrilateral vertex - edge midpoint - centroid -
//! edge midpoint) projected along each facing master triangle's normal onto its plane and clipped to it, the
//! triangle's linear shape functions integrated exactly over each clipped piece.

use super::facet_projection::FacetPoint;
use super::mesh::cross;
use super::SurfaceContact;
use crate::math::{Real, Vector};
use crate::neighbours::CellGrid;

/// Largest corner count of a quadrilateral clipped by a triangle.
const MAX_CORNERS: usize = 8;

/// Master triangles whose normal makes more than this cosine with the contact triangle's take part in the image
/// (the faces around a box's edge do not).
const FACING: Real = 0.5;

/// A convex polygon in a triangle's plane, by its corners' coordinates.
#[derive(Clone, Copy)]
struct Polygon {
    corners: [[Real; 2]; MAX_CORNERS],
    len: usize,
}

impl Polygon {
    /// The part of the polygon on the left of the directed line `p -> q`.
    fn clip(&self, p: [Real; 2], q: [Real; 2]) -> Polygon {
        let side = |c: [Real; 2]| (q[0] - p[0]) * (c[1] - p[1]) - (q[1] - p[1]) * (c[0] - p[0]);
        let mut out = Polygon {
            corners: [[0.0; 2]; MAX_CORNERS],
            len: 0,
        };
        let mut push = |c: [Real; 2]| {
            if out.len < MAX_CORNERS {
                out.corners[out.len] = c;
                out.len += 1;
            }
        };
        for i in 0..self.len {
            let (a, b) = (self.corners[i], self.corners[(i + 1) % self.len]);
            let (sa, sb) = (side(a), side(b));
            if sa >= 0.0 {
                push(a);
            }
            if (sa >= 0.0) != (sb >= 0.0) {
                let t = sa / (sa - sb);
                push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
            }
        }
        out
    }

    /// Area (signed: positive counter-clockwise) and centroid.
    fn area_and_centroid(&self) -> (Real, [Real; 2]) {
        let (mut area2, mut cx, mut cy) = (0.0, 0.0, 0.0);
        for i in 0..self.len {
            let (a, b) = (self.corners[i], self.corners[(i + 1) % self.len]);
            let w = a[0] * b[1] - b[0] * a[1];
            area2 += w;
            cx += (a[0] + b[0]) * w;
            cy += (a[1] + b[1]) * w;
        }
        if area2 == 0.0 {
            return (0.0, [0.0; 2]);
        }
        (0.5 * area2, [cx / (3.0 * area2), cy / (3.0 * area2)])
    }
}

impl<const D: usize> SurfaceContact<D> {
    /// The tributary cell of vertex `v`: one quadrilateral (vertex, edge midpoint, centroid, edge midpoint) in
    /// each of its triangles, current positions.
    fn tributary_cell(&self, v: usize) -> Vec<[Vector<D>; 4]> {
        let y = self.position[v];
        self.facets
            .of_vertex(v)
            .iter()
            .map(|&f| {
                let ids = self.facets.vertices(f);
                let k = ids.iter().position(|&u| u == v).unwrap_or(0);
                let (b, c) = (
                    self.position[ids[(k + 1) % 3]],
                    self.position[ids[(k + 2) % 3]],
                );
                [y, (y + b) * 0.5, (y + b + c) / 3.0, (y + c) * 0.5]
            })
            .collect()
    }

    /// Weights of the master vertices for a force spread uniformly over the image of slave vertex `v`'s tributary
    /// cell on the master surface of contact point `at` (the integrals of their linear shape functions over it,
    /// normalised); a point load at `at` if the image is degenerate. `depth` is the vertex's penetration.
    pub(super) fn facet_image_weights(
        &self,
        v: usize,
        at: &FacetPoint,
        grid: &CellGrid<D>,
        depth: Real,
    ) -> Vec<(u32, Real)> {
        let ids = self.facets.vertices(at.facet);
        let point = || (0..3).map(|k| (ids[k] as u32, at.weights[k])).collect();
        let Some((n_at, _)) = self.facet_frame(at.facet) else {
            return point();
        };
        let y = self.position[v];
        let cell = self.tributary_cell(v);
        let reach = cell
            .iter()
            .flat_map(|q| q.iter().map(|c| (c - y).norm()))
            .fold(0.0, Real::max);
        // Every master triangle that meets the image has its lowest vertex within this distance.
        let radius = (reach + self.longest + depth).min(3.0 * self.longest);
        let master = self.body[ids[0]];
        let mut candidates = Vec::new();
        grid.for_each_within(&self.position, y, radius, |u| {
            if self.body[u] != master {
                return;
            }
            candidates.extend(
                self.facets
                    .of_vertex(u)
                    .iter()
                    .filter(|&&f| self.facets.owner(f) as usize == u),
            );
        });
        let mut weights: Vec<(u32, Real)> = Vec::new();
        for f in candidates {
            // Too far from the cell to meet its image.
            let corners = self.corners(f);
            let centre = (corners[0] + corners[1] + corners[2]) / 3.0;
            let size = corners
                .iter()
                .map(|c| (c - centre).norm())
                .fold(0.0, Real::max);
            if (centre - y).norm() > reach + size + depth {
                continue;
            }
            if let Some(w) = self.image_on_facet(f, &cell, &n_at) {
                let fids = self.facets.vertices(f);
                weights.extend((0..3).map(|k| (fids[k] as u32, w[k])));
            }
        }
        let total: Real = weights.iter().map(|w| w.1).sum();
        if total.is_nan() || total <= 1e-9 * self.area[v] {
            return point();
        }
        for w in &mut weights {
            w.1 /= total;
        }
        weights
    }

    /// The integrals of master triangle `f`'s three shape functions over the projection of `cell` on it, if it
    /// faces the contact triangle's normal `n_at`.
    fn image_on_facet(
        &self,
        f: u32,
        cell: &[[Vector<D>; 4]],
        n_at: &Vector<D>,
    ) -> Option<[Real; 3]> {
        let (n_f, _) = self.facet_frame(f)?;
        if n_f.dot(n_at) <= FACING {
            return None;
        }
        let [a, b, c] = self.corners(f);
        // The triangle's plane: corner a at the origin, b on the first axis, c on the positive side of it.
        let lb = (b - a).norm();
        let e1 = (b - a) / lb;
        let normal = cross(&(b - a), &(c - a)).normalize();
        let e2 = cross(&normal, &e1);
        let on_plane = |p: &Vector<D>| [(p - a).dot(&e1), (p - a).dot(&e2)];
        let tri = [[0.0, 0.0], [lb, 0.0], on_plane(&c)];
        let (lo, hi) = ([tri[2][0].min(0.0), 0.0], [tri[2][0].max(lb), tri[2][1]]);
        let mut w = [0.0; 3];
        let mut any = false;
        for quad in cell {
            let mut poly = Polygon {
                corners: [[0.0; 2]; MAX_CORNERS],
                len: 4,
            };
            for (k, p) in quad.iter().enumerate() {
                poly.corners[k] = on_plane(p);
            }
            let outside = (0..2).any(|d| {
                poly.corners[..4].iter().all(|q| q[d] < lo[d])
                    || poly.corners[..4].iter().all(|q| q[d] > hi[d])
            });
            if outside {
                continue;
            }
            for k in 0..3 {
                poly = poly.clip(tri[k], tri[(k + 1) % 3]);
                if poly.len < 3 {
                    break;
                }
            }
            if poly.len < 3 {
                continue;
            }
            let (area, centroid) = poly.area_and_centroid();
            let area = area.abs();
            if area == 0.0 {
                continue;
            }
            // Barycentric weights of the centroid: a linear function's integral is the area times its value there.
            let wc = centroid[1] / tri[2][1];
            let wb = (centroid[0] - wc * tri[2][0]) / lb;
            w[0] += area * (1.0 - wb - wc);
            w[1] += area * wb;
            w[2] += area * wc;
            any = true;
        }
        any.then_some(w)
    }
}
