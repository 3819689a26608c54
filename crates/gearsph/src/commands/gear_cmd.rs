//! `gearsph gear` and `gearsph pair` (placeholder until written).
