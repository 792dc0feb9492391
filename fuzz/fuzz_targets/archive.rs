#![no_main]
//! Body: [`signrt::fuzz::archive`] (replayed by `cargo test` from `tests/fuzz-regressions/archive/`).
signrt_fuzz::target!(signrt::fuzz::archive);
