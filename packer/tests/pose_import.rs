//! `.pose` landmark files through the packer: solved against their source over every shared
//! sample, built into an archive (a folder of files, or a dictionary naming them with spans),
//! exported back frame for frame, and bad input refused with the file named.
//!
//! The samples are read from `../shared/data/pose` (MIT, of unstated origin: never copied into
//! the repository); each test prints `skipped: …` where they are absent.

use std::path::{Path, PathBuf};
use std::process::Command;

use signpack::generate::Rig;
use signpack::import::pose::PoseFile;
use signpack::import::pose_solve::front_view::{limit_violations, FrontViewErrors};
use signpack::import::pose_solve::normalise::median;
use signpack::import::pose_solve::solve;

fn shared(rel: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data/pose")
        .join(rel);
    if p.exists() {
        Some(p)
    } else {
        println!("skipped: {} not found", p.display());
        None
    }
}

fn pose_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "pose"))
        .collect();
    files.sort();
    files
}

fn rig() -> Rig {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/avatar/mpfb2-body.srav");
    let avatar = signrt::Avatar::decode(&std::fs::read(path).unwrap()).unwrap();
    Rig::new(&avatar.skeleton).unwrap()
}

/// A fresh folder under the system's temporary folder.
fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("signpack-pose-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Issue #12's measure: every shared sample solved onto the avatar and compared with its source
/// frame by frame in the front view (shoulder widths; fingers by their knuckle → end joint
/// direction, degrees). Prints the table docs/recordings.md quotes.
#[test]
fn solved_samples_match_their_source_in_the_front_view() {
    let Some(dir) = shared("") else { return };
    let rig = rig();
    let mut all = FrontViewErrors::default();
    let mut lines = Vec::new();
    let mut files = pose_files(&dir.join("dummy-lexicon"));
    files.extend(pose_files(&dir.join("pose-format")));
    for path in &files {
        let pose = PoseFile::read(path).unwrap();
        let solved = solve(&pose, path, &rig).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(solved.clip.frame_count(), pose.frame_count());
        let bad = limit_violations(&rig, &solved.clip, 1e-6);
        assert!(bad.is_empty(), "{}: {}", path.display(), bad.join("\n"));
        let e = &solved.errors;
        let (w, el, f) = e.medians();
        let floor = median(&mut e.elbow_floor.clone());
        let (ws, es) = e.seen_medians();
        let wh = median(&mut e.hand_wrist.clone());
        lines.push(format!(
            "{:<55} {:>4} frames  wrist {w:.3} (seen {ws:.3}, hand model's {wh:.3})  elbow {el:.3} (seen {es:.3}, \
             proportions alone {floor:.3})  fingers {f:5.1}° ({} finger-frames)",
            path.file_name().unwrap().to_string_lossy(),
            pose.frame_count(),
            e.finger_deg.len(),
        ));
        // The face, where the file has a mesh: finite weights in 0 … 1; how often each moves.
        if let Some(faces) = &solved.clip.face {
            assert_eq!(faces.len(), pose.frame_count());
            assert!(faces
                .iter()
                .flatten()
                .all(|v| v.is_finite() && (0.0..=1.0).contains(v)));
            let moved = |name: &str| {
                let c = signrt::face::face_channel(name).unwrap();
                faces.iter().filter(|w| w[c] > 0.5).count()
            };
            lines.push(format!(
                "    face, frames over 0.5: blink {}/{}, brows up {}, brows down {}, jaw {}",
                moved("eyeBlinkLeft"),
                moved("eyeBlinkRight"),
                moved("browInnerUp"),
                moved("browDownLeft").max(moved("browDownRight")),
                moved("jawOpen"),
            ));
        }
        // Each clip's wrists within the bound on their own, against the wrist the solve
        // aims at: the hand model's where the hand is seen (the body model's wrist is 0.05
        // shoulder widths from it at the median, 0.2 in one file: see docs/recordings.md).
        assert!(wh <= 0.12, "{}: wrist median {wh:.3}", path.display());
        all.extend(e);
    }
    let (w, el, f) = all.medians();
    let floor = median(&mut all.elbow_floor.clone());
    let (ws, es) = all.seen_medians();
    let wh = median(&mut all.hand_wrist.clone());
    println!(
        "{}\nall {} files: wrist {w:.3} (seen {ws:.3}, hand model's {wh:.3}), elbow {el:.3} (seen {es:.3}; proportions \
         alone {floor:.3}), fingers {f:.1}° (medians; \
         {} wrist, {} finger measurements)",
        lines.join("\n"),
        files.len(),
        all.wrist.len(),
        all.finger_deg.len(),
    );
    assert_eq!(files.len(), 13, "the shared samples");
    // Issue #12's bounds: wrist ≤ 0.12 (against either model's wrist), fingers ≤ 25°.
    assert!(w <= 0.12 && wh <= 0.12, "wrist median {w:.3}, {wh:.3}");
    assert!(f <= 25.0, "finger direction median {f:.1}°");
    // The elbow bound. Before the avatar got human proportions (its upper arm 0.228 m,
    // 0.745 of its shoulder width where the signers' are 0.85-1.0) it was not reachable: the
    // proportions alone left 0.119 (how much farther the signer's elbow is from the shoulder
    // than the avatar's upper arm reaches), and the median was 0.183. With the upper arm at
    // Drillis & Contini's 0.186 of the stature (0.310 m) nothing is left to the proportions.
    assert!(el <= 0.15, "elbow median {el:.3} (issue #12: at most 0.15)");
    assert!(
        floor <= 0.01,
        "the avatar's upper arm falls short of the signers' elbows by {floor:.3} (median)"
    );
}

/// What `signpack build` prints and writes for a folder of `.pose` files, and `export` giving
/// each word back frame for frame (the source's frame count and frame time).
#[test]
fn a_folder_of_pose_files_builds_and_exports_frame_for_frame() {
    let Some(dir) = shared("dummy-lexicon") else {
        return;
    };
    let out = temp_dir("folder");
    let archive = out.join("lexicon.sign");
    let run = Command::new(env!("CARGO_BIN_EXE_signpack"))
        .args(["build"])
        .arg(&dir)
        .arg("-o")
        .arg(&archive)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    println!("{stderr}");
    // Progress: one line per word, and how its landmarks were solved.
    for word in ["sgg-essen", "sgg-kinder", "sgg-kleine", "sgg-pizza"] {
        assert!(stderr.contains(&format!("] {word}: ")), "{stderr}");
    }
    assert!(stderr.contains("depth: arms bone lengths"), "{stderr}");
    assert!(stderr.contains("against the source"), "{stderr}");

    let bytes = std::fs::read(&archive).unwrap();
    let a = signrt::format::Archive::open(&bytes).unwrap();
    assert!(
        a.avatar_bytes().unwrap().is_some(),
        "the avatar the clips were solved on"
    );
    let mut clip_bytes = 0;
    let mut seconds = 0.0;
    for path in pose_files(&dir) {
        let pose = PoseFile::read(&path).unwrap();
        let word = path.file_stem().unwrap().to_string_lossy().into_owned();
        let i = a.find_clip(&word).unwrap();
        clip_bytes += a.clips()[i].byte_len();
        seconds += pose.frame_count() as f64 / pose.fps as f64;
        let bvh = out.join(format!("{word}.bvh"));
        let run = Command::new(env!("CARGO_BIN_EXE_signpack"))
            .arg("export")
            .arg(&archive)
            .arg(&word)
            .arg("-o")
            .arg(&bvh)
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let back = signpack::import::bvh::read(&bvh).unwrap();
        assert_eq!(back.frames.len(), pose.frame_count(), "{word}");
        assert!(
            (back.frame_time - 1.0 / pose.fps as f64).abs() < 1e-6,
            "{word}: {}",
            back.frame_time
        );
    }
    println!(
        "imported motion at the default tolerance: {clip_bytes} B of clips for {seconds:.2} s = \
         {:.0} B/s (archive {} B with the avatar)",
        clip_bytes as f64 / seconds,
        bytes.len()
    );
    // Raw: 53 joints × 10 floats × 4 bytes per frame at ~24 fps ≈ 51 kB/s.
    assert!(clip_bytes as f64 / seconds < 2000.0);
    std::fs::remove_dir_all(&out).unwrap();
}

/// `pose = "…"` in a dictionary TOML, with and without a span: without one every frame is kept,
/// with one the span is what the planner plays while the clip keeps every frame.
#[test]
fn a_dictionary_names_pose_files_with_optional_spans() {
    let Some(dir) = shared("dummy-lexicon") else {
        return;
    };
    let out = temp_dir("toml");
    let toml = format!(
        "[words.essen]\npose = {:?}\n\n[words.pizza]\npose = {:?}\nstart = 10\nend = 40\n",
        dir.join("sgg-essen.pose").display().to_string(),
        dir.join("sgg-pizza.pose").display().to_string(),
    );
    std::fs::write(out.join("dict.toml"), toml).unwrap();
    let dict = signpack::dictionary::Dictionary::load(&out.join("dict.toml")).unwrap();
    assert!(dict.entries.iter().all(|e| e.pose));
    assert!(
        dict.avatar.is_some(),
        "the default avatar, as none is named"
    );
    let options = signpack::build::BuildOptions {
        compress: Default::default(),
        progress: false,
        jobs: 0,
    };
    let (bytes, report) = signpack::build::build_archive(&dict, &options).unwrap();
    assert!(report.clips.iter().all(|c| c.max_error_m <= 0.001));
    let a = signrt::format::Archive::open(&bytes).unwrap();
    let essen = &a.clips()[a.find_clip("essen").unwrap()];
    let pizza = &a.clips()[a.find_clip("pizza").unwrap()];
    assert_eq!((essen.frame_count, essen.span), (73, (0, 72)));
    assert_eq!((pizza.frame_count, pizza.span), (53, (10, 40)));
    // The face track went in with the motion: essen is mouthed, its jaw opens and closes.
    let clip = a.decode_clip(a.find_clip("essen").unwrap()).unwrap();
    assert!(clip.has_face());
    let jaw = signrt::face::face_channel("jawOpen").unwrap();
    let mut face = signrt::face::NEUTRAL_FACE;
    let opening: Vec<f32> = (0..73)
        .map(|f| {
            clip.sample_face_frame(f as f32, &mut face);
            face[jaw]
        })
        .collect();
    let most = opening.iter().cloned().fold(0.0, f32::max);
    assert!(
        most > 0.5 && opening[0] < 0.1 && opening[72] < 0.1,
        "{opening:?}"
    );
    // The player signs the words by their glosses, pizza for its span only.
    let mut signer = signrt::signer::Signer::new(&a).unwrap();
    let tp = signer.plan_glossed("essen pizza", 1.0).unwrap();
    let signed: Vec<(&str, f32)> = tp
        .plan
        .items
        .iter()
        .zip(&tp.glosses)
        .filter(|(i, _)| i.kind == signrt::plan::ItemKind::Sign)
        .map(|(i, g)| (g.as_str(), i.clip_to - i.clip_from))
        .collect();
    assert_eq!(signed.len(), 2, "{signed:?}");
    assert_eq!(signed[0].0, "essen");
    assert!((signed[0].1 - 72.0 / 24.0).abs() < 1e-3, "{signed:?}");
    assert!((signed[1].1 - 30.0 / 24.0).abs() < 1e-3, "{signed:?}");

    // A span past the clip's frames is refused, naming the file.
    let toml = format!(
        "[words.pizza]\npose = {:?}\nend = 53\n",
        dir.join("sgg-pizza.pose").display().to_string()
    );
    std::fs::write(out.join("bad.toml"), toml).unwrap();
    let dict = signpack::dictionary::Dictionary::load(&out.join("bad.toml")).unwrap();
    let e = signpack::build::build_archive(&dict, &options)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("sgg-pizza.pose") && e.contains("53 frames"),
        "{e}"
    );
    std::fs::remove_dir_all(&out).unwrap();
}

/// A truncated `.pose` file in a folder: the build fails naming the file and the byte, and
/// leaves no archive behind.
#[test]
fn a_malformed_pose_file_fails_the_build_with_its_name_and_offset() {
    let Some(dir) = shared("dummy-lexicon") else {
        return;
    };
    let out = temp_dir("bad");
    let words = out.join("words");
    std::fs::create_dir_all(&words).unwrap();
    let good = std::fs::read(dir.join("sgg-kinder.pose")).unwrap();
    std::fs::write(words.join("kinder.pose"), &good).unwrap();
    std::fs::write(words.join("broken.pose"), &good[..1000]).unwrap();
    let archive = out.join("x.sign");
    let run = Command::new(env!("CARGO_BIN_EXE_signpack"))
        .arg("build")
        .arg(&words)
        .arg("-o")
        .arg(&archive)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success());
    let line = stderr.lines().last().unwrap();
    assert!(
        line.starts_with("signpack: ") && line.contains("broken.pose: byte "),
        "{stderr}"
    );
    assert!(!archive.exists());
    // The same word twice (a .bvh and a .pose of one stem) is an error too.
    std::fs::write(words.join("kinder.bvh"), "HIERARCHY\n").unwrap();
    std::fs::remove_file(words.join("broken.pose")).unwrap();
    let e = signpack::dictionary::Dictionary::load(&words)
        .unwrap_err()
        .to_string();
    assert!(e.contains("two files for one word"), "{e}");
    std::fs::remove_dir_all(&out).unwrap();
}

/// Issue #23: an arm that a file never shows (its wrist out of the picture in every frame, or its
/// points missing) hangs at rest with the hand relaxed, the summary says which, and the other arm
/// is solved as well as when both are seen; neither wrist seen is an error naming the file. The
/// files are made from a shared sample: the resting hand's wrist at confidence 0 in every frame,
/// and only one arm's points kept (the other's elbow, wrist and hand gone).
#[test]
fn an_arm_never_seen_rests_and_the_other_is_solved_as_before() {
    use signpack::import::pose::mediapipe;
    let Some(path) = shared("dummy-lexicon/sgg-essen.pose") else {
        return;
    };
    let rig = rig();
    let pose = PoseFile::read(&path).unwrap();
    let full = solve(&pose, &path, &rig).unwrap();
    let ix = pose
        .point_indices(mediapipe::BODY, mediapipe::ARM_POINTS)
        .unwrap();
    // The signing hand is the one the hand model sees more often; the other one rests.
    let seen = |s: usize| {
        full.source.hands[s]
            .as_ref()
            .map_or(0, |h| h.present_frames())
    };
    let rest = if seen(1) >= seen(0) { 0 } else { 1 };
    let name = ["left", "right"][rest];
    let hand = [mediapipe::LEFT_HAND, mediapipe::RIGHT_HAND][rest];
    // The hand component's points, in the frame's flat list of every component's points.
    let mut hand_points = Vec::new();
    let mut at = 0;
    for c in &pose.components {
        if c.name == hand {
            hand_points.extend(at..at + c.points.len());
        }
        at += c.points.len();
    }
    let mut wrist_hidden = pose.clone();
    let mut one_arm = pose.clone();
    for f in 0..pose.frame_count() {
        wrist_hidden.frames[f][ix[4 + rest]].confidence = 0.0;
        for &i in [ix[2 + rest], ix[4 + rest]].iter().chain(&hand_points) {
            let l = &mut one_arm.frames[f][i];
            (l.x, l.y, l.z, l.confidence) = (f32::NAN, f32::NAN, f32::NAN, 0.0);
        }
    }
    let idle = rig.idle_rotation();
    let side = [
        signpack::generate::Side::Left,
        signpack::generate::Side::Right,
    ][rest];
    let arm = rig.arm(side);
    let (full_w, full_e, _) = full.errors.medians();
    for (case, pose) in [
        ("wrist at confidence 0", &wrist_hidden),
        ("one arm's points", &one_arm),
    ] {
        let solved = solve(pose, &path, &rig).unwrap_or_else(|e| panic!("{case}: {e}"));
        let summary = solved.summary();
        assert!(
            summary.contains(&format!("the {name} arm is never seen: it rests")),
            "{case}: {summary}"
        );
        assert_eq!(solved.source.unseen_arm, Some(rest));
        for (f, local) in solved.clip.rotations.iter().enumerate() {
            for j in [arm.clavicle, arm.upperarm, arm.lowerarm, arm.hand] {
                assert!(
                    local[j].dot(idle[j]).abs() > 1.0 - 1e-9,
                    "{case}: frame {f}, joint {j} is not at rest"
                );
            }
        }
        // The signing arm, alone in the measure now, within the error the whole solve has.
        let (w, e, fingers) = solved.errors.medians();
        println!("{case}: {summary}");
        println!(
            "  signing arm: wrist {w:.3}, elbow {e:.3} shoulder widths, fingers {fingers:.1}° \
             (both seen: wrist {full_w:.3}, elbow {full_e:.3})"
        );
        assert!(
            w <= full_w.max(0.075) * 1.25 && e <= full_e.max(0.066) * 1.25,
            "{case}"
        );
    }
    let mut neither = wrist_hidden.clone();
    for f in 0..pose.frame_count() {
        neither.frames[f][ix[4 + (1 - rest)]].confidence = 0.0;
    }
    let e = solve(&neither, &path, &rig).unwrap_err().to_string();
    assert!(
        e.contains("sgg-essen.pose") && e.contains("neither wrist"),
        "{e}"
    );
}
