//! The clip stream encoder (feature `write`): the mirror image of [`super::decode_clip`].

use super::binary::{code_int, code_uint, BitIo, Encoder, IntContext};
use super::{
    predict, Contexts, FaceContexts, ANIMATED, CONSTANT, MAX_QUANT, MAX_STEP_EXPONENT, REST,
};
use crate::clip::MAX_CLIP_FRAMES;
use crate::face::FACE_CHANNELS;

/// One quantised track: an integer triple per source frame in units of `2^(−step_exponent/4)`.
/// An empty `values` means the track stays at the rest pose.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct QuantTrack {
    pub step_exponent: u8,
    pub values: Vec<[i32; 3]>,
}

/// One quantised face channel: an integer per source frame in units of `2^(−step_exponent/4)`
/// of weight. A track whose kept values are all 0 is not written (the channel stays neutral).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaceTrack {
    /// The channel, in [`crate::face`] order.
    pub channel: u8,
    pub step_exponent: u8,
    pub values: Vec<i32>,
}

/// Everything the encoder needs: which frames are kept and every track quantised.
#[derive(Clone, Debug, PartialEq)]
pub struct QuantizedClip {
    pub frame_time: f32,
    /// One flag per source frame; the first and last are kept whatever they say.
    pub kept: Vec<bool>,
    /// One per joint.
    pub rotations: Vec<QuantTrack>,
    pub translations: Vec<QuantTrack>,
    /// Face channels that move, in ascending channel order; empty for most clips.
    pub face: Vec<FaceTrack>,
}

impl QuantizedClip {
    pub fn frame_count(&self) -> usize {
        self.kept.len()
    }

    fn is_kept(&self, f: usize) -> bool {
        f == 0 || f + 1 == self.kept.len() || self.kept[f]
    }

    fn kept_values<'a>(&'a self, track: &'a QuantTrack) -> impl Iterator<Item = [i32; 3]> + 'a {
        (0..self.frame_count())
            .filter(|&f| self.is_kept(f))
            .map(|f| track.values[f])
    }

    fn kind(&self, track: &QuantTrack) -> u32 {
        if track.values.is_empty() {
            return REST;
        }
        let mut it = self.kept_values(track);
        let first = it.next().unwrap_or([0; 3]);
        if it.all(|v| v == first) {
            if first == [0; 3] {
                REST
            } else {
                CONSTANT
            }
        } else {
            ANIMATED
        }
    }
}

/// Rough coded size of a residual, for choosing the predictor.
fn cost(r: i64) -> u32 {
    if r == 0 {
        1
    } else {
        2 * (64 - r.unsigned_abs().leading_zeros()) + 1
    }
}

fn best_order(values: &[[i32; 3]]) -> u32 {
    best_order_of(values, 3)
}

/// The predictor order of 0, 1, 2 that codes the first `axes` components of `values` in the
/// fewest estimated bits (ties to the lowest).
fn best_order_of(values: &[[i32; 3]], axes: usize) -> u32 {
    (0..=2u32)
        .min_by_key(|&order| {
            let mut total = 0u32;
            for axis in 0..axes {
                let (mut p1, mut p2) = (0i64, 0i64);
                for (i, v) in values.iter().enumerate() {
                    let v = v[axis] as i64;
                    total += cost(v - predict(order, p1, p2, i));
                    p2 = p1;
                    p1 = v;
                }
            }
            total
        })
        .unwrap_or(1)
}

/// Encodes a quantised clip. Panics only on a caller bug: track counts that differ, a track whose
/// length is not the frame count, values beyond ±[`MAX_QUANT`], or face channels out of range or
/// not strictly ascending.
pub fn encode_clip(clip: &QuantizedClip) -> Vec<u8> {
    let n = clip.rotations.len();
    assert_eq!(
        n,
        clip.translations.len(),
        "one rotation and translation track per joint"
    );
    // The decoder's limits: a stream it would refuse is never written.
    assert!(
        (1..=MAX_CLIP_FRAMES as usize).contains(&clip.frame_count()),
        "1 to {MAX_CLIP_FRAMES} frames"
    );
    assert!(
        clip.frame_time > 0.0 && clip.frame_time <= 1.0,
        "frame time in (0, 1] s"
    );
    for t in clip.rotations.iter().chain(&clip.translations) {
        assert!(t.values.is_empty() || t.values.len() == clip.frame_count());
        assert!(t.step_exponent <= MAX_STEP_EXPONENT);
        assert!(t
            .values
            .iter()
            .flatten()
            .all(|v| v.unsigned_abs() <= MAX_QUANT as u32));
    }
    for (i, t) in clip.face.iter().enumerate() {
        assert!(
            (t.channel as usize) < FACE_CHANNELS,
            "face channel in range"
        );
        assert!(
            i == 0 || clip.face[i - 1].channel < t.channel,
            "face channels ascending"
        );
        assert_eq!(
            t.values.len(),
            clip.frame_count(),
            "one face value per frame"
        );
        assert!(t.step_exponent <= MAX_STEP_EXPONENT);
        assert!(t
            .values
            .iter()
            .all(|v| v.unsigned_abs() <= MAX_QUANT as u32));
    }
    let mut io = Encoder::new();
    let mut cx = Contexts::default();
    let frames = clip.frame_count() as u32;
    code_uint(&mut io, &mut cx.header, frames - 1);
    let frame_time_us = (clip.frame_time as f64 * 1e6).round().max(1.0) as u32;
    code_uint(&mut io, &mut cx.header, frame_time_us);
    let mut kept = true;
    for f in 1..clip.frame_count() {
        if f + 1 < clip.frame_count() {
            kept = io.bit(&mut cx.keep[kept as usize], clip.is_kept(f));
        } else {
            kept = true;
        }
    }

    let tracks = |j: usize| [&clip.rotations[j], &clip.translations[j]];
    let kinds: Vec<[u32; 2]> = (0..n).map(|j| tracks(j).map(|t| clip.kind(t))).collect();
    for kind in &kinds {
        for (c, &k) in kind.iter().enumerate() {
            code_uint(&mut io, &mut cx.kind[c], k);
        }
    }
    let kept_values: Vec<[Vec<[i32; 3]>; 2]> = (0..n)
        .map(|j| {
            tracks(j).map(|t| {
                if t.values.is_empty() {
                    Vec::new()
                } else {
                    clip.kept_values(t).collect()
                }
            })
        })
        .collect();
    let mut orders = vec![[0u32; 2]; n];
    for j in 0..n {
        for c in 0..2 {
            if kinds[j][c] == REST {
                continue;
            }
            code_uint(&mut io, &mut cx.step[c], tracks(j)[c].step_exponent as u32);
            if kinds[j][c] == ANIMATED {
                orders[j][c] = best_order(&kept_values[j][c]);
                code_uint(&mut io, &mut cx.order, orders[j][c]);
            }
        }
    }
    for j in 0..n {
        for c in 0..2 {
            let values = &kept_values[j][c];
            match kinds[j][c] {
                REST => {}
                CONSTANT => {
                    for v in values[0] {
                        code_int(&mut io, &mut cx.constant[c], v, 0);
                    }
                }
                _ => encode_track(&mut io, &mut cx, c, orders[j][c], values),
            }
        }
    }
    encode_face(&mut io, &mut cx.face, clip);
    io.finish()
}

/// Stream elements 7–8: the face tracks whose kept values are not all 0.
fn encode_face(io: &mut impl BitIo, cx: &mut FaceContexts, clip: &QuantizedClip) {
    let kept: Vec<(u8, u8, Vec<[i32; 3]>)> = clip
        .face
        .iter()
        .map(|t| {
            let values = (0..clip.frame_count())
                .filter(|&f| clip.is_kept(f))
                .map(|f| [t.values[f], 0, 0])
                .collect::<Vec<_>>();
            (t.channel, t.step_exponent, values)
        })
        .filter(|(_, _, v)| v.iter().any(|x| x[0] != 0))
        .collect();
    code_uint(io, &mut cx.count, kept.len() as u32);
    let mut next_channel = 0u32;
    for (channel, exponent, values) in &kept {
        code_uint(io, &mut cx.channel, *channel as u32 - next_channel);
        next_channel = *channel as u32 + 1;
        let animated = values.iter().any(|v| v[0] != values[0][0]);
        io.bit(&mut cx.animated, animated);
        code_uint(io, &mut cx.step, *exponent as u32);
        if animated {
            let order = best_order_of(values, 1);
            code_uint(io, &mut cx.order, order);
            encode_axis(io, &mut cx.first, &mut cx.residual, order, 0, values);
        } else {
            code_int(io, &mut cx.constant, values[0][0], 0);
        }
    }
}

fn encode_track(io: &mut impl BitIo, cx: &mut Contexts, c: usize, order: u32, values: &[[i32; 3]]) {
    for axis in 0..3 {
        encode_axis(
            io,
            &mut cx.first[c],
            &mut cx.residual[c][axis],
            order,
            axis,
            values,
        );
    }
}

/// The mirror of `decode_axis`: one component of an animated track.
fn encode_axis(
    io: &mut impl BitIo,
    first: &mut IntContext,
    residual: &mut IntContext,
    order: u32,
    axis: usize,
    values: &[[i32; 3]],
) {
    let (mut p1, mut p2, mut prev_r) = (0i64, 0i64, 0i32);
    for (i, v) in values.iter().enumerate() {
        let v = v[axis] as i64;
        let r = (v - predict(order, p1, p2, i)) as i32;
        let ctx = if i == 0 { &mut *first } else { &mut *residual };
        code_int(io, ctx, r, prev_r);
        if i > 0 {
            prev_r = r;
        }
        p2 = p1;
        p1 = v;
    }
}

/// The integer of a face weight at `step`, or `None` when it is not finite or the step is too
/// fine for [`MAX_QUANT`].
pub fn quantize_face(weight: f64, step: f64) -> Option<i32> {
    let k = (weight / step).round();
    (k.is_finite() && k.abs() <= MAX_QUANT as f64).then_some(k as i32)
}

/// The integer triple of a local rotation `q` (f64 w, x, y, z) relative to the joint's rest
/// rotation, or `None` when the step is too fine for [`MAX_QUANT`].
pub fn quantize_rotation(rest: glam::Quat, q: [f64; 4], step: f64) -> Option<[i32; 3]> {
    let r = glam::DQuat::from_xyzw(rest.x as f64, rest.y as f64, rest.z as f64, rest.w as f64)
        .conjugate()
        * glam::DQuat::from_xyzw(q[1], q[2], q[3], q[0]);
    let v = super::log_map([r.w, r.x, r.y, r.z]);
    quantize3(v, step)
}

/// The integer triple of a local translation relative to the rest translation.
pub fn quantize_translation(rest: glam::Vec3, t: [f64; 3], step: f64) -> Option<[i32; 3]> {
    let d = [
        t[0] - rest.x as f64,
        t[1] - rest.y as f64,
        t[2] - rest.z as f64,
    ];
    quantize3(d, step)
}

fn quantize3(v: [f64; 3], step: f64) -> Option<[i32; 3]> {
    let mut out = [0i32; 3];
    for (o, x) in out.iter_mut().zip(v) {
        let k = (x / step).round();
        if !k.is_finite() || k.abs() > MAX_QUANT as f64 {
            return None;
        }
        *o = k as i32;
    }
    Some(out)
}
