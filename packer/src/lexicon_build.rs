//! The archive's lexicon from a dictionary: every word with its frequency (jieba's, for Chinese),
//! synonyms, function words, letter signs, the pinyin and traditional tables, and each sign's review
//! verdict (from the dictionary's review file).

use signrt::lexicon::{Letter, LexiconBuilder};

use crate::dictionary::Dictionary;
use crate::lexicon_source::{
    add_pinyin, add_traditional, JiebaSource, FUNCTION_WORDS_EN, FUNCTION_WORDS_ZH,
};

/// Frequency given to words no source knows (a mid-frequency word in jieba's scale).
const DEFAULT_FREQ: u64 = 1000;

/// The letter a gloss names, if it is one: `A`–`Z`, `ZH`, `CH`, `SH`, `NG` (upper case, so the
/// English word "a" stays a word) or a number `0`–`10`.
pub fn letter_of(gloss: &str) -> Option<Letter> {
    let plain = gloss
        .chars()
        .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit());
    if plain && !gloss.is_empty() {
        Letter::from_name(gloss)
    } else {
        None
    }
}

/// The lexicon bytes for `dict`, whose clip `i` is `dict.entries[i]`.
pub fn build_lexicon(dict: &Dictionary) -> Result<Vec<u8>, signrt::lexicon::BuildError> {
    lexicon_builder(dict).build()
}

/// Everything [`build_lexicon`] puts in the lexicon, not laid out yet: its
/// [`LexiconBuilder::problems`] are the dictionary's lexicon conflicts, all at once.
pub fn lexicon_builder(dict: &Dictionary) -> LexiconBuilder {
    let needs_jieba = dict
        .entries
        .iter()
        .any(|e| e.gloss.chars().any(signrt::lexicon::is_han));
    let jieba = needs_jieba.then(JiebaSource::new);
    let freq = |w: &str| {
        jieba
            .as_ref()
            .and_then(|j| j.freq(w))
            .unwrap_or(DEFAULT_FREQ)
    };
    let mut b = LexiconBuilder::new();
    if let Some(j) = &jieba {
        b.total_freq(j.total());
    }
    let mut words = std::collections::BTreeSet::new();
    for (i, e) in dict.entries.iter().enumerate() {
        b.sign_verdict(i as u32, dict.reviews.get(&e.gloss).map(|r| r.verdict));
        if let Some(l) = letter_of(&e.gloss) {
            b.letter(l, i as u32);
            continue;
        }
        // A gloss too long to be a word (a file name, say) is still in the index, just not in
        // the lexicon: text cannot reach it.
        if e.gloss.chars().count() > signrt::lexicon::MAX_FORM_CHARS {
            continue;
        }
        let pos = (!e.part_of_speech.is_empty()).then_some(e.part_of_speech.as_str());
        b.word(&e.gloss, i as u32, freq(&e.gloss), pos);
        words.insert(e.gloss.clone());
    }
    let mut synonyms = std::collections::BTreeSet::new();
    for e in &dict.entries {
        for s in &e.synonyms {
            if !words.contains(s) && synonyms.insert(s.clone()) {
                b.synonym(s, &e.gloss, Some(freq(s)));
            }
        }
    }
    for (form, base) in &dict.synonyms {
        if !words.contains(form) && words.contains(base) && synonyms.insert(form.clone()) {
            b.synonym(form, base, Some(freq(form)));
        }
    }
    let omit = FUNCTION_WORDS_ZH
        .iter()
        .map(|f| (f.to_string(), freq(f)))
        .chain(FUNCTION_WORDS_EN.iter().map(|(f, n)| (f.to_string(), *n)))
        .chain(dict.function_words.iter().map(|f| (f.clone(), freq(f))));
    let mut seen = std::collections::BTreeSet::new();
    for (f, n) in omit {
        if !words.contains(&f) && !synonyms.contains(&f) && seen.insert(f.clone()) {
            b.function_word(&f, n);
        }
    }
    // Spelling Chinese needs each character's pinyin; a dictionary without Chinese words spells
    // Latin letters only and need not carry the tables (tens of kilobytes).
    if needs_jieba {
        add_pinyin(&mut b);
        add_traditional(&mut b);
    }
    b
}
