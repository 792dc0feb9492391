//! A sign description → a [`SourceClip`] on the avatar rig.
//!
//! Timeline ([`super::timeline`]): rest → transition in → hold at the start → movement → hold →
//! transition back to rest. Positions follow minimum-jerk easing; the wrist is placed by FABRIK
//! each frame (so the path is the hand's, not an interpolation of joint angles) and kept outside
//! a torso capsule; the wrist's world orientation comes from the palm and finger directions
//! (slerped from rest); fingers blend from rest into the handshape. Transition lengths grow with
//! the largest joint rotation they must cover, which bounds every joint's step per frame.
//!
//! This module strings the steps together: each hand planned ([`super::hand_plan`]) against the
//! body ([`super::body`]), every frame posed ([`super::solve`]), the clip checked
//! ([`clip_is_sound`]) and, where it is not, planned again with the elbows nearer their natural
//! place ([`choose_plans`]).

use glam::{DQuat, DVec3};
use signrt::Skeleton;

use super::body::Body;
use super::description::{Contact, HandSpec, SignDescription};
use super::hand_plan::{plan_hands, Attempt, HandPlan, SWIVEL_COMFORT_DEG};
use super::handshape::HandshapeLibrary;
use super::solve::{pose_hand, ArmState, FromPose};
use super::timeline::{min_jerk, Phase, Timeline};
use super::{GenerateError, Rig, Side, World};
use crate::source::SourceClip;

/// The largest joint rotation a transition frame may make (radians), before easing's peak.
const MAX_STEP_RAD: f64 = 0.07;
/// Seconds of each hold before and after a sign's movement unless its description says.
const HOLD_S: f64 = 0.1;
const MIN_TRANSITION_S: f64 = 0.25;
/// The fastest a joint turns on the way from one part of a compound to the next (radians per
/// second, at the way's peak): the way is made as a way in from rest is, paced for a rise from
/// the relaxed arms (1.6 s from 你's end hold to 好's start hold), and is then quickened to this.
const PART_WAY_PEAK_RAD_PER_S: f64 = 4.5;

/// Seconds of each of the sign's holds, before and after its movement: the description's
/// `hold`, else [`HOLD_S`]; none for a static sign, whose whole duration is its hold.
pub fn hold_seconds(sign: &SignDescription) -> f64 {
    if sign.is_static() {
        0.0
    } else {
        sign.hold.unwrap_or(HOLD_S)
    }
}

/// Generates the sign with the built-in handshape table.
pub fn generate(
    sign: &SignDescription,
    avatar: &Skeleton,
    fps: f64,
) -> Result<SourceClip, GenerateError> {
    let rig = Rig::new(avatar)?;
    generate_on(sign, &rig, &HandshapeLibrary::builtin(), fps)
}

/// The angle (degrees) between the hand's orientation on `frame` (local rotations) and the one
/// `spec` asks for: the larger of the palm normal's and the extended fingers' angles to the
/// described palm (made perpendicular to the fingers, as the generator's frame does) and finger
/// direction.
///
/// Only what the description gives is measured: a hand whose palm it leaves to the generator
/// (no `palm`) is measured on its fingers' direction alone, and the other way round.
pub fn orientation_error(rig: &Rig, frame: &[DQuat], side: Side, spec: &HandSpec) -> f64 {
    let world = rig.fk(frame);
    let arm = rig.arm(side);
    let r = world[arm.hand].0;
    let finger = spec.direction.normalize();
    let held_finger = r * arm.finger_dir_local;
    let held_palm = r * arm.palm_normal_local;
    let finger_err = held_finger.angle_between(finger);
    let err = match (spec.palm_given, spec.direction_given) {
        (true, true) => {
            let palm = (spec.palm - finger * spec.palm.dot(finger)).normalize();
            held_palm.angle_between(palm).max(finger_err)
        }
        (true, false) => held_palm.angle_between(spec.palm.normalize()),
        (false, true) => finger_err,
        (false, false) => 0.0,
    };
    err.to_degrees()
}

/// Generates with a given rig and handshape table.
pub fn generate_on(
    sign: &SignDescription,
    rig: &Rig,
    lib: &HandshapeLibrary,
    fps: f64,
) -> Result<SourceClip, GenerateError> {
    generate_spanned(sign, rig, lib, fps).map(|(clip, _)| clip)
}

/// Generates with a given rig and handshape table, and returns the sign's useful span with the
/// clip: the frames from the first of the start hold to the last of the end hold, both included.
/// The rise from rest before it and the return after it are what the planner's transitions
/// between words replace.
///
/// A sign in parts ([`SignDescription::next`]) is each part generated so, joined by
/// [`super::parts::join_parts`]: the span runs from the first part's start hold to the last
/// part's end hold.
pub fn generate_spanned(
    sign: &SignDescription,
    rig: &Rig,
    lib: &HandshapeLibrary,
    fps: f64,
) -> Result<(SourceClip, (usize, usize)), GenerateError> {
    let (clip, spans) = generate_parts(sign, rig, lib, fps)?;
    let span = (spans[0].0, spans[spans.len() - 1].1);
    Ok((clip, span))
}

/// [`generate_spanned`] with each part's span in the clip (one for a one-part sign).
pub fn generate_parts(
    sign: &SignDescription,
    rig: &Rig,
    lib: &HandshapeLibrary,
    fps: f64,
) -> Result<(SourceClip, Vec<(usize, usize)>), GenerateError> {
    let parts = chained_parts(sign, rig, lib, fps)?;
    let n = parts.len();
    // Every part but the last ends at its end hold, where the next one's way in starts.
    let cut = parts
        .into_iter()
        .enumerate()
        .map(|(k, (clip, span))| {
            if k + 1 < n {
                (clip.span(0, span.1), span)
            } else {
                (clip, span)
            }
        })
        .collect();
    Ok(super::parts::join_parts(cut))
}

/// A clip with the span of its useful frames (first and last, inclusive).
type SpannedClip = (SourceClip, (usize, usize));

/// Each part's clip with its span, the first from rest, each later one coming from the end
/// hold of the one before (its way in is the transition between them: around the shoulder,
/// out of the body, as the way in from rest is).
fn chained_parts(
    sign: &SignDescription,
    rig: &Rig,
    lib: &HandshapeLibrary,
    fps: f64,
) -> Result<Vec<SpannedClip>, GenerateError> {
    let world_rest = rig.fk(&rig.rest_rotation);
    let body = Body::new(rig, &world_rest);
    let mut out: Vec<SpannedClip> = Vec::with_capacity(sign.part_count());
    for part in sign.parts() {
        let part = part.first_part();
        let Some((before, (_, before_last))) = out.last() else {
            out.push(generate_part(&part, rig, lib, fps, None)?);
            continue;
        };
        let before_last = *before_last;
        let from = FromPose::new(rig, &before.rotations[before_last]);
        let (clip, span) = generate_part(&part, rig, lib, fps, Some(&from))?;
        // A way in from the part before that the arm cannot make smoothly (its elbow swings
        // over where the wrist passes the shoulder) is made as the planner's transition between
        // two words instead, each joint turning straight from one hold to the next; where that
        // cannot be made smoothly either (a wrist turning round past its range), by way of
        // rest: the part before's way out, then this part's way in.
        if clip_is_sound(rig, &body, &clip.span(0, span.0)) {
            out.push((clip, span));
            continue;
        }
        let (alone, (first, last)) = generate_part(&part, rig, lib, fps, None)?;
        let way = super::parts::straight_way(rig, &from.local, &alone.rotations[first], fps);
        let mut straight = vec![from.local.clone()];
        straight.extend(way);
        straight.push(alone.rotations[first].clone());
        let probe = SourceClip {
            rotations: straight.clone(),
            translations: vec![rig.rest_translation.clone(); straight.len()],
            rotation_dofs: vec![Vec::new(); straight.len()],
            ..alone.clone()
        };
        let (lead, alone, first, last) = if clip_is_sound(rig, &body, &probe) {
            straight.pop();
            (straight, alone, first, last)
        } else {
            // Down to the relaxed arms, then in from there.
            let idle = rig.idle_rotation();
            let mut lead = vec![from.local.clone()];
            lead.extend(super::parts::straight_way(rig, &from.local, &idle, fps));
            let (again, (first, last)) =
                generate_part(&part, rig, lib, fps, Some(&FromPose::new(rig, &idle)))?;
            lead.extend(again.rotations[..first].iter().cloned());
            (lead, again, first, last)
        };
        let ahead = lead.len();
        let mut rotations = lead;
        rotations.extend(alone.rotations[first..].iter().cloned());
        let mut clip = alone;
        clip.translations = vec![rig.rest_translation.clone(); rotations.len()];
        clip.rotation_dofs = vec![Vec::new(); rotations.len()];
        clip.rotations = rotations;
        out.push((clip, (ahead, ahead + last - first)));
    }
    for (clip, span) in out.iter_mut().skip(1) {
        quicken_way_in(rig, clip, span, fps);
    }
    // Every frame's arm joints within their ranges, whichever path made them: the base hand's
    // wrist, turned to take the other hand on it, went up to 10° past its range (打字, 报警).
    let limits = [
        super::limits::limited_joints(rig, Side::Left),
        super::limits::limited_joints(rig, Side::Right),
    ];
    for (clip, _) in &mut out {
        for pose in &mut clip.rotations {
            for joints in &limits {
                super::limits::clamp_arm(rig, joints, pose);
            }
        }
    }
    Ok(out)
}

/// A later part's way in (frames `0..=span.0`, from the part before's end hold to this part's
/// start hold) made as fast as [`PART_WAY_PEAK_RAD_PER_S`] allows the arms (the fingers at most
/// [`super::parts::MAX_STRAIGHT_STEP_RAD`] a frame), and no shorter than [`MIN_TRANSITION_S`]:
/// resampled in time, so the path and its easing stay (each pose lies between two poses that
/// were checked, as the runtime's samples do); the span moves with it.
fn quicken_way_in(rig: &Rig, clip: &mut SourceClip, span: &mut (usize, usize), fps: f64) {
    let n = span.0;
    let arm_joints: Vec<usize> = [Side::Left, Side::Right]
        .iter()
        .flat_map(|&side| {
            let a = rig.arm(side);
            [a.clavicle, a.upperarm, a.lowerarm, a.hand]
        })
        .collect();
    let every_joint: Vec<usize> = (0..clip.rotations[0].len()).collect();
    let arm_limit = PART_WAY_PEAK_RAD_PER_S / fps;
    // The largest turn of any of `joints` between consecutive frames of `frames`.
    let largest_step = |frames: &[usize], joints: &[usize]| {
        frames
            .windows(2)
            .flat_map(|w| {
                let (a, b) = (&clip.rotations[w[0]], &clip.rotations[w[1]]);
                joints.iter().map(move |&j| a[j].angle_between(b[j]))
            })
            .fold(0.0f64, f64::max)
    };
    let way: Vec<usize> = (0..=n).collect();
    // How many times faster the way may go: the slower of the arms' and the fingers' limits.
    let faster = (arm_limit / largest_step(&way, &arm_joints))
        .min(super::parts::MAX_STRAIGHT_STEP_RAD / largest_step(&way, &every_joint));
    let fewest = ((MIN_TRANSITION_S * fps).ceil() as usize).min(n);
    let m = ((n as f64 / faster).ceil() as usize).clamp(fewest.max(1), n);
    if m >= n {
        return;
    }
    // The way resampled at m + 1 evenly spaced times: each pose between the two frames around
    // it (as the runtime samples a clip), so every step is at most n / m of the largest before.
    let mut rotations = Vec::with_capacity(clip.frame_count() - (n - m));
    let mut translations = Vec::with_capacity(rotations.capacity());
    let mut nearest = Vec::with_capacity(m + 1);
    for i in 0..=m {
        let t = i as f64 * n as f64 / m as f64;
        let f0 = (t.floor() as usize).min(n);
        let f1 = (f0 + 1).min(n);
        let a = t - f0 as f64;
        rotations.push(
            clip.rotations[f0]
                .iter()
                .zip(&clip.rotations[f1])
                .map(|(p, q)| p.slerp(*q, a))
                .collect::<Vec<_>>(),
        );
        translations.push(
            clip.translations[f0]
                .iter()
                .zip(&clip.translations[f1])
                .map(|(p, q)| p.lerp(*q, a))
                .collect::<Vec<_>>(),
        );
        nearest.push(t.round() as usize);
    }
    rotations.extend(clip.rotations.drain(n + 1..));
    translations.extend(clip.translations.drain(n + 1..));
    clip.rotations = rotations;
    clip.translations = translations;
    let kept: Vec<usize> = nearest
        .into_iter()
        .chain(n + 1..clip.rotation_dofs.len())
        .collect();
    clip.rotation_dofs = kept
        .iter()
        .map(|&f| clip.rotation_dofs[f].clone())
        .collect();
    if let Some(face) = &clip.face {
        clip.face = Some(kept.iter().map(|&f| face[f]).collect());
    }
    *span = (m, span.1 - (n - m));
}

/// The clip of an entry as the archive stores it: its useful span only (the planner plays
/// nothing else; its transitions between words stand in for the rise from rest and the return
/// to it), with each part's span in it, each part with its own face, mouth and head gestures
/// ([`super::nonmanual::apply_nonmanual`]) over its span, the parts joined by
/// [`super::parts::join_parts`].
pub fn generate_entry(
    sign: &SignDescription,
    skeleton: &Skeleton,
    rig: &Rig,
    lib: &HandshapeLibrary,
    fps: f64,
) -> Result<(SourceClip, Vec<(usize, usize)>), GenerateError> {
    let parts = chained_parts(sign, rig, lib, fps)?;
    let n = parts.len();
    let mut kept = Vec::with_capacity(n);
    for (k, ((clip, (first, last)), part)) in parts.into_iter().zip(sign.parts()).enumerate() {
        // The first part from its start hold, the last to its end hold; a later part keeps its
        // way in from the part before (the transition between them).
        let from = if k == 0 { first } else { 0 };
        let to = last;
        let mut clip = clip.span(from, to);
        let span = (first - from, last - from);
        let mut held = clip.span(span.0, span.1);
        super::nonmanual::apply_nonmanual(&part.nonmanual, skeleton, &mut held);
        splice(&mut clip, &held, span.0);
        kept.push((clip, span));
    }
    Ok(super::parts::join_parts(kept))
}

/// Writes `held` (a span of `clip` starting at frame `at`, with its gestures) back into `clip`.
fn splice(clip: &mut SourceClip, held: &SourceClip, at: usize) {
    for (k, r) in held.rotations.iter().enumerate() {
        clip.rotations[at + k] = r.clone();
    }
    if let Some(face) = &held.face {
        let n = clip.frame_count();
        let faces = clip
            .face
            .get_or_insert_with(|| vec![signrt::face::NEUTRAL_FACE; n]);
        for (k, f) in face.iter().enumerate() {
            faces[at + k] = *f;
        }
    }
}

/// The plans a clip was made from, the clip and its useful span.
type Chosen = (Vec<HandPlan>, SourceClip, (usize, usize));

/// One part's clip and its useful span, its way in from rest or from `from`.
fn generate_part(
    sign: &SignDescription,
    rig: &Rig,
    lib: &HandshapeLibrary,
    fps: f64,
    from: Option<&FromPose>,
) -> Result<(SourceClip, (usize, usize)), GenerateError> {
    if !(fps.is_finite() && fps >= 5.0) {
        return Err(GenerateError::Sign {
            sign: sign.name.clone(),
            what: format!("fps {fps} must be at least 5"),
        });
    }
    let world_rest = rig.fk(&rig.rest_rotation);
    let body = Body::new(rig, &world_rest);
    let ((_, clip, span), sound) = choose_plans(sign, rig, lib, &world_rest, &body, fps, from)?;
    if sound || sign.is_static() {
        return Ok((clip, span));
    }
    // None sound: the slowest, whose joints turn least in a frame.
    let mut slowest = (clip, span);
    for scale in SLOWER {
        let slower = SignDescription {
            duration: (sign.duration * scale).min(MAX_SLOWED_S.max(sign.duration)),
            ..sign.clone()
        };
        let ((_, clip, span), sound) =
            choose_plans(&slower, rig, lib, &world_rest, &body, fps, from)?;
        if sound {
            return Ok((clip, span));
        }
        slowest = (clip, span);
    }
    Ok(slowest)
}

fn choose_plans(
    sign: &SignDescription,
    rig: &Rig,
    lib: &HandshapeLibrary,
    world_rest: &World,
    body: &Body,
    fps: f64,
    from: Option<&FromPose>,
) -> Result<(Chosen, bool), GenerateError> {
    let attempts = SWIVEL_LEVELS_DEG
        .iter()
        .map(|&d| Attempt {
            max_swivel_deg: d,
            tilt: true,
        })
        .chain([SWIVEL_COMFORT_DEG, 0.0].map(|d| Attempt {
            max_swivel_deg: d,
            tilt: false,
        }));
    let n = SWIVEL_LEVELS_DEG.len() + 2;
    let mut last = None;
    for (k, attempt) in attempts.enumerate() {
        let plans = plan_hands(sign, rig, lib, world_rest, body, attempt)?;
        let (clip, span) = generate_planned(sign, rig, world_rest, body, plans.clone(), fps, from)?;
        if clip_is_sound(rig, body, &clip) {
            return Ok(((plans, clip, span), true));
        }
        if k + 1 == n {
            last = Some((plans, clip, span));
        }
    }
    Ok((last.expect("the last attempt is always taken"), false))
}

/// How much longer a sign's movement is made when no plan makes it soundly at its own speed
/// (a hand that opens and closes, or a stroke beside the shoulder, faster than a joint turns
/// in a frame): a movement the arm cannot make that fast is made slower, up to three times as
/// long (and at most [`MAX_SLOWED_S`]).
const SLOWER: [f64; 3] = [1.5, 2.0, 3.0];
const MAX_SLOWED_S: f64 = 3.0;

/// The largest elbow swivel tried first, then smaller ones: a clip whose swivelled elbows make a
/// joint step too far between frames, or put a hand into the body or the other arm (the elbow's
/// turn moves the forearm, which the other hand passes on its way in and out), is made again
/// with the elbows nearer their natural place, down to the natural elbow; then, the same without
/// tilting the hand (a tilted hand can bring the wrist next to the shoulder, where the elbow
/// swings fast).
const SWIVEL_LEVELS_DEG: [f64; 4] = [SWIVEL_COMFORT_DEG, 30.0, 15.0, 0.0];
/// [`clip_is_sound`]'s bounds: a joint's rotation between frames, radians, and how far a
/// fingertip or the palm centre may go into the coarse body or the other arm's capsule, metres
/// (below the dictionary tests' 0.25 rad and 3 cm, for a margin).
const SOUND_STEP_RAD: f64 = 0.22;
const SOUND_DEPTH_M: f64 = 0.027;
/// And how close a wrist may come to the spine–neck line (the dictionary tests' 12 cm and a
/// margin; the IK keeps it [`super::body::TORSO_RADIUS_M`] away where it reaches).
const SOUND_WRIST_TORSO_M: f64 = 0.121;

/// Whether every frame's joint steps and hand points are within [`SOUND_STEP_RAD`] and
/// [`SOUND_DEPTH_M`].
fn clip_is_sound(rig: &Rig, body: &Body, clip: &SourceClip) -> bool {
    for (i, frame) in clip.rotations.iter().enumerate() {
        if i > 0
            && frame
                .iter()
                .zip(&clip.rotations[i - 1])
                .any(|(a, b)| a.angle_between(*b) > SOUND_STEP_RAD)
        {
            return false;
        }
        let w = rig.fk(frame);
        for (side, other) in [(Side::Left, Side::Right), (Side::Right, Side::Left)] {
            // The wrist outside the capsule the IK keeps it out of, with a margin.
            if body.torso_depth(w[rig.arm(side).hand].1, SOUND_WRIST_TORSO_M) > 0.0 {
                return false;
            }
            let o = rig.arm(other);
            let (s, e, h) = (w[o.upperarm].1, w[o.lowerarm].1, w[o.hand].1);
            let points = (0..5)
                .map(|f| rig.tip_in(&w, side, f))
                .chain(std::iter::once(rig.palm_centre(&w, side)));
            for p in points {
                let arm = super::body::arm_depth(p, s, e, h);
                if body.depth(p).max(arm) > SOUND_DEPTH_M {
                    return false;
                }
            }
        }
    }
    true
}

/// The clip of planned hands.
fn generate_planned(
    sign: &SignDescription,
    rig: &Rig,
    world_rest: &World,
    body: &Body,
    plans: Vec<HandPlan>,
    fps: f64,
    from: Option<&FromPose>,
) -> Result<(SourceClip, (usize, usize)), GenerateError> {
    // Transition lengths from the largest joint rotation between rest and the sign's poses.
    // Joints no hand drives (the idle arm of a one-handed sign) stay at the relaxed idle pose.
    let idle = rig.idle_rotation();
    // The pose at the end of `phases`, each arm solved through them in turn.
    let pose_through = |phases: &[Phase]| {
        let mut local = idle.clone();
        for p in &plans {
            let mut state = ArmState::at_rest(rig, world_rest, p.side);
            for &phase in phases {
                pose_hand(
                    p, phase, 0.0, rig, world_rest, body, &mut state, &mut local, None,
                );
            }
        }
        local
    };
    const TRACK_STEPS: usize = 24;
    let through_sign: Vec<Phase> = (0..=TRACK_STEPS)
        .map(|k| Phase::Sign(k as f64 / TRACK_STEPS as f64))
        .collect();
    let largest = |a: &[DQuat], b: &[DQuat]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| x.angle_between(*y))
            .fold(0.0, f64::max)
    };
    let transition = |angle: f64| {
        let frames = (angle * 1.875 / MAX_STEP_RAD).ceil() as usize;
        frames.max((MIN_TRANSITION_S * fps).ceil() as usize)
    };
    let start = pose_through(&through_sign[..1]);
    let end = pose_through(&through_sign);
    let mut plans = plans;
    for p in &mut plans {
        let hand = rig.arm(p.side).hand;
        p.hand_local = (start[hand], end[hand]);
    }
    let before = from.map_or(&idle, |f| &f.local);
    let timeline = Timeline {
        frames_in: transition(largest(before, &start)),
        frames_hold: (hold_seconds(sign) * fps).round() as usize,
        frames_move: (sign.duration * fps).round().max(1.0) as usize,
        frames_out: transition(largest(&end, &idle)),
    };
    let n = timeline.total();
    let mut rotations: Vec<Vec<DQuat>> = Vec::with_capacity(n);
    let mut states: Vec<ArmState> = plans
        .iter()
        .map(|p| match from {
            Some(f) => ArmState::at(f.world[rig.arm(p.side).lowerarm].1),
            None => ArmState::at_rest(rig, world_rest, p.side),
        })
        .collect();
    for i in 0..n {
        let phase = timeline.phase(i);
        // Joints no hand drives: from the part before's pose to idle on the way in.
        let mut local = match (from, phase) {
            (Some(f), Phase::In(u)) => f
                .local
                .iter()
                .zip(&idle)
                .map(|(a, b)| a.slerp(*b, min_jerk(u)))
                .collect(),
            _ => idle.clone(),
        };
        for (p, state) in plans.iter_mut().zip(states.iter_mut()) {
            if matches!(phase, Phase::Sign(_)) && state.hand.is_none() {
                state.hand = Some(p.hand_local.0);
            }
            // The way out starts from the wrist's last turn in the sign as made (the tracked,
            // step-bounded turn of a hand that turns may end short of the planned one).
            if matches!(phase, Phase::Out(_)) {
                if let Some(h) = state.hand.take() {
                    p.hand_local.1 = h;
                }
            }
            pose_hand(
                p,
                phase,
                i as f64 / fps,
                rig,
                world_rest,
                body,
                state,
                &mut local,
                from,
            );
        }
        if let Some(prev) = rotations.last() {
            for (q, p) in local.iter_mut().zip(prev) {
                if q.dot(*p) < 0.0 {
                    *q = -*q;
                }
            }
        }
        if local.iter().any(|q| !q.is_finite()) {
            return Err(GenerateError::Sign {
                sign: sign.name.clone(),
                what: format!("non-finite rotation at frame {i}"),
            });
        }
        rotations.push(local);
    }
    let joints = rig.parents.len();
    let span = (
        timeline.frames_in,
        timeline.frames_in + 2 * timeline.frames_hold + timeline.frames_move,
    );
    let clip = SourceClip {
        frame_time: 1.0 / fps,
        translations: vec![rig.rest_translation.clone(); n],
        rotation_dofs: vec![Vec::new(); n],
        translation_channels: vec![false; joints],
        rotations,
        face: None,
    };
    Ok((clip, span))
}

/// The frame index where the start hold begins, and the contact targets (for tests and tools).
pub fn hold_targets(
    sign: &SignDescription,
    rig: &Rig,
    lib: &HandshapeLibrary,
    fps: f64,
) -> Result<Vec<(Side, DVec3, Contact)>, GenerateError> {
    let world_rest = rig.fk(&rig.rest_rotation);
    let body = Body::new(rig, &world_rest);
    let ((plans, _, _), _) = choose_plans(sign, rig, lib, &world_rest, &body, fps, None)?;
    Ok(plans
        .into_iter()
        .map(|p| (p.side, p.target, p.spec.contact))
        .collect())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::super::description::parse_signs;
    use super::super::test_rig::rig;
    use super::*;

    const SIGNS: &str = r#"
[signs.a]
source = "test"
handshape = "finger2"
location = "chest near"
palm = "down"
direction = "left"
movement = "straight out small"
[signs.b]
source = "test"
hands = "symmetric"
handshape = "flat"
location = "neutral"
palm = "in"
direction = "up"
movement = "circle out small repeat 2"
duration = 1.0
# The index across the chin, palm down (palm in, the wrist of the 0.31 m arm would sit 16 cm from
# the shoulder joint: folded past the arm's comfortable range, so the generator eases it away).
[signs.c]
source = "test"
handshape = "finger2"
location = "chin touch"
contact = "index"
palm = "down"
direction = "left"
movement = "wiggle"
[signs.d]
source = "test"
hands = "both"
handshape = "flat"
location = "neutral"
palm = "down"
direction = "out"
movement = "arc left medium repeat 2"
[signs.d.nondominant]
handshape = "fist"
location = "belly far"
palm = "right"
direction = "out"
"#;

    fn point(rig: &Rig, world: &World, side: Side, c: Contact) -> DVec3 {
        match c {
            Contact::Palm => rig.palm_centre(world, side),
            Contact::Tip(f) => rig.tip_in(world, side, f),
            Contact::Wrist => world[rig.arm(side).hand].1,
        }
    }

    #[test]
    fn clips_are_continuous_clear_of_the_torso_and_reach_their_targets() {
        let rig = rig();
        let lib = HandshapeLibrary::builtin();
        let world_rest = rig.fk(&rig.rest_rotation);
        let body = Body::new(&rig, &world_rest);
        for (name, sign) in parse_signs(SIGNS, "t").unwrap() {
            let clip = generate_on(&sign, &rig, &lib, 30.0).unwrap();
            check_clip(&rig, &body, &name, &clip);
            // The first frame of the start hold reaches the place.
            let hold = clip_hold_frame(&sign, 30.0, &rig, &lib);
            // The useful span runs from that frame to the end hold's last frame, after which
            // the return to rest begins.
            let (_, (first, last)) = generate_spanned(&sign, &rig, &lib, 30.0).unwrap();
            let hold_frames = (hold_seconds(&sign) * 30.0).round() as usize;
            let moved = |a: usize, b: usize| {
                clip.rotations[a]
                    .iter()
                    .zip(&clip.rotations[b])
                    .map(|(p, q)| p.angle_between(*q))
                    .fold(0.0, f64::max)
            };
            for k in (first..first + hold_frames).chain(last - hold_frames..last) {
                // Still up to the IK's convergence (1e-6 rad moves a fingertip by under a micrometre).
                assert!(
                    moved(k, k + 1) < 1e-6,
                    "{name}: a hold moves at {k}: {}",
                    moved(k, k + 1)
                );
            }
            assert!(
                moved(last, last + 1) > 1e-6,
                "{name}: no return after {last}"
            );
            assert!(moved(first - 1, first) > 1e-6, "{name}: span starts late");
            let world = rig.fk(&clip.rotations[hold]);
            for (side, target, c) in hold_targets(&sign, &rig, &lib, 30.0).unwrap() {
                let p = point(&rig, &world, side, c);
                assert!(
                    p.distance(target) < 0.01,
                    "{name} {side:?}: {} m off",
                    p.distance(target)
                );
            }
        }
    }

    #[test]
    fn the_neutral_space_holds_an_upright_hand_nearer_and_higher() {
        let rig = rig();
        let body = Body::new(&rig, &rig.fk(&rig.rest_rotation));
        for side in [Side::Left, Side::Right] {
            let (base, out) = body.place("neutral", side).unwrap();
            let at = |fingers: DVec3| body.place_for_hand("neutral", side, fingers).unwrap();
            // Level: where the forearm lies forward.
            for level in [DVec3::Z, DVec3::X] {
                assert_eq!(at(level), (base, out));
            }
            // Straight down: lower and farther out by the downward shift, part of it for a hand
            // half down.
            let (down, down_out) = at(DVec3::NEG_Y);
            assert_eq!(down_out, out);
            assert!((base.y - down.y - super::super::body::DOWNWARD_LOWER_M).abs() < 1e-12);
            assert!((down.z - base.z - super::super::body::DOWNWARD_FARTHER_M).abs() < 1e-12);
            let (half_down, _) = at(DVec3::new(0.0, -0.6, 0.8));
            assert!(half_down.y > down.y && half_down.y < base.y);
            // Straight up: the full shift; half up: part of it, along the same line.
            let (up, up_out) = at(DVec3::Y);
            assert_eq!(up_out, out);
            assert!((up.y - base.y - super::super::body::UPRIGHT_HIGHER_M).abs() < 1e-12);
            assert!((base.z - up.z - super::super::body::UPRIGHT_NEARER_M).abs() < 1e-12);
            assert_eq!(up.x, base.x);
            let (half, _) = at(DVec3::new(0.0, 0.5, 0.75_f64.sqrt()));
            assert!((half - base).length() > 0.0 && (half - base).length() < (up - base).length());
            // No other place moves.
            for place in ["neutral-high", "chest", "spelling", "mouth"] {
                assert_eq!(
                    body.place_for_hand(place, side, DVec3::Y),
                    body.place(place, side)
                );
            }
        }
    }

    /// Distance from `p` to the triangle `a b c` (the closest point by its region, as in
    /// Ericson, Real-Time Collision Detection, 5.1.5).
    fn to_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
        let (ab, ac, ap) = (b - a, c - a, p - a);
        let (d1, d2) = (ab.dot(ap), ac.dot(ap));
        if d1 <= 0.0 && d2 <= 0.0 {
            return p.distance(a);
        }
        let bp = p - b;
        let (d3, d4) = (ab.dot(bp), ac.dot(bp));
        if d3 >= 0.0 && d4 <= d3 {
            return p.distance(b);
        }
        let cp = p - c;
        let (d5, d6) = (ab.dot(cp), ac.dot(cp));
        if d6 >= 0.0 && d5 <= d6 {
            return p.distance(c);
        }
        let vc = d1 * d4 - d3 * d2;
        if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
            return p.distance(a + ab * (d1 / (d1 - d3)));
        }
        let vb = d5 * d2 - d1 * d6;
        if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
            return p.distance(a + ac * (d2 / (d2 - d6)));
        }
        let va = d3 * d6 - d5 * d4;
        if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
            return p.distance(b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))));
        }
        let denom = 1.0 / (va + vb + vc);
        p.distance(a + ab * (vb * denom) + ac * (vc * denom))
    }

    /// The places on the body (not the signing space) lie on the avatar's skin: each within
    /// 1 cm of its mesh, and 3 cm along the place's outward direction at least 2 cm farther
    /// from it. (The table was 4-7 cm off on the face before issue #10: "mouth" was at the nose,
    /// "eyes" at the forehead, "chest" 5 cm in front of it.)
    #[test]
    fn body_places_lie_on_the_avatars_skin() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../assets/avatar/mpfb2-body.srav"
        );
        let avatar = signrt::Avatar::decode(&std::fs::read(path).unwrap()).unwrap();
        let rig = Rig::new(&avatar.skeleton).unwrap();
        let world = rig.fk(&rig.rest_rotation);
        // The mesh is bound in the rest pose.
        for (j, inv) in avatar.inverse_bind.iter().enumerate() {
            let bind = inv.inverse().translation.as_dvec3();
            assert!(
                bind.distance(world[j].1) < 1e-3,
                "joint {j} not bound at rest"
            );
        }
        let body = Body::new(&rig, &world);
        let v = |i: u16| DVec3::from(avatar.mesh.positions[i as usize].map(f64::from));
        let to_skin = |p: DVec3| {
            avatar
                .mesh
                .indices
                .chunks(3)
                .map(|t| to_triangle(p, v(t[0]), v(t[1]), v(t[2])))
                .fold(f64::MAX, f64::min)
        };
        let places = [
            "head-top", "forehead", "eyes", "nose", "mouth", "chin", "cheek", "ear", "earlobe",
            "neck", "shoulder", "chest", "belly",
        ];
        let mut failures = Vec::new();
        for place in places {
            for side in [Side::Left, Side::Right] {
                let (p, out) = body.place(place, side).unwrap();
                let (on, off) = (to_skin(p), to_skin(p + out * 0.03));
                if on > 0.01 || off < on + 0.02 {
                    failures.push(format!(
                        "{place} ({side:?}): {:.1} cm from the skin, {:.1} cm 3 cm out",
                        on * 100.0,
                        off * 100.0
                    ));
                }
            }
        }
        assert!(failures.is_empty(), "{}", failures.join("\n"));
    }

    /// The start hold's first frame: the first of the generator's useful span.
    const LANGUAGE: &str = r#"
[signs.base]
source = "test: a Y hand comes down onto the other palm"
hands = "both"
handshape = "thumb-pinky"
location = "neutral-high"
end_location = "other-palm touch"
contact = "pinky"
palm = "left"
direction = "up"
[signs.base.nondominant]
handshape = "flat"
location = "neutral"
palm = "up"
direction = "right"

[signs.tap]
source = "test: the index taps the back of the other hand twice"
hands = "both"
handshape = "finger2"
location = "other-back touch"
contact = "index"
palm = "left"
direction = "down"
movement = "straight up small repeat 2"
[signs.tap.nondominant]
handshape = "flat"
location = "neutral"
palm = "down"
direction = "right"

[signs.away]
source = "test: the index from the temple out"
handshape = "finger2"
location = "forehead touch"
contact = "index"
end_location = "neutral-high"
palm = "left"
direction = "up"

[signs.wave]
source = "test: both hands up and down in turn"
hands = "symmetric"
handshape = "flat"
location = "neutral"
palm = "down"
direction = "out"
movement = "straight up small repeat 2 alternating"
duration = 0.8

[signs.turn]
source = "test: the wrist turns palm down to palm toward the midline and back, twice"
handshape = "flat"
location = "neutral"
palm = "down"
direction = "out"
end_palm = "left"
movement = "repeat 2"
duration = 0.9

[signs.flip]
source = "test: the wrist flips palm down to palm up"
handshape = "flat"
location = "neutral"
palm = "down"
direction = "out"
end_palm = "up"
duration = 0.7

[signs.chain]
source = "test: right, then down"
handshape = "finger2"
location = "neutral-high"
palm = "out"
direction = "up"
movement = "straight right medium then straight down medium"
duration = 0.8
"#;

    /// What issue #22 added to the language, measured on generated clips: a hand on the other
    /// hand's palm or back within 2 cm of its skin (the generator's contact: both hands'
    /// surfaces the description's distance apart); a movement that ends at its end place; an
    /// alternating pair that moves against each other; a wrist that turns to its end palm and
    /// back; movements chained with `then` that end where their offsets add up to.
    #[test]
    fn the_dictionarys_ways_of_moving_are_generated() {
        let rig = rig();
        let lib = HandshapeLibrary::builtin();
        let world_rest = rig.fk(&rig.rest_rotation);
        let body = Body::new(&rig, &world_rest);
        let signs: std::collections::HashMap<String, SignDescription> =
            parse_signs(LANGUAGE, "t").unwrap().into_iter().collect();
        let gen = |name: &str| {
            let sign = &signs[name];
            let (clip, span) = generate_spanned(sign, &rig, &lib, 30.0).unwrap();
            check_clip(&rig, &body, name, &clip);
            (sign, clip, span)
        };
        let hand_to_hand = |sign: &SignDescription, world: &World, place: &str| {
            let p = point(&rig, world, Side::Right, sign.dominant.contact);
            let q = crate::check::other_hand_point(&rig, world, Side::Left, place).unwrap();
            p.distance(q) - 2.0 * super::super::hand_plan::HAND_HALF_THICKNESS_M
        };
        // On the base: at the end hold for `base`, at both holds for `tap`.
        let (sign, clip, (_, last)) = gen("base");
        let gap = hand_to_hand(sign, &rig.fk(&clip.rotations[last]), "other-palm");
        assert!(gap.abs() < 0.02, "base: {gap} m off the other palm");
        let (sign, clip, (first, last)) = gen("tap");
        for f in [first, last] {
            let gap = hand_to_hand(sign, &rig.fk(&clip.rotations[f]), "other-back");
            // The tap ends up to its stroke (5 cm) above the back.
            assert!(
                (-0.02..0.07).contains(&gap),
                "tap frame {f}: {gap} m off the back"
            );
        }
        let first_gap = hand_to_hand(sign, &rig.fk(&clip.rotations[first]), "other-back");
        assert!(
            first_gap.abs() < 0.02,
            "tap: starts {first_gap} m off the back"
        );
        // To the end place: the contact point ends at the neutral-high place.
        let (sign, clip, (first, last)) = gen("away");
        let end = body
            .place_for_hand("neutral-high", Side::Right, sign.dominant.direction)
            .unwrap()
            .0;
        let start = body.place("forehead", Side::Right).unwrap().0;
        let at = |f: usize| {
            point(
                &rig,
                &rig.fk(&clip.rotations[f]),
                Side::Right,
                sign.dominant.contact,
            )
        };
        assert!(
            at(first).distance(start) < 0.02,
            "away: starts {} m off the temple",
            at(first).distance(start)
        );
        assert!(
            at(last).distance(end) < 0.03,
            "away: ends {} m off its place: {:?} vs {:?} (start {:?})",
            at(last).distance(end),
            at(last),
            end,
            at(first)
        );
        // Alternating: over the movement the two hands' heights change against each other.
        let (_, clip, (first, last)) = gen("wave");
        let height = |f: usize, side: Side| rig.fk(&clip.rotations[f])[rig.arm(side).hand].1.y;
        let mid = first + (last - first) / 3;
        let (dr, dl) = (
            height(mid, Side::Right) - height(first, Side::Right),
            height(mid, Side::Left) - height(first, Side::Left),
        );
        assert!(
            dr * dl < 0.0 && dr.abs() > 0.01 && dl.abs() > 0.01,
            "wave: {dr} {dl}"
        );
        // The wrist turns palm up at the first stroke's end and back to palm down.
        let (sign, clip, (first, last)) = gen("turn");
        let palm = |f: usize| {
            let w = rig.fk(&clip.rotations[f]);
            w[rig.arm(Side::Right).hand].0 * rig.arm(Side::Right).palm_normal_local
        };
        let holds = hold_seconds(sign) * 30.0;
        let moving = (last - first) as f64 - 2.0 * holds;
        let peak = first + (holds + moving / 3.0).round() as usize;
        assert!(palm(first).y < -0.5, "turn: starts palm {:?}", palm(first));
        assert!(
            palm(peak).x > 0.6,
            "turn: palm {:?} at the first stroke's end",
            palm(peak)
        );
        let back = first + (holds + 2.0 * moving / 3.0).round() as usize;
        assert!(
            palm(back).y < -0.5,
            "turn: palm {:?} at the second stroke's end",
            palm(back)
        );
        assert!(
            palm(last).x > 0.6,
            "turn: ends palm {:?} (three strokes)",
            palm(last)
        );
        let (_, clip, (first, last)) = gen("flip");
        let palm = |f: usize| {
            let w = rig.fk(&clip.rotations[f]);
            w[rig.arm(Side::Right).hand].0 * rig.arm(Side::Right).palm_normal_local
        };
        assert!(
            palm(first).y < -0.5 && palm(last).y > 0.5,
            "flip: {:?} → {:?}",
            palm(first),
            palm(last)
        );
        // Chained: the wrist ends right of and below where it started by the two strokes.
        let (_, clip, (first, last)) = gen("chain");
        let wrist = |f: usize| rig.fk(&clip.rotations[f])[rig.arm(Side::Right).hand].1;
        let moved = wrist(last) - wrist(first);
        assert!(moved.x < -0.06 && moved.y < -0.06, "chain: moved {moved:?}");
    }

    pub(crate) fn clip_hold_frame(
        sign: &SignDescription,
        fps: f64,
        rig: &Rig,
        lib: &HandshapeLibrary,
    ) -> usize {
        generate_spanned(sign, rig, lib, fps).unwrap().1 .0
    }

    pub(crate) fn check_clip(rig: &Rig, body: &Body, name: &str, clip: &SourceClip) {
        if let Some(problem) = clip_problem(rig, body, name, clip) {
            panic!("{problem}");
        }
    }

    /// The first thing wrong with a clip, if any: a rotation not a unit quaternion, a joint
    /// turning more than 0.25 rad between frames, a wrist inside the torso.
    pub(crate) fn clip_problem(
        rig: &Rig,
        body: &Body,
        name: &str,
        clip: &SourceClip,
    ) -> Option<String> {
        for (i, frame) in clip.rotations.iter().enumerate() {
            for q in frame {
                if !(q.is_finite() && (q.length() - 1.0).abs() < 1e-6) {
                    return Some(format!("{name} frame {i}: not a unit rotation"));
                }
            }
            if i > 0 {
                for (j, (a, b)) in frame.iter().zip(&clip.rotations[i - 1]).enumerate() {
                    let step = a.angle_between(*b);
                    if step > 0.25 {
                        return Some(format!(
                            "{name} frame {i} of {} joint {j}: step {step} rad",
                            clip.rotations.len()
                        ));
                    }
                }
            }
            let world = rig.fk(frame);
            for side in [Side::Left, Side::Right] {
                let w = world[rig.arm(side).hand].1;
                if body.outside_torso(w, 0.12) != w {
                    return Some(format!(
                        "{name} frame {i}: {side:?} wrist {w:?} inside the torso"
                    ));
                }
            }
        }
        None
    }
}
