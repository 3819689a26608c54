//! Checkpoints of both solvers: a restored solver continues bit for bit; damaged, foreign and old checkpoints
//! are refused with the error kind that says why.

mod common;

use common::{drifting_blocks, steel_body, DRIFT_DX};
use sph::checkpoint::{CheckpointError, SolverCheckpoint};
use sph::equations::penalty::PenaltySettings;
use sph::particles::Particles;
use sph::total_lagrangian::checkpoint::TlCheckpoint;
use sph::total_lagrangian::{TlSettings, TotalLagrangianSolver};
use sph::{Contact, CubicSpline, SolverSettings, UpdatedLagrangianSolver, Vector};

type Ul = UpdatedLagrangianSolver<CubicSpline, 2>;
type Tl = TotalLagrangianSolver<CubicSpline, 2>;

fn solver() -> Ul {
    UpdatedLagrangianSolver::new(SolverSettings::paper(DRIFT_DX), drifting_blocks()).unwrap()
}

/// The drifting blocks meeting through the particle-pair penalty contact.
fn tl_solver_with(tl: TlSettings) -> Tl {
    let settings = SolverSettings {
        contact: Contact::new(PenaltySettings::default()),
        ..SolverSettings::paper(DRIFT_DX)
    };
    TotalLagrangianSolver::new(settings, drifting_blocks(), tl).unwrap()
}

fn tl_solver() -> Tl {
    tl_solver_with(TlSettings::default())
}

/// The bits of the particles' positions, velocities, stresses and densities: what two runs that should agree
/// bit for bit are compared on.
fn particle_bits<const D: usize>(p: &Particles<D>) -> Vec<u64> {
    p.position
        .iter()
        .chain(&p.velocity)
        .flat_map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
        .chain(p.stress.iter().flat_map(|m| m.iter().map(|x| x.to_bits())))
        .chain(p.density.iter().map(|x| x.to_bits()))
        .collect()
}

fn same_state(a: &Ul, b: &Ul) -> bool {
    particle_bits(a.particles()) == particle_bits(b.particles())
        && a.time().to_bits() == b.time().to_bits()
        && a.step_count() == b.step_count()
        && a.neighbour_rebuilds() == b.neighbour_rebuilds()
}

fn tl_bits(s: &Tl) -> Vec<u64> {
    let mut bits = particle_bits(s.particles());
    bits.extend([
        s.time().to_bits(),
        s.step_count(),
        s.contact_list_rebuilds(),
    ]);
    bits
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
    let mut s = SolverSettings::paper(DRIFT_DX);
    s.cfl = 0.2;
    let mut other = Ul::new(s, drifting_blocks()).unwrap();
    let ck = SolverCheckpoint::from_bytes(&bytes).unwrap();
    assert!(matches!(
        other.restore(ck),
        Err(CheckpointError::Mismatch(_))
    ));
    assert_eq!(other.step_count(), 0);
}

#[test]
fn restored_tl_solver_continues_bit_for_bit() {
    let mut a = tl_solver();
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
    let mut b = tl_solver();
    b.restore(TlCheckpoint::from_bytes(&bytes).unwrap())
        .unwrap();
    assert_eq!(b.step_count(), 30);
    for _ in 0..40 {
        b.step().unwrap();
    }
    assert_eq!(tl_bits(&a), tl_bits(&b));
}

#[test]
fn damaged_or_foreign_tl_checkpoints_are_refused() {
    let a = tl_solver();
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
    let two = vec![Vector::<2>::zeros(), Vector::<2>::new(1e-3, 0.0)];
    let ul = Ul::new(
        SolverSettings::paper(1e-3),
        vec![steel_body("a", two, 1e-6, Vector::<2>::zeros())],
    )
    .unwrap();
    assert!(TlCheckpoint::<2>::from_bytes(&ul.checkpoint().to_bytes()).is_err());
    let mut other = tl_solver_with(TlSettings {
        hourglass: 2.0,
        ..TlSettings::default()
    });
    let ck = TlCheckpoint::from_bytes(&bytes).unwrap();
    assert!(matches!(
        other.restore(ck),
        Err(CheckpointError::Mismatch(_))
    ));
    assert_eq!(other.step_count(), 0);
    // Another contact: the settings' contact is checked by its description.
    let settings = SolverSettings {
        contact: Contact::new(PenaltySettings {
            damping: 0.5,
            ..PenaltySettings::default()
        }),
        ..SolverSettings::paper(DRIFT_DX)
    };
    let mut other = Tl::new(settings, drifting_blocks(), TlSettings::default()).unwrap();
    match other.restore(TlCheckpoint::from_bytes(&bytes).unwrap()) {
        Err(CheckpointError::Mismatch(m)) => assert!(m.contains("contact"), "{m}"),
        r => panic!("{r:?}"),
    }
    assert_eq!(other.step_count(), 0);
}

/// Format 2 (the hand-written byte format): the magic, the version as a little-endian u32, the dimension, ...
fn old_format(magic: &[u8; 8]) -> Vec<u8> {
    let mut old = magic.to_vec();
    old.extend(2u32.to_le_bytes());
    old.extend(2u32.to_le_bytes());
    old.extend([0u8; 64]);
    old
}

#[test]
fn checkpoints_of_the_old_byte_format_are_refused_naming_the_format() {
    // The updated-Lagrangian format is at version 5 (version 3 had no shared core state, version 4 no contact
    // model in it).
    let expected = "format version 2, this build reads format version 5";
    match SolverCheckpoint::<2>::from_bytes(&old_format(b"SPHSTATE")) {
        Err(CheckpointError::Corrupt(m)) => assert!(m.contains(expected), "{m}"),
        other => panic!("{other:?}"),
    }
    // The total-Lagrangian format is at version 6 (version 3 had no hubs, version 4 no shared core state,
    // version 5 the surface contact's state apart from the core's contact model).
    let expected = "format version 2, this build reads format version 6";
    match TlCheckpoint::<2>::from_bytes(&old_format(b"SPHTLSTA")) {
        Err(CheckpointError::Corrupt(m)) => assert!(m.contains(expected), "{m}"),
        other => panic!("{other:?}"),
    }
}
