//! The resolved case: every key written out, with its unit as a comment, so that a run can be repeated.

use super::choices::CaseChoice;
use super::*;
use std::fmt::Write;

/// Numbers in [1e-3, 1e6) are written in positional notation, others in scientific notation.
const POSITIONAL_MIN: f64 = 1e-3;
const POSITIONAL_MAX: f64 = 1e6;

/// A float as a TOML float that parses back to the same value (Rust's shortest round-trip digits), readable:
/// `7870.0`, `0.3`, `2e-4`, `2.06e11`.
pub(super) fn number(x: f64) -> String {
    if x.is_nan() {
        return "nan".to_string();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    let a = x.abs();
    if a == 0.0 || (POSITIONAL_MIN..POSITIONAL_MAX).contains(&a) {
        let s = format!("{x}");
        if s.contains('.') {
            s
        } else {
            format!("{s}.0")
        }
    } else {
        format!("{x:e}")
    }
}

fn string(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

fn point(p: Point, dim: usize) -> String {
    format!(
        "[{}]",
        p[..dim]
            .iter()
            .map(|x| number(*x))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

struct Out {
    text: String,
}

impl Out {
    fn section(&mut self, header: &str) {
        let _ = write!(self.text, "\n{header}\n");
    }

    fn key(&mut self, key: &str, value: String, comment: &str) {
        if comment.is_empty() {
            let _ = writeln!(self.text, "{key} = {value}");
        } else {
            let _ = writeln!(self.text, "{key} = {value}  # {comment}");
        }
    }
}

/// The whole case, section by section, after `header_comment` as `#` lines.
pub(super) fn write(case: &Case, header_comment: &str) -> String {
    let mut o = Out {
        text: String::new(),
    };
    for line in header_comment.lines() {
        let line = line.trim_end();
        o.text.push_str(if line.is_empty() { "#" } else { "# " });
        o.text.push_str(line);
        o.text.push('\n');
    }
    o.key("title", string(&case.title), "");
    let dim = case.dimension();
    domain(&mut o, case, dim);
    discretization(&mut o, &case.discretization);
    solver(&mut o, &case.solver);
    output(&mut o, &case.output);
    materials(&mut o, &case.materials);
    if let Some(g) = &case.gear_pair {
        gear_pair(&mut o, g, case.domain.dimension);
    }
    for b in &case.bodies {
        body(&mut o, b, dim);
    }
    probes(&mut o, &case.probes, dim);
    o.text
}

fn domain(o: &mut Out, case: &Case, dim: usize) {
    o.section("[domain]");
    o.key("dimension", dim.to_string(), "2 (plane) or 3");
    if case.domain.dimension == Dimension::Two {
        let plane = match case.domain.plane {
            Plane::Strain => "strain",
            Plane::Stress => "stress",
        };
        o.key("plane", string(plane), "\"strain\" | \"stress\"");
    }
}

fn discretization(o: &mut Out, d: &Discretization) {
    o.section("[discretization]");
    o.key("spacing", number(d.spacing), "m, particle spacing dx");
    o.key(
        "smoothing_ratio",
        number(d.smoothing_ratio),
        "h = smoothing_ratio * dx",
    );
    o.key("kernel", string(d.kernel.name()), &KernelChoice::allowed());
    o.key(
        "contact_radius",
        number(d.contact_radius),
        "kernel support between bodies, in dx",
    );
    match d.surface_spacing {
        Some(v) => o.key(
            "surface_spacing",
            number(v),
            "m, spacing at the gear surfaces, graded up to spacing",
        ),
        None => o.key(
            "# surface_spacing",
            number(d.spacing),
            "m, not set: the spacing (uniform)",
        ),
    }
    o.key(
        "grading",
        number(d.grading),
        "largest ratio of neighbouring graded layer spacings",
    );
}

fn solver(o: &mut Out, s: &SolverSection) {
    o.section("[solver]");
    o.key("end_time", number(s.end_time), "s");
    o.key("cfl", number(s.cfl), "");
    o.key(
        "scheme",
        string(s.scheme.name()),
        &format!("{}; the keys below override it", Scheme::allowed()),
    );
    o.key(
        "formulation",
        string(s.formulation.name()),
        &FormulationChoice::allowed(),
    );
    o.key(
        "contact",
        string(s.contact.name()),
        &ContactChoice::allowed(),
    );
    o.key(
        "friction",
        number(s.friction),
        "Coulomb coefficient of the surface contact",
    );
    o.key(
        "correction",
        string(s.correction.name()),
        &Correction::allowed(),
    );
    o.key(
        "stress_rate",
        string(s.stress_rate.name()),
        &StressRate::allowed(),
    );
    let av = &s.artificial_viscosity;
    o.key(
        "artificial_viscosity",
        format!(
            "{{ alpha = {}, beta = {}, epsilon = {} }}",
            number(av.alpha),
            number(av.beta),
            number(av.epsilon)
        ),
        "",
    );
    let stress = match &s.artificial_stress {
        Some(a) => format!(
            "{{ epsilon = {}, exponent = {} }}",
            number(a.epsilon),
            number(a.exponent)
        ),
        None => "false".to_string(),
    };
    o.key("artificial_stress", stress, "or false");
    o.key(
        "hourglass",
        number(s.hourglass),
        "total-Lagrangian hourglass control, 0: off",
    );
    let pc = &s.penalty;
    o.key(
        "penalty",
        format!(
            "{{ stiffness_scale = {}, damping = {}, distance = {} }}",
            number(pc.stiffness_scale),
            number(pc.damping),
            number(pc.distance)
        ),
        "penalty contact; distance in dx",
    );
}

fn output(o: &mut Out, out: &OutputSettings) {
    o.section("[output]");
    if let Some(dir) = &out.dir {
        o.key("dir", string(&dir.to_string_lossy()), "");
    }
    o.key("snapshot_interval", number(out.snapshot_interval), "s");
    o.key("history_interval", number(out.history_interval), "s");
    let times = out
        .profile_times
        .iter()
        .map(|t| number(*t))
        .collect::<Vec<_>>()
        .join(", ");
    o.key("profile_times", format!("[{times}]"), "s");
}

fn materials(o: &mut Out, materials: &[Material]) {
    for m in materials {
        o.section("[[material]]");
        o.key("name", string(&m.name), "");
        o.key("density", number(m.density), "kg/m^3");
        o.key("youngs_modulus", number(m.youngs_modulus), "Pa");
        o.key("poisson_ratio", number(m.poisson_ratio), "");
    }
}

fn probes(o: &mut Out, probes: &[ProbeSpec], dim: usize) {
    for p in probes {
        o.section("[[probe]]");
        o.key("name", string(&p.name), "");
        o.key("position", point(p.position, dim), "m");
        match p.follow {
            Some(f) => o.key("follow", string(f.name()), &ProbeFollow::allowed()),
            // Only a case that was never set up for a run leaves the choice open; runs write it.
            None => o.text.push_str(
                "# follow: chosen at set-up (\"material\" in a body that moves, else \"space\")\n",
            ),
        }
    }
}

fn gear_pair(o: &mut Out, g: &GearPairSpec, dimension: Dimension) {
    let three_d = dimension == Dimension::Three;
    o.section("[gear_pair]");
    o.key("module", number(g.module), "m");
    o.key(
        "pressure_angle_deg",
        number(g.pressure_angle_deg),
        "degrees",
    );
    o.key("face_width", number(g.face_width), "m");
    if three_d {
        o.key(
            "faces",
            string(g.faces.name()),
            "\"free\" or \"plane_strain\" (every particle held along z)",
        );
        o.key(
            "misalignment",
            number(g.misalignment),
            "m, F_beta: the gap's growth along the line of action across the face",
        );
    }
    o.key("addendum", number(g.addendum), "h_aP*, in modules");
    o.key("dedendum", number(g.dedendum), "h_fP*, in modules");
    o.key("root_radius", number(g.root_radius), "rho_fP*, in modules");
    o.key(
        "backlash",
        number(g.backlash),
        "m, at the working pitch circle",
    );
    let contact = match g.contact {
        ContactPointChoice::Pitch => string("pitch"),
        ContactPointChoice::RollAngleDeg(a) => number(a),
    };
    o.key(
        "contact",
        contact,
        "\"pitch\" or the pinion's roll angle in degrees",
    );
    o.key(
        "initial_gap",
        number(g.initial_gap),
        "m, along the line of action",
    );
    let teeth = match g.teeth {
        TeethModelled::Count(n) => n.to_string(),
        TeethModelled::All => string("all"),
    };
    o.key("teeth", teeth, "teeth modelled per gear, or \"all\"");
    o.key(
        "rim",
        number(g.rim),
        "rim depth below the root circle, in modules",
    );
    o.key(
        "hold_depth",
        number(g.hold_depth),
        "held layer at the driven rim, in dx",
    );
    o.key(
        "surface_layers",
        number(g.surface_layers as f64),
        "particle layers following the tooth outline (0: square lattice)",
    );
    o.key(
        "bore",
        number(g.bore),
        "bore radius / reference radius of a gear on its axis",
    );
    o.key("material", string(&g.material), "");
    let dr = &g.driver;
    o.key(
        "driver",
        format!(
            "{{ teeth = {}, profile_shift = {}, speed_rpm = {}{}{} }}",
            dr.teeth,
            number(dr.profile_shift),
            number(dr.speed_rpm),
            axis_keys(g.driver_axis()),
            crowning_key(three_d, dr.crowning)
        ),
        "",
    );
    let dn = &g.driven;
    o.key(
        "driven",
        format!(
            "{{ teeth = {}, profile_shift = {}, fixed = {}{}{} }}",
            dn.teeth,
            number(dn.profile_shift),
            string(dn.fixed.name()),
            axis_keys(g.driven_axis()),
            crowning_key(three_d, dn.crowning)
        ),
        "",
    );
}

/// `, crowning = C` of a gear in 3D; nothing in 2D.
fn crowning_key(three_d: bool, crowning: f64) -> String {
    match three_d {
        true => format!(", crowning = {}", number(crowning)),
        false => String::new(),
    }
}

/// `, torque = T, inertia = I` of a gear on its axis; nothing otherwise.
fn axis_keys(axis: Option<AxisSpec>) -> String {
    match axis {
        None => String::new(),
        Some(a) => {
            let inertia = match a.inertia {
                Inertia::Gear => string("gear"),
                Inertia::Value(j) => number(j),
            };
            format!(", torque = {}, inertia = {inertia}", number(a.torque))
        }
    }
}

fn body(o: &mut Out, b: &BodySpec, dim: usize) {
    o.section("[[body]]");
    o.key("name", string(&b.name), "");
    o.key("shape", string(b.shape.name()), "");
    match b.shape {
        Shape::Rectangle { min, max } | Shape::Box { min, max } => {
            o.key("min", point(min, dim), "m");
            o.key("max", point(max, dim), "m");
            o.key(
                "center",
                point(b.rotation_center, dim),
                "m, centre of the initial rotation",
            );
        }
        Shape::Disc { center, radius } | Shape::Sphere { center, radius } => {
            o.key("center", point(center, dim), "m");
            o.key("radius", number(radius), "m");
        }
        Shape::Annulus {
            center,
            radius,
            inner_radius,
        } => {
            o.key("center", point(center, dim), "m");
            o.key("radius", number(radius), "m");
            o.key("inner_radius", number(inner_radius), "m");
        }
        Shape::Cylinder {
            center,
            radius,
            inner_radius,
            axis,
            length,
        } => {
            o.key("center", point(center, dim), "m");
            o.key("radius", number(radius), "m");
            if let Some(ri) = inner_radius {
                o.key("inner_radius", number(ri), "m");
            }
            o.key("axis", point(axis, dim), "");
            o.key("length", number(length), "m");
        }
    }
    o.key("material", string(&b.material), "");
    o.key("velocity", point(b.velocity, dim), "m/s");
    if dim == 2 {
        o.key(
            "angular_velocity",
            number(b.angular_velocity[2]),
            "rad/s, about z",
        );
    } else {
        o.key("angular_velocity", point(b.angular_velocity, dim), "rad/s");
    }
    if let Some(f) = &b.fixed {
        o.key(
            "fixed",
            format!(
                "{{ min = {}, max = {} }}",
                point(f.min, dim),
                point(f.max, dim)
            ),
            "m, held particles",
        );
    }
    if let Some(m) = &b.cantilever_mode {
        o.key(
            "cantilever_mode",
            format!(
                "{{ root_x = {}, length = {}, tip_velocity = {} }}",
                number(m.root_x),
                number(m.length),
                number(m.tip_velocity)
            ),
            "m, m, m/s: first bending mode as initial v_y",
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_and_read_well() {
        for (x, s) in [
            (7870.0, "7870.0"),
            (0.3, "0.3"),
            (2e-4, "2e-4"),
            (206e9, "2.06e11"),
            (0.0, "0.0"),
            (-1.5, "-1.5"),
        ] {
            assert_eq!(number(x), s);
        }
        for x in [0.1 + 0.2, 1.0 / 3.0, 5e-8, 123456.789, -2.5e-300, f64::MAX] {
            let back: f64 = toml::from_str::<toml::Table>(&format!("x = {}", number(x))).unwrap()
                ["x"]
                .as_float()
                .unwrap();
            assert_eq!(back, x);
        }
    }
}
