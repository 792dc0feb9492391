//! Grammar on the face and head: the non-manual layer over the manual signs.
//!
//! Two parts here and one beside, each used on its own:
//! - **Shapes** ([`face_shape`], [`head_angles`]): what a brow raise, a mouth gesture, a nod or a
//!   head shake is, as face-channel weights ([`crate::face`] order) and head angles. Defined once,
//!   here: the planner's layer uses them, and the packer writes the same shapes into the clips of
//!   signs whose description names a face, mouth or head gesture.
//! - **Rules** ([`crate::grammar`], a module of their own): where in a message each marker is
//!   held.
//! - **Layer** ([`apply`]): at time `t`, the spans' face weights and head rotations on top of the
//!   sampled manual pose, with onset and offset ramps of [`RAMP_S`]. It touches only the face and
//!   the neck and head joints ([`BodyJoints`]), so the arms are the same with and without it.
//!   Allocates nothing.

use glam::{Quat, Vec3};

use crate::face::FaceWeights;
use crate::skeleton::{Skeleton, Transform, MAX_JOINTS};

/// Onset and offset of a span: the marker rises over its first `RAMP_S` seconds and falls over
/// its last (less when the span is shorter than two ramps).
pub const RAMP_S: f32 = 0.15;

/// A non-manual marker the planner places over a span of the timeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum NonManualKind {
    /// Raised brows (yes/no questions).
    BrowsUp,
    /// Lowered, drawn-together brows (wh-questions).
    BrowsDown,
    /// The head tilted forward (yes/no questions).
    HeadForward,
    /// Side-to-side head shake (negation).
    HeadShake,
    /// Nod (affirmation).
    HeadNod,
}

impl NonManualKind {
    pub const ALL: [NonManualKind; 5] = [
        NonManualKind::BrowsUp,
        NonManualKind::BrowsDown,
        NonManualKind::HeadForward,
        NonManualKind::HeadShake,
        NonManualKind::HeadNod,
    ];

    /// The name in the plan JSON (`"kind"`) and the text table.
    pub fn name(self) -> &'static str {
        match self {
            NonManualKind::BrowsUp => "brows-up",
            NonManualKind::BrowsDown => "brows-down",
            NonManualKind::HeadForward => "head-forward",
            NonManualKind::HeadShake => "head-shake",
            NonManualKind::HeadNod => "head-nod",
        }
    }

    /// The face shape it raises, if any.
    fn face(self) -> Option<&'static [(usize, f32)]> {
        match self {
            NonManualKind::BrowsUp => face_shape("brows-up"),
            NonManualKind::BrowsDown => face_shape("brows-down"),
            // The eyes stay on the person asked while the head tilts forward.
            NonManualKind::HeadForward => Some(&GAZE_UP),
            _ => None,
        }
    }

    /// The head motion it makes, if any.
    fn head(self) -> Option<HeadMotion> {
        match self {
            NonManualKind::HeadForward => Some(HeadMotion::Forward),
            NonManualKind::HeadShake => Some(HeadMotion::Shake),
            NonManualKind::HeadNod => Some(HeadMotion::Nod),
            _ => None,
        }
    }
}

/// One marker held from `start` for `dur` seconds of the plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NonManualSpan {
    pub kind: NonManualKind,
    pub start: f32,
    pub dur: f32,
}

impl NonManualSpan {
    pub fn end(&self) -> f32 {
        self.start + self.dur
    }
}

// ---------------------------------------------------------------------------------------------
// Shapes

/// The channel index of an ARKit name, at compile time (a typo does not build).
const fn ch(name: &str) -> usize {
    crate::face::face_channel_index(name)
}

/// Face expressions (`face = "…"` in a sign description; the first two are also the planner's
/// question markers), as channel weights.
pub const FACE_EXPRESSIONS: [(&str, &[(usize, f32)]); 8] = [
    (
        "brows-up",
        &[
            (ch("browInnerUp"), 0.8),
            (ch("browOuterUpLeft"), 0.7),
            (ch("browOuterUpRight"), 0.7),
            (ch("eyeWideLeft"), 0.25),
            (ch("eyeWideRight"), 0.25),
        ],
    ),
    (
        "brows-down",
        &[
            (ch("browDownLeft"), 0.8),
            (ch("browDownRight"), 0.8),
            (ch("eyeSquintLeft"), 0.3),
            (ch("eyeSquintRight"), 0.3),
        ],
    ),
    (
        "smile",
        &[
            (ch("mouthSmileLeft"), 0.7),
            (ch("mouthSmileRight"), 0.7),
            (ch("cheekSquintLeft"), 0.35),
            (ch("cheekSquintRight"), 0.35),
        ],
    ),
    (
        "frown",
        &[
            (ch("mouthFrownLeft"), 0.6),
            (ch("mouthFrownRight"), 0.6),
            (ch("browInnerUp"), 0.35),
            (ch("browDownLeft"), 0.35),
            (ch("browDownRight"), 0.35),
        ],
    ),
    (
        "squint",
        &[(ch("eyeSquintLeft"), 0.6), (ch("eyeSquintRight"), 0.6)],
    ),
    (
        "wide-eyes",
        &[
            (ch("eyeWideLeft"), 0.7),
            (ch("eyeWideRight"), 0.7),
            (ch("browInnerUp"), 0.4),
        ],
    ),
    // The national dictionary's 面露思考的表情 (thinking): brows drawn a little together, eyes
    // narrowed and turned up, lips pressed.
    (
        "thinking",
        &[
            (ch("browDownLeft"), 0.4),
            (ch("browDownRight"), 0.4),
            (ch("eyeSquintLeft"), 0.35),
            (ch("eyeSquintRight"), 0.35),
            (ch("eyeLookUpLeft"), 0.3),
            (ch("eyeLookUpRight"), 0.3),
            (ch("mouthPressLeft"), 0.35),
            (ch("mouthPressRight"), 0.35),
        ],
    ),
    // 面露难受／痛苦／悲伤的表情 (distress, sorrow): inner brows up, the mouth's corners down.
    (
        "sad",
        &[
            (ch("browInnerUp"), 0.7),
            (ch("mouthFrownLeft"), 0.5),
            (ch("mouthFrownRight"), 0.5),
            (ch("eyeSquintLeft"), 0.2),
            (ch("eyeSquintRight"), 0.2),
        ],
    ),
];

/// The eyes turned up by about the head's forward tilt, so the gaze stays level.
const GAZE_UP: [(usize, f32); 2] = [(ch("eyeLookUpLeft"), 0.3), (ch("eyeLookUpRight"), 0.3)];

/// Mouth gestures (`mouth = "…"` in a sign description), as channel weights.
pub const MOUTH_SHAPES: [(&str, &[(usize, f32)]); 7] = [
    ("open", &[(ch("jawOpen"), 0.45)]),
    (
        "pursed",
        &[(ch("mouthPucker"), 0.8), (ch("mouthFunnel"), 0.2)],
    ),
    (
        "closed",
        &[
            (ch("mouthPressLeft"), 0.5),
            (ch("mouthPressRight"), 0.5),
            (ch("mouthRollLower"), 0.2),
        ],
    ),
    ("puffed", &[(ch("cheekPuff"), 0.8), (ch("mouthClose"), 0.3)]),
    ("o", &[(ch("mouthFunnel"), 0.7), (ch("jawOpen"), 0.2)]),
    ("tongue", &[(ch("tongueOut"), 0.7), (ch("jawOpen"), 0.25)]),
    (
        "stretched",
        &[
            (ch("mouthStretchLeft"), 0.5),
            (ch("mouthStretchRight"), 0.5),
        ],
    ),
];

/// The channel weights of a face expression or mouth gesture by name.
pub fn face_shape(name: &str) -> Option<&'static [(usize, f32)]> {
    FACE_EXPRESSIONS
        .iter()
        .chain(MOUTH_SHAPES.iter())
        .find(|(n, _)| *n == name)
        .map(|(_, s)| *s)
}

/// A movement of the head (`head = "…"` in a sign description, and the planner's head markers).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeadMotion {
    /// Tilted forward and held.
    Forward,
    /// Nods: the head dips and comes back, [`NOD_HZ`] times a second (at least once).
    Nod,
    /// Shakes side to side, [`SHAKE_HZ`] cycles a second (at least one).
    Shake,
    /// Leaned to one side and held (头微偏: toward the dominant hand's side).
    Tilt,
    /// Tipped back and held (头后仰, 抬头).
    Back,
}

impl HeadMotion {
    pub const NAMES: [(&'static str, HeadMotion); 5] = [
        ("forward", HeadMotion::Forward),
        ("nod", HeadMotion::Nod),
        ("shake", HeadMotion::Shake),
        ("tilt", HeadMotion::Tilt),
        ("back", HeadMotion::Back),
    ];

    pub fn from_name(name: &str) -> Option<HeadMotion> {
        Self::NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, m)| *m)
    }
}

/// Forward tilt of [`HeadMotion::Forward`], radians (neck and head together).
pub const HEAD_FORWARD_RAD: f32 = 9.0 * core::f32::consts::PI / 180.0;
/// Sideways lean of [`HeadMotion::Tilt`], radians.
pub const HEAD_TILT_RAD: f32 = 10.0 * core::f32::consts::PI / 180.0;
/// Depth of a nod, radians.
pub const NOD_RAD: f32 = 12.0 * core::f32::consts::PI / 180.0;
pub const NOD_HZ: f32 = 2.0;
/// Half-width of a head shake (each side), radians.
pub const SHAKE_RAD: f32 = 12.0 * core::f32::consts::PI / 180.0;
pub const SHAKE_HZ: f32 = 2.0;
/// Share of a head angle turned at the neck; the head joint turns the rest.
pub const NECK_SHARE: f32 = 0.4;

/// The head's angles `[pitch (forward +), yaw (to the signer's left +), roll]` in radians, `u`
/// seconds into a motion lasting `dur`, onset and offset ramps included. Whole nods and shake
/// cycles fill the span, so each ends where it began.
pub fn head_angles(motion: HeadMotion, u: f32, dur: f32) -> [f32; 3] {
    let env = envelope(u, dur);
    if env == 0.0 {
        return [0.0; 3];
    }
    let cycles = |hz: f32| (dur * hz).round().max(1.0);
    let phase = |hz: f32| core::f32::consts::TAU * cycles(hz) * (u / dur.max(1e-6));
    match motion {
        HeadMotion::Forward => [HEAD_FORWARD_RAD * env, 0.0, 0.0],
        HeadMotion::Nod => [NOD_RAD * 0.5 * (1.0 - phase(NOD_HZ).cos()) * env, 0.0, 0.0],
        HeadMotion::Shake => [0.0, SHAKE_RAD * phase(SHAKE_HZ).sin() * env, 0.0],
        // Roll toward the signer's right (the dominant side): negative about the forward axis.
        HeadMotion::Tilt => [0.0, 0.0, -HEAD_TILT_RAD * env],
        HeadMotion::Back => [-HEAD_FORWARD_RAD * env, 0.0, 0.0],
    }
}

/// 0 … 1 over a span of `dur` seconds at `u` seconds into it: smoothstep up over the first
/// [`RAMP_S`], held, down over the last (ramps shortened to half the span when it is shorter).
pub fn envelope(u: f32, dur: f32) -> f32 {
    if !(u > 0.0 && u < dur) {
        return 0.0;
    }
    let ramp = RAMP_S.min(dur * 0.5);
    let x = (u / ramp).min((dur - u) / ramp).min(1.0);
    x * x * (3.0 - 2.0 * x)
}

// ---------------------------------------------------------------------------------------------
// Layer

/// A joint the layers turn, with the body's axes (X to the signer's left, Y up, Z forward) in its
/// parent's frame at rest, so that "pitch forward" is the same motion on any rig.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayerJoint {
    pub index: usize,
    axes: [Vec3; 3],
}

impl LayerJoint {
    fn new(skeleton: &Skeleton, rest_world: &[Transform], index: usize) -> LayerJoint {
        let parent = skeleton
            .parent(index)
            .map_or(Quat::IDENTITY, |p| rest_world[p].rotation);
        let inv = parent.conjugate();
        LayerJoint {
            index,
            axes: [inv * Vec3::X, inv * Vec3::Y, inv * Vec3::Z],
        }
    }

    /// Turns the joint by `angles` (pitch about the body's X, yaw about Y, roll about Z,
    /// radians) on top of its local rotation.
    #[inline]
    pub fn turn(&self, local: &mut [Transform], angles: [f32; 3]) {
        if angles == [0.0; 3] {
            return;
        }
        let q = Quat::from_axis_angle(self.axes[1], angles[1])
            * Quat::from_axis_angle(self.axes[0], angles[0])
            * Quat::from_axis_angle(self.axes[2], angles[2]);
        let l = &mut local[self.index];
        l.rotation = (q * l.rotation).normalize();
    }
}

/// The trunk, neck and head joints of a skeleton, found by name (`spine_01`…`spine_03`, `neck_01`,
/// `head` on the MakeHuman rig; `Spine`, `Chest`, `Neck`, `Head` on BVH rigs), through the
/// one joint-name matcher ([`crate::joints::normalize`]). Missing joints are `None`: their layers do nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyJoints {
    /// Lower to upper spine.
    pub spine: [Option<LayerJoint>; 3],
    pub neck: Option<LayerJoint>,
    pub head: Option<LayerJoint>,
}

impl BodyJoints {
    pub fn resolve(skeleton: &Skeleton) -> BodyJoints {
        let n = skeleton.len();
        let mut rest_world = [Transform::IDENTITY; MAX_JOINTS];
        skeleton.rest_world(&mut rest_world[..n]);
        let find = |want: &str| {
            skeleton
                .names()
                .iter()
                .position(|name| crate::joints::normalize(name) == want)
                .map(|j| LayerJoint::new(skeleton, &rest_world[..n], j))
        };
        BodyJoints {
            spine: [find("spine1"), find("spine2"), find("spine3")],
            neck: find("neck1"),
            head: find("head"),
        }
    }

    /// Turns the head by `angles`, [`NECK_SHARE`] of it at the neck (all of it at whichever of
    /// the two the rig has).
    pub fn turn_head(&self, local: &mut [Transform], angles: [f32; 3]) {
        match (self.neck, self.head) {
            (Some(n), Some(h)) => {
                n.turn(local, angles.map(|a| a * NECK_SHARE));
                h.turn(local, angles.map(|a| a * (1.0 - NECK_SHARE)));
            }
            (Some(j), None) | (None, Some(j)) => j.turn(local, angles),
            (None, None) => {}
        }
    }
}

/// Raises `face` to at least `weight ×` each channel of `shape` (a layer never lowers what the
/// sign's own face does).
#[inline]
pub fn raise_face(face: &mut FaceWeights, shape: &[(usize, f32)], weight: f32) {
    for &(c, w) in shape {
        face[c] = face[c].max(w * weight);
    }
}

/// The non-manual layer at `t` seconds of the plan: the spans' face shapes raised into `face` and
/// their head angles added at the neck and head of `local`. Spans are sorted by start (as
/// [`crate::grammar::grammar_spans`] makes them). Allocates nothing.
pub fn apply(
    spans: &[NonManualSpan],
    t: f32,
    body: &BodyJoints,
    local: &mut [Transform],
    face: &mut FaceWeights,
) {
    let mut angles = [0.0f32; 3];
    for s in spans {
        if s.start >= t {
            break;
        }
        let u = t - s.start;
        if u >= s.dur {
            continue;
        }
        if let Some(shape) = s.kind.face() {
            raise_face(face, shape, envelope(u, s.dur));
        }
        if let Some(m) = s.kind.head() {
            let a = head_angles(m, u, s.dur);
            for k in 0..3 {
                angles[k] += a[k];
            }
        }
    }
    body.turn_head(local, angles);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::FACE_CHANNELS;

    #[test]
    fn shapes_name_real_channels_and_stay_in_range() {
        for (name, shape) in FACE_EXPRESSIONS.iter().chain(MOUTH_SHAPES.iter()) {
            assert!(face_shape(name).is_some());
            assert!(!shape.is_empty(), "{name}");
            for &(c, w) in *shape {
                assert!(c < FACE_CHANNELS && w > 0.0 && w <= 1.0, "{name}");
            }
        }
        assert_eq!(ch("jawOpen"), crate::face::face_channel("jawOpen").unwrap());
        assert_eq!(face_shape("brows-up").unwrap()[0].0, 2);
        assert!(face_shape("grin").is_none());
    }

    #[test]
    fn envelope_ramps_in_and_out() {
        assert_eq!(envelope(0.0, 1.0), 0.0);
        assert_eq!(envelope(1.0, 1.0), 0.0);
        assert_eq!(envelope(-0.1, 1.0), 0.0);
        assert!((envelope(RAMP_S / 2.0, 1.0) - 0.5).abs() < 1e-6);
        assert_eq!(envelope(0.5, 1.0), 1.0);
        assert!((envelope(1.0 - RAMP_S / 2.0, 1.0) - 0.5).abs() < 1e-6);
        // A span shorter than two ramps peaks at its middle.
        assert_eq!(envelope(0.1, 0.2), 1.0);
        assert!(envelope(0.05, 0.2) < 1.0);
        assert_eq!(envelope(0.5, f32::NAN), 0.0);
    }

    #[test]
    fn nods_and_shakes_are_whole_and_bounded() {
        for dur in [0.3f32, 0.7, 1.0, 2.3] {
            let (mut max_pitch, mut max_yaw, mut min_yaw) = (0.0f32, 0.0f32, 0.0f32);
            for k in 0..=1000 {
                let u = dur * k as f32 / 1000.0;
                let nod = head_angles(HeadMotion::Nod, u, dur);
                let shake = head_angles(HeadMotion::Shake, u, dur);
                assert!(nod[0] >= 0.0 && nod[0] <= NOD_RAD + 1e-6);
                max_pitch = max_pitch.max(nod[0]);
                max_yaw = max_yaw.max(shake[1]);
                min_yaw = min_yaw.min(shake[1]);
            }
            assert!(max_pitch > 0.5 * NOD_RAD, "{dur}: the head dips");
            assert!(
                max_yaw > 0.3 * SHAKE_RAD && min_yaw < -0.3 * SHAKE_RAD,
                "{dur}: both sides"
            );
            for m in [HeadMotion::Nod, HeadMotion::Shake, HeadMotion::Forward] {
                assert_eq!(head_angles(m, 0.0, dur), [0.0; 3]);
                assert_eq!(head_angles(m, dur, dur), [0.0; 3]);
            }
        }
        assert_eq!(HeadMotion::from_name("nod"), Some(HeadMotion::Nod));
        assert_eq!(HeadMotion::from_name("bow"), None);
    }
}
