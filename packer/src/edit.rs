//! Editing a sign by description: a new word from a captured or generated one, without new
//! capture (the HamNoSys-based editing of the JSL reference: replace the handshape, rotate the
//! hand, move the location by IK with a wrist offset that keeps the hand's configuration).
//!
//! Each edit works on every frame of a [`SourceClip`] on a MakeHuman/MPFB2-named skeleton:
//! - **location**: the hand's trajectory is translated so that its palm centre at the reference
//!   frame lands on the new place; the arm follows by FABRIK, and the wrist's local rotation is
//!   re-solved (the "wrist offset") so the hand keeps the world orientation it had.
//! - **palm** / **rotate**: the hand's world orientation is turned (onto a new palm direction at the
//!   reference frame, or about a direction by an angle), the same turn on every frame; the arm is
//!   not changed, only the wrist joint.
//! - **handshape**: every joint from the wrist on is replaced: the fingers take the handshape's
//!   angles on every frame (the wrist itself keeps its rotation, which the other edits own).
//!
//! They apply in that order: location, then orientation, then handshape.

use glam::{DQuat, DVec3};
use signrt::Skeleton;

use crate::generate::body::Body;
use crate::generate::description::{
    parse_direction, parse_location, DirectionError, Location, LocationError,
};
use crate::generate::handshape::{HandAxes, HandshapeLibrary};
use crate::generate::ik::{arm_lengths, fabrik_arm, pole, pose_arm};
use crate::generate::{GenerateError, Rig, Side, World};
use crate::source::SourceClip;

/// How the hand's orientation changes.
#[derive(Clone, Debug, PartialEq)]
pub enum Orientation {
    /// The palm faces this way (signer's frame) at the reference frame.
    Palm(DVec3),
    /// Turned about this axis (signer's frame, unit) by this angle (radians, right-handed).
    Rotate(DVec3, f64),
}

/// One entry's edits of its base word.
#[derive(Clone, Debug, PartialEq)]
pub struct Edit {
    /// The word edited (for errors).
    pub base: String,
    pub side: Side,
    pub handshape: Option<String>,
    pub orientation: Option<Orientation>,
    pub location: Option<Location>,
}

#[derive(Debug, thiserror::Error)]
pub enum EditError {
    #[error("{0}")]
    Generate(#[from] GenerateError),
    #[error("editing {base:?}: {what}")]
    Bad { base: String, what: String },
}

/// Why an edit's fields do not make an edit; the message names the field, and the description
/// parsers' reasons (`generate::description`) are kept as sources.
#[derive(Debug, thiserror::Error)]
pub enum EditFieldError {
    #[error("hand {0:?}: expected dominant or nondominant")]
    Hand(String),
    #[error("handshape: {0}")]
    Handshape(#[source] GenerateError),
    #[error("give palm or rotate, not both")]
    PalmAndRotate,
    #[error("palm: {0}")]
    Palm(#[source] DirectionError),
    #[error("rotate {0:?}: expected \"<direction> <degrees>\", e.g. \"out 30\"")]
    RotateForm(String),
    #[error("rotate: {0}")]
    RotateAxis(#[source] DirectionError),
    #[error("rotate {0:?}: degrees must be a number in -180..=180")]
    RotateDegrees(String),
    #[error("location: {0}")]
    Location(#[source] LocationError),
    #[error("an edit needs at least one of handshape, palm, rotate, location")]
    Empty,
}

/// The raw fields of an edit, as a dictionary entry writes them.
#[derive(Clone, Debug, Default)]
pub struct RawEdit<'a> {
    pub hand: Option<&'a str>,
    pub handshape: Option<&'a str>,
    pub palm: Option<&'a str>,
    pub rotate: Option<&'a str>,
    pub location: Option<&'a str>,
}

impl Edit {
    /// Parses and checks an edit's fields.
    pub fn parse(base: &str, raw: &RawEdit) -> Result<Edit, EditFieldError> {
        let side = match raw.hand {
            None | Some("dominant") => Side::Right,
            Some("nondominant") => Side::Left,
            Some(h) => return Err(EditFieldError::Hand(h.to_string())),
        };
        if let Some(h) = raw.handshape {
            HandshapeLibrary::builtin()
                .get(h)
                .map_err(EditFieldError::Handshape)?;
        }
        let orientation = match (raw.palm, raw.rotate) {
            (Some(_), Some(_)) => return Err(EditFieldError::PalmAndRotate),
            (Some(p), None) => Some(Orientation::Palm(
                parse_direction(p).map_err(EditFieldError::Palm)?,
            )),
            (None, Some(r)) => {
                let mut w = r.split_whitespace();
                let (Some(dir), Some(deg), None) = (w.next(), w.next(), w.next()) else {
                    return Err(EditFieldError::RotateForm(r.to_string()));
                };
                let axis = parse_direction(dir).map_err(EditFieldError::RotateAxis)?;
                let deg: f64 = deg
                    .parse()
                    .ok()
                    .filter(|d: &f64| d.is_finite() && d.abs() <= 180.0)
                    .ok_or_else(|| EditFieldError::RotateDegrees(r.to_string()))?;
                Some(Orientation::Rotate(axis, deg.to_radians()))
            }
            (None, None) => None,
        };
        let location = raw
            .location
            .map(parse_location)
            .transpose()
            .map_err(EditFieldError::Location)?;
        if raw.handshape.is_none() && orientation.is_none() && location.is_none() {
            return Err(EditFieldError::Empty);
        }
        Ok(Edit {
            base: base.to_string(),
            side,
            handshape: raw.handshape.map(str::to_string),
            orientation,
            location,
        })
    }
}

/// Forward kinematics of one frame with its own translations.
fn fk_frame(rig: &Rig, rot: &[DQuat], trans: &[DVec3]) -> World {
    let mut world: World = Vec::with_capacity(rig.parents.len());
    for j in 0..rig.parents.len() {
        world.push(match rig.parents[j] {
            Some(p) => {
                let (pr, pt) = world[p];
                (pr * rot[j], pt + pr * trans[j])
            }
            None => (rot[j], trans[j]),
        });
    }
    world
}

/// Applies `edit` to every frame of `clip`; `reference` is the frame whose hand the location and
/// palm edits are stated for (the start of the word's useful span).
pub fn apply_edit(
    skeleton: &Skeleton,
    clip: &SourceClip,
    reference: usize,
    edit: &Edit,
) -> Result<SourceClip, EditError> {
    let bad = |what: String| EditError::Bad {
        base: edit.base.clone(),
        what,
    };
    if clip.frame_count() == 0 || clip.rotations[0].len() != skeleton.len() {
        return Err(bad("the clip does not match the skeleton".into()));
    }
    let rig = Rig::new(skeleton)?;
    let reference = reference.min(clip.frame_count() - 1);
    let side = edit.side;
    let arm = rig.arm(side).clone();
    let mut out = clip.clone();
    let ref_world = fk_frame(
        &rig,
        &clip.rotations[reference],
        &clip.translations[reference],
    );

    if let Some(loc) = &edit.location {
        let world_rest = rig.fk(&rig.rest_rotation);
        let body = Body::new(&rig, &world_rest);
        let (place, away) = body
            .place(&loc.place, side)
            .ok_or_else(|| bad(format!("unknown place {:?}", loc.place)))?;
        let target = place + away * loc.distance.offset();
        let offset = target - rig.palm_centre(&ref_world, side);
        let lengths = arm_lengths(&rig, &world_rest, side);
        let mut elbow = ref_world[arm.lowerarm].1;
        for f in 0..clip.frame_count() {
            let world = fk_frame(&rig, &clip.rotations[f], &clip.translations[f]);
            let hand_orientation = world[arm.hand].0;
            let shoulder = world[arm.upperarm].1;
            let wrist = world[arm.hand].1 + offset;
            // Seeded with the previous frame's elbow, and the same hint field as the generator.
            let ik = fabrik_arm(
                shoulder,
                lengths.0,
                lengths.1,
                elbow,
                wrist,
                pole(side, wrist - shoulder),
            );
            if !ik.reached {
                return Err(bad(format!(
                    "frame {f}: the moved wrist is out of the arm's reach by {:.1} cm",
                    ik.residual * 100.0
                )));
            }
            elbow = ik.elbow;
            // pose_arm works in the rest frame of the clavicle; shift the solution into it.
            let mut local = out.rotations[f].clone();
            let to_rest = |p: DVec3| {
                world_rest[arm.clavicle].1
                    + world_rest[arm.clavicle].0
                        * (world[arm.clavicle].0.conjugate() * (p - world[arm.clavicle].1))
            };
            let ik_rest = crate::generate::IkResult {
                elbow: to_rest(ik.elbow),
                wrist: to_rest(ik.wrist),
                ..ik
            };
            pose_arm(&rig, side, &world_rest, &ik_rest, &mut local);
            // The wrist offset: the hand's world orientation as it was.
            let lower_world = world[arm.clavicle].0 * local[arm.upperarm] * local[arm.lowerarm];
            local[arm.hand] = (lower_world.conjugate() * hand_orientation).normalize();
            out.rotations[f] = local;
        }
    }

    if let Some(o) = &edit.orientation {
        let turn = match o {
            Orientation::Rotate(axis, angle) => DQuat::from_axis_angle(*axis, *angle),
            Orientation::Palm(p) => {
                let world = fk_frame(
                    &rig,
                    &out.rotations[reference],
                    &out.translations[reference],
                );
                let palm = (world[arm.hand].0 * arm.palm_normal_local).normalize();
                DQuat::from_rotation_arc(palm, *p)
            }
        };
        for f in 0..out.frame_count() {
            let world = fk_frame(&rig, &out.rotations[f], &out.translations[f]);
            let parent = rig.parents[arm.hand].expect("the hand has a parent");
            let wanted = turn * world[arm.hand].0;
            out.rotations[f][arm.hand] = (world[parent].0.conjugate() * wanted).normalize();
        }
    }

    if let Some(name) = &edit.handshape {
        let lib = HandshapeLibrary::builtin();
        let axes = HandAxes::new(&rig, side);
        let angles = axes.resolve(&rig, side, lib.get(name)?);
        // Within the finger joints' limits, as the generator keeps its own handshapes.
        let fingers: Vec<_> = crate::generate::limits::limited_joints(&rig, side)
            .into_iter()
            .filter(|j| arm.fingers.iter().flatten().any(|&f| f == j.joint))
            .collect();
        for frame in &mut out.rotations {
            axes.apply(&rig, side, &angles, frame);
            crate::generate::limits::clamp_arm(&rig, &fingers, frame);
        }
    }

    // Sign-continuity along each track, as every source clip keeps it.
    for f in 1..out.frame_count() {
        let (before, after) = out.rotations.split_at_mut(f);
        for (q, p) in after[0].iter_mut().zip(&before[f - 1]) {
            if q.dot(*p) < 0.0 {
                *q = -*q;
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::generate_spanned;
    use crate::generate::parse_signs;
    use crate::generate::test_rig::avatar_skeleton as avatar;

    /// A generated sign's useful span, as the packer stores it.
    fn base_clip(skeleton: &Skeleton) -> SourceClip {
        let signs = parse_signs(
            r#"
[signs.base]
source = "test"
handshape = "finger2"
location = "neutral"
palm = "down"
direction = "out"
movement = "circle out small"
"#,
            "t",
        )
        .unwrap();
        let rig = Rig::new(skeleton).unwrap();
        let (clip, (a, b)) =
            generate_spanned(&signs[0].1, &rig, &HandshapeLibrary::builtin(), 30.0).unwrap();
        clip.span(a, b)
    }

    /// The same rotation, up to the quaternion's sign (exactly, to rounding).
    fn same(a: DQuat, b: DQuat) -> bool {
        (a - b).length() < 1e-12 || (a + b).length() < 1e-12
    }

    fn edit(raw: RawEdit) -> Edit {
        Edit::parse("base", &raw).unwrap()
    }

    fn subtree(rig: &Rig, root: usize) -> Vec<bool> {
        let mut inside = vec![false; rig.parents.len()];
        for j in 0..rig.parents.len() {
            inside[j] = j == root || rig.parents[j].is_some_and(|p| inside[p]);
        }
        inside
    }

    #[test]
    fn a_new_handshape_changes_only_the_joints_from_the_wrist_on() {
        let sk = avatar();
        let rig = Rig::new(&sk).unwrap();
        let clip = base_clip(&sk);
        let out = apply_edit(
            &sk,
            &clip,
            0,
            &edit(RawEdit {
                handshape: Some("fist"),
                ..Default::default()
            }),
        )
        .unwrap();
        let hand = subtree(&rig, rig.arm(Side::Right).hand);
        let mut changed = 0;
        for (a, b) in clip.rotations.iter().zip(&out.rotations) {
            for j in 0..sk.len() {
                if hand[j] {
                    changed += (a[j].angle_between(b[j]) > 0.1) as usize;
                } else {
                    assert!(same(a[j], b[j]), "joint {} changed", sk.name(j));
                }
            }
        }
        // finger2 → fist: the index finger folds (its three joints) on every frame.
        assert!(changed >= 3 * clip.frame_count(), "{changed}");
    }

    #[test]
    fn a_moved_location_is_reached_by_ik_and_the_wrist_offset_keeps_the_hand_orientation() {
        let sk = avatar();
        let rig = Rig::new(&sk).unwrap();
        let clip = base_clip(&sk);
        let out = apply_edit(
            &sk,
            &clip,
            0,
            &edit(RawEdit {
                location: Some("chest near"),
                ..Default::default()
            }),
        )
        .unwrap();
        let arm = rig.arm(Side::Right);
        let world_rest = rig.fk(&rig.rest_rotation);
        let (place, away) = Body::new(&rig, &world_rest)
            .place("chest", Side::Right)
            .unwrap();
        let target = place + away * 0.04;
        let w0 = rig.fk(&clip.rotations[0]);
        let offset = target - rig.palm_centre(&w0, Side::Right);
        assert!(offset.length() > 0.05, "the edit moves the hand");
        for f in 0..clip.frame_count() {
            let before = rig.fk(&clip.rotations[f]);
            let after = rig.fk(&out.rotations[f]);
            // IK: the wrist where the moved trajectory puts it, within a millimetre.
            let want = before[arm.hand].1 + offset;
            assert!(after[arm.hand].1.distance(want) < 1e-3, "frame {f}");
            // Wrist offset: the hand's world orientation as before, within 1°.
            let turn = before[arm.hand].0.angle_between(after[arm.hand].0);
            assert!(turn.to_degrees() < 1.0, "frame {f}: {}°", turn.to_degrees());
            // The fingers' locals are untouched.
            for k in 0..3 {
                let j = arm.fingers[1][k];
                assert!(same(clip.rotations[f][j], out.rotations[f][j]));
            }
        }
        let p = rig.palm_centre(&rig.fk(&out.rotations[0]), Side::Right);
        assert!(p.distance(target) < 2e-3, "{} m off", p.distance(target));
    }

    #[test]
    fn rotation_and_palm_edits_turn_the_hand_in_the_world_and_leave_the_arm() {
        let sk = avatar();
        let rig = Rig::new(&sk).unwrap();
        let clip = base_clip(&sk);
        let arm = rig.arm(Side::Right);
        let out = apply_edit(
            &sk,
            &clip,
            0,
            &edit(RawEdit {
                rotate: Some("out 40"),
                ..Default::default()
            }),
        )
        .unwrap();
        let turn = DQuat::from_axis_angle(DVec3::Z, 40f64.to_radians());
        for f in 0..clip.frame_count() {
            let (b, a) = (rig.fk(&clip.rotations[f]), rig.fk(&out.rotations[f]));
            let err = (turn * b[arm.hand].0).angle_between(a[arm.hand].0);
            assert!(err.to_degrees() < 1.0, "frame {f}");
            assert!(b[arm.lowerarm].1.distance(a[arm.lowerarm].1) < 1e-12);
            assert!(b[arm.hand].1.distance(a[arm.hand].1) < 1e-12);
        }
        let out = apply_edit(
            &sk,
            &clip,
            0,
            &edit(RawEdit {
                palm: Some("in"),
                ..Default::default()
            }),
        )
        .unwrap();
        let w = rig.fk(&out.rotations[0]);
        let palm = w[arm.hand].0 * arm.palm_normal_local;
        assert!(
            palm.angle_between(DVec3::NEG_Z).to_degrees() < 1.0,
            "{palm:?}"
        );
    }

    #[test]
    fn bad_edits_say_what_is_wrong() {
        let e = |raw: RawEdit| Edit::parse("w", &raw).unwrap_err().to_string();
        assert!(e(RawEdit::default()).contains("at least one"));
        assert!(e(RawEdit {
            handshape: Some("nope"),
            ..Default::default()
        })
        .contains("handshape"));
        assert!(e(RawEdit {
            palm: Some("up"),
            rotate: Some("out 10"),
            ..Default::default()
        })
        .contains("not both"));
        assert!(e(RawEdit {
            rotate: Some("out"),
            ..Default::default()
        })
        .contains("<degrees>"));
        assert!(e(RawEdit {
            location: Some("moon"),
            ..Default::default()
        })
        .contains("location"));
        // The description parsers' reasons are kept typed, with their messages.
        let err = Edit::parse(
            "w",
            &RawEdit {
                palm: Some("sideways"),
                ..Default::default()
            },
        )
        .unwrap_err();
        assert!(matches!(
            &err,
            EditFieldError::Palm(DirectionError::Unknown(w)) if w == "sideways"
        ));
        assert_eq!(
            err.to_string(),
            "palm: \"sideways\" is not a direction (up, down, left, right, out, in, joined by '-')"
        );
        assert!(matches!(
            Edit::parse(
                "w",
                &RawEdit {
                    location: Some("chest sideways"),
                    ..Default::default()
                }
            ),
            Err(EditFieldError::Location(LocationError::Distance(_)))
        ));
    }
}
