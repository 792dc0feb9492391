//! `signpack check --reference DB`: how far each entry agrees with the sign of the national
//! dictionary it cites (issue #22).
//!
//! An entry cites the sign it follows in its `source` (`ref = 3608`; `ref = 3753 + 2138` for a
//! word made of two signs one after the other; `ref = 5322 part 2` for one part of a compound).
//! The cited signs' 打法 are read by the draft reader ([`crate::draft`]) into their
//! [`SignFeatures`], and the entry's description gives its own; per entry and in total the two are
//! compared on:
//! - **hands**: one hand or two, part by part;
//! - **place**: head, trunk or the space in front, part by part (the dominant hand's);
//! - **handshape**: the dominant hand's, part by part, shapes the book writes alike counted as one
//!   ([`crate::draft::same_handshape`]);
//! - **repetition**: once, twice, or three times and more (几下), part by part;
//! - **parts**: how many.
//!
//! Entries that cite no sign (the word is not in the dictionary: the source says what the sign
//! follows instead) are counted apart. Nothing of the reference is printed but sign ids and the
//! compared features.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::dictionary::Dictionary;
use crate::draft::{draft, same_handshape, DraftContext, PartFeatures, SignFeatures};
use crate::reference::Reference;

/// One sign an entry cites: its id and, where the entry follows one part of it, which (1-based).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Citation {
    pub id: u32,
    pub part: Option<usize>,
}

/// Reads the citations of a `source` line: `ref = ID [part K] [+ ID [part K]]…`; none where the
/// source cites no sign.
pub fn citations(source: &str) -> Vec<Citation> {
    let Some(at) = source.find("ref = ") else {
        return Vec::new();
    };
    let rest = &source[at + "ref = ".len()..];
    let mut out = Vec::new();
    let mut words = rest.split_whitespace().peekable();
    while let Some(w) = words.next() {
        let digits: String = w.chars().take_while(char::is_ascii_digit).collect();
        let Ok(id) = digits.parse::<u32>() else { break };
        let mut part = None;
        let id_ended_clause = w.len() > digits.len();
        if !id_ended_clause && words.peek() == Some(&"part") {
            words.next();
            part = words.next().and_then(|k| {
                k.trim_end_matches(|c: char| !c.is_ascii_digit())
                    .parse::<usize>()
                    .ok()
            });
        }
        out.push(Citation { id, part });
        if words.peek() == Some(&"+") && !id_ended_clause {
            words.next();
            continue;
        }
        break;
    }
    out
}

/// The fields compared, as named in the report.
pub const FIELDS: [&str; 5] = ["hands", "place", "handshape", "repetition", "parts"];

/// One entry against its reference.
#[derive(Clone, Debug, Serialize)]
pub struct EntryAgreement {
    pub word: String,
    pub citations: Vec<Citation>,
    pub entry: SignFeatures,
    pub reference: SignFeatures,
    /// The fields (of [`FIELDS`]) that disagree.
    pub disagreements: Vec<&'static str>,
}

/// The totals and every entry's comparison.
#[derive(Clone, Debug, Serialize)]
pub struct ReferenceCheck {
    /// Entries with a description that cite a sign of the dictionary.
    pub entries_with_reference: usize,
    /// Described entries that cite none, with what their source says instead.
    pub entries_without_reference: Vec<(String, String)>,
    /// Cited ids that are not in the dictionary (a typo in a source).
    pub unknown_citations: Vec<(String, u32)>,
    /// Share of the entries with a reference that agree, per field (`hands`, `place`,
    /// `handshape`, `repetition`, `parts`) and on all of hands, place and handshape (`all3`).
    pub agreement: BTreeMap<&'static str, f64>,
    pub entries: Vec<EntryAgreement>,
}

fn repeat_class(n: u32) -> u32 {
    n.clamp(1, 3)
}

/// The fields on which `entry` and `reference` disagree.
pub fn compare(entry: &SignFeatures, reference: &SignFeatures) -> Vec<&'static str> {
    let mut out = Vec::new();
    let pairs: Vec<(&PartFeatures, &PartFeatures)> =
        entry.parts.iter().zip(&reference.parts).collect();
    let all = |f: &dyn Fn(&PartFeatures, &PartFeatures) -> bool| pairs.iter().all(|(a, b)| f(a, b));
    let same_len = entry.parts.len() == reference.parts.len();
    if !same_len || !all(&|a, b| a.two_hands == b.two_hands) {
        out.push("hands");
    }
    if !same_len || !all(&|a, b| a.place == b.place) {
        out.push("place");
    }
    if !same_len || !all(&|a, b| same_handshape(&a.handshape, &b.handshape)) {
        out.push("handshape");
    }
    if !same_len || !all(&|a, b| repeat_class(a.repeat) == repeat_class(b.repeat)) {
        out.push("repetition");
    }
    if !same_len {
        out.push("parts");
    }
    out
}

impl ReferenceCheck {
    /// Compares every described entry of `dict` with the signs it cites in `reference`.
    pub fn compute(dict: &Dictionary, reference: &Reference) -> ReferenceCheck {
        let ctx = DraftContext::default();
        let mut entries = Vec::new();
        let mut without = Vec::new();
        let mut unknown = Vec::new();
        for e in &dict.entries {
            let Some(desc) = &e.generated else { continue };
            let cited = citations(&desc.source);
            if cited.is_empty() {
                without.push((e.gloss.clone(), desc.source.clone()));
                continue;
            }
            let mut parts = Vec::new();
            let mut ok = true;
            for c in &cited {
                let Some(sign) = reference.sign(c.id) else {
                    unknown.push((e.gloss.clone(), c.id));
                    ok = false;
                    break;
                };
                let features = draft(&e.gloss, sign, &ctx).features();
                match c.part {
                    Some(k) if k >= 1 && k <= features.parts.len() => {
                        parts.push(features.parts[k - 1].clone())
                    }
                    Some(_) => {
                        unknown.push((e.gloss.clone(), c.id));
                        ok = false;
                        break;
                    }
                    None => parts.extend(features.parts),
                }
            }
            if !ok {
                continue;
            }
            let reference = SignFeatures { parts };
            let entry = SignFeatures::of_description(desc);
            let disagreements = compare(&entry, &reference);
            entries.push(EntryAgreement {
                word: e.gloss.clone(),
                citations: cited,
                entry,
                reference,
                disagreements,
            });
        }
        let n = entries.len();
        let share = |f: &dyn Fn(&EntryAgreement) -> bool| {
            entries.iter().filter(|e| f(e)).count() as f64 / n.max(1) as f64
        };
        let mut agreement = BTreeMap::new();
        for field in FIELDS {
            agreement.insert(field, share(&|e| !e.disagreements.contains(&field)));
        }
        agreement.insert(
            "all3",
            share(&|e| {
                !e.disagreements
                    .iter()
                    .any(|d| matches!(*d, "hands" | "place" | "handshape"))
            }),
        );
        ReferenceCheck {
            entries_with_reference: n,
            entries_without_reference: without,
            unknown_citations: unknown,
            agreement,
            entries,
        }
    }

    /// The bounds on the agreement: (name, value, bound).
    pub fn targets(&self) -> Vec<(String, f64, f64)> {
        [
            ("hands", 0.95),
            ("place", 0.90),
            ("handshape", 0.90),
            ("repetition", 0.85),
            ("parts", 0.90),
            ("all3", 0.85),
        ]
        .into_iter()
        .map(|(k, bound)| {
            let name = if k == "all3" {
                "reference: entries agreeing on hands, place and handshape all".to_string()
            } else {
                format!("reference: entries agreeing on {k}")
            };
            (name, self.agreement.get(k).copied().unwrap_or(0.0), bound)
        })
        .collect()
    }

    /// The comparison as a table: the totals, then every disagreeing entry.
    pub fn to_table(&self) -> String {
        let mut s = format!(
            "agreement with the national dictionary ({} entries citing a sign, {} citing none):\n",
            self.entries_with_reference,
            self.entries_without_reference.len()
        );
        for field in FIELDS.iter().copied().chain(["all3"]) {
            let v = self.agreement.get(field).copied().unwrap_or(0.0);
            s += &format!("  {field:<11} {:>6.1} %\n", 100.0 * v);
        }
        let disagreeing: Vec<&EntryAgreement> = self
            .entries
            .iter()
            .filter(|e| !e.disagreements.is_empty())
            .collect();
        if !disagreeing.is_empty() {
            s += &format!("{} entries disagree:\n", disagreeing.len());
            let part = |p: &PartFeatures| {
                format!(
                    "{} {:?} {} x{}",
                    if p.two_hands { "2h" } else { "1h" },
                    p.place,
                    p.handshape,
                    p.repeat
                )
            };
            let parts = |f: &SignFeatures| f.parts.iter().map(part).collect::<Vec<_>>().join(" | ");
            for e in disagreeing {
                let ids: Vec<String> = e.citations.iter().map(|c| c.id.to_string()).collect();
                s += &format!(
                    "  {:<10} ref {:<12} {:<28} entry: {}   reference: {}\n",
                    e.word,
                    ids.join("+"),
                    e.disagreements.join(","),
                    parts(&e.entry),
                    parts(&e.reference)
                );
            }
        }
        for (w, id) in &self.unknown_citations {
            s += &format!(
                "  {w}: cites {id}, which the dictionary does not have (or not that part)\n"
            );
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draft::PlaceClass;

    #[test]
    fn citations_are_read_from_the_source() {
        assert_eq!(citations("no reference: …"), []);
        assert_eq!(
            citations("ref = 3608 (《国家通用手语词典》); drafted"),
            [Citation {
                id: 3608,
                part: None
            }]
        );
        assert_eq!(
            citations("ref = 3753 + 2138 (the two signs one after the other)"),
            [
                Citation {
                    id: 3753,
                    part: None
                },
                Citation {
                    id: 2138,
                    part: None
                }
            ]
        );
        assert_eq!(
            citations("ref = 5322 part 2, the pronoun's plural"),
            [Citation {
                id: 5322,
                part: Some(2)
            }]
        );
        assert_eq!(
            citations("ref = 25, variant 1"),
            [Citation { id: 25, part: None }]
        );
    }

    fn part(two: bool, place: PlaceClass, shape: &str, repeat: u32) -> PartFeatures {
        PartFeatures {
            two_hands: two,
            place,
            handshape: shape.into(),
            repeat,
        }
    }

    #[test]
    fn features_are_compared_field_by_field() {
        let a = SignFeatures {
            parts: vec![part(false, PlaceClass::Head, "finger2", 2)],
        };
        assert!(compare(&a, &a).is_empty());
        let b = SignFeatures {
            parts: vec![part(true, PlaceClass::Space, "flat", 3)],
        };
        assert_eq!(
            compare(&a, &b),
            ["hands", "place", "handshape", "repetition"]
        );
        // Shapes the book writes alike agree; three times and more are one class.
        let c = SignFeatures {
            parts: vec![part(false, PlaceClass::Head, "hook2", 2)],
        };
        assert!(compare(&a, &c).is_empty());
        let d = SignFeatures {
            parts: vec![part(false, PlaceClass::Head, "finger2", 5)],
        };
        let e = SignFeatures {
            parts: vec![part(false, PlaceClass::Head, "finger2", 3)],
        };
        assert!(compare(&d, &e).is_empty());
        // A part missing disagrees on everything part by part.
        let two = SignFeatures {
            parts: vec![a.parts[0].clone(), a.parts[0].clone()],
        };
        assert!(compare(&a, &two).contains(&"parts"));
    }
}
