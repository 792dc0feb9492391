//! Per-sign non-manuals: a sign whose meaning carries a face, mouth or head gesture says so in
//! its description, and the generator writes it into the sign's clip — face weights as the clip's
//! face track, a head movement as neck and head rotations.
//!
//! ```toml
//! [signs."高兴"]
//! face = "smile"        # brows-up | brows-down | smile | frown | squint | wide-eyes
//! mouth = "open"        # open | pursed | closed | puffed | o | tongue | stretched
//! head = "nod"          # nod | shake | forward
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

/// Checks the description's `face`, `mouth` and `head` words.
pub fn parse_nonmanual(
    face: Option<&str>,
    mouth: Option<&str>,
    head: Option<&str>,
) -> Result<SignNonManual, String> {
    let find = |word: &str, list: &[(&'static str, &[(usize, f32)])], what: &str| {
        list.iter()
            .find(|(n, _)| *n == word)
            .map(|(n, _)| *n)
            .ok_or_else(|| format!("{what} {word:?} is not one of {}", names(list)))
    };
    Ok(SignNonManual {
        face: face
            .map(|w| find(w, &FACE_EXPRESSIONS, "face"))
            .transpose()?,
        mouth: mouth
            .map(|w| find(w, &MOUTH_SHAPES, "mouth"))
            .transpose()?,
        head: head
            .map(|w| {
                HeadMotion::from_name(w).ok_or_else(|| {
                    format!("head {w:?} is not one of nod, shake, forward")
                })
            })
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
            for j in [body.neck, body.head].into_iter().flatten().map(|j| j.index) {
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

    #[test]
    fn words_are_checked() {
        let nm = parse_nonmanual(Some("smile"), Some("open"), Some("nod")).unwrap();
        assert_eq!(nm.face, Some("smile"));
        assert_eq!(nm.mouth, Some("open"));
        assert_eq!(nm.head, Some(HeadMotion::Nod));
        assert!(parse_nonmanual(None, None, None).unwrap().is_empty());
        let e = parse_nonmanual(Some("grin"), None, None).unwrap_err();
        assert!(e.contains("grin") && e.contains("smile"), "{e}");
        assert!(parse_nonmanual(None, Some("smile"), None).is_err(), "smile is a face");
        assert!(parse_nonmanual(None, None, Some("bow")).is_err());
    }
}
