//! signpack: builds signrt dictionary archives from motion sources.
//!
//! import (BVH) → [`source`] clip → [`quantize`] steps + [`reduce`] kept frames, judged by the
//! [`metric`] → the runtime's clip encoder → archive.

pub mod build;
pub mod check;
pub mod check_reference;
pub mod compress;
pub mod dictionary;
pub mod draft;
pub mod edit;
pub mod face;
pub mod fuzz;
pub mod generate;
pub mod import;
pub mod lexicon_build;
pub mod lexicon_source;
pub mod metric;
pub mod notes;
pub mod posture;
pub mod preflight;
pub mod quantize;
pub mod recordings;
pub mod reduce;
pub mod reference;
pub mod skin_quality;
pub mod source;
pub mod stats;
