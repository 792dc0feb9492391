//! The per-frame solve: one hand's plan ([`super::hand_plan::HandPlan`]) posed on its arm at a
//! phase of the timeline ([`pose_hand`]): the wrist's target along the transition's arc or the
//! movement's path, the arm by FABRIK with the planned elbow swivel, the hand's rotation under
//! the forearm within the wrist's range, the fingers' handshape, every joint clamped to its
//! range. [`ArmState`] carries what one frame hands to the next so neighbouring frames solve
//! alike.

use glam::{DQuat, DVec3};

use super::body::{Body, CONTACT_ALLOWANCE_M};
use super::hand_plan::{path_offset, solve_arm, state_progress, wrist_joint, HandPlan};
use super::ik::pose_arm_swivelled;
use super::limits::clamp_arm;
use super::timeline::{min_jerk, Phase};
use super::{Rig, Side, World};

/// The fingers' wiggle (`movement = "wiggle"`): its frequency (Hz) and amplitude (radians).
const WIGGLE_HZ: f64 = 3.0;
const WIGGLE_RAD: f64 = 0.26;

/// From `a` to `b` at `t` ∈ [0, 1] around `centre`: the direction from the centre turns at a
/// steady rate along the great circle while the distance changes linearly. Transitions between
/// rest and a sign move the wrist this way around the shoulder: a straight line may pass close to
/// the shoulder (from rest up to the ear or the chin), where the arm's direction, and with it the
/// elbow's swivel, would turn through a large angle in a few frames.
pub fn arc_lerp(centre: DVec3, a: DVec3, b: DVec3, t: f64) -> DVec3 {
    let (da, db) = (a - centre, b - centre);
    let (ra, rb) = (da.length(), db.length());
    if ra < 1e-9 || rb < 1e-9 {
        return a.lerp(b, t);
    }
    let turn = DQuat::from_rotation_arc(da / ra, db / rb);
    let dir = DQuat::IDENTITY.slerp(turn, t) * (da / ra);
    centre + dir * (ra + (rb - ra) * t)
}

/// The most the hand's rotation under the forearm turns from one frame of the movement to the
/// next (radians; 3.6 rad/s at 30 frames a second).
const HAND_STEP_RAD: f64 = 0.12;
/// The same for a hand whose description turns it (翻转: `end_palm`, `end_direction`): a wrist
/// that flips turns fast, 6 rad/s at 30 frames a second (half a turn in about 0.5 s).
const TURNING_HAND_STEP_RAD: f64 = 0.2;

/// What one frame of an arm hands to the next, so neighbouring frames solve alike.
#[derive(Clone, Copy, Debug)]
pub(super) struct ArmState {
    /// The elbow (FABRIK's starting guess).
    elbow: DVec3,
    /// The hand's local rotation while signing (the wrist's nearest in-range rotation is
    /// searched from it), and the rotation it was the nearest to (a hold, which asks for the
    /// same, keeps it exactly).
    pub(super) hand: Option<DQuat>,
    wanted: Option<DQuat>,
}

impl ArmState {
    /// The state before the first frame: the elbow where it rests, no hand rotation yet.
    pub(super) fn at_rest(rig: &Rig, world_rest: &World, side: Side) -> ArmState {
        ArmState {
            elbow: world_rest[rig.arm(side).lowerarm].1,
            hand: None,
            wanted: None,
        }
    }

    /// The state before the first frame of a way in from another pose: the elbow there.
    pub(super) fn at(elbow: DVec3) -> ArmState {
        ArmState {
            elbow,
            hand: None,
            wanted: None,
        }
    }
}

/// The pose a sign's transition in starts from where it is not rest: the end hold of the part
/// before it, in a sign in parts ([`super::parts`]).
#[derive(Clone, Debug)]
pub struct FromPose {
    pub local: Vec<DQuat>,
    pub world: World,
}

impl FromPose {
    pub fn new(rig: &Rig, local: &[DQuat]) -> FromPose {
        FromPose {
            local: local.to_vec(),
            world: rig.fk(local),
        }
    }
}

/// Pose of one hand on the arm at a phase: writes the arm, hand and finger locals. The way in
/// comes from rest, or from `from` (the part before's end hold).
#[allow(clippy::too_many_arguments)]
pub(super) fn pose_hand(
    plan: &HandPlan,
    phase: Phase,
    time: f64,
    rig: &Rig,
    world_rest: &World,
    body: &Body,
    state: &mut ArmState,
    local: &mut [DQuat],
    from: Option<&FromPose>,
) -> f64 {
    let arm = rig.arm(plan.side);
    let shoulder = world_rest[arm.upperarm].1;
    let rest_wrist = world_rest[arm.hand].1;
    let rest_orient = world_rest[arm.hand].0;
    let (in_wrist, in_orient) = match from {
        Some(f) => (f.world[arm.hand].1, f.world[arm.hand].0),
        None => (rest_wrist, rest_orient),
    };
    let (wrist, orient, angles, wiggle) = match phase {
        Phase::In(u) => {
            let s = min_jerk(u);
            (
                arc_lerp(shoulder, in_wrist, plan.wrist_start, s)
                    + plan.part * (std::f64::consts::PI * s).sin(),
                in_orient.slerp(plan.orientation, s),
                // From another part the fingers blend from its shape below.
                if from.is_some() {
                    plan.start
                } else {
                    plan.start.scaled(s)
                },
                0.0,
            )
        }
        Phase::Sign(u) => {
            let s = min_jerk(u);
            let wig = if plan.spec.movement.wiggle {
                (std::f64::consts::PI * u).sin()
            } else {
                0.0
            };
            // Along the path, and from the start's wrist to the end's (each puts the contact
            // point on its place with the hand as the wrist holds it there).
            let path_end = plan.wrist_start + path_offset(&plan.spec, 1.0);
            // A hand that turns or changes its shape does so with its strokes (to and fro where
            // the movement repeats); otherwise the aim turns in once over the movement.
            let state = state_progress(&plan.spec.movement, u);
            let turn = if plan.end_described.is_some() {
                state
            } else {
                s
            };
            (
                plan.wrist_start + path_offset(&plan.spec, u) + (plan.wrist_end - path_end) * s,
                plan.orientation.slerp(plan.aim, turn),
                plan.start.lerp(&plan.end, state),
                wig,
            )
        }
        Phase::Out(u) => {
            let s = min_jerk(u);
            (
                arc_lerp(shoulder, plan.wrist_end, rest_wrist, s)
                    + plan.part * (std::f64::consts::PI * s).sin(),
                plan.orientation.slerp(rest_orient, s),
                plan.end.scaled(1.0 - s),
                0.0,
            )
        }
    };
    let mut angles = angles;
    if wiggle != 0.0 {
        for f in 1..5 {
            let phase = std::f64::consts::TAU * WIGGLE_HZ * time + f as f64 * 1.3;
            angles.flex[f][0] += wiggle * WIGGLE_RAD * phase.sin();
        }
    }
    let elbow_guess = state.elbow;
    let mut wrist = wrist;
    let mut round = 0;
    let ik = loop {
        let swivel = plan.swivel_at(phase);
        let ik = solve_arm(plan, world_rest, body, elbow_guess, wrist, swivel);
        pose_arm_swivelled(rig, plan.side, world_rest, &ik, swivel, local);
        // The hand's world rotation → local under the posed lower arm.
        let upper_world = ik.girdle * world_rest[arm.clavicle].0 * local[arm.upperarm];
        let lower_world = upper_world * local[arm.lowerarm];
        local[arm.hand] = match phase {
            // On the way in and out the wrist turns from its rest angle to the sign's (relative
            // to the forearm), so it stays within its range when both ends are.
            Phase::In(u) => from
                .map_or(rig.rest_rotation[arm.hand], |f| f.local[arm.hand])
                .slerp(plan.hand_local.0, min_jerk(u)),
            Phase::Out(u) => plan
                .hand_local
                .1
                .slerp(rig.rest_rotation[arm.hand], min_jerk(u)),
            // The nearest the wrist's range allows (searched from the previous frame's, so it
            // moves smoothly), which the clamp below leaves as it is.
            Phase::Sign(_) => {
                let wrist_limits = wrist_joint(rig, plan);
                let want = (lower_world.conjugate() * orient).normalize();
                // A hold asks for the same rotation on every frame, up to the IK's convergence.
                let same = state.wanted.is_some_and(|w| w.angle_between(want) < 1e-5);
                let held = match state.hand {
                    Some(seed) if same => seed,
                    // At most HAND_STEP_RAD from the last frame's: where the nearest in-range
                    // rotation moves from one optimum to another, the hand turns across.
                    Some(seed) => {
                        let next = wrist_limits.nearest_from(rig, want, seed);
                        let step = seed.angle_between(next);
                        let max = if plan.end_described.is_some() {
                            TURNING_HAND_STEP_RAD
                        } else {
                            HAND_STEP_RAD
                        };
                        if step > max {
                            seed.slerp(next, max / step)
                        } else {
                            next
                        }
                    }
                    None => wrist_limits.nearest(rig, want),
                };
                state.hand = Some(held);
                state.wanted = Some(want);
                held
            }
        };
        plan.axes.apply(rig, plan.side, &angles, local);
        if let (Some(f), Phase::In(u)) = (from, phase) {
            // The arm leaves the pose it comes from smoothly: the IK's elbow for the same wrist
            // may lie elsewhere on its circle, so the arm's joints blend from the pose too.
            let s = min_jerk(u);
            let chain = [arm.clavicle, arm.upperarm, arm.lowerarm];
            for &j in arm.fingers.iter().flatten().chain(&chain) {
                local[j] = f.local[j].slerp(local[j], s);
            }
        }
        // Every joint within its anatomical range: an orientation the forearm cannot give the
        // hand is met as nearly as the wrist allows.
        clamp_arm(rig, &plan.limits, local);
        round += 1;
        if matches!(phase, Phase::Sign(_)) {
            break ik;
        }
        if round == 4 {
            break ik;
        }
        // On the way in and out, fingers that would pass through the body (the hand turning
        // while it rises past the chest) move the wrist out of it, along the body's outward
        // direction at the deepest point.
        let world = rig.fk(local);
        let points = arm
            .fingers
            .iter()
            .flatten()
            .map(|&j| world[j].1)
            .chain((0..5).map(|f| rig.tip_in(&world, plan.side, f)))
            .chain(std::iter::once(rig.palm_centre(&world, plan.side)));
        let (depth, outward) = points
            .map(|p| body.deepest(p))
            .fold((f64::MIN, DVec3::Z), |a, b| if b.0 > a.0 { b } else { a });
        let over = depth - CONTACT_ALLOWANCE_M;
        if over <= 0.0 {
            break ik;
        }
        wrist += outward * (over + 2e-3);
    };
    state.elbow = ik.elbow;
    ik.residual
}
