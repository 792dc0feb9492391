//! End-to-end tests across crates live in tests/; this library holds what they share with the
//! fuzz tooling: the fuzz targets by name and their seed corpora ([`fuzz_seeds`]).

pub mod fuzz_seeds;
