//! Text → units: dictionary words, synonyms, fingerspelled units, omitted function words, pauses, spaces, skips.
//!
//! Han runs are segmented by the cheapest path (sum of `-ln p` unigram costs) through the DAG of every entry that
//! matches at every character, with single non-word characters as costly spelled fallback nodes; the DP runs over
//! fixed windows cut where no word spans the cut, so memory is a fixed stack array and time is linear. Latin text
//! is folded (case, width) and matched by longest entry (entries may contain single spaces: `thank you`).

use core::ops::Range;

use super::normalize::{class, Class};
use super::{Letter, Letters, Lexicon, WordId, MAX_FORM_CHARS};

/// How long a pause is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Strength {
    /// Comma, enumeration comma 、, semicolon, colon, ellipsis.
    Short,
    /// Full stop, exclamation and question marks.
    Long,
}

/// What a piece of the input becomes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Unit {
    /// A dictionary word.
    Sign { word: WordId },
    /// A synonym entry `word`, signed as `base`.
    Synonym { word: WordId, base: WordId },
    /// Fingerspelled: one Han character by its pinyin, a Latin word (or up to [`super::MAX_LETTERS`] of its
    /// letters), or a digit string by number signs.
    Spell { letters: Letters },
    /// A function word, not signed.
    Omit { word: WordId },
    /// Punctuation: a pause; `question` when a question mark is in it.
    Pause { strength: Strength, question: bool },
    /// Whitespace: no sign.
    Space,
    /// Something nothing can sign (emoji, symbols, other scripts, characters without pinyin).
    Skip,
}

/// A unit with the byte range of the input it came from. The ranges of one call's output are contiguous and cover
/// the input exactly.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Segment {
    pub src: Range<usize>,
    pub unit: Unit,
}

/// Where segments go: a `Vec` (grows) or a `heapless::Vec` (fixed; `push` fails when full).
pub trait SegmentSink {
    /// Append one segment; false when there is no room.
    fn push_segment(&mut self, seg: Segment) -> bool;
}

impl SegmentSink for Vec<Segment> {
    #[inline]
    fn push_segment(&mut self, seg: Segment) -> bool {
        self.push(seg);
        true
    }
}

impl<const N: usize> SegmentSink for heapless::Vec<Segment, N> {
    #[inline]
    fn push_segment(&mut self, seg: Segment) -> bool {
        self.push(seg).is_ok()
    }
}

/// The output buffer filled up; `at` is the byte offset of the first segment that did not fit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("segment buffer full at byte {at}")]
pub struct Overflow {
    pub at: usize,
}

/// Counts over one call.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Report {
    /// Segments written.
    pub segments: usize,
    /// `Sign` and `Synonym` segments.
    pub signs: usize,
    /// `Spell` segments.
    pub spelled: usize,
    /// `Skip` segments (what could not be signed).
    pub skipped: usize,
}

/// Positions (characters + 1) of the DP window for Han runs; runs longer than the window less
/// [`MAX_FORM_CHARS`] are cut where no word spans the cut.
const BIG: usize = 289;
/// Windows for the rest of a short text (fewer bytes than this, so it fits): short messages clear less stack.
const SMALL: usize = 64;
const MID: usize = 160;
const INF: u32 = u32::MAX;
const FALLBACK: u32 = u32::MAX;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Mode {
    Scored,
    Fmm,
}

struct Out<'o, S: SegmentSink> {
    sink: &'o mut S,
    report: Report,
}

impl<S: SegmentSink> Out<'_, S> {
    #[inline]
    fn push(&mut self, src: Range<usize>, unit: Unit) -> Result<(), Overflow> {
        let at = src.start;
        match unit {
            Unit::Sign { .. } | Unit::Synonym { .. } => self.report.signs += 1,
            Unit::Spell { .. } => self.report.spelled += 1,
            Unit::Skip => self.report.skipped += 1,
            _ => {}
        }
        if self.sink.push_segment(Segment { src, unit }) {
            self.report.segments += 1;
            Ok(())
        } else {
            Err(Overflow { at })
        }
    }
}

/// Scratch for one Han window of `N - 1` characters, on the stack.
struct Window<const N: usize> {
    /// Byte offset (in the input) of each character, and of the end of the last one.
    off: [u32; N],
    /// Normalised characters.
    ch: [char; N],
    /// Cheapest cost to reach each position.
    best: [u32; N],
    /// For each position: where the cheapest edge into it starts, and its entry (or FALLBACK).
    from: [u16; N],
    entry: [u32; N],
    /// Largest edge end over all starts before each position.
    reach: [u16; N],
}

/// The character starting at byte `pos` (a character boundary, or the end), decoded by hand: the general
/// `str::get(pos..)` + `chars()` re-validates the boundary and costs a third of segmentation time.
#[inline]
fn char_at(text: &str, pos: usize) -> Option<char> {
    let b = text.as_bytes();
    let b0 = *b.get(pos)? as u32;
    if b0 < 0x80 {
        return char::from_u32(b0);
    }
    if b0 < 0xC0 {
        return None; // not a boundary, as `str::get` would say
    }
    let cont = |k: usize| b.get(pos + k).map_or(0, |&x| x as u32 & 0x3F);
    let u = if b0 < 0xE0 {
        (b0 & 0x1F) << 6 | cont(1)
    } else if b0 < 0xF0 {
        (b0 & 0x0F) << 12 | cont(1) << 6 | cont(2)
    } else {
        (b0 & 0x07) << 18 | cont(1) << 12 | cont(2) << 6 | cont(3)
    };
    // Valid UTF-8 at a boundary always decodes.
    char::from_u32(u)
}

impl<'a> Lexicon<'a> {
    /// Segment `text` into `out` (appending), choosing Han words by the cheapest unigram path.
    pub fn segment<S: SegmentSink>(&self, text: &str, out: &mut S) -> Result<Report, Overflow> {
        self.run(text, out, Mode::Scored)
    }

    /// The same, but Han runs by plain forward maximum matching (the longest entry at each character): the
    /// baseline the scored segmentation is compared with.
    pub fn segment_fmm<S: SegmentSink>(&self, text: &str, out: &mut S) -> Result<Report, Overflow> {
        self.run(text, out, Mode::Fmm)
    }

    fn run<S: SegmentSink>(
        &self,
        text: &str,
        sink: &mut S,
        mode: Mode,
    ) -> Result<Report, Overflow> {
        let mut out = Out {
            sink,
            report: Report::default(),
        };
        // Text beyond u32 offsets is refused piecewise: we only index with u32 inside windows.
        let mut pos = 0usize;
        let mut prev_class = Class::Space;
        while let Some(c) = char_at(text, pos) {
            // The common case first: a CJK unified ideograph is Han whatever the folding and simplification.
            let (f, cl) = if ('\u{4E00}'..='\u{9FFF}').contains(&c) {
                (c, Class::Han)
            } else {
                let f = self.normalize(c);
                (f, class(f))
            };
            let start = pos;
            match cl {
                Class::Space => {
                    pos = self.take_while(text, pos, |cl| cl == Class::Space);
                    out.push(start..pos, Unit::Space)?;
                }
                Class::Pause { .. } => {
                    // A '.' or ',' between digits is a decimal or thousands separator: no pause, nothing to sign.
                    let next = char_at(text, pos + c.len_utf8()).map(|n| class(self.normalize(n)));
                    if prev_class == Class::Digit
                        && next == Some(Class::Digit)
                        && matches!(f, '.' | ',')
                    {
                        pos += c.len_utf8();
                        out.push(start..pos, Unit::Skip)?;
                    } else {
                        let (mut long, mut question) = (false, false);
                        while let Some(c2) = char_at(text, pos) {
                            match class(self.normalize(c2)) {
                                Class::Pause {
                                    long: l,
                                    question: q,
                                } => {
                                    long |= l;
                                    question |= q;
                                    pos += c2.len_utf8();
                                }
                                _ => break,
                            }
                        }
                        let strength = if long {
                            Strength::Long
                        } else {
                            Strength::Short
                        };
                        out.push(start..pos, Unit::Pause { strength, question })?;
                    }
                }
                Class::Han if text.len() - pos < SMALL => {
                    pos = self.han_run::<S, SMALL>(text, pos, &mut out, mode)?
                }
                Class::Han if text.len() - pos < MID => {
                    pos = self.han_run::<S, MID>(text, pos, &mut out, mode)?
                }
                Class::Han => pos = self.han_run::<S, BIG>(text, pos, &mut out, mode)?,
                Class::Letter | Class::Digit => pos = self.latin(text, pos, &mut out)?,
                Class::Apostrophe | Class::Other => {
                    pos = self.take_while(text, pos, |cl| {
                        matches!(cl, Class::Other | Class::Apostrophe)
                    });
                    out.push(start..pos, Unit::Skip)?;
                }
            }
            // Class of the last character consumed (only digits matter, for separators). Every unit but a Latin
            // token ends on a character of the class it started with.
            prev_class = match cl {
                Class::Letter | Class::Digit => {
                    match text.get(..pos).and_then(|s| s.chars().next_back()) {
                        Some(l) => class(self.normalize(l)),
                        None => Class::Space,
                    }
                }
                _ => cl,
            };
            debug_assert!(pos > start);
        }
        Ok(out.report)
    }

    /// Spell `text` as the segmenter spells what it has no word for, without looking any word up (a word the
    /// caller will not sign, such as one whose sign reviewers judged wrong): each Han character by its pinyin
    /// (skipped without one), Latin words by their letters, digits by number signs, whitespace as `Space`,
    /// anything else as `Skip`. The segments cover `text`, their ranges offset by `base`.
    pub fn spell<S: SegmentSink>(
        &self,
        text: &str,
        base: usize,
        sink: &mut S,
    ) -> Result<Report, Overflow> {
        let mut local: Vec<Segment> = Vec::new();
        let mut out = Out {
            sink: &mut local,
            report: Report::default(),
        };
        let mut pos = 0usize;
        while let Some(c) = char_at(text, pos) {
            let f = self.normalize(c);
            let start = pos;
            match class(f) {
                Class::Han => {
                    pos += c.len_utf8();
                    let unit = match self.pinyin(f).and_then(Letters::from_pinyin) {
                        Some(letters) if !letters.is_empty() => Unit::Spell { letters },
                        _ => Unit::Skip,
                    };
                    out.push(start..pos, unit)?;
                }
                Class::Letter | Class::Digit => {
                    pos = self.spell_latin(text, pos, &mut out)?;
                    if pos == start {
                        // A letter with no manual-alphabet letter: nothing to spell it with.
                        pos += c.len_utf8();
                        out.push(start..pos, Unit::Skip)?;
                    }
                }
                Class::Space => {
                    pos = self.take_while(text, pos, |cl| cl == Class::Space);
                    out.push(start..pos, Unit::Space)?;
                }
                _ => {
                    pos += c.len_utf8();
                    out.push(start..pos, Unit::Skip)?;
                }
            }
        }
        let mut out = Out {
            sink,
            report: Report::default(),
        };
        // (An empty range is a Latin letter without a manual letter, skipped above.)
        for seg in local.into_iter().filter(|s| !s.src.is_empty()) {
            out.push(seg.src.start + base..seg.src.end + base, seg.unit)?;
        }
        Ok(out.report)
    }

    fn take_while(&self, text: &str, mut pos: usize, keep: impl Fn(Class) -> bool) -> usize {
        while let Some(c) = char_at(text, pos) {
            if !keep(class(self.normalize(c))) {
                break;
            }
            pos += c.len_utf8();
        }
        pos
    }

    /// Segment the Han run starting at `pos`; returns where it ends.
    fn han_run<S: SegmentSink, const N: usize>(
        &self,
        text: &str,
        mut pos: usize,
        out: &mut Out<'_, S>,
        mode: Mode,
    ) -> Result<usize, Overflow> {
        let mut w = Window {
            off: [0; N],
            ch: ['\0'; N],
            best: [INF; N],
            from: [0; N],
            entry: [FALLBACK; N],
            reach: [0; N],
        };
        let buf = N - 1;
        let win = buf.saturating_sub(MAX_FORM_CHARS).max(1);
        loop {
            // Decode up to N - 1 Han characters.
            let mut n = 0usize;
            let mut p = pos;
            while n < buf {
                let Some(c) = char_at(text, p) else { break };
                let Some(f) = self.normalize_han(c) else {
                    break;
                };
                w.off[n] = p as u32;
                w.ch[n] = f;
                n += 1;
                p += c.len_utf8();
            }
            w.off[n] = p as u32;
            if n == 0 {
                return Ok(pos);
            }
            let run_ends = n < buf;
            let limit = if run_ends { n } else { win };
            let cut = match mode {
                Mode::Fmm => self.fmm_window(&w, n, limit, out)?,
                Mode::Scored => self.scored_window(&mut w, n, limit, out)?,
            };
            pos = w.off[cut] as usize;
            if run_ends && cut == n {
                return Ok(pos);
            }
        }
    }

    /// Calls `f(end, entry)` for every entry matching `ch[i..n]` from its start, shortest first.
    #[inline]
    fn matches_at(&self, ch: &[char], mut f: impl FnMut(usize, WordId)) {
        let mut node = 0u32;
        for (d, &c) in ch.iter().take(MAX_FORM_CHARS).enumerate() {
            match self.child(node, c) {
                Some(nx) => node = nx,
                None => return,
            }
            if let Some(e) = self.node_entry(node) {
                f(d + 1, e);
            }
        }
    }

    fn fmm_window<S: SegmentSink, const N: usize>(
        &self,
        w: &Window<N>,
        n: usize,
        limit: usize,
        out: &mut Out<'_, S>,
    ) -> Result<usize, Overflow> {
        let mut i = 0;
        while i < limit {
            let mut best = (1usize, FALLBACK);
            self.matches_at(&w.ch[i..n], |len, e| best = (len, e.0));
            self.emit(w, i, i + best.0, best.1, out)?;
            i += best.0;
        }
        Ok(i)
    }

    fn scored_window<S: SegmentSink, const N: usize>(
        &self,
        w: &mut Window<N>,
        n: usize,
        limit: usize,
        out: &mut Out<'_, S>,
    ) -> Result<usize, Overflow> {
        w.best[..=n].fill(INF);
        w.best[0] = 0;
        let unknown = self.unknown_cost() as u32;
        let mut reach = 0usize;
        for i in 0..limit.min(n) {
            w.reach[i] = reach as u16;
            let base = w.best[i];
            let mut single = false;
            let (best, from, entry) = (&mut w.best, &mut w.from, &mut w.entry);
            self.matches_at(&w.ch[i..n], |len, e| {
                single |= len == 1;
                let j = i + len;
                let c = base.saturating_add(self.entry_cost(e) as u32);
                if c < best[j] {
                    best[j] = c;
                    from[j] = i as u16;
                    entry[j] = e.0;
                }
                reach = reach.max(j);
            });
            if !single {
                let c = base.saturating_add(unknown);
                if c < best[i + 1] {
                    best[i + 1] = c;
                    from[i + 1] = i as u16;
                    entry[i + 1] = FALLBACK;
                }
                reach = reach.max(i + 1);
            }
        }
        // Where to stop: the whole run if it ends here, else the last position <= the window no edge spans.
        let cut = if limit == n {
            n
        } else {
            w.reach[limit] = reach as u16;
            (1..=limit)
                .rev()
                .find(|&c| w.reach[c] as usize <= c)
                .unwrap_or(limit)
        };
        // Back-track into a path on the stack, then emit it forwards.
        let mut path = [0u16; N];
        let mut k = 0;
        let mut j = cut;
        while j > 0 && k < path.len() {
            path[k] = j as u16;
            k += 1;
            let i = w.from[j] as usize;
            j = if i < j { i } else { j - 1 };
        }
        let mut i = 0;
        for &end in path[..k].iter().rev() {
            let end = end as usize;
            let e = if w.from[end] as usize == i {
                w.entry[end]
            } else {
                FALLBACK
            };
            self.emit(w, i, end, e, out)?;
            i = end;
        }
        Ok(cut)
    }

    /// Emit the Han characters `i..j` of the window as entry `e` (or, for FALLBACK, one spelled character each).
    #[inline]
    fn emit<S: SegmentSink, const N: usize>(
        &self,
        w: &Window<N>,
        i: usize,
        j: usize,
        e: u32,
        out: &mut Out<'_, S>,
    ) -> Result<(), Overflow> {
        let src = w.off[i] as usize..w.off[j] as usize;
        if e != FALLBACK {
            out.push(src, self.unit_of(WordId(e)))
        } else {
            for k in i..j {
                let src = w.off[k] as usize..w.off[k + 1] as usize;
                let unit = match self.pinyin(w.ch[k]).and_then(Letters::from_pinyin) {
                    Some(letters) if !letters.is_empty() => Unit::Spell { letters },
                    _ => Unit::Skip,
                };
                out.push(src, unit)?;
            }
            Ok(())
        }
    }

    #[inline]
    fn unit_of(&self, id: WordId) -> Unit {
        match self.entry_kind_value(id) {
            (0, _) => Unit::Sign { word: id },
            (1, base) => Unit::Synonym {
                word: id,
                base: WordId(base),
            },
            _ => Unit::Omit { word: id },
        }
    }

    /// A Latin token (letters, digits) starting at `pos`: the longest entry ending at a word boundary, else spelled.
    fn latin<S: SegmentSink>(
        &self,
        text: &str,
        pos: usize,
        out: &mut Out<'_, S>,
    ) -> Result<usize, Overflow> {
        let word_class = |cl: Class| match cl {
            Class::Letter | Class::Apostrophe => 1u8,
            Class::Digit => 2,
            _ => 0,
        };
        let mut best: Option<(usize, WordId)> = None;
        let mut node = 0u32;
        let mut p = pos;
        let mut steps = 0;
        while steps < MAX_FORM_CHARS {
            let Some(c) = char_at(text, p) else { break };
            let f = self.normalize(c);
            let cl = class(f);
            let np = if cl == Class::Space {
                match self.child(node, ' ') {
                    Some(nx) => node = nx,
                    None => break,
                }
                self.take_while(text, p, |cl| cl == Class::Space)
            } else {
                match self.child(node, f) {
                    Some(nx) => node = nx,
                    None => break,
                }
                p + c.len_utf8()
            };
            steps += 1;
            if cl != Class::Space {
                if let Some(e) = self.node_entry(node) {
                    let next = char_at(text, np).map(|n| class(self.normalize(n)));
                    let wc = word_class(cl);
                    if wc == 0 || next.map(word_class) != Some(wc) {
                        best = Some((np, e));
                    }
                }
            }
            p = np;
        }
        if let Some((end, e)) = best {
            out.push(pos..end, self.unit_of(e))?;
            return Ok(end);
        }
        self.spell_latin(text, pos, out)
    }

    /// Spell the Latin token at `pos`: letters (with inner apostrophes) or digits; returns where it ends.
    fn spell_latin<S: SegmentSink>(
        &self,
        text: &str,
        pos: usize,
        out: &mut Out<'_, S>,
    ) -> Result<usize, Overflow> {
        let first = char_at(text, pos).map(|c| class(self.normalize(c)));
        let digits = first == Some(Class::Digit);
        let mut p = pos;
        let mut start = pos;
        let mut letters = Letters::new();
        if digits {
            let end = self.take_while(text, pos, |cl| cl == Class::Digit);
            if text.get(pos..end).map(|s| s.chars().count()) == Some(2)
                && text
                    .get(pos..end)
                    .map(|s| s.chars().map(|c| self.normalize(c)).eq("10".chars()))
                    == Some(true)
            {
                letters.push(Letter::N10);
                out.push(pos..end, Unit::Spell { letters })?;
                return Ok(end);
            }
        }
        while let Some(c) = char_at(text, p) {
            let f = self.normalize(c);
            let cl = class(f);
            let l = match cl {
                Class::Digit if digits => Letter::digit(f),
                Class::Letter if !digits => Letter::latin(f),
                Class::Apostrophe if !digits => {
                    // Inside a word only: a letter must follow.
                    let after = char_at(text, p + c.len_utf8()).map(|n| class(self.normalize(n)));
                    if after != Some(Class::Letter) || p == pos {
                        break;
                    }
                    p += c.len_utf8();
                    continue;
                }
                _ => None,
            };
            let Some(l) = l else { break };
            if letters.is_full() {
                out.push(start..p, Unit::Spell { letters })?;
                letters = Letters::new();
                start = p;
            }
            letters.push(l);
            p += c.len_utf8();
        }
        out.push(start..p, Unit::Spell { letters })?;
        Ok(p)
    }
}

/// Panics unless `segs` are contiguous, non-empty and cover `text` exactly (test helper).
#[cfg(test)]
pub(crate) fn assert_covers(text: &str, segs: &[Segment]) {
    let mut at = 0;
    for s in segs {
        assert_eq!(
            s.src.start, at,
            "gap or overlap at {at} in {text:?}: {segs:?}"
        );
        assert!(s.src.end > s.src.start, "empty segment at {at} in {text:?}");
        assert!(text.is_char_boundary(s.src.end));
        at = s.src.end;
    }
    assert_eq!(at, text.len(), "not covered to the end: {text:?}");
}

#[cfg(all(test, feature = "write"))]
mod tests {
    use super::*;
    use crate::lexicon::{testlex, Lexicon, LexiconBuilder};

    /// Segments as `form` strings: words by their form, `~syn>base`, spelled letters, `_` omitted, `,` `.` `?`
    /// pauses, ` ` spaces, `!skip`.
    fn show(lex: &Lexicon, text: &str, segs: &[Segment]) -> Vec<String> {
        assert_covers(text, segs);
        segs.iter()
            .map(|s| match s.unit {
                Unit::Sign { word } => lex.word(word).unwrap().form.to_string(),
                Unit::Synonym { word, base } => {
                    format!(
                        "~{}>{}",
                        lex.word(word).unwrap().form,
                        lex.word(base).unwrap().form
                    )
                }
                Unit::Spell { letters } => letters.to_string(),
                Unit::Omit { word } => format!("_{}", lex.word(word).unwrap().form),
                Unit::Pause {
                    strength: Strength::Short,
                    ..
                } => ",".into(),
                Unit::Pause { question: true, .. } => "?".into(),
                Unit::Pause { .. } => ".".into(),
                Unit::Space => " ".into(),
                Unit::Skip => format!("!{}", &text[s.src.clone()]),
            })
            .collect()
    }

    fn seg(text: &str) -> Vec<String> {
        let bytes = testlex::build();
        let lex = Lexicon::parse(&bytes).unwrap();
        let mut out = Vec::new();
        lex.segment(text, &mut out).unwrap();
        show(&lex, text, &out)
    }

    fn fmm(text: &str) -> Vec<String> {
        let bytes = testlex::build();
        let lex = Lexicon::parse(&bytes).unwrap();
        let mut out = Vec::new();
        lex.segment_fmm(text, &mut out).unwrap();
        show(&lex, text, &out)
    }

    #[test]
    fn scored_beats_fmm() {
        assert_eq!(seg("研究生命起源"), ["研究", "生命", "起源"]);
        assert_eq!(fmm("研究生命起源"), ["研究生", "命", "起源"]);
        assert_eq!(seg("他说的确实在理"), ["他", "说", "_的", "确实", "在理"]);
        assert_eq!(fmm("他说的确实在理"), ["他", "说", "的确", "实在", "理"]);
    }

    #[test]
    fn chinese_basics() {
        assert_eq!(seg("你好。"), ["你好", "."]);
        assert_eq!(seg("您好！"), ["~您好>你好", "."]);
        assert_eq!(seg("你好吗？"), ["你好", "_吗", "?"]);
        assert_eq!(
            seg("我们是学生，他们是老师。"),
            ["我们", "是", "学生", ",", "他们", "是", "老师", "."]
        );
        assert_eq!(
            seg("我爱北京、中国；"),
            ["我", "爱", "北京", ",", "中国", ","]
        );
    }

    #[test]
    fn unknown_characters_are_spelled_by_pinyin() {
        assert_eq!(seg("张三是学生"), ["ZH-A-NG", "S-A-N", "是", "学生"]);
        assert_eq!(seg("嗯"), ["NG"]);
        assert_eq!(seg("绿"), ["L-V"]);
        // A Han character with no pinyin in the table cannot be signed.
        assert_eq!(seg("龘"), ["!龘"]);
    }

    #[test]
    fn spell_ignores_words_and_covers_the_text() {
        let bytes = testlex::build();
        let lex = Lexicon::parse(&bytes).unwrap();
        let text = "你好 Thank you2 😀10 謝龘";
        let mut out = Vec::new();
        let report = lex.spell(text, 0, &mut out).unwrap();
        assert_eq!(
            show(&lex, text, &out),
            [
                "N-I",
                "H-A-O",
                " ",
                "T-H-A-N-K",
                " ",
                "Y-O-U",
                "2",
                " ",
                "!😀",
                "10",
                " ",
                "X-I-E",
                "!龘"
            ]
        );
        assert_eq!(report.spelled, 7);
        assert_eq!(report.skipped, 2);
        // Ranges are shifted by `base`, for a word inside a longer message.
        let mut shifted = Vec::new();
        lex.spell("你好", 6, &mut shifted).unwrap();
        assert_eq!(shifted[0].src, 6..9);
        assert_eq!(shifted[1].src, 9..12);
    }

    #[test]
    fn traditional_maps_to_simplified() {
        let text = "謝謝你們說話";
        assert_eq!(seg(text), ["谢谢", "你", "们", "说话"]);
        assert_eq!(seg("張"), ["ZH-A-NG"]);
        assert_eq!(seg("謝了"), ["~谢了>谢谢"]);
    }

    #[test]
    fn latin_words() {
        assert_eq!(
            seg("Hello, thank you!"),
            ["hello", ",", " ", "thank you", "."]
        );
        assert_eq!(seg("THANK   you"), ["thank you"]);
        assert_eq!(seg("Thanks."), ["~thanks>thank you", "."]);
        assert_eq!(seg("Good morning"), ["good morning"]);
        assert_eq!(seg("good mornings"), ["good", " ", "M-O-R-N-I-N-G-S"]);
        assert_eq!(
            seg("I love the new york"),
            ["i", " ", "love", " ", "_the", " ", "new york"]
        );
        assert_eq!(seg("thank youth"), ["T-H-A-N-K", " ", "Y-O-U-T-H"]);
        assert_eq!(seg("Bob's cat"), ["B-O-B-S", " ", "C-A-T"]);
        assert_eq!(seg("'hi'"), ["!'", "H-I", "!'"]);
        assert_eq!(seg("a"), ["_a"]);
        assert_eq!(seg("Are you ok?"), ["A-R-E", " ", "you", " ", "O-K", "?"]);
    }

    #[test]
    fn long_latin_words_split() {
        let w = "supercalifragilisticexpialidocious";
        let segs = seg(w);
        assert_eq!(
            segs,
            [
                "S-U-P-E-R-C-A-L-I-F-R-A-G-I-L",
                "I-S-T-I-C-E-X-P-I-A-L-I-D-O-C",
                "I-O-U-S"
            ]
        );
    }

    #[test]
    fn digits_and_full_width() {
        assert_eq!(seg("123"), ["1-2-3"]);
        assert_eq!(seg("10"), ["10"]);
        assert_eq!(seg("110"), ["1-1-0"]);
        assert_eq!(seg("ＡＢＣ１２３"), ["A-B-C", "1-2-3"]);
        assert_eq!(seg("ＨＥＬＬＯ！"), ["hello", "."]);
        assert_eq!(seg("3.5"), ["3", "!.", "5"]);
        assert_eq!(seg("1,000"), ["1", "!,", "0-0-0"]);
        assert_eq!(seg("b1"), ["B", "1"]);
        assert_eq!(seg("Wait..."), ["W-A-I-T", "."]);
    }

    #[test]
    fn mixed_scripts() {
        assert_eq!(
            seg("我爱NBA和iPhone 12"),
            ["我", "爱", "N-B-A", "和", "I-P-H-O-N-E", " ", "1-2"]
        );
        assert_eq!(seg("hello你好"), ["hello", "你好"]);
        assert_eq!(seg("你好\u{3000}hello"), ["你好", " ", "hello"]);
    }

    #[test]
    fn pauses() {
        let bytes = testlex::build();
        let lex = Lexicon::parse(&bytes).unwrap();
        let mut out = Vec::new();
        lex.segment("好?!好，好…好。好？好;好:", &mut out).unwrap();
        let pauses: Vec<Unit> = out
            .iter()
            .map(|s| s.unit)
            .filter(|u| matches!(u, Unit::Pause { .. }))
            .collect();
        use Strength::*;
        let p = |strength, question| Unit::Pause { strength, question };
        assert_eq!(
            pauses,
            [
                p(Long, true),
                p(Short, false),
                p(Short, false),
                p(Long, false),
                p(Long, true),
                p(Short, false),
                p(Short, false)
            ]
        );
    }

    #[test]
    fn emoji_and_symbols_are_skipped_and_reported() {
        let bytes = testlex::build();
        let lex = Lexicon::parse(&bytes).unwrap();
        let mut out = Vec::new();
        let text = "你好😀👍🏽 #@ (hello)";
        let report = lex.segment(text, &mut out).unwrap();
        assert_eq!(
            show(&lex, text, &out),
            ["你好", "!😀👍🏽", " ", "!#@", " ", "!(", "hello", "!)"]
        );
        assert_eq!(report.skipped, 4);
        assert_eq!(report.signs, 2);
        assert_eq!(report.segments, out.len());
    }

    #[test]
    fn empty_input() {
        assert!(seg("").is_empty());
        assert_eq!(seg(" \n\t"), [" "]);
    }

    #[test]
    fn fixed_capacity_sink() {
        let bytes = testlex::build();
        let lex = Lexicon::parse(&bytes).unwrap();
        let mut out: heapless::Vec<Segment, 4> = heapless::Vec::new();
        assert!(lex.segment("你好", &mut out).is_ok());
        out.clear();
        let err = lex.segment("我们 是 学生", &mut out).unwrap_err();
        assert_eq!(out.len(), 4);
        assert_eq!(err.at, out[3].src.end);
    }

    #[test]
    fn long_han_runs_cross_windows() {
        // 1000 repetitions without punctuation: the DP is cut into windows, the result must equal the per-phrase one.
        let phrase = "研究生命起源";
        let text = phrase.repeat(1000);
        let segs = seg(&text);
        assert_eq!(segs.len(), 3000);
        assert!(segs.chunks(3).all(|c| c == ["研究", "生命", "起源"]));
        let f = fmm(&text);
        assert!(f.chunks(3).all(|c| c == ["研究生", "命", "起源"]));
        // Unknown characters only, and a window cut that no word allows to be clean.
        let text = "龘".repeat(700);
        assert_eq!(seg(&text).len(), 700);
        let mut b = LexiconBuilder::new();
        b.word("龘龘", 1, 10, None);
        let bytes = b.build().unwrap();
        let lex = Lexicon::parse(&bytes).unwrap();
        let mut out = Vec::new();
        lex.segment(&text, &mut out).unwrap();
        assert_eq!(out.len(), 350);
        assert_covers(&text, &out);
    }

    #[test]
    fn hundred_kilobyte_message_runs() {
        let mut text = String::new();
        while text.len() < 100_000 {
            text.push_str("我们是学生，Thank you! 研究生命起源😀 ＡＢＣ１２３ 謝謝。");
        }
        let bytes = testlex::build();
        let lex = Lexicon::parse(&bytes).unwrap();
        let mut out = Vec::new();
        let t = std::time::Instant::now();
        lex.segment(&text, &mut out).unwrap();
        eprintln!(
            "100 KB message: {} segments in {:?} (debug build)",
            out.len(),
            t.elapsed()
        );
        assert_covers(&text, &out);
        // Linear: a 4x longer text takes about 4x the segments.
        let long = text.repeat(4);
        let mut out4 = Vec::new();
        lex.segment(&long, &mut out4).unwrap();
        assert_eq!(out4.len(), 4 * out.len());
    }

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

    #[test]
    fn covers_tatoeba_chinese() {
        let Some(data) = corpus("tatoeba-cmn-en.tsv") else {
            return;
        };
        let bytes = testlex::build();
        let lex = Lexicon::parse(&bytes).unwrap();
        let mut out = Vec::new();
        let (mut lines, mut signs) = (0, 0);
        for line in data.lines() {
            let Some(zh) = line.split('\t').nth(1) else {
                continue;
            };
            out.clear();
            signs += lex.segment(zh, &mut out).unwrap().signs;
            assert_covers(zh, &out);
            out.clear();
            lex.segment_fmm(zh, &mut out).unwrap();
            assert_covers(zh, &out);
            lines += 1;
        }
        assert!(lines > 29_000, "{lines} lines");
        assert!(signs > 50_000, "{signs} signs");
    }

    #[test]
    fn covers_sms_english() {
        let Some(data) = corpus("sms-spam-collection-en.tsv") else {
            return;
        };
        let bytes = testlex::build();
        let lex = Lexicon::parse(&bytes).unwrap();
        let mut out = Vec::new();
        let mut lines = 0;
        for line in data.lines().skip(1) {
            let Some((_, text)) = line.split_once('\t') else {
                continue;
            };
            out.clear();
            lex.segment(text, &mut out).unwrap();
            assert_covers(text, &out);
            lines += 1;
        }
        assert_eq!(lines, 5574);
    }
}
