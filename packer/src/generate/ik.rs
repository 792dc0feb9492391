//! FABRIK for the arm (shoulder → elbow → wrist) with a pole vector and an elbow limit.
//!
//! The chain has two bones, so FABRIK converges in a few sweeps; after each sweep the elbow is
//! turned about the shoulder–target line onto the pole's side (down and out), which keeps the
//! elbow natural and the solution continuous as the target moves. The elbow's flexion limit
//! (0–150°) bounds how close the wrist may come to the shoulder; targets nearer or farther than
//! the arm allows are reported unreachable with the residual, and the arm then points at them.

use glam::{DQuat, DVec3};

use super::{Rig, Side, World};

pub const ELBOW_MAX_FLEXION_DEG: f64 = 150.0;
const TOLERANCE_M: f64 = 1e-5;
const MAX_SWEEPS: usize = 64;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkResult {
    pub elbow: DVec3,
    pub wrist: DVec3,
    pub reached: bool,
    /// Distance from the solved wrist to the target, metres.
    pub residual: f64,
    /// Elbow flexion in radians (0 = straight).
    pub flexion: f64,
    /// The shoulder girdle's turn (world frame, about the clavicle's joint) the chain was solved
    /// on: the shoulder joint is where this turn takes the rest one. Identity from
    /// [`fabrik_arm`]; the generator sets it ([`crate::generate::motion`]'s scapulohumeral
    /// rhythm) and [`pose_arm_swivelled`] poses the arm on it.
    pub girdle: DQuat,
}

/// Solves the wrist onto `target` for a chain rooted at `shoulder` with bone lengths
/// `upper` and `fore`; `elbow_guess` is the current elbow (for continuity) and `pole` the
/// direction the elbow should point.
pub fn fabrik_arm(
    shoulder: DVec3,
    upper: f64,
    fore: f64,
    elbow_guess: DVec3,
    target: DVec3,
    pole: DVec3,
) -> IkResult {
    let to_target = target - shoulder;
    let dist = to_target.length();
    let max_reach = upper + fore;
    let min_flex_interior = (180.0 - ELBOW_MAX_FLEXION_DEG).to_radians();
    let min_reach =
        (upper * upper + fore * fore - 2.0 * upper * fore * min_flex_interior.cos()).sqrt();
    let axis = if dist > 1e-9 {
        to_target / dist
    } else {
        DVec3::NEG_Y
    };
    // The elbow's side: the pole with its component along the shoulder–target line removed.
    let mut bend = pole - axis * pole.dot(axis);
    if bend.length_squared() < 1e-12 {
        bend = axis.any_orthonormal_vector();
    }
    let bend = bend.normalize();
    let clamped = dist.clamp(min_reach, max_reach);
    let reachable = dist >= min_reach - TOLERANCE_M && dist <= max_reach + TOLERANCE_M;
    let goal = shoulder + axis * clamped;

    if dist >= max_reach {
        // Out of reach: the straight arm points at the target.
        let elbow = shoulder + axis * upper;
        let wrist = shoulder + axis * max_reach;
        return IkResult {
            elbow,
            wrist,
            reached: dist <= max_reach + TOLERANCE_M,
            residual: wrist.distance(target),
            flexion: 0.0,
            girdle: DQuat::IDENTITY,
        };
    }
    // FABRIK sweeps toward the (clamped) goal.
    let mut elbow = elbow_guess;
    if (elbow - shoulder).length_squared() < 1e-12 {
        elbow = shoulder + bend * upper;
    }
    let mut wrist = elbow + (goal - elbow).normalize_or(axis) * fore;
    for _ in 0..MAX_SWEEPS {
        // Backward: wrist on the goal, elbow toward it.
        wrist = goal;
        elbow = wrist + (elbow - wrist).normalize_or(-axis) * fore;
        // Forward: shoulder fixed.
        elbow = shoulder + (elbow - shoulder).normalize_or(bend) * upper;
        wrist = elbow + (wrist - elbow).normalize_or(axis) * fore;
        // Pole: turn the elbow about the shoulder–goal line onto the pole's half-plane.
        let rel = elbow - shoulder;
        let along = axis * rel.dot(axis);
        let radial = (rel - along).length();
        elbow = shoulder + along + bend * radial;
        wrist = elbow + (wrist - elbow).normalize_or(axis) * fore;
        if wrist.distance(goal) < 1e-9 {
            break;
        }
    }
    let flexion = (elbow - shoulder).angle_between(wrist - elbow);
    IkResult {
        elbow,
        wrist,
        reached: reachable && wrist.distance(target) < 1e-3,
        residual: wrist.distance(target),
        flexion,
        girdle: DQuat::IDENTITY,
    }
}

/// Bone lengths and the rest elbow of one arm.
pub fn arm_lengths(rig: &Rig, world: &World, side: Side) -> (f64, f64) {
    let arm = rig.arm(side);
    (
        world[arm.upperarm].1.distance(world[arm.lowerarm].1),
        world[arm.lowerarm].1.distance(world[arm.hand].1),
    )
}

/// The direction (from the shoulder) the elbow-hint field is undefined at: up and behind the
/// shoulder, where a signing hand never goes.
pub const POLE_SINGULAR: DVec3 = DVec3::new(0.0, 0.371_390_676_354_103_9, -0.928_476_690_885_259_4);

/// The elbow hint for a wrist target `to_target` away from the shoulder, across the
/// shoulder–wrist line: the elbow's swivel about that line.
///
/// Projecting one fixed "down and out" direction across the line (the usual pole vector) is
/// undefined where the line meets it or its opposite, and the swivel spins through 180° near
/// there: at the ear, the forehead, or folded across to the chin the hand is almost opposite the
/// pole, and neighbouring frames got elbows up and down. Any continuous hint on the sphere of
/// directions must be undefined somewhere (the hairy-ball theorem), so this one is undefined at a
/// single direction, [`POLE_SINGULAR`] (up and behind the shoulder), and smooth everywhere else:
/// the field `(1 − a·S)·Q + (a·Q)·(S − a)` (a the unit target direction, S the singular one, Q ⊥ S),
/// the image of a constant field under the stereographic projection from S. Straight ahead it
/// points down and out (Q is "down, out, a little back" made perpendicular to S); with the hand up
/// at the face it turns forward and down.
pub fn pole(side: Side, to_target: DVec3) -> DVec3 {
    let s = POLE_SINGULAR;
    let d = DVec3::new(0.6 * side.sign(), -1.0, -0.25).normalize();
    let q = (d - s * d.dot(s)).normalize();
    let a = to_target.normalize_or(DVec3::NEG_Y);
    let v = q * (1.0 - a.dot(s)) + (s - a) * a.dot(q);
    v.normalize_or(q)
}

/// The elbow hint [`pole`] turned by `swivel` radians about the shoulder–wrist line (right-handed
/// about `to_target`): the elbow's position on its circle around that line, 0 being the natural one.
pub fn swivelled_pole(side: Side, to_target: DVec3, swivel: f64) -> DVec3 {
    let p = pole(side, to_target);
    if swivel == 0.0 {
        return p;
    }
    let axis = to_target.normalize_or(DVec3::NEG_Y);
    DQuat::from_axis_angle(axis, swivel) * p
}

/// Sets the upper and lower arm's local rotations so the elbow and wrist land on `ik`, the
/// arm's plane following the solution; `world` must hold the pose's world transforms of the
/// clavicle (its parents are not changed here). Returns the lower arm's world rotation.
pub fn pose_arm(rig: &Rig, side: Side, world_rest: &World, ik: &IkResult, local: &mut [DQuat]) {
    pose_arm_swivelled(rig, side, world_rest, ik, 0.0, local)
}

/// [`pose_arm`] for an arm solved with the elbow hint [`swivelled_pole`] turned by `swivel`.
pub fn pose_arm_swivelled(
    rig: &Rig,
    side: Side,
    world_rest: &World,
    ik: &IkResult,
    swivel: f64,
    local: &mut [DQuat],
) {
    let arm = rig.arm(side);
    // The arm's rest on the turned girdle.
    let g = ik.girdle;
    let pivot = world_rest[arm.clavicle].1;
    let on_girdle = |p: DVec3| pivot + g * (p - pivot);
    let s0 = on_girdle(world_rest[arm.upperarm].1);
    let e0 = on_girdle(world_rest[arm.lowerarm].1);
    let w0 = on_girdle(world_rest[arm.hand].1);
    let du0 = (e0 - s0).normalize();
    let df0 = (w0 - e0).normalize();
    let n0 = du0.cross(df0).normalize();
    let du = (ik.elbow - s0).normalize();
    let df = (ik.wrist - ik.elbow).normalize();
    // The arm's plane holds the shoulder–wrist line and the pole (FABRIK put the elbow there),
    // which stays defined when the arm is straight.
    let sgn = if (w0 - s0).cross(pole(side, w0 - s0)).dot(n0) >= 0.0 {
        1.0
    } else {
        -1.0
    };
    let mut n = (ik.wrist - s0).cross(swivelled_pole(side, ik.wrist - s0, swivel)) * sgn;
    if n.length_squared() < 1e-12 {
        n = du.cross(df);
    }
    let n = n.normalize();
    // Upper arm: the rotation taking (du0, n0) to (du, n).
    let frame = |a: DVec3, b: DVec3| {
        let c = a.cross(b).normalize();
        let b = c.cross(a);
        glam::DMat3::from_cols(a, b, c)
    };
    let m = frame(du, n) * frame(du0, n0).transpose();
    let swing = DQuat::from_mat3(&m).normalize();
    let parent = g * world_rest[arm.clavicle].0;
    let upper_world = swing * g * world_rest[arm.upperarm].0;
    local[arm.upperarm] = (parent.conjugate() * upper_world).normalize();
    // Lower arm: the rest bend changed about the hinge.
    let bend0 = du0.angle_between(df0);
    let bend = du.angle_between(df);
    let hinge = DQuat::from_axis_angle(n, bend - bend0);
    let lower_world = hinge * swing * g * world_rest[arm.lowerarm].0;
    local[arm.lowerarm] = (upper_world.conjugate() * lower_world).normalize();
    if g != DQuat::IDENTITY {
        let above = rig.parents[arm.clavicle].map_or(DQuat::IDENTITY, |p| world_rest[p].0);
        local[arm.clavicle] = (above.conjugate() * parent).normalize();
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_rig::rig;
    use super::*;

    #[test]
    fn reachable_targets_are_met_within_a_millimetre_with_a_natural_elbow() {
        let rig = rig();
        let world = rig.fk(&rig.rest_rotation);
        for side in [Side::Left, Side::Right] {
            let arm = rig.arm(side);
            let (u, f) = arm_lengths(&rig, &world, side);
            let s = world[arm.upperarm].1;
            let sx = side.sign();
            for target in [
                DVec3::new(0.1 * sx, 1.2, 0.35),
                DVec3::new(0.0, 1.55, 0.15),
                DVec3::new(0.25 * sx, 1.0, 0.2),
                DVec3::new(-0.1 * sx, 1.3, 0.2),
                DVec3::new(0.3 * sx, 1.5, 0.3),
            ] {
                let ik = fabrik_arm(
                    s,
                    u,
                    f,
                    world[arm.lowerarm].1,
                    target,
                    pole(side, target - s),
                );
                assert!(ik.reached, "{side:?} {target:?}: residual {}", ik.residual);
                assert!(ik.residual < 1e-3);
                assert!((ik.elbow.distance(s) - u).abs() < 1e-9);
                assert!((ik.elbow.distance(ik.wrist) - f).abs() < 1e-9);
                let flex = ik.flexion.to_degrees();
                assert!(
                    (0.0..=ELBOW_MAX_FLEXION_DEG + 1e-6).contains(&flex),
                    "{flex}"
                );
                // The elbow sits on the pole's side of the shoulder–target line.
                let axis = (target - s).normalize();
                let rel = ik.elbow - s;
                let radial = rel - axis * rel.dot(axis);
                assert!(
                    radial.dot(pole(side, target - s)) > 0.0,
                    "{side:?} {target:?}"
                );
                // The rotations reproduce the positions.
                let mut local = rig.rest_rotation.clone();
                pose_arm(&rig, side, &world, &ik, &mut local);
                let posed = rig.fk(&local);
                assert!(posed[arm.lowerarm].1.distance(ik.elbow) < 1e-6);
                assert!(posed[arm.hand].1.distance(target) < 1e-3);
            }
        }
    }

    #[test]
    fn unreachable_targets_are_reported_and_pointed_at() {
        let rig = rig();
        let world = rig.fk(&rig.rest_rotation);
        let side = Side::Right;
        let arm = rig.arm(side);
        let (u, f) = arm_lengths(&rig, &world, side);
        let s = world[arm.upperarm].1;
        let far = s + DVec3::new(-0.3, 0.2, 0.6).normalize() * 1.0;
        let ik = fabrik_arm(s, u, f, world[arm.lowerarm].1, far, pole(side, far - s));
        assert!(!ik.reached);
        assert!(
            (ik.residual - (1.0 - u - f)).abs() < 1e-4,
            "{}",
            ik.residual
        );
        let dir = (far - s).normalize();
        assert!((ik.wrist - s).normalize().dot(dir) > 0.9999);
        assert!((ik.elbow - s).normalize().dot(dir) > 0.9999);
        // Too close: the elbow cannot fold past its limit.
        let near = s + DVec3::new(0.0, 0.0, 0.02);
        let ik = fabrik_arm(s, u, f, world[arm.lowerarm].1, near, pole(side, near - s));
        assert!(!ik.reached && ik.residual > 0.01);
        assert!(ik.flexion.to_degrees() <= ELBOW_MAX_FLEXION_DEG + 0.01);
    }
}
