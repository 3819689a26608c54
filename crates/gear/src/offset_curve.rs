//! The layers of the surface-fitted models as curves: the kept runs of an offset of the outline joined into
//! curves at their crossings, and particles placed along them with their shares of the length.

pub(crate) fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

pub(crate) fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

pub(crate) fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

pub(crate) fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// A piece of an offset curve: points in order, the corners among them, and the dropped points just before and
/// after it (where the offset came too close to the outline).
struct Chain {
    pts: Vec<[f64; 2]>,
    corner: Vec<bool>,
    before: Option<[f64; 2]>,
    after: Option<[f64; 2]>,
}

/// An offset curve after trimming: a polyline, its corners, and whether it closes on itself.
pub(crate) struct Curve {
    pub(crate) pts: Vec<[f64; 2]>,
    pub(crate) corner: Vec<bool>,
    pub(crate) closed: bool,
}

/// How the end of `a` connects to the start of `b`: not at all (`None`), directly (`Some(None)`), or through the
/// corner where the two trimmed offsets cross (`Some(Some(c))`).
fn junction(a: &Chain, b: &Chain, dx: f64) -> Option<Option<[f64; 2]>> {
    let a1 = *a.pts.last()?;
    let b1 = *b.pts.first()?;
    if let (Some(a2), Some(b0)) = (a.after, b.before) {
        let (u, v) = (sub(a2, a1), sub(b1, b0));
        let den = cross(u, v);
        if a2 != b0 && den != 0.0 {
            let w = sub(b0, a1);
            let (s, t) = (cross(w, v) / den, cross(w, u) / den);
            if (-0.5..=1.5).contains(&s) && (-0.5..=1.5).contains(&t) {
                let c = [a1[0] + s * u[0], a1[1] + s * u[1]];
                if dist(c, a1) <= dx && dist(c, b1) <= dx {
                    return Some(Some(c));
                }
            }
        }
    }
    (dist(a1, b1) <= dx).then_some(None)
}

fn append(a: &mut Chain, b: Chain, corner: Option<[f64; 2]>) {
    if let Some(c) = corner {
        a.pts.push(c);
        a.corner.push(true);
    }
    a.pts.extend(b.pts);
    a.corner.extend(b.corner);
    a.after = b.after;
}

/// Splits the offset points into the runs kept and joins neighbouring runs (at their crossing where they have one).
pub(crate) fn join_runs(pts: &[[f64; 2]], keep: &[bool], closed: bool, dx: f64) -> Vec<Curve> {
    let n = pts.len();
    if keep.iter().all(|&k| k) {
        return vec![Curve {
            pts: pts.to_vec(),
            corner: vec![false; n],
            closed,
        }];
    }
    if !keep.iter().any(|&k| k) {
        return Vec::new();
    }
    let start = if closed {
        (0..n)
            .find(|&i| keep[i] && !keep[(i + n - 1) % n])
            .expect("a kept point after a dropped one")
    } else {
        0
    };
    let mut chains: Vec<Chain> = Vec::new();
    let mut cur: Option<Chain> = None;
    for s in 0..n {
        let i = (start + s) % n;
        if keep[i] {
            match cur.as_mut() {
                Some(c) => {
                    c.pts.push(pts[i]);
                    c.corner.push(false);
                }
                None => {
                    cur = Some(Chain {
                        pts: vec![pts[i]],
                        corner: vec![false],
                        before: (closed || s > 0).then(|| pts[(i + n - 1) % n]),
                        after: None,
                    })
                }
            }
        } else if let Some(mut c) = cur.take() {
            c.after = Some(pts[i]);
            chains.push(c);
        }
    }
    chains.extend(cur);
    let mut joined: Vec<Chain> = Vec::new();
    for c in chains {
        match joined.last_mut() {
            Some(last) => match junction(last, &c, dx) {
                Some(corner) => append(last, c, corner),
                None => joined.push(c),
            },
            None => joined.push(c),
        }
    }
    let mut curves: Vec<Curve> = Vec::new();
    if closed && !joined.is_empty() {
        let m = joined.len() - 1;
        if let Some(corner) = junction(&joined[m], &joined[0], dx) {
            if m == 0 {
                let mut c = joined.pop().expect("one chain");
                if let Some(p) = corner {
                    c.pts.push(p);
                    c.corner.push(true);
                }
                return vec![Curve {
                    pts: c.pts,
                    corner: c.corner,
                    closed: true,
                }];
            }
            let first = joined.remove(0);
            let mut last = joined.pop().expect("two chains");
            append(&mut last, first, corner);
            joined.insert(0, last);
        }
    }
    for c in joined {
        curves.push(Curve {
            pts: c.pts,
            corner: c.corner,
            closed: false,
        });
    }
    curves
}

/// Particle positions along a curve: one on each corner, equally spaced in arc length between corners
/// (round(length / dx) intervals, at least one), and at a free end the last particle half a spacing inside
/// (round(length / dx - 1/2) particles besides the corner). Without corners: round(length / dx) particles, half a
/// spacing inside the ends of an open curve.
///
/// With each position its share of the curve's length: from the midpoint to its neighbour on one side to the
/// midpoint on the other (to the curve's end at a free end), so that the shares add up to the length.
pub(crate) fn place(curve: &Curve, dx: f64) -> Vec<([f64; 2], f64)> {
    let pts = &curve.pts;
    let n = pts.len();
    if n == 0 {
        return Vec::new();
    }
    let mut cum = Vec::with_capacity(n + 1);
    cum.push(0.0);
    for i in 1..n {
        cum.push(cum[i - 1] + dist(pts[i - 1], pts[i]));
    }
    if curve.closed {
        cum.push(cum[n - 1] + dist(pts[n - 1], pts[0]));
    }
    let total = *cum.last().expect("at least one length");
    let at = |s: f64| -> [f64; 2] {
        let seg = cum.partition_point(|&l| l < s).clamp(1, cum.len() - 1);
        let (l0, l1) = (cum[seg - 1], cum[seg]);
        let (a, b) = (pts[seg - 1], pts[seg % n]);
        let w = if l1 > l0 {
            ((s - l0) / (l1 - l0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        [a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1])]
    };
    let corners: Vec<f64> = (0..n)
        .filter(|&i| curve.corner[i])
        .map(|i| cum[i])
        .collect();
    let mut arcs: Vec<f64> = Vec::new();
    if corners.is_empty() {
        let count = (total / dx).round() as usize;
        let step = total / count.max(1) as f64;
        let shift = if curve.closed { 0.0 } else { 0.5 };
        arcs.extend((0..count).map(|i| (i as f64 + shift) * step));
    } else {
        let free_end = |length: f64| -> (usize, f64) {
            let count = (length / dx - 0.5).round().max(0.0) as usize;
            (count, length / (count as f64 + 0.5))
        };
        let between = |a: f64, b: f64, arcs: &mut Vec<f64>| {
            let count = (((b - a) / dx).round() as usize).max(1);
            arcs.extend((0..count).map(|i| a + (b - a) * i as f64 / count as f64));
        };
        let last = corners[corners.len() - 1];
        if curve.closed {
            for w in corners.windows(2) {
                between(w[0], w[1], &mut arcs);
            }
            between(last, corners[0] + total, &mut arcs);
        } else {
            let (count, step) = free_end(corners[0]);
            arcs.extend((1..=count).rev().map(|i| corners[0] - i as f64 * step));
            for w in corners.windows(2) {
                between(w[0], w[1], &mut arcs);
            }
            arcs.push(last);
            let (count, step) = free_end(total - last);
            arcs.extend((1..=count).map(|i| last + i as f64 * step));
        }
    }
    let shares = arc_shares(&arcs, total, curve.closed);
    arcs.into_iter()
        .map(|s| at(if s >= total { s - total } else { s }))
        .zip(shares)
        .collect()
}

/// The length each of the rising arc-length positions `arcs` stands for on a curve of length `total`: between the
/// midpoints to its neighbours, cyclically on a closed curve (where the positions may pass `total` once), to the
/// ends on an open one.
fn arc_shares(arcs: &[f64], total: f64, closed: bool) -> Vec<f64> {
    let n = arcs.len();
    if n == 0 {
        return Vec::new();
    }
    if n == 1 {
        return vec![total];
    }
    let boundary = |i: usize| -> f64 {
        // The boundary between positions i - 1 and i (i = 0..=n).
        match (i, closed) {
            (0, true) => 0.5 * (arcs[n - 1] - total + arcs[0]),
            (0, false) => 0.0,
            (i, true) if i == n => 0.5 * (arcs[n - 1] + arcs[0] + total),
            (i, false) if i == n => total,
            (i, _) => 0.5 * (arcs[i - 1] + arcs[i]),
        }
    };
    (0..n).map(|i| boundary(i + 1) - boundary(i)).collect()
}
