//! Figures and reports: the paper's Figs. 7-10 for one run (and, in 3D, the load along the face width), and the
//! three-speed study of `gearsph reproduce`.
//! The field figures (Figs. 8 and 9) are in `fields.rs`, the gears' outlines they are drawn over in
//! `outlines.rs`.

mod fields;
mod outlines;

pub use fields::{
    field_images, field_pair, ordinal, render_field_panels, wave_frames, wave_panels, FieldScale,
    Panel, Quantity,
};
pub use outlines::GearOutlines;

use crate::figures::{plot_lines, LinePlot, Series};
use crate::output::format_us;
use crate::record::{FieldFrame, Profile, RunResult};
use crate::AppResult;
use std::path::Path;

const MPA: f64 = 1e-6;

fn us(t: &[f64]) -> Vec<f64> {
    t.iter().map(|v| v * 1e6).collect()
}

fn mpa(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| x * MPA).collect()
}

/// `path` as a report names it: relative to `root`, the directory of the report, which holds every output the
/// report names (`path` itself, were it not under `root`).
pub fn relative_to(root: &Path, path: &Path) -> String {
    path.strip_prefix(root)
        .unwrap_or(path)
        .display()
        .to_string()
}

/// The frame closest to time `t`.
pub fn frame_at(frames: &[FieldFrame], t: f64) -> Option<&FieldFrame> {
    frames
        .iter()
        .min_by(|a, b| (a.time - t).abs().total_cmp(&(b.time - t).abs()))
}

/// Max von Mises and max |sigma_xx| vs time (Fig. 7) for labelled runs.
pub fn max_stress_plot(path: &Path, runs: &[(String, &RunResult)]) -> AppResult<()> {
    let mut series = Vec::new();
    for (label, r) in runs {
        let t = us(&r.history.column("time_s").unwrap_or_default());
        series.push(Series {
            label: format!("{label} max von Mises"),
            x: t.clone(),
            y: mpa(&r.history.column("max_von_mises_pa").unwrap_or_default()),
        });
        let smax = r.history.column("max_sigma_xx_pa").unwrap_or_default();
        let smin = r.history.column("min_sigma_xx_pa").unwrap_or_default();
        let sx: Vec<f64> = smax
            .iter()
            .zip(&smin)
            .map(|(a, b)| a.abs().max(b.abs()))
            .collect();
        series.push(Series {
            label: format!("{label} max |sigma_x|"),
            x: t,
            y: mpa(&sx),
        });
    }
    plot_lines(
        path,
        &LinePlot {
            title: "Maximum stress vs time (Imin & Geni 2014, Fig. 7)".into(),
            x_label: "time [us]".into(),
            y_label: "stress [MPa]".into(),
            series,
            vlines: Vec::new(),
        },
    )
}

/// Stress along the driven flank vs radius with the working pitch circle marked (Fig. 10).
pub fn profile_plot(
    path: &Path,
    runs: &[(String, &Profile)],
    pitch_radius: Option<f64>,
) -> AppResult<()> {
    let series = runs
        .iter()
        .map(|(label, p)| Series {
            label: format!("{label} von Mises"),
            x: p.table
                .column("radius_m")
                .unwrap_or_default()
                .iter()
                .map(|r| r * 1e3)
                .collect(),
            y: mpa(&p.table.column("von_mises_pa").unwrap_or_default()),
        })
        .collect();
    let t = runs.first().map(|r| r.1.time).unwrap_or(0.0);
    plot_lines(
        path,
        &LinePlot {
            title: format!(
                "Stress along the driven tooth flank at t = {} us (Fig. 10)",
                format_us(t)
            ),
            x_label: "radius on the driven gear [mm]".into(),
            y_label: "von Mises stress [MPa]".into(),
            series,
            vlines: pitch_radius
                .map(|r| vec![(r * 1e3, "working pitch circle".to_string())])
                .unwrap_or_default(),
        },
    )
}

/// The load along the face width of 3D gear runs at one profile time: each run's line load against the axial
/// position (the face-width study's figure; runs without a face load are left out). Nothing is drawn when none
/// has one.
pub fn face_load_plot(path: &Path, runs: &[(String, &Profile)]) -> AppResult<()> {
    let series: Vec<Series> = runs
        .iter()
        .filter_map(|(label, p)| {
            let f = p.face_load.as_ref()?;
            Some(Series {
                label: match label.is_empty() {
                    true => format!("face load factor {:.3}", f.factor()),
                    false => format!("{label}, face load factor {:.3}", f.factor()),
                },
                x: f.z.iter().map(|z| z * 1e3).collect(),
                // N/m to N/mm, the unit of ISO 6336's line loads.
                y: f.line_load.iter().map(|w| w * 1e-3).collect(),
            })
        })
        .collect();
    if series.is_empty() {
        return Ok(());
    }
    let t = runs.first().map(|r| r.1.time).unwrap_or(0.0);
    plot_lines(
        path,
        &LinePlot {
            title: format!(
                "Contact load along the face width at t = {} us",
                format_us(t)
            ),
            x_label: "axial position z [mm]".into(),
            y_label: "line load on the driven gear [N/mm]".into(),
            series,
            vlines: vec![(0.0, "mid face".to_string())],
        },
    )
}

/// The figures of one run, in `dir`: Figs. 7 and 10, and the field figures Figs. 8 and 9 (each quantity of Fig.
/// 9 on its own scale, Fig. 8 on one for all its panels). The gears' outlines come from the case.toml that the
/// run wrote in the directory above `dir` before its figures.
pub fn run_figures(r: &RunResult, dir: &Path) -> AppResult<()> {
    std::fs::create_dir_all(dir).map_err(|e| crate::AppError::io(dir, e))?;
    max_stress_plot(&dir.join("max_stress.png"), &[(String::new(), r)])?;
    for p in &r.profiles {
        profile_plot(
            &dir.join(format!("profile_{}us.png", format_us(p.time))),
            &[(String::new(), p)],
            r.driven_pitch_radius,
        )?;
        face_load_plot(
            &dir.join(format!("face_load_{}us.png", format_us(p.time))),
            &[(String::new(), p)],
        )?;
    }
    if r.frames.is_empty() {
        return Ok(());
    }
    let gears = dir.parent().and_then(GearOutlines::of_run_dir);
    let waves = wave_panels("", r, gears.as_ref());
    if !waves.is_empty() {
        render_field_panels(
            &dir.join("von_mises_waves.png"),
            &waves,
            FieldScale::Shared,
            3,
        )?;
    }
    for p in &r.profiles {
        if let Some(f) = frame_at(&r.frames, p.time) {
            render_field_panels(
                &dir.join(format!("fields_{}us.png", format_us(p.time))),
                &field_pair("", r, f, gears.as_ref()),
                FieldScale::Shared,
                2,
            )?;
        }
    }
    Ok(())
}

/// One run of a study: its label, its result and its gears' outlines.
pub struct StudyRun {
    /// The label in titles and legends, e.g. "240 rpm".
    pub label: String,
    /// What the run produced.
    pub result: RunResult,
    /// Its gears' outlines (`None`: each body bounded by its particles).
    pub gears: Option<GearOutlines>,
}

/// The overlaid figures of several runs (the three speeds of the paper) in `dir`; the panels of each quantity of
/// Fig. 9 across the runs on one colour scale or each on its own (`scale`), Fig. 8 (of the last run) on one.
pub fn study_figures(runs: &[StudyRun], dir: &Path, scale: FieldScale) -> AppResult<()> {
    std::fs::create_dir_all(dir).map_err(|e| crate::AppError::io(dir, e))?;
    let refs: Vec<(String, &RunResult)> =
        runs.iter().map(|r| (r.label.clone(), &r.result)).collect();
    max_stress_plot(&dir.join("max_stress_vs_time.png"), &refs)?;
    let pitch = runs.first().and_then(|r| r.result.driven_pitch_radius);
    let n_profiles = runs
        .iter()
        .map(|r| r.result.profiles.len())
        .min()
        .unwrap_or(0);
    for k in 0..n_profiles {
        let ps: Vec<(String, &Profile)> = runs
            .iter()
            .map(|r| (r.label.clone(), &r.result.profiles[k]))
            .collect();
        profile_plot(
            &dir.join(format!("profile_{}us.png", format_us(ps[0].1.time))),
            &ps,
            pitch,
        )?;
        face_load_plot(
            &dir.join(format!("face_load_{}us.png", format_us(ps[0].1.time))),
            &ps,
        )?;
        let t = ps[0].1.time;
        let mut panels = Vec::new();
        for run in runs {
            if let Some(f) = frame_at(&run.result.frames, t) {
                panels.extend(field_pair(&run.label, &run.result, f, run.gears.as_ref()));
            }
        }
        if !panels.is_empty() {
            render_field_panels(
                &dir.join(format!("fields_{}us.png", format_us(t))),
                &panels,
                scale,
                2,
            )?;
        }
    }
    if let Some(run) = runs.last() {
        let panels = wave_panels(&run.label, &run.result, run.gears.as_ref());
        if !panels.is_empty() {
            render_field_panels(
                &dir.join("von_mises_waves.png"),
                &panels,
                FieldScale::Shared,
                3,
            )?;
        }
    }
    Ok(())
}
