//! The field figures of the report (paper Figs. 8 and 9): panels of von Mises stress and sigma_x drawn over each
//! body's exact outline, their colour scales clipped at [`SCALE_PERCENTILE`] of the values, one scale for the
//! panels that are to be compared.

use super::outlines::GearOutlines;
use crate::field_frame::FieldFrame;
use crate::figures::{
    percentile_range, render_panels, BodyOutline, Colormap, FieldImage, SCALE_PERCENTILE,
};
use crate::record::RunResult;
use crate::AppResult;
use std::path::Path;

/// Pa to MPa.
const MPA: f64 = 1e-6;

/// How the panels of one quantity in a field figure choose their colour scale.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum FieldScale {
    /// One scale for all the figure's panels of a quantity, up to the percentile of all their values: the
    /// panels compare by colour.
    #[default]
    Shared,
    /// Each panel its own scale, up to the percentile of its own values: each panel's pattern in full contrast.
    PerPanel,
}

/// What a field panel shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// von Mises stress.
    VonMises,
    /// sigma_xx.
    SigmaX,
}

impl Quantity {
    fn values(self, f: &FieldFrame) -> &[f64] {
        match self {
            Quantity::VonMises => &f.von_mises,
            Quantity::SigmaX => &f.sigma_xx,
        }
    }

    fn colormap(self) -> Colormap {
        match self {
            Quantity::VonMises => Colormap::Turbo,
            Quantity::SigmaX => Colormap::Diverging,
        }
    }

    /// The name in titles and labels.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::VonMises => "von Mises",
            Quantity::SigmaX => "sigma_x",
        }
    }
}

/// One panel of a field figure: a frame, what it shows, and its gears' outlines as they are in it.
#[derive(Debug, Clone)]
pub struct Panel<'a> {
    /// The frame.
    pub frame: &'a FieldFrame,
    /// What it shows.
    pub quantity: Quantity,
    /// The title (a 3D frame's adds its section).
    pub title: String,
    /// The exact outlines of its bodies that have one.
    pub outlines: Vec<BodyOutline>,
}

impl<'a> Panel<'a> {
    /// Panel of `quantity` in frame `frame` of run `r`, titled `title`, its gears outlined by `gears`.
    pub fn new(
        r: &'a RunResult,
        frame: &'a FieldFrame,
        quantity: Quantity,
        title: String,
        gears: Option<&GearOutlines>,
    ) -> Self {
        let outlines = match (gears, r.frames.first()) {
            (Some(g), Some(first)) => g.placed(first, frame),
            _ => Vec::new(),
        };
        let title = match frame.section_z {
            Some(z) => format!("{title}, mid-face section z = {:.2} mm", z * 1e3),
            None => title,
        };
        Panel {
            frame,
            quantity,
            title,
            outlines,
        }
    }

    fn image(&self, range: Option<(f64, f64)>, scale_note: String) -> FieldImage<'_> {
        let f = self.frame;
        FieldImage {
            positions: &f.positions,
            values: self.quantity.values(f),
            spacing: f.spacing.iter().copied().fold(f64::INFINITY, f64::min),
            spacings: Some(&f.spacing),
            bodies: Some(&f.body),
            outlines: &self.outlines,
            title: self.title.clone(),
            field_label: format!("{} [MPa]", self.quantity.name()),
            scale_note,
            time_label: format!("t = {:.2} us", f.time * 1e6),
            range,
            colormap: self.quantity.colormap(),
            value_scale: MPA,
        }
    }
}

/// `p` as an ordinal: "99th", "99.5th", "1st", "2nd", "3rd".
pub fn ordinal(p: f64) -> String {
    if p.fract() != 0.0 {
        return format!("{p}th");
    }
    let n = p as u64;
    let suffix = match (n % 10, n % 100) {
        (1, 11) | (2, 12) | (3, 13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

/// What a panel's colour bar says of its scale: whose values it spans, up to which percentile, and that the
/// marks at its ends give the panel's own extremes.
fn scale_note(quantity: Quantity, shared: bool) -> String {
    let p = ordinal(SCALE_PERCENTILE);
    let whose = if shared { "all panels" } else { "this panel" };
    match quantity {
        Quantity::VonMises => {
            format!("scale of {whose}: 0 to the {p} percentile by area; \u{25b6} panel peak")
        }
        Quantity::SigmaX => format!(
            "scale of {whose}: \u{b1} the {p} percentile of |sigma_x| by area; \u{25c0} \u{25b6} panel extremes"
        ),
    }
}

/// The panels as field images: with [`FieldScale::Shared`] all panels of a quantity on one colour scale, up to
/// [`SCALE_PERCENTILE`] of all their values; with [`FieldScale::PerPanel`] each on its own.
pub fn field_images<'p>(
    panels: &'p [Panel<'_>],
    scale: FieldScale,
) -> AppResult<Vec<FieldImage<'p>>> {
    let mut images: Vec<FieldImage<'p>> = panels
        .iter()
        .map(|p| p.image(None, String::new()))
        .collect();
    for quantity in [Quantity::VonMises, Quantity::SigmaX] {
        let members: Vec<usize> = (0..panels.len())
            .filter(|&k| panels[k].quantity == quantity)
            .collect();
        let shared = scale == FieldScale::Shared && members.len() > 1;
        let groups: Vec<Vec<usize>> = match shared {
            true => vec![members],
            false => members.into_iter().map(|k| vec![k]).collect(),
        };
        for group in groups {
            let of_group: Vec<FieldImage<'_>> = group.iter().map(|&k| images[k].clone()).collect();
            let range = percentile_range(&of_group, quantity.colormap(), SCALE_PERCENTILE)?;
            for &k in &group {
                images[k].range = Some(range);
                images[k].scale_note = scale_note(quantity, shared);
            }
        }
    }
    Ok(images)
}

/// Writes the panels as one figure of `columns` columns at `path`.
pub fn render_field_panels(
    path: &Path,
    panels: &[Panel<'_>],
    scale: FieldScale,
    columns: usize,
) -> AppResult<()> {
    render_panels(path, &field_images(panels, scale)?, columns)
}

/// The frames of Fig. 8: up to six spread over the run, the first (the initial state) left out.
pub fn wave_frames(r: &RunResult) -> Vec<&FieldFrame> {
    let step = (r.frames.len() as f64 / 6.0).ceil().max(1.0) as usize;
    r.frames.iter().skip(1).step_by(step).take(6).collect()
}

/// The panels of Fig. 8 of run `r` (labelled `label`, empty for none): von Mises stress at [`wave_frames`].
pub fn wave_panels<'a>(
    label: &str,
    r: &'a RunResult,
    gears: Option<&GearOutlines>,
) -> Vec<Panel<'a>> {
    let title = match label.is_empty() {
        true => "von Mises stress".to_string(),
        false => format!("{label}: von Mises"),
    };
    wave_frames(r)
        .into_iter()
        .map(|f| Panel::new(r, f, Quantity::VonMises, title.clone(), gears))
        .collect()
}

/// The panels of Fig. 9 of a run at frame `f`: sigma_x and von Mises, titled after `label` (empty for none).
pub fn field_pair<'a>(
    label: &str,
    r: &'a RunResult,
    f: &'a FieldFrame,
    gears: Option<&GearOutlines>,
) -> [Panel<'a>; 2] {
    let title = |q: Quantity| match label.is_empty() {
        true => q.name().to_string(),
        false => format!("{label}: {}", q.name()),
    };
    [Quantity::SigmaX, Quantity::VonMises].map(|q| Panel::new(r, f, q, title(q), gears))
}

#[cfg(test)]
mod tests {
    use super::ordinal;

    #[test]
    fn ordinals() {
        let got: Vec<String> = [1.0, 2.0, 3.0, 4.0, 11.0, 12.0, 21.0, 99.0, 99.5]
            .into_iter()
            .map(ordinal)
            .collect();
        assert_eq!(
            got,
            ["1st", "2nd", "3rd", "4th", "11th", "12th", "21st", "99th", "99.5th"]
        );
    }
}
