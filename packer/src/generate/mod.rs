//! Sign motion generated from HamNoSys-like descriptions on the avatar rig.
//!
//! [`description`] parses a sign (handshape, location, palm, finger direction, movement, timing);
//! [`handshape`] bends the fingers from a data table; [`ik`] places the wrist by FABRIK with a
//! pole vector and an elbow limit; [`limits`] holds each joint's anatomical range; [`body`] is
//! where the places, the body's volumes and the face's features lie; [`hand_plan`] plans each
//! hand (target, orientation, elbow swivel, clearance of the body and the other hand);
//! [`timeline`] and [`solve`] pose each frame of rest → transition → hold → movement → hold →
//! rest; [`motion`] strings these into a [`crate::source::SourceClip`] the packer compresses like
//! any captured clip; [`nonmanual`] adds a sign's own face, mouth and head gestures to it.

pub mod body;
pub mod description;
pub mod hand_plan;
pub mod handshape;
pub mod ik;
pub mod limits;
pub mod motion;
pub mod nonmanual;
pub mod parts;
pub mod solve;
pub mod timeline;

use glam::{DQuat, DVec3};
use signrt::Skeleton;

pub use description::{
    load_lexicon_extras, load_signs, parse_signs, HandSpec, Hands, LexiconExtras, SignDescription,
};
pub use handshape::{Handshape, HandshapeLibrary};
pub use ik::{fabrik_arm, IkResult};
pub use motion::{generate, generate_entry, generate_parts, generate_spanned};

#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Toml { path: String, message: String },
    #[error("sign {sign:?}: {what}")]
    Sign { sign: String, what: String },
    /// A sign's hand or gesture fields in the sign file at `path`.
    #[error("sign {sign:?}: {path}: {source}")]
    Description {
        sign: String,
        path: String,
        source: description::SignFieldError,
    },
    #[error("handshape {0:?} is not in the handshape library")]
    UnknownHandshape(String),
    /// Several at once (a sign file with several bad signs).
    #[error("{}", .0.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("; "))]
    Many(Vec<GenerateError>),
    #[error(
        "skeleton lacks joint {0:?} (the generator needs the MakeHuman/MPFB2 arm and finger names)"
    )]
    MissingJoint(String),
}

impl GenerateError {
    /// The errors this one stands for: [`GenerateError::Many`]'s list, or itself.
    pub fn into_list(self) -> Vec<GenerateError> {
        match self {
            GenerateError::Many(list) => list,
            e => vec![e],
        }
    }
}

/// Which arm: `Right` is the dominant hand (`*_r` bones, on −X).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Left,
    Right,
}

impl Side {
    /// +1 on the left (+X), −1 on the right.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
    fn suffix(self) -> &'static str {
        match self {
            Side::Left => "_l",
            Side::Right => "_r",
        }
    }
}

/// Finger order everywhere: thumb, index, middle, ring, pinky.
pub const FINGERS: [&str; 5] = ["thumb", "index", "middle", "ring", "pinky"];

/// One arm's joints and the hand frame measured on the rest pose.
#[derive(Clone, Debug)]
pub struct Arm {
    pub clavicle: usize,
    pub upperarm: usize,
    pub lowerarm: usize,
    pub hand: usize,
    /// `[finger][phalanx]`, proximal first.
    pub fingers: [[usize; 3]; 5],
    /// Length of each distal phalanx (the rig has no tip joints): estimated from the middle one.
    pub tip_length: [f64; 5],
    /// In the hand's local frame: toward the fingers (wrist → middle knuckle).
    pub finger_dir_local: DVec3,
    /// In the hand's local frame: out of the palm.
    pub palm_normal_local: DVec3,
    /// In the hand's local frame: the palm centre.
    pub palm_centre_local: DVec3,
}

/// Forward bend of the elbow in [`Rig::idle_rotation`]: a relaxed arm is not locked straight.
pub const IDLE_ELBOW_BEND_RAD: f64 = 0.35;

/// The skeleton in f64, with the joints the generator drives.
#[derive(Clone, Debug)]
pub struct Rig {
    pub parents: Vec<Option<usize>>,
    pub rest_rotation: Vec<DQuat>,
    pub rest_translation: Vec<DVec3>,
    pub spine: Vec<usize>,
    pub neck: usize,
    pub head: usize,
    /// `[Left, Right]`.
    pub arms: [Arm; 2],
}

/// World transforms as (rotation, translation).
pub type World = Vec<(DQuat, DVec3)>;

impl Rig {
    pub fn new(skeleton: &Skeleton) -> Result<Rig, GenerateError> {
        let find = |name: &str| {
            skeleton
                .find(name)
                .ok_or_else(|| GenerateError::MissingJoint(name.to_string()))
        };
        let n = skeleton.len();
        let parents = (0..n).map(|j| skeleton.parent(j)).collect();
        let rest_rotation = skeleton
            .rest()
            .iter()
            .map(|t| {
                let r = t.rotation;
                DQuat::from_xyzw(r.x as f64, r.y as f64, r.z as f64, r.w as f64).normalize()
            })
            .collect();
        let rest_translation = skeleton
            .rest()
            .iter()
            .map(|t| t.translation.as_dvec3())
            .collect();
        let spine = vec![find("spine_01")?, find("spine_02")?, find("spine_03")?];
        let neck = find("neck_01")?;
        let head = find("head")?;
        let mut rig = Rig {
            parents,
            rest_rotation,
            rest_translation,
            spine,
            neck,
            head,
            arms: [Self::placeholder_arm(), Self::placeholder_arm()],
        };
        for side in [Side::Left, Side::Right] {
            let s = side.suffix();
            let mut fingers = [[0usize; 3]; 5];
            for (f, name) in FINGERS.iter().enumerate() {
                for (k, slot) in fingers[f].iter_mut().enumerate() {
                    *slot = find(&format!("{name}_0{}{s}", k + 1))?;
                }
            }
            let mut tip_length = [0.0; 5];
            for f in 0..5 {
                tip_length[f] = 0.85 * rig.rest_translation[fingers[f][2]].length();
            }
            let arm = Arm {
                clavicle: find(&format!("clavicle{s}"))?,
                upperarm: find(&format!("upperarm{s}"))?,
                lowerarm: find(&format!("lowerarm{s}"))?,
                hand: find(&format!("hand{s}"))?,
                fingers,
                tip_length,
                finger_dir_local: DVec3::Y,
                palm_normal_local: DVec3::Z,
                palm_centre_local: DVec3::ZERO,
            };
            rig.arms[side as usize] = arm;
            rig.measure_hand(side);
        }
        Ok(rig)
    }

    /// The pose a sign starts from for every joint it does not drive: the rest pose with both arms
    /// hanging relaxed beside the body (upper arm down, slightly out and forward; elbow bent
    /// [`IDLE_ELBOW_BEND_RAD`] forward) instead of the rig's A-pose, so the hand a one-handed sign
    /// does not use rests at the side rather than sticking out.
    pub fn idle_rotation(&self) -> Vec<DQuat> {
        let mut local = self.rest_rotation.clone();
        for side in [Side::Left, Side::Right] {
            let arm = self.arms[side as usize].clone();
            let sx = if side == Side::Left { 1.0 } else { -1.0 };
            let world = self.fk(&local);
            let (shoulder, elbow) = (world[arm.upperarm].1, world[arm.lowerarm].1);
            let upper_to = DVec3::new(0.18 * sx, -1.0, 0.12).normalize();
            let turn = DQuat::from_rotation_arc((elbow - shoulder).normalize(), upper_to);
            let parent = self.parents[arm.upperarm].map_or(DQuat::IDENTITY, |p| world[p].0);
            local[arm.upperarm] =
                (parent.conjugate() * turn * parent * local[arm.upperarm]).normalize();
            let world = self.fk(&local);
            let (elbow, wrist) = (world[arm.lowerarm].1, world[arm.hand].1);
            let forward = (DVec3::Z - upper_to * DVec3::Z.dot(upper_to)).normalize();
            let fore_to = (upper_to * IDLE_ELBOW_BEND_RAD.cos()
                + forward * IDLE_ELBOW_BEND_RAD.sin())
            .normalize();
            let bend = DQuat::from_rotation_arc((wrist - elbow).normalize(), fore_to);
            let upper = world[arm.upperarm].0;
            local[arm.lowerarm] =
                (upper.conjugate() * bend * upper * local[arm.lowerarm]).normalize();
        }
        local
    }

    fn placeholder_arm() -> Arm {
        Arm {
            clavicle: 0,
            upperarm: 0,
            lowerarm: 0,
            hand: 0,
            fingers: [[0; 3]; 5],
            tip_length: [0.0; 5],
            finger_dir_local: DVec3::Y,
            palm_normal_local: DVec3::Z,
            palm_centre_local: DVec3::ZERO,
        }
    }

    /// The hand frame from the rest pose: finger direction wrist → middle knuckle, palm normal
    /// perpendicular to it and to the knuckle line, signed toward the side the rest fingers curl.
    fn measure_hand(&mut self, side: Side) {
        let world = self.fk(&self.rest_rotation.clone());
        let arm = &self.arms[side as usize];
        let p = |j: usize| world[j].1;
        let wrist = p(arm.hand);
        let knuckles: Vec<DVec3> = (1..5).map(|f| p(arm.fingers[f][0])).collect();
        let knuckle_mean = knuckles.iter().copied().sum::<DVec3>() / 4.0;
        let f_dir = (p(arm.fingers[2][0]) - wrist).normalize();
        let across = (knuckles[0] - knuckles[3]).normalize();
        let mut normal = f_dir.cross(across).normalize();
        // Rest fingers curl slightly toward the palm: the tips sit on the palm side of the line
        // through the proximal phalanges.
        let mut curl = 0.0;
        for f in 1..5 {
            let a = p(arm.fingers[f][0]);
            let b = p(arm.fingers[f][1]);
            let tip = self.tip_in(&world, side, f);
            let d = (b - a).normalize();
            let off = tip - a;
            curl += (off - d * off.dot(d)).dot(normal);
        }
        if curl < 0.0 {
            normal = -normal;
        }
        let inv = world[arm.hand].0.conjugate();
        let centre = wrist + (knuckle_mean - wrist) * 0.55;
        let arm = &mut self.arms[side as usize];
        arm.finger_dir_local = (inv * f_dir).normalize();
        arm.palm_normal_local = (inv * normal).normalize();
        arm.palm_centre_local = inv * (centre - wrist);
    }

    /// Forward kinematics with the rest translations.
    pub fn fk(&self, local_rotation: &[DQuat]) -> World {
        let mut world: World = Vec::with_capacity(self.parents.len());
        for (j, (&r, &t)) in local_rotation
            .iter()
            .zip(&self.rest_translation)
            .enumerate()
            .take(self.parents.len())
        {
            world.push(match self.parents[j] {
                Some(p) => {
                    let (pr, pt) = world[p];
                    (pr * r, pt + pr * t)
                }
                None => (r, t),
            });
        }
        world
    }

    /// The tip of finger `f` (0 thumb … 4 pinky).
    pub fn tip_in(&self, world: &World, side: Side, f: usize) -> DVec3 {
        let arm = &self.arms[side as usize];
        let (r, t) = world[arm.fingers[f][2]];
        t + r * DVec3::new(0.0, arm.tip_length[f], 0.0)
    }

    /// The palm centre in the world.
    pub fn palm_centre(&self, world: &World, side: Side) -> DVec3 {
        let arm = &self.arms[side as usize];
        let (r, t) = world[arm.hand];
        t + r * arm.palm_centre_local
    }

    pub fn arm(&self, side: Side) -> &Arm {
        &self.arms[side as usize]
    }
}

#[cfg(test)]
pub(crate) mod test_rig {
    use super::*;

    pub fn avatar_skeleton() -> Skeleton {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../assets/avatar/mpfb2-body.srav"
        );
        let bytes = std::fs::read(path).expect("committed avatar");
        signrt::Avatar::decode(&bytes)
            .expect("avatar decodes")
            .skeleton
    }

    pub fn rig() -> Rig {
        Rig::new(&avatar_skeleton()).expect("avatar rig has the generator's joints")
    }

    #[test]
    fn idle_arms_hang_beside_the_body() {
        let rig = rig();
        let rest = rig.fk(&rig.rest_rotation);
        let idle = rig.fk(&rig.idle_rotation());
        for side in [Side::Left, Side::Right] {
            let arm = &rig.arms[side as usize];
            let (s, e, w) = (idle[arm.upperarm].1, idle[arm.lowerarm].1, idle[arm.hand].1);
            let upper = (e - s).length();
            // Shoulder and lengths unchanged; the elbow well below the shoulder, the wrist below
            // and a little in front of the elbow, on its own side of the body.
            assert!(s.distance(rest[arm.upperarm].1) < 1e-9);
            assert!((upper - (rest[arm.lowerarm].1 - rest[arm.upperarm].1).length()).abs() < 1e-9);
            assert!(s.y - e.y > 0.9 * upper, "{side:?}: elbow {e} shoulder {s}");
            assert!(w.y < e.y && w.z > e.z, "{side:?}: wrist {w} elbow {e}");
            let sx = if side == Side::Left { 1.0 } else { -1.0 };
            assert!(w.x * sx > 0.1, "{side:?}: wrist {w} crosses the midline");
            // Only the arms move.
            for j in 0..rig.parents.len() {
                if j != arm.upperarm && j != arm.lowerarm {
                    let other = &rig.arms[1 - side as usize];
                    if j != other.upperarm && j != other.lowerarm {
                        assert_eq!(rig.idle_rotation()[j], rig.rest_rotation[j]);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod dictionary_tests {
    use super::body::Body;
    use super::motion::{generate_on, orientation_error};
    use super::test_rig::{avatar_skeleton, rig};
    use super::*;

    fn asset(name: &str) -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../assets/signs")
            .join(name)
    }

    /// Every described entry of the default dictionary, from whichever signs files
    /// `assets/default.toml` names.
    fn default_dictionary() -> crate::dictionary::Dictionary {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/default.toml");
        crate::dictionary::Dictionary::load(&path).unwrap()
    }

    fn default_dictionary_signs() -> Vec<(String, SignDescription)> {
        default_dictionary()
            .entries
            .into_iter()
            .filter_map(|e| e.generated.map(|d| (e.gloss, d)))
            .collect()
    }

    /// One generated entry: its description, its whole clip (rest to rest) and each part's span.
    pub(crate) struct Generated {
        pub name: String,
        pub sign: SignDescription,
        pub clip: crate::source::SourceClip,
        pub spans: Vec<(usize, usize)>,
    }

    impl Generated {
        /// The useful span: the first part's start hold to the last part's end hold.
        pub fn span(&self) -> (usize, usize) {
            (self.spans[0].0, self.spans[self.spans.len() - 1].1)
        }
    }

    /// Every described entry of the default dictionary generated once per test binary, on every
    /// core (the dictionary-wide tests below all walk the same clips; at 2,000 entries each
    /// generating them again would cost minutes).
    pub(crate) fn default_dictionary_generated() -> &'static [Generated] {
        static G: std::sync::OnceLock<Vec<Generated>> = std::sync::OnceLock::new();
        G.get_or_init(|| {
            let signs = default_dictionary_signs();
            let rig = rig();
            let lib = HandshapeLibrary::builtin();
            let next = std::sync::atomic::AtomicUsize::new(0);
            let out = std::sync::Mutex::new(Vec::with_capacity(signs.len()));
            let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
            std::thread::scope(|scope| {
                for _ in 0..threads {
                    scope.spawn(|| loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some((name, sign)) = signs.get(i) else {
                            break;
                        };
                        let (clip, spans) = generate_parts(sign, &rig, &lib, 30.0)
                            .unwrap_or_else(|e| panic!("{name}: {e}"));
                        out.lock().unwrap().push((
                            i,
                            Generated {
                                name: name.clone(),
                                sign: sign.clone(),
                                clip,
                                spans,
                            },
                        ));
                    });
                }
            });
            let mut out = out.into_inner().unwrap();
            out.sort_by_key(|(i, _)| *i);
            out.into_iter().map(|(_, g)| g).collect()
        })
    }

    /// The default dictionary's words made by editing another (`base = ...`), their motion as the
    /// packer builds it (the useful span only).
    fn default_dictionary_edited() -> Vec<(String, crate::source::SourceClip)> {
        let skeleton = avatar_skeleton();
        let edited: Vec<_> = default_dictionary()
            .entries
            .iter()
            .filter(|e| !e.edits.is_empty())
            .map(|e| {
                let (_, clip) = crate::build::load_source(e, Some(&skeleton)).unwrap();
                (e.gloss.clone(), clip)
            })
            .collect();
        assert!(edited.len() >= 2, "the default dictionary's edited words");
        edited
    }

    #[test]
    fn every_default_dictionary_entry_generates_smoothly_on_the_avatar() {
        let skeleton = avatar_skeleton();
        let signs = default_dictionary_signs();
        assert!(signs.len() >= 30 + 11 + 40, "{}", signs.len());
        let rig = rig();
        let world_rest = rig.fk(&rig.rest_rotation);
        let body = Body::new(&rig, &world_rest);
        for (name, sign) in &signs {
            assert!(sign.source.contains("Deaf signers"), "{name}: source");
        }
        let mut problems = Vec::new();
        for g in default_dictionary_generated() {
            assert_eq!(g.clip.rotations[0].len(), skeleton.len());
            problems.extend(motion::tests::clip_problem(&rig, &body, &g.name, &g.clip));
        }
        assert!(
            problems.is_empty(),
            "{} entries:\n{}",
            problems.len(),
            problems.join("\n")
        );
    }

    /// Distance from `p` to the segment `a`–`b`.
    fn to_segment(p: DVec3, a: DVec3, b: DVec3) -> f64 {
        let ab = b - a;
        let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
        p.distance(a + ab * t)
    }

    /// Coarse body capsules against the hand: palm centre and the five fingertips of each hand
    /// on every frame of every entry must stay outside the torso (spine_01 → spine_03, 11 cm),
    /// the neck (neck_01 → head, 6 cm), the head (a 9 cm sphere 7 cm above the head joint) and the
    /// other arm ([`super::body::arm_depth`]: the upper arm 4 cm, the forearm tapering from 4 cm at
    /// the elbow to 2.5 cm at the wrist). Intended contact (touching the chest, chin, cheek) puts a fingertip on the
    /// skin, which these capsules approximate only to a few centimetres: 3 cm of penetration
    /// is allowed for that.
    #[test]
    fn hands_stay_out_of_the_body() {
        const ALLOWANCE_M: f64 = 0.03;
        let rig = rig();
        let lib = HandshapeLibrary::builtin();
        let mut failures = Vec::new();
        let mut check = |name: &str, rotations: &[Vec<DQuat>], first: usize, last: usize| {
            let mut worst = (0.0f64, String::new());
            for (i, frame) in rotations.iter().enumerate() {
                let w = rig.fk(frame);
                let head = w[rig.head].1 + DVec3::new(0.0, 0.07, 0.0);
                for side in [Side::Left, Side::Right] {
                    let other = rig.arm(if side == Side::Left {
                        Side::Right
                    } else {
                        Side::Left
                    });
                    let mut points: Vec<DVec3> = (0..5).map(|f| rig.tip_in(&w, side, f)).collect();
                    points.push(rig.palm_centre(&w, side));
                    for (k, p) in points.into_iter().enumerate() {
                        let depths = [
                            0.11 - to_segment(p, w[rig.spine[0]].1, w[rig.spine[2]].1),
                            0.06 - to_segment(p, w[rig.neck].1, w[rig.head].1),
                            0.09 - p.distance(head),
                            super::body::arm_depth(
                                p,
                                w[other.upperarm].1,
                                w[other.lowerarm].1,
                                w[other.hand].1,
                            ),
                        ];
                        let d = depths.iter().copied().fold(f64::MIN, f64::max);
                        if d > worst.0 {
                            let point = if k < 5 { FINGERS[k] } else { "palm" };
                            let phase = if i < first {
                                "transition in"
                            } else if i > last {
                                "transition out"
                            } else {
                                "sign"
                            };
                            worst = (
                                d,
                                format!(
                                    "{phase}, frame {i} (span {first}..={last} of {}), \
                                     {side:?} {point} {depths:.3?}",
                                    rotations.len()
                                ),
                            );
                        }
                    }
                }
            }
            if worst.0 > ALLOWANCE_M {
                failures.push(format!("{name}: {:.3} m, {}", worst.0, worst.1));
            }
        };
        let _ = &lib;
        for g in default_dictionary_generated() {
            let (first, last) = g.span();
            check(&g.name, &g.clip.rotations, first, last);
        }
        for (name, clip) in default_dictionary_edited() {
            check(&name, &clip.rotations, 0, clip.rotations.len() - 1);
        }
        assert!(
            failures.is_empty(),
            "{} entries go more than {ALLOWANCE_M} m into the body \
             [torso, neck, head, other arm]:\n{}",
            failures.len(),
            failures.join("\n")
        );
    }

    /// Every arm and hand joint of every frame of every entry within the anatomical limits of
    /// [`limits`] (elbow, wrist, fingers, thumb), measured on the rig's rest pose. All violations
    /// are reported: entry, frame, joint and the worst angle past its limit.
    #[test]
    fn every_default_dictionary_entry_keeps_its_joints_within_the_limits() {
        let rig = rig();
        let lib = HandshapeLibrary::builtin();
        let joints = [
            limits::limited_joints(&rig, Side::Left),
            limits::limited_joints(&rig, Side::Right),
        ];
        let mut failures = Vec::new();
        let mut check = |name: &str, rotations: &[Vec<DQuat>]| {
            let mut worst = (1e-6, String::new());
            for (i, frame) in rotations.iter().enumerate() {
                for (side, js) in [Side::Left, Side::Right].iter().zip(&joints) {
                    for j in js {
                        let m = j.measure(&rig, frame[j.joint]);
                        let l = &j.limits;
                        let past = |v: f64, r: limits::Range| (r.lo - v).max(v - r.hi);
                        let over = past(m.flexion, l.flexion)
                            .max(past(m.deviation, l.deviation))
                            .max(past(m.twist, l.twist));
                        if over > worst.0 {
                            worst = (
                                over,
                                format!(
                                    "frame {i}, {side:?} {} (joint {}): {m:.1?}",
                                    l.name, j.joint
                                ),
                            );
                        }
                    }
                }
            }
            if !worst.1.is_empty() {
                failures.push(format!("{name}: {:.1}° past, {}", worst.0, worst.1));
            }
        };
        let _ = &lib;
        for g in default_dictionary_generated() {
            check(&g.name, &g.clip.rotations);
        }
        for (name, clip) in default_dictionary_edited() {
            check(&name, &clip.rotations);
        }
        assert!(
            failures.is_empty(),
            "{} entries go past a joint limit:\n{}",
            failures.len(),
            failures.join("\n")
        );
    }

    /// Sorted values' `q` quantile (nearest rank).
    fn quantile(sorted: &[f64], q: f64) -> f64 {
        let k = ((sorted.len() as f64 * q).ceil() as usize).clamp(1, sorted.len());
        sorted[k - 1]
    }

    /// How well the generated hands match their described orientation, over every entry of the
    /// default dictionary, at the first frame of the start hold and the last of the end hold (each
    /// entry counts its worse hand). Prints the distribution and every entry more than 30° off;
    /// asserts the bounds the generator reaches, so a regression fails.
    #[test]
    fn hands_take_their_described_orientation_at_the_holds() {
        let rig = rig();
        let lib = HandshapeLibrary::builtin();
        let mut start = Vec::new();
        let mut end = Vec::new();
        let _ = &lib;
        for g in default_dictionary_generated() {
            // Each part's holds: its start against the part's description, its end likewise
            // (turned to its end orientation where the hand turns).
            for (part, &(first, last)) in g.sign.parts().into_iter().zip(&g.spans) {
                let mut hands = vec![(Side::Right, &part.dominant)];
                if let Some(nd) = &part.nondominant {
                    hands.push((Side::Left, nd));
                }
                let worst = |frame: usize, at_end: bool| {
                    hands
                        .iter()
                        .map(|&(side, spec)| {
                            let spec = match (spec.end_orientation, at_end) {
                                (Some((palm, direction)), true) => HandSpec {
                                    palm,
                                    direction,
                                    ..spec.clone()
                                },
                                _ => spec.clone(),
                            };
                            (
                                orientation_error(&rig, &g.clip.rotations[frame], side, &spec),
                                side,
                            )
                        })
                        .fold((0.0, Side::Right), |a, b| if b.0 > a.0 { b } else { a })
                };
                start.push((worst(first, false), g.name.clone()));
                end.push((worst(last, true), g.name.clone()));
            }
        }
        let mut report = Vec::new();
        let mut stats = Vec::new();
        for (what, errs) in [("start hold", &start), ("end hold", &end)] {
            let mut sorted: Vec<f64> = errs.iter().map(|e| e.0 .0).collect();
            sorted.sort_by(f64::total_cmp);
            let (median, p90, max) = (
                quantile(&sorted, 0.5),
                quantile(&sorted, 0.9),
                sorted[sorted.len() - 1],
            );
            let over: Vec<String> = errs
                .iter()
                .filter(|e| e.0 .0 > 30.0)
                .map(|((e, side), name)| format!("{name} ({side:?} {e:.0}°)"))
                .collect();
            report.push(format!(
                "{what}: {} entries, median {median:.1}°, p90 {p90:.1}°, max {max:.1}°, \
                 {} over 30°: {}",
                sorted.len(),
                over.len(),
                over.join(", ")
            ));
            stats.push((median, p90, max, over.len()));
        }
        println!(
            "hand orientation against the description:\n{}",
            report.join("\n")
        );
        assert!(start.len() >= 3000, "{}", start.len());
        // Issue #10 trades orientation for posture: the elbow stays low and the orientation
        // gives way where a natural arm cannot turn the hand as described (before it, the elbow
        // was swivelled up to 120° for a few degrees of palm direction: start median 1.7°, p90
        // 26.2°, max 71°, 40 over 30°, with 13 % of the entries lifting an elbow above the
        // shoulder). The median (≤ 10°) is held. Its p90 (≤ 35°) is not reached: what
        // remains above it are descriptions a low elbow cannot meet (fingers down with the palm
        // in, flat hands against the chest with the fingers up, an index pointing out from the
        // forehead or the mouth, which would put the hand in the head and is tilted out of it),
        // held here at what the posture-first arm reaches so that it does not get worse.
        //
        // Issue #22 replaced the 579 composed entries by 2,203 that follow the national
        // dictionary, measured per part (3,067 parts). The composed ones stood at start p90
        // 40.5°, max 115°, 14.9 % over 30°; end p90 42.5°, max 125°, 21.9 % over 30°. The
        // dictionary's descriptions ask more of the wrist (hands turned over on the other palm,
        // fingers pointing back at the body): start p90 42.0°, max 96.3°, 17.6 % over 30°; end
        // p90 46.4°, max 132.6° (复习's hand turned over on the other palm), 20.9 % over 30°.
        // Held there, as shares of the parts measured, so that the dictionary's growth is not
        // mistaken for a regression and a real one still fails.
        for ((what, (median, p90, max, over)), (p90_bound, max_bound, over_share_bound)) in
            ["start hold", "end hold"]
                .iter()
                .zip(&stats)
                .zip([(42.5, 100.0, 0.18), (47.0, 135.0, 0.215)])
        {
            assert!(
                *median <= 10.0,
                "{what}: median {median:.1}° (issue #10: at most 10°)"
            );
            assert!(*p90 <= p90_bound, "{what}: p90 {p90:.1}°");
            assert!(*max <= max_bound, "{what}: max {max:.1}°");
            let share = *over as f64 / start.len() as f64;
            assert!(
                share <= over_share_bound,
                "{what}: {over} parts over 30° ({:.1} %)",
                share * 100.0
            );
        }
    }

    #[test]
    fn every_csl_entry_generates_without_error() {
        let skeleton = avatar_skeleton();
        for (name, sign) in load_signs(&asset("csl.toml")).unwrap() {
            generate(&sign, &skeleton, 30.0).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }

    #[test]
    fn every_letter_pose_differs_from_every_other() {
        let rig = rig();
        let lib = HandshapeLibrary::builtin();
        let signs = load_signs(&asset("csl.toml")).unwrap();
        let letters: Vec<_> = signs
            .iter()
            .filter(|(n, _)| n.chars().all(|c| c.is_ascii_uppercase()))
            .collect();
        assert_eq!(letters.len(), 30);
        let poses: Vec<(&String, Vec<DVec3>, DQuat)> = letters
            .iter()
            .map(|(n, s)| {
                let clip = generate_on(s, &rig, &lib, 30.0).unwrap();
                let hold = motion::tests::clip_hold_frame(s, 30.0, &rig, &lib);
                let world = rig.fk(&clip.rotations[hold]);
                let tips = (0..5).map(|f| rig.tip_in(&world, Side::Right, f)).collect();
                (n, tips, world[rig.arm(Side::Right).hand].0)
            })
            .collect();
        for (i, (a, ta, qa)) in poses.iter().enumerate() {
            for (b, tb, qb) in &poses[i + 1..] {
                let tip = ta
                    .iter()
                    .zip(tb)
                    .map(|(p, q)| p.distance(*q))
                    .fold(0.0, f64::max);
                let turn = qa.angle_between(*qb).to_degrees();
                assert!(
                    tip > 0.01 || turn > 10.0,
                    "letters {a} and {b}: {tip} m, {turn}°"
                );
            }
        }
    }

    #[test]
    fn lexicon_extras_load() {
        let lex = load_lexicon_extras(&asset("lexicon.toml")).unwrap();
        assert!(lex.function_words.iter().any(|w| w == "的"));
        assert!(lex.synonyms.iter().any(|(a, b)| a == "您好" && b == "你好"));
    }
}
