//! Graded gear surfaces (`discretization.surface_spacing` below `spacing`): the contact pressure against Hertz
//! in the gear case, the flank maximum following the contact, and convergence with the surface spacing.

mod common;

use gearsph::case::Case;
use gearsph::gear_stress::hertz_deviation;
use gearsph::run::{run_case, RunOptions, RunResult};
use sph::ElasticMaterial;

/// The paper's pair at 240 rpm, the recommended scheme, graded surfaces of `surface` spacing, up to `end`.
fn run(name: &str, surface: f64, end: f64, extra: &[String]) -> RunResult {
    let mut o = vec![
        "solver.scheme=\"recommended\"".to_string(),
        "gear_pair.driver.speed_rpm=240".to_string(),
        format!("discretization.surface_spacing={surface:e}"),
        format!("solver.end_time={end:e}"),
        "output.profile_times=[]".to_string(),
        "output.snapshot_interval=1.0".to_string(),
    ];
    o.extend(extra.iter().cloned());
    let case = Case::from_toml("", name, &o).unwrap();
    let dir = common::temp_dir("graded", name);
    let r = run_case(&case, &RunOptions::new(&dir)).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    r
}

/// [`hertz_deviation`] of a run of the default (steel) gears.
fn hertz(r: &RunResult) -> (f64, usize) {
    hertz_deviation(
        &r.history.column("contact_force_n").unwrap(),
        &r.history.column("max_contact_pressure_pa").unwrap(),
        r.summary["gear_pair"]["reduced_radius_m"].as_f64().unwrap(),
        &ElasticMaterial::STEEL,
    )
}

/// CI size: surface spacing 40 um, the first 3 us (the force rises through half its peak from 1.5 us). Measured:
/// within 14.0% (0.86-0.88 p0); at 20 um over 10 us within 8.7% (the ignored test below).
#[test]
fn contact_pressure_follows_hertz_in_the_gear_case() {
    let r = run("hertz40", 40e-6, 3e-6, &[]);
    let (worst, rows) = hertz(&r);
    println!("surface spacing 40 um, 0-3 us: max contact pressure within {:.2}% of Hertz over {rows} rows", 100.0 * worst);
    assert!(rows > 20, "{rows}");
    assert!(worst < 0.15, "{worst}");
}

/// The done-when of the graded surfaces: 20 um, 0-10 us, every row above half the peak force within 10% of
/// Hertz. Measured: 8.7%, 11375 steps of 17398 particles.
#[test]
#[ignore = "about 2.5 minutes on 2 cores; run with --ignored"]
fn contact_pressure_within_10_percent_of_hertz_at_20_um() {
    let r = run("hertz20", 20e-6, 10e-6, &[]);
    let (worst, rows) = hertz(&r);
    println!(
        "surface spacing 20 um, 0-10 us: within {:.2}% of Hertz over {rows} rows",
        100.0 * worst
    );
    assert!(rows > 100, "{rows}");
    assert!(worst < 0.10, "{worst}");
}

/// Surface spacings 80, 40 and 20 um, 0-10 us: the peak contact force and the peak root stress, their changes
/// and the observed order of convergence; between 40 and 20 um the force within 3% and the root stress within
/// 5%.
#[test]
#[ignore = "about 3.5 minutes on 2 cores; run with --ignored"]
fn peak_force_and_root_stress_converge_with_the_surface_spacing() {
    let peaks: Vec<(f64, f64, f64)> = [80e-6, 40e-6, 20e-6]
        .iter()
        .map(|&s| {
            let r = run(&format!("conv{}", (s * 1e6) as u32), s, 10e-6, &[]);
            let f = r.summary["peak_contact_force_n"].as_f64().unwrap();
            let root = r.summary["peak_root_stress_pa"].as_f64().unwrap();
            println!("surface spacing {:.0} um: peak contact force {f:.0} N/m, peak root stress {:.2} MPa", s * 1e6, root / 1e6);
            (s, f, root)
        })
        .collect();
    // The observed order of changes that shrink without changing sign; none otherwise.
    let order = |a: f64, b: f64, c: f64| -> String {
        let (e1, e2) = (b - a, c - b);
        if e1 * e2 > 0.0 && e2.abs() < e1.abs() {
            format!("{:.2}", (e1 / e2).log2())
        } else {
            format!(
                "none (changes {:+.3}%, {:+.3}%)",
                100.0 * e1 / a,
                100.0 * e2 / b
            )
        }
    };
    let (f, root): (Vec<f64>, Vec<f64>) = peaks.iter().map(|p| (p.1, p.2)).unzip();
    println!(
        "observed order: contact force {}, root stress {}",
        order(f[0], f[1], f[2]),
        order(root[0], root[1], root[2])
    );
    assert!((f[2] / f[1] - 1.0).abs() < 0.03, "{f:?}");
    assert!((root[2] / root[1] - 1.0).abs() < 0.05, "{root:?}");
}

/// The first contact at roll angles 12 and 28 deg (contact radii 86.3 and 82.4 mm on the driven gear), graded
/// surfaces of 40 um: the maximum of the driven flank's von Mises profile at 10 us lies within 0.25 module of
/// the contact point. (At 28 deg the contact force is down to 15% of its peak by 10 us; a profile interpolated
/// with the coarse spacing's kernel, 0.1 mm inside, misses the contact stress there, and the root's bending
/// stress wins, 0.6 module below.)
#[test]
fn flank_maximum_follows_the_contact_with_graded_surfaces() {
    let module = 4e-3;
    for contact in ["12.0", "28.0"] {
        let r = run(
            &format!("follow{contact}"),
            40e-6,
            10e-6,
            &[
                format!("gear_pair.contact={contact}"),
                "output.profile_times=[10e-6]".to_string(),
            ],
        );
        let at = r.summary["gear_pair"]["contact_radius_driven_m"]
            .as_f64()
            .unwrap();
        let max = r.summary["profiles"][0]["max_radius_m"].as_f64().unwrap();
        println!(
            "contact at {contact} deg: first contact at r = {:.3} mm, flank maximum at {:.3} mm ({:+.4} module)",
            at * 1e3,
            max * 1e3,
            (max - at) / module
        );
        assert!((max - at).abs() < 0.25 * module, "{contact}: {max} vs {at}");
    }
}

/// Graded surfaces the model cannot build are refused at reading, naming the key, the value and what is
/// allowed.
#[test]
fn graded_surfaces_that_cannot_be_built_are_refused() {
    for (overrides, key, allowed) in [
        (
            vec!["discretization.surface_spacing=0.3e-3"],
            "discretization.surface_spacing",
            "(0, discretization.spacing",
        ),
        (
            vec!["discretization.surface_spacing=-1e-6"],
            "discretization.surface_spacing",
            "(0, discretization.spacing",
        ),
        (
            vec!["discretization.grading=2.5"],
            "discretization.grading",
            "(1, 2]",
        ),
        (
            vec!["discretization.grading=1.0"],
            "discretization.grading",
            "(1, 2]",
        ),
        (
            vec![
                "discretization.surface_spacing=20e-6",
                "solver.scheme=\"paper\"",
            ],
            "discretization.surface_spacing",
            "total_lagrangian",
        ),
        (
            vec!["discretization.surface_spacing=20e-6", "domain.dimension=3"],
            "discretization.surface_spacing",
            "2D",
        ),
    ] {
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        let e = Case::from_toml("", "refused", &o).unwrap_err().to_string();
        assert!(e.contains(key) && e.contains(allowed), "{overrides:?}: {e}");
    }
    // Allowed: graded with the recommended scheme in 2D.
    let o = vec!["discretization.surface_spacing=40e-6".to_string()];
    assert!(Case::from_toml("", "graded", &o).is_ok());
}
