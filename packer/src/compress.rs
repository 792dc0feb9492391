//! One clip from source to coded stream: quantise, reduce, encode, then verify by decoding.

use signrt::codec::{decode_clip, encode_clip, QuantizedClip};
use signrt::{Skeleton, Transform};

use crate::metric::{clip_errors, source_world, ErrorStats};
use crate::quantize::quantize;
use crate::reduce::{error_bounded, weight_drop};
use crate::source::SourceClip;

/// How frames are chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reduction {
    /// Drop frames while the total error stays within the tolerance (the default).
    ErrorBounded,
    /// The reference method: drop this fraction of frames by smallest weight Q_i.
    Weight { drop: f64 },
}

#[derive(Clone, Copy, Debug)]
pub struct CompressOptions {
    /// Max virtual-vertex error, metres.
    pub tolerance_m: f32,
    pub reduction: Reduction,
    /// Share of the tolerance given to quantisation; frame dropping may use the rest.
    pub quantization_share: f32,
}

impl Default for CompressOptions {
    fn default() -> Self {
        CompressOptions {
            tolerance_m: 0.001,
            reduction: Reduction::ErrorBounded,
            quantization_share: 0.9,
        }
    }
}

pub struct Compressed {
    pub bytes: Vec<u8>,
    pub kept_frames: usize,
    /// Errors of the decoded stream against the source, every joint of every frame.
    pub errors: ErrorStats,
}

#[derive(Debug, thiserror::Error)]
pub enum CompressError {
    #[error("decoding the freshly coded clip failed: {0}")]
    Verify(#[from] signrt::codec::CodecError),
    #[error("the clip has {0} frames; at most {max} are supported", max = signrt::clip::MAX_CLIP_FRAMES)]
    TooLong(usize),
}

pub fn compress_clip(
    skeleton: &Skeleton,
    source: &SourceClip,
    options: &CompressOptions,
) -> Result<Compressed, CompressError> {
    let frames = source.frame_count();
    if frames > signrt::clip::MAX_CLIP_FRAMES as usize {
        return Err(CompressError::TooLong(frames));
    }
    let world = source_world(skeleton, source);
    let budget = match options.reduction {
        Reduction::ErrorBounded => options.tolerance_m * options.quantization_share,
        Reduction::Weight { .. } => options.tolerance_m,
    };
    let q = quantize(skeleton, source, &world, budget);
    let kept = match options.reduction {
        Reduction::ErrorBounded => error_bounded(skeleton, &world, &q.local, options.tolerance_m),
        Reduction::Weight { drop } => weight_drop(&source.rotation_dofs, drop),
    };
    let clip = QuantizedClip {
        frame_time: source.frame_time as f32,
        kept,
        rotations: q.rotations,
        translations: q.translations,
    };
    let bytes = encode_clip(&clip);
    let decoded = decode_clip(&bytes, skeleton)?;
    let errors = clip_errors(skeleton, &world, frames, |f, out: &mut [Transform]| {
        decoded.sample_frame(f as f32, out)
    });
    Ok(Compressed {
        bytes,
        kept_frames: decoded.key_frames().len(),
        errors,
    })
}
