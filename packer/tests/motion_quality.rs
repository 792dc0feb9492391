//! `signpack check` over the committed default archive (issue #10): the motion-quality figures
//! and the targets, printed; sentences from `../shared/data/text` when present.

use std::path::{Path, PathBuf};

use signpack::check::{check, CheckOptions, EntryKind};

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

#[test]
fn the_check_measures_every_entry_of_the_default_archive() {
    let bytes = std::fs::read(repo().join("assets/default.sign")).unwrap();
    let options = CheckOptions {
        source: Some(repo().join("assets/default.toml")),
        sentences: shared("text/tatoeba-cmn-en.tsv").into_iter().collect(),
        column: Some(2),
        max_sentences: Some(1500),
        ..CheckOptions::default()
    };
    let c = check(&bytes, &options).unwrap();
    println!("{}", c.to_table());
    let archive = signrt::format::Archive::open(&bytes).unwrap();
    assert_eq!(c.entries.len(), archive.clips().len());
    let letters = c
        .entries
        .iter()
        .filter(|e| e.kind != EntryKind::Word)
        .count();
    assert_eq!(letters, 30 + 11, "the manual alphabet and 0–10");
    // Every described entry is measured at both holds, and every hand has a finite error.
    let holds = c.holds.as_ref().unwrap();
    assert!(holds.entries_measured >= 570, "{}", holds.entries_measured);
    for e in &c.entries {
        assert!(e.elbow_rise_median.is_finite() && e.upper_arm_rise_max <= 1.0 + 1e-9);
        assert!(e.holds.iter().all(|h| h.orientation_deg.is_finite()));
    }
    // A hanging elbow on this skeleton: minus the upper arm's length in shoulder widths.
    assert!((c.upper_arm_per_shoulder_width - 0.68).abs() < 0.01);
    for s in &c.sentences {
        assert_eq!(s.messages, 1500);
        assert!(s.frames > 0 && s.seconds_per_han.is_some());
    }
}
