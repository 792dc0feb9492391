//! The subtitle line at a moment of a plan, GL-free: what the strip under the avatar says.
//!
//! The line is **the message itself**, with the word on the hands marked (a byte range of the
//! line that the strip draws in its highlight colour): viewers read the whole sentence, see
//! where the signing is and what comes next. The renderer scrolls a line too long for the strip
//! so the mark stays in view (`render::gpu::subtitle`).
//!
//! - Each character is written as the strip can draw it: ASCII and the font's Han characters as
//!   they are; full-width punctuation as its ASCII form and a space (`，` → `, `); a Han character the font
//!   lacks as its pinyin (upper case, between spaces); anything else (emoji) is left out, so
//!   nothing comes out as `?`.
//! - A signed word is marked while it is signed, and during the transition into it (a signed
//!   word whose text the strip cannot draw shows its gloss when the gloss can be drawn).
//! - A fingerspelled word shows its spelled letters after it while it is spelled (`张` →
//!   `张 ZH-A-NG`, the letters being the pinyin, a viewer's cue that it is spelled), with the
//!   letter on the hands marked.
//! - Pauses, omitted function words and skipped text are shown as written and never marked.
//!
//! Allocates nothing once `out` has grown to the message's length (the per-frame path).

use crate::lexicon::Lexicon;
use crate::plan::{ItemKind, Plan};
use crate::render::font::has_glyph;
use crate::text::TextPlan;

/// The ASCII form of a full-width or CJK punctuation mark the strip has no glyph for.
fn ascii_punctuation(c: char) -> Option<char> {
    let u = c as u32;
    if (0xFF01..=0xFF5E).contains(&u) {
        return char::from_u32(u - 0xFEE0);
    }
    Some(match c {
        '。' | '｡' => '.',
        '、' | '､' => ',',
        '“' | '”' | '「' | '」' | '『' | '』' => '"',
        '‘' | '’' => '\'',
        '…' => '.',
        '—' | '–' => '-',
        '《' | '〈' => '<',
        '》' | '〉' => '>',
        '\u{3000}' => ' ',
        _ => return None,
    })
}

/// Writes `s` as the strip can draw it (see the module docs): whitespace runs as one space.
fn push_display(out: &mut String, s: &str, lexicon: &Lexicon) {
    for c in s.chars() {
        let c = if has_glyph(c) {
            c
        } else if let Some(a) = ascii_punctuation(c).filter(|&a| has_glyph(a)) {
            // A CJK mark takes a character's width; its ASCII form is narrow, so a space follows
            // a comma or full stop as in Latin text.
            out.push(a);
            if matches!(a, ',' | '.' | '?' | '!' | ':' | ';') {
                out.push(' ');
            }
            continue;
        } else if let Some(p) = crate::lexicon::is_han(c)
            .then(|| lexicon.pinyin(c))
            .flatten()
        {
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
            continue;
        } else {
            continue;
        };
        if c.is_whitespace() {
            if !out.is_empty() && !out.ends_with(' ') {
                out.push(' ');
            }
        } else {
            out.push(c);
        }
    }
}

/// The subtitle of `tp` (planned from `text`) at `t` seconds into `out` (cleared first).
pub fn subtitle_line(out: &mut String, text: &str, tp: &TextPlan, lexicon: &Lexicon, t: f32) {
    subtitle_line_marked(out, text, tp, lexicon, t);
}

/// The item whose word is on the hands at `t`: the item playing (a transition: the one it leads
/// to), `t` clamped into the plan.
fn current_item(plan: &Plan, t: f32) -> Option<usize> {
    let mut i = plan.item_at(t.clamp(0.0, plan.duration - 1e-4))?;
    while plan.items[i].kind == ItemKind::Transition && i + 1 < plan.items.len() {
        i += 1;
    }
    Some(i)
}

/// The first letter item of the spelled word that item `i` is a letter of (it carries the word's
/// source text).
fn first_letter(plan: &Plan, i: usize) -> usize {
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
    first
}

/// [`subtitle_line`], also giving the byte range in `out` of what is on the hands: the word being
/// signed, or while a word is fingerspelled the letter being spelled (`张 ZH-A-NG` during the
/// second letter: the range of `A`); `None` during pauses, before and after the message.
pub fn subtitle_line_marked(
    out: &mut String,
    text: &str,
    tp: &TextPlan,
    lexicon: &Lexicon,
    t: f32,
) -> Option<std::ops::Range<usize>> {
    out.clear();
    let plan = &tp.plan;
    let current = current_item(plan, t);
    let (word_item, letter_item) = match current.map(|i| (i, plan.items[i].kind)) {
        Some((i, ItemKind::Sign | ItemKind::Synonym)) => (Some(i), None),
        Some((i, ItemKind::Spell)) => (Some(first_letter(plan, i)), Some(i)),
        _ => (None, None),
    };
    let mut mark = None;
    for (k, it) in plan.items.iter().enumerate() {
        if it.src.is_empty() {
            continue;
        }
        let word = text.get(it.src.clone()).unwrap_or("");
        let start = out.len();
        match it.kind {
            ItemKind::Sign | ItemKind::Synonym
                if !word.chars().all(|c| c.is_whitespace() || has_glyph(c)) =>
            {
                // A word the strip cannot draw: its gloss when that can be drawn.
                let gloss = tp.glosses.get(k).map(String::as_str).unwrap_or("");
                if !gloss.is_empty() && gloss.chars().all(has_glyph) {
                    out.push_str(gloss);
                    // Keep the word's trailing space (Latin text).
                    if word.ends_with(char::is_whitespace) {
                        out.push(' ');
                    }
                } else {
                    push_display(out, word, lexicon);
                }
            }
            _ => push_display(out, word, lexicon),
        }
        if Some(k) != word_item {
            continue;
        }
        let trimmed = out[start..].trim_end().len();
        let lead = out[start..].len() - out[start..].trim_start().len();
        match letter_item {
            None => {
                mark = (trimmed > lead).then(|| start + lead..start + trimmed);
            }
            Some(letter) => {
                // The spelled letters after the word, before any space that follows it.
                let tail_space = out.len() - (start + trimmed);
                out.truncate(start + trimmed);
                if !out.is_empty() && !out.ends_with(' ') {
                    out.push(' ');
                }
                let at = out.len();
                let letters = tp.glosses.get(letter).map(String::as_str).unwrap_or("");
                for c in letters.chars().filter(|&c| has_glyph(c)) {
                    out.push(c);
                }
                mark = spelled_mark(plan, letter, out, at);
                if tail_space > 0 {
                    out.push(' ');
                }
            }
        }
    }
    // The line ends where the message does, without a trailing space.
    while out.ends_with(' ') {
        out.pop();
    }
    mark.filter(|m| m.end <= out.len())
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
    let first = first_letter(plan, item);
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

    /// Each distinct line of `text` played at 60 frames a second, the mark in brackets.
    fn marked_lines(text: &str) -> Vec<String> {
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
        let mut out: Vec<String> = Vec::new();
        let mut line = String::new();
        let mut t = -0.1;
        while t < tp.plan.duration + 0.1 {
            let mark = subtitle_line_marked(&mut line, text, &tp, &lexicon, t);
            for c in line.chars() {
                assert!(has_glyph(c), "{c:?} in {line:?} has no glyph");
            }
            let shown = match mark {
                Some(m) => format!(
                    "{}[{}]{}",
                    &line[..m.start],
                    &line[m.clone()],
                    &line[m.end..]
                ),
                None => line.clone(),
            };
            if out.last() != Some(&shown) {
                out.push(shown);
            }
            t += 1.0 / 60.0;
        }
        out
    }

    #[test]
    fn the_message_is_shown_whole_with_each_signed_word_marked_in_turn() {
        let got = marked_lines("你好，我明天去北京。");
        let marked: Vec<&String> = got.iter().filter(|l| l.contains('[')).collect();
        assert_eq!(
            marked,
            [
                "[你好], 我明天去北京.",
                "你好, [我]明天去北京.",
                "你好, 我[明天]去北京.",
                "你好, 我明天[去]北京.",
                "你好, 我明天去[北京].",
            ],
            "{got:?}"
        );
        // Before, between (the comma's pause) and after: the message unmarked.
        assert!(
            got.iter()
                .all(|l| l.contains('[') || l == "你好, 我明天去北京."),
            "{got:?}"
        );
        // No label is written.
        assert!(!got
            .iter()
            .any(|l| l.contains("SIGNED") || l.contains("SPELLED")));
    }

    /// While 张 is spelled ZH-A-NG, its letters follow it and the mark moves over them in order.
    #[test]
    fn a_spelled_word_shows_its_letters_with_the_one_on_the_hands_marked() {
        let got = marked_lines("我叫张。");
        let marked: Vec<&String> = got.iter().filter(|l| l.contains('[')).collect();
        assert_eq!(
            marked,
            [
                "[我]叫张.",
                "我[叫]张.",
                "我叫张 [ZH]-A-NG.",
                "我叫张 ZH-[A]-NG.",
                "我叫张 ZH-A-[NG].",
            ],
            "{got:?}"
        );
        // A name's character the font lacks is shown as its pinyin, then spelled.
        let got = marked_lines("我叫王小明。");
        assert!(got.iter().any(|l| l.ends_with("明 M-I-[NG].")), "{got:?}");
    }

    #[test]
    fn latin_text_keeps_its_words_and_spaces() {
        let got = marked_lines("Hello, AB ab!");
        assert!(got.iter().any(|l| l.starts_with("Hello, AB ab")), "{got:?}");
        assert!(got.iter().any(|l| l.contains("[A]-B")), "{got:?}");
        // Emoji are left out; nothing becomes '?'.
        let got = marked_lines("你好😀");
        assert!(
            got.iter().all(|l| !l.contains('?') && l.contains("你好")),
            "{got:?}"
        );
    }
}
