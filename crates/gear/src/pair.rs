//! Two gears in mesh: working centre distance and pressure angle, contact ratio, backlash, and the poses that put
//! a chosen tooth pair in contact.
//!
//! Placement frame: driver centre at (0, 0), driven centre at (a_w, 0). The driver turns counter-clockwise, the
//! driven clockwise. The line of action runs from T1 = r_b1 (cos a_w, -sin a_w) on the driver's base circle to
//! T2 = (a_w - r_b2 cos a_w, r_b2 sin a_w) on the driven's, in the direction (sin a_w, cos a_w), which is the
//! direction the driver pushes the driven.

use crate::error::{metres, mm, GearError};
use crate::gear::{rotate, Flank, Gear};
use crate::involute::{inv, inv_inverse};
use std::f64::consts::FRAC_PI_2;

/// How a pair is mounted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairSpec {
    /// Centre distance a_w, metres; `None` for the zero-backlash distance of the nominal (unthinned) teeth.
    pub centre_distance: Option<f64>,
    /// Circumferential backlash j at the working pitch circle, metres, made by thinning each gear's teeth by j/2
    /// there (the thickness allowance split equally between the gears).
    pub backlash: f64,
}

impl Default for PairSpec {
    /// Zero-backlash centre distance, no thinning.
    fn default() -> Self {
        PairSpec {
            centre_distance: None,
            backlash: 0.0,
        }
    }
}

/// Where on the path of contact the first contacting tooth pair touches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactPoint {
    /// At the pitch point, on the line of centres.
    Pitch,
    /// At the point of the line of action r_b1 * angle from T1 (the driver's roll angle, radians).
    RollAngle(f64),
}

/// A rigid placement: the gear-frame outline is turned counter-clockwise by `rotation` about the origin, then
/// moved to `centre`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Where the gear centre goes, metres.
    pub centre: [f64; 2],
    /// Counter-clockwise rotation, radians, applied before the translation.
    pub rotation: f64,
}

impl Default for Pose {
    /// The gear frame itself.
    fn default() -> Self {
        Pose {
            centre: [0.0, 0.0],
            rotation: 0.0,
        }
    }
}

impl Pose {
    /// The image of the gear-frame point `p`.
    pub fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        let q = rotate(p, self.rotation);
        [q[0] + self.centre[0], q[1] + self.centre[1]]
    }

    /// The image of the gear-frame direction `v` (rotated only).
    pub fn apply_vector(&self, v: [f64; 2]) -> [f64; 2] {
        rotate(v, self.rotation)
    }
}

/// The line of action and the path of contact on it, placement frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineOfAction {
    /// Tangency point with the driver's base circle.
    pub t1: [f64; 2],
    /// Tangency point with the driven's base circle.
    pub t2: [f64; 2],
    /// Start of the path of contact, where the driven's tip circle crosses the line.
    pub start: [f64; 2],
    /// End of the path of contact, where the driver's tip circle crosses the line.
    pub end: [f64; 2],
    /// Unit direction from T1 to T2.
    pub direction: [f64; 2],
}

/// Two gears placed with a chosen tooth pair in contact (or `gap` apart), placement frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// Pose of the driver (centre (0, 0)); its tooth 0 points roughly along +x.
    pub driver: Pose,
    /// Pose of the driven (centre (a_w, 0)); its tooth 0 points roughly along -x.
    pub driven: Pose,
    /// Sense of the driver's rotation: +1.0, counter-clockwise (the driven turns clockwise).
    pub driver_spin: f64,
    /// The contact point on the driven's flank; with a gap the driver's flank is `gap` behind it along
    /// `-line_of_action`, and touches it there after turning on by gap / r_b1.
    pub contact_point: [f64; 2],
    /// Unit direction in which the driver pushes the driven at the contact (the line of action).
    pub line_of_action: [f64; 2],
    /// The driver flank in contact (of its tooth 0).
    pub driver_flank: Flank,
    /// The driven flank in contact (of its tooth 0).
    pub driven_flank: Flank,
}

/// Two gears in mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct GearPair {
    driver: Gear,
    driven: Gear,
    centre_distance: f64,
    zero_backlash_centre_distance: f64,
    working_pressure_angle: f64,
    backlash: f64,
    contact_ratio: f64,
}

fn pair_error(
    name: &'static str,
    value: impl Into<String>,
    allowed: impl Into<String>,
) -> GearError {
    GearError::parameter(name, value, allowed)
}

/// Zero-backlash working pressure angle of two involute gears with reference-circle tooth thicknesses s1, s2:
/// inv a_w = inv a + ((s1 + s2) / m - pi) / (z1 + z2), which for s = m (pi/2 + 2 x tan a) is the ISO 21771
/// inv a_w = inv a + 2 tan a (x1 + x2) / (z1 + z2).
fn zero_backlash_pressure_angle(g1: &Gear, g2: &Gear) -> f64 {
    let m = g1.module();
    let s = g1.tooth_thickness_reference() + g2.tooth_thickness_reference();
    let z = (g1.teeth() + g2.teeth()) as f64;
    inv_inverse(inv(g1.pressure_angle()) + (s / m - std::f64::consts::PI) / z)
}

/// Refuses two gears that cannot mesh at all: different modules or pressure angles.
fn check_mates(driver: &Gear, driven: &Gear) -> Result<(), GearError> {
    let m = driver.module();
    if (driven.module() - m).abs() > 1e-12 * m {
        return Err(pair_error(
            "module",
            format!("{} and {}", metres(m), metres(driven.module())),
            "the two gears of a pair need the same module",
        ));
    }
    if (driven.pressure_angle() - driver.pressure_angle()).abs() > 1e-12 {
        return Err(pair_error(
            "pressure_angle_deg",
            format!(
                "{} and {}",
                driver.pressure_angle().to_degrees(),
                driven.pressure_angle().to_degrees()
            ),
            "the two gears of a pair need the same pressure angle",
        ));
    }
    Ok(())
}

/// Roll length of the involute from the base circle to the tip circle.
fn tip_roll(g: &Gear) -> f64 {
    (g.tip_radius().powi(2) - g.base_radius().powi(2)).sqrt()
}

/// Refuses tips that interfere with the mate's fillet (the path of contact, of length `line` from T1 to T2 less
/// the tips' rolls, leaving an involute below its form radius) or cut the mate's root circle at centre distance
/// `a_w`.
fn check_tips(driver: &Gear, driven: &Gear, a_w: f64, line: f64) -> Result<(), GearError> {
    let form_roll = |g: &Gear| {
        (g.form_radius().powi(2) - g.base_radius().powi(2))
            .max(0.0)
            .sqrt()
    };
    for (name, mate, gear, which) in [
        ("driven", driven, driver, "driver"),
        ("driver", driver, driven, "driven"),
    ] {
        let reach = line - tip_roll(mate);
        if reach < form_roll(gear) {
            let radius = gear.base_radius().hypot(reach.max(0.0));
            return Err(pair_error(
                    "profile_shift",
                    format!("{} and {}", driver.profile_shift(), driven.profile_shift()),
                    format!(
                        "interference: the {name} gear's tip meets the {which} tooth {}, below its form radius {} \
                         (the fillet); raise the {which}'s profile shift",
                        if reach > 0.0 { format!("at radius {}", mm(radius)) } else { "inside its base circle".to_string() },
                        mm(gear.form_radius())
                    ),
                ));
        }
    }
    for (gear, mate, which) in [(driver, driven, "driver"), (driven, driver, "driven")] {
        let clearance = a_w - gear.tip_radius() - mate.root_radius();
        if clearance < 0.0 {
            return Err(pair_error(
                "center_distance",
                metres(a_w),
                format!(
                    "the {which}'s tip circle cuts the mate's root circle by {}",
                    mm(-clearance)
                ),
            ));
        }
    }
    Ok(())
}

impl GearPair {
    /// Mounts `driver` and `driven` as `spec` says.
    ///
    /// Refused: different modules or pressure angles; a negative backlash; a centre distance at which the teeth
    /// overlap or the base circles cross; a transverse contact ratio below 1; interference (a tip reaching the
    /// mate's fillet, i.e. the path of contact leaving either involute below its form radius); a tip that hits the
    /// mate's root circle.
    pub fn new(driver: Gear, driven: Gear, spec: PairSpec) -> Result<GearPair, GearError> {
        check_mates(&driver, &driven)?;
        let m = driver.module();
        let j = spec.backlash;
        if !(j.is_finite() && j >= 0.0) {
            return Err(pair_error("backlash", metres(j), "must be 0 or above"));
        }
        let a = driver.pressure_angle();
        let (r_b1, r_b2) = (driver.base_radius(), driven.base_radius());
        let a_ref = driver.reference_radius() + driven.reference_radius();
        let zero_backlash_centre_distance =
            a_ref * a.cos() / zero_backlash_pressure_angle(&driver, &driven).cos();
        let a_w = spec
            .centre_distance
            .unwrap_or(zero_backlash_centre_distance);
        if !(a_w.is_finite() && a_w > r_b1 + r_b2) {
            return Err(pair_error(
                "center_distance",
                metres(a_w),
                format!("must exceed the sum of the base radii, {}", mm(r_b1 + r_b2)),
            ));
        }
        let a_w_angle = ((r_b1 + r_b2) / a_w).acos();
        let (r_w1, r_w2) = (r_b1 / a_w_angle.cos(), r_b2 / a_w_angle.cos());
        let thin = |g: &Gear, r_w: f64| {
            g.with_thickness_allowance(j / 2.0 * g.reference_radius() / r_w)
                .map_err(|_| {
                    pair_error(
                        "backlash",
                        metres(j),
                        "thinning each gear's teeth by half of it leaves too thin a tip",
                    )
                })
        };
        let driver = thin(&driver, r_w1)?;
        let driven = thin(&driven, r_w2)?;
        let p_w = 2.0 * std::f64::consts::PI * r_w1 / driver.teeth() as f64;
        let s_w = |g: &Gear, r_w: f64| 2.0 * r_w * g.involute_half_angle(r_w);
        let backlash = p_w - s_w(&driver, r_w1) - s_w(&driven, r_w2);
        if backlash < -1e-12 * m {
            let least = a_ref * a.cos() / zero_backlash_pressure_angle(&driver, &driven).cos();
            return Err(pair_error(
                "center_distance",
                metres(a_w),
                format!(
                    "the teeth would overlap; at least {} for these teeth and backlash",
                    mm(least)
                ),
            ));
        }
        let backlash = backlash.max(0.0);
        let line = a_w * a_w_angle.sin();
        let contact_ratio = (tip_roll(&driver) + tip_roll(&driven) - line) / driver.base_pitch();
        if contact_ratio.is_nan() || contact_ratio < 1.0 {
            return Err(pair_error(
                "contact_ratio",
                format!("{contact_ratio:.4}"),
                "the transverse contact ratio must be at least 1 (more teeth, a smaller centre distance or larger \
                 tips raise it)",
            ));
        }
        check_tips(&driver, &driven, a_w, line)?;
        Ok(GearPair {
            driver,
            driven,
            centre_distance: a_w,
            zero_backlash_centre_distance,
            working_pressure_angle: a_w_angle,
            backlash,
            contact_ratio,
        })
    }

    /// The driver, teeth thinned for the backlash.
    pub fn driver(&self) -> &Gear {
        &self.driver
    }

    /// The driven gear, teeth thinned for the backlash.
    pub fn driven(&self) -> &Gear {
        &self.driven
    }

    /// Working centre distance a_w, metres.
    pub fn centre_distance(&self) -> f64 {
        self.centre_distance
    }

    /// Centre distance at which the nominal (unthinned) teeth mesh without backlash:
    /// a = (r1 + r2) cos a / cos a_w0, inv a_w0 = inv a + 2 tan a (x1 + x2) / (z1 + z2).
    pub fn zero_backlash_centre_distance(&self) -> f64 {
        self.zero_backlash_centre_distance
    }

    /// Working pressure angle a_w, radians: cos a_w = (r_b1 + r_b2) / a_w.
    pub fn working_pressure_angle(&self) -> f64 {
        self.working_pressure_angle
    }

    /// Working pitch radii (driver, driven): r_w = r_b / cos a_w, so r_w1 + r_w2 = a_w and r_w2 / r_w1 = z2 / z1.
    pub fn working_pitch_radii(&self) -> (f64, f64) {
        let c = self.working_pressure_angle.cos();
        (self.driver.base_radius() / c, self.driven.base_radius() / c)
    }

    /// Transverse contact ratio eps_a = (sqrt(r_a1^2 - r_b1^2) + sqrt(r_a2^2 - r_b2^2) - a_w sin a_w) / p_b.
    pub fn contact_ratio(&self) -> f64 {
        self.contact_ratio
    }

    /// Total circumferential backlash at the working pitch circle, metres: j = p_w - s_w1 - s_w2, which is the
    /// requested thinning plus what a centre distance above the zero-backlash one adds.
    pub fn backlash(&self) -> f64 {
        self.backlash
    }

    /// Roll angles of the driver (r_b1 * angle from T1 along the line of action) at the start and the end of the
    /// path of contact, radians.
    pub fn roll_angle_range(&self) -> (f64, f64) {
        let r_b1 = self.driver.base_radius();
        let line = self.centre_distance * self.working_pressure_angle.sin();
        (
            (line - tip_roll(&self.driven)) / r_b1,
            tip_roll(&self.driver) / r_b1,
        )
    }

    /// The line of action and the path of contact (placement frame).
    pub fn line_of_action(&self) -> LineOfAction {
        let (s, c) = self.working_pressure_angle.sin_cos();
        let direction = [s, c];
        let r_b1 = self.driver.base_radius();
        let r_b2 = self.driven.base_radius();
        let t1 = [r_b1 * c, -r_b1 * s];
        let t2 = [self.centre_distance - r_b2 * c, r_b2 * s];
        let (lo, hi) = self.roll_angle_range();
        let at = |d: f64| [t1[0] + d * direction[0], t1[1] + d * direction[1]];
        LineOfAction {
            t1,
            t2,
            start: at(lo * r_b1),
            end: at(hi * r_b1),
            direction,
        }
    }

    /// Turns both gears so that the driver's tooth 0 (its left flank, the leading one in counter-clockwise
    /// rotation) touches the driven's tooth 0 (its left flank) at `contact`, then turns the driver back by
    /// gap / r_b1 so that the flanks are `gap` (m) apart along the line of action.
    ///
    /// A gear-frame left-flank point at radius r_y has polar angle pi/2 + psi(r_y); the rotation that puts it on
    /// the contact point C is atan2(C - O) - pi/2 - psi(|C - O|).
    pub fn place(&self, contact: ContactPoint, gap: f64) -> Result<Placement, GearError> {
        let r_b1 = self.driver.base_radius();
        let (lo, hi) = self.roll_angle_range();
        let roll = match contact {
            ContactPoint::Pitch => self.working_pressure_angle.tan(),
            ContactPoint::RollAngle(t) => t,
        };
        let eps = 1e-12 * hi.abs().max(1.0);
        if !(roll >= lo - eps && roll <= hi + eps) {
            return Err(pair_error(
                "contact",
                format!("{} deg (driver roll angle)", roll.to_degrees()),
                format!(
                    "the path of contact runs from roll angle {:.4} to {:.4} deg",
                    lo.to_degrees(),
                    hi.to_degrees()
                ),
            ));
        }
        if !(gap.is_finite() && gap >= 0.0) {
            return Err(pair_error("initial_gap", metres(gap), "must be 0 or above"));
        }
        let line = self.line_of_action();
        let d = roll.clamp(lo, hi) * r_b1;
        let c = [
            line.t1[0] + d * line.direction[0],
            line.t1[1] + d * line.direction[1],
        ];
        let o2 = [self.centre_distance, 0.0];
        let rel = [c[0] - o2[0], c[1] - o2[1]];
        let rho1 = c[0]
            .hypot(c[1])
            .clamp(self.driver.form_radius(), self.driver.tip_radius());
        let rho2 = rel[0]
            .hypot(rel[1])
            .clamp(self.driven.form_radius(), self.driven.tip_radius());
        let theta1 =
            c[1].atan2(c[0]) - FRAC_PI_2 - self.driver.involute_half_angle(rho1) - gap / r_b1;
        let theta2 = rel[1].atan2(rel[0]) - FRAC_PI_2 - self.driven.involute_half_angle(rho2);
        Ok(Placement {
            driver: Pose {
                centre: [0.0, 0.0],
                rotation: theta1,
            },
            driven: Pose {
                centre: o2,
                rotation: theta2,
            },
            driver_spin: 1.0,
            contact_point: c,
            line_of_action: line.direction,
            driver_flank: Flank::Left,
            driven_flank: Flank::Left,
        })
    }
}
