//! PNG figures (placeholder until written).
