//! signrt: the on-device half of the sign-language synthesis system.
//!
//! The pipeline, one module a step (each takes its input and writes into caller-owned buffers):
//! text → segment ([`lexicon`], [`text`]) → plan ([`plan`], with [`grammar`] for the face and head
//! markers) → sample ([`player`]: local pose and face per frame, bounded clip cache; clips are
//! [`clip`], decoded by [`codec`] from the archive read by [`format`]) → retarget ([`retarget`],
//! onto the [`avatar`]'s rig) → local-to-model ([`skeleton`]) and skin → draw ([`render`]).
//! [`signer`] runs it all for one message; [`export`] writes the sampled motion as BVH. The
//! `signrt` binary (feature `cli`) is the only place where errors become text.
//!
//! No module depends on a module that depends on it: [`joints`] (hand joints by name) is the leaf
//! that both the archive writer and the planner use, and `testkit` (feature `testkit`) is for
//! tests only.

pub mod alloc_stats;
pub mod avatar;
#[cfg(feature = "bench")]
pub mod bench;
pub mod bvh;
pub mod bytes;
pub mod clip;
pub mod codec;
pub mod export;
pub mod face;
pub mod face_shapes;
pub mod format;
#[cfg(feature = "write")]
pub mod fuzz;
pub mod grammar;
pub mod joints;
pub mod kiosk;
pub mod life;
pub mod mesh;
pub mod mouthing;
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
#[cfg(feature = "testkit")]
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
