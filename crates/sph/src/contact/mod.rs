//! The contact between bodies, the solver core's plug-in point for it: a model ([`ContactModel`]) built at
//! set-up from its settings ([`ContactSpec`], carried by [`SolverSettings::contact`](crate::SolverSettings)
//! as a [`Contact`]). The core owns the model; a formulation asks it for the contact accelerations of each
//! evaluation, and for the pairs across bodies it may admit into its own sums ([`ContactModel::pair_filter`]).
//!
//! The models, one file each:
//! - [`kernel_radius`]: the paper's eq. (13); no forces of its own, a filter of the pairs across bodies that
//!   enter the updated-Lagrangian sums;
//! - [`penalty`]: penalty springs between particles of different bodies ([`crate::equations::penalty`]);
//! - [`surface`]: surface-to-surface penalty contact with Coulomb friction
//!   ([`crate::equations::surface_contact`]); total-Lagrangian, 2D (polylines) and 3D (triangles);
//! - [`none`]: no contact; bodies pass through each other.
//!
//! Adding a model: a file here with its settings (implementing [`BuildContact`]) and its model (implementing
//! [`ContactModel`]), and its row in the application's scheme table (gearsph `case::scheme`).

pub mod kernel_radius;
pub mod none;
pub mod penalty;
pub mod surface;

use crate::equations::kernel_radius::KernelRadiusFilter;
use crate::equations::pair::KernelRadii;
use crate::equations::surface_contact::{SurfaceChain, SurfaceContact, SurfaceMesh};
use crate::equations::FieldsView;
use crate::error::SphError;
use crate::math::{Matrix, Real, Vector};
use crate::neighbours::NeighbourList;
use crate::particles::Particles;
use std::any::Any;
use std::fmt::Debug;
use std::sync::Arc;

pub use kernel_radius::KernelRadiusContact;
pub use none::NoContact;
pub use penalty::PenaltyContact;
pub use surface::SurfaceContactModel;

/// The configuration a contact model reads.
pub struct ContactInput<'a, const D: usize> {
    /// The particle fields.
    pub fields: FieldsView<'a, D>,
    /// Candidate pairs of particles (for the particle-pair contact; others ignore it).
    pub candidates: &'a NeighbourList,
    /// Reference positions X (total-Lagrangian; empty otherwise).
    pub reference: &'a [Vector<D>],
    /// Deformation gradients F (total-Lagrangian; empty otherwise).
    pub deformation: &'a [Matrix<D>],
}

/// `carriers(p, d)`: the particles and weights that carry the point `X_p + d` of particle `p`.
pub type Carriers<'a, const D: usize> = dyn Fn(usize, &Vector<D>) -> Vec<(u32, Real)> + 'a;

/// What a formulation knows of its reference configuration, for a contact that carries surface points on the
/// particles' displacements (total-Lagrangian only).
pub struct ReferenceGeometry<'a, const D: usize> {
    /// Reference positions X, solver order, m.
    pub positions: &'a [Vector<D>],
    /// Each particle's spacing, m.
    pub spacing: &'a [Real],
    /// `carriers(p, d)`: the particles and weights that carry the point `X_p + d` (weights summing to 1).
    pub carriers: &'a Carriers<'a, D>,
}

/// A body as a contact model sees it.
#[derive(Clone, Copy, Debug)]
pub struct ContactBody<'a> {
    /// Name, for messages.
    pub name: &'a str,
    /// P-wave modulus `rho c_p^2`, Pa.
    pub modulus: Real,
    /// Density, kg/m^3.
    pub density: Real,
}

/// What a contact model is built from at set-up.
pub struct ContactContext<'a, const D: usize> {
    /// The particle spacing dx of the settings, m.
    pub spacing: Real,
    /// The kernel radii of the settings (the contact radius of eq. 13 among them).
    pub radii: KernelRadii,
    /// The bodies.
    pub bodies: &'a [ContactBody<'a>],
    /// The particles, solver order.
    pub particles: &'a Particles<D>,
    /// Each body's contact-surface chains as given, particle indices into the body's own particles (empty
    /// where none was given).
    pub surfaces: &'a [Vec<SurfaceChain<D>>],
    /// Each body's triangulated contact surfaces (3D) as given, particle indices into the body's own particles
    /// (empty where none was given).
    pub meshes: &'a [Vec<SurfaceMesh<D>>],
    /// The particle count of each body.
    pub body_sizes: &'a [usize],
    /// The particles' spacings differ (a graded model).
    pub graded: bool,
    /// The reference configuration, for the total-Lagrangian formulation; `None` for the updated-Lagrangian one.
    pub reference: Option<ReferenceGeometry<'a, D>>,
}

/// A contact between bodies, as a solver runs it.
pub trait ContactModel<const D: usize>: Send + Sync {
    /// The stable time step of the contact, s, from the particles' masses and the Courant number.
    fn stable_time_step(&self, mass: &[Real], cfl: Real) -> Real;
    /// The radius of the search for candidate pairs this contact needs, m; `None`: it needs none.
    fn search_radius(&self) -> Option<Real> {
        None
    }
    /// The filter of the pairs across bodies that may enter the formulation's own pair sums (eq. 13); `None`:
    /// no pair across bodies enters them.
    fn pair_filter(&self) -> Option<&KernelRadiusFilter> {
        None
    }
    /// Whether the contact keeps bodies apart, so that particles of different bodies found much closer than a
    /// spacing mean a failed step (false: bodies may pass through each other).
    fn separates_bodies(&self) -> bool {
        true
    }
    /// Whether [`ContactModel::accelerations`] exerts forces at all (false: the model acts through the pair
    /// filter, or not at all).
    fn exerts_forces(&self) -> bool {
        true
    }
    /// Writes the contact acceleration of every particle into `out` (zero where there is none); `dt` is the step
    /// just taken (0 outside a step), over which a friction measures the slip.
    fn accelerations(&mut self, input: &ContactInput<'_, D>, dt: Real, out: &mut [Vector<D>]);
    /// The contact accelerations of a trial configuration (at rest, no time elapsed), changing none of the
    /// model's state: for a static solver's finite differences.
    fn trial_accelerations(&self, input: &ContactInput<'_, D>, out: &mut [Vector<D>]);
    /// Potential energy stored in the contact, J (J/m in 2D).
    fn energy(&self, input: &ContactInput<'_, D>) -> Real;
    /// Largest normal contact pressure of the last evaluation, Pa, given the contact accelerations `contact`.
    fn max_pressure(&self, mass: &[Real], contact: &[Vector<D>]) -> Real;
    /// Which particles touched another body in the last evaluation, given the contact accelerations.
    fn in_contact(&self, contact: &[Vector<D>]) -> Vec<bool> {
        contact.iter().map(|c| *c != Vector::<D>::zeros()).collect()
    }
    /// The deepest penetration of one body's surface into another's (m) and the particle carrying it; `None`
    /// for a contact without surfaces.
    fn surface_penetration(&self) -> Option<(Real, usize)> {
        None
    }
    /// A surface point found past the far side of another body (m, particle): the step has gone wrong.
    fn passed_through(&self) -> Option<(Real, usize)> {
        None
    }
    /// The contact surfaces, for a model that has them.
    fn surfaces(&self) -> Option<&SurfaceContact<D>> {
        None
    }
    /// The model's evolving state for a checkpoint (postcard bytes of the model's own type; empty when the
    /// model keeps none).
    fn saved_state(&self) -> Vec<u8> {
        Vec::new()
    }
    /// Restores a state written by [`ContactModel::saved_state`] with the particles at `input` (already
    /// restored); an error, and nothing changed, if it does not fit the model.
    fn restore_state(&mut self, bytes: &[u8], _input: &ContactInput<'_, D>) -> Result<(), String> {
        match bytes.is_empty() {
            true => Ok(()),
            false => Err(format!(
                "{} bytes of contact state for a model that keeps none",
                bytes.len()
            )),
        }
    }
}

/// The settings of a contact model, from which a solver builds it at set-up in 2D or 3D. Implemented through
/// [`BuildContact`]; a dimension-generic solver reaches it through [`build_contact`].
pub trait ContactSpec: Debug + Send + Sync {
    /// The model in 2D.
    fn build_2d(&self, ctx: &ContactContext<'_, 2>) -> Result<Box<dyn ContactModel<2>>, SphError>;
    /// The model in 3D.
    fn build_3d(&self, ctx: &ContactContext<'_, 3>) -> Result<Box<dyn ContactModel<3>>, SphError>;
}

/// A contact model's settings that build it in any dimension; every such type is a [`ContactSpec`].
pub trait BuildContact: Debug + Send + Sync {
    /// The model for the bodies and particles of `ctx`.
    fn build<const D: usize>(
        &self,
        ctx: &ContactContext<'_, D>,
    ) -> Result<Box<dyn ContactModel<D>>, SphError>;
}

impl<T: BuildContact> ContactSpec for T {
    fn build_2d(&self, ctx: &ContactContext<'_, 2>) -> Result<Box<dyn ContactModel<2>>, SphError> {
        self.build::<2>(ctx)
    }
    fn build_3d(&self, ctx: &ContactContext<'_, 3>) -> Result<Box<dyn ContactModel<3>>, SphError> {
        self.build::<3>(ctx)
    }
}

/// The model of `spec` in dimension `D` (2 or 3).
pub fn build_contact<const D: usize>(
    spec: &dyn ContactSpec,
    ctx: &ContactContext<'_, D>,
) -> Result<Box<dyn ContactModel<D>>, SphError> {
    // Const generics cannot be matched on, so a dimension-generic caller reaches the 2D or 3D method through
    // the dimension's value; with `D == E` the generic and the concrete types are one type.
    fn as_dimension<'c, 'a, const D: usize, const E: usize>(
        ctx: &'c ContactContext<'a, D>,
    ) -> &'c ContactContext<'a, E> {
        assert_eq!(D, E);
        // SAFETY: D == E, so ContactContext<'a, D> and ContactContext<'a, E> are the same type.
        unsafe { &*(ctx as *const ContactContext<'a, D>).cast::<ContactContext<'a, E>>() }
    }
    fn back<const D: usize, const E: usize>(
        model: Box<dyn ContactModel<E>>,
    ) -> Box<dyn ContactModel<D>> {
        let any: Box<dyn Any> = Box::new(model);
        *any.downcast::<Box<dyn ContactModel<D>>>()
            .expect("a model of the dimension asked for")
    }
    match D {
        2 => spec.build_2d(as_dimension::<D, 2>(ctx)).map(back::<D, 2>),
        3 => spec.build_3d(as_dimension::<D, 3>(ctx)).map(back::<D, 3>),
        _ => Err(SphError::InvalidSetup(format!(
            "contact between bodies in {D} dimensions; 2 and 3 are supported"
        ))),
    }
}

/// The contact a solver is set up with: shared settings of one model ([`ContactSpec`]). Two are equal when
/// their settings print the same (every number in full), which is how a checkpoint checks them.
#[derive(Clone)]
pub struct Contact(Arc<dyn ContactSpec>);

impl Contact {
    /// The contact of `spec`.
    pub fn new(spec: impl ContactSpec + 'static) -> Self {
        Contact(Arc::new(spec))
    }

    /// The paper's kernel-radius contact (eq. 13).
    pub fn kernel_radius() -> Self {
        Contact::new(kernel_radius::KernelRadiusSettings)
    }

    /// The settings.
    pub fn spec(&self) -> &dyn ContactSpec {
        self.0.as_ref()
    }

    /// The settings in full, as a checkpoint records them.
    pub fn description(&self) -> String {
        format!("{:?}", self.0)
    }
}

impl Debug for Contact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl PartialEq for Contact {
    fn eq(&self, other: &Self) -> bool {
        self.description() == other.description()
    }
}

impl Default for Contact {
    fn default() -> Self {
        Contact::kernel_radius()
    }
}

/// The largest contact force on one particle over `dx^(D-1)`, Pa: the pressure of the particle-pair contacts.
pub fn particle_contact_pressure<'a, const D: usize>(
    spacing: Real,
    contact: impl Iterator<Item = &'a Vector<D>>,
    mass: &[Real],
) -> Real {
    let area = spacing.powi(D as i32 - 1);
    contact
        .zip(mass)
        .map(|(a, m)| a.norm() * m / area)
        .fold(0.0, Real::max)
}
