//! Checkpoints of the solver state (placeholder until written).
