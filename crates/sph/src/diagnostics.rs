//! Whole-model and per-body quantities: stress extremes, energies, momentum, centre-of-mass velocity.

use crate::equations::constitutive::von_mises;
use crate::math::{Real, Vector};
use crate::neighbours::CellGrid;
use crate::solver::Simulation;
use rayon::prelude::*;

/// Quantities of one body (2D: per metre of thickness).
#[derive(Clone, Debug, PartialEq)]
pub struct BodyStats<const D: usize> {
    /// Largest von Mises stress, Pa.
    pub max_von_mises: Real,
    /// Where it is, m.
    pub max_von_mises_position: Vector<D>,
    /// Largest sigma_xx, Pa.
    pub max_sigma_xx: Real,
    /// Smallest sigma_xx, Pa.
    pub min_sigma_xx: Real,
    /// Kinetic energy sum m v^2 / 2, J.
    pub kinetic_energy: Real,
    /// Strain energy as the formulation defines it ([`Simulation::strain_energies`]), J.
    pub strain_energy: Real,
    /// Total mass, kg.
    pub mass: Real,
    /// Linear momentum, kg m/s.
    pub momentum: Vector<D>,
}

impl<const D: usize> BodyStats<D> {
    /// Centre-of-mass velocity, m/s.
    pub fn com_velocity(&self) -> Vector<D> {
        self.momentum / self.mass
    }
}

/// Per-body statistics of the current state.
pub fn body_stats<const D: usize>(solver: &impl Simulation<D>) -> Vec<BodyStats<D>> {
    let p = solver.particles();
    let strain = solver.strain_energies();
    let mut out: Vec<BodyStats<D>> = (0..solver.bodies().len())
        .map(|b| BodyStats {
            max_von_mises: 0.0,
            max_von_mises_position: Vector::<D>::zeros(),
            max_sigma_xx: Real::NEG_INFINITY,
            min_sigma_xx: Real::INFINITY,
            kinetic_energy: 0.0,
            strain_energy: strain[b],
            mass: 0.0,
            momentum: Vector::<D>::zeros(),
        })
        .collect();
    for i in 0..p.len() {
        let b = p.body[i] as usize;
        let s = &mut out[b];
        let vm = von_mises(&p.stress[i], p.stress_zz[i]);
        if vm > s.max_von_mises {
            s.max_von_mises = vm;
            s.max_von_mises_position = p.position[i];
        }
        s.max_sigma_xx = s.max_sigma_xx.max(p.stress[i][(0, 0)]);
        s.min_sigma_xx = s.min_sigma_xx.min(p.stress[i][(0, 0)]);
        s.kinetic_energy += 0.5 * p.mass[i] * p.velocity[i].norm_squared();
        s.mass += p.mass[i];
        s.momentum += p.velocity[i] * p.mass[i];
    }
    out
}

/// von Mises stress of every particle, Pa.
pub fn von_mises_field<const D: usize>(solver: &impl Simulation<D>) -> Vec<Real> {
    let p = solver.particles();
    (0..p.len())
        .map(|i| von_mises(&p.stress[i], p.stress_zz[i]))
        .collect()
}

/// Width of the contact zone on `body`: the largest distance between two of its particles that felt a force
/// from another body in the last step, plus one spacing (each particle stands for a cell of side dx); 0 when
/// the body is not in contact. In 2D this is the contact width of the paper's line contact.
pub fn contact_width<const D: usize>(
    solver: &impl Simulation<D>,
    body: u16,
    spacing: Real,
) -> Real {
    let p = solver.particles();
    let touching: Vec<Vector<D>> = solver
        .in_contact()
        .iter()
        .enumerate()
        .filter(|&(i, &c)| c && p.body[i] == body)
        .map(|(i, _)| p.position[i])
        .collect();
    if touching.is_empty() {
        return 0.0;
    }
    let mut widest: Real = 0.0;
    for a in &touching {
        for b in &touching {
            widest = widest.max((a - b).norm());
        }
    }
    widest + spacing
}

/// The smallest distance between particles of different bodies, looked for up to `search_radius` (returned when
/// no pair is closer). Touching bodies sampled on lattices have one spacing; a much smaller value means the bodies
/// interpenetrate.
///
/// Only particles within `search_radius` of another body's bounding box can have a partner that near, so the
/// search runs over those alone (for two gear sectors, the few near the mesh): the same minimum over the same
/// pairs, at a fraction of the cost of a grid over the whole model at every history row.
pub fn min_interbody_distance<const D: usize>(
    solver: &impl Simulation<D>,
    search_radius: Real,
) -> Real {
    let p = solver.particles();
    closest_of_different_bodies(&p.position, &p.body, search_radius)
}

/// [`min_interbody_distance`] of particles at `position` in bodies `body`.
fn closest_of_different_bodies<const D: usize>(
    position: &[Vector<D>],
    body: &[u16],
    search_radius: Real,
) -> Real {
    let boxes = body_boxes(position, body);
    let near: Vec<usize> = (0..position.len())
        .into_par_iter()
        .filter(|&i| {
            let b = body[i] as usize;
            boxes.iter().enumerate().any(|(c, bx)| {
                c != b && bx.distance_squared(&position[i]) <= search_radius * search_radius
            })
        })
        .collect();
    let body: Vec<u16> = near.iter().map(|&i| body[i]).collect();
    let position: Vec<Vector<D>> = near.iter().map(|&i| position[i]).collect();
    let grid = CellGrid::new(&position, search_radius);
    // In parallel: a minimum is the same in any order, so the result does not depend on the thread count.
    (0..position.len())
        .into_par_iter()
        .map(|i| {
            let mut best = search_radius;
            grid.for_each_within(&position, position[i], search_radius, |j| {
                if body[j] != body[i] {
                    best = best.min((position[j] - position[i]).norm());
                }
            });
            best
        })
        .reduce(|| search_radius, Real::min)
}

/// The axis-aligned bounding box of a body's particles.
struct BodyBox<const D: usize> {
    lo: Vector<D>,
    hi: Vector<D>,
}

impl<const D: usize> BodyBox<D> {
    /// Squared distance from `x` to the box (0 inside; infinite for a body without particles).
    fn distance_squared(&self, x: &Vector<D>) -> Real {
        (0..D)
            .map(|k| (self.lo[k] - x[k]).max(x[k] - self.hi[k]).max(0.0).powi(2))
            .sum()
    }
}

/// The bounding box of every body, indexed by body.
fn body_boxes<const D: usize>(position: &[Vector<D>], body: &[u16]) -> Vec<BodyBox<D>> {
    let n = body.iter().map(|&b| b as usize + 1).max().unwrap_or(0);
    let mut boxes: Vec<BodyBox<D>> = (0..n)
        .map(|_| BodyBox {
            lo: Vector::<D>::from_element(Real::INFINITY),
            hi: Vector::<D>::from_element(Real::NEG_INFINITY),
        })
        .collect();
    for (x, &b) in position.iter().zip(body) {
        let bx = &mut boxes[b as usize];
        bx.lo = bx.lo.inf(x);
        bx.hi = bx.hi.sup(x);
    }
    boxes
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The search over the particles near the other bodies' boxes finds the minimum of all pairs, compared with
    /// every pair of a three-body cloud (bodies overlapping, touching and far apart).
    #[test]
    fn the_closest_pair_of_different_bodies_is_every_pairs_minimum() {
        let offsets = [(0.0, 0.0), (0.9, 0.3), (5.0, 5.0)];
        let mut position = Vec::new();
        let mut body = Vec::new();
        for (b, (x0, y0)) in offsets.iter().enumerate() {
            let cloud = crate::neighbours::tests::pseudo_random_points::<2>(400, 12345 + b as u64);
            position.extend(cloud.iter().map(|x| x + Vector::<2>::new(*x0, *y0)));
            body.extend(std::iter::repeat_n(b as u16, cloud.len()));
        }
        for radius in [0.02, 0.1, 0.5] {
            let mut every = radius;
            for i in 0..position.len() {
                for j in 0..position.len() {
                    let d = (position[j] - position[i]).norm();
                    if body[i] != body[j] && d < radius {
                        every = every.min(d);
                    }
                }
            }
            assert!(every < radius, "the cloud has pairs within {radius}");
            assert_eq!(closest_of_different_bodies(&position, &body, radius), every);
        }
    }
}
