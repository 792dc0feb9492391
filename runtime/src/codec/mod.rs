//! Quantisation and entropy coding of clip tracks.
//!
//! A clip stream is one range-coded bit stream (see [`binary`]). What it holds, in order:
//! 1. frame count − 1 and the frame time in microseconds (unsigned integers);
//! 2. the kept-frame mask: one bit per inner frame (first and last are always kept);
//! 3. per joint, the kind of its rotation track and of its translation track
//!    (0 = rest pose, 1 = constant, 2 = animated);
//! 4. per non-rest track: its quantisation step exponent, and for animated tracks the order of the
//!    time predictor (0: none, 1: previous key, 2: linear extrapolation);
//! 5. the values, track by track, component by component: a constant's integer triple, or each
//!    kept key's prediction residual;
//! 6. the face tracks: their count (0 for most clips, one bit), then per track its channel
//!    ([`crate::face`] order, ascending, as the gap from the previous one), whether it is animated,
//!    its step exponent, its predictor order, and its values as above with one component.
//!
//! Rotations are stored as the rotation vector (log map) of `rest⁻¹ · q`, quantised per component
//! with the track's step: accurate at any angle (no w = 0 trouble), and smooth along time so that
//! prediction leaves small residuals. Translations are stored as the offset from the rest
//! translation. A track's step is `2^(−exponent/4)` radians or metres. Face weights (0 neutral …
//! 1 the full shape) are stored as they are, with a step of `2^(−exponent/4)` in weight units, and
//! interpolated linearly between keys.

pub mod binary;
#[cfg(feature = "write")]
mod encode;

#[cfg(feature = "write")]
pub use encode::{
    encode_clip, quantize_face, quantize_rotation, quantize_translation, FaceTrack, QuantTrack,
    QuantizedClip,
};

use glam::{Quat, Vec3};

use crate::clip::{Clip, MAX_CLIP_FRAMES};
use crate::face::FACE_CHANNELS;
use crate::skeleton::Skeleton;
use binary::{code_int, code_uint, Bit, BitIo, Decoder, IntContext, UintContext};

/// Largest step exponent: 2^(−128/4) = 2^−32, far below f32 resolution of any value we store.
pub const MAX_STEP_EXPONENT: u8 = 128;
/// Largest magnitude of a quantised value, chosen so that a second-order prediction residual
/// (at most 4 × MAX_QUANT) stays inside the integer coder's range of 2^30.
pub const MAX_QUANT: i32 = 1 << 26;
/// The most bytes of key data (kept-frame list, animated rotations and translations, face weights)
/// a clip stream may decode into per byte of stream: a stream of `n` bytes never makes the decoder
/// allocate more than `MAX_DECODE_EXPANSION · n + DECODE_SLACK_BYTES`, however its counts read.
/// Real clips stay well below it (the default dictionary's worst is 40.2, 糖尿病: three parts with
/// the face tracks animated, key by key, through all of them, where they hold still; 15.5
/// for the 581-entry dictionary, when the bound was 64), see
/// `real_clips_stay_within_the_decode_bound`; a stream claiming more is refused as corrupt before
/// anything is allocated, and the archive writer, which decodes every clip, refuses to write one.
pub const MAX_DECODE_EXPANSION: usize = 96;
/// What a clip's decoding may allocate whatever its length: the per-joint base pose (at most
/// [`crate::MAX_JOINTS`] transforms), the kept-frame list of up to [`MAX_CLIP_FRAMES`] frames,
/// the decoder's copy of the stream and the track lists.
pub const DECODE_SLACK_BYTES: usize = 16 * 1024;

/// The step of a track with this exponent.
#[inline]
pub fn step(exponent: u8) -> f64 {
    (2.0f64).powf(-(exponent as f64) / 4.0)
}

/// Shortest-arc rotation vector (axis × angle) of a unit quaternion, in f64 for the encoder's
/// precision; atan2 keeps small angles exact where acos would lose half the digits.
pub fn log_map(q: [f64; 4]) -> [f64; 3] {
    let [mut w, mut x, mut y, mut z] = q;
    if w < 0.0 {
        (w, x, y, z) = (-w, -x, -y, -z);
    }
    let s = (x * x + y * y + z * z).sqrt();
    if s < 1e-300 {
        return [0.0; 3];
    }
    let angle = 2.0 * s.atan2(w);
    let k = angle / s;
    [x * k, y * k, z * k]
}

/// Unit quaternion of a rotation vector.
#[inline]
pub fn exp_map(v: Vec3) -> Quat {
    let angle = v.length();
    let half = 0.5 * angle;
    // sin(h)/angle by series near zero: the plain division loses precision there.
    let k = if angle < 1e-4 {
        0.5 - angle * angle / 48.0
    } else {
        half.sin() / angle
    };
    Quat::from_xyzw(v.x * k, v.y * k, v.z * k, half.cos())
}

/// Track kinds as coded in the stream.
const REST: u32 = 0;
const CONSTANT: u32 = 1;
const ANIMATED: u32 = 2;

/// The contexts of one clip stream, reset at the start of every clip.
#[derive(Default)]
struct Contexts {
    header: UintContext,
    keep: [Bit; 2],
    kind: [UintContext; 2],
    step: [UintContext; 2],
    order: UintContext,
    constant: [IntContext; 2],
    first: [IntContext; 2],
    residual: [[IntContext; 3]; 2],
    face: FaceContexts,
}

/// The contexts of a clip's face tracks (stream element 7 on, FORMAT.md §6.4).
#[derive(Default)]
struct FaceContexts {
    count: UintContext,
    channel: UintContext,
    animated: Bit,
    step: UintContext,
    order: UintContext,
    constant: IntContext,
    first: IntContext,
    residual: IntContext,
}

#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum CodecError {
    #[error("clip stream is not whole 16-bit words")]
    OddLength,
    #[error("clip stream is corrupt: {0}")]
    Corrupt(&'static str),
}

/// Apply a decoded step to an integer triple.
fn dequantize(k: [i32; 3], step: f64) -> Vec3 {
    Vec3::new(
        (k[0] as f64 * step) as f32,
        (k[1] as f64 * step) as f32,
        (k[2] as f64 * step) as f32,
    )
}

/// The rotation a quantised triple stands for, given the joint's rest rotation. Shared by the
/// decoder and the packer's error estimates, so both see exactly the same values.
pub fn dequantize_rotation(rest: Quat, k: [i32; 3], step: f64) -> Quat {
    (rest * exp_map(dequantize(k, step))).normalize()
}

pub fn dequantize_translation(rest: Vec3, k: [i32; 3], step: f64) -> Vec3 {
    rest + dequantize(k, step)
}

/// Predicts a key's value from the two before it.
#[inline]
fn predict(order: u32, prev1: i64, prev2: i64, index: usize) -> i64 {
    match (order, index) {
        (_, 0) | (0, _) => 0,
        (1, _) | (_, 1) => prev1,
        _ => 2 * prev1 - prev2,
    }
}

/// Decodes one clip stream on `skeleton`.
/// The stream header (§6.4 fields 1–2): frame count and frame time in microseconds, range-checked.
fn read_header(io: &mut Decoder, cx: &mut Contexts) -> Result<(u32, u32), CodecError> {
    let frame_count = code_uint(io, &mut cx.header, 0).saturating_add(1);
    if frame_count > MAX_CLIP_FRAMES {
        return Err(CodecError::Corrupt("frame count out of range"));
    }
    let frame_time_us = code_uint(io, &mut cx.header, 0);
    if frame_time_us == 0 || frame_time_us > 1_000_000 {
        return Err(CodecError::Corrupt("frame time out of range"));
    }
    Ok((frame_count, frame_time_us))
}

/// The frame time (seconds) coded in a clip stream's header, without decoding the rest.
pub fn peek_frame_time(bytes: &[u8]) -> Result<f32, CodecError> {
    let mut io = Decoder::new(bytes).ok_or(CodecError::OddLength)?;
    let (_, frame_time_us) = read_header(&mut io, &mut Contexts::default())?;
    Ok(frame_time_us as f32 * 1e-6)
}

pub fn decode_clip(bytes: &[u8], skeleton: &Skeleton) -> Result<Clip, CodecError> {
    let mut io = Decoder::new(bytes).ok_or(CodecError::OddLength)?;
    let mut cx = Contexts::default();
    let (frame_count, frame_time_us) = read_header(&mut io, &mut cx)?;
    // The kept-frame list is at most MAX_CLIP_FRAMES × 2 bytes, inside DECODE_SLACK_BYTES.
    let mut keys = Vec::with_capacity(frame_count as usize);
    keys.push(0u16);
    let mut kept = true;
    for f in 1..frame_count {
        kept = f == frame_count - 1 || io.bit(&mut cx.keep[kept as usize], false);
        if kept {
            keys.push(f as u16);
        }
    }
    let n = skeleton.len();
    let mut kinds = [[REST; 2]; crate::MAX_JOINTS];
    for kind in kinds.iter_mut().take(n) {
        for (c, k) in kind.iter_mut().enumerate() {
            *k = code_uint(&mut io, &mut cx.kind[c], 0);
            if *k > ANIMATED {
                return Err(CodecError::Corrupt("track kind out of range"));
            }
        }
    }
    let mut steps = [[0f64; 2]; crate::MAX_JOINTS];
    let mut orders = [[0u32; 2]; crate::MAX_JOINTS];
    for j in 0..n {
        for c in 0..2 {
            if kinds[j][c] == REST {
                continue;
            }
            let e = code_uint(&mut io, &mut cx.step[c], 0);
            if e > MAX_STEP_EXPONENT as u32 {
                return Err(CodecError::Corrupt("step out of range"));
            }
            steps[j][c] = step(e as u8);
            if kinds[j][c] == ANIMATED {
                orders[j][c] = code_uint(&mut io, &mut cx.order, 0);
                if orders[j][c] > 2 {
                    return Err(CodecError::Corrupt("predictor order out of range"));
                }
            }
        }
    }

    let mut base = skeleton.rest().to_vec();
    let animated = |c: usize| (0..n).filter(move |&j| kinds[j][c] == ANIMATED);
    let rot_joints: Vec<u8> = animated(0).map(|j| j as u8).collect();
    let trans_joints: Vec<u8> = animated(1).map(|j| j as u8).collect();
    let nk = keys.len();
    // Key data against the budget, leaving room for what every clip allocates: the stream's
    // copy (1 × its length) and up to 12 KiB of kept-frame list, base pose and track lists.
    let budget =
        (MAX_DECODE_EXPANSION - 1).saturating_mul(bytes.len()) + DECODE_SLACK_BYTES - 12 * 1024;
    // Per key: its frame, two residual buffers of three i32, the animated rotations and
    // translations, and per animated face track two f32 (decoded, then transposed).
    let key_bytes = |face_tracks: usize| {
        nk * (2 + 24 + 16 * rot_joints.len() + 12 * trans_joints.len() + 8 * face_tracks)
    };
    if key_bytes(0) > budget {
        return Err(CodecError::Corrupt(
            "clip claims more key data than its stream can hold",
        ));
    }
    let mut rot = vec![Quat::IDENTITY; nk * rot_joints.len()];
    let mut trans = vec![Vec3::ZERO; nk * trans_joints.len()];
    let mut values = vec![[0i32; 3]; nk];
    let (mut ri, mut ti) = (0, 0);
    for j in 0..n {
        let rest = skeleton.rest()[j];
        for c in 0..2 {
            match kinds[j][c] {
                REST => {}
                CONSTANT => {
                    let mut k = [0i32; 3];
                    for v in k.iter_mut() {
                        *v = code_int(&mut io, &mut cx.constant[c], 0, 0);
                        check_range(*v)?;
                    }
                    if c == 0 {
                        base[j].rotation = dequantize_rotation(rest.rotation, k, steps[j][c]);
                    } else {
                        base[j].translation =
                            dequantize_translation(rest.translation, k, steps[j][c]);
                    }
                }
                _ => {
                    decode_track(&mut io, &mut cx, c, orders[j][c], &mut values)?;
                    for (key, k) in values.iter().enumerate() {
                        if c == 0 {
                            rot[key * rot_joints.len() + ri] =
                                dequantize_rotation(rest.rotation, *k, steps[j][c]);
                        } else {
                            trans[key * trans_joints.len() + ti] =
                                dequantize_translation(rest.translation, *k, steps[j][c]);
                        }
                    }
                    if c == 0 {
                        ri += 1;
                    } else {
                        ti += 1;
                    }
                }
            }
        }
    }
    let face = decode_face(&mut io, &mut cx.face, nk, |tracks| {
        key_bytes(tracks) <= budget
    })?;
    if io.failed() {
        return Err(CodecError::Corrupt("range coder out of sync"));
    }
    Ok(Clip {
        frame_time: frame_time_us as f32 * 1e-6,
        frame_count,
        keys,
        base,
        rot_joints,
        rot,
        trans_joints,
        trans,
        face_constant: face.constant,
        face_channels: face.channels,
        face: face.values,
    })
}

/// A clip's decoded face tracks.
struct DecodedFace {
    constant: Vec<(u8, f32)>,
    channels: Vec<u8>,
    /// Key-major, as [`Clip`] holds them.
    values: Vec<f32>,
}

/// Stream elements 7–8: the face tracks, for a clip of `keys` kept keys; `fits(n)` says whether
/// `n` animated face tracks stay within the clip's decode budget.
fn decode_face(
    io: &mut impl BitIo,
    cx: &mut FaceContexts,
    keys: usize,
    fits: impl Fn(usize) -> bool,
) -> Result<DecodedFace, CodecError> {
    let count = code_uint(io, &mut cx.count, 0) as usize;
    if count > FACE_CHANNELS {
        return Err(CodecError::Corrupt("more face tracks than face channels"));
    }
    // Each animated track holds `keys` weights twice while it is transposed: checked against the
    // budget before any is allocated (constant tracks cost 8 bytes each).
    if !fits(count) {
        return Err(CodecError::Corrupt(
            "clip claims more key data than its stream can hold",
        ));
    }
    let mut out = DecodedFace {
        constant: Vec::new(),
        channels: Vec::new(),
        values: Vec::new(),
    };
    // Track-major while decoding; transposed to key-major at the end.
    let mut animated: Vec<f32> = Vec::new();
    let mut values = vec![[0i32; 3]; keys];
    let mut next_channel = 0u32;
    for _ in 0..count {
        let channel = next_channel.saturating_add(code_uint(io, &mut cx.channel, 0));
        if channel >= FACE_CHANNELS as u32 {
            return Err(CodecError::Corrupt("face channel out of range"));
        }
        next_channel = channel + 1;
        let is_animated = io.bit(&mut cx.animated, false);
        let e = code_uint(io, &mut cx.step, 0);
        if e > MAX_STEP_EXPONENT as u32 {
            return Err(CodecError::Corrupt("step out of range"));
        }
        let st = step(e as u8);
        if is_animated {
            let order = code_uint(io, &mut cx.order, 0);
            if order > 2 {
                return Err(CodecError::Corrupt("predictor order out of range"));
            }
            decode_axis(io, &mut cx.first, &mut cx.residual, order, 0, &mut values)?;
            out.channels.push(channel as u8);
            animated.extend(values.iter().map(|v| dequantize_face(v[0], st)));
        } else {
            let k = code_int(io, &mut cx.constant, 0, 0);
            check_range(k)?;
            out.constant.push((channel as u8, dequantize_face(k, st)));
        }
    }
    let nf = out.channels.len();
    out.values = vec![0.0; keys * nf];
    for (track, column) in animated.chunks_exact(keys.max(1)).enumerate() {
        for (key, &w) in column.iter().enumerate() {
            out.values[key * nf + track] = w;
        }
    }
    Ok(out)
}

/// The face weight a quantised value stands for. Shared by the decoder and the packer's error
/// estimates.
pub fn dequantize_face(k: i32, step: f64) -> f32 {
    (k as f64 * step) as f32
}

fn check_range(v: i32) -> Result<(), CodecError> {
    if v.unsigned_abs() > MAX_QUANT as u32 {
        Err(CodecError::Corrupt("quantised value out of range"))
    } else {
        Ok(())
    }
}

fn decode_track(
    io: &mut impl BitIo,
    cx: &mut Contexts,
    c: usize,
    order: u32,
    values: &mut [[i32; 3]],
) -> Result<(), CodecError> {
    for axis in 0..3 {
        decode_axis(
            io,
            &mut cx.first[c],
            &mut cx.residual[c][axis],
            order,
            axis,
            values,
        )?;
    }
    Ok(())
}

/// One component of an animated track: the first key's value with `first`, then each later
/// key's prediction residual with `residual` (the previous residual choosing its bucket).
fn decode_axis(
    io: &mut impl BitIo,
    first: &mut IntContext,
    residual: &mut IntContext,
    order: u32,
    axis: usize,
    values: &mut [[i32; 3]],
) -> Result<(), CodecError> {
    let (mut p1, mut p2, mut prev_r) = (0i64, 0i64, 0i32);
    for (i, value) in values.iter_mut().enumerate() {
        let ctx = if i == 0 { &mut *first } else { &mut *residual };
        let r = code_int(io, ctx, 0, prev_r);
        let v = predict(order, p1, p2, i) + r as i64;
        if v.unsigned_abs() > MAX_QUANT as u64 {
            return Err(CodecError::Corrupt("quantised value out of range"));
        }
        value[axis] = v as i32;
        if i > 0 {
            prev_r = r;
        }
        p2 = p1;
        p1 = v;
    }
    Ok(())
}

#[cfg(all(test, feature = "write"))]
mod tests {
    use super::*;
    use crate::skeleton::Transform;

    fn skeleton(n: usize) -> Skeleton {
        let names = (0..n).map(|i| format!("j{i}")).collect();
        let parents = (0..n).map(|i| i.checked_sub(1)).collect();
        let rest = (0..n)
            .map(|i| Transform {
                rotation: Quat::from_rotation_z(0.1 * i as f32),
                translation: Vec3::new(0.1, 0.02 * i as f32, 0.0),
            })
            .collect();
        Skeleton::new(names, parents, rest).unwrap()
    }

    /// A smooth synthetic motion: every joint swings, the root also moves.
    fn quantized(frames: usize, n: usize, drop_every: usize) -> QuantizedClip {
        let rot_e = 40u8; // 2^-10 rad
        let tr_e = 52u8; // 2^-13 m
        let rotations = (0..n)
            .map(|j| QuantTrack {
                step_exponent: rot_e,
                values: if j == 2 {
                    Vec::new()
                } else if j == 3 {
                    vec![[5, -3, 1]; frames]
                } else {
                    (0..frames)
                        .map(|f| {
                            let t = f as f64 * 0.05 + j as f64;
                            let v = [t.sin() * 0.8, (1.3 * t).cos() * 0.5, 0.2 * t.sin()];
                            v.map(|x| (x / step(rot_e)).round() as i32)
                        })
                        .collect()
                },
            })
            .collect();
        let translations = (0..n)
            .map(|j| QuantTrack {
                step_exponent: tr_e,
                values: if j == 0 {
                    (0..frames)
                        .map(|f| [f as i32 * 3, (f as i32 % 7) - 3, 100])
                        .collect()
                } else {
                    Vec::new()
                },
            })
            .collect();
        QuantizedClip {
            frame_time: 1.0 / 30.0,
            kept: (0..frames)
                .map(|f| drop_every == 0 || f % drop_every != 1)
                .collect(),
            rotations,
            translations,
            face: Vec::new(),
        }
    }

    #[test]
    fn clip_round_trips_exactly_at_kept_frames() {
        let n = 6;
        let s = skeleton(n);
        for drop_every in [0, 3] {
            let q = quantized(90, n, drop_every);
            let bytes = encode_clip(&q);
            let clip = decode_clip(&bytes, &s).unwrap();
            assert_eq!(clip.frame_count(), 90);
            assert!((clip.frame_time() - 1.0 / 30.0).abs() < 1e-6);
            let keys: Vec<u16> = (0..90u16)
                .filter(|&f| f == 0 || f == 89 || q.kept[f as usize])
                .collect();
            assert_eq!(clip.key_frames(), &keys[..]);
            let mut pose = vec![Transform::IDENTITY; n];
            for &f in &keys {
                clip.sample_frame(f as f32, &mut pose);
                for (j, got) in pose.iter().enumerate() {
                    let rest = s.rest()[j];
                    let tr = &q.rotations[j];
                    let want = if tr.values.is_empty() {
                        rest.rotation
                    } else {
                        dequantize_rotation(
                            rest.rotation,
                            tr.values[f as usize],
                            step(tr.step_exponent),
                        )
                    };
                    assert!(
                        crate::clip::rotation_angle(got.rotation, want) < 1e-5,
                        "joint {j} frame {f}"
                    );
                    let tt = &q.translations[j];
                    let want_t = if tt.values.is_empty() {
                        rest.translation
                    } else {
                        dequantize_translation(
                            rest.translation,
                            tt.values[f as usize],
                            step(tt.step_exponent),
                        )
                    };
                    assert!((got.translation - want_t).length() < 1e-6);
                }
            }
        }
    }

    /// Face tracks of `frames` frames: a constant channel, two animated ones (one a ramp, one a
    /// blink-like bump), and an all-zero one that the encoder leaves out.
    fn face_tracks(frames: usize) -> Vec<FaceTrack> {
        let e = 32u8; // 2^-8 of weight
        let q = |w: f64| quantize_face(w, step(e)).unwrap();
        vec![
            FaceTrack {
                channel: 2,
                step_exponent: e,
                values: vec![q(0.7); frames],
            },
            FaceTrack {
                channel: 8,
                step_exponent: e,
                values: (0..frames)
                    .map(|f| q((-(f as f64 - 20.0).powi(2) / 8.0).exp()))
                    .collect(),
            },
            FaceTrack {
                channel: 24,
                step_exponent: e + 4,
                values: (0..frames).map(|f| q(f as f64 / frames as f64)).collect(),
            },
            FaceTrack {
                channel: 51,
                step_exponent: e,
                values: vec![0; frames],
            },
        ]
    }

    #[test]
    fn face_tracks_round_trip_exactly_at_kept_frames() {
        let n = 6;
        let s = skeleton(n);
        for drop_every in [0, 3] {
            let mut q = quantized(60, n, drop_every);
            q.face = face_tracks(60);
            let clip = decode_clip(&encode_clip(&q), &s).unwrap();
            assert!(clip.has_face());
            assert_eq!(
                clip.face_constant,
                vec![(2, dequantize_face(q.face[0].values[0], step(32)))]
            );
            assert_eq!(
                clip.face_channels,
                vec![8, 24],
                "the all-zero channel is left out"
            );
            let mut face = crate::face::NEUTRAL_FACE;
            for &f in clip.key_frames() {
                clip.sample_face_frame(f as f32, &mut face);
                for t in &q.face {
                    let want = dequantize_face(t.values[f as usize], step(t.step_exponent));
                    assert_eq!(
                        face[t.channel as usize], want,
                        "channel {} frame {f}",
                        t.channel
                    );
                }
                for (c, w) in face.iter().enumerate() {
                    assert!(
                        [2, 8, 24].contains(&c) || *w == 0.0,
                        "channel {c} frame {f}"
                    );
                }
            }
            // The joints decode as without a face.
            let mut plain = q.clone();
            plain.face.clear();
            let without = decode_clip(&encode_clip(&plain), &s).unwrap();
            assert!(!without.has_face());
            assert_eq!(without.rot, clip.rot);
            assert_eq!(without.trans, clip.trans);
            assert_eq!(without.base, clip.base);
        }
    }

    #[test]
    fn quantisation_error_is_bounded_by_the_step() {
        let rest = Quat::from_rotation_y(0.7);
        let mut s = 1u64;
        for _ in 0..2000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let a = (s >> 11) as f64 / (1u64 << 53) as f64;
            let axis = glam::DVec3::new(a - 0.5, (a * 7.0).fract() - 0.5, (a * 13.0).fract() - 0.5)
                .normalize();
            let angle = a * 6.2; // up to nearly a full turn, through w = 0
            let q = glam::DQuat::from_axis_angle(axis, angle);
            let st = step(36);
            let k = quantize_rotation(rest, [q.w, q.x, q.y, q.z], st).unwrap();
            let back = dequantize_rotation(rest, k, st);
            let want = Quat::from_xyzw(q.x as f32, q.y as f32, q.z as f32, q.w as f32);
            // Half a step per component: at most √3/2 steps of angle, plus f32 rounding.
            let err = crate::clip::rotation_angle(back, want) as f64;
            assert!(err <= st * 0.87 + 2e-6, "angle {angle}: error {err}");
        }
    }

    /// A clip stream has no checksum of its own (the archive's CRC-32 covers it: see
    /// `format::tests::every_flip_in_an_entry_is_caught`), so a flipped bit may decode. What the
    /// stream itself can tell is checked exactly: an odd length is `OddLength`, a stream cut to
    /// nothing is corrupt, and whatever does decode is a clip the player can use (keys in order,
    /// first and last frame kept, unit rotations, finite values), never garbage.
    #[test]
    fn corrupt_streams_are_errors_or_valid_clips() {
        let n = 6;
        let s = skeleton(n);
        let mut q = quantized(60, n, 3);
        q.face = face_tracks(60);
        let bytes = encode_clip(&q);
        let mut seed = 99u64;
        let (mut errors, mut decoded) = (0, 0);
        let mut pose = vec![Transform::IDENTITY; n];
        let mut face = crate::face::NEUTRAL_FACE;
        for i in 0..3000 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let mut b = bytes.clone();
            if i % 3 == 0 {
                b.truncate((seed as usize % bytes.len()) & !1);
            } else {
                let k = seed as usize % b.len();
                b[k] ^= 1 << ((seed >> 40) % 8);
            }
            match decode_clip(&b, &s) {
                Err(_) => errors += 1,
                Ok(clip) => {
                    decoded += 1;
                    let keys = clip.key_frames();
                    assert_eq!(keys[0], 0, "round {i}");
                    assert_eq!(*keys.last().unwrap() as u32, clip.frame_count() - 1);
                    assert!(keys.windows(2).all(|w| w[0] < w[1]), "round {i}");
                    assert!(clip.frame_count() <= MAX_CLIP_FRAMES);
                    assert!(clip.frame_time() > 0.0 && clip.frame_time() <= 1.0);
                    for &f in keys {
                        clip.sample_frame(f as f32, &mut pose);
                        for t in &pose {
                            assert!(t.rotation.is_normalized(), "round {i}: {t:?}");
                            assert!(t.translation.is_finite(), "round {i}: {t:?}");
                        }
                        clip.sample_face_frame(f as f32, &mut face);
                        assert!(face.iter().all(|w| w.is_finite()), "round {i}");
                    }
                }
            }
        }
        assert!(
            errors > 0 && decoded > 0,
            "{errors} errors, {decoded} decoded"
        );
        assert_eq!(decode_clip(&bytes[..3], &s), Err(CodecError::OddLength));
        for odd in (1..bytes.len()).step_by(2) {
            assert_eq!(decode_clip(&bytes[..odd], &s), Err(CodecError::OddLength));
        }
        // An empty stream reads as all zeros: one frame of frame time 0, refused.
        assert!(matches!(decode_clip(&[], &s), Err(CodecError::Corrupt(_))));
    }

    /// The default dictionary's clips decode into far less key data per stream byte than the
    /// reader's bound allows (at least half of it to spare), so the bound refuses no real clip.
    #[test]
    fn real_clips_stay_within_the_decode_bound() {
        let bytes = include_bytes!("../../../assets/default.sign");
        let a = crate::format::Archive::open(bytes).unwrap();
        let (mut worst, mut at) = (0.0f64, 0);
        for i in 0..a.clips().len() {
            let c = a.decode_clip(i).unwrap();
            let key_data =
                c.keys.len() * 2 + c.rot.len() * 16 + c.trans.len() * 12 + c.face.len() * 4;
            let ratio = key_data as f64 / a.clip_bytes(i).len() as f64;
            if ratio > worst {
                (worst, at) = (ratio, i);
            }
        }
        println!(
            "worst clip {:?}: {worst:.1} bytes of key data per stream byte (bound {MAX_DECODE_EXPANSION})",
            a.clips()[at].gloss
        );
        assert!(worst <= MAX_DECODE_EXPANSION as f64 / 2.0, "{worst}");
    }

    /// A stream cannot make the decoder allocate more than its bound: a valid stream of a clip
    /// of 4096 frames whose 64 joints all turn and move at a constant rate (every prediction
    /// residual 0) codes in a few kilobytes, and is refused before its keys are allocated.
    #[test]
    fn streams_claiming_more_than_their_bound_are_refused() {
        let n = crate::MAX_JOINTS;
        let s = skeleton(n);
        let frames = MAX_CLIP_FRAMES as usize;
        let ramp = QuantTrack {
            step_exponent: 40,
            values: (0..frames as i32).map(|f| [f, 0, 0]).collect(),
        };
        let q = QuantizedClip {
            frame_time: 1.0 / 30.0,
            kept: vec![true; frames],
            rotations: vec![ramp.clone(); n],
            translations: vec![ramp; n],
            face: Vec::new(),
        };
        let bytes = encode_clip(&q);
        let claimed = frames * (16 + 12) * n;
        assert!(
            claimed > MAX_DECODE_EXPANSION * bytes.len() + DECODE_SLACK_BYTES,
            "{} bytes claim {claimed}",
            bytes.len()
        );
        assert_eq!(
            decode_clip(&bytes, &s),
            Err(CodecError::Corrupt(
                "clip claims more key data than its stream can hold"
            ))
        );
    }
}
