//! `[gear_pair]`: the two gears, how they are cut and mounted, and how each is held or driven.

use super::solver::RECOMMENDED_SURFACE_LAYERS;
use super::STEEL;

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

/// How the end faces of a 3D gear model are held (`gear_pair.faces`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Faces {
    /// Free end faces: plane stress near them (`"free"`, default).
    Free,
    /// Plane strain (`"plane_strain"`): every particle of both gears is held along the axis, so that a 3D run is
    /// the 2D plane-strain model over the face width. Holding only the end faces' particles is not plane strain
    /// in SPH: the layers within a kernel support of a face still feel the missing neighbours beyond it.
    PlaneStrain,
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
    /// `crowning`: lead crowning C_beta, m, >= 0 (3D only): the flank's contact surface is relieved
    /// parabolically along the face, from 0 at mid face to C_beta at both end faces. Default 0.
    pub crowning: f64,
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
    /// `crowning`: lead crowning C_beta, m, >= 0 (3D only), as the driver's. Default 0.
    pub crowning: f64,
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
    /// `faces`: `"free"` | `"plane_strain"` (3D only). Default `"free"`.
    pub faces: Faces,
    /// `misalignment`: the mesh misalignment F_beta over the face width, m, >= 0 (3D only): the driven gear is
    /// tilted about the normal of the plane of action, so that the gap along the line of action grows linearly
    /// from `initial_gap` at the end face of smallest z to `initial_gap + misalignment` at the other. Default 0.
    pub misalignment: f64,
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
            faces: Faces::Free,
            misalignment: 0.0,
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
                crowning: 0.0,
            },
            driven: DrivenSpec {
                teeth: 42,
                profile_shift: 0.0,
                fixed: DrivenFixed::Rim,
                axis: AxisSpec::DEFAULT,
                crowning: 0.0,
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
