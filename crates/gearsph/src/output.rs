//! Writing the run's files: atomic writes, CSV tables, the output directory and the names of its files.

use crate::{AppError, AppResult};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;

/// Name of the checkpoint file in the output directory.
pub const CHECKPOINT_FILE: &str = "checkpoint.bin";

/// File name of the tooth profile at time `t`: `profile_<t in us>us.csv`.
pub fn profile_file_name(t: f64) -> String {
    format!("profile_{}us.csv", format_us(t))
}

/// The face-load table of a 3D gear run at profile time `t`: `face_load_<t>us.csv`.
pub fn face_load_file_name(t: f64) -> String {
    format!("face_load_{}us.csv", format_us(t))
}

/// A time in microseconds for file names: `10`, `2.5`.
pub fn format_us(t: f64) -> String {
    let us = (t * 1e6 * 1000.0).round() / 1000.0;
    let s = format!("{us}");
    s.trim_end_matches(".0").to_string()
}

/// Writes `bytes` to `path` atomically: into `<path>.tmp` first, then renamed, so that a killed process never
/// leaves a truncated file behind.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> AppResult<()> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    let mut f = std::fs::File::create(&tmp).map_err(|e| AppError::io(&tmp, e))?;
    f.write_all(bytes)
        .and_then(|_| f.sync_all())
        .map_err(|e| AppError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| AppError::io(path, e))
}

/// A table with named columns, written as CSV.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Table {
    /// Column names.
    pub columns: Vec<String>,
    /// Rows of values.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// An empty table with these columns.
    pub fn new(columns: Vec<String>) -> Self {
        Table {
            columns,
            rows: Vec::new(),
        }
    }

    /// The values of one column.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }

    /// CSV text (shortest round-trip representation of every value).
    pub fn to_csv(&self) -> String {
        let mut s = self.columns.join(",");
        s.push('\n');
        for r in &self.rows {
            let line: Vec<String> = r.iter().map(|v| format!("{v:e}")).collect();
            s.push_str(&line.join(","));
            s.push('\n');
        }
        s
    }
}

/// Prepares the output directory: refuses an existing, non-empty one unless `force`.
pub fn prepare_dir(dir: &Path, force: bool) -> AppResult<()> {
    if dir.exists() {
        let non_empty = std::fs::read_dir(dir)
            .map_err(|e| AppError::io(dir, e))?
            .next()
            .is_some();
        if non_empty && !force {
            return Err(AppError::bad_input(format!(
                "output directory {} exists and is not empty; pass --force to overwrite it, or --out DIR",
                dir.display()
            )));
        }
    }
    std::fs::create_dir_all(dir.join("snapshots")).map_err(|e| AppError::io(dir, e))
}
