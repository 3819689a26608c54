//! How a run fails: the failure of a solver step, and the interpenetration of bodies or of their surfaces,
//! each with one sentence for people and the details for summary.json.

use crate::record::pad3;
use serde_json::json;
use sph::neighbours::CellGrid;
use sph::{Simulation, SphError};

/// Particles of different bodies closer than this many spacings mean that the bodies interpenetrate: the run
/// stops as failed. Touching bodies sampled on lattices are one spacing apart.
pub const INTERPENETRATION_SPACINGS: f64 = 0.5;

/// A failed run: what, where and when.
pub(crate) struct Failure {
    /// One sentence naming the failure, the particle and body, the step and the time.
    pub(crate) message: String,
    /// The same for summary.json.
    pub(crate) details: serde_json::Value,
    /// The solver's state is not usable (a step failed half-way): the last good state, after this many steps,
    /// is recomputed from the last in-memory copy.
    pub(crate) recompute_to: Option<u64>,
}

/// A failure reported by the solver; `good` is (steps, time) before the failing step.
pub(crate) fn solver_failure(e: &SphError, good: (u64, f64), names: &[String]) -> Failure {
    let body_name = |b: usize| names.get(b).cloned().unwrap_or_default();
    let (kind, site) = match e {
        SphError::NonFinite { site, .. } => ("non_finite", Some(site)),
        SphError::MovedTooFar { site, .. } => ("moved_too_far", Some(site)),
        SphError::SurfacePassedThrough { site, .. } => ("interpenetration", Some(site)),
        SphError::TimeStepCollapsed { .. } => ("time_step_collapsed", None),
        _ => ("solver_error", None),
    };
    let mut message = e.to_string();
    let mut details = json!({
        "kind": kind,
        "message": e.to_string(),
        "last_good_step": good.0,
        "last_good_time_s": good.1,
    });
    if let Some(s) = site {
        message.push_str(&format!(" (body {} is `{}`)", s.body, body_name(s.body)));
        details["step"] = json!(s.step);
        details["time_s"] = json!(s.time);
        details["particle"] = json!(s.particle);
        details["body"] = json!(s.body);
        details["body_name"] = json!(body_name(s.body));
        details["position_m"] = json!(s.position);
    } else if let SphError::TimeStepCollapsed { step, time, .. } = e {
        details["step"] = json!(step);
        details["time_s"] = json!(time);
    }
    Failure {
        message,
        details,
        recompute_to: Some(good.0),
    }
}

/// An interpenetration failure at `particle` (solver index): `message`, and the details every failure has plus
/// `extra`.
fn interpenetration_failure<const D: usize>(
    solver: &impl Simulation<D>,
    names: &[String],
    particle: usize,
    message: String,
    extra: serde_json::Value,
) -> Failure {
    let p = solver.particles();
    let b = p.body[particle] as usize;
    let mut details = json!({
        "kind": "interpenetration",
        "message": message,
        "step": solver.step_count(),
        "time_s": solver.time(),
        "particle": p.original_index[particle],
        "body": b,
        "body_name": names.get(b).cloned().unwrap_or_default(),
        "position_m": pad3(&p.position[particle]),
    });
    if let (Some(d), Some(e)) = (details.as_object_mut(), extra.as_object()) {
        d.extend(e.clone());
    }
    Failure {
        details,
        message,
        recompute_to: None,
    }
}

/// The failure of a surface that penetrated another body's by `depth` at the surface point of `particle`.
pub(crate) fn surface_interpenetration<const D: usize>(
    solver: &impl Simulation<D>,
    names: &[String],
    dx: f64,
    depth: f64,
    particle: usize,
) -> Failure {
    let p = solver.particles();
    let b = p.body[particle] as usize;
    let name = names.get(b).cloned().unwrap_or_default();
    let x = pad3(&p.position[particle]);
    let message = format!(
        "the surface of body `{name}` penetrates another body by {depth:.3e} m, more than \
         {INTERPENETRATION_SPACINGS} dx = {:.3e} m, beside its particle {} at ({:.6e}, {:.6e}, {:.6e}) m, at step \
         {}, t = {:.6e} s",
        INTERPENETRATION_SPACINGS * dx,
        p.original_index[particle],
        x[0],
        x[1],
        x[2],
        solver.step_count(),
        solver.time()
    );
    interpenetration_failure(
        solver,
        names,
        particle,
        message,
        json!({ "penetration_m": depth }),
    )
}

/// The failure of bodies that interpenetrate: the closest pair of particles of different bodies.
pub(crate) fn interpenetration<const D: usize>(
    solver: &impl Simulation<D>,
    names: &[String],
    dx: f64,
    search: f64,
) -> Failure {
    let p = solver.particles();
    let grid = CellGrid::new(&p.position, search);
    let mut best = (f64::INFINITY, 0, 0);
    for i in 0..p.len() {
        grid.for_each_within(&p.position, p.position[i], search, |j| {
            let d = (p.position[j] - p.position[i]).norm();
            if p.body[j] != p.body[i] && d < best.0 {
                best = (d, i, j);
            }
        });
    }
    let (d, i, j) = best;
    let (bi, bj) = (p.body[i] as usize, p.body[j] as usize);
    let name = |b: usize| names.get(b).cloned().unwrap_or_default();
    let x = pad3(&p.position[i]);
    let message = format!(
        "bodies `{}` and `{}` interpenetrate: particle {} of body {bi} at ({:.6e}, {:.6e}, {:.6e}) m and particle \
         {} of body {bj} are {d:.3e} m apart, less than {INTERPENETRATION_SPACINGS} dx = {:.3e} m, at step {}, \
         t = {:.6e} s",
        name(bi),
        name(bj),
        p.original_index[i],
        x[0],
        x[1],
        x[2],
        p.original_index[j],
        INTERPENETRATION_SPACINGS * dx,
        solver.step_count(),
        solver.time()
    );
    interpenetration_failure(
        solver,
        names,
        i,
        message,
        json!({
            "other_particle": p.original_index[j],
            "other_body": bj,
            "other_body_name": name(bj),
            "distance_m": d,
        }),
    )
}
