//! The national common CSL dictionary (《国家通用手语词典》, 2019) as a reference to check against
//! and draft from: `../shared/data/reference/csl-dictionary.db` (SQLite; its README gives the
//! schema and the terms). Nothing read here is ever written into the repository or an archive:
//! an entry cites the sign it follows by its id ([`RefSign::id`]), and the descriptions the
//! drafts are made from stay in the database.
//!
//! [`Reference::open`] reads the whole table once (6,699 signs, about 1 MB of text); the rest is
//! lookups in memory. [`split_description`] cuts a sign's 打法 into the parts signed one after the
//! other (（一）…（二）…) and its bracketed usage notes.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Why the reference could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    #[error("{path}: no such file (the national CSL dictionary; see ../shared/data/reference/README.md)")]
    Missing { path: String },
    #[error("{path}: {source}")]
    Sqlite {
        path: String,
        source: rusqlite::Error,
    },
}

/// One sign of the dictionary.
#[derive(Clone, Debug, PartialEq)]
pub struct RefSign {
    /// `signs.id`: what an entry's `source` cites (`ref = 3608`).
    pub id: u32,
    /// The headword line as the book prints it (`书（本、册）`).
    pub headword: String,
    /// The official description of how the sign is made (打法).
    pub description: String,
    /// The drawing's file in the dictionary's image folder (`images/v2_txt006_213.jpg`).
    pub image_path: String,
    /// The words this sign means, in the book's order.
    pub meanings: Vec<Meaning>,
}

/// A word a sign means; `variant` numbers a word's signs (①②) where it has several.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Meaning {
    pub text: String,
    pub variant: Option<u32>,
}

/// The dictionary, in memory.
#[derive(Clone, Debug)]
pub struct Reference {
    signs: Vec<RefSign>,
    by_id: HashMap<u32, usize>,
    /// Word → the signs that mean it, ordered by variant.
    by_word: HashMap<String, Vec<usize>>,
}

/// Where the shared reference lies beside a checkout of this repository.
pub fn default_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/reference/csl-dictionary.db")
}

impl Reference {
    /// Reads every sign and meaning of the database at `path` (opened read-only).
    pub fn open(path: &Path) -> Result<Reference, ReferenceError> {
        let shown = path.display().to_string();
        if !path.is_file() {
            return Err(ReferenceError::Missing { path: shown });
        }
        let sql = |source| ReferenceError::Sqlite {
            path: shown.clone(),
            source,
        };
        let conn = rusqlite::Connection::open_with_flags(
            path,
            rusqlite::OpenFlags::SQLITE_OPEN_READ_ONLY | rusqlite::OpenFlags::SQLITE_OPEN_NO_MUTEX,
        )
        .map_err(sql)?;
        let mut signs = Vec::new();
        {
            let mut stmt = conn
                .prepare(
                    "SELECT id, COALESCE(source_entry, ''), COALESCE(description, ''), \
                     COALESCE(image_path, '') FROM signs ORDER BY id",
                )
                .map_err(sql)?;
            let rows = stmt
                .query_map([], |r| {
                    Ok(RefSign {
                        id: r.get(0)?,
                        headword: r.get(1)?,
                        description: r.get(2)?,
                        image_path: r.get(3)?,
                        meanings: Vec::new(),
                    })
                })
                .map_err(sql)?;
            for row in rows {
                signs.push(row.map_err(sql)?);
            }
        }
        let by_id: HashMap<u32, usize> = signs.iter().enumerate().map(|(i, s)| (s.id, i)).collect();
        let mut by_word: HashMap<String, Vec<(Option<u32>, usize)>> = HashMap::new();
        {
            let mut stmt = conn
                .prepare(
                    "SELECT sign_id, text, variant_index FROM meanings \
                     ORDER BY sign_id, order_in_entry, id",
                )
                .map_err(sql)?;
            let rows = stmt
                .query_map([], |r| {
                    Ok((
                        r.get::<_, u32>(0)?,
                        r.get::<_, String>(1)?,
                        r.get::<_, Option<u32>>(2)?,
                    ))
                })
                .map_err(sql)?;
            for row in rows {
                let (sign, text, variant) = row.map_err(sql)?;
                let text = text.trim().to_string();
                let Some(&i) = by_id.get(&sign) else { continue };
                if text.is_empty() {
                    continue;
                }
                by_word.entry(text.clone()).or_default().push((variant, i));
                signs[i].meanings.push(Meaning { text, variant });
            }
        }
        let by_word = by_word
            .into_iter()
            .map(|(w, mut v)| {
                v.sort_by_key(|&(variant, i)| (variant.unwrap_or(0), i));
                v.dedup_by_key(|x| x.1);
                (w, v.into_iter().map(|x| x.1).collect())
            })
            .collect();
        Ok(Reference {
            signs,
            by_id,
            by_word,
        })
    }

    /// Opens the shared copy ([`default_path`]), or says why not.
    pub fn open_default() -> Result<Reference, ReferenceError> {
        Reference::open(&default_path())
    }

    pub fn len(&self) -> usize {
        self.signs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.signs.is_empty()
    }

    /// Every sign, by id.
    pub fn signs(&self) -> &[RefSign] {
        &self.signs
    }

    pub fn sign(&self, id: u32) -> Option<&RefSign> {
        self.by_id.get(&id).map(|&i| &self.signs[i])
    }

    /// The signs that mean `word`, variant ① first.
    pub fn signs_for(&self, word: &str) -> Vec<&RefSign> {
        self.by_word
            .get(word)
            .map(|v| v.iter().map(|&i| &self.signs[i]).collect())
            .unwrap_or_default()
    }

    /// Whether `word` is a headword (a meaning of some sign).
    pub fn has_word(&self, word: &str) -> bool {
        self.by_word.contains_key(word)
    }

    /// Every word the dictionary has a sign for.
    pub fn words(&self) -> impl Iterator<Item = &str> {
        self.by_word.keys().map(String::as_str)
    }
}

/// A sign's 打法 cut into what is signed and what is said about it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SplitDescription {
    /// The parts signed one after the other (（一）…（二）…); one part for a simple sign.
    pub parts: Vec<String>,
    /// Bracketed lines about the sign's use (a sign from another country's signers, 可根据实际…).
    pub notes: Vec<String>,
}

/// The part markers the book numbers compounds with.
const PART_MARKERS: [&str; 8] = [
    "（一）",
    "（二）",
    "（三）",
    "（四）",
    "（五）",
    "（六）",
    "（七）",
    "（八）",
];

/// Cuts a description into its parts and notes: a line that starts with a part marker opens a
/// new part; a line wholly in full-width brackets is a note; other lines belong to the part
/// before them (or make the first part).
pub fn split_description(description: &str) -> SplitDescription {
    let mut out = SplitDescription::default();
    for line in description.lines().map(str::trim).filter(|l| !l.is_empty()) {
        if let Some(rest) = PART_MARKERS.iter().find_map(|m| line.strip_prefix(m)) {
            out.parts.push(rest.trim().to_string());
        } else if line.starts_with('（') && line.ends_with('）') {
            let inner = line.trim_start_matches('（').trim_end_matches('）');
            out.notes.push(inner.trim().to_string());
        } else if let Some(last) = out.parts.last_mut() {
            last.push_str(line);
        } else {
            out.parts.push(line.to_string());
        }
    }
    out
}

impl RefSign {
    /// [`split_description`] of this sign's 打法.
    pub fn split(&self) -> SplitDescription {
        split_description(&self.description)
    }

    /// Whether the book marks the sign as a foreign Deaf community's (a country's name as its
    /// people sign it).
    pub fn is_foreign(&self) -> bool {
        self.split()
            .notes
            .iter()
            .any(|n| n.contains("国外聋人手语"))
    }

    /// This sign's variant number for `word`, if the word has several signs.
    pub fn variant_for(&self, word: &str) -> Option<u32> {
        self.meanings
            .iter()
            .find(|m| m.text == word)
            .and_then(|m| m.variant)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn descriptions_split_into_parts_and_notes() {
        let d = "（一）一手甲。\n（二）一手乙，\n然后丙。\n（可根据实际表示）";
        let s = split_description(d);
        assert_eq!(s.parts, ["一手甲。", "一手乙，然后丙。"]);
        assert_eq!(s.notes, ["可根据实际表示"]);
        let s = split_description("双手丁。\n（另一种用法）");
        assert_eq!(s.parts, ["双手丁。"]);
        assert_eq!(s.notes, ["另一种用法"]);
        assert_eq!(split_description(""), SplitDescription::default());
    }

    #[test]
    fn a_missing_database_is_a_clear_error() {
        let e = Reference::open(Path::new("/nonexistent/csl.db")).unwrap_err();
        assert!(e.to_string().contains("no such file"), "{e}");
    }

    /// On the shared copy: every sign read, words looked up with their variants in order.
    #[test]
    fn the_shared_dictionary_reads_whole() {
        let r = match Reference::open_default() {
            Ok(r) => r,
            Err(e) => {
                eprintln!("skipped: {e}");
                return;
            }
        };
        assert_eq!(r.len(), 6699);
        assert!(r.words().count() >= 8000, "{}", r.words().count());
        let tomorrow = r.signs_for("明天");
        assert_eq!(tomorrow.len(), 1);
        assert_eq!(tomorrow[0].id, 3608);
        assert_eq!(tomorrow[0].split().parts.len(), 1);
        let patriotic = r.signs_for("爱国");
        assert_eq!(patriotic.len(), 2);
        assert_eq!(patriotic[0].variant_for("爱国"), Some(1));
        assert_eq!(patriotic[1].variant_for("爱国"), Some(2));
        assert!(patriotic[0].split().parts.len() >= 2);
        assert!(r.sign(2).unwrap().is_foreign());
        assert!(!r.sign(3608).unwrap().is_foreign());
        // Parts are never empty, and the markers never stay in them.
        for s in r.signs() {
            for p in s.split().parts {
                assert!(!p.is_empty(), "{}", s.id);
                assert!(
                    !PART_MARKERS.iter().any(|m| p.starts_with(m)),
                    "{}: {p}",
                    s.id
                );
            }
        }
    }
}
