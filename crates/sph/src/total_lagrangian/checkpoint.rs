//! Checkpoints of the total-Lagrangian solver: everything that determines its later steps, so that a solver
//! restored from a checkpoint continues bit for bit like the one that wrote it.
//!
//! Saved: the core's state ([`CoreCheckpoint`]), the TL settings (checked), the reference configuration
//! (checked bit for bit), F and the corrected first Piola-Kirchhoff stress `P B0^T`, the accelerations, the
//! contact list's build positions, the count of contact searches and the surface contact's state. The reference
//! pairs and corrections `B0` are made again by [`TotalLagrangianSolver::new`] from the checked reference
//! configuration, so they are the saved run's; so is the contact list, rebuilt from the saved positions.
//!
//! Format: that of [`crate::checkpoint`] with the magic `SPHTLSTA` and [`TL_FORMAT_VERSION`]; the body is
//! [`TlCheckpoint`] as serde derives it.

use super::{TlSettings, TotalLagrangianSolver};
use crate::checkpoint::{
    check_kernel, check_lengths, decode_solver, encode_solver, same_bits, CheckpointError,
    CoreCheckpoint,
};
use crate::contact::ContactInput;
use crate::equations::FieldsView;
use crate::kernel::Kernel;
use crate::math::{Matrix, Real, Vector};
use crate::neighbours::NeighbourList;
use serde::{Deserialize, Serialize};

/// Version of the format written by [`TlCheckpoint::to_bytes`]; other versions are refused. Version 2 was the
/// hand-written byte format before the serde encoding; version 3 had no hubs; version 4 had no shared core state;
/// version 5 kept the surface contact's state here instead of the core's contact model's.
pub const TL_FORMAT_VERSION: u32 = 6;

/// First bytes of a total-Lagrangian checkpoint.
const TL_MAGIC: &[u8; 8] = b"SPHTLSTA";

/// The complete state of a [`TotalLagrangianSolver`] at a step boundary (see the module documentation).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TlCheckpoint<const D: usize> {
    /// Name of the kernel ([`Kernel::NAME`]); saved in the header.
    #[serde(skip)]
    pub kernel: String,
    /// The core's state: settings, contact, particles, time, step, time-step floor, contact step, hubs.
    pub core: CoreCheckpoint<D>,
    /// The TL settings (checked on restore).
    pub tl: TlSettings,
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
    /// Contact searches so far.
    pub rebuilds: u64,
}

impl<K: Kernel, const D: usize> TotalLagrangianSolver<K, D> {
    /// The complete state at the current step boundary.
    pub fn checkpoint(&self) -> TlCheckpoint<D> {
        let tl = &self.formulation;
        TlCheckpoint {
            kernel: K::NAME.to_string(),
            core: self.core.checkpoint(),
            tl: tl.tl,
            reference: tl.reference.clone(),
            volume0: tl.volume0.clone(),
            deformation: tl.deformation.clone(),
            pk1_corrected: tl.pk1_corrected.clone(),
            internal: tl.internal.clone(),
            contact: tl.contact.clone(),
            list_positions: tl.list_positions.clone(),
            rebuilds: tl.rebuilds,
        }
    }

    /// Puts the solver into the state of `ck`. The solver must have been made by
    /// [`TotalLagrangianSolver::new`] with the settings and bodies of the run that wrote the checkpoint: the
    /// kernel, settings, TL settings, time-step floor, contact step, particle count, bodies, fixed flags, masses,
    /// particle order, hubs and reference configuration must agree, or nothing is changed.
    pub fn restore(&mut self, ck: TlCheckpoint<D>) -> Result<(), CheckpointError> {
        let mismatch = |what: String| Err(CheckpointError::Mismatch(what));
        check_kernel(&ck.kernel, K::NAME)?;
        self.core.check_restore(&ck.core)?;
        let tl = &self.formulation;
        if ck.tl != tl.tl {
            let (found, own) = (ck.tl, tl.tl);
            return mismatch(format!("TL settings {found:?}, the solver's are {own:?}"));
        }
        let n = self.core.particles.len();
        let list_len = tl.pair_contact_radius(&self.core).map_or(0, |_| n);
        let lens = [
            ("deformation gradients", ck.deformation.len()),
            ("PK1 stresses", ck.pk1_corrected.len()),
            ("internal accelerations", ck.internal.len()),
            ("contact accelerations", ck.contact.len()),
        ];
        check_lengths(&lens, n)?;
        if ck.list_positions.len() != list_len {
            let found = ck.list_positions.len();
            return mismatch(format!(
                "{found} contact-list positions, {list_len} expected"
            ));
        }
        let reference = (ck.reference.iter().flatten(), tl.reference.iter().flatten());
        if !same_bits(reference.0, reference.1) || !same_bits(&ck.volume0, &tl.volume0) {
            return mismatch("the reference configuration differs from the model's".into());
        }
        let input = ContactInput {
            fields: FieldsView::of(&ck.core.particles),
            candidates: &tl.contact_list,
            reference: &tl.reference,
            deformation: &ck.deformation,
        };
        self.core
            .contact
            .restore_state(&ck.core.contact_state, &input)
            .map_err(CheckpointError::Mismatch)?;
        self.core.restore(ck.core);
        let (core, tl) = (&self.core, &mut self.formulation);
        tl.deformation = ck.deformation;
        tl.pk1_corrected = ck.pk1_corrected;
        tl.internal = ck.internal;
        tl.contact = ck.contact;
        tl.list_positions = ck.list_positions;
        if let Some(radius) = tl.pair_contact_radius(core) {
            tl.contact_list = NeighbourList::build_between_bodies(
                &tl.list_positions,
                &core.particles.body,
                radius,
            );
        }
        tl.rebuilds = ck.rebuilds;
        // Derived from the restored positions and F, for the hourglass energy before the next step.
        let mut moments = std::mem::take(&mut tl.hourglass_moments);
        tl.evaluate_hourglass_moments(core, &mut moments);
        tl.hourglass_moments = moments;
        Ok(())
    }
}

impl<const D: usize> TlCheckpoint<D> {
    /// The checkpoint in the format of the module documentation.
    pub fn to_bytes(&self) -> Vec<u8> {
        encode_solver::<_, D>(TL_MAGIC, TL_FORMAT_VERSION, &self.kernel, self)
    }

    /// Reads a checkpoint written by [`TlCheckpoint::to_bytes`] for dimension `D`.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, CheckpointError> {
        let what = "a total-Lagrangian checkpoint";
        let (kernel, ck) = decode_solver::<Self, D>(bytes, TL_MAGIC, TL_FORMAT_VERSION, what)?;
        Ok(TlCheckpoint { kernel, ..ck })
    }
}
