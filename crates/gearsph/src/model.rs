//! Building a model from a case: bodies as particles (gear pair from the geometry crate, simple shapes on a
//! lattice), initial and boundary conditions, probes, and the solver settings. One validated conversion.

mod faces;
mod gears;
mod solid_gears;

use crate::case::scheme::GearTouch;
pub use crate::case::scheme::{penalty_settings, surface_contact_settings};
use crate::case::{Case, Correction, FormulationChoice, ProbeFollow, StressRate};
use crate::{AppError, AppResult};
use sph::equations::artificial_stress::ArtificialStress;
use sph::equations::viscosity::ArtificialViscosity;
use sph::total_lagrangian::TlSettings;
use sph::{BodySetup, Contact, ElasticMaterial, SolverSettings, Vector};

use gears::gear_bodies;
pub(crate) use gears::rim_depth_of;
pub use gears::{gear_pair, FaceSlices, GearHub, GearModel};

/// A probe of a model: where it is and what it follows (`[[probe]]`).
#[derive(Debug, Clone, PartialEq)]
pub struct ProbePoint<const D: usize> {
    /// The `probe` column of probes.csv.
    pub name: String,
    /// The point in space, or the reference point of a probe that follows the material, m.
    pub position: Vector<D>,
    /// `None`: chosen at set-up ([`crate::probes`]).
    pub follow: Option<ProbeFollow>,
}

/// A model ready to be simulated in dimension `D`.
#[derive(Debug, Clone)]
pub struct Model<const D: usize> {
    /// Bodies (gear bodies are named `driver` and `driven`).
    pub bodies: Vec<BodySetup<D>>,
    /// Numerical settings.
    pub settings: SolverSettings,
    /// The total-Lagrangian settings when the case's formulation is `"total_lagrangian"` (`None`: the
    /// updated-Lagrangian solver).
    pub total_lagrangian: Option<TlSettings>,
    /// Probes, in file order.
    pub probes: Vec<ProbePoint<D>>,
    /// The gear pair, for gear cases.
    pub gear: Option<GearModel>,
}

impl<const D: usize> Model<D> {
    /// Total number of particles.
    pub fn particle_count(&self) -> usize {
        self.bodies.iter().map(|b| b.positions.len()).sum()
    }
}

fn material(case: &Case, name: &str, key: &str) -> AppResult<ElasticMaterial> {
    let m = case.material(name).ok_or_else(|| {
        AppError::bad_input(format!(
            "{key} = \"{name}\": no such material (define it in a [[material]] table)"
        ))
    })?;
    Ok(m.elastic())
}

/// The total-Lagrangian settings of a case, `None` for the updated-Lagrangian formulation.
pub fn total_lagrangian_settings(case: &Case) -> Option<TlSettings> {
    // A plane-strain gear pair is a slice of gears that go on along their axes: the end planes are joined.
    let periodic_along_z = case
        .gear_pair
        .as_ref()
        .filter(|g| case.dimension() == 3 && g.faces == crate::case::Faces::PlaneStrain)
        .map(|g| g.face_width);
    (case.solver.formulation == FormulationChoice::TotalLagrangian).then_some(TlSettings {
        hourglass: case.solver.hourglass,
        periodic_along_z,
    })
}

/// The contact between bodies of a case (`solver.contact`), as the scheme table builds it.
pub fn contact(case: &Case) -> Contact {
    case.solver.contact.contact(case)
}

/// Converts the case's numerical options into solver settings, the contact between bodies among them.
pub fn solver_settings(case: &Case) -> AppResult<SolverSettings> {
    let s = &case.solver;
    let d = &case.discretization;
    let av = s.artificial_viscosity;
    Ok(SolverSettings {
        spacing: d.spacing,
        smoothing_ratio: d.smoothing_ratio,
        contact_radius: d.contact_radius,
        cfl: s.cfl,
        stress_state: case.stress_state(),
        correction: s.correction == Correction::Cspm,
        jaumann: s.stress_rate == StressRate::Jaumann,
        viscosity: (av.alpha > 0.0 || av.beta > 0.0).then_some(ArtificialViscosity {
            alpha: av.alpha,
            beta: av.beta,
            epsilon: av.epsilon,
        }),
        artificial_stress: s.artificial_stress.map(|a| ArtificialStress {
            epsilon: a.epsilon,
            exponent: a.exponent,
        }),
        neighbour_skin: sph::solver::DEFAULT_NEIGHBOUR_SKIN,
        contact: contact(case),
    })
}

fn vector<const D: usize>(p: &[f64]) -> Vector<D> {
    Vector::<D>::from_fn(|k, _| p.get(k).copied().unwrap_or(0.0))
}

/// Builds the model of a case in dimension `D` (which must be the case's dimension).
pub fn build<const D: usize>(case: &Case) -> AppResult<Model<D>> {
    let settings = solver_settings(case)?;
    let dx = case.discretization.spacing;
    let mut bodies = Vec::new();
    let mut gear_model = None;
    if let Some(gp) = &case.gear_pair {
        let (mut driver, driven, gm) = gear_bodies::<D>(case, gp)?;
        let rb1 = gm.pair.driver().base_radius();
        let touch_at = match case.solver.contact.row().touch {
            GearTouch::KernelRadius => Some(Touch::KernelRadius),
            GearTouch::PenaltyDistance => Some(Touch::Distance(case.solver.penalty.distance * dx)),
            // The surfaces lie on the exact outlines, which the placement puts in touch (or `initial_gap` apart)
            // vertex to vertex at the contact point.
            GearTouch::ExactOutlines => None,
        };
        if let Some(touch_at) = touch_at {
            let touch = touching_rotation(
                &driver,
                &driven,
                &settings,
                touch_at,
                gm.placement.driver.centre,
                rb1,
            )?;
            // The placement's own gap is in the outline; at the particle level the flanks are put exactly in
            // touch and then opened by the case's gap along the line of action.
            let turn = touch - gm.placement.driver_spin * gp.initial_gap / rb1;
            rotate_body(
                &mut driver,
                gm.placement.driver.centre,
                turn,
                gm.driver_omega,
            );
        }
        bodies.push(driver);
        bodies.push(driven);
        gear_model = Some(gm);
    }
    for (k, b) in case.bodies.iter().enumerate() {
        bodies.push(simple_body::<D>(case, k, b, dx)?);
    }
    if bodies.is_empty() {
        return Err(AppError::bad_input(
            "the case holds no bodies: add [gear_pair] or [[body]] tables",
        ));
    }
    let probes = case
        .probes
        .iter()
        .map(|p| ProbePoint {
            name: p.name.clone(),
            position: vector::<D>(&p.position),
            follow: p.follow,
        })
        .collect();
    Ok(Model {
        bodies,
        settings,
        total_lagrangian: total_lagrangian_settings(case),
        probes,
        gear: gear_model,
    })
}

fn simple_body<const D: usize>(
    case: &Case,
    k: usize,
    b: &crate::case::BodySpec,
    dx: f64,
) -> AppResult<BodySetup<D>> {
    let key = format!("body[{k}]");
    let mat = material(case, &b.material, &format!("{key}.material"))?;
    let (lo, hi) = b.shape.bounding_box();
    let n: Vec<usize> = (0..D)
        .map(|a| ((hi[a] - lo[a]) / dx).round().max(1.0) as usize)
        .collect();
    // Lattice of cells of side dx filling the bounding box; the surfaces lie dx/2 outside the outer centres.
    let start: Vec<f64> = (0..D)
        .map(|a| 0.5 * (lo[a] + hi[a]) - 0.5 * (n[a] as f64 - 1.0) * dx)
        .collect();
    let total: usize = n.iter().product();
    let mut positions = Vec::new();
    for idx in 0..total {
        let mut rem = idx;
        let mut p = [0.0; 3];
        for a in 0..D {
            p[a] = start[a] + (rem % n[a]) as f64 * dx;
            rem /= n[a];
        }
        if b.shape.contains(p) {
            positions.push(p);
        }
    }
    if positions.len() < 4 {
        return Err(AppError::bad_input(format!(
            "{key}: discretization.spacing = {dx} leaves {} particles in body `{}`; use a finer spacing",
            positions.len(),
            b.name
        )));
    }
    let c = b.rotation_center;
    let w = b.angular_velocity;
    let velocities = positions
        .iter()
        .map(|p| {
            let r = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
            let spin = if D == 2 {
                [-w[2] * r[1], w[2] * r[0], 0.0]
            } else {
                [
                    w[1] * r[2] - w[2] * r[1],
                    w[2] * r[0] - w[0] * r[2],
                    w[0] * r[1] - w[1] * r[0],
                ]
            };
            let bending = b.cantilever_mode.map_or(0.0, |m| m.velocity_y(p[0]));
            vector::<D>(&[
                b.velocity[0] + spin[0],
                b.velocity[1] + spin[1] + bending,
                b.velocity[2] + spin[2],
            ])
        })
        .collect();
    let fixed = match &b.fixed {
        Some(f) => positions
            .iter()
            .map(|p| (0..D).all(|a| f.min[a] <= p[a] && p[a] <= f.max[a]))
            .collect(),
        None => Vec::new(),
    };
    let volume = dx.powi(D as i32);
    Ok(BodySetup {
        name: b.name.clone(),
        material: mat,
        positions: positions.iter().map(|p| vector::<D>(p)).collect(),
        particle_volume: volume,
        particle_volumes: Vec::new(),
        particle_spacings: Vec::new(),
        velocities,
        fixed,
        held_along_z: Vec::new(),
        surface: Vec::new(),
        contact_surface: crate::surfaces::shape_surface::<D>(&b.shape, &positions, dx),
        contact_mesh: Vec::new(),
        hub: None,
    })
}

/// Turns a body rigidly by `angle` (counter-clockwise, about the z axis through `centre`) and gives it the
/// velocity `omega x (x - centre)`.
fn rotate_body<const D: usize>(body: &mut BodySetup<D>, centre: [f64; 2], angle: f64, omega: f64) {
    let (s, c) = angle.sin_cos();
    for (x, v) in body.positions.iter_mut().zip(body.velocities.iter_mut()) {
        let (dx, dy) = (x[0] - centre[0], x[1] - centre[1]);
        x[0] = centre[0] + c * dx - s * dy;
        x[1] = centre[1] + s * dx + c * dy;
        v[0] = -omega * (x[1] - centre[1]);
        v[1] = omega * (x[0] - centre[0]);
    }
}

/// When two particles of different bodies are in contact.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Touch {
    /// The kernel-radius contact (eq. 13): the surface gap is below the contact radius.
    KernelRadius,
    /// The penalty contact: the particle centres are closer than this distance, m.
    Distance(f64),
}

/// The rotation of the driver (counter-clockwise, about its centre) at which its particles exactly touch the
/// driven gear's by the solver's own contact criterion `touch` (for the kernel radius: surface gap equal to
/// the contact radius for the closest pair, none below it; for the penalty contact: the closest pair of
/// particle centres at the contact distance).
///
/// Lattice-sampled flanks are rough at the scale of dx, so the outline's touching position leaves the particle
/// surfaces overlapping or apart by a fraction of dx; this puts them in touch, so that contact begins when the
/// case's initial gap has closed.
fn touching_rotation<const D: usize>(
    driver: &BodySetup<D>,
    driven: &BodySetup<D>,
    settings: &SolverSettings,
    touch: Touch,
    centre: [f64; 2],
    base_radius: f64,
) -> AppResult<f64> {
    use sph::equations::kernel_radius::surface_gap;
    let kernel_radius_settings = SolverSettings {
        contact: Contact::kernel_radius(),
        ..settings.clone()
    };
    let solver = sph::UpdatedLagrangianSolver::<sph::CubicSpline, D>::new(
        kernel_radius_settings,
        vec![driver.clone(), driven.clone()],
    )
    .map_err(AppError::Setup)?;
    let p = solver.particles();
    let radii = solver.radii();
    let dx = settings.spacing;
    let support = 2.0 * radii.h;
    let near = 4.0 * dx + support;
    // Candidate pairs: particles of the two gears within reach of each other around the contact.
    let grid = sph::neighbours::CellGrid::new(&p.position, near);
    let mut pairs = Vec::new();
    for i in (0..p.len()).filter(|&i| p.body[i] == 0) {
        grid.for_each_within(&p.position, p.position[i], near, |j| {
            if p.body[j] == 1 {
                pairs.push((i, j));
            }
        });
    }
    if pairs.is_empty() {
        return Err(AppError::bad_input(
            "gear_pair: the placed gears are more than a few spacings apart; cannot put the flanks in touch",
        ));
    }
    let turned = |v: &Vector<D>, angle: f64, about: bool| {
        let (s, c) = angle.sin_cos();
        let (ox, oy) = if about {
            (centre[0], centre[1])
        } else {
            (0.0, 0.0)
        };
        let mut out = *v;
        out[0] = ox + c * (v[0] - ox) - s * (v[1] - oy);
        out[1] = oy + s * (v[0] - ox) + c * (v[1] - oy);
        out
    };
    // Smallest margin (surface gap minus the contact radius, or distance minus the contact distance) over pairs
    // within the kernel support.
    let margin = |angle: f64| -> f64 {
        pairs
            .iter()
            .filter_map(|&(i, j)| {
                let xi = turned(&p.position[i], angle, true);
                let x_ij = xi - p.position[j];
                (x_ij.norm() < support).then(|| match touch {
                    Touch::KernelRadius => {
                        let ni = turned(&p.normal[i], angle, false);
                        surface_gap(&x_ij, &ni, &p.normal[j], p.depth[i], p.depth[j])
                            - radii.contact_cutoff
                    }
                    Touch::Distance(d) => x_ij.norm() - d,
                })
            })
            .fold(f64::INFINITY, f64::min)
    };
    let (mut open, mut closed) = (-3.0 * dx / base_radius, 3.0 * dx / base_radius);
    if margin(open) <= 0.0 || margin(closed) > 0.0 {
        return Err(AppError::bad_input(
            "gear_pair: could not find the driver rotation at which the particle flanks touch",
        ));
    }
    for _ in 0..60 {
        let mid = 0.5 * (open + closed);
        if margin(mid) > 0.0 {
            open = mid;
        } else {
            closed = mid;
        }
    }
    Ok(open)
}
