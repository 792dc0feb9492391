#![no_main]
//! Body: [`signpack::fuzz::description`] (replayed by `cargo test` from `tests/fuzz-regressions/description/`).
signrt_fuzz::target!(signpack::fuzz::description);
