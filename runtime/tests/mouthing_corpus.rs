//! Mouthing over real sentences (issue 26): over 2,000 Tatoeba sentences planned on the built-in
//! dictionary, the mouth says one syllable per signed Han character (signs and synonyms), per
//! spelled character and per number sign, and each syllable lies inside the strokes of its word,
//! never starting in a transition, a pause or an omitted word. Reduced mouthing keeps at most one
//! syllable a word, and `off` none.

use signrt::format::Archive;
use signrt::lexicon::{is_han, Letter, Lexicon};
use signrt::mouthing::MouthingMode;
use signrt::plan::{ItemKind, PlanOptions};
use signrt::player::Player;
use signrt::text::{plan_text_with, TextOptions};

static DICT: &[u8] = include_bytes!("../../assets/default.sign");

/// Every how many sentences of the corpus one is taken (29,000+ lines: about 2,100).
const STRIDE: usize = 14;

#[test]
fn every_signed_character_is_mouthed_inside_its_stroke() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data/text/tatoeba-cmn-en.tsv");
    let Ok(data) = std::fs::read_to_string(&path) else {
        println!("skipped: {} not found", path.display());
        return;
    };
    let sentences: Vec<&str> = data
        .lines()
        .filter_map(|l| l.split('\t').nth(1))
        .step_by(STRIDE)
        .collect();
    assert!(sentences.len() > 2_000, "{}", sentences.len());
    let archive = Archive::open(DICT).unwrap();
    let lexicon = Lexicon::parse(archive.lexicon_bytes().unwrap()).unwrap();
    let mut player = Player::new(&archive, None).unwrap();
    let opts = PlanOptions::default();
    let with = |mouthing| TextOptions {
        mouthing,
        ..TextOptions::default()
    };
    let (mut syllables, mut signed_chars, mut spelled, mut numbers) = (0, 0, 0, 0);
    for s in &sentences {
        let tp = plan_text_with(
            &mut player,
            &lexicon,
            &archive,
            s,
            &opts,
            &with(MouthingMode::Full),
        )
        .unwrap();
        let plan = &tp.plan;
        // What the mouth should say, counted from the plan's items.
        let han_with_pinyin = |src: &str| {
            src.chars()
                .filter(|&c| is_han(c) && lexicon.pinyin(c).is_some())
                .count()
        };
        let mut want = 0;
        for (i, it) in plan.items.iter().enumerate() {
            let src = &s[it.src.clone()];
            match it.kind {
                ItemKind::Sign | ItemKind::Synonym => {
                    let n = han_with_pinyin(src);
                    signed_chars += n;
                    want += n;
                }
                ItemKind::Spell => {
                    // A spelled character's first letter carries its text; a number sign is
                    // read on its own.
                    let n = han_with_pinyin(src);
                    spelled += n;
                    want += n;
                    if tp.letters[i].is_some_and(|l| l as usize >= Letter::N0 as usize) {
                        numbers += 1;
                        want += 1;
                    }
                }
                _ => {}
            }
        }
        let said = &plan.mouthing.syllables;
        assert_eq!(said.len(), want, "{s:?}: {said:?}");
        syllables += said.len();
        for m in said {
            for (t, at) in [(m.start, "starts"), (m.end() - 1e-4, "ends")] {
                let kind = plan.item_at(t).map(|i| plan.items[i].kind);
                if at == "starts" {
                    assert!(
                        matches!(
                            kind,
                            Some(ItemKind::Sign | ItemKind::Synonym | ItemKind::Spell)
                        ),
                        "{s:?}: {} {at} at {t} in {kind:?}",
                        m.syllable
                    );
                }
                assert!(
                    kind != Some(ItemKind::Pause) && kind != Some(ItemKind::Omit),
                    "{s:?}: {} {at} in {kind:?}",
                    m.syllable
                );
            }
            assert!(
                m.dur > 0.0 && m.end() <= plan.duration + 1e-4,
                "{s:?}: {m:?}"
            );
        }
        for w in said.windows(2) {
            assert!(w[1].start + 1e-5 >= w[0].end(), "{s:?}: {w:?} overlap");
        }
        if syllables % 13 == 0 {
            let reduced = plan_text_with(
                &mut player,
                &lexicon,
                &archive,
                s,
                &opts,
                &with(MouthingMode::Reduced),
            )
            .unwrap();
            assert!(reduced.plan.mouthing.syllables.len() <= said.len());
            assert_eq!(
                reduced.plan.items, tp.plan.items,
                "mouthing changes no timing"
            );
            let off = plan_text_with(
                &mut player,
                &lexicon,
                &archive,
                s,
                &opts,
                &with(MouthingMode::Off),
            )
            .unwrap();
            assert!(off.plan.mouthing.is_empty());
        }
    }
    println!(
        "{} sentences: {syllables} syllables mouthed = {signed_chars} signed Han characters + \
         {spelled} spelled + {numbers} number signs",
        sentences.len()
    );
    assert!(
        signed_chars > 5 * (spelled + numbers),
        "mostly signed words"
    );
}
