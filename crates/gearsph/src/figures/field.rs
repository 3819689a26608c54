//! Particle field images: particles as squares coloured by a value, with colour bar, scale bar, title and time.
//!
//! The image is built in two steps so that its content can be tested without decoding a PNG:
//! [`field_rgb`] / [`panels_rgb`] build the RGB buffer (particles and colour bar written straight into the
//! pixels, text and lines drawn by plotters on the same buffer), then [`render_field`] / [`render_panels`]
//! encode it. [`PixelMap`] is the world-to-pixel map that places the particles.

use std::path::Path;

use plotters::backend::{BitMapBackend, DrawingBackend};
use plotters::coord::Shift;
use plotters::drawing::{DrawingArea, DrawingAreaErrorKind, IntoDrawingArea};
use plotters::element::{PathElement, Rectangle};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, IntoFont, ShapeStyle, TextStyle, BLACK};

use super::colormap::Colormap;
use super::{ensure_font, figure_error, format_tick, nice_ticks, save_png, RgbImage, FONT_FAMILY};
use crate::{AppError, AppResult};

/// Size in pixels of a figure written by [`render_field`].
pub const FIELD_IMAGE_SIZE: (u32, u32) = (1200, 900);
/// Size in pixels of one panel of [`render_panels`].
pub const PANEL_SIZE: (u32, u32) = (800, 600);

/// Background colour of field images.
const BACKGROUND: [u8; 3] = [255, 255, 255];

/// One field to draw: 2D particle positions and one value per particle.
#[derive(Debug, Clone)]
pub struct FieldImage<'a> {
    /// Particle centres, m.
    pub positions: &'a [[f64; 2]],
    /// One value per particle, in any unit (e.g. Pa); NaN is drawn grey.
    pub values: &'a [f64],
    /// Particle spacing, m: each particle is a filled square of this side (at least one pixel).
    pub spacing: f64,
    /// Title, top left.
    pub title: String,
    /// Label of the colour bar, in the unit of the tick labels, e.g. `"von Mises stress [MPa]"`.
    pub field_label: String,
    /// Time stamp, top right, e.g. `"t = 10.0 us"`.
    pub time_label: String,
    /// Colour range `(low, high)` in the unit of `values`; `None`: from the finite values (for
    /// [`Colormap::Diverging`] symmetric about zero). Give several panels the same range to compare them.
    pub range: Option<(f64, f64)>,
    /// The colour map.
    pub colormap: Colormap,
    /// Factor from the unit of `values` to the unit of the colour bar labels, e.g. `1e-6` for Pa to MPa.
    pub value_scale: f64,
}

/// A rectangle of pixels: top-left corner and size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelRect {
    /// Left column.
    pub x: i32,
    /// Top row.
    pub y: i32,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl PixelRect {
    fn right(&self) -> i32 {
        self.x + self.width as i32
    }

    fn bottom(&self) -> i32 {
        self.y + self.height as i32
    }
}

/// Map from world coordinates (m, y up) to continuous pixel coordinates (x right, y down) with the same scale on
/// both axes. Pixel `(i, j)` covers `[i, i + 1) x [j, j + 1)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelMap {
    pixels_per_metre: f64,
    world_centre: [f64; 2],
    pixel_centre: [f64; 2],
}

impl PixelMap {
    /// The largest map that shows the world box `[min, max]` inside `area`, leaving `margin_px` pixels on every
    /// side, centred. `None` when the box is empty, not finite, or the area is smaller than the margins.
    pub fn fit(min: [f64; 2], max: [f64; 2], area: PixelRect, margin_px: f64) -> Option<Self> {
        let extent = [max[0] - min[0], max[1] - min[1]];
        let room = [
            area.width as f64 - 2.0 * margin_px,
            area.height as f64 - 2.0 * margin_px,
        ];
        if !(extent.iter().all(|e| e.is_finite() && *e >= 0.0) && room.iter().all(|r| *r > 0.0)) {
            return None;
        }
        let scale = [room[0] / extent[0], room[1] / extent[1]];
        let pixels_per_metre = scale[0].min(scale[1]);
        if !(pixels_per_metre.is_finite() && pixels_per_metre > 0.0) {
            return None;
        }
        Some(PixelMap {
            pixels_per_metre,
            world_centre: [0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1])],
            pixel_centre: [
                area.x as f64 + 0.5 * area.width as f64,
                area.y as f64 + 0.5 * area.height as f64,
            ],
        })
    }

    /// Continuous pixel coordinates of the world point `p`.
    pub fn to_pixel(&self, p: [f64; 2]) -> [f64; 2] {
        [
            self.pixel_centre[0] + (p[0] - self.world_centre[0]) * self.pixels_per_metre,
            self.pixel_centre[1] - (p[1] - self.world_centre[1]) * self.pixels_per_metre,
        ]
    }

    /// The pixel `(column, row)` that contains the world point `p`.
    pub fn pixel_of(&self, p: [f64; 2]) -> (i64, i64) {
        let q = self.to_pixel(p);
        (q[0].floor() as i64, q[1].floor() as i64)
    }

    /// Scale: pixels per metre, the same in x and y.
    pub fn pixels_per_metre(&self) -> f64 {
        self.pixels_per_metre
    }

    /// Pixel range `[first, end)` along one axis covered by a square of side `side_px` centred at `c`.
    /// Neighbouring squares of a regular lattice tile without gaps or overlaps; the pixel containing `c` is
    /// always covered.
    fn span(c: f64, side_px: f64) -> (i64, i64) {
        let first = (c - 0.5 * side_px).round() as i64;
        let end = ((c + 0.5 * side_px).round() as i64).max(first + 1);
        (first, end)
    }
}

/// The colour range of a field image: `range` when given (checked: finite, low < high), otherwise from the
/// finite values; symmetric about zero for [`Colormap::Diverging`]. A constant field gets a range around its
/// value; a field without finite values gets `(0, 1)` (`(-1, 1)` diverging).
pub fn colour_range(
    values: &[f64],
    colormap: Colormap,
    range: Option<(f64, f64)>,
) -> AppResult<(f64, f64)> {
    if let Some((lo, hi)) = range {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(AppError::bad_input(format!(
                "figure colour range ({lo}, {hi}): expected two finite numbers, low < high"
            )));
        }
        return Ok((lo, hi));
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in values.iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    let any = lo <= hi;
    Ok(match colormap {
        Colormap::Diverging => {
            let m = if any { lo.abs().max(hi.abs()) } else { 0.0 };
            let m = if m > 0.0 { m } else { 1.0 };
            (-m, m)
        }
        Colormap::Viridis | Colormap::Turbo => {
            if !any {
                (0.0, 1.0)
            } else if lo < hi {
                (lo, hi)
            } else {
                let d = if lo == 0.0 { 1.0 } else { 0.01 * lo.abs() };
                (lo - d, hi + d)
            }
        }
    })
}

/// The scale bar length, m: the largest 1, 2 or 5 times a power of ten that is at most `max_length_m`.
pub fn scale_bar_length(max_length_m: f64) -> f64 {
    if !(max_length_m.is_finite() && max_length_m > 0.0) {
        return 0.0;
    }
    let power = 10f64.powf(max_length_m.log10().floor());
    let mantissa = max_length_m / power;
    let nice = if mantissa >= 5.0 {
        5.0
    } else if mantissa >= 2.0 {
        2.0
    } else {
        1.0
    };
    nice * power
}

/// A length as a label with a round number: mm between 0.1 mm and 1 m, otherwise m or um.
fn format_length(metres: f64) -> String {
    let (value, unit) = if metres >= 1.0 {
        (metres, "m")
    } else if metres >= 1e-4 {
        (metres * 1e3, "mm")
    } else {
        (metres * 1e6, "\u{b5}m")
    };
    let decimals = (-value.log10().floor()).clamp(0.0, 6.0) as usize;
    format!("{value:.decimals$} {unit}")
}

/// Checks one image's inputs; the message names what is wrong and the panel title.
fn validate(image: &FieldImage<'_>) -> AppResult<()> {
    let name = &image.title;
    if image.positions.is_empty() {
        return Err(AppError::bad_input(format!(
            "figure `{name}`: no particles to draw"
        )));
    }
    if image.positions.len() != image.values.len() {
        return Err(AppError::bad_input(format!(
            "figure `{name}`: {} positions but {} values",
            image.positions.len(),
            image.values.len()
        )));
    }
    if !(image.spacing.is_finite() && image.spacing > 0.0) {
        return Err(AppError::bad_input(format!(
            "figure `{name}`: particle spacing {} m must be a positive number",
            image.spacing
        )));
    }
    if !(image.value_scale.is_finite() && image.value_scale > 0.0) {
        return Err(AppError::bad_input(format!(
            "figure `{name}`: value scale {} must be a positive number",
            image.value_scale
        )));
    }
    if !image
        .positions
        .iter()
        .any(|p| p[0].is_finite() && p[1].is_finite())
    {
        return Err(AppError::bad_input(format!(
            "figure `{name}`: no particle has a finite position"
        )));
    }
    Ok(())
}

/// Where the parts of one panel go, in pixels.
struct Layout {
    panel: PixelRect,
    plot: PixelRect,
    bar: PixelRect,
    scale_zone: PixelRect,
    title_px: f64,
    label_px: f64,
    pad: i32,
}

impl Layout {
    fn new(panel: PixelRect) -> Self {
        let h = panel.height as f64;
        let w = panel.width as f64;
        let title_px = (h * 0.04).clamp(12.0, 40.0);
        let label_px = 0.75 * title_px;
        let pad = (0.5 * title_px).round() as i32;
        let top = (1.4 * title_px).round() as i32 + pad;
        let bar_h = label_px.round() as i32;
        let bottom = pad + bar_h + (0.35 * label_px + 2.8 * label_px).round() as i32 + pad;
        let plot = PixelRect {
            x: panel.x + pad,
            y: panel.y + top,
            width: (panel.width as i32 - 2 * pad).max(1) as u32,
            height: (panel.height as i32 - top - bottom).max(1) as u32,
        };
        let bar_y = plot.bottom() + pad;
        let bar_x0 = panel.x + (0.32 * w).round() as i32;
        let bar_x1 = panel.x + (0.94 * w).round() as i32;
        let bar = PixelRect {
            x: bar_x0,
            y: bar_y,
            width: (bar_x1 - bar_x0).max(1) as u32,
            height: bar_h as u32,
        };
        let zone_x0 = panel.x + 2 * pad;
        let zone_x1 = panel.x + (0.25 * w).round() as i32;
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
    fn plot_margin(&self) -> f64 {
        0.02 * self.plot.width.min(self.plot.height) as f64 + 2.0
    }
}

/// Everything needed to draw one panel after validation.
struct Prepared<'i, 'a> {
    image: &'i FieldImage<'a>,
    layout: Layout,
    map: PixelMap,
    range: (f64, f64),
}

fn prepare<'i, 'a>(image: &'i FieldImage<'a>, panel: PixelRect) -> AppResult<Prepared<'i, 'a>> {
    validate(image)?;
    let range = colour_range(image.values, image.colormap, image.range)?;
    let (mut min, mut max) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in image
        .positions
        .iter()
        .filter(|p| p[0].is_finite() && p[1].is_finite())
    {
        for k in 0..2 {
            min[k] = min[k].min(p[k] - 0.5 * image.spacing);
            max[k] = max[k].max(p[k] + 0.5 * image.spacing);
        }
    }
    let layout = Layout::new(panel);
    let map = PixelMap::fit(min, max, layout.plot, layout.plot_margin()).ok_or_else(|| {
        AppError::bad_input(format!(
            "figure `{}`: particles span [{:e}, {:e}] x [{:e}, {:e}] m, which cannot be drawn",
            image.title, min[0], max[0], min[1], max[1]
        ))
    })?;
    Ok(Prepared {
        image,
        layout,
        map,
        range,
    })
}

/// An RGB buffer of `size` filled with the background colour.
fn blank(size: (u32, u32)) -> Vec<u8> {
    BACKGROUND.repeat(size.0 as usize * size.1 as usize)
}

/// Fills the pixels `[x0, x1) x [y0, y1)`, clipped to `clip`, of a buffer `width` pixels wide.
fn fill(
    buf: &mut [u8],
    width: u32,
    clip: PixelRect,
    (x0, x1): (i64, i64),
    (y0, y1): (i64, i64),
    c: [u8; 3],
) {
    let x0 = x0.max(clip.x as i64) as usize;
    let x1 = x1.min(clip.right() as i64).max(0) as usize;
    let y0 = y0.max(clip.y as i64) as usize;
    let y1 = y1.min(clip.bottom() as i64).max(0) as usize;
    for y in y0..y1 {
        let row = (y * width as usize) * 3;
        for px in buf[row + x0 * 3..row + x1.max(x0) * 3].chunks_exact_mut(3) {
            px.copy_from_slice(&c);
        }
    }
}

/// Draws the particles and the colour bar gradient of one panel straight into the buffer.
fn rasterize(buf: &mut [u8], width: u32, p: &Prepared<'_, '_>) {
    let (lo, hi) = p.range;
    let inv = 1.0 / (hi - lo);
    let side = (p.image.spacing * p.map.pixels_per_metre()).max(1.0);
    for (pos, &v) in p.image.positions.iter().zip(p.image.values) {
        if !(pos[0].is_finite() && pos[1].is_finite()) {
            continue;
        }
        let c = p.map.to_pixel(*pos);
        let colour = p.image.colormap.rgb((v - lo) * inv);
        fill(
            buf,
            width,
            p.layout.plot,
            PixelMap::span(c[0], side),
            PixelMap::span(c[1], side),
            colour,
        );
    }
    let bar = p.layout.bar;
    for i in 0..bar.width {
        let t = (i as f64 + 0.5) / bar.width as f64;
        let x = (bar.x + i as i32) as i64;
        fill(
            buf,
            width,
            bar,
            (x, x + 1),
            (bar.y as i64, bar.bottom() as i64),
            p.image.colormap.rgb(t),
        );
    }
}

/// A text style of the embedded font at `size` px, anchored at `(h, v)`.
fn text_style(size: f64, h: HPos, v: VPos) -> TextStyle<'static> {
    (FONT_FAMILY, size)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(h, v))
}

/// Result of drawing on the bitmap backend.
type DrawResult =
    Result<(), DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>>;

/// Draws the text and lines of one panel.
fn decorate(root: &DrawingArea<BitMapBackend<'_>, Shift>, p: &Prepared<'_, '_>) -> DrawResult {
    let l = &p.layout;
    let img = p.image;
    root.draw_text(
        &img.title,
        &text_style(l.title_px, HPos::Left, VPos::Top),
        (l.plot.x, l.panel.y + l.pad),
    )?;
    root.draw_text(
        &img.time_label,
        &text_style(0.9 * l.title_px, HPos::Right, VPos::Top),
        (l.panel.right() - l.pad, l.panel.y + l.pad),
    )?;

    let bar = l.bar;
    root.draw(&Rectangle::new(
        [(bar.x - 1, bar.y - 1), (bar.right(), bar.bottom())],
        BLACK.stroke_width(1),
    ))?;
    let (lo, hi) = p.range;
    let scale = img.value_scale;
    let (ticks, step) = nice_ticks(lo * scale, hi * scale, 6);
    let tick_len = (0.35 * l.label_px).round() as i32;
    let label_style = text_style(l.label_px, HPos::Center, VPos::Top);
    for v in ticks {
        let x = bar.x + ((v / scale - lo) / (hi - lo) * bar.width as f64).round() as i32;
        let x = x.clamp(bar.x, bar.right() - 1);
        root.draw(&PathElement::new(
            vec![(x, bar.bottom()), (x, bar.bottom() + tick_len)],
            BLACK,
        ))?;
        root.draw_text(
            &format_tick(v, step),
            &label_style,
            (x, bar.bottom() + tick_len + 2),
        )?;
    }
    let label_y = bar.bottom() + tick_len + (1.4 * l.label_px).round() as i32;
    root.draw_text(
        &img.field_label,
        &label_style,
        (bar.x + bar.width as i32 / 2, label_y),
    )?;

    let zone = l.scale_zone;
    let length = scale_bar_length(0.85 * zone.width as f64 / p.map.pixels_per_metre());
    if length > 0.0 {
        let bar_px = (length * p.map.pixels_per_metre()).round().max(1.0) as i32;
        let y = zone.y + (0.5 * l.label_px).round() as i32;
        let (x0, x1) = (zone.x, zone.x + bar_px);
        let thick = ShapeStyle::from(&BLACK).filled();
        let half = (0.12 * l.label_px).round().max(1.0) as i32;
        root.draw(&Rectangle::new([(x0, y - half), (x1, y + half)], thick))?;
        for x in [x0, x1] {
            root.draw(&PathElement::new(
                vec![(x, y - 3 * half), (x, y + 3 * half)],
                BLACK.stroke_width(2),
            ))?;
        }
        let style = text_style(l.label_px, HPos::Center, VPos::Top);
        root.draw_text(
            &format_length(length),
            &style,
            ((x0 + x1) / 2, y + 3 * half + 3),
        )?;
    }
    Ok(())
}

/// Builds the complete image of several panels on a grid of `columns` columns (rows as needed), each
/// [`PANEL_SIZE`]; returns it with each panel's [`PixelMap`].
pub fn panels_rgb(
    panels: &[FieldImage<'_>],
    columns: usize,
) -> AppResult<(RgbImage, Vec<PixelMap>)> {
    if panels.is_empty() {
        return Err(AppError::bad_input("figure: no panels to draw"));
    }
    if columns == 0 {
        return Err(AppError::bad_input(
            "figure: the number of panel columns must be at least 1",
        ));
    }
    let columns = columns.min(panels.len());
    let rows = panels.len().div_ceil(columns);
    let (pw, ph) = PANEL_SIZE;
    let size = (pw * columns as u32, ph * rows as u32);
    let rects = (0..panels.len()).map(|k| PixelRect {
        x: (pw * (k % columns) as u32) as i32,
        y: (ph * (k / columns) as u32) as i32,
        width: pw,
        height: ph,
    });
    compose(panels, rects.collect(), size)
}

/// Builds the complete image of one field at `size` pixels (at least 100 x 100); returns it with the
/// [`PixelMap`] that placed the particles.
pub fn field_rgb(image: &FieldImage<'_>, size: (u32, u32)) -> AppResult<(RgbImage, PixelMap)> {
    if size.0 < 100 || size.1 < 100 {
        return Err(AppError::bad_input(format!(
            "figure `{}`: image size {}x{} px is too small (at least 100x100)",
            image.title, size.0, size.1
        )));
    }
    let rect = PixelRect {
        x: 0,
        y: 0,
        width: size.0,
        height: size.1,
    };
    let (rgb, maps) = compose(std::slice::from_ref(image), vec![rect], size)?;
    Ok((rgb, maps[0]))
}

/// Draws `images` into the panels `rects` of an image of `size`.
fn compose(
    images: &[FieldImage<'_>],
    rects: Vec<PixelRect>,
    size: (u32, u32),
) -> AppResult<(RgbImage, Vec<PixelMap>)> {
    ensure_font(Path::new("figure"))?;
    let prepared = images
        .iter()
        .zip(rects)
        .map(|(img, r)| prepare(img, r))
        .collect::<AppResult<Vec<_>>>()?;
    let mut buf = blank(size);
    for p in &prepared {
        rasterize(&mut buf, size.0, p);
    }
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        for p in &prepared {
            decorate(&root, p).map_err(|e| figure_error(Path::new(&p.image.title), e))?;
        }
        root.present()
            .map_err(|e| figure_error(Path::new("figure"), e))?;
    }
    let maps = prepared.iter().map(|p| p.map).collect();
    Ok((
        RgbImage {
            width: size.0,
            height: size.1,
            pixels: buf,
        },
        maps,
    ))
}

/// Writes one field image, [`FIELD_IMAGE_SIZE`], as PNG at `path`.
///
/// Errors: [`AppError::BadInput`] for no particles, positions and values of different lengths, a spacing or
/// value scale that is not positive, or a bad colour range; [`AppError::Io`] when the file cannot be written.
pub fn render_field(path: &Path, image: &FieldImage<'_>) -> AppResult<()> {
    let (rgb, _) = field_rgb(image, FIELD_IMAGE_SIZE)?;
    save_png(path, &rgb)
}

/// Writes several field images as one PNG at `path`: a grid with `columns` columns (rows as needed), each
/// panel [`PANEL_SIZE`] with its own colour bar (give the panels equal `range`s to share one scale).
///
/// Errors: as [`render_field`] for each panel, and [`AppError::BadInput`] for no panels or zero columns.
pub fn render_panels(path: &Path, panels: &[FieldImage<'_>], columns: usize) -> AppResult<()> {
    let (rgb, _) = panels_rgb(panels, columns)?;
    save_png(path, &rgb)
}
