//! The text and lines of a field panel, drawn by plotters over its pixels: title and time, the bodies' exact
//! outlines, the colour bar with its ticks and labels and the marks of values beyond its range, the scale bar.

use plotters::backend::{BitMapBackend, DrawingBackend};
use plotters::coord::Shift;
use plotters::drawing::{DrawingArea, DrawingAreaErrorKind};
use plotters::element::{PathElement, Polygon, Rectangle};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, IntoFont, RGBColor, ShapeStyle, TextStyle, BLACK};

use super::image::FieldImage;
use super::layout::Layout;
use super::pixel_map::PixelMap;
use super::{format_tick, nice_ticks, FONT_FAMILY};

/// Colour of the bodies' outlines: dark grey, so that the field's own dark colours still show at the edge.
const OUTLINE_COLOUR: RGBColor = RGBColor(60, 60, 60);

/// Result of drawing on the bitmap backend.
pub(crate) type DrawResult =
    Result<(), DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>>;

/// What the legend of one panel draws.
pub(crate) struct Legend<'p, 'a> {
    pub(crate) image: &'p FieldImage<'a>,
    pub(crate) layout: &'p Layout,
    pub(crate) map: &'p PixelMap,
    pub(crate) range: (f64, f64),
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

/// `v` with three significant digits (at least the units), for the marks of values beyond the range.
fn format_extreme(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (2.0 - v.abs().log10().floor()).clamp(0.0, 9.0) as usize;
    format!("{v:.decimals$}")
}

/// A text style of the embedded font at `size` px, anchored at `(h, v)`.
pub(crate) fn text_style(size: f64, h: HPos, v: VPos) -> TextStyle<'static> {
    (FONT_FAMILY, size)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(h, v))
}

impl Legend<'_, '_> {
    /// Draws everything of the panel but its pixels.
    pub(crate) fn draw(&self, root: &DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult {
        let l = self.layout;
        root.draw_text(
            &self.image.title,
            &text_style(l.title_px, HPos::Left, VPos::Top),
            (l.plot.x, l.panel.y + l.pad),
        )?;
        root.draw_text(
            &self.image.time_label,
            &text_style(0.9 * l.title_px, HPos::Right, VPos::Top),
            (l.panel.right() - l.pad, l.panel.y + l.pad),
        )?;
        self.outlines(root)?;
        self.colour_bar(root)?;
        self.beyond_range(root)?;
        self.scale_bar(root)
    }

    /// The bodies' exact outlines, one pixel wide.
    fn outlines(&self, root: &DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult {
        for ring in self.image.outlines.iter().flat_map(|o| &o.rings) {
            let mut points: Vec<(i32, i32)> = ring
                .iter()
                .map(|p| {
                    let q = self.map.to_pixel(*p);
                    (q[0].floor() as i32, q[1].floor() as i32)
                })
                .collect();
            if let Some(&first) = points.first() {
                points.push(first);
            }
            root.draw(&PathElement::new(points, OUTLINE_COLOUR))?;
        }
        Ok(())
    }

    /// The frame of the colour bar, its ticks and tick labels, the field label and the scale note.
    fn colour_bar(&self, root: &DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult {
        let (l, img, bar) = (self.layout, self.image, self.layout.bar);
        root.draw(&Rectangle::new(
            [(bar.x - 1, bar.y - 1), (bar.right(), bar.bottom())],
            BLACK.stroke_width(1),
        ))?;
        let (lo, hi) = self.range;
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
        let centre = bar.x + bar.width as i32 / 2;
        root.draw_text(&img.field_label, &label_style, (centre, label_y))?;
        if !img.scale_note.is_empty() {
            let note_y = label_y + (1.3 * l.label_px).round() as i32;
            let note = text_style(0.85 * l.label_px, HPos::Center, VPos::Top);
            root.draw_text(&img.scale_note, &note, (centre, note_y))?;
        }
        Ok(())
    }

    /// A triangle at each end of the bar beyond which the panel has values, in the end's colour, with the
    /// panel's extreme value beside it (in the unit of the tick labels): where the scale is clipped, the
    /// contact's peak is still read off.
    fn beyond_range(&self, root: &DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult {
        let Some((min, max)) = self.image.finite_extremes() else {
            return Ok(());
        };
        let (l, bar) = (self.layout, self.layout.bar);
        let (lo, hi) = self.range;
        let mid = bar.y + bar.height as i32 / 2;
        let (top, bottom) = (bar.y - 1, bar.bottom());
        let mark = l.mark_px();
        let ends = [
            (max > hi, bar.right(), 1, 1.0, max, HPos::Left),
            (min < lo, bar.x - 1, -1, 0.0, min, HPos::Right),
        ];
        for (beyond, base, dir, t, value, anchor) in ends {
            if !beyond {
                continue;
            }
            let tip = base + dir * mark;
            let corners = vec![(base, top), (tip, mid), (base, bottom)];
            let [r, g, b] = self.image.colormap.rgb(t);
            root.draw(&Polygon::new(corners.clone(), RGBColor(r, g, b).filled()))?;
            let mut frame = corners;
            frame.push((base, top));
            root.draw(&PathElement::new(frame, BLACK))?;
            root.draw_text(
                &format_extreme(value * self.image.value_scale),
                &text_style(l.label_px, anchor, VPos::Center),
                (tip + dir * 4, mid),
            )?;
        }
        Ok(())
    }

    /// The scale bar, left of the colour bar, with its length.
    fn scale_bar(&self, root: &DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult {
        let (l, zone) = (self.layout, self.layout.scale_zone);
        let length = scale_bar_length(0.85 * zone.width as f64 / self.map.pixels_per_metre());
        if length <= 0.0 {
            return Ok(());
        }
        let bar_px = (length * self.map.pixels_per_metre()).round().max(1.0) as i32;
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
        )
    }
}
