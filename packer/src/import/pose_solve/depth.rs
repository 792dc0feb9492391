//! The solver's second job: depth (the front view's Z) for the arms and hands.
//!
//! Each part's Z is taken as measured where it can be trusted; otherwise it is recovered from
//! bone lengths: a bone of length `L` seen `l` long in the picture leaves the camera by
//! `±√(L² − l²)`, the sign chosen as the file's Z says where that is clear, else by what bodies
//! do (elbows and hands in front of the shoulders, the palm's tilt continuing the forearm,
//! fingers bending toward the palm rather than backward). A bone's length is the 95th percentile
//! of its length in the picture over the clip (every bone is seen side-on at some moment of a
//! sign; the upper arm: see [`ARM_LENGTH_PERCENTILE`]), or the median of its 3-D length where Z
//! is trusted.
//!
//! What is trusted, per part (measured on the shared samples; [`DepthReport`] says, and
//! `signpack build` prints it): MediaPipe's body Z is exaggerated (3-D upper arms 1.1–4.7
//! shoulder widths against 0.8–1.0 seen) and never trusted; its world landmarks are (metres,
//! rescaled), each bone's depth within what its length allows; hand Z is trusted when
//! it makes the hand's bone lengths steadier than the picture alone does (coefficient of
//! variation at most 0.8 of the 2-D one), used for its sign when it is merely noisy, and ignored
//! when flat (sign.mt's preprocessed files) or absent (OpenPose).

use glam::{DVec2, DVec3};

use super::normalise::{elbow, median, shoulder, wrist, Signer, Track};

/// How a part's depth was found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DepthMethod {
    /// The file's Z as it is.
    Measured,
    /// MediaPipe's world landmarks (the arms), each bone's depth bounded by its length.
    World,
    /// Bone lengths, the sign from the file's Z where it is clear.
    BoneLengthsSignedByZ,
    /// Bone lengths, the sign from priors (no usable Z).
    BoneLengths,
}

/// What [`recover_depth`] found and did, per part.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthReport {
    pub arms: DepthMethod,
    /// `[left, right]`; `None` where the file has no such hand.
    pub hands: [Option<DepthMethod>; 2],
    /// Coefficients of variation of the hands' bone lengths, in the picture and in 3-D with
    /// the file's Z (mean over the bones).
    pub hand_variation: [Option<(f64, f64)>; 2],
    /// Bone lengths used: `[side][upper arm, forearm]`, shoulder widths.
    pub arm_lengths: [[f64; 2]; 2],
}

/// A hand's bones as (parent point, child point), parents first (MediaPipe's order).
pub const HAND_BONES: [(usize, usize); 20] = [
    (0, 1),
    (1, 2),
    (2, 3),
    (3, 4),
    (0, 5),
    (5, 6),
    (6, 7),
    (7, 8),
    (0, 9),
    (9, 10),
    (10, 11),
    (11, 12),
    (0, 13),
    (13, 14),
    (14, 15),
    (15, 16),
    (0, 17),
    (17, 18),
    (18, 19),
    (19, 20),
];

/// Points of the palm, apart from the wrist: the four knuckles.
const PALM: [usize; 4] = [5, 9, 13, 17];

/// Which percentile of a bone's lengths seen in the picture is its length: `[upper arm,
/// forearm]`. The upper arm's seen length is steady (it mostly hangs in the picture's plane,
/// coefficients of variation 0.03–0.07 on the samples), but MediaPipe's shoulder point moves
/// out when the arm rises, which makes its longest views too long: its median is taken. The
/// forearm turns toward the camera in most signs: its longest views are its length.
const ARM_LENGTH_PERCENTILE: [f64; 2] = [0.75, 0.95];

/// Share of a bone's length its depth change must reach for the file's Z to decide its sign.
const CLEAR_SIGN: f64 = 0.25;

fn percentile(mut v: Vec<f64>, q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn variation(v: &[f64]) -> f64 {
    let n = v.len().max(1) as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
    if mean > 1e-12 {
        var.sqrt() / mean
    } else {
        0.0
    }
}

/// Per bone, its lengths in the picture and in 3-D over the frames the track has.
fn bone_lengths(track: &Track, bones: &[(usize, usize)]) -> Vec<(Vec<f64>, Vec<f64>)> {
    bones
        .iter()
        .map(|&(a, b)| {
            let mut l2 = Vec::new();
            let mut l3 = Vec::new();
            for (f, pts) in track.points.iter().enumerate() {
                if track.present[f] {
                    l2.push(pts[a].truncate().distance(pts[b].truncate()));
                    l3.push(pts[a].distance(pts[b]));
                }
            }
            (l2, l3)
        })
        .collect()
}

/// The depth change of a bone `length` long whose ends are `seen` apart in the picture.
fn depth_of(length: f64, seen: f64) -> f64 {
    (length * length - seen * seen).max(0.0).sqrt()
}

/// Sets Z of every part of `signer`, and says how.
pub fn recover_depth(signer: &mut Signer) -> DepthReport {
    let (arms, arm_lengths) = arm_depth(signer);
    let mut hands = [None, None];
    let mut hand_variation = [None, None];
    for side in 0..2 {
        let forearm: Vec<DVec3> = (0..signer.frames)
            .map(|f| signer.arms.points[f][wrist(side)] - signer.arms.points[f][elbow(side)])
            .collect();
        if let Some(track) = signer.hands[side].as_mut() {
            let (method, var) = hand_depth(track, side, &forearm);
            hands[side] = Some(method);
            hand_variation[side] = Some(var);
        }
    }
    DepthReport {
        arms,
        hands,
        hand_variation,
        arm_lengths,
    }
}

fn arm_depth(signer: &mut Signer) -> (DepthMethod, [[f64; 2]; 2]) {
    let track = &mut signer.arms;
    let mut lengths = [[0.0; 2]; 2];
    for (side, l) in lengths.iter_mut().enumerate() {
        let bones = [(shoulder(side), elbow(side)), (elbow(side), wrist(side))];
        for (k, (l2, _)) in bone_lengths(track, &bones).into_iter().enumerate() {
            l[k] = percentile(l2, ARM_LENGTH_PERCENTILE[k]);
        }
    }
    if let (Some(world), Some(world_lengths)) = (&signer.arms_world_z, signer.arms_world_lengths) {
        lengths = world_lengths;
        // The world landmarks' depth, bounded by their own bone lengths: their Z is another
        // estimate than the picture's X and Y, and taken as it is it made forearms longer than
        // the world landmarks have them (a raised hand 0.5 shoulder widths too far forward).
        for (f, pts) in track.points.iter_mut().enumerate() {
            for side in 0..2 {
                let chain = [shoulder(side), elbow(side), wrist(side)];
                let mut z = 0.0;
                for k in 0..2 {
                    let (a, b) = (chain[k], chain[k + 1]);
                    let given = world[f][b] - world[f][a];
                    let seen = pts[b].truncate().distance(pts[a].truncate());
                    let bound = depth_of(lengths[side][k], seen);
                    z += given.clamp(-bound, bound);
                    pts[b].z = z;
                }
                pts[shoulder(side)].z = 0.0;
            }
        }
        return (DepthMethod::World, lengths);
    }
    // MediaPipe's body Z is too large to use as a length (see the module's notes), and its sign
    // is no better than the prior: on the samples with world landmarks it put resting elbows
    // far behind the shoulders where the world landmarks have them in front.
    let signed = false;
    for pts in track.points.iter_mut() {
        for side in 0..2 {
            let s = pts[shoulder(side)];
            let (e, w) = (pts[elbow(side)], pts[wrist(side)]);
            let mut z = 0.0;
            let mut prev = s;
            for (k, (p, given)) in [(e, e.z - s.z), (w, w.z - e.z)].into_iter().enumerate() {
                let l = lengths[side][k];
                let dz = depth_of(l, p.truncate().distance(prev.truncate()));
                // In front of the shoulder (elbow) and of the elbow (wrist) unless Z says
                // clearly otherwise.
                let sign = if signed && given.abs() > CLEAR_SIGN * l && given < 0.0 {
                    -1.0
                } else {
                    1.0
                };
                z += sign * dz;
                prev = p;
                if k == 0 {
                    pts[elbow(side)].z = z;
                } else {
                    pts[wrist(side)].z = z;
                }
            }
            pts[shoulder(side)].z = 0.0;
        }
    }
    (
        if signed {
            DepthMethod::BoneLengthsSignedByZ
        } else {
            DepthMethod::BoneLengths
        },
        lengths,
    )
}

/// The palm's normal for hand `side` (0 left, 1 right) from its points: out of the palm.
pub fn palm_normal(side: usize, p: &[DVec3]) -> DVec3 {
    let along = p[9] - p[0];
    let across = p[5] - p[17];
    let n = if side == 1 {
        along.cross(across)
    } else {
        across.cross(along)
    };
    n.normalize_or(DVec3::Z)
}

fn hand_depth(track: &mut Track, side: usize, forearm: &[DVec3]) -> (DepthMethod, (f64, f64)) {
    let lengths = bone_lengths(track, &HAND_BONES);
    let cv2 = lengths.iter().map(|(l2, _)| variation(l2)).sum::<f64>() / lengths.len() as f64;
    let cv3 = lengths.iter().map(|(_, l3)| variation(l3)).sum::<f64>() / lengths.len() as f64;
    // Flat: Z moves the points by under 5 % of the bones' lengths.
    let mut spread = Vec::new();
    for (f, pts) in track.points.iter().enumerate() {
        if track.present[f] {
            for &(a, b) in &HAND_BONES {
                let l = pts[a].truncate().distance(pts[b].truncate());
                if l > 1e-9 {
                    spread.push((pts[a].z - pts[b].z).abs() / l);
                }
            }
        }
    }
    let flat = !track.has_z || median(&mut spread) < 0.05;
    let method = if flat {
        DepthMethod::BoneLengths
    } else if cv3 <= 0.8 * cv2 {
        DepthMethod::Measured
    } else {
        DepthMethod::BoneLengthsSignedByZ
    };
    if method == DepthMethod::Measured {
        return (method, (cv2, cv3));
    }
    let length: Vec<f64> = lengths
        .into_iter()
        .map(|(l2, _)| percentile(l2, 0.95))
        .collect();
    let bone_length = |a: usize, b: usize| {
        HAND_BONES
            .iter()
            .position(|&x| x == (a, b))
            .map(|k| length[k])
            .unwrap_or(0.0)
    };
    let signed = method == DepthMethod::BoneLengthsSignedByZ;
    for (f, pts) in track.points.iter_mut().enumerate() {
        if !track.present[f] {
            continue;
        }
        let given: Vec<f64> = pts.iter().map(|p| p.z).collect();
        palm_depth(pts, &given, signed, forearm[f], &bone_length);
        let n = palm_normal(side, pts);
        // Each finger from its base: the thumb from its CMC (which follows the palm's plane).
        for base in [1, 5, 9, 13, 17] {
            let mut parent = (pts[base] - pts[0]).normalize_or(DVec3::Y);
            for k in base..base + 3 {
                let (a, b) = (k, k + 1);
                let l = bone_length(a, b);
                let seen = pts[b].truncate() - pts[a].truncate();
                let dz = depth_of(l, seen.length());
                let cands = [1.0, -1.0].map(|s| DVec3::new(seen.x, seen.y, s * dz));
                let score = |c: DVec3, s: f64| {
                    let d = c.normalize_or(parent);
                    let bend = parent.angle_between(d);
                    let sideways = d - parent * d.dot(parent);
                    // Bending back (away from the palm) costs three times bending forward.
                    let mut cost = if sideways.dot(n) >= 0.0 {
                        bend
                    } else {
                        3.0 * bend
                    };
                    let z = given[b] - given[a];
                    if signed && z.abs() > CLEAR_SIGN * l && z * s < 0.0 {
                        cost += std::f64::consts::PI;
                    }
                    cost
                };
                let c = if score(cands[0], 1.0) <= score(cands[1], -1.0) {
                    cands[0]
                } else {
                    cands[1]
                };
                pts[b].z = pts[a].z + c.z;
                parent = c.normalize_or(parent);
            }
        }
    }
    (method, (cv2, cv3))
}

/// The palm's plane through the wrist (`z = a·x + b·y` relative to it) that best gives the
/// knuckles and the thumb's base their bone lengths; of the two mirror solutions, the one the
/// file's Z agrees with (when signed), else the one whose finger direction continues the
/// forearm best.
fn palm_depth(
    pts: &mut [DVec3],
    given: &[f64],
    signed: bool,
    forearm: DVec3,
    bone_length: &dyn Fn(usize, usize) -> f64,
) {
    let w = pts[0];
    let rel: Vec<(DVec2, f64)> = PALM
        .iter()
        .chain(std::iter::once(&1))
        .map(|&k| (pts[k].truncate() - w.truncate(), bone_length(0, k)))
        .collect();
    let cost = |a: f64, b: f64| {
        rel.iter()
            .map(|(d, l)| {
                let z = a * d.x + b * d.y;
                let r = (d.length_squared() + z * z).sqrt() - l;
                r * r
            })
            .sum::<f64>()
    };
    // Coarse grid over tilts (slopes up to 4, 76°), then a local refinement within the same
    // range: on landmarks far outside any picture the cost can keep falling along a slope that
    // grows without end, and an unbounded search would never stop.
    const MAX_SLOPE: f64 = 4.0;
    let mut best = (f64::MAX, 0.0, 0.0);
    let steps = 40;
    for i in -steps..=steps {
        for j in -steps..=steps {
            let (a, b) = (i as f64 * 0.1, j as f64 * 0.1);
            let c = cost(a, b);
            if c < best.0 {
                best = (c, a, b);
            }
        }
    }
    let mut step = 0.05;
    while step > 1e-4 {
        let mut moved = false;
        for (da, db) in [(step, 0.0), (-step, 0.0), (0.0, step), (0.0, -step)] {
            if (best.1 + da).abs() > MAX_SLOPE || (best.2 + db).abs() > MAX_SLOPE {
                continue;
            }
            let c = cost(best.1 + da, best.2 + db);
            if c < best.0 {
                best = (c, best.1 + da, best.2 + db);
                moved = true;
            }
        }
        if !moved {
            step *= 0.5;
        }
    }
    let (_, a, b) = best;
    let z_of = |k: usize, s: f64| s * (a * (pts[k].x - w.x) + b * (pts[k].y - w.y));
    let agree = |s: f64| -> f64 {
        PALM.iter()
            .map(|&k| z_of(k, s) * (given[k] - given[0]))
            .sum()
    };
    let continues = |s: f64| {
        let middle = DVec3::new(pts[9].x - w.x, pts[9].y - w.y, z_of(9, s));
        middle
            .normalize_or(DVec3::Y)
            .dot(forearm.normalize_or(DVec3::NEG_Y))
    };
    let sign = if signed && (agree(1.0) - agree(-1.0)).abs() > 1e-9 {
        if agree(1.0) >= agree(-1.0) {
            1.0
        } else {
            -1.0
        }
    } else if continues(1.0) >= continues(-1.0) {
        1.0
    } else {
        -1.0
    };
    let z: Vec<(usize, f64)> = PALM
        .iter()
        .chain(std::iter::once(&1))
        .map(|&k| (k, w.z + z_of(k, sign)))
        .collect();
    for (k, z) in z {
        pts[k].z = z;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bone leaving the picture: its depth is what its length leaves over.
    #[test]
    fn depth_from_a_bone_length() {
        assert!((depth_of(1.0, 0.6) - 0.8).abs() < 1e-12);
        assert_eq!(
            depth_of(1.0, 1.2),
            0.0,
            "seen longer than it is: in the picture"
        );
    }

    /// Landmarks far outside any picture (a corrupt file: coordinates up to 1e30) once made the
    /// palm fit's refinement march on forever (found by the `pose` fuzz target; these are the
    /// points it reached): it ends, within the grid's range of tilts.
    #[test]
    fn the_palm_fit_ends_on_absurd_landmarks() {
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut pts: Vec<DVec3> = [
                [35053063444751.29, 23.738732208741936, -0.0],
                [
                    -0.999998189030543,
                    4.554912982314936e-13,
                    6.185183844134746e+27,
                ],
                [
                    130947.53786163114,
                    -536641997.0225241,
                    6.185183844134746e+27,
                ],
                [
                    -3.5917282420420652e+16,
                    -24332.012861712315,
                    6.185183844134746e+27,
                ],
                [
                    -0.999998189030543,
                    4.554912982331511e-13,
                    6.185183844134746e+27,
                ],
                [
                    511.20093011772286,
                    3.4744386946835237e-10,
                    6.185183844134746e+27,
                ],
                [
                    -6420404633.126773,
                    9.47736990507435e+21,
                    6.185183844134746e+27,
                ],
                [
                    -0.9999981871719684,
                    4.554930367889446e-13,
                    6.185183844134746e+27,
                ],
                [
                    -0.5002871998900218,
                    7.940184193143848e-13,
                    6.185183844134746e+27,
                ],
                [
                    -0.999998189030543,
                    4.2702740177967395e-13,
                    6.185183844134746e+27,
                ],
                [
                    -0.999998189030543,
                    1.1702948911587936e-10,
                    6.185183844134746e+27,
                ],
                [
                    -0.999998189030543,
                    4.554912982314936e-13,
                    6.185183844134746e+27,
                ],
                [
                    -104873981524521.78,
                    1.5480792462087784e+26,
                    6.185185330031059e+27,
                ],
                [
                    -2.3498650121515282e+21,
                    -1591906231.3704166,
                    6.185183844134746e+27,
                ],
                [
                    1.4746179890408014e+20,
                    2254049406394597.0,
                    6.185183844134746e+27,
                ],
                [
                    -1.3709364018768455,
                    547554064969.74725,
                    6.185183844134746e+27,
                ],
                [
                    -0.9999981669538901,
                    -32588.071746010708,
                    6.185183844134746e+27,
                ],
                [
                    -0.999998189030543,
                    4.559370567012107e-13,
                    6.185183844134746e+27,
                ],
                [
                    4.3077490853596486e+17,
                    -6.35880974478011e+29,
                    6.18518382090713e+27,
                ],
                [
                    -0.9999981891477455,
                    4.537252876172124e-13,
                    6.185183936043829e+27,
                ],
                [
                    -0.9999981891175979,
                    128.50442243498728,
                    6.185183843773028e+27,
                ],
            ]
            .iter()
            .map(|&p: &[f64; 3]| DVec3::from_array(p))
            .collect();
            let given: Vec<f64> = pts.iter().map(|p| p.z).collect();
            let forearm = DVec3::new(
                4.567060063465078e-10,
                1.8614555234882579e-09,
                1.3119446034561887e-06,
            );
            let lens = [
                3.6017258770280744e+16,
                35053063444240.09,
                1.5153709540844926e+23,
                2.526454517473139e+30,
                35053063444752.29,
            ];
            let bone = |_: usize, k: usize| match k {
                1 => lens[0],
                5 => lens[1],
                9 => lens[2],
                13 => lens[3],
                _ => lens[4],
            };
            palm_depth(&mut pts, &given, false, forearm, &bone);
            let _ = tx.send(pts);
        });
        let pts = rx
            .recv_timeout(std::time::Duration::from_secs(20))
            .expect("the palm fit ends");
        assert_eq!(pts.len(), 21);
    }

    /// A flat hand tilted back 40° about X, its Z removed: the palm fit finds the tilt again
    /// (the mirror solution is refused because the forearm points the other way).
    #[test]
    fn a_flattened_palm_gets_its_tilt_back() {
        let tilt = 40f64.to_radians();
        let palm: [DVec3; 5] = [
            DVec3::ZERO,
            DVec3::new(-0.1, 0.2, 0.0),
            DVec3::new(0.0, 0.22, 0.0),
            DVec3::new(0.07, 0.2, 0.0),
            DVec3::new(0.12, 0.17, 0.0),
        ];
        let rot = glam::DQuat::from_rotation_x(tilt);
        let truth: Vec<DVec3> = palm.iter().map(|&p| rot * p).collect();
        let mut pts = vec![DVec3::ZERO; 21];
        let lengths: Vec<f64> = palm.iter().map(|p| p.length()).collect();
        for (k, &i) in [0, 5, 9, 13, 17].iter().enumerate() {
            pts[i] = DVec3::new(truth[k].x, truth[k].y, 0.0);
        }
        pts[1] = pts[5] * 0.5;
        let bone_length = |_a: usize, b: usize| match b {
            5 => lengths[1],
            9 => lengths[2],
            13 => lengths[3],
            17 => lengths[4],
            _ => lengths[1] * 0.5,
        };
        let forearm = rot * DVec3::Y;
        palm_depth(&mut pts, &[0.0; 21], false, forearm, &bone_length);
        for (k, &i) in [5, 9, 13, 17].iter().enumerate() {
            assert!(
                (pts[i].z - truth[k + 1].z).abs() < 1e-3,
                "point {i}: {} against {}",
                pts[i].z,
                truth[k + 1].z
            );
        }
    }
}
