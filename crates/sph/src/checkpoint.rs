//! Checkpoints of the solver state: everything that determines the later steps, so that a solver restored from
//! a checkpoint continues bit for bit like the one that wrote it.
//!
//! Saved: every particle field (position, velocity, mass, density, stress, sigma_zz, body, fixed flag, depth,
//! surface normal, original index), the positions the neighbour list was built at and its search radius, the
//! rates of the last evaluation (stage 1 kinematics, accelerations, artificial stress), the time, the step
//! count and the number of neighbour-list builds. Not saved, because [`Solver::new`] makes them again from the
//! same settings and bodies: the settings, kernel radii, body constants, sound speeds and the time-step control.
//! [`Solver::restore`] checks that they agree with the checkpoint. The neighbour list is rebuilt from the saved
//! positions and radius; its build depends on nothing else, so it is the list the saved run was using.
//!
//! [`SolverCheckpoint::to_bytes`] writes a small versioned little-endian format: the magic `SPHSTATE`, the
//! format version ([`FORMAT_VERSION`], u32), the dimension (u32), the kernel name, the settings, the particle
//! count (u64), each field as a run of f64 (vectors and tensors component by component, tensors column-major),
//! u16, u8 or u32 values, then the scalars, and last an FNV-1a 64 checksum of everything before it. Lengths of
//! strings and byte blocks are u64 prefixes. [`ByteWriter`] and [`ByteReader`] are the encoding, reusable by
//! callers that save their own state next to the solver's.

use crate::equations::artificial_stress::ArtificialStress;
use crate::equations::kinematics::Kinematics;
use crate::equations::momentum::Acceleration;
use crate::equations::penalty::PenaltySettings;
use crate::equations::viscosity::ArtificialViscosity;
use crate::kernel::Kernel;
use crate::material::StressState;
use crate::math::{Matrix, Real, Vector};
use crate::neighbours::NeighbourList;
use crate::particles::Particles;
use crate::solver::{Solver, SolverSettings};

/// Version of the byte format written by [`SolverCheckpoint::to_bytes`]; other versions are refused.
pub const FORMAT_VERSION: u32 = 2;

/// First bytes of a solver checkpoint.
const MAGIC: &[u8; 8] = b"SPHSTATE";

/// Why a checkpoint cannot be read or restored.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CheckpointError {
    /// The bytes are not a complete checkpoint of this format.
    #[error("not a readable solver checkpoint: {0}")]
    Corrupt(String),
    /// The checkpoint is of another model, dimension, kernel or settings than the solver it is restored into.
    #[error("the checkpoint does not belong to this model: {0}")]
    Mismatch(String),
}

/// FNV-1a, 64 bit: a checksum that detects truncated or altered checkpoints (not a cryptographic hash).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ b as u64).wrapping_mul(PRIME))
}

/// Little-endian encoder of checkpoint data.
#[derive(Debug, Default)]
pub struct ByteWriter {
    buf: Vec<u8>,
}

impl ByteWriter {
    /// An empty buffer.
    pub fn new() -> Self {
        ByteWriter::default()
    }

    /// Raw bytes, without a length.
    pub fn raw(&mut self, b: &[u8]) {
        self.buf.extend_from_slice(b);
    }

    /// One byte.
    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }

    /// A bool as one byte, 0 or 1.
    pub fn bool(&mut self, v: bool) {
        self.buf.push(v as u8);
    }

    /// A u16.
    pub fn u16(&mut self, v: u16) {
        self.raw(&v.to_le_bytes());
    }

    /// A u32.
    pub fn u32(&mut self, v: u32) {
        self.raw(&v.to_le_bytes());
    }

    /// A u64.
    pub fn u64(&mut self, v: u64) {
        self.raw(&v.to_le_bytes());
    }

    /// An f64, bit for bit (NaN payloads included).
    pub fn f64(&mut self, v: f64) {
        self.raw(&v.to_bits().to_le_bytes());
    }

    /// A length or count as u64.
    pub fn count(&mut self, n: usize) {
        self.u64(n as u64);
    }

    /// A UTF-8 string: u64 length, bytes.
    pub fn str(&mut self, s: &str) {
        self.bytes(s.as_bytes());
    }

    /// A byte block: u64 length, bytes.
    pub fn bytes(&mut self, b: &[u8]) {
        self.count(b.len());
        self.raw(b);
    }

    /// A run of f64 with its length.
    pub fn f64s(&mut self, v: &[f64]) {
        self.count(v.len());
        for &x in v {
            self.f64(x);
        }
    }

    /// A vector, component by component (no length).
    pub fn vector<const D: usize>(&mut self, v: &Vector<D>) {
        for &x in v.iter() {
            self.f64(x);
        }
    }

    /// A tensor, column-major (no length).
    pub fn matrix<const D: usize>(&mut self, m: &Matrix<D>) {
        for &x in m.iter() {
            self.f64(x);
        }
    }

    /// A run of vectors with its length.
    pub fn vectors<const D: usize>(&mut self, v: &[Vector<D>]) {
        self.count(v.len());
        for x in v {
            self.vector(x);
        }
    }

    /// A run of tensors with its length.
    pub fn matrices<const D: usize>(&mut self, v: &[Matrix<D>]) {
        self.count(v.len());
        for x in v {
            self.matrix(x);
        }
    }

    /// Bytes written so far.
    pub fn as_slice(&self) -> &[u8] {
        &self.buf
    }

    /// Appends the FNV-1a checksum of everything written and returns the bytes.
    pub fn finish_with_checksum(mut self) -> Vec<u8> {
        let sum = fnv1a64(&self.buf);
        self.u64(sum);
        self.buf
    }

    /// The bytes, without a checksum.
    pub fn into_bytes(self) -> Vec<u8> {
        self.buf
    }
}

/// Little-endian decoder of checkpoint data; every read fails cleanly on truncated input.
#[derive(Debug)]
pub struct ByteReader<'a> {
    data: &'a [u8],
    pos: usize,
}

pub(crate) type ReadResult<T> = Result<T, CheckpointError>;

impl<'a> ByteReader<'a> {
    /// Reads `data` from the start.
    pub fn new(data: &'a [u8]) -> Self {
        ByteReader { data, pos: 0 }
    }

    /// Checks and strips the trailing checksum written by [`ByteWriter::finish_with_checksum`].
    pub fn with_checksum(data: &'a [u8]) -> ReadResult<Self> {
        if data.len() < 8 {
            return Err(CheckpointError::Corrupt(format!(
                "{} bytes is too short",
                data.len()
            )));
        }
        let (body, sum) = data.split_at(data.len() - 8);
        let mut s = [0u8; 8];
        s.copy_from_slice(sum);
        if u64::from_le_bytes(s) != fnv1a64(body) {
            return Err(CheckpointError::Corrupt(
                "checksum mismatch (the file is truncated or altered)".into(),
            ));
        }
        Ok(ByteReader::new(body))
    }

    /// Raw bytes, without a length.
    pub fn raw(&mut self, n: usize) -> ReadResult<&'a [u8]> {
        if self.data.len() - self.pos < n {
            return Err(CheckpointError::Corrupt(format!(
                "ends after {} bytes, {} more expected",
                self.data.len(),
                n - (self.data.len() - self.pos)
            )));
        }
        let s = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    fn array<const N: usize>(&mut self) -> ReadResult<[u8; N]> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.raw(N)?);
        Ok(a)
    }

    /// One byte.
    pub fn u8(&mut self) -> ReadResult<u8> {
        Ok(self.array::<1>()?[0])
    }

    /// A bool written as 0 or 1.
    pub fn bool(&mut self) -> ReadResult<bool> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            v => Err(CheckpointError::Corrupt(format!("{v} is not a bool"))),
        }
    }

    /// A u16.
    pub fn u16(&mut self) -> ReadResult<u16> {
        Ok(u16::from_le_bytes(self.array()?))
    }

    /// A u32.
    pub fn u32(&mut self) -> ReadResult<u32> {
        Ok(u32::from_le_bytes(self.array()?))
    }

    /// A u64.
    pub fn u64(&mut self) -> ReadResult<u64> {
        Ok(u64::from_le_bytes(self.array()?))
    }

    /// An f64.
    pub fn f64(&mut self) -> ReadResult<f64> {
        Ok(f64::from_bits(self.u64()?))
    }

    /// A length, checked against the bytes left (each item takes at least `item_bytes`).
    pub fn count(&mut self, item_bytes: usize) -> ReadResult<usize> {
        let n = self.u64()?;
        let left = (self.data.len() - self.pos) as u64;
        if n.saturating_mul(item_bytes.max(1) as u64) > left {
            return Err(CheckpointError::Corrupt(format!(
                "a length of {n} exceeds the {left} bytes left"
            )));
        }
        Ok(n as usize)
    }

    /// A byte block.
    pub fn bytes(&mut self) -> ReadResult<&'a [u8]> {
        let n = self.count(1)?;
        self.raw(n)
    }

    /// A UTF-8 string.
    pub fn str(&mut self) -> ReadResult<String> {
        let b = self.bytes()?;
        String::from_utf8(b.to_vec())
            .map_err(|_| CheckpointError::Corrupt("a string is not UTF-8".into()))
    }

    /// A run of f64.
    pub fn f64s(&mut self) -> ReadResult<Vec<f64>> {
        let n = self.count(8)?;
        (0..n).map(|_| self.f64()).collect()
    }

    /// A vector (no length).
    pub fn vector<const D: usize>(&mut self) -> ReadResult<Vector<D>> {
        let mut v = Vector::<D>::zeros();
        for x in v.iter_mut() {
            *x = self.f64()?;
        }
        Ok(v)
    }

    /// A tensor, column-major (no length).
    pub fn matrix<const D: usize>(&mut self) -> ReadResult<Matrix<D>> {
        let mut m = Matrix::<D>::zeros();
        for x in m.iter_mut() {
            *x = self.f64()?;
        }
        Ok(m)
    }

    /// A run of vectors.
    pub fn vectors<const D: usize>(&mut self) -> ReadResult<Vec<Vector<D>>> {
        let n = self.count(8 * D)?;
        (0..n).map(|_| self.vector()).collect()
    }

    /// A run of tensors.
    pub fn matrices<const D: usize>(&mut self) -> ReadResult<Vec<Matrix<D>>> {
        let n = self.count(8 * D * D)?;
        (0..n).map(|_| self.matrix()).collect()
    }

    /// True when every byte was read.
    pub fn is_at_end(&self) -> bool {
        self.pos == self.data.len()
    }
}

/// The complete state of a [`Solver`] at a step boundary (see the module documentation for what is in it).
#[derive(Clone, Debug)]
pub struct SolverCheckpoint<const D: usize> {
    /// Name of the kernel ([`Kernel::NAME`]).
    pub kernel: String,
    /// The settings the solver ran with (checked on restore).
    pub settings: SolverSettings,
    /// Every particle field.
    pub particles: Particles<D>,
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
    /// Simulated time, s.
    pub time: Real,
    /// Steps taken.
    pub step: u64,
    /// Neighbour-list builds so far.
    pub rebuilds: u64,
    /// The time-step floor, s (checked on restore).
    pub dt_floor: Real,
}

impl<K: Kernel, const D: usize> Solver<K, D> {
    /// The complete state at the current step boundary.
    pub fn checkpoint(&self) -> SolverCheckpoint<D> {
        SolverCheckpoint {
            kernel: K::NAME.to_string(),
            settings: self.settings.clone(),
            particles: self.particles.clone(),
            list_positions: self.list_positions.clone(),
            neighbour_radius: self.neighbours.radius(),
            kinematics: self.kin.clone(),
            accelerations: self.acc.clone(),
            artificial_stress: self.art.clone(),
            time: self.time,
            step: self.step,
            rebuilds: self.rebuilds,
            dt_floor: self.clock.floor(),
        }
    }

    /// Puts the solver into the state of `ck`. The solver must have been made by [`Solver::new`] with the
    /// settings and bodies of the run that wrote the checkpoint: the kernel, settings, time-step floor, particle
    /// count, bodies, fixed flags, masses and particle order must agree, or nothing is changed.
    pub fn restore(&mut self, ck: SolverCheckpoint<D>) -> Result<(), CheckpointError> {
        let mismatch = |what: String| Err(CheckpointError::Mismatch(what));
        check_kernel(&ck.kernel, K::NAME)?;
        if ck.settings != self.settings {
            return mismatch(format!(
                "settings {:?}, the solver's are {:?}",
                ck.settings, self.settings
            ));
        }
        if ck.dt_floor.to_bits() != self.clock.floor().to_bits() {
            return mismatch(format!(
                "time-step floor {:e} s, the solver's is {:e} s",
                ck.dt_floor,
                self.clock.floor()
            ));
        }
        check_particles(&ck.particles, &self.particles)?;
        let n = self.particles.len();
        let lens = [
            ("list positions", ck.list_positions.len()),
            ("kinematics", ck.kinematics.len()),
            ("accelerations", ck.accelerations.len()),
        ];
        for (what, len) in lens {
            if len != n {
                return mismatch(format!("{len} {what} for a model of {n} particles"));
            }
        }
        let art_len = if self.settings.artificial_stress.is_some() {
            n
        } else {
            0
        };
        if ck.artificial_stress.len() != art_len {
            return mismatch(format!(
                "{} artificial stress tensors, {art_len} expected",
                ck.artificial_stress.len()
            ));
        }
        if ck.neighbour_radius.to_bits() != self.neighbours.radius().to_bits() {
            return mismatch(format!(
                "neighbour search radius {:e} m, the solver's is {:e} m",
                ck.neighbour_radius,
                self.neighbours.radius()
            ));
        }
        self.neighbours = NeighbourList::build(&ck.list_positions, ck.neighbour_radius);
        self.particles = ck.particles;
        self.list_positions = ck.list_positions;
        self.kin = ck.kinematics;
        self.acc = ck.accelerations;
        self.art = ck.artificial_stress;
        self.time = ck.time;
        self.step = ck.step;
        self.rebuilds = ck.rebuilds;
        Ok(())
    }
}

pub(crate) fn write_settings(w: &mut ByteWriter, s: &SolverSettings) {
    w.f64(s.spacing);
    w.f64(s.smoothing_ratio);
    w.f64(s.contact_radius);
    w.f64(s.cfl);
    w.u8(match s.stress_state {
        StressState::PlaneStrain => 0,
        StressState::PlaneStress => 1,
        StressState::ThreeD => 2,
    });
    w.bool(s.correction);
    w.bool(s.jaumann);
    w.bool(s.viscosity.is_some());
    if let Some(v) = s.viscosity {
        w.f64(v.alpha);
        w.f64(v.beta);
        w.f64(v.epsilon);
    }
    w.bool(s.artificial_stress.is_some());
    if let Some(a) = s.artificial_stress {
        w.f64(a.epsilon);
        w.f64(a.exponent);
    }
    w.f64(s.neighbour_skin);
    w.bool(s.penalty.is_some());
    if let Some(pc) = s.penalty {
        w.f64(pc.stiffness_scale);
        w.f64(pc.damping);
        w.f64(pc.distance);
        w.f64(pc.modulus);
    }
}

pub(crate) fn read_settings(r: &mut ByteReader<'_>) -> ReadResult<SolverSettings> {
    let spacing = r.f64()?;
    let smoothing_ratio = r.f64()?;
    let contact_radius = r.f64()?;
    let cfl = r.f64()?;
    let stress_state = match r.u8()? {
        0 => StressState::PlaneStrain,
        1 => StressState::PlaneStress,
        2 => StressState::ThreeD,
        v => {
            return Err(CheckpointError::Corrupt(format!(
                "stress state {v} is not 0, 1 or 2"
            )))
        }
    };
    let correction = r.bool()?;
    let jaumann = r.bool()?;
    let viscosity = if r.bool()? {
        Some(ArtificialViscosity {
            alpha: r.f64()?,
            beta: r.f64()?,
            epsilon: r.f64()?,
        })
    } else {
        None
    };
    let artificial_stress = if r.bool()? {
        Some(ArtificialStress {
            epsilon: r.f64()?,
            exponent: r.f64()?,
        })
    } else {
        None
    };
    Ok(SolverSettings {
        spacing,
        smoothing_ratio,
        contact_radius,
        cfl,
        stress_state,
        correction,
        jaumann,
        viscosity,
        artificial_stress,
        neighbour_skin: r.f64()?,
        penalty: if r.bool()? {
            Some(PenaltySettings {
                stiffness_scale: r.f64()?,
                damping: r.f64()?,
                distance: r.f64()?,
                modulus: r.f64()?,
            })
        } else {
            None
        },
    })
}

/// Writes every particle field: the count, then each field as a run (see the module documentation).
pub(crate) fn write_particles<const D: usize>(w: &mut ByteWriter, p: &Particles<D>) {
    w.count(p.len());
    w.vectors(&p.position);
    w.vectors(&p.velocity);
    w.f64s(&p.mass);
    w.f64s(&p.density);
    w.matrices(&p.stress);
    w.f64s(&p.stress_zz);
    w.count(p.body.len());
    for &b in &p.body {
        w.u16(b);
    }
    w.count(p.fixed.len());
    for &f in &p.fixed {
        w.bool(f);
    }
    w.f64s(&p.depth);
    w.vectors(&p.normal);
    w.count(p.original_index.len());
    for &k in &p.original_index {
        w.u32(k);
    }
}

/// Reads the particle fields written by [`write_particles`].
pub(crate) fn read_particles<const D: usize>(r: &mut ByteReader<'_>) -> ReadResult<Particles<D>> {
    let n = r.count(1)?;
    let position = r.vectors()?;
    let velocity = r.vectors()?;
    let mass = r.f64s()?;
    let density = r.f64s()?;
    let stress = r.matrices()?;
    let stress_zz = r.f64s()?;
    let nb = r.count(2)?;
    let body = (0..nb).map(|_| r.u16()).collect::<ReadResult<Vec<_>>>()?;
    let nf = r.count(1)?;
    let fixed = (0..nf).map(|_| r.bool()).collect::<ReadResult<Vec<_>>>()?;
    let depth = r.f64s()?;
    let normal = r.vectors()?;
    let no = r.count(4)?;
    let original_index = (0..no).map(|_| r.u32()).collect::<ReadResult<Vec<_>>>()?;
    let particles = Particles {
        position,
        velocity,
        mass,
        density,
        stress,
        stress_zz,
        body,
        fixed,
        depth,
        normal,
        original_index,
    };
    if particles.len() != n {
        return Err(CheckpointError::Corrupt(format!(
            "{} positions for {n} particles",
            particles.len()
        )));
    }
    Ok(particles)
}

/// Checks that the particle fields of a checkpoint fit a model of `n` particles and have the model's bodies,
/// held particles, masses and particle order (`own`).
pub(crate) fn check_particles<const D: usize>(
    p: &Particles<D>,
    own: &Particles<D>,
) -> Result<(), CheckpointError> {
    let n = own.len();
    let lens = [
        ("particles", p.len()),
        ("velocities", p.velocity.len()),
        ("masses", p.mass.len()),
        ("densities", p.density.len()),
        ("stresses", p.stress.len()),
        ("sigma_zz values", p.stress_zz.len()),
        ("body ids", p.body.len()),
        ("fixed flags", p.fixed.len()),
        ("depths", p.depth.len()),
        ("normals", p.normal.len()),
        ("original indices", p.original_index.len()),
    ];
    for (what, len) in lens {
        if len != n {
            return Err(CheckpointError::Mismatch(format!(
                "{len} {what} for a model of {n} particles"
            )));
        }
    }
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

/// Writes the head every solver checkpoint starts with: `magic`, the format `version`, the dimension `dim` and
/// the kernel name.
pub(crate) fn write_head(
    w: &mut ByteWriter,
    magic: &[u8; 8],
    version: u32,
    dim: usize,
    kernel: &str,
) {
    w.raw(magic);
    w.u32(version);
    w.u32(dim as u32);
    w.str(kernel);
}

/// Reads the head written by [`write_head`] for a `dim`-dimensional solver of format `version`; returns the
/// kernel name. `what` names the kind of checkpoint in the error of a wrong magic.
pub(crate) fn read_head(
    r: &mut ByteReader<'_>,
    magic: &[u8; 8],
    version: u32,
    dim: usize,
    what: &str,
) -> Result<String, CheckpointError> {
    if r.raw(magic.len())? != magic {
        return Err(CheckpointError::Corrupt(format!(
            "it does not start with {} (not {what})",
            String::from_utf8_lossy(magic)
        )));
    }
    let found = r.u32()?;
    if found != version {
        return Err(CheckpointError::Corrupt(format!(
            "format version {found}; this solver reads version {version}"
        )));
    }
    let found = r.u32()?;
    if found as usize != dim {
        return Err(CheckpointError::Mismatch(format!(
            "a {found}D checkpoint for a {dim}D solver"
        )));
    }
    r.str()
}

/// The saved kernel name against the solver's.
pub(crate) fn check_kernel(saved: &str, own: &str) -> Result<(), CheckpointError> {
    if saved == own {
        Ok(())
    } else {
        Err(CheckpointError::Mismatch(format!(
            "kernel `{saved}`, the solver's is `{own}`"
        )))
    }
}

/// The bits of the particles' positions, velocities, stresses and densities: what two runs that should agree
/// bit for bit are compared on in the tests.
#[cfg(test)]
pub(crate) fn particle_bits<const D: usize>(p: &Particles<D>) -> Vec<u64> {
    p.position
        .iter()
        .chain(&p.velocity)
        .flat_map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
        .chain(p.stress.iter().flat_map(|m| m.iter().map(|x| x.to_bits())))
        .chain(p.density.iter().map(|x| x.to_bits()))
        .collect()
}

/// Whether two runs of numbers are equal bit for bit.
pub(crate) fn same_bits(a: &[Real], b: &[Real]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

impl<const D: usize> SolverCheckpoint<D> {
    /// The checkpoint in the byte format of the module documentation.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = ByteWriter::new();
        write_head(&mut w, MAGIC, FORMAT_VERSION, D, &self.kernel);
        write_settings(&mut w, &self.settings);
        write_particles(&mut w, &self.particles);
        w.vectors(&self.list_positions);
        w.f64(self.neighbour_radius);
        w.count(self.kinematics.len());
        for k in &self.kinematics {
            w.matrix(&k.correction);
            w.matrix(&k.velocity_gradient);
            w.f64(k.density_rate);
        }
        w.count(self.accelerations.len());
        for a in &self.accelerations {
            w.vector(&a.total);
            w.vector(&a.contact);
        }
        w.matrices(&self.artificial_stress);
        w.f64(self.time);
        w.u64(self.step);
        w.u64(self.rebuilds);
        w.f64(self.dt_floor);
        w.finish_with_checksum()
    }

    /// Reads a checkpoint written by [`SolverCheckpoint::to_bytes`] for dimension `D`.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, CheckpointError> {
        let corrupt = |m: String| CheckpointError::Corrupt(m);
        let mut r = ByteReader::with_checksum(bytes)?;
        let kernel = read_head(
            &mut r,
            MAGIC,
            FORMAT_VERSION,
            D,
            "an updated-Lagrangian checkpoint",
        )?;
        let settings = read_settings(&mut r)?;
        let particles = read_particles(&mut r)?;
        let list_positions = r.vectors()?;
        let neighbour_radius = r.f64()?;
        let nk = r.count(8 * (2 * D * D + 1))?;
        let kinematics = (0..nk)
            .map(|_| {
                Ok(Kinematics {
                    correction: r.matrix()?,
                    velocity_gradient: r.matrix()?,
                    density_rate: r.f64()?,
                })
            })
            .collect::<ReadResult<Vec<_>>>()?;
        let na = r.count(16 * D)?;
        let accelerations = (0..na)
            .map(|_| {
                Ok(Acceleration {
                    total: r.vector()?,
                    contact: r.vector()?,
                })
            })
            .collect::<ReadResult<Vec<_>>>()?;
        let artificial_stress = r.matrices()?;
        let time = r.f64()?;
        let step = r.u64()?;
        let rebuilds = r.u64()?;
        let dt_floor = r.f64()?;
        if !r.is_at_end() {
            return Err(corrupt("bytes left after the end".into()));
        }
        Ok(SolverCheckpoint {
            kernel,
            settings,
            particles,
            list_positions,
            neighbour_radius,
            kinematics,
            accelerations,
            artificial_stress,
            time,
            step,
            rebuilds,
            dt_floor,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::ElasticMaterial;
    use crate::solver::BodySetup;
    use crate::CubicSpline;

    fn blocks() -> (SolverSettings, Vec<BodySetup<2>>) {
        let dx = 1e-3;
        let body = |x0: f64, v: f64, name: &str| {
            let positions: Vec<Vector<2>> = (0..8)
                .flat_map(|j| {
                    (0..6)
                        .map(move |i| Vector::<2>::new(x0 + (i as f64 + 0.5) * dx, (j as f64) * dx))
                })
                .collect();
            let n = positions.len();
            BodySetup {
                name: name.into(),
                material: ElasticMaterial::STEEL,
                positions,
                particle_volume: dx * dx,
                particle_volumes: Vec::new(),
                particle_spacings: Vec::new(),
                velocities: vec![Vector::<2>::new(v, 0.0); n],
                fixed: Vec::new(),
                surface: Vec::new(),
                contact_surface: Vec::new(),
            }
        };
        // Both blocks drift at 300 m/s, so that the neighbour list is rebuilt every few steps, and close at
        // 2 m/s, so that they interact.
        (
            SolverSettings::paper(dx),
            vec![body(-6e-3, 301.0, "a"), body(0.0, 299.0, "b")],
        )
    }

    fn solver() -> Solver<CubicSpline, 2> {
        let (s, b) = blocks();
        Solver::new(s, b).unwrap()
    }

    fn same_state(a: &Solver<CubicSpline, 2>, b: &Solver<CubicSpline, 2>) -> bool {
        particle_bits(&a.particles) == particle_bits(&b.particles)
            && a.time.to_bits() == b.time.to_bits()
            && a.step == b.step
            && a.rebuilds == b.rebuilds
    }

    #[test]
    fn restored_solver_continues_bit_for_bit() {
        let mut a = solver();
        for _ in 0..30 {
            a.step().unwrap();
        }
        let rebuilds = a.neighbour_rebuilds();
        assert!(rebuilds > 2, "{rebuilds} neighbour-list builds");
        let bytes = a.checkpoint().to_bytes();
        for _ in 0..40 {
            a.step().unwrap();
        }
        assert!(a.neighbour_rebuilds() > rebuilds + 2);
        let mut b = solver();
        b.restore(SolverCheckpoint::from_bytes(&bytes).unwrap())
            .unwrap();
        assert_eq!(b.step_count(), 30);
        for _ in 0..40 {
            b.step().unwrap();
        }
        assert!(same_state(&a, &b));
    }

    #[test]
    fn damaged_or_foreign_checkpoints_are_refused() {
        let a = solver();
        let bytes = a.checkpoint().to_bytes();
        let mut cut = bytes.clone();
        cut.truncate(bytes.len() / 2);
        assert!(matches!(
            SolverCheckpoint::<2>::from_bytes(&cut),
            Err(CheckpointError::Corrupt(_))
        ));
        let mut flipped = bytes.clone();
        flipped[100] ^= 1;
        assert!(SolverCheckpoint::<2>::from_bytes(&flipped).is_err());
        assert!(matches!(
            SolverCheckpoint::<3>::from_bytes(&bytes),
            Err(CheckpointError::Mismatch(_))
        ));
        let (mut s, b) = blocks();
        s.cfl = 0.2;
        let mut other = Solver::<CubicSpline, 2>::new(s, b).unwrap();
        let ck = SolverCheckpoint::from_bytes(&bytes).unwrap();
        assert!(matches!(
            other.restore(ck),
            Err(CheckpointError::Mismatch(_))
        ));
        assert_eq!(other.step_count(), 0);
    }

    #[test]
    fn primitives_round_trip() {
        let mut w = ByteWriter::new();
        w.u8(7);
        w.u16(300);
        w.u32(70_000);
        w.u64(u64::MAX);
        w.f64(f64::NAN);
        w.f64(-0.0);
        w.str("driven");
        w.bool(true);
        let bytes = w.finish_with_checksum();
        let mut r = ByteReader::with_checksum(&bytes).unwrap();
        assert_eq!(r.u8().unwrap(), 7);
        assert_eq!(r.u16().unwrap(), 300);
        assert_eq!(r.u32().unwrap(), 70_000);
        assert_eq!(r.u64().unwrap(), u64::MAX);
        assert!(r.f64().unwrap().is_nan());
        assert_eq!(r.f64().unwrap().to_bits(), (-0.0f64).to_bits());
        assert_eq!(r.str().unwrap(), "driven");
        assert!(r.bool().unwrap());
        assert!(r.is_at_end());
        assert!(r.u8().is_err());
    }
}
