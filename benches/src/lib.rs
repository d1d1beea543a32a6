//! Benchmarks of fingertrack live in `benches/`.
