//! Penalty contact between bodies (placeholder until written).
