//! Quantisation and entropy coding of clip tracks.
pub mod binary;
