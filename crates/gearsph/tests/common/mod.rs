//! Shared helpers of the gearsph tests: temporary directories, the command line (through the library or the
//! built binary) and a reader of the VTU files gearsph writes.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// `<system temp>/gearsph-<tag>-<process id>-<name>`, removed if it exists (not created).
pub fn temp_dir(tag: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearsph-{tag}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The time the paper pair's driver (z1 = 21, m = 4 mm, alpha = 20 deg) at `rpm` takes to close a gap `gap`
/// along the line of action: g / (omega r_b1), s.
pub fn paper_gap_closing_time(gap: f64, rpm: f64) -> f64 {
    let omega = rpm * std::f64::consts::TAU / 60.0;
    let rb1 = 0.5 * 4e-3 * 21.0 * 20f64.to_radians().cos();
    gap / (omega * rb1)
}

/// Runs the command line `gearsph ARGS` through the library; returns the exit code.
pub fn run_lib(args: &[&str]) -> i32 {
    let mut v = vec!["gearsph".to_string()];
    v.extend(args.iter().map(|s| s.to_string()));
    gearsph::cli::run_args(&v)
}

/// The built `gearsph` binary, to be given arguments.
pub fn gearsph_bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearsph"))
}

/// Runs the built binary with `args`; returns (exit code, stdout, stderr).
pub fn run_bin(args: &[&str]) -> (i32, String, String) {
    let out = gearsph_bin().args(args).output().expect("run gearsph");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// One `<DataArray>` of a VTU header.
#[derive(Debug)]
pub struct ArrayHeader {
    /// VTK type name, e.g. `Float64`.
    pub vtk_type: String,
    /// Array name.
    pub name: String,
    /// Components per point.
    pub components: usize,
    /// Offset of its block in the appended data.
    pub offset: usize,
}

/// A VTU file read back: header attributes and the raw bytes of each appended array, in file order.
pub struct Vtu {
    /// NumberOfPoints.
    pub points: usize,
    /// NumberOfCells.
    pub cells: usize,
    /// Each array's header and raw bytes.
    pub arrays: Vec<(ArrayHeader, Vec<u8>)>,
}

impl Vtu {
    /// The array called `name` (panics when missing).
    pub fn array(&self, name: &str) -> &(ArrayHeader, Vec<u8>) {
        self.arrays
            .iter()
            .find(|(h, _)| h.name == name)
            .unwrap_or_else(|| panic!("array {name} missing"))
    }

    /// The Float64 arrays by name.
    pub fn float_arrays(&self) -> Vec<(String, Vec<f64>)> {
        self.arrays
            .iter()
            .filter(|(h, _)| h.vtk_type == "Float64")
            .map(|(h, raw)| (h.name.clone(), f64s(raw)))
            .collect()
    }
}

/// The value of attribute `key` in the XML element text `element`.
fn attribute(element: &str, key: &str) -> Option<String> {
    let pattern = format!(" {key}=\"");
    let start = element.find(&pattern)? + pattern.len();
    let end = start + element[start..].find('"')?;
    Some(element[start..end].to_string())
}

/// Reads a VTU file written by gearsph and checks that it is complete: the XML header (unstructured grid,
/// little-endian, UInt64 headers, appended arrays), every appended block at the offset the header gives, one
/// after the other with its byte count, and the closing tags.
pub fn read_vtu(path: &Path) -> Result<Vtu, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let marker = b"<AppendedData encoding=\"raw\">";
    let appended_tag = bytes
        .windows(marker.len())
        .position(|w| w == marker)
        .ok_or("no appended data")?;
    let header = std::str::from_utf8(&bytes[..appended_tag]).map_err(|e| e.to_string())?;
    let element = |tag: &str| -> Result<&str, String> {
        let at = header.find(tag).ok_or(format!("no {tag}"))?;
        let e = &header[at..];
        Ok(&e[..e.find('>').ok_or("unclosed element")?])
    };
    let root = element("<VTKFile")?;
    let expect = |e: &str, key: &str, want: &str| match attribute(e, key) {
        Some(v) if v == want => Ok(()),
        other => Err(format!("{key} = {other:?}, expected {want}")),
    };
    if !header.starts_with("<?xml") {
        return Err("no XML declaration".into());
    }
    expect(root, "type", "UnstructuredGrid")?;
    expect(root, "byte_order", "LittleEndian")?;
    expect(root, "header_type", "UInt64")?;
    let piece = element("<Piece")?;
    let number = |key: &str| -> Result<usize, String> {
        attribute(piece, key)
            .and_then(|v| v.parse().ok())
            .ok_or(format!("no {key}"))
    };
    let (points, cells) = (number("NumberOfPoints")?, number("NumberOfCells")?);
    let underscore = appended_tag
        + marker.len()
        + bytes[appended_tag + marker.len()..]
            .iter()
            .position(|&b| b == b'_')
            .ok_or("no '_' marker")?;
    let data = &bytes[underscore + 1..];
    let mut arrays = Vec::new();
    let mut at = 0usize;
    let mut rest = header;
    while let Some(start) = rest.find("<DataArray") {
        let e = &rest[start..start + rest[start..].find("/>").ok_or("unclosed DataArray")?];
        expect(e, "format", "appended")?;
        let h = ArrayHeader {
            vtk_type: attribute(e, "type").ok_or("no type")?,
            name: attribute(e, "Name").ok_or("no Name")?,
            components: attribute(e, "NumberOfComponents").map_or(1, |c| c.parse().unwrap_or(0)),
            offset: attribute(e, "offset")
                .and_then(|v| v.parse().ok())
                .ok_or("no offset")?,
        };
        if h.offset != at {
            return Err(format!("{}: offset {}, block at {at}", h.name, h.offset));
        }
        let count: [u8; 8] = data.get(at..at + 8).ok_or("truncated")?.try_into().unwrap();
        let count = u64::from_le_bytes(count) as usize;
        let raw = data.get(at + 8..at + 8 + count).ok_or("truncated block")?;
        arrays.push((h, raw.to_vec()));
        at += 8 + count;
        rest = &rest[start + 1..];
    }
    if &data[at..] != b"\n  </AppendedData>\n</VTKFile>\n" {
        return Err("bad ending".into());
    }
    Ok(Vtu {
        points,
        cells,
        arrays,
    })
}

/// Little-endian f64 values.
pub fn f64s(raw: &[u8]) -> Vec<f64> {
    raw.chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

/// Little-endian i64 values.
pub fn i64s(raw: &[u8]) -> Vec<i64> {
    raw.chunks_exact(8)
        .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

/// Little-endian i32 values.
pub fn i32s(raw: &[u8]) -> Vec<i32> {
    raw.chunks_exact(4)
        .map(|c| i32::from_le_bytes(c.try_into().unwrap()))
        .collect()
}
