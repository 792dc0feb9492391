//! Face tracks from a source clip to quantised integers: the face's side of [`crate::quantize`].
//!
//! A face weight is seen directly (no lever arm, no chain): the error of a channel is the
//! difference of its weight from the source's, in weight units (0 neutral … 1 the full shape).
//! One step per channel, the coarsest whose half stays within the budget; frame dropping then
//! uses the rest of the tolerance ([`crate::reduce::error_bounded`] with a [`FaceBound`]).

use signrt::codec::{dequantize_face, quantize_face, step, FaceTrack, MAX_STEP_EXPONENT};
use signrt::face::{FaceWeights, FACE_CHANNELS, NEUTRAL_FACE};

/// Default largest error of a face weight after quantisation and frame dropping: 1/256 of a
/// full shape, below what a blend of the avatar's face shapes shows at any screen size here.
pub const FACE_TOLERANCE: f32 = 1.0 / 256.0;

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum FaceError {
    #[error("the face track has {found} frames; the clip has {expected}")]
    Length { found: usize, expected: usize },
    #[error("face weight of channel {channel} at frame {frame} is not a number")]
    NotFinite { frame: usize, channel: usize },
}

/// The face of a clip quantised: the tracks to encode, and what they decode to frame by frame.
#[derive(Clone, Debug, PartialEq)]
pub struct QuantizedFace {
    pub tracks: Vec<FaceTrack>,
    /// `[frame]` the decoded weights (every frame kept).
    pub decoded: Vec<FaceWeights>,
    /// `[frame]` the source weights clamped to 0 … 1: what errors are measured against.
    pub reference: Vec<FaceWeights>,
}

/// Finest face step tried: 2^-26, far below any visible weight, and weights of 0 … 1 at it stay
/// within the coder's ±2^26.
const FINEST: u8 = 104;

/// The step exponent whose step is at most `2 · budget` (so rounding errs by at most `budget`).
pub fn face_step_exponent(budget: f32) -> u8 {
    let e = (-4.0 * (2.0 * budget.max(1e-9) as f64).log2()).ceil();
    e.clamp(0.0, FINEST.min(MAX_STEP_EXPONENT) as f64) as u8
}

/// Quantises `face` (one entry per source frame of a clip of `frames` frames) within `budget`.
/// Channels that stay at 0 get no track.
pub fn quantize_face_tracks(
    face: &[FaceWeights],
    frames: usize,
    budget: f32,
) -> Result<QuantizedFace, FaceError> {
    if face.len() != frames {
        return Err(FaceError::Length {
            found: face.len(),
            expected: frames,
        });
    }
    let mut reference = face.to_vec();
    for (frame, weights) in reference.iter_mut().enumerate() {
        for (channel, w) in weights.iter_mut().enumerate() {
            if !w.is_finite() {
                return Err(FaceError::NotFinite { frame, channel });
            }
            *w = w.clamp(0.0, 1.0);
        }
    }
    let e = face_step_exponent(budget);
    let st = step(e);
    let mut decoded = vec![NEUTRAL_FACE; frames];
    let mut tracks = Vec::new();
    for channel in 0..FACE_CHANNELS {
        let values: Vec<i32> = reference
            .iter()
            .map(|w| {
                quantize_face(w[channel] as f64, st)
                    .expect("weights of 0 … 1 at a step of at least 2^-26 fit the coder")
            })
            .collect();
        if values.iter().all(|&v| v == 0) {
            continue;
        }
        for (d, &v) in decoded.iter_mut().zip(&values) {
            d[channel] = dequantize_face(v, st);
        }
        tracks.push(FaceTrack {
            channel: channel as u8,
            step_exponent: e,
            values,
        });
    }
    Ok(QuantizedFace {
        tracks,
        decoded,
        reference,
    })
}

/// The face's part of the reduction bound: dropped frames are rebuilt by linear interpolation of
/// `decoded` and must stay within `tolerance` of `reference` on every channel.
#[derive(Clone, Copy, Debug)]
pub struct FaceBound<'a> {
    pub reference: &'a [FaceWeights],
    pub decoded: &'a [FaceWeights],
    pub tolerance: f32,
}

impl FaceBound<'_> {
    /// Largest channel error over the frames strictly between kept frames `a` and `b`.
    pub fn span_error(&self, a: usize, b: usize) -> f32 {
        let mut worst = 0.0f32;
        for g in a + 1..b {
            let w = (g - a) as f32 / (b - a) as f32;
            let (p, q, r) = (&self.decoded[a], &self.decoded[b], &self.reference[g]);
            for c in 0..FACE_CHANNELS {
                worst = worst.max((p[c] + (q[c] - p[c]) * w - r[c]).abs());
            }
        }
        worst
    }
}

/// Largest error of a decoded clip's face against `reference`, every frame.
pub fn face_error(reference: &[FaceWeights], decoded: impl Fn(usize, &mut FaceWeights)) -> f32 {
    let mut out = NEUTRAL_FACE;
    let mut worst = 0.0f32;
    for (f, r) in reference.iter().enumerate() {
        decoded(f, &mut out);
        for c in 0..FACE_CHANNELS {
            worst = worst.max((out[c] - r[c]).abs());
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_meet_the_budget_and_silent_channels_cost_nothing() {
        for budget in [0.5f32 / 256.0, 1.0 / 256.0, 0.01, 0.1] {
            let st = step(face_step_exponent(budget));
            assert!(st / 2.0 <= budget as f64 + 1e-12, "{budget}");
            assert!(st > budget as f64, "{budget}: not needlessly fine");
        }
        let frames = 40;
        let face: Vec<FaceWeights> = (0..frames)
            .map(|f| {
                let mut w = NEUTRAL_FACE;
                w[24] = (f as f32 / 10.0).sin().abs();
                w[2] = 1.5; // clamped to 1
                w[3] = -0.2; // clamped to 0: no track
                w
            })
            .collect();
        let q = quantize_face_tracks(&face, frames, 1.0 / 256.0).unwrap();
        assert_eq!(
            q.tracks.iter().map(|t| t.channel).collect::<Vec<_>>(),
            [2, 24]
        );
        let err = face_error(&q.reference, |f, out| *out = q.decoded[f]);
        assert!(err <= 1.0 / 256.0, "{err}");
        assert_eq!(q.reference[0][2], 1.0);
        assert!(matches!(
            quantize_face_tracks(&face[..3], frames, 0.01),
            Err(FaceError::Length { found: 3, .. })
        ));
        let mut bad = face.clone();
        bad[7][9] = f32::NAN;
        assert_eq!(
            quantize_face_tracks(&bad, frames, 0.01),
            Err(FaceError::NotFinite {
                frame: 7,
                channel: 9
            })
        );
    }
}
