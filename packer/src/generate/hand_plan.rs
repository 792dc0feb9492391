//! Each hand's plan for a sign ([`HandPlan`], [`plan_hands`]): the handshapes, the contact point
//! in the hand's frame, the place's target, the hand's orientation as the wrist can hold it and
//! the elbow's swivel at the movement's start and end (a signer's natural elbow, turned only
//! where the orientation that buys outweighs the posture it costs), the hand kept out of the body
//! and off the face ([`keep_clear`]) and, for hands that meet, against the other hand
//! ([`place_on_other_hand`]). Also the arm's IK for a wrist target that the plan and the
//! per-frame solve share ([`solve_arm`]), and the movement's path ([`path_offset`]).

use glam::{DMat3, DQuat, DVec3};

use super::body::{Body, CONTACT_ALLOWANCE_M, TORSO_RADIUS_M};
use super::description::{
    on_other_hand, Contact, HandSpec, Hands, Movement, Path3, SignDescription,
};
use super::handshape::{HandAngles, HandAxes, HandshapeLibrary};
use super::ik::{arm_lengths, fabrik_arm, pose_arm_swivelled, swivelled_pole};
use super::limits::{limited_joints, LimitedJoint};
use super::timeline::{min_jerk, Phase};
use super::{GenerateError, Rig, Side, World};

/// The orthonormal frame whose first axis is `a` and whose second is `b` made perpendicular to it.
fn frame(a: DVec3, b: DVec3) -> DMat3 {
    let a = a.normalize();
    let c = a.cross(b).normalize();
    DMat3::from_cols(a, c.cross(a), c)
}

/// Half the thickness of the hand and fingers, from the bone line to the skin (coarse), metres.
pub const HAND_HALF_THICKNESS_M: f64 = 0.012;
/// The steepest tilt [`keep_clear`] gives a hand about its contact point before it moves the
/// hand away from the body instead.
const MAX_TILT_DEG: f64 = 60.0;

/// Share of the arm's length (shoulder to wrist, straight) from which wrist targets are eased in
/// toward [`REACH_LIMIT`], and the limit itself: at 0.985 the elbow stays bent by about 20°. Near
/// full extension the elbow's flexion changes ever faster for the same hand travel (its derivative
/// grows without bound at the straight arm), so a target moving past the reach would snap the
/// elbow straight within a frame or two; the soft limit keeps that rate bounded.
const REACH_KNEE: f64 = 0.90;
const REACH_LIMIT: f64 = 0.985;
/// The same at the near end: from the elbow limit's shortest reach up to this multiple of it.
const NEAR_KNEE: f64 = 1.15;

/// A smooth (C¹) saturation of `x` above `knee` toward `limit`.
fn soft_above(x: f64, knee: f64, limit: f64) -> f64 {
    if x <= knee {
        x
    } else {
        knee + (limit - knee) * ((x - knee) / (limit - knee)).tanh()
    }
}

/// `wrist` moved along the line from the shoulder into the arm's comfortable range: targets the
/// arm could only reach straight (or not at all), or only folded to its elbow limit, are eased to
/// a distance it reaches with the elbow neither straight nor fully folded. Targets well inside
/// the range are unchanged.
pub fn within_comfortable_reach(shoulder: DVec3, wrist: DVec3, (upper, fore): (f64, f64)) -> DVec3 {
    let to = wrist - shoulder;
    let d = to.length();
    if d < 1e-9 {
        return wrist;
    }
    let max = upper + fore;
    let min = folded_reach((upper, fore));
    let far = soft_above(d, REACH_KNEE * max, REACH_LIMIT * max);
    // Mirror image for the near end: saturate the distance below NEAR_KNEE·min toward min.
    let near_knee = NEAR_KNEE * min;
    let r = if far < near_knee {
        2.0 * near_knee
            - soft_above(
                2.0 * near_knee - far,
                near_knee,
                2.0 * near_knee - min * 1.02,
            )
    } else {
        far
    };
    shoulder + to * (r / d)
}

/// The shoulder-to-wrist distance of the arm folded to its elbow limit.
fn folded_reach((upper, fore): (f64, f64)) -> f64 {
    let interior = (180.0 - super::ik::ELBOW_MAX_FLEXION_DEG).to_radians();
    (upper * upper + fore * fore - 2.0 * upper * fore * interior.cos()).sqrt()
}

/// One hand's resolved plan.
#[derive(Clone)]
pub(super) struct HandPlan {
    pub(super) side: Side,
    pub(super) axes: HandAxes,
    pub(super) start: HandAngles,
    pub(super) end: HandAngles,
    /// Hand world rotation while signing.
    pub(super) orientation: DQuat,
    /// The hand world rotation the description asks for (palm and finger direction).
    pub(super) described: DQuat,
    /// The one it asks for at the movement's end, where the hand turns (`end_palm`,
    /// `end_direction`); `aim` is then that, tilted as the start is.
    pub(super) end_described: Option<DQuat>,
    /// The elbow's swivel (radians about the shoulder–wrist line, from the natural elbow of
    /// [`super::ik::pole`]) at the movement's start and end, chosen so the wrist can give the
    /// hand its orientation; the transitions turn it in from and back out to 0.
    pub(super) swivel: (f64, f64),
    /// The largest swivel the plan may choose, radians.
    pub(super) max_swivel: f64,
    /// Whether a hand in the body or over the face is tilted ([`keep_clear`]).
    pub(super) tilt: bool,
    /// Wrist target at the start of the movement.
    pub(super) wrist_start: DVec3,
    /// The wrist where the movement ends (the contact point at its place moved by the path, the
    /// hand as the wrist holds it there).
    pub(super) wrist_end: DVec3,
    /// The hand world rotation the arm is fitted for: the described one, or the tilt of it that
    /// keeps the hand out of the body ([`keep_clear`]); `orientation` is what the wrist reaches
    /// of it at the start, and what it aims for through the movement (the hand's clearance of
    /// the body is checked for that).
    pub(super) aim: DQuat,
    /// The contact point's target (for tests and the hold check).
    pub(super) target: DVec3,
    pub(super) spec: HandSpec,
    pub(super) lengths: (f64, f64),
    /// In the hand's frame, from the wrist: the contact point.
    pub(super) offset: DVec3,
    /// In the hand's frame, from the wrist: the finger joints, fingertips and palm centre with
    /// the start handshape, then the same with the end handshape.
    pub(super) points: Vec<DVec3>,
    /// Away from the body at the place.
    pub(super) out: DVec3,
    /// The upper arm's and the lower arm's joints.
    pub(super) arm_joints: (usize, usize),
    /// The clavicle (the shoulder girdle the arm hangs from).
    pub(super) clavicle: usize,
    /// The arm's and hand's joint limits.
    pub(super) limits: Vec<LimitedJoint>,
    /// The hand's local rotation (under the forearm) at the movement's start and end.
    pub(super) hand_local: (DQuat, DQuat),
    /// Hands that meet (both at `other-hand`) part sideways by this offset on the way in and out:
    /// the wrist's path bulges by it at the transition's middle. Zero otherwise.
    pub(super) part: DVec3,
}

/// Where the movement's strokes are at `u` ∈ [0, 1] of the movement phase, 0 at the start's
/// end of the stroke and 1 at the far end: a movement repeated `r` times goes out and back
/// (2r − 1 strokes, each eased by minimum jerk, ending out), as strokes along a path do and a
/// hand that opens and closes, or turns to and fro, does with its shape and orientation.
pub fn stroke(m: &Movement, u: f64) -> f64 {
    let r = m.repeat.max(1) as f64;
    let segs = 2.0 * r - 1.0;
    let x = u.clamp(0.0, 1.0) * segs;
    let k = x.floor().min(segs - 1.0);
    let e = min_jerk(x - k);
    if (k as u32).is_multiple_of(2) {
        e
    } else {
        1.0 - e
    }
}

/// How far the hand's shape and orientation have gone from the start's toward the end's at `u`:
/// with the strokes ([`stroke`]) where the movement repeats (the fingers open and close, the
/// wrist turns to and fro), else once over the whole movement.
pub fn state_progress(m: &Movement, u: f64) -> f64 {
    if m.repeat > 1 && m.then.is_empty() && !matches!(m.path, Path3::Circle(..)) {
        stroke(m, u)
    } else {
        min_jerk(u)
    }
}

/// The bulge of an arc stroke of length `len` along `d` (unit) at `along` ∈ [0, 1] of it:
/// upward, or outward for a vertical stroke.
fn arc_bulge(d: DVec3, len: f64, along: f64) -> DVec3 {
    let up = if d.y.abs() > 0.7 { DVec3::Z } else { DVec3::Y };
    let up = (up - d * up.dot(d)).normalize();
    up * (0.35 * len * (std::f64::consts::PI * along).sin())
}

/// The movement's offset at `u` ∈ [0, 1] of the movement phase (world, metres). Movements
/// chained with `then` ([`Movement::then`]) share the phase equally, each starting where the one
/// before ended. A hand that alternates with the other ([`Movement::alternating`]) makes the same
/// path turned round (point reflected), so the two are half a cycle apart. A path to a place not
/// yet resolved ([`Path3::To`]) has no offset.
pub fn path_offset(spec: &HandSpec, u: f64) -> DVec3 {
    let m = &spec.movement;
    let off = if m.then.is_empty() {
        segment_offset(m, u)
    } else {
        let segs = 1 + m.then.len();
        let x = u.clamp(0.0, 1.0) * segs as f64;
        let k = (x.floor() as usize).min(segs - 1);
        let seg = |i: usize| if i == 0 { m } else { &m.then[i - 1] };
        (0..k).map(|i| segment_offset(seg(i), 1.0)).sum::<DVec3>()
            + segment_offset(seg(k), x - k as f64)
    };
    if m.alternating {
        -off
    } else {
        off
    }
}

/// One movement's offset at `u` ∈ [0, 1] of its share of the phase.
fn segment_offset(m: &Movement, u: f64) -> DVec3 {
    let r = m.repeat.max(1) as f64;
    match &m.path {
        Path3::None | Path3::To { .. } => DVec3::ZERO,
        Path3::Straight(d, s) | Path3::Arc(d, s) => {
            let along = stroke(m, u);
            let len = s.metres();
            let mut off = *d * (along * len);
            if matches!(m.path, Path3::Arc(..)) {
                off += arc_bulge(*d, len, along);
            }
            off
        }
        Path3::Line { offset, arc } => {
            let along = stroke(m, u);
            let len = offset.length();
            let mut off = *offset * along;
            if *arc && len > 1e-6 {
                off += arc_bulge(*offset / len, len, along);
            }
            off
        }
        Path3::Circle(axis, s) => {
            let radius = 0.5 * s.metres();
            let e1 = if axis.y.abs() > 0.7 {
                DVec3::Z
            } else {
                DVec3::Y
            };
            let e1 = (e1 - *axis * e1.dot(*axis)).normalize();
            let e2 = axis.cross(e1);
            let phi = std::f64::consts::TAU * r * min_jerk(u);
            // Starts at the location: the centre is one radius along −e1.
            e1 * (radius * (phi.cos() - 1.0)) + e2 * (radius * phi.sin())
        }
    }
}

fn angles_for(
    rig: &Rig,
    lib: &HandshapeLibrary,
    axes: &HandAxes,
    side: Side,
    name: &str,
) -> Result<HandAngles, GenerateError> {
    Ok(axes.resolve(rig, side, lib.get(name)?))
}

#[allow(clippy::too_many_arguments)]
fn plan_hand(
    sign: &SignDescription,
    spec: &HandSpec,
    side: Side,
    rig: &Rig,
    lib: &HandshapeLibrary,
    world_rest: &World,
    body: &Body,
    max_swivel: f64,
) -> Result<HandPlan, GenerateError> {
    let err = |what: String| GenerateError::Sign {
        sign: sign.name.clone(),
        what,
    };
    let axes = HandAxes::new(rig, side);
    let start = angles_for(rig, lib, &axes, side, &spec.handshape)?;
    let end = match &spec.end_handshape {
        Some(n) => angles_for(rig, lib, &axes, side, n)?,
        None => start,
    };
    let arm = rig.arm(side);
    let orientation_of = |direction: DVec3, palm: DVec3| {
        let m =
            frame(direction, palm) * frame(arm.finger_dir_local, arm.palm_normal_local).transpose();
        DQuat::from_mat3(&m).normalize()
    };
    let orientation = orientation_of(spec.direction, spec.palm);
    let end_described = spec.end_orientation.map(|(p, d)| orientation_of(d, p));
    // The contact point in the hand's frame, with the handshape applied.
    let mut local = rig.rest_rotation.clone();
    axes.apply(rig, side, &start, &mut local);
    let w = rig.fk(&local);
    let (hr, hp) = w[arm.hand];
    let point = match spec.contact {
        Contact::Palm => rig.palm_centre(&w, side),
        Contact::Tip(f) => rig.tip_in(&w, side, f),
        Contact::Wrist => hp,
    };
    let offset = hr.conjugate() * (point - hp);
    let mut points = Vec::new();
    for shape in [&start, &end] {
        let mut local = rig.rest_rotation.clone();
        axes.apply(rig, side, shape, &mut local);
        let w = rig.fk(&local);
        let (hr, hp) = w[arm.hand];
        let joints = arm.fingers.iter().flatten().map(|&j| w[j].1);
        let tips = (0..5).map(|f| rig.tip_in(&w, side, f));
        for p in joints
            .chain(tips)
            .chain(std::iter::once(rig.palm_centre(&w, side)))
        {
            points.push(hr.conjugate() * (p - hp));
        }
    }
    // A place on the other hand is found once that hand is planned ([`place_on_base`]): until
    // then the hand waits where hands meet.
    let place_now = |place: &str| {
        if on_other_hand(place) {
            "other-hand"
        } else {
            place
        }
        .to_string()
    };
    let resolve = |place: &str, distance: f64| {
        body.place_for_hand(&place_now(place), side, spec.direction)
            .map(|(base, out)| (base + out * distance, out))
            .ok_or_else(|| err(format!("unknown place {place:?}")))
    };
    let (target, out) = resolve(&spec.location.place, spec.location.distance.offset())?;
    let mut spec = spec.clone();
    if let (Path3::To { arc }, Some(end)) = (&spec.movement.path, &spec.end_location) {
        // Either end on the other hand: [`place_on_base`] resolves the path.
        if !on_other_hand(&end.place) && !on_other_hand(&spec.location.place) {
            let (end_target, _) = resolve(&end.place, end.distance.offset())?;
            spec.movement.path = Path3::Line {
                offset: end_target - target,
                arc: *arc,
            };
        }
    }
    let wrist_start = target - orientation * offset;
    Ok(HandPlan {
        side,
        axes,
        start,
        end,
        orientation,
        described: orientation,
        end_described,
        swivel: (0.0, 0.0),
        max_swivel,
        tilt: true,
        wrist_start,
        wrist_end: wrist_start,
        aim: orientation,
        target,
        spec,
        lengths: arm_lengths(rig, world_rest, side),
        offset,
        points,
        out,
        arm_joints: (arm.upperarm, arm.lowerarm),
        clavicle: arm.clavicle,
        part: DVec3::ZERO,
        limits: limited_joints(rig, side),
        hand_local: (DQuat::IDENTITY, DQuat::IDENTITY),
    })
}

/// Both hands' plans: each hand on its place, then the dominant hand put against the
/// non-dominant one when both are at `other-hand`, then each kept clear of the body.
pub(super) fn plan_hands(
    sign: &SignDescription,
    rig: &Rig,
    lib: &HandshapeLibrary,
    world_rest: &World,
    body: &Body,
    attempt: Attempt,
) -> Result<Vec<HandPlan>, GenerateError> {
    let max_swivel = attempt.max_swivel_deg.to_radians();
    let mut plans = vec![plan_hand(
        sign,
        &sign.dominant,
        Side::Right,
        rig,
        lib,
        world_rest,
        body,
        max_swivel,
    )?];
    if let Some(nd) = &sign.nondominant {
        plans.push(plan_hand(
            sign,
            nd,
            Side::Left,
            rig,
            lib,
            world_rest,
            body,
            max_swivel,
        )?);
    }
    for p in &mut plans {
        p.tilt = attempt.tilt;
        fit_wrist(rig, p, world_rest, body);
    }
    if sign.hands == Hands::Both
        && plans.len() == 2
        && plans.iter().all(|p| p.spec.location.place == "other-hand")
    {
        let (d, nd) = plans.split_at_mut(1);
        place_on_other_hand(rig, &mut d[0], &mut nd[0], world_rest, body);
    }
    // Mirrored hands that meet (人's index fingers, 家's roof): each on its own side of the
    // midline, their contact points the description's distance apart (touching skin to skin),
    // not both on the one point.
    if sign.hands == Hands::Symmetric
        && plans.len() == 2
        && plans.iter().all(|p| p.spec.location.place == "other-hand")
    {
        for p in &mut plans {
            let apart = HAND_HALF_THICKNESS_M + 0.5 * p.spec.location.distance.offset();
            p.target += DVec3::X * (p.side.sign() * apart);
            p.wrist_start = p.target - p.orientation * p.offset;
            p.part = DVec3::X * (p.side.sign() * PART_M);
            fit_wrist(rig, p, world_rest, body);
        }
    }
    let on_base = |s: &HandSpec| {
        std::iter::once(&s.location)
            .chain(&s.end_location)
            .any(|l| on_other_hand(&l.place))
    };
    if plans.len() == 2 && on_base(&plans[0].spec) {
        let (d, nd) = plans.split_at_mut(1);
        hold_base(rig, &d[0], &mut nd[0], world_rest, body);
        place_on_base(rig, &mut d[0], &nd[0], world_rest, body);
    }
    for p in &mut plans {
        keep_clear(rig, p, world_rest, body);
        // The last resort holds the start's orientation through the movement (turned as the
        // description turns it, where it does).
        let start = if p.max_swivel == 0.0 && !p.tilt {
            p.orientation
        } else {
            p.aim
        };
        p.aim = match p.end_described {
            Some(end) => (start * p.described.conjugate() * end).normalize(),
            None => start,
        };
        fit_end_swivel(rig, p, world_rest, body, sign.duration);
        // Where the wrist ends: the contact point on its place moved along the path, with the
        // hand as the wrist holds it on the end's arm.
        let contact = p.target + path_offset(&p.spec, 1.0);
        let (held, _) = held_orientation(rig, p, world_rest, body, p.aim, contact, p.swivel.1);
        let path_end = p.wrist_start + path_offset(&p.spec, 1.0);
        let correction = contact - held * p.offset - path_end;
        // A hand the end's arm turns far from the start's would have the wrist cross the
        // body's clearance, which is checked along the path: a few centimetres at most.
        // A path to a place ends there whatever the hand's turn on the way (the correction
        // blends in over the movement).
        let max = if matches!(p.spec.movement.path, Path3::Line { .. }) {
            MAX_END_CORRECTION_TO_PLACE_M
        } else {
            MAX_END_CORRECTION_M
        };
        p.wrist_end = path_end + correction.clamp_length_max(max);
    }
    Ok(plans)
}

/// The elbow's swivel (about the shoulder–wrist line) is searched over ±[`SWIVEL_RANGE_DEG`] of
/// the hint field's elbow ([`super::ik::pole`]) in [`SWIVEL_STEP_DEG`] steps for the natural
/// elbow, and turned from that by at most [`SWIVEL_COMFORT_DEG`] for the hand's orientation.
const SWIVEL_RANGE_DEG: f64 = 120.0;
pub(super) const SWIVEL_COMFORT_DEG: f64 = 90.0;
const SWIVEL_STEP_DEG: f64 = 5.0;
/// What a degree of swivel change between the movement's start and end costs, likewise.
const SWIVEL_CHANGE_COST: f64 = 0.03;
/// The most the swivel may change over the movement, radians per second of its duration (at
/// minimum-jerk's peak, 1.875 rad/s per rad/s: 0.0625 rad a frame at 30 frames a second).
const SWIVEL_CHANGE_PER_S: f64 = 1.0;
/// A swivelled elbow must stay this far outside the body volumes (its centre, metres): an
/// elbow turned in toward the torso would put the upper arm into it.
const ELBOW_CLEARANCE_M: f64 = 0.05;

/// The arm's posture on `ik` in degrees of hand orientation: RULA's upper-arm score
/// ([`crate::posture::upper_arm_score`]) and its point for working across the midline
/// ([`crate::posture::across_midline_score`]) at [`crate::posture::ORIENTATION_DEG_PER_POINT`].
fn posture_cost(plan: &HandPlan, world_rest: &World, ik: &super::ik::IkResult) -> f64 {
    let shoulder = ik_shoulder(plan, world_rest, ik);
    let side = plan.side.sign();
    let pivot = world_rest[plan.clavicle].1;
    crate::posture::ORIENTATION_DEG_PER_POINT
        * (crate::posture::upper_arm_score(shoulder, ik.elbow, side)
            + crate::posture::across_midline_score(pivot, ik.elbow, side))
}

/// The wrist's limits among the plan's limited joints.
pub(super) fn wrist_joint(rig: &Rig, plan: &HandPlan) -> LimitedJoint {
    let hand = rig.arm(plan.side).hand;
    plan.limits
        .iter()
        .find(|j| j.joint == hand)
        .copied()
        .expect("the wrist is limited")
}

/// The lower arm's world rotation for the arm posed on `ik` with `swivel`.
fn forearm_world(
    rig: &Rig,
    plan: &HandPlan,
    world_rest: &World,
    ik: &super::ik::IkResult,
    swivel: f64,
) -> DQuat {
    let arm = rig.arm(plan.side);
    let mut local = rig.rest_rotation.clone();
    pose_arm_swivelled(rig, plan.side, world_rest, ik, swivel, &mut local);
    ik.girdle * world_rest[arm.clavicle].0 * local[arm.upperarm] * local[arm.lowerarm]
}

/// The hand orientation nearest `desired` that the wrist's range allows on the forearm of the
/// arm solved with `swivel`, the contact point on `target` (the forearm moves with the wrist,
/// hence a few rounds), and that arm.
fn held_orientation(
    rig: &Rig,
    plan: &HandPlan,
    world_rest: &World,
    body: &Body,
    desired: DQuat,
    target: DVec3,
    swivel: f64,
) -> (DQuat, super::ik::IkResult) {
    let wrist_limits = wrist_joint(rig, plan);
    let elbow = world_rest[rig.arm(plan.side).lowerarm].1;
    let mut orientation = desired;
    let mut ik = solve_arm(
        plan,
        world_rest,
        body,
        elbow,
        target - orientation * plan.offset,
        swivel,
    );
    for _ in 0..4 {
        let lower_world = forearm_world(rig, plan, world_rest, &ik, swivel);
        let hand = (lower_world.conjugate() * desired).normalize();
        let held = (lower_world * wrist_limits.nearest(rig, hand)).normalize();
        let moved = held.angle_between(orientation);
        orientation = held;
        if moved < 1e-6 {
            break;
        }
        ik = solve_arm(
            plan,
            world_rest,
            body,
            elbow,
            target - orientation * plan.offset,
            swivel,
        );
    }
    (orientation, ik)
}

/// The swivel candidates up to `max` radians either way of `centre`, `centre` first, and within
/// ±[`SWIVEL_RANGE_DEG`] of the hint field's elbow.
fn swivels_around(centre: f64, max: f64) -> impl Iterator<Item = f64> {
    let n = (max.to_degrees().min(2.0 * SWIVEL_RANGE_DEG) / SWIVEL_STEP_DEG + 1e-9) as i32;
    let range = SWIVEL_RANGE_DEG.to_radians() + 1e-9;
    (0..=2 * n)
        .map(move |k| {
            let k = if k % 2 == 1 { (k + 1) / 2 } else { -(k / 2) };
            centre + (k as f64 * SWIVEL_STEP_DEG).to_radians()
        })
        .filter(move |s| s.abs() <= range)
}

/// The natural elbow for a wrist at `wrist`: of the swivels within ±[`SWIVEL_RANGE_DEG`] of the
/// hint field's, the one of the least posture cost (RULA: the elbow as low as the place allows,
/// and not out to the side), an elbow clear of the body.
fn natural_swivel(plan: &HandPlan, world_rest: &World, body: &Body, wrist: DVec3) -> f64 {
    if plan.max_swivel == 0.0 && !plan.tilt {
        // The last resort: the hint field's own elbow, which turns smoothly wherever the hand
        // goes.
        return 0.0;
    }
    let elbow = world_rest[plan.arm_joints.1].1;
    let mut best = (f64::MAX, 0.0);
    for swivel in swivels_around(0.0, SWIVEL_RANGE_DEG.to_radians()) {
        let ik = solve_arm(plan, world_rest, body, elbow, wrist, swivel);
        if body.depth(ik.elbow) > -ELBOW_CLEARANCE_M {
            continue;
        }
        let cost = posture_cost(plan, world_rest, &ik);
        if cost < best.0 {
            best = (cost, swivel);
        }
    }
    best.1
}

/// Gives the hand the planned orientation (`plan.orientation` on entry) as nearly as the wrist's
/// range allows at the movement's start, choosing the elbow's swivel for it as a signer does:
/// the arm takes its natural posture ([`natural_swivel`]), the wrist (with the forearm's twist,
/// which the rig carries in the hand joint) turns the hand, and the elbow is turned up to
/// `plan.max_swivel` away from its natural place only where the orientation that buys outweighs
/// the posture it costs ([`posture_cost`]). The contact point stays on its target.
fn fit_wrist(rig: &Rig, plan: &mut HandPlan, world_rest: &World, body: &Body) {
    let desired = plan.orientation;
    let natural = natural_swivel(plan, world_rest, body, plan.target - desired * plan.offset);
    let mut best: Option<(f64, DQuat, f64)> = None;
    for swivel in swivels_around(natural, plan.max_swivel) {
        let (held, ik) =
            held_orientation(rig, plan, world_rest, body, desired, plan.target, swivel);
        if swivel != natural && body.depth(ik.elbow) > -ELBOW_CLEARANCE_M {
            continue;
        }
        let cost = held.angle_between(desired).to_degrees() + posture_cost(plan, world_rest, &ik);
        if best.is_none_or(|b| cost < b.0) {
            best = Some((cost, held, swivel));
        }
    }
    let (_, held, swivel) = best.expect("the natural swivel is a candidate");
    plan.aim = desired;
    plan.orientation = held;
    plan.swivel = (swivel, swivel);
    plan.wrist_start = plan.target - plan.orientation * plan.offset;
}

/// The swivel at the movement's end: where the movement takes the wrist, the elbow that lets
/// the wrist hold the hand's orientation best, weighed against its posture and its change from
/// the start (which is bounded by the movement's duration), within `plan.max_swivel` of the
/// natural elbow there.
fn fit_end_swivel(rig: &Rig, plan: &mut HandPlan, world_rest: &World, body: &Body, duration: f64) {
    let wrist_limits = wrist_joint(rig, plan);
    let wrist = plan.wrist_start + path_offset(&plan.spec, 1.0);
    let elbow = world_rest[rig.arm(plan.side).lowerarm].1;
    let start = plan.swivel.0;
    let natural = natural_swivel(plan, world_rest, body, wrist);
    let max_change = SWIVEL_CHANGE_PER_S * duration;
    // The orientation to hold at the end: the start's, or the turned one the hand ends in.
    let end_orientation = if plan.end_described.is_some() {
        plan.aim
    } else {
        plan.orientation
    };
    let mut best: Option<(f64, f64)> = None;
    for swivel in swivels_around(start, max_change) {
        let offset = swivel - start;
        if (swivel - natural).abs() > plan.max_swivel + 1e-9 && offset != 0.0 {
            continue;
        }
        let ik = solve_arm(plan, world_rest, body, elbow, wrist, swivel);
        if offset != 0.0 && body.depth(ik.elbow) > -ELBOW_CLEARANCE_M {
            continue;
        }
        let lower_world = forearm_world(rig, plan, world_rest, &ik, swivel);
        let hand = (lower_world.conjugate() * end_orientation).normalize();
        let held = lower_world * wrist_limits.nearest(rig, hand);
        let cost = held.angle_between(end_orientation).to_degrees()
            + posture_cost(plan, world_rest, &ik)
            + SWIVEL_CHANGE_COST * offset.abs().to_degrees();
        if best.is_none_or(|b| cost < b.0) {
            best = Some((cost, swivel));
        }
    }
    plan.swivel.1 = best.map_or(start, |b| b.1);
}

impl HandPlan {
    /// The elbow's swivel at a phase: from the natural elbow at rest to the start's, the start's
    /// to the end's over the movement, back to the natural one.
    pub(super) fn swivel_at(&self, phase: Phase) -> f64 {
        match phase {
            Phase::In(u) => self.swivel.0 * min_jerk(u),
            Phase::Sign(u) => self.swivel.0 + (self.swivel.1 - self.swivel.0) * min_jerk(u),
            Phase::Out(u) => self.swivel.1 * (1.0 - min_jerk(u)),
        }
    }
}

/// Puts the dominant hand against the non-dominant one (both at `other-hand`, which is one
/// point for both): on the side of the non-dominant hand the dominant palm faces when the palms
/// face each other or the same way (stacked hands: 火车, 寄), otherwise on the non-dominant
/// palm's side (the index pointing at a palm held up like a page: 读). The hands' surfaces are
/// the description's distance apart along that side, whatever part of either hand sticks out
/// toward the other (the fingers of a fist, fingers pointing at the other palm).
fn place_on_other_hand(
    rig: &Rig,
    d: &mut HandPlan,
    nd: &mut HandPlan,
    world_rest: &World,
    body: &Body,
) {
    let d_palm = d.orientation * rig.arm(d.side).palm_normal_local;
    let nd_palm = nd.orientation * rig.arm(nd.side).palm_normal_local;
    let out = if d_palm.dot(nd_palm).abs() > 0.5 {
        -d_palm
    } else {
        nd_palm
    };
    let half = nd.points.len() / 2;
    let nd_extent = nd.points[..half]
        .iter()
        .map(|&p| (nd.orientation * (p - nd.offset)).dot(out))
        .fold(0.0, f64::max);
    let d_extent = d.points[..half]
        .iter()
        .map(|&p| (d.orientation * (d.offset - p)).dot(out))
        .fold(0.0, f64::max);
    let gap = d.spec.location.distance.offset();
    d.target = nd.target + out * (nd_extent + d_extent + 2.0 * HAND_HALF_THICKNESS_M + gap);
    d.wrist_start = d.target - d.orientation * d.offset;
    // Neither hand in the other arm (the fingers of a hand held across, 外面, lie where the other
    // forearm comes in): farther apart along the same side until both clear; and the pair
    // away from the body together where that pushes the dominant hand into it (a hand between
    // the body and a palm held up like a page, 读).
    // Each toward its own side: the way back to rest, without one passing the other's arm.
    d.part = DVec3::X * (d.side.sign() * PART_M);
    nd.part = DVec3::X * (nd.side.sign() * PART_M);
    let mut total = 0.0;
    for _ in 0..64 {
        let apart = arms_excess(d, nd, world_rest, body);
        let (into_body, _, _) = excess(d, body, d.orientation, d.target);
        if (apart <= 0.0 || total > MAX_SEPARATION_M) && into_body <= 0.0 {
            break;
        }
        if apart > 0.0 && total <= MAX_SEPARATION_M {
            let step = apart + 2e-3;
            total += step;
            d.target += out * step;
        }
        let (into_body, _, _) = excess(d, body, d.orientation, d.target);
        if into_body > 0.0 {
            let shift = d.out * (into_body + 2e-3);
            d.target += shift;
            nd.target += shift;
            nd.wrist_start = nd.target - nd.orientation * nd.offset;
        }
        d.wrist_start = d.target - d.orientation * d.offset;
    }
}

/// A point of the non-dominant hand ([`super::description::OTHER_HAND_POINTS`]) as planned at
/// the movement's start: where it is and the directions its surface may face there, the first
/// the place's own (the palm's side for `other-palm`, the back's for `other-back`, the fingertips'
/// end for `other-tips`, the pulse point's for `other-wrist`); for points with several sides (the
/// fingers, the thumb, the index) every side, of which the one toward the dominant hand is taken.
fn base_point(rig: &Rig, nd: &HandPlan, place: &str) -> Option<(DVec3, Vec<DVec3>)> {
    let arm = rig.arm(nd.side);
    let at = |i: usize| nd.wrist_start + nd.orientation * nd.points[i];
    let palm = nd.orientation * arm.palm_normal_local;
    let fingers = nd.orientation * arm.finger_dir_local;
    // The thumb's side of the hand: from the little finger's knuckle to the index's, across.
    let across = at(3) - at(12);
    let radial =
        (across - fingers * across.dot(fingers) - palm * across.dot(palm)).normalize_or_zero();
    // Of a plan's points: 0..15 the finger joints (thumb, index, middle, ring, little; proximal
    // first), 15..20 the fingertips, 20 the palm centre.
    Some(match place {
        "other-palm" => (at(20), vec![palm]),
        "other-back" => (at(20), vec![-palm]),
        "other-fingers" => (at(7), vec![palm, -palm]),
        "other-tips" => (at(17), vec![(at(17) - at(8)).normalize_or(fingers)]),
        "other-thumb" => {
            let thumb = (at(15) - at(1)).normalize_or(fingers);
            (0.5 * (at(1) + at(15)), vec![radial, palm, -palm, thumb])
        }
        "other-index" => (at(4), vec![radial, palm, -palm]),
        "other-wrist" => (nd.wrist_start + palm * 0.004, vec![palm]),
        _ => return None,
    })
}

/// How far toward the midline a base hand in the signing space is held, and how much lower it
/// is held for a dominant hand whose fingers come down onto it (metres): the dominant hand does
/// not reach across the body to it, and a hand pointing down over it bends at the wrist within
/// its range from a forearm that slopes down.
const BASE_TOWARD_MIDLINE_M: f64 = 0.05;
const BASE_LOWER_FOR_DOWNWARD_M: f64 = 0.10;

/// Holds the base hand (the non-dominant one a dominant hand acts on) where a signer holds it:
/// nearer the midline than its own side of the signing space, and lower for a dominant hand
/// that points down onto it.
fn hold_base(rig: &Rig, d: &HandPlan, nd: &mut HandPlan, world_rest: &World, body: &Body) {
    if !nd.spec.location.place.starts_with("neutral") {
        return;
    }
    let down = (-d.spec.direction.y).clamp(0.0, 1.0);
    nd.target += DVec3::X * (-nd.side.sign() * BASE_TOWARD_MIDLINE_M)
        + DVec3::NEG_Y * (BASE_LOWER_FOR_DOWNWARD_M * down);
    nd.wrist_start = nd.target - nd.orientation * nd.offset;
    fit_wrist(rig, nd, world_rest, body);
}

/// Puts the dominant hand on the point of the non-dominant hand its place names (the base it
/// touches, strokes or moves on: 茶's fingers on the other hand's fingers, 在's hand on the
/// other palm), and ends its movement on such a point where the `end_location` names one. The
/// contact point stands the description's distance off the base's surface (both hands' skin
/// [`HAND_HALF_THICKNESS_M`] from the bone line), on the side of it that faces the dominant
/// hand.
fn place_on_base(rig: &Rig, d: &mut HandPlan, nd: &HandPlan, world_rest: &World, body: &Body) {
    let from = body
        .place("neutral", d.side)
        .map_or(world_rest[d.arm_joints.0].1, |(p, _)| p);
    let on = |location: &super::description::Location| -> Option<DVec3> {
        let (point, sides) = base_point(rig, nd, &location.place)?;
        let toward = (from - point).normalize_or(DVec3::Z);
        let side = sides
            .iter()
            .copied()
            .filter(|n| n.length_squared() > 0.5)
            .enumerate()
            .max_by(|a, b| {
                // The place's own side first unless another faces the dominant hand clearly more.
                let score =
                    |(k, n): (usize, DVec3)| n.dot(toward) + if k == 0 { 0.25 } else { 0.0 };
                score(*a).total_cmp(&score(*b))
            })
            .map_or(DVec3::Z, |(_, n)| n);
        Some(point + side * (2.0 * HAND_HALF_THICKNESS_M + location.distance.offset()))
    };
    let start = on(&d.spec.location);
    if let Some(target) = start {
        d.target = target;
        d.out = (target - nd.target).normalize_or(d.out);
        d.wrist_start = d.target - d.orientation * d.offset;
        fit_wrist(rig, d, world_rest, body);
    }
    if let (Path3::To { arc }, Some(end)) =
        (d.spec.movement.path.clone(), d.spec.end_location.clone())
    {
        let end_target = on(&end).or_else(|| {
            body.place_for_hand(&end.place, d.side, d.spec.direction)
                .map(|(b, out)| b + out * end.distance.offset())
        });
        if let Some(end_target) = end_target {
            d.spec.movement.path = Path3::Line {
                offset: end_target - d.target,
                arc,
            };
        }
    }
}

/// How far apart hands that meet move on their way in and out (each), at most.
const PART_M: f64 = 0.05;
/// Radius of the arm capsules (shoulder → elbow → wrist) the other hand is kept out of.
pub const ARM_RADIUS_M: f64 = 0.04;
/// How much farther [`place_on_other_hand`] may move the hands apart to keep them out of the
/// other arm.
const MAX_SEPARATION_M: f64 = 0.15;

/// How far the deepest point of either hand goes past [`CONTACT_ALLOWANCE_M`] into the other
/// arm over the sign's movement.
fn arms_excess(a: &HandPlan, b: &HandPlan, world_rest: &World, body: &Body) -> f64 {
    const SAMPLES: usize = 12;
    let mut worst = f64::MIN;
    for k in 0..=SAMPLES {
        let u = k as f64 / SAMPLES as f64;
        let solve = |plan: &HandPlan| {
            let wrist = plan.wrist_start + path_offset(&plan.spec, u);
            let elbow = world_rest[plan.arm_joints.1].1;
            solve_arm(
                plan,
                world_rest,
                body,
                elbow,
                wrist,
                plan.swivel_at(Phase::Sign(u)),
            )
        };
        let (ia, ib) = (solve(a), solve(b));
        for ((x, ix), (y, iy)) in [((a, ia), (b, ib)), ((b, ib), (a, ia))] {
            // y's arm against x's hand (where the IK put x's wrist).
            let shoulder = ik_shoulder(y, world_rest, &iy);
            for &p in &x.points {
                let q = ix.wrist + x.orientation * p;
                let depth = super::body::arm_depth(q, shoulder, iy.elbow, iy.wrist);
                worst = worst.max(depth - CONTACT_ALLOWANCE_M);
            }
        }
    }
    worst
}

/// How far the deepest point of the hand goes past [`CONTACT_ALLOWANCE_M`] into the body over
/// the sign's movement, with the hand turned to `orientation` and its contact point at `target`,
/// and where that point is from the contact point; and how far a point of the hand lies inside
/// a face feature it must not cover ([`Body::covering`]) at the holds.
fn excess(plan: &HandPlan, body: &Body, orientation: DQuat, target: DVec3) -> (f64, DVec3, f64) {
    const SAMPLES: usize = 24;
    let wrist = target - orientation * plan.offset;
    let mut worst = (f64::MIN, DVec3::ZERO, f64::MIN);
    for k in 0..=SAMPLES {
        let along = path_offset(&plan.spec, k as f64 / SAMPLES as f64);
        for &p in &plan.points {
            let q = wrist + along + orientation * p;
            let d = body.depth(q) - CONTACT_ALLOWANCE_M;
            if d > worst.0 {
                worst.0 = d;
                worst.1 = orientation * (p - plan.offset);
            }
        }
        // The wrist where the arm cannot put it (the IK pushes it out of the torso capsule,
        // which would take the contact point off its place).
        let d = body.torso_depth(wrist + along, TORSO_RADIUS_M);
        if d > worst.0 {
            worst.0 = d;
            worst.1 = -(orientation * plan.offset);
        }
        if k == 0 || k == SAMPLES {
            // The palm's points of the start handshape, and the wrist.
            let palm = PALM_POINTS.iter().map(|&i| plan.points[i]);
            for p in palm.chain(std::iter::once(DVec3::ZERO)) {
                let q = wrist + along + orientation * p;
                worst.2 = worst.2.max(body.covering(q, &plan.spec.location.place));
            }
        }
    }
    worst
}

/// Of a [`HandPlan`]'s points, the palm's: the four knuckles and the palm centre.
const PALM_POINTS: [usize; 5] = [3, 6, 9, 12, 20];

/// Keeps the hand out of the body during the sign, and off the eyes and the mouth unless its
/// place is there. A hand that the description puts into the head or the torso (an index tip on
/// the forehead with the finger pointing out puts the hand in the forehead) or over a face
/// feature (the hand below an index tip on the forehead hides the eyes) is tilted about its
/// contact point, by the smallest angle (in 3° steps, up to [`MAX_TILT_DEG`]) that clears it,
/// so the contact stays where the description puts it: away from the body, or about the
/// place's outward direction (the hand swings to one side, as a signer's comes to the temple
/// from the side). Where no tilt clears the body the hand is moved away along the place's
/// outward direction instead.
fn keep_clear(rig: &Rig, plan: &mut HandPlan, world_rest: &World, body: &Body) {
    let clear = |e: (f64, DVec3, f64)| e.0 <= 0.0 && e.2 <= 0.0;
    let first = excess(plan, body, plan.orientation, plan.target);
    if clear(first) {
        return;
    }
    let (mut over, deepest, _) = first;
    let original = (plan.orientation, plan.aim);
    let described = plan.described;
    let mut axes = vec![plan.out, -plan.out];
    let away = deepest.cross(plan.out);
    if over > 0.0 && away.length() > 1e-6 {
        axes.insert(0, away.normalize());
    }
    let steps = if plan.tilt {
        (MAX_TILT_DEG / 3.0) as usize
    } else {
        0
    };
    // The least tilt that clears; failing that, the least that clears the body.
    let mut body_clear: Option<(DQuat, f64)> = None;
    for k in 1..=steps {
        for &axis in &axes {
            let turn = DQuat::from_axis_angle(axis, (3.0 * k as f64).to_radians());
            // The tilted hand as the wrist's range lets the forearm hold it.
            plan.orientation = (turn * described).normalize();
            fit_wrist(rig, plan, world_rest, body);
            let e = excess(plan, body, plan.orientation, plan.target);
            if clear(e) {
                return;
            }
            if e.0 <= 0.0 && body_clear.is_none() {
                body_clear = Some((plan.aim, 3.0 * k as f64));
            }
        }
    }
    if let Some((aim, _)) = body_clear {
        plan.orientation = aim;
        fit_wrist(rig, plan, world_rest, body);
        return;
    }
    (plan.orientation, plan.aim) = original;
    if over <= 0.0 {
        // Only a face feature is covered, and no tilt uncovers it.
        plan.orientation = described;
        fit_wrist(rig, plan, world_rest, body);
        return;
    }
    for _ in 0..32 {
        if over <= 0.0 {
            break;
        }
        plan.target += plan.out * (over + 1e-3);
        plan.orientation = described;
        fit_wrist(rig, plan, world_rest, body);
        over = excess(plan, body, plan.orientation, plan.target).0;
    }
    plan.wrist_start = plan.target - plan.orientation * plan.offset;
}

/// Scapulohumeral rhythm (Inman, Saunders & Abbott, "Observations on the function of the
/// shoulder joint", J. Bone Joint Surg. 26, 1944): past the first ~30° of arm elevation the
/// shoulder girdle turns with the arm, about 1° for every 2° at the shoulder joint, the clavicle
/// rising about 4° per 10° of elevation up to ~90°. The rig's clavicle carries it: it rises by up
/// to [`GIRDLE_ELEVATION_DEG`] as the wrist goes from [`GIRDLE_FROM_M`] to [`GIRDLE_FULL_M`]
/// above the rest shoulder joint (the arm from about 60° to about 100° of elevation there),
/// smoothly, so the shoulder joint is lifted under a hand at the face, ear or forehead (as a
/// signer's is, and MediaPipe's shoulder point with it) and stays where it is for a hand below
/// the shoulder. Bringing the shoulder forward as well (10° of protraction) was measured: more
/// inverted skin triangles at the armpit and a worse orientation p90, no fewer raised elbows.
const GIRDLE_ELEVATION_DEG: f64 = 20.0;
const GIRDLE_FROM_M: f64 = 0.0;
const GIRDLE_FULL_M: f64 = 0.20;

/// The shoulder girdle's turn (world frame, about the clavicle's joint) for a wrist at `wrist`:
/// the rhythm's elevation, less where the raised shoulder joint would come so close to the wrist
/// (a hand at the ear or the eyes) that only an arm folded past its comfortable range reaches
/// it, and [`within_comfortable_reach`] would push the hand off its place: there the girdle rises
/// only as far as keeps the wrist at the comfortable near distance.
fn girdle(plan: &HandPlan, world_rest: &World, wrist: DVec3) -> DQuat {
    let shoulder = world_rest[plan.arm_joints.0].1;
    let u =
        ((wrist.y - shoulder.y - GIRDLE_FROM_M) / (GIRDLE_FULL_M - GIRDLE_FROM_M)).clamp(0.0, 1.0);
    let s = u * u * (3.0 - 2.0 * u);
    if s == 0.0 {
        return DQuat::IDENTITY;
    }
    // Elevation turns the lateral end (+X for the left arm) up about the body's forward axis.
    let turn = |angle: f64| DQuat::from_axis_angle(DVec3::Z * plan.side.sign(), angle);
    let pivot = world_rest[plan.clavicle].1;
    let near = NEAR_KNEE * folded_reach(plan.lengths);
    let distance = |angle: f64| (pivot + turn(angle) * (shoulder - pivot)).distance(wrist);
    let full = s * GIRDLE_ELEVATION_DEG.to_radians();
    if distance(full) >= near {
        return turn(full);
    }
    if distance(0.0) <= near {
        return DQuat::IDENTITY;
    }
    // The distance falls as the shoulder rises toward the hand: bisect for `near`.
    let (mut lo, mut hi) = (0.0, full);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if distance(mid) >= near {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    turn(lo)
}

/// The arm's IK for a wrist target: the shoulder girdle turned for it ([`girdle`]), out of the
/// torso, into the arm's comfortable range, then (again) out of the torso (easing the reach
/// moves the wrist along the line from the shoulder, which may lead back into the capsule).
pub(super) fn solve_arm(
    plan: &HandPlan,
    world_rest: &World,
    body: &Body,
    elbow: DVec3,
    wrist: DVec3,
    swivel: f64,
) -> super::ik::IkResult {
    let g = girdle(plan, world_rest, wrist);
    let pivot = world_rest[plan.clavicle].1;
    let shoulder = pivot + g * (world_rest[plan.arm_joints.0].1 - pivot);
    let wrist = body.outside_torso(wrist, TORSO_RADIUS_M);
    let wrist = within_comfortable_reach(shoulder, wrist, plan.lengths);
    let wrist = body.outside_torso(wrist, TORSO_RADIUS_M);
    let ik = fabrik_arm(
        shoulder,
        plan.lengths.0,
        plan.lengths.1,
        elbow,
        wrist,
        swivelled_pole(plan.side, wrist - shoulder, swivel),
    );
    super::ik::IkResult { girdle: g, ..ik }
}

/// The shoulder joint of the arm solved as `ik`.
fn ik_shoulder(plan: &HandPlan, world_rest: &World, ik: &super::ik::IkResult) -> DVec3 {
    let pivot = world_rest[plan.clavicle].1;
    pivot + ik.girdle * (world_rest[plan.arm_joints.0].1 - pivot)
}

/// How far the wrist may be moved off the path over the movement so that the contact point
/// ends on its place where the end's arm turns the hand (metres).
const MAX_END_CORRECTION_M: f64 = 0.03;
/// The same for a movement to a place (`end_location`), where the end's place is the point.
const MAX_END_CORRECTION_TO_PLACE_M: f64 = 0.12;

/// One way of planning a sign's hands: how far the elbow may swivel from its natural place
/// (degrees), and whether a hand the description puts into the body or over the face is tilted
/// about its contact point ([`keep_clear`]) before it is moved away instead.
#[derive(Clone, Copy, Debug)]
pub(super) struct Attempt {
    pub(super) max_swivel_deg: f64,
    pub(super) tilt: bool,
}
