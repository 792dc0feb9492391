//! BVH export of a composed sentence, for inspection in BVH tools.
//!
//! Every joint gets the channels `Xposition Yposition Zposition Zrotation Xrotation Yrotation`.
//! Positions are the joint's full local translation in centimetres (they replace `OFFSET`, which
//! holds the rest translation, as 6-channel BVH files do). Rotations are intrinsic Z, X, Y Euler
//! angles in degrees: `R = Rz(z) · Rx(x) · Ry(y)`. BVH has no rest rotation, so the angles are of
//! the full local rotation. A joint without children gets a zero-length `End Site`. Several roots
//! are written as several `ROOT` blocks.
//!
//! BVH has no face, so the face goes to a side file: [`write_face_csv`], one row per BVH frame at
//! the same times (`time_s` then the 52 channel weights in [`crate::face`] order, each 0 … 1).
//! [`export_plan`] samples both from the same frames as `signrt play --headless` shows them for
//! the same text: the clips, the non-manual layer and (unless turned off) the life layer, whose
//! clock starts at 0 with the message.

use std::fmt::Write;

use glam::{DMat3, DQuat};

use crate::face::{FaceWeights, FACE_CHANNEL_NAMES};
use crate::format::ArchiveError;
use crate::plan::Plan;
use crate::player::Player;
use crate::skeleton::{Skeleton, Transform};

/// Metres → BVH centimetres.
const CM: f64 = 100.0;

/// Intrinsic ZXY Euler angles (radians) of `q`: `q = Rz(z)·Rx(x)·Ry(y)`, returned as `[z, x, y]`.
/// In f64, so the written angles round-trip to well below 1e-4 rad.
pub fn quat_to_zxy(q: glam::Quat) -> [f64; 3] {
    let q = DQuat::from_xyzw(q.x as f64, q.y as f64, q.z as f64, q.w as f64).normalize();
    let m = DMat3::from_quat(q);
    // m.col(c)[r] is row r, column c.
    let (m00, m01, m10, m11) = (m.x_axis.x, m.y_axis.x, m.x_axis.y, m.y_axis.y);
    let (m20, m21, m22) = (m.x_axis.z, m.y_axis.z, m.z_axis.z);
    let x = m21.clamp(-1.0, 1.0).asin();
    if m21.abs() < 1.0 - 1e-12 {
        [(-m01).atan2(m11), x, (-m20).atan2(m22)]
    } else {
        // Gimbal lock (x = ±90°): only z ± y is defined; put it all in z.
        [m10.atan2(m00), x, 0.0]
    }
}

/// The rotation of intrinsic ZXY angles `[z, x, y]` (radians).
pub fn zxy_to_quat(a: [f64; 3]) -> DQuat {
    DQuat::from_rotation_z(a[0]) * DQuat::from_rotation_x(a[1]) * DQuat::from_rotation_y(a[2])
}

fn children(skeleton: &Skeleton, j: usize) -> impl Iterator<Item = usize> + '_ {
    (j + 1..skeleton.len()).filter(move |&c| skeleton.parent(c) == Some(j))
}

fn write_joint(out: &mut String, skeleton: &Skeleton, j: usize, depth: usize) {
    let pad = "\t".repeat(depth);
    let kw = if skeleton.parent(j).is_none() {
        "ROOT"
    } else {
        "JOINT"
    };
    let o = skeleton.rest()[j].translation;
    let _ = writeln!(out, "{pad}{kw} {}", skeleton.name(j).replace(' ', "_"));
    let _ = writeln!(out, "{pad}{{");
    let _ = writeln!(
        out,
        "{pad}\tOFFSET {:.6} {:.6} {:.6}",
        o.x as f64 * CM,
        o.y as f64 * CM,
        o.z as f64 * CM
    );
    let _ = writeln!(
        out,
        "{pad}\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
    );
    let mut any = false;
    for c in children(skeleton, j) {
        any = true;
        write_joint(out, skeleton, c, depth + 1);
    }
    if !any {
        let _ = writeln!(
            out,
            "{pad}\tEnd Site\n{pad}\t{{\n{pad}\t\tOFFSET 0 0 0\n{pad}\t}}"
        );
    }
    let _ = writeln!(out, "{pad}}}");
}

/// The hierarchy in BVH joint order (depth first from each root), which differs from the
/// skeleton's order when siblings' subtrees interleave.
fn bvh_order(skeleton: &Skeleton) -> Vec<usize> {
    fn visit(s: &Skeleton, j: usize, out: &mut Vec<usize>) {
        out.push(j);
        for c in children(s, j) {
            visit(s, c, out);
        }
    }
    let mut out = Vec::with_capacity(skeleton.len());
    for r in (0..skeleton.len()).filter(|&j| skeleton.parent(j).is_none()) {
        visit(skeleton, r, &mut out);
    }
    out
}

fn write_frame(out: &mut String, order: &[usize], pose: &[Transform]) {
    let mut first = true;
    for &j in order {
        let t = pose[j].translation;
        let [z, x, y] = quat_to_zxy(pose[j].rotation);
        for v in [
            t.x as f64 * CM,
            t.y as f64 * CM,
            t.z as f64 * CM,
            z.to_degrees(),
            x.to_degrees(),
            y.to_degrees(),
        ] {
            if !first {
                out.push(' ');
            }
            first = false;
            // Six decimals: 1e-6° and 1e-6 cm, far below what any viewer shows.
            let _ = write!(out, "{:.6}", if v == 0.0 { 0.0 } else { v });
        }
    }
    out.push('\n');
}

/// BVH text of `frames` (local poses on `skeleton`, each at least `skeleton.len()` long) at
/// `fps` frames per second.
pub fn write_bvh<P: AsRef<[Transform]>>(
    skeleton: &Skeleton,
    frames: impl IntoIterator<Item = P>,
    fps: f32,
) -> String {
    let order = bvh_order(skeleton);
    let mut motion = String::new();
    let mut count = 0usize;
    for f in frames {
        write_frame(&mut motion, &order, f.as_ref());
        count += 1;
    }
    let mut out = String::from("HIERARCHY\n");
    for r in (0..skeleton.len()).filter(|&j| skeleton.parent(j).is_none()) {
        write_joint(&mut out, skeleton, r, 0);
    }
    let _ = writeln!(out, "MOTION\nFrames: {count}");
    let _ = writeln!(out, "Frame Time: {:.8}", 1.0 / fps.max(1e-3) as f64);
    out.push_str(&motion);
    out
}

/// The number of frames [`export_plan_bvh`] writes: `floor(duration · fps) + 1` (frame 0 at
/// t = 0, the last at or before the end).
pub fn plan_frame_count(plan: &Plan, fps: f32) -> usize {
    (plan.duration as f64 * fps as f64 + 1e-6).floor() as usize + 1
}

/// Face weights per frame as CSV text: a header `time_s,browDownLeft,…,tongueOut`, then one row
/// per frame at `k / fps` seconds, weights with four decimals.
pub fn write_face_csv<'a>(frames: impl IntoIterator<Item = &'a FaceWeights>, fps: f32) -> String {
    let mut out = String::from("time_s");
    for name in FACE_CHANNEL_NAMES {
        out.push(',');
        out.push_str(name);
    }
    out.push('\n');
    for (k, face) in frames.into_iter().enumerate() {
        let _ = write!(out, "{:.6}", k as f64 / fps.max(1e-3) as f64);
        for &w in face {
            let _ = write!(out, ",{:.4}", if w == 0.0 { 0.0 } else { w });
        }
        out.push('\n');
    }
    out
}

/// Where the face CSV of a BVH file goes: `x.bvh` → `x.face.csv`; any other name gets
/// `.face.csv` appended.
pub fn face_csv_path(bvh: &std::path::Path) -> std::path::PathBuf {
    let is_bvh = bvh
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("bvh"));
    let stem = if is_bvh {
        bvh.with_extension("")
    } else {
        bvh.to_path_buf()
    };
    let mut name = stem
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".face.csv");
    stem.with_file_name(name)
}

/// A plan exported: BVH text and the face CSV of the same frames.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportedPlan {
    pub bvh: String,
    pub face_csv: String,
    pub frames: usize,
}

/// The whole plan sampled at `fps` (frame `k` at `k / fps` s, [`plan_frame_count`] frames) as BVH
/// and face CSV. With `life`, blinks and breathing are in it as playback shows them (the life
/// layer restarted, its clock the plan's time); without, the message's motion only.
pub fn export_plan(
    player: &mut Player,
    plan: &Plan,
    fps: f32,
    life: bool,
) -> Result<ExportedPlan, ArchiveError> {
    let fps = if fps.is_finite() && fps > 0.0 {
        fps
    } else {
        30.0
    };
    let n = plan_frame_count(plan, fps);
    let mut frames = Vec::with_capacity(n);
    let mut faces = Vec::with_capacity(n);
    player.reset_life();
    for f in 0..n {
        let t = f as f32 / fps;
        if life {
            player.pose_live(plan, t, t)?;
        } else {
            player.pose_at(plan, t)?;
        }
        frames.push(player.local().to_vec());
        faces.push(*player.face());
    }
    Ok(ExportedPlan {
        bvh: write_bvh(player.skeleton(), frames, fps),
        face_csv: write_face_csv(&faces, fps),
        frames: n,
    })
}

/// The whole plan sampled at `fps` as BVH text, life layer included ([`export_plan`]).
pub fn export_plan_bvh(player: &mut Player, plan: &Plan, fps: f32) -> Result<String, ArchiveError> {
    export_plan(player, plan, fps, true).map(|e| e.bvh)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Quat;

    #[test]
    fn zxy_angles_round_trip() {
        let mut seed = 0x9e3779b97f4a7c15u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f32 / (1u64 << 53) as f32 * 2.0 - 1.0
        };
        let mut qs: Vec<Quat> = (0..500)
            .map(|_| Quat::from_xyzw(rnd(), rnd(), rnd(), rnd()).normalize())
            .collect();
        // Gimbal lock, both signs, and the identity.
        qs.push(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2) * Quat::from_rotation_y(0.3));
        qs.push(Quat::from_rotation_z(0.7) * Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2));
        qs.push(Quat::IDENTITY);
        for q in qs {
            let a = quat_to_zxy(q);
            let r = zxy_to_quat(a).as_quat();
            assert!(crate::clip::rotation_angle(q, r) < 1e-5, "{q:?} {a:?}");
        }
        // The order is intrinsic Z, X, Y.
        let a = [0.3, -0.4, 0.5];
        let q =
            Quat::from_rotation_z(0.3) * Quat::from_rotation_x(-0.4) * Quat::from_rotation_y(0.5);
        let b = quat_to_zxy(q);
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() < 1e-6);
        }
    }
}

#[cfg(all(test, feature = "write"))]
mod archive_tests {
    use super::*;
    use crate::format::Archive;
    use crate::plan::{plan, PlanInput, PlanOptions, SignKind};
    use crate::testkit;
    use glam::Vec3;

    /// A check parser: joint names in order, channels per joint, frame count, frame time, rows.
    fn parse(text: &str) -> (Vec<String>, usize, usize, f64, Vec<Vec<f64>>) {
        let (hier, motion) = text.split_once("MOTION\n").expect("MOTION section");
        assert!(hier.starts_with("HIERARCHY\n"));
        let mut names = Vec::new();
        let mut channels = 0;
        let mut depth = 0i32;
        for line in hier.lines().skip(1) {
            let w: Vec<&str> = line.split_whitespace().collect();
            match w.first().copied() {
                Some("ROOT") | Some("JOINT") => names.push(w[1].to_string()),
                Some("CHANNELS") => {
                    let n: usize = w[1].parse().unwrap();
                    assert_eq!(w.len(), n + 2);
                    assert_eq!(
                        &w[2..],
                        [
                            "Xposition",
                            "Yposition",
                            "Zposition",
                            "Zrotation",
                            "Xrotation",
                            "Yrotation"
                        ]
                    );
                    channels += n;
                }
                Some("{") => depth += 1,
                Some("}") => depth -= 1,
                Some("OFFSET") => assert_eq!(w.len(), 4),
                Some("End") => assert_eq!(w[1], "Site"),
                other => panic!("unexpected {other:?}"),
            }
        }
        assert_eq!(depth, 0, "braces balance");
        let mut lines = motion.lines();
        let frames: usize = lines
            .next()
            .unwrap()
            .strip_prefix("Frames: ")
            .unwrap()
            .parse()
            .unwrap();
        let ft: f64 = lines
            .next()
            .unwrap()
            .strip_prefix("Frame Time: ")
            .unwrap()
            .parse()
            .unwrap();
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
            .collect();
        (names, channels, frames, ft, rows)
    }

    #[test]
    fn exported_plan_parses_and_matches_the_poses() {
        let (s, bytes) = testkit::demo_archive();
        let a = Archive::open(&bytes).unwrap();
        let mut player = Player::new(&a, None).unwrap();
        let input: Vec<_> = ["大家", "好", "学习"]
            .iter()
            .enumerate()
            .map(|(i, g)| PlanInput::Sign {
                clip: a.find_clip(g).unwrap(),
                src: i..i + 1,
                kind: SignKind::Sign,
            })
            .collect();
        let pl = plan(&mut player, &input, &PlanOptions::default()).unwrap();
        let fps = 30.0;
        let exported = export_plan(&mut player, &pl, fps, true).unwrap();
        assert_eq!(
            exported.bvh,
            export_plan_bvh(&mut player, &pl, fps).unwrap()
        );
        let text = exported.bvh;
        let (names, channels, frames, ft, rows) = parse(&text);
        let order = bvh_order(&s);
        assert_eq!(names.len(), s.len());
        for (n, &j) in names.iter().zip(&order) {
            assert_eq!(n, s.name(j));
        }
        assert_eq!(channels, 6 * s.len());
        assert_eq!(frames, plan_frame_count(&pl, fps));
        assert_eq!(frames, (pl.duration * fps).floor() as usize + 1);
        assert!((ft - 1.0 / 30.0).abs() < 1e-7);
        assert_eq!(rows.len(), frames);
        // The face side file: a header naming the channels, one row per BVH frame.
        let csv: Vec<&str> = exported.face_csv.lines().collect();
        let header: Vec<&str> = csv[0].split(',').collect();
        assert_eq!(header[0], "time_s");
        assert_eq!(&header[1..], &FACE_CHANNEL_NAMES[..]);
        assert_eq!(csv.len(), frames + 1);
        // Playback as `signrt play` samples it: the life layer from a fresh start, its clock the
        // message's time.
        player.reset_life();
        let mut worst = 0.0f32;
        let mut blinked = false;
        for (f, row) in rows.iter().enumerate() {
            assert_eq!(row.len(), channels);
            player
                .pose_live(&pl, f as f32 / fps, f as f32 / fps)
                .unwrap();
            let face: Vec<f64> = csv[f + 1].split(',').map(|v| v.parse().unwrap()).collect();
            assert!((face[0] - f as f64 / fps as f64).abs() < 1e-6);
            for (c, w) in player.face().iter().enumerate() {
                assert!(
                    (face[c + 1] - *w as f64).abs() <= 5e-5,
                    "frame {f} channel {c}"
                );
            }
            blinked |= face[1 + crate::face::face_channel("eyeBlinkLeft").unwrap()] > 0.5;
            for (k, &j) in order.iter().enumerate() {
                let c = &row[6 * k..6 * k + 6];
                let want = player.local()[j];
                let pos = Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32) / 100.0;
                assert!((pos - want.translation).length() < 1e-6);
                let q = zxy_to_quat([c[3].to_radians(), c[4].to_radians(), c[5].to_radians()]);
                worst = worst.max(crate::clip::rotation_angle(q.as_quat(), want.rotation));
            }
        }
        assert!(worst < 1e-4, "rotation error {worst} rad");
        if pl.duration > crate::life::BLINK_MAX_INTERVAL_S {
            assert!(blinked, "a blink in {} s", pl.duration);
        }
        // Without the life layer: the message's motion as `pose_at` samples it.
        let still = export_plan(&mut player, &pl, fps, false).unwrap();
        let (_, _, _, _, rows) = parse(&still.bvh);
        for (f, row) in rows.iter().enumerate().step_by(7) {
            player.pose_at(&pl, f as f32 / fps).unwrap();
            for (k, &j) in order.iter().enumerate() {
                let c = &row[6 * k..6 * k + 6];
                let q = zxy_to_quat([c[3].to_radians(), c[4].to_radians(), c[5].to_radians()]);
                let e = crate::clip::rotation_angle(q.as_quat(), player.local()[j].rotation);
                assert!(e < 1e-4, "frame {f} joint {j}: {e}");
            }
        }
    }

    #[test]
    fn write_bvh_counts_any_frames() {
        let s = testkit::skeleton();
        let text = write_bvh(&s, std::iter::repeat_n(s.rest().to_vec(), 7), 60.0);
        let (_, _, frames, ft, rows) = parse(&text);
        assert_eq!((frames, rows.len()), (7, 7));
        assert!((ft - 1.0 / 60.0).abs() < 1e-7);
        // Rest pose: positions are the offsets in centimetres.
        assert!((rows[0][1] - 100.0).abs() < 1e-6, "hips 1 m up");
        let none = write_bvh(&s, std::iter::empty::<Vec<Transform>>(), 30.0);
        assert!(none.contains("Frames: 0\n"));
    }
}
