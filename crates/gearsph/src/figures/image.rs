//! What a field panel shows: particles with a value each, their own spacings and bodies, and the exact outlines
//! of the bodies that have one.

use super::colormap::Colormap;
use crate::{AppError, AppResult};

/// The exact outline of one body: rings of vertices (world coordinates, m; each ring closed implicitly) filled by
/// the even-odd rule, so that an outer boundary and its holes (a gear and its bore) are given alike. A body
/// with an outline is drawn exactly inside it; a body without one over its particles' own cells.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BodyOutline {
    /// The body, as in [`FieldImage::bodies`].
    pub body: u16,
    /// The rings.
    pub rings: Vec<Vec<[f64; 2]>>,
}

/// One field to draw: 2D particle positions and one value per particle.
#[derive(Debug, Clone)]
pub struct FieldImage<'a> {
    /// Particle centres, m.
    pub positions: &'a [[f64; 2]],
    /// One value per particle, in any unit (e.g. Pa); NaN is drawn grey over the particle's own cell.
    pub values: &'a [f64],
    /// Particle spacing, m, of every particle that `spacings` does not give.
    pub spacing: f64,
    /// Each particle's own spacing, m (the side of the square of its area: graded and surface-fitted particles
    /// differ from the lattice's); `None`: `spacing` for all. The field is interpolated with the SPH kernel at
    /// this smoothing length (at least a pixel), so that particles of any size leave no gaps.
    pub spacings: Option<&'a [f64]>,
    /// Each particle's body; `None`: all in body 0. Values are interpolated within a body only, never across a
    /// contact.
    pub bodies: Option<&'a [u16]>,
    /// The exact outlines of the bodies that have one (others are drawn over their particles' own cells).
    pub outlines: &'a [BodyOutline],
    /// Title, top left.
    pub title: String,
    /// Label of the colour bar, in the unit of the tick labels, e.g. `"von Mises stress [MPa]"`.
    pub field_label: String,
    /// A second line under the label: how the colour range was chosen (empty: none).
    pub scale_note: String,
    /// Time stamp, top right, e.g. `"t = 10.0 us"`.
    pub time_label: String,
    /// Colour range `(low, high)` in the unit of `values`; `None`: from the finite values (for
    /// [`Colormap::Diverging`] symmetric about zero). Give several panels the same range to compare them. Values
    /// beyond it take the end colours, and the colour bar marks the panel's extreme value at its end.
    pub range: Option<(f64, f64)>,
    /// The colour map.
    pub colormap: Colormap,
    /// Factor from the unit of `values` to the unit of the colour bar labels, e.g. `1e-6` for Pa to MPa.
    pub value_scale: f64,
}

impl FieldImage<'_> {
    /// The own spacing of particle `i`, m.
    pub(crate) fn spacing_of(&self, i: usize) -> f64 {
        self.spacings.map_or(self.spacing, |s| s[i])
    }

    /// The body of particle `i`.
    pub(crate) fn body_of(&self, i: usize) -> u16 {
        self.bodies.map_or(0, |b| b[i])
    }

    /// The smallest and the largest finite value; `None` when there is none.
    pub(crate) fn finite_extremes(&self) -> Option<(f64, f64)> {
        let mut it = self.values.iter().copied().filter(|v| v.is_finite());
        let first = it.next()?;
        Some(it.fold((first, first), |(lo, hi), v| (lo.min(v), hi.max(v))))
    }

    /// Checks the inputs; the message names what is wrong and the panel title.
    pub(crate) fn validate(&self) -> AppResult<()> {
        let name = &self.title;
        let bad = |what: String| Err(AppError::bad_input(format!("figure `{name}`: {what}")));
        let n = self.positions.len();
        if n == 0 {
            return bad("no particles to draw".into());
        }
        if self.values.len() != n {
            return bad(format!("{n} positions but {} values", self.values.len()));
        }
        if !(self.spacing.is_finite() && self.spacing > 0.0) {
            return bad(format!(
                "particle spacing {} m must be a positive number",
                self.spacing
            ));
        }
        if let Some(s) = self.spacings {
            if s.len() != n {
                return bad(format!("{n} positions but {} spacings", s.len()));
            }
            if let Some(v) = s.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
                return bad(format!("particle spacing {v} m must be a positive number"));
            }
        }
        if self.bodies.is_some_and(|b| b.len() != n) {
            return bad(format!(
                "{n} positions but {} body indices",
                self.bodies.map_or(0, |b| b.len())
            ));
        }
        let finite = |p: &[f64; 2]| p[0].is_finite() && p[1].is_finite();
        if self
            .outlines
            .iter()
            .any(|o| o.rings.iter().flatten().any(|p| !finite(p)))
        {
            return bad("an outline vertex is not a finite point".into());
        }
        if !(self.value_scale.is_finite() && self.value_scale > 0.0) {
            return bad(format!(
                "value scale {} must be a positive number",
                self.value_scale
            ));
        }
        if !self.positions.iter().any(finite) {
            return bad("no particle has a finite position".into());
        }
        Ok(())
    }
}
