//! Pack → archive → decode round trips: on generated clips (always) and on the real motion
//! capture in ../shared (skipped, with a message, when it is absent).

use std::path::{Path, PathBuf};

use glam::{DQuat, DVec3, Quat, Vec3};
use signpack::build::{build, build_archive, BuildOptions};
use signpack::compress::{compress_clip, CompressOptions, Reduction};
use signpack::dictionary::Dictionary;
use signpack::metric::{clip_errors, source_world};
use signpack::source::SourceClip;
use signrt::format::Archive;
use signrt::{Skeleton, Transform};

fn shared() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/bvh/bandai-ds1")
}

/// An arm-like chain of 8 joints swinging smoothly, the root drifting, one joint turning through
/// 180° (where a dropped-w quaternion code would fail).
fn generated(frames: usize) -> (Skeleton, SourceClip) {
    let n = 8;
    let names = (0..n).map(|i| format!("j{i}")).collect();
    let parents = (0..n).map(|i: usize| i.checked_sub(1)).collect();
    let rest = (0..n)
        .map(|i| Transform {
            rotation: Quat::IDENTITY,
            translation: if i == 0 {
                Vec3::ZERO
            } else {
                Vec3::new(0.0, 0.12, 0.01)
            },
        })
        .collect();
    let skeleton = Skeleton::new(names, parents, rest).unwrap();
    let mut rotations: Vec<Vec<DQuat>> = Vec::new();
    let mut translations: Vec<Vec<DVec3>> = Vec::new();
    for f in 0..frames {
        let t = f as f64 / 30.0;
        rotations.push(
            (0..n)
                .map(|j| {
                    if j == 3 {
                        DQuat::from_rotation_y(std::f64::consts::PI * (0.9 + 0.2 * (t * 2.0).sin()))
                    } else {
                        DQuat::from_euler(
                            glam::EulerRot::ZXY,
                            0.6 * (t * 1.7 + j as f64).sin(),
                            0.3 * (t * 2.3).cos(),
                            0.1 * j as f64,
                        )
                    }
                })
                .collect(),
        );
        translations.push(
            (0..n)
                .map(|j| {
                    if j == 0 {
                        DVec3::new(0.1 * t, 0.02 * (t * 3.0).sin(), 0.0)
                    } else {
                        DVec3::new(0.0, 0.12, 0.01)
                    }
                })
                .collect(),
        );
    }
    // Keep each rotation track sign-continuous, as the importer does.
    for f in 1..frames {
        let (before, after) = rotations.split_at_mut(f);
        for (p, q) in before[f - 1].iter().zip(after[0].iter_mut()) {
            if p.dot(*q) < 0.0 {
                *q = -*q;
            }
        }
    }
    let clip = SourceClip {
        frame_time: 1.0 / 30.0,
        rotation_dofs: vec![Vec::new(); frames],
        translation_channels: vec![true; n],
        rotations,
        translations,
        face: None,
    };
    (skeleton, clip)
}

#[test]
fn generated_clips_round_trip_within_tolerance() {
    let (skeleton, clip) = generated(150);
    let world = source_world(&skeleton, &clip);
    for tol_mm in [0.1f32, 0.5, 1.0, 2.0] {
        let options = CompressOptions {
            tolerance_m: tol_mm / 1000.0,
            ..Default::default()
        };
        let out = compress_clip(&skeleton, &clip, &options).unwrap();
        // Decode independently of the compressor's own verification.
        let decoded = signrt::codec::decode_clip(&out.bytes, &skeleton).unwrap();
        let e = clip_errors(&skeleton, &world, 150, |f, o: &mut [Transform]| {
            decoded.sample_frame(f as f32, o)
        });
        assert!(
            e.max() <= tol_mm / 1000.0 * 1.0001,
            "{tol_mm} mm: max {} mm",
            e.max() * 1000.0
        );
        assert!(
            e.max() > tol_mm / 1000.0 * 0.3,
            "{tol_mm} mm: the budget should be used, max {} mm",
            e.max() * 1000.0
        );
    }
    // Looser tolerance, fewer bytes.
    let size = |t: f32| {
        compress_clip(
            &skeleton,
            &clip,
            &CompressOptions {
                tolerance_m: t,
                ..Default::default()
            },
        )
        .unwrap()
        .bytes
        .len()
    };
    assert!(size(0.002) < size(0.0005));
}

#[test]
fn static_tracks_cost_almost_nothing() {
    let (skeleton, mut clip) = generated(300);
    for f in 0..300 {
        clip.rotations[f] = clip.rotations[0].clone();
        clip.translations[f] = clip.translations[0].clone();
    }
    let out = compress_clip(&skeleton, &clip, &CompressOptions::default()).unwrap();
    assert!(
        out.bytes.len() < 120,
        "a still clip took {} bytes",
        out.bytes.len()
    );
    assert_eq!(
        out.kept_frames, 2,
        "only the first and last frame of a still clip are kept"
    );
}

#[test]
fn weight_reduction_drops_the_requested_fraction() {
    let (skeleton, mut clip) = generated(100);
    clip.rotation_dofs = (0..100)
        .map(|f| vec![(f as f64 * 0.2).sin() * 30.0])
        .collect();
    let options = CompressOptions {
        reduction: Reduction::Weight { drop: 0.5 },
        ..Default::default()
    };
    let out = compress_clip(&skeleton, &clip, &options).unwrap();
    assert_eq!(out.kept_frames, 50);
}

#[test]
fn real_clips_round_trip_within_tolerance() {
    let dir = shared();
    if !dir.is_dir() {
        eprintln!(
            "skipped: {} not found (real motion capture lives in ../shared)",
            dir.display()
        );
        return;
    }
    let mut dict = Dictionary::load(&dir).unwrap();
    assert_eq!(dict.entries.len(), 40);
    dict.entries.truncate(6);
    let (bytes, report) = build_archive(
        &dict,
        &BuildOptions {
            compress: CompressOptions::default(),
            progress: false,
            jobs: 0,
        },
    )
    .unwrap();
    let archive = Archive::open(&bytes).unwrap();
    assert_eq!(archive.clips().len(), 6);
    for (i, entry) in dict.entries.iter().enumerate() {
        let (_, source) = signpack::source::read_bvh(&entry.bvh).unwrap();
        let clip = archive
            .decode_clip(archive.find_clip(&entry.gloss).unwrap())
            .unwrap();
        assert_eq!(clip.frame_count() as usize, source.frame_count());
        let world = source_world(archive.skeleton(), &source);
        let e = clip_errors(
            archive.skeleton(),
            &world,
            source.frame_count(),
            |f, o: &mut [Transform]| clip.sample_frame(f as f32, o),
        );
        assert!(
            e.max() <= 0.001 * 1.0001,
            "{}: max {} mm",
            entry.gloss,
            e.max() * 1000.0
        );
        assert!((report.clips[i].max_error_m - e.max()).abs() < 1e-6);
    }
    // The target, checked on the clip data of this subset (the whole-archive figure over
    // all 40 clips is the compression bench's): under 1,100 B per second of motion.
    let seconds: f64 = report.clips.iter().map(|c| c.seconds).sum();
    let clip_bytes: usize = report.clips.iter().map(|c| c.bytes).sum();
    assert!(
        (clip_bytes as f64 / seconds) < 1100.0,
        "{} B/s",
        clip_bytes as f64 / seconds
    );
}

#[test]
fn a_failed_build_leaves_no_archive() {
    let dir = std::env::temp_dir().join(format!("signpack-fail-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("good.bvh"), GOOD).unwrap();
    std::fs::write(dir.join("bad.bvh"), &GOOD[..GOOD.len() - 20]).unwrap();
    let out = dir.join("out.sign");
    let err = build(
        &dir,
        &out,
        &BuildOptions {
            compress: CompressOptions::default(),
            progress: false,
            jobs: 0,
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("bad.bvh"), "{err}");
    assert!(!out.exists());
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        2,
        "no temporary file left behind"
    );
    // A differing skeleton names the file and the joint.
    std::fs::write(dir.join("bad.bvh"), GOOD.replace("JOINT b", "JOINT c")).unwrap();
    let err = build(
        &dir,
        &out,
        &BuildOptions {
            compress: CompressOptions::default(),
            progress: false,
            jobs: 0,
        },
    )
    .unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("good.bvh") && msg.contains("\"b\""), "{msg}");
    std::fs::remove_file(dir.join("bad.bvh")).unwrap();
    build(
        &dir,
        &out,
        &BuildOptions {
            compress: CompressOptions::default(),
            progress: false,
            jobs: 0,
        },
    )
    .unwrap();
    assert!(Archive::open(&std::fs::read(&out).unwrap()).is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
}

const GOOD: &str = "HIERARCHY\nROOT a\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n  JOINT b\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 10 0\n    }\n  }\n}\nMOTION\nFrames: 4\nFrame Time: 0.0333333\n0 90 0 0 0 0 10 0 0\n0 90 1 0 5 0 20 0 0\n0 90 2 0 10 0 30 0 0\n0 90 3 0 15 0 40 0 0\n";

/// Face tracks: a blink and a jaw opening on a still body. The face alone keeps the frames it
/// needs, every decoded weight is within the face tolerance of the source, and a face that never
/// leaves neutral costs nothing.
#[test]
fn face_tracks_round_trip_within_their_tolerance() {
    use signrt::face::{face_channel, FaceWeights, NEUTRAL_FACE};
    let frames = 120;
    let (skeleton, mut clip) = generated(frames);
    for f in 0..frames {
        clip.rotations[f] = clip.rotations[0].clone();
        clip.translations[f] = clip.translations[0].clone();
    }
    let still = compress_clip(&skeleton, &clip, &CompressOptions::default()).unwrap();
    let (blink, jaw) = (
        face_channel("eyeBlinkLeft").unwrap(),
        face_channel("jawOpen").unwrap(),
    );
    let face: Vec<FaceWeights> = (0..frames)
        .map(|f| {
            let t = f as f32 / 30.0;
            let mut w = NEUTRAL_FACE;
            w[blink] = (-((t - 2.0) / 0.05).powi(2)).exp();
            w[jaw] = (t / 4.0).min(1.0) * 0.6;
            w
        })
        .collect();
    clip.face = Some(face.clone());
    let options = CompressOptions::default();
    let out = compress_clip(&skeleton, &clip, &options).unwrap();
    let decoded = signrt::codec::decode_clip(&out.bytes, &skeleton).unwrap();
    assert!(decoded.has_face());
    let mut worst = 0.0f32;
    let mut got = NEUTRAL_FACE;
    for (f, want) in face.iter().enumerate() {
        decoded.sample_face_frame(f as f32, &mut got);
        for c in 0..want.len() {
            worst = worst.max((got[c] - want[c]).abs());
        }
    }
    println!(
        "face: {} of {frames} frames kept, {} B (still body alone: {} B), max error {worst:.5}",
        out.kept_frames,
        out.bytes.len(),
        still.bytes.len()
    );
    assert!(worst <= options.face_tolerance, "{worst}");
    assert!(
        worst > 0.2 * options.face_tolerance,
        "the budget is used: {worst}"
    );
    assert_eq!(out.face_max_error, worst);
    assert!(
        out.kept_frames > 4,
        "the blink needs frames: {}",
        out.kept_frames
    );
    assert!(
        out.kept_frames < frames / 2,
        "the ramp does not: {}",
        out.kept_frames
    );
    // A face that stays neutral is the clip without a face, byte for byte.
    clip.face = Some(vec![NEUTRAL_FACE; frames]);
    let neutral = compress_clip(&skeleton, &clip, &options).unwrap();
    assert_eq!(neutral.bytes, still.bytes);
    // Bad face data is an error naming the frame and channel.
    let mut bad = face.clone();
    bad[5][jaw] = f32::NAN;
    clip.face = Some(bad);
    let e = compress_clip(&skeleton, &clip, &options)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("frame 5") && e.contains(&jaw.to_string()), "{e}");
    clip.face = Some(face[..10].to_vec());
    assert!(compress_clip(&skeleton, &clip, &options).is_err());
}
