//! Pieces of the kick-drift-kick leapfrog shared by the updated- and total-Lagrangian solvers, and the checks
//! after a step that say what failed, where and when.

use crate::error::{FailureSite, SphError};
use crate::math::{Real, Vector};
use crate::particles::Particles;
use rayon::prelude::*;

/// Kick: `v += dt a_i` for every particle not held.
pub(crate) fn kick<const D: usize>(
    p: &mut Particles<D>,
    dt: Real,
    acceleration: impl Fn(usize) -> Vector<D> + Sync,
) {
    p.velocity
        .par_iter_mut()
        .zip(p.fixed.par_iter())
        .enumerate()
        .for_each(|(i, (v, &fixed))| {
            if !fixed {
                *v += acceleration(i) * dt;
            }
        });
}

/// Drift: `x += dt v` for every particle not held (held ones keep zero velocity). Returns the first particle
/// that moved more than `h`, with its displacement.
pub(crate) fn drift<const D: usize>(
    p: &mut Particles<D>,
    dt: Real,
    h: Real,
) -> Option<(usize, Real)> {
    p.position
        .par_iter_mut()
        .zip(p.velocity.par_iter_mut())
        .zip(p.fixed.par_iter())
        .enumerate()
        .filter_map(|(i, ((x, v), &fixed))| {
            if fixed {
                *v = Vector::<D>::zeros();
                return None;
            }
            *x += *v * dt;
            let d = v.norm() * dt;
            (d > h).then_some((i, d))
        })
        .min_by_key(|&(i, _)| i)
}

/// Whether a particle moved more than `distance` from where it was when the neighbour list was built.
pub(crate) fn moved_beyond<const D: usize>(
    positions: &[Vector<D>],
    at_build: &[Vector<D>],
    distance: Real,
) -> bool {
    let lim = distance * distance;
    positions
        .par_iter()
        .zip(at_build.par_iter())
        .any(|(x, x0)| (x - x0).norm_squared() > lim)
}

/// Where and when particle `i` is.
pub(crate) fn failure_site<const D: usize>(
    p: &Particles<D>,
    i: usize,
    step: u64,
    time: Real,
) -> FailureSite {
    let mut position = [0.0; 3];
    for (k, c) in p.position[i].iter().take(3).enumerate() {
        position[k] = *c;
    }
    FailureSite {
        step,
        time,
        particle: p.original_index[i] as usize,
        body: p.body[i] as usize,
        position,
    }
}

/// The first particle with a non-finite position, velocity or stress, or a density that is not positive
/// (`density_failure` names what that means for the formulation), as an error.
pub(crate) fn check_finite<const D: usize>(
    p: &Particles<D>,
    step: u64,
    time: Real,
    density_failure: &'static str,
) -> Result<(), SphError> {
    let finite = |v: &[Real]| v.iter().all(|c| c.is_finite());
    let bad = (0..p.len()).into_par_iter().find_first(|&i| {
        !(finite(p.position[i].as_slice())
            && finite(p.velocity[i].as_slice())
            && finite(p.stress[i].as_slice())
            && p.density[i].is_finite()
            && p.density[i] > 0.0)
    });
    let Some(i) = bad else {
        return Ok(());
    };
    let field = if !finite(p.position[i].as_slice()) {
        "position"
    } else if !finite(p.velocity[i].as_slice()) {
        "velocity"
    } else if !finite(p.stress[i].as_slice()) {
        "stress"
    } else {
        density_failure
    };
    Err(SphError::NonFinite {
        field,
        site: failure_site(p, i, step, time),
    })
}
