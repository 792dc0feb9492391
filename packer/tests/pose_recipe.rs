//! The recording recipe of docs/recordings.md, end to end: a video in a folder → `signpack build` (which runs
//! `video_to_pose`, pose-format with MediaPipe Holistic, and caches the landmarks beside it) → the archive's clip,
//! exported and measured against the landmarks.
//!
//! Needs `video_to_pose` (`pip install pose-format "mediapipe==0.10.21"`, Python 3.11): found as
//! `$VIDEO_TO_POSE`, or on the `PATH`. Without it, or without the shared sample video, the test
//! says `skipped: …` and passes.

use std::path::{Path, PathBuf};
use std::process::Command;

fn video_to_pose() -> Option<PathBuf> {
    let candidate = std::env::var_os("VIDEO_TO_POSE")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("video_to_pose"));
    let works = Command::new(&candidate)
        .arg("--help")
        .output()
        .is_ok_and(|o| o.status.success());
    works.then_some(candidate)
}

#[test]
fn a_recorded_video_becomes_a_sign_in_an_archive() {
    let video = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data/pose/pose-format/test_video.mp4");
    if !video.exists() {
        println!("skipped: {} not found", video.display());
        return;
    }
    let Some(tool) = video_to_pose() else {
        println!(
            "skipped: video_to_pose not found (set VIDEO_TO_POSE or put it on the PATH: \
             pip install pose-format \"mediapipe==0.10.21\", Python 3.11)"
        );
        return;
    };
    let dir = std::env::temp_dir().join(format!("signpack-recipe-{}", std::process::id()));
    let words = dir.join("words");
    std::fs::create_dir_all(&words).unwrap();
    // The video itself goes into the folder: `signpack build` runs video_to_pose on it and
    // caches the landmarks beside it.
    std::fs::copy(&video, words.join("wave.mp4")).unwrap();
    let pose = words.join("wave.mp4.pose");

    let archive = dir.join("recorded.sign");
    let run = Command::new(env!("CARGO_BIN_EXE_signpack"))
        .arg("build")
        .arg(&words)
        .arg("-o")
        .arg(&archive)
        .env("VIDEO_TO_POSE", &tool)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    println!("{stderr}");
    assert!(run.status.success(), "{stderr}");
    assert!(stderr.contains("] wave: "), "{stderr}");
    assert!(pose.exists(), "the landmarks are cached beside the video");

    let landmarks = signpack::import::pose::PoseFile::read(&pose).unwrap();
    let bvh = dir.join("wave.bvh");
    let run = Command::new(env!("CARGO_BIN_EXE_signpack"))
        .arg("export")
        .arg(&archive)
        .arg("wave")
        .arg("-o")
        .arg(&bvh)
        .output()
        .unwrap();
    assert!(run.status.success());
    let back = signpack::import::bvh::read(&bvh).unwrap();
    assert_eq!(back.frames.len(), landmarks.frame_count());

    // The solve against the landmarks, as the data test measures the shared samples. Most of
    // this video's frames have the hands below the picture, where MediaPipe only guesses the
    // wrists (and the avatar's shorter arm cannot follow the guess): the bound is held on the
    // wrists it sees; all frames are printed.
    let avatar = signrt::Avatar::decode(
        &std::fs::read(signpack::dictionary::default_avatar_path()).unwrap(),
    )
    .unwrap();
    let rig = signpack::generate::Rig::new(&avatar.skeleton).unwrap();
    let solved = signpack::import::pose_solve::solve(&landmarks, &pose, &rig).unwrap();
    let (w, e, f) = solved.errors.medians();
    let (ws, es) = solved.errors.seen_medians();
    let wh = signpack::import::pose_solve::normalise::median(&mut solved.errors.hand_wrist.clone());
    println!(
        "{} frames: wrist {w:.3} (seen {ws:.3}, hand model's {wh:.3}), elbow {e:.3} (seen \
         {es:.3}), fingers {f:.1}°",
        landmarks.frame_count()
    );
    assert!(
        ws <= 0.12 && wh <= 0.12 && f <= 25.0,
        "wrist {ws:.3} / {wh:.3}, fingers {f:.1}°"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
