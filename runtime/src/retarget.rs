//! Motion from one skeleton on another: dictionaries captured on a BVH rig drive the avatar's rig.
//!
//! Joints are matched by name, case-insensitively, after [`crate::joints::normalize`]'s light
//! normalisation (separators dropped, leading zeros of numbers dropped: `Index1_L` = `index_01_l`)
//! and a few common aliases (`Hips` = `pelvis`, `Shoulder` = `clavicle`, …). Rotations are transferred relative
//! to the rest poses in model space: a matched target joint turns, in model space, by the same
//! rotation its source joint turned away from the source rest pose. Unmatched target joints keep
//! their rest local transform (they follow their parent). Translations stay at the target's rest
//! (bone lengths are the avatar's). Per frame nothing is allocated.

use glam::Quat;

use crate::joints::normalize;
use crate::skeleton::{Skeleton, Transform, MAX_JOINTS};

/// A joint map from a source skeleton to a target skeleton, with both rest poses.
#[derive(Clone, Debug)]
pub struct Retarget {
    /// Per target joint, the source joint driving it.
    map: Vec<Option<usize>>,
    source: Skeleton,
    target: Skeleton,
    src_rest_world: Vec<Quat>,
    tgt_rest_world: Vec<Quat>,
}

fn world_rotations(s: &Skeleton, local: &[Transform], out: &mut [Quat]) {
    for i in 0..s.len() {
        out[i] = match s.parent(i) {
            Some(p) => out[p] * local[i].rotation,
            None => local[i].rotation,
        };
    }
}

impl Retarget {
    pub fn new(source: &Skeleton, target: &Skeleton) -> Retarget {
        let exact: Vec<String> = source.names().iter().map(|n| n.to_lowercase()).collect();
        let norm: Vec<String> = source.names().iter().map(|n| normalize(n)).collect();
        let map = target
            .names()
            .iter()
            .map(|t| {
                let lt = t.to_lowercase();
                exact.iter().position(|s| *s == lt).or_else(|| {
                    let nt = normalize(t);
                    norm.iter().position(|s| *s == nt)
                })
            })
            .collect();
        let mut sw = vec![Quat::IDENTITY; source.len()];
        world_rotations(source, source.rest(), &mut sw);
        let mut tw = vec![Quat::IDENTITY; target.len()];
        world_rotations(target, target.rest(), &mut tw);
        Retarget {
            map,
            source: source.clone(),
            target: target.clone(),
            src_rest_world: sw,
            tgt_rest_world: tw,
        }
    }

    /// Per target joint, the source joint that drives it.
    pub fn map(&self) -> &[Option<usize>] {
        &self.map
    }

    /// How many target joints are driven.
    pub fn matched(&self) -> usize {
        self.map.iter().flatten().count()
    }

    /// Whether source and target are the same rig (then [`Retarget::apply`] is a copy).
    pub fn is_identity(&self) -> bool {
        self.source == self.target
    }

    /// The target's local pose for the source's local pose `src_local`.
    pub fn apply(&self, src_local: &[Transform], out_local: &mut [Transform]) {
        let n = self.target.len();
        if self.is_identity() {
            out_local[..n].copy_from_slice(&src_local[..n]);
            return;
        }
        let mut sw = [Quat::IDENTITY; MAX_JOINTS];
        world_rotations(&self.source, src_local, &mut sw);
        let mut tw = [Quat::IDENTITY; MAX_JOINTS];
        let rest = self.target.rest();
        for j in 0..n {
            let parent = self.target.parent(j).map(|p| tw[p]);
            let mut local = rest[j];
            match self.map[j] {
                Some(s) => {
                    let delta = sw[s] * self.src_rest_world[s].conjugate();
                    let w = (delta * self.tgt_rest_world[j]).normalize();
                    tw[j] = w;
                    local.rotation = match parent {
                        Some(p) => (p.conjugate() * w).normalize(),
                        None => w,
                    };
                }
                None => {
                    tw[j] = match parent {
                        Some(p) => p * local.rotation,
                        None => local.rotation,
                    };
                }
            }
            out_local[j] = local;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn rig(names: &[&str], rest_rot: Quat) -> Skeleton {
        let n = names.len();
        let rest = (0..n)
            .map(|i| Transform {
                rotation: if i == 1 { rest_rot } else { Quat::IDENTITY },
                translation: Vec3::new(0.0, 0.1 * i as f32, 0.0),
            })
            .collect();
        Skeleton::new(
            names.iter().map(|s| s.to_string()).collect(),
            (0..n).map(|i| i.checked_sub(1)).collect(),
            rest,
        )
        .unwrap()
    }

    #[test]
    fn matched_joints_turn_like_the_source_and_others_stay_at_rest() {
        let src = rig(&["Hips", "UpperArm_L", "LowerArm_L", "Tip"], Quat::IDENTITY);
        // The target's upper arm rests turned (an A pose against the source's T pose).
        let a_pose = Quat::from_rotation_z(-0.7);
        let tgt = rig(&["pelvis", "upperarm_l", "twist", "lowerarm_l"], a_pose);
        let r = Retarget::new(&src, &tgt);
        assert_eq!(r.map(), &[Some(0), Some(1), None, Some(2)]);
        assert_eq!(r.matched(), 3);

        // Rest in → rest out.
        let mut out = vec![Transform::IDENTITY; 4];
        r.apply(src.rest(), &mut out);
        for (o, t) in out.iter().zip(tgt.rest()) {
            assert!(o.rotation.angle_between(t.rotation) < 1e-5);
            assert_eq!(o.translation, t.translation);
        }

        // Raise the source arm by 0.5 rad and bend the elbow 0.3 rad.
        let mut pose = src.rest().to_vec();
        pose[1].rotation = Quat::from_rotation_z(0.5);
        pose[2].rotation = Quat::from_rotation_z(0.3);
        r.apply(&pose, &mut out);
        let mut w = [Quat::IDENTITY; 4];
        world_rotations(&tgt, &out, &mut w);
        // Model-space turn from rest equals the source's.
        let want_upper = Quat::from_rotation_z(0.5) * a_pose;
        assert!(w[1].angle_between(want_upper) < 1e-3);
        let want_lower = Quat::from_rotation_z(0.8) * a_pose;
        assert!(
            w[3].angle_between(want_lower) < 1e-3,
            "{}",
            w[3].angle_between(want_lower)
        );
        // The unmatched joint keeps its rest local transform.
        assert_eq!(out[2], tgt.rest()[2]);
    }

    #[test]
    fn the_same_rig_is_a_copy() {
        let s = rig(&["a", "b", "c"], Quat::from_rotation_x(0.2));
        let r = Retarget::new(&s, &s);
        assert!(r.is_identity());
        let mut pose = s.rest().to_vec();
        pose[2].rotation = Quat::from_rotation_y(1.0);
        let mut out = vec![Transform::IDENTITY; 3];
        r.apply(&pose, &mut out);
        assert_eq!(out, pose);
    }
}
