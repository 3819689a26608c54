//! Analytical mesh stiffness of a spur gear pair by the potential-energy method, independent of the SPH solver:
//! the reference the solver's loaded mesh analysis is checked against (docs/mesh-stiffness-model.md).
//!
//! One tooth pair in contact at the driver roll angle phi (the contact point lies r_b1 phi from T1 along the
//! line of action, as in [`GearPair::place`]) is a chain of springs:
//!
//!   1/k = 1/k_h + sum over both gears (1/k_b + 1/k_s + 1/k_a + 1/k_f),
//!
//! k_h the contact: by default the flattening of both flanks under the Hertz pressure of the pair's load
//! (Weber & Banaschek 1953), which depends on the load; or Yang & Sun's constant pi E' / 4 (1985). Bending, shear
//! and axial compliance of the tooth as a cantilever of variable section on its involute (Yang & Lin 1987, Tian
//! 2004, Chen & Shao 2011); the fillet foundation of Sainsot et al. (2004). The mesh stiffness sums the pairs in
//! contact at once, phi + j 2 pi / z1, which share the load so that they deflect alike.
//!
//! All stiffnesses are per metre of face width (N/m per m, i.e. N/m^2), as the solver's 2D models are.

mod cantilever;
mod flattening;
mod foundation;
mod quadrature;

use crate::error::GearError;
use crate::pair::GearPair;
use cantilever::{Moduli, ToothInvolute};
use flattening::ContactGeometry;
pub use foundation::{FilletFoundation, FILLET_RIM_RATIO_RANGE, FILLET_ROOT_HALF_ANGLE_RANGE};
use quadrature::GaussLegendre;
use std::f64::consts::PI;

/// Gauss-Legendre points per integral by default: 16 already agree with 64 to 2e-10 relative, 32 to rounding.
pub const DEFAULT_QUADRATURE_POINTS: usize = 32;

/// Fixed-point iterations sharing a mesh's load between its pairs; each changes the shares by a factor of the
/// order of the flattening's share of the compliance times the log's slope (about 0.1), so 1e-13 takes some 15.
const MAX_LOAD_SHARE_ITERATIONS: usize = 200;

/// Relative change of every pair's stiffness below which the load shares are converged.
const LOAD_SHARE_TOLERANCE: f64 = 1e-13;

/// Which 2D idealisation the stiffness is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlaneModel {
    /// Plane strain (eps_zz = 0, the middle of a wide face): the solver's 2D default.
    /// Every in-plane response to a given load is that of plane stress with E' = E / (1 - nu^2) and
    /// nu' = nu / (1 - nu), so E' replaces E in the bending, axial, fillet and Hertz terms, while the in-plane
    /// shear modulus E' / (2 (1 + nu')) = E / (2 (1 + nu)) = G stays. Hertz then reads pi E / (4 (1 - nu^2)).
    PlaneStrain,
    /// Plane stress (a thin disc, sigma_zz = 0): E in every term, G = E / (2 (1 + nu)), Hertz pi E / 4.
    PlaneStress,
}

impl PlaneModel {
    /// The in-plane Young's modulus of the model: E / (1 - nu^2) in plane strain, E in plane stress.
    pub fn modulus(self, young: f64, poisson: f64) -> f64 {
        match self {
            PlaneModel::PlaneStrain => young / (1.0 - poisson * poisson),
            PlaneModel::PlaneStress => young,
        }
    }

    /// The in-plane Poisson's ratio of the model: nu / (1 - nu) in plane strain, nu in plane stress.
    pub fn poisson(self, poisson: f64) -> f64 {
        match self {
            PlaneModel::PlaneStrain => poisson / (1.0 - poisson),
            PlaneModel::PlaneStress => poisson,
        }
    }
}

/// How the contact between the flanks enters the chain of springs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactCompliance {
    /// Both flanks flattened under the Hertz pressure of the load each pair carries, from the contact point to
    /// the tooth's centreline (Weber & Banaschek 1953; `flattening.rs`). `line_load` is the mesh's normal force
    /// along the line of action per metre of face width, N/m; a single pair carries all of it, pairs in contact
    /// at once share it. This is the displacement a finite-element model or the solver measures at the contact.
    Flattening {
        /// Normal load of the mesh per unit face width, N/m.
        line_load: f64,
    },
    /// Yang & Sun's (1985) k_h = pi E' / 4, independent of the load and the curvatures: 3 to 4 times stiffer
    /// than the flattening at line loads of 100-1000 N/mm, and the usual choice of the potential-energy
    /// literature.
    YangSun,
}

/// Material, body and numerics of the stiffness model. Both gears are of the same material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshStiffnessParams {
    /// Young's modulus E, Pa.
    pub young_modulus: f64,
    /// Poisson's ratio nu.
    pub poisson_ratio: f64,
    /// Plane strain (default) or plane stress.
    pub plane: PlaneModel,
    /// Radius r_int at which each gear's body is held (bore or inner rim radius), driver then driven, metres.
    /// It sets Sainsot's h_f = r_f / r_int.
    pub inner_radii: [f64; 2],
    /// Whether the fillet-foundation (gear body) compliance is included (default true). Without it the teeth
    /// are built in rigidly at the root circle.
    pub fillet_foundation: bool,
    /// The contact's compliance (default: the flattening at the line load given to [`MeshStiffnessParams::new`]).
    pub contact: ContactCompliance,
    /// Gauss-Legendre points per integral (default [`DEFAULT_QUADRATURE_POINTS`]).
    pub quadrature_points: usize,
}

impl MeshStiffnessParams {
    /// Material `young_modulus` (Pa) and `poisson_ratio`, bodies held at `inner_radii` (driver, driven; m), the
    /// mesh loaded by `line_load` (normal force along the line of action per unit face width, N/m); plane
    /// strain, fillet foundation and contact flattening included, [`DEFAULT_QUADRATURE_POINTS`] points.
    pub fn new(
        young_modulus: f64,
        poisson_ratio: f64,
        inner_radii: [f64; 2],
        line_load: f64,
    ) -> Self {
        MeshStiffnessParams {
            young_modulus,
            poisson_ratio,
            plane: PlaneModel::PlaneStrain,
            inner_radii,
            fillet_foundation: true,
            contact: ContactCompliance::Flattening { line_load },
            quadrature_points: DEFAULT_QUADRATURE_POINTS,
        }
    }

    /// The in-plane Young's modulus of [`MeshStiffnessParams::plane`].
    pub fn plane_modulus(&self) -> f64 {
        self.plane.modulus(self.young_modulus, self.poisson_ratio)
    }

    /// The shear modulus G = E / (2 (1 + nu)), the same in plane strain and plane stress.
    pub fn shear_modulus(&self) -> f64 {
        self.young_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// The in-plane Poisson's ratio of [`MeshStiffnessParams::plane`].
    pub fn plane_poisson(&self) -> f64 {
        self.plane.poisson(self.poisson_ratio)
    }

    /// Yang & Sun's Hertz stiffness of a line contact per unit face width, k_h = pi E' / 4 (pi E / (4 (1 - nu^2))
    /// in plane strain), the contact of [`ContactCompliance::YangSun`]. It depends neither on the load nor on the
    /// curvatures.
    pub fn hertz_stiffness(&self) -> f64 {
        PI * self.plane_modulus() / 4.0
    }

    /// The contact stiffness of one pair at `geometry` carrying `line_load` (N/m; unused by Yang & Sun).
    fn contact_stiffness(&self, geometry: &ContactGeometry, line_load: f64) -> f64 {
        match self.contact {
            ContactCompliance::Flattening { .. } => {
                1.0 / geometry.compliance(line_load, self.plane_modulus(), self.plane_poisson())
            }
            ContactCompliance::YangSun => self.hertz_stiffness(),
        }
    }

    /// The mesh's line load of the flattening; none for Yang & Sun.
    pub fn line_load(&self) -> Option<f64> {
        match self.contact {
            ContactCompliance::Flattening { line_load } => Some(line_load),
            ContactCompliance::YangSun => None,
        }
    }

    fn validate(&self) -> Result<(), GearError> {
        let e = self.young_modulus;
        if !(e.is_finite() && e > 0.0) {
            return Err(GearError::parameter(
                "young_modulus",
                format!("{e} Pa"),
                "must be finite and above 0",
            ));
        }
        let nu = self.poisson_ratio;
        if !(nu > -1.0 && nu < 0.5) {
            return Err(GearError::parameter(
                "poisson_ratio",
                format!("{nu}"),
                "must lie between -1 and 0.5 (both excluded)",
            ));
        }
        if let Some(w) = self.line_load() {
            if !(w.is_finite() && w > 0.0) {
                return Err(GearError::parameter(
                    "line_load",
                    format!("{w} N/m"),
                    "must be finite and above 0 (the contact flattening depends on the load)",
                ));
            }
        }
        if self.quadrature_points < 2 {
            return Err(GearError::parameter(
                "quadrature_points",
                self.quadrature_points.to_string(),
                "at least 2",
            ));
        }
        Ok(())
    }
}

/// The stiffness of one tooth's compliance parts, per unit face width (N/m^2); each is 1 / compliance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToothStiffness {
    /// Bending, k_b.
    pub k_b: f64,
    /// Shear, k_s.
    pub k_s: f64,
    /// Axial compression (or tension), k_a. Infinite where the load is perpendicular to the centreline.
    pub k_a: f64,
    /// Fillet foundation (gear body), k_f; infinite when the foundation is left out.
    pub k_f: f64,
}

impl ToothStiffness {
    /// The tooth's compliance 1/k_b + 1/k_s + 1/k_a + 1/k_f, m^2/N.
    pub fn compliance(&self) -> f64 {
        1.0 / self.k_b + 1.0 / self.k_s + 1.0 / self.k_a + 1.0 / self.k_f
    }
}

/// The springs in series of one tooth pair at one contact position, per unit face width (N/m^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToothPairCompliance {
    /// Driver roll angle of the contact, radians.
    pub roll_angle: f64,
    /// Contact stiffness k_h: the flanks' flattening at `line_load`, or Yang & Sun's constant.
    pub k_h: f64,
    /// The normal load this pair carries per unit face width, N/m; none with Yang & Sun's contact.
    pub line_load: Option<f64>,
    /// The driver tooth's parts.
    pub driver: ToothStiffness,
    /// The driven tooth's parts.
    pub driven: ToothStiffness,
    /// The pair's stiffness, 1 / (1/k_h + driver compliance + driven compliance).
    pub k_total: f64,
    /// Warning: a gear's h_f or theta_f lies outside the range Sainsot's coefficients were fitted on, so the
    /// fillet term is extrapolated (see [`FilletFoundation::within_fit`]). Always false without the foundation.
    pub fillet_extrapolated: bool,
}

/// Sainsot's foundation of the driver and the driven gear for `params`' inner radii.
pub fn fillet_foundations(
    pair: &GearPair,
    params: &MeshStiffnessParams,
) -> Result<[FilletFoundation; 2], GearError> {
    Ok([
        FilletFoundation::of(pair.driver(), params.inner_radii[0])?,
        FilletFoundation::of(pair.driven(), params.inner_radii[1])?,
    ])
}

/// Roll parameters (tan of the pressure angle at the contact) of the driver and the driven flank for driver
/// roll angle `roll_angle`: the contact lies r_b1 phi from T1 and a_w sin a_w - r_b1 phi from T2.
fn flank_rolls(pair: &GearPair, roll_angle: f64) -> [f64; 2] {
    let r_b1 = pair.driver().base_radius();
    let line = pair.centre_distance() * pair.working_pressure_angle().sin();
    [
        roll_angle,
        (line - r_b1 * roll_angle) / pair.driven().base_radius(),
    ]
}

/// Tolerance on the ends of the path of contact, radians of roll (rounding of the end points).
fn path_tolerance(pair: &GearPair) -> f64 {
    1e-12 * pair.roll_angle_range().1.abs().max(1.0)
}

/// The stiffness of one tooth pair in contact at driver roll angle `roll_angle` (radians), with each part; the
/// pair carries the whole line load of the params' contact.
///
/// Refused: a roll angle off the path of contact ([`GearPair::roll_angle_range`]); a material, line load or
/// quadrature outside its range; an inner radius not between 0 and the gear's root radius (only with the
/// foundation).
pub fn tooth_pair_stiffness(
    pair: &GearPair,
    roll_angle: f64,
    params: &MeshStiffnessParams,
) -> Result<ToothPairCompliance, GearError> {
    let parts = PairParts::at(pair, roll_angle, params)?;
    Ok(parts.carrying(params, params.line_load()))
}

/// The load-independent parts of one tooth pair at one roll angle, and where its flanks touch.
struct PairParts {
    roll_angle: f64,
    driver: ToothStiffness,
    driven: ToothStiffness,
    geometry: ContactGeometry,
    fillet_extrapolated: bool,
}

impl PairParts {
    /// Refused as [`tooth_pair_stiffness`].
    fn at(
        pair: &GearPair,
        roll_angle: f64,
        params: &MeshStiffnessParams,
    ) -> Result<PairParts, GearError> {
        params.validate()?;
        let (lo, hi) = pair.roll_angle_range();
        let eps = path_tolerance(pair);
        if !(roll_angle >= lo - eps && roll_angle <= hi + eps) {
            return Err(GearError::parameter(
                "roll_angle",
                format!("{} deg", roll_angle.to_degrees()),
                format!(
                    "the path of contact runs from driver roll angle {:.4} to {:.4} deg",
                    lo.to_degrees(),
                    hi.to_degrees()
                ),
            ));
        }
        let foundations = if params.fillet_foundation {
            Some(fillet_foundations(pair, params)?)
        } else {
            None
        };
        let rule = GaussLegendre::new(params.quadrature_points);
        let moduli = Moduli {
            young: params.plane_modulus(),
            shear: params.shear_modulus(),
        };
        let rolls = flank_rolls(pair, roll_angle.clamp(lo, hi));
        let mut depths = [0.0; 2];
        let mut tooth = |k: usize| -> ToothStiffness {
            let gear = if k == 0 { pair.driver() } else { pair.driven() };
            let c = ToothInvolute::of(gear).compliance(rolls[k], moduli, &rule);
            let [x_c, y_c] = c.contact;
            // The flattening reaches from the contact point to the centreline along the load line.
            depths[k] = x_c / c.load_angle.cos();
            let fillet = foundations.map_or(0.0, |f| {
                // Where the load line crosses the centreline, above the root circle.
                let u_f = y_c - x_c * c.load_angle.tan() - gear.root_radius();
                f[k].compliance(u_f, c.load_angle, moduli.young)
            });
            ToothStiffness {
                k_b: 1.0 / c.bending,
                k_s: 1.0 / c.shear,
                k_a: 1.0 / c.axial,
                k_f: 1.0 / fillet,
            }
        };
        let (driver, driven) = (tooth(0), tooth(1));
        let curvature_radii = [
            pair.driver().base_radius() * rolls[0],
            pair.driven().base_radius() * rolls[1],
        ];
        Ok(PairParts {
            roll_angle,
            driver,
            driven,
            geometry: ContactGeometry {
                curvature_radii,
                depths,
            },
            fillet_extrapolated: foundations.is_some_and(|f| f.iter().any(|f| !f.within_fit)),
        })
    }

    /// The pair's springs when it carries `line_load` (N/m; none with Yang & Sun's contact).
    fn carrying(
        &self,
        params: &MeshStiffnessParams,
        line_load: Option<f64>,
    ) -> ToothPairCompliance {
        let k_h = params.contact_stiffness(&self.geometry, line_load.unwrap_or(0.0));
        ToothPairCompliance {
            roll_angle: self.roll_angle,
            k_h,
            line_load,
            driver: self.driver,
            driven: self.driven,
            k_total: 1.0 / (1.0 / k_h + self.driver.compliance() + self.driven.compliance()),
            fillet_extrapolated: self.fillet_extrapolated,
        }
    }
}

/// The pairs' stiffnesses when they share `line_load` (none: Yang & Sun, no sharing to find). Pairs in contact at
/// once deflect alike along the line of action, so each carries w_j = W k_j / sum k, with k_j the secant
/// stiffness at w_j: a fixed point, found by iteration from equal shares.
fn share_the_load(
    parts: &[PairParts],
    params: &MeshStiffnessParams,
    line_load: Option<f64>,
) -> Result<Vec<ToothPairCompliance>, GearError> {
    let Some(total) = line_load else {
        return Ok(parts.iter().map(|p| p.carrying(params, None)).collect());
    };
    let n = parts.len() as f64;
    let mut pairs: Vec<_> = parts
        .iter()
        .map(|p| p.carrying(params, Some(total / n)))
        .collect();
    for _ in 0..MAX_LOAD_SHARE_ITERATIONS {
        let sum: f64 = pairs.iter().map(|p| p.k_total).sum();
        let next: Vec<_> = parts
            .iter()
            .zip(&pairs)
            .map(|(p, now)| p.carrying(params, Some(total * now.k_total / sum)))
            .collect();
        let converged = next
            .iter()
            .zip(&pairs)
            .all(|(a, b)| (a.k_total - b.k_total).abs() <= LOAD_SHARE_TOLERANCE * b.k_total);
        pairs = next;
        if converged {
            return Ok(pairs);
        }
    }
    Err(GearError::parameter(
        "line_load",
        format!("{total} N/m"),
        "the pairs' load shares did not converge",
    ))
}

/// One tooth pair of those in contact at once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairInContact {
    /// Its driver roll angle, radians.
    pub roll_angle: f64,
    /// Its stiffness, N/m^2.
    pub stiffness: f64,
}

/// The mesh stiffness at one position: the tooth pairs in contact at once act in parallel.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshStiffness {
    /// Driver roll angle of the first pair, radians.
    pub roll_angle: f64,
    /// Sum of the stiffnesses of the pairs in contact, N/m^2.
    pub k_mesh: f64,
    /// How many pairs are in contact.
    pub pairs_in_contact: usize,
    /// The first pair's share of the load, k_1 / k_mesh: the pairs deflect alike along the line of action
    /// (rigid bodies, no profile errors), so each carries load in proportion to its stiffness.
    pub load_share_first: f64,
    /// Every pair in contact, in increasing roll angle.
    pub pairs: Vec<PairInContact>,
}

/// The mesh stiffness with the first pair at driver roll angle `roll_angle`: that pair and those one or more
/// angular base pitches 2 pi / z1 ahead or behind it that lie on the path of contact.
///
/// Refused as [`tooth_pair_stiffness`].
pub fn mesh_stiffness(
    pair: &GearPair,
    roll_angle: f64,
    params: &MeshStiffnessParams,
) -> Result<MeshStiffness, GearError> {
    let first = PairParts::at(pair, roll_angle, params)?;
    let (lo, hi) = pair.roll_angle_range();
    let eps = path_tolerance(pair);
    let pitch = 2.0 * PI / pair.driver().teeth() as f64;
    let behind = ((roll_angle - lo + eps) / pitch).floor() as i64;
    let ahead = ((hi + eps - roll_angle) / pitch).floor() as i64;
    let mut parts = Vec::new();
    let mut first = Some(first);
    for j in -behind..=ahead {
        let phi = roll_angle + j as f64 * pitch;
        let part = match if j == 0 { first.take() } else { None } {
            Some(p) => p,
            None => PairParts::at(pair, phi.clamp(lo, hi), params)?,
        };
        // The clamp only rounds an end point onto the path; the pair is reported at its own angle.
        parts.push(PairParts {
            roll_angle: phi,
            ..part
        });
    }
    let compliances = share_the_load(&parts, params, params.line_load())?;
    let pairs: Vec<PairInContact> = compliances
        .iter()
        .map(|c| PairInContact {
            roll_angle: c.roll_angle,
            stiffness: c.k_total,
        })
        .collect();
    let k_mesh: f64 = pairs.iter().map(|p| p.stiffness).sum();
    let first = compliances[behind as usize].k_total;
    Ok(MeshStiffness {
        roll_angle,
        k_mesh,
        pairs_in_contact: pairs.len(),
        load_share_first: first / k_mesh,
        pairs,
    })
}

/// The mesh stiffness through one base pitch and its summary.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshCycle {
    /// The positions, first-pair roll angles at the midpoints of `n` equal steps of one angular base pitch from
    /// the start of the path of contact.
    pub positions: Vec<MeshStiffness>,
    /// Mean mesh stiffness over the pitch (the time mean at constant speed), N/m^2.
    pub mean: f64,
    /// Least mesh stiffness over the positions, N/m^2.
    pub min: f64,
    /// Greatest mesh stiffness over the positions, N/m^2.
    pub max: f64,
    /// Stiffness of one tooth pair in contact at the pitch point (roll angle tan a_w), N/m^2.
    pub single_pair_at_pitch: f64,
    /// Fraction of the positions with two or more pairs in contact; for 1 <= eps_alpha < 2 it is
    /// eps_alpha - 1 to within 1/n.
    pub double_contact_fraction: f64,
    /// Mean number of pairs in contact: eps_alpha to within 1/n.
    pub mean_pairs_in_contact: f64,
}

/// The mesh stiffness at `n_positions` positions through one base pitch, with its mean, extremes, the
/// single-pair stiffness at the pitch point and the share of double contact.
///
/// Refused: fewer than 1 position; otherwise as [`tooth_pair_stiffness`].
pub fn mesh_cycle(
    pair: &GearPair,
    n_positions: usize,
    params: &MeshStiffnessParams,
) -> Result<MeshCycle, GearError> {
    if n_positions == 0 {
        return Err(GearError::parameter(
            "n_positions",
            "0",
            "at least 1 position",
        ));
    }
    let (lo, _) = pair.roll_angle_range();
    let pitch = 2.0 * PI / pair.driver().teeth() as f64;
    let positions = (0..n_positions)
        .map(|k| {
            let phi = lo + (k as f64 + 0.5) * pitch / n_positions as f64;
            mesh_stiffness(pair, phi, params)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let n = n_positions as f64;
    let pitch_point = pair.working_pressure_angle().tan();
    Ok(MeshCycle {
        mean: positions.iter().map(|p| p.k_mesh).sum::<f64>() / n,
        min: positions
            .iter()
            .map(|p| p.k_mesh)
            .fold(f64::INFINITY, f64::min),
        max: positions.iter().map(|p| p.k_mesh).fold(0.0, f64::max),
        single_pair_at_pitch: tooth_pair_stiffness(pair, pitch_point, params)?.k_total,
        double_contact_fraction: positions.iter().filter(|p| p.pairs_in_contact >= 2).count()
            as f64
            / n,
        mean_pairs_in_contact: positions.iter().map(|p| p.pairs_in_contact).sum::<usize>() as f64
            / n,
        positions,
    })
}
