//! The lexicon encoder (feature `write`): collects words, synonyms, function words, pinyin, the t2s table and
//! letter signs, and lays them out as `runtime/FORMAT.md` §7 says. Same input, same bytes: everything is sorted.

use std::collections::BTreeMap;

use thiserror::Error;

use super::normalize::fold;
use super::{
    is_han, Letter, Verdict, COST_SCALE, HEADER_LEN, LETTER_COUNT, MAGIC, MAX_FORM_CHARS, NONE16,
    NONE32, NO_POS, SECTION_COUNT, VERSION,
};
use crate::bytes::{put_u16, put_u32};

/// Most sign ids the `signs` section may cover: a verdict on sign `n` makes a table of `n + 1` statuses.
pub const MAX_REVIEWED_SIGNS: u32 = 1 << 20;

/// Why a lexicon could not be built, naming the form at fault.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum BuildError {
    #[error("lexicon: empty form")]
    EmptyForm,
    #[error("lexicon: form {form:?} is longer than {MAX_FORM_CHARS} characters")]
    FormTooLong { form: String },
    #[error("lexicon: form {form:?} given twice (after folding)")]
    Duplicate { form: String },
    #[error(
        "lexicon: {} are one form, {folded:?}, after folding (case, width, traditional → \
         simplified): give the word once",
        written.iter().map(|w| format!("{w:?}")).collect::<Vec<_>>().join(", ")
    )]
    Conflict {
        folded: String,
        written: Vec<String>,
    },
    #[error("lexicon: synonym {form:?} names base {base:?}, which is no word")]
    MissingBase { form: String, base: String },
    #[error("lexicon: more than 255 parts of speech")]
    TooManyPos,
    #[error("lexicon: pinyin {syllable:?} for {ch:?} is not 1..8 lowercase ASCII letters")]
    BadSyllable { ch: char, syllable: String },
    #[error("lexicon: {what} too large for the format")]
    TooLarge { what: &'static str },
}

/// Builds lexicon bytes; see the module docs of [`super`].
#[derive(Debug, Clone)]
pub struct LexiconBuilder {
    words: Vec<(String, u32, u64, Option<String>)>,
    synonyms: Vec<(String, String, Option<u64>)>,
    functions: Vec<(String, u64)>,
    pinyin: BTreeMap<char, String>,
    t2s: BTreeMap<char, char>,
    letters: [u32; LETTER_COUNT],
    total: Option<u64>,
    verdicts: BTreeMap<u32, Option<Verdict>>,
}

impl Default for LexiconBuilder {
    fn default() -> Self {
        LexiconBuilder {
            words: Vec::new(),
            synonyms: Vec::new(),
            functions: Vec::new(),
            pinyin: BTreeMap::new(),
            t2s: BTreeMap::new(),
            letters: [NONE32; LETTER_COUNT],
            total: None,
            verdicts: BTreeMap::new(),
        }
    }
}

struct Entry {
    form: String,
    kind: u8,
    pos: u8,
    cost: u16,
    value: u32,
}

impl LexiconBuilder {
    /// An empty builder.
    pub fn new() -> Self {
        Self::default()
    }

    /// The frequency total costs are relative to (e.g. the whole source dictionary's); default: the sum of the
    /// frequencies given here.
    pub fn total_freq(&mut self, total: u64) -> &mut Self {
        self.total = Some(total.max(1));
        self
    }

    /// A word with its sign id, unigram frequency and optional part of speech.
    pub fn word(&mut self, form: &str, sign: u32, freq: u64, pos: Option<&str>) -> &mut Self {
        self.words
            .push((form.to_owned(), sign, freq, pos.map(str::to_owned)));
        self
    }

    /// A synonym signed as `base` (a word); `freq` defaults to the base's.
    pub fn synonym(&mut self, form: &str, base: &str, freq: Option<u64>) -> &mut Self {
        self.synonyms.push((form.to_owned(), base.to_owned(), freq));
        self
    }

    /// A function word, omitted when signing, with its frequency (it competes in segmentation).
    pub fn function_word(&mut self, form: &str, freq: u64) -> &mut Self {
        self.functions.push((form.to_owned(), freq));
        self
    }

    /// The most common plain pinyin of a character (`v` for ü). A later call for the same character wins.
    pub fn pinyin(&mut self, ch: char, syllable: &str) -> &mut Self {
        self.pinyin.insert(ch, syllable.to_owned());
        self
    }

    /// A traditional character and its simplified form.
    pub fn traditional(&mut self, trad: char, simp: char) -> &mut Self {
        if trad != simp {
            self.t2s.insert(trad, simp);
        }
        self
    }

    /// The sign of a manual-alphabet letter or number.
    pub fn letter(&mut self, l: Letter, sign: u32) -> &mut Self {
        self.letters[l as usize] = sign;
        self
    }

    /// The review verdict on sign `sign` (a clip index); `None` records it as not reviewed. A later call for
    /// the same sign wins; signs below the last one given read as not reviewed.
    pub fn sign_verdict(&mut self, sign: u32, verdict: Option<Verdict>) -> &mut Self {
        self.verdicts.insert(sign, verdict);
        self
    }

    /// How many words, synonyms and function words have been given.
    pub fn len(&self) -> usize {
        self.words.len() + self.synonyms.len() + self.functions.len()
    }

    /// True when none have.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The form as the segmenter will look it up: folded, simplified, whitespace runs as one space, trimmed.
    pub fn normalize_form(&self, form: &str) -> Result<String, BuildError> {
        let mut out = String::with_capacity(form.len());
        let mut space = false;
        for c in form.trim().chars() {
            let f = fold(c);
            let f = if is_han(f) {
                self.t2s.get(&f).copied().unwrap_or(f)
            } else {
                f
            };
            if f.is_whitespace() {
                space = true;
                continue;
            }
            if space {
                out.push(' ');
                space = false;
            }
            out.push(f);
        }
        if out.is_empty() {
            return Err(BuildError::EmptyForm);
        }
        if out.chars().count() > MAX_FORM_CHARS {
            return Err(BuildError::FormTooLong {
                form: form.to_owned(),
            });
        }
        Ok(out)
    }

    /// Every reason [`LexiconBuilder::build`] would refuse these entries, all at once (`build`
    /// stops at the first), without laying anything out: forms that are empty or too long, forms
    /// written differently that fold to one (`備` and `备`: [`BuildError::Conflict`], naming
    /// them as written), synonyms whose base is no word, too many parts of speech. Call it once
    /// everything is added: folding uses the traditional → simplified table.
    pub fn problems(&self) -> Vec<BuildError> {
        let mut out = Vec::new();
        // Folded form → (kind, as written); kind 0 word, 1 synonym, 2 function word.
        let mut forms: BTreeMap<String, Vec<(u8, &str)>> = BTreeMap::new();
        let all = self
            .words
            .iter()
            .map(|w| (0, w.0.as_str()))
            .chain(self.synonyms.iter().map(|s| (1, s.0.as_str())))
            .chain(self.functions.iter().map(|f| (2, f.0.as_str())));
        for (kind, form) in all {
            match self.normalize_form(form) {
                Ok(f) => forms.entry(f).or_default().push((kind, form)),
                Err(e) => out.push(e),
            }
        }
        for (folded, written) in &forms {
            if written.len() > 1 {
                let mut w: Vec<String> = written.iter().map(|(_, f)| f.to_string()).collect();
                w.dedup();
                out.push(if w.len() == 1 {
                    BuildError::Duplicate {
                        form: folded.clone(),
                    }
                } else {
                    BuildError::Conflict {
                        folded: folded.clone(),
                        written: w,
                    }
                });
            }
        }
        for (form, base, _) in &self.synonyms {
            let word = self
                .normalize_form(base)
                .ok()
                .and_then(|b| forms.get(&b))
                .is_some_and(|w| w.iter().any(|(kind, _)| *kind == 0));
            if !word {
                out.push(BuildError::MissingBase {
                    form: form.clone(),
                    base: base.clone(),
                });
            }
        }
        let mut pos: Vec<&str> = self.words.iter().filter_map(|w| w.3.as_deref()).collect();
        pos.sort_unstable();
        pos.dedup();
        if pos.len() > NO_POS as usize {
            out.push(BuildError::TooManyPos);
        }
        out
    }

    /// Lay out the bytes.
    pub fn build(&self) -> Result<Vec<u8>, BuildError> {
        let sum: u64 = self.words.iter().map(|w| w.2.max(1)).sum::<u64>()
            + self.synonyms.iter().map(|s| s.2.unwrap_or(0)).sum::<u64>()
            + self.functions.iter().map(|f| f.1.max(1)).sum::<u64>();
        let total = self.total.unwrap_or(sum).max(1);
        let cost = |freq: u64| -> u16 {
            let c = ((total as f64) / (freq.max(1) as f64)).ln() * COST_SCALE;
            c.round().clamp(0.0, 65534.0) as u16
        };

        // Parts of speech.
        let mut pos_names: Vec<&str> = self.words.iter().filter_map(|w| w.3.as_deref()).collect();
        pos_names.sort_unstable();
        pos_names.dedup();
        if pos_names.len() > NO_POS as usize {
            return Err(BuildError::TooManyPos);
        }

        // Entries, sorted by normalised form.
        let mut entries: Vec<Entry> = Vec::with_capacity(self.len());
        for (form, sign, freq, pos) in &self.words {
            let pos = match pos {
                Some(p) => pos_names
                    .binary_search(&p.as_str())
                    .map_or(NO_POS, |i| i as u8),
                None => NO_POS,
            };
            entries.push(Entry {
                form: self.normalize_form(form)?,
                kind: 0,
                pos,
                cost: cost(*freq),
                value: *sign,
            });
        }
        for (form, freq) in &self.functions {
            entries.push(Entry {
                form: self.normalize_form(form)?,
                kind: 2,
                pos: NO_POS,
                cost: cost(*freq),
                value: NONE32,
            });
        }
        let n_words_fn = entries.len();
        for (form, _, freq) in &self.synonyms {
            let c = freq.map_or(0, cost);
            entries.push(Entry {
                form: self.normalize_form(form)?,
                kind: 1,
                pos: NO_POS,
                cost: c,
                value: NONE32,
            });
        }
        // Resolve synonym bases by form before sorting moves things.
        let mut base_forms = Vec::with_capacity(self.synonyms.len());
        for (form, base, _) in &self.synonyms {
            base_forms.push((self.normalize_form(base)?, form.clone()));
        }
        let mut order: Vec<usize> = (0..entries.len()).collect();
        order.sort_by(|&a, &b| entries[a].form.as_bytes().cmp(entries[b].form.as_bytes()));
        for w in order.windows(2) {
            if entries[w[0]].form == entries[w[1]].form {
                return Err(BuildError::Duplicate {
                    form: entries[w[1]].form.clone(),
                });
            }
        }
        let mut rank = vec![0u32; entries.len()];
        for (r, &i) in order.iter().enumerate() {
            rank[i] = r as u32;
        }
        for (k, (base, form)) in base_forms.iter().enumerate() {
            let i = n_words_fn + k;
            let b = order
                .binary_search_by(|&j| entries[j].form.as_bytes().cmp(base.as_bytes()))
                .ok()
                .map(|r| order[r])
                .filter(|&j| entries[j].kind == 0)
                .ok_or_else(|| BuildError::MissingBase {
                    form: form.clone(),
                    base: base.clone(),
                })?;
            entries[i].value = rank[b];
            if self.synonyms[k].2.is_none() {
                entries[i].cost = entries[b].cost;
            }
        }
        if entries.len() >= NONE32 as usize {
            return Err(BuildError::TooLarge {
                what: "entry count",
            });
        }

        // Strings and the entry table.
        let mut strings = Vec::new();
        let mut entry_bytes = Vec::with_capacity(entries.len() * super::ENTRY_LEN);
        for &i in &order {
            let e = &entries[i];
            put_u32(&mut entry_bytes, strings.len() as u32);
            put_u16(&mut entry_bytes, e.form.len() as u16);
            entry_bytes.push(e.kind);
            entry_bytes.push(e.pos);
            put_u16(&mut entry_bytes, e.cost);
            put_u16(&mut entry_bytes, 0);
            put_u32(&mut entry_bytes, e.value);
            strings.extend_from_slice(e.form.as_bytes());
        }
        let strref = |strings: &mut Vec<u8>, out: &mut Vec<u8>, s: &str| {
            put_u32(out, strings.len() as u32);
            put_u16(out, s.len() as u16);
            strings.extend_from_slice(s.as_bytes());
        };
        let mut pos_bytes = Vec::new();
        for p in &pos_names {
            strref(&mut strings, &mut pos_bytes, p);
        }

        // Trie over the sorted forms, laid out breadth-first.
        struct TNode {
            children: BTreeMap<char, usize>,
            entry: u32,
        }
        let mut t = vec![TNode {
            children: BTreeMap::new(),
            entry: NONE32,
        }];
        for (r, &i) in order.iter().enumerate() {
            let mut node = 0;
            for c in entries[i].form.chars() {
                node = match t[node].children.get(&c) {
                    Some(&nx) => nx,
                    None => {
                        t.push(TNode {
                            children: BTreeMap::new(),
                            entry: NONE32,
                        });
                        let nx = t.len() - 1;
                        t[node].children.insert(c, nx);
                        nx
                    }
                };
            }
            t[node].entry = r as u32;
        }
        let mut bfs: Vec<(u32, usize)> = vec![(0, 0)];
        let mut trie = Vec::with_capacity(t.len() * super::NODE_LEN);
        let mut k = 0;
        while k < bfs.len() {
            let (label, id) = bfs[k];
            put_u32(&mut trie, label);
            put_u32(&mut trie, bfs.len() as u32);
            put_u32(&mut trie, t[id].entry);
            for (&c, &child) in &t[id].children {
                bfs.push((c as u32, child));
            }
            k += 1;
        }

        // Pinyin: syllable table, runs over consecutive code points (gaps up to 8 bridged), u16 index.
        let mut sylls: Vec<&str> = Vec::new();
        for (&ch, s) in &self.pinyin {
            if !(1..=8).contains(&s.len()) || !s.bytes().all(|b| b.is_ascii_lowercase()) {
                return Err(BuildError::BadSyllable {
                    ch,
                    syllable: s.clone(),
                });
            }
            sylls.push(s);
        }
        sylls.sort_unstable();
        sylls.dedup();
        if sylls.len() >= NONE16 as usize {
            return Err(BuildError::TooLarge {
                what: "syllable count",
            });
        }
        let mut syll_bytes = Vec::new();
        for s in &sylls {
            strref(&mut strings, &mut syll_bytes, s);
        }
        let mut runs: Vec<(u32, u32, u32)> = Vec::new();
        let mut index: Vec<u16> = Vec::new();
        for (&ch, s) in &self.pinyin {
            let u = ch as u32;
            let si = sylls
                .binary_search(&s.as_str())
                .map_or(NONE16, |i| i as u16);
            match runs.last_mut() {
                Some(r) if u - (r.0 + r.1) <= 8 => {
                    index.extend(std::iter::repeat_n(NONE16, (u - (r.0 + r.1)) as usize));
                    r.1 = u - r.0 + 1;
                }
                _ => runs.push((u, 1, index.len() as u32)),
            }
            index.push(si);
        }
        let mut run_bytes = Vec::new();
        for (first, count, base) in &runs {
            put_u32(&mut run_bytes, *first);
            put_u32(&mut run_bytes, *count);
            put_u32(&mut run_bytes, *base);
        }
        let mut index_bytes = Vec::with_capacity(index.len() * 2);
        for v in index {
            put_u16(&mut index_bytes, v);
        }
        let mut t2s = Vec::new();
        for (&a, &b) in &self.t2s {
            put_u32(&mut t2s, a as u32);
            put_u32(&mut t2s, b as u32);
        }
        let mut letters = Vec::new();
        for &v in &self.letters {
            put_u32(&mut letters, v);
        }
        // Review statuses: one byte per sign id up to the last one given a verdict.
        let n_statuses = self
            .verdicts
            .keys()
            .next_back()
            .map_or(0, |&k| k as u64 + 1);
        if n_statuses > MAX_REVIEWED_SIGNS as u64 {
            return Err(BuildError::TooLarge {
                what: "sign id of a review verdict",
            });
        }
        let mut statuses = vec![Verdict::code(None); n_statuses as usize];
        for (&sign, &v) in &self.verdicts {
            statuses[sign as usize] = Verdict::code(v);
        }
        if strings.len() > u32::MAX as usize / 2 {
            return Err(BuildError::TooLarge {
                what: "string pool",
            });
        }

        let sections: [&[u8]; SECTION_COUNT] = [
            &strings,
            &entry_bytes,
            &trie,
            &pos_bytes,
            &syll_bytes,
            &run_bytes,
            &index_bytes,
            &t2s,
            &letters,
            &statuses,
        ];
        let mut out =
            Vec::with_capacity(HEADER_LEN + sections.iter().map(|s| s.len()).sum::<usize>());
        out.extend_from_slice(&MAGIC);
        put_u16(&mut out, VERSION);
        put_u16(&mut out, SECTION_COUNT as u16);
        put_u32(&mut out, total.min(u32::MAX as u64) as u32);
        put_u16(&mut out, cost(1));
        put_u16(&mut out, 0);
        let mut at = HEADER_LEN;
        for s in &sections {
            put_u32(&mut out, at as u32);
            put_u32(&mut out, s.len() as u32);
            at += s.len();
        }
        for s in &sections {
            out.extend_from_slice(s);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lexicon::Lexicon;

    #[test]
    fn problems_are_all_found_at_once() {
        let mut b = LexiconBuilder::new();
        b.traditional('備', '备')
            .word("备", 1, 10, None)
            .word("準備", 2, 10, None)
            .word("准备", 3, 10, None)
            .word("備", 4, 10, None)
            .word("hello", 5, 10, None)
            .word("HELLO", 6, 10, None)
            .word("  ", 7, 1, None)
            .synonym("您好", "你好", None)
            .synonym("嗨", "hello", None);
        b.traditional('準', '准');
        let p = b.problems();
        let text: Vec<String> = p.iter().map(|e| e.to_string()).collect();
        assert_eq!(p.len(), 5, "{text:#?}");
        assert!(p.contains(&BuildError::Conflict {
            folded: "备".into(),
            written: vec!["备".into(), "備".into()]
        }));
        assert!(p.contains(&BuildError::Conflict {
            folded: "准备".into(),
            written: vec!["準備".into(), "准备".into()]
        }));
        assert!(p.contains(&BuildError::Conflict {
            folded: "hello".into(),
            written: vec!["hello".into(), "HELLO".into()]
        }));
        assert!(p.contains(&BuildError::EmptyForm));
        assert!(p.contains(&BuildError::MissingBase {
            form: "您好".into(),
            base: "你好".into()
        }));
        assert!(
            text[..]
                .iter()
                .any(|t| t.contains("\"备\", \"備\" are one form")),
            "{text:#?}"
        );
        // What `build` refuses, `problems` lists; what it builds, `problems` passes.
        assert!(b.build().is_err());
        assert!(testlex_like().problems().is_empty());
        assert!(testlex_like().build().is_ok());
    }

    fn testlex_like() -> LexiconBuilder {
        let mut b = LexiconBuilder::new();
        b.traditional('謝', '谢')
            .word("谢谢", 1, 10, Some("v"))
            .synonym("謝了", "谢谢", None)
            .function_word("的", 100);
        b
    }

    #[test]
    fn errors_name_the_form() {
        let mut b = LexiconBuilder::new();
        b.word("你好", 1, 10, None).word("你好", 2, 10, None);
        assert_eq!(
            b.build(),
            Err(BuildError::Duplicate {
                form: "你好".into()
            })
        );
        let mut b = LexiconBuilder::new();
        b.synonym("您好", "你好", None);
        assert!(matches!(b.build(), Err(BuildError::MissingBase { .. })));
        let mut b = LexiconBuilder::new();
        b.word("  ", 1, 1, None);
        assert_eq!(b.build(), Err(BuildError::EmptyForm));
        let mut b = LexiconBuilder::new();
        b.word(&"字".repeat(MAX_FORM_CHARS + 1), 1, 1, None);
        assert!(matches!(b.build(), Err(BuildError::FormTooLong { .. })));
        let mut b = LexiconBuilder::new();
        b.pinyin('张', "zhāng");
        assert!(matches!(b.build(), Err(BuildError::BadSyllable { .. })));
        let mut b = LexiconBuilder::new();
        b.function_word("的", 5).synonym("X", "的", None);
        assert!(matches!(b.build(), Err(BuildError::MissingBase { .. })));
    }

    #[test]
    fn empty_builds_and_parses() {
        let bytes = LexiconBuilder::new().build().unwrap();
        let lex = Lexicon::parse(&bytes).unwrap();
        assert!(lex.is_empty());
        assert_eq!(lex.trie_nodes(), 1);
        let mut out = Vec::new();
        lex.segment("abc 你好", &mut out).unwrap();
        assert_eq!(out.len(), 4);
    }

    #[test]
    fn forms_are_folded() {
        let mut b = LexiconBuilder::new();
        b.traditional('謝', '谢');
        assert_eq!(b.normalize_form(" Thank \t YOU ").unwrap(), "thank you");
        assert_eq!(b.normalize_form("謝謝").unwrap(), "谢谢");
        assert_eq!(b.normalize_form("ＡＢＣ").unwrap(), "abc");
    }
}
