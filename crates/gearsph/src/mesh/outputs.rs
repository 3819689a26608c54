//! What `gearsph mesh` writes: mesh.csv (one row per roll position), summary.json, and the figures of
//! transmission error, mesh stiffness, load share and root stress against the roll angle with the single and
//! double contact zones marked.

use super::MeshResult;
use crate::figures::{plot_lines, LinePlot, Series};
use crate::output::write_atomic;
use crate::AppResult;
use serde_json::{json, Value};
use std::path::Path;

/// The columns of mesh.csv.
pub const MESH_COLUMNS: [&str; 9] = [
    "roll_angle_deg",
    "transmission_error_m",
    "mesh_stiffness_n_per_m2",
    "pairs_in_contact",
    "load_share_first",
    "driver_root_stress_pa",
    "driven_root_stress_pa",
    "max_contact_pressure_pa",
    "residual",
];

/// mesh.csv.
pub fn write_mesh_csv(result: &MeshResult, dir: &Path) -> AppResult<()> {
    let mut s = MESH_COLUMNS.join(",");
    s.push('\n');
    for p in &result.points {
        let row = [
            p.roll_angle.to_degrees(),
            p.transmission_error,
            p.mesh_stiffness,
            p.pairs_in_contact as f64,
            p.load_share_first,
            p.root_stress[0],
            p.root_stress[1],
            p.max_contact_pressure,
            p.residual,
        ];
        let cells: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    write_atomic(&dir.join("mesh.csv"), s.as_bytes())
}

/// The roll angles (deg) where the double contact ends and begins again within the cycle: the reference pair
/// shares the load from the start of its contact until the preceding pair leaves, at `lo + (eps - 1) p`.
pub fn contact_zones(result: &MeshResult) -> (f64, f64, f64) {
    let pair = &result.gear.pair;
    let (lo, _) = pair.roll_angle_range();
    let pitch = std::f64::consts::TAU / pair.driver().teeth() as f64;
    let eps = pair.contact_ratio();
    (
        lo.to_degrees(),
        (lo + (eps - 1.0) * pitch).to_degrees(),
        (lo + pitch).to_degrees(),
    )
}

/// summary.json: the means, the single-pair stiffness (the position nearest the pitch point in single contact),
/// and the keys of `extra` (the ISO 6336 values and the comparison, from the caller).
pub fn summary(result: &MeshResult, extra: Value) -> Value {
    let pts = &result.points;
    let pair = &result.gear.pair;
    let pitch_roll = pair.working_pressure_angle().tan();
    let single = pts
        .iter()
        .filter(|p| p.pairs_in_contact == 1)
        .min_by(|a, b| {
            (a.roll_angle - pitch_roll)
                .abs()
                .total_cmp(&(b.roll_angle - pitch_roll).abs())
        })
        .map(|p| p.mesh_stiffness);
    let max = |f: &dyn Fn(&super::MeshPoint) -> f64| pts.iter().map(f).fold(0.0, f64::max);
    let mut s = json!({
        "positions": pts.len(),
        "particles_per_position": result.particles,
        "wall_time_s": result.wall_time,
        "line_load_n_per_m": result.line_load,
        "mean_mesh_stiffness_n_per_m2": result.mean_stiffness(),
        "single_pair_stiffness_n_per_m2": single,
        "min_mesh_stiffness_n_per_m2": pts.iter().map(|p| p.mesh_stiffness).fold(f64::INFINITY, f64::min),
        "double_contact_fraction": result.double_contact_fraction(),
        "contact_ratio": pair.contact_ratio(),
        "peak_driver_root_stress_pa": max(&|p| p.root_stress[0]),
        "peak_driven_root_stress_pa": max(&|p| p.root_stress[1]),
        "peak_contact_pressure_pa": max(&|p| p.max_contact_pressure),
        "max_residual": max(&|p| p.residual),
        "force_evaluations": pts.iter().map(|p| p.steps).sum::<u64>(),
        "cost": {
            "tangent_assemblies": result.cost.assemblies,
            "tangent_assembly_time_s": result.cost.assembly_time,
            "contact_blocks": result.cost.contact_blocks,
            "contact_block_time_s": result.cost.contact_time,
            "factorisations": result.cost.factorisations,
            "factorisation_time_s": result.cost.factor_time,
            "newton_iterations": result.cost.iterations,
            "newton_iteration_time_s": result.cost.iteration_time,
        },
    });
    if let (Some(map), Value::Object(more)) = (s.as_object_mut(), extra) {
        map.extend(more);
    }
    s
}

/// The figures, in `dir/figures`.
pub fn write_figures(result: &MeshResult, dir: &Path) -> AppResult<()> {
    let figures = dir.join("figures");
    std::fs::create_dir_all(&figures).map_err(|e| crate::AppError::io(&figures, e))?;
    let x: Vec<f64> = result
        .points
        .iter()
        .map(|p| p.roll_angle.to_degrees())
        .collect();
    let (start, double_end, end) = contact_zones(result);
    let zones = vec![
        (start, "double".to_string()),
        (double_end, "single".to_string()),
        (end, "next cycle".to_string()),
    ];
    let series = |label: &str, f: &dyn Fn(&super::MeshPoint) -> f64| Series {
        label: label.to_string(),
        x: x.clone(),
        y: result.points.iter().map(f).collect(),
    };
    let plots = [
        (
            "transmission_error.png",
            "Loaded transmission error",
            "transmission error [um]",
            vec![series("TE", &|p| 1e6 * p.transmission_error)],
        ),
        (
            "mesh_stiffness.png",
            "Mesh stiffness per face width",
            "mesh stiffness [N/(mm um)]",
            vec![series("k", &|p| 1e-9 * p.mesh_stiffness)],
        ),
        (
            "load_share.png",
            "Load share of the reference tooth pair",
            "load share [-]",
            vec![series("reference pair", &|p| p.load_share_first)],
        ),
        (
            "root_stress.png",
            "Root stress (largest maximum principal stress in the fillets)",
            "root stress [MPa]",
            vec![
                series("driver", &|p| 1e-6 * p.root_stress[0]),
                series("driven", &|p| 1e-6 * p.root_stress[1]),
            ],
        ),
    ];
    for (file, title, y_label, series) in plots {
        plot_lines(
            &figures.join(file),
            &LinePlot {
                title: title.to_string(),
                x_label: "pinion roll angle [deg]".to_string(),
                y_label: y_label.to_string(),
                series,
                vlines: zones.clone(),
            },
        )?;
    }
    Ok(())
}
