//! The subtitle line at a moment of a plan, GL-free: what the strip under the avatar says.
//!
//! - A signed word shows its text as written (upper case for Latin letters) when the strip has
//!   a glyph for every character — always the case for the default dictionary's words (a test
//!   in `render::font` holds that); otherwise its gloss, and failing that each character's pinyin.
//! - A fingerspelled word shows its characters where the strip can draw them, then the spelled
//!   letters (`北京` → `B-E-I  (SPELLED)`, the letters being the pinyin), so a reader sees what is
//!   spelled during every letter, not only the first.
//! - Pauses and omitted words show nothing; a transition shows the word coming next.
//!
//! No character the strip cannot draw is written: nothing comes out as `?`.

use crate::lexicon::Lexicon;
use crate::plan::ItemKind;
use crate::render::font::has_glyph;
use crate::text::TextPlan;
use std::fmt::Write;

/// Write `s` with every drawable character kept (Latin upper-cased) and each other Han character
/// replaced by its pinyin (upper case, space-separated); characters with neither are dropped.
fn push_readable(out: &mut String, s: &str, lexicon: &Lexicon) {
    for c in s.chars() {
        let u = c.to_ascii_uppercase();
        if has_glyph(u) {
            out.push(u);
        } else if let Some(p) = lexicon.pinyin(c) {
            if !out.is_empty() && !out.ends_with(' ') {
                out.push(' ');
            }
            for ch in p.chars() {
                let ch = ch.to_ascii_uppercase();
                if has_glyph(ch) {
                    out.push(ch);
                }
            }
            out.push(' ');
        }
    }
    while out.ends_with(' ') {
        out.pop();
    }
}

/// The subtitle of `tp` (planned from `text`) at `t` seconds into `out` (cleared first).
pub fn subtitle_line(out: &mut String, text: &str, tp: &TextPlan, lexicon: &Lexicon, t: f32) {
    subtitle_line_marked(out, text, tp, lexicon, t);
}

/// [`subtitle_line`], also giving the byte range in `out` of the letter on the hands while a
/// word is fingerspelled (`ZH-A-NG` during the second letter: the range of `A`), for the strip
/// to highlight; `None` otherwise.
pub fn subtitle_line_marked(
    out: &mut String,
    text: &str,
    tp: &TextPlan,
    lexicon: &Lexicon,
    t: f32,
) -> Option<std::ops::Range<usize>> {
    out.clear();
    let plan = &tp.plan;
    let mut i = plan.item_at(t.min(plan.duration - 1e-4))?;
    // During a transition show the word coming next.
    while plan.items[i].kind == ItemKind::Transition && i + 1 < plan.items.len() {
        i += 1;
    }
    let it = &plan.items[i];
    match it.kind {
        ItemKind::Sign | ItemKind::Synonym => {
            let word = text.get(it.src.clone()).unwrap_or("");
            if word.chars().all(|c| has_glyph(c.to_ascii_uppercase())) {
                push_readable(out, word, lexicon);
            } else {
                let gloss = tp.glosses.get(i).map(String::as_str).unwrap_or("");
                if !gloss.is_empty() && gloss.chars().all(|c| has_glyph(c.to_ascii_uppercase())) {
                    push_readable(out, gloss, lexicon);
                } else {
                    push_readable(out, word, lexicon);
                }
            }
            out.push_str("  (SIGNED)");
        }
        ItemKind::Spell => {
            // The spelled word's source is on the first letter of its run.
            let mut first = i;
            while first > 0
                && plan.items[first].src.is_empty()
                && matches!(
                    plan.items[first - 1].kind,
                    ItemKind::Spell | ItemKind::Transition
                )
            {
                first -= 1;
            }
            let word = text.get(plan.items[first].src.clone()).unwrap_or("");
            let shown: String = word
                .chars()
                .filter(|c| !c.is_ascii() && has_glyph(*c))
                .collect();
            if !shown.is_empty() {
                out.push_str(&shown);
                out.push(' ');
            }
            let gloss = tp.glosses.get(i).map(String::as_str).unwrap_or("");
            let at = out.len();
            push_readable(out, gloss, lexicon);
            let mark = spelled_mark(plan, i, out, at);
            let _ = write!(out, "  (SPELLED)");
            return mark;
        }
        _ => {}
    }
    None
}

/// While item `item` of `plan` is a fingerspelled letter: the byte range, in `line`, of that
/// letter among the word's letters written from byte `at` on, joined by `-` (`ZH-A-NG`): the
/// part to highlight. `None` for other items.
pub fn spelled_mark(
    plan: &crate::plan::Plan,
    item: usize,
    line: &str,
    at: usize,
) -> Option<std::ops::Range<usize>> {
    if plan.items.get(item)?.kind != ItemKind::Spell {
        return None;
    }
    // The word's letters run back to the item whose source is the word.
    let mut first = item;
    while first > 0
        && plan.items[first].src.is_empty()
        && matches!(
            plan.items[first - 1].kind,
            ItemKind::Spell | ItemKind::Transition
        )
    {
        first -= 1;
    }
    let k = plan.items[first..item]
        .iter()
        .filter(|it| it.kind == ItemKind::Spell)
        .count();
    let mut start = at;
    for (n, part) in line.get(at..)?.split('-').enumerate() {
        let part = part.split(' ').next().unwrap_or("");
        if n == k {
            return (!part.is_empty()).then(|| start..start + part.len());
        }
        start += part.len() + 1;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::Archive;
    use crate::player::Player;
    use crate::render::font::has_glyph;

    static DEFAULT: &[u8] = include_bytes!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/default.sign"
    ));

    fn lines(text: &str) -> Vec<String> {
        let archive = Archive::open(DEFAULT).expect("archive");
        let lexicon = Lexicon::parse(archive.lexicon_bytes().expect("lexicon")).expect("parse");
        let mut player = Player::new(&archive, None).expect("player");
        let tp = crate::text::plan_text(
            &mut player,
            &lexicon,
            &archive,
            text,
            &crate::plan::PlanOptions::default(),
        )
        .expect("plan");
        let mut out = Vec::new();
        let mut line = String::new();
        let mut t = 0.0;
        while t < tp.plan.duration {
            subtitle_line(&mut line, text, &tp, &lexicon, t);
            if out.last() != Some(&line) {
                out.push(line.clone());
            }
            t += 1.0 / 30.0;
        }
        out
    }

    #[test]
    fn chinese_sentence_shows_characters_and_spelled_pinyin_without_placeholders() {
        let got = lines("你好，我明天去北京。");
        let all = got.join("|");
        assert!(!all.contains('?'), "{all}");
        for l in &got {
            for c in l.chars() {
                assert!(has_glyph(c), "{c:?} in {l:?} has no glyph");
            }
        }
        for want in [
            "你好  (SIGNED)",
            "我  (SIGNED)",
            "明天  (SIGNED)",
            "去  (SIGNED)",
            "北京  (SIGNED)",
        ] {
            assert!(got.iter().any(|l| l == want), "{want:?} not in {got:?}");
        }
        // A name's character the dictionary lacks is spelled: the character (the font has it,
        // from 明天) and its pinyin letters, during every letter of the word.
        let got = lines("我叫王小明。");
        assert!(got.iter().any(|l| l == "明 M-I-NG  (SPELLED)"), "{got:?}");
        for l in &got {
            for c in l.chars() {
                assert!(has_glyph(c), "{c:?} in {l:?} has no glyph");
            }
        }
        assert!(has_glyph('明'));
    }

    /// While 张 is spelled ZH-A-NG, the mark moves over the letters in order, one per letter.
    #[test]
    fn the_spelled_letter_on_the_hands_is_marked() {
        let text = "我叫张。";
        let archive = Archive::open(DEFAULT).expect("archive");
        let lexicon = Lexicon::parse(archive.lexicon_bytes().expect("lexicon")).expect("parse");
        let mut player = Player::new(&archive, None).expect("player");
        let tp = crate::text::plan_text(
            &mut player,
            &lexicon,
            &archive,
            text,
            &crate::plan::PlanOptions::default(),
        )
        .expect("plan");
        let mut marked: Vec<String> = Vec::new();
        let mut line = String::new();
        let mut t = 0.0;
        while t < tp.plan.duration {
            if let Some(m) = subtitle_line_marked(&mut line, text, &tp, &lexicon, t) {
                let shown = format!(
                    "{}[{}]{}",
                    &line[..m.start],
                    &line[m.clone()],
                    &line[m.end..]
                );
                if marked.last() != Some(&shown) {
                    marked.push(shown);
                }
            }
            t += 1.0 / 60.0;
        }
        assert_eq!(
            marked,
            [
                "张 [ZH]-A-NG  (SPELLED)",
                "张 ZH-[A]-NG  (SPELLED)",
                "张 ZH-A-[NG]  (SPELLED)"
            ],
            "{marked:?}"
        );
    }

    #[test]
    fn latin_text_is_upper_case() {
        let got = lines("AB");
        assert!(got.iter().all(|l| !l.contains('?')), "{got:?}");
        assert!(got.iter().any(|l| l.ends_with("(SPELLED)")), "{got:?}");
    }
}
