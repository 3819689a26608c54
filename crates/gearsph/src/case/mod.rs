//! Case files: the one place where TOML becomes simulation parameters (docs/case-files.md).
//!
//! A case file is read in four stages, and every problem of every stage is reported at once:
//! 1. TOML syntax ([`toml`]; errors carry `line:column`);
//! 2. `--set` overrides, applied to the parsed document ([`overrides`]), so they are checked like the file;
//! 3. typing against the schema: unknown keys (with a "did you mean" suggestion), wrong types, vector lengths,
//!    shape names for the dimension;
//! 4. validation of the typed [`Case`]: ranges, references between sections, unique names, overlapping bodies,
//!    spacing fine enough for every body ([`Case::validate`]).
//!
//! Every key has a default that reproduces Imin & Geni (2014); an empty case is [`Case::paper`]. Keys, units and
//! defaults are listed in `docs/case-files.md`.
//!
//! Coordinates are [`Point`]s, `[f64; 3]` in metres; in 2D the third component is zero. Angular velocities are
//! [`Point`]s too (rad/s); in 2D only the z component is used.

pub mod choices;
use sph::equations::artificial_stress::ArtificialStress as SolverArtificialStress;
use sph::equations::viscosity::ArtificialViscosity as SolverViscosity;
pub mod embedded;
mod geometry;
mod keys;
pub mod overrides;
mod parse;
mod problem;
mod reader;
mod resolved;
pub mod scheme;
mod validate;

use problem::syntax_problem;
pub use problem::{CaseError, Problem};
use std::path::{Path, PathBuf};
pub use validate::MIN_PARTICLES_ACROSS;

/// A point or vector in metres (or rad/s for angular velocities), padded with zeros beyond the case's dimension.
pub type Point = [f64; 3];

/// Name of the material that is always defined: the paper's steel.
pub const STEEL: &str = "steel";

/// Names that bodies may not take when the case has a gear pair: the gears' own body names.
pub const GEAR_BODY_NAMES: [&str; 2] = ["driver", "driven"];

/// The name of the embedded case used when a command is given no case.
pub const DEFAULT_CASE: &str = "paper-60rpm";

/// A complete, validated simulation case.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Free text shown in outputs. Default: empty.
    pub title: String,
    /// Dimension and 2D idealisation (`[domain]`).
    pub domain: Domain,
    /// Particle spacing and kernel (`[discretization]`).
    pub discretization: Discretization,
    /// Time span and the numerical scheme (`[solver]`).
    pub solver: SolverSection,
    /// Output directory and intervals (`[output]`).
    pub output: OutputSettings,
    /// Materials (`[[material]]`); [`STEEL`] is always the first, redefined if the case defines it.
    pub materials: Vec<Material>,
    /// The gear pair in mesh (`[gear_pair]`); present when the case has that table or no `[[body]]`.
    pub gear_pair: Option<GearPairSpec>,
    /// Simple bodies (`[[body]]`), in file order.
    pub bodies: Vec<BodySpec>,
    /// Points where fields are interpolated every `output.history_interval` (`[[probe]]`).
    pub probes: Vec<ProbeSpec>,
}

/// Number of space dimensions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// Plane problem in x, y (`dimension = 2`, the paper's).
    Two,
    /// Solid problem in x, y, z (`dimension = 3`).
    Three,
}

impl Dimension {
    /// The number of dimensions, 2 or 3.
    pub fn count(self) -> usize {
        match self {
            Dimension::Two => 2,
            Dimension::Three => 3,
        }
    }
}

/// The 2D idealisation of the out-of-plane direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// eps_zz = 0, sigma_zz = nu (sigma_xx + sigma_yy) (`"strain"`, default).
    Strain,
    /// sigma_zz = 0 (`"stress"`).
    Stress,
}

/// `[domain]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    /// `dimension`: 2 or 3. Default 2.
    pub dimension: Dimension,
    /// `plane`: 2D only, `"strain"` | `"stress"`. Default `"strain"`; unused (and kept at the default) in 3D.
    pub plane: Plane,
}

/// The SPH kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelChoice {
    /// Cubic B-spline, Imin & Geni (2014) eq. (2), support 2h (`"cubic_spline"`, default).
    CubicSpline,
    /// Wendland C2, support 2h (`"wendland_c2"`).
    WendlandC2,
}

/// `[discretization]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discretization {
    /// `spacing`: particle spacing dx, m. Default 0.2e-3.
    pub spacing: f64,
    /// `smoothing_ratio`: h / dx, in [1, 3]. Default 1.2.
    pub smoothing_ratio: f64,
    /// `kernel`. Default `"cubic_spline"`.
    pub kernel: KernelChoice,
    /// `contact_radius`: kernel support between particles of different bodies, in dx, in (0, 2 smoothing_ratio]
    /// (Imin & Geni (2014) eq. (13)). Default 1.0.
    pub contact_radius: f64,
    /// `surface_spacing`: spacing of the particles at the gear surfaces, m, in (0, spacing]; below `spacing` the
    /// surface-fitted layers are graded from it up to `spacing` (docs/graded-particles.md). Absent: `spacing`
    /// (uniform).
    pub surface_spacing: Option<f64>,
    /// `grading`: the largest ratio between the spacings of neighbouring graded layers, in (1, 2]. Default 1.2.
    pub grading: f64,
}

impl Discretization {
    /// The spacing at the gear surfaces, m: `surface_spacing`, or `spacing` when it is not given.
    pub fn surface_spacing(&self) -> f64 {
        self.surface_spacing.unwrap_or(self.spacing)
    }

    /// The gear surfaces are graded: a surface spacing below the spacing.
    pub fn is_graded(&self) -> bool {
        self.surface_spacing() < self.spacing
    }

    /// The smoothing length h = smoothing_ratio * dx, m.
    pub fn smoothing_length(&self) -> f64 {
        self.smoothing_ratio * self.spacing
    }

    /// The support radius between particles of different bodies, contact_radius * dx, m.
    pub fn contact_support(&self) -> f64 {
        self.contact_radius * self.spacing
    }
}

/// The form of the governing equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FormulationChoice {
    /// Updated-Lagrangian SPH, Imin & Geni (2014) eq. (9) (`"updated_lagrangian"`, default).
    UpdatedLagrangian,
    /// Total-Lagrangian SPH on the reference configuration (`"total_lagrangian"`).
    TotalLagrangian,
}

/// How bodies interact (`solver.contact`): a row of the scheme table ([`scheme::CONTACT_ROWS`]).
#[derive(Clone, Copy)]
pub struct ContactChoice(&'static scheme::ContactRow);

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
    /// The choices of the scheme in `dimension`.
    pub fn choices(self, dimension: Dimension) -> SchemeChoices {
        match (self, dimension) {
            (Scheme::Paper, _) => SchemeChoices {
                formulation: FormulationChoice::UpdatedLagrangian,
                contact: ContactChoice::named("kernel_radius"),
                surface_layers: 0,
            },
            (Scheme::Recommended, Dimension::Two) => SchemeChoices {
                formulation: FormulationChoice::TotalLagrangian,
                contact: ContactChoice::named("surface"),
                surface_layers: RECOMMENDED_SURFACE_LAYERS,
            },
            (Scheme::Recommended, Dimension::Three) => SchemeChoices {
                formulation: FormulationChoice::TotalLagrangian,
                contact: ContactChoice::named("penalty"),
                surface_layers: 0,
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

/// `[output]`.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSettings {
    /// `dir`: output directory. Default (`None`): `out/<case file stem>`, see [`Case::output_dir`].
    pub dir: Option<PathBuf>,
    /// `snapshot_interval`: time between VTK snapshots, s, > 0. Default 1e-6.
    pub snapshot_interval: f64,
    /// `history_interval`: time between rows of history.csv and probes.csv, s, > 0. Default 5e-8.
    pub history_interval: f64,
    /// `profile_times`: times of the tooth-profile stress extraction, s, each in [0, end_time].
    /// Default: [min(10e-6, end_time)] with a gear pair (paper Fig. 10), [] without.
    pub profile_times: Vec<f64>,
}

/// `[[material]]`: a linear elastic material. For "steel" every key defaults to the paper's value; for other
/// materials every key is required.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// `name`: how bodies and the gear pair refer to it; unique.
    pub name: String,
    /// `density`: kg/m^3, > 0. Steel: 7870.
    pub density: f64,
    /// `youngs_modulus`: Pa, > 0. Steel: 206e9.
    pub youngs_modulus: f64,
    /// `poisson_ratio`: in (0, 0.5). Steel: 0.3.
    pub poisson_ratio: f64,
}

impl Material {
    /// The paper's steel: rho = 7870 kg/m^3, E = 206 GPa, nu = 0.3 (Imin & Geni 2014, section 4).
    pub fn steel() -> Material {
        Material {
            name: STEEL.to_string(),
            density: 7870.0,
            youngs_modulus: 206e9,
            poisson_ratio: 0.3,
        }
    }

    /// The solver's material (density and elastic constants; wave speeds and Lame constants are its methods).
    pub fn elastic(&self) -> sph::ElasticMaterial {
        sph::ElasticMaterial {
            density: self.density,
            youngs_modulus: self.youngs_modulus,
            poisson_ratio: self.poisson_ratio,
        }
    }
}

/// Where the flanks first touch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactPointChoice {
    /// At the pitch point (`"pitch"`, default).
    Pitch,
    /// At this roll angle of the pinion (driver), degrees (a number).
    RollAngleDeg(f64),
}

/// How many teeth of each gear are modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TeethModelled {
    /// This many teeth per gear around the mesh, >= 1 and at most the smaller tooth count (default 1, the paper's).
    Count(u32),
    /// Whole gears (`"all"`).
    All,
}

/// The driven gear's boundary condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DrivenFixed {
    /// Particles within `hold_depth` dx of the rim's inner boundary are held, Imin & Geni (2014) eq. (12)
    /// (`"rim"`, default).
    Rim,
    /// Nothing held: the driven gear is free (`"none"`).
    None,
    /// On its axis (`"axis"`): the hub ring turns rigidly about the gear's fixed centre, with the gear's inertia
    /// and the load torque ([`AxisSpec`]).
    Axis,
}

/// A gear's moment of inertia about its axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Inertia {
    /// `"gear"`: the whole gear's own, from its geometry (all teeth, bore to tip).
    Gear,
    /// A number: the whole rotating assembly's (gear, shaft, coupling), kg m^2 (kg m^2 per metre of face width
    /// in 2D).
    Value(f64),
}

/// A gear on its axis: the hub ring (from the bore `hold_depth` spacings outward) turns rigidly about the fixed
/// centre with one degree of freedom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisSpec {
    /// `torque`: applied torque, N m (N m per metre of face width in 2D): the driver's drives it in its sense of
    /// rotation, the driven gear's resists its rotation (a load). Default 0.
    pub torque: f64,
    /// `inertia`: moment of inertia about the axis. Default `"gear"`.
    pub inertia: Inertia,
}

impl AxisSpec {
    /// No torque, the gear's own inertia.
    pub const DEFAULT: AxisSpec = AxisSpec {
        torque: 0.0,
        inertia: Inertia::Gear,
    };
}

/// `[gear_pair] driver`: the pinion, which turns at the start (Imin & Geni (2014) eq. (11)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriverSpec {
    /// `teeth`: z1, >= 5. Default 21.
    pub teeth: u32,
    /// `profile_shift`: x1, in modules. Default 0.
    pub profile_shift: f64,
    /// `speed_rpm`: initial speed, rev/min, any finite value (positive turns the driver counter-clockwise).
    /// Default 60.
    pub speed_rpm: f64,
    /// On its axis when `torque` or `inertia` is given; `None`: a free body (the paper).
    pub axis: Option<AxisSpec>,
}

/// `[gear_pair] driven`: the wheel, at rest at the start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrivenSpec {
    /// `teeth`: z2, >= 5. Default 42.
    pub teeth: u32,
    /// `profile_shift`: x2, in modules. Default 0.
    pub profile_shift: f64,
    /// `fixed`: `"rim"` | `"none"` | `"axis"`. Default `"rim"`.
    pub fixed: DrivenFixed,
    /// `torque` (the load) and `inertia`, read with `fixed = "axis"`.
    pub axis: AxisSpec,
}

/// `[gear_pair]`: two involute spur gears placed in mesh (ISO 21771 quantities, ISO 53 basic rack).
/// Feasibility (pointed tips, undercut, interference) is checked when the model is built, not here.
#[derive(Debug, Clone, PartialEq)]
pub struct GearPairSpec {
    /// `module`: m, metres, > 0. Default 4e-3 (docs/case-files.md: the printed 0.04 mm cannot be the paper's).
    pub module: f64,
    /// `pressure_angle_deg`: alpha, degrees, in [10, 35]. Default 20.
    pub pressure_angle_deg: f64,
    /// `face_width`: b, m, > 0; the 3D extrusion (2D reports per unit face width). Default 10e-3.
    pub face_width: f64,
    /// `addendum`: h_aP*, in modules, > 0. Default 1.0.
    pub addendum: f64,
    /// `dedendum`: h_fP*, in modules, > 0. Default 1.25.
    pub dedendum: f64,
    /// `root_radius`: rho_fP*, in modules, >= 0. Default 0.38.
    pub root_radius: f64,
    /// `backlash`: circumferential backlash at the working pitch circle, m, >= 0. Default 0.
    pub backlash: f64,
    /// `contact`: `"pitch"` or the pinion's roll angle in degrees. Default `"pitch"`.
    pub contact: ContactPointChoice,
    /// `initial_gap`: gap along the line of action before first contact, m, >= 0. Default 0.
    pub initial_gap: f64,
    /// `teeth`: teeth modelled per gear, a count or `"all"`. Default 1.
    pub teeth: TeethModelled,
    /// `rim`: rim depth below the root circle, in modules, > 0. Default 1.0.
    pub rim: f64,
    /// `hold_depth`: depth of the held layer at the driven rim's inner boundary, and of the hub ring of a gear on
    /// its axis, in dx, > 0. Default 3.0.
    pub hold_depth: f64,
    /// `bore`: bore radius of a gear on its axis / its reference radius, in (0, 1); the gear is modelled from the
    /// bore to the tip. Default 0.3.
    pub bore: f64,
    /// `surface_layers`: particle layers that follow the exact tooth outline (0: the plain square lattice of the
    /// paper; see docs/gear.md, "Surface-fitted particles"), an integer 0..=8. Default 0.
    pub surface_layers: u32,
    /// `material`: name of a material. Default "steel".
    pub material: String,
    /// `driver`: the pinion. Default {teeth 21, profile_shift 0, speed_rpm 60}.
    pub driver: DriverSpec,
    /// `driven`: the wheel. Default {teeth 42, profile_shift 0, fixed "rim"}.
    pub driven: DrivenSpec,
}

impl GearPairSpec {
    /// The paper's gear pair at 60 rpm.
    pub fn paper() -> GearPairSpec {
        GearPairSpec {
            module: 4e-3,
            pressure_angle_deg: 20.0,
            face_width: 10e-3,
            addendum: 1.0,
            dedendum: 1.25,
            root_radius: 0.38,
            backlash: 0.0,
            contact: ContactPointChoice::Pitch,
            initial_gap: 0.0,
            teeth: TeethModelled::Count(1),
            rim: 1.0,
            hold_depth: 3.0,
            bore: 0.3,
            surface_layers: RECOMMENDED_SURFACE_LAYERS,
            material: STEEL.to_string(),
            driver: DriverSpec {
                teeth: 21,
                profile_shift: 0.0,
                speed_rpm: 60.0,
                axis: None,
            },
            driven: DrivenSpec {
                teeth: 42,
                profile_shift: 0.0,
                fixed: DrivenFixed::Rim,
                axis: AxisSpec::DEFAULT,
            },
        }
    }

    /// The driver on its axis, if it is.
    pub fn driver_axis(&self) -> Option<AxisSpec> {
        self.driver.axis
    }

    /// The driven gear on its axis, if it is.
    pub fn driven_axis(&self) -> Option<AxisSpec> {
        (self.driven.fixed == DrivenFixed::Axis).then_some(self.driven.axis)
    }

    /// Whether either gear turns on its axis.
    pub fn has_axes(&self) -> bool {
        self.driver_axis().is_some() || self.driven_axis().is_some()
    }

    /// The driver's initial angular velocity, omega = 2 pi n / 60, rad/s.
    pub fn driver_angular_velocity(&self) -> f64 {
        self.driver.speed_rpm * std::f64::consts::TAU / 60.0
    }
}

/// The region of a simple body. Coordinates are [`Point`]s; 2D shapes use only x and y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// 2D `"rectangle"`: corners `min`, `max`.
    Rectangle {
        /// Lower corner, m.
        min: Point,
        /// Upper corner, m; greater than `min` in every component.
        max: Point,
    },
    /// 2D `"disc"`.
    Disc {
        /// Centre, m.
        center: Point,
        /// Radius, m, > 0.
        radius: f64,
    },
    /// 2D `"annulus"`: the ring inner_radius <= |x - center| <= radius.
    Annulus {
        /// Centre, m.
        center: Point,
        /// Outer radius, m, > 0.
        radius: f64,
        /// Inner radius, m, in (0, radius).
        inner_radius: f64,
    },
    /// 3D `"box"`: corners `min`, `max`.
    Box {
        /// Lower corner, m.
        min: Point,
        /// Upper corner, m; greater than `min` in every component.
        max: Point,
    },
    /// 3D `"sphere"`.
    Sphere {
        /// Centre, m.
        center: Point,
        /// Radius, m, > 0.
        radius: f64,
    },
    /// 3D `"cylinder"`, hollow when `inner_radius` is given.
    Cylinder {
        /// Centre of the axis segment, m.
        center: Point,
        /// Outer radius, m, > 0.
        radius: f64,
        /// Inner radius, m, in (0, radius); `None` for a solid cylinder (default).
        inner_radius: Option<f64>,
        /// Direction of the axis, any non-zero length (see [`Shape::unit_axis`]). Default [0, 0, 1].
        axis: Point,
        /// Length along the axis, m, > 0.
        length: f64,
    },
}

/// `fixed = { min, max }`: particles of the body inside this box are held fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedBox {
    /// Lower corner, m.
    pub min: Point,
    /// Upper corner, m; greater than `min` in every component of the dimension.
    pub max: Point,
}

/// `[[body]]`: a simple body (benchmarks, test pieces).
#[derive(Debug, Clone, PartialEq)]
pub struct BodySpec {
    /// `name`: unique among bodies; "driver" and "driven" are reserved when the case has a gear pair.
    pub name: String,
    /// `shape` and its keys.
    pub shape: Shape,
    /// `material`: name of a material. Default "steel".
    pub material: String,
    /// `velocity`: initial translational velocity, m/s, one number per dimension. Default zeros.
    pub velocity: Point,
    /// `angular_velocity`: initial angular velocity about `rotation_center`, rad/s; 2D: a number (about z, stored
    /// in the z component); 3D: a 3-vector. Default 0.
    pub angular_velocity: Point,
    /// The centre of the initial rotation, m. Rectangle and box: key `center`, default the centroid; disc,
    /// annulus, sphere and cylinder: their `center`.
    pub rotation_center: Point,
    /// `fixed`: optional box of held particles. Default none.
    pub fixed: Option<FixedBox>,
    /// `cantilever_mode`: optional initial velocity in the shape of a cantilever's first bending mode, added to
    /// `velocity`. Default none.
    pub cantilever_mode: Option<CantileverMode>,
}

/// `cantilever_mode = { root_x, length, tip_velocity }`: the initial velocity of the oscillating-plate benchmark
/// (Gray, Monaghan & Swift 2001): `v_y = tip_velocity f(x - root_x) / f(length)` for `root_x <= x`, zero on the
/// clamp side `x < root_x`, with the first mode of a clamped-free Euler-Bernoulli beam
/// `f(s) = (cos kL + cosh kL)(cosh ks - cos ks) + (sin kL - sinh kL)(sinh ks - sin ks)`, `kL = 1.8751`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CantileverMode {
    /// `root_x`: x of the clamped end, m.
    pub root_x: f64,
    /// `length`: free length L, m (> 0).
    pub length: f64,
    /// `tip_velocity`: v_y at the free end x = root_x + L, m/s.
    pub tip_velocity: f64,
}

impl CantileverMode {
    /// kL of the first mode of a clamped-free beam, the first root of `cos(kL) cosh(kL) = -1`.
    pub const KL: f64 = 1.875_104_068_711_961;

    /// The mode shape `f(s)` at distance `s` from the clamp (unnormalised).
    pub fn shape(&self, s: f64) -> f64 {
        let kl = Self::KL;
        let ks = kl * s / self.length;
        (kl.cos() + kl.cosh()) * (ks.cosh() - ks.cos())
            + (kl.sin() - kl.sinh()) * (ks.sinh() - ks.sin())
    }

    /// Initial v_y at x: `tip_velocity f(x - root_x) / f(L)` on `root_x <= x <= root_x + L`, zero before the
    /// root, the tip value beyond the free end.
    pub fn velocity_y(&self, x: f64) -> f64 {
        let s = (x - self.root_x).min(self.length);
        if s < 0.0 {
            0.0
        } else {
            self.tip_velocity * self.shape(s) / self.shape(self.length)
        }
    }
}

/// `[[probe]]`: a point where fields are interpolated.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeSpec {
    /// `name`: unique among probes; the `probe` column of probes.csv.
    pub name: String,
    /// `position`: m, one number per dimension; for a probe that follows the material, its reference point.
    pub position: Point,
    /// `follow`: what the probe moves with. `None` (the key left out): chosen when the run is set up, the
    /// material when the point lies in a body that moves, space otherwise.
    pub follow: Option<ProbeFollow>,
}

/// `[[probe]] follow`: what a probe moves with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProbeFollow {
    /// `"material"`: the particles around its reference point, carried by the body's motion.
    Material,
    /// `"space"`: a fixed point in space, read from whichever particles are near it.
    Space,
}

impl Default for Case {
    fn default() -> Self {
        Case::paper()
    }
}

impl Case {
    /// The paper's case (Imin & Geni 2014 at 60 rpm), which is also what an empty case file gives.
    pub fn paper() -> Case {
        Case {
            title: String::new(),
            domain: Domain {
                dimension: Dimension::Two,
                plane: Plane::Strain,
            },
            discretization: Discretization {
                spacing: 0.2e-3,
                smoothing_ratio: 1.2,
                kernel: KernelChoice::CubicSpline,
                contact_radius: 1.0,
                surface_spacing: None,
                grading: 1.2,
            },
            solver: SolverSection {
                end_time: 20e-6,
                cfl: 0.3,
                scheme: Scheme::Recommended,
                formulation: FormulationChoice::TotalLagrangian,
                contact: ContactChoice::named("surface"),
                friction: 0.0,
                correction: Correction::Cspm,
                stress_rate: StressRate::Jaumann,
                artificial_viscosity: ViscosityParams {
                    alpha: SolverViscosity::DEFAULT.alpha,
                    beta: SolverViscosity::DEFAULT.beta,
                    epsilon: SolverViscosity::DEFAULT.epsilon,
                },
                artificial_stress: Some(DEFAULT_ARTIFICIAL_STRESS),
                hourglass: sph::total_lagrangian::DEFAULT_HOURGLASS,
                penalty: PenaltyParams {
                    stiffness_scale: 1.0,
                    damping: 1.0,
                    distance: 1.0,
                },
            },
            output: OutputSettings {
                dir: None,
                snapshot_interval: 1e-6,
                history_interval: 5e-8,
                profile_times: vec![10e-6],
            },
            materials: vec![Material::steel()],
            gear_pair: Some(GearPairSpec::paper()),
            bodies: Vec::new(),
            probes: Vec::new(),
        }
    }

    /// Parses, overrides, types and validates a case. `origin` names the text in messages (a path, or
    /// "embedded case NAME"); `overrides` are `--set` strings `dotted.key=TOML value` (see [`overrides`]).
    pub fn from_toml(text: &str, origin: &str, overrides: &[String]) -> Result<Case, CaseError> {
        let fail = |problems: Vec<Problem>| CaseError {
            origin: origin.to_string(),
            problems,
        };
        let mut doc: toml::Table = match text.parse() {
            Ok(t) => t,
            Err(e) => return Err(fail(vec![syntax_problem(text, &e)])),
        };
        let mut problems = Vec::new();
        for spec in overrides {
            if let Err(p) = overrides::apply(&mut doc, spec) {
                problems.push(p);
            }
        }
        let parsed = parse::parse(&doc);
        problems.extend(parsed.problems);
        problems.extend(validate::validate(&parsed.case, &parsed.tainted_bodies));
        if problems.is_empty() {
            Ok(parsed.case)
        } else {
            Err(fail(problems))
        }
    }

    /// Checks ranges, references, names, overlaps and resolution of a case built in code; an empty list means
    /// valid. [`Case::from_toml`] runs the same checks.
    pub fn validate(&self) -> Vec<Problem> {
        validate::validate(self, &vec![false; self.bodies.len()])
    }

    /// Legal but suspicious settings, one sentence each (e.g. no objective stress rate with rotating bodies).
    pub fn warnings(&self) -> Vec<String> {
        validate::warnings(self)
    }

    /// The case as TOML with every default filled in, each key commented with its unit; `header_comment` (any
    /// number of lines) is written first as `#` comments. Parsing it back gives an equal case.
    pub fn to_resolved_toml(&self, header_comment: &str) -> String {
        resolved::write(self, header_comment)
    }

    /// The material of this name, if defined.
    pub fn material(&self, name: &str) -> Option<&Material> {
        self.materials.iter().find(|m| m.name == name)
    }

    /// The number of space dimensions, 2 or 3.
    pub fn dimension(&self) -> usize {
        self.domain.dimension.count()
    }

    /// How the solver treats the out-of-plane direction: 3D, or plane strain / stress (`domain.plane`) in 2D.
    pub fn stress_state(&self) -> sph::StressState {
        match (self.domain.dimension, self.domain.plane) {
            (Dimension::Three, _) => sph::StressState::ThreeD,
            (Dimension::Two, Plane::Strain) => sph::StressState::PlaneStrain,
            (Dimension::Two, Plane::Stress) => sph::StressState::PlaneStress,
        }
    }

    /// The output directory: `output.dir`, or `out/<stem>` when the case does not set one.
    pub fn output_dir(&self, stem: &str) -> PathBuf {
        match &self.output.dir {
            Some(d) => d.clone(),
            None => Path::new("out").join(stem),
        }
    }

    /// Sets `output.dir` to [`Case::output_dir`], so that the resolved case names the directory it was run in.
    pub fn resolve_output_dir(&mut self, stem: &str) {
        self.output.dir = Some(self.output_dir(stem));
    }
}

/// Loads a case: the file at `path`; if no such file exists, the embedded case of that name; without a path, the
/// embedded [`DEFAULT_CASE`]. Returns the case and its stem (the file stem or the embedded name), which names the
/// default output directory.
pub fn load_case(path: Option<&Path>, overrides: &[String]) -> crate::AppResult<(Case, String)> {
    let Some(path) = path else {
        return load_embedded(DEFAULT_CASE, overrides);
    };
    if path.is_file() {
        let text = std::fs::read_to_string(path).map_err(|e| crate::AppError::io(path, e))?;
        let stem = path.file_stem().map_or_else(
            || DEFAULT_CASE.to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        let case = Case::from_toml(&text, &path.display().to_string(), overrides)?;
        return Ok((case, stem));
    }
    if path.exists() {
        return Err(crate::AppError::bad_input(format!(
            "case `{}` is not a file",
            path.display()
        )));
    }
    let name = path.to_string_lossy();
    let name = name.strip_suffix(".toml").unwrap_or(&name);
    if embedded::get(name).is_some() {
        return load_embedded(name, overrides);
    }
    Err(crate::AppError::bad_input(format!(
        "case file `{}` not found, and it is not the name of an embedded case ({})",
        path.display(),
        embedded::names().join(", ")
    )))
}

fn load_embedded(name: &str, overrides: &[String]) -> crate::AppResult<(Case, String)> {
    let e = embedded::get(name)
        .ok_or_else(|| crate::AppError::bad_input(format!("no embedded case `{name}`")))?;
    let case = Case::from_toml(e.text, &format!("embedded case {}", e.name), overrides)?;
    Ok((case, e.name.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steel_p_wave_speed_is_5936() {
        assert!(
            (Material::steel()
                .elastic()
                .p_wave_speed(sph::StressState::PlaneStrain)
                - 5936.0)
                .abs()
                < 1.0
        );
    }

    #[test]
    fn empty_case_is_the_paper() {
        assert_eq!(Case::from_toml("", "t", &[]).unwrap(), Case::paper());
    }
}
