//! The avatar: skeleton, inverse bind pose and skinned mesh, everything the renderer needs to draw
//! the signer. Its binary encoding (FORMAT.md §8) is [`codec`], as the lexicon's is in
//! [`crate::lexicon`]; its CPU skinners are [`crate::render::linear_skin`] and
//! [`crate::render::reference`].

use crate::mesh::SkinnedMesh;
use crate::skeleton::{Skeleton, Transform};

pub mod codec;

#[cfg(feature = "write")]
pub use codec::oct_encode;
pub use codec::{
    bounds, face_step, oct_decode, position_error_bound, AvatarError, FACE_OFFSET_LEVELS, MAGIC,
    MAX_VERTICES, NORMAL_MAX_ERROR_RAD, VERSION,
};

/// Skeleton + inverse bind pose + skinned mesh, everything the renderer needs to draw the signer.
#[derive(Clone, Debug, PartialEq)]
pub struct Avatar {
    pub skeleton: Skeleton,
    /// Per joint: the inverse of its bind (rest) world transform.
    pub inverse_bind: Vec<Transform>,
    pub mesh: SkinnedMesh,
}

impl Avatar {
    /// The skinning palette of the rest pose (identity transforms up to rounding).
    pub fn rest_palette(&self) -> Vec<Transform> {
        let mut world = vec![Transform::IDENTITY; self.skeleton.len()];
        self.skeleton.rest_world(&mut world);
        let mut pal = vec![Transform::IDENTITY; self.skeleton.len()];
        crate::skeleton::skinning_palette(&world, &self.inverse_bind, &mut pal);
        pal
    }
}
