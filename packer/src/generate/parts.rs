//! Signs in parts (a compound: 医院 is the sign for 医生, then a roof): each part is generated
//! as a sign of its own ([`super::motion`]), the first from rest and each later one coming from
//! the end hold of the one before: its way in is the transition between them, made as the way
//! in from rest is (the wrist around the shoulder, fingers kept out of the body, every joint in
//! its range, the transition's length from the largest joint rotation it covers). A SLERP
//! between the two holds instead passed hands through the head (教师: 教育, then 男 at the
//! forehead). [`join_parts`] strings the clips together.

use glam::DQuat;
use signrt::face::{FaceWeights, NEUTRAL_FACE};

use crate::source::SourceClip;

/// Joins the parts' clips, each with its useful span `(first, last)` in it: the first whole,
/// each later one without its first frame (the pose the one before ends in, where its way in
/// starts). Returns the clip and each part's span in it.
pub fn join_parts(parts: Vec<(SourceClip, (usize, usize))>) -> (SourceClip, Vec<(usize, usize)>) {
    assert!(!parts.is_empty(), "a sign has at least one part");
    let with_face = parts.iter().any(|(c, _)| c.face.is_some());
    let mut out = SourceClip {
        frame_time: parts[0].0.frame_time,
        rotations: Vec::new(),
        translations: Vec::new(),
        rotation_dofs: Vec::new(),
        translation_channels: parts[0].0.translation_channels.clone(),
        face: with_face.then(Vec::new),
    };
    let mut spans = Vec::with_capacity(parts.len());
    for (k, (clip, (first, last))) in parts.into_iter().enumerate() {
        let skip = usize::from(k > 0);
        let at = out.rotations.len();
        for f in skip..clip.frame_count() {
            let mut pose = clip.rotations[f].clone();
            keep_continuous(&out.rotations, &mut pose);
            out.rotations.push(pose);
            out.translations.push(clip.translations[f].clone());
            out.rotation_dofs
                .push(clip.rotation_dofs.get(f).cloned().unwrap_or_default());
            if let Some(faces) = out.face.as_mut() {
                let w: FaceWeights = clip.face.as_ref().map_or(NEUTRAL_FACE, |c| c[f]);
                faces.push(w);
            }
        }
        spans.push((at + first - skip, at + last - skip));
    }
    (out, spans)
}

/// The most a joint turns between two frames of [`straight_way`] (radians): below the
/// generator's soundness bound, with a margin for smoothstep's peak.
pub const MAX_STRAIGHT_STEP_RAD: f64 = 0.2;

/// The frames between the pose `a` (a part's end hold) and `b` (the next part's start hold),
/// each joint turning straight (SLERP) from one to the other, eased by smoothstep, as the
/// planner's transition between two words: as many frames as its rule gives for the elbows'
/// and wrists' travel ([`signrt::plan::transition_frames`] at `fps`), more where a joint would
/// otherwise turn more than [`MAX_STRAIGHT_STEP_RAD`] in one; every arm joint kept in its range.
/// Neither end is included.
pub fn straight_way(rig: &super::Rig, a: &[DQuat], b: &[DQuat], fps: f64) -> Vec<Vec<DQuat>> {
    use super::Side;
    use signrt::plan::{
        transition_distance_cm, transition_frames, MAX_TRANSITION_FRAMES, TRANSITION_FPS,
    };
    let joints = |pose: &[DQuat]| {
        let world = rig.fk(pose);
        let p = |j: usize| world[j].1.as_vec3();
        let (l, r) = (rig.arm(Side::Left), rig.arm(Side::Right));
        [p(l.lowerarm), p(l.hand), p(r.lowerarm), p(r.hand)]
    };
    let d = transition_distance_cm(&joints(a), &joints(b));
    let by_travel =
        (transition_frames(d, MAX_TRANSITION_FRAMES) as f64 * fps / TRANSITION_FPS as f64).round();
    let largest = a
        .iter()
        .zip(b)
        .map(|(x, y)| x.angle_between(*y))
        .fold(0.0, f64::max);
    let by_step = (1.5 * largest / MAX_STRAIGHT_STEP_RAD).ceil() - 1.0;
    let n = by_travel.max(by_step).max(0.0) as usize;
    let limits = [
        super::limits::limited_joints(rig, Side::Left),
        super::limits::limited_joints(rig, Side::Right),
    ];
    (1..=n)
        .map(|i| {
            let t = i as f64 / (n + 1) as f64;
            let t = t * t * (3.0 - 2.0 * t);
            let mut pose: Vec<DQuat> = a.iter().zip(b).map(|(x, y)| x.slerp(*y, t)).collect();
            for joints in &limits {
                super::limits::clamp_arm(rig, joints, &mut pose);
            }
            pose
        })
        .collect()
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
    /// hold, then the second part's way in from there (no joint turning more than the
    /// generator's bound in a frame) and its frames to the end; its span as long as the part
    /// alone.
    #[test]
    fn parts_are_joined_in_order_the_second_coming_from_the_first() {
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
            assert!(
                same(&joined.rotations[f], &clip_a.rotations[f]),
                "frame {f}"
            );
        }
        assert!(spans[1].0 > spans[0].1 + 1, "a way in between the parts");
        assert_eq!(spans[1].1 - spans[1].0, span_b2.1 - span_b2.0);
        // The second part's holds are where it holds alone (its plan does not depend on where it
        // comes from).
        assert!(same(
            &joined.rotations[spans[1].0],
            &clip_b2.rotations[span_b2.0]
        ));
        for w in joined.rotations.windows(2) {
            let step = w[0]
                .iter()
                .zip(&w[1])
                .map(|(p, q)| p.angle_between(*q))
                .fold(0.0, f64::max);
            assert!(step < 0.25, "step {step}");
        }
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
