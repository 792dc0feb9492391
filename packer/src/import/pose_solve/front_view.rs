//! The solve measured against its source, both in the front view: origin the shoulders'
//! midpoint, X from the right shoulder to the left, Y up, the unit the shoulder width (the
//! source's as [`super::normalise`] defines it; the avatar's where a landmark model sees its
//! shoulders, [`super::avatar`]).
//! Frame i of the clip against frame i of the source, on the source as read (no depth, no
//! smoothing): wrists and elbows by distance, each finger by the angle of its knuckle → end
//! joint direction (MediaPipe 5 → 7 against `index_01` → `index_03`, the thumb's 1 → 3 against
//! `thumb_01` → `thumb_03`) on frames the source has the hand.

use glam::DVec2;

use super::avatar::AvatarBody;
use super::hands::FINGER_BASE;
use super::normalise::{elbow, median, wrist, Signer};
use crate::generate::{Rig, Side};
use crate::source::SourceClip;

/// Errors of one clip against its source, every measured frame.
#[derive(Clone, Debug, Default)]
pub struct FrontViewErrors {
    /// Shoulder widths, both wrists of every frame.
    pub wrist: Vec<f64>,
    pub elbow: Vec<f64>,
    /// Shoulder widths: the wrist against the hand model's wrist (MediaPipe's hand point 0), on
    /// frames the source has the hand.
    pub hand_wrist: Vec<f64>,
    /// Degrees, every finger of every hand on frames the source has it.
    pub finger_deg: Vec<f64>,
    /// The wrist and elbow errors of the points the source saw ([`Signer::arms_seen`]: in the
    /// picture, confidence at least [`super::normalise::SEEN`]), not guessed.
    pub wrist_seen: Vec<f64>,
    pub elbow_seen: Vec<f64>,
    /// The least elbow error any avatar elbow could have, per elbow error above: how much
    /// farther the signer's elbow is from the avatar's shoulder joint than the avatar's upper
    /// arm is long (the avatar's proportions' share of the error).
    pub elbow_floor: Vec<f64>,
}

impl FrontViewErrors {
    pub fn extend(&mut self, other: &FrontViewErrors) {
        self.wrist.extend(&other.wrist);
        self.elbow.extend(&other.elbow);
        self.finger_deg.extend(&other.finger_deg);
        self.hand_wrist.extend(&other.hand_wrist);
        self.elbow_floor.extend(&other.elbow_floor);
        self.wrist_seen.extend(&other.wrist_seen);
        self.elbow_seen.extend(&other.elbow_seen);
    }

    /// Medians of the wrist and elbow errors where the source saw the points (NaN where it saw
    /// none).
    pub fn seen_medians(&self) -> (f64, f64) {
        let m = |v: &[f64]| {
            if v.is_empty() {
                f64::NAN
            } else {
                median(&mut v.to_vec())
            }
        };
        (m(&self.wrist_seen), m(&self.elbow_seen))
    }

    pub fn medians(&self) -> (f64, f64, f64) {
        (
            median(&mut self.wrist.clone()),
            median(&mut self.elbow.clone()),
            median(&mut self.finger_deg.clone()),
        )
    }
}

/// Measures `clip` (solved on `rig`) against `source`.
pub fn measure(source: &Signer, rig: &Rig, clip: &SourceClip) -> FrontViewErrors {
    let avatar = AvatarBody::new(rig);
    let sides = [Side::Left, Side::Right];
    // Each upper arm's length and its shoulder joint, in the avatar's front view.
    let upper: Vec<(f64, glam::DVec2)> = sides
        .iter()
        .map(|&s| {
            let a = rig.arm(s);
            let joint = avatar.world_rest[a.upperarm].1;
            (
                joint.distance(avatar.world_rest[a.lowerarm].1) / avatar.unit,
                avatar.front(joint).truncate(),
            )
        })
        .collect();
    let mut out = FrontViewErrors::default();
    for (f, rotations) in clip.rotations.iter().enumerate().take(source.frames) {
        let world = rig.fk(rotations);
        let front = |j: usize| avatar.front(world[j].1).truncate();
        if source.arms.present[f] {
            let pts = &source.arms.points[f];
            for (s, &side) in sides.iter().enumerate() {
                if source.unseen_arm == Some(s) {
                    // An arm the file never shows rests: there is nothing to follow.
                    continue;
                }
                let arm = rig.arm(side);
                let w = front(arm.hand).distance(pts[wrist(s)].truncate());
                let e = front(arm.lowerarm).distance(pts[elbow(s)].truncate());
                out.wrist.push(w);
                out.elbow.push(e);
                if source.arms_seen[f][wrist(s)] {
                    out.wrist_seen.push(w);
                }
                if source.arms_seen[f][elbow(s)] {
                    out.elbow_seen.push(e);
                }
                let (length, joint) = upper[s];
                let reach = pts[elbow(s)].truncate().distance(joint);
                out.elbow_floor.push((reach - length).max(0.0));
            }
        }
        for (s, &side) in sides.iter().enumerate() {
            let Some(hand) = &source.hands[s] else {
                continue;
            };
            if !hand.present[f] {
                continue;
            }
            let arm = rig.arm(side);
            out.hand_wrist
                .push(front(arm.hand).distance(hand.points[f][0].truncate()));
            for (k, &base) in FINGER_BASE.iter().enumerate() {
                let theirs = (hand.points[f][base + 2] - hand.points[f][base]).truncate();
                let ours = front(arm.fingers[k][2]) - front(arm.fingers[k][0]);
                out.finger_deg.push(angle_deg(theirs, ours));
            }
        }
    }
    out
}

/// The angle between two picture directions, degrees (0 where either is a point).
pub fn angle_deg(a: DVec2, b: DVec2) -> f64 {
    if a.length_squared() < 1e-18 || b.length_squared() < 1e-18 {
        return 0.0;
    }
    a.angle_to(b).abs().to_degrees()
}

/// Every limited joint (elbow, wrist, fingers: [`crate::generate::limits`]) on every frame of
/// `clip` past its limits by more than `tolerance_deg`, and every non-finite rotation, as
/// `frame, joint: what` lines.
pub fn limit_violations(rig: &Rig, clip: &SourceClip, tolerance_deg: f64) -> Vec<String> {
    use crate::generate::limits::{limited_joints, Range};
    let joints: Vec<_> = [Side::Left, Side::Right]
        .iter()
        .flat_map(|&s| limited_joints(rig, s).into_iter().map(move |j| (s, j)))
        .collect();
    let mut out = Vec::new();
    for (f, frame) in clip.rotations.iter().enumerate() {
        if let Some(j) = frame.iter().position(|q| !q.is_finite()) {
            out.push(format!("frame {f}, joint {j}: not finite"));
        }
        for (side, j) in &joints {
            let m = j.measure(rig, frame[j.joint]);
            let past = |v: f64, r: Range| (r.lo - v).max(v - r.hi);
            let l = &j.limits;
            let over = past(m.flexion, l.flexion)
                .max(past(m.deviation, l.deviation))
                .max(past(m.twist, l.twist));
            if over > tolerance_deg || !over.is_finite() {
                out.push(format!("frame {f}, {side:?} {}: {m:.1?}", l.name));
            }
        }
    }
    out
}
