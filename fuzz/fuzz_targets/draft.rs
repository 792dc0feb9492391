#![no_main]
//! Body: [`signpack::fuzz::draft`] (replayed by `cargo test` from `tests/fuzz-regressions/draft/`).
signrt_fuzz::target!(signpack::fuzz::draft);
