//! Building a model from a case: bodies as particles (gear pair from the geometry crate, simple shapes on a
//! lattice), initial and boundary conditions, probes, and the solver settings. One validated conversion.

use crate::case::{
    Case, ContactChoice, ContactPointChoice, Correction, DrivenFixed, FormulationChoice,
    GearPairSpec, Inertia, ProbeFollow, StressRate, TeethModelled,
};
use crate::{AppError, AppResult};
use sph::equations::artificial_stress::ArtificialStress;
use sph::equations::penalty::PenaltySettings;
use sph::equations::surface_contact::{SurfaceChain, SurfaceContactSettings};
use sph::equations::viscosity::ArtificialViscosity;
use sph::motion::HubSetup;
use sph::total_lagrangian::{TlContact, TlSettings};
use sph::{BodySetup, ElasticMaterial, SolverSettings, Vector};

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

/// The depth of a gear's model below its root circle: to the bore (`bore` times the reference radius) for a
/// gear on its axis, `rim` modules otherwise; the bore must leave room for the hub ring below the root circle.
fn rim_depth_of(gp: &GearPairSpec, g: &gear::Gear, on_axis: bool, dx: f64) -> AppResult<f64> {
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

/// The penalty contact of a case (`solver.penalty`); the modulus is filled in by the solvers from the bodies.
pub fn penalty_settings(case: &Case) -> PenaltySettings {
    let pc = &case.solver.penalty;
    PenaltySettings {
        stiffness_scale: pc.stiffness_scale,
        damping: pc.damping,
        distance: pc.distance,
        modulus: 0.0,
    }
}

/// The surface contact of a case (`solver.contact = "surface"`): stiffness scale and damping of
/// `solver.penalty`, `solver.friction`; the modulus and density are filled in by the solver from the bodies.
pub fn surface_contact_settings(case: &Case) -> SurfaceContactSettings {
    let pc = &case.solver.penalty;
    SurfaceContactSettings {
        stiffness_scale: pc.stiffness_scale,
        damping: pc.damping,
        friction: case.solver.friction,
        modulus: 0.0,
        density: 0.0,
    }
}

/// The total-Lagrangian settings of a case, `None` for the updated-Lagrangian formulation. The TL solver's
/// contact is the particle-pair penalty contact or the surface contact (a validated case with
/// `formulation = "total_lagrangian"` has one of them).
pub fn total_lagrangian_settings(case: &Case) -> Option<TlSettings> {
    (case.solver.formulation == FormulationChoice::TotalLagrangian).then(|| TlSettings {
        hourglass: case.solver.hourglass,
        contact: match case.solver.contact {
            ContactChoice::Surface => TlContact::Surface(surface_contact_settings(case)),
            _ => TlContact::Penalty(penalty_settings(case)),
        },
    })
}

/// Converts the case's numerical options into solver settings. `penalty` is set for the updated-Lagrangian
/// formulation with `contact = "penalty"`; the total-Lagrangian solver takes its contact from
/// [`total_lagrangian_settings`] and gets `penalty: None` here.
pub fn solver_settings(case: &Case) -> AppResult<SolverSettings> {
    let s = &case.solver;
    if s.formulation == FormulationChoice::TotalLagrangian
        && s.contact == ContactChoice::KernelRadius
    {
        return Err(AppError::bad_input(
            "solver.formulation = \"total_lagrangian\" with solver.contact = \"kernel_radius\": the \
             total-Lagrangian formulation's contact is \"penalty\"; set solver.contact = \"penalty\"",
        ));
    }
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
        penalty: (s.formulation == FormulationChoice::UpdatedLagrangian
            && s.contact == ContactChoice::Penalty)
            .then(|| penalty_settings(case)),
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
        let touch_at = match case.solver.contact {
            ContactChoice::KernelRadius => Some(Touch::KernelRadius),
            ContactChoice::Penalty => Some(Touch::Distance(case.solver.penalty.distance * dx)),
            // The surfaces lie on the exact outlines, which the placement puts in touch (or `initial_gap` apart)
            // vertex to vertex at the contact point.
            ContactChoice::Surface => None,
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
    let with_key = |key: &'static str| move |e: gear::GearError| AppError::gear(key, e);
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

fn gear_bodies<const D: usize>(
    case: &Case,
    gp: &GearPairSpec,
) -> AppResult<(BodySetup<D>, BodySetup<D>, GearModel)> {
    let dx = case.discretization.spacing;
    let mat = material(case, &gp.material, "gear_pair.material")?;
    let (pair, placement) = gear_pair(gp)?;
    let teeth = match gp.teeth {
        TeethModelled::Count(k) => gear::Teeth::Sector(k),
        TeethModelled::All => gear::Teeth::All,
    };
    let with_key = |key: &'static str| move |e: gear::GearError| AppError::gear(key, e);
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
    let layers = gp.surface_layers as usize;
    let surface_dx = case.discretization.surface_spacing();
    let (pin1, pin2) = contact_pins(&pair, &placement, gp.initial_gap);
    let p1 = pair
        .driver()
        .particles_graded(
            teeth,
            rims[0],
            holds[0],
            dx,
            &placement.driver,
            surface_dx,
            case.discretization.grading,
            layers,
            &[pin1],
        )
        .map_err(with_key("gear_pair.driver"))?;
    let p2 = pair
        .driven()
        .particles_graded(
            teeth,
            rims[1],
            holds[1],
            dx,
            &placement.driven,
            surface_dx,
            case.discretization.grading,
            layers,
            &[pin2],
        )
        .map_err(with_key("gear_pair.driven"))?;
    let omega = placement.driver_spin * gp.driver_angular_velocity();
    let centre = placement.driver.centre;
    let spin = |p: &[f64; 2]| [-omega * (p[1] - centre[1]), omega * (p[0] - centre[0])];
    let held = |p: &gear::GearParticles| -> Vec<bool> {
        p.region
            .iter()
            .map(|r| gp.driven.fixed == DrivenFixed::Rim && *r == gear::Region::RimCut)
            .collect()
    };
    let held_count = held(&p2).iter().filter(|&&h| h).count();
    // A gear body from its particle positions; the driver turns at omega about its centre (eq. 11).
    let body = |name: &str,
                positions: Vec<Vector<D>>,
                volume: f64,
                surface: &[bool],
                turning: bool,
                fixed: Vec<bool>,
                contact_surface: Vec<SurfaceChain<D>>,
                graded: Option<&gear::GearParticles>| {
        let velocities = if turning {
            positions
                .iter()
                .map(|x| vector::<D>(&spin(&[x[0], x[1]])))
                .collect()
        } else {
            Vec::new()
        };
        BodySetup {
            name: name.to_string(),
            material: mat,
            positions,
            particle_volume: volume,
            particle_volumes: graded.map_or(Vec::new(), |p| p.volumes.clone()),
            particle_spacings: graded.map_or(Vec::new(), |p| p.spacings.clone()),
            velocities,
            fixed,
            surface: surface.to_vec(),
            contact_surface,
            hub: None,
        }
    };
    let (mut driver, mut driven) = if D == 2 {
        let points = |p: &gear::GearParticles| p.positions.iter().map(|x| vector::<D>(x)).collect();
        let graded = case.discretization.is_graded();
        (
            body(
                "driver",
                points(&p1),
                p1.volume_per_particle,
                &p1.on_surface,
                true,
                Vec::new(),
                gear_surface(&p1),
                graded.then_some(&p1),
            ),
            body(
                "driven",
                points(&p2),
                p2.volume_per_particle,
                &p2.on_surface,
                false,
                held(&p2),
                gear_surface(&p2),
                graded.then_some(&p2),
            ),
        )
    } else {
        let e1 = gear::extrude(&p1, gp.face_width, dx).map_err(with_key("gear_pair.face_width"))?;
        let e2 = gear::extrude(&p2, gp.face_width, dx).map_err(with_key("gear_pair.face_width"))?;
        let layers = e2.positions.len() / p2.positions.len().max(1);
        let held2: Vec<bool> = (0..layers).flat_map(|_| held(&p2)).collect();
        let points =
            |p: &gear::GearParticles3| p.positions.iter().map(|x| vector::<D>(x)).collect();
        (
            body(
                "driver",
                points(&e1),
                e1.volume_per_particle,
                &e1.on_surface,
                true,
                Vec::new(),
                Vec::new(),
                None,
            ),
            body(
                "driven",
                points(&e2),
                e2.volume_per_particle,
                &e2.on_surface,
                false,
                held2,
                Vec::new(),
                None,
            ),
        )
    };
    let flank = pair
        .driven()
        // Through the outermost particles (half a surface spacing inside), sampled finer than they are spaced.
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
        .collect();
    let plane_fillets = [
        fillet_particles(pair.driver(), &p1, &placement.driver, teeth),
        fillet_particles(pair.driven(), &p2, &placement.driven, teeth),
    ];
    // In 3D every layer of the extrusion repeats the plane model's particles.
    let (n1, n2) = (p1.positions.len(), p2.positions.len());
    let extruded = |plane: &[usize], n: usize, total: usize| -> Vec<usize> {
        (0..total / n.max(1))
            .flat_map(|layer| plane.iter().map(move |&k| layer * n + k))
            .collect()
    };
    let fillets = [
        extruded(&plane_fillets[0], n1, driver.positions.len()),
        extruded(&plane_fillets[1], n2, driven.positions.len()),
    ];
    // The driver's sense of rotation: +1 counter-clockwise. Its torque drives that way; the driven gear turns the
    // other way and its load torque resists that, so both torques point along `sense` about +z.
    let sense = if omega != 0.0 {
        omega.signum()
    } else {
        placement.driver_spin
    };
    let density = mat.density;
    let depth = if D == 2 { 1.0 } else { gp.face_width };
    let centres = [placement.driver.centre, placement.driven.centre];
    let mut hubs = [None, None];
    for (k, (body, plane)) in [(&mut driver, &p1), (&mut driven, &p2)]
        .into_iter()
        .enumerate()
    {
        let Some(axis) = on_axis[k] else { continue };
        let g = if k == 0 { pair.driver() } else { pair.driven() };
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
                    .outline(gear::Teeth::All, rims[k])
                    .map_err(with_key(key))?;
                density * depth * whole.polar_moment()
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
        // The hub: the bore ring and, for a sector, its radial cut faces, as deep. The cuts are held to the hub
        // because the rim beyond them, left out of the model, would hold them; a free cut turns a sector into a
        // wedge clamped at a short arc of the bore, several times softer than the gear.
        let cuts = sector_cuts(g, teeth);
        let pose = [&placement.driver, &placement.driven][k];
        let members: Vec<bool> = plane
            .region
            .iter()
            .zip(&plane.positions)
            .map(|(r, x)| *r == gear::Region::RimCut || cut_distance(cuts, pose, *x) < holds[k])
            .collect();
        let layers = body.positions.len() / plane.positions.len().max(1);
        let torque = sense * axis.torque;
        body.hub = Some(HubSetup {
            members: (0..layers).flat_map(|_| members.iter().copied()).collect(),
            centre: vector::<D>(&centres[k]),
            added_inertia: added,
            torque,
            angular_velocity: if k == 0 { omega } else { 0.0 },
            locked: false,
        });
        hubs[k] = Some(GearHub {
            sense: if k == 0 { sense } else { -sense },
            base_radius: g.base_radius(),
            inertia: total.max(own),
        });
    }
    let gm = GearModel {
        pair,
        placement,
        driver_omega: omega,
        driven_flank: flank,
        held_particles: held_count,
        fillets,
        hubs,
    };
    Ok((driver, driven, gm))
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
        surface: Vec::new(),
        contact_surface: crate::surfaces::shape_surface::<D>(&b.shape, &positions, dx),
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
    use sph::equations::pair::surface_gap;
    let kernel_radius_settings = SolverSettings {
        penalty: None,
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
