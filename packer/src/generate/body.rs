//! The avatar's body as the generator sees it, on the rest pose: where the places of a sign
//! lie ([`Body::place`]), the coarse volumes the hands are kept out of ([`Body::volumes`],
//! [`Volume`]), the torso capsule the wrists are kept out of ([`TORSO_RADIUS_M`]), and the face
//! features a hand must not hide ([`FaceFeature`], [`Body::covering`], [`palm_points`]). The
//! generator, the `.pose` solver and `signpack check` measure against the same body.

use glam::DVec3;

use super::{Rig, Side, World};

/// Radius of the torso capsule the wrists are kept out of (spine_01 → neck_01), metres.
pub const TORSO_RADIUS_M: f64 = 0.125;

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

/// How much nearer the body and higher the neutral space holds a hand pointing straight up
/// ([`Body::place_for_hand`]).
pub const UPRIGHT_NEARER_M: f64 = 0.04;
pub const UPRIGHT_HIGHER_M: f64 = 0.04;
/// How much lower and farther out it holds a hand pointing straight down (走's legs, 撮合
/// fingertips down): the forearm then points down and forward, so the wrist bends the hand down
/// within its range instead of past it from a forearm that rises to the place.
pub const DOWNWARD_LOWER_M: f64 = 0.14;
pub const DOWNWARD_FARTHER_M: f64 = 0.02;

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

    /// [`Body::place`] for a hand whose fingers point along `fingers` (unit, world): in the
    /// neutral space a hand held fingers up sits nearer the body and higher, where the forearm
    /// rises steeply enough for the wrist to hold it upright (a signer's does), by up to
    /// [`UPRIGHT_NEARER_M`] and [`UPRIGHT_HIGHER_M`] as the fingers turn from level to straight
    /// up; a level or downward hand stays where the forearm can lie forward. Measured on the
    /// default dictionary (`signpack check`): the end holds' orientation p90 from 36.4° to 33.8°
    /// and its median from 9.0° to 8.7°, where moving the whole place that far took the p90 to
    /// 34.9° and the medians to 14-17° (the level hands lost what the upright ones won).
    pub fn place_for_hand(
        &self,
        place: &str,
        side: Side,
        fingers: DVec3,
    ) -> Option<(DVec3, DVec3)> {
        let (p, out) = self.place(place, side)?;
        if place != "neutral" {
            return Some((p, out));
        }
        let up = fingers.y.clamp(0.0, 1.0);
        let down = (-fingers.y).clamp(0.0, 1.0);
        Some((
            p + DVec3::new(0.0, UPRIGHT_HIGHER_M, -UPRIGHT_NEARER_M) * up
                + DVec3::new(0.0, -DOWNWARD_LOWER_M, DOWNWARD_FARTHER_M) * down,
            out,
        ))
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
            // The lobe, below the ear's middle at the height of the nose (HamNoSys has it as
            // its own place): where the earlobe is pinched.
            "earlobe" => (h + v(0.076 * sx, -0.012, 0.030), v(sx, 0.0, 0.0)),
            "neck" => (self.neck + v(0.0, 0.0, 0.062), DVec3::Z),
            "shoulder" => (
                self.shoulders[side as usize] + v(0.0, 0.02, 0.055),
                DVec3::Z,
            ),
            "chest" => (self.chest + v(0.0, 0.154, 0.105), DVec3::Z),
            "belly" => (self.belly + v(0.0, 0.07, 0.148), DVec3::Z),
            // In front of the chest and the chin, farther out than the hanging elbow (the upper arm is
            // 0.31 m): with the hand closer the forearm rises steeply and the wrist, at its
            // range, cannot turn the hand palm down or fingers forward ([`Body::place_for_hand`]
            // brings a hand with its fingers up nearer).
            "neutral" => (self.chest + v(0.10 * sx, 0.10, 0.32), DVec3::Z),
            "neutral-high" => (self.chest + v(0.10 * sx, 0.20, 0.36), DVec3::Z),
            "neutral-low" => (self.chest + v(0.10 * sx, -0.05, 0.27), DVec3::Z),
            "side" => (
                self.shoulders[side as usize] + v(0.12 * sx, -0.22, 0.18),
                v(sx, 0.0, 0.0),
            ),
            // Where hands meet, in front of the chest at the neutral space's height (the
            // national dictionary's two-hand signs meet there: 人, 家, 书).
            "other-hand" => (self.chest + v(0.0, 0.09, 0.31), DVec3::Z),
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

    /// How far `p` is inside the capsule [`Body::outside_torso`] pushes the wrist out of.
    pub fn torso_depth(&self, p: DVec3, radius: f64) -> f64 {
        Volume {
            a: self.spine_bottom,
            b: self.neck,
            radius,
        }
        .depth(p)
    }

    /// Pushes `p` out of the torso capsule (spine_01 → neck_01, `radius`).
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

/// The upper arm's radius (shoulder to elbow) and the forearm's at the elbow and at the wrist,
/// metres: a forearm tapers to the wrist (about 25 cm round below the elbow, 16 cm at the wrist),
/// so a hand touching the other hand's palm near its wrist (在, 茶) is not in the other forearm.
pub const UPPER_ARM_RADIUS_M: f64 = 0.04;
pub const FOREARM_RADIUS_AT_ELBOW_M: f64 = 0.04;
pub const FOREARM_RADIUS_AT_WRIST_M: f64 = 0.025;

/// How deep `p` is inside an arm (shoulder → elbow → wrist; negative: outside by that much): the
/// upper arm a capsule of [`UPPER_ARM_RADIUS_M`], the forearm a cone from
/// [`FOREARM_RADIUS_AT_ELBOW_M`] to [`FOREARM_RADIUS_AT_WRIST_M`].
pub fn arm_depth(p: DVec3, shoulder: DVec3, elbow: DVec3, wrist: DVec3) -> f64 {
    let closest = |a: DVec3, b: DVec3| {
        let ab = b - a;
        let t = if ab.length_squared() < 1e-12 {
            0.0
        } else {
            ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
        };
        (t, p.distance(a + ab * t))
    };
    let (_, du) = closest(shoulder, elbow);
    let (t, df) = closest(elbow, wrist);
    let radius =
        FOREARM_RADIUS_AT_ELBOW_M + (FOREARM_RADIUS_AT_WRIST_M - FOREARM_RADIUS_AT_ELBOW_M) * t;
    (UPPER_ARM_RADIUS_M - du).max(radius - df)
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
