//! signpack: builds signrt dictionary archives from motion sources.

pub mod import;
