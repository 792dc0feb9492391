//! signrt: the on-device half of the sign-language synthesis system.
//!
//! Data flows one way: archive bytes → [`format`] → [`clip`] (decoded by [`codec`]) → sampled
//! poses → forward kinematics on the [`skeleton`] → skinning palette.
//! Sentences: segmented text → [`plan`] (timeline with transitions) → [`player`] (pose and
//! palette per frame, bounded clip cache) → optionally [`export`] (BVH). [`text`] joins the
//! lexicon's segmentation to the planner; the `signrt` binary (feature `cli`) drives it all.

pub mod alloc_stats;
pub mod avatar;
#[cfg(feature = "bench")]
pub mod bench;
pub mod clip;
pub mod codec;
pub mod export;
pub mod face;
pub mod face_shapes;
pub mod format;
#[cfg(feature = "write")]
pub mod fuzz;
pub mod kiosk;
pub mod life;
pub mod mesh;
pub mod nonmanual;
pub mod output;
pub mod plan;
pub mod playback;
pub mod player;
pub mod render;
pub mod retarget;
#[cfg(feature = "review")]
pub mod review;
pub mod signer;
pub mod skeleton;
pub mod subtitle;
#[cfg(feature = "write")]
#[doc(hidden)]
pub mod testkit;
pub mod text;

pub use avatar::Avatar;

/// Heap the runtime core may hold beyond the archive's own bytes (which are mapped or embedded) while it
/// plans and plays messages one after another: the parsed index, the inflated lexicon and anchors, the
/// player with its clip cache ([`player::CLIP_CACHE_BYTES`]) and the current plan. Held by
/// `tests/heap_budget.rs`; `cargo bench -p signrt --bench sms` prints the figure.
pub const CORE_HEAP_BUDGET_BYTES: usize = 1_000_000;
pub use skeleton::{Skeleton, Transform, MAX_JOINTS};
pub mod lexicon;
