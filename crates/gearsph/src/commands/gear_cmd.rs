//! `gearsph gear` and `gearsph pair`: a gear's or a pair's ISO 21771 data, as a table in mm or as JSON (SI), a
//! pair's ISO 6336 rating numbers at a line load, and exports of a gear's outline (SVG, CSV) or particles (PDB, VTU).

use crate::vtk::{write_vtu, Field, FieldData};
use crate::{AppError, AppResult};
use gear::export::{outline_svg, write_outline_csv, write_pdb};
use gear::iso6336::{rating, IsoMaterial, IsoRating};
use gear::{BasicRack, Gear, GearPair, GearSpec, PairSpec, Pose, Teeth};
use serde_json::{json, Value};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Rows of held particles written for the rim cut of an exported particle model, in particle spacings.
const EXPORT_HOLD_LAYERS: f64 = 3.0;
/// Default particle spacing of an export, in modules (0.2 mm at m = 4 mm, the case files' default).
const EXPORT_SPACING_MODULES: f64 = 0.05;

/// Parses a length: metres (`0.004`), or a number with the unit `mm` or `m` (`4mm`, `0.004 m`).
pub fn parse_length(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let (number, scale) = if let Some(v) = t.strip_suffix("mm") {
        (v, 1e-3)
    } else if let Some(v) = t.strip_suffix('m') {
        (v, 1.0)
    } else {
        (t, 1.0)
    };
    match number.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v * scale),
        _ => Err(format!(
            "'{text}' is not a length: give metres (0.004) or a number with mm or m (4mm)"
        )),
    }
}

/// Parses a line load F_t / b: N/m (`2e5`), or a number with the unit `N/mm` or `N/m` (`200N/mm`, `2e5 N/m`),
/// finite and above 0.
pub fn parse_line_load(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let (number, scale) = if let Some(v) = t.strip_suffix("N/mm") {
        (v, 1e3)
    } else if let Some(v) = t.strip_suffix("N/m") {
        (v, 1.0)
    } else {
        (t, 1.0)
    };
    match number.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 && (v * scale).is_finite() => Ok(v * scale),
        _ => Err(format!(
            "'{text}' is not a line load: give a finite number above 0, in N/m (2e5) or with the unit N/mm or \
             N/m (200N/mm, 2e5N/m)"
        )),
    }
}

/// Parses `all` or a number of teeth K for `--teeth-modelled`.
fn parse_teeth(text: &str) -> Result<Teeth, String> {
    if text.trim().eq_ignore_ascii_case("all") {
        return Ok(Teeth::All);
    }
    match text.trim().parse::<u32>() {
        Ok(k) if k >= 1 => Ok(Teeth::Sector(k)),
        _ => Err(format!(
            "'{text}' is neither all nor a number of teeth (1 or more)"
        )),
    }
}

/// Arguments of `gearsph gear`.
#[derive(Debug, clap::Args)]
pub struct GearArgs {
    /// Module m: metres, or with a unit (4mm).
    #[arg(long, value_parser = parse_length, allow_negative_numbers = true)]
    pub module: f64,
    /// Number of teeth z.
    #[arg(long)]
    pub teeth: u32,
    /// Pressure angle at the reference circle, degrees.
    #[arg(
        long = "pressure-angle-deg",
        default_value_t = 20.0,
        allow_negative_numbers = true
    )]
    pub pressure_angle_deg: f64,
    /// Profile shift coefficient x.
    #[arg(
        long = "profile-shift",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub profile_shift: f64,
    /// The basic rack that cuts the teeth.
    #[command(flatten)]
    pub rack: RackArgs,
    /// Print JSON (SI units) instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write the outline (.svg, .csv) or the particles (.pdb, .vtu) to this file.
    #[arg(long, value_name = "FILE")]
    pub export: Option<PathBuf>,
    /// Particle spacing of a .pdb/.vtu export: metres, or with a unit (default 0.05 modules).
    #[arg(long, value_parser = parse_length, allow_negative_numbers = true)]
    pub spacing: Option<f64>,
    /// Teeth exported: all, or K teeth around tooth 0.
    #[arg(long = "teeth-modelled", value_name = "all|K", default_value = "all", value_parser = parse_teeth)]
    pub teeth_modelled: Teeth,
    /// Rim depth below the root circle, modules.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub rim: f64,
}

/// The basic rack (ISO 53 profile A by default), shared by `gear` and `pair`.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct RackArgs {
    /// Basic rack addendum h_aP*, modules.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub addendum: f64,
    /// Basic rack dedendum h_fP*, modules.
    #[arg(long, default_value_t = 1.25, allow_negative_numbers = true)]
    pub dedendum: f64,
    /// Basic rack root fillet radius rho_fP*, modules.
    #[arg(
        long = "root-radius",
        default_value_t = 0.38,
        allow_negative_numbers = true
    )]
    pub root_radius: f64,
}

impl RackArgs {
    /// The rack in the geometry crate's terms.
    pub fn rack(&self) -> BasicRack {
        BasicRack {
            addendum: self.addendum,
            dedendum: self.dedendum,
            root_radius: self.root_radius,
        }
    }
}

/// Arguments of `gearsph pair`.
#[derive(Debug, clap::Args)]
pub struct PairArgs {
    /// Module m of both gears: metres, or with a unit (4mm).
    #[arg(long, value_parser = parse_length, allow_negative_numbers = true)]
    pub module: f64,
    /// Numbers of teeth of the driver and the driven gear.
    #[arg(long, num_args = 2, value_names = ["Z1", "Z2"], required = true)]
    pub teeth: Vec<u32>,
    /// Profile shift coefficients of the driver and the driven gear.
    #[arg(long = "profile-shift", num_args = 2, value_names = ["X1", "X2"], allow_negative_numbers = true)]
    pub profile_shift: Option<Vec<f64>>,
    /// Pressure angle at the reference circle, degrees.
    #[arg(
        long = "pressure-angle-deg",
        default_value_t = 20.0,
        allow_negative_numbers = true
    )]
    pub pressure_angle_deg: f64,
    /// The basic rack that cuts the teeth.
    #[command(flatten)]
    pub rack: RackArgs,
    /// Centre distance: metres, or with a unit (default: the zero-backlash distance).
    #[arg(long = "center-distance", value_parser = parse_length, allow_negative_numbers = true)]
    pub center_distance: Option<f64>,
    /// Circumferential backlash at the working pitch circle, made by thinning the teeth: metres, or with a unit.
    #[arg(long, value_parser = parse_length, default_value = "0", allow_negative_numbers = true)]
    pub backlash: f64,
    /// Rate the pair by ISO 6336 at this line load F_t K_A / b (at the reference circle): N/m, or with a unit
    /// (200N/mm, 2e5N/m).
    #[arg(long = "line-load", value_name = "W", value_parser = parse_line_load, allow_hyphen_values = true)]
    pub line_load: Option<f64>,
    /// Young's modulus of both gears for the ISO 6336 rating, Pa (steel by default).
    #[arg(long = "youngs-modulus", value_name = "PA", default_value_t = IsoMaterial::STEEL.youngs_modulus,
          allow_negative_numbers = true, requires = "line_load")]
    pub youngs_modulus: f64,
    /// Poisson's ratio of both gears for the ISO 6336 rating (steel by default).
    #[arg(long = "poisson-ratio", default_value_t = IsoMaterial::STEEL.poisson_ratio,
          allow_negative_numbers = true, requires = "line_load")]
    pub poisson_ratio: f64,
    /// Print JSON (SI units) instead of a table.
    #[arg(long)]
    pub json: bool,
}

fn make_gear(module: f64, teeth: u32, alpha_deg: f64, x: f64, rack: BasicRack) -> AppResult<Gear> {
    let spec = GearSpec {
        module,
        teeth,
        pressure_angle: alpha_deg.to_radians(),
        profile_shift: x,
        rack,
    };
    Ok(Gear::new(spec)?)
}

/// The JSON object of one gear (SI units; keys of docs/architecture.md, "Command line").
pub fn gear_json(g: &Gear) -> Value {
    let rack = g.spec().rack;
    json!({
        "module_m": g.module(),
        "teeth": g.teeth(),
        "pressure_angle_deg": g.pressure_angle().to_degrees(),
        "profile_shift": g.profile_shift(),
        "basic_rack": { "addendum": rack.addendum, "dedendum": rack.dedendum, "root_radius": rack.root_radius },
        "reference_radius_m": g.reference_radius(),
        "base_radius_m": g.base_radius(),
        "tip_radius_m": g.tip_radius(),
        "root_radius_m": g.root_radius(),
        "form_radius_m": g.form_radius(),
        "base_pitch_m": g.base_pitch(),
        "tooth_thickness_reference_m": g.tooth_thickness_reference(),
        "tooth_thickness_tip_m": g.tip_thickness(),
        "thickness_allowance_m": g.thickness_allowance(),
        "undercut": g.is_undercut(),
        "undercut_limit_teeth": g.undercut_limit_teeth(),
    })
}

/// The JSON object of a pair (SI units; keys of docs/architecture.md, "Command line", and the case's `summary.json`).
pub fn pair_json(p: &GearPair) -> Value {
    let (rw1, rw2) = p.working_pitch_radii();
    let (lo, hi) = p.roll_angle_range();
    let loa = p.line_of_action();
    json!({
        "center_distance_m": p.centre_distance(),
        "zero_backlash_center_distance_m": p.zero_backlash_centre_distance(),
        "working_pressure_angle_deg": p.working_pressure_angle().to_degrees(),
        "contact_ratio": p.contact_ratio(),
        "backlash_m": p.backlash(),
        "driver_working_pitch_radius_m": rw1,
        "driven_working_pitch_radius_m": rw2,
        "path_of_contact_m": (loa.end[0] - loa.start[0]).hypot(loa.end[1] - loa.start[1]),
        "roll_angle_start_deg": lo.to_degrees(),
        "roll_angle_end_deg": hi.to_degrees(),
        "driver": gear_json(p.driver()),
        "driven": gear_json(p.driven()),
    })
}

/// The `iso` object of `pair --json --line-load`: ISO 6336 numbers, SI units except the stiffness, which is in the
/// standard's N/(mm um) (keys of docs/architecture.md, "Command line").
pub fn iso_json(r: &IsoRating, material: &IsoMaterial) -> Value {
    json!({
        "line_load_n_per_m": r.line_load,
        "youngs_modulus_pa": material.youngs_modulus,
        "poisson_ratio": material.poisson_ratio,
        "contact_ratio": r.contact_ratio,
        "q_prime_extrapolated": r.q_prime_extrapolated,
        "c_th_n_per_mm_um": r.c_th_n_per_mm_um(),
        "c_b": r.c_b,
        "low_load_factor": r.low_load_factor,
        "c_prime_n_per_mm_um": r.c_prime_n_per_mm_um(),
        "c_gamma_alpha_n_per_mm_um": r.c_gamma_alpha_n_per_mm_um(),
        "y_f_driver": r.driver.y_f,
        "y_s_driver": r.driver.y_s,
        "y_f_driven": r.driven.y_f,
        "y_s_driven": r.driven.y_s,
        "sigma_f0_driver_pa": r.sigma_f0_driver,
        "sigma_f0_driven_pa": r.sigma_f0_driven,
        "z_h": r.z_h,
        "z_e_sqrt_pa": r.z_e,
        "z_eps": r.z_eps,
        "sigma_h0_pa": r.sigma_h0,
    })
}

/// Rows of the ISO 6336 table (stiffness in N/(mm um), stresses in MPa).
fn iso_rows(r: &IsoRating) -> Vec<(String, String, &'static str)> {
    let f4 = |v: f64| format!("{v:.4}");
    let mpa = |v: f64| format!("{:.3}", v / 1e6);
    let mut rows: Vec<(String, String, &'static str)> = vec![
        (
            "line load F_t/b".into(),
            format!("{:.3}", r.line_load / 1e3),
            "N/mm",
        ),
        (
            "theoretical stiffness c'_th".into(),
            f4(r.c_th_n_per_mm_um()),
            "N/(mm um)",
        ),
        ("basic rack factor C_B".into(), f4(r.c_b), ""),
        ("low-load factor".into(), f4(r.low_load_factor), ""),
        (
            "single stiffness c'".into(),
            f4(r.c_prime_n_per_mm_um()),
            "N/(mm um)",
        ),
        (
            "mesh stiffness c_gamma_alpha".into(),
            f4(r.c_gamma_alpha_n_per_mm_um()),
            "N/(mm um)",
        ),
    ];
    for (name, f, sigma) in [
        ("driver", &r.driver, r.sigma_f0_driver),
        ("driven", &r.driven, r.sigma_f0_driven),
    ] {
        rows.push((format!("{name} form factor Y_F"), f4(f.y_f), ""));
        rows.push((format!("{name} stress correction Y_S"), f4(f.y_s), ""));
        rows.push((format!("{name} root stress sigma_F0"), mpa(sigma), "MPa"));
    }
    rows.extend([
        ("zone factor Z_H".to_string(), f4(r.z_h), ""),
        (
            "elasticity factor Z_E".to_string(),
            format!("{:.3}", r.z_e / 1e3),
            "sqrt(MPa)",
        ),
        ("contact ratio factor Z_eps".to_string(), f4(r.z_eps), ""),
        (
            "contact stress sigma_H0".to_string(),
            mpa(r.sigma_h0),
            "MPa",
        ),
    ]);
    if r.q_prime_extrapolated {
        rows.push(("q' (fitted for x1 >= x2)".into(), "extrapolated".into(), ""));
    }
    rows
}

/// Rows of the human-readable table: label, value, unit.
fn gear_rows(g: &Gear) -> Vec<(String, String, &'static str)> {
    let mm = |v: f64| format!("{:.4}", v * 1e3);
    vec![
        ("module m".into(), mm(g.module()), "mm"),
        ("teeth z".into(), g.teeth().to_string(), ""),
        (
            "pressure angle".into(),
            format!("{:.4}", g.pressure_angle().to_degrees()),
            "deg",
        ),
        (
            "profile shift x".into(),
            format!("{:.4}", g.profile_shift()),
            "",
        ),
        (
            "reference diameter d".into(),
            mm(2.0 * g.reference_radius()),
            "mm",
        ),
        ("base diameter d_b".into(), mm(2.0 * g.base_radius()), "mm"),
        ("tip diameter d_a".into(), mm(2.0 * g.tip_radius()), "mm"),
        ("root diameter d_f".into(), mm(2.0 * g.root_radius()), "mm"),
        ("form diameter d_Ff".into(), mm(2.0 * g.form_radius()), "mm"),
        ("base pitch p_b".into(), mm(g.base_pitch()), "mm"),
        (
            "tooth thickness s".into(),
            mm(g.tooth_thickness_reference()),
            "mm",
        ),
        ("tip thickness s_a".into(), mm(g.tip_thickness()), "mm"),
        (
            "undercut".into(),
            if g.is_undercut() { "yes" } else { "no" }.into(),
            "",
        ),
    ]
}

fn print_table(title: &str, rows: &[(String, String, &'static str)]) {
    let wl = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    let wv = rows.iter().map(|r| r.1.len()).max().unwrap_or(0);
    println!("{title}");
    for (label, value, unit) in rows {
        println!("  {label:<wl$}  {value:>wv$} {unit}");
    }
}

fn print_json(v: &Value) -> AppResult<()> {
    let text = serde_json::to_string_pretty(v)
        .map_err(|e| AppError::bad_input(format!("JSON output: {e}")))?;
    println!("{text}");
    Ok(())
}

/// The gear of `args`, with its `--export` written if given.
fn gear_and_export(args: &GearArgs) -> AppResult<Gear> {
    let rack = args.rack.rack();
    let g = make_gear(
        args.module,
        args.teeth,
        args.pressure_angle_deg,
        args.profile_shift,
        rack,
    )?;
    let export = match &args.export {
        Some(path) => Some((path.clone(), export_kind(path)?)),
        None => None,
    };
    if let Some((path, kind)) = export {
        let note = write_export(&g, args, &path, kind)?;
        eprintln!("wrote {} ({note})", path.display());
    }
    Ok(g)
}

/// What `gearsph gear --json` prints (and writes `--export` if given).
pub fn gear_data(args: &GearArgs) -> AppResult<Value> {
    Ok(gear_json(&gear_and_export(args)?))
}

/// `gearsph gear`: prints a gear's data, and writes `--export` if given.
pub fn gear_command(args: &GearArgs) -> AppResult<()> {
    let g = gear_and_export(args)?;
    if args.json {
        print_json(&gear_json(&g))
    } else {
        print_table("gear (ISO 21771)", &gear_rows(&g));
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ExportKind {
    Svg,
    Csv,
    Pdb,
    Vtu,
}

fn export_kind(path: &Path) -> AppResult<ExportKind> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("svg") => Ok(ExportKind::Svg),
        Some("csv") => Ok(ExportKind::Csv),
        Some("pdb") => Ok(ExportKind::Pdb),
        Some("vtu") => Ok(ExportKind::Vtu),
        _ => Err(AppError::bad_input(format!(
            "--export = {}: unknown file type; allowed extensions: .svg, .csv (outline), .pdb, .vtu (particles)",
            path.display()
        ))),
    }
}

fn create(path: &Path) -> AppResult<std::io::BufWriter<std::fs::File>> {
    std::fs::File::create(path)
        .map(std::io::BufWriter::new)
        .map_err(|e| AppError::io(path, e))
}

fn write_export(g: &Gear, args: &GearArgs, path: &Path, kind: ExportKind) -> AppResult<String> {
    if !(args.rim.is_finite() && args.rim > 0.0) {
        return Err(AppError::bad_input(format!(
            "--rim = {}: the rim depth must be above 0 (modules)",
            args.rim
        )));
    }
    let rim = args.rim * g.module();
    match kind {
        ExportKind::Svg | ExportKind::Csv => {
            let outline = g.outline(args.teeth_modelled, rim)?;
            let mut w = create(path)?;
            let written = if kind == ExportKind::Svg {
                w.write_all(outline_svg(g, &outline).as_bytes())
            } else {
                write_outline_csv(&mut w, &outline)
            };
            written
                .and_then(|_| w.flush())
                .map_err(|e| AppError::io(path, e))?;
            Ok(format!("outline, {} vertices", outline.outer.len()))
        }
        ExportKind::Pdb | ExportKind::Vtu => {
            let dx = args.spacing.unwrap_or(EXPORT_SPACING_MODULES * g.module());
            let hold = (EXPORT_HOLD_LAYERS * dx).min(rim);
            let p = g.particles(args.teeth_modelled, rim, hold, dx, &Pose::default())?;
            let points: Vec<[f64; 3]> = p.positions.iter().map(|q| [q[0], q[1], 0.0]).collect();
            if kind == ExportKind::Pdb {
                let title = format!(
                    "gear m = {} mm, z = {}, x = {}",
                    g.module() * 1e3,
                    g.teeth(),
                    g.profile_shift()
                );
                let mut w = create(path)?;
                write_pdb(&mut w, &title, &points, &p.region, &p.on_surface)
                    .and_then(|_| w.flush())
                    .map_err(|e| AppError::io(path, e))?;
            } else {
                let region: Vec<i32> = p.region.iter().map(|r| r.code()).collect();
                let surface: Vec<u8> = p.on_surface.iter().map(|&s| u8::from(s)).collect();
                write_vtu(
                    path,
                    &points,
                    &[
                        Field {
                            name: "region",
                            components: 1,
                            data: FieldData::I32(&region),
                        },
                        Field {
                            name: "surface",
                            components: 1,
                            data: FieldData::U8(&surface),
                        },
                    ],
                )?;
            }
            Ok(format!(
                "{} particles, spacing {} mm",
                p.positions.len(),
                dx * 1e3
            ))
        }
    }
}

/// The pair of `args`, and its ISO 6336 rating when `--line-load` is given.
fn pair_and_rating(args: &PairArgs) -> AppResult<(GearPair, Option<IsoRating>, IsoMaterial)> {
    let rack = args.rack.rack();
    let x = args.profile_shift.clone().unwrap_or_else(|| vec![0.0, 0.0]);
    let driver = make_gear(
        args.module,
        args.teeth[0],
        args.pressure_angle_deg,
        x[0],
        rack,
    )
    .map_err(|e| AppError::bad_input(format!("driver: {e}")))?;
    let driven = make_gear(
        args.module,
        args.teeth[1],
        args.pressure_angle_deg,
        x[1],
        rack,
    )
    .map_err(|e| AppError::bad_input(format!("driven: {e}")))?;
    let spec = PairSpec {
        centre_distance: args.center_distance,
        backlash: args.backlash,
    };
    let p = GearPair::new(driver, driven, spec)?;
    let material = IsoMaterial {
        youngs_modulus: args.youngs_modulus,
        poisson_ratio: args.poisson_ratio,
    };
    let iso = match args.line_load {
        Some(w) => Some(rating(&p, w, material).map_err(|e| AppError::gear("ISO 6336 rating", e))?),
        None => None,
    };
    Ok((p, iso, material))
}

/// What `gearsph pair --json` prints.
pub fn pair_data(args: &PairArgs) -> AppResult<Value> {
    let (p, iso, material) = pair_and_rating(args)?;
    let mut v = pair_json(&p);
    if let Some(r) = &iso {
        v["iso"] = iso_json(r, &material);
    }
    Ok(v)
}

/// `gearsph pair`: prints the data of two gears in mesh.
pub fn pair_command(args: &PairArgs) -> AppResult<()> {
    if args.json {
        return print_json(&pair_data(args)?);
    }
    let (p, iso, _) = pair_and_rating(args)?;
    let (rw1, rw2) = p.working_pitch_radii();
    let mm = |v: f64| format!("{:.4}", v * 1e3);
    let mut rows: Vec<(String, String, &'static str)> = vec![
        ("center distance a_w".into(), mm(p.centre_distance()), "mm"),
        (
            "zero-backlash center distance".into(),
            mm(p.zero_backlash_centre_distance()),
            "mm",
        ),
        (
            "working pressure angle".into(),
            format!("{:.4}", p.working_pressure_angle().to_degrees()),
            "deg",
        ),
        (
            "contact ratio eps_alpha".into(),
            format!("{:.4}", p.contact_ratio()),
            "",
        ),
        ("backlash j".into(), mm(p.backlash()), "mm"),
        ("driver working pitch d_w1".into(), mm(2.0 * rw1), "mm"),
        ("driven working pitch d_w2".into(), mm(2.0 * rw2), "mm"),
    ];
    for (name, g) in [("driver", p.driver()), ("driven", p.driven())] {
        rows.extend(
            gear_rows(g)
                .into_iter()
                .map(|(l, v, u)| (format!("{name} {l}"), v, u)),
        );
    }
    print_table("gear pair (ISO 21771)", &rows);
    if let Some(r) = &iso {
        print_table(
            "ISO 6336 nominal values (per unit face width)",
            &iso_rows(r),
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_take_metres_or_a_unit() {
        assert_eq!(parse_length("0.004"), Ok(0.004));
        assert!((parse_length("4mm").unwrap() - 0.004).abs() < 1e-18);
        assert!((parse_length("4 mm").unwrap() - 0.004).abs() < 1e-18);
        assert_eq!(parse_length("0.004m"), Ok(0.004));
        assert!(parse_length("4cm").is_err());
        assert!(parse_length("inf").is_err());
    }

    #[test]
    fn line_loads_take_newtons_per_metre_or_a_unit() {
        assert_eq!(parse_line_load("2e5"), Ok(2e5));
        assert_eq!(parse_line_load("2e5N/m"), Ok(2e5));
        assert_eq!(parse_line_load("200N/mm"), Ok(2e5));
        assert_eq!(parse_line_load(" 200 N/mm "), Ok(2e5));
        for bad in [
            "0",
            "-200N/mm",
            "NaN",
            "inf",
            "1e400",
            "1e306N/mm",
            "200kN/m",
            "",
            "N/mm",
        ] {
            let e = parse_line_load(bad).unwrap_err();
            assert!(e.contains(bad.trim()) && e.contains("N/mm"), "{bad}: {e}");
        }
    }

    #[test]
    fn teeth_modelled_is_all_or_a_count() {
        assert_eq!(parse_teeth("all"), Ok(Teeth::All));
        assert_eq!(parse_teeth("3"), Ok(Teeth::Sector(3)));
        assert!(parse_teeth("0").is_err());
    }
}
