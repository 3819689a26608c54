//! Robust runs: a failing simulation keeps its data and says what, where and when; interpenetrating bodies
//! stop the run; an interrupted (Ctrl-C) or killed run resumes from its checkpoint to results identical, bit
//! for bit, to the uninterrupted run; a killed run leaves only complete files; bad checkpoints are refused.

mod common;

use common::{gearsph_bin, read_vtu, temp_dir};

use gearsph::case::Case;
use gearsph::commands::resume::resume_dir;
use gearsph::run::{run_case_with, Fault, RunControl, RunOptions};
use gearsph::AppError;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// The embedded block impact (two steel blocks at 1 m/s) with these overrides.
fn blocks(overrides: &[&str]) -> Case {
    let text = gearsph::case::embedded::get("block-impact").unwrap().text;
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Case::from_toml(text, "block-impact", &o).unwrap()
}

/// A small block impact: 1600 particles, 0.5 mm spacing.
const SMALL: [&str; 3] = [
    "discretization.spacing=0.5e-3",
    "solver.end_time=3e-6",
    "output.snapshot_interval=0.5e-6",
];

/// The case the command-line tests run: 6400 particles, 0.25 mm spacing, about 330 steps.
const LONGER: [&str; 3] = [
    "discretization.spacing=0.25e-3",
    "solver.end_time=5e-6",
    "output.snapshot_interval=0.25e-6",
];

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&read(&dir.join("summary.json"))).unwrap()
}

/// The files a run's results consist of (relative paths, sorted): everything except the provenance-bearing
/// summary.json and case.toml, the checkpoint and the figures.
fn result_files(dir: &Path) -> Vec<String> {
    let mut v = Vec::new();
    for sub in ["", "snapshots"] {
        for e in std::fs::read_dir(dir.join(sub)).unwrap().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let rel = if sub.is_empty() {
                name.clone()
            } else {
                format!("{sub}/{name}")
            };
            let skip = ["summary.json", "case.toml", "checkpoint.bin"].contains(&name.as_str());
            if e.path().is_file() && !skip {
                v.push(rel);
            }
        }
    }
    v.sort();
    v
}

/// Asserts that two runs produced the same result files, byte for byte.
fn assert_same_results(a: &Path, b: &Path) {
    let fa = result_files(a);
    assert_eq!(fa, result_files(b), "file lists of {a:?} and {b:?}");
    assert!(fa.iter().any(|f| f == "history.csv") && fa.iter().any(|f| f.ends_with(".vtu")));
    for f in &fa {
        assert!(read(&a.join(f)) == read(&b.join(f)), "{f} differs");
    }
}

/// Checks that a VTU file written by gearsph is complete ([`read_vtu`]); returns the Float64 arrays by name.
fn check_vtu(path: &Path) -> Result<Vec<(String, Vec<f64>)>, String> {
    read_vtu(path).map(|v| v.float_arrays())
}

/// Checks that a CSV file is complete: newline-terminated, every row with the header's column count.
fn check_csv(path: &Path) {
    let text = String::from_utf8(read(path)).unwrap();
    assert!(text.ends_with('\n'), "{} is cut", path.display());
    let mut lines = text.lines();
    let columns = lines.next().unwrap().split(',').count();
    for (k, l) in lines.enumerate() {
        assert_eq!(l.split(',').count(), columns, "{} row {k}", path.display());
    }
}

/// Checks that snapshots.pvd is complete XML and that every snapshot it lists is complete.
fn check_pvd(dir: &Path) -> usize {
    let text = String::from_utf8(read(&dir.join("snapshots.pvd"))).unwrap();
    let mut reader = quick_xml::Reader::from_str(&text);
    let mut files = Vec::new();
    let mut depth = 0i32;
    loop {
        match reader
            .read_event()
            .expect("snapshots.pvd is well-formed XML")
        {
            quick_xml::events::Event::Start(_) => depth += 1,
            quick_xml::events::Event::End(_) => depth -= 1,
            quick_xml::events::Event::Empty(e) if e.name().as_ref() == b"DataSet" => {
                let f = e.try_get_attribute("file").unwrap().unwrap();
                files.push(String::from_utf8(f.value.to_vec()).unwrap());
            }
            quick_xml::events::Event::Eof => break,
            _ => {}
        }
    }
    assert_eq!(depth, 0, "snapshots.pvd is not closed");
    for f in &files {
        check_vtu(&dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
    }
    files.len()
}

#[test]
fn injected_nan_fails_with_exit_3_and_keeps_the_last_good_state() {
    let dir = temp_dir("robust", "nan");
    // The paper's scheme: its stress is integrated state, so a NaN put into it stays (the total-Lagrangian
    // stress is recomputed from the positions every step).
    let mut o = SMALL.to_vec();
    o.push("solver.scheme=\"paper\"");
    let case = blocks(&o);
    let control = RunControl {
        fault: Some(Fault::NanStress {
            step: 30,
            particle: 39,
        }),
        ..RunControl::default()
    };
    let err = run_case_with(&case, &RunOptions::new(&dir), &control).unwrap_err();
    assert!(matches!(err, AppError::SimulationFailed(_)), "{err}");
    assert_eq!(err.exit_code(), 3);
    let msg = err.to_string();
    for part in [
        "is not finite",
        "particle ",
        "of body ",
        "step ",
        "t = ",
        "snapshot_",
    ] {
        assert!(msg.contains(part), "`{part}` missing from: {msg}");
    }
    let s = summary(&dir);
    assert_eq!(s["status"], "failed");
    let f = &s["failure"];
    assert_eq!(f["kind"], "non_finite");
    assert_eq!(f["last_good_step"], 30);
    assert_eq!(s["steps"], 30, "the state written is the last good one");
    assert!(f["particle"].is_u64() && f["body_name"].is_string() && f["time_s"].is_f64());
    check_csv(&dir.join("history.csv"));
    check_csv(&dir.join("probes.csv"));
    let history = String::from_utf8(read(&dir.join("history.csv"))).unwrap();
    assert!(history.lines().count() > 10 && !history.contains("NaN"));
    assert!(history.lines().next().unwrap().ends_with(
        ",min_body_distance_m,contact_width_m,hourglass_energy_j,max_contact_pressure_pa"
    ));
    // The last snapshot is the state after step 30, complete and finite.
    let last = s["last_snapshot"].as_str().unwrap();
    let fields = check_vtu(&dir.join(last)).unwrap();
    assert!(fields.iter().all(|(_, v)| v.iter().all(|x| x.is_finite())));
    assert_eq!(check_pvd(&dir), s["snapshots"].as_u64().unwrap() as usize);
    let _ = std::fs::remove_dir_all(&dir);
}

/// With the surface contact: a particle of the left block at the middle of the interface (particle 439: column
/// 39 of 40, row 10 of 20) pushed 1.2 dx into the right block in one step carries its surface point through the
/// right block's surface; the run fails (exit 3) and says where.
#[test]
fn a_surface_pushed_through_another_stops_the_run() {
    let dir = temp_dir("robust", "passed-through");
    let case = blocks(&SMALL);
    assert_eq!(case.solver.contact.name(), "surface");
    let control = RunControl {
        fault: Some(Fault::Displace {
            step: 12,
            particle: 439,
            by: [0.6e-3, 0.0, 0.0],
        }),
        ..RunControl::default()
    };
    let err = run_case_with(&case, &RunOptions::new(&dir), &control).unwrap_err();
    assert_eq!(err.exit_code(), 3, "{err}");
    let msg = err.to_string();
    // Found by the step (a surface point passed through) or by the next history row's check (a surface deeper
    // than dx/2 inside another), whichever comes first.
    assert!(
        msg.contains("through another body's surface") || msg.contains("penetrates another body"),
        "{msg}"
    );
    let s = summary(&dir);
    assert_eq!(s["failure"]["kind"], "interpenetration");
    assert!(
        s["failure"]["step"].as_u64().unwrap() <= 13,
        "{}",
        s["failure"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn interpenetrating_bodies_stop_the_run() {
    let dir = temp_dir("robust", "interpenetration");
    let mut o = SMALL.to_vec();
    o.push("output.history_interval=1e-8");
    // The particle-pair penalty contact, whose check is the particle distance (the surface contact's is below).
    o.push("solver.contact=\"penalty\"");
    let case = blocks(&o);
    // Particle 39 is the left block's particle at the interface, x = -dx/2; 0.6 dx puts it 0.4 dx from the
    // right block's first particle.
    let control = RunControl {
        fault: Some(Fault::Displace {
            step: 12,
            particle: 39,
            by: [0.3e-3, 0.0, 0.0],
        }),
        ..RunControl::default()
    };
    let err = run_case_with(&case, &RunOptions::new(&dir), &control).unwrap_err();
    assert_eq!(err.exit_code(), 3, "{err}");
    let msg = err.to_string();
    assert!(
        msg.contains("bodies `left` and `right` interpenetrate") && msg.contains("step 12"),
        "{msg}"
    );
    let s = summary(&dir);
    assert_eq!(s["failure"]["kind"], "interpenetration");
    assert_eq!(s["failure"]["particle"], 39);
    let history = String::from_utf8(read(&dir.join("history.csv"))).unwrap();
    let header: Vec<&str> = history.lines().next().unwrap().split(',').collect();
    let k = header
        .iter()
        .position(|c| *c == "min_body_distance_m")
        .unwrap();
    let d: Vec<f64> = history
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect();
    assert!((d[0] - 0.5e-3).abs() < 1e-9, "touching blocks: one spacing");
    assert!(*d.last().unwrap() < 0.25e-3);
    check_vtu(&dir.join(s["last_snapshot"].as_str().unwrap())).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn interrupted_and_resumed_run_matches_the_uninterrupted_one_bit_for_bit() {
    let case = blocks(&SMALL);
    let whole = temp_dir("robust", "whole");
    let control = RunControl {
        checkpoint_interval: Some(1e-6),
        ..RunControl::default()
    };
    run_case_with(&case, &RunOptions::new(&whole), &control).unwrap();
    assert_eq!(summary(&whole)["status"], "completed");

    // Stopped at 1.3 us as Ctrl-C would stop it: outputs so far, a checkpoint, exit code 130.
    let parts = temp_dir("robust", "parts");
    let stopping = RunControl {
        stop_at_time: Some(1.3e-6),
        ..control.clone()
    };
    let err = run_case_with(&case, &RunOptions::new(&parts), &stopping).unwrap_err();
    assert!(matches!(err, AppError::Interrupted));
    assert_eq!(err.exit_code(), 130);
    let s = summary(&parts);
    assert_eq!(s["status"], "interrupted");
    assert_eq!(s["checkpoint"], "checkpoint.bin");
    check_csv(&parts.join("history.csv"));
    check_pvd(&parts);

    // A checkpoint of a changed case, a damaged one and one of another version are refused with exit 2.
    let changed = temp_dir("robust", "changed");
    copy_dir(&parts, &changed);
    let text = std::fs::read_to_string(changed.join("case.toml")).unwrap();
    let edited = text.replacen("cfl = 0.3", "cfl = 0.25", 1);
    assert_ne!(text, edited);
    std::fs::write(changed.join("case.toml"), edited).unwrap();
    let err = resume_dir(&RunOptions::new(&changed), &RunControl::default()).unwrap_err();
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains("another case"), "{err}");
    std::fs::write(changed.join("case.toml"), &text).unwrap();
    let mut bytes = read(&changed.join("checkpoint.bin"));
    bytes[1000] ^= 0x10;
    std::fs::write(changed.join("checkpoint.bin"), &bytes).unwrap();
    let err = resume_dir(&RunOptions::new(&changed), &RunControl::default()).unwrap_err();
    assert!(err.to_string().contains("checksum"), "{err}");
    bytes[1000] ^= 0x10;
    let version = env!("CARGO_PKG_VERSION").as_bytes();
    let at = bytes
        .windows(version.len())
        .position(|w| w == version)
        .unwrap();
    bytes[at] = if bytes[at] == b'9' { b'8' } else { b'9' };
    let body = bytes.len() - 4;
    let sum = crc32fast::hash(&bytes[..body]).to_le_bytes();
    bytes[body..].copy_from_slice(&sum);
    std::fs::write(changed.join("checkpoint.bin"), &bytes).unwrap();
    let err = resume_dir(&RunOptions::new(&changed), &RunControl::default()).unwrap_err();
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains("written by gearsph"), "{err}");
    let _ = std::fs::remove_dir_all(&changed);

    let resumed = resume_dir(&RunOptions::new(&parts), &RunControl::default()).unwrap();
    assert_eq!(resumed.summary["status"], "completed");
    assert_eq!(resumed.summary["resumed"].as_array().unwrap().len(), 1);
    assert_eq!(
        resumed.summary["peak_von_mises_pa"],
        summary(&whole)["peak_von_mises_pa"]
    );
    assert_same_results(&whole, &parts);

    // A run killed after its last periodic checkpoint: resuming from it rewrites every later output.
    let killed = temp_dir("robust", "after-checkpoint");
    copy_dir(&whole, &killed);
    for f in ["history.csv", "probes.csv", "snapshots.pvd", "summary.json"] {
        std::fs::remove_file(killed.join(f)).unwrap();
    }
    resume_dir(&RunOptions::new(&killed), &RunControl::default()).unwrap();
    assert_same_results(&whole, &killed);
    for d in [whole, parts, killed] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn a_checkpoint_of_the_old_byte_format_is_refused_naming_the_format() {
    let dir = temp_dir("robust", "old-format");
    let stopping = RunControl {
        stop_at_time: Some(0.2e-6),
        ..RunControl::default()
    };
    let err = run_case_with(&blocks(&SMALL), &RunOptions::new(&dir), &stopping).unwrap_err();
    assert_eq!(err.exit_code(), 130);
    // Format 1, hand-written: the magic, the format as a little-endian u32, the program version after its
    // u64 length, the case fingerprint, ...
    let version = env!("CARGO_PKG_VERSION");
    let mut old = b"GEARSPHK".to_vec();
    old.extend(1u32.to_le_bytes());
    old.extend((version.len() as u64).to_le_bytes());
    old.extend(version.as_bytes());
    old.extend([0u8; 64]);
    std::fs::write(dir.join("checkpoint.bin"), &old).unwrap();
    let err = resume_dir(&RunOptions::new(&dir), &RunControl::default()).unwrap_err();
    assert_eq!(err.exit_code(), 2);
    let message = err.to_string();
    let expected = format!(
        "format version 1, this build reads format version {}",
        gearsph::checkpoint::FORMAT_VERSION
    );
    assert!(message.contains(&expected), "{message}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn resumed_gear_run_has_the_same_profiles_and_figures() {
    let o: Vec<String> = [
        "discretization.spacing=0.4e-3",
        "solver.end_time=1.2e-6",
        "output.snapshot_interval=0.3e-6",
        "output.profile_times=[0.4e-6, 1e-6]",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let text = gearsph::case::embedded::get("paper-60rpm").unwrap().text;
    let case = Case::from_toml(text, "paper-60rpm", &o).unwrap();
    let with_figures = |dir: &Path| RunOptions {
        figures: true,
        ..RunOptions::new(dir)
    };
    let whole = temp_dir("robust", "gear-whole");
    run_case_with(&case, &with_figures(&whole), &RunControl::default()).unwrap();
    let parts = temp_dir("robust", "gear-parts");
    let stopping = RunControl {
        stop_at_time: Some(0.7e-6),
        ..RunControl::default()
    };
    let err = run_case_with(&case, &with_figures(&parts), &stopping).unwrap_err();
    assert_eq!(err.exit_code(), 130);
    assert!(parts.join("profile_0.4us.csv").is_file());
    let r = resume_dir(&with_figures(&parts), &RunControl::default()).unwrap();
    assert_eq!(r.profiles.len(), 2);
    assert_eq!(r.frames.len(), 5);
    assert_same_results(&whole, &parts);
    assert!(result_files(&whole).contains(&"profile_1us.csv".to_string()));
    let a = summary(&whole);
    let b = summary(&parts);
    assert_eq!(a["profiles"], b["profiles"]);
    assert_eq!(a["peak_position_m"], b["peak_position_m"]);
    for e in std::fs::read_dir(whole.join("figures")).unwrap().flatten() {
        let other = parts.join("figures").join(e.file_name());
        assert!(
            read(&e.path()) == read(&other),
            "{:?} differs",
            e.file_name()
        );
    }
    for d in [whole, parts] {
        let _ = std::fs::remove_dir_all(d);
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to.join("snapshots")).unwrap();
    for sub in ["", "snapshots"] {
        for e in std::fs::read_dir(from.join(sub)).unwrap().flatten() {
            if e.path().is_file() {
                std::fs::copy(e.path(), to.join(sub).join(e.file_name())).unwrap();
            }
        }
    }
}

/// The uninterrupted run of [`LONGER`], made once for the command-line tests.
fn longer_reference() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = temp_dir("robust", "longer-whole");
        run_case_with(
            &blocks(&LONGER),
            &RunOptions::new(&dir),
            &RunControl::default(),
        )
        .unwrap();
        dir
    })
}

/// Starts `gearsph run` on [`LONGER`] into `dir` with one thread and checkpoints every 0.5 us.
fn spawn_longer(dir: &Path) -> std::process::Child {
    let mut cmd = gearsph_bin();
    cmd.args(["run", "block-impact", "--out", dir.to_str().unwrap()]);
    for o in LONGER {
        cmd.args(["--set", o]);
    }
    cmd.args([
        "--no-figures",
        "--threads",
        "1",
        "--checkpoint-interval",
        "0.5e-6",
    ])
    .stdout(std::process::Stdio::null())
    .stderr(std::process::Stdio::piped())
    .spawn()
    .unwrap()
}

/// Waits until `path` exists (or panics after a minute).
fn wait_for(path: &Path) {
    let t0 = Instant::now();
    while !path.exists() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "{path:?} never came"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn resume_cli(dir: &Path) -> i32 {
    let out = gearsph_bin()
        .args([
            "resume",
            dir.to_str().unwrap(),
            "--no-figures",
            "--threads",
            "2",
        ])
        .output()
        .unwrap();
    out.status.code().unwrap_or(-1)
}

#[cfg(unix)]
#[test]
fn ctrl_c_stops_the_binary_with_130_and_resume_finishes_the_run() {
    let dir = temp_dir("robust", "ctrl-c");
    let child = spawn_longer(&dir);
    wait_for(&dir.join("snapshots/snapshot_0002.vtu"));
    let sent = std::process::Command::new("sh")
        .args(["-c", &format!("kill -INT {}", child.id())])
        .status()
        .unwrap();
    assert!(sent.success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("gearsph resume"), "{stderr}");
    let s = summary(&dir);
    assert_eq!(s["status"], "interrupted");
    assert!(s["simulated_time_s"].as_f64().unwrap() < 5e-6);
    assert!(dir.join("checkpoint.bin").is_file());
    assert_eq!(check_pvd(&dir), s["snapshots"].as_u64().unwrap() as usize);
    assert_eq!(resume_cli(&dir), 0);
    let s = summary(&dir);
    assert_eq!(s["status"], "completed");
    assert_eq!(s["resumed"][0]["threads"], 2);
    assert_same_results(longer_reference(), &dir);
    let _ = std::fs::remove_dir_all(&dir);
}

#[cfg(unix)]
#[test]
fn a_killed_run_leaves_complete_files_and_resumes_to_the_same_results() {
    let dir = temp_dir("robust", "killed");
    let mut child = spawn_longer(&dir);
    wait_for(&dir.join("checkpoint.bin"));
    wait_for(&dir.join("snapshots/snapshot_0004.vtu"));
    child.kill().unwrap();
    let status = child.wait().unwrap();
    assert!(!status.success(), "the run ended before it was killed");
    // What a killed run leaves: case.toml, history.csv and probes.csv as of the last snapshot or checkpoint,
    // snapshots.pvd listing only complete snapshots, complete snapshots, the last checkpoint; no summary.json
    // (written at the end); at most a `*.tmp` of a write in progress, which no reader opens.
    assert!(
        !dir.join("summary.json").exists(),
        "a killed run wrote summary.json"
    );
    Case::from_toml(
        &std::fs::read_to_string(dir.join("case.toml")).unwrap(),
        "case.toml",
        &[],
    )
    .unwrap();
    check_csv(&dir.join("history.csv"));
    check_csv(&dir.join("probes.csv"));
    assert!(check_pvd(&dir) >= 4);
    for e in std::fs::read_dir(dir.join("snapshots")).unwrap().flatten() {
        let p = e.path();
        if p.extension().is_some_and(|x| x == "vtu") {
            check_vtu(&p).unwrap_or_else(|err| panic!("{p:?}: {err}"));
        }
    }
    assert_eq!(resume_cli(&dir), 0);
    let leftovers: Vec<String> = result_files(&dir)
        .into_iter()
        .filter(|f| f.ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    assert_same_results(longer_reference(), &dir);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_warns_about_very_long_runs() {
    let w = gearsph::run::long_run_warning(3.6e10).unwrap();
    assert!(
        w.contains("3.600e10 particle-steps") && w.contains("10.0 h"),
        "{w}"
    );
    assert!(gearsph::run::long_run_warning(1e9).is_none());
    // 1600 particles over 1 s of simulated time: about 5e10 particle-steps.
    let case = blocks(&[
        "discretization.spacing=0.5e-3",
        "solver.end_time=1.0",
        "output.snapshot_interval=0.1",
    ]);
    let text = gearsph::run::describe_case(&case).unwrap();
    assert!(text.contains("warning: a long run"), "{text}");
}
