//! Character folding and classes shared by the segmenter and the builder (so stored forms match looked-up text).

/// What a (folded) character is to the segmenter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    /// Whitespace, including U+3000 ideographic space.
    Space,
    /// Pause punctuation: `long` for sentence ends, `question` for question marks.
    Pause { long: bool, question: bool },
    /// A Han character (CJK unified ideographs, extensions, compatibility ideographs, 〇).
    Han,
    /// An ASCII letter (after folding: lowercase).
    Letter,
    /// An ASCII digit (after folding).
    Digit,
    /// An apostrophe (after folding `’` and `‘` to `'`); part of a Latin word between letters.
    Apostrophe,
    /// Anything else: emoji, symbols, brackets, quotes, other scripts.
    Other,
}

/// Fold width and case: full-width ASCII (U+FF01..U+FF5E) to half-width, U+3000 to space, ASCII upper to lower
/// case, curly single quotes to `'`. Traditional → simplified is the lexicon's table, applied separately.
#[inline]
pub fn fold(c: char) -> char {
    let u = c as u32;
    let c = if (0xFF01..=0xFF5E).contains(&u) {
        char::from_u32(u - 0xFEE0).unwrap_or(c)
    } else if u == 0x3000 {
        ' '
    } else if u == 0x2019 || u == 0x2018 {
        '\''
    } else {
        c
    };
    c.to_ascii_lowercase()
}

/// True for Han characters.
#[inline]
pub fn is_han(c: char) -> bool {
    matches!(c as u32,
        0x4E00..=0x9FFF | 0x3400..=0x4DBF | 0xF900..=0xFAFF | 0x20000..=0x3134F | 0x3007)
}

/// The class of an already folded character.
#[inline]
pub fn class(c: char) -> Class {
    match c {
        'a'..='z' => Class::Letter,
        '0'..='9' => Class::Digit,
        '\'' => Class::Apostrophe,
        ',' | '、' | ';' | '；' | ':' | '：' | '，' | '…' | '﹐' | '﹑' | '﹔' | '﹕' | '､' => {
            Class::Pause {
                long: false,
                question: false,
            }
        }
        '.' | '。' | '!' | '！' | '｡' | '﹒' | '﹗' => Class::Pause {
            long: true,
            question: false,
        },
        '?' | '？' | '﹖' => Class::Pause {
            long: true,
            question: true,
        },
        c if c.is_whitespace() => Class::Space,
        c if is_han(c) => Class::Han,
        _ => Class::Other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folding() {
        assert_eq!(fold('Ａ'), 'a');
        assert_eq!(fold('１'), '1');
        assert_eq!(fold('？'), '?');
        assert_eq!(fold('\u{3000}'), ' ');
        assert_eq!(fold('’'), '\'');
        assert_eq!(fold('Q'), 'q');
        assert_eq!(fold('你'), '你');
        assert_eq!(
            class(fold('，')),
            Class::Pause {
                long: false,
                question: false
            }
        );
        assert_eq!(
            class('？'),
            Class::Pause {
                long: true,
                question: true
            }
        );
        assert_eq!(
            class('。'),
            Class::Pause {
                long: true,
                question: false
            }
        );
        assert_eq!(class('你'), Class::Han);
        assert_eq!(class('😀'), Class::Other);
        assert_eq!(class('\n'), Class::Space);
    }
}
