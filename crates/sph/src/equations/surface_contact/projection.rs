//! Where points lie on the master surfaces: the closest segment of another body, the closest along a chain, and
//! the image of a slave vertex's tributary piece with the master vertices' weights over it.

use super::{SurfaceContact, IMAGE_SEARCH, NONE};
use crate::math::{Real, Vector};
use crate::neighbours::CellGrid;

/// Where a point projects on a master surface: the segment (by its first vertex), the parameter along it, and the
/// squared distance.
#[derive(Clone, Copy, Debug)]
pub(super) struct Projection {
    pub(super) facet: u32,
    pub(super) eta: Real,
    pub(super) distance2: Real,
    /// The point lies beyond an open chain's end (its projection was clamped at the end vertex).
    pub(super) beyond_end: bool,
}

impl<const D: usize> SurfaceContact<D> {
    /// The segment of master surface `facet` (its first vertex) as (start, end).
    pub(super) fn segment(&self, facet: u32) -> (usize, usize) {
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
    pub(super) fn closest(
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
    pub(super) fn closest_along(&self, start: Projection, y: &Vector<D>) -> Projection {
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
    pub(super) fn image_weights(
        &self,
        p: Projection,
        q: Projection,
        at: Projection,
    ) -> Vec<(u32, Real)> {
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
}
