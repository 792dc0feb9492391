//! signpack: builds signrt dictionary archives from motion sources.
