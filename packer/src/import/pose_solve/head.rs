//! The head's turn from the face: yaw, pitch and roll relative to the clip's mean face, shared
//! by the neck and the head joints.
//!
//! With a face mesh the face's own axes are measured (the line between the sides of the face at
//! the eyes, points 234 → 454, and the line chin → forehead, 152 → 10, in 3-D: the mesh's Z is
//! a fitted face model's and reliable); with only the body model's head points (nose, eyes,
//! ears) the roll comes from the eyes and the yaw from the nose between the ears. Angles are
//! kept to what a signer's head does (yaw ±45°, pitch ±30°, roll ±30°).

use glam::{DMat3, DQuat, DVec3};

use super::normalise::{face_point, Signer};
use crate::generate::Rig;

const MAX_YAW: f64 = 45.0;
const MAX_PITCH: f64 = 30.0;
const MAX_ROLL: f64 = 30.0;
/// Share of the head's turn taken by the neck joint (the rest by the head joint).
const NECK_SHARE: f64 = 0.4;

/// The head's rotation on each frame, in the avatar's world (X left, Y up, Z forward), relative
/// to the clip's mean face; identity throughout when the file has no head.
pub fn head_turns(signer: &Signer) -> Vec<DQuat> {
    let frames = signer.frames;
    let axes: Option<Vec<DMat3>> = if let Some(face) = &signer.face {
        let (l, r) = (face_point("454"), face_point("234"));
        let (top, chin) = (face_point("10"), face_point("152"));
        Some(
            face.points
                .iter()
                .map(|p| frame_of(p[l] - p[r], p[top] - p[chin]))
                .collect(),
        )
    } else {
        signer.head.as_ref().map(|head| {
            // nose, left eye, right eye, left ear, right ear (2-D: no usable Z).
            head.points
                .iter()
                .map(|p| {
                    let eyes = p[1] - p[2];
                    let ears_mid = (p[3] + p[4]) * 0.5;
                    let half = (p[3] - p[4]).truncate().length().max(1e-6) * 0.5;
                    let yaw = ((p[0].x - ears_mid.x) / half).clamp(-1.0, 1.0).asin();
                    let roll = eyes.y.atan2(eyes.x);
                    DMat3::from_quat(DQuat::from_rotation_y(yaw) * DQuat::from_rotation_z(roll))
                })
                .collect()
        })
    };
    let Some(axes) = axes else {
        return vec![DQuat::IDENTITY; frames];
    };
    let mean = axes.iter().fold(DMat3::ZERO, |a, m| a + *m) * (1.0 / frames.max(1) as f64);
    let neutral = frame_of(mean.x_axis, mean.y_axis);
    let neutral = DQuat::from_mat3(&neutral);
    axes.iter()
        .map(|m| {
            let q = DQuat::from_mat3(m) * neutral.conjugate();
            let (yaw, pitch, roll) = q.to_euler(glam::EulerRot::YXZ);
            let c = |a: f64, max: f64| a.clamp(-max.to_radians(), max.to_radians());
            DQuat::from_euler(
                glam::EulerRot::YXZ,
                c(yaw, MAX_YAW),
                c(pitch, MAX_PITCH),
                c(roll, MAX_ROLL),
            )
        })
        .collect()
}

/// The orthonormal frame with X along `x` and Y as near `y` as X allows.
fn frame_of(x: DVec3, y: DVec3) -> DMat3 {
    let x = x.normalize_or(DVec3::X);
    let z = x.cross(y).normalize_or(DVec3::Z);
    DMat3::from_cols(x, z.cross(x), z)
}

/// Writes the neck's and the head's local rotations for the head turned by `turn` (world).
pub fn pose_head(rig: &Rig, turn: DQuat, local: &mut [DQuat]) {
    let world = rig.fk(local);
    let neck_turn = DQuat::IDENTITY.slerp(turn, NECK_SHARE);
    let parent = rig.parents[rig.neck].map_or(DQuat::IDENTITY, |p| world[p].0);
    let neck_world = neck_turn * world[rig.neck].0;
    local[rig.neck] = (parent.conjugate() * neck_world).normalize();
    let head_world = turn * world[rig.head].0;
    local[rig.head] = (neck_world.conjugate() * head_world).normalize();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::test_rig::rig;

    #[test]
    fn the_head_turns_as_asked_and_its_face_follows() {
        let rig = rig();
        let mut local = rig.rest_rotation.clone();
        let turn = DQuat::from_euler(glam::EulerRot::YXZ, 0.4, -0.2, 0.1);
        pose_head(&rig, turn, &mut local);
        let (rest, now) = (rig.fk(&rig.rest_rotation), rig.fk(&local));
        let got = now[rig.head].0 * rest[rig.head].0.conjugate();
        assert!(got.angle_between(turn) < 1e-9);
        // Only the neck and the head moved.
        for (j, (q, rest)) in local.iter().zip(&rig.rest_rotation).enumerate() {
            if j != rig.neck && j != rig.head {
                assert_eq!(q, rest);
            }
        }
    }
}
