#![no_main]
//! Body: [`signpack::fuzz::pose`] (replayed by `cargo test` from `tests/fuzz-regressions/pose/`).
signrt_fuzz::target!(signpack::fuzz::pose);
