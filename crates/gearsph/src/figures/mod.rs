//! PNG figures drawn by gearsph itself, so that nobody needs ParaView or a plotting stack to see a result.
//!
//! Two kinds, both data-level (this module knows nothing of gears or solvers; it borrows only the SPH kernel):
//! - [`plot_lines`]: curves against a common x axis (histories, profiles), with a legend and labelled vertical
//!   marker lines.
//! - [`render_field`] and [`render_panels`]: a particle field at equal aspect ratio, with a colour bar, a scale
//!   bar, a title and a time stamp. The field is interpolated on the pixel grid with the SPH kernel, each
//!   particle at its own spacing, and fills each body's exact outline where it has one (its particles' own
//!   cells otherwise): no seams between particles of different sizes, no background inside a body
//!   (`raster.rs`). Panels meant to be compared share one colour scale clipped at a percentile of their values
//!   ([`percentile_range`], [`SCALE_PERCENTILE`]); the colour bar marks each panel's extreme values beyond it.
//!
//! Text uses DejaVu Sans, embedded in the binary (`assets/DejaVuSans.ttf`, license in
//! `assets/LICENSE-DejaVu.txt`) and registered with plotters as `"sans-serif"`, so figures look the same on
//! every machine. Files are written atomically: a temporary PNG next to the target is renamed over it.

mod colormap;
mod field;
mod image;
mod layout;
mod legend;
mod lines;
mod pixel_map;
mod raster;
mod scale;

use std::path::Path;
use std::sync::OnceLock;

use plotters::backend::{BitMapBackend, DrawingBackend};
use plotters::style::FontStyle;

use crate::{AppError, AppResult};

pub use colormap::{Colormap, NAN_COLOUR};
pub use field::{
    colour_range, field_rgb, panel_rect, panels_rgb, render_field, render_panels, BACKGROUND,
    FIELD_IMAGE_SIZE, PANEL_SIZE,
};
pub use image::{BodyOutline, FieldImage};
pub use layout::colour_bar_rect;
pub use legend::scale_bar_length;
pub use lines::{lines_rgb, plot_lines, LinePlot, Series, LINE_PLOT_SIZE};
pub use pixel_map::{PixelMap, PixelRect};
pub use scale::{percentile_range, SCALE_PERCENTILE};

/// The embedded text font (DejaVu Sans 2.37).
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Font family name under which the embedded font is registered.
const FONT_FAMILY: &str = "sans-serif";

/// Registers the embedded font once per process; every drawing function calls this first.
fn ensure_font(path: &Path) -> AppResult<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(figure_error(path, "the embedded font could not be loaded"))
    }
}

/// An error while drawing or encoding the figure at `path`.
fn figure_error(path: &Path, what: impl std::fmt::Display) -> AppError {
    AppError::io(
        path,
        std::io::Error::other(format!("cannot draw the figure: {what}")),
    )
}

/// An image in memory: `width * height` RGB pixels, row after row from the top, 3 bytes per pixel.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RgbImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The pixels, `3 * width * height` bytes.
    pub pixels: Vec<u8>,
}

impl RgbImage {
    /// The colour of pixel `(x, y)` (column, row from the top); `None` outside the image.
    pub fn pixel(&self, x: i64, y: i64) -> Option<[u8; 3]> {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return None;
        }
        let at = 3 * (y as usize * self.width as usize + x as usize);
        self.pixels.get(at..at + 3).map(|p| [p[0], p[1], p[2]])
    }
}

/// Encodes `image` as PNG at `path`, atomically: the image goes to `<stem>.tmp.png` next to `path` first
/// (the encoder picks the format from the extension), then is renamed over `path`.
fn save_png(path: &Path, image: &RgbImage) -> AppResult<()> {
    let size = (image.width, image.height);
    if image.pixels.len() != 3 * image.width as usize * image.height as usize {
        return Err(figure_error(
            path,
            "pixel buffer size does not match the image size",
        ));
    }
    let tmp = path.with_extension("tmp.png");
    let result = (|| {
        let mut backend = BitMapBackend::new(&tmp, size);
        backend
            .blit_bitmap((0, 0), size, &image.pixels)
            .map_err(|e| figure_error(path, e))?;
        backend.present().map_err(|e| figure_error(path, e))?;
        drop(backend);
        std::fs::rename(&tmp, path).map_err(|e| AppError::io(path, e))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// A "nice" step (1, 2 or 5 times a power of ten) close to `span / target` intervals.
fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span.abs() / target.max(1) as f64;
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let power = 10f64.powf(raw.log10().floor());
    let mantissa = raw / power;
    let nice = if mantissa < 1.5 {
        1.0
    } else if mantissa < 3.5 {
        2.0
    } else if mantissa < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * power
}

/// Multiples of a nice step inside `[lo, hi]` (about `target` intervals), and the step.
fn nice_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, f64) {
    let step = nice_step(hi - lo, target);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let ticks = (first..=last.max(first - 1))
        .map(|k| k as f64 * step)
        .filter(|v| *v >= lo - step * 1e-9);
    (
        ticks
            .map(|v| if v.abs() < step * 1e-9 { 0.0 } else { v })
            .collect(),
        step,
    )
}

/// Formats `v` as a tick label for ticks `step` apart: plain decimals with as many digits as the step needs,
/// scientific notation for very large or very small magnitudes.
fn format_tick(v: f64, step: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    let magnitude = v.abs().max(step.abs());
    if !(1e-3..1e6).contains(&magnitude) {
        let digits =
            ((magnitude.log10().floor() - step.abs().log10().floor()).max(0.0) as usize).min(6);
        return format!("{v:.digits$e}");
    }
    let decimals = (-step.abs().log10().floor()).clamp(0.0, 9.0) as usize;
    format!("{v:.decimals$}")
}
