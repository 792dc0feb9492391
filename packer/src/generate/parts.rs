//! Signs in parts (a compound: 医院 is the sign for 医生, then a roof): each part is generated
//! as a sign of its own ([`super::motion`]) and the parts are joined in one clip, the end hold of
//! one followed by a transition to the start hold of the next.
//!
//! The transition between two parts is the planner's between two words
//! ([`signrt::plan`]: its length from the elbows' and wrists' travel by the reference method's
//! distance, each joint's rotation SLERPed and eased by smoothstep), made longer where a joint
//! would otherwise turn more than [`MAX_PART_STEP_RAD`] in one frame, every arm joint kept in its
//! anatomical range ([`super::limits`]: a SLERP between two poses in range can leave the wrist's).
//! The face blends linearly across it.

use glam::{DQuat, DVec3, Vec3};
use signrt::face::{FaceWeights, NEUTRAL_FACE};
use signrt::plan::{
    transition_distance_cm, transition_frames, MAX_TRANSITION_FRAMES, TRANSITION_FPS,
};

use super::{Rig, Side};
use crate::source::SourceClip;

/// The most a joint turns between two frames of a transition between parts (radians): below
/// the generator's soundness bound with a margin for smoothstep's peak.
pub const MAX_PART_STEP_RAD: f64 = 0.2;

/// The elbows' and wrists' positions in [`signrt::plan::HandJoints::positions`]' order (left
/// elbow, left wrist, right elbow, right wrist), for the transition rule.
fn hand_joints(rig: &Rig, pose: &[DQuat]) -> [Vec3; 4] {
    let world = rig.fk(pose);
    let p = |j: usize| world[j].1.as_vec3();
    let (l, r) = (rig.arm(Side::Left), rig.arm(Side::Right));
    [p(l.lowerarm), p(l.hand), p(r.lowerarm), p(r.hand)]
}

/// Frames inserted between the pose `a` (a part's end hold) and `b` (the next part's start
/// hold) at `fps`.
pub fn transition_between(rig: &Rig, a: &[DQuat], b: &[DQuat], fps: f64) -> usize {
    let d = transition_distance_cm(&hand_joints(rig, a), &hand_joints(rig, b));
    let by_travel =
        (transition_frames(d, MAX_TRANSITION_FRAMES) as f64 * fps / TRANSITION_FPS as f64).round();
    let largest = a
        .iter()
        .zip(b)
        .map(|(x, y)| x.angle_between(*y))
        .fold(0.0, f64::max);
    // Smoothstep's steepest slope is 1.5 times its mean.
    let by_step = (1.5 * largest / MAX_PART_STEP_RAD).ceil() - 1.0;
    by_travel.max(by_step).max(0.0) as usize
}

fn smoothstep(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Joins the parts' clips, each with its useful span `(first, last)`: the first part from its
/// first frame to its end hold, each later part from its start hold, the last one to its last
/// frame, with a transition between each end hold and the next start hold. Returns the clip and
/// each part's span in it.
pub fn join_parts(
    rig: &Rig,
    parts: Vec<(SourceClip, (usize, usize))>,
) -> (SourceClip, Vec<(usize, usize)>) {
    let n = parts.len();
    assert!(n > 0, "a sign has at least one part");
    let frame_time = parts[0].0.frame_time;
    let fps = 1.0 / frame_time;
    let with_face = parts.iter().any(|(c, _)| c.face.is_some());
    let limits = [
        super::limits::limited_joints(rig, Side::Left),
        super::limits::limited_joints(rig, Side::Right),
    ];
    let mut out = SourceClip {
        frame_time,
        rotations: Vec::new(),
        translations: Vec::new(),
        rotation_dofs: Vec::new(),
        translation_channels: parts[0].0.translation_channels.clone(),
        face: with_face.then(Vec::new),
    };
    let mut spans = Vec::with_capacity(n);
    for (k, (clip, (first, last))) in parts.into_iter().enumerate() {
        let from = if k == 0 { 0 } else { first };
        let to = if k + 1 == n {
            clip.frame_count() - 1
        } else {
            last
        };
        let face_of =
            |f: usize| -> FaceWeights { clip.face.as_ref().map_or(NEUTRAL_FACE, |faces| faces[f]) };
        if k > 0 {
            let a = out.rotations.last().expect("the first part is in").clone();
            let b = &clip.rotations[first];
            let inserted = transition_between(rig, &a, b, fps);
            let face_a = out.face.as_ref().and_then(|f| f.last().copied());
            let trans_a = out.translations.last().expect("as rotations").clone();
            for i in 1..=inserted {
                let t = smoothstep(i as f64 / (inserted + 1) as f64);
                let mut pose: Vec<DQuat> = a
                    .iter()
                    .zip(b)
                    .map(|(x, y)| {
                        let y = if x.dot(*y) < 0.0 { -*y } else { *y };
                        x.slerp(y, t).normalize()
                    })
                    .collect();
                for joints in &limits {
                    super::limits::clamp_arm(rig, joints, &mut pose);
                }
                keep_continuous(&out.rotations, &mut pose);
                out.rotations.push(pose);
                out.translations.push(
                    trans_a
                        .iter()
                        .zip(&clip.translations[first])
                        .map(|(x, y): (&DVec3, &DVec3)| x.lerp(*y, t))
                        .collect(),
                );
                out.rotation_dofs.push(Vec::new());
                if let (Some(faces), Some(fa)) = (out.face.as_mut(), face_a) {
                    let fb = face_of(first);
                    let mut w = fa;
                    for (c, v) in w.iter_mut().enumerate() {
                        *v += (fb[c] - *v) * t as f32;
                    }
                    faces.push(w);
                }
            }
        }
        let start = out.rotations.len();
        for f in from..=to {
            let mut pose = clip.rotations[f].clone();
            keep_continuous(&out.rotations, &mut pose);
            out.rotations.push(pose);
            out.translations.push(clip.translations[f].clone());
            out.rotation_dofs
                .push(clip.rotation_dofs.get(f).cloned().unwrap_or_default());
            if let Some(faces) = out.face.as_mut() {
                faces.push(face_of(f));
            }
        }
        spans.push((start + (first - from), start + (to.min(last) - from)));
    }
    (out, spans)
}

/// Each rotation on the same hemisphere as the previous frame's (the tracks stay sign-continuous,
/// as the generator and the importers keep them).
fn keep_continuous(before: &[Vec<DQuat>], pose: &mut [DQuat]) {
    if let Some(prev) = before.last() {
        for (q, p) in pose.iter_mut().zip(prev) {
            if q.dot(*p) < 0.0 {
                *q = -*q;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::description::parse_signs;
    use super::super::motion::generate_spanned;
    use super::super::test_rig::rig;
    use super::super::HandshapeLibrary;
    use super::*;

    const SIGNS: &str = r#"
[signs.a]
source = "test"
handshape = "finger2"
location = "forehead touch"
contact = "index"
palm = "left"
direction = "up"
movement = "straight down small"

[signs.b]
source = "test"
[[signs.b.part]]
sign = "a"
[[signs.b.part]]
hands = "symmetric"
handshape = "flat"
location = "neutral-high"
palm = "down-right"
direction = "out-left"
movement = "straight down-left small"
duration = 0.5
"#;

    /// A compound plays its parts in order: the first part's frames unchanged up to its end
    /// hold, a transition with no joint turning more than the bound in a frame, then the second
    /// part's frames from its start hold, unchanged.
    #[test]
    fn parts_are_joined_in_order_with_a_bounded_transition() {
        let rig = rig();
        let lib = HandshapeLibrary::builtin();
        let signs = parse_signs(SIGNS, "t").unwrap();
        let (a, b) = (&signs[0].1, &signs[1].1);
        assert_eq!(b.part_count(), 2);
        assert_eq!(b.dominant, a.dominant);
        let (clip_a, span_a) = generate_spanned(a, &rig, &lib, 30.0).unwrap();
        let (clip_b2, span_b2) = generate_spanned(&b.next[0], &rig, &lib, 30.0).unwrap();
        let (joined, spans) = super::super::motion::generate_parts(b, &rig, &lib, 30.0).unwrap();
        assert_eq!(spans.len(), 2);
        assert_eq!(spans[0], span_a);
        let same =
            |x: &[DQuat], y: &[DQuat]| x.iter().zip(y).all(|(p, q)| p.angle_between(*q) < 1e-6);
        for f in 0..=span_a.1 {
            let worst = joined.rotations[f]
                .iter()
                .zip(&clip_a.rotations[f])
                .map(|(p, q)| p.angle_between(*q))
                .fold(0.0, f64::max);
            assert!(
                same(&joined.rotations[f], &clip_a.rotations[f]),
                "frame {f}: {worst}"
            );
        }
        let gap = spans[1].0 - spans[0].1;
        assert!(gap > 1, "a transition between the parts");
        for (k, f) in (span_b2.0..clip_b2.frame_count()).enumerate() {
            assert!(
                same(&joined.rotations[spans[1].0 + k], &clip_b2.rotations[f]),
                "frame {f}"
            );
        }
        assert_eq!(spans[1].1 - spans[1].0, span_b2.1 - span_b2.0);
        for w in joined.rotations.windows(2) {
            let step = w[0]
                .iter()
                .zip(&w[1])
                .map(|(p, q)| p.angle_between(*q))
                .fold(0.0, f64::max);
            assert!(
                step <= MAX_PART_STEP_RAD * 1.5 + 1e-6 || step < 0.22,
                "step {step}"
            );
        }
        // And the whole is what generate_spanned gives for the compound.
        let (whole, span) = generate_spanned(b, &rig, &lib, 30.0).unwrap();
        assert_eq!(span, (spans[0].0, spans[1].1));
        assert_eq!(whole.frame_count(), joined.frame_count());
    }

    #[test]
    fn bad_parts_are_errors() {
        let bad = |text: &str| parse_signs(text, "t").unwrap_err().to_string();
        let cycle = "[signs.a]\nsource = \"t\"\n[[signs.a.part]]\nsign = \"b\"\n[[signs.a.part]]\nsign = \"b\"\n\
                     [signs.b]\nsource = \"t\"\n[[signs.b.part]]\nsign = \"a\"\n[[signs.b.part]]\nsign = \"a\"\n";
        assert!(bad(cycle).contains("come round"), "{}", bad(cycle));
        let unknown = "[signs.a]\nsource = \"t\"\n[[signs.a.part]]\nsign = \"x\"\n[[signs.a.part]]\nsign = \"x\"\n";
        assert!(
            bad(unknown).contains("not a described sign"),
            "{}",
            bad(unknown)
        );
        let one = SIGNS.replace("[[signs.b.part]]\nhands", "[signs.b.dummy]\nhands");
        assert!(parse_signs(&one, "t").is_err());
        let mixed = SIGNS.replace(
            "[signs.b]\nsource = \"test\"\n",
            "[signs.b]\nsource = \"test\"\nhandshape = \"fist\"\n",
        );
        assert!(bad(&mixed).contains("in the parts"), "{}", bad(&mixed));
    }
}
