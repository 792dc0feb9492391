//! The hands: the wrist's orientation from the palm, then each finger's joints.
//!
//! **Wrist:** the palm's frame is measured on the signer (finger direction wrist → middle
//! knuckle, points 0 → 9; palm normal across the knuckles 5 and 17), taken into the forearm's
//! frame and given to the hand joint as the nearest orientation the wrist's range allows.
//!
//! **Fingers:** each finger's three joints are fitted to the signer's finger: the angles the
//! generator's limits name (flexion and spread at the knuckle, flexion at the middle and end
//! joints; the thumb's base also turns about its own axis) are searched within those limits for
//! the avatar's bones that point as the signer's do, in 3-D and above all in the front view
//! (knuckle → end joint, what the eye reads), starting from the last frame's angles so the
//! fingers move continuously. The end joint is kept loosely coupled to the middle one (about
//! two-thirds of its bend, as fingers move), which settles it where the picture cannot.

use glam::{DMat3, DQuat, DVec3};

use super::depth::palm_normal;
use crate::generate::limits::{limited_joints, JointAngles, LimitedJoint};
use crate::generate::{Rig, Side};

/// First point of each finger in MediaPipe's 21 (thumb CMC, then each knuckle).
pub const FINGER_BASE: [usize; 5] = [1, 5, 9, 13, 17];

/// The angles of one finger's joints, degrees: `[knuckle flexion, knuckle spread, knuckle
/// twist, middle flexion, end flexion]` (twist is the thumb's only).
pub type FingerAngles = [f64; 5];

/// One hand's solver: the limits, and the last frame's angles.
pub struct HandSolver {
    pub side: Side,
    /// Elbow, wrist, then three joints per finger, thumb first (as `limited_joints`).
    pub joints: Vec<LimitedJoint>,
    last: Option<[FingerAngles; 5]>,
}

impl HandSolver {
    pub fn new(rig: &Rig, side: Side) -> HandSolver {
        HandSolver {
            side,
            joints: limited_joints(rig, side),
            last: None,
        }
    }

    fn wrist_joint(&self) -> &LimitedJoint {
        &self.joints[1]
    }

    fn finger_joint(&self, finger: usize, k: usize) -> &LimitedJoint {
        &self.joints[2 + 3 * finger + k]
    }

    /// The hand's world rotation that gives it the signer's palm (points wrist-relative or not).
    pub fn palm_rotation(&self, rig: &Rig, points: &[DVec3]) -> DQuat {
        let arm = rig.arm(self.side);
        let along = (points[9] - points[0]).normalize_or(DVec3::NEG_Y);
        let n = palm_normal(self.side as usize, points);
        let frame = |f: DVec3, n: DVec3| {
            let n = (n - f * n.dot(f)).normalize_or(f.any_orthonormal_vector());
            DMat3::from_cols(f, n, f.cross(n))
        };
        let world = frame(along, n);
        let local = frame(
            arm.finger_dir_local.normalize(),
            arm.palm_normal_local.normalize(),
        );
        DQuat::from_mat3(&(world * local.transpose())).normalize()
    }

    /// Writes the hand joint's local rotation: the signer's palm, as near as the wrist allows,
    /// under the already posed forearm. `points` is the signer's hand, `None` where it is never
    /// seen (the hand then rests relative to the forearm).
    pub fn solve_wrist(&self, rig: &Rig, points: Option<&[DVec3]>, local: &mut [DQuat]) {
        let arm = rig.arm(self.side);
        let Some(points) = points else {
            local[arm.hand] = rig.rest_rotation[arm.hand];
            return;
        };
        let world = rig.fk(local);
        let lower = world[arm.lowerarm].0;
        let target = self.palm_rotation(rig, points);
        local[arm.hand] = self
            .wrist_joint()
            .nearest(rig, (lower.conjugate() * target).normalize());
    }

    /// Writes the finger joints' local rotations fitted to the signer's hand `points`, under the
    /// already posed hand.
    pub fn solve_fingers(&mut self, rig: &Rig, points: &[DVec3], local: &mut [DQuat]) {
        let arm = rig.arm(self.side);
        let world = rig.fk(local);
        let (hand_rot, hand_pos) = world[arm.hand];
        let mut solved = [[0.0; 5]; 5];
        for (f, out) in solved.iter_mut().enumerate() {
            let base = FINGER_BASE[f];
            let target: [DVec3; 3] = std::array::from_fn(|k| {
                (points[base + k + 1] - points[base + k]).normalize_or(DVec3::Y)
            });
            let seen = points[base + 2] - points[base];
            let start = self.last.map_or([0.0; 5], |l| l[f]);
            *out = self.fit_finger(rig, f, (hand_rot, hand_pos), &target, seen, start);
            for (k, q) in self.finger_locals(rig, f, out).into_iter().enumerate() {
                local[arm.fingers[f][k]] = q;
            }
        }
        self.last = Some(solved);
    }

    /// The rest of the hand where it is never seen.
    pub fn rest_fingers(&self, rig: &Rig, local: &mut [DQuat]) {
        for f in rig.arm(self.side).fingers.iter().flatten() {
            local[*f] = rig.rest_rotation[*f];
        }
    }

    fn finger_locals(&self, rig: &Rig, f: usize, a: &FingerAngles) -> [DQuat; 3] {
        [0, 1, 2].map(|k| self.finger_local(rig, f, k, a))
    }

    /// The local rotation of the finger's `k`-th joint (knuckle 0, middle 1, end 2) for the
    /// angles: the knuckle takes flexion, spread and (the thumb only) twist, the others flexion.
    fn finger_local(&self, rig: &Rig, f: usize, k: usize, a: &FingerAngles) -> DQuat {
        let angles = match k {
            0 => JointAngles {
                flexion: a[0],
                deviation: a[1],
                twist: if f == 0 { a[2] } else { 0.0 },
            },
            _ => JointAngles {
                flexion: a[k + 2],
                deviation: 0.0,
                twist: 0.0,
            },
        };
        self.finger_joint(f, k).compose(rig, angles)
    }

    /// The finger's joint positions (knuckle, middle, end, tip) for its joints' local rotations.
    fn finger_points(
        &self,
        rig: &Rig,
        f: usize,
        hand: (DQuat, DVec3),
        q: &[DQuat; 3],
    ) -> [DVec3; 4] {
        let arm = rig.arm(self.side);
        let (mut r, mut p) = hand;
        let mut out = [DVec3::ZERO; 4];
        for k in 0..3 {
            p += r * rig.rest_translation[arm.fingers[f][k]];
            r *= q[k];
            out[k] = p;
        }
        out[3] = p + r * DVec3::new(0.0, arm.tip_length[f], 0.0);
        out
    }

    /// The ranges searched, per angle of [`FingerAngles`].
    fn ranges(&self, f: usize) -> [(f64, f64); 5] {
        let (k, m, e) = (
            self.finger_joint(f, 0).limits,
            self.finger_joint(f, 1).limits,
            self.finger_joint(f, 2).limits,
        );
        let twist = if f == 0 {
            (k.twist.lo, k.twist.hi)
        } else {
            (0.0, 0.0)
        };
        [
            (k.flexion.lo, k.flexion.hi),
            (k.deviation.lo, k.deviation.hi),
            twist,
            (m.flexion.lo, m.flexion.hi),
            (e.flexion.lo, e.flexion.hi),
        ]
    }

    fn fit_finger(
        &self,
        rig: &Rig,
        f: usize,
        hand: (DQuat, DVec3),
        target: &[DVec3; 3],
        seen: DVec3,
        start: FingerAngles,
    ) -> FingerAngles {
        let ranges = self.ranges(f);
        let seen2 = seen.truncate();
        let seen_dir = seen2.normalize_or_zero();
        let cost = |a: &FingerAngles, q: &[DQuat; 3]| {
            let p = self.finger_points(rig, f, hand, q);
            let mut c = 0.0;
            for k in 0..3 {
                let d = (p[k + 1] - p[k]).normalize_or(DVec3::Y);
                c += 1.0 - d.dot(target[k]);
            }
            // Knuckle → end joint in the front view, weighted by how clearly it is seen.
            let ours = (p[2] - p[0]).truncate().normalize_or_zero();
            c += 2.0 * (1.0 - ours.dot(seen_dir));
            let coupling = (a[4] - 0.67 * a[3]).to_radians();
            c + 0.05 * coupling * coupling
        };
        let clamp = |a: &mut FingerAngles| {
            for (v, (lo, hi)) in a.iter_mut().zip(ranges) {
                *v = v.clamp(lo, hi);
            }
        };
        // Which joint each angle of `FingerAngles` turns: a step in one angle recomposes that
        // joint only (the search's cost is mostly `compose`; the result is the same to the bit).
        const JOINT_OF_ANGLE: [usize; 5] = [0, 0, 0, 1, 2];
        let search = |mut a: FingerAngles| {
            clamp(&mut a);
            let mut q = self.finger_locals(rig, f, &a);
            let mut best = cost(&a, &q);
            let mut step = 16.0;
            while step >= 0.5 {
                let mut moved = false;
                for i in 0..5 {
                    if ranges[i].0 == ranges[i].1 {
                        continue;
                    }
                    for s in [-1.0, 1.0] {
                        let mut t = a;
                        t[i] += s * step;
                        // `a` is clamped already, so this clamps `t[i]` only.
                        clamp(&mut t);
                        let mut qt = q;
                        qt[JOINT_OF_ANGLE[i]] = self.finger_local(rig, f, JOINT_OF_ANGLE[i], &t);
                        let c = cost(&t, &qt);
                        if c < best - 1e-12 {
                            (best, a, q, moved) = (c, t, qt, true);
                        }
                    }
                }
                if !moved {
                    step *= 0.5;
                }
            }
            (best, a)
        };
        let (mut best, mut angles) = search(start);
        // From a bent start too, where the last frame's angles may sit in the wrong valley.
        if self.last.is_none() || best > 0.2 {
            for seed in [[45.0, 0.0, 0.0, 60.0, 40.0], [80.0, 0.0, 0.0, 90.0, 60.0]] {
                let (c, a) = search(seed);
                if c < best {
                    (best, angles) = (c, a);
                }
            }
        }
        angles
    }
}
