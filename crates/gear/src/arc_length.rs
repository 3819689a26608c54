//! Arc-length parametrisation of a plane curve: a table of chord lengths at evenly spaced parameters, inverted
//! by linear interpolation. Used to place points evenly along the flank (profile lines, surface-fitted layers).

/// The chord-length table of a curve `point(t)` on `[t0, t1]`.
pub(crate) struct ArcLength {
    params: Vec<f64>,
    lengths: Vec<f64>,
}

impl ArcLength {
    /// Tabulates `point` at `samples + 1` evenly spaced parameters on `[t0, t1]` (`samples` >= 1).
    pub fn new(point: impl Fn(f64) -> [f64; 2], t0: f64, t1: f64, samples: usize) -> Self {
        let params: Vec<f64> = (0..=samples)
            .map(|k| t0 + (t1 - t0) * k as f64 / samples as f64)
            .collect();
        let mut lengths = Vec::with_capacity(params.len());
        let mut total = 0.0;
        let mut prev = point(t0);
        for &t in &params {
            let p = point(t);
            total += (p[0] - prev[0]).hypot(p[1] - prev[1]);
            lengths.push(total);
            prev = p;
        }
        ArcLength { params, lengths }
    }

    /// The length of the curve, m.
    pub fn total(&self) -> f64 {
        self.lengths[self.lengths.len() - 1]
    }

    /// The parameter at arc length `s` from `t0` (clamped to the curve).
    pub fn parameter_at(&self, s: f64) -> f64 {
        let (params, lengths) = (&self.params, &self.lengths);
        let seg = lengths
            .partition_point(|&l| l < s)
            .clamp(1, params.len() - 1);
        let (l0, l1) = (lengths[seg - 1], lengths[seg]);
        let w = if l1 > l0 {
            ((s - l0) / (l1 - l0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        params[seg - 1] + w * (params[seg] - params[seg - 1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_circle_is_parametrised_by_its_length() {
        let r = 2.0;
        let table = ArcLength::new(
            |t| [r * t.cos(), r * t.sin()],
            0.0,
            std::f64::consts::FRAC_PI_2,
            4096,
        );
        assert!((table.total() - r * std::f64::consts::FRAC_PI_2).abs() < 1e-6);
        for s in [0.0, 0.5, 1.7, 3.0] {
            assert!((table.parameter_at(s) - s / r).abs() < 1e-6, "{s}");
        }
        assert_eq!(table.parameter_at(-1.0), 0.0);
        assert!((table.parameter_at(10.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }
}
