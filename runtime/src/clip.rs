//! A decoded clip and its sampling by SLERP between kept keyframes.

use glam::{Quat, Vec3};

use crate::face::{FaceWeights, NEUTRAL_FACE};
use crate::skeleton::Transform;

/// The longest clip, in source frames: a minute at 60 fps is longer than any sign.
pub const MAX_CLIP_FRAMES: u32 = 4096;

/// A decoded clip: the kept keyframes of the animated tracks, and one value per joint for
/// everything that does not move.
#[derive(Clone, Debug, PartialEq)]
pub struct Clip {
    pub(crate) frame_time: f32,
    pub(crate) frame_count: u32,
    /// Source frame index of each kept key, ascending; the first and last frame are always kept.
    pub(crate) keys: Vec<u16>,
    /// Per joint: the local transform of every channel that is not animated.
    pub(crate) base: Vec<Transform>,
    pub(crate) rot_joints: Vec<u8>,
    /// Key-major: `rot[key * rot_joints.len() + track]`.
    pub(crate) rot: Vec<Quat>,
    pub(crate) trans_joints: Vec<u8>,
    pub(crate) trans: Vec<Vec3>,
    /// Face channels ([`crate::face`] order) that hold one weight over the whole clip, and it.
    pub(crate) face_constant: Vec<(u8, f32)>,
    /// Face channels whose weight changes, ascending.
    pub(crate) face_channels: Vec<u8>,
    /// Key-major: `face[key * face_channels.len() + track]`.
    pub(crate) face: Vec<f32>,
}

impl Clip {
    /// Seconds between source frames.
    pub fn frame_time(&self) -> f32 {
        self.frame_time
    }

    pub fn frame_count(&self) -> u32 {
        self.frame_count
    }

    pub fn joint_count(&self) -> usize {
        self.base.len()
    }

    /// Source frames that were kept as keys.
    pub fn key_frames(&self) -> &[u16] {
        &self.keys
    }

    pub fn duration(&self) -> f32 {
        self.frame_count.saturating_sub(1) as f32 * self.frame_time
    }

    /// Heap bytes held, for the cache's budget.
    pub fn heap_bytes(&self) -> usize {
        self.keys.len() * 2
            + self.base.len() * core::mem::size_of::<Transform>()
            + self.rot_joints.len()
            + self.rot.len() * core::mem::size_of::<Quat>()
            + self.trans_joints.len()
            + self.trans.len() * core::mem::size_of::<Vec3>()
            + self.face_constant.len() * core::mem::size_of::<(u8, f32)>()
            + self.face_channels.len()
            + self.face.len() * 4
    }

    /// Whether any face channel leaves neutral in this clip.
    pub fn has_face(&self) -> bool {
        !self.face_constant.is_empty() || !self.face_channels.is_empty()
    }

    /// The local pose at `t` seconds (clamped to the clip) into `out` (at least
    /// `joint_count()` long). Allocates nothing.
    pub fn sample(&self, t: f32, out: &mut [Transform]) {
        let frame = if self.frame_time > 0.0 {
            t / self.frame_time
        } else {
            0.0
        };
        self.sample_frame(frame, out);
    }

    /// The local pose at a fractional source frame (clamped).
    pub fn sample_frame(&self, frame: f32, out: &mut [Transform]) {
        let n = self.base.len();
        out[..n].copy_from_slice(&self.base);
        let (k0, k1, a) = self.keys_around(frame);
        let nr = self.rot_joints.len();
        for (i, &j) in self.rot_joints.iter().enumerate() {
            let q0 = self.rot[k0 * nr + i];
            let q1 = self.rot[k1 * nr + i];
            out[j as usize].rotation = slerp_shortest(q0, q1, a);
        }
        let nt = self.trans_joints.len();
        for (i, &j) in self.trans_joints.iter().enumerate() {
            let p0 = self.trans[k0 * nt + i];
            let p1 = self.trans[k1 * nt + i];
            out[j as usize].translation = p0.lerp(p1, a);
        }
    }

    /// The face's weights at `t` seconds (clamped to the clip), interpolated linearly between
    /// keys; channels the clip does not carry are neutral (0). Allocates nothing.
    pub fn sample_face(&self, t: f32, out: &mut FaceWeights) {
        let frame = if self.frame_time > 0.0 {
            t / self.frame_time
        } else {
            0.0
        };
        self.sample_face_frame(frame, out);
    }

    /// The face's weights at a fractional source frame (clamped).
    pub fn sample_face_frame(&self, frame: f32, out: &mut FaceWeights) {
        *out = NEUTRAL_FACE;
        for &(c, w) in &self.face_constant {
            out[c as usize] = w;
        }
        if self.face_channels.is_empty() {
            return;
        }
        let (k0, k1, a) = self.keys_around(frame);
        let nf = self.face_channels.len();
        for (i, &c) in self.face_channels.iter().enumerate() {
            let w0 = self.face[k0 * nf + i];
            let w1 = self.face[k1 * nf + i];
            out[c as usize] = w0 + (w1 - w0) * a;
        }
    }

    /// The keys at or before and after a fractional source frame (clamped to the clip; NaN and
    /// infinities are frame 0), and the weight of the second.
    fn keys_around(&self, frame: f32) -> (usize, usize, f32) {
        let last = self.keys.len() - 1;
        let frame = if frame.is_finite() {
            frame.clamp(0.0, self.keys[last] as f32)
        } else {
            0.0
        };
        let next = self
            .keys
            .partition_point(|&k| (k as f32) <= frame)
            .clamp(1, last.max(1));
        let (k0, k1) = if last == 0 { (0, 0) } else { (next - 1, next) };
        let span = (self.keys[k1] as f32 - self.keys[k0] as f32).max(1.0);
        let a = ((frame - self.keys[k0] as f32) / span).clamp(0.0, 1.0);
        (k0, k1, a)
    }
}

/// SLERP along the shorter of the two arcs between `a` and `b`.
#[inline]
pub fn slerp_shortest(a: Quat, b: Quat, t: f32) -> Quat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    // glam's slerp falls back to normalised lerp when the quaternions are nearly equal, where
    // the two agree to float precision.
    a.slerp(b, t)
}

/// The angle in radians between two rotations, precise near zero (where `2·acos(dot)` in f32
/// cannot resolve less than about 1e-3 rad).
pub fn rotation_angle(a: Quat, b: Quat) -> f32 {
    let d = a.conjugate() * b;
    2.0 * Vec3::new(d.x, d.y, d.z).length().atan2(d.w.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slerp_takes_the_short_way() {
        let a = Quat::from_rotation_y(0.1);
        let b = -Quat::from_rotation_y(0.3); // the same rotation, other hemisphere
        let m = slerp_shortest(a, b, 0.5);
        assert!(m.angle_between(Quat::from_rotation_y(0.2)) < 1e-5);
    }

    #[test]
    fn samples_between_and_at_keys() {
        let clip = Clip {
            frame_time: 0.1,
            frame_count: 11,
            keys: vec![0, 10],
            base: vec![Transform::IDENTITY; 2],
            rot_joints: vec![1],
            rot: vec![Quat::IDENTITY, Quat::from_rotation_x(1.0)],
            trans_joints: vec![0],
            trans: vec![Vec3::ZERO, Vec3::X],
            face_constant: vec![(5, 0.25)],
            face_channels: vec![24],
            face: vec![0.0, 1.0],
        };
        let mut out = [Transform::IDENTITY; 2];
        clip.sample(0.5, &mut out);
        assert!(out[1].rotation.angle_between(Quat::from_rotation_x(0.5)) < 1e-5);
        assert!((out[0].translation - Vec3::X * 0.5).length() < 1e-6);
        clip.sample(5.0, &mut out); // past the end clamps to the last key
        assert!(out[1].rotation.angle_between(Quat::from_rotation_x(1.0)) < 1e-5);
        clip.sample(f32::NAN, &mut out);
        assert_eq!(out[0].translation, Vec3::ZERO);
    }

    #[test]
    fn face_weights_interpolate_linearly() {
        let clip = Clip {
            frame_time: 0.1,
            frame_count: 11,
            keys: vec![0, 4, 10],
            base: vec![Transform::IDENTITY],
            rot_joints: vec![],
            rot: vec![],
            trans_joints: vec![],
            trans: vec![],
            face_constant: vec![(5, 0.25)],
            face_channels: vec![8, 24],
            face: vec![0.0, 1.0, 1.0, 0.5, 0.2, 0.0],
        };
        assert!(clip.has_face());
        let mut f = NEUTRAL_FACE;
        clip.sample_face(0.2, &mut f); // frame 2: halfway between keys 0 and 4
        assert!((f[8] - 0.5).abs() < 1e-6 && (f[24] - 0.75).abs() < 1e-6);
        assert_eq!(f[5], 0.25);
        assert_eq!(f.iter().filter(|w| **w != 0.0).count(), 3);
        clip.sample_face(0.7, &mut f); // frame 7: halfway between keys 4 and 10
        assert!((f[8] - 0.6).abs() < 1e-6 && (f[24] - 0.25).abs() < 1e-6);
        clip.sample_face(9.0, &mut f);
        assert!((f[8] - 0.2).abs() < 1e-6 && f[24] == 0.0);
    }
}
