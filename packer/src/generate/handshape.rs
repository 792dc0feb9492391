//! Handshapes as data (`assets/signs/handshapes.toml`) and their application to a hand.
//!
//! Each finger joint bends about its own flexion axis, measured on the rig: perpendicular to the
//! finger bone and to the palm normal, signed so a positive angle curls toward the palm. Spread
//! turns the proximal joints about the palm normal, away from the middle finger; the thumb also
//! has opposition (about the hand's long axis, toward the palm) and abduction (about the palm
//! normal, away from the index). A handshape may name a `contact` finger: the thumb angles are
//! then solved (coordinate descent from the table's values) so the thumb tip touches that tip.

use std::collections::BTreeMap;
use std::path::Path;

use glam::{DQuat, DVec3};
use serde::Deserialize;

use super::{GenerateError, Rig, Side};

/// The committed handshape table, built in so generation needs no file at run time.
pub const BUILTIN_TOML: &str = include_str!("../../../assets/signs/handshapes.toml");

/// One handshape as the table writes it: angles in degrees.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Handshape {
    /// Flexion of the three joints of each finger, proximal first.
    pub thumb: [f64; 3],
    pub index: [f64; 3],
    pub middle: [f64; 3],
    pub ring: [f64; 3],
    pub pinky: [f64; 3],
    #[serde(default)]
    pub thumb_opposition: f64,
    #[serde(default)]
    pub thumb_abduction: f64,
    /// Spread of the four fingers (degrees between neighbours, roughly).
    #[serde(default)]
    pub spread: f64,
    /// `index` | `middle` | `ring` | `pinky`: the thumb tip is solved to touch that fingertip.
    #[serde(default)]
    pub contact: Option<String>,
    #[serde(default)]
    pub note: Option<String>,
}

/// Concrete joint angles in radians, after any contact solve: what a pose blends.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HandAngles {
    pub flex: [[f64; 3]; 5],
    pub spread: f64,
    pub opposition: f64,
    pub abduction: f64,
}

impl HandAngles {
    pub fn scaled(&self, w: f64) -> HandAngles {
        let mut out = *self;
        for f in out.flex.iter_mut() {
            for a in f.iter_mut() {
                *a *= w;
            }
        }
        out.spread *= w;
        out.opposition *= w;
        out.abduction *= w;
        out
    }

    pub fn lerp(&self, other: &HandAngles, t: f64) -> HandAngles {
        let l = |a: f64, b: f64| a + (b - a) * t;
        let mut out = *self;
        for f in 0..5 {
            for k in 0..3 {
                out.flex[f][k] = l(self.flex[f][k], other.flex[f][k]);
            }
        }
        out.spread = l(self.spread, other.spread);
        out.opposition = l(self.opposition, other.opposition);
        out.abduction = l(self.abduction, other.abduction);
        out
    }
}

impl Handshape {
    pub fn angles(&self) -> HandAngles {
        let r = f64::to_radians;
        let f = |a: [f64; 3]| [r(a[0]), r(a[1]), r(a[2])];
        HandAngles {
            flex: [
                f(self.thumb),
                f(self.index),
                f(self.middle),
                f(self.ring),
                f(self.pinky),
            ],
            spread: r(self.spread),
            opposition: r(self.thumb_opposition),
            abduction: r(self.thumb_abduction),
        }
    }
}

#[derive(Clone, Debug)]
pub struct HandshapeLibrary {
    pub shapes: BTreeMap<String, Handshape>,
}

impl HandshapeLibrary {
    pub fn builtin() -> HandshapeLibrary {
        Self::parse(BUILTIN_TOML, "assets/signs/handshapes.toml")
            .expect("the committed handshape table parses")
    }

    pub fn load(path: &Path) -> Result<HandshapeLibrary, GenerateError> {
        let text = std::fs::read_to_string(path).map_err(|source| GenerateError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::parse(&text, &path.display().to_string())
    }

    pub fn parse(text: &str, path: &str) -> Result<HandshapeLibrary, GenerateError> {
        let shapes: BTreeMap<String, Handshape> =
            toml::from_str(text).map_err(|e| GenerateError::Toml {
                path: path.to_string(),
                message: e.to_string(),
            })?;
        for (name, s) in &shapes {
            if let Some(c) = &s.contact {
                if finger_index(c).is_none_or(|f| f == 0) {
                    return Err(GenerateError::Toml {
                        path: path.to_string(),
                        message: format!("handshape {name:?}: contact {c:?} is not a finger"),
                    });
                }
            }
        }
        Ok(HandshapeLibrary { shapes })
    }

    pub fn get(&self, name: &str) -> Result<&Handshape, GenerateError> {
        self.shapes
            .get(name)
            .ok_or_else(|| GenerateError::UnknownHandshape(name.to_string()))
    }
}

pub fn finger_index(name: &str) -> Option<usize> {
    super::FINGERS.iter().position(|f| *f == name)
}

/// Rotation axes in each joint's local frame, measured on the rest pose.
#[derive(Clone, Debug)]
pub struct HandAxes {
    pub flex: [[DVec3; 3]; 5],
    /// Spread axis at each proximal joint (zero for the thumb and the middle finger).
    pub spread: [f64; 5],
    pub spread_axis: [DVec3; 5],
    pub opposition: DVec3,
    pub abduction: DVec3,
}

impl HandAxes {
    pub fn new(rig: &Rig, side: Side) -> HandAxes {
        let world = rig.fk(&rig.rest_rotation);
        let arm = rig.arm(side);
        let (hand_r, wrist) = world[arm.hand];
        let normal = (hand_r * arm.palm_normal_local).normalize();
        let f_dir = (hand_r * arm.finger_dir_local).normalize();
        let mut flex = [[DVec3::X; 3]; 5];
        let mut spread_axis = [DVec3::ZERO; 5];
        let mut spread = [0.0; 5];
        let middle_dir = (world[arm.fingers[2][1]].1 - world[arm.fingers[2][0]].1).normalize();
        for f in 0..5 {
            for k in 0..3 {
                let j = arm.fingers[f][k];
                let (r, p) = world[j];
                let d = if k < 2 {
                    (world[arm.fingers[f][k + 1]].1 - p).normalize()
                } else {
                    (r * DVec3::Y).normalize()
                };
                let a = d.cross(normal).normalize();
                flex[f][k] = (r.conjugate() * a).normalize();
            }
            if f == 0 || f == 2 {
                continue;
            }
            // Turn about the palm normal, signed so the tip moves away from the middle finger.
            let (r, p) = world[arm.fingers[f][0]];
            let tip = rig.tip_in(&world, side, f);
            let away = p - world[arm.fingers[2][0]].1;
            let away = away - middle_dir * away.dot(middle_dir);
            let s = if normal.cross(tip - p).dot(away) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            spread_axis[f] = (r.conjugate() * (normal * s)).normalize();
            // Index and pinky spread fully, ring half: the middle stays.
            spread[f] = if f == 3 { 0.5 } else { 1.0 };
        }
        let (r0, p0) = world[arm.fingers[0][0]];
        let thumb_tip = rig.tip_in(&world, side, 0);
        let lever = thumb_tip - p0;
        let opp = if f_dir.cross(lever).dot(normal) >= 0.0 {
            f_dir
        } else {
            -f_dir
        };
        let away = thumb_tip - world[arm.fingers[1][0]].1;
        let abd = if normal.cross(lever).dot(away) >= 0.0 {
            normal
        } else {
            -normal
        };
        let _ = wrist;
        HandAxes {
            flex,
            spread,
            spread_axis,
            opposition: (r0.conjugate() * opp).normalize(),
            abduction: (r0.conjugate() * abd).normalize(),
        }
    }

    /// Writes the finger joints' local rotations for `angles` on top of the rest pose.
    pub fn apply(&self, rig: &Rig, side: Side, angles: &HandAngles, local: &mut [DQuat]) {
        let arm = rig.arm(side);
        for f in 0..5 {
            for k in 0..3 {
                let j = arm.fingers[f][k];
                let mut q = rig.rest_rotation[j];
                if k == 0 {
                    if f == 0 {
                        q = q
                            * DQuat::from_axis_angle(self.opposition, angles.opposition)
                            * DQuat::from_axis_angle(self.abduction, angles.abduction);
                    } else if self.spread[f] != 0.0 {
                        q *= DQuat::from_axis_angle(
                            self.spread_axis[f],
                            angles.spread * self.spread[f],
                        );
                    }
                }
                q *= DQuat::from_axis_angle(self.flex[f][k], angles.flex[f][k]);
                local[j] = q.normalize();
            }
        }
    }

    /// The handshape's angles, with the thumb solved onto the contact finger if it names one.
    pub fn resolve(&self, rig: &Rig, side: Side, shape: &Handshape) -> HandAngles {
        let mut angles = shape.angles();
        let Some(target) = shape.contact.as_deref().and_then(finger_index) else {
            return angles;
        };
        let mut local = rig.rest_rotation.clone();
        let mut cost = |a: &HandAngles| {
            self.apply(rig, side, a, &mut local);
            let world = rig.fk(&local);
            rig.tip_in(&world, side, 0)
                .distance(rig.tip_in(&world, side, target))
        };
        let lo = [-30f64, -30.0, -20.0, -20.0, -20.0].map(f64::to_radians);
        let hi = [110f64, 70.0, 90.0, 90.0, 90.0].map(f64::to_radians);
        let get = |a: &HandAngles, i: usize| match i {
            0 => a.opposition,
            1 => a.abduction,
            _ => a.flex[0][i - 2],
        };
        let set = |a: &mut HandAngles, i: usize, v: f64| match i {
            0 => a.opposition = v,
            1 => a.abduction = v,
            _ => a.flex[0][i - 2] = v,
        };
        let mut best = cost(&angles);
        let mut step = 8f64.to_radians();
        while step > 0.05f64.to_radians() && best > 1e-4 {
            let mut improved = false;
            for i in 0..5 {
                for dir in [1.0, -1.0] {
                    let mut trial = angles;
                    let v = (get(&angles, i) + dir * step).clamp(lo[i], hi[i]);
                    set(&mut trial, i, v);
                    let c = cost(&trial);
                    if c < best {
                        best = c;
                        angles = trial;
                        improved = true;
                    }
                }
            }
            if !improved {
                step *= 0.5;
            }
        }
        angles
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_rig::rig;
    use super::*;

    /// Fingertips, palm centre, the fingers' proximal joints, the hand's finger direction.
    fn tips_for(
        rig: &Rig,
        axes: &HandAxes,
        side: Side,
        shape: &Handshape,
    ) -> (Vec<DVec3>, DVec3, Vec<DVec3>, DVec3) {
        let angles = axes.resolve(rig, side, shape);
        let mut local = rig.rest_rotation.clone();
        axes.apply(rig, side, &angles, &mut local);
        let world = rig.fk(&local);
        let tips = (0..5).map(|f| rig.tip_in(&world, side, f)).collect();
        let arm = rig.arm(side);
        let knuckles = (0..5).map(|f| world[arm.fingers[f][0]].1).collect();
        let r = world[arm.hand].0;
        (
            tips,
            rig.palm_centre(&world, side),
            knuckles,
            r * arm.finger_dir_local,
        )
    }

    #[test]
    fn table_has_the_required_shapes() {
        let lib = HandshapeLibrary::builtin();
        for name in [
            "fist",
            "flat",
            "finger2",
            "finger23",
            "finger23spread",
            "finger2345",
            "pinch",
            "cee",
            "thumb-out",
            "finger5",
            "horns",
            "OK",
        ] {
            assert!(lib.get(name).is_ok(), "{name}");
        }
    }

    #[test]
    fn fingertips_land_where_the_shapes_say() {
        let rig = rig();
        let lib = HandshapeLibrary::builtin();
        for side in [Side::Left, Side::Right] {
            let axes = HandAxes::new(&rig, side);
            let (t, _, _, _) = tips_for(&rig, &axes, side, lib.get("pinch").unwrap());
            assert!(
                t[0].distance(t[1]) < 0.015,
                "pinch gap {}",
                t[0].distance(t[1])
            );
            let (t, _, _, _) = tips_for(&rig, &axes, side, lib.get("OK").unwrap());
            assert!(
                t[0].distance(t[1]) < 0.015,
                "OK gap {}",
                t[0].distance(t[1])
            );
            let (t, c, _, _) = tips_for(&rig, &axes, side, lib.get("fist").unwrap());
            for (f, tip) in t.iter().enumerate().skip(1) {
                assert!(tip.distance(c) < 0.04, "fist {f}: {}", tip.distance(c));
            }
            let (t, c, knuckles, dir) = tips_for(&rig, &axes, side, lib.get("flat").unwrap());
            for (f, tip) in t.iter().enumerate().skip(1) {
                assert!(tip.distance(c) > 0.07, "flat {f}: {}", tip.distance(c));
                let ang = (*tip - knuckles[f]).angle_between(dir).to_degrees();
                assert!(ang < 15.0, "flat finger {f} off the hand's line by {ang}°");
            }
        }
    }

    #[test]
    fn every_pair_of_handshapes_differs() {
        let rig = rig();
        let lib = HandshapeLibrary::builtin();
        let axes = HandAxes::new(&rig, Side::Right);
        let all: Vec<(&String, Vec<DVec3>)> = lib
            .shapes
            .iter()
            .map(|(n, s)| (n, tips_for(&rig, &axes, Side::Right, s).0))
            .collect();
        for (i, (a, ta)) in all.iter().enumerate() {
            for (b, tb) in &all[i + 1..] {
                let most = ta
                    .iter()
                    .zip(tb)
                    .map(|(p, q)| p.distance(*q))
                    .fold(0.0, f64::max);
                assert!(most > 0.01, "{a} and {b} differ by only {most} m");
            }
        }
    }

    #[test]
    fn flexion_curls_toward_the_palm() {
        let rig = rig();
        let world0 = rig.fk(&rig.rest_rotation);
        for side in [Side::Left, Side::Right] {
            let axes = HandAxes::new(&rig, side);
            let mut a = HandAngles::default();
            a.flex[2] = [0.3, 0.3, 0.3];
            let mut local = rig.rest_rotation.clone();
            axes.apply(&rig, side, &a, &mut local);
            let world = rig.fk(&local);
            let arm = rig.arm(side);
            let n = world0[arm.hand].0 * arm.palm_normal_local;
            let moved = rig.tip_in(&world, side, 2) - rig.tip_in(&world0, side, 2);
            assert!(moved.dot(n) > 0.005, "{side:?}: {moved:?} vs normal {n:?}");
        }
    }
}
