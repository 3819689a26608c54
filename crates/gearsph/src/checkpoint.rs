//! Checkpoints of a run: `checkpoint.bin` in the output directory, from which `gearsph resume DIR` continues
//! the run with results identical, bit for bit, to those of the uninterrupted run.
//!
//! A checkpoint holds the solver's complete state ([`sph::checkpoint`], [`sph::total_lagrangian::checkpoint`]),
//! the rest of the run that determines its later outputs ([`RunState`]) and the provenance. The case is not in
//! it: resume reads the output directory's `case.toml`, and the checkpoint records a fingerprint of the resolved
//! case to refuse another one.
//!
//! Format: the layout of [`sph::checkpoint`] with the magic `GEARSPHK` and [`FORMAT_VERSION`]. The header (program
//! version, case fingerprint, dimension, kernel) is checked before the checksum, so that a checkpoint of another
//! version or case is refused as such; a checkpoint of another program version is refused because the solver's
//! results may differ between versions. The body: the provenance, the run state and the solver's checkpoint bytes.

use crate::output::CHECKPOINT_FILE;
use crate::provenance::Provenance;
use crate::record::RunState;
use crate::{AppError, AppResult};
use serde::{Deserialize, Serialize};
use sph::checkpoint::CheckpointError;
use std::path::Path;

/// Version of the checkpoint format. Version 1 was the hand-written byte format before the serde encoding;
/// version 2 kept field frames without the particles' own spacings and bodies (and none in 3D).
pub const FORMAT_VERSION: u32 = 3;

/// First bytes of a run checkpoint.
const MAGIC: &[u8; 8] = b"GEARSPHK";

/// What a run checkpoint says of itself, read before anything else.
#[derive(Debug, Serialize, Deserialize)]
struct Header {
    /// The gearsph version that wrote it.
    program_version: String,
    /// [`case_fingerprint`] of its case.
    case: u32,
    /// Dimension of the model.
    dimension: u32,
    /// Kernel name.
    kernel: String,
}

/// The body of a run checkpoint, as written.
#[derive(Serialize)]
struct BodyOut<'a, const D: usize> {
    provenance: &'a Provenance,
    state: &'a RunState<D>,
    solver: &'a [u8],
}

/// The body of a run checkpoint, as read (the fields of [`BodyOut`]).
#[derive(Deserialize)]
struct BodyIn<const D: usize> {
    provenance: Provenance,
    state: RunState<D>,
    solver: Vec<u8>,
}

/// Fingerprint of a case: CRC-32 of its resolved TOML without the output directory (a run may be moved).
pub fn case_fingerprint(case: &crate::case::Case) -> u32 {
    let mut c = case.clone();
    c.output.dir = None;
    crc32fast::hash(c.to_resolved_toml("").as_bytes())
}

/// The bytes of a checkpoint of the run state `st` with provenance `provenance` (which replaces
/// `st.provenance`) and the solver state `solver` (the bytes of the solver's own checkpoint format:
/// [`sph::checkpoint::SolverCheckpoint`] or [`sph::total_lagrangian::checkpoint::TlCheckpoint`]).
pub(crate) fn encode<const D: usize>(
    st: &RunState<D>,
    provenance: &Provenance,
    solver: &[u8],
    fingerprint: u32,
    kernel: &str,
) -> Vec<u8> {
    let header = Header {
        program_version: env!("CARGO_PKG_VERSION").to_string(),
        case: fingerprint,
        dimension: D as u32,
        kernel: kernel.to_string(),
    };
    let body = BodyOut {
        provenance,
        state: st,
        solver,
    };
    sph::checkpoint::encode(MAGIC, FORMAT_VERSION, &header, &body)
}

/// Reads a checkpoint for a run of dimension `D` with this kernel and case `fingerprint`; `path` names the
/// file in messages. Every refusal is [`AppError::BadInput`] and says why. Returns the run state and the bytes of
/// the solver's checkpoint, which the solver reads.
pub(crate) fn decode<const D: usize>(
    bytes: &[u8],
    path: &Path,
    fingerprint: u32,
    kernel: &str,
) -> AppResult<(RunState<D>, Vec<u8>)> {
    let at = path.display();
    let refuse = |m: String| AppError::bad_input(format!("{at}: {m}"));
    let corrupt = |e: CheckpointError| refuse(format!("{e}; rerun the case"));
    let opened =
        sph::checkpoint::open::<Header>(bytes, MAGIC, FORMAT_VERSION, "a gearsph checkpoint")
            .map_err(corrupt)?;
    let h = &opened.header;
    let version = &h.program_version;
    if version != env!("CARGO_PKG_VERSION") {
        return Err(refuse(format!(
            "written by gearsph {version}; this is gearsph {}, whose results may differ: rerun the case with \
             this version, or resume with gearsph {version}",
            env!("CARGO_PKG_VERSION")
        )));
    }
    if h.case != fingerprint {
        return Err(refuse(
            "written for another case: case.toml in this directory was changed since the checkpoint was \
             written (resume needs the case the run started with); rerun the case"
                .into(),
        ));
    }
    if h.dimension as usize != D || h.kernel != kernel {
        return Err(refuse(format!(
            "a {}D run with kernel {}; the case is {D}D with kernel {kernel}",
            h.dimension, h.kernel
        )));
    }
    let body: BodyIn<D> = opened.body().map_err(corrupt)?;
    let mut state = body.state;
    state.provenance = body.provenance;
    Ok((state, body.solver))
}

/// Reads `DIR/checkpoint.bin`, with a message that says what to do when there is none.
pub fn read_checkpoint_file(dir: &Path) -> AppResult<Vec<u8>> {
    let path = dir.join(CHECKPOINT_FILE);
    if !path.is_file() {
        return Err(AppError::bad_input(format!(
            "{}: no checkpoint to resume from; a run writes one when it is interrupted (Ctrl-C) and every \
             --checkpoint-interval seconds of simulated time",
            path.display()
        )));
    }
    std::fs::read(&path).map_err(|e| AppError::io(&path, e))
}
