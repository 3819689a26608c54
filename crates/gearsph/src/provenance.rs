//! Who ran a run, how and when: the provenance recorded in case.toml, summary.json and checkpoints.

use crate::case::Case;
use crate::output::write_atomic;
use crate::AppResult;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Who ran a run, how and when (recorded in case.toml, summary.json and checkpoints).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The command line of the first run.
    pub command_line: String,
    /// Worker threads of the first run.
    pub threads: usize,
    /// Start of the first run, unix seconds.
    pub started_unix_s: f64,
    /// Wall time of all segments so far, s.
    pub wall_time_s: f64,
    /// Each resume, in order.
    pub resumed: Vec<Segment>,
}

/// One resumed part of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Its command line.
    pub command_line: String,
    /// Its worker threads.
    pub threads: usize,
    /// Its start, unix seconds.
    pub started_unix_s: f64,
    /// Its end (or its last checkpoint), unix seconds.
    pub ended_unix_s: f64,
    /// Simulated time it started from, s.
    pub from_time_s: f64,
    /// Step it started from.
    pub from_step: u64,
}

/// Writes case.toml: the resolved case under a header with the program version, the command line, the
/// thread count, the start time, every resume, and (at the end) the end time and status.
pub(crate) fn write_case_toml(
    dir: &Path,
    case: &Case,
    p: &Provenance,
    status: Option<&str>,
) -> AppResult<()> {
    let mut header = format!(
        "gearsph {} resolved case\ncommand: {}\nthreads: {}\nstarted: {}",
        env!("CARGO_PKG_VERSION"),
        one_line(&p.command_line),
        p.threads,
        utc_string(p.started_unix_s)
    );
    for s in &p.resumed {
        header.push_str(&format!(
            "\nresumed: {} (threads: {}) at {}, from t = {:e} s (step {})",
            one_line(&s.command_line),
            s.threads,
            utc_string(s.started_unix_s),
            s.from_time_s,
            s.from_step
        ));
    }
    if let Some(status) = status {
        header.push_str(&format!(
            "\nended: {} ({status})",
            utc_string(unix_seconds())
        ));
    }
    write_atomic(
        &dir.join("case.toml"),
        case.to_resolved_toml(&header).as_bytes(),
    )
}

fn one_line(s: &str) -> String {
    s.replace(['\n', '\r'], " ")
}

/// A unix time as `YYYY-MM-DDTHH:MM:SSZ` (UTC).
pub fn utc_string(unix_s: f64) -> String {
    let secs = unix_s.floor() as i64;
    let days = secs.div_euclid(86_400);
    let rem = secs.rem_euclid(86_400);
    // Civil date from days since 1970-01-01 (H. Hinnant, "chrono-Compatible Low-Level Date Algorithms").
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// Now, in unix seconds.
pub fn unix_seconds() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0)
}
