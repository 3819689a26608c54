//! Case files: defaults, embedded cases, the resolved round trip, `--set` overrides, and the messages for
//! malformed cases (each must name the offending key or value).

use gearsph::case::{
    embedded, load_case, BodySpec, Case, ContactPointChoice, Correction, Dimension, DrivenFixed,
    KernelChoice, Material, Plane, Shape, StressRate, TeethModelled,
};
use proptest::prelude::*;
use std::path::Path;

fn parse(text: &str) -> Case {
    Case::from_toml(text, "test.toml", &[]).unwrap_or_else(|e| panic!("{e}"))
}

fn parse_with(text: &str, overrides: &[&str]) -> Result<Case, String> {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Case::from_toml(text, "test.toml", &o).map_err(|e| e.to_string())
}

/// The error message of a case that must fail.
fn error(text: &str) -> String {
    match Case::from_toml(text, "test.toml", &[]) {
        Ok(_) => panic!("case should fail:\n{text}"),
        Err(e) => {
            assert!(!e.problems.is_empty());
            e.to_string()
        }
    }
}

/// Asserts that the case fails with a message containing every one of `parts`.
fn fails_with(text: &str, parts: &[&str]) {
    let msg = error(text);
    for part in parts {
        assert!(
            msg.contains(part),
            "message lacks `{part}`:\n{msg}\ncase:\n{text}"
        );
    }
}

fn assert_round_trip(case: &Case) {
    let text = case.to_resolved_toml("resolved\nfor a test");
    let back = Case::from_toml(&text, "resolved", &[]).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(&back, case, "{text}");
}

const TWO_BLOCKS: &str = r#"
[[body]]
name = "left"
shape = "rectangle"
min = [-0.02, -0.005]
max = [0.0, 0.005]
velocity = [0.5, 0.0]

[[body]]
name = "right"
shape = "rectangle"
min = [0.0, -0.005]
max = [0.02, 0.005]
"#;

#[test]
fn empty_case_is_the_paper() {
    assert_eq!(parse(""), Case::paper());
    assert_eq!(parse("# only a comment\n"), Case::paper());
    assert_eq!(Case::default(), Case::paper());
}

#[test]
fn defaults_reproduce_the_paper() {
    let c = Case::paper();
    assert_eq!(c.domain.dimension, Dimension::Two);
    assert_eq!(c.domain.plane, Plane::Strain);
    assert_eq!(c.discretization.spacing, 0.2e-3);
    assert_eq!(c.discretization.smoothing_ratio, 1.2);
    assert_eq!(c.discretization.kernel, KernelChoice::CubicSpline);
    assert_eq!(c.discretization.contact_radius, 1.0);
    assert_eq!(c.solver.end_time, 20e-6);
    assert_eq!(c.solver.cfl, 0.3);
    assert_eq!(c.solver.correction, Correction::Cspm);
    assert_eq!(c.solver.stress_rate, StressRate::Jaumann);
    let av = c.solver.artificial_viscosity;
    assert_eq!((av.alpha, av.beta, av.epsilon), (1.0, 1.0, 0.01));
    let st = c.solver.artificial_stress.unwrap();
    assert_eq!((st.epsilon, st.exponent), (0.3, 4.0));
    assert_eq!(c.output.snapshot_interval, 1e-6);
    assert_eq!(c.output.history_interval, 5e-8);
    assert_eq!(c.output.profile_times, vec![10e-6]);
    assert_eq!(c.output_dir("paper-60rpm"), Path::new("out/paper-60rpm"));
    assert_eq!(c.material("steel"), Some(&Material::steel()));
    let steel = c.material("steel").unwrap();
    assert_eq!(
        (steel.density, steel.youngs_modulus, steel.poisson_ratio),
        (7870.0, 206e9, 0.3)
    );
    let g = c.gear_pair.as_ref().unwrap();
    assert_eq!(
        (g.module, g.pressure_angle_deg, g.face_width),
        (4e-3, 20.0, 10e-3)
    );
    assert_eq!((g.addendum, g.dedendum, g.root_radius), (1.0, 1.25, 0.38));
    assert_eq!(
        (g.backlash, g.initial_gap, g.rim, g.hold_depth),
        (0.0, 0.0, 1.0, 3.0)
    );
    assert_eq!(g.contact, ContactPointChoice::Pitch);
    assert_eq!(g.teeth, TeethModelled::Count(1));
    assert_eq!(g.material, "steel");
    assert_eq!(
        (g.driver.teeth, g.driver.profile_shift, g.driver.speed_rpm),
        (21, 0.0, 60.0)
    );
    assert_eq!(
        (g.driven.teeth, g.driven.profile_shift, g.driven.fixed),
        (42, 0.0, DrivenFixed::Rim)
    );
    assert!((g.driver_angular_velocity() - 2.0 * std::f64::consts::PI).abs() < 1e-12);
    assert!(c.bodies.is_empty() && c.probes.is_empty());
    assert!(c.validate().is_empty());
    assert!(c.warnings().is_empty(), "{:?}", c.warnings());
}

#[test]
fn partial_tables_keep_the_other_defaults() {
    let c = parse("[solver]\nartificial_viscosity = { beta = 2.0 }\n[gear_pair]\ndriver = { speed_rpm = 120 }\n");
    assert_eq!(c.solver.artificial_viscosity.alpha, 1.0);
    assert_eq!(c.solver.artificial_viscosity.beta, 2.0);
    let g = c.gear_pair.unwrap();
    assert_eq!((g.driver.teeth, g.driver.speed_rpm), (21, 120.0));
    let c = parse("[solver]\nartificial_stress = false\n");
    assert!(c.solver.artificial_stress.is_none());
    let c = parse("[solver]\nend_time = 5e-6\n");
    assert_eq!(
        c.output.profile_times,
        vec![5e-6],
        "the default profile time is clamped to end_time"
    );
}

#[test]
fn bodies_only_case_has_no_gear_pair_and_both_can_coexist() {
    let c = parse(TWO_BLOCKS);
    assert!(c.gear_pair.is_none());
    assert_eq!(c.bodies.len(), 2);
    assert!(c.output.profile_times.is_empty());
    assert_eq!(c.bodies[0].rotation_center, [-0.01, 0.0, 0.0]);
    assert_eq!(c.bodies[0].velocity, [0.5, 0.0, 0.0]);
    let both =
        parse(&format!("[gear_pair]\n{TWO_BLOCKS}").replace("[-0.02, -0.005]", "[-0.2, -0.005]"));
    assert!(both.gear_pair.is_some());
    assert_eq!(both.bodies.len(), 2);
}

#[test]
fn every_embedded_case_parses_validates_and_round_trips() {
    assert_eq!(embedded::all()[0].name, "paper-60rpm");
    for e in embedded::all() {
        let c = Case::from_toml(e.text, e.name, &[]).unwrap_or_else(|err| panic!("{err}"));
        assert!(!c.title.is_empty(), "{} has no title", e.name);
        assert!(e.text.starts_with('#'), "{} has no comment header", e.name);
        assert!(!e.description.is_empty());
        assert_round_trip(&c);
        let (loaded, stem) = load_case(Some(Path::new(e.name)), &[]).unwrap();
        assert_eq!((loaded, stem.as_str()), (c, e.name));
    }
    assert!(embedded::get("no-such-case").is_none());
}

#[test]
fn embedded_cases_say_what_they_are() {
    let get = |n: &str| Case::from_toml(embedded::get(n).unwrap().text, n, &[]).unwrap();
    let mut paper = Case::paper();
    paper.title = get("paper-60rpm").title;
    assert_eq!(get("paper-60rpm"), paper);
    assert_eq!(
        get("paper-120rpm").gear_pair.unwrap().driver.speed_rpm,
        120.0
    );
    assert_eq!(
        get("paper-240rpm").gear_pair.unwrap().driver.speed_rpm,
        240.0
    );
    let printed = get("paper-printed-module");
    assert_eq!(printed.gear_pair.as_ref().unwrap().module, 0.04e-3);
    assert_eq!(printed.discretization.spacing, 0.002e-3);
    assert!(
        printed.warnings().iter().any(|w| w.contains("crosses")),
        "{:?}",
        printed.warnings()
    );
    assert_eq!(get("paper-60rpm-3d").domain.dimension, Dimension::Three);
    let blocks = get("block-impact");
    assert!(blocks.gear_pair.is_none());
    assert_eq!(blocks.bodies.len(), 2);
    assert_eq!(blocks.probes[0].name, "interface");
    assert!(blocks.warnings().is_empty(), "{:?}", blocks.warnings());
    let waves = get("wave-speed");
    assert_eq!(waves.probes.len(), 2);
    assert!(waves.warnings().is_empty(), "{:?}", waves.warnings());
}

#[test]
fn load_case_defaults_files_and_missing_files() {
    let (c, stem) = load_case(None, &[]).unwrap();
    assert_eq!(stem, "paper-60rpm");
    assert_eq!(c.gear_pair, Case::paper().gear_pair);

    let dir = std::env::temp_dir().join(format!("gearsph-case-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("my-blocks.toml");
    std::fs::write(&file, TWO_BLOCKS).unwrap();
    let (c, stem) = load_case(Some(&file), &["solver.end_time=1e-6".to_string()]).unwrap();
    assert_eq!(stem, "my-blocks");
    assert_eq!(c.solver.end_time, 1e-6);
    assert_eq!(c.output_dir(&stem), Path::new("out/my-blocks"));

    std::fs::write(&file, "[solver]\ncfl = 2.0\n").unwrap();
    let err = load_case(Some(&file), &[]).unwrap_err();
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains("solver.cfl = 2.0"), "{err}");
    assert!(err.to_string().contains("my-blocks.toml"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();

    let err = load_case(Some(Path::new("no/such/case.toml")), &[]).unwrap_err();
    assert_eq!(err.exit_code(), 2);
    let msg = err.to_string();
    assert!(
        msg.contains("no/such/case.toml")
            && msg.contains("paper-240rpm")
            && msg.contains("block-impact"),
        "{msg}"
    );
}

#[test]
fn resolved_case_round_trips_every_shape_and_option() {
    let text = r#"
title = "all options \"quoted\""
[domain]
dimension = 3
[discretization]
spacing = 1e-3
kernel = "wendland_c2"
smoothing_ratio = 1.5
contact_radius = 2.5
[solver]
formulation = "total_lagrangian"
contact = "penalty"
correction = "none"
stress_rate = "none"
artificial_stress = false
[output]
dir = "results/x"
profile_times = []
[[material]]
name = "aluminium"
density = 2700
youngs_modulus = 70e9
poisson_ratio = 0.33
[[material]]
name = "steel"
density = 7850.0
[gear_pair]
contact = -3.5
teeth = "all"
material = "aluminium"
driven = { fixed = "none", profile_shift = 0.25 }
[[body]]
name = "block"
shape = "box"
min = [0.5, 0.5, 0.0]
max = [0.6, 0.6, 0.05]
center = [0.5, 0.5, 0.0]
angular_velocity = [0.0, 0.0, 3.0]
fixed = { min = [0.5, 0.5, 0.0], max = [0.6, 0.6, 0.002] }
[[body]]
name = "ball"
shape = "sphere"
center = [0.8, 0.8, 0.0]
radius = 0.05
velocity = [-1.0, 0.0, 0.0]
material = "aluminium"
[[body]]
name = "pipe"
shape = "cylinder"
center = [1.2, 1.2, 0.0]
radius = 0.05
inner_radius = 0.03
axis = [1.0, 1.0, 0.0]
length = 0.2
[[body]]
name = "rod"
shape = "cylinder"
center = [1.5, 0.5, 0.0]
radius = 0.01
length = 0.1
[[probe]]
name = "p"
position = [0.55, 0.55, 0.01]
"#;
    let c = parse(text);
    assert_eq!(c.materials.len(), 2);
    assert_eq!(c.materials[0].name, "steel");
    assert_eq!(c.materials[0].density, 7850.0);
    assert_eq!(
        c.gear_pair.as_ref().unwrap().contact,
        ContactPointChoice::RollAngleDeg(-3.5)
    );
    assert_eq!(c.gear_pair.as_ref().unwrap().teeth, TeethModelled::All);
    assert!(matches!(
        c.bodies[2].shape,
        Shape::Cylinder {
            inner_radius: Some(_),
            ..
        }
    ));
    assert_round_trip(&c);

    let c2 = parse(
        r#"
[domain]
plane = "stress"
[[body]]
name = "ring"
shape = "annulus"
center = [0.05, 0.0]
radius = 0.01
inner_radius = 0.005
angular_velocity = 10.0
[[body]]
name = "disc"
shape = "disc"
center = [0.0, 0.0]
radius = 0.005
velocity = [1.0, 0.0]
"#,
    );
    assert_eq!(c2.bodies[0].angular_velocity, [0.0, 0.0, 10.0]);
    assert_round_trip(&c2);
    let mut c3 = c2.clone();
    c3.resolve_output_dir("ring");
    assert_eq!(c3.output.dir.as_deref(), Some(Path::new("out/ring")));
    assert_round_trip(&c3);
}

#[test]
fn resolved_case_is_commented_and_complete() {
    let text = Case::paper().to_resolved_toml("gearsph 0.1.0\nresolved case");
    assert!(text.starts_with("# gearsph 0.1.0\n# resolved case\n"));
    for key in [
        "spacing = 2e-4",
        "youngs_modulus = 2.06e11",
        "hold_depth = 3.0",
        "speed_rpm = 60.0",
        "kernel =",
    ] {
        assert!(text.contains(key), "missing {key}:\n{text}");
    }
}

#[test]
fn overrides_set_nested_keys_and_array_elements() {
    let c = parse_with(
        "",
        &[
            "solver.end_time=5e-6",
            "gear_pair.driver.speed_rpm=240",
            "domain.plane=stress",
        ],
    )
    .unwrap();
    assert_eq!(c.solver.end_time, 5e-6);
    assert_eq!(c.gear_pair.as_ref().unwrap().driver.speed_rpm, 240.0);
    assert_eq!(c.domain.plane, Plane::Stress);

    let c = parse_with(
        TWO_BLOCKS,
        &[
            "body[0].velocity=[1.0, 0.0]",
            "body[right].velocity = [-1, 0]",
        ],
    )
    .unwrap();
    assert_eq!(c.bodies[0].velocity, [1.0, 0.0, 0.0]);
    assert_eq!(c.bodies[1].velocity, [-1.0, 0.0, 0.0]);

    let c = parse_with(
        "",
        &[
            "material[steel].density=7850",
            "output.profile_times=[5e-6, 10e-6]",
        ],
    )
    .unwrap();
    assert_eq!(c.material("steel").unwrap().density, 7850.0);
    assert_eq!(c.material("steel").unwrap().youngs_modulus, 206e9);
    assert_eq!(c.output.profile_times, vec![5e-6, 10e-6]);
    let times = "[output]\nprofile_times = [5e-6, 10e-6]\n";
    let c = parse_with(
        times,
        &[
            "output.profile_times[0]=2e-6",
            "output.profile_times[2]=15e-6",
        ],
    )
    .unwrap();
    assert_eq!(c.output.profile_times, vec![2e-6, 10e-6, 15e-6]);

    let c = parse_with(
        "",
        &[
            "gear_pair.teeth=all",
            "gear_pair.driven={ teeth = 50 }",
            "title=A title",
        ],
    )
    .unwrap();
    assert_eq!(c.gear_pair.as_ref().unwrap().teeth, TeethModelled::All);
    assert_eq!(c.gear_pair.as_ref().unwrap().driven.teeth, 50);
    assert_eq!(c.title, "A title");

    let c = parse_with(
        TWO_BLOCKS,
        &["body[1].fixed={ min = [0.019, -0.005], max = [0.02, 0.005] }"],
    )
    .unwrap();
    assert!(c.bodies[1].fixed.is_some());
}

#[test]
fn overrides_are_validated_like_the_file() {
    let e = parse_with("", &["solver.cfl=1.5"]).unwrap_err();
    assert!(
        e.contains("solver.cfl = 1.5") && e.contains("(0, 1]"),
        "{e}"
    );
    let e = parse_with("", &["solver.sovler=1"]).unwrap_err();
    assert!(
        e.contains("solver.sovler") && e.contains("unknown key"),
        "{e}"
    );
    let e = parse_with("", &["solver.cfl=fast"]).unwrap_err();
    assert!(
        e.contains("solver.cfl = \"fast\": expected a number"),
        "{e}"
    );
    let e = parse_with(TWO_BLOCKS, &["body[5].velocity=[1, 0]"]).unwrap_err();
    assert!(e.contains("body[5]") && e.contains("past the end"), "{e}");
    let e = parse_with(TWO_BLOCKS, &["body[middle].velocity=[1, 0]"]).unwrap_err();
    assert!(e.contains("middle") && e.contains("\"left\""), "{e}");
    let e = parse_with("", &["body[0].velocity=[1, 0]"]).unwrap_err();
    assert!(e.contains("no `body` array"), "{e}");
    let e = parse_with("", &["solver.end_time"]).unwrap_err();
    assert!(e.contains("KEY=VALUE"), "{e}");
    let e = parse_with("", &["solver..cfl=1"]).unwrap_err();
    assert!(e.contains("solver..cfl"), "{e}");
    let e = parse_with("[solver]\ncfl = 0.3\n", &["solver.cfl.x=1"]).unwrap_err();
    assert!(e.contains("solver.cfl") && e.contains("not a table"), "{e}");
    let e = parse_with("", &["solver.artificial_viscosity={ alpha = "]).unwrap_err();
    assert!(
        e.contains("solver.artificial_viscosity") && e.contains("not a TOML value"),
        "{e}"
    );
    let e = parse_with("", &["output.profile_times[1]=1e-6"]).unwrap_err();
    assert!(
        e.contains("output.profile_times[1]") && e.contains("set the whole array"),
        "{e}"
    );
    let e = parse_with("", &["solver.cfl=2", "solver.end_time=-1"]).unwrap_err();
    assert!(
        e.contains("solver.cfl") && e.contains("solver.end_time"),
        "all problems at once: {e}"
    );
}

/// One malformed case per check; each error must name the key and, where there is one, the value.
#[test]
fn malformed_cases_name_the_offending_key() {
    let cases: &[(&str, &[&str])] = &[
        // Syntax, with line:column.
        ("title = \"x\"\n[solver]\ncfl = = 3\n", &["3:7", "syntax"]),
        ("[solver\n", &["1:8"]),
        ("a = 1\na = 2\n", &["2:1"]),
        // Unknown keys, with suggestions.
        ("[solver]\nend_tme = 1e-6\n", &["solver.end_tme", "did you mean `end_time`?"]),
        ("[sovler]\n", &["sovler", "did you mean `solver`?"]),
        ("[discretization]\nspaceing = 1e-4\n", &["discretization.spaceing", "`spacing`"]),
        ("[solver]\nspacing = 1e-4\n", &["solver.spacing", "belongs in [discretization]"]),
        ("end_time = 1e-6\n", &["end_time", "[solver]"]),
        ("[gear_pair]\ndriver = { speed = 60 }\n", &["gear_pair.driver.speed", "speed_rpm"]),
        ("[gear_pair]\ndriven = { speed_rpm = 60 }\n", &["gear_pair.driven.speed_rpm", "driver"]),
        ("[solver]\nartificial_viscosity = { alpha = 1, gamma = 2 }\n", &["solver.artificial_viscosity.gamma"]),
        ("[[material]]\nname = \"steel\"\nyoungs = 1e9\n", &["material[steel].youngs", "youngs_modulus"]),
        ("[[probe]]\nname = \"p\"\nposition = [0, 0]\nradius = 1\n", &["probe[0].radius", "unknown key"]),
        // Wrong types.
        ("[solver]\ncfl = \"fast\"\n", &["solver.cfl = \"fast\": expected a number"]),
        ("[domain]\ndimension = 2.5\n", &["domain.dimension = 2.5", "integer"]),
        ("[discretization]\nkernel = \"gauss\"\n", &["discretization.kernel = \"gauss\"", "cubic_spline", "wendland_c2"]),
        ("[solver]\nstress_rate = \"jauman\"\n", &["solver.stress_rate", "did you mean \"jaumann\"?"]),
        ("[solver]\nartificial_stress = 3\n", &["solver.artificial_stress = 3", "false"]),
        ("[gear_pair]\nteeth = \"some\"\n", &["gear_pair.teeth", "\"all\""]),
        ("[gear_pair]\ncontact = \"tip\"\n", &["gear_pair.contact = \"tip\"", "pitch"]),
        ("[gear_pair]\ndriver = { teeth = -3 }\n", &["gear_pair.driver.teeth = -3"]),
        ("solver = 3\n", &["solver = 3", "expected a table"]),
        ("[body]\nname = \"x\"\n", &["body", "array of tables", "[[body]]"]),
        ("[solver]\nend_time = nan\n", &["solver.end_time", "finite"]),
        ("[output]\nprofile_times = [1e-6, \"x\"]\n", &["output.profile_times[1] = \"x\""]),
        ("title = 3\n", &["title = 3", "expected a string"]),
        // Ranges.
        ("[[material]]\nname = \"steel\"\ndensity = -1.0\n", &["material[steel].density = -1.0", "> 0"]),
        ("[[material]]\nname = \"steel\"\nyoungs_modulus = 0\n", &["material[steel].youngs_modulus = 0.0", "> 0"]),
        ("[[material]]\nname = \"steel\"\npoisson_ratio = 0.5\n", &["material[steel].poisson_ratio = 0.5", "(0, 0.5)"]),
        ("[solver]\ncfl = 0\n", &["solver.cfl = 0.0", "(0, 1]"]),
        ("[solver]\ncfl = 1.01\n", &["solver.cfl = 1.01"]),
        ("[solver]\nend_time = 0\n", &["solver.end_time = 0.0", "> 0"]),
        ("[discretization]\nspacing = -1e-4\n", &["discretization.spacing = -1e-4", "> 0"]),
        ("[discretization]\nsmoothing_ratio = 0.9\n", &["discretization.smoothing_ratio = 0.9", "[1, 3]"]),
        ("[discretization]\nsmoothing_ratio = 3.5\n", &["discretization.smoothing_ratio = 3.5"]),
        ("[discretization]\ncontact_radius = 2.5\n", &["discretization.contact_radius = 2.5", "(0, 2.4]"]),
        ("[discretization]\ncontact_radius = 0\n", &["discretization.contact_radius = 0.0"]),
        ("[solver]\nartificial_viscosity = { alpha = -1 }\n", &["solver.artificial_viscosity.alpha = -1.0", ">= 0"]),
        ("[solver]\nartificial_viscosity = { beta = -0.5 }\n", &["solver.artificial_viscosity.beta = -0.5"]),
        ("[solver]\nartificial_viscosity = { epsilon = 0 }\n", &["solver.artificial_viscosity.epsilon = 0.0", "> 0"]),
        ("[solver]\nartificial_stress = { epsilon = 0 }\n", &["solver.artificial_stress.epsilon = 0.0"]),
        ("[output]\nsnapshot_interval = 0\n", &["output.snapshot_interval = 0.0", "> 0"]),
        ("[output]\nhistory_interval = -1e-8\n", &["output.history_interval = -1e-8"]),
        ("[output]\nprofile_times = [25e-6]\n", &["output.profile_times[0] = 2.5e-5", "[0, 2e-5]"]),
        ("[output]\nprofile_times = [-1e-6]\n", &["output.profile_times[0] = -1e-6"]),
        ("[domain]\ndimension = 4\n", &["domain.dimension = 4", "2 (plane) or 3"]),
        ("[domain]\ndimension = 3\nplane = \"stress\"\n", &["domain.plane", "only to 2D"]),
        ("[domain]\nplane = \"planar\"\n", &["domain.plane = \"planar\"", "\"strain\", \"stress\""]),
        ("[gear_pair]\nmodule = 0\n", &["gear_pair.module = 0.0", "> 0"]),
        ("[gear_pair]\npressure_angle_deg = 45\n", &["gear_pair.pressure_angle_deg = 45.0", "[10, 35]"]),
        ("[gear_pair]\npressure_angle_deg = 5\n", &["gear_pair.pressure_angle_deg = 5.0"]),
        ("[gear_pair]\ndriver = { teeth = 4 }\n", &["gear_pair.driver.teeth = 4", ">= 5"]),
        ("[gear_pair]\ndriven = { teeth = 3 }\n", &["gear_pair.driven.teeth = 3"]),
        ("[gear_pair]\nrim = 0\n", &["gear_pair.rim = 0.0", "> 0"]),
        ("[gear_pair]\nhold_depth = -1\n", &["gear_pair.hold_depth = -1.0"]),
        ("[gear_pair]\ninitial_gap = -1e-6\n", &["gear_pair.initial_gap = -1e-6", ">= 0"]),
        ("[gear_pair]\nbacklash = -1e-6\n", &["gear_pair.backlash = -1e-6", ">= 0"]),
        ("[gear_pair]\nface_width = 0\n", &["gear_pair.face_width = 0.0"]),
        ("[gear_pair]\nteeth = 0\n", &["gear_pair.teeth = 0", "\"all\""]),
        ("[gear_pair]\nteeth = 30\n", &["gear_pair.teeth = 30", "[1, 21]"]),
        ("[gear_pair]\ndriver = { speed_rpm = inf }\n", &["gear_pair.driver.speed_rpm", "finite"]),
        ("[gear_pair]\ndriven = { fixed = \"hub\" }\n", &["gear_pair.driven.fixed = \"hub\"", "\"rim\", \"none\""]),
        // References and names.
        ("[gear_pair]\nmaterial = \"brass\"\n", &["gear_pair.material = \"brass\"", "no such material", "\"steel\""]),
        (
            "[[material]]\nname = \"al\"\ndensity = 2700\n",
            &["material[al].youngs_modulus: missing", "material[al].poisson_ratio: missing"],
        ),
        ("[[material]]\ndensity = 2700\n", &["material[0].name: missing"]),
        (
            "[[material]]\nname = \"steel\"\n[[material]]\nname = \"steel\"\n",
            &["material[steel].name = \"steel\"", "defined twice"],
        ),
        ("[[probe]]\nname = \"a\"\nposition = [0, 0]\n[[probe]]\nname = \"a\"\nposition = [0, 0]\n", &["probe[1].name = \"a\"", "unique"]),
        ("[[probe]]\nname = \"a,b\"\nposition = [0, 0]\n", &["probe[0].name = \"a,b\"", "commas"]),
        ("[[probe]]\nname = \"p\"\n", &["probe[0].position: missing"]),
    ];
    assert!(cases.len() >= 30);
    for (text, parts) in cases {
        fails_with(text, parts);
    }
}

fn block(name: &str, extra: &str) -> String {
    format!("[[body]]\nname = \"{name}\"\nshape = \"rectangle\"\nmin = [0.0, 0.0]\nmax = [0.01, 0.01]\n{extra}\n")
}

#[test]
fn malformed_bodies_name_the_offending_key() {
    let far =
        "[[body]]\nname = \"far\"\nshape = \"rectangle\"\nmin = [1.0, 1.0]\nmax = [1.01, 1.01]\n";
    let cases: Vec<(String, Vec<&str>)> = vec![
        (block("a", "material = \"brass\""), vec!["body[0].material = \"brass\"", "no such material"]),
        (block("a", "velocity = [1.0]"), vec!["body[0].velocity = [1.0]", "2 numbers"]),
        (block("a", "velocity = [1.0, 0.0, 0.0]"), vec!["body[0].velocity", "found 3 numbers"]),
        (block("a", "velocity = [1.0, \"x\"]"), vec!["body[0].velocity[1] = \"x\""]),
        (block("a", "angular_velocity = [0.0, 0.0, 1.0]"), vec!["body[0].angular_velocity", "a number (rad/s, about z) in 2D"]),
        (block("a", "radius = 0.1"), vec!["body[0].radius", "not a key of a rectangle", "min, max"]),
        (block("a", "colour = \"red\""), vec!["body[0].colour", "unknown key"]),
        (block("a", "materail = \"steel\""), vec!["body[0].materail", "did you mean `material`?"]),
        (block("a", "fixed = { min = [0.0, 0.0], max = [0.0, 0.01] }"), vec!["body[0].fixed.max = [0.0, 0.01]", "greater than"]),
        (block("a", "fixed = { min = [0.0, 0.0] }"), vec!["body[0].fixed.max: missing"]),
        (block("a", "cantilever_mode = { root_x = 0.0, length = 0.0, tip_velocity = 1.0 }"), vec!["body[0].cantilever_mode.length = 0", "> 0"]),
        (block("a", "cantilever_mode = { root_x = 0.0, length = 0.01 }"), vec!["body[0].cantilever_mode.tip_velocity: missing"]),
        (block("a", "cantilever_mode = { root_x = 0.0, length = 0.01, tip_speed = 1.0, tip_velocity = 1.0 }"), vec!["body[0].cantilever_mode.tip_speed", "unknown key"]),
        (format!("{}{}", block("a", ""), block("a", "").replace("0.0, 0.0", "0.5, 0.5").replace("0.01, 0.01", "0.51, 0.51")), vec!["body[1].name = \"a\"", "already the name of body[0]"]),
        (format!("{}{}", block("a", ""), block("b", "").replace("[0.0, 0.0]", "[0.005, 0.005]").replace("[0.01, 0.01]", "[0.015, 0.015]")), vec!["body[1]", "\"b\" (rectangle) overlaps body[0] \"a\""]),
        (format!("[gear_pair]\n{}", block("driver", "").replace("[0.0, 0.0]", "[1.0, 1.0]").replace("[0.01, 0.01]", "[1.01, 1.01]")), vec!["body[0].name = \"driver\"", "reserved"]),
        ("[[body]]\nname = \"a\"\nshape = \"box\"\nmin = [0, 0]\nmax = [1, 1]\n".to_string(), vec!["body[0].shape = \"box\"", "a 3D shape", "\"rectangle\""]),
        ("[domain]\ndimension = 3\n[[body]]\nname = \"a\"\nshape = \"disc\"\ncenter = [0, 0, 0]\nradius = 1\n".to_string(), vec!["body[0].shape = \"disc\"", "a 2D shape", "\"sphere\""]),
        ("[[body]]\nname = \"a\"\nshape = \"circle\"\n".to_string(), vec!["body[0].shape = \"circle\"", "\"disc\""]),
        ("[[body]]\nname = \"a\"\n".to_string(), vec!["body[0].shape: missing"]),
        ("[[body]]\nshape = \"disc\"\ncenter = [0, 0]\nradius = 0.01\nvelocity = [1, 0]\n".to_string(), vec!["body[0].name: missing"]),
        ("[[body]]\nname = \"a\"\nshape = \"disc\"\ncenter = [0, 0]\n".to_string(), vec!["body[0].radius: missing"]),
        ("[[body]]\nname = \"a\"\nshape = \"disc\"\ncenter = [0, 0]\nradius = -0.01\n".to_string(), vec!["body[0].radius = -0.01", "> 0"]),
        ("[[body]]\nname = \"a\"\nshape = \"disc\"\ncenter = [0, 0, 0]\nradius = 0.01\n".to_string(), vec!["body[0].center", "2 numbers"]),
        ("[[body]]\nname = \"a\"\nshape = \"annulus\"\ncenter = [0, 0]\nradius = 0.01\ninner_radius = 0.02\n".to_string(), vec!["body[0].inner_radius = 0.02", "(0, 0.01)"]),
        ("[[body]]\nname = \"a\"\nshape = \"annulus\"\ncenter = [0, 0]\nradius = 0.01\n".to_string(), vec!["body[0].inner_radius: missing"]),
        ("[[body]]\nname = \"a\"\nshape = \"rectangle\"\nmin = [0, 0]\nmax = [0.01, -0.01]\n".to_string(), vec!["body[0].max = [0.01, -0.01]", "body[0].min"]),
        // Too coarse: a 0.5 mm thick plate at the default 0.2 mm spacing.
        ("[[body]]\nname = \"plate\"\nshape = \"rectangle\"\nmin = [0, 0]\nmax = [0.01, 0.0005]\nvelocity = [1, 0]\n".to_string(), vec!["body[0]", "too thin", "2.50 particles", "at most 1.25e-4 m"]),
        ("[[body]]\nname = \"ring\"\nshape = \"annulus\"\ncenter = [0, 0]\nradius = 0.01\ninner_radius = 0.0095\nangular_velocity = 1.0\n".to_string(), vec!["body[0]", "wall thickness"]),
        (format!("[[body]]\nname = \"d\"\nshape = \"disc\"\ncenter = [0, 0]\nradius = 0.01\nvelocity = [1, 0]\n{far}[[body]]\nname = \"r\"\nshape = \"annulus\"\ncenter = [0.005, 0]\nradius = 0.02\ninner_radius = 0.012\n"), vec!["body[2]", "overlaps body[0]"]),
        ("[domain]\ndimension = 3\n[[body]]\nname = \"c\"\nshape = \"cylinder\"\ncenter = [0, 0, 0]\nradius = 0.01\nlength = 0.05\naxis = [0, 0, 0]\nvelocity = [1, 0, 0]\n".to_string(), vec!["body[0].axis = [0.0, 0.0, 0.0]", "not be zero"]),
        ("[domain]\ndimension = 3\n[[body]]\nname = \"c\"\nshape = \"cylinder\"\ncenter = [0, 0, 0]\nradius = 0.01\nvelocity = [1, 0, 0]\n".to_string(), vec!["body[0].length: missing"]),
        ("[domain]\ndimension = 3\n[[body]]\nname = \"c\"\nshape = \"cylinder\"\ncenter = [0, 0, 0]\nradius = 0.01\nlength = 0.05\n[[body]]\nname = \"s\"\nshape = \"sphere\"\ncenter = [0.016, 0.016, 0]\nradius = 0.01\n".to_string(), vec!["body[1]", "bounding box"]),
    ];
    for (text, parts) in &cases {
        fails_with(text, parts);
    }
}

#[test]
fn all_problems_are_reported_at_once() {
    let e = Case::from_toml(
        "[solver]\ncfl = 5\nend_time = -1\n[discretization]\nkernal = \"x\"\n",
        "many.toml",
        &[],
    )
    .unwrap_err();
    assert_eq!(e.problems.len(), 3, "{e}");
    assert_eq!(e.origin, "many.toml");
    let msg = e.to_string();
    assert!(
        msg.starts_with("invalid case many.toml: 3 problems"),
        "{msg}"
    );
    assert_eq!(msg.lines().count(), 4, "{msg}");
    let keys: Vec<&str> = e.problems.iter().map(|p| p.key.as_str()).collect();
    assert!(
        keys.contains(&"solver.cfl")
            && keys.contains(&"solver.end_time")
            && keys.contains(&"discretization.kernal")
    );
    let app: gearsph::AppError = e.into();
    assert_eq!(app.exit_code(), 2);
}

#[test]
fn touching_bodies_are_allowed_and_fine_enough_spacing_passes() {
    let c = parse(TWO_BLOCKS);
    assert!(c.validate().is_empty());
    // Exactly 4 particles across passes.
    let thin = "[[body]]\nname = \"p\"\nshape = \"rectangle\"\nmin = [0, 0]\nmax = [0.01, 0.0008]\nvelocity = [1, 0]\n";
    parse(thin);
    // A disc in the bore of a ring, touching it.
    parse("[[body]]\nname = \"ring\"\nshape = \"annulus\"\ncenter = [0, 0]\nradius = 0.02\ninner_radius = 0.01\n[[body]]\nname = \"core\"\nshape = \"disc\"\ncenter = [0, 0]\nradius = 0.01\nangular_velocity = 5\n");
}

#[test]
fn warnings_flag_suspicious_settings() {
    let c = parse("[solver]\nstress_rate = \"none\"\n");
    assert!(
        c.warnings().iter().any(|w| w.contains("stress_rate")),
        "{:?}",
        c.warnings()
    );
    let c = parse(&TWO_BLOCKS.replace("velocity = [0.5, 0.0]", ""));
    assert!(
        c.warnings()
            .iter()
            .any(|w| w.contains("nothing will happen")),
        "{:?}",
        c.warnings()
    );
    let c = parse("[gear_pair]\nmodule = 1e-3\n");
    assert!(
        c.warnings()
            .iter()
            .any(|w| w.contains("module / discretization.spacing")),
        "{:?}",
        c.warnings()
    );
}

#[test]
fn case_built_in_code_validates() {
    let mut c = Case::paper();
    c.gear_pair = None;
    c.bodies.push(BodySpec {
        name: "tiny".into(),
        shape: Shape::Disc {
            center: [0.0; 3],
            radius: 1e-4,
        },
        material: "steel".into(),
        velocity: [1.0, 0.0, 0.0],
        angular_velocity: [0.0; 3],
        rotation_center: [0.0; 3],
        fixed: None,
        cantilever_mode: None,
    });
    let problems = c.validate();
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert_eq!(problems[0].key, "body[0]");
}

/// Keys and values from which random case documents are built.
const KEYS: &[&str] = &[
    "title",
    "domain.dimension",
    "domain.plane",
    "discretization.spacing",
    "discretization.smoothing_ratio",
    "discretization.kernel",
    "discretization.contact_radius",
    "solver.end_time",
    "solver.cfl",
    "solver.contact",
    "solver.artificial_viscosity",
    "solver.artificial_stress",
    "output.profile_times",
    "output.dir",
    "gear_pair.module",
    "gear_pair.teeth",
    "gear_pair.contact",
    "gear_pair.driver",
    "gear_pair.driven.teeth",
    "gear_pair.material",
    "body[0].shape",
    "body[0].min",
    "body[0].max",
    "body[0].center",
    "body[0].radius",
    "body[0].inner_radius",
    "body[0].velocity",
    "body[0].angular_velocity",
    "body[0].fixed",
    "body[0].name",
    "body[0].axis",
    "body[0].length",
    "body[1].shape",
    "body[1].center",
    "body[1].radius",
    "body[1].name",
    "probe[0].name",
    "probe[0].position",
    "material[0].name",
    "material[0].density",
    "material[0].poisson_ratio",
    "bogus",
    "solver.bogus",
];
const VALUES: &[&str] = &[
    "0",
    "1",
    "-1",
    "2",
    "3",
    "1e-3",
    "0.02",
    "-0.5",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "\"steel\"",
    "\"all\"",
    "\"pitch\"",
    "\"disc\"",
    "\"rectangle\"",
    "\"box\"",
    "\"cylinder\"",
    "\"annulus\"",
    "\"sphere\"",
    "\"\"",
    "\"driver\"",
    "true",
    "false",
    "[]",
    "[0.0, 0.0]",
    "[0.0, 0.0, 0.0]",
    "[1e-2, 1e-2]",
    "[1, 2, 3, 4]",
    "[\"a\"]",
    "{ min = [0.0, 0.0], max = [0.01, 0.01] }",
    "{ alpha = -1 }",
    "{ teeth = 4 }",
    "{}",
    "1979-05-27T07:32:00Z",
    "99999999999999",
    "-99999999999999",
];

/// A TOML document from (key, value) index pairs: `[[body]]`/`[[probe]]`/`[[material]]` for indexed keys.
fn document(pairs: &[(usize, usize)]) -> String {
    let mut sections: Vec<(String, Vec<String>)> = Vec::new();
    for &(k, v) in pairs {
        let key = KEYS[k % KEYS.len()];
        let value = VALUES[v % VALUES.len()];
        let (section, leaf) = match key.rsplit_once('.') {
            Some((s, l)) => (s.to_string(), l),
            None => (String::new(), key),
        };
        let line = format!("{leaf} = {value}");
        match sections.iter_mut().find(|(s, lines)| {
            *s == section && !lines.iter().any(|l| l.starts_with(&format!("{leaf} =")))
        }) {
            Some((_, lines)) => lines.push(line),
            None => sections.push((section, vec![line])),
        }
    }
    let mut out = String::new();
    sections.sort_by_key(|(s, _)| !s.is_empty());
    for (section, lines) in sections {
        if let Some((array, _)) = section.split_once('[') {
            out.push_str(&format!("[[{array}]]\n"));
        } else if !section.is_empty() {
            out.push_str(&format!("[{section}]\n"));
        }
        for l in lines {
            out.push_str(&l);
            out.push('\n');
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = Case::from_toml(&text, "fuzz", &[]);
        let _ = Case::from_toml("", "fuzz", &[text.to_string()]);
    }

    #[test]
    fn arbitrary_documents_never_panic(pairs in proptest::collection::vec((0usize..64, 0usize..64), 0..12),
                                       sets in proptest::collection::vec((0usize..64, 0usize..64), 0..3)) {
        let text = document(&pairs);
        let overrides: Vec<String> = sets
            .iter()
            .map(|&(k, v)| format!("{}={}", KEYS[k % KEYS.len()], VALUES[v % VALUES.len()]))
            .collect();
        match Case::from_toml(&text, "fuzz", &overrides) {
            Ok(case) => {
                let _ = case.warnings();
                let resolved = case.to_resolved_toml("fuzz");
                let back = Case::from_toml(&resolved, "resolved", &[]);
                prop_assert_eq!(back.as_ref().ok(), Some(&case), "{}", resolved);
            }
            Err(e) => prop_assert!(!e.problems.is_empty()),
        }
    }
}

/// The oscillating plate's initial velocity: kL is the first root of cos(kL) cosh(kL) = -1, the mode is zero
/// with zero slope at the clamp, equals `tip_velocity` at the free end, and nothing moves on the clamp side.
#[test]
fn cantilever_mode_is_the_clamped_free_first_mode() {
    use gearsph::case::CantileverMode;
    let kl = CantileverMode::KL;
    assert!((kl.cos() * kl.cosh() + 1.0).abs() < 1e-12);
    let m = CantileverMode {
        root_x: 0.1,
        length: 0.2,
        tip_velocity: 0.57,
    };
    assert_eq!(m.velocity_y(0.05), 0.0);
    assert!(m.velocity_y(0.1).abs() < 1e-15);
    assert!(
        m.velocity_y(0.1 + 1e-4).abs() < 1e-6 * 0.57,
        "zero slope at the clamp"
    );
    assert!((m.velocity_y(0.3) - 0.57).abs() < 1e-12);
    // The mode rises monotonically from the clamp to the tip.
    let v: Vec<f64> = (0..=20)
        .map(|k| m.velocity_y(0.1 + 0.01 * k as f64))
        .collect();
    assert!(v.windows(2).all(|w| w[1] > w[0]));
}

/// `gear_pair.rim` does not shape gears that are both on their axes (each goes from its bore to its tips): a
/// rim set there is said to be unused; on the held-rim pair it is used and nothing is said.
#[test]
fn a_rim_with_both_gears_on_their_axes_is_warned_unused() {
    let axes = gearsph::case::embedded::get("gears-on-axes").unwrap().text;
    let set = |text: &str, o: &[&str]| {
        let o: Vec<String> = o.iter().map(|s| s.to_string()).collect();
        Case::from_toml(text, "case", &o).unwrap().warnings()
    };
    let warned = set(axes, &["gear_pair.rim=2.0"]);
    assert!(
        warned
            .iter()
            .any(|w| w.starts_with("gear_pair.rim = 2") && w.contains("not used")),
        "{warned:?}"
    );
    assert!(set(axes, &[]).iter().all(|w| !w.contains("gear_pair.rim")));
    let paper = gearsph::case::embedded::get("paper-240rpm").unwrap().text;
    assert!(set(paper, &["gear_pair.rim=2.0"])
        .iter()
        .all(|w| !w.contains("gear_pair.rim")));
}
