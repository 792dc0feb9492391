//! Joints found by name, with one matcher ([`normalize`]) for every place that looks a joint up:
//! the retargeter's joint map, the non-manual layer's trunk and head, and the hand joints whose
//! positions measure a transition (the planner) and whose end-of-span positions the archive's
//! `anchors` entry stores (the writer). A leaf module over [`crate::skeleton`], so that the archive
//! writer and the planner share it without depending on each other.

use glam::Vec3;

use crate::skeleton::{Skeleton, Transform};

/// Aliases applied to normalised names (source and target) before matching.
const ALIASES: [(&str, &str); 8] = [
    ("hips", "pelvis"),
    ("spine", "spine1"),
    ("chest", "spine3"),
    ("neck", "neck1"),
    ("shoulderl", "claviclel"),
    ("shoulderr", "clavicler"),
    ("leftshoulder", "claviclel"),
    ("rightshoulder", "clavicler"),
];

/// The one joint-name matcher's key: two names are the same joint when their keys are equal.
/// A `prefix:` namespace (Mixamo's `mixamorig:`) is dropped; then lowercase, alphanumerics only,
/// leading zeros of digit runs removed, then [`ALIASES`].
pub fn normalize(name: &str) -> String {
    let name = name.rsplit(':').next().unwrap_or(name);
    let mut out = String::with_capacity(name.len());
    let mut in_digits = false;
    let mut digits_started = false;
    for c in name.chars().flat_map(char::to_lowercase) {
        if c.is_ascii_digit() {
            if !in_digits {
                in_digits = true;
                digits_started = false;
            }
            if c == '0' && !digits_started {
                continue;
            }
            digits_started = true;
            out.push(c);
        } else {
            if in_digits && !digits_started {
                out.push('0');
            }
            in_digits = false;
            if c.is_alphanumeric() {
                out.push(c);
            }
        }
    }
    if in_digits && !digits_started {
        out.push('0');
    }
    for (a, b) in ALIASES {
        if out == a {
            return b.to_string();
        }
    }
    out
}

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

// Names already in `normalize` form (`LowerArm_L`, `lowerarm.l` and `lowerarm_l` are one entry),
// in order of preference.
const ELBOW_L: &[&str] = &[
    "lowerarml",
    "forearml",
    "leftforearm",
    "leftlowerarm",
    "elbowl",
    "leftelbow",
    "lelbow",
];
const WRIST_L: &[&str] = &[
    "handl",
    "lefthand",
    "wristl",
    "leftwrist",
    "lwrist",
    "lhand",
];
const ELBOW_R: &[&str] = &[
    "lowerarmr",
    "forearmr",
    "rightforearm",
    "rightlowerarm",
    "elbowr",
    "rightelbow",
    "relbow",
];
const WRIST_R: &[&str] = &[
    "handr",
    "righthand",
    "wristr",
    "rightwrist",
    "rwrist",
    "rhand",
];

impl HandJoints {
    /// Finds the joints by the common names (`LowerArm_L`/`Hand_L` in the BVH data,
    /// `lowerarm_l`/`hand_l` in the MakeHuman rig, `LeftForeArm`/`LeftHand` in Mixamo-style
    /// rigs, whose `prefix:` is ignored), through [`normalize`].
    pub fn resolve(skeleton: &Skeleton) -> Result<HandJoints, MissingJoint> {
        let keys: Vec<String> = skeleton.names().iter().map(|n| normalize(n)).collect();
        let find = |names: &[&str], what: &'static str| {
            names
                .iter()
                .find_map(|want| keys.iter().position(|k| k == want))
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
    fn names_match_loosely() {
        assert_eq!(normalize("Index1_L"), normalize("index_01_l"));
        assert_eq!(normalize("Hips"), "pelvis");
        assert_eq!(normalize("Shoulder_L"), normalize("clavicle_l"));
        assert_eq!(normalize("spine_10"), "spine10");
        assert_ne!(normalize("Spine"), normalize("spine_02"));
        assert_eq!(normalize("mixamorig:LeftForeArm"), "leftforearm");
        assert_eq!(normalize("LowerArm.L"), normalize("lowerarm_l"));
    }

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
