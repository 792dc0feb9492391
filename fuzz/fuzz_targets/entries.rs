#![no_main]
//! Body: [`signrt::fuzz::entries`] (replayed by `cargo test` from `tests/fuzz-regressions/entries/`).
signrt_fuzz::target!(signrt::fuzz::entries);
