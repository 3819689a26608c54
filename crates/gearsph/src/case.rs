//! Case files (placeholder until written).
