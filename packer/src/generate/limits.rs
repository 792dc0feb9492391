//! Anatomical joint limits of the arm and hand, as data, and their measurement on the rig.
//!
//! Each limited joint is measured in its own local frame relative to the MakeHuman game-engine
//! rig's rest pose: the rotation `rest⁻¹ · local` is split into a twist about the bone (the
//! joint's local direction to its child) and a swing of the bone, and the swing into
//! **flexion** (the bone turning about the joint's flexion axis, positive toward the palm for the
//! wrist and the fingers, positive bending for the elbow) and **deviation** (the bone turning
//! out of that plane). Elbow flexion is counted from the straight arm (the rest pose's own bend
//! added); every other angle is counted from the rest pose (the rig's rest fingers are curled
//! slightly, about 8°, so a straight finger is a small negative flexion).
//!
//! | joint | flexion | deviation | twist |
//! |---|---|---|---|
//! | elbow (lowerarm) | 0 … 150° (no hyperextension) | ±5° (a hinge) | ±5° (the rig twists the forearm at the wrist) |
//! | wrist (hand) | −70° (extension) … 80° | −35° (ulnar) … 25° (radial) | ±90° (pronation / supination, carried by the hand joint: the rig has no forearm twist bone) |
//! | finger knuckle (MCP) | −30° … 100° | ±25° (spread) | ±10° |
//! | finger middle joint (PIP) | −15° … 110° | ±10° | ±10° |
//! | finger end joint (DIP) | −15° … 90° | ±10° | ±10° |
//! | thumb base (CMC) | −40° … 70° | ±70° (abduction, opposition) | ±70° (opposition's axial turn) |
//! | thumb MCP | −20° … 80° | ±15° | ±15° |
//! | thumb IP | −20° … 90° | ±10° | ±10° |
//!
//! Sources: the usual clinical ranges of motion (elbow 0–150°, wrist flexion 80° / extension 70°,
//! radial 20–25° / ulnar 30–35° deviation, pronation and supination 80–90°, MCP 90–100°, PIP
//! 100–110°, DIP 80–90° with a little hyperextension), rounded outward slightly for the rig.

use glam::{DQuat, DVec3};

use super::handshape::HandAxes;
use super::{Rig, Side};

/// A range in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub lo: f64,
    pub hi: f64,
}

const fn r(lo: f64, hi: f64) -> Range {
    Range { lo, hi }
}

impl Range {
    pub fn contains(&self, deg: f64) -> bool {
        (self.lo..=self.hi).contains(&deg)
    }
}

/// One kind of joint's limits, degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    pub name: &'static str,
    pub flexion: Range,
    pub deviation: Range,
    pub twist: Range,
}

pub const ELBOW: JointLimits = JointLimits {
    name: "elbow",
    flexion: r(0.0, 150.0),
    deviation: r(-5.0, 5.0),
    twist: r(-5.0, 5.0),
};
pub const WRIST: JointLimits = JointLimits {
    name: "wrist",
    flexion: r(-70.0, 80.0),
    deviation: r(-35.0, 25.0),
    twist: r(-90.0, 90.0),
};
/// `[knuckle, middle, end]` of the four fingers.
pub const FINGER: [JointLimits; 3] = [
    JointLimits {
        name: "finger MCP",
        flexion: r(-30.0, 100.0),
        deviation: r(-25.0, 25.0),
        twist: r(-10.0, 10.0),
    },
    JointLimits {
        name: "finger PIP",
        flexion: r(-15.0, 110.0),
        deviation: r(-10.0, 10.0),
        twist: r(-10.0, 10.0),
    },
    JointLimits {
        name: "finger DIP",
        flexion: r(-15.0, 90.0),
        deviation: r(-10.0, 10.0),
        twist: r(-10.0, 10.0),
    },
];
/// `[CMC, MCP, IP]` of the thumb.
pub const THUMB: [JointLimits; 3] = [
    JointLimits {
        name: "thumb CMC",
        flexion: r(-40.0, 70.0),
        deviation: r(-70.0, 70.0),
        twist: r(-70.0, 70.0),
    },
    JointLimits {
        name: "thumb MCP",
        flexion: r(-20.0, 80.0),
        deviation: r(-15.0, 15.0),
        twist: r(-15.0, 15.0),
    },
    JointLimits {
        name: "thumb IP",
        flexion: r(-20.0, 90.0),
        deviation: r(-10.0, 10.0),
        twist: r(-10.0, 10.0),
    },
];

/// Where a joint's limits apply: its axes in its local frame.
#[derive(Clone, Copy, Debug)]
pub struct LimitedJoint {
    pub joint: usize,
    pub limits: JointLimits,
    /// Toward the child, in the joint's local frame (unit).
    pub bone: DVec3,
    /// The flexion axis, in the joint's local frame, perpendicular to `bone` (unit).
    pub axis: DVec3,
    /// Flexion the rest pose already has, degrees (the elbow's rest bend; zero elsewhere).
    pub rest_flexion: f64,
}

/// Angles of a joint, degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointAngles {
    pub flexion: f64,
    pub deviation: f64,
    pub twist: f64,
}

impl LimitedJoint {
    fn new(joint: usize, limits: JointLimits, bone: DVec3, axis: DVec3, rest_flexion: f64) -> Self {
        let bone = bone.normalize();
        let axis = (axis - bone * axis.dot(bone)).normalize();
        LimitedJoint {
            joint,
            limits,
            bone,
            axis,
            rest_flexion,
        }
    }

    /// The joint's angles for its local rotation `local`.
    pub fn measure(&self, rig: &Rig, local: DQuat) -> JointAngles {
        let delta = (rig.rest_rotation[self.joint].conjugate() * local).normalize();
        let (b, a) = (self.bone, self.axis);
        let c = a.cross(b);
        let v = DVec3::new(delta.x, delta.y, delta.z);
        let mut twist = 2.0 * v.dot(b).atan2(delta.w);
        if twist > std::f64::consts::PI {
            twist -= std::f64::consts::TAU;
        } else if twist < -std::f64::consts::PI {
            twist += std::f64::consts::TAU;
        }
        let bent = delta * b;
        JointAngles {
            flexion: self.rest_flexion + bent.dot(c).atan2(bent.dot(b)).to_degrees(),
            deviation: bent.dot(a).clamp(-1.0, 1.0).asin().to_degrees(),
            twist: twist.to_degrees(),
        }
    }

    /// The local rotation with its angles within the limits (unchanged when they are).
    pub fn clamp(&self, rig: &Rig, local: DQuat) -> DQuat {
        let m = self.measure(rig, local);
        let l = &self.limits;
        let k = JointAngles {
            flexion: m.flexion.clamp(l.flexion.lo, l.flexion.hi),
            deviation: m.deviation.clamp(l.deviation.lo, l.deviation.hi),
            twist: m.twist.clamp(l.twist.lo, l.twist.hi),
        };
        if k == m {
            return local;
        }
        let (b, a) = (self.bone, self.axis);
        let c = a.cross(b);
        let (f, d) = (
            (k.flexion - self.rest_flexion).to_radians(),
            k.deviation.to_radians(),
        );
        let bent = (b * f.cos() + c * f.sin()) * d.cos() + a * d.sin();
        let swing = DQuat::from_rotation_arc(b, bent.normalize());
        let twist = DQuat::from_axis_angle(b, k.twist.to_radians());
        (rig.rest_rotation[self.joint] * swing * twist).normalize()
    }
}

impl LimitedJoint {
    /// The local rotation with the given angles (the inverse of [`LimitedJoint::measure`]).
    pub fn compose(&self, rig: &Rig, k: JointAngles) -> DQuat {
        let (b, a) = (self.bone, self.axis);
        let c = a.cross(b);
        let (f, d) = (
            (k.flexion - self.rest_flexion).to_radians(),
            k.deviation.to_radians(),
        );
        let bent = (b * f.cos() + c * f.sin()) * d.cos() + a * d.sin();
        let swing = DQuat::from_rotation_arc(b, bent.normalize());
        let twist = DQuat::from_axis_angle(b, k.twist.to_radians());
        (rig.rest_rotation[self.joint] * swing * twist).normalize()
    }

    /// The local rotation within the limits that turns the child nearest to `local` (the least
    /// rotation angle between them, as `parent · result` against `parent · local` in the world):
    /// [`LimitedJoint::clamp`] clamps each angle on its own, which for a rotation far past two
    /// limits is not the nearest one; this refines the clamp by a pattern search over the three
    /// angles within their ranges (to a quarter degree).
    pub fn nearest(&self, rig: &Rig, local: DQuat) -> DQuat {
        let clamped = self.clamp(rig, local);
        if clamped.angle_between(local) < 1e-9 {
            return local;
        }
        let m = self.measure(rig, clamped);
        self.search(rig, local, [m.flexion, m.deviation, m.twist], 8.0)
    }

    /// [`LimitedJoint::nearest`] searched from `seed` (a rotation within the limits, such as the
    /// previous frame's): the nearest rotation in the seed's neighbourhood, so a sequence of
    /// targets that moves smoothly gives rotations that do too (the search from the clamp can
    /// jump between two near-equal optima from one frame to the next).
    pub fn nearest_from(&self, rig: &Rig, local: DQuat, seed: DQuat) -> DQuat {
        if self.clamp(rig, local).angle_between(local) < 1e-9 {
            return local;
        }
        let m = self.measure(rig, seed);
        let l = &self.limits;
        let start = [
            m.flexion.clamp(l.flexion.lo, l.flexion.hi),
            m.deviation.clamp(l.deviation.lo, l.deviation.hi),
            m.twist.clamp(l.twist.lo, l.twist.hi),
        ];
        self.search(rig, local, start, 2.0)
    }

    /// Pattern search over the three angles within their ranges from `start`, the first step
    /// `step` degrees, down to a quarter degree: the rotation nearest `local`.
    fn search(&self, rig: &Rig, local: DQuat, start: [f64; 3], step: f64) -> DQuat {
        let l = &self.limits;
        let ranges = [l.flexion, l.deviation, l.twist];
        let eval = |k: &[f64; 3]| {
            let q = self.compose(
                rig,
                JointAngles {
                    flexion: k[0],
                    deviation: k[1],
                    twist: k[2],
                },
            );
            (q.angle_between(local), q)
        };
        let mut k = start;
        let (mut best, mut q) = eval(&k);
        let mut step = step;
        while step >= 0.25 {
            let mut improved = false;
            for i in 0..3 {
                for sgn in [-1.0, 1.0] {
                    let mut t = k;
                    t[i] = (t[i] + sgn * step).clamp(ranges[i].lo, ranges[i].hi);
                    let (e, tq) = eval(&t);
                    if e < best - 1e-12 {
                        (best, q, k) = (e, tq, t);
                        improved = true;
                    }
                }
            }
            if !improved {
                step *= 0.5;
            }
        }
        q
    }
}

/// The limited joints of one arm: elbow, wrist, then each finger's three joints, thumb first.
pub fn limited_joints(rig: &Rig, side: Side) -> Vec<LimitedJoint> {
    let world = rig.fk(&rig.rest_rotation);
    let arm = rig.arm(side);
    let mut out = Vec::new();
    // Elbow: the hinge is the rest arm's plane normal; positive bends the forearm away from
    // the upper arm's line.
    let (s, e, w) = (
        world[arm.upperarm].1,
        world[arm.lowerarm].1,
        world[arm.hand].1,
    );
    let (du, df) = ((e - s).normalize(), (w - e).normalize());
    let lower_r = world[arm.lowerarm].0.conjugate();
    out.push(LimitedJoint::new(
        arm.lowerarm,
        ELBOW,
        rig.rest_translation[arm.hand],
        lower_r * du.cross(df),
        du.angle_between(df).to_degrees(),
    ));
    // Wrist: flexion turns the fingers toward the palm; positive deviation toward the thumb.
    let (f, n) = (arm.finger_dir_local, arm.palm_normal_local);
    let hand_r = world[arm.hand].0.conjugate();
    let across = hand_r * (world[arm.fingers[1][0]].1 - world[arm.fingers[4][0]].1);
    let a = f.cross(n);
    let a = if a.cross(f).dot(n) >= 0.0 { a } else { -a };
    let mut wrist = LimitedJoint::new(arm.hand, WRIST, f, a, 0.0);
    if wrist.axis.dot(across) < 0.0 {
        // Deviation is measured toward `axis`: make that the thumb side by flipping the sign
        // convention of the table instead of the axis (the flexion sense must stay).
        wrist.limits.deviation = r(-WRIST.deviation.hi, -WRIST.deviation.lo);
    }
    out.push(wrist);
    let axes = HandAxes::new(rig, side);
    for (fi, finger) in arm.fingers.iter().enumerate() {
        for (k, &j) in finger.iter().enumerate() {
            let bone = if k < 2 {
                rig.rest_translation[finger[k + 1]]
            } else {
                DVec3::Y
            };
            let limits = if fi == 0 { THUMB[k] } else { FINGER[k] };
            out.push(LimitedJoint::new(j, limits, bone, axes.flex[fi][k], 0.0));
        }
    }
    out
}

/// Clamps every limited joint of the arm in `local`.
pub fn clamp_arm(rig: &Rig, joints: &[LimitedJoint], local: &mut [DQuat]) {
    for j in joints {
        local[j.joint] = j.clamp(rig, local[j.joint]);
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_rig::rig;
    use super::*;

    #[test]
    fn the_rest_pose_is_within_the_limits_and_clamping_is_a_projection() {
        let rig = rig();
        for side in [Side::Left, Side::Right] {
            for j in limited_joints(&rig, side) {
                let m = j.measure(&rig, rig.rest_rotation[j.joint]);
                assert!(m.deviation.abs() < 1e-6 && m.twist.abs() < 1e-6, "{m:?}");
                assert!(
                    j.limits.flexion.contains(m.flexion),
                    "{}: {m:?}",
                    j.limits.name
                );
                // A rotation far past every limit comes back onto them, and clamping again
                // changes nothing.
                let wild = rig.rest_rotation[j.joint]
                    * DQuat::from_axis_angle(j.axis, 2.5)
                    * DQuat::from_axis_angle(j.bone, -2.0);
                let c = j.clamp(&rig, wild);
                let m = j.measure(&rig, c);
                let l = j.limits;
                assert!(
                    (m.flexion - l.flexion.hi).abs() < 1e-6
                        || (m.flexion - l.flexion.lo).abs() < 1e-6,
                    "{}: {m:?}",
                    l.name
                );
                assert!((m.twist - l.twist.lo).abs() < 1e-6, "{}: {m:?}", l.name);
                assert!(j.clamp(&rig, c).angle_between(c) < 1e-6);
            }
        }
    }
}
