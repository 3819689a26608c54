//! What `gearsph check` tells of a case without running it: the model (bodies, hubs, gear pair, probes) and the
//! run's cost, as text and as JSON (`gearsph check --json`, the Python package's `Case.check()`).

use super::{build_solver, contact_name, long_run_warning, RunSolver};
use crate::case::Case;
use crate::probes;
use crate::solver_choice::{with_solver, WithSolver};
use crate::AppResult;
use serde::Serialize;
use sph::Kernel;

/// The model of a case and the cost of its run.
#[derive(Debug, Clone, Serialize)]
pub struct CheckFacts {
    /// The case's title (empty: untitled).
    pub title: String,
    /// 2 or 3.
    pub dimension: usize,
    /// The kernel's name.
    pub kernel: &'static str,
    /// `discretization.spacing`, m.
    pub spacing_m: f64,
    /// The formulation's case-file name.
    pub formulation: &'static str,
    /// The contact's case-file name (`solver.contact`).
    pub contact: &'static str,
    /// The bodies, in the model's order.
    pub bodies: Vec<BodyFacts>,
    /// The hubs of the bodies on their axes.
    pub hubs: Vec<HubFacts>,
    /// The gear pair, for a gear case.
    pub gear_pair: Option<GearPairFacts>,
    /// One line per probe.
    pub probes: Vec<String>,
    /// Particles of the model.
    pub particles: usize,
    /// The nominal time step, s.
    pub dt_s: f64,
    /// Steps to the end time.
    pub steps: u64,
    /// Particles times steps.
    pub particle_steps: f64,
    /// The case's warnings and the long-run warning.
    pub warnings: Vec<String>,
}

/// One body of the model.
#[derive(Debug, Clone, Serialize)]
pub struct BodyFacts {
    /// The body's name.
    pub name: String,
    /// Its particles.
    pub particles: usize,
    /// Of which held.
    pub held: usize,
    /// P-wave speed, m/s.
    pub sound_speed_m_per_s: f64,
}

/// A body on its axis.
#[derive(Debug, Clone, Serialize)]
pub struct HubFacts {
    /// The body's index.
    pub body: usize,
    /// The axis, m (x, y).
    pub centre_m: [f64; 2],
    /// Particles of the hub.
    pub hub_particles: usize,
    /// The whole body's moment of inertia about the axis, kg m^2 (per m in 2D).
    pub inertia_kg_m2: f64,
    /// The hub's own and lumped inertia, kg m^2 (per m in 2D).
    pub hub_inertia_kg_m2: f64,
    /// The torque on the hub, N m (per m in 2D).
    pub torque_n_m: f64,
    /// The hub does not turn.
    pub held: bool,
}

/// The gear pair of a gear case.
#[derive(Debug, Clone, Serialize)]
pub struct GearPairFacts {
    /// Working centre distance a_w, m.
    pub centre_distance_m: f64,
    /// Working pressure angle, deg.
    pub working_pressure_angle_deg: f64,
    /// Transverse contact ratio.
    pub contact_ratio: f64,
    /// Working pitch radii of the driver and the driven gear, m.
    pub working_pitch_radii_m: [f64; 2],
    /// The driver's angular speed, rad/s.
    pub driver_omega_rad_per_s: f64,
}

/// The model of `case` and the cost of its run (builds the model and the solver, runs nothing).
pub fn check_facts(case: &Case) -> AppResult<CheckFacts> {
    struct Check<'a>(&'a Case);
    impl WithSolver for Check<'_> {
        type Output = CheckFacts;
        fn with<S: RunSolver<D>, const D: usize>(self) -> AppResult<CheckFacts> {
            facts::<S, D>(self.0)
        }
    }
    with_solver(case, Check(case))
}

fn facts<S: RunSolver<D>, const D: usize>(case: &Case) -> AppResult<CheckFacts> {
    let (model, solver, probes) = build_solver::<S, D>(case)?;
    let bodies = model
        .bodies
        .iter()
        .enumerate()
        .map(|(b, setup)| BodyFacts {
            name: setup.name.clone(),
            particles: setup.positions.len(),
            held: setup.fixed.iter().filter(|&&f| f).count(),
            sound_speed_m_per_s: solver.bodies()[b].sound_speed,
        })
        .collect();
    let p = solver.particles();
    let hubs = solver
        .hubs()
        .iter()
        .map(|hub| {
            let c = hub.centre();
            let mut member = vec![false; p.len()];
            hub.members()
                .iter()
                .for_each(|&i| member[i as usize] = true);
            // The elastic particles turn with the hub too: with them, the whole body's moment of inertia.
            let elastic: f64 = (0..p.len())
                .filter(|&i| p.body[i] as usize == hub.body() && !member[i])
                .map(|i| {
                    p.mass[i]
                        * ((p.position[i][0] - c[0]).powi(2) + (p.position[i][1] - c[1]).powi(2))
                })
                .sum();
            let hub_inertia = hub.own_inertia() + hub.added_inertia();
            HubFacts {
                body: hub.body(),
                centre_m: [c[0], c[1]],
                hub_particles: hub.member_count(),
                inertia_kg_m2: hub_inertia + elastic,
                hub_inertia_kg_m2: hub_inertia,
                torque_n_m: hub.torque(),
                held: hub.is_locked(),
            }
        })
        .collect();
    let gear_pair = model.gear.as_ref().map(|g| GearPairFacts {
        centre_distance_m: g.pair.centre_distance(),
        working_pressure_angle_deg: g.pair.working_pressure_angle().to_degrees(),
        contact_ratio: g.pair.contact_ratio(),
        working_pitch_radii_m: g.pair.working_pitch_radii().into(),
        driver_omega_rad_per_s: g.driver_omega,
    });
    let n = p.len();
    let dt = solver.nominal_dt();
    let steps = (case.solver.end_time / dt).ceil();
    let mut warnings = case.warnings();
    warnings.extend(long_run_warning(steps * n as f64));
    Ok(CheckFacts {
        title: case.title.clone(),
        dimension: D,
        kernel: <S::Kernel as Kernel>::NAME,
        spacing_m: case.discretization.spacing,
        formulation: S::FORMULATION_NAME,
        contact: contact_name(case),
        bodies,
        hubs,
        gear_pair,
        probes: probes::describe(&probes, &model)
            .lines()
            .map(str::to_string)
            .collect(),
        particles: n,
        dt_s: dt,
        steps: steps as u64,
        particle_steps: steps * n as f64,
        warnings,
    })
}

/// A short description of a model and its cost, for `gearsph check` (the case's own warnings not included).
pub fn describe_case(case: &Case) -> AppResult<String> {
    let f = check_facts(case)?;
    let mut s = String::new();
    let title = if f.title.is_empty() {
        "(untitled)"
    } else {
        &f.title
    };
    s.push_str(&format!("case: {title}\n"));
    s.push_str(&format!(
        "dimension: {}, kernel: {}, spacing: {:.4} mm\n",
        f.dimension,
        f.kernel,
        f.spacing_m * 1e3
    ));
    s.push_str(&format!(
        "formulation: {}, contact: {}\n",
        f.formulation, f.contact
    ));
    for (b, body) in f.bodies.iter().enumerate() {
        s.push_str(&format!(
            "body {b} `{}`: {} particles ({} held), c_p = {:.1} m/s\n",
            body.name, body.particles, body.held, body.sound_speed_m_per_s
        ));
    }
    let per_m = if f.dimension == 2 { " per m" } else { "" };
    for hub in &f.hubs {
        s.push_str(&format!(
            "body {} on its axis at ({:.4}, {:.4}) mm: hub of {} particles, inertia {:.4e} kg m^2{per_m} (hub and \
             lumped {:.4e}), torque {:.4e} N m{per_m}{}\n",
            hub.body,
            hub.centre_m[0] * 1e3,
            hub.centre_m[1] * 1e3,
            hub.hub_particles,
            hub.inertia_kg_m2,
            hub.hub_inertia_kg_m2,
            hub.torque_n_m,
            if hub.held { ", held" } else { "" }
        ));
    }
    if let Some(g) = &f.gear_pair {
        s.push_str(&format!(
            "gear pair: a_w = {:.4} mm, alpha_w = {:.4} deg, eps_alpha = {:.4}, working pitch radii {:.4} / {:.4} mm, \
             driver omega = {:.4} rad/s\n",
            g.centre_distance_m * 1e3,
            g.working_pressure_angle_deg,
            g.contact_ratio,
            g.working_pitch_radii_m[0] * 1e3,
            g.working_pitch_radii_m[1] * 1e3,
            g.driver_omega_rad_per_s
        ));
    }
    for line in &f.probes {
        s.push_str(line);
        s.push('\n');
    }
    s.push_str(&format!(
        "particles: {}, dt = {:.3e} s, steps = {}, particle-steps = {:.3e}\n",
        f.particles, f.dt_s, f.steps, f.particle_steps
    ));
    if let Some(w) = long_run_warning(f.particle_steps) {
        s.push_str(&format!("warning: {w}\n"));
    }
    Ok(s)
}
