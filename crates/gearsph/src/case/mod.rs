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

mod bodies;
pub mod choices;
mod domain;
pub mod embedded;
mod gear_pair;
mod geometry;
mod keys;
mod load;
pub mod overrides;
mod parse;
mod probes;
mod problem;
mod reader;
mod resolved;
pub mod scheme;
mod solver;
mod validate;

pub use bodies::{BodySpec, CantileverMode, FixedBox, Shape};
pub use domain::{Dimension, Discretization, Domain, KernelChoice, Plane};
pub use gear_pair::{
    AxisSpec, ContactPointChoice, DrivenFixed, DrivenSpec, DriverSpec, Faces, GearPairSpec,
    Inertia, TeethModelled,
};
pub use load::{case_source, embedded_source, load_case, CaseSource};
pub use probes::{ProbeFollow, ProbeSpec};
use problem::syntax_problem;
pub use problem::{CaseError, Problem};
pub use solver::{
    ArtificialStressParams, ContactChoice, Correction, FormulationChoice, PenaltyParams, Scheme,
    SchemeChoices, SolverSection, StressRate, ViscosityParams, DEFAULT_ARTIFICIAL_STRESS,
    RECOMMENDED_SURFACE_LAYERS,
};
use sph::equations::viscosity::ArtificialViscosity as SolverViscosity;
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
