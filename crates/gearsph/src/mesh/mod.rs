//! Loaded tooth contact analysis (`gearsph mesh`): the static equilibrium of the pair under a load at roll
//! positions spread over one base pitch, with the same SPH discretisation and surface contact as a dynamic run.
//!
//! At each position the pair is placed with the reference tooth pair (tooth 0 of each gear) touching at the
//! pinion roll angle, both gears on their axes with `max(teeth, 3)` teeth modelled, so that the neighbouring
//! pair that shares the load in double contact is in the model. Both hubs are held; the driver's hub is turned
//! on by the angle that carries the load (displacement control, which leaves no rigid-body mode free) and the
//! static equilibrium is solved by the solver's Newton's method ([`sph::statics`]). The load is the torque on the
//! driver's hub over its base radius: the force along the line of action, per metre of face width. The angle is
//! corrected until the load is within [`LOAD_TOLERANCE`] of the one asked for, and the mesh stiffness is that load
//! over the driver's turn along the line of action, `k = F_bt / (r_b1 delta_theta)`.

mod load_control;
pub mod outputs;

use crate::case::{AxisSpec, Case, ContactPointChoice, DrivenFixed, TeethModelled};
use crate::gear_stress::{fillet_storage, root_stress};
use crate::model::{self, GearModel};
use crate::solver_choice::{with_kernel, WithKernel};
use crate::{AppError, AppResult};
use load_control::LoadSearch;
use sph::statics::{StaticCost, StaticProblem, TangentMode};
use sph::total_lagrangian::TotalLagrangianSolver;
use sph::{Kernel, Vector};

/// The relative load error at which a position is accepted.
pub const LOAD_TOLERANCE: f64 = 0.01;
/// Approaches (the first guess and its corrections, `load_control.rs`) within which a position must reach its
/// load; a position that does not is a failed analysis (exit code 3), not an off-target point.
pub const LOAD_TRIES: usize = 8;
/// The residual (out-of-balance forces over the load) at which a static solve stops.
pub const RESIDUAL_TOLERANCE: f64 = 1e-4;
/// Teeth modelled per gear at least: the reference pair and its neighbours.
pub const MIN_TEETH: u32 = 3;

/// The load of the analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MeshLoad {
    /// Line load `W = F_t / b` at the pinion's reference circle, N/m.
    LineLoad(f64),
    /// Pinion torque for the case's face width, N m.
    Torque(f64),
}

/// What `gearsph mesh` is asked to do.
#[derive(Debug, Clone)]
pub struct MeshOptions {
    /// The load.
    pub load: MeshLoad,
    /// Roll positions over one base pitch.
    pub positions: usize,
    /// The pinion roll angles of the positions, rad, rising (`None`: `positions` spread evenly over one base
    /// pitch from the start of contact).
    pub roll_angles: Option<Vec<f64>>,
    /// Most Newton iterations per equilibrium.
    pub max_iterations: usize,
    /// Called after each position with (positions done, positions).
    pub progress: Option<fn(usize, usize)>,
    /// How the tangent stiffness of the Newton iterations is built (the equilibrium does not depend on it).
    pub tangent: TangentMode,
}

/// The equilibrium at one roll position.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshPoint {
    /// Pinion roll angle of the reference pair's contact, rad.
    pub roll_angle: f64,
    /// Transmission error along the line of action, driven minus driver, loaded minus unloaded, m.
    pub transmission_error: f64,
    /// Load along the line of action per face width, `F_bt / b`, N/m.
    pub load: f64,
    /// Mesh stiffness per face width, N/m^2.
    pub mesh_stiffness: f64,
    /// Tooth pairs carrying load.
    pub pairs_in_contact: usize,
    /// Share of the load carried by the reference pair.
    pub load_share_first: f64,
    /// Largest maximum principal stress in each gear's fillets, Pa.
    pub root_stress: [f64; 2],
    /// Largest contact pressure, Pa.
    pub max_contact_pressure: f64,
    /// Out-of-balance forces over the load at the end.
    pub residual: f64,
    /// Force evaluations of the Newton iterations and tangent assemblies.
    pub steps: u64,
}

/// The whole analysis.
#[derive(Debug, Clone)]
pub struct MeshResult {
    /// One point per position.
    pub points: Vec<MeshPoint>,
    /// The line load `F_t / b` at the pinion's reference circle, N/m.
    pub line_load: f64,
    /// The pair.
    pub gear: GearModel,
    /// Particles per position.
    pub particles: usize,
    /// Wall time, s.
    pub wall_time: f64,
    /// What the static solves cost.
    pub cost: StaticCost,
}

impl MeshResult {
    /// Mean mesh stiffness over the positions, N/m^2.
    pub fn mean_stiffness(&self) -> f64 {
        self.points.iter().map(|p| p.mesh_stiffness).sum::<f64>() / self.points.len() as f64
    }

    /// Fraction of the positions with two pairs or more in contact.
    pub fn double_contact_fraction(&self) -> f64 {
        let n = self
            .points
            .iter()
            .filter(|p| p.pairs_in_contact >= 2)
            .count();
        n as f64 / self.points.len() as f64
    }
}

/// The case of one roll position: gears on their axes, enough teeth, the reference pair touching at `roll`
/// (rad), no gap, the driver at rest.
fn position_case(case: &Case, roll: f64) -> Case {
    let mut c = case.clone();
    let gp = c.gear_pair.as_mut().expect("checked by the caller");
    gp.contact = ContactPointChoice::RollAngleDeg(roll.to_degrees());
    gp.initial_gap = 0.0;
    gp.driver.speed_rpm = 0.0;
    gp.driver.axis = Some(gp.driver.axis.unwrap_or(AxisSpec::DEFAULT));
    if gp.driven.fixed != DrivenFixed::Axis {
        gp.driven.fixed = DrivenFixed::Axis;
        gp.driven.axis = AxisSpec::DEFAULT;
    }
    if let TeethModelled::Count(k) = gp.teeth {
        gp.teeth = TeethModelled::Count(k.max(MIN_TEETH));
    }
    c
}

/// Checks what the analysis needs of the case.
fn check_case(case: &Case) -> AppResult<()> {
    match crate::case::scheme::mesh_refusal(case) {
        Some(why) => Err(AppError::bad_input(why)),
        None => Ok(()),
    }
}

/// Runs the analysis.
pub fn run_mesh(case: &Case, opts: &MeshOptions) -> AppResult<MeshResult> {
    check_case(case)?;
    struct Mesh<'a>(&'a Case, &'a MeshOptions);
    impl WithKernel for Mesh<'_> {
        type Output = MeshResult;
        fn with<K: Kernel>(self) -> AppResult<MeshResult> {
            run_with::<K>(self.0, self.1)
        }
    }
    with_kernel(case, Mesh(case, opts))
}

fn run_with<K: Kernel>(case: &Case, opts: &MeshOptions) -> AppResult<MeshResult> {
    let start = std::time::Instant::now();
    let gp = case.gear_pair.as_ref().expect("checked");
    let (pair, _) = model::gear_pair(gp)?;
    let (lo, _) = pair.roll_angle_range();
    let pitch = std::f64::consts::TAU / pair.driver().teeth() as f64;
    let r_1 = pair.driver().reference_radius();
    let r_b1 = pair.driver().base_radius();
    let r_b2 = pair.driven().base_radius();
    // F_t / b at the reference circle, and the force along the line of action it makes, per metre.
    let line_load = match opts.load {
        MeshLoad::LineLoad(w) => w,
        MeshLoad::Torque(t) => t / (r_1 * gp.face_width),
    };
    let target = line_load * r_1 / r_b1;
    let rolls: Vec<f64> = match &opts.roll_angles {
        Some(r) => r.clone(),
        None => (0..opts.positions)
            .map(|k| lo + pitch * (k as f64 + 0.5) / opts.positions as f64)
            .collect(),
    };
    let roll_of = |k: usize| rolls[k];
    let model = model::build::<2>(&position_case(case, roll_of(0)))?;
    let mut solver = TotalLagrangianSolver::<K, 2>::new(
        model.settings.clone(),
        model.bodies.clone(),
        model.total_lagrangian.unwrap_or_default(),
    )
    .map_err(AppError::Setup)?;
    solver.set_hub_locked(0, true);
    solver.set_hub_locked(1, true);
    let gm = model.gear.clone().expect("a gear model");
    let spin = gm.placement.driver_spin;
    let centres = [gm.placement.driver.centre, gm.placement.driven.centre].map(Vector::<2>::from);
    let mut problem = StaticProblem::new(&mut solver, 2.0 * model.settings.spacing, opts.tangent);
    let fillets = fillet_storage(problem.solver(), &model);
    // First guess of the stiffness: 1.5e10 N/m^2 (typical of steel spur gears).
    let mut approach = 0.0;
    let mut stiffness_guess = 1.5e10;
    let mut points = Vec::with_capacity(rolls.len());
    for k in 0..rolls.len() {
        let roll = roll_of(k);
        if k > 0 {
            // Both gears roll on rigidly, as conjugate involutes do, carrying the loaded deformation along.
            let turn = roll - roll_of(k - 1);
            problem.turn_body(0, &centres[0], spin * turn);
            problem.turn_body(1, &centres[1], -spin * turn * r_b1 / r_b2);
            problem.contact_moved();
        }
        let at = Position {
            roll,
            turned: roll - roll_of(0),
            target,
            stiffness_guess,
        };
        let point = solve_position(&mut problem, &gm, &fillets, &at, &mut approach, opts)?;
        stiffness_guess = point.mesh_stiffness;
        points.push(point);
        if let Some(report) = opts.progress {
            report(k + 1, rolls.len());
        }
    }
    let cost = problem.cost();
    Ok(MeshResult {
        points,
        line_load,
        gear: gm,
        particles: model.particle_count(),
        wall_time: start.elapsed().as_secs_f64(),
        cost,
    })
}

/// Where a position is: its roll angle, how far the gears have rolled since the first, the force asked for
/// along the line of action (N/m) and a guess of the stiffness (N/m^2).
struct Position {
    roll: f64,
    turned: f64,
    target: f64,
    stiffness_guess: f64,
}

/// The equilibrium at one position: the driver's approach along the line of action (`approach`, m, kept from
/// the last position) corrected until the load is within [`LOAD_TOLERANCE`] of the target.
fn solve_position<K: Kernel>(
    problem: &mut StaticProblem<'_, K, 2>,
    gm: &GearModel,
    fillets: &[Vec<usize>],
    at: &Position,
    approach: &mut f64,
    opts: &MeshOptions,
) -> AppResult<MeshPoint> {
    let spin = gm.placement.driver_spin;
    let r_b1 = gm.pair.driver().base_radius();
    let centre = Vector::<2>::from(gm.placement.driver.centre);
    let mut step = if *approach == 0.0 {
        at.target / at.stiffness_guess
    } else {
        0.0
    };
    let mut evaluations = 0;
    let mut load = 0.0;
    let mut reached = false;
    let mut search = LoadSearch::new(at.target);
    for _ in 0..LOAD_TRIES {
        if step != 0.0 {
            *approach += step;
            problem.turn_body(0, &centre, spin * step / r_b1);
        }
        // The solve measures the residual against the target and the point reports it against the load, which
        // is accepted within LOAD_TOLERANCE of the target: solving to the tolerance times (1 - LOAD_TOLERANCE)
        // keeps the reported residual below the tolerance.
        let solved = problem
            .solve(
                at.target,
                RESIDUAL_TOLERANCE * (1.0 - LOAD_TOLERANCE),
                opts.max_iterations,
            )
            .map_err(|e| {
                AppError::SimulationFailed(format!(
                    "at roll angle {:.3} deg, approach {:.4e} m: {e}",
                    at.roll.to_degrees(),
                    *approach
                ))
            })?;
        evaluations += solved.iterations + solved.assemblies;
        load = line_of_action_load(problem.solver(), spin, r_b1);
        if load.is_nan() || load <= 0.0 {
            return Err(AppError::SimulationFailed(format!(
                "at roll angle {:.3} deg the flanks carry no load after an approach of {:.3e} m",
                at.roll.to_degrees(),
                *approach
            )));
        }
        if (load / at.target - 1.0).abs() < LOAD_TOLERANCE {
            reached = true;
            break;
        }
        step = search.next(*approach, load) - *approach;
    }
    if !reached {
        return Err(AppError::SimulationFailed(format!(
            "at roll angle {:.3} deg the load was not reached in {LOAD_TRIES} approaches: {:.6e} N/m of the \
             target {:.6e} N/m (within {:.1e} asked) at an approach of {:.4e} m",
            at.roll.to_degrees(),
            load,
            at.target,
            LOAD_TOLERANCE,
            *approach
        )));
    }
    let residual = problem.residual(load);
    let solver = problem.solver();
    let (pairs, share) = tooth_loads(solver, gm, spin * at.turned);
    Ok(MeshPoint {
        roll_angle: at.roll,
        transmission_error: -*approach,
        load,
        mesh_stiffness: load / *approach,
        pairs_in_contact: pairs,
        load_share_first: share,
        root_stress: [
            root_stress(solver, &fillets[0]),
            root_stress(solver, &fillets[1]),
        ],
        max_contact_pressure: solver.max_contact_pressure(),
        residual,
        steps: evaluations as u64,
    })
}

/// The force along the line of action that the driver's hub holds, N/m: the driver's body pulls its hub back
/// against its sense of rotation.
fn line_of_action_load<K: Kernel>(
    solver: &TotalLagrangianSolver<K, 2>,
    spin: f64,
    r_b1: f64,
) -> f64 {
    let hub = &solver.hubs()[0];
    -spin * hub.state().reaction_torque / r_b1
}

/// Tooth pairs carrying load (a driver tooth with more than 1% of the contact force) and the share of the
/// reference tooth (tooth 0); the driver has turned by `turned` (rad, about +z) since it was placed.
fn tooth_loads<K: Kernel>(
    solver: &TotalLagrangianSolver<K, 2>,
    gm: &GearModel,
    turned: f64,
) -> (usize, f64) {
    let p = solver.particles();
    let a = solver.accelerations();
    let pose = &gm.placement.driver;
    let tau = std::f64::consts::TAU / gm.pair.driver().teeth() as f64;
    let mut per_tooth = std::collections::BTreeMap::<i64, f64>::new();
    for i in (0..p.len()).filter(|&i| p.body[i] == 0) {
        let force = p.mass[i] * a[i].contact.norm();
        if force == 0.0 {
            continue;
        }
        let x = p.position[i];
        let (dx, dy) = (x[0] - pose.centre[0], x[1] - pose.centre[1]);
        let (s, c) = (-pose.rotation - turned).sin_cos();
        let q = [c * dx - s * dy, s * dx + c * dy];
        let theta = (-q[0]).atan2(q[1]);
        *per_tooth.entry((theta / tau).round() as i64).or_default() += force;
    }
    let total: f64 = per_tooth.values().sum();
    if total == 0.0 {
        return (0, 0.0);
    }
    let pairs = per_tooth.values().filter(|&&f| f > 0.01 * total).count();
    let share = per_tooth.get(&0).copied().unwrap_or(0.0) / total;
    (pairs, share)
}
