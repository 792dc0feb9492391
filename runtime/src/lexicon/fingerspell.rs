//! Manual-alphabet letters and the rules that turn a pinyin syllable, a Latin word or a digit string into them.

use core::fmt;

/// One sign of the manual alphabet: the 26 Latin letters, the Chinese manual alphabet's ZH CH SH NG, and the
/// number signs 0..9 and 10. Its `u8` value is its index in the lexicon's letter table (`runtime/FORMAT.md` §7.7).
#[repr(u8)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[rustfmt::skip]
pub enum Letter {
    A, B, C, D, E, F, G, H, I, J, K, L, M, N, O, P, Q, R, S, T, U, V, W, X, Y, Z,
    Zh, Ch, Sh, Ng,
    N0, N1, N2, N3, N4, N5, N6, N7, N8, N9, N10,
}

/// Number of letters in the table (`Letter::N10 as usize + 1`).
pub const LETTER_COUNT: usize = 41;

#[rustfmt::skip]
const ALL: [Letter; LETTER_COUNT] = {
    use Letter::*;
    [A, B, C, D, E, F, G, H, I, J, K, L, M, N, O, P, Q, R, S, T, U, V, W, X, Y, Z,
     Zh, Ch, Sh, Ng, N0, N1, N2, N3, N4, N5, N6, N7, N8, N9, N10]
};

#[rustfmt::skip]
const NAMES: [&str; LETTER_COUNT] = [
    "A", "B", "C", "D", "E", "F", "G", "H", "I", "J", "K", "L", "M", "N", "O", "P", "Q", "R", "S", "T", "U", "V",
    "W", "X", "Y", "Z", "ZH", "CH", "SH", "NG", "0", "1", "2", "3", "4", "5", "6", "7", "8", "9", "10",
];

impl Letter {
    /// Every letter, in table order.
    pub const ALL: [Letter; LETTER_COUNT] = ALL;

    /// The letter at table index `i`.
    pub fn from_index(i: usize) -> Option<Letter> {
        ALL.get(i).copied()
    }

    /// Its name as the dictionary writes it: `A`..`Z`, `ZH`, `CH`, `SH`, `NG`, `0`..`9`, `10`.
    pub fn name(self) -> &'static str {
        NAMES[self as usize]
    }

    /// The letter with this name (case-insensitive for letters).
    pub fn from_name(name: &str) -> Option<Letter> {
        NAMES
            .iter()
            .position(|n| n.eq_ignore_ascii_case(name))
            .and_then(Letter::from_index)
    }

    /// The Latin letter for an ASCII letter (either case).
    pub fn latin(c: char) -> Option<Letter> {
        if c.is_ascii_alphabetic() {
            Letter::from_index((c.to_ascii_lowercase() as u8 - b'a') as usize)
        } else {
            None
        }
    }

    /// The number sign for an ASCII digit.
    pub fn digit(c: char) -> Option<Letter> {
        if c.is_ascii_digit() {
            Letter::from_index(Letter::N0 as usize + (c as u8 - b'0') as usize)
        } else {
            None
        }
    }
}

impl fmt::Display for Letter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Most letters one `Spell` unit carries; a longer word is split over several units.
pub const MAX_LETTERS: usize = 15;

/// The letters of one fingerspelled unit (fixed capacity, no allocation).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Letters {
    len: u8,
    buf: [Letter; MAX_LETTERS],
}

impl Default for Letters {
    fn default() -> Self {
        Letters {
            len: 0,
            buf: [Letter::A; MAX_LETTERS],
        }
    }
}

impl Letters {
    /// No letters.
    pub fn new() -> Self {
        Self::default()
    }

    /// Append one letter; false when full.
    pub fn push(&mut self, l: Letter) -> bool {
        match self.buf.get_mut(self.len as usize) {
            Some(slot) => {
                *slot = l;
                self.len += 1;
                true
            }
            None => false,
        }
    }

    /// The letters.
    pub fn as_slice(&self) -> &[Letter] {
        &self.buf[..self.len as usize]
    }

    /// How many letters.
    pub fn len(&self) -> usize {
        self.len as usize
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// True when no more fit.
    pub fn is_full(&self) -> bool {
        self.len as usize == MAX_LETTERS
    }

    /// Spell a plain pinyin syllable (lowercase ASCII, `v` for ü) greedily: `zh`, `ch`, `sh`, `ng` are one letter
    /// each (张 zhang → ZH-A-NG, 是 shi → SH-I). None when it holds anything but ASCII letters.
    pub fn from_pinyin(syllable: &str) -> Option<Letters> {
        let b = syllable.as_bytes();
        let mut out = Letters::new();
        let mut i = 0;
        while i < b.len() {
            let pair = b.get(i..i + 2);
            let two = match pair {
                Some(b"zh") => Some(Letter::Zh),
                Some(b"ch") => Some(Letter::Ch),
                Some(b"sh") => Some(Letter::Sh),
                Some(b"ng") => Some(Letter::Ng),
                _ => None,
            };
            let l = match two {
                Some(l) => {
                    i += 2;
                    l
                }
                None => {
                    let l = Letter::latin(b[i] as char)?;
                    i += 1;
                    l
                }
            };
            if !out.push(l) {
                return None;
            }
        }
        Some(out)
    }
}

impl fmt::Debug for Letters {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, l) in self.as_slice().iter().enumerate() {
            if i > 0 {
                f.write_str("-")?;
            }
            f.write_str(l.name())?;
        }
        Ok(())
    }
}

impl fmt::Display for Letters {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(p: &str) -> String {
        Letters::from_pinyin(p)
            .map(|l| l.to_string())
            .unwrap_or_default()
    }

    #[test]
    fn pinyin_greedy_digraphs() {
        assert_eq!(s("zhang"), "ZH-A-NG");
        assert_eq!(s("shi"), "SH-I");
        assert_eq!(s("chuang"), "CH-U-A-NG");
        assert_eq!(s("ng"), "NG");
        assert_eq!(s("nv"), "N-V");
        assert_eq!(s("a"), "A");
        assert!(Letters::from_pinyin("zhā").is_none());
    }

    #[test]
    fn names_round_trip() {
        for l in Letter::ALL {
            assert_eq!(Letter::from_name(l.name()), Some(l));
            assert_eq!(Letter::from_index(l as usize), Some(l));
        }
        assert_eq!(Letter::from_name("zh"), Some(Letter::Zh));
        assert_eq!(Letter::from_name("10"), Some(Letter::N10));
        assert_eq!(Letter::latin('q'), Some(Letter::Q));
        assert_eq!(Letter::digit('7'), Some(Letter::N7));
        assert_eq!(Letter::from_index(LETTER_COUNT), None);
    }

    #[test]
    fn letters_capacity() {
        let mut l = Letters::new();
        for _ in 0..MAX_LETTERS {
            assert!(l.push(Letter::B));
        }
        assert!(l.is_full());
        assert!(!l.push(Letter::B));
        assert_eq!(l.len(), MAX_LETTERS);
    }
}
