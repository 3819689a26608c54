//! Rigid hubs on fixed axes: a body whose hub ring turns rigidly about a fixed axis, with one rotational degree
//! of freedom, its inertia and an applied torque (a gear on its shaft).
//!
//! The hub's particles are placed rigidly, `x = c + R(theta) (X - c)` and `v = omega e_z x (x - c)`, and do not
//! follow their own accelerations. The elastic rest of the body pulls on them; that pull is the reaction torque
//! on the hub, `T_r = sum_hub (x_i - c) x m_i a_i` (the forces between hub particles cancel in it). The degree of
//! freedom obeys `J omega' = T + T_r` with `J` the hub particles' own moment of inertia plus a lumped part (the
//! rest of the gear, the shaft), and is integrated in the same kick-drift-kick leapfrog as the particles:
//! kicks update omega, the drift theta. The work of the applied torque, `sum T d theta`, is kept for the energy
//! balance.
//!
//! The axis is the z axis through `centre`: in 2D the plane's normal, in 3D the extrusion axis of the bodies. The
//! same code serves both: a turn about z rotates the x and y components and keeps the z component, the arm of a
//! particle is its in-plane offset from the axis, and a torque is the z component of a moment. In 2D every torque
//! and inertia is per metre of thickness.

use crate::math::{Real, Vector};
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// A body's rigid hub, as the set-up gives it ([`crate::BodySetup::hub`]).
#[derive(Clone, Debug, PartialEq)]
pub struct HubSetup<const D: usize> {
    /// The particles of the hub ring (one flag per particle of the body).
    pub members: Vec<bool>,
    /// A point of the axis (the axis is parallel to z), m.
    pub centre: Vector<D>,
    /// Moment of inertia about the axis beyond the hub particles' own, kg m^2 (kg m per metre in 2D).
    pub added_inertia: Real,
    /// Applied torque about +z, N m (N m / m in 2D).
    pub torque: Real,
    /// Initial angular velocity about +z, rad/s.
    pub angular_velocity: Real,
    /// The hub is held (it cannot turn); the reaction torque is still measured.
    pub locked: bool,
}

/// The state of a hub's degree of freedom.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HubState {
    /// Angle turned about +z since the start, rad.
    pub angle: Real,
    /// Angular velocity about +z, rad/s.
    pub omega: Real,
    /// Torque of the elastic body on the hub in the last evaluation, N m.
    pub reaction_torque: Real,
    /// Work done by the applied torque since the start, J.
    pub work: Real,
}

/// A rigid hub as the solver keeps it.
#[derive(Clone, Debug)]
pub struct Hub<const D: usize> {
    body: usize,
    /// A point of the axis, m.
    centre: Vector<D>,
    /// Particle indices of the members, in the solver's order.
    members: Vec<u32>,
    /// The reference arm of each member: the in-plane offset of `X` from the axis ([`arm_of`]), m.
    arms: Vec<Vector<D>>,
    own_inertia: Real,
    added_inertia: Real,
    torque: Real,
    locked: bool,
    state: HubState,
}

/// The arm of `x` about the z axis through `centre`: the offset `x - centre` in the x-y plane, its z component
/// (in 3D) zero, m.
pub fn arm_of<const D: usize>(x: &Vector<D>, centre: &Vector<D>) -> Vector<D> {
    let mut r = Vector::<D>::zeros();
    r[0] = x[0] - centre[0];
    r[1] = x[1] - centre[1];
    r
}

/// `r` turned about the z axis by the angle whose sine and cosine are `sin` and `cos`: the x and y components
/// rotated, the z component (in 3D) kept.
pub fn turned_about_z<const D: usize>(r: &Vector<D>, sin: Real, cos: Real) -> Vector<D> {
    let mut out = *r;
    out[0] = cos * r[0] - sin * r[1];
    out[1] = sin * r[0] + cos * r[1];
    out
}

/// The z component of the moment `r x f`, the torque about the z axis of a force `f` with arm `r`.
pub fn moment_about_z<const D: usize>(r: &Vector<D>, f: &Vector<D>) -> Real {
    r[0] * f[1] - r[1] * f[0]
}

/// The velocity of a rigid turn about the z axis at angular velocity `omega` at arm `r`, `omega e_z x r`: in the
/// x-y plane (its z component zero).
pub fn turn_velocity<const D: usize>(omega: Real, r: &Vector<D>) -> Vector<D> {
    let mut v = Vector::<D>::zeros();
    v[0] = -omega * r[1];
    v[1] = omega * r[0];
    v
}

impl<const D: usize> Hub<D> {
    /// A hub of `body` made of the particles `members` (solver order), with their reference positions and
    /// masses from `reference` and `mass`.
    pub(crate) fn new(
        body: usize,
        setup: &HubSetup<D>,
        members: Vec<u32>,
        reference: &[Vector<D>],
        mass: &[Real],
    ) -> Self {
        let centre = setup.centre;
        let arms: Vec<Vector<D>> = members
            .iter()
            .map(|&i| arm_of(&reference[i as usize], &centre))
            .collect();
        let own_inertia = members
            .iter()
            .zip(&arms)
            .map(|(&i, r)| mass[i as usize] * (r[0] * r[0] + r[1] * r[1]))
            .sum();
        Hub {
            body,
            centre,
            members,
            arms,
            own_inertia,
            added_inertia: setup.added_inertia,
            torque: setup.torque,
            locked: setup.locked,
            state: HubState {
                omega: if setup.locked {
                    0.0
                } else {
                    setup.angular_velocity
                },
                ..HubState::default()
            },
        }
    }

    /// Index of the body.
    pub fn body(&self) -> usize {
        self.body
    }

    /// A point of the axis (the axis is parallel to z), m: the set-up's.
    pub fn centre(&self) -> &Vector<D> {
        &self.centre
    }

    /// The state of the degree of freedom.
    pub fn state(&self) -> HubState {
        self.state
    }

    /// Number of hub particles.
    pub fn member_count(&self) -> usize {
        self.members.len()
    }

    /// The hub particles (solver order).
    pub fn members(&self) -> &[u32] {
        &self.members
    }

    /// The hub particles' own moment of inertia about the axis, kg m^2.
    pub fn own_inertia(&self) -> Real {
        self.own_inertia
    }

    /// The lumped moment of inertia beyond the hub particles', kg m^2.
    pub fn added_inertia(&self) -> Real {
        self.added_inertia
    }

    /// The applied torque, N m.
    pub fn torque(&self) -> Real {
        self.torque
    }

    /// Whether the hub is held.
    pub fn is_locked(&self) -> bool {
        self.locked
    }

    /// Kinetic energy of the lumped inertia, `J_added omega^2 / 2`, J (the hub particles' own is in theirs).
    pub fn lumped_kinetic_energy(&self) -> Real {
        0.5 * self.added_inertia * self.state.omega * self.state.omega
    }

    pub(crate) fn set_torque(&mut self, torque: Real) {
        self.torque = torque;
    }

    pub(crate) fn set_state(&mut self, state: HubState) {
        self.state = state;
    }

    pub(crate) fn set_locked(&mut self, locked: bool) {
        self.locked = locked;
        if locked {
            self.state.omega = 0.0;
        }
    }

    /// Turns the hub by `angle` without work (a prescribed rigid roll of the whole body).
    pub(crate) fn turn(&mut self, angle: Real) {
        self.state.angle += angle;
    }
}

/// A rigid motion of some of a body's particles that the solver core applies in the leapfrog's kick and drift,
/// instead of the particles' own accelerations. A body's particles are otherwise free, or held where their
/// `fixed` flag is set (zero velocity, positions kept); a [`Hub`] turns its members about an axis.
pub trait Motion<const D: usize> {
    /// Kick: the motion's own velocity update, and its members' velocities.
    fn kick(&mut self, dt: Real, particles: &mut Particles<D>);
    /// Drift: the motion's own position update (its members are then placed by [`Motion::place`]).
    fn drift(&mut self, dt: Real);
    /// Places the members where the motion's state says, with their velocities.
    fn place(&self, particles: &mut Particles<D>);
    /// Measures what the rest of the body exerts on the members, from the accelerations of the last
    /// evaluation, `acceleration(i)`.
    fn measure(
        &mut self,
        particles: &Particles<D>,
        acceleration: &(dyn Fn(usize) -> Vector<D> + Sync),
    );
}

impl<const D: usize> Motion<D> for Hub<D> {
    /// `omega += dt (T + T_r) / J`; the members get the rigid velocity at their positions.
    fn kick(&mut self, dt: Real, particles: &mut Particles<D>) {
        if !self.locked {
            let inertia = self.own_inertia + self.added_inertia;
            self.state.omega += dt * (self.torque + self.state.reaction_torque) / inertia;
        }
        for &i in &self.members {
            let r = arm_of(&particles.position[i as usize], &self.centre);
            particles.velocity[i as usize] = turn_velocity(self.state.omega, &r);
        }
    }

    /// `theta += dt omega`, with the work of the applied torque.
    fn drift(&mut self, dt: Real) {
        if !self.locked {
            let turn = dt * self.state.omega;
            self.state.angle += turn;
            self.state.work += self.torque * turn;
        }
    }

    /// The members rigidly at the current angle, with the rigid velocity; their z coordinates (in 3D) are kept.
    fn place(&self, particles: &mut Particles<D>) {
        let (s, c) = self.state.angle.sin_cos();
        for (&i, a) in self.members.iter().zip(&self.arms) {
            let r = turned_about_z(a, s, c);
            let x = &mut particles.position[i as usize];
            x[0] = self.centre[0] + r[0];
            x[1] = self.centre[1] + r[1];
            particles.velocity[i as usize] = turn_velocity(self.state.omega, &r);
        }
    }

    /// The reaction torque `T_r = e_z . sum_hub (x_i - c) x m_i a_i`.
    fn measure(
        &mut self,
        particles: &Particles<D>,
        acceleration: &(dyn Fn(usize) -> Vector<D> + Sync),
    ) {
        // Serial and in member order: the sum is the same for any thread count.
        let (position, mass) = (&particles.position, &particles.mass);
        self.state.reaction_torque = self
            .members
            .iter()
            .map(|&i| {
                let i = i as usize;
                let f = acceleration(i) * mass[i];
                moment_about_z(&arm_of(&position[i], &self.centre), &f)
            })
            .sum();
    }
}

/// The hubs of `setups` (one per body, `None` for bodies without), with their members in the solver's order:
/// `body_of[i]` and `local_index[i]` are particle `i`'s body and its index within its body's set-up.
pub(crate) fn build_hubs<const D: usize>(
    setups: &[Option<&HubSetup<D>>],
    body_of: &[u16],
    local_index: &[usize],
    reference: &[Vector<D>],
    mass: &[Real],
) -> Vec<Hub<D>> {
    setups
        .iter()
        .enumerate()
        .filter_map(|(b, s)| s.map(|s| (b, s)))
        .map(|(b, s)| {
            let members: Vec<u32> = (0..body_of.len())
                .filter(|&i| body_of[i] as usize == b && s.members[local_index[i]])
                .map(|i| i as u32)
                .collect();
            Hub::new(b, s, members, reference, mass)
        })
        .collect()
}
