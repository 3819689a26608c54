//! The exact outlines of a gear pair's bodies as they are in each field frame, for the field figures.
//!
//! The outlines are the gear crate's (involute flanks, trochoidal fillets, tip and root lands, the rim or bore
//! below), placed as the model places them (`model::gear_pair`, `model::rim_depth_of`).
//! Two motions carry them onto the particles of a frame:
//! - At set-up, a lattice model's driver is turned into touch with the driven gear (`model::touching_rotation`):
//!   a fraction of a spacing at its flank, several pixels of a figure. The plane lattice is aligned with the
//!   placement frame and has a node at the gear centre, so that turn is the angle of the lattice in the run's
//!   first frame; the driver is turned by it about its centre. A surface-fitted model is not turned, and its
//!   lattice reads zero.
//! - From the first frame to a later one, each gear moves as a rigid body (its turn at the driver's speed, a
//!   hub's rotation, a free sector's drift): the least-squares rotation and translation of its particles
//!   (Kabsch), the elastic part being below a pixel.

use crate::case::{Case, TeethModelled};
use crate::field_frame::FieldFrame;
use crate::figures::BodyOutline;
use crate::{model, AppError, AppResult};
use std::collections::HashMap;
use std::path::Path;

/// Angles of the nearest-neighbour directions closer than this are one lattice, rad.
const LATTICE_ANGLE_TOLERANCE: f64 = 1e-7;

/// The least share of a gear's particles whose nearest neighbours agree on an angle for it to be a lattice's.
const LATTICE_SHARE: f64 = 0.3;

/// A gear pair's outlines in the placement frame, driver (body 0) and driven gear (body 1).
#[derive(Debug, Clone)]
pub struct GearOutlines {
    /// Each gear's centre, m.
    centres: [[f64; 2]; 2],
    /// Each gear's rings: the outer polygon and, for a whole gear, its bore.
    rings: [Vec<Vec<[f64; 2]>>; 2],
}

impl GearOutlines {
    /// The outlines of `case`'s gear pair; `None` for a case without one.
    pub fn of_case(case: &Case) -> AppResult<Option<Self>> {
        let Some(gp) = &case.gear_pair else {
            return Ok(None);
        };
        let (pair, placement) = model::gear_pair(gp)?;
        let teeth = match gp.teeth {
            TeethModelled::Count(k) => gear::Teeth::Sector(k),
            TeethModelled::All => gear::Teeth::All,
        };
        let gears = [
            (pair.driver(), placement.driver, gp.driver_axis().is_some()),
            (pair.driven(), placement.driven, gp.driven_axis().is_some()),
        ];
        let mut rings: [Vec<Vec<[f64; 2]>>; 2] = Default::default();
        for (k, (g, pose, on_axis)) in gears.into_iter().enumerate() {
            let rim = model::rim_depth_of(gp, g, on_axis, case.discretization.spacing)?;
            let key = ["gear_pair.driver", "gear_pair.driven"][k];
            let outline = g
                .outline(teeth, rim)
                .map_err(|e| AppError::gear(key, e))?
                .transformed(&pose);
            rings[k] = std::iter::once(outline.outer).chain(outline.bore).collect();
        }
        Ok(Some(GearOutlines {
            centres: [placement.driver.centre, placement.driven.centre],
            rings,
        }))
    }

    /// The outlines of the run in `run_dir`, from the case.toml the run wrote there; `None` for a case without a
    /// gear pair or a directory without a readable case (its figures then bound each body by its particles).
    pub fn of_run_dir(run_dir: &Path) -> Option<Self> {
        let path = run_dir.join("case.toml");
        let text = std::fs::read_to_string(&path).ok()?;
        let case = Case::from_toml(&text, &path.display().to_string(), &[]).ok()?;
        Self::of_case(&case).ok().flatten()
    }

    /// The outlines as they are in `frame`, `first` being the run's first frame.
    pub fn placed(&self, first: &FieldFrame, frame: &FieldFrame) -> Vec<BodyOutline> {
        (0..2u16)
            .map(|body| {
                let k = body as usize;
                let initial = particles_of(first, body);
                let now = particles_of(frame, body);
                let spacings: Vec<f64> = (0..first.body.len())
                    .filter(|&i| first.body[i] == body)
                    .map(|i| first.spacing[i])
                    .collect();
                let turn = lattice_angle(&initial, &spacings);
                let motion = rigid_motion(&initial, &now);
                let place = |p: [f64; 2]| motion.apply(rotate_about(p, self.centres[k], turn));
                BodyOutline {
                    body,
                    rings: self.rings[k]
                        .iter()
                        .map(|ring| ring.iter().map(|&p| place(p)).collect())
                        .collect(),
                }
            })
            .collect()
    }
}

/// The positions of `body`'s particles in `frame`.
fn particles_of(frame: &FieldFrame, body: u16) -> Vec<[f64; 2]> {
    frame
        .positions
        .iter()
        .zip(&frame.body)
        .filter(|(_, b)| **b == body)
        .map(|(p, _)| *p)
        .collect()
}

/// `p` turned counter-clockwise by `angle` about `centre`.
fn rotate_about(p: [f64; 2], centre: [f64; 2], angle: f64) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    let (x, y) = (p[0] - centre[0], p[1] - centre[1]);
    [centre[0] + c * x - s * y, centre[1] + s * x + c * y]
}

/// A rigid motion of the plane: `p` goes to `R(angle) (p - from) + to`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RigidMotion {
    angle: f64,
    from: [f64; 2],
    to: [f64; 2],
}

impl RigidMotion {
    fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        let q = rotate_about(p, self.from, self.angle);
        [
            q[0] - self.from[0] + self.to[0],
            q[1] - self.from[1] + self.to[1],
        ]
    }
}

/// The least-squares rigid motion of the points `a` onto `b`, the same points later (Kabsch's method in the
/// plane); none (the identity) when they are not the same points.
fn rigid_motion(a: &[[f64; 2]], b: &[[f64; 2]]) -> RigidMotion {
    let mean = |v: &[[f64; 2]]| {
        let n = v.len().max(1) as f64;
        let s = v.iter().fold([0.0; 2], |s, p| [s[0] + p[0], s[1] + p[1]]);
        [s[0] / n, s[1] / n]
    };
    if a.len() != b.len() || a.is_empty() {
        return RigidMotion {
            angle: 0.0,
            from: [0.0; 2],
            to: [0.0; 2],
        };
    }
    let (ca, cb) = (mean(a), mean(b));
    let (mut dot, mut cross) = (0.0, 0.0);
    for (p, q) in a.iter().zip(b) {
        let (u, v) = ([p[0] - ca[0], p[1] - ca[1]], [q[0] - cb[0], q[1] - cb[1]]);
        dot += u[0] * v[0] + u[1] * v[1];
        cross += u[0] * v[1] - u[1] * v[0];
    }
    RigidMotion {
        angle: cross.atan2(dot),
        from: ca,
        to: cb,
    }
}

/// The angle, in [-pi/4, pi/4), of the square lattice that most of `points` (own spacings `spacings`) lie on:
/// the angle shared, within [`LATTICE_ANGLE_TOLERANCE`], by the directions to the nearest neighbours of at
/// least [`LATTICE_SHARE`] of them (modulo a quarter turn); zero when none is.
fn lattice_angle(points: &[[f64; 2]], spacings: &[f64]) -> f64 {
    let cell = spacings.iter().copied().fold(0.0, f64::max);
    if points.len() < 2 || cell.is_nan() || cell <= 0.0 {
        return 0.0;
    }
    let key = |p: &[f64; 2]| ((p[0] / cell).floor() as i64, (p[1] / cell).floor() as i64);
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, p) in points.iter().enumerate() {
        grid.entry(key(p)).or_default().push(i);
    }
    let quarter = std::f64::consts::FRAC_PI_2;
    let mut angles: Vec<f64> = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        let (kx, ky) = key(p);
        let mut best: Option<(f64, [f64; 2])> = None;
        for j in (-1..=1).flat_map(|dx| (-1..=1).map(move |dy| (kx + dx, ky + dy))) {
            for &o in grid.get(&j).into_iter().flatten() {
                let d = [points[o][0] - p[0], points[o][1] - p[1]];
                let r = d[0].hypot(d[1]);
                // Coincident particles (the two middle layers of a 3D section) are no neighbours.
                if o != i && r > 0.5 * spacings[i] && best.is_none_or(|b| r < b.0) {
                    best = Some((r, d));
                }
            }
        }
        if let Some((_, d)) = best {
            let a = d[1].atan2(d[0]);
            angles.push((a + 0.5 * quarter).rem_euclid(quarter) - 0.5 * quarter);
        }
    }
    angles.sort_by(f64::total_cmp);
    let (mut best, mut start) = ((0, 0), 0);
    for end in 0..angles.len() {
        while angles[end] - angles[start] > LATTICE_ANGLE_TOLERANCE {
            start += 1;
        }
        if end + 1 - start > best.1 - best.0 {
            best = (start, end + 1);
        }
    }
    let cluster = &angles[best.0..best.1];
    if (cluster.len() as f64) < LATTICE_SHARE * points.len() as f64 {
        return 0.0;
    }
    cluster.iter().sum::<f64>() / cluster.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_angle_reads_a_turned_lattice_and_ignores_scatter() {
        let turn = -3.57e-3;
        let mut points: Vec<[f64; 2]> = (0..40)
            .flat_map(|i| (0..30).map(move |j| [i as f64 * 2e-4, j as f64 * 2e-4]))
            .map(|p| rotate_about(p, [0.0, 0.0], turn))
            .collect();
        // Scattered particles (a fitted layer) along one side.
        points.extend((0..200).map(|k| [-1e-4 - 1e-5 * (k % 7) as f64, 1.3e-5 * k as f64]));
        let spacings = vec![2e-4; points.len()];
        assert!((lattice_angle(&points, &spacings) - turn).abs() < 1e-9);
        let scatter: Vec<[f64; 2]> = (0..300)
            .map(|k| [(k as f64 * 0.7).sin() * 1e-2, (k as f64 * 1.3).cos() * 1e-2])
            .collect();
        assert_eq!(lattice_angle(&scatter, &vec![2e-4; 300]), 0.0);
    }

    #[test]
    fn rigid_motion_recovers_a_turn_and_a_shift() {
        let a: Vec<[f64; 2]> = (0..50)
            .map(|k| [(k as f64).cos() * 0.01, (k as f64 * 0.3).sin() * 0.02])
            .collect();
        let b: Vec<[f64; 2]> = a
            .iter()
            .map(|&p| {
                let q = rotate_about(p, [0.003, -0.001], 2e-3);
                [q[0] + 1e-5, q[1] - 2e-5]
            })
            .collect();
        let m = rigid_motion(&a, &b);
        for (p, q) in a.iter().zip(&b) {
            let r = m.apply(*p);
            assert!((r[0] - q[0]).abs() < 1e-12 && (r[1] - q[1]).abs() < 1e-12);
        }
    }
}
