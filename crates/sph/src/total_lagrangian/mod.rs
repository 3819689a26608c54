//! Total-Lagrangian SPH for elastic solids (placeholder until written).
