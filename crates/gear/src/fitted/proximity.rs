//! Proximity look-ups of the fitted models: which outline samples lie near a point, which is nearest, and
//! whether a new particle keeps its least distance from those admitted before it.

use super::dense::Node;
use super::FITTED_MIN_DISTANCE;
use crate::offset_curve::{dist, dot, sub};
use std::collections::HashMap;

/// Sample points in a uniform grid of square cells, for "is any point closer than r" queries.
pub(super) struct Grid {
    lo: [f64; 2],
    cell: f64,
    dims: [usize; 2],
    start: Vec<u32>,
    items: Vec<[f64; 2]>,
}

impl Grid {
    /// Cells of `cell` (enlarged to keep at most 2048 cells a side).
    pub(super) fn new(points: &[[f64; 2]], cell: f64) -> Grid {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in points {
            for d in 0..2 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let cell = cell.max(extent / 2048.0);
        let dims = [0, 1].map(|d| ((hi[d] - lo[d]) / cell).floor() as usize + 1);
        let mut grid = Grid {
            lo,
            cell,
            dims,
            start: vec![0; dims[0] * dims[1] + 1],
            items: vec![[0.0; 2]; points.len()],
        };
        let index: Vec<usize> = points.iter().map(|&p| grid.index(p)).collect();
        for &c in &index {
            grid.start[c + 1] += 1;
        }
        for c in 0..dims[0] * dims[1] {
            grid.start[c + 1] += grid.start[c];
        }
        let mut fill = grid.start.clone();
        for (p, &c) in points.iter().zip(&index) {
            grid.items[fill[c] as usize] = *p;
            fill[c] += 1;
        }
        grid
    }

    fn coord(&self, v: f64, d: usize) -> usize {
        (((v - self.lo[d]) / self.cell).floor().max(0.0) as usize).min(self.dims[d] - 1)
    }

    fn index(&self, p: [f64; 2]) -> usize {
        self.coord(p[1], 1) * self.dims[0] + self.coord(p[0], 0)
    }

    /// Whether a point lies closer than `r` to `q`.
    pub(super) fn any_closer(&self, q: [f64; 2], r: f64) -> bool {
        let r2 = r * r;
        let (x0, x1) = (self.coord(q[0] - r, 0), self.coord(q[0] + r, 0));
        let (y0, y1) = (self.coord(q[1] - r, 1), self.coord(q[1] + r, 1));
        for cy in y0..=y1 {
            let row = cy * self.dims[0];
            let (a, b) = (
                self.start[row + x0] as usize,
                self.start[row + x1 + 1] as usize,
            );
            for p in &self.items[a..b] {
                let (ex, ey) = (p[0] - q[0], p[1] - q[1]);
                if ex * ex + ey * ey < r2 {
                    return true;
                }
            }
        }
        false
    }
}

/// The particles admitted so far, bucketed by cell, for the least-distance rule of the fitted models: a new
/// particle of spacing s is refused when an earlier one of spacing s' lies closer than
/// [`FITTED_MIN_DISTANCE`] min(s, s').
pub(super) struct Taken {
    cell: f64,
    /// Per cell: the particles admitted, each with its spacing.
    buckets: HashMap<(i64, i64), Vec<SpacedPoint>>,
}

/// A point and the particle spacing there.
type SpacedPoint = ([f64; 2], f64);

impl Taken {
    /// `cell`: [`FITTED_MIN_DISTANCE`] times the smallest spacing of the model.
    pub(super) fn new(cell: f64) -> Self {
        Taken {
            cell,
            buckets: HashMap::new(),
        }
    }

    pub(super) fn admit(&mut self, q: [f64; 2], spacing: f64) -> bool {
        let key = (
            (q[0] / self.cell).floor() as i64,
            (q[1] / self.cell).floor() as i64,
        );
        let reach = ((FITTED_MIN_DISTANCE * spacing / self.cell).ceil() as i64).max(1);
        for ix in key.0 - reach..=key.0 + reach {
            for iy in key.1 - reach..=key.1 + reach {
                if let Some(v) = self.buckets.get(&(ix, iy)) {
                    if v.iter()
                        .any(|&(p, s)| dist(p, q) < FITTED_MIN_DISTANCE * s.min(spacing))
                    {
                        return false;
                    }
                }
            }
        }
        self.buckets.entry(key).or_default().push((q, spacing));
        true
    }
}

/// The dense outline samples bucketed by cell, for the sample nearest to a point.
pub(super) struct NearestNode<'a> {
    nodes: &'a [Node],
    cell: f64,
    buckets: HashMap<(i64, i64), Vec<usize>>,
}

impl<'a> NearestNode<'a> {
    pub(super) fn new(nodes: &'a [Node], cell: f64) -> Self {
        let mut buckets: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        for (i, n) in nodes.iter().enumerate() {
            buckets
                .entry((
                    (n.p[0] / cell).floor() as i64,
                    (n.p[1] / cell).floor() as i64,
                ))
                .or_default()
                .push(i);
        }
        NearestNode {
            nodes,
            cell,
            buckets,
        }
    }

    /// Index of the sample nearest to `q` (searching rings of cells outwards until one is found and the ring
    /// beyond cannot hold a nearer one); `None` if no sample lies within 64 cells.
    fn index(&self, q: [f64; 2]) -> Option<usize> {
        let key = (
            (q[0] / self.cell).floor() as i64,
            (q[1] / self.cell).floor() as i64,
        );
        let mut best = (usize::MAX, f64::INFINITY);
        for ring in 0i64..64 {
            for ix in key.0 - ring..=key.0 + ring {
                for iy in key.1 - ring..=key.1 + ring {
                    if (ix - key.0).abs() != ring && (iy - key.1).abs() != ring {
                        continue;
                    }
                    for &i in self
                        .buckets
                        .get(&(ix, iy))
                        .map_or(&[][..], |v| v.as_slice())
                    {
                        let d = dist(self.nodes[i].p, q);
                        if d < best.1 || (d == best.1 && i < best.0) {
                            best = (i, d);
                        }
                    }
                }
            }
            if best.0 != usize::MAX && best.1 <= ring as f64 * self.cell {
                break;
            }
        }
        (best.0 != usize::MAX).then_some(best.0)
    }

    /// The sample nearest to `q`, as [`NearestNode::index`].
    pub(super) fn node(&self, q: [f64; 2]) -> Option<Node> {
        self.index(q).map(|i| self.nodes[i])
    }

    /// The foot of `q` on the outline: its projection on the nearest of the sample segments around the nearest
    /// sample (two on either side, so that a corner, where two pieces share a point, is seen from both), with the
    /// normal interpolated along that segment. `q` itself with a zero normal (refused by the solver) if no sample
    /// is near.
    pub(super) fn foot(&self, q: [f64; 2]) -> Node {
        let Some(s) = self.index(q) else {
            return Node { p: q, n: [0.0; 2] };
        };
        let mut best = (f64::INFINITY, self.nodes[s]);
        let last = self.nodes.len() - 1;
        for k in s.saturating_sub(2)..(s + 2).min(last) {
            let (a, b) = (self.nodes[k], self.nodes[k + 1]);
            let t = sub(b.p, a.p);
            let l2 = dot(t, t);
            if l2 == 0.0 {
                continue;
            }
            let w = (dot(sub(q, a.p), t) / l2).clamp(0.0, 1.0);
            let p = [a.p[0] + w * t[0], a.p[1] + w * t[1]];
            let d = dist(p, q);
            if d < best.0 {
                let n = [
                    (1.0 - w) * a.n[0] + w * b.n[0],
                    (1.0 - w) * a.n[1] + w * b.n[1],
                ];
                let len = n[0].hypot(n[1]);
                best = (
                    d,
                    Node {
                        p,
                        n: [n[0] / len, n[1] / len],
                    },
                );
            }
        }
        best.1
    }
}
