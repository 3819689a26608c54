//! The state of a run at one time kept for its field figures (paper Figs. 8 and 9): in 2D every particle, in 3D
//! the particles of the mid-face section, each with its own spacing and body, so that the figures draw each
//! particle over its own area and within its own body's outline.

use serde::{Deserialize, Serialize};
use sph::Simulation;

/// How far from the mid-face plane a particle of a 3D model lies in its section, in its own spacings: the
/// middle layer of an odd number of layers, the two middle ones (dx / 2 either side, averaged by the figure's
/// interpolation) of an even number, never the next.
const SECTION_HALF_WIDTH: f64 = 0.75;

/// The state of a run at one time, kept for figures.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FieldFrame {
    /// Simulated time, s.
    pub time: f64,
    /// Particle positions, m (3D: the section's particles, in its plane).
    pub positions: Vec<[f64; 2]>,
    /// Each particle's own spacing, m: the square root of its area (2D; graded and surface-fitted particles
    /// have their own), the cube root of its volume (3D).
    pub spacing: Vec<f64>,
    /// Each particle's body, as in the model (gear cases: 0 the driver, 1 the driven gear).
    pub body: Vec<u16>,
    /// z of the section, m (3D); `None` in 2D.
    pub section_z: Option<f64>,
    /// von Mises stress, Pa.
    pub von_mises: Vec<f64>,
    /// sigma_xx, Pa.
    pub sigma_xx: Vec<f64>,
}

impl FieldFrame {
    /// The frame of `solver` now; `von_mises` is its von Mises field, one value per particle.
    pub(crate) fn capture<const D: usize>(solver: &impl Simulation<D>, von_mises: &[f64]) -> Self {
        let p = solver.particles();
        let spacing: Vec<f64> = (0..p.len())
            .map(|i| p.volume(i).powf(1.0 / D as f64))
            .collect();
        let section_z = (D == 3).then(|| {
            let (lo, hi) = p
                .position
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                    (lo.min(x[2]), hi.max(x[2]))
                });
            0.5 * (lo + hi)
        });
        let kept: Vec<usize> = (0..p.len())
            .filter(|&i| {
                section_z
                    .is_none_or(|z| (p.position[i][2] - z).abs() <= SECTION_HALF_WIDTH * spacing[i])
            })
            .collect();
        FieldFrame {
            time: solver.time(),
            positions: kept
                .iter()
                .map(|&i| [p.position[i][0], p.position[i][1]])
                .collect(),
            spacing: kept.iter().map(|&i| spacing[i]).collect(),
            body: kept.iter().map(|&i| p.body[i]).collect(),
            section_z,
            von_mises: kept.iter().map(|&i| von_mises[i]).collect(),
            sigma_xx: kept.iter().map(|&i| p.stress[i][(0, 0)]).collect(),
        }
    }
}
