//! Typing a parsed TOML document into a [`Case`]: the schema of the case file. Each section's reader asks for its
//! keys; unknown keys, wrong types, vector lengths and shape names are reported here, ranges in `validate`.

mod body;
mod gear_pair;

use super::choices::CaseChoice;
use super::keys::{elsewhere, shape_key_hint, SECTION_KEYS};
use super::reader::{quote, Invalid, TableReader};
use super::*;
use body::body;
use gear_pair::gear_pair;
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

    let has_bodies = matches!(doc.get("body"), Some(Value::Array(a)) if !a.is_empty());
    let mut t = root.table_or_empty(&mut p, "solver");
    let solver = solver(&mut p, &mut t, &paper.solver, domain.dimension, has_bodies);
    let layers_default = solver
        .scheme
        .choices(domain.dimension, has_bodies)
        .surface_layers;
    t.finish(&mut p, &|k| elsewhere("solver", k));

    let materials = materials(&mut p, &mut root);

    let gear_pair = if root.has("gear_pair") || !has_bodies {
        let mut t = root.table_or_empty(&mut p, "gear_pair");
        let g = gear_pair(&mut p, &mut t, layers_default, domain.dimension);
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
    shapes: bool,
) -> SolverSection {
    let end_time = t.number_or(p, "end_time", d.end_time);
    let cfl = t.number_or(p, "cfl", d.cfl);
    let scheme = t.choice(p, "scheme", Scheme::CHOICES, d.scheme);
    let by_scheme = scheme.choices(dimension, shapes);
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
