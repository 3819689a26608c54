//! Figures and reports: the paper's Figs. 7-10 for one run, and the three-speed study of `gearsph reproduce`.

use crate::figures::{plot_lines, render_panels, Colormap, FieldImage, LinePlot, Series};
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

/// The frame closest to time `t`.
pub fn frame_at(frames: &[FieldFrame], t: f64) -> Option<&FieldFrame> {
    frames
        .iter()
        .min_by(|a, b| (a.time - t).abs().total_cmp(&(b.time - t).abs()))
}

fn field_image<'a>(
    f: &'a FieldFrame,
    values: &'a [f64],
    spacing: f64,
    title: String,
    label: &str,
    map: Colormap,
) -> FieldImage<'a> {
    FieldImage {
        positions: &f.positions,
        values,
        spacing,
        title,
        field_label: label.to_string(),
        time_label: format!("t = {:.2} us", f.time * 1e6),
        range: None,
        colormap: map,
        value_scale: MPA,
    }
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

/// The figures of one run, in `dir`.
pub fn run_figures(r: &RunResult, dir: &Path) -> AppResult<()> {
    std::fs::create_dir_all(dir).map_err(|e| crate::AppError::io(dir, e))?;
    max_stress_plot(&dir.join("max_stress.png"), &[(String::new(), r)])?;
    for p in &r.profiles {
        profile_plot(
            &dir.join(format!("profile_{}us.png", format_us(p.time))),
            &[(String::new(), p)],
            r.driven_pitch_radius,
        )?;
    }
    if r.frames.is_empty() {
        return Ok(());
    }
    // Fig. 8: the elastic waves, up to six snapshots spread over the run.
    let step = (r.frames.len() as f64 / 6.0).ceil().max(1.0) as usize;
    let chosen: Vec<&FieldFrame> = r.frames.iter().skip(1).step_by(step).take(6).collect();
    let panels: Vec<FieldImage> = chosen
        .iter()
        .map(|f| {
            field_image(
                f,
                &f.von_mises,
                r.spacing,
                "von Mises stress".into(),
                "von Mises [MPa]",
                Colormap::Turbo,
            )
        })
        .collect();
    if !panels.is_empty() {
        render_panels(&dir.join("von_mises_waves.png"), &panels, 3)?;
    }
    // Fig. 9: sigma_x and von Mises at each profile time (10 us by default).
    for p in &r.profiles {
        if let Some(f) = frame_at(&r.frames, p.time) {
            let panels = vec![
                field_image(
                    f,
                    &f.sigma_xx,
                    r.spacing,
                    "sigma_x".into(),
                    "sigma_x [MPa]",
                    Colormap::Diverging,
                ),
                field_image(
                    f,
                    &f.von_mises,
                    r.spacing,
                    "von Mises".into(),
                    "von Mises [MPa]",
                    Colormap::Turbo,
                ),
            ];
            render_panels(
                &dir.join(format!("fields_{}us.png", format_us(p.time))),
                &panels,
                2,
            )?;
        }
    }
    Ok(())
}

/// The overlaid figures of several runs (the three speeds of the paper) in `dir`.
pub fn study_figures(runs: &[(String, RunResult)], dir: &Path) -> AppResult<()> {
    std::fs::create_dir_all(dir).map_err(|e| crate::AppError::io(dir, e))?;
    let refs: Vec<(String, &RunResult)> = runs.iter().map(|(l, r)| (l.clone(), r)).collect();
    max_stress_plot(&dir.join("max_stress_vs_time.png"), &refs)?;
    let pitch = runs.first().and_then(|r| r.1.driven_pitch_radius);
    let n_profiles = runs.iter().map(|r| r.1.profiles.len()).min().unwrap_or(0);
    for k in 0..n_profiles {
        let ps: Vec<(String, &Profile)> = runs
            .iter()
            .map(|(l, r)| (l.clone(), &r.profiles[k]))
            .collect();
        profile_plot(
            &dir.join(format!("profile_{}us.png", format_us(ps[0].1.time))),
            &ps,
            pitch,
        )?;
        let t = ps[0].1.time;
        let mut panels = Vec::new();
        for (l, r) in runs {
            if let Some(f) = frame_at(&r.frames, t) {
                panels.push(field_image(
                    f,
                    &f.sigma_xx,
                    r.spacing,
                    format!("{l}: sigma_x"),
                    "sigma_x [MPa]",
                    Colormap::Diverging,
                ));
                panels.push(field_image(
                    f,
                    &f.von_mises,
                    r.spacing,
                    format!("{l}: von Mises"),
                    "von Mises [MPa]",
                    Colormap::Turbo,
                ));
            }
        }
        if !panels.is_empty() {
            render_panels(
                &dir.join(format!("fields_{}us.png", format_us(t))),
                &panels,
                2,
            )?;
        }
    }
    if let Some((l, r)) = runs.last() {
        let step = (r.frames.len() as f64 / 6.0).ceil().max(1.0) as usize;
        let panels: Vec<FieldImage> = r
            .frames
            .iter()
            .skip(1)
            .step_by(step)
            .take(6)
            .map(|f| {
                field_image(
                    f,
                    &f.von_mises,
                    r.spacing,
                    format!("{l}: von Mises"),
                    "von Mises [MPa]",
                    Colormap::Turbo,
                )
            })
            .collect();
        if !panels.is_empty() {
            render_panels(&dir.join("von_mises_waves.png"), &panels, 3)?;
        }
    }
    Ok(())
}
