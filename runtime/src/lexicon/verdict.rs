//! The verdict of the Deaf signers who reviewed a sign, as the lexicon stores it for each sign id (`signs`
//! section, `runtime/FORMAT.md` §7.9): `signrt --spell-rejected` spells words whose sign was judged wrong, the review page
//! shows it. (The sign's description summary and source are in the archive's `notes` entry, which only the review
//! page reads.)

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

    /// The review status byte of the lexicon's `signs` section: 0 not reviewed, 1 right, 2 wrong, 3 unsure.
    pub fn code(verdict: Option<Verdict>) -> u8 {
        match verdict {
            None => 0,
            Some(Verdict::Right) => 1,
            Some(Verdict::Wrong) => 2,
            Some(Verdict::Unsure) => 3,
        }
    }

    /// The status a byte stands for; `None` for a byte no version gives a meaning.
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
