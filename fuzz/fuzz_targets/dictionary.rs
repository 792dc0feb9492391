#![no_main]
//! Body: [`signpack::fuzz::dictionary`] (replayed by `cargo test` from `tests/fuzz-regressions/dictionary/`).
signrt_fuzz::target!(signpack::fuzz::dictionary);
