//! Typing a parsed TOML document into a [`Case`]: the schema of the case file. Each section's reader asks for its
//! keys; unknown keys, wrong types, vector lengths and shape names are reported here, ranges in `validate`.

use super::choices::CaseChoice;
use super::keys::{elsewhere, shape_key_hint, SECTION_KEYS, SHAPES_2D, SHAPES_3D, SHAPE_KEYS};
use super::reader::{number_value, quote, suggest, Invalid, TableReader};
use super::*;
use toml::Value;

/// The result of typing: a case with defaults in place of every wrong value, and the problems found.
pub(super) struct Parsed {
    pub case: Case,
    pub problems: Vec<Problem>,
    /// Bodies whose shape could not be read, left out of the geometric checks of `validate` (their shape is a
    /// stand-in).
    pub tainted_bodies: Vec<bool>,
}

pub(super) fn parse(doc: &toml::Table) -> Parsed {
    let mut p = Vec::new();
    let paper = Case::paper();
    let mut root = TableReader::new("", Some(doc));
    let title = root.string_or(&mut p, "title", "");

    let mut t = root.table_or_empty(&mut p, "domain");
    let (domain, dim) = domain(&mut p, &mut t);
    t.finish(&mut p, &|k| elsewhere("domain", k));

    let mut t = root.table_or_empty(&mut p, "discretization");
    let discretization = discretization(&mut p, &mut t, &paper.discretization);
    t.finish(&mut p, &|k| elsewhere("discretization", k));

    let mut t = root.table_or_empty(&mut p, "solver");
    let solver = solver(&mut p, &mut t, &paper.solver, domain.dimension);
    let layers_default = solver.scheme.choices(domain.dimension).surface_layers;
    t.finish(&mut p, &|k| elsewhere("solver", k));

    let materials = materials(&mut p, &mut root);

    let has_bodies = matches!(doc.get("body"), Some(Value::Array(a)) if !a.is_empty());
    let gear_pair = if root.has("gear_pair") || !has_bodies {
        let mut t = root.table_or_empty(&mut p, "gear_pair");
        let g = gear_pair(&mut p, &mut t, layers_default);
        t.finish(&mut p, &|k| elsewhere("gear_pair", k));
        Some(g)
    } else {
        root.allow("gear_pair");
        None
    };

    let mut t = root.table_or_empty(&mut p, "output");
    let output = output(&mut p, &mut t, solver.end_time, gear_pair.is_some());
    t.finish(&mut p, &|k| elsewhere("output", k));

    let mut tainted_bodies = Vec::new();
    let mut bodies = Vec::new();
    for mut t in root.array_of_tables(&mut p, "body") {
        let (b, shape_ok) = body(&mut p, &mut t, dim, bodies.len());
        let shape_name = match t.value("shape") {
            Some(Value::String(s)) => s.as_str(),
            _ => "",
        };
        t.finish(&mut p, &|k| shape_key_hint(shape_name, k));
        tainted_bodies.push(!shape_ok);
        bodies.push(b);
    }

    let mut probes = Vec::new();
    for mut t in root.array_of_tables(&mut p, "probe") {
        let name = match t.string(&mut p, "name") {
            Ok(Some(n)) => n.to_string(),
            Ok(None) => {
                p.push(Problem::new(
                    t.key("name"),
                    "missing; every probe needs a name",
                ));
                String::new()
            }
            Err(Invalid) => String::new(),
        };
        let position = match t.point(&mut p, "position", dim) {
            Ok(Some(x)) => x,
            Ok(None) => {
                p.push(Problem::new(
                    t.key("position"),
                    "missing; the probe's position, m",
                ));
                [0.0; 3]
            }
            Err(Invalid) => [0.0; 3],
        };
        let follow = t.has("follow").then(|| {
            t.choice(
                &mut p,
                "follow",
                ProbeFollow::CHOICES,
                ProbeFollow::Material,
            )
        });
        t.finish(&mut p, &|_| None);
        probes.push(ProbeSpec {
            name,
            position,
            follow,
        });
    }

    root.finish(&mut p, &|k| {
        SECTION_KEYS
            .iter()
            .find(|(_, keys)| keys.contains(&k))
            .map(|(s, _)| format!("`{k}` belongs in [{s}] ({s}.{k})"))
    });

    Parsed {
        case: Case {
            title,
            domain,
            discretization,
            solver,
            output,
            materials,
            gear_pair,
            bodies,
            probes,
        },
        problems: p,
        tainted_bodies,
    }
}

/// `[domain]`; also the dimension for vector lengths, `None` when it is itself wrong.
fn domain(p: &mut Vec<Problem>, t: &mut TableReader) -> (Domain, Option<usize>) {
    let (dimension, dim) = match t.integer(p, "dimension") {
        Ok(None) => (Dimension::Two, Some(2)),
        Ok(Some(2)) => (Dimension::Two, Some(2)),
        Ok(Some(3)) => (Dimension::Three, Some(3)),
        Ok(Some(d)) => {
            p.push(Problem::with_value(
                t.key("dimension"),
                d.to_string(),
                "expected 2 (plane) or 3",
            ));
            (Dimension::Two, None)
        }
        Err(Invalid) => (Dimension::Two, None),
    };
    let plane = t.choice(p, "plane", Plane::CHOICES, Plane::Strain);
    if dimension == Dimension::Three && t.has("plane") {
        p.push(Problem::new(
            t.key("plane"),
            "applies only to 2D (domain.dimension = 2); remove it in 3D",
        ));
    }
    let plane = if dimension == Dimension::Three {
        Plane::Strain
    } else {
        plane
    };
    (Domain { dimension, plane }, dim)
}

fn discretization(p: &mut Vec<Problem>, t: &mut TableReader, d: &Discretization) -> Discretization {
    Discretization {
        spacing: t.number_or(p, "spacing", d.spacing),
        smoothing_ratio: t.number_or(p, "smoothing_ratio", d.smoothing_ratio),
        kernel: t.choice(p, "kernel", KernelChoice::CHOICES, d.kernel),
        contact_radius: t.number_or(p, "contact_radius", d.contact_radius),
        surface_spacing: t
            .number(p, "surface_spacing")
            .ok()
            .flatten()
            .or(d.surface_spacing),
        grading: t.number_or(p, "grading", d.grading),
    }
}

fn solver(
    p: &mut Vec<Problem>,
    t: &mut TableReader,
    d: &SolverSection,
    dimension: Dimension,
) -> SolverSection {
    let end_time = t.number_or(p, "end_time", d.end_time);
    let cfl = t.number_or(p, "cfl", d.cfl);
    let scheme = t.choice(p, "scheme", Scheme::CHOICES, d.scheme);
    let by_scheme = scheme.choices(dimension);
    let formulation = t.choice(
        p,
        "formulation",
        FormulationChoice::CHOICES,
        by_scheme.formulation,
    );
    let contact = t.choice(p, "contact", ContactChoice::CHOICES, by_scheme.contact);
    let friction = t.number_or(p, "friction", d.friction);
    let correction = t.choice(p, "correction", Correction::CHOICES, d.correction);
    let stress_rate = t.choice(p, "stress_rate", StressRate::CHOICES, d.stress_rate);

    let av = d.artificial_viscosity;
    let artificial_viscosity = match t.table(p, "artificial_viscosity") {
        Ok(Some(mut a)) => {
            let v = ViscosityParams {
                alpha: a.number_or(p, "alpha", av.alpha),
                beta: a.number_or(p, "beta", av.beta),
                epsilon: a.number_or(p, "epsilon", av.epsilon),
            };
            a.finish(p, &|_| None);
            v
        }
        _ => av,
    };

    let default_as = DEFAULT_ARTIFICIAL_STRESS;
    let artificial_stress = match t.value("artificial_stress") {
        None | Some(Value::Boolean(true)) => Some(default_as),
        Some(Value::Boolean(false)) => None,
        Some(Value::Table(_)) => {
            let mut a = t.table_or_empty(p, "artificial_stress");
            let s = ArtificialStressParams {
                epsilon: a.number_or(p, "epsilon", default_as.epsilon),
                exponent: a.number_or(p, "exponent", default_as.exponent),
            };
            a.finish(p, &|_| None);
            Some(s)
        }
        Some(v) => {
            t.wrong(
                p,
                "artificial_stress",
                v,
                "a table { epsilon, exponent }, true or false",
            );
            Some(default_as)
        }
    };

    let hourglass = t.number_or(p, "hourglass", d.hourglass);
    let pc = d.penalty;
    let penalty = match t.table(p, "penalty") {
        Ok(Some(mut a)) => {
            let v = PenaltyParams {
                stiffness_scale: a.number_or(p, "stiffness_scale", pc.stiffness_scale),
                damping: a.number_or(p, "damping", pc.damping),
                distance: a.number_or(p, "distance", pc.distance),
            };
            a.finish(p, &|_| None);
            v
        }
        _ => pc,
    };

    SolverSection {
        end_time,
        cfl,
        scheme,
        formulation,
        contact,
        friction,
        correction,
        stress_rate,
        artificial_viscosity,
        artificial_stress,
        hourglass,
        penalty,
    }
}

fn output(
    p: &mut Vec<Problem>,
    t: &mut TableReader,
    end_time: f64,
    has_gears: bool,
) -> OutputSettings {
    let d = Case::paper().output;
    let dir = t.string(p, "dir").ok().flatten().map(PathBuf::from);
    let snapshot_interval = t.number_or(p, "snapshot_interval", d.snapshot_interval);
    let history_interval = t.number_or(p, "history_interval", d.history_interval);
    let default_times = if has_gears {
        vec![d.profile_times[0].min(end_time)]
    } else {
        Vec::new()
    };
    let profile_times = match t.value("profile_times") {
        None => default_times,
        Some(Value::Array(items)) => {
            let mut out = Vec::new();
            for (i, item) in items.iter().enumerate() {
                match reader::number_value(item) {
                    Ok(x) => out.push(x),
                    Err(m) => p.push(Problem::with_value(
                        format!("{}[{i}]", t.key("profile_times")),
                        quote(item),
                        m,
                    )),
                }
            }
            out
        }
        Some(v) => {
            t.wrong(p, "profile_times", v, "an array of times in seconds");
            default_times
        }
    };
    OutputSettings {
        dir,
        snapshot_interval,
        history_interval,
        profile_times,
    }
}

fn materials(p: &mut Vec<Problem>, root: &mut TableReader) -> Vec<Material> {
    let required = |unit: &str| format!("required for every material but \"{STEEL}\" ({unit})");
    let steel = Material::steel();
    let mut out = vec![steel.clone()];
    let mut steel_defined = false;
    for (i, mut t) in root.array_of_tables(p, "material").into_iter().enumerate() {
        let name = match t.string(p, "name") {
            Ok(Some(n)) => {
                t.rename(format!("material[{n}]"));
                n.to_string()
            }
            Ok(None) => {
                p.push(Problem::new(
                    t.key("name"),
                    "missing; every material needs a name",
                ));
                format!("material{i}")
            }
            Err(Invalid) => format!("material{i}"),
        };
        let mut ok = true;
        let m = if name == STEEL {
            Material {
                name,
                density: t.number_or(p, "density", steel.density),
                youngs_modulus: t.number_or(p, "youngs_modulus", steel.youngs_modulus),
                poisson_ratio: t.number_or(p, "poisson_ratio", steel.poisson_ratio),
            }
        } else {
            Material {
                density: t.required_number(
                    p,
                    "density",
                    &required("kg/m^3"),
                    steel.density,
                    &mut ok,
                ),
                youngs_modulus: t.required_number(
                    p,
                    "youngs_modulus",
                    &required("Pa"),
                    steel.youngs_modulus,
                    &mut ok,
                ),
                poisson_ratio: t.required_number(
                    p,
                    "poisson_ratio",
                    &required("in (0, 0.5)"),
                    steel.poisson_ratio,
                    &mut ok,
                ),
                name,
            }
        };
        t.finish(p, &|_| None);
        if m.name == STEEL && !steel_defined {
            steel_defined = true;
            out[0] = m;
        } else {
            out.push(m);
        }
    }
    out
}

fn gear_pair(p: &mut Vec<Problem>, t: &mut TableReader, layers_default: u32) -> GearPairSpec {
    let d = GearPairSpec {
        surface_layers: layers_default,
        ..GearPairSpec::paper()
    };
    let contact = match t.value("contact") {
        None => d.contact,
        Some(Value::String(s)) if s == "pitch" => ContactPointChoice::Pitch,
        Some(v @ (Value::Integer(_) | Value::Float(_))) => match reader::number_value(v) {
            Ok(x) => ContactPointChoice::RollAngleDeg(x),
            Err(m) => {
                p.push(Problem::with_value(t.key("contact"), quote(v), m));
                d.contact
            }
        },
        Some(v) => {
            t.wrong(
                p,
                "contact",
                v,
                "\"pitch\" or the pinion's roll angle in degrees (a number)",
            );
            d.contact
        }
    };
    let teeth = match t.value("teeth") {
        None => d.teeth,
        Some(Value::String(s)) if s == "all" => TeethModelled::All,
        Some(Value::Integer(n)) => match u32::try_from(*n) {
            Ok(n) => TeethModelled::Count(n),
            Err(_) => {
                p.push(Problem::with_value(
                    t.key("teeth"),
                    n.to_string(),
                    "expected a count >= 1 or \"all\"",
                ));
                d.teeth
            }
        },
        Some(v) => {
            t.wrong(p, "teeth", v, "a tooth count (an integer) or \"all\"");
            d.teeth
        }
    };
    let module = t.number_or(p, "module", d.module);
    let pressure_angle_deg = t.number_or(p, "pressure_angle_deg", d.pressure_angle_deg);
    let face_width = t.number_or(p, "face_width", d.face_width);
    let addendum = t.number_or(p, "addendum", d.addendum);
    let dedendum = t.number_or(p, "dedendum", d.dedendum);
    let root_radius = t.number_or(p, "root_radius", d.root_radius);
    let backlash = t.number_or(p, "backlash", d.backlash);
    let initial_gap = t.number_or(p, "initial_gap", d.initial_gap);
    let rim = t.number_or(p, "rim", d.rim);
    let hold_depth = t.number_or(p, "hold_depth", d.hold_depth);
    let bore = t.number_or(p, "bore", d.bore);
    let layers = t.number_or(p, "surface_layers", d.surface_layers as f64);
    let surface_layers =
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
            d.surface_layers
        };
    let material = t.string_or(p, "material", &d.material);

    let mut dt = t.table_or_empty(p, "driver");
    let driver = DriverSpec {
        teeth: tooth_count(p, &mut dt, d.driver.teeth),
        profile_shift: dt.number_or(p, "profile_shift", d.driver.profile_shift),
        speed_rpm: dt.number_or(p, "speed_rpm", d.driver.speed_rpm),
        axis: (dt.has("torque") || dt.has("inertia")).then(|| axis(p, &mut dt)),
    };
    dt.finish(p, &|k| {
        (k == "fixed").then(|| "`fixed` is a key of the driven gear".to_string())
    });

    let mut dn = t.table_or_empty(p, "driven");
    let driven = DrivenSpec {
        teeth: tooth_count(p, &mut dn, d.driven.teeth),
        profile_shift: dn.number_or(p, "profile_shift", d.driven.profile_shift),
        fixed: dn.choice(p, "fixed", DrivenFixed::CHOICES, d.driven.fixed),
        axis: axis(p, &mut dn),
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

    GearPairSpec {
        module,
        pressure_angle_deg,
        face_width,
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

/// `torque` and `inertia` of a gear on its axis (`inertia`: `"gear"` or a number).
fn axis(p: &mut Vec<Problem>, t: &mut TableReader) -> AxisSpec {
    let torque = t.number_or(p, "torque", AxisSpec::DEFAULT.torque);
    let inertia = match t.value("inertia") {
        None => Inertia::Gear,
        Some(toml::Value::String(s)) if s == "gear" => Inertia::Gear,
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

/// A stand-in shape for a body whose shape cannot be read, so the other keys are still checked.
const STAND_IN: Shape = Shape::Rectangle {
    min: [0.0; 3],
    max: [1.0; 3],
};

/// A body, and whether its shape could be read (otherwise it is [`STAND_IN`]).
fn body(
    p: &mut Vec<Problem>,
    t: &mut TableReader,
    dim: Option<usize>,
    index: usize,
) -> (BodySpec, bool) {
    let name = match t.string(p, "name") {
        Ok(Some(n)) => n.to_string(),
        Ok(None) => {
            p.push(Problem::new(
                t.key("name"),
                "missing; every body needs a name",
            ));
            format!("body{index}")
        }
        Err(Invalid) => format!("body{index}"),
    };
    let three_d = dim == Some(3);
    let (valid, other): (&[&str], &[&str]) = if three_d {
        (&SHAPES_3D, &SHAPES_2D)
    } else {
        (&SHAPES_2D, &SHAPES_3D)
    };
    let d = dim.unwrap_or(2);
    let shape_name = match t.string(p, "shape") {
        Ok(Some(s)) if valid.contains(&s) || (dim.is_none() && other.contains(&s)) => Some(s),
        Ok(Some(s)) => {
            let hint = if other.contains(&s) {
                format!("a {}D shape; in {d}D use ", if three_d { 2 } else { 3 })
            } else {
                suggest(s, valid)
                    .map(|n| format!("did you mean \"{n}\"? "))
                    .unwrap_or_default()
                    + "expected "
            };
            let list = valid
                .iter()
                .map(|n| format!("\"{n}\""))
                .collect::<Vec<_>>()
                .join(", ");
            p.push(Problem::with_value(
                t.key("shape"),
                quote(&Value::String(s.to_string())),
                format!("{hint}{list}"),
            ));
            None
        }
        Ok(None) => {
            let list = valid
                .iter()
                .map(|n| format!("\"{n}\""))
                .collect::<Vec<_>>()
                .join(", ");
            p.push(Problem::new(
                t.key("shape"),
                format!("missing; one of {list}"),
            ));
            None
        }
        Err(Invalid) => None,
    };
    let shape = match shape_name {
        Some(s) => shape(p, t, s, dim),
        None => {
            for (_, keys) in SHAPE_KEYS {
                for k in *keys {
                    t.allow(k);
                }
            }
            None
        }
    };
    let shape_ok = shape.is_some();
    let shape = shape.unwrap_or(STAND_IN);
    let material = t.string_or(p, "material", STEEL);
    let velocity = t
        .point(p, "velocity", dim)
        .ok()
        .flatten()
        .unwrap_or([0.0; 3]);
    let angular_velocity = if three_d {
        t.point(p, "angular_velocity", dim)
            .ok()
            .flatten()
            .unwrap_or([0.0; 3])
    } else {
        match t.value("angular_velocity") {
            None => [0.0; 3],
            Some(v) => match reader::number_value(v) {
                Ok(w) => [0.0, 0.0, w],
                Err(_) => {
                    t.wrong(p, "angular_velocity", v, "a number (rad/s, about z) in 2D");
                    [0.0; 3]
                }
            },
        }
    };
    let rotation_center = match shape {
        Shape::Rectangle { .. } | Shape::Box { .. } if shape_ok => t
            .point(p, "center", dim)
            .ok()
            .flatten()
            .unwrap_or_else(|| shape.centroid()),
        _ => shape.centroid(),
    };
    let fixed = match t.table(p, "fixed") {
        Ok(Some(mut f)) => {
            let min = f.point(p, "min", dim);
            let max = f.point(p, "max", dim);
            for (k, v) in [("min", &min), ("max", &max)] {
                if let Ok(None) = v {
                    p.push(Problem::new(
                        f.key(k),
                        format!("missing; the held box's {k} corner, m"),
                    ));
                }
            }
            f.finish(p, &|_| None);
            match (min, max) {
                (Ok(Some(min)), Ok(Some(max))) => Some(FixedBox { min, max }),
                _ => None,
            }
        }
        _ => None,
    };
    let cantilever_mode = match t.table(p, "cantilever_mode") {
        Ok(Some(mut f)) => {
            let mut ok = true;
            let root_x = f.required_number(p, "root_x", "x of the clamped end, m", 0.0, &mut ok);
            let length = f.required_number(p, "length", "the free length, m", 1.0, &mut ok);
            let tip_velocity =
                f.required_number(p, "tip_velocity", "v_y at the free end, m/s", 0.0, &mut ok);
            f.finish(p, &|_| None);
            ok.then_some(CantileverMode {
                root_x,
                length,
                tip_velocity,
            })
        }
        _ => None,
    };
    if !shape_ok {
        t.allow("center");
    }
    (
        BodySpec {
            name,
            shape,
            material,
            velocity,
            angular_velocity,
            rotation_center,
            fixed,
            cantilever_mode,
        },
        shape_ok,
    )
}

/// A required point of a shape; `None` (recorded) when absent or wrong.
fn shape_point(
    p: &mut Vec<Problem>,
    t: &mut TableReader,
    key: &'static str,
    dim: Option<usize>,
    what: &str,
) -> Option<Point> {
    match t.point(p, key, dim) {
        Ok(Some(x)) => Some(x),
        Ok(None) => {
            p.push(Problem::new(t.key(key), format!("missing; {what}, m")));
            None
        }
        Err(Invalid) => None,
    }
}

fn shape(
    p: &mut Vec<Problem>,
    t: &mut TableReader,
    name: &str,
    dim: Option<usize>,
) -> Option<Shape> {
    let mut ok = true;
    let shape = match name {
        "rectangle" | "box" => {
            let min = shape_point(
                p,
                t,
                "min",
                dim,
                &format!("a {name} needs its lower corner `min`"),
            );
            let max = shape_point(
                p,
                t,
                "max",
                dim,
                &format!("a {name} needs its upper corner `max`"),
            );
            let (min, max) = (min?, max?);
            if name == "box" {
                Shape::Box { min, max }
            } else {
                Shape::Rectangle { min, max }
            }
        }
        "disc" | "sphere" | "annulus" | "cylinder" => {
            let center = shape_point(p, t, "center", dim, &format!("a {name} needs its `center`"));
            let radius = t.required_number(
                p,
                "radius",
                &format!("a {name} needs its `radius`, m"),
                1.0,
                &mut ok,
            );
            let shape = match name {
                "disc" => Shape::Disc {
                    center: center.unwrap_or_default(),
                    radius,
                },
                "sphere" => Shape::Sphere {
                    center: center.unwrap_or_default(),
                    radius,
                },
                "annulus" => {
                    let what = "an annulus needs its `inner_radius`, m";
                    let inner_radius =
                        t.required_number(p, "inner_radius", what, 0.5 * radius, &mut ok);
                    Shape::Annulus {
                        center: center.unwrap_or_default(),
                        radius,
                        inner_radius,
                    }
                }
                _ => {
                    let inner_radius = t.number(p, "inner_radius").unwrap_or_else(|Invalid| {
                        ok = false;
                        None
                    });
                    let axis = t.point(p, "axis", dim).unwrap_or_else(|Invalid| {
                        ok = false;
                        None
                    });
                    let length = t.required_number(
                        p,
                        "length",
                        "a cylinder needs its `length` along the axis, m",
                        1.0,
                        &mut ok,
                    );
                    Shape::Cylinder {
                        center: center.unwrap_or_default(),
                        radius,
                        inner_radius,
                        axis: axis.unwrap_or([0.0, 0.0, 1.0]),
                        length,
                    }
                }
            };
            center?;
            shape
        }
        _ => return None,
    };
    ok.then_some(shape)
}
