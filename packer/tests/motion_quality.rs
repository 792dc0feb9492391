//! `signpack check` over the committed default archive (issue #10): the motion-quality figures
//! and the targets, printed and held. Sentences and real signers come from
//! `../shared/data` when it is there (the test says `skipped: …` for what is missing).
//!
//! Every target the archive meets is held as the issue sets it. A target it did not meet would
//! be listed in `NOT_REACHED`, held where the posture-first generator stands so it cannot get
//! worse unnoticed, with why (README, "Motion quality"); today every target is met.

use std::path::{Path, PathBuf};

use signpack::check::{check, CheckOptions, EntryKind, REAL_UPPER_ARM_PER_SHOULDER_WIDTH};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn shared(rel: &str) -> Option<PathBuf> {
    let p = repo().join("../shared/data").join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipped: {} not found", p.display());
        None
    }
}

/// The targets this archive does not reach, and the bound each is held to instead:
/// (a part of the target's name, the bound, why). Since the upright hands in the neutral space
/// and the last descriptions, none: every target is held at the issue's own bound.
const NOT_REACHED: [(&str, f64, &str); 0] = [];

#[test]
fn the_default_archive_meets_the_motion_targets() {
    let bytes = std::fs::read(repo().join("assets/default.sign")).unwrap();
    let corpora: Vec<PathBuf> = ["text/tatoeba-cmn-en.tsv", "text/sms-spam-collection-en.tsv"]
        .iter()
        .filter_map(|c| shared(c))
        .collect();
    let real_pose: Vec<PathBuf> = [
        "pose/dummy-lexicon",
        "pose/pose-format/mediapipe.pose",
        "pose/pose-format/mediapipe_long.pose",
        "pose/pose-format/viewer-example.pose",
    ]
    .iter()
    .filter_map(|c| shared(c))
    .collect();
    let options = CheckOptions {
        source: Some(repo().join("assets/default.toml")),
        sentences: corpora.clone(),
        column: Some(2),
        header: true,
        max_sentences: Some(2000),
        real_pose: real_pose.clone(),
        reference: None,
    };
    let c = check(&bytes, &options).unwrap();
    println!("{}", c.to_table());

    // Every entry measured, at both holds.
    let archive = signrt::format::Archive::open(&bytes).unwrap();
    assert_eq!(c.entries.len(), archive.clips().len());
    let letters = c
        .entries
        .iter()
        .filter(|e| e.kind != EntryKind::Word)
        .count();
    assert_eq!(letters, 30 + 11, "the manual alphabet and 0–10");
    assert!(c.holds.as_ref().unwrap().entries_measured >= 570);
    // A hanging elbow on this skeleton: minus the upper arm's length in shoulder widths (the
    // avatar's upper arm is 0.31 m, 0.186 of its stature, against shoulders 0.335 m apart).
    assert!((c.upper_arm_per_shoulder_width - 0.92).abs() < 0.01);
    for s in &c.sentences {
        assert_eq!(s.messages, 2000);
    }

    // The real signers' proportion the targets are converted with is the samples' own.
    if real_pose.len() == 4 {
        let r = c.real_total.as_ref().unwrap();
        assert_eq!(r.files, 7);
        assert!(
            (r.upper_arm_per_shoulder_width_median - REAL_UPPER_ARM_PER_SHOULDER_WIDTH).abs()
                < 0.02,
            "{}",
            r.upper_arm_per_shoulder_width_median
        );
        // Signing arms below the shoulder; the avatar's letters at least as low.
        assert_eq!(r.frames_elbow_above_shoulder, 0);
        let letters = c
            .groups
            .iter()
            .find(|g| g.group == "letters and digits")
            .unwrap();
        assert!(letters.upper_arm_rise_median <= r.upper_arm_rise_median);
    }

    let mut failures = Vec::new();
    for t in &c.targets {
        match NOT_REACHED
            .iter()
            .find(|(name, _, _)| t.name.contains(name))
        {
            Some((_, bound, why)) => {
                let holds = if t.relation == "<=" {
                    t.value <= *bound
                } else {
                    t.value >= *bound
                };
                if !holds {
                    failures.push(format!(
                        "{}: {:.3}, worse than the {} {bound} it is held to ({why})",
                        t.name, t.value, t.relation
                    ));
                }
            }
            None if !t.met => failures.push(format!(
                "{}: {:.3}, the issue's bound is {} {}",
                t.name, t.value, t.relation, t.bound
            )),
            None => {}
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The sentence targets were really there to hold, when the corpora are.
    if corpora.len() == 2 {
        assert!(c
            .targets
            .iter()
            .any(|t| t.name.contains("per Han character")));
        assert!(c.targets.iter().any(|t| t
            .name
            .contains("sms-spam-collection-en.tsv: seconds per spelled letter")));
    }
}
