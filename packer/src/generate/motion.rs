//! A sign description → a [`SourceClip`] on the avatar rig.
//!
//! Timeline: rest → transition in → hold at the start → movement → hold → transition back to
//! rest. Positions follow minimum-jerk easing; the wrist is placed by FABRIK each frame (so the
//! path is the hand's, not an interpolation of joint angles) and kept outside a torso capsule;
//! the wrist's world orientation comes from the palm and finger directions (slerped from rest);
//! fingers blend from rest into the handshape. Transition lengths grow with the largest joint
//! rotation they must cover, which bounds every joint's step per frame.

use glam::{DMat3, DQuat, DVec3};
use signrt::Skeleton;

use super::description::{Contact, HandSpec, Hands, Path3, SignDescription};
use super::handshape::{HandAngles, HandAxes, HandshapeLibrary};
use super::ik::{arm_lengths, fabrik_arm, pose_arm_swivelled, swivelled_pole};
use super::limits::{clamp_arm, limited_joints, LimitedJoint};
use super::{GenerateError, Rig, Side, World};
use crate::source::SourceClip;

/// Radius of the torso capsule the wrists are kept out of (spine_01 → neck_01), metres.
pub const TORSO_RADIUS_M: f64 = 0.125;
/// The largest joint rotation a transition frame may make (radians), before easing's peak.
const MAX_STEP_RAD: f64 = 0.07;
/// Seconds of each hold before and after a sign's movement unless its description says.
const HOLD_S: f64 = 0.1;
const MIN_TRANSITION_S: f64 = 0.25;
const WIGGLE_HZ: f64 = 3.0;
const WIGGLE_RAD: f64 = 0.26;

/// Seconds of each of the sign's holds, before and after its movement: the description's
/// `hold`, else [`HOLD_S`]; none for a static sign, whose whole duration is its hold.
pub fn hold_seconds(sign: &SignDescription) -> f64 {
    if sign.is_static() {
        0.0
    } else {
        sign.hold.unwrap_or(HOLD_S)
    }
}

/// Minimum-jerk easing 0 → 1.
pub fn min_jerk(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
}

fn frame(a: DVec3, b: DVec3) -> DMat3 {
    let a = a.normalize();
    let c = a.cross(b).normalize();
    DMat3::from_cols(a, c.cross(a), c)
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

/// The eyes and the mouth from the head joint on the default avatar (measured on its mesh: the
/// eyeballs' centre line 3.1 cm above the head joint, the skin over them 12.3 cm before it; the
/// lips' meeting line 4 cm below it, 13.7–14 cm before it): a point of the skin at the
/// feature's centre, its half width and its half height, metres.
const EYES_REGION: (DVec3, f64, f64) = (DVec3::new(0.0, 0.031, 0.123), 0.05, 0.018);
const MOUTH_REGION: (DVec3, f64, f64) = (DVec3::new(0.0, -0.040, 0.137), 0.028, 0.015);
/// The face's capsule from the head joint: its axis' ends and radius (metres), measured on the
/// default avatar's mesh: its front on the brow, the lips and the chin (the nose tip 1.8 cm out
/// of it), its sides a little inside the skin of the forehead's and the cheeks' fronts (a hand
/// resting on the cheek or the temple is not in it).
const FACE_CAPSULE: (DVec3, DVec3, f64) = (
    DVec3::new(0.0, -0.05, 0.074),
    DVec3::new(0.0, 0.06, 0.074),
    0.06,
);
/// How far in front of a feature a hand still hides it (a hand held farther out is in the
/// signing space, not over the face), metres.
pub const COVER_DEPTH_M: f64 = 0.15;

/// Where things are on the rest pose, for resolving places.
pub struct Body {
    pub head: DVec3,
    pub neck: DVec3,
    pub chest: DVec3,
    pub belly: DVec3,
    pub spine_bottom: DVec3,
    pub shoulders: [DVec3; 2],
}

impl Body {
    pub fn new(rig: &Rig, world: &World) -> Body {
        Body {
            head: world[rig.head].1,
            neck: world[rig.neck].1,
            chest: world[rig.spine[2]].1,
            belly: world[rig.spine[0]].1,
            spine_bottom: world[rig.spine[0]].1,
            shoulders: [
                world[rig.arm(Side::Left).upperarm].1,
                world[rig.arm(Side::Right).upperarm].1,
            ],
        }
    }

    /// How far a hand point at `p` lies inside the outline of a face feature it hides (the
    /// smaller of its margins to the outline's edges, metres; negative: it hides none), for a
    /// hand whose place is `place` (which may hide its own feature: a hand at the mouth covers
    /// the mouth).
    pub fn covering(&self, p: DVec3, place: &str) -> f64 {
        let mut worst = f64::MIN;
        for (feature, (centre, half_width, half_height)) in [
            (FaceFeature::Eyes, EYES_REGION),
            (FaceFeature::Mouth, MOUTH_REGION),
        ] {
            if feature.place() == place {
                continue;
            }
            let d = p - (self.head + centre);
            if d.z < -0.01 || d.z > COVER_DEPTH_M {
                continue;
            }
            worst = worst.max((half_width - d.x.abs()).min(half_height - d.y.abs()));
        }
        worst
    }

    /// The face feature a point of the palm at `p` ([`palm_points`]) hides from a viewer in
    /// front, if any: `p` lies in front of the feature's skin (up to [`COVER_DEPTH_M`]) within
    /// its outline.
    pub fn face_feature(&self, p: DVec3) -> Option<FaceFeature> {
        [
            (FaceFeature::Eyes, EYES_REGION),
            (FaceFeature::Mouth, MOUTH_REGION),
        ]
        .into_iter()
        .find(|(_, (centre, half_width, half_height))| {
            let c = self.head + *centre;
            let d = p - c;
            d.x.abs() <= *half_width
                && d.y.abs() <= *half_height
                && d.z >= -0.01
                && d.z <= COVER_DEPTH_M
        })
        .map(|(f, _)| f)
    }

    /// The place's point for a hand on `side`, and the direction "away from the body" there.
    pub fn place(&self, place: &str, side: Side) -> Option<(DVec3, DVec3)> {
        let sx = side.sign();
        let v = DVec3::new;
        let h = self.head;
        Some(match place {
            // Points on the skin of the default avatar (ray-cast on its mesh; a test holds each
            // within a centimetre of the surface, `out` pointing away from it).
            "head-top" => (h + v(0.0, 0.145, 0.005), DVec3::Y),
            // On the hand's side of the forehead, toward the temple, where a signer's index or
            // fingertips come to it from the side (a hand at the middle of the forehead hangs
            // over the eyes).
            "forehead" => (
                h + v(0.055 * sx, 0.086, 0.1),
                v(0.6 * sx, 0.0, 0.8).normalize(),
            ),
            "eyes" => (h + v(0.0, 0.031, 0.135), DVec3::Z),
            "nose" => (h + v(0.0, -0.004, 0.152), DVec3::Z),
            "mouth" => (h + v(0.0, -0.040, 0.139), DVec3::Z),
            "chin" => (h + v(0.0, -0.074, 0.130), DVec3::Z),
            "cheek" => (h + v(0.055 * sx, -0.01, 0.108), v(sx, 0.0, 0.8).normalize()),
            "ear" => (h + v(0.088 * sx, 0.026, 0.024), v(sx, 0.0, 0.0)),
            "neck" => (self.neck + v(0.0, 0.0, 0.062), DVec3::Z),
            "shoulder" => (
                self.shoulders[side as usize] + v(0.0, 0.02, 0.055),
                DVec3::Z,
            ),
            "chest" => (self.chest + v(0.0, 0.154, 0.105), DVec3::Z),
            "belly" => (self.belly + v(0.0, 0.07, 0.148), DVec3::Z),
            // In front of the chest and the chin, farther out than the hanging elbow (the upper arm is
            // 0.31 m): with the hand closer the forearm rises steeply and the wrist, at its
            // range, cannot turn the hand palm down or fingers forward.
            "neutral" => (self.chest + v(0.10 * sx, 0.10, 0.32), DVec3::Z),
            "neutral-high" => (self.chest + v(0.10 * sx, 0.20, 0.36), DVec3::Z),
            "neutral-low" => (self.chest + v(0.10 * sx, -0.05, 0.27), DVec3::Z),
            "side" => (
                self.shoulders[side as usize] + v(0.12 * sx, -0.22, 0.18),
                v(sx, 0.0, 0.0),
            ),
            "other-hand" => (self.chest + v(0.0, 0.03, 0.32), DVec3::Z),
            // Where fingerspelling is held: in front of the shoulder, a little toward the
            // midline, 8 cm below it (the fingers of an upright hand reach the chin), close
            // enough that the 0.31 m upper arm hangs about 25° forward, as real signers' does
            // (upper-arm rise −0.92 against their −0.88), and the forearm rises steeply.
            "spelling" => (
                self.shoulders[side as usize] + v(-0.048 * sx, -0.08, 0.21),
                DVec3::Z,
            ),
            _ => return None,
        })
    }

    /// The coarse body the hands are kept out of while signing: the torso (spine_01 → spine_03,
    /// 11 cm), the neck (neck_01 → head, 6 cm), the head (a 9 cm sphere 7 cm above the head
    /// joint) and the face (a vertical 6 cm capsule from the chin to the brow, whose front lies
    /// on the avatar's face: the sphere alone left the face 4-6 cm in front of it, so fingers
    /// could pass through the forehead or the nose), on the rest pose (the generator does not
    /// move the spine or the head).
    pub fn volumes(&self) -> [Volume; 4] {
        let skull = self.head + DVec3::new(0.0, 0.07, 0.0);
        [
            Volume {
                a: self.head + FACE_CAPSULE.0,
                b: self.head + FACE_CAPSULE.1,
                radius: FACE_CAPSULE.2,
            },
            Volume {
                a: self.spine_bottom,
                b: self.chest,
                radius: 0.11,
            },
            Volume {
                a: self.neck,
                b: self.head,
                radius: 0.06,
            },
            Volume {
                a: skull,
                b: skull,
                radius: 0.09,
            },
        ]
    }

    /// How deep `p` is inside the body volumes (negative: outside, by that much), metres.
    pub fn depth(&self, p: DVec3) -> f64 {
        self.volumes()
            .iter()
            .map(|v| v.depth(p))
            .fold(f64::MIN, f64::max)
    }

    /// The deepest of the body volumes at `p`: how deep `p` is inside it (negative: outside) and
    /// the direction out of it there.
    pub fn deepest(&self, p: DVec3) -> (f64, DVec3) {
        self.volumes()
            .iter()
            .map(|v| (v.depth(p), v.outward(p)))
            .fold((f64::MIN, DVec3::Z), |a, b| if b.0 > a.0 { b } else { a })
    }

    /// Pushes `p` out of the torso capsule.
    /// How far `p` is inside the capsule [`Body::outside_torso`] pushes the wrist out of.
    pub fn torso_depth(&self, p: DVec3, radius: f64) -> f64 {
        Volume {
            a: self.spine_bottom,
            b: self.neck,
            radius,
        }
        .depth(p)
    }

    pub fn outside_torso(&self, p: DVec3, radius: f64) -> DVec3 {
        let (a, b) = (self.spine_bottom, self.neck);
        let ab = b - a;
        let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
        let c = a + ab * t;
        let d = p - c;
        if d.length() >= radius {
            p
        } else {
            c + d.normalize_or(DVec3::Z) * radius
        }
    }
}

/// The angle (degrees) between the hand's orientation on `frame` (local rotations) and the one
/// `spec` asks for: the larger of the palm normal's and the extended fingers' angles to the
/// described palm (made perpendicular to the fingers, as the generator's frame does) and finger
/// direction.
pub fn orientation_error(rig: &Rig, frame: &[DQuat], side: Side, spec: &HandSpec) -> f64 {
    let world = rig.fk(frame);
    let arm = rig.arm(side);
    let r = world[arm.hand].0;
    let finger = spec.direction.normalize();
    let palm = (spec.palm - finger * spec.palm.dot(finger)).normalize();
    let palm_err = (r * arm.palm_normal_local).angle_between(palm);
    let finger_err = (r * arm.finger_dir_local).angle_between(finger);
    palm_err.max(finger_err).to_degrees()
}

/// A part of the face a hand can hide from the viewer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaceFeature {
    Eyes,
    Mouth,
}

impl FaceFeature {
    /// The place of a hand that may cover it.
    pub fn place(self) -> &'static str {
        match self {
            FaceFeature::Eyes => "eyes",
            FaceFeature::Mouth => "mouth",
        }
    }
}

/// A capsule (a sphere where `a == b`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Volume {
    pub a: DVec3,
    pub b: DVec3,
    pub radius: f64,
}

impl Volume {
    /// How far `p` is inside (negative: outside), metres.
    pub fn depth(&self, p: DVec3) -> f64 {
        let ab = self.b - self.a;
        let t = if ab.length_squared() < 1e-12 {
            0.0
        } else {
            ((p - self.a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
        };
        self.radius - p.distance(self.a + ab * t)
    }

    /// The direction out of the capsule at `p` (away from its axis).
    pub fn outward(&self, p: DVec3) -> DVec3 {
        let ab = self.b - self.a;
        let t = if ab.length_squared() < 1e-12 {
            0.0
        } else {
            ((p - self.a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
        };
        (p - (self.a + ab * t)).normalize_or(DVec3::Z)
    }
}

/// How far a hand point may go into the [`Body::volumes`] while signing: intended contact (a
/// fingertip on the chin or the forehead) puts it on the skin, which the volumes approximate only
/// to a few centimetres. Half the body check's allowance, leaving room for the transitions.
pub const CONTACT_ALLOWANCE_M: f64 = 0.015;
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
    let interior = (180.0 - super::ik::ELBOW_MAX_FLEXION_DEG).to_radians();
    let min = (upper * upper + fore * fore - 2.0 * upper * fore * interior.cos()).sqrt();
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

/// One hand's resolved plan.
#[derive(Clone)]
struct HandPlan {
    side: Side,
    axes: HandAxes,
    start: HandAngles,
    end: HandAngles,
    /// Hand world rotation while signing.
    orientation: DQuat,
    /// The hand world rotation the description asks for (palm and finger direction).
    described: DQuat,
    /// The elbow's swivel (radians about the shoulder–wrist line, from the natural elbow of
    /// [`super::ik::pole`]) at the movement's start and end, chosen so the wrist can give the
    /// hand its orientation; the transitions turn it in from and back out to 0.
    swivel: (f64, f64),
    /// The largest swivel the plan may choose, radians.
    max_swivel: f64,
    /// Whether a hand in the body or over the face is tilted ([`keep_clear`]).
    tilt: bool,
    /// Wrist target at the start of the movement.
    wrist_start: DVec3,
    /// The wrist where the movement ends (the contact point at its place moved by the path, the
    /// hand as the wrist holds it there).
    wrist_end: DVec3,
    /// The hand world rotation the arm is fitted for: the described one, or the tilt of it that
    /// keeps the hand out of the body ([`keep_clear`]); `orientation` is what the wrist reaches
    /// of it at the start, and what it aims for through the movement (the hand's clearance of
    /// the body is checked for that).
    aim: DQuat,
    /// The contact point's target (for tests and the hold check).
    target: DVec3,
    spec: HandSpec,
    lengths: (f64, f64),
    /// In the hand's frame, from the wrist: the contact point.
    offset: DVec3,
    /// In the hand's frame, from the wrist: the finger joints, fingertips and palm centre with
    /// the start handshape, then the same with the end handshape.
    points: Vec<DVec3>,
    /// Away from the body at the place.
    out: DVec3,
    /// The upper arm's and the lower arm's joints.
    arm_joints: (usize, usize),
    /// The clavicle (the shoulder girdle the arm hangs from).
    clavicle: usize,
    /// The arm's and hand's joint limits.
    limits: Vec<LimitedJoint>,
    /// The hand's local rotation (under the forearm) at the movement's start and end.
    hand_local: (DQuat, DQuat),
    /// Hands that meet (both at `other-hand`) part sideways by this offset on the way in and out:
    /// the wrist's path bulges by it at the transition's middle. Zero otherwise.
    part: DVec3,
}

/// The movement's offset at `u` ∈ [0, 1] of the movement phase (world, metres).
pub fn path_offset(spec: &HandSpec, u: f64) -> DVec3 {
    let m = &spec.movement;
    let r = m.repeat.max(1) as f64;
    match &m.path {
        Path3::None => DVec3::ZERO,
        Path3::Straight(d, s) | Path3::Arc(d, s) => {
            // Strokes out and back: 2r−1 segments, each eased, ending out.
            let segs = 2.0 * r - 1.0;
            let x = u.clamp(0.0, 1.0) * segs;
            let k = x.floor().min(segs - 1.0);
            let e = min_jerk(x - k);
            let along = if (k as u32).is_multiple_of(2) {
                e
            } else {
                1.0 - e
            };
            let len = s.metres();
            let mut off = *d * (along * len);
            if matches!(m.path, Path3::Arc(..)) {
                let up = if d.y.abs() > 0.7 { DVec3::Z } else { DVec3::Y };
                let up = (up - *d * up.dot(*d)).normalize();
                off += up * (0.35 * len * (std::f64::consts::PI * along).sin());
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
    let orientation = {
        let m = frame(spec.direction, spec.palm)
            * frame(arm.finger_dir_local, arm.palm_normal_local).transpose();
        DQuat::from_mat3(&m).normalize()
    };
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
    let (base, out) = body
        .place(&spec.location.place, side)
        .ok_or_else(|| err(format!("unknown place {:?}", spec.location.place)))?;
    let target = base + out * spec.location.distance.offset();
    let wrist_start = target - orientation * offset;
    Ok(HandPlan {
        side,
        axes,
        start,
        end,
        orientation,
        described: orientation,
        swivel: (0.0, 0.0),
        max_swivel,
        tilt: true,
        wrist_start,
        wrist_end: wrist_start,
        aim: orientation,
        target,
        spec: spec.clone(),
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
fn plan_hands(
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
    for p in &mut plans {
        keep_clear(rig, p, world_rest, body);
        if p.max_swivel == 0.0 && !p.tilt {
            // The last resort holds the start's orientation through the movement.
            p.aim = p.orientation;
        }
        fit_end_swivel(rig, p, world_rest, body, sign.duration);
        // Where the wrist ends: the contact point on its place moved along the path, with the
        // hand as the wrist holds it on the end's arm.
        let contact = p.target + path_offset(&p.spec, 1.0);
        let (held, _) = held_orientation(rig, p, world_rest, body, p.aim, contact, p.swivel.1);
        let path_end = p.wrist_start + path_offset(&p.spec, 1.0);
        let correction = contact - held * p.offset - path_end;
        // A hand the end's arm turns far from the start's would have the wrist cross the
        // body's clearance, which is checked along the path: a few centimetres at most.
        p.wrist_end = path_end + correction.clamp_length_max(MAX_END_CORRECTION_M);
    }
    Ok(plans)
}

/// The elbow's swivel (about the shoulder–wrist line) is searched over ±[`SWIVEL_RANGE_DEG`] of
/// the hint field's elbow ([`super::ik::pole`]) in [`SWIVEL_STEP_DEG`] steps for the natural
/// elbow, and turned from that by at most [`SWIVEL_COMFORT_DEG`] for the hand's orientation.
const SWIVEL_RANGE_DEG: f64 = 120.0;
const SWIVEL_COMFORT_DEG: f64 = 90.0;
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

fn wrist_joint(rig: &Rig, plan: &HandPlan) -> LimitedJoint {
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
        let hand = (lower_world.conjugate() * plan.orientation).normalize();
        let held = lower_world * wrist_limits.nearest(rig, hand);
        let cost = held.angle_between(plan.orientation).to_degrees()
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
    fn swivel_at(&self, phase: Phase) -> f64 {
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
    let segment = |p: DVec3, s: DVec3, e: DVec3| {
        let se = e - s;
        let t = ((p - s).dot(se) / se.length_squared()).clamp(0.0, 1.0);
        p.distance(s + se * t)
    };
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
                let d = segment(q, shoulder, iy.elbow).min(segment(q, iy.elbow, iy.wrist));
                worst = worst.max(ARM_RADIUS_M - d - CONTACT_ALLOWANCE_M);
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

/// The points of the hand's palm that hide what is behind them from a viewer (a finger passing
/// in front of the mouth does not): the wrist, the four knuckles and the palm centre.
pub fn palm_points(rig: &Rig, world: &World, side: Side) -> [DVec3; 6] {
    let arm = rig.arm(side);
    let k = |f: usize| world[arm.fingers[f][0]].1;
    [
        world[arm.hand].1,
        k(1),
        k(2),
        k(3),
        k(4),
        rig.palm_centre(world, side),
    ]
}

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

/// The phase a frame is in, with its local parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    In(f64),
    Sign(f64),
    Out(f64),
}

struct Timeline {
    frames_in: usize,
    frames_hold: usize,
    frames_move: usize,
    frames_out: usize,
}

impl Timeline {
    fn total(&self) -> usize {
        self.frames_in + 2 * self.frames_hold + self.frames_move + self.frames_out + 1
    }
    fn phase(&self, i: usize) -> Phase {
        let a = self.frames_in;
        let b = a + 2 * self.frames_hold + self.frames_move;
        if i <= a {
            Phase::In(i as f64 / a.max(1) as f64)
        } else if i <= b {
            let k = i - a;
            let u = k.saturating_sub(self.frames_hold) as f64 / self.frames_move.max(1) as f64;
            Phase::Sign(u.min(1.0))
        } else {
            Phase::Out((i - b) as f64 / self.frames_out.max(1) as f64)
        }
    }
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

/// The shoulder girdle's turn (world frame, about the clavicle's joint) for a wrist at `wrist`.
fn girdle(plan: &HandPlan, world_rest: &World, wrist: DVec3) -> DQuat {
    let shoulder = world_rest[plan.arm_joints.0].1;
    let u =
        ((wrist.y - shoulder.y - GIRDLE_FROM_M) / (GIRDLE_FULL_M - GIRDLE_FROM_M)).clamp(0.0, 1.0);
    let s = u * u * (3.0 - 2.0 * u);
    if s == 0.0 {
        return DQuat::IDENTITY;
    }
    // Elevation turns the lateral end (+X for the left arm) up about the body's forward axis.
    DQuat::from_axis_angle(
        DVec3::Z * plan.side.sign(),
        s * GIRDLE_ELEVATION_DEG.to_radians(),
    )
}

/// The arm's IK for a wrist target: the shoulder girdle turned for it ([`girdle`]), out of the
/// torso, into the arm's comfortable range, then (again) out of the torso (easing the reach
/// moves the wrist along the line from the shoulder, which may lead back into the capsule).
fn solve_arm(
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

/// The most the hand's rotation under the forearm turns from one frame of the movement to the
/// next (radians; 3.6 rad/s at 30 frames a second).
const HAND_STEP_RAD: f64 = 0.12;

/// What one frame of an arm hands to the next, so neighbouring frames solve alike.
#[derive(Clone, Copy, Debug)]
struct ArmState {
    /// The elbow (FABRIK's starting guess).
    elbow: DVec3,
    /// The hand's local rotation while signing (the wrist's nearest in-range rotation is
    /// searched from it), and the rotation it was the nearest to (a hold, which asks for the
    /// same, keeps it exactly).
    hand: Option<DQuat>,
    wanted: Option<DQuat>,
}

impl ArmState {
    fn at_rest(rig: &Rig, world_rest: &World, side: Side) -> ArmState {
        ArmState {
            elbow: world_rest[rig.arm(side).lowerarm].1,
            hand: None,
            wanted: None,
        }
    }
}

/// Pose of one hand on the arm at a phase: writes the arm, hand and finger locals.
#[allow(clippy::too_many_arguments)]
fn pose_hand(
    plan: &HandPlan,
    phase: Phase,
    time: f64,
    rig: &Rig,
    world_rest: &World,
    body: &Body,
    state: &mut ArmState,
    local: &mut [DQuat],
) -> f64 {
    let arm = rig.arm(plan.side);
    let shoulder = world_rest[arm.upperarm].1;
    let rest_wrist = world_rest[arm.hand].1;
    let rest_orient = world_rest[arm.hand].0;
    let (wrist, orient, angles, wiggle) = match phase {
        Phase::In(u) => {
            let s = min_jerk(u);
            (
                arc_lerp(shoulder, rest_wrist, plan.wrist_start, s)
                    + plan.part * (std::f64::consts::PI * s).sin(),
                rest_orient.slerp(plan.orientation, s),
                plan.start.scaled(s),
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
            (
                plan.wrist_start + path_offset(&plan.spec, u) + (plan.wrist_end - path_end) * s,
                plan.orientation.slerp(plan.aim, s),
                plan.start.lerp(&plan.end, s),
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
            Phase::In(u) => rig.rest_rotation[arm.hand].slerp(plan.hand_local.0, min_jerk(u)),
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
                        if step > HAND_STEP_RAD {
                            seed.slerp(next, HAND_STEP_RAD / step)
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
pub fn generate_spanned(
    sign: &SignDescription,
    rig: &Rig,
    lib: &HandshapeLibrary,
    fps: f64,
) -> Result<(SourceClip, (usize, usize)), GenerateError> {
    if !(fps.is_finite() && fps >= 5.0) {
        return Err(GenerateError::Sign {
            sign: sign.name.clone(),
            what: format!("fps {fps} must be at least 5"),
        });
    }
    let world_rest = rig.fk(&rig.rest_rotation);
    let body = Body::new(rig, &world_rest);
    let (_, clip, span) = choose_plans(sign, rig, lib, &world_rest, &body, fps)?;
    Ok((clip, span))
}

/// One way of planning a sign's hands: how far the elbow may swivel from its natural place
/// (degrees), and whether a hand the description puts into the body or over the face is tilted
/// about its contact point ([`keep_clear`]) before it is moved away instead.
#[derive(Clone, Copy, Debug)]
struct Attempt {
    max_swivel_deg: f64,
    tilt: bool,
}

/// The plans a clip was made from, the clip and its useful span.
type Chosen = (Vec<HandPlan>, SourceClip, (usize, usize));

/// The plans tried in turn, and the clip of the first that is sound ([`clip_is_sound`]); the
/// last is taken whatever it gives.
fn choose_plans(
    sign: &SignDescription,
    rig: &Rig,
    lib: &HandshapeLibrary,
    world_rest: &World,
    body: &Body,
    fps: f64,
) -> Result<Chosen, GenerateError> {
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
    for (k, attempt) in attempts.enumerate() {
        let plans = plan_hands(sign, rig, lib, world_rest, body, attempt)?;
        let (clip, span) = generate_planned(sign, rig, world_rest, body, plans.clone(), fps)?;
        if k + 1 == n || clip_is_sound(rig, body, &clip) {
            return Ok((plans, clip, span));
        }
    }
    unreachable!("the last attempt is always taken")
}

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
/// margin; the IK keeps it [`TORSO_RADIUS_M`] away where it reaches).
const SOUND_WRIST_TORSO_M: f64 = 0.121;

/// Whether every frame's joint steps and hand points are within [`SOUND_STEP_RAD`] and
/// [`SOUND_DEPTH_M`].
fn clip_is_sound(rig: &Rig, body: &Body, clip: &SourceClip) -> bool {
    let segment = |p: DVec3, a: DVec3, b: DVec3| {
        let ab = b - a;
        let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
        p.distance(a + ab * t)
    };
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
                let arm = ARM_RADIUS_M - segment(p, s, e).min(segment(p, e, h));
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
                pose_hand(p, phase, 0.0, rig, world_rest, body, &mut state, &mut local);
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
    let timeline = Timeline {
        frames_in: transition(largest(&idle, &start)),
        frames_hold: (hold_seconds(sign) * fps).round() as usize,
        frames_move: (sign.duration * fps).round().max(1.0) as usize,
        frames_out: transition(largest(&end, &idle)),
    };
    let n = timeline.total();
    let mut rotations: Vec<Vec<DQuat>> = Vec::with_capacity(n);
    let mut states: Vec<ArmState> = plans
        .iter()
        .map(|p| ArmState::at_rest(rig, world_rest, p.side))
        .collect();
    for i in 0..n {
        let mut local = idle.clone();
        let phase = timeline.phase(i);
        for (p, state) in plans.iter().zip(states.iter_mut()) {
            if matches!(phase, Phase::Sign(_)) && state.hand.is_none() {
                state.hand = Some(p.hand_local.0);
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
    let (plans, _, _) = choose_plans(sign, rig, lib, &world_rest, &body, fps)?;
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
[signs.c]
source = "test"
handshape = "finger2"
location = "chin touch"
contact = "index"
palm = "in"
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
            "head-top", "forehead", "eyes", "nose", "mouth", "chin", "cheek", "ear", "neck",
            "shoulder", "chest", "belly",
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
    pub(crate) fn clip_hold_frame(
        sign: &SignDescription,
        fps: f64,
        rig: &Rig,
        lib: &HandshapeLibrary,
    ) -> usize {
        generate_spanned(sign, rig, lib, fps).unwrap().1 .0
    }

    pub(crate) fn check_clip(rig: &Rig, body: &Body, name: &str, clip: &SourceClip) {
        for (i, frame) in clip.rotations.iter().enumerate() {
            for q in frame {
                assert!(
                    q.is_finite() && (q.length() - 1.0).abs() < 1e-6,
                    "{name} frame {i}"
                );
            }
            if i > 0 {
                for (j, (a, b)) in frame.iter().zip(&clip.rotations[i - 1]).enumerate() {
                    let step = a.angle_between(*b);
                    assert!(step <= 0.25, "{name} frame {i} joint {j}: step {step} rad");
                }
            }
            let world = rig.fk(frame);
            for side in [Side::Left, Side::Right] {
                let w = world[rig.arm(side).hand].1;
                let inside = body.outside_torso(w, 0.12) != w;
                assert!(
                    !inside,
                    "{name} frame {i}: {side:?} wrist {w:?} inside the torso"
                );
            }
        }
    }
}
