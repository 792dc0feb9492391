//! Review verdicts from a `review.toml` named by the dictionary, through `signpack build`, into the
//! archive's lexicon; counted by `signpack stats`; and a word judged wrong spelled when asked.

use std::path::{Path, PathBuf};

use signpack::build::{build, BuildOptions};
use signpack::compress::CompressOptions;
use signpack::stats::{stats, StatsOptions};
use signrt::format::Archive;
use signrt::lexicon::{Lexicon, Verdict};
use signrt::plan::PlanOptions;
use signrt::player::Player;
use signrt::review::{Review, ReviewFile};
use signrt::text::{plan_text_with, TextOptions};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("signrt-review-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const SIGNS: &str = r#"
[signs."N"]
source = "test letter"
handshape = "finger23"
location = "neutral"
palm = "in"
direction = "down"
duration = 0.4

[signs."I"]
source = "test letter"
handshape = "finger5"
location = "neutral"
palm = "left"
direction = "up"
duration = 0.4

[signs."你"]
source = "test word"
handshape = "finger2"
location = "neutral"
palm = "down"
direction = "out"
movement = "straight out small"
duration = 0.5

[signs."我"]
source = "test word"
handshape = "finger2"
location = "chest touch"
palm = "left"
direction = "in"
contact = "index"
duration = 0.5
"#;

fn review(verdict: Verdict, comment: &str) -> Review {
    Review {
        verdict,
        comment: comment.into(),
        reviewer: "test".into(),
        date: "2026-05-20".into(),
    }
}

#[test]
fn verdicts_flow_from_the_review_file_into_the_archive_and_the_planner() {
    let dir = scratch("build");
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    std::fs::write(dir.join("signs.toml"), SIGNS).unwrap();
    let mut file = ReviewFile::default();
    file.reviews.insert(
        "你".into(),
        review(Verdict::Wrong, "index should point at the person"),
    );
    file.reviews.insert("N".into(), review(Verdict::Right, ""));
    file.reviews
        .insert("I".into(), review(Verdict::Unsure, "regional variant?"));
    file.reviews
        .insert("不在".into(), review(Verdict::Right, "no such word"));
    std::fs::write(dir.join("review.toml"), file.to_toml()).unwrap();
    std::fs::write(
        dir.join("dict.toml"),
        format!(
            "avatar = {:?}\nsigns = \"signs.toml\"\nreview = \"review.toml\"\n",
            assets.join("avatar/mpfb2-body.srav").display().to_string()
        ),
    )
    .unwrap();
    let out = dir.join("test.sign");
    let options = BuildOptions {
        compress: CompressOptions::default(),
        progress: false,
        jobs: 0,
    };
    let report = build(&dir.join("dict.toml"), &out, &options).unwrap();
    assert_eq!(report.reviewed, (1, 1, 1));
    assert_eq!(report.unmatched_reviews, ["不在"]);

    let bytes = std::fs::read(&out).unwrap();
    let archive = Archive::open(&bytes).unwrap();
    let lexicon = Lexicon::parse(archive.lexicon_bytes().unwrap()).unwrap();
    let verdict = |g: &str| lexicon.verdict(archive.find_clip(g).unwrap() as u32);
    assert_eq!(verdict("你"), Some(Verdict::Wrong));
    assert_eq!(verdict("N"), Some(Verdict::Right));
    assert_eq!(verdict("I"), Some(Verdict::Unsure));
    assert_eq!(verdict("我"), None);
    let notes = archive.notes().unwrap().expect("the packer writes notes");
    let note = notes.get(archive.find_clip("我").unwrap()).unwrap();
    assert_eq!(note.source, "test word");
    assert_eq!(
        note.description,
        "finger2 at chest touch (index tip), palm left, fingers in, held; 0.5 s"
    );

    let s = stats(&bytes, &StatsOptions { source: None }).unwrap();
    let r = &s.total.review;
    assert_eq!(
        (r.signs, r.reviewed, r.right, r.wrong, r.unsure),
        (4, 3, 1, 1, 1)
    );
    assert!(s.to_table().contains("review: 3 of 4 signs reviewed"));
    assert!(s.to_json().contains("\"wrong\": 1"));

    // 你 judged wrong: signed by default, spelled N-I when asked.
    let mut player = Player::new(&archive, None).unwrap();
    let mut plan = |spell_rejected| {
        plan_text_with(
            &mut player,
            &lexicon,
            &archive,
            "你我",
            &PlanOptions::default(),
            &TextOptions {
                spell_rejected,
                ..TextOptions::default()
            },
        )
        .unwrap()
        .glosses
    };
    let signed = plan(false);
    assert!(signed.contains(&"你".to_string()), "{signed:?}");
    let spelled = plan(true);
    assert!(!spelled.contains(&"你".to_string()), "{spelled:?}");
    assert!(spelled.contains(&"N-I".to_string()), "{spelled:?}");
    assert!(spelled.contains(&"我".to_string()), "{spelled:?}");

    // A review file with a bad verdict stops the build, naming the file and the gloss.
    std::fs::write(
        dir.join("review.toml"),
        "[review.\"你\"]\nverdict = \"ok\"\n",
    )
    .unwrap();
    let e = build(&dir.join("dict.toml"), &out, &options)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("review.toml")
            && e.contains("\"你\"")
            && e.contains("not right, wrong or unsure"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
