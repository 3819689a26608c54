//! `[solver]`: the formulation, the contact, the schemes that choose both, and the numerical parameters.

use super::domain::Dimension;
use sph::equations::artificial_stress::ArtificialStress as SolverArtificialStress;

/// The form of the governing equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FormulationChoice {
    /// Updated-Lagrangian SPH, Imin & Geni (2014) eq. (9) (`"updated_lagrangian"`, default).
    UpdatedLagrangian,
    /// Total-Lagrangian SPH on the reference configuration (`"total_lagrangian"`).
    TotalLagrangian,
}

/// How bodies interact (`solver.contact`): a row of the scheme table ([`super::scheme::CONTACT_ROWS`]).
#[derive(Clone, Copy)]
pub struct ContactChoice(pub(super) &'static super::scheme::ContactRow);

impl PartialEq for ContactChoice {
    fn eq(&self, other: &Self) -> bool {
        self.0.name == other.0.name
    }
}

impl Eq for ContactChoice {}

impl std::fmt::Debug for ContactChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ContactChoice({:?})", self.0.name)
    }
}

/// A set of numerical choices made together (`solver.scheme`); keys a case sets explicitly override it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Total-Lagrangian SPH, surface contact and surface-fitted gear particles in 2D; total-Lagrangian with
    /// particle-pair penalty contact on the lattice in 3D (`"recommended"`, default; docs/validation.md).
    Recommended,
    /// The paper's method: updated-Lagrangian SPH, kernel-radius contact (eq. 13), square lattice (`"paper"`).
    Paper,
}

/// What a scheme sets, for a model of dimension `dimension`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SchemeChoices {
    /// `solver.formulation`.
    pub formulation: FormulationChoice,
    /// `solver.contact`.
    pub contact: ContactChoice,
    /// `gear_pair.surface_layers`.
    pub surface_layers: u32,
}

/// Surface-fitted layers of gears in the recommended scheme: two, so that the kernel support (2.4 dx) of a
/// surface particle lies in fitted layers.
pub const RECOMMENDED_SURFACE_LAYERS: u32 = 2;

impl Scheme {
    /// The choices of the scheme in `dimension`; `shapes`: the case has `[[body]]` shapes, which have no
    /// triangulated surface in 3D (the recommended scheme's contact there is then the penalty contact).
    pub fn choices(self, dimension: Dimension, shapes: bool) -> SchemeChoices {
        match (self, dimension) {
            (Scheme::Paper, _) => SchemeChoices {
                formulation: FormulationChoice::UpdatedLagrangian,
                contact: ContactChoice::named("kernel_radius"),
                surface_layers: 0,
            },
            (Scheme::Recommended, Dimension::Three) if shapes => SchemeChoices {
                formulation: FormulationChoice::TotalLagrangian,
                contact: ContactChoice::named("penalty"),
                surface_layers: 0,
            },
            (Scheme::Recommended, _) => SchemeChoices {
                formulation: FormulationChoice::TotalLagrangian,
                contact: ContactChoice::named("surface"),
                surface_layers: RECOMMENDED_SURFACE_LAYERS,
            },
        }
    }
}

/// Kernel correction at truncated supports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Correction {
    /// Corrective SPH, Chen et al. (1999) (`"cspm"`, default).
    Cspm,
    /// No correction (`"none"`).
    None,
}

/// The stress rate integrated in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StressRate {
    /// Objective Jaumann rate: rigid rotation creates no stress (`"jaumann"`, default).
    Jaumann,
    /// The material time derivative as printed in the paper (`"none"`).
    None,
}

/// Monaghan artificial viscosity, Imin & Geni (2014) eq. (10) with the quadratic term beta mu^2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViscosityParams {
    /// `alpha`: linear coefficient, >= 0. Default 1.0.
    pub alpha: f64,
    /// `beta`: quadratic coefficient, >= 0. Default 1.0.
    pub beta: f64,
    /// `epsilon`: keeps mu_ij finite at r -> 0, denominator r^2 + epsilon h^2, > 0. Default 0.01.
    pub epsilon: f64,
}

/// Monaghan (2000) artificial stress against the tensile instability.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArtificialStressParams {
    /// `epsilon`: strength, > 0. Default 0.3.
    pub epsilon: f64,
    /// `exponent`: n in f_ij^n, > 0. Default 4.
    pub exponent: f64,
}

/// The artificial stress of `solver.artificial_stress = true`: the solver's default (Monaghan 2000).
pub const DEFAULT_ARTIFICIAL_STRESS: ArtificialStressParams = ArtificialStressParams {
    epsilon: SolverArtificialStress::MONAGHAN.epsilon,
    exponent: SolverArtificialStress::MONAGHAN.exponent,
};

/// Penalty contact between bodies (`solver.contact = "penalty"`, and always with the total-Lagrangian
/// formulation): a spring and dashpot on every pair of particles of different bodies closer than
/// `distance * dx` (docs/total-lagrangian.md, "Penalty contact").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PenaltyParams {
    /// `stiffness_scale`: pair stiffness in units of `(lambda + 2 mu) dx^(D-2)`, > 0. Default 1.0 (as stiff as
    /// the bulk across one particle layer).
    pub stiffness_scale: f64,
    /// `damping`: fraction of critical damping of a contact pair, >= 0. Default 1.0.
    pub damping: f64,
    /// `distance`: contact distance in dx, > 0. Default 1.0 (the particle surfaces, dx/2 outside the centres,
    /// touch).
    pub distance: f64,
}

/// `[solver]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSection {
    /// `end_time`: simulated time, s, > 0. Default 20e-6.
    pub end_time: f64,
    /// `cfl`: Courant number of the time step, in (0, 1]. Default 0.3.
    pub cfl: f64,
    /// `scheme`. Default `"recommended"`.
    pub scheme: Scheme,
    /// `formulation`. Default: the scheme's (`"total_lagrangian"`; the paper's `"updated_lagrangian"`).
    pub formulation: FormulationChoice,
    /// `contact`. Default: the scheme's (`"surface"` in 2D, `"penalty"` in 3D; the paper's `"kernel_radius"`).
    pub contact: ContactChoice,
    /// `friction`: Coulomb friction coefficient of the surface contact, >= 0. Default 0.
    pub friction: f64,
    /// `correction`. Default `"cspm"`.
    pub correction: Correction,
    /// `stress_rate`. Default `"jaumann"`.
    pub stress_rate: StressRate,
    /// `artificial_viscosity`: an inline table, keys default individually. Default {1.0, 1.0, 0.01}.
    pub artificial_viscosity: ViscosityParams,
    /// `artificial_stress`: an inline table, `true` for the defaults, or `false` to disable (`None`).
    /// Default {epsilon 0.3, exponent 4}.
    pub artificial_stress: Option<ArtificialStressParams>,
    /// `hourglass`: hourglass-control coefficient of the total-Lagrangian formulation (Ganzenmueller's
    /// deviation, with a potential; docs/total-lagrangian.md), >= 0 (0: off); ignored by the updated-Lagrangian
    /// one. Default 1.0.
    pub hourglass: f64,
    /// `penalty`: an inline table, keys default individually. Default {1.0, 1.0, 1.0}.
    pub penalty: PenaltyParams,
}
