//! Reading a snapshot (`snapshots/*.vtu`) into numpy arrays. gearsph writes one layout only (docs: the
//! `gearsph::vtk` module): an XML header naming each array's type, components and offset, then one raw
//! appended block of `UInt64` byte counts and little-endian values. That layout is read here; a general VTK
//! reader (the `vtk` package) would be a heavy dependency for it.

use crate::errors::to_py;
use gearsph::AppError;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};

/// One array of the header.
struct ArrayEntry {
    name: String,
    kind: String,
    components: usize,
    offset: usize,
}

fn bad(path: &Path, what: &str) -> PyErr {
    to_py(AppError::bad_input(format!(
        "{}: not a gearsph snapshot ({what})",
        path.display()
    )))
}

/// The value of attribute `name` in one XML tag.
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

fn entries(header: &str) -> Vec<ArrayEntry> {
    header
        .split("<DataArray")
        .skip(1)
        .filter_map(|tag| {
            let tag = &tag[..tag.find('>')?];
            Some(ArrayEntry {
                name: attribute(tag, "Name")?.to_string(),
                kind: attribute(tag, "type")?.to_string(),
                components: attribute(tag, "NumberOfComponents")
                    .map_or(Some(1), |c| c.parse().ok())?,
                offset: attribute(tag, "offset")?.parse().ok()?,
            })
        })
        .collect()
}

/// The points and point-data arrays of the snapshot at `path`: `points` (n, 3) and each field by its name,
/// shaped (n,) or (n, components).
#[pyfunction]
pub fn read_snapshot<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let bytes = std::fs::read(&path).map_err(|e| to_py(AppError::io(&path, e)))?;
    let marker = b"<AppendedData encoding=\"raw\">";
    let at = bytes
        .windows(marker.len())
        .position(|w| w == marker)
        .ok_or_else(|| bad(&path, "no raw appended data"))?;
    let underscore = bytes[at..]
        .iter()
        .position(|&b| b == b'_')
        .ok_or_else(|| bad(&path, "no data marker"))?;
    let data = &bytes[at + underscore + 1..];
    let header = String::from_utf8_lossy(&bytes[..at]);
    let out = PyDict::new(py);
    for e in entries(&header) {
        if matches!(e.name.as_str(), "connectivity" | "offsets" | "types") {
            continue;
        }
        let bytes = |from: usize, len: usize| -> PyResult<&[u8]> {
            data.get(from..from + len)
                .ok_or_else(|| bad(&path, &format!("array {} is cut short", e.name)))
        };
        let count = bytes(e.offset, 8)?;
        let len = u64::from_le_bytes(count.try_into().expect("8 bytes")) as usize;
        let raw = bytes(e.offset + 8, len)?;
        let array = match e.kind.as_str() {
            "Float64" => values(py, raw, f64::from_le_bytes).into_any(),
            "Int32" => values(py, raw, i32::from_le_bytes).into_any(),
            "Int64" => values(py, raw, i64::from_le_bytes).into_any(),
            "UInt8" => values(py, raw, u8::from_le_bytes).into_any(),
            other => return Err(bad(&path, &format!("array {} of type {other}", e.name))),
        };
        let array = match e.components {
            1 => array,
            c => array.call_method1("reshape", ((-1_i64, c as i64),))?,
        };
        let name = if e.name == "Points" {
            "points"
        } else {
            e.name.as_str()
        };
        out.set_item(name, array)?;
    }
    Ok(out)
}

/// The little-endian values of `raw` as a one-dimensional array.
fn values<'py, T: numpy::Element, const N: usize>(
    py: Python<'py>,
    raw: &[u8],
    from_le: fn([u8; N]) -> T,
) -> Bound<'py, PyArray1<T>> {
    let v: Vec<T> = raw
        .chunks_exact(N)
        .map(|c| from_le(c.try_into().expect("chunks of N bytes")))
        .collect();
    PyArray1::from_vec(py, v)
}
