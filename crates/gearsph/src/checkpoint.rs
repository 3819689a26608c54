//! Checkpoints of a run (placeholder until written).
