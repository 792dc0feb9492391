//! A folder of recordings in one command (issue #23): an index maps a dataset's own file names to
//! words, several recordings of a word become one entry (the steadiest, or the one `--signer`
//! names), videos are turned into landmarks by `video_to_pose` and cached beside them, and a
//! missing tool is an error that says how to install it. The landmark files are the shared
//! samples (`../shared/data/pose/dummy-lexicon`, copied into a temporary folder under new
//! names); the video tool is a stand-in script that writes one of them, so the test needs no
//! Python (the real tool runs in `pose_recipe.rs` where it is installed).

use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_signpack");

fn sample(name: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data/pose/dummy-lexicon")
        .join(name);
    if p.exists() {
        Some(p)
    } else {
        println!("skipped: {} not found", p.display());
        None
    }
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("signpack-rec-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn build(dir: &Path, extra: &[&str], env: &[(&str, &Path)]) -> (bool, String, PathBuf) {
    let out = dir.with_extension("sign");
    let mut c = Command::new(BIN);
    c.arg("build").arg(dir).arg("-o").arg(&out).args(extra);
    for (k, v) in env {
        c.env(k, v);
    }
    let o = c.output().unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        out,
    )
}

fn glosses(archive: &Path) -> Vec<String> {
    let bytes = std::fs::read(archive).unwrap();
    let a = signrt::format::Archive::open(&bytes).unwrap();
    let mut g: Vec<String> = a.clips().iter().map(|c| c.gloss.clone()).collect();
    g.sort();
    g
}

#[test]
fn an_index_names_the_words_and_the_steadiest_take_is_chosen() {
    let (Some(essen), Some(kinder), Some(pizza)) = (
        sample("sgg-essen.pose"),
        sample("sgg-kinder.pose"),
        sample("sgg-pizza.pose"),
    ) else {
        return;
    };
    let dir = temp_dir("index");
    // A dataset named by ids: two signers' takes of one word, a second word, a side view, and
    // a file the index does not name.
    for (from, to) in [
        (&essen, "0001.pose"),
        (&kinder, "0002.pose"),
        (&pizza, "0003.pose"),
        (&pizza, "0004.pose"),
        (&pizza, "stray.pose"),
    ] {
        std::fs::copy(from, dir.join(to)).unwrap();
    }
    let index = dir.join("index.csv");
    std::fs::write(
        &index,
        "file,word,signer,view\n0001,essen,A,front\n0002,essen,B,front\n0003,pizza,A,front\n\
         0004,pizza,A,left\n",
    )
    .unwrap();
    let ix = ["--index", index.to_str().unwrap()];
    let (ok, err, out) = build(&dir, &ix, &[]);
    assert!(ok, "{err}");
    assert_eq!(glosses(&out), ["essen", "pizza"], "{err}");
    assert!(
        err.contains("stray.pose: not in the index, left out"),
        "{err}"
    );
    assert!(
        err.contains("0004.pose: a side view (left), not used yet"),
        "{err}"
    );
    // Recordings, not descriptions: stats counts them so, and the review page's note says so.
    let stats = Command::new(BIN).arg("stats").arg(&out).output().unwrap();
    let table = String::from_utf8_lossy(&stats.stdout);
    assert!(
        table.contains("entries: 2 captured or recorded, 0 generated from descriptions"),
        "{table}"
    );
    let bytes = std::fs::read(&out).unwrap();
    let archive = signrt::format::Archive::open(&bytes).unwrap();
    let notes = archive.notes().unwrap().expect("notes");
    for i in 0..notes.len() {
        let n = notes.get(i).unwrap();
        assert!(
            n.source.starts_with("recording of a signer ("),
            "{}",
            n.source
        );
    }
    // The steadiest of the two takes, by the measure the report states.
    let steady = |p: &Path| {
        signpack::recordings::steadiness(&signpack::import::pose::PoseFile::read(p).unwrap())
    };
    let (a, b) = (
        steady(&dir.join("0001.pose")),
        steady(&dir.join("0002.pose")),
    );
    let want = if (b.lost_hand_frames, b.jitter) < (a.lost_hand_frames, a.jitter) {
        "0002.pose"
    } else {
        "0001.pose"
    };
    let line = err
        .lines()
        .find(|l| l.starts_with("essen: "))
        .unwrap_or_else(|| panic!("no choice reported: {err}"));
    assert!(
        line.contains(want) && line.contains("of 2 recordings, the steadiest"),
        "{line}"
    );
    println!("{line}");
    // --signer takes the other one, by name or by number.
    let other = if want == "0001.pose" {
        ("B", "2", "0002.pose")
    } else {
        ("A", "1", "0001.pose")
    };
    for pick in [other.0, other.1] {
        let (ok, err, _) = build(&dir, &[ix[0], ix[1], "--signer", pick], &[]);
        assert!(ok, "{err}");
        let line = err.lines().find(|l| l.starts_with("essen: ")).unwrap();
        assert!(
            line.contains(other.2) && line.contains("(--signer)"),
            "{pick}: {line}"
        );
    }
    // A bad index is an error naming its line.
    std::fs::write(&index, "file,word,view\n0001,essen,top\n").unwrap();
    let (ok, err, _) = build(&dir, &ix, &[]);
    assert!(
        !ok && err.contains("index.csv:2") && err.contains("top"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn videos_become_landmarks_once_and_a_missing_tool_says_how_to_install_it() {
    let Some(essen) = sample("sgg-essen.pose") else {
        return;
    };
    let dir = temp_dir("video");
    let words = dir.join("words");
    std::fs::create_dir_all(&words).unwrap();
    let video = words.join("wave.mp4");
    std::fs::write(&video, b"not really a video").unwrap();
    // The stand-in for video_to_pose: `-i IN --format mediapipe -o OUT`, writes a sample, logs.
    let log = dir.join("calls.log");
    let tool = dir.join("video_to_pose");
    std::fs::write(
        &tool,
        format!(
            "#!/bin/sh\nwhile [ $# -gt 0 ]; do case \"$1\" in -o) out=\"$2\"; shift;; esac; shift; done\n\
             echo call >> '{}'\ncp '{}' \"$out\"\n",
            log.display(),
            essen.display()
        ),
    )
    .unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&tool, std::fs::Permissions::from_mode(0o755)).unwrap();
    let calls = || std::fs::read_to_string(&log).map_or(0, |s| s.lines().count());
    let env = [("VIDEO_TO_POSE", tool.as_path())];
    let (ok, err, out) = build(&words, &[], &env);
    assert!(ok, "{err}");
    assert_eq!(glosses(&out), ["wave"]);
    assert!(
        err.contains("wave.mp4: video_to_pose"),
        "progress per file: {err}"
    );
    assert!(
        words.join("wave.mp4.pose").exists(),
        "cached beside the video"
    );
    assert_eq!(calls(), 1);
    // Unchanged video: the cache is used.
    let (ok, err, _) = build(&words, &[], &env);
    assert!(ok && err.contains("landmarks cached"), "{err}");
    assert_eq!(calls(), 1);
    // A newer video is read again.
    let f = std::fs::File::options().write(true).open(&video).unwrap();
    f.set_modified(std::time::SystemTime::now() + std::time::Duration::from_secs(5))
        .unwrap();
    drop(f);
    let (ok, err, _) = build(&words, &[], &env);
    assert!(ok, "{err}");
    assert_eq!(calls(), 2);
    // Without the tool (and no cache): an error naming the video and the install line.
    std::fs::remove_file(words.join("wave.mp4.pose")).unwrap();
    let (ok, err, _) = build(
        &words,
        &[],
        &[("VIDEO_TO_POSE", Path::new("/nonexistent/video_to_pose"))],
    );
    assert!(!ok, "{err}");
    assert!(
        err.contains("wave.mp4") && err.contains("pip install pose-format"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
