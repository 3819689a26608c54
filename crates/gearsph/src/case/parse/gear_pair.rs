//! `[gear_pair]`: the pair's keys, the point of first contact, the teeth modelled, and each gear's own table.

use crate::case::choices::CaseChoice;
use crate::case::reader::{number_value, quote, Invalid, TableReader};
use crate::case::{
    AxisSpec, ContactPointChoice, Dimension, DrivenFixed, DrivenSpec, DriverSpec, Faces,
    GearPairSpec, Inertia, Problem, TeethModelled,
};
use toml::Value;

/// The keys of the face width's own effects, read in 3D only: `faces` and `misalignment` of `[gear_pair]`.
const THREE_D_KEYS: [&str; 2] = ["faces", "misalignment"];

/// Refuses `keys` of table `t` in a 2D case.
fn refuse_in_2d(p: &mut Vec<Problem>, t: &TableReader, keys: &[&str], dimension: Dimension) {
    if dimension == Dimension::Three {
        return;
    }
    for key in keys.iter().filter(|k| t.has(k)) {
        p.push(Problem::new(
            t.key(key),
            "applies only to 3D models (domain.dimension = 3): the face width's own effects; remove it in 2D",
        ));
    }
}

/// `[gear_pair]`, with `layers_default` (the scheme's) for `surface_layers`; in 2D the 3D-only keys are refused.
pub(super) fn gear_pair(
    p: &mut Vec<Problem>,
    t: &mut TableReader,
    layers_default: u32,
    dimension: Dimension,
) -> GearPairSpec {
    let d = GearPairSpec {
        surface_layers: layers_default,
        ..GearPairSpec::paper()
    };
    let contact = contact_point(p, t, d.contact);
    let teeth = teeth_modelled(p, t, d.teeth);
    let module = t.number_or(p, "module", d.module);
    let pressure_angle_deg = t.number_or(p, "pressure_angle_deg", d.pressure_angle_deg);
    let face_width = t.number_or(p, "face_width", d.face_width);
    refuse_in_2d(p, t, &THREE_D_KEYS, dimension);
    let faces = t.choice(p, "faces", Faces::CHOICES, d.faces);
    let misalignment = t.number_or(p, "misalignment", d.misalignment);
    let addendum = t.number_or(p, "addendum", d.addendum);
    let dedendum = t.number_or(p, "dedendum", d.dedendum);
    let root_radius = t.number_or(p, "root_radius", d.root_radius);
    let backlash = t.number_or(p, "backlash", d.backlash);
    let initial_gap = t.number_or(p, "initial_gap", d.initial_gap);
    let rim = t.number_or(p, "rim", d.rim);
    let hold_depth = t.number_or(p, "hold_depth", d.hold_depth);
    let bore = t.number_or(p, "bore", d.bore);
    let surface_layers = surface_layers(p, t, d.surface_layers);
    let material = t.string_or(p, "material", &d.material);
    let driver = driver(p, t, &d.driver, dimension);
    let driven = driven(p, t, &d.driven, dimension);
    GearPairSpec {
        module,
        pressure_angle_deg,
        face_width,
        faces,
        misalignment,
        addendum,
        dedendum,
        root_radius,
        backlash,
        contact,
        initial_gap,
        teeth,
        rim,
        hold_depth,
        bore,
        surface_layers,
        material,
        driver,
        driven,
    }
}

/// `contact`: `"pitch"` or the pinion's roll angle in degrees.
fn contact_point(
    p: &mut Vec<Problem>,
    t: &mut TableReader,
    default: ContactPointChoice,
) -> ContactPointChoice {
    match t.value("contact") {
        None => default,
        Some(Value::String(s)) if s == "pitch" => ContactPointChoice::Pitch,
        Some(v @ (Value::Integer(_) | Value::Float(_))) => match number_value(v) {
            Ok(x) => ContactPointChoice::RollAngleDeg(x),
            Err(m) => {
                p.push(Problem::with_value(t.key("contact"), quote(v), m));
                default
            }
        },
        Some(v) => {
            t.wrong(
                p,
                "contact",
                v,
                "\"pitch\" or the pinion's roll angle in degrees (a number)",
            );
            default
        }
    }
}

/// `teeth`: a count of teeth modelled per gear or `"all"`.
fn teeth_modelled(
    p: &mut Vec<Problem>,
    t: &mut TableReader,
    default: TeethModelled,
) -> TeethModelled {
    match t.value("teeth") {
        None => default,
        Some(Value::String(s)) if s == "all" => TeethModelled::All,
        Some(Value::Integer(n)) => match u32::try_from(*n) {
            Ok(n) => TeethModelled::Count(n),
            Err(_) => {
                p.push(Problem::with_value(
                    t.key("teeth"),
                    n.to_string(),
                    "expected a count >= 1 or \"all\"",
                ));
                default
            }
        },
        Some(v) => {
            t.wrong(p, "teeth", v, "a tooth count (an integer) or \"all\"");
            default
        }
    }
}

/// `surface_layers`: an integer from 0 to [`gear::MAX_FITTED_LAYERS`].
fn surface_layers(p: &mut Vec<Problem>, t: &mut TableReader, default: u32) -> u32 {
    let layers = t.number_or(p, "surface_layers", default as f64);
    if layers.fract() == 0.0 && (0.0..=gear::MAX_FITTED_LAYERS as f64).contains(&layers) {
        layers as u32
    } else {
        p.push(Problem::with_value(
            "gear_pair.surface_layers",
            layers.to_string(),
            format!(
                "an integer from 0 (square lattice) to {}",
                gear::MAX_FITTED_LAYERS
            ),
        ));
        default
    }
}

/// `[gear_pair.driver]`: on its axis when `torque` or `inertia` is given.
fn driver(
    p: &mut Vec<Problem>,
    t: &mut TableReader,
    d: &DriverSpec,
    dimension: Dimension,
) -> DriverSpec {
    let mut dt = t.table_or_empty(p, "driver");
    refuse_in_2d(p, &dt, &["crowning"], dimension);
    let driver = DriverSpec {
        teeth: tooth_count(p, &mut dt, d.teeth),
        profile_shift: dt.number_or(p, "profile_shift", d.profile_shift),
        speed_rpm: dt.number_or(p, "speed_rpm", d.speed_rpm),
        axis: (dt.has("torque") || dt.has("inertia")).then(|| axis(p, &mut dt)),
        crowning: dt.number_or(p, "crowning", d.crowning),
    };
    dt.finish(p, &|k| {
        (k == "fixed").then(|| "`fixed` is a key of the driven gear".to_string())
    });
    driver
}

/// `[gear_pair.driven]`: `torque` and `inertia` are read only with `fixed = "axis"`.
fn driven(
    p: &mut Vec<Problem>,
    t: &mut TableReader,
    d: &DrivenSpec,
    dimension: Dimension,
) -> DrivenSpec {
    let mut dn = t.table_or_empty(p, "driven");
    refuse_in_2d(p, &dn, &["crowning"], dimension);
    let driven = DrivenSpec {
        teeth: tooth_count(p, &mut dn, d.teeth),
        profile_shift: dn.number_or(p, "profile_shift", d.profile_shift),
        fixed: dn.choice(p, "fixed", DrivenFixed::CHOICES, d.fixed),
        axis: axis(p, &mut dn),
        crowning: dn.number_or(p, "crowning", d.crowning),
    };
    if driven.fixed != DrivenFixed::Axis {
        for key in ["torque", "inertia"].into_iter().filter(|k| dn.has(k)) {
            p.push(Problem::new(
                dn.key(key),
                "is read only for a driven gear on its axis: set gear_pair.driven.fixed = \"axis\"",
            ));
        }
    }
    dn.finish(p, &|k| {
        (k == "speed_rpm").then(|| {
            "`speed_rpm` is a key of the driver; the driven gear starts at rest".to_string()
        })
    });
    driven
}

/// `torque` and `inertia` of a gear on its axis (`inertia`: `"gear"` or a number).
fn axis(p: &mut Vec<Problem>, t: &mut TableReader) -> AxisSpec {
    let torque = t.number_or(p, "torque", AxisSpec::DEFAULT.torque);
    let inertia = match t.value("inertia") {
        None => Inertia::Gear,
        Some(Value::String(s)) if s == "gear" => Inertia::Gear,
        Some(v) => match number_value(v) {
            Ok(x) => Inertia::Value(x),
            Err(_) => {
                t.wrong(p, "inertia", v, "\"gear\" or a moment of inertia in kg m^2");
                Inertia::Gear
            }
        },
    };
    AxisSpec { torque, inertia }
}

fn tooth_count(p: &mut Vec<Problem>, t: &mut TableReader, default: u32) -> u32 {
    match t.integer(p, "teeth") {
        Ok(None) | Err(Invalid) => default,
        Ok(Some(n)) => u32::try_from(n).unwrap_or_else(|_| {
            p.push(Problem::with_value(
                t.key("teeth"),
                n.to_string(),
                "expected a tooth count >= 5",
            ));
            default
        }),
    }
}
