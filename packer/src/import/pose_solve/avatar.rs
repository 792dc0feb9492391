//! The avatar as a landmark model sees it: where MediaPipe Holistic puts the shoulders and the
//! face on the rendered avatar, so the signer's landmarks map onto the same places.
//!
//! MediaPipe's shoulder points are not the rig's shoulder joints: on the rendered avatar (front
//! view) it puts them at 95.7 % of the joints' distance from the midline with the arms hanging,
//! 94.4 % in the rig's A-pose (95 %, their mean, is used), at the joints' height. Measured with
//! the joints, the avatar's shoulders would be 5 % wider than a signer's measured with
//! landmarks, and every hand would land 5 % too far out. (On the avatar with MPFB2's short upper
//! arm, 0.228 m, the shares were 89.9 % and 92 %: the model reads the shoulders from the whole
//! arm.) Its face points, relative to the head joint, are below. Measured on
//! `assets/avatar/mpfb2-body.srav` (the shoulder joints 0.3354 m apart, the head joint 0.173 m
//! above them, the upper arm 0.310 m) with `mediapipe==0.10.21`: render the idle pose (`cargo run
//! -p signpack --example avatar_landmarks`, which prints how), run Holistic on the picture,
//! unproject its points at the shoulders' and the face's depth. `the_avatar_is_the_one_the_landmarks_were_measured_on`
//! fails when the avatar changes, to say the numbers need measuring again.

use glam::{DQuat, DVec3};

use crate::generate::body::{Body, Volume};
use crate::generate::{Rig, Side, World};

/// MediaPipe's shoulder points on the avatar: this share of the shoulder joints' distance from
/// the midline.
pub const SHOULDER_LANDMARK_SHARE: f64 = 0.95;

/// MediaPipe face-mesh points on the avatar at rest, metres from the head joint (X left, Y up,
/// Z forward; Z is the face's surface, 10 cm in front of the joint): `(mesh indices, offset)`.
pub const FACE_LANDMARKS: [(&[&str], DVec3); 4] = [
    (&["152"], DVec3::new(0.0, -0.0777, 0.10)),
    (&["13", "14"], DVec3::new(0.0, -0.0359, 0.10)),
    (&["33", "133", "263", "362"], DVec3::new(0.0, 0.0305, 0.10)),
    (&["10"], DVec3::new(0.0, 0.0842, 0.10)),
];

/// The hips, which the generator's body volumes leave out (its hands never go that low; a
/// signer's resting hands do): a capsule across the hip joints, from `spine_01` by these offsets
/// (metres, either side mirrored), with this radius, measured on the avatar's rest pose (hip
/// joints 0.22 m apart, 7 cm below `spine_01`; the front of the pelvis 11 cm before them).
pub const HIPS: (DVec3, f64) = (DVec3::new(0.11, -0.07, 0.02), 0.11);

/// What the calibration was measured on: the shoulder joints' distance, the head joint's height
/// above their midpoint and the upper arm's length (shoulder joint → elbow joint), metres.
pub const MEASURED_ON: (f64, f64, f64) = (0.3354, 0.1730, 0.3099);

/// The avatar's body in the front view's terms.
pub struct AvatarBody {
    pub world_rest: World,
    pub body: Body,
    /// The shoulders' midpoint.
    pub mid: DVec3,
    /// The shoulder width as a landmark model measures it, metres.
    pub unit: f64,
    /// The head joint at rest.
    pub head: DVec3,
}

impl AvatarBody {
    pub fn new(rig: &Rig) -> AvatarBody {
        let world_rest = rig.fk(&rig.rest_rotation);
        let body = Body::new(rig, &world_rest);
        let (l, r) = (
            world_rest[rig.arm(Side::Left).upperarm].1,
            world_rest[rig.arm(Side::Right).upperarm].1,
        );
        AvatarBody {
            mid: (l + r) * 0.5,
            unit: SHOULDER_LANDMARK_SHARE * l.distance(r),
            head: world_rest[rig.head].1,
            world_rest,
            body,
        }
    }

    /// A front-view point of the signer (shoulder widths) on the avatar (world, metres).
    pub fn place(&self, p: DVec3) -> DVec3 {
        self.mid + p * self.unit
    }

    /// A world point in the avatar's front view (shoulder widths from the shoulders' midpoint).
    pub fn front(&self, p: DVec3) -> DVec3 {
        (p - self.mid) / self.unit
    }

    /// The body the hands keep out of: the generator's volumes (torso, neck, head) and the hips.
    pub fn volumes(&self) -> Vec<Volume> {
        let mut v = self.body.volumes().to_vec();
        let base = self.body.belly;
        let (offset, radius) = HIPS;
        v.push(Volume {
            a: base + DVec3::new(-offset.x, offset.y, offset.z),
            b: base + offset,
            radius,
        });
        v
    }

    /// How deep `p` is in the deepest of [`AvatarBody::volumes`] (negative: outside) and the way
    /// out of it there.
    pub fn deepest(&self, p: DVec3) -> (f64, DVec3) {
        self.volumes()
            .iter()
            .map(|v| (v.depth(p), v.outward(p)))
            .fold((f64::MIN, DVec3::Z), |a, b| if b.0 > a.0 { b } else { a })
    }

    /// Face landmark `k` of [`FACE_LANDMARKS`] in the world, the head turned by `turn`.
    pub fn face_point(&self, k: usize, turn: DQuat) -> DVec3 {
        self.head + turn * FACE_LANDMARKS[k].1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::test_rig::rig;

    #[test]
    fn the_avatar_is_the_one_the_landmarks_were_measured_on() {
        let rig = rig();
        let a = AvatarBody::new(&rig);
        let width = a.unit / SHOULDER_LANDMARK_SHARE;
        let head = a.head.y - a.mid.y;
        let arm = rig.arm(Side::Right);
        let upper = a.world_rest[arm.upperarm]
            .1
            .distance(a.world_rest[arm.lowerarm].1);
        assert!(
            (width - MEASURED_ON.0).abs() < 0.002
                && (head - MEASURED_ON.1).abs() < 0.002
                && (upper - MEASURED_ON.2).abs() < 0.002,
            "the avatar changed (shoulder joints {width:.4} m apart, head {head:.4} m above \
             them, upper arm {upper:.4} m): measure its landmarks again (see the module's notes)"
        );
    }
}
