//! Text → plan: the adapter from the lexicon's segmentation ([`Lexicon::segment`]) to the
//! planner's input ([`PlanInput`]), and display glosses for the planned items.
//!
//! # Mapping
//! | segment | plan input |
//! |---|---|
//! | `Sign` | `Sign` with the word's sign id as clip; `Skip` when the word has no sign or its id is not a clip of the archive |
//! | `Synonym` | `Sign` (kind `Synonym`) with the base word's sign id; `Skip` as above |
//! | `Spell` | `Spell`, each letter's clip from [`Lexicon::letter_sign`] (`None` when absent or not a clip) |
//! | `Omit` | `Omit` |
//! | `Pause` | `Pause` (`long` for full stops, exclamation and question marks) |
//! | `Space` | folded into the `src` of the input before it (or, at the start, the one after it); a text of spaces only is one `Skip` |
//! | `Skip` | `Skip` |
//!
//! With [`TextOptions::spell_rejected`], a `Sign` or `Synonym` whose sign reviewers judged wrong
//! ([`Lexicon::verdict`]) is spelled instead, as [`Lexicon::spell`] spells it (each Han character
//! by its pinyin, Latin words by their letters).
//!
//! The segmenter's ranges cover the text exactly and the planner keeps every input's range
//! (transitions and later letters get empty ranges), so the `src` ranges of a plan's items,
//! concatenated in order, reproduce the input text.
//!
//! # Glosses
//! Sign and synonym items show the archive's clip gloss; fingerspelled letters the whole word's
//! letters joined by `-` (`张` → `ZH-A-NG`) with [`TextPlan::letters`] naming the letter each item
//! shows; pauses `,`, `.` or `?`; omitted and skipped items their source text (trimmed; a letter
//! the dictionary lacks shows the word's spelling); transitions `FROM→TO`.
//!
//! # Non-manual markers
//! The plan's `nonmanual` spans come from the words of the text and the planned times
//! ([`crate::grammar::grammar_spans`]): questions, negation, affirmation.

use std::ops::Range;

use crate::format::Archive;
use crate::lexicon::{Letter, Lexicon, Overflow, Segment, Strength, Unit, Verdict};
use crate::mouthing::{MouthWord, Mouthing, MouthingMode};
use crate::plan::{plan, ClipSource, ItemKind, Plan, PlanError, PlanInput, PlanOptions, SignKind};

#[derive(Debug, thiserror::Error)]
pub enum TextError {
    #[error(transparent)]
    Segment(#[from] Overflow),
    #[error(transparent)]
    Plan(#[from] PlanError),
}

/// Choices of the text → plan adapter, beyond the planner's own [`PlanOptions`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TextOptions {
    /// Spell a word whose sign reviewers judged wrong instead of signing it.
    pub spell_rejected: bool,
    /// How much the mouth says of the signed words ([`crate::mouthing`]; full by default).
    pub mouthing: MouthingMode,
}

/// What the display needs of an input beyond the [`PlanInput`].
#[derive(Clone, Debug, PartialEq)]
enum Meta {
    None,
    Spell(Vec<Letter>),
    Pause(&'static str),
}

/// A plan with a display gloss per item.
#[derive(Clone, Debug, PartialEq)]
pub struct TextPlan {
    pub plan: Plan,
    /// One per item of `plan.items`.
    pub glosses: Vec<String>,
    /// One per item: the letter a fingerspelling item (kind `Spell`, or `Skip` for a letter the
    /// dictionary lacks) shows; `None` for every other item.
    pub letters: Vec<Option<Letter>>,
}

/// Segments `text` and appends the planner's inputs to `out` (see the module docs).
pub fn plan_inputs(
    lexicon: &Lexicon,
    archive: &Archive,
    text: &str,
    out: &mut Vec<PlanInput>,
) -> Result<(), TextError> {
    inputs_with_meta(
        lexicon,
        archive,
        text,
        &TextOptions::default(),
        out,
        &mut Vec::new(),
    )
}

/// [`plan_inputs`] with [`TextOptions`].
pub fn plan_inputs_with(
    lexicon: &Lexicon,
    archive: &Archive,
    text: &str,
    text_options: &TextOptions,
    out: &mut Vec<PlanInput>,
) -> Result<(), TextError> {
    inputs_with_meta(lexicon, archive, text, text_options, out, &mut Vec::new())
}

/// The segments of `text`, with rejected words spelled when `text_options` asks for it.
fn segments(
    lexicon: &Lexicon,
    text: &str,
    text_options: &TextOptions,
) -> Result<Vec<Segment>, TextError> {
    let mut segments: Vec<Segment> = Vec::new();
    lexicon.segment(text, &mut segments)?;
    if !text_options.spell_rejected {
        return Ok(segments);
    }
    let rejected = |word| {
        lexicon
            .word(word)
            .and_then(|w| w.sign)
            .is_some_and(|s| lexicon.verdict(s) == Some(Verdict::Wrong))
    };
    let mut out = Vec::with_capacity(segments.len());
    for seg in segments {
        match seg.unit {
            Unit::Sign { word } | Unit::Synonym { base: word, .. } if rejected(word) => {
                let src = seg.src.clone();
                lexicon.spell(text.get(src.clone()).unwrap_or(""), src.start, &mut out)?;
            }
            _ => out.push(seg),
        }
    }
    Ok(out)
}

fn inputs_with_meta(
    lexicon: &Lexicon,
    archive: &Archive,
    text: &str,
    text_options: &TextOptions,
    out: &mut Vec<PlanInput>,
    meta: &mut Vec<Meta>,
) -> Result<(), TextError> {
    let segments = segments(lexicon, text, text_options)?;
    let count = archive.clips().len();
    let clip_of = |sign: Option<u32>| sign.map(|s| s as usize).filter(|&c| c < count);
    let first = out.len();
    // Spaces before the first input of this text, given to it when it comes.
    let mut pending: Option<Range<usize>> = None;
    for seg in segments {
        let src = seg.src.clone();
        let (input, m) = match seg.unit {
            Unit::Sign { word } => {
                let sign = lexicon.word(word).and_then(|w| w.sign);
                match clip_of(sign) {
                    Some(clip) => (
                        PlanInput::Sign {
                            clip,
                            src,
                            kind: SignKind::Sign,
                        },
                        Meta::None,
                    ),
                    None => (PlanInput::Skip { src }, Meta::None),
                }
            }
            Unit::Synonym { base, .. } => {
                let sign = lexicon.word(base).and_then(|w| w.sign);
                match clip_of(sign) {
                    Some(clip) => (
                        PlanInput::Sign {
                            clip,
                            src,
                            kind: SignKind::Synonym,
                        },
                        Meta::None,
                    ),
                    None => (PlanInput::Skip { src }, Meta::None),
                }
            }
            Unit::Spell { letters } => {
                let ls: Vec<Letter> = letters.as_slice().to_vec();
                let clips = ls
                    .iter()
                    .map(|&l| clip_of(lexicon.letter_sign(l)))
                    .collect();
                (
                    PlanInput::Spell {
                        letters: clips,
                        src,
                    },
                    Meta::Spell(ls),
                )
            }
            Unit::Omit { .. } => (PlanInput::Omit { src }, Meta::None),
            Unit::Pause { strength, question } => (
                PlanInput::Pause {
                    long: strength == Strength::Long,
                    question,
                    src,
                },
                Meta::Pause(if question {
                    "?"
                } else if strength == Strength::Long {
                    "."
                } else {
                    ","
                }),
            ),
            Unit::Skip => (PlanInput::Skip { src }, Meta::None),
            Unit::Space => {
                if out.len() > first {
                    extend_end(out.last_mut().expect("not empty"), src.end);
                } else {
                    let p = pending.get_or_insert(src.clone());
                    p.end = src.end;
                }
                continue;
            }
        };
        let mut input = input;
        if let Some(p) = pending.take() {
            set_start(&mut input, p.start);
        }
        out.push(input);
        meta.push(m);
    }
    if let Some(p) = pending {
        out.push(PlanInput::Skip { src: p });
        meta.push(Meta::None);
    }
    Ok(())
}

fn src_mut(input: &mut PlanInput) -> &mut Range<usize> {
    match input {
        PlanInput::Sign { src, .. }
        | PlanInput::Spell { src, .. }
        | PlanInput::Pause { src, .. }
        | PlanInput::Omit { src }
        | PlanInput::Skip { src } => src,
    }
}

fn extend_end(input: &mut PlanInput, end: usize) {
    src_mut(input).end = end;
}

fn set_start(input: &mut PlanInput, start: usize) {
    src_mut(input).start = start;
}

/// Segments and plans `text` over `source` (a [`crate::player::Player`] of `archive`), with a
/// display gloss per item.
pub fn plan_text<S: ClipSource>(
    source: &mut S,
    lexicon: &Lexicon,
    archive: &Archive,
    text: &str,
    options: &PlanOptions,
) -> Result<TextPlan, TextError> {
    plan_text_with(
        source,
        lexicon,
        archive,
        text,
        options,
        &TextOptions::default(),
    )
}

/// [`plan_text`] with [`TextOptions`] (e.g. spelling words whose sign was judged wrong).
pub fn plan_text_with<S: ClipSource>(
    source: &mut S,
    lexicon: &Lexicon,
    archive: &Archive,
    text: &str,
    options: &PlanOptions,
    text_options: &TextOptions,
) -> Result<TextPlan, TextError> {
    let mut inputs = Vec::new();
    let mut meta = Vec::new();
    inputs_with_meta(lexicon, archive, text, text_options, &mut inputs, &mut meta)?;
    let mut plan = plan(source, &inputs, options)?;
    let (glosses, letters, item_input) = glosses(archive, text, &inputs, &meta, &plan);
    plan.nonmanual = crate::grammar::grammar_spans(text, &inputs, &plan, &item_input);
    if text_options.mouthing != MouthingMode::Off {
        let words = mouth_words(lexicon, text, &inputs, &meta, &plan, &item_input);
        plan.mouthing = Mouthing::build(&words, text_options.mouthing);
    }
    Ok(TextPlan {
        plan,
        glosses,
        letters,
    })
}

/// The reading of each number sign, 0 … 10 (`Letter::N0` …), as the mouth says it.
const NUMBER_READINGS: [&str; 11] = [
    "ling", "yi", "er", "san", "si", "wu", "liu", "qi", "ba", "jiu", "shi",
];

/// The words the mouth says, in plan order, with the stroke times of their items: a sign's Han
/// characters over its sign, a spelled character's syllable over its letters, each number sign's
/// reading over its own letter (see [`crate::mouthing`]). Latin words, omitted words, pauses and
/// skipped text are not mouthed.
fn mouth_words(
    lexicon: &Lexicon,
    text: &str,
    inputs: &[PlanInput],
    meta: &[Meta],
    plan: &Plan,
    item_input: &[Option<usize>],
) -> Vec<MouthWord> {
    // Each input's own items, in order (transitions belong to none).
    let mut per_input: Vec<Vec<usize>> = vec![Vec::new(); inputs.len()];
    for (k, input) in item_input.iter().enumerate() {
        if let Some(items) = input.and_then(|i| per_input.get_mut(i)) {
            items.push(k);
        }
    }
    let mut words = Vec::new();
    for (i, own) in per_input.iter().enumerate() {
        let src = src_text(text, inputs[i].src());
        let han: Vec<(char, String)> = src
            .chars()
            .filter(|&c| crate::lexicon::is_han(c))
            .filter_map(|c| lexicon.pinyin(c).map(|p| (c, p.to_string())))
            .collect();
        let span = |items: &[usize]| match (items.first(), items.last()) {
            (Some(&a), Some(&b)) => Some((plan.items[a].start, plan.items[b].end())),
            _ => None,
        };
        match (&inputs[i], &meta[i]) {
            (PlanInput::Sign { .. }, _) | (PlanInput::Spell { .. }, _) if !han.is_empty() => {
                if let Some(window) = span(own) {
                    words.push(MouthWord {
                        chars: han.iter().map(|h| h.0).collect(),
                        syllables: han.into_iter().map(|h| h.1).collect(),
                        windows: vec![window],
                    });
                }
            }
            (PlanInput::Spell { .. }, Meta::Spell(letters)) => {
                let mut word = MouthWord {
                    chars: Vec::new(),
                    syllables: Vec::new(),
                    windows: Vec::new(),
                };
                for (letter, &item) in letters.iter().zip(own) {
                    let number = (*letter as usize).checked_sub(Letter::N0 as usize);
                    if let Some(reading) = number.and_then(|d| NUMBER_READINGS.get(d)) {
                        word.syllables.push(reading.to_string());
                        let it = &plan.items[item];
                        word.windows.push((it.start, it.end()));
                    }
                }
                if !word.syllables.is_empty() {
                    words.push(word);
                }
            }
            _ => {}
        }
    }
    words
}

fn clip_gloss<'a>(archive: &'a Archive, clip: Option<usize>) -> &'a str {
    clip.and_then(|c| archive.clips().get(c))
        .map_or("", |c| c.gloss.as_str())
}

fn src_text<'t>(text: &'t str, src: &Range<usize>) -> &'t str {
    text.get(src.clone()).unwrap_or("")
}

/// Walks the plan's items alongside the inputs they came from: per input, the planner emits
/// (transition?, item) for a sign, (transition?, letter)* for a spelled word (one Skip when it
/// has no letters), one item for the rest; a truncated plan ends in one Skip. Returns per item
/// its gloss, its letter and the input it came from (`None` for transitions and the truncation
/// Skip).
type ItemGlosses = (Vec<String>, Vec<Option<Letter>>, Vec<Option<usize>>);

fn glosses(
    archive: &Archive,
    text: &str,
    inputs: &[PlanInput],
    meta: &[Meta],
    plan: &Plan,
) -> ItemGlosses {
    let mut glosses = Vec::with_capacity(plan.items.len());
    let mut letters = Vec::with_capacity(plan.items.len());
    let mut item_input = Vec::with_capacity(plan.items.len());
    let (mut i, mut k) = (0usize, 0usize);
    let last = plan.items.len().wrapping_sub(1);
    for (n, item) in plan.items.iter().enumerate() {
        if item.kind == ItemKind::Transition {
            let to = item.target.map(|t| t.0);
            glosses.push(format!(
                "{}→{}",
                clip_gloss(archive, item.clip),
                clip_gloss(archive, to)
            ));
            letters.push(None);
            item_input.push(None);
            continue;
        }
        if (plan.truncated && n == last) || i >= inputs.len() {
            glosses.push(src_text(text, &item.src).trim().to_string());
            letters.push(None);
            item_input.push(None);
            continue;
        }
        item_input.push(Some(i));
        let (gloss, letter) = match (&inputs[i], &meta[i]) {
            (PlanInput::Sign { .. }, _) => (clip_gloss(archive, item.clip).to_string(), None),
            (PlanInput::Spell { letters: ls, .. }, Meta::Spell(names)) => {
                let spelled = names
                    .iter()
                    .map(|l| l.name().to_uppercase())
                    .collect::<Vec<_>>()
                    .join("-");
                let letter = names.get(k).copied();
                k += 1;
                if k < ls.len() {
                    glosses.push(spelled);
                    letters.push(letter);
                    continue;
                }
                (spelled, letter)
            }
            (PlanInput::Pause { .. }, Meta::Pause(p)) => (p.to_string(), None),
            _ => (src_text(text, &item.src).trim().to_string(), None),
        };
        glosses.push(gloss);
        letters.push(letter);
        i += 1;
        k = 0;
    }
    (glosses, letters, item_input)
}

#[cfg(all(test, feature = "write"))]
mod tests {
    use super::*;
    use crate::player::Player;
    use crate::testkit;

    fn with_plan<R>(f: impl FnOnce(&Lexicon, &Archive, &mut Player) -> R) -> R {
        let (_, bytes) = testkit::demo_archive_with_lexicon();
        let archive = Archive::open(&bytes).unwrap();
        let lexicon = Lexicon::parse(archive.lexicon_bytes().unwrap()).unwrap();
        let mut player = Player::new(&archive, None).unwrap();
        f(&lexicon, &archive, &mut player)
    }

    fn concat(text: &str, plan: &Plan) -> String {
        plan.items.iter().map(|it| &text[it.src.clone()]).collect()
    }

    const TEXTS: &[&str] = &[
        "",
        " ",
        "   ",
        "大家好",
        "大家好，我学习。",
        " 大家 好 ",
        "我的棒",
        "张三",
        "李小龙",
        "學习了吗？",
        "hello world",
        "Hello, AB ab!",
        "2024年",
        "123 456",
        "😀",
        "大家😀好👍🏽",
        "坏",
        "a\tb\nc",
        "……！？",
        "大家好，hello 123 张三 😀 學习了？",
        "\u{200b}零宽",
        "Ünïcödé façade",
    ];

    #[test]
    fn src_ranges_reproduce_the_text() {
        with_plan(|lex, archive, player| {
            for speed in [0.5, 1.0, 2.0] {
                let opts = PlanOptions {
                    speed,
                    ..PlanOptions::default()
                };
                for text in TEXTS {
                    let tp = plan_text(player, lex, archive, text, &opts).unwrap();
                    assert_eq!(&concat(text, &tp.plan), text, "{text:?}");
                    assert_eq!(tp.glosses.len(), tp.plan.items.len());
                    assert_eq!(tp.letters.len(), tp.plan.items.len());
                    for it in &tp.plan.items {
                        if it.kind == ItemKind::Transition {
                            assert!(it.src.is_empty());
                        }
                    }
                }
            }
        });
    }

    #[test]
    fn inputs_cover_the_text_and_point_at_clips() {
        with_plan(|lex, archive, _| {
            for text in TEXTS {
                let mut inputs = Vec::new();
                plan_inputs(lex, archive, text, &mut inputs).unwrap();
                let joined: String = inputs.iter().map(|i| &text[i.src().clone()]).collect();
                assert_eq!(&joined, text);
                for inp in &inputs {
                    match inp {
                        PlanInput::Sign { clip, .. } => assert!(*clip < archive.clips().len()),
                        PlanInput::Spell { letters, .. } => {
                            assert!(letters.iter().flatten().all(|&c| c < archive.clips().len()))
                        }
                        _ => {}
                    }
                }
            }
        });
    }

    #[test]
    fn glosses_per_kind() {
        with_plan(|lex, archive, player| {
            let text = "大家好，棒的张AB坏😀？";
            let tp = plan_text(player, lex, archive, text, &PlanOptions::default()).unwrap();
            let rows: Vec<(ItemKind, &str, &str)> = tp
                .plan
                .items
                .iter()
                .zip(&tp.glosses)
                .filter(|(it, _)| it.kind != ItemKind::Transition)
                .map(|(it, g)| (it.kind, g.as_str(), &text[it.src.clone()]))
                .collect();
            use ItemKind::*;
            assert_eq!(
                rows,
                vec![
                    (Sign, "大家", "大家"),
                    (Sign, "好", "好"),
                    (Pause, ",", "，"),
                    (Synonym, "好", "棒"),
                    (Omit, "的", "的"),
                    (Skip, "ZH-A-NG", "张"),
                    (Spell, "ZH-A-NG", ""),
                    (Skip, "ZH-A-NG", ""),
                    (Spell, "A-B", "AB"),
                    (Spell, "A-B", ""),
                    (Skip, "坏", "坏"),
                    (Skip, "😀", "😀"),
                    (Pause, "?", "？"),
                ]
            );
            let spelled: Vec<_> = tp.letters.iter().flatten().map(|l| l.name()).collect();
            assert_eq!(spelled, ["ZH", "A", "NG", "A", "B"]);
            let tr = tp
                .plan
                .items
                .iter()
                .position(|it| it.kind == Transition)
                .unwrap();
            assert_eq!(tp.glosses[tr], "大家→好");
        });
    }

    #[test]
    fn truncated_plans_keep_the_invariant() {
        with_plan(|lex, archive, player| {
            let text = "大家好，张AB 😀".repeat(600);
            let tp = plan_text(player, lex, archive, &text, &PlanOptions::default()).unwrap();
            assert!(tp.plan.truncated);
            assert_eq!(concat(&text, &tp.plan), text);
            assert_eq!(tp.glosses.len(), tp.plan.items.len());
            let last = tp.plan.items.last().unwrap();
            assert_eq!(last.kind, ItemKind::Skip);
            assert_eq!(tp.glosses.last().unwrap(), text[last.src.clone()].trim());
        });
    }

    #[test]
    fn rejected_words_are_spelled_only_when_asked() {
        let (s, clips) = testkit::demo_clips();
        let mut w = testkit::archive_writer(&s, &clips);
        let mut lex = testkit::demo_lexicon();
        // 好 (sign 1, also the sign of `hello` and of the synonym 棒) and 学习 judged wrong, 大家 right.
        lex.sign_verdict(0, Some(Verdict::Right))
            .sign_verdict(1, Some(Verdict::Wrong))
            .sign_verdict(3, Some(Verdict::Wrong));
        w.lexicon = Some(lex.build().unwrap());
        let bytes = w.to_bytes().unwrap();
        let archive = Archive::open(&bytes).unwrap();
        let lexicon = Lexicon::parse(archive.lexicon_bytes().unwrap()).unwrap();
        let text = "大家好，AB棒 hello学习";
        let spell = TextOptions {
            spell_rejected: true,
            ..TextOptions::default()
        };
        let mut signed = Vec::new();
        plan_inputs(&lexicon, &archive, text, &mut signed).unwrap();
        let clips: Vec<usize> = signed
            .iter()
            .filter_map(|i| match i {
                PlanInput::Sign { clip, .. } => Some(*clip),
                _ => None,
            })
            .collect();
        assert_eq!(
            clips,
            [0, 1, 1, 1, 3],
            "without the option every word is signed"
        );
        let mut spelled = Vec::new();
        plan_inputs_with(&lexicon, &archive, text, &spell, &mut spelled).unwrap();
        let (a, b) = (Some(4), Some(5));
        assert_eq!(
            spelled,
            vec![
                PlanInput::Sign {
                    clip: 0,
                    src: 0..6,
                    kind: SignKind::Sign
                },
                // 好 has no pinyin in the demo lexicon: it cannot be spelled either.
                PlanInput::Skip { src: 6..9 },
                PlanInput::Pause {
                    long: false,
                    question: false,
                    src: 9..12
                },
                PlanInput::Spell {
                    letters: vec![a, b],
                    src: 12..14
                },
                // 棒 is a synonym of 好 and has no pinyin here: nothing to spell it with.
                PlanInput::Skip { src: 14..18 },
                PlanInput::Spell {
                    letters: vec![None, None, None, None, None],
                    src: 18..23
                },
                // 学习: X-U-E, X-I (the demo dictionary has no sign for these letters).
                PlanInput::Spell {
                    letters: vec![None, None, None],
                    src: 23..26
                },
                PlanInput::Spell {
                    letters: vec![None, None],
                    src: 26..29
                },
            ]
        );
        let mut player = Player::new(&archive, None).unwrap();
        let tp = plan_text_with(
            &mut player,
            &lexicon,
            &archive,
            text,
            &PlanOptions::default(),
            &spell,
        )
        .unwrap();
        assert_eq!(concat(text, &tp.plan), text);
        assert!(tp.glosses.iter().any(|g| g == "X-U-E"), "{:?}", tp.glosses);
    }

    #[test]
    fn spaces_fold_into_neighbours() {
        with_plan(|lex, archive, _| {
            let mut inputs = Vec::new();
            plan_inputs(lex, archive, " 大家 好 ", &mut inputs).unwrap();
            assert_eq!(inputs.len(), 2);
            assert_eq!(inputs[0].src(), &(0..8));
            assert_eq!(inputs[1].src(), &(8..12));
            inputs.clear();
            plan_inputs(lex, archive, "  ", &mut inputs).unwrap();
            assert_eq!(inputs, vec![PlanInput::Skip { src: 0..2 }]);
        });
    }
}
