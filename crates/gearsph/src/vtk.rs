//! VTK XML output for ParaView: particle snapshots (`.vtu`) and their time series (`.pvd`).
//!
//! A snapshot is a VTK XML `UnstructuredGrid` in binary form: every array lives in one
//! `<AppendedData encoding="raw">` block, each array preceded by its byte count as a little-endian `UInt64`
//! (`header_type="UInt64"`, `byte_order="LittleEndian"`). Points are `Float64` triples; every particle is one
//! `VTK_VERTEX` cell so that ParaView shows the particles with any representation. Point-data arrays carry
//! `NumberOfComponents`; ParaView shows 3 components as a vector and 9 as a tensor (row-major).
//!
//! Files are written atomically: the content goes to `<path>.tmp` in the same directory, is flushed, and is
//! then renamed over `path`, so a killed process never leaves a truncated snapshot behind.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::{AppError, AppResult};

/// VTK cell type id of a single point (`VTK_VERTEX` in `vtkCellType.h`).
const VTK_VERTEX: u8 = 1;

/// The values of one point-data array, one of the VTK types gearsph writes.
#[derive(Debug, Clone, Copy)]
pub enum FieldData<'a> {
    /// 64-bit floats (`Float64`): positions, velocities, stresses, densities.
    F64(&'a [f64]),
    /// 32-bit signed integers (`Int32`): ids.
    I32(&'a [i32]),
    /// 8-bit unsigned integers (`UInt8`): flags.
    U8(&'a [u8]),
}

impl FieldData<'_> {
    /// Number of values (points times components).
    pub fn len(&self) -> usize {
        match self {
            FieldData::F64(d) => d.len(),
            FieldData::I32(d) => d.len(),
            FieldData::U8(d) => d.len(),
        }
    }

    /// True when there are no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The VTK XML type name.
    fn vtk_type(&self) -> &'static str {
        match self {
            FieldData::F64(_) => "Float64",
            FieldData::I32(_) => "Int32",
            FieldData::U8(_) => "UInt8",
        }
    }

    /// Size of one value in bytes.
    fn value_size(&self) -> usize {
        match self {
            FieldData::F64(_) => 8,
            FieldData::I32(_) => 4,
            FieldData::U8(_) => 1,
        }
    }

    /// Writes the values as little-endian bytes.
    fn write_le(&self, w: &mut impl Write) -> std::io::Result<()> {
        match self {
            FieldData::F64(d) => d.iter().try_for_each(|v| w.write_all(&v.to_le_bytes())),
            FieldData::I32(d) => d.iter().try_for_each(|v| w.write_all(&v.to_le_bytes())),
            FieldData::U8(d) => w.write_all(d),
        }
    }
}

/// One named point-data array: `components` values per point, point after point
/// (a 3-vector is `x0 y0 z0 x1 y1 z1 ...`; a tensor is 9 values per point, row-major).
#[derive(Debug, Clone, Copy)]
pub struct Field<'a> {
    /// Array name shown in ParaView, e.g. `"von_mises_pa"`.
    pub name: &'a str,
    /// Values per point: 1 scalar, 3 vector, 9 tensor.
    pub components: usize,
    /// The values; their count must be `components` times the number of points.
    pub data: FieldData<'a>,
}

/// Pads 2D positions with z = 0 for VTK, which always stores three coordinates.
pub fn pad3_2d(points: &[[f64; 2]]) -> Vec<[f64; 3]> {
    points.iter().map(|p| [p[0], p[1], 0.0]).collect()
}

/// Writes a binary VTK XML unstructured grid of `points` (one vertex cell each) with the point-data `fields`.
///
/// Errors: [`AppError::BadInput`] when a field has zero components, an empty or duplicated name, or a value
/// count other than `components * points.len()`; [`AppError::Io`] when the file cannot be written.
pub fn write_vtu(path: &Path, points: &[[f64; 3]], fields: &[Field<'_>]) -> AppResult<()> {
    validate_fields(points.len(), fields)?;
    let n = points.len();

    // Appended blocks in file order: fields, points, connectivity, offsets, types. Each block is an 8-byte
    // count followed by the bytes; the `offset` attribute is the block's position after the leading `_`.
    let mut offset: u64 = 0;
    let mut block = |bytes: usize| {
        let at = offset;
        offset += 8 + bytes as u64;
        at
    };
    let field_offsets: Vec<u64> = fields
        .iter()
        .map(|f| block(f.data.len() * f.data.value_size()))
        .collect();
    let points_offset = block(n * 3 * 8);
    let connectivity_offset = block(n * 8);
    let offsets_offset = block(n * 8);
    let types_offset = block(n);

    let mut header = String::new();
    header.push_str("<?xml version=\"1.0\"?>\n");
    header.push_str(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\">\n",
    );
    header.push_str("  <UnstructuredGrid>\n");
    // Writing into a String cannot fail.
    let _ = writeln!(
        header,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
    );
    header.push_str("      <PointData>\n");
    for (f, off) in fields.iter().zip(&field_offsets) {
        let _ = writeln!(
            header,
            "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" \
             offset=\"{off}\"/>",
            f.data.vtk_type(),
            xml_escape(f.name),
            f.components
        );
    }
    header.push_str("      </PointData>\n");
    header.push_str("      <Points>\n");
    let _ = writeln!(
        header,
        "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"appended\" \
         offset=\"{points_offset}\"/>"
    );
    header.push_str("      </Points>\n");
    header.push_str("      <Cells>\n");
    let _ = writeln!(
        header,
        "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" \
         offset=\"{connectivity_offset}\"/>"
    );
    let _ = writeln!(
        header,
        "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"{offsets_offset}\"/>"
    );
    let _ = writeln!(
        header,
        "        <DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"{types_offset}\"/>"
    );
    header.push_str("      </Cells>\n");
    header.push_str("    </Piece>\n");
    header.push_str("  </UnstructuredGrid>\n");
    header.push_str("  <AppendedData encoding=\"raw\">\n   _");

    write_atomically(path, |w| {
        w.write_all(header.as_bytes())?;
        for f in fields {
            w.write_all(&((f.data.len() * f.data.value_size()) as u64).to_le_bytes())?;
            f.data.write_le(w)?;
        }
        w.write_all(&((n * 3 * 8) as u64).to_le_bytes())?;
        for p in points {
            for c in p {
                w.write_all(&c.to_le_bytes())?;
            }
        }
        w.write_all(&((n * 8) as u64).to_le_bytes())?;
        for i in 0..n as i64 {
            w.write_all(&i.to_le_bytes())?;
        }
        w.write_all(&((n * 8) as u64).to_le_bytes())?;
        for i in 1..=n as i64 {
            w.write_all(&i.to_le_bytes())?;
        }
        w.write_all(&(n as u64).to_le_bytes())?;
        w.write_all(&vec![VTK_VERTEX; n])?;
        w.write_all(b"\n  </AppendedData>\n</VTKFile>\n")
    })
}

/// Writes a ParaView collection (`.pvd`) listing `entries` as `(time in s, data file path relative to the
/// pvd's directory)`, in the given order.
///
/// Errors: [`AppError::BadInput`] for a time that is not finite or an empty file name; [`AppError::Io`] when
/// the file cannot be written.
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> AppResult<()> {
    let mut text = String::new();
    text.push_str("<?xml version=\"1.0\"?>\n");
    text.push_str("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
    text.push_str("  <Collection>\n");
    for (time, file) in entries {
        if !time.is_finite() {
            return Err(AppError::bad_input(format!(
                "pvd {}: time {time} of `{file}` is not a finite number",
                path.display()
            )));
        }
        if file.is_empty() {
            return Err(AppError::bad_input(format!(
                "pvd {}: empty file name at time {time:e} s",
                path.display()
            )));
        }
        let _ = writeln!(
            text,
            "    <DataSet timestep=\"{time:e}\" group=\"\" part=\"0\" file=\"{}\"/>",
            xml_escape(file)
        );
    }
    text.push_str("  </Collection>\n");
    text.push_str("</VTKFile>\n");
    write_atomically(path, |w| w.write_all(text.as_bytes()))
}

/// Checks every field against the point count; names the offending field.
fn validate_fields(points: usize, fields: &[Field<'_>]) -> AppResult<()> {
    for (i, f) in fields.iter().enumerate() {
        if f.name.is_empty() {
            return Err(AppError::bad_input(format!(
                "vtk field #{i} has an empty name"
            )));
        }
        if f.components == 0 {
            return Err(AppError::bad_input(format!(
                "vtk field `{}` has 0 components; at least 1 is needed",
                f.name
            )));
        }
        let expected = f.components.checked_mul(points);
        if expected != Some(f.data.len()) {
            return Err(AppError::bad_input(format!(
                "vtk field `{}` has {} values; {} components x {points} points = {} expected",
                f.name,
                f.data.len(),
                f.components,
                f.components.saturating_mul(points)
            )));
        }
        if fields[..i].iter().any(|g| g.name == f.name) {
            return Err(AppError::bad_input(format!(
                "vtk field `{}` is given twice",
                f.name
            )));
        }
    }
    Ok(())
}

/// Escapes the characters that may not appear verbatim in an XML attribute value.
fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(c),
        }
    }
    out
}

/// `<path>.tmp`, next to `path`.
fn temporary_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Writes through `body` into `<path>.tmp`, flushes it and renames it to `path`; removes the temporary file
/// when anything fails.
pub(crate) fn write_atomically(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> AppResult<()> {
    let tmp = temporary_path(path);
    let result = File::create(&tmp)
        .and_then(|file| {
            let mut w = BufWriter::with_capacity(1 << 20, file);
            body(&mut w)?;
            w.flush()?;
            w.into_inner().map_err(|e| e.into_error())?.sync_data()
        })
        .and_then(|()| std::fs::rename(&tmp, path));
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        AppError::io(path, e)
    })
}
