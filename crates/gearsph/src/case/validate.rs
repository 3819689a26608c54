//! Validation of a typed case: ranges, references between sections, unique names, overlapping bodies and
//! resolution. Also the warnings about legal but suspicious settings.

use super::geometry::{norm, overlap, Overlap};
use super::resolved::number as fmt;
use super::*;

/// Fewest particles across the thinnest part of a simple body: below this the body has no interior particle
/// with a full kernel support, and its bending and wave response are not resolved.
pub const MIN_PARTICLES_ACROSS: f64 = 4.0;

/// Module / spacing below which a gear tooth is coarsely resolved (the paper: 4 mm / 0.2 mm = 20).
const MIN_SPACINGS_PER_MODULE: f64 = 8.0;

/// Number of times a P-wave may cross the pinion's pitch diameter before the run is suspicious: the paper's
/// figures show one propagation through the pinion (docs/case-files.md, `[gear_pair]` module, and the
/// `paper-printed-module` case).
const MAX_WAVE_CROSSINGS: f64 = 10.0;

/// Number of VTK snapshots above which a warning about disk use is given.
const MANY_SNAPSHOTS: f64 = 1000.0;

/// Number of particles of the simple bodies above which a warning about run time is given.
const MANY_PARTICLES: f64 = 5e6;

/// Characters not allowed in body, probe and material names: they would break the CSV outputs.
const FORBIDDEN_NAME_CHARS: [char; 4] = [',', '"', '\n', '\r'];

/// Relative slack of the resolution test, so that exactly `MIN_PARTICLES_ACROSS` passes despite rounding.
const RESOLUTION_SLACK: f64 = 1e-9;

struct Checker {
    problems: Vec<Problem>,
}

impl Checker {
    /// Records `key = value: must be <allowed>` unless `ok`.
    fn require(&mut self, ok: bool, key: impl Into<String>, value: f64, allowed: &str) {
        if !ok {
            self.problems.push(Problem::with_value(
                key,
                fmt(value),
                format!("must be {allowed}"),
            ));
        }
    }

    fn positive(&mut self, key: impl Into<String>, value: f64, unit: &str) {
        self.require(value > 0.0, key, value, &format!("> 0 ({unit})"));
    }

    fn non_negative(&mut self, key: impl Into<String>, value: f64, unit: &str) {
        self.require(value >= 0.0, key, value, &format!(">= 0 ({unit})"));
    }

    fn name(&mut self, key: String, name: &str) {
        if name.trim().is_empty() {
            self.problems
                .push(Problem::with_value(key, quoted(name), "must not be empty"));
        } else if name.contains(FORBIDDEN_NAME_CHARS) || name.trim() != name {
            let msg = "must not contain commas, double quotes, line breaks or surrounding spaces (it names CSV columns)";
            self.problems
                .push(Problem::with_value(key, quoted(name), msg));
        }
    }

    fn point_order(&mut self, key: &str, min: Point, max: Point, dim: usize) {
        if (0..dim).any(|i| min[i] >= max[i]) {
            self.problems.push(Problem::with_value(
                format!("{key}.max"),
                fmt_point(max, dim),
                format!(
                    "must be greater than {key}.min = {} in every component",
                    fmt_point(min, dim)
                ),
            ));
        }
    }
}

fn quoted(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

fn fmt_point(p: Point, dim: usize) -> String {
    format!(
        "[{}]",
        p[..dim]
            .iter()
            .map(|x| fmt(*x))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// `discretization.surface_spacing` and `grading`: graded layers are built along the gear surfaces and need the
/// total-Lagrangian formulation (one smoothing length per particle) and the surface contact (a penalty per
/// vertex spacing).
fn graded_surfaces(c: &mut Checker, case: &Case) {
    let d = &case.discretization;
    if let Some(v) = d.surface_spacing {
        c.require(
            v > 0.0 && v <= d.spacing,
            "discretization.surface_spacing",
            v,
            &format!("in (0, discretization.spacing = {}] (m)", fmt(d.spacing)),
        );
    }
    c.require(
        d.grading > 1.0 && d.grading <= 2.0,
        "discretization.grading",
        d.grading,
        "in (1, 2]: the largest ratio between neighbouring layer spacings",
    );
    if !d.is_graded() || d.surface_spacing() <= 0.0 {
        return;
    }
    let value = fmt(d.surface_spacing());
    let mut refuse = |why: &str| {
        c.problems.push(Problem::with_value(
            "discretization.surface_spacing",
            value.clone(),
            why,
        ))
    };
    if let Some(why) = super::scheme::graded_refusal(case) {
        refuse(&why);
    }
}

/// All problems of `case`; bodies flagged in `tainted` (whose shape could not be read and is a stand-in) are
/// left out of the shape, overlap and resolution checks, as are bodies whose shape is out of range.
pub(super) fn validate(case: &Case, tainted: &[bool]) -> Vec<Problem> {
    let mut c = Checker {
        problems: Vec::new(),
    };
    discretization_ranges(&mut c, case);
    solver_ranges(&mut c, case);
    c.problems.extend(super::scheme::combination_problems(case));
    graded_surfaces(&mut c, case);
    output_ranges(&mut c, case);
    materials(&mut c, case);
    if let Some(g) = &case.gear_pair {
        gear_pair(&mut c, g);
        check_material(&mut c, case, "gear_pair.material".to_string(), &g.material);
    }
    bodies(&mut c, case, tainted);
    probes(&mut c, case);
    c.problems
}

/// The ranges of `[discretization]`.
fn discretization_ranges(c: &mut Checker, case: &Case) {
    let d = &case.discretization;
    c.positive("discretization.spacing", d.spacing, "m");
    c.require(
        (1.0..=3.0).contains(&d.smoothing_ratio),
        "discretization.smoothing_ratio",
        d.smoothing_ratio,
        "in [1, 3]",
    );
    let max_contact = 2.0 * d.smoothing_ratio;
    c.require(
        d.contact_radius > 0.0 && d.contact_radius <= max_contact,
        "discretization.contact_radius",
        d.contact_radius,
        &format!(
            "in (0, 2 * smoothing_ratio] = (0, {}] (in dx)",
            fmt(max_contact)
        ),
    );
}

/// The ranges of `[solver]`.
fn solver_ranges(c: &mut Checker, case: &Case) {
    let s = &case.solver;
    c.positive("solver.end_time", s.end_time, "s");
    c.require(
        s.cfl > 0.0 && s.cfl <= 1.0,
        "solver.cfl",
        s.cfl,
        "in (0, 1]",
    );
    let av = &s.artificial_viscosity;
    c.non_negative(
        "solver.artificial_viscosity.alpha",
        av.alpha,
        "dimensionless",
    );
    c.non_negative("solver.artificial_viscosity.beta", av.beta, "dimensionless");
    c.positive(
        "solver.artificial_viscosity.epsilon",
        av.epsilon,
        "dimensionless",
    );
    if let Some(a) = &s.artificial_stress {
        c.positive(
            "solver.artificial_stress.epsilon",
            a.epsilon,
            "dimensionless; `artificial_stress = false` disables it",
        );
        c.positive(
            "solver.artificial_stress.exponent",
            a.exponent,
            "dimensionless",
        );
    }
    c.non_negative(
        "solver.hourglass",
        s.hourglass,
        "dimensionless; 0 turns it off",
    );
    let pc = &s.penalty;
    c.positive(
        "solver.penalty.stiffness_scale",
        pc.stiffness_scale,
        "in units of (lambda + 2 mu) dx^(D-2)",
    );
    c.non_negative(
        "solver.penalty.damping",
        pc.damping,
        "fraction of critical damping",
    );
    c.positive("solver.penalty.distance", pc.distance, "in dx");
    c.non_negative(
        "solver.friction",
        s.friction,
        "Coulomb coefficient of the surface contact (solver.contact = \"surface\")",
    );
}

/// The ranges of `[output]`.
fn output_ranges(c: &mut Checker, case: &Case) {
    let s = &case.solver;
    let o = &case.output;
    c.positive("output.snapshot_interval", o.snapshot_interval, "s");
    c.positive("output.history_interval", o.history_interval, "s");
    for (i, t) in o
        .profile_times
        .iter()
        .enumerate()
        .filter(|_| s.end_time > 0.0)
    {
        let allowed = format!("within [0, solver.end_time] = [0, {}] s", fmt(s.end_time));
        c.require(
            *t >= 0.0 && *t <= s.end_time,
            format!("output.profile_times[{i}]"),
            *t,
            &allowed,
        );
    }
    if o.dir.as_ref().is_some_and(|d| d.as_os_str().is_empty()) {
        c.problems.push(Problem::with_value(
            "output.dir",
            "\"\"",
            "must not be empty; leave it out for out/<case stem>",
        ));
    }
}

/// The `[[material]]` tables.
fn materials(c: &mut Checker, case: &Case) {
    for (i, m) in case.materials.iter().enumerate() {
        let key = format!("material[{}]", m.name);
        c.name(format!("{key}.name"), &m.name);
        if case.materials[..i].iter().any(|o| o.name == m.name) {
            c.problems.push(Problem::with_value(
                format!("{key}.name"),
                quoted(&m.name),
                "defined twice; names must be unique",
            ));
        }
        c.positive(format!("{key}.density"), m.density, "kg/m^3");
        c.positive(format!("{key}.youngs_modulus"), m.youngs_modulus, "Pa");
        c.require(
            m.poisson_ratio > 0.0 && m.poisson_ratio < 0.5,
            format!("{key}.poisson_ratio"),
            m.poisson_ratio,
            "in (0, 0.5)",
        );
    }
}

/// That `name`, named at `key`, is a material of the case.
fn check_material(c: &mut Checker, case: &Case, key: String, name: &str) {
    if case.material(name).is_none() {
        let defined = case
            .materials
            .iter()
            .map(|m| quoted(&m.name))
            .collect::<Vec<_>>()
            .join(", ");
        let msg = format!("no such material; defined: {defined} (add a [[material]] table)");
        c.problems.push(Problem::with_value(key, quoted(name), msg));
    }
}

/// The `[[body]]` tables: names, materials, holds, shapes, resolution and overlaps.
fn bodies(c: &mut Checker, case: &Case, tainted: &[bool]) {
    let dim = case.dimension();
    let mut unusable: Vec<bool> = (0..case.bodies.len())
        .map(|i| tainted.get(i).copied().unwrap_or(false))
        .collect();
    for (i, b) in case.bodies.iter().enumerate() {
        let key = format!("body[{i}]");
        c.name(format!("{key}.name"), &b.name);
        if let Some(j) = case.bodies[..i].iter().position(|o| o.name == b.name) {
            let msg = format!("already the name of body[{j}]; body names must be unique");
            c.problems.push(Problem::with_value(
                format!("{key}.name"),
                quoted(&b.name),
                msg,
            ));
        }
        if case.gear_pair.is_some() && GEAR_BODY_NAMES.contains(&b.name.as_str()) {
            let msg = "reserved for the gears of [gear_pair] (\"driver\", \"driven\"); choose another name";
            c.problems.push(Problem::with_value(
                format!("{key}.name"),
                quoted(&b.name),
                msg,
            ));
        }
        check_material(c, case, format!("{key}.material"), &b.material);
        if let Some(f) = &b.fixed {
            c.point_order(&format!("{key}.fixed"), f.min, f.max, dim);
        }
        if let Some(m) = &b.cantilever_mode {
            c.positive(format!("{key}.cantilever_mode.length"), m.length, "m");
        }
        if unusable[i] {
            continue;
        }
        let before = c.problems.len();
        shape(c, &key, &b.shape, dim);
        unusable[i] = c.problems.len() > before;
    }
    resolution(c, case, &unusable);
    overlaps(c, case, &unusable);
}

/// The `[[probe]]` tables' names.
fn probes(c: &mut Checker, case: &Case) {
    for (i, pr) in case.probes.iter().enumerate() {
        c.name(format!("probe[{i}].name"), &pr.name);
        if let Some(j) = case.probes[..i].iter().position(|o| o.name == pr.name) {
            let msg = format!("already the name of probe[{j}]; probe names must be unique");
            c.problems.push(Problem::with_value(
                format!("probe[{i}].name"),
                quoted(&pr.name),
                msg,
            ));
        }
    }
}

fn gear_pair(c: &mut Checker, g: &GearPairSpec) {
    c.positive("gear_pair.module", g.module, "m");
    c.require(
        (10.0..=35.0).contains(&g.pressure_angle_deg),
        "gear_pair.pressure_angle_deg",
        g.pressure_angle_deg,
        "in [10, 35] degrees",
    );
    c.positive("gear_pair.face_width", g.face_width, "m");
    c.positive("gear_pair.addendum", g.addendum, "in modules");
    c.positive("gear_pair.dedendum", g.dedendum, "in modules");
    c.non_negative("gear_pair.root_radius", g.root_radius, "in modules");
    c.non_negative("gear_pair.backlash", g.backlash, "m");
    c.non_negative("gear_pair.initial_gap", g.initial_gap, "m");
    for (key, value) in [
        ("gear_pair.misalignment", g.misalignment),
        ("gear_pair.driver.crowning", g.driver.crowning),
        ("gear_pair.driven.crowning", g.driven.crowning),
    ] {
        c.require(
            value.is_finite() && value >= 0.0,
            key,
            value,
            ">= 0 and finite (m)",
        );
        // Plane strain joins the end planes as in a gear that goes on along its axis: the model must be the
        // same all along the face.
        c.require(
            g.faces != Faces::PlaneStrain || value == 0.0,
            key,
            value,
            "0 with gear_pair.faces = \"plane_strain\" (a slice of a gear that is the same all along its \
             face; misalignment and crowning vary along it: use faces = \"free\")",
        );
    }
    c.positive("gear_pair.rim", g.rim, "in modules");
    c.positive("gear_pair.hold_depth", g.hold_depth, "in dx");
    c.require(
        g.bore > 0.0 && g.bore < 1.0,
        "gear_pair.bore",
        g.bore,
        "in (0, 1): the bore radius over the reference radius (the bore must lie inside the root circle)",
    );
    for (key, axis) in [
        ("gear_pair.driver", g.driver_axis()),
        ("gear_pair.driven", g.driven_axis()),
    ] {
        let Some(a) = axis else { continue };
        c.non_negative(
            format!("{key}.torque"),
            a.torque,
            "N m (per metre of face width in 2D)",
        );
        if let Inertia::Value(j) = a.inertia {
            c.positive(format!("{key}.inertia"), j, "kg m^2, or \"gear\"");
        }
    }
    for (key, z) in [
        ("gear_pair.driver.teeth", g.driver.teeth),
        ("gear_pair.driven.teeth", g.driven.teeth),
    ] {
        if z < 5 {
            c.problems
                .push(Problem::with_value(key, z.to_string(), "must be >= 5"));
        }
    }
    if let TeethModelled::Count(n) = g.teeth {
        let most = g.driver.teeth.min(g.driven.teeth).max(1);
        if n < 1 || n > most {
            c.problems.push(Problem::with_value(
                "gear_pair.teeth",
                n.to_string(),
                format!("must be a count in [1, {most}] (the smaller tooth count) or \"all\""),
            ));
        }
    }
}

fn shape(c: &mut Checker, key: &str, s: &Shape, dim: usize) {
    match *s {
        Shape::Rectangle { min, max } | Shape::Box { min, max } => {
            c.point_order(key, min, max, dim)
        }
        Shape::Disc { radius, .. } | Shape::Sphere { radius, .. } => {
            c.positive(format!("{key}.radius"), radius, "m")
        }
        Shape::Annulus {
            radius,
            inner_radius,
            ..
        } => {
            c.positive(format!("{key}.radius"), radius, "m");
            let allowed = format!("in (0, radius) = (0, {}) m", fmt(radius));
            c.require(
                inner_radius > 0.0 && inner_radius < radius,
                format!("{key}.inner_radius"),
                inner_radius,
                &allowed,
            );
        }
        Shape::Cylinder {
            radius,
            inner_radius,
            axis,
            length,
            ..
        } => {
            c.positive(format!("{key}.radius"), radius, "m");
            if let Some(ri) = inner_radius {
                let allowed = format!(
                    "in (0, radius) = (0, {}) m (leave it out for a solid cylinder)",
                    fmt(radius)
                );
                c.require(
                    ri > 0.0 && ri < radius,
                    format!("{key}.inner_radius"),
                    ri,
                    &allowed,
                );
            }
            if norm(axis) <= 0.0 {
                c.problems.push(Problem::with_value(
                    format!("{key}.axis"),
                    fmt_point(axis, 3),
                    "must not be zero",
                ));
            }
            c.positive(format!("{key}.length"), length, "m");
        }
    }
}

/// What the thinnest part of a shape is, for messages.
fn thinnest_part(s: &Shape) -> &'static str {
    match s {
        Shape::Rectangle { .. } | Shape::Box { .. } => "smallest side",
        Shape::Disc { .. } | Shape::Sphere { .. } => "diameter",
        Shape::Annulus { .. } => "wall thickness",
        Shape::Cylinder { .. } => "length or wall (diameter when solid)",
    }
}

fn resolution(c: &mut Checker, case: &Case, tainted: &[bool]) {
    let dx = case.discretization.spacing;
    if dx <= 0.0 {
        return;
    }
    for (i, b) in case.bodies.iter().enumerate() {
        if tainted.get(i).copied().unwrap_or(false) {
            continue;
        }
        let thin = b.shape.thinnest();
        let across = thin / dx;
        if across < MIN_PARTICLES_ACROSS * (1.0 - RESOLUTION_SLACK) {
            c.problems.push(Problem::new(
                format!("body[{i}]"),
                format!(
                    "\"{}\" is too thin for discretization.spacing = {} m: its {} of {} m holds {:.2} particles, at \
                     least {} are needed (make it thicker or the spacing at most {} m)",
                    b.name,
                    fmt(dx),
                    thinnest_part(&b.shape),
                    fmt(thin),
                    across,
                    MIN_PARTICLES_ACROSS,
                    fmt(thin / MIN_PARTICLES_ACROSS),
                ),
            ));
        }
    }
}

fn overlaps(c: &mut Checker, case: &Case, tainted: &[bool]) {
    let clean = |i: usize| !tainted.get(i).copied().unwrap_or(false);
    for (j, b) in case.bodies.iter().enumerate().filter(|(j, _)| clean(*j)) {
        for (i, a) in case.bodies[..j]
            .iter()
            .enumerate()
            .filter(|(i, _)| clean(*i))
        {
            let how = match overlap(&a.shape, &b.shape) {
                Overlap::None => continue,
                Overlap::Exact => "bodies may touch but not overlap".to_string(),
                Overlap::BoundingBox => {
                    "their bounding boxes overlap (a cylinder is checked by its bounding box only); bodies may touch \
                     but not overlap"
                        .to_string()
                }
            };
            c.problems.push(Problem::new(
                format!("body[{j}]"),
                format!(
                    "\"{}\" ({}) overlaps body[{i}] \"{}\" ({}): {how}",
                    b.name,
                    b.shape.name(),
                    a.name,
                    a.shape.name()
                ),
            ));
        }
    }
}

/// Legal but suspicious settings.
pub(super) fn warnings(case: &Case) -> Vec<String> {
    let mut w = Vec::new();
    let s = &case.solver;
    let o = &case.output;
    let rotating =
        case.gear_pair.is_some() || case.bodies.iter().any(|b| norm(b.angular_velocity) > 0.0);
    if s.stress_rate == StressRate::None && rotating {
        w.push(
            "solver.stress_rate = \"none\" with rotating bodies: rigid rotation will create spurious stress; \
             \"jaumann\" is objective"
                .to_string(),
        );
    }
    if s.artificial_stress.is_none() && s.formulation == FormulationChoice::UpdatedLagrangian {
        w.push(
            "solver.artificial_stress = false: updated-Lagrangian SPH may show the tensile instability (particle \
             clumping) in tension"
                .to_string(),
        );
    }
    if s.correction == Correction::None && s.contact == ContactChoice::named("kernel_radius") {
        w.push(
            "solver.correction = \"none\" with kernel-radius contact: truncated supports at surfaces and contacts \
             are not compensated"
                .to_string(),
        );
    }
    if o.snapshot_interval > s.end_time {
        w.push(format!(
            "output.snapshot_interval = {} s is longer than solver.end_time = {} s: only the initial and final states \
             are written",
            fmt(o.snapshot_interval),
            fmt(s.end_time)
        ));
    }
    if o.history_interval > s.end_time {
        w.push(format!(
            "output.history_interval = {} s is longer than solver.end_time",
            fmt(o.history_interval)
        ));
    }
    if o.snapshot_interval > 0.0 && s.end_time / o.snapshot_interval > MANY_SNAPSHOTS {
        w.push(format!(
            "{:.0} snapshots will be written (solver.end_time / output.snapshot_interval); that may fill the disk",
            s.end_time / o.snapshot_interval
        ));
    }
    if case.gear_pair.is_none() && !o.profile_times.is_empty() {
        w.push("output.profile_times is ignored: the case has no gear pair".to_string());
    }
    if let Some(gp) = &case.gear_pair {
        let both_on_axes = gp.driver_axis().is_some() && gp.driven_axis().is_some();
        if both_on_axes && gp.rim != GearPairSpec::paper().rim {
            w.push(format!(
                "gear_pair.rim = {} is not used: both gears are on their axes, so each is modelled from its bore \
                 (gear_pair.bore) to its tips",
                fmt(gp.rim)
            ));
        }
    }
    let dx = case.discretization.spacing;
    if let Some(g) = &case.gear_pair {
        if dx > 0.0 && g.module / dx < MIN_SPACINGS_PER_MODULE {
            w.push(format!(
                "gear_pair.module / discretization.spacing = {:.1}: a tooth is only a few particles thick (the paper \
                 has 20)",
                g.module / dx
            ));
        }
        if let Some(m) = case.material(&g.material) {
            let c = m.elastic().p_wave_speed(case.stress_state());
            let crossings = c * s.end_time / (g.module * f64::from(g.driver.teeth));
            if crossings > MAX_WAVE_CROSSINGS {
                w.push(format!(
                    "the P-wave ({c:.0} m/s) crosses the driver's pitch diameter {crossings:.0} times in \
                     solver.end_time: is gear_pair.module = {} m intended? (the paper's figures show one propagation)",
                    fmt(g.module)
                ));
            }
        }
        if g.driver.speed_rpm == 0.0 {
            w.push("gear_pair.driver.speed_rpm = 0: the gears do not meet".to_string());
        }
    }
    if case.gear_pair.is_none()
        && case.bodies.iter().all(|b| {
            norm(b.velocity) == 0.0
                && norm(b.angular_velocity) == 0.0
                && b.cantilever_mode.is_none_or(|m| m.tip_velocity == 0.0)
        })
    {
        w.push("no body moves at the start: nothing will happen".to_string());
    }
    for (i, b) in case.bodies.iter().enumerate() {
        if let Some(f) = &b.fixed {
            let (lo, hi) = b.shape.bounding_box();
            let dim = case.dimension();
            if (0..dim).any(|k| f.max[k] < lo[k] || f.min[k] > hi[k]) {
                w.push(format!(
                    "body[{i}].fixed lies outside the body \"{}\": no particle is held",
                    b.name
                ));
            }
        }
    }
    if dx > 0.0 {
        let particles: f64 = case
            .bodies
            .iter()
            .map(|b| b.shape.measure() / dx.powi(case.dimension() as i32))
            .sum();
        if particles > MANY_PARTICLES {
            w.push(format!(
                "the bodies hold about {particles:.1e} particles: the run will be long"
            ));
        }
    }
    w
}
