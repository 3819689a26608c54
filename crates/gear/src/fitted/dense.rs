//! The exact outer outline of the modelled teeth, sampled densely with its outward normals, and its inward
//! offsets: the curves the surface-fitted layers lie on.

use crate::arc_length::ArcLength;
use crate::gear::{rotate, Gear};
use crate::offset_curve::{cross, dot};
use crate::outline::Teeth;
use std::f64::consts::PI;

/// Parameter samples per curve piece for its arc length.
const LENGTH_SAMPLES: usize = 256;

/// A point of the exact outline with its outward unit normal.
#[derive(Debug, Clone, Copy)]
pub(super) struct Node {
    pub(super) p: [f64; 2],
    pub(super) n: [f64; 2],
}

/// A point of the circle of `radius` at polar angle psi from +y towards +x, with its radial normal.
fn circle_node(radius: f64, psi: f64) -> Node {
    let (s, c) = psi.sin_cos();
    Node {
        p: [radius * s, radius * c],
        n: [s, c],
    }
}

/// Samples `f` on [t0, t1] with both ends, evenly in arc length, at most `h` apart.
fn sample_curve(f: impl Fn(f64) -> Node, t0: f64, t1: f64, h: f64) -> Vec<Node> {
    let table = ArcLength::new(|t| f(t).p, t0, t1, LENGTH_SAMPLES);
    let total = table.total();
    let n = ((total / h).ceil() as usize).max(1);
    (0..=n)
        .map(|k| f(table.parameter_at(total * k as f64 / n as f64)))
        .collect()
}

/// The outer outline of the modelled teeth, gear frame, counter-clockwise, as smooth pieces sampled densely.
pub(super) struct DenseOutline {
    pub(super) pieces: Vec<Vec<Node>>,
    /// All teeth: the pieces close up.
    pub(super) closed: bool,
    /// Sector: unit directions of the first and last radial cut, and the angle between them (counter-clockwise).
    cuts: Option<([f64; 2], [f64; 2], f64)>,
}

impl DenseOutline {
    /// Whether `q` lies in the sector's wedge (always for a whole gear).
    pub(super) fn in_wedge(&self, q: [f64; 2]) -> bool {
        match self.cuts {
            None => true,
            Some((c0, _, span)) => {
                let eps = 1e-12;
                let mut theta = cross(c0, q).atan2(dot(c0, q));
                if theta < -eps {
                    theta += 2.0 * PI;
                }
                theta >= -eps && theta <= span + eps
            }
        }
    }

    /// Distance from `q` to the nearer radial cut (a ray from the centre); infinite for a whole gear.
    pub(super) fn cut_distance(&self, q: [f64; 2]) -> f64 {
        self.cuts.map_or(f64::INFINITY, |(c0, c1, _)| {
            let ray = |c: [f64; 2]| {
                if dot(c, q) > 0.0 {
                    cross(c, q).abs()
                } else {
                    q[0].hypot(q[1])
                }
            };
            ray(c0).min(ray(c1))
        })
    }

    /// Points of the curve offset inwards by `d`, in order, with a fan of normals (points at most `h` apart)
    /// across every concave corner.
    pub(super) fn offset(&self, d: f64, h: f64) -> Vec<[f64; 2]> {
        let mut out = Vec::new();
        let count = self.pieces.len();
        for (i, piece) in self.pieces.iter().enumerate() {
            let prev = if i > 0 {
                self.pieces[i - 1].last()
            } else if self.closed {
                self.pieces[count - 1].last()
            } else {
                None
            };
            let skip = match prev {
                Some(end) => {
                    let next = piece[0].n;
                    let turn = cross(end.n, next).atan2(dot(end.n, next));
                    if turn < -1e-12 {
                        let steps = ((turn.abs() * d / h).ceil() as usize).max(1);
                        for s in 1..steps {
                            let n = rotate(end.n, turn * s as f64 / steps as f64);
                            out.push([end.p[0] - d * n[0], end.p[1] - d * n[1]]);
                        }
                    }
                    1
                }
                None => 0,
            };
            for node in &piece[skip.min(piece.len())..] {
                out.push([node.p[0] - d * node.n[0], node.p[1] - d * node.n[1]]);
            }
        }
        out
    }
}

impl Gear {
    /// The exact outer outline of `teeth` (root lands, fillets, involutes, tips), samples at most `h` apart.
    pub(super) fn dense_outline(&self, teeth: Teeth, h: f64) -> DenseOutline {
        let z = self.teeth();
        let (first, count) = match teeth {
            Teeth::All => (0i64, z as i64),
            Teeth::Sector(k) => (-(((k - 1) / 2) as i64), k as i64),
        };
        let tau = 2.0 * PI / z as f64;
        let (r_f, r_a) = (self.root_radius(), self.tip_radius());
        let (b0, b1) = self.fillet_range();
        let (d0, d1) = self.involute_roll_range();
        let fillet = |beta: f64| {
            let c = self.fillet_point(beta);
            Node {
                p: c.p,
                n: c.normal,
            }
        };
        let involute = |d: f64| {
            let c = self.involute_point(d);
            Node {
                p: c.p,
                n: c.normal,
            }
        };
        let mirror = |v: &[Node]| -> Vec<Node> {
            v.iter()
                .rev()
                .map(|c| Node {
                    p: [-c.p[0], c.p[1]],
                    n: [-c.n[0], c.n[1]],
                })
                .collect()
        };
        let right_fillet = sample_curve(fillet, b0, b1, h);
        let right_involute = sample_curve(involute, d0, d1, h);
        let root_psi = right_fillet[0].p[0].atan2(right_fillet[0].p[1]);
        let tip_psi = right_involute[right_involute.len() - 1].p[0]
            .atan2(right_involute[right_involute.len() - 1].p[1]);
        let arc = |radius: f64, psi0: f64, psi1: f64| {
            sample_curve(|psi| circle_node(radius, psi), psi0, psi1, h)
        };
        let cell = [
            arc(r_f, tau / 2.0, root_psi),
            right_fillet.clone(),
            right_involute.clone(),
            arc(r_a, tip_psi, -tip_psi),
            mirror(&right_involute),
            mirror(&right_fillet),
            arc(r_f, -root_psi, -tau / 2.0),
        ];
        let mut pieces = Vec::with_capacity(cell.len() * count as usize);
        for j in first..first + count {
            let turn = j as f64 * tau;
            for piece in &cell {
                pieces.push(
                    piece
                        .iter()
                        .map(|c| Node {
                            p: rotate(c.p, turn),
                            n: rotate(c.n, turn),
                        })
                        .collect(),
                );
            }
        }
        let cuts = match teeth {
            Teeth::All => None,
            Teeth::Sector(_) => {
                let c0 = rotate([0.0, 1.0], (first as f64 - 0.5) * tau);
                let span = count as f64 * tau;
                Some((c0, rotate(c0, span), span))
            }
        };
        DenseOutline {
            pieces,
            closed: matches!(teeth, Teeth::All),
            cuts,
        }
    }
}
