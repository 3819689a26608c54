//! Checkpoints of a run: `checkpoint.bin` in the output directory, from which `gearsph resume DIR` continues
//! the run with results identical, bit for bit, to those of the uninterrupted run.
//!
//! A checkpoint holds, besides the solver's complete state ([`sph::checkpoint`] for the updated-Lagrangian
//! solver, [`sph::total_lagrangian::checkpoint`] for the total-Lagrangian one), everything of the run that
//! determines its later outputs: the history and probe rows taken so far, the snapshot list of snapshots.pvd,
//! the 2D field frames kept for the figures, the tooth profiles taken, the peak von Mises stress (value, time,
//! place), the next output times (history, snapshot, profile, checkpoint), the checkpoint interval, whether
//! figures are rendered, and the provenance (command lines, thread counts, start times, wall time so far).
//! The case itself is not in it: resume reads the output directory's `case.toml`, and the checkpoint records a
//! fingerprint of the resolved case to refuse another one.
//!
//! Format (little-endian, [`sph::checkpoint::ByteWriter`]): the magic `GEARSPHK`, the format version
//! ([`FORMAT_VERSION`], u32), the program version (string), the case fingerprint (u64), the dimension (u32),
//! the kernel name, the run state, the solver checkpoint as a byte block, and an FNV-1a 64 checksum of
//! everything before it. A checkpoint of another program version or format is refused: the solver's results
//! may differ between versions, and resuming would mix them.

use crate::output::Table;
use crate::run::{FieldFrame, Profile, Recorder, RunState};
use crate::{AppError, AppResult};
use sph::checkpoint::{ByteReader, ByteWriter, CheckpointError};
use std::path::Path;

/// Version of the checkpoint format.
pub const FORMAT_VERSION: u32 = 1;

/// First bytes of a run checkpoint.
const MAGIC: &[u8; 8] = b"GEARSPHK";

/// Who ran a run, how and when (recorded in case.toml, summary.json and checkpoints).
#[derive(Debug, Clone, PartialEq)]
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
#[derive(Debug, Clone, PartialEq)]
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

/// Fingerprint of a case: FNV-1a 64 of its resolved TOML without the output directory (a run may be moved).
pub fn case_fingerprint(case: &crate::case::Case) -> u64 {
    let mut c = case.clone();
    c.output.dir = None;
    sph::checkpoint::fnv1a64(c.to_resolved_toml("").as_bytes())
}

fn write_table(w: &mut ByteWriter, t: &Table) {
    w.count(t.columns.len());
    for c in &t.columns {
        w.str(c);
    }
    w.count(t.rows.len());
    for r in &t.rows {
        w.f64s(r);
    }
}

fn read_table(r: &mut ByteReader<'_>) -> Result<Table, CheckpointError> {
    let nc = r.count(8)?;
    let columns = (0..nc).map(|_| r.str()).collect::<Result<Vec<_>, _>>()?;
    let nr = r.count(8)?;
    let rows = (0..nr).map(|_| r.f64s()).collect::<Result<Vec<_>, _>>()?;
    Ok(Table { columns, rows })
}

fn write_provenance(w: &mut ByteWriter, p: &Provenance) {
    w.str(&p.command_line);
    w.u64(p.threads as u64);
    w.f64(p.started_unix_s);
    w.f64(p.wall_time_s);
    w.count(p.resumed.len());
    for s in &p.resumed {
        w.str(&s.command_line);
        w.u64(s.threads as u64);
        w.f64(s.started_unix_s);
        w.f64(s.ended_unix_s);
        w.f64(s.from_time_s);
        w.u64(s.from_step);
    }
}

fn read_provenance(r: &mut ByteReader<'_>) -> Result<Provenance, CheckpointError> {
    let command_line = r.str()?;
    let threads = r.u64()? as usize;
    let started_unix_s = r.f64()?;
    let wall_time_s = r.f64()?;
    let n = r.count(48)?;
    let resumed = (0..n)
        .map(|_| {
            Ok(Segment {
                command_line: r.str()?,
                threads: r.u64()? as usize,
                started_unix_s: r.f64()?,
                ended_unix_s: r.f64()?,
                from_time_s: r.f64()?,
                from_step: r.u64()?,
            })
        })
        .collect::<Result<Vec<_>, CheckpointError>>()?;
    Ok(Provenance {
        command_line,
        threads,
        started_unix_s,
        wall_time_s,
        resumed,
    })
}

/// The bytes of a checkpoint of the run state `st` with provenance `provenance` (which replaces
/// `st.provenance`) and the solver state `solver` (the bytes of the solver's own checkpoint format:
/// [`sph::checkpoint::SolverCheckpoint`] or [`sph::total_lagrangian::checkpoint::TlCheckpoint`]).
pub(crate) fn encode<const D: usize>(
    st: &RunState<D>,
    provenance: &Provenance,
    solver: &[u8],
    fingerprint: u64,
    kernel: &str,
) -> Vec<u8> {
    let mut w = ByteWriter::new();
    w.raw(MAGIC);
    w.u32(FORMAT_VERSION);
    w.str(env!("CARGO_PKG_VERSION"));
    w.u64(fingerprint);
    w.u32(D as u32);
    w.str(kernel);
    write_provenance(&mut w, provenance);
    w.f64(st.next_history);
    w.f64(st.next_snapshot);
    w.u64(st.next_profile as u64);
    w.f64(st.next_checkpoint);
    w.bool(st.checkpoint_interval.is_some());
    w.f64(st.checkpoint_interval.unwrap_or(0.0));
    w.bool(st.figures);
    let rec = &st.rec;
    write_table(&mut w, &rec.history);
    write_table(&mut w, &rec.probes);
    w.count(rec.pvd.len());
    for (t, f) in &rec.pvd {
        w.f64(*t);
        w.str(f);
    }
    w.count(rec.frames.len());
    for f in &rec.frames {
        w.f64(f.time);
        w.count(f.positions.len());
        for p in &f.positions {
            w.f64(p[0]);
            w.f64(p[1]);
        }
        w.f64s(&f.von_mises);
        w.f64s(&f.sigma_xx);
    }
    w.count(rec.profiles.len());
    for p in &rec.profiles {
        w.f64(p.time);
        w.f64(p.sampled_time);
        write_table(&mut w, &p.table);
    }
    w.f64(rec.peak.0);
    w.f64(rec.peak.1);
    w.vector(&rec.peak.2);
    w.bytes(solver);
    w.finish_with_checksum()
}

/// Reads a checkpoint for a run of dimension `D` with this kernel and case `fingerprint`; `path` names the
/// file in messages. Every refusal is [`AppError::BadInput`] and says why. Returns the run state and the bytes of
/// the solver's checkpoint, which the solver reads.
pub(crate) fn decode<'a, const D: usize>(
    bytes: &'a [u8],
    path: &Path,
    fingerprint: u64,
    kernel: &str,
) -> AppResult<(RunState<D>, &'a [u8])> {
    let at = path.display();
    let refuse = |m: String| AppError::bad_input(format!("{at}: {m}"));
    let corrupt = |e: CheckpointError| refuse(format!("{e}; rerun the case"));
    let mut r = ByteReader::with_checksum(bytes).map_err(corrupt)?;
    if r.raw(MAGIC.len()).map_err(corrupt)? != MAGIC {
        return Err(refuse("not a gearsph checkpoint".into()));
    }
    let format = r.u32().map_err(corrupt)?;
    if format != FORMAT_VERSION {
        return Err(refuse(format!(
            "checkpoint format {format}; this gearsph reads format {FORMAT_VERSION}; rerun the case"
        )));
    }
    let version = r.str().map_err(corrupt)?;
    if version != env!("CARGO_PKG_VERSION") {
        return Err(refuse(format!(
            "written by gearsph {version}; this is gearsph {}, whose results may differ: rerun the case with \
             this version, or resume with gearsph {version}",
            env!("CARGO_PKG_VERSION")
        )));
    }
    if r.u64().map_err(corrupt)? != fingerprint {
        return Err(refuse(
            "written for another case: case.toml in this directory was changed since the checkpoint was \
             written (resume needs the case the run started with); rerun the case"
                .into(),
        ));
    }
    let dim = r.u32().map_err(corrupt)?;
    let ck_kernel = r.str().map_err(corrupt)?;
    if dim as usize != D || ck_kernel != kernel {
        return Err(refuse(format!(
            "a {dim}D run with kernel {ck_kernel}; the case is {D}D with kernel {kernel}"
        )));
    }
    let state = read_state::<D>(&mut r).map_err(corrupt)?;
    let solver_bytes = r.bytes().map_err(corrupt)?;
    if !r.is_at_end() {
        return Err(refuse("bytes left after the end; rerun the case".into()));
    }
    Ok((state, solver_bytes))
}

fn read_state<const D: usize>(r: &mut ByteReader<'_>) -> Result<RunState<D>, CheckpointError> {
    let provenance = read_provenance(r)?;
    let next_history = r.f64()?;
    let next_snapshot = r.f64()?;
    let next_profile = r.u64()? as usize;
    let next_checkpoint = r.f64()?;
    let has_interval = r.bool()?;
    let interval = r.f64()?;
    let figures = r.bool()?;
    let history = read_table(r)?;
    let probes = read_table(r)?;
    let np = r.count(16)?;
    let pvd = (0..np)
        .map(|_| Ok((r.f64()?, r.str()?)))
        .collect::<Result<Vec<_>, CheckpointError>>()?;
    let nf = r.count(8)?;
    let frames = (0..nf)
        .map(|_| {
            let time = r.f64()?;
            let n = r.count(16)?;
            let positions = (0..n)
                .map(|_| Ok([r.f64()?, r.f64()?]))
                .collect::<Result<Vec<_>, CheckpointError>>()?;
            Ok(FieldFrame {
                time,
                positions,
                von_mises: r.f64s()?,
                sigma_xx: r.f64s()?,
            })
        })
        .collect::<Result<Vec<_>, CheckpointError>>()?;
    let nprof = r.count(16)?;
    let profiles = (0..nprof)
        .map(|_| {
            Ok(Profile {
                time: r.f64()?,
                sampled_time: r.f64()?,
                table: read_table(r)?,
            })
        })
        .collect::<Result<Vec<_>, CheckpointError>>()?;
    let peak = (r.f64()?, r.f64()?, r.vector::<D>()?);
    Ok(RunState {
        rec: Recorder {
            history,
            probes,
            pvd,
            frames,
            profiles,
            peak,
        },
        next_history,
        next_snapshot,
        next_profile,
        next_checkpoint,
        checkpoint_interval: has_interval.then_some(interval),
        figures,
        provenance,
    })
}

/// Reads `DIR/checkpoint.bin`, with a message that says what to do when there is none.
pub fn read_checkpoint_file(dir: &Path) -> AppResult<Vec<u8>> {
    let path = dir.join(crate::run::CHECKPOINT_FILE);
    if !path.is_file() {
        return Err(AppError::bad_input(format!(
            "{}: no checkpoint to resume from; a run writes one when it is interrupted (Ctrl-C) and every \
             --checkpoint-interval seconds of simulated time",
            path.display()
        )));
    }
    std::fs::read(&path).map_err(|e| AppError::io(&path, e))
}
