//! `gearsph gear` and `gearsph pair`: JSON values, refusals with exit code 2, exports that parse.

mod common;

use common::{run_bin, run_lib};

use std::path::PathBuf;

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = run_bin(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}: {out}"))
}

fn close(v: &serde_json::Value, key: &str, want: f64, rel: f64) {
    let got = v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"));
    assert!(
        ((got - want) / want).abs() <= rel,
        "{key}: got {got}, want {want}"
    );
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gearsph-gear-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn gear_json_has_the_iso_values() {
    let v = json(&["gear", "--module", "4mm", "--teeth", "21", "--json"]);
    close(&v, "module_m", 4e-3, 1e-15);
    assert_eq!(v["teeth"], 21);
    close(&v, "pressure_angle_deg", 20.0, 1e-15);
    assert_eq!(v["profile_shift"], 0.0);
    close(&v, "reference_radius_m", 42e-3, 1e-15);
    close(&v, "base_radius_m", 39.467e-3, 1e-5);
    close(&v, "tip_radius_m", 46e-3, 1e-15);
    close(&v, "root_radius_m", 37e-3, 1e-15);
    close(&v, "form_radius_m", 79.115e-3 / 2.0, 1e-4);
    close(
        &v,
        "base_pitch_m",
        std::f64::consts::PI * 4e-3 * 20f64.to_radians().cos(),
        1e-14,
    );
    close(
        &v,
        "tooth_thickness_reference_m",
        std::f64::consts::PI * 2e-3,
        1e-14,
    );
    close(&v, "tooth_thickness_tip_m", 2.803e-3, 2e-4);
    assert_eq!(v["undercut"], false);
    let u = json(&["gear", "--module", "0.004", "--teeth", "12", "--json"]);
    assert_eq!(u["undercut"], true);
    let s = json(&[
        "gear",
        "--module",
        "0.004m",
        "--teeth",
        "21",
        "--profile-shift",
        "-0.3",
        "--json",
    ]);
    close(&s, "tip_radius_m", 42e-3 + 4e-3 * 0.7, 1e-14);
}

#[test]
fn gear_table_is_in_millimetres() {
    let (code, out, _) = run_bin(&["gear", "--module", "4mm", "--teeth", "42"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("176.0000 mm") && out.contains("157.8684 mm"),
        "{out}"
    );
}

#[test]
fn pair_json_has_the_iso_values() {
    let v = json(&["pair", "--module", "4mm", "--teeth", "21", "42", "--json"]);
    close(&v, "center_distance_m", 126e-3, 1e-14);
    close(&v, "working_pressure_angle_deg", 20.0, 1e-12);
    close(&v, "contact_ratio", 1.6460, 1e-4);
    assert!(v["backlash_m"].as_f64().unwrap().abs() < 1e-15);
    close(&v, "driver_working_pitch_radius_m", 42e-3, 1e-12);
    close(&v, "driven_working_pitch_radius_m", 84e-3, 1e-12);
    assert_eq!(v["driver"]["teeth"], 21);
    assert_eq!(v["driven"]["teeth"], 42);
    let b = json(&[
        "pair",
        "--module",
        "4mm",
        "--teeth",
        "21",
        "42",
        "--backlash",
        "0.1mm",
        "--json",
    ]);
    close(&b, "backlash_m", 1e-4, 1e-9);
    let c = json(&[
        "pair",
        "--module",
        "4mm",
        "--teeth",
        "21",
        "42",
        "--center-distance",
        "126.5mm",
        "--json",
    ]);
    assert!(c["backlash_m"].as_f64().unwrap() > 0.0);
    close(&c, "center_distance_m", 126.5e-3, 1e-14);
    let x = json(&[
        "pair",
        "--module",
        "4mm",
        "--teeth",
        "21",
        "42",
        "--profile-shift",
        "0.3",
        "-0.1",
        "--json",
    ]);
    assert!(x["center_distance_m"].as_f64().unwrap() > 126e-3);
}

#[test]
fn impossible_gears_exit_2_naming_the_parameter() {
    let cases: &[(&[&str], &str)] = &[
        (&["gear", "--module", "0", "--teeth", "21"], "module"),
        (&["gear", "--module", "-4mm", "--teeth", "21"], "module"),
        (&["gear", "--module", "4mm", "--teeth", "4"], "teeth"),
        (
            &[
                "gear",
                "--module",
                "4mm",
                "--teeth",
                "21",
                "--pressure-angle-deg",
                "5",
            ],
            "pressure_angle_deg",
        ),
        (
            &[
                "gear",
                "--module",
                "4mm",
                "--teeth",
                "21",
                "--pressure-angle-deg",
                "40",
            ],
            "pressure_angle_deg",
        ),
        (
            &[
                "gear",
                "--module",
                "4mm",
                "--teeth",
                "10",
                "--profile-shift",
                "1.5",
            ],
            "profile_shift",
        ),
        (
            &[
                "gear",
                "--module",
                "4mm",
                "--teeth",
                "21",
                "--export",
                "t.pdb",
                "--spacing",
                "1mm",
            ],
            "spacing",
        ),
        (&["gear", "--module", "4cm", "--teeth", "21"], "module"),
        (
            &[
                "pair",
                "--module",
                "4mm",
                "--teeth",
                "21",
                "42",
                "--center-distance",
                "125mm",
            ],
            "center_distance",
        ),
        (&["pair", "--module", "4mm", "--teeth", "21", "3"], "teeth"),
    ];
    for (args, name) in cases {
        let (code, _, err) = run_bin(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains(name),
            "{args:?}: stderr {err:?} does not name {name}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
    assert_eq!(run_lib(&["gear", "--module", "4mm", "--teeth", "3"]), 2);
}

#[test]
fn unknown_export_extension_exits_2_naming_file_and_extensions() {
    let path = tmp("gear.stl");
    let (code, _, err) = run_bin(&[
        "gear",
        "--module",
        "4mm",
        "--teeth",
        "21",
        "--export",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("gear.stl") && err.contains(".svg") && err.contains(".vtu"),
        "{err}"
    );
    assert!(!path.exists());
}

#[test]
fn svg_export_parses_as_xml() {
    let path = tmp("gear.svg");
    assert_eq!(
        run_lib(&[
            "gear",
            "--module",
            "4mm",
            "--teeth",
            "21",
            "--export",
            path.to_str().unwrap()
        ]),
        0
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let mut reader = quick_xml::Reader::from_str(&text);
    let (mut elements, mut texts, mut circles) = (0, 0, 0);
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(quick_xml::events::Event::Start(e)) | Ok(quick_xml::events::Event::Empty(e)) => {
                elements += 1;
                if e.name().as_ref() == b"text" {
                    texts += 1;
                }
                if e.name().as_ref() == b"circle" {
                    circles += 1;
                }
            }
            Ok(_) => {}
            Err(e) => panic!("SVG does not parse: {e}"),
        }
    }
    assert!(
        elements >= 10 && texts >= 4 && circles == 4,
        "{elements} {texts} {circles}"
    );
}

#[test]
fn csv_export_is_a_closed_simple_polygon() {
    let path = tmp("gear.csv");
    let p = path.to_str().unwrap();
    assert_eq!(
        run_lib(&[
            "gear",
            "--module",
            "4mm",
            "--teeth",
            "21",
            "--teeth-modelled",
            "3",
            "--export",
            p
        ]),
        0
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x_m,y_m"));
    let pts: Vec<[f64; 2]> = lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|s| s.parse().unwrap()).collect();
            [v[0], v[1]]
        })
        .collect();
    assert_eq!(pts.first(), pts.last());
    let open = &pts[..pts.len() - 1];
    assert!(gear::polygon::is_simple(open));
    assert!(gear::polygon::signed_area(open) > 0.0);
    // Tooth 0 on +y: the highest vertex lies near the +y axis at the tip radius.
    let top = open.iter().cloned().fold(
        [0.0, f64::NEG_INFINITY],
        |a, b| if b[1] > a[1] { b } else { a },
    );
    assert!(
        top[0].abs() < 2e-3 && (top[1] - 46e-3).abs() < 1e-6,
        "{top:?}"
    );
}

#[test]
fn particle_exports_are_written() {
    let pdb = tmp("gear.pdb");
    let args = [
        "gear",
        "--module",
        "4mm",
        "--teeth",
        "21",
        "--teeth-modelled",
        "1",
        "--spacing",
        "0.2mm",
        "--export",
    ];
    let mut a: Vec<&str> = args.to_vec();
    a.push(pdb.to_str().unwrap());
    assert_eq!(run_lib(&a), 0);
    let text = std::fs::read_to_string(&pdb).unwrap();
    let atoms = text.lines().filter(|l| l.starts_with("HETATM")).count();
    assert!(atoms > 1000, "{atoms}");
    assert!(text.lines().any(|l| l.starts_with("REMARK")));
    let vtu = tmp("gear.vtu");
    a.pop();
    a.push(vtu.to_str().unwrap());
    assert_eq!(run_lib(&a), 0);
    let bytes = std::fs::read(&vtu).unwrap();
    let head = String::from_utf8_lossy(&bytes[..bytes.len().min(4000)]);
    assert!(
        head.contains("VTKFile") && head.contains("\"region\"") && head.contains("\"surface\""),
        "{head}"
    );
    assert!(
        head.contains(&format!("NumberOfPoints=\"{atoms}\"")),
        "{head}"
    );
}
