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
/// leading zeros of digit runs removed ([`key_chars`]), then [`ALIASES`].
pub fn normalize(name: &str) -> String {
    let out: String = key_chars(name).collect();
    for (a, b) in ALIASES {
        if out == a {
            return b.to_string();
        }
    }
    out
}

/// The characters of `name`'s key before [`ALIASES`], without allocating: what [`normalize`]
/// collects, and what [`HandJoints::resolve`] compares (planning resolves the hand joints on
/// every call, so it must not build a string per joint).
pub fn key_chars(name: &str) -> impl Iterator<Item = char> + '_ {
    let name = name.rsplit(':').next().unwrap_or(name);
    KeyChars {
        chars: name.chars().flat_map(char::to_lowercase),
        in_digits: false,
        digits_started: false,
        pending: None,
    }
}

struct KeyChars<I> {
    chars: I,
    /// Inside a run of digits, and whether a non-zero digit of it has been kept.
    in_digits: bool,
    digits_started: bool,
    /// A character to give after the `0` that ended an all-zero run.
    pending: Option<char>,
}

impl<I: Iterator<Item = char>> Iterator for KeyChars<I> {
    type Item = char;

    fn next(&mut self) -> Option<char> {
        loop {
            if let Some(c) = self.pending.take() {
                return Some(c);
            }
            let Some(c) = self.chars.next() else {
                // An all-zero run at the end is one `0`.
                let zero = self.in_digits && !self.digits_started;
                self.in_digits = false;
                return zero.then_some('0');
            };
            if c.is_ascii_digit() {
                if !self.in_digits {
                    self.in_digits = true;
                    self.digits_started = false;
                }
                if c == '0' && !self.digits_started {
                    continue;
                }
                self.digits_started = true;
                return Some(c);
            }
            let zero = self.in_digits && !self.digits_started;
            self.in_digits = false;
            let keep = c.is_alphanumeric();
            if zero {
                if keep {
                    self.pending = Some(c);
                }
                return Some('0');
            }
            if keep {
                return Some(c);
            }
        }
    }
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
        // The candidates are keys already, and no alias maps to or from one of them (a test
        // holds both), so comparing the names' key characters is `normalize` without its string.
        let find = |names: &[&str], what: &'static str| {
            names
                .iter()
                .find_map(|want| {
                    skeleton
                        .names()
                        .iter()
                        .position(|n| key_chars(n).eq(want.chars()))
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
    fn names_match_loosely() {
        assert_eq!(normalize("Index1_L"), normalize("index_01_l"));
        assert_eq!(normalize("Hips"), "pelvis");
        assert_eq!(normalize("Shoulder_L"), normalize("clavicle_l"));
        assert_eq!(normalize("spine_10"), "spine10");
        assert_ne!(normalize("Spine"), normalize("spine_02"));
        assert_eq!(normalize("mixamorig:LeftForeArm"), "leftforearm");
        assert_eq!(normalize("LowerArm.L"), normalize("lowerarm_l"));
        assert_eq!(normalize("a00_b"), "a0b");
        assert_eq!(normalize("x_000"), "x0");
        assert_eq!(normalize("Finger_007x"), "finger7x");
    }

    #[test]
    fn hand_candidates_are_keys_untouched_by_aliases() {
        for c in [ELBOW_L, WRIST_L, ELBOW_R, WRIST_R].concat() {
            assert_eq!(normalize(c), c);
            assert!(ALIASES.iter().all(|(a, b)| *a != c && *b != c), "{c}");
        }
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
