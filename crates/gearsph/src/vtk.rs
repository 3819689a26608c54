//! VTK XML output (placeholder until written).
