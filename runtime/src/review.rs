//! Review files (`review.toml`): the verdicts of Deaf signers on a dictionary's signs, one table per
//! gloss. The browser's review page writes them (its wasm runs this code), `signpack build` reads the
//! one its dictionary names (`review = "review.toml"`) and stores each sign's verdict in the archive's
//! lexicon. One reader and one writer, here (feature `review`).
//!
//! ```toml
//! [review."你好"]
//! verdict = "right"        # right | wrong | unsure
//! comment = "the palm faces down in most regions"   # optional
//! reviewer = "Li Wei"      # optional
//! date = "2026-05-20"      # optional: YYYY-MM-DD (a TOML date works too)
//! ```
//!
//! Glosses are the archive's, exactly as written (the review page shows them). A table per gloss,
//! at most once (TOML itself refuses a repeated table).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::lexicon::Verdict;

/// One gloss's review.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Review {
    pub verdict: Verdict,
    /// Free text; may span lines. Empty when there is none.
    pub comment: String,
    /// Who judged (a name or initials); empty when not given.
    pub reviewer: String,
    /// When, as `YYYY-MM-DD`; empty when not given.
    pub date: String,
}

/// A whole review file: gloss → review, sorted by gloss.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ReviewFile {
    pub reviews: BTreeMap<String, Review>,
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ReviewError {
    #[error("not a review file: {}", one_line(.0))]
    Toml(#[source] toml::de::Error),
    #[error("review of {gloss:?}: {what}")]
    Entry {
        gloss: String,
        #[source]
        what: ReviewFieldError,
    },
}

/// Which field of one review is wrong, and how.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ReviewFieldError {
    #[error("the gloss is empty")]
    EmptyGloss,
    #[error("verdict {0:?} is not right, wrong or unsure")]
    Verdict(String),
    #[error("comment is {0} bytes, more than {MAX_COMMENT_BYTES}")]
    CommentTooLong(usize),
    #[error("reviewer must be one line of at most {MAX_REVIEWER_BYTES} bytes")]
    Reviewer,
    #[error("date {0:?} is not YYYY-MM-DD")]
    Date(String),
}

/// TOML's message (which may quote the line at fault over several lines) on one line.
fn one_line(e: &toml::de::Error) -> String {
    e.to_string().trim_end().replace('\n', " ")
}

/// The file as TOML has it.
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    #[serde(default)]
    review: BTreeMap<String, RawReview>,
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawReview {
    verdict: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    comment: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    reviewer: String,
    #[serde(
        default,
        skip_serializing_if = "String::is_empty",
        deserialize_with = "date_text"
    )]
    date: String,
}

/// A date given as a string or as a TOML local date.
fn date_text<'de, D: serde::Deserializer<'de>>(d: D) -> Result<String, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Date {
        Text(String),
        Toml(toml::value::Datetime),
    }
    Ok(match Date::deserialize(d)? {
        Date::Text(s) => s,
        Date::Toml(t) => t.to_string(),
    })
}

/// `YYYY-MM-DD` with a plausible month and day.
fn is_date(s: &str) -> bool {
    let b = s.as_bytes();
    let digits = |r: core::ops::Range<usize>| b[r].iter().all(u8::is_ascii_digit);
    if b.len() != 10 || b[4] != b'-' || b[7] != b'-' || !digits(0..4) {
        return false;
    }
    if !digits(5..7) || !digits(8..10) {
        return false;
    }
    let month = (b[5] - b'0') * 10 + (b[6] - b'0');
    let day = (b[8] - b'0') * 10 + (b[9] - b'0');
    (1..=12).contains(&month) && (1..=31).contains(&day)
}

/// Longest comment kept, in bytes (a review comment is a few sentences; this bounds a pasted essay).
pub const MAX_COMMENT_BYTES: usize = 4000;
/// Longest reviewer name, in bytes.
pub const MAX_REVIEWER_BYTES: usize = 200;

const HEADER: &str = "\
# Verdicts of Deaf signers on the signs of a signrt dictionary (written by the review page, web/).
# A dictionary names it with `review = \"review.toml\"`; `signpack build` stores each verdict in the
# archive, `signpack stats` counts them, and `signrt --spell-rejected` spells words judged wrong.
# One table per gloss: verdict = right | wrong | unsure, optional comment, reviewer, date (YYYY-MM-DD).
";

impl Review {
    /// Checks the fields a reader relies on; the message names the field.
    pub fn check(&self) -> Result<(), ReviewFieldError> {
        if self.comment.len() > MAX_COMMENT_BYTES {
            return Err(ReviewFieldError::CommentTooLong(self.comment.len()));
        }
        if self.reviewer.len() > MAX_REVIEWER_BYTES || self.reviewer.contains(['\n', '\r']) {
            return Err(ReviewFieldError::Reviewer);
        }
        if !self.date.is_empty() && !is_date(&self.date) {
            return Err(ReviewFieldError::Date(self.date.clone()));
        }
        Ok(())
    }
}

impl ReviewFile {
    /// Reads a review file's text; errors name the gloss and the field at fault.
    pub fn parse(text: &str) -> Result<ReviewFile, ReviewError> {
        let raw: RawFile = toml::from_str(text).map_err(ReviewError::Toml)?;
        let mut reviews = BTreeMap::new();
        for (gloss, r) in raw.review {
            let bad = |what: ReviewFieldError| ReviewError::Entry {
                gloss: gloss.clone(),
                what,
            };
            if gloss.trim().is_empty() {
                return Err(bad(ReviewFieldError::EmptyGloss));
            }
            let verdict = Verdict::from_name(r.verdict.trim())
                .ok_or_else(|| bad(ReviewFieldError::Verdict(r.verdict.clone())))?;
            let review = Review {
                verdict,
                comment: r.comment,
                reviewer: r.reviewer.trim().to_string(),
                date: r.date.trim().to_string(),
            };
            review.check().map_err(bad)?;
            reviews.insert(gloss, review);
        }
        Ok(ReviewFile { reviews })
    }

    /// The file's text: a comment saying what it is, then one table per gloss in gloss order. Same
    /// reviews, same bytes; [`ReviewFile::parse`] reads it back to the same reviews.
    pub fn to_toml(&self) -> String {
        let raw = RawFile {
            review: self
                .reviews
                .iter()
                .map(|(g, r)| {
                    (
                        g.clone(),
                        RawReview {
                            verdict: r.verdict.name().to_string(),
                            comment: r.comment.clone(),
                            reviewer: r.reviewer.clone(),
                            date: r.date.clone(),
                        },
                    )
                })
                .collect(),
        };
        let body = toml::to_string(&raw).unwrap_or_default();
        format!("{HEADER}\n{body}")
    }

    /// The review of `gloss`, if any.
    pub fn get(&self, gloss: &str) -> Option<&Review> {
        self.reviews.get(gloss)
    }

    /// Counts of each verdict: (right, wrong, unsure).
    pub fn counts(&self) -> (usize, usize, usize) {
        let n = |v| self.reviews.values().filter(|r| r.verdict == v).count();
        (n(Verdict::Right), n(Verdict::Wrong), n(Verdict::Unsure))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn review(verdict: Verdict, comment: &str) -> Review {
        Review {
            verdict,
            comment: comment.into(),
            reviewer: "李 \"Li\" Wei".into(),
            date: "2026-05-20".into(),
        }
    }

    #[test]
    fn writes_and_reads_back_every_kind_of_text() {
        let mut f = ReviewFile::default();
        f.reviews
            .insert("你好".into(), review(Verdict::Right, "looks right"));
        f.reviews.insert(
            "A".into(),
            review(
                Verdict::Wrong,
                "thumb \"out\", not in\nsecond line\\ tab\t end ''' \"\"\" # not a comment",
            ),
        );
        f.reviews
            .insert("thank you".into(), review(Verdict::Unsure, ""));
        f.reviews.insert(
            "a.b]\"[c".into(),
            Review {
                verdict: Verdict::Unsure,
                comment: String::new(),
                reviewer: String::new(),
                date: String::new(),
            },
        );
        let text = f.to_toml();
        assert!(text.starts_with("# Verdicts of Deaf signers"));
        assert!(
            text.contains("[review.\"你好\"]") || text.contains("[review.你好]"),
            "{text}"
        );
        let back = ReviewFile::parse(&text).unwrap();
        assert_eq!(back, f);
        assert_eq!(back.to_toml(), text, "same reviews, same bytes");
        assert_eq!(back.counts(), (1, 1, 2));
    }

    #[test]
    fn hand_written_files_with_toml_dates_and_bad_fields() {
        let f = ReviewFile::parse(
            "[review.\"你好\"]\nverdict = \"wrong\"\ndate = 2026-05-21\n\n[review.B]\nverdict = \"right\"\n",
        )
        .unwrap();
        assert_eq!(f.get("你好").unwrap().date, "2026-05-21");
        assert_eq!(f.get("B").unwrap().verdict, Verdict::Right);
        assert_eq!(f.get("B").unwrap().comment, "");
        assert_eq!(ReviewFile::parse("").unwrap(), ReviewFile::default());

        let err = |t: &str| ReviewFile::parse(t).unwrap_err().to_string();
        let e = err("[review.\"好\"]\nverdict = \"fine\"\n");
        assert!(
            e.contains("\"好\"") && e.contains("not right, wrong or unsure"),
            "{e}"
        );
        let e = err("[review.\"好\"]\nverdict = \"right\"\ndate = \"20.5.2026\"\n");
        assert!(e.contains("YYYY-MM-DD"), "{e}");
        let e = err("[review.\"好\"]\nverdict = \"right\"\nscore = 3\n");
        assert!(e.starts_with("not a review file"), "{e}");
        let e = err("[review.\"好\"]\ncomment = \"x\"\n");
        assert!(e.contains("verdict"), "{e}");
        let e = err("[review.\"好\"]\nverdict = \"right\"\n[review.\"好\"]\nverdict = \"wrong\"\n");
        assert!(e.starts_with("not a review file"), "{e}");
        let e = err(&format!(
            "[review.x]\nverdict = \"right\"\ncomment = \"{}\"\n",
            "x".repeat(MAX_COMMENT_BYTES + 1)
        ));
        assert!(e.contains("comment"), "{e}");
        assert!(is_date("2026-12-31") && !is_date("2026-13-01") && !is_date("2026-1-01"));
    }
}
