//! The lexicon: vocabulary (glosses → sign ids), synonyms, omitted function words, the character → pinyin table,
//! the traditional → simplified table, the manual alphabet's letter signs, each sign's review verdict (by Deaf
//! signers), and [`Lexicon::segment`].
//!
//! A [`Lexicon`] reads its archive entry in place: [`Lexicon::parse`] checks every offset, index and string once,
//! then lookups read the bytes directly (no allocation; the only index built at open is a 512-byte filter of the
//! traditional characters). The byte layout is in `runtime/FORMAT.md` §7 (the one archive specification); the encoder,
//! [`LexiconBuilder`], is behind the `write` feature.

mod fingerspell;
mod normalize;
mod segment;
mod verdict;

#[cfg(feature = "write")]
mod encode;

#[cfg(feature = "write")]
pub use encode::{BuildError, LexiconBuilder};
pub use fingerspell::{Letter, Letters, LETTER_COUNT, MAX_LETTERS};
pub use normalize::{class, fold, is_han, Class};
pub use segment::{Overflow, Report, Segment, SegmentSink, Strength, Unit};
pub use verdict::Verdict;

use thiserror::Error;

/// The four bytes every lexicon entry starts with.
pub const MAGIC: [u8; 4] = *b"SLEX";
/// The layout version this code writes. It reads this one and every older one (see [`OLDEST_VERSION`]).
pub const VERSION: u16 = 2;
/// The oldest layout version this code reads: version 1 is version 2 without the `signs` section.
pub const OLDEST_VERSION: u16 = 1;
/// Number of sections in the section table (version 2).
pub const SECTION_COUNT: usize = 10;
/// Number of sections in a version 1 lexicon (no `signs`).
pub const SECTION_COUNT_V1: usize = 9;
/// Bytes before the first section (version 2): magic, version, count, total, unknown cost, reserved, section table.
pub const HEADER_LEN: usize = 16 + 8 * SECTION_COUNT;
/// Longest form, in characters, that the builder accepts and the matcher follows.
pub const MAX_FORM_CHARS: usize = 32;
/// Costs are `-ln(p)` in units of 1/`COST_SCALE` nat.
pub const COST_SCALE: f64 = 1024.0;
/// "Nothing here" in any u32 index field.
pub const NONE32: u32 = u32::MAX;
/// "No syllable" in the pinyin index.
pub const NONE16: u16 = u16::MAX;
/// "No part of speech" in an entry.
pub const NO_POS: u8 = u8::MAX;

pub(crate) const ENTRY_LEN: usize = 16;
pub(crate) const NODE_LEN: usize = 12;
pub(crate) const STRREF_LEN: usize = 6;
pub(crate) const RUN_LEN: usize = 12;
pub(crate) const T2S_LEN: usize = 8;

/// Section indices, in table order.
pub(crate) mod sec {
    pub const STRINGS: usize = 0;
    pub const ENTRIES: usize = 1;
    pub const TRIE: usize = 2;
    pub const POS: usize = 3;
    pub const SYLLABLES: usize = 4;
    pub const PINYIN_RUNS: usize = 5;
    pub const PINYIN_INDEX: usize = 6;
    pub const T2S: usize = 7;
    pub const LETTERS: usize = 8;
    pub const SIGNS: usize = 9;
    pub const NAMES: [&str; super::SECTION_COUNT] = [
        "strings",
        "entries",
        "trie",
        "pos",
        "syllables",
        "pinyin runs",
        "pinyin index",
        "t2s",
        "letters",
        "signs",
    ];
}

/// What went wrong reading a lexicon entry, and where.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum LexiconError {
    #[error("lexicon: {have} bytes, shorter than the {need}-byte header")]
    Truncated { need: usize, have: usize },
    #[error("lexicon: bad magic {0:?}, expected \"SLEX\"")]
    BadMagic([u8; 4]),
    #[error(
        "lexicon: version {0} not supported (this reader knows {OLDEST_VERSION} to {VERSION})"
    )]
    Version(u16),
    #[error("lexicon: {0} sections, expected {SECTION_COUNT_V1} (version 1) or {SECTION_COUNT} (version 2)")]
    SectionCount(u16),
    #[error("lexicon: section {name} at {offset}+{len} lies outside the {size}-byte entry")]
    SectionBounds {
        name: &'static str,
        offset: u32,
        len: u32,
        size: usize,
    },
    #[error("lexicon: section {name} is {len} bytes, not a multiple of its {record}-byte records")]
    SectionSize {
        name: &'static str,
        len: usize,
        record: usize,
    },
    #[error("lexicon: reserved field at byte {offset} is not 0")]
    Reserved { offset: usize },
    #[error("lexicon: entry {index}: {what}")]
    Entry { index: u32, what: &'static str },
    #[error("lexicon: trie node {index}: {what}")]
    Node { index: u32, what: &'static str },
    #[error("lexicon: {table} {index}: {what}")]
    Table {
        table: &'static str,
        index: u32,
        what: &'static str,
    },
}

/// Index of an entry (word, synonym or function word) in the lexicon; entries are sorted by form.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct WordId(pub u32);

/// What an entry is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WordKind {
    /// A gloss with its own sign.
    Word,
    /// Another form of a word; signed as its base.
    Synonym,
    /// A function word, omitted when signing.
    Function,
}

/// One entry, as read from the lexicon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Word<'a> {
    pub id: WordId,
    /// The stored (folded, simplified) form, e.g. `你好`, `thank you`.
    pub form: &'a str,
    pub kind: WordKind,
    /// The sign (clip index in the archive) for a word; for a synonym, its base's sign; none for function words.
    pub sign: Option<u32>,
    /// For a synonym, the word it stands for.
    pub base: Option<WordId>,
    /// `-ln(freq / total)` in 1/1024 nat.
    pub cost: u16,
    /// Part of speech, as the source gave it (e.g. jieba's `n`, `v`).
    pub pos: Option<&'a str>,
}

/// A lexicon read in place from its archive entry.
#[derive(Clone)]
pub struct Lexicon<'a> {
    strings: &'a [u8],
    entries: &'a [u8],
    /// Trie nodes (label, first child, entry; u32 LE each), whole records only (checked at parse).
    trie: &'a [[u8; NODE_LEN]],
    pos: &'a [u8],
    syllables: &'a [u8],
    runs: &'a [u8],
    pinyin: &'a [u8],
    t2s: &'a [u8],
    letters: &'a [u8],
    /// Review status, one byte per sign id (empty in a version 1 lexicon).
    signs: &'a [u8],
    n_entries: u32,
    n_nodes: u32,
    total: u32,
    unknown_cost: u16,
    /// Filter over traditional characters (bit `c & 4095`), so most characters skip the t2s search.
    trad_filter: [u64; 64],
    /// For the root's children: how many have a label below `b << 6`, for each `b` in 0..=1024 (BMP buckets),
    /// so a first character is found among a handful of siblings instead of thousands.
    root_bucket: [u32; ROOT_BUCKETS + 1],
    /// Bit `c & 63` of word `c >> 6` is set when the root has a child labelled `c` (BMP only): with
    /// `root_bucket` as the rank, a first character's node is found in O(1), the hot path of segmentation.
    root_bits: [u64; ROOT_BUCKETS],
}

const ROOT_BUCKETS: usize = 1024;

impl core::fmt::Debug for Lexicon<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Lexicon")
            .field("entries", &self.n_entries)
            .field("trie_nodes", &self.n_nodes)
            .field("pinyin_chars", &(self.pinyin.len() / 2))
            .field("t2s", &(self.t2s.len() / T2S_LEN))
            .field("review_statuses", &self.signs.len())
            .field("total", &self.total)
            .finish()
    }
}

/// The `u32` at `off`, 0 past the end (the tables are validated at parse; a lookup never panics).
#[inline]
pub(crate) fn rd_u32(s: &[u8], off: usize) -> u32 {
    crate::bytes::u32_at(s, off).unwrap_or(0)
}

/// The `u16` at `off`, 0 past the end.
#[inline]
pub(crate) fn rd_u16(s: &[u8], off: usize) -> u16 {
    crate::bytes::u16_at(s, off).unwrap_or(0)
}

fn str_at(strings: &[u8], off: u32, len: usize) -> Option<&str> {
    let start = off as usize;
    let bytes = strings.get(start..start.checked_add(len)?)?;
    core::str::from_utf8(bytes).ok()
}

impl<'a> Lexicon<'a> {
    /// Read a lexicon from its entry bytes, checking everything later reads rely on. Never panics.
    pub fn parse(bytes: &'a [u8]) -> Result<Lexicon<'a>, LexiconError> {
        // The shortest header (version 1) first, then the version's own length.
        let v1_header = 16 + 8 * SECTION_COUNT_V1;
        if bytes.len() < v1_header {
            return Err(LexiconError::Truncated {
                need: v1_header,
                have: bytes.len(),
            });
        }
        let magic = [bytes[0], bytes[1], bytes[2], bytes[3]];
        if magic != MAGIC {
            return Err(LexiconError::BadMagic(magic));
        }
        let version = rd_u16(bytes, 4);
        if !(OLDEST_VERSION..=VERSION).contains(&version) {
            return Err(LexiconError::Version(version));
        }
        let sections = if version == 1 {
            SECTION_COUNT_V1
        } else {
            SECTION_COUNT
        };
        let count = rd_u16(bytes, 6);
        if count as usize != sections {
            return Err(LexiconError::SectionCount(count));
        }
        let header = 16 + 8 * sections;
        if bytes.len() < header {
            return Err(LexiconError::Truncated {
                need: header,
                have: bytes.len(),
            });
        }
        let total = rd_u32(bytes, 8);
        let unknown_cost = rd_u16(bytes, 12);
        if rd_u16(bytes, 14) != 0 {
            return Err(LexiconError::Reserved { offset: 14 });
        }
        let mut s: [&[u8]; SECTION_COUNT] = [&[]; SECTION_COUNT];
        for (i, slot) in s.iter_mut().enumerate().take(sections) {
            let offset = rd_u32(bytes, 16 + 8 * i);
            let len = rd_u32(bytes, 20 + 8 * i);
            let range = (offset as usize)..(offset as usize).saturating_add(len as usize);
            *slot = bytes.get(range).ok_or(LexiconError::SectionBounds {
                name: sec::NAMES[i],
                offset,
                len,
                size: bytes.len(),
            })?;
        }
        let record = |i: usize, rec: usize| -> Result<u32, LexiconError> {
            let len = s[i].len();
            if !len.is_multiple_of(rec) || len / rec > NONE32 as usize - 1 {
                return Err(LexiconError::SectionSize {
                    name: sec::NAMES[i],
                    len,
                    record: rec,
                });
            }
            Ok((len / rec) as u32)
        };
        let n_entries = record(sec::ENTRIES, ENTRY_LEN)?;
        let n_nodes = record(sec::TRIE, NODE_LEN)?;
        let n_pos = record(sec::POS, STRREF_LEN)?;
        let n_syll = record(sec::SYLLABLES, STRREF_LEN)?;
        record(sec::PINYIN_RUNS, RUN_LEN)?;
        record(sec::PINYIN_INDEX, 2)?;
        record(sec::T2S, T2S_LEN)?;
        record(sec::SIGNS, 1)?;
        if s[sec::LETTERS].len() != 4 * LETTER_COUNT {
            return Err(LexiconError::SectionSize {
                name: "letters",
                len: s[sec::LETTERS].len(),
                record: 4 * LETTER_COUNT,
            });
        }
        let lex = Lexicon {
            strings: s[sec::STRINGS],
            entries: s[sec::ENTRIES],
            trie: s[sec::TRIE].as_chunks::<NODE_LEN>().0,
            pos: s[sec::POS],
            syllables: s[sec::SYLLABLES],
            runs: s[sec::PINYIN_RUNS],
            pinyin: s[sec::PINYIN_INDEX],
            t2s: s[sec::T2S],
            letters: s[sec::LETTERS],
            signs: s[sec::SIGNS],
            n_entries,
            n_nodes,
            total,
            unknown_cost,
            trad_filter: [0; 64],
            root_bucket: [0; ROOT_BUCKETS + 1],
            root_bits: [0; ROOT_BUCKETS],
        };
        lex.check_strings("pos", lex.pos, n_pos, |_| true)?;
        lex.check_strings("syllable", lex.syllables, n_syll, |t| {
            (1..=8).contains(&t.len()) && t.bytes().all(|b| b.is_ascii_lowercase())
        })?;
        if n_pos > NO_POS as u32 {
            return Err(LexiconError::Table {
                table: "pos",
                index: n_pos,
                what: "more than 255 tags",
            });
        }
        lex.check_entries(n_pos)?;
        lex.check_trie()?;
        lex.check_pinyin(n_syll)?;
        lex.check_statuses()?;
        let mut lex = lex;
        lex.check_t2s()?;
        lex.index_root();
        Ok(lex)
    }

    fn check_strings(
        &self,
        table: &'static str,
        refs: &[u8],
        n: u32,
        ok: impl Fn(&str) -> bool,
    ) -> Result<(), LexiconError> {
        for i in 0..n {
            let o = i as usize * STRREF_LEN;
            let t = str_at(self.strings, rd_u32(refs, o), rd_u16(refs, o + 4) as usize);
            if !t.is_some_and(&ok) {
                return Err(LexiconError::Table {
                    table,
                    index: i,
                    what: "bad string",
                });
            }
        }
        Ok(())
    }

    fn check_entries(&self, n_pos: u32) -> Result<(), LexiconError> {
        let mut prev: &[u8] = &[];
        for i in 0..self.n_entries {
            let err = |what| LexiconError::Entry { index: i, what };
            let o = i as usize * ENTRY_LEN;
            let e = &self.entries[o..o + ENTRY_LEN];
            let form = str_at(self.strings, rd_u32(e, 0), rd_u16(e, 4) as usize)
                .ok_or(err("form outside strings or not UTF-8"))?;
            if form.is_empty() {
                return Err(err("empty form"));
            }
            if i > 0 && form.as_bytes() <= prev {
                return Err(err("forms not strictly sorted"));
            }
            prev = form.as_bytes();
            let kind = e[6];
            let pos = e[7];
            if rd_u16(e, 10) != 0 {
                return Err(err("reserved field is not 0"));
            }
            if pos != NO_POS && pos as u32 >= n_pos {
                return Err(err("part of speech out of range"));
            }
            let value = rd_u32(e, 12);
            match kind {
                0 | 2 => {}
                1 => {
                    if value >= self.n_entries
                        || self.entries.get(value as usize * ENTRY_LEN + 6) != Some(&0)
                    {
                        return Err(err("synonym base is not a word"));
                    }
                }
                _ => return Err(err("unknown kind")),
            }
        }
        Ok(())
    }

    fn check_trie(&self) -> Result<(), LexiconError> {
        let n = self.n_nodes;
        if n == 0 {
            return Err(LexiconError::Node {
                index: 0,
                what: "no root",
            });
        }
        let mut prev_fc = 0u32;
        for i in 0..n {
            let err = |what| LexiconError::Node { index: i, what };
            let (label, fc, entry) = self.node(i);
            if i == 0 && label != 0 {
                return Err(err("root has a label"));
            }
            if i > 0 && char::from_u32(label).is_none() {
                return Err(err("label is not a character"));
            }
            if entry != NONE32 && entry >= self.n_entries {
                return Err(err("entry out of range"));
            }
            let end = self.child_end(i);
            if fc < prev_fc || fc > end || end > n {
                return Err(err("child range out of order"));
            }
            if fc < end && fc <= i {
                return Err(err("child before its parent"));
            }
            prev_fc = fc;
            let mut last = 0u32;
            for c in fc..end {
                let l = self.node(c).0;
                if c > fc && l <= last {
                    return Err(err("children not sorted"));
                }
                last = l;
            }
        }
        Ok(())
    }

    fn check_pinyin(&self, n_syll: u32) -> Result<(), LexiconError> {
        let n_runs = (self.runs.len() / RUN_LEN) as u32;
        let n_idx = (self.pinyin.len() / 2) as u64;
        let mut next_free = 0u64;
        for r in 0..n_runs {
            let err = |what| LexiconError::Table {
                table: "pinyin run",
                index: r,
                what,
            };
            let o = r as usize * RUN_LEN;
            let first = rd_u32(self.runs, o) as u64;
            let count = rd_u32(self.runs, o + 4) as u64;
            let base = rd_u32(self.runs, o + 8) as u64;
            if first < next_free {
                return Err(err("runs overlap or are unsorted"));
            }
            next_free = first + count;
            if count == 0 || first + count > 0x11_0000 || base + count > n_idx {
                return Err(err("run out of range"));
            }
        }
        for i in 0..n_idx as u32 {
            let v = rd_u16(self.pinyin, i as usize * 2);
            if v != NONE16 && v as u32 >= n_syll {
                return Err(LexiconError::Table {
                    table: "pinyin index",
                    index: i,
                    what: "syllable out of range",
                });
            }
        }
        Ok(())
    }

    fn check_statuses(&self) -> Result<(), LexiconError> {
        match self
            .signs
            .iter()
            .position(|&b| Verdict::from_code(b).is_none())
        {
            Some(i) => Err(LexiconError::Table {
                table: "review status",
                index: i as u32,
                what: "unknown review status",
            }),
            None => Ok(()),
        }
    }

    fn index_root(&mut self) {
        let (_, fc, _) = self.node(0);
        let end = self.child_end(0);
        let mut b = 0usize;
        for k in fc..end {
            let label = self.node(k).0;
            let bucket = (label >> 6) as usize;
            if bucket < ROOT_BUCKETS {
                self.root_bits[bucket] |= 1 << (label & 63);
            }
            while b <= bucket.min(ROOT_BUCKETS) {
                self.root_bucket[b] = k - fc;
                b += 1;
            }
        }
        while b <= ROOT_BUCKETS {
            self.root_bucket[b] = end - fc;
            b += 1;
        }
    }

    fn check_t2s(&mut self) -> Result<(), LexiconError> {
        let n = (self.t2s.len() / T2S_LEN) as u32;
        let mut last = 0u32;
        for i in 0..n {
            let err = |what| LexiconError::Table {
                table: "t2s",
                index: i,
                what,
            };
            let t = rd_u32(self.t2s, i as usize * T2S_LEN);
            let s = rd_u32(self.t2s, i as usize * T2S_LEN + 4);
            if char::from_u32(t).is_none() || char::from_u32(s).is_none() {
                return Err(err("not a character"));
            }
            if i > 0 && t <= last {
                return Err(err("not strictly sorted"));
            }
            last = t;
            let bit = (t & 4095) as usize;
            self.trad_filter[bit >> 6] |= 1 << (bit & 63);
        }
        Ok(())
    }

    // ---- raw readers (all bounds-checked; out-of-range reads give 0 / NONE, never panic) ----

    /// Field `f` (0 label, 1 first child, 2 entry) of node `i`; out of range reads NONE.
    #[inline]
    fn node_field(&self, i: u32, f: usize) -> u32 {
        match self.trie.get(i as usize) {
            Some(n) => crate::bytes::u32_at(n, f * 4).unwrap_or(NONE32),
            None => NONE32,
        }
    }

    #[inline]
    pub(crate) fn node(&self, i: u32) -> (u32, u32, u32) {
        (
            self.node_field(i, 0),
            self.node_field(i, 1),
            self.node_field(i, 2),
        )
    }

    #[inline]
    fn child_end(&self, i: u32) -> u32 {
        if i + 1 < self.n_nodes {
            self.node_field(i + 1, 1)
        } else {
            self.n_nodes
        }
    }

    /// The trie child of node `i` labelled `c`.
    #[inline]
    pub(crate) fn child(&self, i: u32, c: char) -> Option<u32> {
        let lo = self.node_field(i, 1);
        let c = c as u32;
        let b = (c >> 6) as usize;
        if i == 0 && b < ROOT_BUCKETS {
            // Labels are strictly sorted, so a set bit's rank among the root's children is its index.
            let bits = self.root_bits[b];
            if bits & (1 << (c & 63)) == 0 {
                return None;
            }
            let below = (bits & ((1u64 << (c & 63)) - 1)).count_ones();
            return Some(lo + self.root_bucket[b] + below);
        }
        let mut lo = lo;
        let hi = self.child_end(i);
        if i == 0 {
            lo = lo.saturating_add(self.root_bucket[ROOT_BUCKETS]);
        }
        if lo >= hi {
            return None;
        }
        // Branch-free lower bound (a branch here would mispredict half the time): `base` ends on the last
        // child whose label is <= c.
        let (mut base, mut size) = (lo, hi - lo);
        while size > 1 {
            let half = size / 2;
            let mid = base + half;
            let le = self.node_field(mid, 0) <= c;
            base = core::hint::select_unpredictable(le, mid, base);
            size -= half;
        }
        (self.node_field(base, 0) == c).then_some(base)
    }

    /// The entry ending at trie node `i`, if any (parse checked every entry index).
    #[inline]
    pub(crate) fn node_entry(&self, i: u32) -> Option<WordId> {
        let e = self.node_field(i, 2);
        (e != NONE32).then_some(WordId(e))
    }

    #[inline]
    pub(crate) fn entry_kind_value(&self, id: WordId) -> (u8, u32) {
        let o = id.0 as usize * ENTRY_LEN;
        (
            self.entries.get(o + 6).copied().unwrap_or(2),
            rd_u32(self.entries, o + 12),
        )
    }

    #[inline]
    pub(crate) fn entry_cost(&self, id: WordId) -> u16 {
        rd_u16(self.entries, id.0 as usize * ENTRY_LEN + 8)
    }

    // ---- public lookups ----

    /// Number of entries (words, synonyms and function words).
    pub fn len(&self) -> usize {
        self.n_entries as usize
    }

    /// True when there are no entries.
    pub fn is_empty(&self) -> bool {
        self.n_entries == 0
    }

    /// Number of trie nodes.
    pub fn trie_nodes(&self) -> usize {
        self.n_nodes as usize
    }

    /// Number of characters with a pinyin syllable slot.
    pub fn pinyin_chars(&self) -> usize {
        self.pinyin.len() / 2
    }

    /// Number of traditional → simplified pairs.
    pub fn t2s_pairs(&self) -> usize {
        self.t2s.len() / T2S_LEN
    }

    /// Sum of the source frequencies the costs are relative to.
    pub fn total_freq(&self) -> u32 {
        self.total
    }

    /// Cost of a single character that is no word (spelled): `ln(total)` in 1/1024 nat.
    pub fn unknown_cost(&self) -> u16 {
        self.unknown_cost
    }

    /// The entry `id`.
    pub fn word(&self, id: WordId) -> Option<Word<'a>> {
        if id.0 >= self.n_entries {
            return None;
        }
        let o = id.0 as usize * ENTRY_LEN;
        let e = self.entries.get(o..o + ENTRY_LEN)?;
        let form = str_at(self.strings, rd_u32(e, 0), rd_u16(e, 4) as usize)?;
        let pos = match e[7] {
            NO_POS => None,
            p => {
                let r = p as usize * STRREF_LEN;
                str_at(
                    self.strings,
                    rd_u32(self.pos, r),
                    rd_u16(self.pos, r + 4) as usize,
                )
            }
        };
        let value = rd_u32(e, 12);
        let (kind, sign, base) = match e[6] {
            0 => (WordKind::Word, Some(value), None),
            1 => (
                WordKind::Synonym,
                Some(self.entry_kind_value(WordId(value)).1),
                Some(WordId(value)),
            ),
            _ => (WordKind::Function, None, None),
        };
        Some(Word {
            id,
            form,
            kind,
            sign,
            base,
            cost: rd_u16(e, 8),
            pos,
        })
    }

    /// The entry whose stored form is exactly `form` (already folded and simplified), by binary search.
    pub fn lookup(&self, form: &str) -> Option<WordId> {
        let (mut lo, mut hi) = (0u32, self.n_entries);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            let o = mid as usize * ENTRY_LEN;
            let f = str_at(
                self.strings,
                rd_u32(self.entries, o),
                rd_u16(self.entries, o + 4) as usize,
            )?;
            match f.as_bytes().cmp(form.as_bytes()) {
                core::cmp::Ordering::Less => lo = mid + 1,
                core::cmp::Ordering::Greater => hi = mid,
                core::cmp::Ordering::Equal => return Some(WordId(mid)),
            }
        }
        None
    }

    /// The entry for `text` after the segmenter's folding (case, width, traditional → simplified, whitespace).
    pub fn find(&self, text: &str) -> Option<WordId> {
        let mut node = 0u32;
        let mut space = false;
        for c in text.trim().chars() {
            let f = self.normalize(c);
            if f.is_whitespace() {
                space = true;
                continue;
            }
            if space {
                node = self.child(node, ' ')?;
                space = false;
            }
            node = self.child(node, f)?;
        }
        self.node_entry(node)
    }

    /// [`Lexicon::normalize`] for a character of class Han, `None` for any other: the segmenter's inner loop,
    /// with the common case (the CJK unified block, which folding leaves alone) first.
    #[inline(always)]
    pub(crate) fn normalize_han(&self, c: char) -> Option<char> {
        if ('\u{4E00}'..='\u{9FFF}').contains(&c) {
            return Some(self.simplify(c));
        }
        let f = self.normalize(c);
        (normalize::class(f) == normalize::Class::Han).then_some(f)
    }

    /// The simplified form of a traditional character, or the character itself.
    #[inline]
    pub fn simplify(&self, c: char) -> char {
        let u = c as u32;
        let bit = (u & 4095) as usize;
        if self.trad_filter[bit >> 6] & (1 << (bit & 63)) == 0 {
            return c;
        }
        let (mut lo, mut hi) = (0usize, self.t2s.len() / T2S_LEN);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            let t = rd_u32(self.t2s, mid * T2S_LEN);
            match t.cmp(&u) {
                core::cmp::Ordering::Less => lo = mid + 1,
                core::cmp::Ordering::Greater => hi = mid,
                core::cmp::Ordering::Equal => {
                    return char::from_u32(rd_u32(self.t2s, mid * T2S_LEN + 4)).unwrap_or(c);
                }
            }
        }
        c
    }

    /// [`fold`] then, for Han characters, [`Lexicon::simplify`].
    #[inline]
    pub fn normalize(&self, c: char) -> char {
        let f = fold(c);
        if (f as u32) >= 0x3000 && is_han(f) {
            self.simplify(f)
        } else {
            f
        }
    }

    /// The most common plain pinyin of a character (traditional characters are simplified first), e.g. 张 → `zhang`.
    pub fn pinyin(&self, c: char) -> Option<&'a str> {
        let u = self.normalize(c) as u32;
        let n_runs = self.runs.len() / RUN_LEN;
        // Last run whose first char is <= u.
        let (mut lo, mut hi) = (0usize, n_runs);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if rd_u32(self.runs, mid * RUN_LEN) <= u {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        let r = lo.checked_sub(1)? * RUN_LEN;
        let first = rd_u32(self.runs, r);
        let count = rd_u32(self.runs, r + 4);
        let base = rd_u32(self.runs, r + 8);
        if u - first >= count {
            return None;
        }
        let s = rd_u16(self.pinyin, (base as usize + (u - first) as usize) * 2);
        if s == NONE16 {
            return None;
        }
        let o = s as usize * STRREF_LEN;
        str_at(
            self.strings,
            rd_u32(self.syllables, o),
            rd_u16(self.syllables, o + 4) as usize,
        )
    }

    /// Number of signs with a review status (sign ids `0..n`; zero for a version 1 lexicon).
    pub fn review_statuses(&self) -> usize {
        self.signs.len()
    }

    /// The review verdict on sign `sign` (a clip index), if Deaf signers have judged it.
    #[inline]
    pub fn verdict(&self, sign: u32) -> Option<Verdict> {
        Verdict::from_code(*self.signs.get(sign as usize)?).flatten()
    }

    /// The sign of a manual-alphabet letter or number, if the dictionary has it.
    pub fn letter_sign(&self, l: Letter) -> Option<u32> {
        let v = rd_u32(self.letters, l as usize * 4);
        (v != NONE32 && (l as usize) < LETTER_COUNT).then_some(v)
    }
}

#[cfg(all(test, feature = "write"))]
pub(crate) mod testlex;

#[cfg(all(test, feature = "write"))]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_lookups() {
        let bytes = testlex::build();
        let lex = Lexicon::parse(&bytes).unwrap();
        let id = lex.lookup("你好").unwrap();
        let w = lex.word(id).unwrap();
        assert_eq!(w.form, "你好");
        assert_eq!(w.kind, WordKind::Word);
        assert!(w.sign.is_some());
        let syn = lex.word(lex.lookup("您好").unwrap()).unwrap();
        assert_eq!(syn.kind, WordKind::Synonym);
        assert_eq!(syn.base, Some(id));
        assert_eq!(syn.sign, w.sign);
        assert_eq!(
            lex.word(lex.lookup("的").unwrap()).unwrap().kind,
            WordKind::Function
        );
        assert_eq!(lex.find("Thank   YOU"), lex.lookup("thank you"));
        assert_eq!(lex.find("謝謝"), lex.lookup("谢谢"));
        assert_eq!(lex.pinyin('张'), Some("zhang"));
        assert_eq!(lex.pinyin('張'), Some("zhang"));
        assert_eq!(lex.pinyin('a'), None);
        assert_eq!(lex.simplify('們'), '们');
        assert_eq!(lex.simplify('们'), '们');
        assert_eq!(lex.letter_sign(Letter::Zh), Some(1026));
        assert_eq!(lex.word(WordId(u32::MAX)), None);
        assert_eq!(lex.word(id).unwrap().pos, Some("l"));
    }

    /// A version 1 lexicon of the same content: no `signs` section, a 9-entry section table.
    fn as_version_1(v2: &[u8]) -> Vec<u8> {
        let mut out = v2[..16].to_vec();
        out[4..6].copy_from_slice(&1u16.to_le_bytes());
        out[6..8].copy_from_slice(&(SECTION_COUNT_V1 as u16).to_le_bytes());
        for i in 0..SECTION_COUNT_V1 {
            let off = rd_u32(v2, 16 + 8 * i) - 8;
            out.extend_from_slice(&off.to_le_bytes());
            out.extend_from_slice(&v2[20 + 8 * i..24 + 8 * i]);
        }
        let signs = rd_u32(v2, 16 + 8 * sec::SIGNS) as usize;
        out.extend_from_slice(&v2[HEADER_LEN..signs]);
        out
    }

    #[test]
    fn review_statuses_round_trip_and_version_1_still_reads() {
        let mut b = testlex::builder();
        b.sign_verdict(100, Some(Verdict::Right))
            .sign_verdict(102, Some(Verdict::Wrong))
            .sign_verdict(1003, None)
            .sign_verdict(101, Some(Verdict::Unsure));
        let bytes = b.build().unwrap();
        let lex = Lexicon::parse(&bytes).unwrap();
        assert_eq!(lex.review_statuses(), 1004);
        assert_eq!(lex.verdict(100), Some(Verdict::Right));
        assert_eq!(lex.verdict(101), Some(Verdict::Unsure));
        assert_eq!(lex.verdict(102), Some(Verdict::Wrong));
        // Signs without a verdict of their own, and past the table, are unreviewed.
        assert_eq!(lex.verdict(5), None);
        assert_eq!(lex.verdict(1003), None);
        assert_eq!(lex.verdict(1004), None);
        assert_eq!(lex.verdict(u32::MAX), None);

        // Version 1 (no statuses) parses and segments exactly as before.
        let v1 = as_version_1(&bytes);
        let old = Lexicon::parse(&v1).unwrap();
        assert_eq!(old.review_statuses(), 0);
        assert_eq!(old.verdict(102), None);
        assert_eq!(old.len(), lex.len());
        let (mut a, mut c) = (Vec::new(), Vec::new());
        let text = "研究生命起源。Thank you, 謝謝 张三";
        lex.segment(text, &mut a).unwrap();
        old.segment(text, &mut c).unwrap();
        assert_eq!(a, c);
        // A version 1 header that claims 10 sections, and an unknown status, are refused.
        let mut bad = v1.clone();
        bad[6] = SECTION_COUNT as u8;
        assert!(matches!(
            Lexicon::parse(&bad),
            Err(LexiconError::SectionCount(10))
        ));
        let mut bad = bytes.clone();
        let statuses = rd_u32(&bytes, 16 + 8 * sec::SIGNS) as usize;
        bad[statuses + 100] = 7;
        assert!(matches!(
            Lexicon::parse(&bad),
            Err(LexiconError::Table {
                table: "review status",
                index: 100,
                ..
            })
        ));
    }

    #[test]
    fn deterministic() {
        assert_eq!(testlex::build(), testlex::build());
    }

    #[test]
    fn header_errors() {
        let bytes = testlex::build();
        assert!(matches!(
            Lexicon::parse(&bytes[..10]),
            Err(LexiconError::Truncated { .. })
        ));
        let mut b = bytes.clone();
        b[0] = b'X';
        assert!(matches!(Lexicon::parse(&b), Err(LexiconError::BadMagic(_))));
        let mut b = bytes.clone();
        b[4] = 9;
        assert!(matches!(Lexicon::parse(&b), Err(LexiconError::Version(9))));
        b[4] = 0;
        assert!(matches!(Lexicon::parse(&b), Err(LexiconError::Version(0))));
        let mut b = bytes.clone();
        b[16 + 8 * sec::TRIE + 4] = 0xFF;
        assert!(Lexicon::parse(&b).is_err());
    }

    /// The lexicon has no checksum of its own (the archive's CRC-32 covers it: see
    /// `format::tests::every_flip_in_an_entry_is_caught`). Where its layout can tell, a flip is
    /// an error: every bit of the magic, version, section count and reserved fields, of the
    /// letters section's length (exactly 164), of the root's label (0), of every entry's kind
    /// above its low two bits (0, 1 or 2) and of its reserved field, and every cut. Other flips
    /// may parse (a cost, a sign id, a pinyin slot can hold any value): then the lexicon must
    /// still segment any text into contiguous pieces that cover it.
    #[test]
    fn corruption_is_detected_where_the_layout_can_tell() {
        let bytes = testlex::build();
        let flipped = |at: usize, bit: u32| {
            let mut b = bytes.clone();
            b[at] ^= 1 << bit;
            Lexicon::parse(&b).map(|_| ())
        };
        let section = |i: usize| {
            let o = rd_u32(&bytes, 16 + 8 * i) as usize;
            o..o + rd_u32(&bytes, 20 + 8 * i) as usize
        };
        let mut must_fail: Vec<(usize, u32)> = Vec::new();
        for at in (0..8)
            .chain(14..16)
            .chain(20 + 8 * sec::LETTERS..24 + 8 * sec::LETTERS)
        {
            must_fail.extend((0..8).map(|bit| (at, bit)));
        }
        let root = section(sec::TRIE).start;
        must_fail.extend((0..32).map(|bit| (root + bit as usize / 8, bit % 8)));
        for e in section(sec::ENTRIES).step_by(ENTRY_LEN) {
            must_fail.extend((2..8).map(|bit| (e + 6, bit)));
            must_fail.extend((0..16).map(|bit| (e + 10 + bit as usize / 8, bit % 8)));
        }
        for &(at, bit) in &must_fail {
            assert!(flipped(at, bit).is_err(), "byte {at} bit {bit}");
        }
        for cut in 0..bytes.len() {
            assert!(Lexicon::parse(&bytes[..cut]).is_err(), "cut at {cut}");
        }

        let text = "研究生命起源。他说的确实在理！Thank you, 謝謝 ZHANG 123 😀 ＡＢＣ";
        let mut out = Vec::new();
        let mut seed = 0x9E37_79B9_7F4A_7C15u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        let mut parsed = 0;
        for _ in 0..3000 {
            let mut b = bytes.clone();
            let flips = 1 + (rnd() % 4) as usize;
            for _ in 0..flips {
                let i = (rnd() as usize) % b.len();
                b[i] ^= 1 << (rnd() % 8);
            }
            if let Ok(lex) = Lexicon::parse(&b) {
                parsed += 1;
                out.clear();
                lex.segment(text, &mut out).unwrap();
                segment::assert_covers(text, &out);
                for c in text.chars() {
                    let _ = lex.pinyin(c);
                }
                for i in 0..lex.len() as u32 + 2 {
                    let _ = lex.word(WordId(i));
                }
            }
        }
        assert!(
            parsed > 0,
            "some flips land in costs or sign ids and still parse"
        );
    }
}
