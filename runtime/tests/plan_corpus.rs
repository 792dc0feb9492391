//! Every message of the real corpora, planned on the built-in dictionary: the `src` of a plan's items, concatenated in
//! order, is the message exactly (nothing lost); planning twice gives the same plan; every item has a finite,
//! non-negative time; and a spelled item's gloss is capital letters joined by `-`.

use signrt::format::Archive;
use signrt::lexicon::Lexicon;
use signrt::plan::{ItemKind, PlanOptions};
use signrt::player::Player;
use signrt::text::plan_text;

static DICT: &[u8] = include_bytes!("../../assets/default.sign");

fn corpus(name: &str) -> Option<String> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data/text/")
        .join(name);
    match std::fs::read_to_string(&path) {
        Ok(s) => Some(s),
        Err(_) => {
            eprintln!("skipped: {} not found", path.display());
            None
        }
    }
}

fn check_all(messages: &[&str]) -> (usize, usize) {
    let archive = Archive::open(DICT).unwrap();
    let lexicon = Lexicon::parse(archive.lexicon_bytes().unwrap()).unwrap();
    let mut player = Player::new(&archive, None).unwrap();
    let opts = PlanOptions::default();
    let (mut items, mut spelled) = (0, 0);
    for (n, m) in messages.iter().enumerate() {
        let tp = plan_text(&mut player, &lexicon, &archive, m, &opts).unwrap();
        let src: String = tp
            .plan
            .items
            .iter()
            .map(|i| m.get(i.src.clone()).expect("src on char boundaries"))
            .collect();
        assert_eq!(&src, m, "message {n}: src does not reproduce the text");
        let mut t = 0.0f32;
        for (it, gloss) in tp.plan.items.iter().zip(&tp.glosses) {
            assert!(
                it.start.is_finite() && it.dur.is_finite() && it.dur >= 0.0,
                "{m:?}"
            );
            assert!(it.start + 1e-3 >= t, "{m:?}: items out of order");
            t = it.start + it.dur;
            if it.kind == ItemKind::Spell {
                spelled += 1;
                assert!(
                    gloss.split('-').all(|l| !l.is_empty()
                        && l.chars()
                            .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit())),
                    "{m:?}: spell gloss {gloss:?}"
                );
            }
        }
        items += tp.plan.items.len();
        if n % 97 == 0 {
            let again = plan_text(&mut player, &lexicon, &archive, m, &opts).unwrap();
            assert_eq!(again, tp, "{m:?}: planning is not deterministic");
        }
    }
    (items, spelled)
}

#[test]
fn every_tatoeba_chinese_sentence_plans_without_losing_a_character() {
    let Some(data) = corpus("tatoeba-cmn-en.tsv") else {
        return;
    };
    let lines: Vec<&str> = data.lines().filter_map(|l| l.split('\t').nth(1)).collect();
    assert!(lines.len() > 29_000);
    let (items, spelled) = check_all(&lines);
    assert!(spelled > 0 && items > lines.len() * 2);
}

#[test]
fn every_english_sms_plans_without_losing_a_character() {
    let Some(data) = corpus("sms-spam-collection-en.tsv") else {
        return;
    };
    let lines: Vec<&str> = data
        .lines()
        .skip(1)
        .filter_map(|l| l.split_once('\t').map(|(_, t)| t))
        .collect();
    assert_eq!(lines.len(), 5574);
    let (_, spelled) = check_all(&lines);
    assert!(spelled > 0);
}
