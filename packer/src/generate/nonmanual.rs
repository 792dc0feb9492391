//! Per-sign non-manuals: a sign whose meaning carries a face, mouth or head gesture says so in
//! its description, and the generator writes it into the sign's clip — face weights as the clip's
//! face track, a head movement as neck and head rotations.
//!
//! ```toml
//! [signs."高兴"]
//! face = "smile"        # brows-up | brows-down | smile | frown | squint | wide-eyes | thinking | sad
//! mouth = "open"        # open | pursed | closed | puffed | o | tongue | stretched
//! head = "nod"          # nod | shake | forward | tilt | back
//! ```
//!
//! The shapes are the runtime's ([`signrt::nonmanual`]), so a sign's own brow raise is the same
//! as the planner's question marker. Each gesture is held over the sign's useful span with the
//! same onset and offset ramps ([`signrt::nonmanual::RAMP_S`]).

use signrt::face::{FaceWeights, NEUTRAL_FACE};
use signrt::nonmanual::{
    envelope, face_shape, head_angles, raise_face, BodyJoints, HeadMotion, FACE_EXPRESSIONS,
    MOUTH_SHAPES,
};
use signrt::{Skeleton, Transform};

use crate::source::SourceClip;

/// The face, mouth and head gestures of one sign (all optional).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SignNonManual {
    pub face: Option<&'static str>,
    pub mouth: Option<&'static str>,
    pub head: Option<HeadMotion>,
}

impl SignNonManual {
    pub fn is_empty(&self) -> bool {
        self.face.is_none() && self.mouth.is_none() && self.head.is_none()
    }
}

fn names(list: &[(&'static str, &[(usize, f32)])]) -> String {
    list.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}

/// A `face`, `mouth` or `head` word that names no gesture (the word is in each; the message
/// lists the ones there are).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum NonManualError {
    #[error("face {0:?} is not one of {list}", list = names(&FACE_EXPRESSIONS))]
    Face(String),
    #[error("mouth {0:?} is not one of {list}", list = names(&MOUTH_SHAPES))]
    Mouth(String),
    #[error("head {0:?} is not one of nod, shake, forward, tilt, back")]
    Head(String),
}

/// Checks the description's `face`, `mouth` and `head` words.
pub fn parse_nonmanual(
    face: Option<&str>,
    mouth: Option<&str>,
    head: Option<&str>,
) -> Result<SignNonManual, NonManualError> {
    let find = |word: &str, list: &[(&'static str, &[(usize, f32)])]| {
        list.iter().find(|(n, _)| *n == word).map(|(n, _)| *n)
    };
    Ok(SignNonManual {
        face: face
            .map(|w| find(w, &FACE_EXPRESSIONS).ok_or_else(|| NonManualError::Face(w.to_string())))
            .transpose()?,
        mouth: mouth
            .map(|w| find(w, &MOUTH_SHAPES).ok_or_else(|| NonManualError::Mouth(w.to_string())))
            .transpose()?,
        head: head
            .map(|w| HeadMotion::from_name(w).ok_or_else(|| NonManualError::Head(w.to_string())))
            .transpose()?,
    })
}

/// Writes `gestures` into `clip` (a sign's useful span on `skeleton`): the face and mouth shapes
/// as its face track, the head movement onto its neck and head joints. Nothing changes for a
/// sign without gestures.
pub fn apply_nonmanual(gestures: &SignNonManual, skeleton: &Skeleton, clip: &mut SourceClip) {
    if gestures.is_empty() {
        return;
    }
    let frames = clip.frame_count();
    let dur = clip.duration() as f32;
    let time = |f: usize| f as f32 * clip.frame_time as f32;
    let shapes: Vec<&[(usize, f32)]> = [gestures.face, gestures.mouth]
        .into_iter()
        .flatten()
        .filter_map(face_shape)
        .collect();
    if !shapes.is_empty() {
        let mut face: Vec<FaceWeights> = clip
            .face
            .take()
            .unwrap_or_else(|| vec![NEUTRAL_FACE; frames]);
        for (f, weights) in face.iter_mut().enumerate() {
            let env = envelope(time(f), dur);
            for shape in &shapes {
                raise_face(weights, shape, env);
            }
        }
        clip.face = Some(face);
    }
    if let Some(motion) = gestures.head {
        let body = BodyJoints::resolve(skeleton);
        let mut local = vec![Transform::IDENTITY; skeleton.len()];
        for f in 0..frames {
            clip.local_pose(f, &mut local);
            body.turn_head(&mut local, head_angles(motion, time(f), dur));
            for j in [body.neck, body.head]
                .into_iter()
                .flatten()
                .map(|j| j.index)
            {
                let q = local[j].rotation;
                let mut d = glam::DQuat::from_xyzw(q.x as f64, q.y as f64, q.z as f64, q.w as f64)
                    .normalize();
                // Sign-continuous along the track, as the importer and generator keep it.
                if f > 0 && clip.rotations[f - 1][j].dot(d) < 0.0 {
                    d = -d;
                }
                clip.rotations[f][j] = d;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::test_rig::avatar_skeleton as avatar;
    use crate::generate::{generate_spanned, parse_signs, HandshapeLibrary, Rig};

    #[test]
    fn gestures_become_face_tracks_and_head_turns_only() {
        let skeleton = avatar();
        let text = r#"
[signs.x]
source = "test"
handshape = "flat"
location = "chest near"
palm = "in"
direction = "left"
duration = 0.8
face = "brows-up"
mouth = "open"
head = "nod"
"#;
        let sign = &parse_signs(text, "t").unwrap()[0].1;
        assert_eq!(sign.nonmanual.head, Some(HeadMotion::Nod));
        let rig = Rig::new(&skeleton).unwrap();
        let (clip, (a, b)) =
            generate_spanned(sign, &rig, &HandshapeLibrary::builtin(), 30.0).unwrap();
        let plain = clip.span(a, b);
        assert!(plain.face.is_none(), "the generator itself writes no face");
        let mut with = plain.clone();
        apply_nonmanual(&sign.nonmanual, &skeleton, &mut with);
        let face = with.face.as_ref().expect("a face track");
        let (brow, jaw) = (
            signrt::face::face_channel("browInnerUp").unwrap(),
            signrt::face::face_channel("jawOpen").unwrap(),
        );
        let mid = face.len() / 2;
        assert_eq!(face[0][brow], 0.0, "ramps in from neutral");
        assert_eq!(face[face.len() - 1][jaw], 0.0, "and out");
        assert!((face[mid][brow] - 0.8).abs() < 1e-6 && (face[mid][jaw] - 0.45).abs() < 1e-6);
        let body = BodyJoints::resolve(&skeleton);
        let head_joints: Vec<usize> = [body.neck, body.head]
            .into_iter()
            .flatten()
            .map(|j| j.index)
            .collect();
        assert_eq!(head_joints.len(), 2);
        let mut nod: f64 = 0.0;
        for f in 0..plain.frame_count() {
            for j in 0..skeleton.len() {
                let d = plain.rotations[f][j].angle_between(with.rotations[f][j]);
                if head_joints.contains(&j) {
                    nod = nod.max(d);
                } else {
                    assert_eq!(plain.rotations[f][j], with.rotations[f][j], "joint {j}");
                }
            }
        }
        assert!(
            nod.to_degrees() > 3.0,
            "the head nods: {}°",
            nod.to_degrees()
        );
        // A sign without gestures is left alone.
        let mut same = plain.clone();
        apply_nonmanual(&SignNonManual::default(), &skeleton, &mut same);
        assert!(same.face.is_none() && same.rotations == plain.rotations);
    }

    #[test]
    fn words_are_checked() {
        let nm = parse_nonmanual(Some("smile"), Some("open"), Some("nod")).unwrap();
        assert_eq!(nm.face, Some("smile"));
        assert_eq!(nm.mouth, Some("open"));
        assert_eq!(nm.head, Some(HeadMotion::Nod));
        assert!(parse_nonmanual(None, None, None).unwrap().is_empty());
        let e = parse_nonmanual(Some("grin"), None, None).unwrap_err();
        assert_eq!(e, NonManualError::Face("grin".into()));
        let e = e.to_string();
        assert!(e.contains("grin") && e.contains("smile"), "{e}");
        assert!(
            parse_nonmanual(None, Some("smile"), None).is_err(),
            "smile is a face"
        );
        assert!(parse_nonmanual(None, None, Some("bow")).is_err());
    }
}
