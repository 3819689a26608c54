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

use crate::arc_length::ArcLength;
use crate::error::{mm, GearError};
use crate::gear::{rotate, Gear};
use crate::offset_curve::{cross, dist, dot, join_runs, place, sub, Curve};
use crate::outline::Teeth;
use crate::pair::Pose;
use crate::particles::{GearParticles, Region, SurfaceLine};
use std::collections::HashMap;
use std::f64::consts::PI;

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

/// Parameter samples per curve piece for its arc length.
const LENGTH_SAMPLES: usize = 256;

/// A point of the exact outline with its outward unit normal.
#[derive(Debug, Clone, Copy)]
struct Node {
    p: [f64; 2],
    n: [f64; 2],
}

/// A point of the circle of `radius` at polar angle psi from +y towards +x, with its radial normal.
fn circle_node(radius: f64, psi: f64) -> Node {
    let (s, c) = psi.sin_cos();
    Node {
        p: [radius * s, radius * c],
        n: [s, c],
    }
}

/// Samples `f` on [t0, t1] with both ends, evenly in arc length, at most `h` apart.
fn sample_curve(f: impl Fn(f64) -> Node, t0: f64, t1: f64, h: f64) -> Vec<Node> {
    let table = ArcLength::new(|t| f(t).p, t0, t1, LENGTH_SAMPLES);
    let total = table.total();
    let n = ((total / h).ceil() as usize).max(1);
    (0..=n)
        .map(|k| f(table.parameter_at(total * k as f64 / n as f64)))
        .collect()
}

/// Sample points in a uniform grid of square cells, for "is any point closer than r" queries.
struct Grid {
    lo: [f64; 2],
    cell: f64,
    dims: [usize; 2],
    start: Vec<u32>,
    items: Vec<[f64; 2]>,
}

impl Grid {
    /// Cells of `cell` (enlarged to keep at most 2048 cells a side).
    fn new(points: &[[f64; 2]], cell: f64) -> Grid {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in points {
            for d in 0..2 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let cell = cell.max(extent / 2048.0);
        let dims = [0, 1].map(|d| ((hi[d] - lo[d]) / cell).floor() as usize + 1);
        let mut grid = Grid {
            lo,
            cell,
            dims,
            start: vec![0; dims[0] * dims[1] + 1],
            items: vec![[0.0; 2]; points.len()],
        };
        let index: Vec<usize> = points.iter().map(|&p| grid.index(p)).collect();
        for &c in &index {
            grid.start[c + 1] += 1;
        }
        for c in 0..dims[0] * dims[1] {
            grid.start[c + 1] += grid.start[c];
        }
        let mut fill = grid.start.clone();
        for (p, &c) in points.iter().zip(&index) {
            grid.items[fill[c] as usize] = *p;
            fill[c] += 1;
        }
        grid
    }

    fn coord(&self, v: f64, d: usize) -> usize {
        (((v - self.lo[d]) / self.cell).floor().max(0.0) as usize).min(self.dims[d] - 1)
    }

    fn index(&self, p: [f64; 2]) -> usize {
        self.coord(p[1], 1) * self.dims[0] + self.coord(p[0], 0)
    }

    /// Whether a point lies closer than `r` to `q`.
    fn any_closer(&self, q: [f64; 2], r: f64) -> bool {
        let r2 = r * r;
        let (x0, x1) = (self.coord(q[0] - r, 0), self.coord(q[0] + r, 0));
        let (y0, y1) = (self.coord(q[1] - r, 1), self.coord(q[1] + r, 1));
        for cy in y0..=y1 {
            let row = cy * self.dims[0];
            let (a, b) = (
                self.start[row + x0] as usize,
                self.start[row + x1 + 1] as usize,
            );
            for p in &self.items[a..b] {
                let (ex, ey) = (p[0] - q[0], p[1] - q[1]);
                if ex * ex + ey * ey < r2 {
                    return true;
                }
            }
        }
        false
    }
}

/// The outer outline of the modelled teeth, gear frame, counter-clockwise, as smooth pieces sampled densely.
struct DenseOutline {
    pieces: Vec<Vec<Node>>,
    /// All teeth: the pieces close up.
    closed: bool,
    /// Sector: unit directions of the first and last radial cut, and the angle between them (counter-clockwise).
    cuts: Option<([f64; 2], [f64; 2], f64)>,
}

impl DenseOutline {
    /// Whether `q` lies in the sector's wedge (always for a whole gear).
    fn in_wedge(&self, q: [f64; 2]) -> bool {
        match self.cuts {
            None => true,
            Some((c0, _, span)) => {
                let eps = 1e-12;
                let mut theta = cross(c0, q).atan2(dot(c0, q));
                if theta < -eps {
                    theta += 2.0 * PI;
                }
                theta >= -eps && theta <= span + eps
            }
        }
    }

    /// Distance from `q` to the nearer radial cut (a ray from the centre); infinite for a whole gear.
    fn cut_distance(&self, q: [f64; 2]) -> f64 {
        self.cuts.map_or(f64::INFINITY, |(c0, c1, _)| {
            let ray = |c: [f64; 2]| {
                if dot(c, q) > 0.0 {
                    cross(c, q).abs()
                } else {
                    q[0].hypot(q[1])
                }
            };
            ray(c0).min(ray(c1))
        })
    }

    /// Points of the curve offset inwards by `d`, in order, with a fan of normals (points at most `h` apart)
    /// across every concave corner.
    fn offset(&self, d: f64, h: f64) -> Vec<[f64; 2]> {
        let mut out = Vec::new();
        let count = self.pieces.len();
        for (i, piece) in self.pieces.iter().enumerate() {
            let prev = if i > 0 {
                self.pieces[i - 1].last()
            } else if self.closed {
                self.pieces[count - 1].last()
            } else {
                None
            };
            let skip = match prev {
                Some(end) => {
                    let next = piece[0].n;
                    let turn = cross(end.n, next).atan2(dot(end.n, next));
                    if turn < -1e-12 {
                        let steps = ((turn.abs() * d / h).ceil() as usize).max(1);
                        for s in 1..steps {
                            let n = rotate(end.n, turn * s as f64 / steps as f64);
                            out.push([end.p[0] - d * n[0], end.p[1] - d * n[1]]);
                        }
                    }
                    1
                }
                None => 0,
            };
            for node in &piece[skip.min(piece.len())..] {
                out.push([node.p[0] - d * node.n[0], node.p[1] - d * node.n[1]]);
            }
        }
        out
    }
}

impl Gear {
    /// The exact outer outline of `teeth` (root lands, fillets, involutes, tips), samples at most `h` apart.
    fn dense_outline(&self, teeth: Teeth, h: f64) -> DenseOutline {
        let z = self.teeth();
        let (first, count) = match teeth {
            Teeth::All => (0i64, z as i64),
            Teeth::Sector(k) => (-(((k - 1) / 2) as i64), k as i64),
        };
        let tau = 2.0 * PI / z as f64;
        let (r_f, r_a) = (self.root_radius(), self.tip_radius());
        let (b0, b1) = self.fillet_range();
        let (d0, d1) = self.involute_roll_range();
        let fillet = |beta: f64| {
            let c = self.fillet_point(beta);
            Node {
                p: c.p,
                n: c.normal,
            }
        };
        let involute = |d: f64| {
            let c = self.involute_point(d);
            Node {
                p: c.p,
                n: c.normal,
            }
        };
        let mirror = |v: &[Node]| -> Vec<Node> {
            v.iter()
                .rev()
                .map(|c| Node {
                    p: [-c.p[0], c.p[1]],
                    n: [-c.n[0], c.n[1]],
                })
                .collect()
        };
        let right_fillet = sample_curve(fillet, b0, b1, h);
        let right_involute = sample_curve(involute, d0, d1, h);
        let root_psi = right_fillet[0].p[0].atan2(right_fillet[0].p[1]);
        let tip_psi = right_involute[right_involute.len() - 1].p[0]
            .atan2(right_involute[right_involute.len() - 1].p[1]);
        let arc = |radius: f64, psi0: f64, psi1: f64| {
            sample_curve(|psi| circle_node(radius, psi), psi0, psi1, h)
        };
        let cell = [
            arc(r_f, tau / 2.0, root_psi),
            right_fillet.clone(),
            right_involute.clone(),
            arc(r_a, tip_psi, -tip_psi),
            mirror(&right_involute),
            mirror(&right_fillet),
            arc(r_f, -root_psi, -tau / 2.0),
        ];
        let mut pieces = Vec::with_capacity(cell.len() * count as usize);
        for j in first..first + count {
            let turn = j as f64 * tau;
            for piece in &cell {
                pieces.push(
                    piece
                        .iter()
                        .map(|c| Node {
                            p: rotate(c.p, turn),
                            n: rotate(c.n, turn),
                        })
                        .collect(),
                );
            }
        }
        let cuts = match teeth {
            Teeth::All => None,
            Teeth::Sector(_) => {
                let c0 = rotate([0.0, 1.0], (first as f64 - 0.5) * tau);
                let span = count as f64 * tau;
                Some((c0, rotate(c0, span), span))
            }
        };
        DenseOutline {
            pieces,
            closed: matches!(teeth, Teeth::All),
            cuts,
        }
    }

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
        let s_a = self.tip_thickness();
        let by_tip = ((s_a / dx - 1.0) / 2.0).floor().max(0.0) as usize;
        let by_rim = ((rim_depth / dx + 1e-9).floor() as usize).saturating_sub(1);
        if !graded && (spacings.len() > by_tip || spacings.len() > by_rim) {
            return Err(GearError::parameter(
                "layers",
                spacings.len().to_string(),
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
        let s_min = spacings.iter().cloned().fold(dx, f64::min);
        let h = s_min / SAMPLES_PER_SPACING;
        let outline = self.dense_outline(teeth, h);
        let nodes: Vec<Node> = outline.pieces.iter().flatten().copied().collect();
        let samples: Vec<[f64; 2]> = nodes.iter().map(|c| c.p).collect();
        let grid = Grid::new(&samples, dx);
        let nearest = NearestNode::new(&nodes, dx);
        let to_gear = |q: [f64; 2]| rotate(sub(q, pose.centre), -pose.rotation);
        let s_0 = spacings[0];
        // Pins in the gear frame, with their offsets onto layer 0.
        let pins: Vec<([f64; 2], Node)> = pins
            .iter()
            .filter_map(|&p| {
                let g = to_gear(p);
                let n = nodes[nearest.index(g)?].n;
                Some((
                    [g[0] - 0.5 * s_0 * n[0], g[1] - 0.5 * s_0 * n[1]],
                    Node { p: g, n },
                ))
            })
            .collect();

        // Depth of each layer's centre line; the uniform model keeps its exact (k + 1/2) dx.
        let depths: Vec<f64> = if graded {
            let mut above = 0.0;
            spacings
                .iter()
                .map(|&s| {
                    let d = above + 0.5 * s;
                    above += s;
                    d
                })
                .collect()
        } else {
            (0..spacings.len()).map(|k| (k as f64 + 0.5) * dx).collect()
        };
        let band_depth = if graded {
            spacings.iter().sum::<f64>()
        } else {
            spacings.len() as f64 * dx
        };
        let gap = FITTED_LATTICE_OFFSET * dx;
        let deepest = spacings.len() - 1;

        // (layer, curve of the layer, whether it closes, point, volume); curves numbered across layers.
        let mut layer_points: Vec<(usize, usize, bool, [f64; 2], f64)> = Vec::new();
        let mut curve_id = 0;
        for (k, (&d, &s)) in depths.iter().zip(spacings).enumerate() {
            let points = outline.offset(d, h);
            let keep: Vec<bool> = points
                .iter()
                .map(|&q| outline.in_wedge(q) && !grid.any_closer(q, d * (1.0 - 1e-9)))
                .collect();
            let mut curves = join_runs(&points, &keep, outline.closed, s);
            if k == 0 {
                pin_corners(&mut curves, &pins, s);
            }
            let thickness = if k == deepest { s + gap } else { s };
            for curve in curves {
                for (q, share) in place(&curve, s) {
                    let volume = if graded { thickness * share } else { dx * dx };
                    layer_points.push((k, curve_id, curve.closed, q, volume));
                }
                curve_id += 1;
            }
        }

        let r_f = self.root_radius();
        let r_hold = r_f - rim_depth + hold_depth;
        let keep_from = band_depth + gap;
        let band = r_f - (band_depth + 2.0 * dx);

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
        let region = |radius: f64| {
            if radius > r_f {
                Region::Tooth
            } else if radius < r_hold {
                Region::RimCut
            } else {
                Region::Rim
            }
        };
        let mut lines: Vec<(usize, SurfaceLine)> = Vec::new();
        for &(k, curve, closed, q, volume) in &layer_points {
            if !taken.admit(q, spacings[k]) {
                continue;
            }
            if k == 0 {
                let foot = match pins
                    .iter()
                    .find(|(offset, _)| dist(*offset, q) < 1e-9 * s_0)
                {
                    Some((_, pin)) => *pin,
                    None => nearest.foot(q),
                };
                if lines.last().map(|l| l.0) != Some(curve) {
                    lines.push((
                        curve,
                        SurfaceLine {
                            particles: Vec::new(),
                            points: Vec::new(),
                            normals: Vec::new(),
                            closed,
                        },
                    ));
                }
                let line = &mut lines.last_mut().expect("a line").1;
                line.particles.push(out.positions.len());
                line.points.push(pose.apply(foot.p));
                line.normals.push(pose.apply_vector(foot.n));
            }
            out.positions.push(pose.apply(q));
            out.region.push(region(q[0].hypot(q[1])));
            out.on_surface
                .push(k == 0 || outline.cut_distance(q) < 0.8 * spacings[k]);
            out.volumes.push(volume);
            out.spacings.push(spacings[k]);
        }
        for (idx, &placed) in lattice.positions.iter().enumerate() {
            let q = to_gear(placed);
            let radius = q[0].hypot(q[1]);
            if radius >= r_f - keep_from && grid.any_closer(q, keep_from) {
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
        out.surface_lines = lines.into_iter().map(|(_, l)| l).collect();
        Ok(out)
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

/// The particles admitted so far, bucketed by cell, for the least-distance rule of the fitted models: a new
/// particle of spacing s is refused when an earlier one of spacing s' lies closer than
/// [`FITTED_MIN_DISTANCE`] min(s, s').
struct Taken {
    cell: f64,
    /// Per cell: the particles admitted, each with its spacing.
    buckets: HashMap<(i64, i64), Vec<SpacedPoint>>,
}

/// A point and the particle spacing there.
type SpacedPoint = ([f64; 2], f64);

impl Taken {
    /// `cell`: [`FITTED_MIN_DISTANCE`] times the smallest spacing of the model.
    fn new(cell: f64) -> Self {
        Taken {
            cell,
            buckets: HashMap::new(),
        }
    }

    fn admit(&mut self, q: [f64; 2], spacing: f64) -> bool {
        let key = (
            (q[0] / self.cell).floor() as i64,
            (q[1] / self.cell).floor() as i64,
        );
        let reach = ((FITTED_MIN_DISTANCE * spacing / self.cell).ceil() as i64).max(1);
        for ix in key.0 - reach..=key.0 + reach {
            for iy in key.1 - reach..=key.1 + reach {
                if let Some(v) = self.buckets.get(&(ix, iy)) {
                    if v.iter()
                        .any(|&(p, s)| dist(p, q) < FITTED_MIN_DISTANCE * s.min(spacing))
                    {
                        return false;
                    }
                }
            }
        }
        self.buckets.entry(key).or_default().push((q, spacing));
        true
    }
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

/// The dense outline samples bucketed by cell, for the sample nearest to a point.
struct NearestNode<'a> {
    nodes: &'a [Node],
    cell: f64,
    buckets: HashMap<(i64, i64), Vec<usize>>,
}

impl<'a> NearestNode<'a> {
    fn new(nodes: &'a [Node], cell: f64) -> Self {
        let mut buckets: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        for (i, n) in nodes.iter().enumerate() {
            buckets
                .entry((
                    (n.p[0] / cell).floor() as i64,
                    (n.p[1] / cell).floor() as i64,
                ))
                .or_default()
                .push(i);
        }
        NearestNode {
            nodes,
            cell,
            buckets,
        }
    }

    /// Index of the sample nearest to `q` (searching rings of cells outwards until one is found and the ring
    /// beyond cannot hold a nearer one); `None` if no sample lies within 64 cells.
    fn index(&self, q: [f64; 2]) -> Option<usize> {
        let key = (
            (q[0] / self.cell).floor() as i64,
            (q[1] / self.cell).floor() as i64,
        );
        let mut best = (usize::MAX, f64::INFINITY);
        for ring in 0i64..64 {
            for ix in key.0 - ring..=key.0 + ring {
                for iy in key.1 - ring..=key.1 + ring {
                    if (ix - key.0).abs() != ring && (iy - key.1).abs() != ring {
                        continue;
                    }
                    for &i in self
                        .buckets
                        .get(&(ix, iy))
                        .map_or(&[][..], |v| v.as_slice())
                    {
                        let d = dist(self.nodes[i].p, q);
                        if d < best.1 || (d == best.1 && i < best.0) {
                            best = (i, d);
                        }
                    }
                }
            }
            if best.0 != usize::MAX && best.1 <= ring as f64 * self.cell {
                break;
            }
        }
        (best.0 != usize::MAX).then_some(best.0)
    }

    /// The foot of `q` on the outline: its projection on the nearest of the sample segments around the nearest
    /// sample (two on either side, so that a corner, where two pieces share a point, is seen from both), with the
    /// normal interpolated along that segment. `q` itself with a zero normal (refused by the solver) if no sample
    /// is near.
    fn foot(&self, q: [f64; 2]) -> Node {
        let Some(s) = self.index(q) else {
            return Node { p: q, n: [0.0; 2] };
        };
        let mut best = (f64::INFINITY, self.nodes[s]);
        let last = self.nodes.len() - 1;
        for k in s.saturating_sub(2)..(s + 2).min(last) {
            let (a, b) = (self.nodes[k], self.nodes[k + 1]);
            let t = sub(b.p, a.p);
            let l2 = dot(t, t);
            if l2 == 0.0 {
                continue;
            }
            let w = (dot(sub(q, a.p), t) / l2).clamp(0.0, 1.0);
            let p = [a.p[0] + w * t[0], a.p[1] + w * t[1]];
            let d = dist(p, q);
            if d < best.0 {
                let n = [
                    (1.0 - w) * a.n[0] + w * b.n[0],
                    (1.0 - w) * a.n[1] + w * b.n[1],
                ];
                let len = n[0].hypot(n[1]);
                best = (
                    d,
                    Node {
                        p,
                        n: [n[0] / len, n[1] / len],
                    },
                );
            }
        }
        best.1
    }
}
