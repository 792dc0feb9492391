//! The arms: the wrist placed where the signer's is relative to the body, the elbow turned to
//! where the signer's is.
//!
//! The signer's front view maps onto the avatar's by the shoulders (the midpoint onto the
//! midpoint, a shoulder width onto a shoulder width), which keeps a hand's place relative to the
//! body whatever the proportions. Near the face the proportions matter (the avatar's chin may be
//! higher above the shoulders than the signer's): there the hand keeps its place relative to the
//! face instead, as seed paper 002's contact-preserving retargeting does: the face point nearest
//! the hand is the fixed sensitive point, and the hand moves with it from the signer's face to
//! the avatar's (fully within 0.2 shoulder widths of it, not at all beyond 0.5).
//!
//! The wrist's depth is the signer's ([`super::depth`]) where the avatar's arm can reach it;
//! where it cannot, the depth gives way first (the front view is what is measured and seen
//! most), then the picture position. The elbow's swivel about the shoulder–wrist line is chosen
//! from a full turn to put the elbow nearest the signer's in the front view (its depth counting
//! less), close to the last frame's, and outside the torso.

use glam::{DQuat, DVec3};

use super::avatar::{AvatarBody, FACE_LANDMARKS};
use super::normalise::{elbow, face_point, wrist, Signer};
use crate::generate::body::TORSO_RADIUS_M;
use crate::generate::ik::{
    arm_lengths, fabrik_arm, pose_arm_swivelled, swivelled_pole, ELBOW_MAX_FLEXION_DEG,
};
use crate::generate::{Rig, Side};
/// Within this distance (shoulder widths, front view) of a face point the hand keeps its place
/// relative to the face; beyond [`FACE_FAR`], relative to the shoulders; smooth between.
const FACE_NEAR: f64 = 0.2;
const FACE_FAR: f64 = 0.5;
/// Share of the arm's full reach the wrist is kept within (a locked-straight arm looks stiff and
/// leaves the IK no room).
const REACH_SHARE: f64 = 0.98;
/// The least depth of a wrist in front of the shoulders, and the most an elbow may be behind
/// them, shoulder widths.
const MIN_WRIST_FORWARD: f64 = 0.1;
const MAX_ELBOW_BACK: f64 = 0.15;
/// Where a wrist is out of reach even in the picture: the least forward slope of the arm.
const UNREACHED_FORWARD: f64 = 0.35;
/// The torso capsule the elbow keeps out of, metres.
const ELBOW_TORSO_RADIUS_M: f64 = 0.10;

fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// How far (metres, world) the signer's hand `side` moves on frame `f` to keep its place
/// relative to the avatar's face: zero away from the face. `head_turn` is the avatar's head
/// rotation on the frame (its face points turn with it).
pub fn face_contact_shift(
    signer: &Signer,
    f: usize,
    side: usize,
    avatar: &AvatarBody,
    head_turn: DQuat,
) -> DVec3 {
    let Some(face) = &signer.face else {
        return DVec3::ZERO;
    };
    let arm_wrist = signer.arms.points[f][wrist(side)] + signer.hand_wrist_offset[side][f];
    // The hand's points (wrist-relative after smoothing) where the hand is known, else the wrist.
    let hand: Vec<DVec3> = match &signer.hands[side] {
        Some(h) => h.points[f].iter().map(|p| arm_wrist + *p).collect(),
        None => vec![arm_wrist],
    };
    let mut weighted = DVec3::ZERO;
    let mut total = 0.0;
    let mut nearest = f64::MAX;
    for (k, (points, _)) in FACE_LANDMARKS.iter().enumerate() {
        let anchor = points
            .iter()
            .map(|n| face.points[f][face_point(n)])
            .sum::<DVec3>()
            / points.len() as f64;
        let d = hand
            .iter()
            .map(|p| p.truncate().distance(anchor.truncate()))
            .fold(f64::MAX, f64::min);
        nearest = nearest.min(d);
        // In the front view only: the signer's face depth is not known well enough.
        let mut shift = avatar.face_point(k, head_turn) - avatar.place(anchor);
        shift.z = 0.0;
        let w = 1.0 / (d * d + 1e-4);
        weighted += shift * w;
        total += w;
    }
    let strength = 1.0 - smoothstep(FACE_NEAR, FACE_FAR, nearest);
    weighted / total.max(1e-12) * strength
}

/// One arm's solver, holding the last frame's elbow for continuity.
pub struct ArmSolver {
    pub side: Side,
    shoulder: DVec3,
    upper: f64,
    fore: f64,
    last_elbow: Option<DVec3>,
}

/// What the arm reached on a frame, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmResult {
    pub wrist_target: DVec3,
    pub wrist: DVec3,
    pub elbow: DVec3,
}

impl ArmSolver {
    pub fn new(rig: &Rig, avatar: &AvatarBody, side: Side) -> ArmSolver {
        let (upper, fore) = arm_lengths(rig, &avatar.world_rest, side);
        ArmSolver {
            side,
            shoulder: avatar.world_rest[rig.arm(side).upperarm].1,
            upper,
            fore,
            last_elbow: None,
        }
    }

    /// The wrist target within the arm's reach: depth gives way first, then the picture.
    fn reachable(&self, target: DVec3) -> DVec3 {
        let s = self.shoulder;
        let max = REACH_SHARE * (self.upper + self.fore);
        let min_interior = (180.0 - ELBOW_MAX_FLEXION_DEG).to_radians();
        let min = 1.02
            * (self.upper * self.upper + self.fore * self.fore
                - 2.0 * self.upper * self.fore * min_interior.cos())
            .sqrt();
        let d = target - s;
        let seen = d.truncate().length();
        let depth = d.z;
        let len = d.length();
        if len > max {
            if seen < max {
                let z = (max * max - seen * seen).sqrt() * depth.signum();
                return DVec3::new(target.x, target.y, s.z + z);
            }
            // Out of reach in the picture too (an arm hanging lower than the avatar's reaches):
            // the arm points at it, a little forward so the hand hangs in front of the thigh.
            let dir = DVec3::new(d.x, d.y, depth.max(UNREACHED_FORWARD * seen)).normalize();
            return s + dir * max;
        }
        if len < min && seen < min {
            // In front of the shoulder unless the signer's depth says behind.
            let sign = if depth < 0.0 { -1.0 } else { 1.0 };
            let z = (min * min - seen * seen).sqrt() * sign;
            return DVec3::new(target.x, target.y, s.z + z);
        }
        target
    }

    /// The elbow for a wrist at `w` with the swivel `angle` (radians, about the shoulder–wrist
    /// line from the natural elbow of [`crate::generate::ik::pole`]), as FABRIK places it.
    fn elbow_at(&self, w: DVec3, angle: f64) -> DVec3 {
        let s = self.shoulder;
        let axis = (w - s).normalize_or(DVec3::NEG_Y);
        let d = s.distance(w).min(self.upper + self.fore);
        let a = (self.upper * self.upper - self.fore * self.fore + d * d) / (2.0 * d.max(1e-9));
        let r = (self.upper * self.upper - a * a).max(0.0).sqrt();
        let pole = swivelled_pole(self.side, w - s, angle);
        let bend = (pole - axis * pole.dot(axis)).normalize_or(axis.any_orthonormal_vector());
        s + axis * a + bend * r
    }

    /// Solves the arm onto the signer's frame: writes the upper and lower arm's locals.
    pub fn solve(
        &mut self,
        rig: &Rig,
        avatar: &AvatarBody,
        wrist_target: DVec3,
        elbow_target: DVec3,
        local: &mut [DQuat],
    ) -> ArmResult {
        let w = avatar
            .body
            .outside_torso(self.reachable(wrist_target), TORSO_RADIUS_M);
        let w = self.reachable(w);
        let unit2 = avatar.unit * avatar.unit;
        let cost = |angle: f64| {
            let e = self.elbow_at(w, angle);
            let seen = (e - elbow_target).truncate().length_squared();
            let depth = (e.z - elbow_target.z).powi(2);
            let steady = self
                .last_elbow
                .map_or(0.0, |p: DVec3| p.distance_squared(e));
            // How deep the elbow would sit in the torso (a slimmer capsule than the wrist's:
            // the elbow is at the body's side).
            let inside = avatar
                .body
                .outside_torso(e, ELBOW_TORSO_RADIUS_M)
                .distance(e);
            (seen + 0.1 * depth + 0.5 * steady + 20.0 * inside * inside) / unit2
        };
        let step = 4f64.to_radians();
        let mut best = (f64::MAX, 0.0);
        let mut a = -std::f64::consts::PI;
        while a < std::f64::consts::PI {
            let c = cost(a);
            if c < best.0 {
                best = (c, a);
            }
            a += step;
        }
        let mut h = step / 2.0;
        while h > 0.1f64.to_radians() {
            for cand in [best.1 - h, best.1 + h] {
                let c = cost(cand);
                if c < best.0 {
                    best = (c, cand);
                }
            }
            h *= 0.5;
        }
        let angle = best.1;
        let guess = self.elbow_at(w, angle);
        let pole = swivelled_pole(self.side, w - self.shoulder, angle);
        let ik = fabrik_arm(self.shoulder, self.upper, self.fore, guess, w, pole);
        pose_arm_swivelled(rig, self.side, &avatar.world_rest, &ik, angle, local);
        self.last_elbow = Some(ik.elbow);
        ArmResult {
            wrist_target,
            wrist: ik.wrist,
            elbow: ik.elbow,
        }
    }
}

/// The signer's wrist (the hand model's where it has the hand) and elbow of `side` on frame
/// `f`, on the avatar (world, metres), the wrist shifted by `shift` (contact with the face).
pub fn arm_targets(
    signer: &Signer,
    f: usize,
    side: usize,
    avatar: &AvatarBody,
    shift: DVec3,
) -> (DVec3, DVec3) {
    let p = &signer.arms.points[f];
    let (mut w, mut e) = (
        p[wrist(side)] + signer.hand_wrist_offset[side][f],
        p[elbow(side)],
    );
    // Hands stay in front of the shoulders and elbows not far behind them (an estimated depth
    // that says otherwise put resting hands inside the hips).
    w.z = w.z.max(MIN_WRIST_FORWARD);
    e.z = e.z.max(-MAX_ELBOW_BACK);
    (avatar.place(w) + shift, avatar.place(e) + shift * 0.5)
}
