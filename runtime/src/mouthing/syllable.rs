//! One plain pinyin syllable (no tone, `v` for ü, as the lexicon stores it) → the keys of the
//! viseme table it is mouthed as, each with its share of the syllable's time.
//!
//! The syllable is cut as pinyin spells it: an initial (the longest of `zh ch sh` first), then the
//! final. The spelling's abbreviations are undone first: `y` and `w` are the glides i and u
//! (`yu` = ü, `yi` = i, `wu` = u), `u` after `j q x` is ü, `iu ui un` stand for `iou uei uen`, and
//! `i` after `z c s zh ch sh r` is the apical vowel (`ih`). The final is then its vowels in order
//! (a glide, the nucleus, an offglide: `iao` = i, a, u) and a nasal coda (`-n`, `-ng`).

use super::table::{VisemeId, VisemeTable};

/// Most keys one syllable is mouthed as: initial, glide, nucleus, offglide or coda.
pub const MAX_KEYS: usize = 4;

/// Relative time of each part of a syllable; a syllable's keys share its time in these
/// proportions. The consonant is the shortest visible part and the nucleus the longest.
const INITIAL_SHARE: f32 = 0.25;
const GLIDE_SHARE: f32 = 0.15;
const NUCLEUS_SHARE: f32 = 0.45;
const CODA_SHARE: f32 = 0.2;

/// The keys of a syllable, in order, with shares summing to 1.
pub type SyllableKeys = heapless::Vec<(VisemeId, f32), MAX_KEYS>;

const INITIALS: [&str; 21] = [
    "zh", "ch", "sh", "b", "p", "m", "f", "d", "t", "n", "l", "g", "k", "h", "j", "q", "x", "r",
    "z", "c", "s",
];

/// The keys `syllable` is mouthed as, or `None` when it is not a pinyin syllable the table can
/// say (an unknown spelling or a key missing from `table`).
pub fn syllable_keys(table: &VisemeTable, syllable: &str) -> Option<SyllableKeys> {
    let s = syllable.trim();
    if s.is_empty() || !s.bytes().all(|b| b.is_ascii_lowercase()) {
        return None;
    }
    let initial = INITIALS.iter().copied().find(|i| s.starts_with(i));
    let rest = &s[initial.map_or(0, str::len)..];
    // The final as it sounds, vowels spelled a o e i u v, `h` marking the apical vowel.
    let mut final_: heapless::String<8> = heapless::String::new();
    let push = |f: &mut heapless::String<8>, s: &str| f.push_str(s).ok();
    match initial {
        Some("j" | "q" | "x") => {
            // u after j q x is ü.
            let r = rest
                .strip_prefix('u')
                .map(|r| ("v", r))
                .unwrap_or(("", rest));
            push(&mut final_, r.0)?;
            push(&mut final_, r.1)?;
        }
        Some("z" | "c" | "s" | "zh" | "ch" | "sh" | "r") if rest == "i" => {
            push(&mut final_, "h")?;
        }
        Some(_) => {
            push(&mut final_, rest)?;
        }
        None => {
            // y and w are glides: yu… = ü…, yi… = i…, y… = i…; wu = u, w… = u….
            if let Some(r) = rest.strip_prefix('y') {
                let r = if let Some(r) = r.strip_prefix('u') {
                    push(&mut final_, "v")?;
                    r
                } else {
                    push(&mut final_, "i")?;
                    r.strip_prefix('i').unwrap_or(r)
                };
                push(&mut final_, r)?;
            } else if let Some(r) = rest.strip_prefix('w') {
                push(&mut final_, "u")?;
                push(&mut final_, r.strip_prefix('u').unwrap_or(r))?;
            } else {
                push(&mut final_, rest)?;
            }
        }
    }
    // The abbreviations iu ui un (iou uei uen); ün stays.
    let expanded = match final_.as_str() {
        "iu" => "iou",
        "ui" => "uei",
        "un" => "uen",
        f => f,
    };
    let mut keys: heapless::Vec<(&str, f32), MAX_KEYS> = heapless::Vec::new();
    if let Some(i) = initial {
        keys.push((i, INITIAL_SHARE)).ok()?;
    }
    final_keys(expanded, &mut keys)?;
    let total: f32 = keys.iter().map(|k| k.1).sum();
    let mut out = SyllableKeys::new();
    for (key, share) in keys {
        out.push((table.id(key)?, share / total)).ok()?;
    }
    Some(out)
}

/// A final's keys: vowels (the nucleus the one after a glide), then `-n`/`-ng` or an offglide.
fn final_keys(f: &str, keys: &mut heapless::Vec<(&'static str, f32), MAX_KEYS>) -> Option<()> {
    const VOWELS: [&str; 7] = ["a", "o", "e", "i", "u", "v", "h"];
    let key_of = |c: &str| -> &'static str {
        match c {
            "h" => "ih",
            c => VOWELS.iter().copied().find(|v| *v == c).unwrap_or("a"),
        }
    };
    if f == "er" {
        return keys.push(("er", NUCLEUS_SHARE + CODA_SHARE)).ok();
    }
    let (body, coda) = if let Some(b) = f.strip_suffix("ng") {
        (b, Some("-ng"))
    } else if let Some(b) = f.strip_suffix('n') {
        (b, Some("-n"))
    } else {
        (f, None)
    };
    // (ASCII only, checked by the caller; at most three vowels.)
    if body.is_empty() || body.len() > 3 {
        return None;
    }
    let mut vowels: heapless::Vec<&str, 3> = heapless::Vec::new();
    for i in 0..body.len() {
        vowels.push(&body[i..i + 1]).ok()?;
    }
    if !vowels.iter().all(|v| VOWELS.contains(v)) {
        return None;
    }
    // One vowel: the nucleus. Two: a glide and the nucleus (ia, uo, ie, üe), or the nucleus and an
    // offglide (ai, ei, ao, ou). Three: glide, nucleus, offglide (iao, iou, uai, uei).
    let glides = |v: &str| matches!(v, "i" | "u" | "v");
    let shares: &[f32] = match vowels.len() {
        1 => &[NUCLEUS_SHARE],
        2 if glides(vowels[0]) && !glides(vowels[1]) => &[GLIDE_SHARE, NUCLEUS_SHARE],
        2 => &[NUCLEUS_SHARE, CODA_SHARE],
        _ => &[GLIDE_SHARE, NUCLEUS_SHARE, CODA_SHARE],
    };
    for (v, &share) in vowels.iter().zip(shares) {
        // An offglide o (ao, iao) is pronounced u.
        let v = if share == CODA_SHARE && *v == "o" {
            "u"
        } else {
            v
        };
        keys.push((key_of(v), share)).ok()?;
    }
    if let Some(c) = coda {
        keys.push((c, CODA_SHARE)).ok()?;
    }
    Some(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(s: &str) -> Vec<&'static str> {
        let t = VisemeTable::builtin();
        syllable_keys(t, s)
            .unwrap_or_else(|| panic!("{s} does not parse"))
            .iter()
            .map(|&(id, _)| t.visemes[id as usize].key)
            .collect()
    }

    #[test]
    fn syllables_are_cut_as_pinyin_spells_them() {
        assert_eq!(keys("ba"), ["b", "a"]);
        assert_eq!(keys("zhang"), ["zh", "a", "-ng"]);
        assert_eq!(keys("xie"), ["x", "i", "e"]);
        assert_eq!(keys("ju"), ["j", "v"]);
        assert_eq!(keys("lv"), ["l", "v"]);
        assert_eq!(keys("yu"), ["v"]);
        assert_eq!(keys("yuan"), ["v", "a", "-n"]);
        assert_eq!(keys("yi"), ["i"]);
        assert_eq!(keys("ying"), ["i", "-ng"]);
        assert_eq!(keys("you"), ["i", "o", "u"]);
        assert_eq!(keys("wo"), ["u", "o"]);
        assert_eq!(keys("wu"), ["u"]);
        assert_eq!(keys("liu"), ["l", "i", "o", "u"]);
        assert_eq!(keys("gui"), ["g", "u", "e", "i"]);
        assert_eq!(keys("lun"), ["l", "u", "e", "-n"]);
        assert_eq!(keys("jun"), ["j", "v", "-n"]);
        assert_eq!(keys("hao"), ["h", "a", "u"]);
        assert_eq!(keys("shi"), ["sh", "ih"]);
        assert_eq!(keys("si"), ["s", "ih"]);
        assert_eq!(keys("ni"), ["n", "i"]);
        assert_eq!(keys("er"), ["er"]);
        assert_eq!(keys("a"), ["a"]);
        assert_eq!(keys("ai"), ["a", "i"]);
        assert_eq!(keys("zhuang"), ["zh", "u", "a", "-ng"]);
        assert_eq!(keys("xiong"), ["x", "i", "o", "-ng"]);
        for bad in ["", "Ba", "b4", "bxyz", "zhuangg", "q", "n"] {
            assert!(
                syllable_keys(VisemeTable::builtin(), bad).is_none(),
                "{bad:?}"
            );
        }
    }

    /// Any short lowercase string is a syllable or `None`, never a panic (the lexicon's pinyin
    /// comes from the archive).
    #[test]
    fn any_spelling_is_said_or_refused() {
        let t = VisemeTable::builtin();
        let letters = b"aeiouvngzhcsrwybxlj";
        let mut said = 0;
        let mut word = Vec::new();
        for len in 1..=5u32 {
            for mut k in 0..(letters.len() as u32).pow(len) {
                word.clear();
                for _ in 0..len {
                    word.push(letters[(k % letters.len() as u32) as usize]);
                    k /= letters.len() as u32;
                }
                let s = std::str::from_utf8(&word).unwrap();
                if let Some(keys) = syllable_keys(t, s) {
                    said += 1;
                    assert!(!keys.is_empty(), "{s}");
                }
            }
        }
        assert!(said > 100, "{said}");
    }

    #[test]
    fn shares_sum_to_one_and_the_nucleus_is_longest() {
        let t = VisemeTable::builtin();
        for s in ["ba", "zhuang", "xiao", "a", "er", "guo", "shi", "yuan"] {
            let k = syllable_keys(t, s).unwrap();
            let sum: f32 = k.iter().map(|k| k.1).sum();
            assert!((sum - 1.0).abs() < 1e-5, "{s}: {sum}");
            let longest = k.iter().map(|k| k.1).fold(0.0f32, f32::max);
            let a = t.id("a").unwrap();
            if let Some(&(_, share)) = k.iter().find(|k| k.0 == a) {
                assert_eq!(share, longest, "{s}");
            }
        }
    }
}
