//! signpack: builds signrt dictionary archives from motion sources.
pub mod lexicon_source;
