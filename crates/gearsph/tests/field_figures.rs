//! The field figures of gear runs (paper Figs. 8 and 9), read back from their PNG files: each gear's exact
//! outline is filled (at most 0.5% of the pixels inside it, away from a one-pixel border, show the
//! background), the outline is where the gear's particles are, Fig. 8's panels share one colour bar, and the
//! study's Fig. 9 shares one per quantity across the speeds unless asked for one per panel.

mod common;

use std::path::{Path, PathBuf};

use gearsph::case::Case;
use gearsph::figures::{
    colour_bar_rect, panel_rect, panels_rgb, percentile_range, BodyOutline, Colormap, PixelMap,
    PixelRect, RgbImage, BACKGROUND, SCALE_PERCENTILE,
};
use gearsph::report::{
    field_images, field_pair, frame_at, study_figures, wave_panels, FieldScale, GearOutlines,
    Panel, StudyRun,
};
use gearsph::run::{run_case, RunOptions, RunResult};

/// The largest share of background pixels inside a gear's outline (away from a one-pixel border).
const MAX_BACKGROUND_INSIDE: f64 = 0.005;

/// Decodes a PNG that gearsph wrote (8-bit RGB).
fn read_png(path: &Path) -> RgbImage {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut pixels).unwrap();
    assert_eq!(
        (info.color_type, info.bit_depth),
        (png::ColorType::Rgb, png::BitDepth::Eight),
        "{}",
        path.display()
    );
    pixels.truncate(info.buffer_size());
    RgbImage {
        width: info.width,
        height: info.height,
        pixels,
    }
}

/// A run of an embedded case with its figures.
struct Run {
    name: &'static str,
    dir: PathBuf,
    result: RunResult,
    gears: Option<GearOutlines>,
}

/// Runs the embedded case `case` with `overrides` and its figures into a fresh directory.
fn run(name: &'static str, case: &str, overrides: &[&str]) -> Run {
    let text = gearsph::case::embedded::get(case).unwrap().text;
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let case = Case::from_toml(text, case, &o).unwrap();
    let dir = common::temp_dir("field-figures", name);
    let opts = RunOptions {
        figures: true,
        ..RunOptions::new(&dir)
    };
    let result = run_case(&case, &opts).unwrap();
    let gears = GearOutlines::of_case(&case).unwrap();
    assert!(gears.is_some(), "{name}: a gear case");
    Run {
        name,
        dir,
        result,
        gears,
    }
}

/// Whether the world point `p` lies inside `outline` (even-odd over its rings, by the gear crate's rule).
fn inside(outline: &BodyOutline, p: [f64; 2]) -> bool {
    outline
        .rings
        .iter()
        .filter(|r| gear::polygon::contains(r, p))
        .count()
        % 2
        == 1
}

/// Of the pixels of panel `panel` whose centres and whose eight neighbours' centres lie inside `outline`: how
/// many, and how many show the background colour.
fn background_inside(
    img: &RgbImage,
    map: &PixelMap,
    panel: PixelRect,
    outline: &BodyOutline,
) -> (usize, usize) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in outline.rings.iter().flatten() {
        let q = map.to_pixel(*p);
        for k in 0..2 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    let x0 = (lo[0].floor() as i64 - 1).max(panel.x as i64);
    let x1 = (hi[0].ceil() as i64 + 1).min(panel.right() as i64);
    let y0 = (lo[1].floor() as i64 - 1).max(panel.y as i64);
    let y1 = (hi[1].ceil() as i64 + 1).min(panel.bottom() as i64);
    let w = (x1 - x0).max(0) as usize;
    let h = (y1 - y0).max(0) as usize;
    let mask: Vec<bool> = (0..w * h)
        .map(|k| {
            let (x, y) = (x0 + (k % w) as i64, y0 + (k / w) as i64);
            inside(outline, map.to_world([x as f64 + 0.5, y as f64 + 0.5]))
        })
        .collect();
    let (mut count, mut background) = (0, 0);
    for j in 1..h.saturating_sub(1) {
        for i in 1..w.saturating_sub(1) {
            let interior = (-1..=1i64).all(|dy| {
                (-1..=1i64).all(|dx| mask[(j as i64 + dy) as usize * w + (i as i64 + dx) as usize])
            });
            if interior {
                count += 1;
                let p = img.pixel(x0 + i as i64, y0 + j as i64).unwrap();
                background += (p == BACKGROUND) as usize;
            }
        }
    }
    (count, background)
}

/// The distance from `p` to the nearest edge of `outline`, m.
fn distance_to_outline(outline: &BodyOutline, p: [f64; 2]) -> f64 {
    let mut d = f64::INFINITY;
    for ring in &outline.rings {
        for (k, a) in ring.iter().enumerate() {
            let b = ring[(k + 1) % ring.len()];
            let e = [b[0] - a[0], b[1] - a[1]];
            let t = (((p[0] - a[0]) * e[0] + (p[1] - a[1]) * e[1]) / (e[0] * e[0] + e[1] * e[1]))
                .clamp(0.0, 1.0);
            d = d.min((p[0] - a[0] - t * e[0]).hypot(p[1] - a[1] - t * e[1]));
        }
    }
    d
}

/// Checks one figure file against the panels it was drawn from: the file is what the library draws, every
/// gear's outline is filled, and the outline holds the gear's particles. Returns the largest background share.
fn check_figure(
    what: &str,
    path: &Path,
    panels: &[Panel<'_>],
    scale: FieldScale,
    columns: usize,
) -> f64 {
    let file = read_png(path);
    let images = field_images(panels, scale).unwrap();
    let (drawn, maps) = panels_rgb(&images, columns).unwrap();
    assert!(
        drawn == file,
        "{what}: {} is not the figure of its panels",
        path.display()
    );
    let mut worst: f64 = 0.0;
    for (k, (panel, map)) in panels.iter().zip(&maps).enumerate() {
        assert_eq!(panel.outlines.len(), 2, "{what}: both gears outlined");
        for outline in &panel.outlines {
            let (count, background) =
                background_inside(&file, map, panel_rect(k, columns), outline);
            assert!(
                count > 10_000,
                "{what}: panel {k}, body {}: {count} px",
                outline.body
            );
            let share = background as f64 / count as f64;
            println!(
                "{what}, panel {k} (t = {:.2} us), body {}: {background} of {count} px inside the outline \
                 are background ({:.4}%)",
                panel.frame.time * 1e6,
                outline.body,
                100.0 * share
            );
            worst = worst.max(share);
            assert!(
                share <= MAX_BACKGROUND_INSIDE,
                "{what}: panel {k}, body {}",
                outline.body
            );
            // The outline is where the gear is: its particles lie inside, or on it to a tenth of their spacing
            // (the flanks' elastic approach at the contact).
            let f = panel.frame;
            let mut outside_by: f64 = 0.0;
            for i in (0..f.positions.len()).filter(|&i| f.body[i] == outline.body) {
                if !inside(outline, f.positions[i]) {
                    outside_by =
                        outside_by.max(distance_to_outline(outline, f.positions[i]) / f.spacing[i]);
                }
            }
            println!("  its particles lie at most {outside_by:.4} spacings outside the outline");
            assert!(
                outside_by < 0.1,
                "{what}: a particle of body {} lies {outside_by} spacings outside",
                outline.body
            );
        }
    }
    worst
}

/// The pixels of a panel's colour bar, with its frame, ticks and tick labels, relative to the panel.
fn colour_bar(img: &RgbImage, panel: PixelRect) -> Vec<[u8; 3]> {
    let bar = colour_bar_rect(panel);
    let bottom = bar.bottom() + (1.6 * bar.height as f64) as i32;
    (bar.y - 1..bottom)
        .flat_map(|y| (bar.x - 1..=bar.right()).map(move |x| (x, y)))
        .map(|(x, y)| img.pixel(x as i64, y as i64).unwrap())
        .collect()
}

/// Whether the panels `members` of a figure of `columns` columns have the same colour bar, pixel for pixel.
fn same_colour_bars(img: &RgbImage, members: &[usize], columns: usize) -> bool {
    let bars: Vec<_> = members
        .iter()
        .map(|&k| colour_bar(img, panel_rect(k, columns)))
        .collect();
    bars.windows(2).all(|w| w[0] == w[1])
}

#[test]
fn gear_field_figures_fill_each_exact_outline() {
    let short = [
        "discretization.spacing=0.4e-3",
        "solver.end_time=4e-6",
        "output.profile_times=[4e-6]",
    ];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        short.iter().chain(extra).copied().collect()
    };
    let runs = [
        run(
            "paper-lattice",
            "paper-240rpm",
            &with(&["solver.scheme=\"paper\""]),
        ),
        run("recommended-fitted", "paper-240rpm", &with(&[])),
        run(
            "recommended-graded",
            "paper-240rpm",
            &with(&["discretization.surface_spacing=0.2e-3"]),
        ),
        run(
            "on-axes",
            "gears-on-axes",
            &with(&[
                "gear_pair.teeth=3",
                "solver.end_time=2e-6",
                "output.profile_times=[2e-6]",
            ]),
        ),
        run(
            "mid-face-3d",
            "paper-60rpm-3d",
            &with(&[
                "gear_pair.face_width=1.2e-3",
                "solver.end_time=2e-6",
                "output.profile_times=[2e-6]",
            ]),
        ),
    ];
    for r in &runs {
        let res = &r.result;
        assert!(res.frames.len() >= 3, "{}", r.name);
        let figures = r.dir.join("figures");
        let waves = wave_panels("", res, r.gears.as_ref());
        let worst = check_figure(
            r.name,
            &figures.join("von_mises_waves.png"),
            &waves,
            FieldScale::Shared,
            3,
        );
        let t = res.profiles[0].time;
        let f = frame_at(&res.frames, t).unwrap();
        let pair = field_pair("", res, f, r.gears.as_ref());
        let name = format!("fields_{}us.png", gearsph::output::format_us(t));
        let worst = worst.max(check_figure(
            r.name,
            &figures.join(name),
            &pair,
            FieldScale::Shared,
            2,
        ));
        println!(
            "{}: largest background share inside an outline {:.4}%",
            r.name,
            100.0 * worst
        );
        if r.name == "mid-face-3d" {
            assert!(res.frames.iter().all(|f| f.section_z.is_some()));
            assert!(
                waves[0].title.contains("mid-face section"),
                "{}",
                waves[0].title
            );
        }
        let _ = std::fs::remove_dir_all(&r.dir);
    }
}

#[test]
fn wave_figure_panels_share_one_colour_bar() {
    let r = run(
        "waves",
        "paper-240rpm",
        &[
            "discretization.spacing=0.4e-3",
            "solver.end_time=5e-6",
            "output.profile_times=[]",
        ],
    );
    let panels = wave_panels("", &r.result, r.gears.as_ref());
    assert_eq!(panels.len(), 5);
    let images = field_images(&panels, FieldScale::Shared).unwrap();
    let pooled = percentile_range(&images, Colormap::Turbo, SCALE_PERCENTILE).unwrap();
    for img in &images {
        assert_eq!(img.range, Some(pooled), "{}", img.title);
        assert!(
            img.scale_note.contains("99th percentile"),
            "{}",
            img.scale_note
        );
    }
    println!(
        "Fig. 8 colour range: {:.2} to {:.2} MPa",
        pooled.0 * 1e-6,
        pooled.1 * 1e-6
    );
    // Read back from the file: every panel's colour bar, ticks and tick labels are the same pixels.
    let file = read_png(&r.dir.join("figures/von_mises_waves.png"));
    assert!(same_colour_bars(&file, &(0..5).collect::<Vec<_>>(), 3));
    // The contact's peak lies above the scale in every panel: the mark beyond the bar's end is drawn, in the
    // scale's top colour.
    for (k, img) in images.iter().enumerate() {
        let peak = img.values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(peak > pooled.1, "panel {k}: peak {peak} within the scale");
        let bar = colour_bar_rect(panel_rect(k, 3));
        let mid = (bar.y + bar.height as i32 / 2) as i64;
        let mark = file.pixel(bar.right() as i64 + 3, mid).unwrap();
        assert_eq!(mark, Colormap::Turbo.rgb(1.0), "panel {k}");
        println!("panel {k}: peak {:.1} MPa above the scale", peak * 1e-6);
    }
    // Scales of their own differ: the check tells them apart.
    let own = field_images(&panels, FieldScale::PerPanel).unwrap();
    let (img, _) = panels_rgb(&own, 3).unwrap();
    assert!(!same_colour_bars(&img, &(0..5).collect::<Vec<_>>(), 3));
    let _ = std::fs::remove_dir_all(&r.dir);
}

#[test]
fn study_fields_share_a_scale_per_quantity_across_speeds() {
    let short = [
        "discretization.spacing=0.4e-3",
        "solver.end_time=3e-6",
        "output.profile_times=[3e-6]",
    ];
    let runs: Vec<StudyRun> = [("60 rpm", "paper-60rpm"), ("240 rpm", "paper-240rpm")]
        .into_iter()
        .map(|(label, case)| {
            let r = run(
                if label == "60 rpm" {
                    "study-60"
                } else {
                    "study-240"
                },
                case,
                &short,
            );
            let _ = std::fs::remove_dir_all(&r.dir);
            StudyRun {
                label: label.to_string(),
                result: r.result,
                gears: r.gears,
            }
        })
        .collect();
    let dir = common::temp_dir("field-figures", "study");
    for scale in [FieldScale::Shared, FieldScale::PerPanel] {
        study_figures(&runs, &dir, scale).unwrap();
        let t = runs[0].result.profiles[0].time;
        let panels: Vec<Panel<'_>> = runs
            .iter()
            .flat_map(|r| {
                field_pair(
                    &r.label,
                    &r.result,
                    frame_at(&r.result.frames, t).unwrap(),
                    r.gears.as_ref(),
                )
            })
            .collect();
        let path = dir.join("fields_3us.png");
        check_figure("study", &path, &panels, scale, 2);
        let file = read_png(&path);
        // sigma_x in the left column, von Mises in the right, one row per speed.
        let shared = scale == FieldScale::Shared;
        assert_eq!(
            same_colour_bars(&file, &[0, 2], 2),
            shared,
            "{scale:?}: sigma_x"
        );
        assert_eq!(
            same_colour_bars(&file, &[1, 3], 2),
            shared,
            "{scale:?}: von Mises"
        );
        let waves = wave_panels(&runs[1].label, &runs[1].result, runs[1].gears.as_ref());
        check_figure(
            "study waves",
            &dir.join("von_mises_waves.png"),
            &waves,
            FieldScale::Shared,
            3,
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
