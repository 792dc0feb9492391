//! One clip from source to coded stream: quantise, reduce, encode, then verify by decoding.

use signrt::codec::{decode_clip, encode_clip, QuantizedClip};
use signrt::{Skeleton, Transform};

use crate::face::{face_error, quantize_face_tracks, FaceBound, FaceError, FACE_TOLERANCE};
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
    /// Max error of a face weight (0 … 1), for clips with a face track.
    pub face_tolerance: f32,
}

impl Default for CompressOptions {
    fn default() -> Self {
        CompressOptions {
            tolerance_m: 0.001,
            reduction: Reduction::ErrorBounded,
            quantization_share: 0.9,
            face_tolerance: FACE_TOLERANCE,
        }
    }
}

pub struct Compressed {
    pub bytes: Vec<u8>,
    pub kept_frames: usize,
    /// Errors of the decoded stream against the source, every joint of every frame.
    pub errors: ErrorStats,
    /// Largest error of a decoded face weight against the source (clamped to 0 … 1), every
    /// channel of every frame; 0 for a clip without a face.
    pub face_max_error: f32,
}

#[derive(Debug, thiserror::Error)]
pub enum CompressError {
    #[error("decoding the freshly coded clip failed: {0}")]
    Verify(#[from] signrt::codec::CodecError),
    #[error("the clip has {0} frames; at most {max} are supported", max = signrt::clip::MAX_CLIP_FRAMES)]
    TooLong(usize),
    #[error("face: {0}")]
    Face(#[from] FaceError),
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
    let face_budget = match options.reduction {
        Reduction::ErrorBounded => options.face_tolerance * options.quantization_share,
        Reduction::Weight { .. } => options.face_tolerance,
    };
    let face = source
        .face
        .as_ref()
        .map(|f| quantize_face_tracks(f, frames, face_budget))
        .transpose()?;
    let kept = match options.reduction {
        Reduction::ErrorBounded => error_bounded(
            skeleton,
            &world,
            &q.local,
            options.tolerance_m,
            face.as_ref().map(|f| FaceBound {
                reference: &f.reference,
                decoded: &f.decoded,
                tolerance: options.face_tolerance,
            }),
        ),
        Reduction::Weight { drop } => weight_drop(&source.rotation_dofs, drop),
    };
    let clip = QuantizedClip {
        frame_time: source.frame_time as f32,
        kept,
        rotations: q.rotations,
        translations: q.translations,
        face: face.as_ref().map_or(Vec::new(), |f| f.tracks.clone()),
    };
    let bytes = encode_clip(&clip);
    let decoded = decode_clip(&bytes, skeleton)?;
    let errors = clip_errors(skeleton, &world, frames, |f, out: &mut [Transform]| {
        decoded.sample_frame(f as f32, out)
    });
    let face_max_error = face.as_ref().map_or(0.0, |f| {
        face_error(&f.reference, |frame, out| {
            decoded.sample_face_frame(frame as f32, out)
        })
    });
    Ok(Compressed {
        bytes,
        kept_frames: decoded.key_frames().len(),
        errors,
        face_max_error,
    })
}
