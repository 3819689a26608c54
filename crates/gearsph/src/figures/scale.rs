//! One colour scale for several panels, clipped at a percentile of their values.
//!
//! At a contact the stress peaks in a few particles, several times above the stress anywhere else: a scale up
//! to that peak leaves the elastic waves in the bottom colours, and a scale per panel, each set by its own
//! peak, cannot be compared from panel to panel. The scale of a field figure therefore ends at a stated
//! percentile of the values of all its panels, by area (each particle weighs its own area, so that fine surface
//! particles do not outweigh the lattice); values above it take the end colour, and the colour bar marks each
//! panel's peak beyond its end.

use super::colormap::Colormap;
use super::field::colour_range;
use super::image::FieldImage;
use crate::{AppError, AppResult};

/// The percentile (per cent of the bodies' area) at which field figures clip their colour scales.
pub const SCALE_PERCENTILE: f64 = 99.0;

/// The value below which `percentile` per cent of the total weight lies; `None` without any weight.
fn weighted_percentile(mut samples: Vec<(f64, f64)>, percentile: f64) -> Option<f64> {
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = samples.iter().map(|s| s.1).sum();
    if total.is_nan() || total <= 0.0 {
        return None;
    }
    let target = percentile / 100.0 * total;
    let mut sum = 0.0;
    for (v, w) in &samples {
        sum += w;
        if sum >= target {
            return Some(*v);
        }
    }
    samples.last().map(|s| s.0)
}

/// The colour range shared by `panels` (all drawn with `colormap`): up to the `percentile` (per cent, by area)
/// of their finite values, from zero for values that are all positive (from the smallest otherwise); for
/// [`Colormap::Diverging`] symmetric, ± the percentile of the magnitudes. When that leaves no range (a field
/// that is zero almost everywhere), the range of all the values.
///
/// Errors: [`AppError::BadInput`] for a percentile outside (0, 100] or a panel whose spacings are not one per
/// particle.
pub fn percentile_range(
    panels: &[FieldImage<'_>],
    colormap: Colormap,
    percentile: f64,
) -> AppResult<(f64, f64)> {
    if !(percentile > 0.0 && percentile <= 100.0) {
        return Err(AppError::bad_input(format!(
            "figure colour scale: percentile {percentile} must lie in (0, 100]"
        )));
    }
    let mut samples = Vec::new();
    for p in panels {
        if p.spacings.is_some_and(|s| s.len() != p.values.len()) {
            return Err(AppError::bad_input(format!(
                "figure `{}`: {} values but {} spacings",
                p.title,
                p.values.len(),
                p.spacings.map_or(0, |s| s.len())
            )));
        }
        for (i, &v) in p.values.iter().enumerate() {
            let s = p.spacing_of(i);
            if v.is_finite() && s.is_finite() {
                samples.push((v, s * s));
            }
        }
    }
    let all: Vec<f64> = samples.iter().map(|s| s.0).collect();
    let smallest = all.iter().copied().fold(f64::INFINITY, f64::min);
    let clipped = match colormap {
        Colormap::Diverging => {
            let magnitudes = samples.iter().map(|&(v, w)| (v.abs(), w)).collect();
            weighted_percentile(magnitudes, percentile).map(|m| (-m, m))
        }
        Colormap::Viridis | Colormap::Turbo => {
            weighted_percentile(samples, percentile).map(|hi| (smallest.min(0.0), hi))
        }
    };
    match clipped {
        Some((lo, hi)) if lo < hi => Ok((lo, hi)),
        _ => colour_range(&all, colormap, None),
    }
}
