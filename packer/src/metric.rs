//! The error metric, defined once and used everywhere (reduction, quantisation, stats, tests).
//!
//! For every joint and frame, two virtual vertices sit [`SHELL_M`] along the joint's local X and Y
//! axes and move with the joint's world transform (after forward kinematics). The error of that
//! joint and frame is the larger of the two distances between the source's vertices and the
//! decoded ones. A clip's error is the maximum (and 99th percentile) over all joints and frames.

use glam::Vec3;
use signrt::{Skeleton, Transform};

use crate::source::SourceClip;

/// Distance of the virtual vertices from their joint: 3 cm, as ACL uses for character bones.
pub const SHELL_M: f32 = 0.03;

/// The error of one joint in one frame, in metres.
#[inline]
pub fn joint_error(source: &Transform, decoded: &Transform) -> f32 {
    let x = Vec3::X * SHELL_M;
    let y = Vec3::Y * SHELL_M;
    let ex = source
        .transform_point(x)
        .distance(decoded.transform_point(x));
    let ey = source
        .transform_point(y)
        .distance(decoded.transform_point(y));
    ex.max(ey)
}

/// World transforms of every frame of a source clip, `[frame * joints + joint]`.
pub fn source_world(skeleton: &Skeleton, clip: &SourceClip) -> Vec<Transform> {
    let n = skeleton.len();
    let mut local = vec![Transform::IDENTITY; n];
    let mut out = vec![Transform::IDENTITY; n * clip.frame_count()];
    for f in 0..clip.frame_count() {
        clip.local_pose(f, &mut local);
        skeleton.local_to_world(&local, &mut out[f * n..(f + 1) * n]);
    }
    out
}

/// Largest error of one frame's pose against the source world pose of that frame.
pub fn frame_error(
    skeleton: &Skeleton,
    source_world: &[Transform],
    local: &[Transform],
    scratch: &mut [Transform],
) -> f32 {
    skeleton.local_to_world(local, scratch);
    source_world
        .iter()
        .zip(scratch.iter())
        .map(|(s, d)| joint_error(s, d))
        .fold(0.0, f32::max)
}

/// Summary of all per-joint, per-frame errors of a clip or a set of clips.
#[derive(Clone, Debug, Default)]
pub struct ErrorStats {
    errors: Vec<f32>,
}

impl ErrorStats {
    pub fn push(&mut self, e: f32) {
        self.errors.push(e);
    }

    pub fn extend(&mut self, other: &ErrorStats) {
        self.errors.extend_from_slice(&other.errors);
    }

    pub fn max(&self) -> f32 {
        self.errors.iter().copied().fold(0.0, f32::max)
    }

    /// The 99th percentile (nearest rank).
    pub fn p99(&self) -> f32 {
        if self.errors.is_empty() {
            return 0.0;
        }
        let mut v = self.errors.clone();
        let k = ((v.len() as f64 * 0.99).ceil() as usize).clamp(1, v.len()) - 1;
        let (_, x, _) = v.select_nth_unstable_by(k, f32::total_cmp);
        *x
    }

    pub fn len(&self) -> usize {
        self.errors.len()
    }

    pub fn is_empty(&self) -> bool {
        self.errors.is_empty()
    }
}

/// Every joint's error in every frame between a source clip and poses produced by `decoded`
/// (called with a frame index and a local pose buffer to fill).
pub fn clip_errors(
    skeleton: &Skeleton,
    source_world: &[Transform],
    frames: usize,
    mut decoded: impl FnMut(usize, &mut [Transform]),
) -> ErrorStats {
    let n = skeleton.len();
    let mut local = vec![Transform::IDENTITY; n];
    let mut world = vec![Transform::IDENTITY; n];
    let mut stats = ErrorStats::default();
    for f in 0..frames {
        decoded(f, &mut local);
        skeleton.local_to_world(&local, &mut world);
        for (s, d) in source_world[f * n..(f + 1) * n].iter().zip(&world) {
            stats.push(joint_error(s, d));
        }
    }
    stats
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Quat;

    #[test]
    fn rotation_error_is_measured_at_the_shell() {
        let a = Transform::IDENTITY;
        let b = Transform {
            rotation: Quat::from_rotation_z(0.01),
            translation: Vec3::ZERO,
        };
        // A 0.01 rad turn about Z moves the X and Y vertices by 0.03 m × 0.01.
        assert!((joint_error(&a, &b) - 0.0003).abs() < 1e-6);
        let c = Transform {
            rotation: Quat::IDENTITY,
            translation: Vec3::new(0.0, 0.0, 0.002),
        };
        assert!((joint_error(&a, &c) - 0.002).abs() < 1e-7);
    }

    #[test]
    fn percentile_and_max() {
        let mut s = ErrorStats::default();
        for i in 1..=1000 {
            s.push(i as f32);
        }
        assert_eq!(s.max(), 1000.0);
        assert_eq!(s.p99(), 990.0);
    }
}
