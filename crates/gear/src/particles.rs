//! Plane particle models of gears: a square lattice clipped to an outline ([`crate::solid`] extrudes them to 3D).

use crate::error::{metres, mm, GearError};
use crate::gear::Gear;
use crate::outline::Teeth;
use crate::pair::Pose;

/// Most particles one model may hold; finer spacings are refused (naming `spacing`) rather than exhausting memory.
pub const MAX_PARTICLES: usize = 60_000_000;

/// Least number of particles across the tip land (tip thickness / spacing).
pub const MIN_PARTICLES_ACROSS_TIP: f64 = 4.0;

/// The part of a gear a particle belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Region {
    /// Outside the root circle: the teeth.
    Tooth,
    /// Between the held layers and the root circle.
    Rim,
    /// Within the hold depth of the inner rim boundary: the layers a driven gear is held by (Imin & Geni 2014,
    /// eq. 12).
    RimCut,
}

impl Region {
    /// A small integer code for file formats: Tooth 0, Rim 1, RimCut 2.
    pub fn code(self) -> i32 {
        match self {
            Region::Tooth => 0,
            Region::Rim => 1,
            Region::RimCut => 2,
        }
    }
}

/// A plane particle model of a gear (or part of one), placed by a pose.
#[derive(Debug, Clone, PartialEq)]
pub struct GearParticles {
    /// Particle centres, metres, in the frame the pose maps to.
    pub positions: Vec<[f64; 2]>,
    /// Region of each particle.
    pub region: Vec<Region>,
    /// Whether a particle lacks one of its four lattice neighbours (it lies on the surface).
    pub on_surface: Vec<bool>,
    /// Area per particle dx^2, m^2 (the volume per unit thickness).
    pub volume_per_particle: f64,
    /// Lattice spacing dx, metres.
    pub spacing: f64,
    /// Area of each particle, m^2: `volume_per_particle` for the lattice and the uniform fitted models, the
    /// particle's piece of its layer's band for a graded one ([`Gear::particles_graded`]).
    pub volumes: Vec<f64>,
    /// Local spacing of each particle, metres: `spacing` except in the finer layers of a graded model.
    pub spacings: Vec<f64>,
    /// The contact surface through the outermost particles of a surface-fitted model (empty for a lattice
    /// model): polylines on the exact outline, counter-clockwise (the gear on their left).
    pub surface_lines: Vec<SurfaceLine>,
}

/// A polyline on a gear's exact outline, one vertex per particle of the outermost fitted layer: the outline
/// point beside the particle (the foot of its offset) and the outward normal there, placed frame.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceLine {
    /// Index of each vertex's particle in [`GearParticles::positions`].
    pub particles: Vec<usize>,
    /// The vertices: points of the exact outline, metres.
    pub points: Vec<[f64; 2]>,
    /// Outward unit normal of the outline at each vertex.
    pub normals: Vec<[f64; 2]>,
    /// The line closes on itself (a whole gear).
    pub closed: bool,
}

impl Gear {
    /// Particles of a square lattice of spacing `dx` inside the outline of `teeth` (rim `rim_depth` below the root
    /// circle) placed by `pose`.
    ///
    /// The lattice is aligned with the axes of the placed frame and has a node at the placed gear centre:
    /// nodes pose.centre + (i dx, j dx). A node is inside by the even-odd rule of [`crate::polygon::contains`]. Order: by row j, then by column i, both rising.
    /// Regions by the distance from the centre: Tooth beyond r_f, RimCut below r_i + `hold_depth` (r_i = r_f -
    /// rim depth), Rim between.
    ///
    /// Refused: a spacing leaving fewer than [`MIN_PARTICLES_ACROSS_TIP`] particles across the tip land, or more
    /// than [`MAX_PARTICLES`] particles; a hold depth outside 0..=rim depth; what [`Gear::outline`] refuses.
    pub fn particles(
        &self,
        teeth: Teeth,
        rim_depth: f64,
        hold_depth: f64,
        dx: f64,
        pose: &Pose,
    ) -> Result<GearParticles, GearError> {
        let s_a = self.tip_thickness();
        let most = s_a / MIN_PARTICLES_ACROSS_TIP;
        if !(dx.is_finite() && dx > 0.0 && dx <= most) {
            return Err(GearError::parameter(
                "spacing",
                metres(dx),
                format!(
                    "the tip land ({}) needs at least {} particles across; at most {}",
                    mm(s_a),
                    MIN_PARTICLES_ACROSS_TIP,
                    mm(most)
                ),
            ));
        }
        if !(hold_depth.is_finite() && hold_depth >= 0.0 && hold_depth <= rim_depth) {
            return Err(GearError::parameter(
                "hold_depth",
                metres(hold_depth),
                format!("must be between 0 and the rim depth {}", mm(rim_depth)),
            ));
        }
        let outline = self.outline(teeth, rim_depth)?;
        let estimate = outline.area() / (dx * dx);
        if estimate > MAX_PARTICLES as f64 {
            return Err(GearError::parameter(
                "spacing",
                metres(dx),
                format!(
                    "about {estimate:.3e} particles, more than {MAX_PARTICLES}; at least {}",
                    mm((outline.area() / MAX_PARTICLES as f64).sqrt())
                ),
            ));
        }
        let placed = outline.transformed(pose);
        let mut rings = vec![placed.outer.as_slice()];
        if let Some(b) = &placed.bore {
            rings.push(b.as_slice());
        }
        let rows = lattice_rows(&rings, pose.centre, dx);
        let r_f = self.root_radius();
        let r_hold = outline.inner_radius + hold_depth;
        let member = |j: i64, i: i64| -> bool {
            rows.binary_search_by(|row| row.j.cmp(&j)).is_ok_and(|k| {
                let spans = &rows[k].spans;
                let at = spans.partition_point(|s| s.1 < i);
                at < spans.len() && spans[at].0 <= i
            })
        };
        let mut out = GearParticles {
            positions: Vec::with_capacity(estimate as usize + 16),
            region: Vec::new(),
            on_surface: Vec::new(),
            volume_per_particle: dx * dx,
            spacing: dx,
            volumes: Vec::new(),
            spacings: Vec::new(),
            surface_lines: Vec::new(),
        };
        for row in &rows {
            for &(i0, i1) in &row.spans {
                for i in i0..=i1 {
                    let (x, y) = (i as f64 * dx, row.j as f64 * dx);
                    let radius = x.hypot(y);
                    out.positions.push([pose.centre[0] + x, pose.centre[1] + y]);
                    out.region.push(if radius > r_f {
                        Region::Tooth
                    } else if radius < r_hold {
                        Region::RimCut
                    } else {
                        Region::Rim
                    });
                    let inner = i > i0 && i < i1 && member(row.j - 1, i) && member(row.j + 1, i);
                    out.on_surface.push(!inner);
                }
            }
        }
        out.volumes = vec![dx * dx; out.positions.len()];
        out.spacings = vec![dx; out.positions.len()];
        Ok(out)
    }
}

/// One lattice row: its index and its runs of inside nodes [i0, i1] (inclusive, rising, disjoint).
struct Row {
    j: i64,
    spans: Vec<(i64, i64)>,
}

/// Scan-line fill: every edge gives its crossing with each lattice row y_j = c_y + j dx it spans (half-open in y),
/// the sorted crossings x_0 <= x_1 <= ... of a row pair up, and a node x_i = c_x + i dx is inside when an odd
/// number of crossings lie strictly to its right, i.e. x_2k <= x_i < x_2k+1 (the rule of [`crate::polygon::contains`]).
/// Cost O(edges + crossings + nodes).
fn lattice_rows(rings: &[&[[f64; 2]]], centre: [f64; 2], dx: f64) -> Vec<Row> {
    let mut crossings: std::collections::BTreeMap<i64, Vec<f64>> =
        std::collections::BTreeMap::new();
    for ring in rings {
        let n = ring.len();
        for k in 0..n {
            let (a, b) = (ring[k], ring[(k + 1) % n]);
            let (ya, yb) = ((a[1] - centre[1]) / dx, (b[1] - centre[1]) / dx);
            if ya == yb {
                continue;
            }
            let (lo, hi) = (ya.min(yb), ya.max(yb));
            let j0 = lo.ceil() as i64;
            let j1 = (hi.ceil() as i64) - 1;
            for j in j0..=j1 {
                let t = (j as f64 - ya) / (yb - ya);
                let x = (a[0] - centre[0]) / dx
                    + t * ((b[0] - centre[0]) / dx - (a[0] - centre[0]) / dx);
                crossings.entry(j).or_default().push(x);
            }
        }
    }
    let mut rows = Vec::with_capacity(crossings.len());
    for (j, mut xs) in crossings {
        xs.sort_by(f64::total_cmp);
        let mut spans = Vec::new();
        for pair in xs.chunks_exact(2) {
            let (i0, i1) = (pair[0].ceil() as i64, pair[1].ceil() as i64 - 1);
            if i1 >= i0 {
                spans.push((i0, i1));
            }
        }
        if !spans.is_empty() {
            rows.push(Row { j, spans });
        }
    }
    rows
}
