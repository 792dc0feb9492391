//! A decoded clip written back as BVH on the archive's skeleton, frame for frame with the source.

use glam::DQuat;
use signrt::clip::Clip;
use signrt::{Skeleton, Transform};

use crate::import::bvh::{quat_to_euler, Bvh, BvhJoint, Channel};

/// Rotation channel order written: the common Z X Y of motion-capture exports.
const ORDER: [Channel; 3] = [Channel::Zrotation, Channel::Xrotation, Channel::Yrotation];

/// The clip's face weights, one row per source frame (as [`clip_to_bvh`]'s), in the runtime's
/// face CSV ([`signrt::export::write_face_csv`]).
pub fn clip_face_csv(clip: &Clip) -> String {
    let mut face = signrt::face::NEUTRAL_FACE;
    let frames: Vec<signrt::face::FaceWeights> = (0..clip.frame_count())
        .map(|f| {
            clip.sample_face_frame(f as f32, &mut face);
            face
        })
        .collect();
    signrt::export::write_face_csv(&frames, 1.0 / clip.frame_time().max(1e-6))
}

/// Every joint gets `Xposition Yposition Zposition Zrotation Xrotation Yrotation`, positions in
/// centimetres, one row per source frame (dropped frames are rebuilt by SLERP, as at run time).
pub fn clip_to_bvh(skeleton: &Skeleton, clip: &Clip) -> Bvh {
    let joints = (0..skeleton.len())
        .map(|j| {
            let t = skeleton.rest()[j].translation;
            BvhJoint {
                name: skeleton.name(j).to_string(),
                parent: skeleton.parent(j),
                offset: [t.x as f64 * 100.0, t.y as f64 * 100.0, t.z as f64 * 100.0],
                channels: vec![
                    Channel::Xposition,
                    Channel::Yposition,
                    Channel::Zposition,
                    ORDER[0],
                    ORDER[1],
                    ORDER[2],
                ],
                end_site: None,
            }
        })
        .collect();
    let mut pose = vec![Transform::IDENTITY; skeleton.len()];
    let frames = (0..clip.frame_count())
        .map(|f| {
            clip.sample_frame(f as f32, &mut pose);
            pose.iter()
                .flat_map(|p| {
                    let q = p.rotation;
                    let q = DQuat::from_xyzw(q.x as f64, q.y as f64, q.z as f64, q.w as f64)
                        .normalize();
                    let e = quat_to_euler([q.w, q.x, q.y, q.z], ORDER);
                    let t = p.translation.as_dvec3() * 100.0;
                    [t.x, t.y, t.z, e[0], e[1], e[2]]
                })
                .collect()
        })
        .collect();
    Bvh {
        joints,
        frame_time: clip.frame_time() as f64,
        frames,
    }
}
