//! Surface-fitted particle models: layers that follow the exact outline of the teeth over the square lattice.
//!
//! Layer k (k = 0..layers) lies on the curve offset inwards from the outer outline (root lands, fillets, flanks,
//! tips) by (k + 1/2) dx. The offset is computed pointwise from the exact outline, densely sampled (spacing dx / 16)
//! with its outward normals, with a fan of normals at concave corners (the fillet-involute junction of an undercut
//! tooth); offset points closer than (k + 1/2) dx to the outline (the swallow-tails at the convex tip corners and
//! wherever the curvature radius is below the offset) are dropped, and the ends of the pieces left are joined at
//! their intersection, a corner of the offset curve. Particles go on each corner and are spaced equally in arc
//! length between (round(length / dx) intervals); beyond the layers the lattice of [`Gear::particles`] keeps the
//! nodes at least (layers + [`FITTED_LATTICE_OFFSET`]) dx from the outline.

mod dense;
mod proximity;

use crate::error::{mm, GearError};
use crate::gear::{rotate, Gear};
use crate::offset_curve::{dist, join_runs, place, sub, Curve};
use crate::outline::Teeth;
use crate::pair::Pose;
use crate::particles::{GearParticles, Region, SurfaceLine};
use dense::{DenseOutline, Node};
use proximity::{Grid, NearestNode, Taken};

/// Most surface-fitted layers a model may have.
pub const MAX_FITTED_LAYERS: usize = 8;

/// Lattice nodes are kept at a distance of at least (layers + this) dx from the outer outline (spacings); the
/// deepest layer lies at (layers - 1/2) dx, so layer and lattice are at least 0.7 dx apart.
pub const FITTED_LATTICE_OFFSET: f64 = 0.2;

/// Least distance between two particles of a fitted model, in spacings; a particle closer to an earlier one is
/// dropped.
pub const FITTED_MIN_DISTANCE: f64 = 0.6;

/// Dense samples of the outline per particle spacing.
const SAMPLES_PER_SPACING: f64 = 16.0;

impl Gear {
    /// Particles in `layers` layers that follow the outer outline of `teeth`, over the square lattice of
    /// [`Gear::particles`] inside them; placed by `pose`. Same regions, spacing and area per particle (dx^2) as
    /// [`Gear::particles`]; `layers = 0` is [`Gear::particles`] itself.
    ///
    /// Layer k = 0..layers lies on the outline (root lands, fillets, flanks, tips of the modelled teeth) offset
    /// inwards by (k + 1/2) dx, with a particle on each corner of the offset curve (where the offsets of flank and
    /// tip meet) and particles equally spaced in arc length between, round(length / dx) intervals; at the radial
    /// cuts of a sector the end particles lie half a spacing inside. Lattice nodes are kept at a distance of at
    /// least (layers + [`FITTED_LATTICE_OFFSET`]) dx from the outer outline; the inner rim boundary and the radial
    /// cuts stay lattice-sampled. A particle closer than [`FITTED_MIN_DISTANCE`] dx to an earlier one is dropped.
    ///
    /// Order: layer 0 (counter-clockwise along the outline), layer 1, ..., then the lattice nodes in the order of
    /// [`Gear::particles`]. `on_surface`: layer 0, the layer particles within 0.8 dx of a radial cut, and the
    /// lattice nodes [`Gear::particles`] marks (a missing lattice neighbour: the rim's inner arc, the cuts).
    ///
    /// Refused: what [`Gear::particles`] refuses; more than [`MAX_FITTED_LAYERS`] layers; layers that do not
    /// leave a spacing between the deepest layers of the two flanks at the tip (tip thickness below
    /// (2 layers + 1) dx), or reach within a spacing of the rim's inner boundary ((layers + 1) dx above the rim
    /// depth).
    pub fn particles_fitted(
        &self,
        teeth: Teeth,
        rim_depth: f64,
        hold_depth: f64,
        dx: f64,
        pose: &Pose,
        layers: usize,
    ) -> Result<GearParticles, GearError> {
        self.particles_fitted_pinned(teeth, rim_depth, hold_depth, dx, pose, layers, &[])
    }

    /// [`Gear::particles_fitted`] with a particle of the outermost layer beside each of `pins` (points of the
    /// outline, placed frame): the offset of the pin is made a corner of layer 0, so that a particle lies on it
    /// and its surface vertex ([`GearParticles::surface_lines`]) is the pin itself. A contact point pinned on
    /// both gears of a pair makes their surfaces touch vertex to vertex exactly there.
    ///
    /// `surface_lines`: one polyline per piece of layer 0, through the feet of its particles on the exact
    /// outline (the nearest outline sample, projected on its tangent), with the outline's outward normals.
    #[allow(clippy::too_many_arguments)]
    pub fn particles_fitted_pinned(
        &self,
        teeth: Teeth,
        rim_depth: f64,
        hold_depth: f64,
        dx: f64,
        pose: &Pose,
        layers: usize,
        pins: &[[f64; 2]],
    ) -> Result<GearParticles, GearError> {
        if layers > MAX_FITTED_LAYERS {
            return Err(GearError::parameter(
                "layers",
                layers.to_string(),
                format!("at most {MAX_FITTED_LAYERS} surface-fitted layers"),
            ));
        }
        if layers == 0 {
            return self.particles(teeth, rim_depth, hold_depth, dx, pose);
        }
        self.particles_layered(
            teeth,
            rim_depth,
            hold_depth,
            dx,
            pose,
            &vec![dx; layers],
            pins,
        )
    }

    /// Particles in graded layers that follow the outer outline of `teeth`: from `surface_spacing` at the outline,
    /// growing layer by layer by a factor of at most `grading` up to the lattice spacing `dx`, then `layers` more
    /// layers at `dx` ([`graded_layer_spacings`]), over the square lattice of [`Gear::particles`]; pinned and
    /// placed as [`Gear::particles_fitted_pinned`], which this is with `surface_spacing = dx`.
    ///
    /// Layer k, of spacing s_k, lies at depth s_0 + ... + s_(k-1) + s_k / 2 below the outline, with particles
    /// about s_k apart along it; each carries the area of its piece of the layer's band, s_k times its share of
    /// the layer's length (the deepest layer's band reaches to where the lattice's begins), and its own spacing
    /// ([`GearParticles::spacings`]). Where the tooth is thinner than the layers (at the tip), the deep layers stop
    /// where the two flanks' layers meet. A particle closer than [`FITTED_MIN_DISTANCE`] times the smaller of the
    /// two spacings to an earlier one is dropped.
    ///
    /// Refused: what [`Gear::particles`] refuses; a surface spacing that is not positive or above `dx`, a
    /// grading outside (1, 2]; layers that reach within a spacing of the rim's inner boundary.
    #[allow(clippy::too_many_arguments)]
    pub fn particles_graded(
        &self,
        teeth: Teeth,
        rim_depth: f64,
        hold_depth: f64,
        dx: f64,
        pose: &Pose,
        surface_spacing: f64,
        grading: f64,
        layers: usize,
        pins: &[[f64; 2]],
    ) -> Result<GearParticles, GearError> {
        if surface_spacing == dx {
            return self
                .particles_fitted_pinned(teeth, rim_depth, hold_depth, dx, pose, layers, pins);
        }
        let spacings = graded_layer_spacings(surface_spacing, dx, grading, layers)?;
        let depth: f64 = spacings.iter().sum();
        if depth + dx > rim_depth {
            return Err(GearError::parameter(
                "surface_spacing",
                mm(surface_spacing),
                format!(
                    "the graded layers reach {} deep and must leave a spacing ({}) of the rim ({}); use a finer \
                     grading step, fewer layers or a deeper rim",
                    mm(depth),
                    mm(dx),
                    mm(rim_depth)
                ),
            ));
        }
        self.particles_layered(teeth, rim_depth, hold_depth, dx, pose, &spacings, pins)
    }

    /// The layered model of [`Gear::particles_graded`] with the layers' spacings given, outermost first. Volumes
    /// per layer band when the spacings differ from `dx`; dx^2 for every particle otherwise (the uniform fitted
    /// model).
    #[allow(clippy::too_many_arguments)]
    fn particles_layered(
        &self,
        teeth: Teeth,
        rim_depth: f64,
        hold_depth: f64,
        dx: f64,
        pose: &Pose,
        spacings: &[f64],
        pins: &[[f64; 2]],
    ) -> Result<GearParticles, GearError> {
        let lattice = self.particles(teeth, rim_depth, hold_depth, dx, pose)?;
        let graded = spacings.iter().any(|&s| s != dx);
        if !graded {
            self.check_uniform_layers(spacings.len(), rim_depth, dx)?;
        }
        let s_min = spacings.iter().cloned().fold(dx, f64::min);
        let h = s_min / SAMPLES_PER_SPACING;
        let outline = self.dense_outline(teeth, h);
        let nodes: Vec<Node> = outline.pieces.iter().flatten().copied().collect();
        let samples: Vec<[f64; 2]> = nodes.iter().map(|c| c.p).collect();
        let grid = Grid::new(&samples, dx);
        let nearest = NearestNode::new(&nodes, dx);
        let root_radius = self.root_radius();
        let mut fitting = Fitting {
            outline: &outline,
            grid: &grid,
            nearest: &nearest,
            pins: Vec::new(),
            pose,
            spacings,
            dx,
            graded,
            root_radius,
            hold_radius: root_radius - rim_depth + hold_depth,
        };
        fitting.pins = fitting.pin_offsets(pins);
        let layer_points = fitting.layer_points(h);

        let mut out = GearParticles {
            positions: Vec::with_capacity(lattice.positions.len() + layer_points.len()),
            region: Vec::new(),
            on_surface: Vec::new(),
            volume_per_particle: dx * dx,
            spacing: dx,
            volumes: Vec::new(),
            spacings: Vec::new(),
            surface_lines: Vec::new(),
        };
        let mut taken = Taken::new(FITTED_MIN_DISTANCE * s_min);
        out.surface_lines = fitting.push_layers(&mut out, &mut taken, &layer_points);
        fitting.push_lattice(&mut out, &mut taken, &lattice);
        Ok(out)
    }

    /// Refuses more uniform layers than the tip land (2 layers + 1 spacings) or the rim (layers + 1) hold.
    fn check_uniform_layers(
        &self,
        layers: usize,
        rim_depth: f64,
        dx: f64,
    ) -> Result<(), GearError> {
        let s_a = self.tip_thickness();
        let by_tip = ((s_a / dx - 1.0) / 2.0).floor().max(0.0) as usize;
        let by_rim = ((rim_depth / dx + 1e-9).floor() as usize).saturating_sub(1);
        if layers > by_tip || layers > by_rim {
            return Err(GearError::parameter(
                "layers",
                layers.to_string(),
                format!(
                    "the tip land ({}) must hold 2 layers + 1 spacings and the rim ({}) layers + 1 at spacing {}; \
                     at most {} layers",
                    mm(s_a),
                    mm(rim_depth),
                    mm(dx),
                    by_tip.min(by_rim)
                ),
            ));
        }
        Ok(())
    }
}

/// A point of a surface-fitted layer, before the least-distance rule admits it.
struct LayerPoint {
    layer: usize,
    /// The curve of the layer it lies on, numbered across layers.
    curve: usize,
    /// Whether that curve closes on itself.
    closed: bool,
    q: [f64; 2],
    volume: f64,
}

/// The layers of one fitted model being placed: the dense outline and its look-ups (gear frame), the pins with
/// their offsets onto layer 0, the pose, the layers' spacings and the radii that bound the regions.
struct Fitting<'a> {
    outline: &'a DenseOutline,
    grid: &'a Grid,
    nearest: &'a NearestNode<'a>,
    /// Pins in the gear frame: (offset onto layer 0, the pin on the outline with its normal).
    pins: Vec<([f64; 2], Node)>,
    pose: &'a Pose,
    spacings: &'a [f64],
    dx: f64,
    /// Whether the spacings differ from `dx` (volumes per layer band then).
    graded: bool,
    root_radius: f64,
    /// Radius below which the rim is held.
    hold_radius: f64,
}

impl Fitting<'_> {
    fn to_gear(&self, q: [f64; 2]) -> [f64; 2] {
        rotate(sub(q, self.pose.centre), -self.pose.rotation)
    }

    /// The pins (placed frame) in the gear frame, each with its offset half a surface spacing inwards along the
    /// normal of the nearest outline sample; pins with no sample near are dropped.
    fn pin_offsets(&self, pins: &[[f64; 2]]) -> Vec<([f64; 2], Node)> {
        let s_0 = self.spacings[0];
        pins.iter()
            .filter_map(|&p| {
                let g = self.to_gear(p);
                let n = self.nearest.node(g)?.n;
                Some((
                    [g[0] - 0.5 * s_0 * n[0], g[1] - 0.5 * s_0 * n[1]],
                    Node { p: g, n },
                ))
            })
            .collect()
    }

    /// Depth of each layer's centre line; the uniform model keeps its exact (k + 1/2) dx.
    fn depths(&self) -> Vec<f64> {
        if self.graded {
            let mut above = 0.0;
            self.spacings
                .iter()
                .map(|&s| {
                    let d = above + 0.5 * s;
                    above += s;
                    d
                })
                .collect()
        } else {
            (0..self.spacings.len())
                .map(|k| (k as f64 + 0.5) * self.dx)
                .collect()
        }
    }

    /// Depth of the band of all layers below the outline.
    fn band_depth(&self) -> f64 {
        if self.graded {
            self.spacings.iter().sum::<f64>()
        } else {
            self.spacings.len() as f64 * self.dx
        }
    }

    /// Gap between the deepest layer's band and the lattice.
    fn gap(&self) -> f64 {
        FITTED_LATTICE_OFFSET * self.dx
    }

    /// The points of every layer, outermost first: the offset of the outline at the layer's depth, trimmed where
    /// it comes closer to the outline than that depth or leaves the sector, joined into curves (layer 0 with its
    /// pins as corners) and sampled at the layer's spacing. Offsets sampled at most `h` apart.
    fn layer_points(&self, h: f64) -> Vec<LayerPoint> {
        let gap = self.gap();
        let deepest = self.spacings.len() - 1;
        let mut layer_points = Vec::new();
        let mut curve_id = 0;
        for (k, (&d, &s)) in self.depths().iter().zip(self.spacings).enumerate() {
            let points = self.outline.offset(d, h);
            let keep: Vec<bool> = points
                .iter()
                .map(|&q| self.outline.in_wedge(q) && !self.grid.any_closer(q, d * (1.0 - 1e-9)))
                .collect();
            let mut curves = join_runs(&points, &keep, self.outline.closed, s);
            if k == 0 {
                pin_corners(&mut curves, &self.pins, s);
            }
            let thickness = if k == deepest { s + gap } else { s };
            for curve in curves {
                for (q, share) in place(&curve, s) {
                    let volume = if self.graded {
                        thickness * share
                    } else {
                        self.dx * self.dx
                    };
                    layer_points.push(LayerPoint {
                        layer: k,
                        curve: curve_id,
                        closed: curve.closed,
                        q,
                        volume,
                    });
                }
                curve_id += 1;
            }
        }
        layer_points
    }

    fn region(&self, radius: f64) -> Region {
        if radius > self.root_radius {
            Region::Tooth
        } else if radius < self.hold_radius {
            Region::RimCut
        } else {
            Region::Rim
        }
    }

    /// Adds the layer points that `taken` admits to `out`, placed; returns the surface lines of layer 0, through
    /// the feet of its particles on the outline (the pin itself for a pinned particle).
    fn push_layers(
        &self,
        out: &mut GearParticles,
        taken: &mut Taken,
        points: &[LayerPoint],
    ) -> Vec<SurfaceLine> {
        let s_0 = self.spacings[0];
        let mut lines: Vec<(usize, SurfaceLine)> = Vec::new();
        for point in points {
            let (k, q) = (point.layer, point.q);
            if !taken.admit(q, self.spacings[k]) {
                continue;
            }
            if k == 0 {
                let foot = match self
                    .pins
                    .iter()
                    .find(|(offset, _)| dist(*offset, q) < 1e-9 * s_0)
                {
                    Some((_, pin)) => *pin,
                    None => self.nearest.foot(q),
                };
                if lines.last().map(|l| l.0) != Some(point.curve) {
                    lines.push((
                        point.curve,
                        SurfaceLine {
                            particles: Vec::new(),
                            points: Vec::new(),
                            normals: Vec::new(),
                            closed: point.closed,
                        },
                    ));
                }
                let line = &mut lines.last_mut().expect("a line").1;
                line.particles.push(out.positions.len());
                line.points.push(self.pose.apply(foot.p));
                line.normals.push(self.pose.apply_vector(foot.n));
            }
            out.positions.push(self.pose.apply(q));
            out.region.push(self.region(q[0].hypot(q[1])));
            out.on_surface
                .push(k == 0 || self.outline.cut_distance(q) < 0.8 * self.spacings[k]);
            out.volumes.push(point.volume);
            out.spacings.push(self.spacings[k]);
        }
        lines.into_iter().map(|(_, l)| l).collect()
    }

    /// Adds the lattice nodes kept clear of the layers: at least the band depth plus the gap from the outline,
    /// and, near the band, admitted by `taken`.
    fn push_lattice(&self, out: &mut GearParticles, taken: &mut Taken, lattice: &GearParticles) {
        let dx = self.dx;
        let band_depth = self.band_depth();
        let r_f = self.root_radius;
        let keep_from = band_depth + self.gap();
        let band = r_f - (band_depth + 2.0 * dx);
        for (idx, &placed) in lattice.positions.iter().enumerate() {
            let q = self.to_gear(placed);
            let radius = q[0].hypot(q[1]);
            if radius >= r_f - keep_from && self.grid.any_closer(q, keep_from) {
                continue;
            }
            if radius >= band && !taken.admit(q, dx) {
                continue;
            }
            out.positions.push(placed);
            out.region.push(lattice.region[idx]);
            out.on_surface.push(lattice.on_surface[idx]);
            out.volumes.push(dx * dx);
            out.spacings.push(dx);
        }
    }
}

/// The spacing of each surface-fitted layer of a graded model, outermost first: `surface` at the outline, then
/// growing by one factor g <= `grading` per layer, the least number of layers that reaches `spacing`, and then
/// `layers` layers at `spacing`. Refused: a surface spacing that is not positive and at most `spacing`, a grading
/// outside (1, 2].
pub fn graded_layer_spacings(
    surface: f64,
    spacing: f64,
    grading: f64,
    layers: usize,
) -> Result<Vec<f64>, GearError> {
    if !(surface > 0.0 && surface <= spacing) {
        return Err(GearError::parameter(
            "surface_spacing",
            mm(surface),
            format!(
                "a positive spacing at most the lattice spacing {}",
                mm(spacing)
            ),
        ));
    }
    if !(grading > 1.0 && grading <= 2.0) {
        return Err(GearError::parameter(
            "grading",
            grading.to_string(),
            "a ratio between neighbouring layer spacings in (1, 2]".to_string(),
        ));
    }
    let ratio = spacing / surface;
    let graded = if ratio > 1.0 {
        ((ratio.ln() / grading.ln()) - 1e-9).ceil().max(1.0) as usize
    } else {
        0
    };
    let step = ratio.powf(1.0 / graded.max(1) as f64);
    let mut out: Vec<f64> = (0..graded).map(|k| surface * step.powi(k as i32)).collect();
    out.extend(std::iter::repeat_n(spacing, layers));
    Ok(out)
}

/// Makes the point of the curves nearest to each pin's offset (within a spacing; one point of one curve) that
/// offset exactly, and a corner, so that [`place`] puts a particle on it.
fn pin_corners(curves: &mut [Curve], pins: &[([f64; 2], Node)], dx: f64) {
    for (offset, _) in pins {
        let best = curves
            .iter()
            .enumerate()
            .flat_map(|(c, curve)| {
                curve
                    .pts
                    .iter()
                    .enumerate()
                    .map(move |(i, &p)| (c, i, dist(p, *offset)))
            })
            .min_by(|a, b| a.2.total_cmp(&b.2));
        if let Some((c, i, d)) = best {
            if d < dx {
                curves[c].pts[i] = *offset;
                curves[c].corner[i] = true;
            }
        }
    }
}
