//! signrt: the on-device half of the sign-language synthesis system.
//!
//! Data flows one way: archive bytes → [`format`] → [`clip`] (decoded by [`codec`]) → sampled
//! poses → forward kinematics on the [`skeleton`] → skinning palette.

pub mod avatar;
pub mod clip;
pub mod codec;
pub mod format;
pub mod mesh;
pub mod output;
pub mod render;
pub mod skeleton;

pub use avatar::Avatar;
pub use skeleton::{Skeleton, Transform, MAX_JOINTS};
