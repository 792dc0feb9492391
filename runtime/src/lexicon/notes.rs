//! What the lexicon says about each sign besides its forms: a one-line summary of how it is described, where
//! the description comes from, and the verdict of the Deaf signers who reviewed it (`signs` section,
//! FORMAT-lexicon.md). The review page shows them; `signrt --spell-rejected` spells words whose sign was judged
//! wrong.

/// A reviewer's judgement of a sign.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Verdict {
    /// The sign is right as it is.
    Right,
    /// The sign is wrong: it should not be shown as this word.
    Wrong,
    /// The reviewer is not sure (a variant, a regional form, a detail to check).
    Unsure,
}

impl Verdict {
    pub const ALL: [Verdict; 3] = [Verdict::Right, Verdict::Wrong, Verdict::Unsure];

    /// The name used in review files and JSON: `right`, `wrong`, `unsure`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Right => "right",
            Verdict::Wrong => "wrong",
            Verdict::Unsure => "unsure",
        }
    }

    /// The verdict named `name` (exactly as [`Verdict::name`] writes it).
    pub fn from_name(name: &str) -> Option<Verdict> {
        Verdict::ALL.into_iter().find(|v| v.name() == name)
    }

    /// The status byte of a sign note: 0 not reviewed, 1 right, 2 wrong, 3 unsure.
    pub fn code(verdict: Option<Verdict>) -> u8 {
        match verdict {
            None => 0,
            Some(Verdict::Right) => 1,
            Some(Verdict::Wrong) => 2,
            Some(Verdict::Unsure) => 3,
        }
    }

    /// The status a note's byte stands for; `None` for a byte no version gives a meaning.
    pub fn from_code(code: u8) -> Option<Option<Verdict>> {
        match code {
            0 => Some(None),
            1 => Some(Some(Verdict::Right)),
            2 => Some(Some(Verdict::Wrong)),
            3 => Some(Some(Verdict::Unsure)),
            _ => None,
        }
    }
}

impl core::fmt::Display for Verdict {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// One sign's note, read in place.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SignNote<'a> {
    /// The review verdict stored at build time; `None` until a reviewer has judged the sign.
    pub verdict: Option<Verdict>,
    /// A one-line summary of the sign's description (handshape, place, palm, movement…); may be empty.
    pub description: &'a str,
    /// Where the description or motion comes from; may be empty.
    pub source: &'a str,
}
