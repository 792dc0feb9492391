#![no_main]
//! Body: [`signrt::fuzz::text`] (replayed by `cargo test` from `tests/fuzz-regressions/text/`).
signrt_fuzz::target!(signrt::fuzz::text);
