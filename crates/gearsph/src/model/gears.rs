//! The gear pair of a model: the pair from the geometry crate, its two gears as particle bodies (surface-fitted
//! or lattice, extruded in 3D), the driver's initial spin, the driven gear's held rim, each gear's hub on its
//! axis, and what the outputs need (the driven flank line, the root fillets).

use super::solid_gears::{solid, GearBodyParticles};
use super::{material, vector};
use crate::case::{
    AxisSpec, Case, ContactPointChoice, DrivenFixed, GearPairSpec, Inertia, TeethModelled,
};
use crate::{AppError, AppResult};
use sph::equations::surface_contact::SurfaceChain;
use sph::motion::HubSetup;
use sph::{BodySetup, ElasticMaterial};

/// The gear pair of a model: geometry, placement and the driven flank line for the tooth-profile stress.
#[derive(Debug, Clone)]
pub struct GearModel {
    /// The pair in mesh.
    pub pair: gear::GearPair,
    /// Where the gears are.
    pub placement: gear::Placement,
    /// Driver angular velocity (signed, counter-clockwise positive), rad/s.
    pub driver_omega: f64,
    /// Points along the driven tooth's contact flank, root to tip, in the placement frame (paper Fig. 10).
    pub driven_flank: Vec<gear::FlankPoint>,
    /// Particles held at the driven gear's rim cut.
    pub held_particles: usize,
    /// The surface particles of each gear's root fillets (driver, driven), as indices into its body's positions:
    /// the root stress is the largest maximum principal stress among them.
    pub fillets: [Vec<usize>; 2],
    /// Each gear's hub on its axis (driver, driven), if it is on one.
    pub hubs: [Option<GearHub>; 2],
    /// The face width and its layers in 3D (`None` in 2D).
    pub face: Option<FaceSlices>,
}

/// The face width of a 3D gear pair and the layers across it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceSlices {
    /// Face width, m.
    pub width: f64,
    /// Particle layers across it.
    pub layers: usize,
}

/// What the outputs need of a gear on its axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearHub {
    /// The gear's sense of rotation about +z (+1 counter-clockwise): angles, speeds and torques are reported in
    /// it.
    pub sense: f64,
    /// Base radius r_b, m (the transmission error is measured along the line of action).
    pub base_radius: f64,
    /// Moment of inertia of the whole rotating assembly about the axis, kg m^2 (per metre in 2D).
    pub inertia: f64,
}

/// The gear pair of a case, as the geometry crate makes it.
pub fn gear_pair(gp: &GearPairSpec) -> AppResult<(gear::GearPair, gear::Placement)> {
    let rack = gear::BasicRack {
        addendum: gp.addendum,
        dedendum: gp.dedendum,
        root_radius: gp.root_radius,
    };
    let spec = |teeth: u32, x: f64| {
        let mut s = gear::GearSpec::new(gp.module, teeth)
            .with_profile_shift(x)
            .with_pressure_angle_deg(gp.pressure_angle_deg);
        s.rack = rack;
        s
    };
    let g1 = gear::Gear::new(spec(gp.driver.teeth, gp.driver.profile_shift))
        .map_err(with_key("gear_pair.driver"))?;
    let g2 = gear::Gear::new(spec(gp.driven.teeth, gp.driven.profile_shift))
        .map_err(with_key("gear_pair.driven"))?;
    let pair = gear::GearPair::new(
        g1,
        g2,
        gear::PairSpec {
            centre_distance: None,
            backlash: gp.backlash,
        },
    )
    .map_err(with_key("gear_pair"))?;
    let contact = match gp.contact {
        ContactPointChoice::Pitch => gear::ContactPoint::Pitch,
        ContactPointChoice::RollAngleDeg(deg) => gear::ContactPoint::RollAngle(deg.to_radians()),
    };
    let placement = pair
        .place(contact, gp.initial_gap)
        .map_err(with_key("gear_pair.contact"))?;
    Ok((pair, placement))
}

/// Maps a geometry error to the case key it concerns.
fn with_key(key: &'static str) -> impl Fn(gear::GearError) -> AppError {
    move |e: gear::GearError| AppError::gear(key, e)
}

/// The two gear bodies of a case (driver, driven) and the gear model.
pub(super) fn gear_bodies<const D: usize>(
    case: &Case,
    gp: &GearPairSpec,
) -> AppResult<(BodySetup<D>, BodySetup<D>, GearModel)> {
    let dx = case.discretization.spacing;
    let mat = material(case, &gp.material, "gear_pair.material")?;
    let pm = PairModel::new(gp, dx)?;
    let surface_dx = case.discretization.surface_spacing();
    let [p1, p2] = pm.particles(case)?;
    let omega = pm.placement.driver_spin * gp.driver_angular_velocity();
    let spin = Spin {
        omega,
        centre: pm.placement.driver.centre,
    };
    let held = held_at_rim(gp, &p2);
    let held_count = held.iter().filter(|&&h| h).count();
    let outlines = pm.placed_outlines()?;
    let (mut driver, mut driven) =
        gear_body_pair::<D>(case, gp, mat, [&p1, &p2], &outlines, held, &spin)?;
    if D == 3 {
        super::faces::face_width_effects(gp, &pm.placement, &mut driver, &mut driven);
    }
    let flank = pm.driven_flank(dx, surface_dx);
    let fillets = pm.fillets([&p1, &p2], [driver.positions.len(), driven.positions.len()]);
    // The driver's sense of rotation: +1 counter-clockwise. Its torque drives that way; the driven gear turns the
    // other way and its load torque resists that, so both torques point along `sense` about +z.
    let sense = if omega != 0.0 {
        omega.signum()
    } else {
        pm.placement.driver_spin
    };
    let drive = HubDrive {
        omega,
        sense,
        density: mat.density,
        depth: if D == 2 { 1.0 } else { gp.face_width },
    };
    let mut hubs = [None, None];
    for (k, (body, plane)) in [(&mut driver, &p1), (&mut driven, &p2)]
        .into_iter()
        .enumerate()
    {
        if let Some(axis) = pm.on_axis[k] {
            hubs[k] = Some(pm.mount_hub(k, axis, body, plane, &drive)?);
        }
    }
    let gm = GearModel {
        pair: pm.pair,
        placement: pm.placement,
        driver_omega: omega,
        driven_flank: flank,
        held_particles: held_count,
        fillets,
        hubs,
        face: (D == 3).then(|| FaceSlices {
            width: gp.face_width,
            layers: driven.positions.len() / p2.positions.len().max(1),
        }),
    };
    Ok((driver, driven, gm))
}

/// The gear pair being modelled: the case's pair, its geometry and placement, the teeth modelled, and how deep
/// each gear (driver, driven) is modelled and held.
struct PairModel<'a> {
    gp: &'a GearPairSpec,
    pair: gear::GearPair,
    placement: gear::Placement,
    teeth: gear::Teeth,
    /// Each gear's axis, if it is on one.
    on_axis: [Option<AxisSpec>; 2],
    /// Depth of the model below the root circle, m.
    rims: [f64; 2],
    /// Depth of the held layer (the driven rim's) or the hub ring, m.
    holds: [f64; 2],
}

impl<'a> PairModel<'a> {
    fn new(gp: &'a GearPairSpec, dx: f64) -> AppResult<Self> {
        let (pair, placement) = gear_pair(gp)?;
        let teeth = match gp.teeth {
            TeethModelled::Count(k) => gear::Teeth::Sector(k),
            TeethModelled::All => gear::Teeth::All,
        };
        let on_axis = [gp.driver_axis(), gp.driven_axis()];
        // A gear on its axis is modelled from its bore; one held at its rim (or free) from `rim` below its root.
        let rims = [
            rim_depth_of(gp, pair.driver(), on_axis[0].is_some(), dx)?,
            rim_depth_of(gp, pair.driven(), on_axis[1].is_some(), dx)?,
        ];
        let holds = [
            if on_axis[0].is_some() {
                (gp.hold_depth * dx).min(rims[0])
            } else {
                0.0
            },
            (gp.hold_depth * dx).min(rims[1]),
        ];
        Ok(PairModel {
            gp,
            pair,
            placement,
            teeth,
            on_axis,
            rims,
            holds,
        })
    }

    /// The plane particle models of the driver and the driven gear, each pinned at its contact point.
    fn particles(&self, case: &Case) -> AppResult<[gear::GearParticles; 2]> {
        let dx = case.discretization.spacing;
        let layers = self.gp.surface_layers as usize;
        let surface_dx = case.discretization.surface_spacing();
        let (pin1, pin2) = contact_pins(&self.pair, &self.placement, self.gp.initial_gap);
        let p1 = self
            .pair
            .driver()
            .particles_graded(
                self.teeth,
                self.rims[0],
                self.holds[0],
                dx,
                &self.placement.driver,
                surface_dx,
                case.discretization.grading,
                layers,
                &[pin1],
            )
            .map_err(with_key("gear_pair.driver"))?;
        let p2 = self
            .pair
            .driven()
            .particles_graded(
                self.teeth,
                self.rims[1],
                self.holds[1],
                dx,
                &self.placement.driven,
                surface_dx,
                case.discretization.grading,
                layers,
                &[pin2],
            )
            .map_err(with_key("gear_pair.driven"))?;
        Ok([p1, p2])
    }

    /// The outline of each gear's model (the teeth modelled, to the depth modelled), placement frame.
    fn placed_outlines(&self) -> AppResult<[gear::Outline; 2]> {
        let outline = |k: usize| -> AppResult<gear::Outline> {
            let (g, pose, key) = match k {
                0 => (
                    self.pair.driver(),
                    &self.placement.driver,
                    "gear_pair.driver",
                ),
                _ => (
                    self.pair.driven(),
                    &self.placement.driven,
                    "gear_pair.driven",
                ),
            };
            Ok(g.outline(self.teeth, self.rims[k])
                .map_err(with_key(key))?
                .transformed(pose))
        };
        Ok([outline(0)?, outline(1)?])
    }

    /// Points along the driven tooth's contact flank, placement frame: through the outermost particles (half a
    /// surface spacing inside), sampled finer than they are spaced.
    fn driven_flank(&self, dx: f64, surface_dx: f64) -> Vec<gear::FlankPoint> {
        let placement = &self.placement;
        self.pair
            .driven()
            .flank_line(
                placement.driven_flank,
                (200.0 * dx / surface_dx).ceil() as usize,
                0.5 * surface_dx,
            )
            .into_iter()
            .map(|f| gear::FlankPoint {
                point: placement.driven.apply(f.point),
                surface: placement.driven.apply(f.surface),
                normal: placement.driven.apply_vector(f.normal),
                tangent: placement.driven.apply_vector(f.tangent),
                ..f
            })
            .collect()
    }

    /// The root-fillet particles of each gear as indices into its body of `totals` particles; in 3D every layer
    /// of the extrusion repeats the plane model's particles.
    fn fillets(&self, planes: [&gear::GearParticles; 2], totals: [usize; 2]) -> [Vec<usize>; 2] {
        let plane_fillets = [
            fillet_particles(
                self.pair.driver(),
                planes[0],
                &self.placement.driver,
                self.teeth,
            ),
            fillet_particles(
                self.pair.driven(),
                planes[1],
                &self.placement.driven,
                self.teeth,
            ),
        ];
        let (n1, n2) = (planes[0].positions.len(), planes[1].positions.len());
        let extruded = |plane: &[usize], n: usize, total: usize| -> Vec<usize> {
            (0..total / n.max(1))
                .flat_map(|layer| plane.iter().map(move |&k| layer * n + k))
                .collect()
        };
        [
            extruded(&plane_fillets[0], n1, totals[0]),
            extruded(&plane_fillets[1], n2, totals[1]),
        ]
    }

    /// Puts gear `k` (0 driver, 1 driven) on its axis: the hub ring and the inertia the particles lack.
    fn mount_hub<const D: usize>(
        &self,
        k: usize,
        axis: AxisSpec,
        body: &mut BodySetup<D>,
        plane: &gear::GearParticles,
        drive: &HubDrive,
    ) -> AppResult<GearHub> {
        let g = if k == 0 {
            self.pair.driver()
        } else {
            self.pair.driven()
        };
        let centres = [self.placement.driver.centre, self.placement.driven.centre];
        let (total, own, added) = self.hub_inertia(k, axis, body, drive)?;
        // The hub: the bore ring and, for a sector, its radial cut faces, as deep. The cuts are held to the hub
        // because the rim beyond them, left out of the model, would hold them; a free cut turns a sector into a
        // wedge clamped at a short arc of the bore, several times softer than the gear.
        let cuts = sector_cuts(g, self.teeth);
        let pose = [&self.placement.driver, &self.placement.driven][k];
        let members: Vec<bool> = plane
            .region
            .iter()
            .zip(&plane.positions)
            .map(|(r, x)| {
                *r == gear::Region::RimCut || cut_distance(cuts, pose, *x) < self.holds[k]
            })
            .collect();
        let layers = body.positions.len() / plane.positions.len().max(1);
        let torque = drive.sense * axis.torque;
        body.hub = Some(HubSetup {
            members: (0..layers).flat_map(|_| members.iter().copied()).collect(),
            centre: vector::<D>(&centres[k]),
            added_inertia: added,
            torque,
            angular_velocity: if k == 0 { drive.omega } else { 0.0 },
            locked: false,
        });
        Ok(GearHub {
            sense: if k == 0 { drive.sense } else { -drive.sense },
            base_radius: g.base_radius(),
            inertia: total.max(own),
        })
    }

    /// The moment of inertia of gear `k` on its axis (the whole gear's own, or the case's), that of its modelled
    /// particles, and what the hub adds to them: (total, own, added).
    fn hub_inertia<const D: usize>(
        &self,
        k: usize,
        axis: AxisSpec,
        body: &BodySetup<D>,
        drive: &HubDrive,
    ) -> AppResult<(f64, f64, f64)> {
        let g = if k == 0 {
            self.pair.driver()
        } else {
            self.pair.driven()
        };
        let centres = [self.placement.driver.centre, self.placement.driven.centre];
        let density = drive.density;
        let key = ["gear_pair.driver.inertia", "gear_pair.driven.inertia"][k];
        let own: f64 = body
            .positions
            .iter()
            .enumerate()
            .map(|(i, x)| {
                let v = body
                    .particle_volumes
                    .get(i)
                    .copied()
                    .unwrap_or(body.particle_volume);
                density * v * ((x[0] - centres[k][0]).powi(2) + (x[1] - centres[k][1]).powi(2))
            })
            .sum();
        let total = match axis.inertia {
            Inertia::Gear => {
                let whole = g
                    .outline(gear::Teeth::All, self.rims[k])
                    .map_err(with_key(key))?;
                density * drive.depth * whole.polar_moment()
            }
            Inertia::Value(j) => j,
        };
        // A whole gear's particles carry its inertia themselves, to the lattice's accuracy.
        let added = match axis.inertia {
            Inertia::Gear => (total - own).max(0.0),
            Inertia::Value(j) if j >= own => j - own,
            Inertia::Value(j) => {
                return Err(AppError::bad_input(format!(
                    "{key} = {j}: below the modelled particles' own moment of inertia {own:.6e} kg m^2{}; give                      the whole rotating assembly's, or \"gear\"",
                    if D == 2 { " per metre" } else { "" }
                )))
            }
        };
        Ok((total, own, added))
    }
}

/// How the gears on their axes are driven: the driver's angular velocity and sense of rotation, and what their
/// inertia is made of (density, and the face width in 3D; 1 per metre in 2D).
struct HubDrive {
    omega: f64,
    sense: f64,
    density: f64,
    depth: f64,
}

/// The driver's initial rotation at `omega` about its centre (eq. 11).
struct Spin {
    omega: f64,
    centre: [f64; 2],
}

impl Spin {
    fn velocity(&self, p: &[f64; 2]) -> [f64; 2] {
        let (omega, centre) = (self.omega, self.centre);
        [-omega * (p[1] - centre[1]), omega * (p[0] - centre[0])]
    }
}

/// Which particles of the driven gear's plane model are held: its rim cut, when it is held at the rim.
fn held_at_rim(gp: &GearPairSpec, p: &gear::GearParticles) -> Vec<bool> {
    p.region
        .iter()
        .map(|r| gp.driven.fixed == DrivenFixed::Rim && *r == gear::Region::RimCut)
        .collect()
}

/// A gear body from its particles; `spin`: the driver's initial rotation, `None` for a gear at rest.
fn gear_body<const D: usize>(
    name: &str,
    material: ElasticMaterial,
    particles: GearBodyParticles<D>,
    spin: Option<&Spin>,
    fixed: Vec<bool>,
) -> BodySetup<D> {
    let positions = particles.positions;
    let velocities = match spin {
        Some(spin) => positions
            .iter()
            .map(|x| vector::<D>(&spin.velocity(&[x[0], x[1]])))
            .collect(),
        None => Vec::new(),
    };
    let graded = particles.graded;
    BodySetup {
        name: name.to_string(),
        material,
        positions,
        particle_volume: particles.volume,
        particle_volumes: graded.map_or(Vec::new(), |p| p.volumes.clone()),
        particle_spacings: graded.map_or(Vec::new(), |p| p.spacings.clone()),
        velocities,
        fixed,
        held_along_z: Vec::new(),
        surface: particles.surface.to_vec(),
        contact_surface: particles.contact_surface,
        contact_mesh: particles.contact_mesh,
        hub: None,
    }
}

/// The driver and driven bodies from their plane models `planes`: as they are in 2D (with their contact
/// surfaces), extruded over the face width in 3D, with their triangulated contact surfaces for a contact that
/// needs fitted gears (`outlines`: the models' placed outlines). `held`: the driven plane model's held particles.
fn gear_body_pair<const D: usize>(
    case: &Case,
    gp: &GearPairSpec,
    mat: ElasticMaterial,
    planes: [&gear::GearParticles; 2],
    outlines: &[gear::Outline; 2],
    held: Vec<bool>,
    spin: &Spin,
) -> AppResult<(BodySetup<D>, BodySetup<D>)> {
    let [p1, p2] = planes;
    if D == 2 {
        let graded = case.discretization.is_graded();
        return Ok((
            gear_body("driver", mat, plane(p1, graded), Some(spin), Vec::new()),
            gear_body("driven", mat, plane(p2, graded), None, held),
        ));
    }
    let dx = case.discretization.spacing;
    let with_surface = case.solver.contact.row().fitted_gears;
    let extrude = |p: &gear::GearParticles, outline: &gear::Outline| {
        match with_surface {
            true => gear::extrude_fitted(p, gp.face_width, dx, outline),
            false => gear::extrude(p, gp.face_width, dx),
        }
        .map_err(|e| match e.name() {
            "surface_layers" => AppError::gear("gear_pair.surface_layers", e),
            _ => AppError::gear("gear_pair.face_width", e),
        })
    };
    let e1 = extrude(p1, &outlines[0])?;
    let e2 = extrude(p2, &outlines[1])?;
    let layers = e2.layers;
    let held2: Vec<bool> = (0..layers).flat_map(|_| held.iter().copied()).collect();
    Ok((
        gear_body("driver", mat, solid(&e1), Some(spin), Vec::new()),
        gear_body("driven", mat, solid(&e2), None, held2),
    ))
}

/// A 2D gear body's particles: the plane model with its contact surface, and its volumes and spacings when
/// `graded`.
fn plane<const D: usize>(p: &gear::GearParticles, graded: bool) -> GearBodyParticles<'_, D> {
    GearBodyParticles {
        positions: p.positions.iter().map(|x| vector::<D>(x)).collect(),
        volume: p.volume_per_particle,
        surface: &p.on_surface,
        contact_surface: gear_surface(p),
        contact_mesh: Vec::new(),
        graded: graded.then_some(p),
    }
}

/// The depth of a gear's model below its root circle: to the bore (`bore` times the reference radius) for a
/// gear on its axis, `rim` modules otherwise; the bore must leave room for the hub ring below the root circle.
pub(crate) fn rim_depth_of(
    gp: &GearPairSpec,
    g: &gear::Gear,
    on_axis: bool,
    dx: f64,
) -> AppResult<f64> {
    if !on_axis {
        return Ok(gp.rim * gp.module);
    }
    let bore = gp.bore * g.reference_radius();
    let depth = g.root_radius() - bore;
    let room = (gp.hold_depth + 2.0) * dx;
    if depth < room {
        return Err(AppError::bad_input(format!(
            "gear_pair.bore = {}: the bore radius {:.3} mm must lie at least {:.3} mm (the hub ring of hold_depth \
             = {} spacings and two more) inside the root circle, radius {:.3} mm; at most {:.4}",
            gp.bore,
            1e3 * bore,
            1e3 * room,
            gp.hold_depth,
            1e3 * g.root_radius(),
            (g.root_radius() - room) / g.reference_radius()
        )));
    }
    Ok(depth)
}

/// The angles (gear frame, counter-clockwise from tooth 0's axis) of a sector's radial cuts; `None` for a whole
/// gear.
fn sector_cuts(g: &gear::Gear, teeth: gear::Teeth) -> Option<(f64, f64)> {
    let tau = std::f64::consts::TAU / g.teeth() as f64;
    match teeth {
        gear::Teeth::All => None,
        gear::Teeth::Sector(k) => {
            let first = -(((k - 1) / 2) as f64);
            Some(((first - 0.5) * tau, (first - 0.5 + k as f64) * tau))
        }
    }
}

/// A placed point's radius and angle in its gear's frame (counter-clockwise from tooth 0's axis, +y).
fn gear_polar(pose: &gear::Pose, x: [f64; 2]) -> (f64, f64) {
    let (dx0, dy0) = (x[0] - pose.centre[0], x[1] - pose.centre[1]);
    let (s, c) = (-pose.rotation).sin_cos();
    let q = [c * dx0 - s * dy0, s * dx0 + c * dy0];
    (q[0].hypot(q[1]), (-q[0]).atan2(q[1]))
}

/// Distance of a placed point from the nearer radial cut of a sector (infinite for a whole gear), m.
fn cut_distance(cuts: Option<(f64, f64)>, pose: &gear::Pose, x: [f64; 2]) -> f64 {
    let (r, theta) = gear_polar(pose, x);
    cuts.map_or(f64::INFINITY, |(a, b)| (theta - a).min(b - theta) * r)
}

/// The surface particles of a gear's root fillets: on the surface, between a spacing below the root circle (the
/// root land's outer layer) and the form circle, and at least two spacings from a sector's radial cuts.
fn fillet_particles(
    g: &gear::Gear,
    p: &gear::GearParticles,
    pose: &gear::Pose,
    teeth: gear::Teeth,
) -> Vec<usize> {
    let dx = p.spacing;
    let (r_lo, r_hi) = (g.root_radius() - dx, g.form_radius());
    let cuts = sector_cuts(g, teeth);
    (0..p.positions.len())
        .filter(|&k| {
            if !p.on_surface[k] {
                return false;
            }
            let x = p.positions[k];
            let (r, _) = gear_polar(pose, x);
            (r_lo..=r_hi).contains(&r) && cut_distance(cuts, pose, x) >= 2.0 * dx
        })
        .collect()
}

/// The contact points of the placed pair on the driver's and the driven's outline (placement frame, before the
/// driver turns through `gap`): the driver's is the point of its flank that reaches the contact point after
/// turning on by gap / r_b1.
fn contact_pins(
    pair: &gear::GearPair,
    placement: &gear::Placement,
    gap: f64,
) -> ([f64; 2], [f64; 2]) {
    let c = placement.contact_point;
    let o = placement.driver.centre;
    let back = -placement.driver_spin * gap / pair.driver().base_radius();
    let (s, co) = back.sin_cos();
    let (x, y) = (c[0] - o[0], c[1] - o[1]);
    ([o[0] + co * x - s * y, o[1] + s * x + co * y], c)
}

/// The contact surface of a surface-fitted gear model: its outline polylines (empty for a lattice model).
fn gear_surface<const D: usize>(p: &gear::GearParticles) -> Vec<SurfaceChain<D>> {
    p.surface_lines
        .iter()
        .map(|line| SurfaceChain {
            particles: line.particles.clone(),
            offsets: line
                .particles
                .iter()
                .zip(&line.points)
                .map(|(&k, q)| vector::<D>(&[q[0] - p.positions[k][0], q[1] - p.positions[k][1]]))
                .collect(),
            normals: line.normals.iter().map(|n| vector::<D>(n)).collect(),
            closed: line.closed,
        })
        .collect()
}
