//! signrt: the on-device half of the sign-language synthesis system.
pub mod lexicon;
