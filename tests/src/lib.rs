//! End-to-end tests across crates live in tests/; this library holds what they share with the
//! fuzz tooling: the fuzz targets by name and their seed corpora ([`fuzz_seeds`]), and the reader
//! of the documents' shell commands ([`doc_commands`]) that the crates' tests include by path.

pub mod doc_commands;
pub mod fuzz_seeds;
