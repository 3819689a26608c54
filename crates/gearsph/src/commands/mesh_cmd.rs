//! `gearsph mesh`: loaded tooth contact analysis through one mesh cycle ([`crate::mesh`]).

use crate::case::load_case;
use crate::commands::gear_cmd::parse_line_load;
use crate::mesh::outputs::{summary, write_figures, write_mesh_csv};
use crate::mesh::{run_mesh, MeshLoad, MeshOptions};
use crate::output::write_atomic;
use crate::{AppError, AppResult};
use sph::statics::TangentMode;
use std::path::PathBuf;

/// Arguments of `gearsph mesh`.
#[derive(Debug, clap::Args)]
pub struct MeshArgs {
    /// Case file or embedded case name (its [gear_pair] and discretisation); default: the paper's pair.
    pub case: Option<PathBuf>,
    /// Line load F_t / b at the pinion's reference circle: N/m, or with a unit (`200N/mm`).
    #[arg(long = "line-load", value_name = "W", value_parser = parse_line_load, allow_negative_numbers = true,
          conflicts_with = "torque", required_unless_present = "torque")]
    pub line_load: Option<f64>,
    /// Pinion torque for the case's face width, N m.
    #[arg(long, value_name = "T", value_parser = parse_torque, allow_negative_numbers = true)]
    pub torque: Option<f64>,
    /// Roll positions over one base pitch.
    #[arg(long, default_value_t = 24, value_parser = parse_positions)]
    pub positions: usize,
    /// Output directory (default: out/<case stem>-mesh).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a case key (dotted path = TOML value); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Overwrite an existing output directory.
    #[arg(long)]
    pub force: bool,
    /// Most Newton iterations per equilibrium.
    #[arg(long = "max-iterations", default_value_t = 50)]
    pub max_iterations: usize,
    /// Assemble the whole tangent stiffness by finite differences of the full forces whenever the contact
    /// changes, instead of the bodies' tangent once and the contact's block apart: the reference method, some
    /// 30 times slower; the equilibrium is the same within the residual tolerance.
    #[arg(long = "full-tangent")]
    pub full_tangent: bool,
}

fn parse_torque(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!(
            "--torque {text}: must be a positive, finite pinion torque in N m"
        )),
    }
}

fn parse_positions(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=1000).contains(&n) => Ok(n),
        _ => Err(format!(
            "--positions {text}: must be a whole number of roll positions from 1 to 1000"
        )),
    }
}

/// The ISO 6336 values of the pair at the analysis' line load and the comparison with the analysis.
fn iso_comparison(
    result: &crate::mesh::MeshResult,
    youngs_modulus: f64,
    poisson_ratio: f64,
) -> AppResult<serde_json::Value> {
    let material = gear::iso6336::IsoMaterial {
        youngs_modulus,
        poisson_ratio,
    };
    let r = gear::iso6336::rating(&result.gear.pair, result.line_load, material)
        .map_err(|e| AppError::gear("gear_pair", e))?;
    let peak = |k: usize| {
        result
            .points
            .iter()
            .map(|p| p.root_stress[k])
            .fold(0.0, f64::max)
    };
    Ok(serde_json::json!({
        "iso": {
            "c_th_n_per_mm_um": r.c_th_n_per_mm_um(),
            "c_prime_n_per_mm_um": r.c_prime_n_per_mm_um(),
            "c_gamma_alpha_n_per_mm_um": r.c_gamma_alpha_n_per_mm_um(),
            // ISO's c_gamma_alpha without C_M, its measured-over-theory factor, which no elastic model holds.
            "c_gamma_alpha_over_c_m_n_per_mm_um":
                r.c_gamma_alpha_n_per_mm_um() / gear::iso6336::THEORY_CORRECTION_FACTOR,
            "sigma_f0_driver_pa": r.sigma_f0_driver,
            "sigma_f0_driven_pa": r.sigma_f0_driven,
            "sigma_h0_pa": r.sigma_h0,
        },
        "comparison": {
            "mean_mesh_stiffness_over_c_gamma_alpha": result.mean_stiffness() / r.c_gamma_alpha,
            "mean_mesh_stiffness_over_c_gamma_alpha_over_c_m": result.mean_stiffness()
                * gear::iso6336::THEORY_CORRECTION_FACTOR
                / r.c_gamma_alpha,
            "double_contact_fraction_minus_eps_alpha_minus_1":
                result.double_contact_fraction() - (r.contact_ratio - 1.0),
            "peak_driver_root_stress_over_sigma_f0": peak(0) / r.sigma_f0_driver,
            "peak_driven_root_stress_over_sigma_f0": peak(1) / r.sigma_f0_driven,
        },
    }))
}

/// The potential-energy model's mesh stiffness (`gear::mesh_stiffness`: bodies held at `held_radii`, where the
/// hub rings end, and the contact flattened under the analysis' normal load) at every position of the analysis,
/// and the comparison: means over the positions, and the single-pair stiffness at the position nearest the pitch
/// point in single contact (as `summary.json`'s `single_pair_stiffness_n_per_m2`).
fn potential_energy_comparison(
    result: &crate::mesh::MeshResult,
    held_radii: [f64; 2],
    youngs_modulus: f64,
    poisson_ratio: f64,
) -> AppResult<serde_json::Value> {
    use gear::mesh_stiffness::{fillet_foundations, mesh_stiffness, MeshStiffnessParams};
    let pair = &result.gear.pair;
    // The torque W r_1 on the driver's hub is carried along the line of action at r_b1.
    let normal_load =
        result.line_load * pair.driver().reference_radius() / pair.driver().base_radius();
    let params = MeshStiffnessParams::new(youngs_modulus, poisson_ratio, held_radii, normal_load);
    let gear_error = |e| AppError::gear("gear_pair", e);
    let model: Vec<f64> = result
        .points
        .iter()
        .map(|p| mesh_stiffness(pair, p.roll_angle, &params).map(|m| m.k_mesh))
        .collect::<Result<_, _>>()
        .map_err(gear_error)?;
    let foundations = fillet_foundations(pair, &params).map_err(gear_error)?;
    let mean = model.iter().sum::<f64>() / model.len() as f64;
    let pitch_roll = pair.working_pressure_angle().tan();
    let single = (0..model.len())
        .filter(|&k| result.points[k].pairs_in_contact == 1)
        .min_by(|&a, &b| {
            let off = |k: usize| (result.points[k].roll_angle - pitch_roll).abs();
            off(a).total_cmp(&off(b))
        });
    let sph_single = single.map(|k| result.points[k].mesh_stiffness);
    let model_single = single.map(|k| model[k]);
    Ok(serde_json::json!({
        "held_radii_m": held_radii,
        "normal_line_load_n_per_m": normal_load,
        // Sainsot's fit covers 1.4 <= h_f <= 7 and 0.01 <= theta_f <= 0.12: outside, the foundation's
        // coefficients are extrapolated.
        "fillet_extrapolated": [!foundations[0].within_fit, !foundations[1].within_fit],
        "mean_mesh_stiffness_n_per_m2": mean,
        "single_pair_stiffness_n_per_m2": model_single,
        "mesh_stiffness_n_per_m2": model,
        "mean_over_model": result.mean_stiffness() / mean,
        "single_pair_over_model": sph_single.zip(model_single).map(|(s, m)| s / m),
    }))
}

fn progress(done: usize, total: usize) {
    let width = 30;
    let filled = width * done / total;
    eprint!(
        "\rmesh: [{}{}] {done}/{total} positions",
        "#".repeat(filled),
        "-".repeat(width - filled)
    );
    if done == total {
        eprintln!();
    }
}

/// What a finished mesh analysis wrote: its directory, its summary.json, and the analysis itself.
pub struct MeshStudy {
    /// The output directory (mesh.csv, summary.json, figures).
    pub out: PathBuf,
    /// The contents of summary.json.
    pub summary: serde_json::Value,
    /// The analysis.
    pub result: crate::mesh::MeshResult,
}

/// Runs the analysis of `a` (its thread count aside) and writes its outputs; `progress(done, total)` is told of
/// each position solved.
pub fn mesh_study(a: &MeshArgs, progress: Option<fn(usize, usize)>) -> AppResult<MeshStudy> {
    let (case, stem) = load_case(a.case.as_deref(), &a.set)?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{stem}-mesh")));
    mesh_case(&case, a, &out, progress)
}

/// Runs the analysis of `case` with the load and options of `a` into `out`.
pub fn mesh_case(
    case: &crate::case::Case,
    a: &MeshArgs,
    out: &std::path::Path,
    progress: Option<fn(usize, usize)>,
) -> AppResult<MeshStudy> {
    let load = match (a.line_load, a.torque) {
        (Some(w), _) => MeshLoad::LineLoad(w),
        (None, Some(t)) => MeshLoad::Torque(t),
        (None, None) => {
            return Err(AppError::bad_input(
                "give the load: --line-load W or --torque T",
            ))
        }
    };
    crate::output::prepare_dir(out, a.force)?;
    let opts = MeshOptions {
        load,
        positions: a.positions,
        roll_angles: None,
        max_iterations: a.max_iterations,
        progress,
        tangent: if a.full_tangent {
            TangentMode::Full
        } else {
            TangentMode::Split
        },
    };
    let result = run_mesh(case, &opts)?;
    write_mesh_csv(&result, out)?;
    let material = case
        .gear_pair
        .as_ref()
        .and_then(|gp| case.material(&gp.material))
        .map(|m| m.elastic())
        .ok_or_else(|| AppError::bad_input("gear_pair.material: no such material"))?;
    let mut extra = iso_comparison(&result, material.youngs_modulus, material.poisson_ratio)?;
    // The hub rings reach hold_depth spacings beyond the bores: that is where the solver holds the bodies.
    let (bore, hold) = case.gear_pair.as_ref().map_or((0.0, 0.0), |gp| {
        (gp.bore, gp.hold_depth * case.discretization.spacing)
    });
    let pair = &result.gear.pair;
    let held_radii = [
        bore * pair.driver().reference_radius() + hold,
        bore * pair.driven().reference_radius() + hold,
    ];
    extra["potential_energy"] = potential_energy_comparison(
        &result,
        held_radii,
        material.youngs_modulus,
        material.poisson_ratio,
    )?;
    let summary = summary(&result, extra);
    let text =
        serde_json::to_string_pretty(&summary).map_err(|e| AppError::bad_input(e.to_string()))?;
    write_atomic(&out.join("summary.json"), text.as_bytes())?;
    write_figures(&result, out)?;
    Ok(MeshStudy {
        out: out.to_path_buf(),
        summary,
        result,
    })
}

/// Runs the analysis and writes its outputs.
pub fn mesh_command(a: &MeshArgs) -> AppResult<()> {
    crate::threads::in_pool(a.threads, || mesh_in_pool(a))
}

fn mesh_in_pool(a: &MeshArgs) -> AppResult<()> {
    let study = mesh_study(a, Some(progress))?;
    let result = &study.result;
    println!(
        "{}: {} positions, {} particles each, mean mesh stiffness {:.3} N/(mm um), in {:.1} s",
        study.out.display(),
        result.points.len(),
        result.particles,
        1e-9 * result.mean_stiffness(),
        result.wall_time
    );
    Ok(())
}
