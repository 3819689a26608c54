//! Checkpoints of the total-Lagrangian solver: everything that determines its later steps, so that a solver
//! restored from a checkpoint continues bit for bit like the one that wrote it.
//!
//! Saved: every particle field (current positions, velocities, Cauchy stress, density, ...), the reference
//! configuration (positions X and volumes V0), the deformation state of the last evaluation (F and the corrected
//! first Piola-Kirchhoff stress `P B0^T`), the accelerations of the last evaluation (internal and contact), the
//! positions the contact list was built at, the contact time step, the time, the step count and the number of
//! contact searches, with the settings, the TL settings (contact modulus filled in) and the time-step floor.
//! Not saved, because [`TotalLagrangianSolver::new`] makes them again from the same settings and bodies: the
//! reference pairs and the corrections `B0`, which depend only on the reference positions, volumes and body ids.
//! [`TotalLagrangianSolver::restore`] checks those inputs bit for bit (and the settings, bodies, masses, particle
//! order), so the rebuilt pairs and corrections are the saved run's. The contact list is rebuilt from the saved
//! positions and radius; its build depends on nothing else.
//!
//! Byte format ([`crate::checkpoint::ByteWriter`], little-endian): the magic `SPHTLSTA`, the format version
//! ([`TL_FORMAT_VERSION`], u32), the dimension (u32), the kernel name, the settings (as in
//! [`crate::checkpoint`]), the hourglass coefficient and the four penalty values, the particle fields (as in
//! [`crate::checkpoint`]), then the runs of reference positions, reference volumes, deformation gradients,
//! corrected PK1 stresses, internal and contact accelerations and list positions, the scalars, and an FNV-1a 64
//! checksum of everything before it.

use super::{TlContact, TlSettings, TotalLagrangianSolver};
use crate::checkpoint::{
    check_kernel, check_particles, read_head, read_particles, read_settings, same_bits, write_head,
    write_particles, write_settings, ByteReader, ByteWriter, CheckpointError,
};
use crate::equations::penalty::PenaltySettings;
use crate::equations::surface_contact::{SurfaceContactSettings, SurfaceContactState};
use crate::kernel::Kernel;
use crate::math::{Matrix, Real, Vector};
use crate::neighbours::NeighbourList;
use crate::particles::Particles;
use crate::solver::SolverSettings;

/// Version of the byte format written by [`TlCheckpoint::to_bytes`]; other versions are refused.
pub const TL_FORMAT_VERSION: u32 = 2;

/// First bytes of a total-Lagrangian checkpoint.
const TL_MAGIC: &[u8; 8] = b"SPHTLSTA";

/// The complete state of a [`TotalLagrangianSolver`] at a step boundary (see the module documentation).
#[derive(Clone, Debug)]
pub struct TlCheckpoint<const D: usize> {
    /// Name of the kernel ([`Kernel::NAME`]).
    pub kernel: String,
    /// The settings the solver ran with (checked on restore).
    pub settings: SolverSettings,
    /// The TL settings, contact modulus filled in (checked on restore).
    pub tl: TlSettings,
    /// Every particle field.
    pub particles: Particles<D>,
    /// Reference positions X, m (checked on restore).
    pub reference: Vec<Vector<D>>,
    /// Reference volumes V0, m^D (checked on restore).
    pub volume0: Vec<Real>,
    /// Deformation gradients of the last evaluation.
    pub deformation: Vec<Matrix<D>>,
    /// Corrected first Piola-Kirchhoff stresses `P B0^T` of the last evaluation, Pa.
    pub pk1_corrected: Vec<Matrix<D>>,
    /// Internal accelerations of the last evaluation, m/s^2.
    pub internal: Vec<Vector<D>>,
    /// Contact accelerations of the last evaluation, m/s^2.
    pub contact: Vec<Vector<D>>,
    /// Positions at the last contact search (empty with one body).
    pub list_positions: Vec<Vector<D>>,
    /// The contact time step, s (checked on restore).
    pub contact_dt: Real,
    /// Simulated time, s.
    pub time: Real,
    /// Steps taken.
    pub step: u64,
    /// Contact searches so far.
    pub rebuilds: u64,
    /// The time-step floor, s (checked on restore).
    pub dt_floor: Real,
    /// The surface contact's state (empty without it).
    pub surface: SurfaceContactState<D>,
}

fn same_vector_bits<const D: usize>(a: &[Vector<D>], b: &[Vector<D>]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| same_bits(x.as_slice(), y.as_slice()))
}

impl<K: Kernel, const D: usize> TotalLagrangianSolver<K, D> {
    /// The complete state at the current step boundary.
    pub fn checkpoint(&self) -> TlCheckpoint<D> {
        TlCheckpoint {
            kernel: K::NAME.to_string(),
            settings: self.settings.clone(),
            tl: self.tl,
            particles: self.particles.clone(),
            reference: self.reference.clone(),
            volume0: self.volume0.clone(),
            deformation: self.deformation.clone(),
            pk1_corrected: self.pk1_corrected.clone(),
            internal: self.internal.clone(),
            contact: self.contact.clone(),
            list_positions: self.list_positions.clone(),
            contact_dt: self.contact_dt,
            time: self.time,
            step: self.step,
            rebuilds: self.rebuilds,
            dt_floor: self.clock.floor(),
            surface: self.surfaces.saved_state(),
        }
    }

    /// Puts the solver into the state of `ck`. The solver must have been made by
    /// [`TotalLagrangianSolver::new`] with the settings and bodies of the run that wrote the checkpoint: the
    /// kernel, settings, TL settings, time-step floor, contact step, particle count, bodies, fixed flags, masses,
    /// particle order and reference configuration must agree, or nothing is changed.
    pub fn restore(&mut self, ck: TlCheckpoint<D>) -> Result<(), CheckpointError> {
        let mismatch = |what: String| Err(CheckpointError::Mismatch(what));
        check_kernel(&ck.kernel, K::NAME)?;
        if ck.settings != self.settings || ck.tl != self.tl {
            return mismatch(format!(
                "settings {:?} and {:?}, the solver's are {:?} and {:?}",
                ck.settings, ck.tl, self.settings, self.tl
            ));
        }
        if ck.dt_floor.to_bits() != self.clock.floor().to_bits()
            || ck.contact_dt.to_bits() != self.contact_dt.to_bits()
        {
            return mismatch(format!(
                "time-step floor {:e} s and contact step {:e} s, the solver's are {:e} s and {:e} s",
                ck.dt_floor,
                ck.contact_dt,
                self.clock.floor(),
                self.contact_dt
            ));
        }
        check_particles(&ck.particles, &self.particles)?;
        let n = self.particles.len();
        let lens = [
            ("deformation gradients", ck.deformation.len()),
            ("PK1 stresses", ck.pk1_corrected.len()),
            ("internal accelerations", ck.internal.len()),
            ("contact accelerations", ck.contact.len()),
        ];
        for (what, len) in lens {
            if len != n {
                return mismatch(format!("{len} {what} for a model of {n} particles"));
            }
        }
        let list_len = if self.has_pair_contact() { n } else { 0 };
        if ck.list_positions.len() != list_len {
            return mismatch(format!(
                "{} contact-list positions, {list_len} expected",
                ck.list_positions.len()
            ));
        }
        if !same_vector_bits(&ck.reference, &self.reference)
            || !same_bits(&ck.volume0, &self.volume0)
        {
            return mismatch("the reference configuration differs from the model's".into());
        }
        let mut surfaces = self.surfaces.clone();
        if !surfaces.restore_state(
            ck.surface,
            &ck.particles.position,
            &self.reference,
            &ck.particles.velocity,
            &ck.deformation,
        ) {
            return mismatch(format!(
                "the surface-contact state does not fit the model's {} surface vertices",
                self.surfaces.len()
            ));
        }
        self.surfaces = surfaces;
        self.particles = ck.particles;
        self.deformation = ck.deformation;
        self.pk1_corrected = ck.pk1_corrected;
        self.internal = ck.internal;
        self.contact = ck.contact;
        self.list_positions = ck.list_positions;
        if let Some(radius) = self.pair_contact_radius() {
            self.contact_list = NeighbourList::build(&self.list_positions, radius);
        }
        self.time = ck.time;
        self.step = ck.step;
        self.rebuilds = ck.rebuilds;
        // Derived from the restored positions and F, for the hourglass energy before the next step.
        let mut moments = std::mem::take(&mut self.hourglass_moments);
        self.evaluate_hourglass_moments(&mut moments);
        self.hourglass_moments = moments;
        Ok(())
    }
}

impl<const D: usize> TlCheckpoint<D> {
    /// The checkpoint in the byte format of the module documentation.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = ByteWriter::new();
        write_head(&mut w, TL_MAGIC, TL_FORMAT_VERSION, D, &self.kernel);
        write_settings(&mut w, &self.settings);
        w.f64(self.tl.hourglass);
        match &self.tl.contact {
            TlContact::Penalty(c) => {
                w.u64(0);
                for x in [c.stiffness_scale, c.damping, c.distance, c.modulus] {
                    w.f64(x);
                }
            }
            TlContact::Surface(s) => {
                w.u64(1);
                for x in [
                    s.stiffness_scale,
                    s.damping,
                    s.friction,
                    s.modulus,
                    s.density,
                ] {
                    w.f64(x);
                }
            }
        }
        write_particles(&mut w, &self.particles);
        w.vectors(&self.reference);
        w.f64s(&self.volume0);
        w.matrices(&self.deformation);
        w.matrices(&self.pk1_corrected);
        w.vectors(&self.internal);
        w.vectors(&self.contact);
        w.vectors(&self.list_positions);
        w.f64(self.contact_dt);
        w.f64(self.time);
        w.u64(self.step);
        w.u64(self.rebuilds);
        w.f64(self.dt_floor);
        w.vectors(&self.surface.friction);
        w.vectors(&self.surface.force);
        w.f64s(&self.surface.penetration);
        w.finish_with_checksum()
    }

    /// Reads a checkpoint written by [`TlCheckpoint::to_bytes`] for dimension `D`.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, CheckpointError> {
        let corrupt = |m: String| CheckpointError::Corrupt(m);
        let mut r = ByteReader::with_checksum(bytes)?;
        let kernel = read_head(
            &mut r,
            TL_MAGIC,
            TL_FORMAT_VERSION,
            D,
            "a total-Lagrangian checkpoint",
        )?;
        let settings = read_settings(&mut r)?;
        let hourglass = r.f64()?;
        let contact = match r.u64()? {
            0 => TlContact::Penalty(PenaltySettings {
                stiffness_scale: r.f64()?,
                damping: r.f64()?,
                distance: r.f64()?,
                modulus: r.f64()?,
            }),
            1 => TlContact::Surface(SurfaceContactSettings {
                stiffness_scale: r.f64()?,
                damping: r.f64()?,
                friction: r.f64()?,
                modulus: r.f64()?,
                density: r.f64()?,
            }),
            other => return Err(corrupt(format!("contact kind {other}"))),
        };
        let particles = read_particles(&mut r)?;
        let ck = TlCheckpoint {
            kernel,
            settings,
            tl: TlSettings { hourglass, contact },
            particles,
            reference: r.vectors()?,
            volume0: r.f64s()?,
            deformation: r.matrices()?,
            pk1_corrected: r.matrices()?,
            internal: r.vectors()?,
            contact: r.vectors()?,
            list_positions: r.vectors()?,
            contact_dt: r.f64()?,
            time: r.f64()?,
            step: r.u64()?,
            rebuilds: r.u64()?,
            dt_floor: r.f64()?,
            surface: SurfaceContactState {
                friction: r.vectors()?,
                force: r.vectors()?,
                penetration: r.f64s()?,
            },
        };
        if !r.is_at_end() {
            return Err(corrupt("bytes left after the end".into()));
        }
        Ok(ck)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::ElasticMaterial;
    use crate::solver::BodySetup;
    use crate::CubicSpline;

    fn solver() -> TotalLagrangianSolver<CubicSpline, 2> {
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
        // Both blocks drift at 300 m/s, so that the contact list is rebuilt every few steps, and close at
        // 2 m/s, so that they touch.
        TotalLagrangianSolver::new(
            SolverSettings::paper(dx),
            vec![body(-6e-3, 301.0, "a"), body(0.0, 299.0, "b")],
            TlSettings::default(),
        )
        .unwrap()
    }

    fn bits(s: &TotalLagrangianSolver<CubicSpline, 2>) -> Vec<u64> {
        let mut bits = crate::checkpoint::particle_bits(s.particles());
        bits.extend([
            s.time().to_bits(),
            s.step_count(),
            s.contact_list_rebuilds(),
        ]);
        bits
    }

    #[test]
    fn restored_tl_solver_continues_bit_for_bit() {
        let mut a = solver();
        for _ in 0..30 {
            a.step().unwrap();
        }
        let rebuilds = a.contact_list_rebuilds();
        assert!(rebuilds > 2, "{rebuilds} contact searches");
        let bytes = a.checkpoint().to_bytes();
        for _ in 0..40 {
            a.step().unwrap();
        }
        assert!(a.contact_list_rebuilds() > rebuilds + 2);
        let mut b = solver();
        b.restore(TlCheckpoint::from_bytes(&bytes).unwrap())
            .unwrap();
        assert_eq!(b.step_count(), 30);
        for _ in 0..40 {
            b.step().unwrap();
        }
        assert_eq!(bits(&a), bits(&b));
    }

    #[test]
    fn damaged_or_foreign_tl_checkpoints_are_refused() {
        let a = solver();
        let bytes = a.checkpoint().to_bytes();
        let mut cut = bytes.clone();
        cut.truncate(bytes.len() / 2);
        assert!(matches!(
            TlCheckpoint::<2>::from_bytes(&cut),
            Err(CheckpointError::Corrupt(_))
        ));
        assert!(matches!(
            TlCheckpoint::<3>::from_bytes(&bytes),
            Err(CheckpointError::Mismatch(_))
        ));
        let ul = crate::Solver::<CubicSpline, 2>::new(
            SolverSettings::paper(1e-3),
            vec![BodySetup {
                name: "a".into(),
                material: ElasticMaterial::STEEL,
                positions: vec![Vector::<2>::zeros(), Vector::<2>::new(1e-3, 0.0)],
                particle_volume: 1e-6,
                particle_volumes: Vec::new(),
                particle_spacings: Vec::new(),
                velocities: Vec::new(),
                fixed: Vec::new(),
                surface: Vec::new(),
                contact_surface: Vec::new(),
            }],
        )
        .unwrap();
        assert!(TlCheckpoint::<2>::from_bytes(&ul.checkpoint().to_bytes()).is_err());
        let mut other = solver();
        other.tl.hourglass = 2.0;
        let ck = TlCheckpoint::from_bytes(&bytes).unwrap();
        assert!(matches!(
            other.restore(ck),
            Err(CheckpointError::Mismatch(_))
        ));
        assert_eq!(other.step_count(), 0);
    }
}
