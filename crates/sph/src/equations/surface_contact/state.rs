//! The evolving state of the surface contact that a checkpoint keeps, and its restoring.

use super::SurfaceContact;
use crate::math::{Matrix, Real, Vector};
use serde::{Deserialize, Serialize};

impl<const D: usize> SurfaceContact<D> {
    /// The state a checkpoint keeps: each vertex's friction force as slave, its total contact force and its
    /// penetration from the last evaluation (the rest follows from the particles).
    pub fn saved_state(&self) -> SurfaceContactState<D> {
        SurfaceContactState {
            friction: self.friction.clone(),
            force: self.force.clone(),
            penetration: self.penetration.clone(),
        }
    }

    /// Restores a saved state and moves the surface points with the (restored) particles; false, and nothing
    /// changed, if its sizes do not match the surfaces.
    pub fn restore_state(
        &mut self,
        state: SurfaceContactState<D>,
        position: &[Vector<D>],
        reference: &[Vector<D>],
        velocity: &[Vector<D>],
        deformation: &[Matrix<D>],
    ) -> bool {
        let n = self.len();
        if state.friction.len() != n || state.force.len() != n || state.penetration.len() != n {
            return false;
        }
        self.friction = state.friction;
        self.force = state.force;
        self.penetration = state.penetration;
        self.update_geometry(position, reference, velocity, deformation);
        true
    }
}

/// The evolving state of the surface contact (see [`SurfaceContact::saved_state`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SurfaceContactState<const D: usize> {
    /// Friction force of each vertex as slave, N (N/m in 2D).
    pub friction: Vec<Vector<D>>,
    /// Total contact force on each vertex, N (N/m in 2D).
    pub force: Vec<Vector<D>>,
    /// Penetration of each vertex as slave, m.
    pub penetration: Vec<Real>,
}
