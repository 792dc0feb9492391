//! Mouthing (口型): the mouth says the Chinese word while the hands sign it.
//!
//! Three parts, each with one job:
//! - [`table`]: the mouth shapes (visemes) of pinyin initials, vowels and codas, as face-channel
//!   weights, read from one documented data file (`visemes.txt`, which cites the phonetics);
//! - [`syllable`]: one pinyin syllable → the table's keys it is mouthed as, with their shares of
//!   its time;
//! - this module: the timing at plan time ([`Mouthing::build`], from the words the text adapter
//!   hands over, [`crate::text`]) and the layer at frame time ([`Mouthing::apply`]).
//!
//! # Timing
//! A signed word's syllables share its sign's stroke (the plan item of the sign, never the
//! transitions around it) equally, in order; a spelled character's syllable spans its letters; a
//! number sign's reading spans its own letter. Within a syllable the keys take their shares
//! ([`syllable`]). Between two keys of one word the shapes blend over [`COARTICULATION_S`]
//! centred on the boundary (less when a key is shorter, so each key reaches its shape); at a
//! word's first and last key the mouth rises from and falls back to rest over the same time,
//! inside the stroke, so between words the mouth rests. Omitted function words, pauses and
//! skipped text are not mouthed.
//!
//! # Choice
//! [`MouthingMode::Full`] mouths every syllable; [`MouthingMode::Reduced`] only each word's
//! stressed syllable ([`stressed_syllable`]) at half the amplitude, as signers often reduce a
//! mouthing to its most prominent part; [`MouthingMode::Off`] none.
//!
//! # Layer
//! [`Mouthing::apply`] raises the face's mouth channels to the blended shape (the maximum of the
//! sign's own face and the mouthing, so a mouth gesture the sign's description names stays), before
//! the grammar markers ([`crate::nonmanual`]), which raise the brows and turn the head on top: a
//! question's raised brows and the mouthing show together. It touches only mouth and jaw
//! channels and allocates nothing.

pub mod syllable;
pub mod table;

use crate::face::{FaceWeights, FACE_CHANNELS};
use syllable::syllable_keys;
use table::{VisemeId, VisemeTable};

/// Two keys of a word blend over this many seconds around their boundary (co-articulation); a
/// word's mouthing rises from rest and falls back to it over the same time.
pub const COARTICULATION_S: f32 = 0.06;

/// Amplitude of [`MouthingMode::Reduced`].
pub const REDUCED_GAIN: f32 = 0.5;

/// How much the mouth says (`--mouthing full|reduced|off`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MouthingMode {
    /// Every syllable of every signed word.
    #[default]
    Full,
    /// Only each word's stressed syllable, at [`REDUCED_GAIN`].
    Reduced,
    /// No mouthing.
    Off,
}

impl MouthingMode {
    pub const ALL: [MouthingMode; 3] =
        [MouthingMode::Full, MouthingMode::Reduced, MouthingMode::Off];

    /// The name on the command line, the browser page and the phone's setting.
    pub fn name(self) -> &'static str {
        match self {
            MouthingMode::Full => "full",
            MouthingMode::Reduced => "reduced",
            MouthingMode::Off => "off",
        }
    }

    pub fn from_name(name: &str) -> Option<MouthingMode> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

impl core::str::FromStr for MouthingMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        MouthingMode::from_name(s)
            .ok_or_else(|| format!("{s:?} is not a mouthing (full, reduced or off)"))
    }
}

/// A word to mouth, as the text adapter hands it over: its syllables (plain pinyin) and the
/// stroke times they are spread over.
#[derive(Clone, Debug, PartialEq)]
pub struct MouthWord {
    /// The characters the syllables read (one per syllable), or empty where they are no
    /// characters (a number sign's reading); [`stressed_syllable`] looks at them.
    pub chars: Vec<char>,
    pub syllables: Vec<String>,
    /// One `(start, end)` in plan seconds that all syllables share equally, or one per syllable.
    pub windows: Vec<(f32, f32)>,
}

/// One mouthed syllable on the plan's timeline (`signrt plan --json`'s `"mouthing"`).
#[derive(Clone, Debug, PartialEq)]
pub struct MouthSyllable {
    pub syllable: String,
    /// Seconds from the start of the plan.
    pub start: f32,
    pub dur: f32,
}

impl MouthSyllable {
    pub fn end(&self) -> f32 {
        self.start + self.dur
    }
}

/// One key on the timeline: a viseme held from `start` to `end`, blended with its neighbours
/// where they join.
#[derive(Clone, Copy, Debug, PartialEq)]
struct MouthKey {
    start: f32,
    end: f32,
    viseme: VisemeId,
    gain: f32,
    /// The key before ends where this one starts, in the same word.
    joins_previous: bool,
    joins_next: bool,
}

/// The mouthing of a plan: its syllables, and the keys the layer blends (sorted by start, not
/// overlapping).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mouthing {
    pub syllables: Vec<MouthSyllable>,
    keys: Vec<MouthKey>,
}

/// Characters read in the neutral tone after another syllable (子, 们, 么, 儿): the stress falls
/// on the syllable before them.
const NEUTRAL_SUFFIXES: [char; 4] = ['子', '们', '么', '儿'];

/// The syllable of a word a reduced mouthing keeps: the last (Standard Chinese stresses the last
/// full syllable of a word), except a reduplicated word's first (爸爸, 妈妈: the second is in the
/// neutral tone) and the one before a neutral-tone suffix (桌子, 我们).
pub fn stressed_syllable(chars: &[char], syllables: &[String]) -> usize {
    let n = syllables.len();
    if n <= 1 {
        return 0;
    }
    let last = n - 1;
    let reduplicated = syllables[last] == syllables[last - 1]
        && (chars.len() != n || chars[last] == chars[last - 1]);
    let suffix = chars.len() == n && NEUTRAL_SUFFIXES.contains(&chars[last]);
    if reduplicated || suffix {
        last - 1
    } else {
        last
    }
}

impl Mouthing {
    /// Lays out `words` (in plan order) as [`MouthingMode`] asks. A syllable the viseme table
    /// cannot say (not pinyin) is left out; a word with empty or inverted windows is not mouthed.
    pub fn build(words: &[MouthWord], mode: MouthingMode) -> Mouthing {
        let mut out = Mouthing::default();
        if mode == MouthingMode::Off {
            return out;
        }
        let table = VisemeTable::builtin();
        let gain = if mode == MouthingMode::Reduced {
            REDUCED_GAIN
        } else {
            1.0
        };
        for word in words {
            let n = word.syllables.len();
            let shared = word.windows.len() == 1;
            if n == 0 || !(shared || word.windows.len() == n) {
                continue;
            }
            let stressed = stressed_syllable(&word.chars, &word.syllables);
            let first_key = out.keys.len();
            for (k, syllable) in word.syllables.iter().enumerate() {
                let (start, end) = if shared {
                    let (s, e) = word.windows[0];
                    let step = (e - s) / n as f32;
                    (s + step * k as f32, s + step * (k + 1) as f32)
                } else {
                    word.windows[k]
                };
                if !(start.is_finite() && end.is_finite() && end > start) {
                    continue;
                }
                if mode == MouthingMode::Reduced && k != stressed {
                    continue;
                }
                let Some(keys) = syllable_keys(table, syllable) else {
                    continue;
                };
                out.syllables.push(MouthSyllable {
                    syllable: syllable.clone(),
                    start,
                    dur: end - start,
                });
                let mut t = start;
                for (i, &(viseme, share)) in keys.iter().enumerate() {
                    let key_end = if i + 1 == keys.len() {
                        end
                    } else {
                        t + share * (end - start)
                    };
                    out.keys.push(MouthKey {
                        start: t,
                        end: key_end,
                        viseme,
                        gain,
                        joins_previous: false,
                        joins_next: false,
                    });
                    t = key_end;
                }
            }
            // Keys of one word that meet blend into each other; the word's ends rest.
            for i in first_key + 1..out.keys.len() {
                if (out.keys[i].start - out.keys[i - 1].end).abs() < 1e-6 {
                    out.keys[i].joins_previous = true;
                    out.keys[i - 1].joins_next = true;
                }
            }
        }
        // Words come in plan order; a word whose window starts before the last one ended (it
        // cannot, from a plan) would break the search, so order is made sure of.
        out.keys.sort_by(|a, b| a.start.total_cmp(&b.start));
        out
    }

    /// Whether nothing is mouthed.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    /// The mouthing at `t` seconds of the plan raised into `face` (see the module docs).
    /// Allocates nothing.
    pub fn apply(&self, t: f32, face: &mut FaceWeights) {
        let i = self.keys.partition_point(|k| k.start <= t);
        if i == 0 {
            return;
        }
        let key = &self.keys[i - 1];
        if t >= key.end {
            return;
        }
        let table = VisemeTable::builtin();
        let mut mouth = [0.0f32; FACE_CHANNELS];
        let mut add = |k: &MouthKey, w: f32| {
            for &(c, v) in table.shape(k.viseme) {
                mouth[c] += w * v * k.gain;
            }
        };
        let dur = key.end - key.start;
        let (u, left) = (t - key.start, key.end - t);
        let mut own = 1.0f32;
        let previous = i.checked_sub(2).and_then(|j| self.keys.get(j));
        let next = self.keys.get(i);
        if let (true, Some(prev)) = (key.joins_previous, previous) {
            let h = (0.5 * COARTICULATION_S)
                .min(0.5 * dur)
                .min(0.5 * (prev.end - prev.start));
            if u < h {
                // The boundary's blend: from the previous key's shape at `start − h` to this one's at `start + h`.
                let x = smoothstep((u + h) / (2.0 * h));
                add(prev, 1.0 - x);
                own = x;
            }
        } else {
            let h = COARTICULATION_S.min(0.5 * dur);
            own = own.min(smoothstep(u / h));
        }
        if let (true, Some(next)) = (key.joins_next, next) {
            let h = (0.5 * COARTICULATION_S)
                .min(0.5 * dur)
                .min(0.5 * (next.end - next.start));
            if left < h {
                let x = smoothstep((h - left) / (2.0 * h));
                add(next, x);
                own = own.min(1.0 - x);
            }
        } else {
            let h = COARTICULATION_S.min(0.5 * dur);
            own = own.min(smoothstep(left / h));
        }
        add(key, own);
        for (f, m) in face.iter_mut().zip(mouth) {
            if m > *f {
                *f = m.min(1.0);
            }
        }
    }
}

/// 0 at x ≤ 0, 1 at x ≥ 1, smooth in between.
fn smoothstep(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::face_channel;

    fn word(chars: &str, syllables: &[&str], windows: &[(f32, f32)]) -> MouthWord {
        MouthWord {
            chars: chars.chars().collect(),
            syllables: syllables.iter().map(|s| s.to_string()).collect(),
            windows: windows.to_vec(),
        }
    }

    fn at(m: &Mouthing, t: f32, channel: &str) -> f32 {
        let mut face = crate::face::NEUTRAL_FACE;
        m.apply(t, &mut face);
        face[face_channel(channel).unwrap()]
    }

    #[test]
    fn baba_closes_the_lips_then_opens_the_jaw_twice_inside_its_stroke() {
        let m = Mouthing::build(
            &[word("爸爸", &["ba", "ba"], &[(1.0, 2.0)])],
            MouthingMode::Full,
        );
        assert_eq!(m.syllables.len(), 2);
        assert_eq!((m.syllables[0].start, m.syllables[0].end()), (1.0, 1.5));
        assert_eq!((m.syllables[1].start, m.syllables[1].end()), (1.5, 2.0));
        // Rest before and after the stroke.
        for t in [0.5, 0.999, 2.0, 2.5] {
            let mut face = crate::face::NEUTRAL_FACE;
            m.apply(t, &mut face);
            assert_eq!(face, crate::face::NEUTRAL_FACE, "{t}");
        }
        // Each syllable: the lips press during b, the jaw opens for a.
        for s in [1.0f32, 1.5] {
            let b = s + 0.25 * 0.5 * 0.5; // the middle of b's quarter of the syllable
            let a = s + 0.3;
            assert!(at(&m, b, "mouthPressLeft") > 0.3, "{b}");
            assert!(at(&m, b, "jawOpen") < 0.2, "{b}");
            assert!(at(&m, a, "jawOpen") >= 0.45, "{a}");
            assert_eq!(at(&m, a, "mouthPressLeft"), 0.0, "{a}");
        }
        // Continuous: no step bigger than the co-articulation allows.
        let mut last = 0.0f32;
        for k in 0..=2000 {
            let t = 0.9 + k as f32 * 0.0006;
            let j = at(&m, t, "jawOpen");
            assert!((j - last).abs() < 0.05, "jaw jumps at {t}: {last} -> {j}");
            last = j;
        }
    }

    #[test]
    fn modes_choose_what_is_mouthed() {
        let words = [
            word("爸爸", &["ba", "ba"], &[(0.0, 1.0)]),
            word("桌子", &["zhuo", "zi"], &[(1.2, 2.0)]),
            word("学校", &["xue", "xiao"], &[(2.2, 3.0)]),
            word("", &["er", "ling"], &[(3.2, 3.5), (3.6, 3.9)]),
        ];
        let full = Mouthing::build(&words, MouthingMode::Full);
        assert_eq!(full.syllables.len(), 8);
        assert_eq!(full.syllables[7].start, 3.6);
        assert!((full.syllables[7].dur - 0.3).abs() < 1e-5);
        let reduced = Mouthing::build(&words, MouthingMode::Reduced);
        let kept: Vec<&str> = reduced
            .syllables
            .iter()
            .map(|s| s.syllable.as_str())
            .collect();
        assert_eq!(kept, ["ba", "zhuo", "xiao", "ling"]);
        assert_eq!(reduced.syllables[0].start, 0.0);
        let a = 0.3;
        assert!((at(&reduced, a, "jawOpen") - REDUCED_GAIN * at(&full, a, "jawOpen")).abs() < 1e-6);
        assert!(Mouthing::build(&words, MouthingMode::Off).is_empty());
        assert_eq!(
            MouthingMode::from_name("reduced"),
            Some(MouthingMode::Reduced)
        );
        assert!("loud".parse::<MouthingMode>().is_err());
    }

    #[test]
    fn the_signs_own_mouth_and_other_channels_stay() {
        let m = Mouthing::build(&[word("一", &["yi"], &[(0.0, 1.0)])], MouthingMode::Full);
        let mut face = crate::face::NEUTRAL_FACE;
        let brows = face_channel("browInnerUp").unwrap();
        let jaw = face_channel("jawOpen").unwrap();
        face[brows] = 0.8;
        face[jaw] = 0.45;
        m.apply(0.5, &mut face);
        assert_eq!(face[brows], 0.8);
        assert_eq!(
            face[jaw], 0.45,
            "i opens the jaw less than the sign's own mouth"
        );
        assert!(face[face_channel("mouthStretchLeft").unwrap()] > 0.3);
    }

    #[test]
    fn bad_words_are_not_mouthed() {
        let words = [
            word("", &["ba"], &[(1.0, 1.0)]),
            word("", &["ba"], &[(f32::NAN, 1.0)]),
            word("", &["ba", "ba"], &[(0.0, 1.0), (1.0, 2.0), (2.0, 3.0)]),
            word("", &["hm", "Zz"], &[(0.0, 1.0)]),
            word("", &[], &[(0.0, 1.0)]),
        ];
        assert!(Mouthing::build(&words, MouthingMode::Full).is_empty());
    }

    #[test]
    fn stress_falls_on_the_last_full_syllable() {
        let s = |c: &str, p: &[&str]| {
            let p: Vec<String> = p.iter().map(|s| s.to_string()).collect();
            stressed_syllable(&c.chars().collect::<Vec<_>>(), &p)
        };
        assert_eq!(s("好", &["hao"]), 0);
        assert_eq!(s("学校", &["xue", "xiao"]), 1);
        assert_eq!(s("妈妈", &["ma", "ma"]), 0);
        assert_eq!(s("我们", &["wo", "men"]), 0);
        assert_eq!(s("图书馆", &["tu", "shu", "guan"]), 2);
        assert_eq!(s("", &["er", "er"]), 0);
    }
}
