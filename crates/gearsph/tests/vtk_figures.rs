//! VTK output and PNG figures: files are valid, values survive bit-exact, bad input is an error, never a panic.

mod common;

use common::{f64s, i32s, i64s, read_vtu};

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

use gearsph::figures::{
    colour_range, field_rgb, panels_rgb, plot_lines, render_field, render_panels, scale_bar_length,
    BodyOutline, Colormap, FieldImage, LinePlot, PixelMap, PixelRect, RgbImage, Series, BACKGROUND,
    FIELD_IMAGE_SIZE, LINE_PLOT_SIZE, NAN_COLOUR, PANEL_SIZE,
};
use gearsph::vtk::{pad3_2d, write_pvd, write_vtu, Field, FieldData};
use gearsph::AppError;

/// A fresh, empty directory under the system temporary directory, unique per process and call.
fn temp_dir(tag: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let dir = common::temp_dir(tag, &n.to_string());
    std::fs::create_dir_all(&dir).expect("create temporary directory");
    dir
}

// ---------------------------------------------------------------------------------------------------------
// VTK

/// Ten particles with a scalar, a vector, a tensor, an id and a flag; values chosen to exercise every bit
/// pattern class (negative, subnormal, huge, NaN payload, -0).
struct Sample {
    points: Vec<[f64; 3]>,
    scalar: Vec<f64>,
    vector: Vec<f64>,
    tensor: Vec<f64>,
    ids: Vec<i32>,
    flags: Vec<u8>,
}

fn sample() -> Sample {
    let n: usize = 10;
    let points2: Vec<[f64; 2]> = (0..n)
        .map(|i| [i as f64 * 1.0e-4 - 3.3e-4, (i as f64).sin() * 2.0e-3])
        .collect();
    let mut scalar: Vec<f64> = (0..n).map(|i| (i as f64 - 4.5) * 1.234_567e8).collect();
    scalar[3] = f64::MIN_POSITIVE / 3.0;
    scalar[7] = -0.0;
    scalar[9] = f64::NAN;
    Sample {
        points: pad3_2d(&points2),
        scalar,
        vector: (0..3 * n).map(|k| (k as f64).cos() * 1.0e300).collect(),
        tensor: (0..9 * n).map(|k| 1.0 / (k as f64 + 0.5)).collect(),
        ids: (0..n as i32).map(|i| i * 1_000_003 - 7).collect(),
        flags: (0..n).map(|i| (i % 2) as u8 * 255).collect(),
    }
}

fn fields(s: &Sample) -> Vec<Field<'_>> {
    vec![
        Field {
            name: "von_mises_pa",
            components: 1,
            data: FieldData::F64(&s.scalar),
        },
        Field {
            name: "velocity_m_s",
            components: 3,
            data: FieldData::F64(&s.vector),
        },
        Field {
            name: "stress_pa",
            components: 9,
            data: FieldData::F64(&s.tensor),
        },
        Field {
            name: "body",
            components: 1,
            data: FieldData::I32(&s.ids),
        },
        Field {
            name: "fixed",
            components: 1,
            data: FieldData::U8(&s.flags),
        },
    ]
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn vtu_round_trips_bit_exact() {
    let dir = temp_dir("vtu");
    let path = dir.join("snapshot.vtu");
    let s = sample();
    write_vtu(&path, &s.points, &fields(&s)).expect("write vtu");
    assert!(
        !dir.join("snapshot.vtu.tmp").exists(),
        "temporary file left behind"
    );

    let vtu = read_vtu(&path).unwrap();
    assert_eq!((vtu.points, vtu.cells), (10, 10));

    let (h, raw) = vtu.array("Points");
    assert_eq!((h.vtk_type.as_str(), h.components), ("Float64", 3));
    let flat: Vec<f64> = s.points.iter().flatten().copied().collect();
    assert_eq!(bits(&f64s(raw)), bits(&flat));
    assert!(s.points.iter().all(|p| p[2] == 0.0));

    for (name, components, values) in [
        ("von_mises_pa", 1, &s.scalar),
        ("velocity_m_s", 3, &s.vector),
        ("stress_pa", 9, &s.tensor),
    ] {
        let (h, raw) = vtu.array(name);
        assert_eq!(
            (h.vtk_type.as_str(), h.components),
            ("Float64", components),
            "{name}"
        );
        assert_eq!(bits(&f64s(raw)), bits(values), "{name}");
    }
    let (h, raw) = vtu.array("body");
    assert_eq!((h.vtk_type.as_str(), h.components), ("Int32", 1));
    assert_eq!(i32s(raw), s.ids);
    let (h, raw) = vtu.array("fixed");
    assert_eq!((h.vtk_type.as_str(), h.components), ("UInt8", 1));
    assert_eq!(raw, &s.flags);

    let (h, raw) = vtu.array("connectivity");
    assert_eq!(h.vtk_type, "Int64");
    assert_eq!(i64s(raw), (0..10).collect::<Vec<i64>>());
    let (h, raw) = vtu.array("offsets");
    assert_eq!(h.vtk_type, "Int64");
    assert_eq!(i64s(raw), (1..=10).collect::<Vec<i64>>());
    let (h, raw) = vtu.array("types");
    assert_eq!(h.vtk_type, "UInt8");
    assert_eq!(raw, &[1u8; 10], "VTK_VERTEX cells");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn vtu_rejects_mismatched_fields_without_writing() {
    let dir = temp_dir("vtu-bad");
    let path = dir.join("bad.vtu");
    let s = sample();
    let short = &s.vector[..29];
    let cases: Vec<(Field<'_>, &str)> = vec![
        (
            Field {
                name: "velocity_m_s",
                components: 3,
                data: FieldData::F64(short),
            },
            "velocity_m_s",
        ),
        (
            Field {
                name: "stress_pa",
                components: 3,
                data: FieldData::F64(&s.tensor),
            },
            "stress_pa",
        ),
        (
            Field {
                name: "body",
                components: 1,
                data: FieldData::I32(&s.ids[..9]),
            },
            "body",
        ),
        (
            Field {
                name: "fixed",
                components: 0,
                data: FieldData::U8(&[]),
            },
            "fixed",
        ),
        (
            Field {
                name: "",
                components: 1,
                data: FieldData::U8(&s.flags),
            },
            "empty name",
        ),
    ];
    for (field, expected) in cases {
        match write_vtu(&path, &s.points, &[field]) {
            Err(AppError::BadInput(m)) => {
                assert!(m.contains(expected), "message `{m}` lacks `{expected}`")
            }
            other => panic!("expected BadInput for {expected}, got {other:?}"),
        }
    }
    let duplicate = [
        Field {
            name: "fixed",
            components: 1,
            data: FieldData::U8(&s.flags),
        },
        Field {
            name: "fixed",
            components: 1,
            data: FieldData::U8(&s.flags),
        },
    ];
    assert!(matches!(
        write_vtu(&path, &s.points, &duplicate),
        Err(AppError::BadInput(_))
    ));
    assert!(!path.exists() && !dir.join("bad.vtu.tmp").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn vtu_with_no_points_is_valid_and_unwritable_path_is_io_error() {
    let dir = temp_dir("vtu-empty");
    let path = dir.join("empty.vtu");
    write_vtu(
        &path,
        &[],
        &[Field {
            name: "v",
            components: 1,
            data: FieldData::F64(&[]),
        }],
    )
    .unwrap();
    let vtu = read_vtu(&path).unwrap();
    assert_eq!((vtu.points, vtu.cells), (0, 0));
    assert!(vtu.array("v").1.is_empty());
    let missing = dir.join("no-such-dir").join("x.vtu");
    assert!(matches!(
        write_vtu(&missing, &[], &[]),
        Err(AppError::Io { .. })
    ));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn vtu_overwrites_atomically() {
    let dir = temp_dir("vtu-overwrite");
    let path = dir.join("s.vtu");
    let s = sample();
    write_vtu(&path, &s.points, &fields(&s)).unwrap();
    write_vtu(&path, &s.points[..2], &[]).unwrap();
    assert_eq!(read_vtu(&path).unwrap().points, 2);
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("s.vtu")]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn pvd_lists_time_steps_in_order() {
    let dir = temp_dir("pvd");
    let entries = vec![
        (0.0, "snapshots/000000.vtu".to_string()),
        (1.0e-6, "snapshots/000001.vtu".to_string()),
        (2.5e-6, "snapshots/a&b.vtu".to_string()),
    ];
    let path = dir.join("snapshots.pvd");
    write_pvd(&path, &entries).unwrap();

    let text = std::fs::read_to_string(&path).unwrap();
    let mut reader = quick_xml::Reader::from_str(&text);
    let mut read = Vec::new();
    let mut collection = false;
    loop {
        match reader.read_event().expect("well-formed XML") {
            quick_xml::events::Event::Start(e) if e.name().as_ref() == b"VTKFile" => {
                let ty = e.try_get_attribute("type").unwrap().unwrap();
                collection = ty.unescape_value().unwrap() == "Collection";
            }
            quick_xml::events::Event::Empty(e) if e.name().as_ref() == b"DataSet" => {
                let get = |k: &str| {
                    e.try_get_attribute(k)
                        .unwrap()
                        .unwrap()
                        .unescape_value()
                        .unwrap()
                        .into_owned()
                };
                read.push((get("timestep").parse::<f64>().unwrap(), get("file")));
            }
            quick_xml::events::Event::Eof => break,
            _ => {}
        }
    }
    assert!(collection);
    assert_eq!(read, entries);

    assert!(matches!(
        write_pvd(&dir.join("bad.pvd"), &[(f64::NAN, "a.vtu".into())]),
        Err(AppError::BadInput(_))
    ));
    std::fs::remove_dir_all(&dir).ok();
}

/// True when `python3 -c "import vtk"` succeeds here.
fn python_vtk_available() -> bool {
    Command::new("python3")
        .args(["-c", "import vtk"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

fn check_vtk_script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/check_vtk.py")
}

#[test]
fn vtk_reader_accepts_vtu_and_pvd() {
    if !python_vtk_available() {
        // CI installs the reader (.ci/run) and sets GEARSPH_REQUIRE_VTK, so there a missing reader fails.
        assert!(
            std::env::var_os("GEARSPH_REQUIRE_VTK").is_none(),
            "GEARSPH_REQUIRE_VTK is set but `python3 -c \"import vtk\"` fails"
        );
        eprintln!("NOTE: skipped the VTK-reader check: `python3 -c \"import vtk\"` fails (pip install vtk)");
        return;
    }
    let dir = temp_dir("vtk-reader");
    std::fs::create_dir_all(dir.join("snapshots")).unwrap();
    let s = sample();
    let mut entries = Vec::new();
    for k in 0..3 {
        let file = format!("snapshots/{k:06}.vtu");
        write_vtu(&dir.join(&file), &s.points, &fields(&s)).unwrap();
        entries.push((k as f64 * 1.0e-6, file));
    }
    write_pvd(&dir.join("snapshots.pvd"), &entries).unwrap();
    let arrays = "von_mises_pa,velocity_m_s,stress_pa,body,fixed";
    let run = |file: &Path, points: &str| {
        Command::new("python3")
            .arg(check_vtk_script())
            .arg(file)
            .args(["--points", points, "--arrays", arrays])
            .output()
            .expect("run check_vtk.py")
    };
    for file in [dir.join("snapshots/000000.vtu"), dir.join("snapshots.pvd")] {
        let out = run(&file, "10");
        assert!(
            out.status.success(),
            "check_vtk.py failed on {}:\n{}\n{}",
            file.display(),
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // The checker itself must fail on a wrong expectation and on a truncated file.
    assert!(!run(&dir.join("snapshots.pvd"), "11").status.success());
    let bytes = std::fs::read(dir.join("snapshots/000001.vtu")).unwrap();
    std::fs::write(dir.join("snapshots/000001.vtu"), &bytes[..bytes.len() / 2]).unwrap();
    assert!(!run(&dir.join("snapshots/000001.vtu"), "10")
        .status
        .success());
    std::fs::remove_dir_all(&dir).ok();
}

// ---------------------------------------------------------------------------------------------------------
// Figures

/// Checks the PNG signature and returns the IHDR width and height.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).expect("read png");
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "PNG signature of {}",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR", "first chunk is IHDR");
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    assert_eq!(bytes[24], 8, "8 bits per channel");
    (be(16), be(20))
}

/// Colour of the pixel at `(column, row)`, which must be inside the image.
fn pixel(image: &RgbImage, (x, y): (i64, i64)) -> [u8; 3] {
    image
        .pixel(x, y)
        .unwrap_or_else(|| panic!("pixel ({x}, {y}) outside the image"))
}

/// Tolerance of the colour maps against the published tables, per channel, in 1/255 units: the anchors with
/// linear interpolation are within 1.8 of every entry, plus rounding.
const COLOUR_TOLERANCE: i32 = 2;

fn assert_colour(actual: [u8; 3], expected: [u8; 3], what: &str) {
    let ok = (0..3).all(|k| (actual[k] as i32 - expected[k] as i32).abs() <= COLOUR_TOLERANCE);
    assert!(
        ok,
        "{what}: got {actual:?}, expected {expected:?} +- {COLOUR_TOLERANCE}"
    );
}

#[test]
fn colormaps_match_published_end_and_mid_points() {
    // Reference: matplotlib's `_viridis_data` and `_turbo_data` (entries 0, 127.5 and 255), times 255.
    let cases = [
        (
            Colormap::Viridis,
            [[68, 1, 84], [33, 144, 141], [253, 231, 37]],
        ),
        (Colormap::Turbo, [[48, 18, 59], [163, 253, 60], [122, 4, 3]]),
        (
            Colormap::Diverging,
            [[33, 102, 172], [247, 247, 247], [178, 24, 43]],
        ),
    ];
    for (map, [lo, mid, hi]) in cases {
        assert_colour(map.rgb(0.0), lo, &format!("{map:?}(0)"));
        assert_colour(map.rgb(0.5), mid, &format!("{map:?}(0.5)"));
        assert_colour(map.rgb(1.0), hi, &format!("{map:?}(1)"));
        assert_eq!(map.rgb(-3.0), map.rgb(0.0), "{map:?} clamps below");
        assert_eq!(map.rgb(7.0), map.rgb(1.0), "{map:?} clamps above");
        assert_eq!(map.rgb(f64::NAN), NAN_COLOUR);
    }
    assert_eq!(
        Colormap::Diverging.rgb(0.5),
        [247, 247, 247],
        "diverging is RdBu's #F7F7F7 at the middle, told from the white background"
    );
    assert_ne!(Colormap::Diverging.rgb(0.5), BACKGROUND);
}

#[test]
fn colour_range_from_data_and_given() {
    let v = [-3.0, 1.0, f64::NAN, 2.0];
    assert_eq!(
        colour_range(&v, Colormap::Viridis, None).unwrap(),
        (-3.0, 2.0)
    );
    assert_eq!(
        colour_range(&v, Colormap::Diverging, None).unwrap(),
        (-3.0, 3.0)
    );
    assert_eq!(
        colour_range(&[0.0, 0.0], Colormap::Diverging, None).unwrap(),
        (-1.0, 1.0)
    );
    let (lo, hi) = colour_range(&[5.0, 5.0], Colormap::Turbo, None).unwrap();
    assert!(lo < 5.0 && hi > 5.0);
    assert_eq!(
        colour_range(&v, Colormap::Viridis, Some((0.0, 10.0))).unwrap(),
        (0.0, 10.0)
    );
    for bad in [(1.0, 1.0), (2.0, 1.0), (f64::NAN, 1.0)] {
        assert!(matches!(
            colour_range(&v, Colormap::Viridis, Some(bad)),
            Err(AppError::BadInput(_))
        ));
    }
}

#[test]
fn pixel_map_has_equal_aspect_and_fits_with_margin() {
    let area = PixelRect {
        x: 10,
        y: 20,
        width: 400,
        height: 100,
    };
    // A 2 m x 0.5 m box: the height limits the scale, (100 - 2 * 10) / 0.5 = 160 px/m.
    let map = PixelMap::fit([1.0, -0.5], [3.0, 0.0], area, 10.0).unwrap();
    assert!((map.pixels_per_metre() - 160.0).abs() < 1e-12);
    let close = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9;
    // Centred: the box centre goes to the area centre; y points up in the world and down in pixels.
    assert!(close(map.to_pixel([2.0, -0.25]), [210.0, 70.0]));
    assert!(close(map.to_pixel([1.0, 0.0]), [210.0 - 160.0, 30.0]));
    assert!(close(map.to_pixel([3.0, -0.5]), [210.0 + 160.0, 110.0]));
    // Equal aspect: a unit step in x and in y both move 160 px.
    let o = map.to_pixel([0.0, 0.0]);
    let (ex, ey) = (map.to_pixel([1.0, 0.0]), map.to_pixel([0.0, 1.0]));
    assert!(close([ex[0] - o[0], o[1] - ey[1]], [160.0, 160.0]));
    assert_eq!(map.pixel_of([2.0, -0.25]), (210, 70));
    assert!(PixelMap::fit(
        [0.0, 0.0],
        [1.0, 1.0],
        PixelRect {
            x: 0,
            y: 0,
            width: 10,
            height: 10
        },
        5.0
    )
    .is_none());
    assert!(PixelMap::fit([0.0, 0.0], [f64::NAN, 1.0], area, 0.0).is_none());
}

#[test]
fn scale_bar_is_round() {
    assert_eq!(scale_bar_length(0.023), 0.02);
    assert_eq!(scale_bar_length(0.0049), 0.002);
    assert_eq!(scale_bar_length(0.007), 0.005);
    assert_eq!(scale_bar_length(1.0e-3), 1.0e-3);
    assert_eq!(scale_bar_length(0.0), 0.0);
}

/// A 20 x 10 lattice of spacing 1 mm with value = column index, and a NaN at one corner.
fn lattice() -> (Vec<[f64; 2]>, Vec<f64>) {
    let mut pos = Vec::new();
    let mut val = Vec::new();
    for j in 0..10 {
        for i in 0..20 {
            pos.push([i as f64 * 1e-3, j as f64 * 1e-3]);
            val.push(i as f64 * 1e6);
        }
    }
    val[0] = f64::NAN;
    (pos, val)
}

fn image<'a>(pos: &'a [[f64; 2]], val: &'a [f64], colormap: Colormap) -> FieldImage<'a> {
    FieldImage {
        positions: pos,
        values: val,
        spacing: 1e-3,
        spacings: None,
        bodies: None,
        outlines: &[],
        title: "lattice".into(),
        field_label: "value [MPa]".into(),
        scale_note: String::new(),
        time_label: "t = 1.0 us".into(),
        range: None,
        colormap,
        value_scale: 1e-6,
    }
}

/// Whether two colours differ by at most `tol` levels in each channel.
fn close(a: [u8; 3], b: [u8; 3], tol: u8) -> bool {
    a.iter().zip(&b).all(|(x, y)| x.abs_diff(*y) <= tol)
}

#[test]
fn field_buffer_is_the_interpolated_field_over_the_particles_cells() {
    let (pos, val) = lattice();
    for colormap in [Colormap::Viridis, Colormap::Turbo, Colormap::Diverging] {
        let img = image(&pos, &val, colormap);
        let (buf, map) = field_rgb(&img, FIELD_IMAGE_SIZE).unwrap();
        assert_eq!((buf.width, buf.height), FIELD_IMAGE_SIZE);
        assert_eq!(buf.pixels.len(), 3 * 1200 * 900);
        let (lo, hi) = colour_range(&val, colormap, None).unwrap();
        // 1 mm particles span many pixels here. The kernel interpolation reproduces the linear field at the
        // centres of the particles whose neighbourhood is symmetric (the interior columns, away from the NaN
        // corner), to a colour level or two (the pixel centre is up to half a pixel off the particle's).
        let side = 1e-3 * map.pixels_per_metre();
        assert!(side > 10.0, "{side} px per particle");
        for (k, (p, v)) in pos.iter().zip(&val).enumerate() {
            let (i, j) = (k % 20, k / 20);
            if (2..18).contains(&i) && j >= 2 {
                let expected = colormap.rgb((v - lo) / (hi - lo));
                let got = pixel(&buf, map.pixel_of(*p));
                assert!(
                    close(got, expected, 2),
                    "{colormap:?} at {p:?}: {got:?} vs {expected:?}"
                );
            }
            // Every pixel of every particle's own cell shows the field, none the background.
            let near_edge = [p[0] + 0.45e-3, p[1] - 0.45e-3];
            assert_ne!(
                pixel(&buf, map.pixel_of(near_edge)),
                BACKGROUND,
                "at {near_edge:?}"
            );
        }
        // The particle without a value is grey over its own cell.
        assert_eq!(pixel(&buf, map.pixel_of(pos[0])), NAN_COLOUR);
        assert_eq!(pixel(&buf, map.pixel_of([0.4e-3, 0.4e-3])), NAN_COLOUR);
        // Just outside the particles' cells (in the plot margin) the background is white.
        assert_eq!(pixel(&buf, map.pixel_of([-0.6e-3, 5e-3])), BACKGROUND);
    }
}

#[test]
fn constant_field_is_drawn_constant_up_to_the_outline() {
    // A disc of radius 5 mm sampled by a 1 mm lattice, its particles a little inside the outline; a constant
    // field fills the whole outline with its colour (the normalised interpolation reproduces a constant, and
    // the corners beyond the kernels' reach take their neighbours'), and nothing outside it.
    let mut pos = Vec::new();
    for j in -5..=5 {
        for i in -5..=5 {
            let p = [i as f64 * 1e-3, j as f64 * 1e-3];
            if p[0].hypot(p[1]) < 4.6e-3 {
                pos.push(p);
            }
        }
    }
    let val = vec![3e6; pos.len()];
    let ring: Vec<[f64; 2]> = (0..400)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 400.0;
            [5e-3 * a.cos(), 5e-3 * a.sin()]
        })
        .collect();
    let outlines = [BodyOutline {
        body: 0,
        rings: vec![ring],
    }];
    let img = FieldImage {
        outlines: &outlines,
        range: Some((0.0, 10e6)),
        ..image(&pos, &val, Colormap::Viridis)
    };
    let (buf, map) = field_rgb(&img, FIELD_IMAGE_SIZE).unwrap();
    let colour = Colormap::Viridis.rgb(0.3);
    let px = 1.0 / map.pixels_per_metre();
    let (mut inside, mut outside) = (0, 0);
    for y in 0..buf.height as i64 {
        for x in 0..buf.width as i64 {
            let w = map.to_world([x as f64 + 0.5, y as f64 + 0.5]);
            let r = w[0].hypot(w[1]);
            // Two pixels clear of the outline, which is drawn one pixel wide over the edge; outside, within the
            // plot area's margin.
            if r < 5e-3 - 2.0 * px {
                inside += 1;
                assert!(close(pixel(&buf, (x, y)), colour, 1), "inside at {w:?}");
            } else if r > 5e-3 + 2.0 * px && r < 5.2e-3 {
                outside += 1;
                assert_eq!(pixel(&buf, (x, y)), BACKGROUND, "outside at {w:?}");
            }
        }
    }
    assert!(inside > 10_000 && outside > 1_000, "{inside} {outside}");
}

#[test]
fn tiny_particles_still_cover_a_pixel() {
    let pos = [[0.0, 0.0], [1.0, 0.0], [0.5, 0.3]];
    let val = [0.0, 1.0, 0.5];
    let img = FieldImage {
        spacing: 1e-6,
        range: Some((0.0, 1.0)),
        value_scale: 1.0,
        ..image(&pos, &val, Colormap::Turbo)
    };
    let (buf, map) = field_rgb(&img, FIELD_IMAGE_SIZE).unwrap();
    for (p, v) in pos.iter().zip(val) {
        assert_eq!(pixel(&buf, map.pixel_of(*p)), Colormap::Turbo.rgb(v));
    }
}

#[test]
fn panels_share_a_range_when_asked() {
    let (pos, val) = lattice();
    let doubled: Vec<f64> = val.iter().map(|v| 2.0 * v).collect();
    let range = Some((0.0, 40e6));
    let a = FieldImage {
        range,
        ..image(&pos, &val, Colormap::Viridis)
    };
    let b = FieldImage {
        range,
        ..image(&pos, &doubled, Colormap::Viridis)
    };
    let (buf, maps) = panels_rgb(&[a, b], 2).unwrap();
    assert_eq!((buf.width, buf.height), (2 * PANEL_SIZE.0, PANEL_SIZE.1));
    // Particle 10 of panel a (10 MPa) and particle 5 of panel b (also 10 MPa) get the same colour.
    let ca = pixel(&buf, maps[0].pixel_of(pos[10]));
    let cb = pixel(&buf, maps[1].pixel_of(pos[5]));
    assert!(close(ca, cb, 2), "{ca:?} {cb:?}");
    assert!(close(ca, Colormap::Viridis.rgb(0.25), 2), "{ca:?}");
    assert!(
        maps[1].pixel_of(pos[5]).0 >= PANEL_SIZE.0 as i64,
        "second panel is to the right"
    );
}

#[test]
fn figures_write_png_files_of_the_stated_size() {
    let dir = temp_dir("png");
    let (pos, val) = lattice();
    let field = image(&pos, &val, Colormap::Viridis);
    render_field(&dir.join("field.png"), &field).unwrap();
    assert_eq!(png_size(&dir.join("field.png")), FIELD_IMAGE_SIZE);

    let panels: Vec<FieldImage<'_>> = [Colormap::Viridis, Colormap::Turbo, Colormap::Diverging]
        .iter()
        .map(|&c| image(&pos, &val, c))
        .collect();
    render_panels(&dir.join("panels.png"), &panels, 2).unwrap();
    assert_eq!(
        png_size(&dir.join("panels.png")),
        (2 * PANEL_SIZE.0, 2 * PANEL_SIZE.1)
    );

    let t: Vec<f64> = (0..200).map(|k| k as f64 * 0.1).collect();
    let mut y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
    y[50] = f64::NAN;
    let plot = LinePlot {
        title: "history".into(),
        x_label: "time [us]".into(),
        y_label: "stress [MPa]".into(),
        series: vec![
            Series {
                label: "a".into(),
                x: t.clone(),
                y,
            },
            Series {
                label: "b".into(),
                x: t.clone(),
                y: t.iter().map(|t| 0.5 * t.cos()).collect(),
            },
            Series {
                label: String::new(),
                x: vec![3.0],
                y: vec![0.2],
            },
        ],
        vlines: vec![(10.0, "pitch circle".into()), (19.9, "end".into())],
    };
    plot_lines(&dir.join("lines.png"), &plot).unwrap();
    assert_eq!(png_size(&dir.join("lines.png")), LINE_PLOT_SIZE);

    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 3, "no temporary files left: {names:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn figures_reject_bad_input_without_panicking() {
    let dir = temp_dir("png-bad");
    let path = dir.join("bad.png");
    let (pos, val) = lattice();
    let bad_input = |r: gearsph::AppResult<()>| matches!(r, Err(AppError::BadInput(_)));

    assert!(bad_input(render_field(
        &path,
        &image(&pos, &val[1..], Colormap::Viridis)
    )));
    assert!(bad_input(render_field(
        &path,
        &image(&[], &[], Colormap::Viridis)
    )));
    assert!(bad_input(render_field(
        &path,
        &FieldImage {
            spacing: 0.0,
            ..image(&pos, &val, Colormap::Viridis)
        }
    )));
    assert!(bad_input(render_field(
        &path,
        &FieldImage {
            spacing: f64::NAN,
            ..image(&pos, &val, Colormap::Turbo)
        }
    )));
    assert!(bad_input(render_field(
        &path,
        &FieldImage {
            value_scale: 0.0,
            ..image(&pos, &val, Colormap::Turbo)
        }
    )));
    assert!(bad_input(render_field(
        &path,
        &FieldImage {
            range: Some((1.0, 0.0)),
            ..image(&pos, &val, Colormap::Turbo)
        }
    )));
    let nan_positions = vec![[f64::NAN, 0.0]; 3];
    assert!(bad_input(render_field(
        &path,
        &image(&nan_positions, &val[..3], Colormap::Turbo)
    )));
    let short = [1e-3; 5];
    assert!(bad_input(render_field(
        &path,
        &FieldImage {
            spacings: Some(&short),
            ..image(&pos, &val, Colormap::Turbo)
        }
    )));
    let zero = vec![0.0; pos.len()];
    assert!(bad_input(render_field(
        &path,
        &FieldImage {
            spacings: Some(&zero),
            ..image(&pos, &val, Colormap::Turbo)
        }
    )));
    let few_bodies = [0u16; 3];
    assert!(bad_input(render_field(
        &path,
        &FieldImage {
            bodies: Some(&few_bodies),
            ..image(&pos, &val, Colormap::Turbo)
        }
    )));
    let bad_outline = [BodyOutline {
        body: 0,
        rings: vec![vec![[0.0, 0.0], [f64::NAN, 1.0], [1.0, 0.0]]],
    }];
    assert!(bad_input(render_field(
        &path,
        &FieldImage {
            outlines: &bad_outline,
            ..image(&pos, &val, Colormap::Turbo)
        }
    )));
    assert!(bad_input(render_panels(&path, &[], 2)));
    assert!(bad_input(render_panels(
        &path,
        &[image(&pos, &val, Colormap::Viridis)],
        0
    )));
    assert!(bad_input(render_panels(
        &path,
        &[image(&pos, &val[..5], Colormap::Viridis)],
        1
    )));

    let series = |x: Vec<f64>, y: Vec<f64>| LinePlot {
        title: "t".into(),
        series: vec![Series {
            label: "s".into(),
            x,
            y,
        }],
        ..LinePlot::default()
    };
    assert!(bad_input(plot_lines(
        &path,
        &series(vec![1.0, 2.0], vec![1.0])
    )));
    assert!(bad_input(plot_lines(
        &path,
        &series(vec![f64::NAN], vec![1.0])
    )));
    assert!(bad_input(plot_lines(&path, &LinePlot::default())));
    let bad_vline = LinePlot {
        vlines: vec![(f64::INFINITY, "x".into())],
        ..series(vec![1.0], vec![1.0])
    };
    assert!(bad_input(plot_lines(&path, &bad_vline)));
    assert!(!path.exists());

    let unwritable = dir.join("no-such-dir").join("f.png");
    assert!(matches!(
        render_field(&unwritable, &image(&pos, &val, Colormap::Viridis)),
        Err(AppError::Io { .. })
    ));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn many_particles_render() {
    // 100 000 particles on a 400 x 250 lattice; timing is measured in benchmarks, not here.
    let dx = 0.05e-3;
    let pos: Vec<[f64; 2]> = (0..100_000)
        .map(|k| [(k % 400) as f64 * dx, (k / 400) as f64 * dx])
        .collect();
    let val: Vec<f64> = pos
        .iter()
        .map(|p| (p[0] * 3e3).sin() * (p[1] * 2e3).cos() * 1e8)
        .collect();
    let img = FieldImage {
        spacing: dx,
        ..image(&pos, &val, Colormap::Diverging)
    };
    let (buf, map) = field_rgb(&img, FIELD_IMAGE_SIZE).unwrap();
    let (lo, hi) = colour_range(&val, Colormap::Diverging, None).unwrap();
    // The field's shortest wavelength (2 mm) is many spacings long: the interpolation keeps it, to a few colour
    // levels at a particle's centre.
    let k = 200 * 400 + 123;
    let expected = Colormap::Diverging.rgb((val[k] - lo) / (hi - lo));
    let got = pixel(&buf, map.pixel_of(pos[k]));
    assert!(close(got, expected, 4), "{got:?} vs {expected:?}");
}
