//! Where the parts of one field panel go: title, plot area, colour bar with its marks and labels, scale bar.

use super::pixel_map::PixelRect;

/// Where the parts of one panel go, in pixels.
pub(crate) struct Layout {
    pub(crate) panel: PixelRect,
    pub(crate) plot: PixelRect,
    pub(crate) bar: PixelRect,
    pub(crate) scale_zone: PixelRect,
    pub(crate) title_px: f64,
    pub(crate) label_px: f64,
    pub(crate) pad: i32,
}

impl Layout {
    pub(crate) fn new(panel: PixelRect) -> Self {
        let h = panel.height as f64;
        let w = panel.width as f64;
        let title_px = (h * 0.04).clamp(12.0, 40.0);
        let label_px = 0.75 * title_px;
        let pad = (0.5 * title_px).round() as i32;
        let top = (1.4 * title_px).round() as i32 + pad;
        let bar_h = label_px.round() as i32;
        // Bar, ticks, tick labels, the field label and the scale note.
        let bottom = pad + bar_h + (0.35 * label_px + 4.1 * label_px).round() as i32 + pad;
        let plot = PixelRect {
            x: panel.x + pad,
            y: panel.y + top,
            width: (panel.width as i32 - 2 * pad).max(1) as u32,
            height: (panel.height as i32 - top - bottom).max(1) as u32,
        };
        let bar_y = plot.bottom() + pad;
        // Room on either side of the bar for the marks of values beyond the range and their labels.
        let bar_x0 = panel.x + (0.34 * w).round() as i32;
        let bar_x1 = panel.x + (0.87 * w).round() as i32;
        let bar = PixelRect {
            x: bar_x0,
            y: bar_y,
            width: (bar_x1 - bar_x0).max(1) as u32,
            height: bar_h as u32,
        };
        let zone_x0 = panel.x + 2 * pad;
        let zone_x1 = panel.x + (0.24 * w).round() as i32;
        let scale_zone = PixelRect {
            x: zone_x0,
            y: bar_y,
            width: (zone_x1 - zone_x0).max(1) as u32,
            height: (2.0 * label_px) as u32,
        };
        Layout {
            panel,
            plot,
            bar,
            scale_zone,
            title_px,
            label_px,
            pad,
        }
    }

    /// Margin, in pixels, between the particles' bounding box and the plot area.
    pub(crate) fn plot_margin(&self) -> f64 {
        0.02 * self.plot.width.min(self.plot.height) as f64 + 2.0
    }

    /// The length of a mark of values beyond the range, along the bar, in pixels.
    pub(crate) fn mark_px(&self) -> i32 {
        (0.9 * self.bar.height as f64).round().max(3.0) as i32
    }
}

/// The colour bar's gradient in a field panel occupying `panel`: the pixels between its frame, which the panels
/// of one scale share (with their ticks and tick labels below), whatever their values beyond the scale.
pub fn colour_bar_rect(panel: PixelRect) -> PixelRect {
    Layout::new(panel).bar
}
