//! BVH export of a composed sentence or of one decoded clip, for inspection in BVH tools.
//!
//! The motion is written by the one BVH writer, [`crate::bvh`]: every joint with the channels
//! `Xposition Yposition Zposition Zrotation Xrotation Yrotation` ([`crate::bvh::POSE_CHANNELS`]),
//! positions the joint's full local translation in centimetres, rotations intrinsic Z, X, Y Euler
//! angles in degrees of the full local rotation, a zero-length `End Site` on each leaf. A planned
//! message is written with six decimals ([`Numbers::Fixed`]); a clip exactly ([`Numbers::Exact`]),
//! frame for frame with its source.
//!
//! BVH has no face, so the face goes to a side file: [`write_face_csv`], one row per BVH frame at
//! the same times (`time_s` then the 52 channel weights in [`crate::face`] order, each 0 … 1).
//! [`export_plan`] samples both from the same frames as `signrt play --headless` shows them for
//! the same text: the clips, the non-manual layer and (unless turned off) the life layer, whose
//! clock starts at 0 with the message.

use std::fmt::Write;

use crate::bvh::{Bvh, Numbers};
use crate::clip::Clip;
use crate::face::{FaceWeights, FACE_CHANNEL_NAMES, NEUTRAL_FACE};
use crate::format::ArchiveError;
use crate::plan::Plan;
use crate::player::Player;
use crate::skeleton::{Skeleton, Transform};

/// Decimals of a planned message's BVH: 1e-6° and 1e-6 cm, far below what any viewer shows.
pub const PLAN_BVH_DECIMALS: usize = 6;

/// The clip's local poses on the archive's `skeleton`, one per source frame (dropped frames
/// rebuilt by SLERP, as at run time), as a BVH document; write it with [`Numbers::Exact`].
pub fn clip_bvh(skeleton: &Skeleton, clip: &Clip) -> Bvh {
    let mut pose = vec![Transform::IDENTITY; skeleton.len()];
    let frames: Vec<Vec<Transform>> = (0..clip.frame_count())
        .map(|f| {
            clip.sample_frame(f as f32, &mut pose);
            pose.clone()
        })
        .collect();
    Bvh::from_poses(skeleton, frames, clip.frame_time() as f64)
}

/// The clip's face weights, one row per source frame (as [`clip_bvh`]'s), as face CSV
/// ([`write_face_csv`]).
pub fn clip_face_csv(clip: &Clip) -> String {
    let mut face = NEUTRAL_FACE;
    let frames: Vec<FaceWeights> = (0..clip.frame_count())
        .map(|f| {
            clip.sample_face_frame(f as f32, &mut face);
            face
        })
        .collect();
    write_face_csv(&frames, 1.0 / clip.frame_time().max(1e-6))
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
        bvh: Bvh::from_poses(player.skeleton(), frames, 1.0 / fps as f64)
            .to_text(Numbers::Fixed(PLAN_BVH_DECIMALS)),
        face_csv: write_face_csv(&faces, fps),
        frames: n,
    })
}

/// The whole plan sampled at `fps` as BVH text, life layer included ([`export_plan`]).
pub fn export_plan_bvh(player: &mut Player, plan: &Plan, fps: f32) -> Result<String, ArchiveError> {
    export_plan(player, plan, fps, true).map(|e| e.bvh)
}

#[cfg(all(test, feature = "write"))]
mod archive_tests {
    use super::*;
    use crate::bvh;
    use crate::format::Archive;
    use crate::plan::{plan, PlanInput, PlanOptions, SignKind};
    use crate::testkit;
    use glam::Vec3;

    /// The rotation of a row's Z, X, Y angles (degrees) as the BVH reader reads them.
    fn zxy(c: &[f64]) -> glam::Quat {
        bvh::euler_to_quat(&[
            (bvh::Channel::Zrotation, c[0]),
            (bvh::Channel::Xrotation, c[1]),
            (bvh::Channel::Yrotation, c[2]),
        ])
        .as_quat()
    }

    /// Joints in BVH order: depth first from each root, children in skeleton order.
    fn bvh_order(s: &Skeleton) -> Vec<usize> {
        fn visit(s: &Skeleton, j: usize, out: &mut Vec<usize>) {
            out.push(j);
            for c in (j + 1..s.len()).filter(|&c| s.parent(c) == Some(j)) {
                visit(s, c, out);
            }
        }
        let mut out = Vec::new();
        for r in (0..s.len()).filter(|&j| s.parent(j).is_none()) {
            visit(s, r, &mut out);
        }
        out
    }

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
                worst = worst.max(crate::clip::rotation_angle(zxy(&c[3..]), want.rotation));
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
                let e = crate::clip::rotation_angle(zxy(&c[3..]), player.local()[j].rotation);
                assert!(e < 1e-4, "frame {f} joint {j}: {e}");
            }
        }
    }

    #[test]
    fn poses_write_any_frame_count() {
        let s = testkit::skeleton();
        let text = Bvh::from_poses(&s, std::iter::repeat_n(s.rest().to_vec(), 7), 1.0 / 60.0)
            .to_text(Numbers::Fixed(PLAN_BVH_DECIMALS));
        let (names, _, frames, ft, rows) = parse(&text);
        assert_eq!(names.len(), s.len());
        assert_eq!((frames, rows.len()), (7, 7));
        assert!((ft - 1.0 / 60.0).abs() < 1e-12);
        // Rest pose: positions are the offsets in centimetres.
        assert!((rows[0][1] - 100.0).abs() < 1e-6, "hips 1 m up");
        let none = Bvh::from_poses(&s, std::iter::empty::<Vec<Transform>>(), 1.0 / 30.0)
            .to_text(Numbers::Fixed(PLAN_BVH_DECIMALS));
        assert!(none.contains("Frames: 0\n"));
    }

    /// `signpack export`'s path: a decoded clip frame for frame, written exactly.
    #[test]
    fn clip_bvh_is_the_clip_frame_for_frame() {
        let (s, bytes) = testkit::demo_archive();
        let a = Archive::open(&bytes).unwrap();
        let clip = a.decode_clip(a.find_clip("学习").unwrap()).unwrap();
        let doc = clip_bvh(a.skeleton(), &clip);
        let (_, channels, frames, ft, rows) = parse(&doc.to_text(Numbers::Exact));
        assert_eq!(frames, clip.frame_count() as usize);
        assert_eq!(ft, clip.frame_time() as f64);
        assert_eq!(channels, 6 * s.len());
        let order = bvh_order(&s);
        let mut pose = vec![Transform::IDENTITY; s.len()];
        for (f, row) in rows.iter().enumerate() {
            clip.sample_frame(f as f32, &mut pose);
            for (k, &j) in order.iter().enumerate() {
                let c = &row[6 * k..6 * k + 6];
                let pos = Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32) / 100.0;
                assert!((pos - pose[j].translation).length() < 1e-6);
                let e = crate::clip::rotation_angle(zxy(&c[3..]), pose[j].rotation);
                assert!(e < 1e-5, "frame {f} joint {j}: {e}");
            }
        }
        assert_eq!(
            clip_face_csv(&clip).lines().count(),
            clip.frame_count() as usize + 1
        );
    }
}
