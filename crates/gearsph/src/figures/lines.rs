//! Line plots: several curves against a common x axis, with legend, grid and labelled vertical markers.

use std::path::Path;

use plotters::backend::BitMapBackend;
use plotters::chart::{ChartBuilder, SeriesLabelPosition};
use plotters::drawing::IntoDrawingArea;
use plotters::element::{Circle, PathElement, Rectangle};
use plotters::series::{DashedLineSeries, LineSeries};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, IntoFont, RGBColor, BLACK, WHITE};

use super::{ensure_font, figure_error, format_tick, nice_step, save_png, RgbImage, FONT_FAMILY};
use crate::{AppError, AppResult};

/// Size in pixels of a figure written by [`plot_lines`].
pub const LINE_PLOT_SIZE: (u32, u32) = (1200, 800);

/// One curve: points `(x[i], y[i])` joined in order; a point with a NaN (or infinite) coordinate is skipped
/// and breaks the line.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Legend entry; empty: not in the legend.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates, as many as `x`.
    pub y: Vec<f64>,
}

/// A line plot.
#[derive(Debug, Clone, Default)]
pub struct LinePlot {
    /// Title above the plot.
    pub title: String,
    /// x axis label with unit, e.g. `"time [us]"`.
    pub x_label: String,
    /// y axis label with unit, e.g. `"max von Mises stress [MPa]"`.
    pub y_label: String,
    /// The curves, drawn in order with distinct colours.
    pub series: Vec<Series>,
    /// Vertical dashed marker lines at x, each with a label at its top (e.g. the pitch circle radius).
    pub vlines: Vec<(f64, String)>,
}

/// Curve colours: the Tableau 10 palette (Tableau Software, also matplotlib's default "tab10" cycle).
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Colour of the vertical marker lines and their labels.
const MARKER_COLOUR: RGBColor = RGBColor(60, 60, 60);

/// `[min, max]` of the values, widened by `margin` times the span on each side; a single value gets a range
/// around it. `None` without values.
fn padded_range(values: impl Iterator<Item = f64>, margin: f64) -> Option<(f64, f64)> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if lo > hi {
        return None;
    }
    let span = hi - lo;
    let d = if span > 0.0 {
        margin * span
    } else if lo != 0.0 {
        0.05 * lo.abs()
    } else {
        1.0
    };
    Some((lo - d, hi + d))
}

/// The corner for the legend: the one whose box (a third of each axis) holds the fewest data points,
/// preferring upper right, upper left, lower right, lower left in that order.
fn legend_corner<'p>(
    points: impl Iterator<Item = &'p (f64, f64)>,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> SeriesLabelPosition {
    let (xs, ys) = ((x1 - x0) / 3.0, (y1 - y0) / 3.0);
    let mut counts = [0usize; 4];
    for &(x, y) in points {
        let (right, left) = (x > x1 - xs, x < x0 + xs);
        let (upper, lower) = (y > y1 - ys, y < y0 + ys);
        counts[0] += usize::from(upper && right);
        counts[1] += usize::from(upper && left);
        counts[2] += usize::from(lower && right);
        counts[3] += usize::from(lower && left);
    }
    let best = (0..4).min_by_key(|&k| counts[k]).unwrap_or(0);
    match best {
        0 => SeriesLabelPosition::UpperRight,
        1 => SeriesLabelPosition::UpperLeft,
        2 => SeriesLabelPosition::LowerRight,
        _ => SeriesLabelPosition::LowerLeft,
    }
}

/// Formats an axis value for ticks about `step` apart, without trailing zeros.
fn axis_label(v: f64, step: f64) -> String {
    let s = format_tick(v, step);
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The finite runs of a series: maximal sequences of consecutive points with both coordinates finite.
fn finite_runs(s: &Series) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for (&x, &y) in s.x.iter().zip(&s.y) {
        if x.is_finite() && y.is_finite() {
            run.push((x, y));
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

fn validate(plot: &LinePlot) -> AppResult<()> {
    if plot.series.is_empty() {
        return Err(AppError::bad_input(format!(
            "plot `{}`: no series to draw",
            plot.title
        )));
    }
    for s in &plot.series {
        if s.x.len() != s.y.len() {
            return Err(AppError::bad_input(format!(
                "plot `{}`, series `{}`: {} x values but {} y values",
                plot.title,
                s.label,
                s.x.len(),
                s.y.len()
            )));
        }
    }
    if let Some((x, label)) = plot.vlines.iter().find(|(x, _)| !x.is_finite()) {
        return Err(AppError::bad_input(format!(
            "plot `{}`: marker line `{label}` at x = {x} is not a finite number",
            plot.title
        )));
    }
    Ok(())
}

/// Builds the complete image of a line plot, [`LINE_PLOT_SIZE`].
pub fn lines_rgb(plot: &LinePlot) -> AppResult<RgbImage> {
    validate(plot)?;
    let fig = Path::new(&plot.title);
    ensure_font(fig)?;
    let runs: Vec<Vec<Vec<(f64, f64)>>> = plot.series.iter().map(finite_runs).collect();
    let points = || runs.iter().flatten().flatten();
    let xs = points().map(|p| p.0).chain(plot.vlines.iter().map(|v| v.0));
    let (Some((x0, x1)), Some((y0, y1))) = (
        padded_range(xs, 0.02),
        padded_range(points().map(|p| p.1), 0.06),
    ) else {
        return Err(AppError::bad_input(format!(
            "plot `{}`: no point with finite coordinates",
            plot.title
        )));
    };
    let (x_step, y_step) = (nice_step(x1 - x0, 20), nice_step(y1 - y0, 16));

    let size = LINE_PLOT_SIZE;
    let mut buf = vec![255u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        let err = |e| figure_error(fig, e);
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&plot.title, (FONT_FAMILY, 30))
            .margin(24)
            .x_label_area_size(70)
            .y_label_area_size(110)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        let x_fmt = |v: &f64| axis_label(*v, x_step);
        let y_fmt = |v: &f64| axis_label(*v, y_step);
        chart
            .configure_mesh()
            .x_desc(&plot.x_label)
            .y_desc(&plot.y_label)
            .x_labels(12)
            .y_labels(10)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style((FONT_FAMILY, 19))
            .axis_desc_style((FONT_FAMILY, 22))
            .bold_line_style(RGBColor(205, 205, 205))
            .light_line_style(RGBColor(240, 240, 240))
            .max_light_lines(4)
            .draw()
            .map_err(err)?;

        for (k, (s, runs)) in plot.series.iter().zip(&runs).enumerate() {
            let colour = PALETTE[k % PALETTE.len()];
            let style = colour.stroke_width(2);
            for (r, run) in runs.iter().enumerate() {
                let annotation = if run.len() == 1 {
                    chart.draw_series(std::iter::once(Circle::new(run[0], 3, colour.filled())))
                } else {
                    chart.draw_series(LineSeries::new(run.iter().copied(), style))
                }
                .map_err(err)?;
                if r == 0 && !s.label.is_empty() {
                    annotation.label(&s.label).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(3))
                    });
                }
            }
        }

        let label_style = (FONT_FAMILY, 19)
            .into_font()
            .color(&MARKER_COLOUR)
            .pos(Pos::new(HPos::Left, VPos::Top));
        let plot_right = chart.plotting_area().get_pixel_range().0.end;
        for (k, (x, label)) in plot.vlines.iter().enumerate() {
            let line =
                DashedLineSeries::new([(*x, y0), (*x, y1)], 10, 6, MARKER_COLOUR.stroke_width(2));
            chart.draw_series(line).map_err(err)?;
            if label.is_empty() {
                continue;
            }
            let (px, py) = chart.backend_coord(&(*x, y1));
            let (w, h) = root.estimate_text_size(label, &label_style).map_err(err)?;
            let (w, h) = (w as i32, h as i32);
            // Right of the line, or left of it where the label would leave the plot; staggered downwards.
            let left = if px + 6 + w + 4 > plot_right {
                px - 6 - w
            } else {
                px + 6
            };
            let top = py + 8 + (h + 10) * k as i32;
            let background = Rectangle::new(
                [(left - 3, top - 3), (left + w + 3, top + h + 5)],
                WHITE.mix(0.85).filled(),
            );
            root.draw(&background).map_err(err)?;
            root.draw_text(label, &label_style, (left, top))
                .map_err(err)?;
        }

        if plot.series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .position(legend_corner(points(), (x0, x1), (y0, y1)))
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK)
                .label_font((FONT_FAMILY, 20))
                .margin(12)
                .draw()
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    Ok(RgbImage {
        width: size.0,
        height: size.1,
        pixels: buf,
    })
}

/// Writes a line plot, [`LINE_PLOT_SIZE`], as PNG at `path`: grid, legend (series with a label), distinct
/// colours, axis ranges from the finite data (and marker lines) with a margin.
///
/// Errors: [`AppError::BadInput`] for no series, x and y of different lengths, no finite point or a marker
/// line that is not finite; [`AppError::Io`] when the file cannot be written.
pub fn plot_lines(path: &Path, plot: &LinePlot) -> AppResult<()> {
    save_png(path, &lines_rgb(plot)?)
}
