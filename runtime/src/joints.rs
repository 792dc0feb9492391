//! Joints found by name: the hand joints whose positions measure a transition (the planner) and
//! whose end-of-span positions the archive's `anchors` entry stores (the writer). A leaf module
//! over [`crate::skeleton`], so that the archive writer and the planner share it without
//! depending on each other.

use glam::Vec3;

use crate::skeleton::{Skeleton, Transform};

/// A skeleton lacks a joint that is needed, under every name tried.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("skeleton has no {0} joint (tried the usual names)")]
pub struct MissingJoint(pub &'static str);

/// The elbow and wrist joints whose positions measure a transition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HandJoints {
    pub elbow_l: usize,
    pub wrist_l: usize,
    pub elbow_r: usize,
    pub wrist_r: usize,
}

const ELBOW_L: &[&str] = &[
    "lowerarm_l",
    "forearm_l",
    "leftforearm",
    "leftlowerarm",
    "lowerarm.l",
    "forearm.l",
    "elbow_l",
    "leftelbow",
    "l_elbow",
];
const WRIST_L: &[&str] = &[
    "hand_l",
    "lefthand",
    "hand.l",
    "wrist_l",
    "leftwrist",
    "l_wrist",
    "l_hand",
];
const ELBOW_R: &[&str] = &[
    "lowerarm_r",
    "forearm_r",
    "rightforearm",
    "rightlowerarm",
    "lowerarm.r",
    "forearm.r",
    "elbow_r",
    "rightelbow",
    "r_elbow",
];
const WRIST_R: &[&str] = &[
    "hand_r",
    "righthand",
    "hand.r",
    "wrist_r",
    "rightwrist",
    "r_wrist",
    "r_hand",
];

impl HandJoints {
    /// Finds the joints by the common names (`LowerArm_L`/`Hand_L` in the BVH data,
    /// `lowerarm_l`/`hand_l` in the MakeHuman rig, `LeftForeArm`/`LeftHand` in Mixamo-style
    /// rigs, whose `prefix:` is ignored), case-insensitively.
    pub fn resolve(skeleton: &Skeleton) -> Result<HandJoints, MissingJoint> {
        let find = |names: &[&str], what: &'static str| {
            names
                .iter()
                .find_map(|want| {
                    skeleton.names().iter().position(|n| {
                        let n = n.rsplit(':').next().unwrap_or(n);
                        n.eq_ignore_ascii_case(want)
                    })
                })
                .ok_or(MissingJoint(what))
        };
        Ok(HandJoints {
            elbow_l: find(ELBOW_L, "left elbow")?,
            wrist_l: find(WRIST_L, "left wrist")?,
            elbow_r: find(ELBOW_R, "right elbow")?,
            wrist_r: find(WRIST_R, "right wrist")?,
        })
    }

    /// The first of the four joints that `skeleton` does not have (hand joints given by index).
    pub fn outside(&self, skeleton: &Skeleton) -> Option<usize> {
        self.indices().into_iter().find(|&j| j >= skeleton.len())
    }

    /// Elbow l, wrist l, elbow r, wrist r: the order of [`HandJoints::positions`] and of the
    /// archive's `anchors` entry.
    pub fn indices(&self) -> [usize; 4] {
        [self.elbow_l, self.wrist_l, self.elbow_r, self.wrist_r]
    }

    /// World positions (metres) of elbow l, wrist l, elbow r, wrist r.
    pub fn positions(&self, world: &[Transform]) -> [Vec3; 4] {
        self.indices().map(|j| world[j].translation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolves_hand_joints_by_common_names() {
        let t = Transform::IDENTITY;
        let mk = |names: &[&str]| {
            let parents = (0..names.len()).map(|i| i.checked_sub(1)).collect();
            Skeleton::new(
                names.iter().map(|s| s.to_string()).collect(),
                parents,
                vec![t; names.len()],
            )
            .unwrap()
        };
        let mh = mk(&[
            "root",
            "upperarm_l",
            "lowerarm_l",
            "hand_l",
            "lowerarm_r",
            "hand_r",
        ]);
        assert_eq!(
            HandJoints::resolve(&mh).unwrap(),
            HandJoints {
                elbow_l: 2,
                wrist_l: 3,
                elbow_r: 4,
                wrist_r: 5
            }
        );
        let bvh = mk(&["Hips", "LOWERARM_L", "Hand_L", "LowerArm_R", "Hand_R"]);
        assert_eq!(HandJoints::resolve(&bvh).unwrap().wrist_r, 4);
        let mixamo = mk(&[
            "mixamorig:Hips",
            "mixamorig:LeftForeArm",
            "mixamorig:LeftHand",
            "mixamorig:RightForeArm",
            "mixamorig:RightHand",
        ]);
        assert_eq!(HandJoints::resolve(&mixamo).unwrap().elbow_r, 3);
        assert!(matches!(
            HandJoints::resolve(&mk(&["Hips", "Hand_L"])),
            Err(MissingJoint(_))
        ));
    }
}
