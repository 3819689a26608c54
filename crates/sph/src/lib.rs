//! SPH elastic solid solver.
