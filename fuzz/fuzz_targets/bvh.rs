#![no_main]
//! Body: [`signpack::fuzz::bvh`] (replayed by `cargo test` from `tests/fuzz-regressions/bvh/`).
signrt_fuzz::target!(signpack::fuzz::bvh);
