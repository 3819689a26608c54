//! Points along one flank of tooth 0, root to tip, for reading a field along the tooth profile.

use crate::arc_length::ArcLength;
use crate::gear::{CurvePoint, Flank, Gear};

/// Samples per curve piece used to measure arc length (chord sum of the exact curve; the relative error of the
/// length is below 1e-8 for any gear the crate accepts).
const ARC_LENGTH_SAMPLES: usize = 4096;

/// A point of a flank line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlankPoint {
    /// The surface point moved `inset` inside along the inward normal, metres (gear frame).
    pub point: [f64; 2],
    /// The surface point, metres (gear frame).
    pub surface: [f64; 2],
    /// Distance of the surface point from the gear centre, metres.
    pub radius: f64,
    /// Arc length along the surface from the root end (where the fillet leaves the root circle), metres.
    pub arc_length: f64,
    /// Outward unit normal of the surface.
    pub normal: [f64; 2],
    /// Unit tangent, pointing from the root towards the tip.
    pub tangent: [f64; 2],
}

impl Gear {
    /// `n` points evenly spaced in arc length along `flank` of tooth 0 from the root circle (start of the fillet)
    /// to the tip corner: the trochoidal fillet, then the involute. Each is also moved `inset` (m) inside along the
    /// inward normal (e.g. dx/2 to land on the outermost particle layer). One point (n = 1) is the root end.
    pub fn flank_line(&self, flank: Flank, n: usize, inset: f64) -> Vec<FlankPoint> {
        if n == 0 {
            return Vec::new();
        }
        let (b0, b1) = self.fillet_range();
        let (d0, d1) = self.involute_roll_range();
        let eval = |t: f64| -> CurvePoint {
            if t <= 1.0 {
                self.fillet_point(b0 + (b1 - b0) * t)
            } else {
                self.involute_point(d0 + (d1 - d0) * (t - 1.0))
            }
        };
        let table = ArcLength::new(|t| eval(t).p, 0.0, 2.0, 2 * ARC_LENGTH_SAMPLES);
        let total = table.total();
        (0..n)
            .map(|k| {
                let target = if n == 1 {
                    0.0
                } else {
                    total * k as f64 / (n - 1) as f64
                };
                let t = table.parameter_at(target);
                let c = eval(t).on(flank);
                FlankPoint {
                    point: [c.p[0] - inset * c.normal[0], c.p[1] - inset * c.normal[1]],
                    surface: c.p,
                    radius: c.p[0].hypot(c.p[1]),
                    arc_length: target,
                    normal: c.normal,
                    tangent: c.tangent,
                }
            })
            .collect()
    }
}
