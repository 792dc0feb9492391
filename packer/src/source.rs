//! A source clip: the motion as imported, in f64, before any reduction or quantisation. It is the
//! reference every error is measured against.

use std::path::Path;

use glam::{DQuat, DVec3, Quat, Vec3};
use signrt::face::FaceWeights;
use signrt::{Skeleton, Transform};

use crate::import::bvh::{self, Bvh, BvhError, Channel};
use signrt::bvh::euler_to_quat;

/// BVH files are in centimetres; the runtime works in metres.
const BVH_UNIT_M: f64 = 0.01;
/// The farthest a joint's translation may be from its parent, metres: far beyond any body, and far
/// inside f32's range, into which the runtime's skeleton and clips convert.
pub const MAX_TRANSLATION_M: f64 = 1e6;

#[derive(Clone, Debug)]
pub struct SourceClip {
    pub frame_time: f64,
    /// `[frame][joint]` local rotations, unit, sign-continuous along each track.
    pub rotations: Vec<Vec<DQuat>>,
    /// `[frame][joint]` local translations in metres.
    pub translations: Vec<Vec<DVec3>>,
    /// `[frame]` every rotational channel's angle in degrees, as the file stored it: the
    /// reference method's keyframe weight is defined on these.
    pub rotation_dofs: Vec<Vec<f64>>,
    /// Per joint: whether position channels drive its translation (then its rest offset is only
    /// a default, and clips may differ there).
    pub translation_channels: Vec<bool>,
    /// `[frame]` the face's weights ([`signrt::face`] channel order, 0 neutral … 1 the full
    /// shape; values outside are clamped when packed), or `None` for a clip that does not move
    /// the face. Importers fill it from face capture (brows, blinks, jaw from face landmarks);
    /// the generator from a sign's described face, mouth and head gestures.
    pub face: Option<Vec<FaceWeights>>,
}

impl SourceClip {
    pub fn frame_count(&self) -> usize {
        self.rotations.len()
    }

    pub fn duration(&self) -> f64 {
        self.frame_count().saturating_sub(1) as f64 * self.frame_time
    }

    /// The local pose of one frame in the runtime's f32 transforms.
    pub fn local_pose(&self, frame: usize, out: &mut [Transform]) {
        for (j, o) in out.iter_mut().enumerate().take(self.rotations[frame].len()) {
            let q = self.rotations[frame][j];
            let t = self.translations[frame][j];
            *o = Transform {
                rotation: Quat::from_xyzw(q.x as f32, q.y as f32, q.z as f32, q.w as f32),
                translation: Vec3::new(t.x as f32, t.y as f32, t.z as f32),
            };
        }
    }

    /// The frames `first..=last` only.
    pub fn span(&self, first: usize, last: usize) -> SourceClip {
        SourceClip {
            frame_time: self.frame_time,
            rotations: self.rotations[first..=last].to_vec(),
            translations: self.translations[first..=last].to_vec(),
            rotation_dofs: self.rotation_dofs[first..=last].to_vec(),
            translation_channels: self.translation_channels.clone(),
            face: self.face.as_ref().map(|f| f[first..=last].to_vec()),
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum SourceError {
    #[error(transparent)]
    Bvh(#[from] BvhError),
    #[error("{path}: {what}")]
    Unsupported { path: String, what: String },
    #[error("{path}: skeleton differs from the dictionary's at joint {joint:?}: {what}")]
    SkeletonMismatch {
        path: String,
        joint: String,
        what: String,
    },
}

/// The skeleton a BVH file describes: joints with their offsets as rest translations (metres) and
/// identity rest rotations. End sites carry no motion and are left out.
pub fn bvh_skeleton(bvh: &Bvh, path: &Path) -> Result<Skeleton, SourceError> {
    if let Some(j) = bvh.joints.iter().find(|j| {
        j.offset
            .iter()
            .any(|v| (v * BVH_UNIT_M).abs() > MAX_TRANSLATION_M)
    }) {
        return Err(SourceError::Unsupported {
            path: path.display().to_string(),
            what: format!(
                "joint {:?}: OFFSET {:?} is farther than {MAX_TRANSLATION_M} m",
                j.name, j.offset
            ),
        });
    }
    let names = bvh.joints.iter().map(|j| j.name.clone()).collect();
    let parents = bvh.joints.iter().map(|j| j.parent).collect();
    let rest = bvh
        .joints
        .iter()
        .map(|j| Transform {
            rotation: Quat::IDENTITY,
            translation: Vec3::new(
                (j.offset[0] * BVH_UNIT_M) as f32,
                (j.offset[1] * BVH_UNIT_M) as f32,
                (j.offset[2] * BVH_UNIT_M) as f32,
            ),
        })
        .collect();
    Skeleton::new(names, parents, rest).map_err(|e| SourceError::Unsupported {
        path: path.display().to_string(),
        what: e.to_string(),
    })
}

/// The first joint where `other` differs from `reference`: names, parents, and rest offsets to
/// 0.01 mm where no position channel overrides them (`free_offsets[j]`).
pub fn check_same_skeleton(
    reference: &Skeleton,
    other: &Skeleton,
    free_offsets: &[bool],
    path: &Path,
) -> Result<(), SourceError> {
    let mismatch = |joint: &str, what: String| SourceError::SkeletonMismatch {
        path: path.display().to_string(),
        joint: joint.to_string(),
        what,
    };
    for j in 0..reference.len().max(other.len()) {
        let (Some(a), Some(b)) = (reference.names().get(j), other.names().get(j)) else {
            let name = reference
                .names()
                .get(j)
                .or(other.names().get(j))
                .cloned()
                .unwrap_or_default();
            return Err(mismatch(
                &name,
                format!(
                    "{} joints here, {} in the dictionary",
                    other.len(),
                    reference.len()
                ),
            ));
        };
        if a != b {
            return Err(mismatch(a, format!("named {b:?} here")));
        }
        if reference.parent(j) != other.parent(j) {
            return Err(mismatch(a, "different parent".into()));
        }
        let d = (reference.rest()[j].translation - other.rest()[j].translation).length();
        if d > 1e-5 && !free_offsets.get(j).copied().unwrap_or(false) {
            return Err(mismatch(
                a,
                format!("offset differs by {:.3} mm", d * 1000.0),
            ));
        }
    }
    Ok(())
}

/// Converts BVH motion into a source clip on its own skeleton.
pub fn bvh_clip(bvh: &Bvh, path: &Path) -> Result<SourceClip, SourceError> {
    let n = bvh.joints.len();
    let mut rotations = Vec::with_capacity(bvh.frames.len());
    let mut translations = Vec::with_capacity(bvh.frames.len());
    let mut rotation_dofs = Vec::with_capacity(bvh.frames.len());
    let mut previous: Vec<DQuat> = Vec::new();
    for row in &bvh.frames {
        let mut rot = Vec::with_capacity(n);
        let mut tr = Vec::with_capacity(n);
        let mut dofs = Vec::new();
        for (j, joint) in bvh.joints.iter().enumerate() {
            let base = bvh.channel_offset(j);
            let values = &row[base..base + joint.channels.len()];
            let mut t = joint.offset;
            let mut order: Vec<(Channel, f64)> = Vec::with_capacity(3);
            for (&c, &v) in joint.channels.iter().zip(values) {
                if c.is_rotation() {
                    order.push((c, v));
                    dofs.push(v);
                } else {
                    t[c.axis()] = v;
                }
            }
            let mut q = euler_to_quat(&order).normalize();
            // Keep each track on one hemisphere so interpolation never takes the long way.
            if let Some(p) = previous.get(j) {
                if p.dot(q) < 0.0 {
                    q = -q;
                }
            }
            rot.push(q);
            let t = DVec3::from_array(t) * BVH_UNIT_M;
            if t.abs().max_element() > MAX_TRANSLATION_M {
                return Err(SourceError::Unsupported {
                    path: path.display().to_string(),
                    what: format!(
                        "frame {}, joint {:?}: position ({}, {}, {}) cm is farther than {MAX_TRANSLATION_M} m",
                        rotations.len() + 1,
                        joint.name,
                        t.x / BVH_UNIT_M,
                        t.y / BVH_UNIT_M,
                        t.z / BVH_UNIT_M
                    ),
                });
            }
            tr.push(t);
        }
        previous.clone_from(&rot);
        rotations.push(rot);
        translations.push(tr);
        rotation_dofs.push(dofs);
    }
    if rotations.is_empty() {
        return Err(SourceError::Unsupported {
            path: path.display().to_string(),
            what: "the motion has no frames".into(),
        });
    }
    let translation_channels = bvh
        .joints
        .iter()
        .map(|j| j.channels.iter().any(|c| !c.is_rotation()))
        .collect();
    Ok(SourceClip {
        frame_time: bvh.frame_time,
        rotations,
        translations,
        rotation_dofs,
        translation_channels,
        face: None,
    })
}

/// Reads a BVH file into its skeleton and clip.
pub fn read_bvh(path: &Path) -> Result<(Skeleton, SourceClip), SourceError> {
    let bvh = bvh::read(path)?;
    Ok((bvh_skeleton(&bvh, path)?, bvh_clip(&bvh, path)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bvh(offset: &str, value: &str) -> Bvh {
        let text = format!(
            "HIERARCHY\nROOT a\n{{\n  OFFSET {offset}\n  CHANNELS 3 Xposition Yposition Zposition\n}}\n\
             MOTION\nFrames: 1\nFrame Time: 0.033\n0 0 {value}\n"
        );
        bvh::parse(text.as_bytes(), Path::new("far.bvh")).unwrap()
    }

    /// Finite in the file's f64, but past f32 in metres: refused, not turned into infinity.
    #[test]
    fn positions_beyond_any_body_are_refused() {
        let p = Path::new("far.bvh");
        assert!(bvh_clip(&bvh("0 0 0", "-120"), p).is_ok());
        let e = bvh_clip(&bvh("0 0 0", "-1e45"), p).unwrap_err().to_string();
        assert!(e.contains("frame 1") && e.contains("farther than"), "{e}");
        let e = bvh_skeleton(&bvh("0 1e40 0", "0"), p)
            .unwrap_err()
            .to_string();
        assert!(e.contains("OFFSET") && e.contains("farther than"), "{e}");
    }
}
