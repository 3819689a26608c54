//! A particle field onto the pixels of a panel's plot area, without gaps or seams:
//! 1. which body each pixel shows: inside a body's exact outline (even-odd rule at the pixel centre), or, for a
//!    body without one, inside one of its particles' own cells (a square of the particle's own spacing);
//! 2. the value there: the SPH interpolation of that body's particles with the cubic B-spline kernel (eq. 2),
//!    each particle at its own spacing as smoothing length (at least a pixel, so that the smallest particles
//!    still reach every pixel near them) and weighted by its area, normalised by the summed weights (Shepard),
//!    so that a constant field is drawn constant up to the outline;
//! 3. the pixels of a body that no particle reaches (corners of an outline beyond the kernels' support) take
//!    the mean of their neighbours, pass by pass; a particle without a value (NaN) is drawn grey over its own
//!    cell.

use sph::kernel::{CubicSpline, Kernel};

use super::colormap::{Colormap, NAN_COLOUR};
use super::image::{BodyOutline, FieldImage};
use super::pixel_map::{PixelMap, PixelRect};

/// The body of a pixel that shows none (the background).
const NONE: u16 = u16::MAX;

/// The pixels of one plot area: a body (or [`NONE`]) and an interpolated value per pixel.
struct Grid {
    rect: PixelRect,
    body: Vec<u16>,
    weight: Vec<f64>,
    weighted: Vec<f64>,
    nan: Vec<bool>,
}

impl Grid {
    fn new(rect: PixelRect) -> Self {
        let n = rect.width as usize * rect.height as usize;
        Grid {
            rect,
            body: vec![NONE; n],
            weight: vec![0.0; n],
            weighted: vec![0.0; n],
            nan: vec![false; n],
        }
    }

    /// The index of pixel `(x, y)`, `None` outside the plot area.
    fn index(&self, x: i64, y: i64) -> Option<usize> {
        self.rect.contains((x, y)).then(|| {
            (y - self.rect.y as i64) as usize * self.rect.width as usize
                + (x - self.rect.x as i64) as usize
        })
    }

    /// The pixel indices of the square of side `side_px` centred at `c` (pixel coordinates), clipped.
    fn cell(&self, c: [f64; 2], side_px: f64) -> Vec<usize> {
        let (x0, x1) = PixelMap::span(c[0], side_px);
        let (y0, y1) = PixelMap::span(c[1], side_px);
        (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter_map(|(x, y)| self.index(x, y))
            .collect()
    }

    /// Marks the pixels whose centres lie inside `outline` (even-odd rule) as its body.
    fn fill_outline(&mut self, outline: &BodyOutline, map: &PixelMap) {
        let (top, rows) = (self.rect.y as i64, self.rect.height as usize);
        let mut crossings: Vec<Vec<f64>> = vec![Vec::new(); rows];
        for ring in &outline.rings {
            let px: Vec<[f64; 2]> = ring.iter().map(|p| map.to_pixel(*p)).collect();
            for (k, a) in px.iter().enumerate() {
                let b = px[(k + 1) % px.len()];
                let (lo, hi) = (a[1].min(b[1]), a[1].max(b[1]));
                // Rows whose centre y + 1/2 lies in [lo, hi): each crossing counted once.
                let first = ((lo - 0.5).ceil() as i64).max(top);
                let end = ((hi - 0.5).ceil() as i64).min(top + rows as i64);
                for y in first..end {
                    let yc = y as f64 + 0.5;
                    let x = a[0] + (yc - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                    crossings[(y - top) as usize].push(x);
                }
            }
        }
        for (row, xs) in crossings.iter_mut().enumerate() {
            xs.sort_by(f64::total_cmp);
            let y = top + row as i64;
            for pair in xs.chunks_exact(2) {
                // Columns whose centre x + 1/2 lies in [x0, x1).
                let first = (pair[0] - 0.5).ceil() as i64;
                let end = (pair[1] - 0.5).ceil() as i64;
                for x in first..end {
                    if let Some(i) = self.index(x, y) {
                        self.body[i] = outline.body;
                    }
                }
            }
        }
    }

    /// Adds particle `(c, value)` of `body`, own spacing `s_px` and smoothing length `h_px` (pixels), to the
    /// pixels of its body within the kernel's support.
    fn splat(&mut self, c: [f64; 2], value: f64, body: u16, s_px: f64, h_px: f64) {
        let radius = CubicSpline::SUPPORT * h_px;
        let area = s_px * s_px;
        let (y0, y1) = (
            (c[1] - radius).floor() as i64,
            (c[1] + radius).ceil() as i64,
        );
        let (x0, x1) = (
            (c[0] - radius).floor() as i64,
            (c[0] + radius).ceil() as i64,
        );
        for y in y0.max(self.rect.y as i64)..y1.min(self.rect.bottom() as i64) {
            let dy = y as f64 + 0.5 - c[1];
            for x in x0.max(self.rect.x as i64)..x1.min(self.rect.right() as i64) {
                let dx = x as f64 + 0.5 - c[0];
                let r = (dx * dx + dy * dy).sqrt();
                let Some(i) = self.index(x, y) else { continue };
                if r >= radius || self.body[i] != body {
                    continue;
                }
                let w = area * CubicSpline::w::<2>(r, h_px);
                self.weight[i] += w;
                self.weighted[i] += w * value;
            }
        }
    }

    /// The interpolated value of every pixel: NaN where it shows no body, grey-marked or unreached.
    fn values(&self) -> Vec<f64> {
        (0..self.body.len())
            .map(|i| {
                if self.body[i] == NONE || self.nan[i] || self.weight[i] <= 0.0 {
                    f64::NAN
                } else {
                    self.weighted[i] / self.weight[i]
                }
            })
            .collect()
    }

    /// Gives each pixel of a body that no particle reached the mean of its valued neighbours of the same body,
    /// pass by pass, until none is left or a pass fills none.
    fn fill_gaps(&self, values: &mut [f64]) {
        let w = self.rect.width as i64;
        let mut todo: Vec<usize> = (0..values.len())
            .filter(|&i| self.body[i] != NONE && !self.nan[i] && self.weight[i] <= 0.0)
            .collect();
        while !todo.is_empty() {
            let mut filled = Vec::new();
            for &i in &todo {
                let (x, y) = (i as i64 % w, i as i64 / w);
                let (mut sum, mut count) = (0.0, 0);
                for (dx, dy) in NEIGHBOURS {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx < 0 || ny < 0 || nx >= w || ny >= self.rect.height as i64 {
                        continue;
                    }
                    let j = (ny * w + nx) as usize;
                    if self.body[j] == self.body[i] && values[j].is_finite() {
                        sum += values[j];
                        count += 1;
                    }
                }
                if count > 0 {
                    filled.push((i, sum / count as f64));
                }
            }
            if filled.is_empty() {
                break;
            }
            for &(i, v) in &filled {
                values[i] = v;
            }
            todo.retain(|i| !values[*i].is_finite());
        }
    }
}

/// The eight neighbours of a pixel.
const NEIGHBOURS: [(i64, i64); 8] = [
    (-1, -1),
    (0, -1),
    (1, -1),
    (-1, 0),
    (1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
];

/// The colour of every pixel of `rect` (row after row), `None` where no body is shown; `range` maps values to
/// colours.
pub(crate) fn field_pixels(
    image: &FieldImage<'_>,
    map: &PixelMap,
    rect: PixelRect,
    range: (f64, f64),
) -> Vec<Option<[u8; 3]>> {
    let mut grid = Grid::new(rect);
    let ppm = map.pixels_per_metre();
    let outlined = |b: u16| image.outlines.iter().any(|o| o.body == b);
    let particles = || {
        image
            .positions
            .iter()
            .enumerate()
            .filter(|(_, p)| p[0].is_finite() && p[1].is_finite())
            .map(|(i, p)| {
                (
                    i,
                    map.to_pixel(*p),
                    image.body_of(i),
                    image.spacing_of(i) * ppm,
                )
            })
    };
    for (_, c, body, s_px) in particles().filter(|q| !outlined(q.2)) {
        for i in grid.cell(c, s_px.max(1.0)) {
            if grid.body[i] == NONE {
                grid.body[i] = body;
            }
        }
    }
    for outline in image.outlines {
        grid.fill_outline(outline, map);
    }
    for (i, c, body, s_px) in particles() {
        let v = image.values[i];
        if v.is_finite() {
            grid.splat(c, v, body, s_px, s_px.max(1.0));
        }
    }
    for (i, c, body, s_px) in particles() {
        if image.values[i].is_nan() {
            for k in grid.cell(c, s_px.max(1.0)) {
                grid.nan[k] |= grid.body[k] == body;
            }
        }
    }
    let mut values = grid.values();
    grid.fill_gaps(&mut values);
    let (lo, hi) = range;
    let colour = |v: f64| match v.is_finite() {
        true => image.colormap.rgb((v - lo) / (hi - lo)),
        false => NAN_COLOUR,
    };
    values
        .iter()
        .zip(&grid.body)
        .map(|(&v, &b)| (b != NONE).then(|| colour(v)))
        .collect()
}

/// The colour-map position of values for a colour bar: a gradient of `width` columns.
pub(crate) fn gradient(colormap: Colormap, width: u32) -> Vec<[u8; 3]> {
    (0..width)
        .map(|i| colormap.rgb((i as f64 + 0.5) / width as f64))
        .collect()
}
