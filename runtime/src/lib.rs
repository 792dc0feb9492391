//! signrt: the on-device half of the sign-language synthesis system.
//!
//! Data flows one way: archive bytes → [`format`] → [`clip`] (decoded by [`codec`]) → sampled
//! poses → forward kinematics on the [`skeleton`] → skinning palette.
//! Sentences: segmented text → [`plan`] (timeline with transitions) → [`player`] (pose and
//! palette per frame, bounded clip cache) → optionally [`export`] (BVH). [`text`] joins the
//! lexicon's segmentation to the planner; the `signrt` binary (feature `cli`) drives it all.

pub mod avatar;
pub mod clip;
pub mod codec;
pub mod export;
pub mod format;
pub mod kiosk;
pub mod mesh;
pub mod output;
pub mod plan;
pub mod player;
pub mod render;
pub mod retarget;
pub mod skeleton;
pub mod subtitle;
#[cfg(feature = "write")]
#[doc(hidden)]
pub mod testkit;
pub mod text;

pub use avatar::Avatar;
pub use skeleton::{Skeleton, Transform, MAX_JOINTS};
pub mod lexicon;
