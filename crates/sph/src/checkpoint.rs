//! Checkpoints of the solver state: everything that determines the later steps, so that a solver restored from
//! a checkpoint continues bit for bit like the one that wrote it.
//!
//! Saved: the core's state ([`CoreCheckpoint`]: every particle field, time, step, hubs, and to be checked the
//! settings, time-step floor and contact step), and the updated-Lagrangian formulation's: the neighbour list's
//! build positions and radius, the rates of the last evaluation and the count of list builds. [`UpdatedLagrangianSolver::new`]
//! makes the rest again from the same settings and bodies; [`UpdatedLagrangianSolver::restore`] refuses a checkpoint whose
//! settings, bodies or particle order differ. The rebuilt neighbour list is the one the saved run was using.
//!
//! File layout, shared by every checkpoint of the workspace ([`encode`], [`Opened`]): the magic (8 bytes) and
//! the format version, a header, the body, and the CRC-32 of all that (u32, little-endian). Everything but the
//! checksum is the [postcard] encoding of serde-derived types; postcard writes an f64 as its raw little-endian
//! bits, so every value is restored bit for bit. The magic and the format version are decoded first, then the
//! header (for the solvers: the dimension and the kernel), so that a checkpoint of another kind, format,
//! dimension or kernel is reported as such and not as damage; the checksum is checked before the body is decoded.
//! Tests: `tests/checkpoint.rs`.

use crate::core::Core;
use crate::equations::kinematics::Kinematics;
use crate::equations::momentum::Acceleration;
use crate::kernel::Kernel;
use crate::math::{Matrix, Real, Vector};
use crate::motion::{Hub, HubState};
use crate::neighbours::NeighbourList;
use crate::particles::Particles;
use crate::solver::{SolverSettings, UpdatedLagrangianSolver};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// Version of the format written by [`SolverCheckpoint::to_bytes`]; other versions are refused. Version 2 was
/// the hand-written byte format before the serde encoding; version 3 had no shared core state.
pub const FORMAT_VERSION: u32 = 4;

/// First bytes of a solver checkpoint.
const MAGIC: &[u8; 8] = b"SPHSTATE";

/// Why a checkpoint cannot be read or restored.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CheckpointError {
    /// The bytes are not a complete checkpoint of this format.
    #[error("not a readable checkpoint: {0}")]
    Corrupt(String),
    /// The checkpoint is of another model, dimension, kernel or settings than the solver it is restored into.
    #[error("the checkpoint does not belong to this model: {0}")]
    Mismatch(String),
}

/// The bytes of a checkpoint: `magic`, `format`, `header`, `body` and the CRC-32 of them (module documentation).
pub fn encode<H: Serialize, B: Serialize>(
    magic: &[u8; 8],
    format: u32,
    header: &H,
    body: &B,
) -> Vec<u8> {
    // postcard fails only on sequences of unknown length or a full buffer; a Vec never fills, and every type
    // saved here has derived or nalgebra (fixed-size) encodings.
    let bytes = postcard::to_stdvec(&(magic, format)).expect("checkpoint prefix encodes");
    let bytes = postcard::to_extend(header, bytes).expect("checkpoint header encodes");
    let mut bytes = postcard::to_extend(body, bytes).expect("checkpoint body encodes");
    let sum = crc32fast::hash(&bytes);
    bytes.extend_from_slice(&sum.to_le_bytes());
    bytes
}

/// A checkpoint whose magic, format version and header have been read; the body is read by [`Opened::body`].
#[derive(Debug)]
pub struct Opened<'a, H> {
    /// The header.
    pub header: H,
    /// Everything after the header, checksum included.
    rest: &'a [u8],
    /// The whole checkpoint.
    all: &'a [u8],
}

/// Reads the magic, the format version and the header of a checkpoint written by [`encode`]. A wrong magic
/// (`what` names the kind expected) or format version is [`CheckpointError::Corrupt`], with a message naming
/// the version found and the one this build reads.
pub fn open<'a, H: DeserializeOwned>(
    bytes: &'a [u8],
    magic: &[u8; 8],
    format: u32,
    what: &str,
) -> Result<Opened<'a, H>, CheckpointError> {
    let corrupt = |m: String| CheckpointError::Corrupt(m);
    let ((found_magic, found), after) = postcard::take_from_bytes::<([u8; 8], u32)>(bytes)
        .map_err(|_| corrupt(format!("{} bytes are too short", bytes.len())))?;
    if &found_magic != magic {
        return Err(corrupt(format!(
            "it does not start with {} (not {what})",
            String::from_utf8_lossy(magic)
        )));
    }
    if found != format {
        return Err(corrupt(format!(
            "format version {found}, this build reads format version {format}"
        )));
    }
    let (header, rest) = postcard::take_from_bytes::<H>(after)
        .map_err(|e| corrupt(format!("the header does not decode ({e})")))?;
    Ok(Opened {
        header,
        rest,
        all: bytes,
    })
}

impl<H> Opened<'_, H> {
    /// Checks the checksum and decodes the body.
    pub fn body<B: DeserializeOwned>(&self) -> Result<B, CheckpointError> {
        let corrupt = CheckpointError::Corrupt;
        let (all, sum) = self.all.split_at(self.all.len().saturating_sub(4));
        if self.rest.len() < 4 || crc32fast::hash(all).to_le_bytes() != sum {
            return Err(corrupt(
                "checksum mismatch (the file is truncated or altered)".into(),
            ));
        }
        match postcard::take_from_bytes::<B>(&self.rest[..self.rest.len() - 4]) {
            Ok((value, [])) => Ok(value),
            Ok(_) => Err(corrupt("bytes left after the end".into())),
            Err(e) => Err(corrupt(format!("the body does not decode ({e})"))),
        }
    }
}

/// The header of a solver checkpoint: its dimension and kernel.
#[derive(Debug, Serialize, Deserialize)]
struct SolverHeader {
    dimension: u32,
    kernel: String,
}

/// A solver checkpoint's bytes: `magic`, `format`, the header of dimension `D` and `kernel`, and `body`.
pub(crate) fn encode_solver<B: Serialize, const D: usize>(
    magic: &[u8; 8],
    format: u32,
    kernel: &str,
    body: &B,
) -> Vec<u8> {
    let header = SolverHeader {
        dimension: D as u32,
        kernel: kernel.to_string(),
    };
    encode(magic, format, &header, body)
}

/// Reads a checkpoint written by [`encode_solver`] for a `D`-dimensional solver; returns its kernel and body. A
/// checkpoint of another dimension is [`CheckpointError::Mismatch`].
pub(crate) fn decode_solver<B: DeserializeOwned, const D: usize>(
    bytes: &[u8],
    magic: &[u8; 8],
    format: u32,
    what: &str,
) -> Result<(String, B), CheckpointError> {
    let opened = open::<SolverHeader>(bytes, magic, format, what)?;
    let found = opened.header.dimension;
    if found as usize != D {
        return Err(CheckpointError::Mismatch(format!(
            "a {found}D checkpoint for a {D}D solver"
        )));
    }
    let body = opened.body()?;
    Ok((opened.header.kernel, body))
}

/// The state of the solver core ([`Core`]) in a checkpoint, shared by every formulation's.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CoreCheckpoint<const D: usize> {
    /// The settings the solver ran with (checked on restore).
    pub settings: SolverSettings,
    /// Every particle field.
    pub particles: Particles<D>,
    /// Simulated time, s.
    pub time: Real,
    /// Steps taken.
    pub step: u64,
    /// The time-step floor, s (checked on restore).
    pub dt_floor: Real,
    /// The contact's stable step, s (checked on restore).
    pub contact_dt: Real,
    /// The state of each rigid hub (angle, angular velocity, reaction torque, work), in the solver's order.
    pub hubs: Vec<HubState>,
    /// The applied torque and the hold of each hub (checked on restore).
    pub hub_loads: Vec<(Real, bool)>,
}

impl<const D: usize> Core<D> {
    fn hub_loads(&self) -> Vec<(Real, bool)> {
        let load = |h: &Hub<D>| (h.torque(), h.is_locked());
        self.hubs.iter().map(load).collect()
    }

    /// The core's state at the current step boundary.
    pub(crate) fn checkpoint(&self) -> CoreCheckpoint<D> {
        CoreCheckpoint {
            settings: self.settings.clone(),
            particles: self.particles.clone(),
            time: self.time,
            step: self.step,
            dt_floor: self.clock.floor(),
            contact_dt: self.contact_dt,
            hubs: self.hubs.iter().map(|h| h.state()).collect(),
            hub_loads: self.hub_loads(),
        }
    }

    /// Checks that `ck` belongs to this model (settings, time-step floor, contact step, particles, hubs),
    /// changing nothing.
    pub(crate) fn check_restore(&self, ck: &CoreCheckpoint<D>) -> Result<(), CheckpointError> {
        let mismatch = |what: String| Err(CheckpointError::Mismatch(what));
        if ck.settings != self.settings {
            return mismatch(format!(
                "settings {:?}, the solver's are {:?}",
                ck.settings, self.settings
            ));
        }
        let steps = (
            [ck.dt_floor, ck.contact_dt],
            [self.clock.floor(), self.contact_dt],
        );
        if !same_bits(&steps.0, &steps.1) {
            let (found, own) = steps;
            return mismatch(format!(
                "time-step floor and contact step {found:?} s, the solver's are {own:?} s"
            ));
        }
        let (found, own) = (&ck.hub_loads, self.hub_loads());
        if ck.hubs.len() != self.hubs.len() || *found != own {
            return mismatch(format!(
                "hub torques and holds {found:?}, the model's are {own:?}"
            ));
        }
        check_particles(&ck.particles, &self.particles)
    }

    /// Puts the core into the state of `ck`, checked by [`Core::check_restore`].
    pub(crate) fn restore(&mut self, ck: CoreCheckpoint<D>) {
        self.particles = ck.particles;
        self.time = ck.time;
        self.step = ck.step;
        for (hub, state) in self.hubs.iter_mut().zip(ck.hubs) {
            hub.set_state(state);
        }
    }
}

/// The complete state of a [`UpdatedLagrangianSolver`] at a step boundary (see the module documentation for what is in it).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SolverCheckpoint<const D: usize> {
    /// Name of the kernel ([`Kernel::NAME`]); saved in the header.
    #[serde(skip)]
    pub kernel: String,
    /// The core's state.
    pub core: CoreCheckpoint<D>,
    /// Positions at the last neighbour-list build.
    pub list_positions: Vec<Vector<D>>,
    /// Search radius of the neighbour list, m.
    pub neighbour_radius: Real,
    /// Stage 1 outputs of the last evaluation.
    pub kinematics: Vec<Kinematics<D>>,
    /// Accelerations of the last evaluation.
    pub accelerations: Vec<Acceleration<D>>,
    /// Artificial stress tensors of the last evaluation (empty without artificial stress).
    pub artificial_stress: Vec<Matrix<D>>,
    /// Neighbour-list builds so far.
    pub rebuilds: u64,
}

impl<K: Kernel, const D: usize> UpdatedLagrangianSolver<K, D> {
    /// The complete state at the current step boundary.
    pub fn checkpoint(&self) -> SolverCheckpoint<D> {
        let ul = &self.formulation;
        SolverCheckpoint {
            kernel: K::NAME.to_string(),
            core: self.core.checkpoint(),
            list_positions: ul.list_positions.clone(),
            neighbour_radius: ul.neighbours.radius(),
            kinematics: ul.kin.clone(),
            accelerations: ul.acc.clone(),
            artificial_stress: ul.art.clone(),
            rebuilds: ul.rebuilds,
        }
    }

    /// Puts the solver into the state of `ck`. The solver must have been made by [`UpdatedLagrangianSolver::new`] with the
    /// settings and bodies of the run that wrote the checkpoint: the kernel, settings, time-step floor, particle
    /// count, bodies, fixed flags, masses and particle order must agree, or nothing is changed.
    pub fn restore(&mut self, ck: SolverCheckpoint<D>) -> Result<(), CheckpointError> {
        let mismatch = |what: String| Err(CheckpointError::Mismatch(what));
        check_kernel(&ck.kernel, K::NAME)?;
        self.core.check_restore(&ck.core)?;
        let n = self.core.particles.len();
        let art_len = match self.core.settings.artificial_stress {
            Some(_) => n,
            None => 0,
        };
        let lens = [
            ("list positions", ck.list_positions.len()),
            ("kinematics", ck.kinematics.len()),
            ("accelerations", ck.accelerations.len()),
        ];
        check_lengths(&lens, n)?;
        if ck.artificial_stress.len() != art_len {
            return mismatch(format!(
                "{} artificial stress tensors, {art_len} expected",
                ck.artificial_stress.len()
            ));
        }
        let ul = &mut self.formulation;
        if ck.neighbour_radius.to_bits() != ul.neighbours.radius().to_bits() {
            return mismatch(format!(
                "neighbour search radius {:e} m, the solver's is {:e} m",
                ck.neighbour_radius,
                ul.neighbours.radius()
            ));
        }
        ul.neighbours = NeighbourList::build(&ck.list_positions, ck.neighbour_radius);
        ul.list_positions = ck.list_positions;
        ul.kin = ck.kinematics;
        ul.acc = ck.accelerations;
        ul.art = ck.artificial_stress;
        ul.rebuilds = ck.rebuilds;
        self.core.restore(ck.core);
        Ok(())
    }
}

/// Checks that the particle fields of a checkpoint fit a model of `n` particles and have the model's bodies,
/// held particles, masses and particle order (`own`).
pub(crate) fn check_particles<const D: usize>(
    p: &Particles<D>,
    own: &Particles<D>,
) -> Result<(), CheckpointError> {
    check_lengths(&p.field_lengths(), own.len())?;
    if p.body != own.body
        || p.fixed != own.fixed
        || p.original_index != own.original_index
        || !same_bits(&p.mass, &own.mass)
    {
        return Err(CheckpointError::Mismatch(
            "the bodies, held particles, masses or particle order differ from the model's".into(),
        ));
    }
    Ok(())
}

/// Each `(what, length)` of a checkpoint against the model's `n` particles.
pub(crate) fn check_lengths(lens: &[(&str, usize)], n: usize) -> Result<(), CheckpointError> {
    match lens.iter().find(|(_, len)| *len != n) {
        Some((what, len)) => Err(CheckpointError::Mismatch(format!(
            "{len} {what} for a model of {n} particles"
        ))),
        None => Ok(()),
    }
}

/// The saved kernel name against the solver's.
pub(crate) fn check_kernel(saved: &str, own: &str) -> Result<(), CheckpointError> {
    match saved == own {
        true => Ok(()),
        false => Err(CheckpointError::Mismatch(format!(
            "kernel `{saved}`, the solver's is `{own}`"
        ))),
    }
}

/// Whether two runs of numbers are as long and equal bit for bit.
pub(crate) fn same_bits<'a>(
    a: impl IntoIterator<Item = &'a Real>,
    b: impl IntoIterator<Item = &'a Real>,
) -> bool {
    let bits = |x: &Real| x.to_bits();
    a.into_iter().map(bits).eq(b.into_iter().map(bits))
}

impl<const D: usize> SolverCheckpoint<D> {
    /// The checkpoint in the format of the module documentation.
    pub fn to_bytes(&self) -> Vec<u8> {
        encode_solver::<_, D>(MAGIC, FORMAT_VERSION, &self.kernel, self)
    }

    /// Reads a checkpoint written by [`SolverCheckpoint::to_bytes`] for dimension `D`.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, CheckpointError> {
        let what = "an updated-Lagrangian checkpoint";
        let (kernel, ck) = decode_solver::<Self, D>(bytes, MAGIC, FORMAT_VERSION, what)?;
        Ok(SolverCheckpoint { kernel, ..ck })
    }
}
