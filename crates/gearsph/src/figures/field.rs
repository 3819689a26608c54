//! Particle field images: a field drawn seamlessly over its bodies ([`super::raster`]), with colour bar, scale
//! bar, title and time.
//!
//! The image is built in two steps so that its content can be tested without decoding a PNG:
//! [`field_rgb`] / [`panels_rgb`] build the RGB buffer (the field and the colour bar written straight into the
//! pixels, text and lines drawn by plotters on the same buffer), then [`render_field`] / [`render_panels`]
//! encode it. [`PixelMap`] is the world-to-pixel map that places the particles.

use std::path::Path;

use plotters::backend::BitMapBackend;
use plotters::drawing::IntoDrawingArea;
use rayon::prelude::*;

use super::colormap::Colormap;
use super::image::FieldImage;
use super::layout::Layout;
use super::legend::Legend;
use super::pixel_map::{PixelMap, PixelRect};
use super::raster::{field_pixels, gradient};
use super::{ensure_font, figure_error, save_png, RgbImage};
use crate::{AppError, AppResult};

/// Size in pixels of a figure written by [`render_field`].
pub const FIELD_IMAGE_SIZE: (u32, u32) = (1200, 900);
/// Size in pixels of one panel of [`render_panels`].
pub const PANEL_SIZE: (u32, u32) = (800, 600);

/// Background colour of field images.
pub const BACKGROUND: [u8; 3] = [255, 255, 255];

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

/// Everything needed to draw one panel after validation.
struct Prepared<'i, 'a> {
    image: &'i FieldImage<'a>,
    layout: Layout,
    map: PixelMap,
    range: (f64, f64),
}

/// The world box that a panel shows: every particle's own cell and every outline.
fn extent(image: &FieldImage<'_>) -> ([f64; 2], [f64; 2]) {
    let (mut min, mut max) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut take = |p: [f64; 2], half: f64| {
        for k in 0..2 {
            min[k] = min[k].min(p[k] - half);
            max[k] = max[k].max(p[k] + half);
        }
    };
    for (i, p) in image.positions.iter().enumerate() {
        if p[0].is_finite() && p[1].is_finite() {
            take(*p, 0.5 * image.spacing_of(i));
        }
    }
    for p in image.outlines.iter().flat_map(|o| o.rings.iter().flatten()) {
        take(*p, 0.0);
    }
    (min, max)
}

fn prepare<'i, 'a>(image: &'i FieldImage<'a>, panel: PixelRect) -> AppResult<Prepared<'i, 'a>> {
    image.validate()?;
    let range = colour_range(image.values, image.colormap, image.range)?;
    let (min, max) = extent(image);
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

/// Writes the colours `pixels` of the rectangle `rect` (row after row; `None` leaves a pixel as it is) into a
/// buffer `width` pixels wide.
fn blit(buf: &mut [u8], width: u32, rect: PixelRect, pixels: &[Option<[u8; 3]>]) {
    for (k, c) in pixels.iter().enumerate() {
        let Some(c) = c else { continue };
        let x = rect.x as usize + k % rect.width as usize;
        let y = rect.y as usize + k / rect.width as usize;
        let at = 3 * (y * width as usize + x);
        buf[at..at + 3].copy_from_slice(c);
    }
}

/// The field's pixels and the colour bar's gradient of one panel.
fn raster(p: &Prepared<'_, '_>) -> Vec<(PixelRect, Vec<Option<[u8; 3]>>)> {
    let field = field_pixels(p.image, &p.map, p.layout.plot, p.range);
    let bar = p.layout.bar;
    let row: Vec<Option<[u8; 3]>> = gradient(p.image.colormap, bar.width)
        .into_iter()
        .map(Some)
        .collect();
    let gradient = row.repeat(bar.height as usize);
    vec![(p.layout.plot, field), (bar, gradient)]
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
    let rects = (0..panels.len()).map(|k| panel_rect(k, columns));
    compose(panels, rects.collect(), size)
}

/// The pixels of panel `k` of a grid of `columns` columns of [`PANEL_SIZE`] panels, row after row.
pub fn panel_rect(k: usize, columns: usize) -> PixelRect {
    let (pw, ph) = PANEL_SIZE;
    let columns = columns.max(1);
    PixelRect {
        x: (pw * (k % columns) as u32) as i32,
        y: (ph * (k / columns) as u32) as i32,
        width: pw,
        height: ph,
    }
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

/// Draws `images` into the panels `rects` of an image of `size`; the panels' pixels in parallel.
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
    let tiles: Vec<_> = prepared.par_iter().map(raster).collect();
    let mut buf = BACKGROUND.repeat(size.0 as usize * size.1 as usize);
    for (rect, pixels) in tiles.iter().flatten() {
        blit(&mut buf, size.0, *rect, pixels);
    }
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        for p in &prepared {
            let legend = Legend {
                image: p.image,
                layout: &p.layout,
                map: &p.map,
                range: p.range,
            };
            legend
                .draw(&root)
                .map_err(|e| figure_error(Path::new(&p.image.title), e))?;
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
/// Errors: [`AppError::BadInput`] for no particles, positions and values (or spacings, or bodies) of different
/// lengths, a spacing or value scale that is not positive, an outline vertex that is not finite, or a bad colour
/// range; [`AppError::Io`] when the file cannot be written.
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
