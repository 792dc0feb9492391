//! The dictionary source: a TOML file naming each word's motion, or a folder of `.bvh` and
//! `.pose` files (one word per file, named by its stem).
//!
//! ```toml
//! # paths are relative to this file
//! [words.hello]
//! bvh = "motions/hello.bvh"   # or: pose = "recordings/hello.pose" (landmarks, solved onto the avatar)
//! start = 12          # optional: first frame of the useful span (0-based)
//! end = 80            # optional: last frame of the useful span, inclusive
//! pos = "interjection" # optional part of speech
//! synonyms = ["hi"]   # optional
//!
//! # a new word edited from another (captured, described, or itself edited): see
//! # assets/signs/README.md, "Editing a sign"
//! [words.bye]
//! base = "hello"
//! handshape = "fist"          # optional: every joint from the wrist on
//! rotate = "out 30"           # optional (or palm = "down"): the hand's orientation
//! location = "chest near"     # optional: the hand moved there by IK, its orientation kept
//! hand = "dominant"           # optional: dominant (default) | nondominant
//! ```
//!
//! A top-level `review = "review.toml"` names the verdicts of Deaf signers on the signs (the file the
//! review page exports, [`signrt::review`]); the build stores each sign's verdict in the lexicon.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

#[derive(Debug, thiserror::Error)]
pub enum DictionaryError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Toml { path: String, message: String },
    #[error("{path}: word {word:?}: {what}")]
    Entry {
        path: String,
        word: String,
        what: String,
    },
    #[error(
        "{path}: no words (expected `[words.NAME]` tables, or .bvh or .pose files in a folder)"
    )]
    Empty { path: String },
    #[error("{path}: {source}")]
    Review {
        path: String,
        source: signrt::review::ReviewError,
    },
    #[error(transparent)]
    Recordings(#[from] crate::recordings::RecordingsError),
    #[error(
        "{path}: {} problems:\n{}",
        problems.len(),
        problems.iter().map(|p| format!("  - {p}")).collect::<Vec<_>>().join("\n")
    )]
    Problems {
        path: String,
        problems: Vec<DictionaryError>,
    },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    /// The avatar (a `.srav` file) the archive carries, relative to this file.
    avatar: Option<PathBuf>,
    /// Sign descriptions to generate motion from (see assets/signs/README.md), on the avatar's skeleton:
    /// one file, or a list of files (a gloss may be described in only one of them).
    signs: Option<SignFiles>,
    /// Synonyms and function words in the descriptions' format (`assets/signs/lexicon.toml`).
    lexicon_file: Option<PathBuf>,
    /// Verdicts of Deaf signers on the signs (`review.toml`, written by the review page).
    review: Option<PathBuf>,
    #[serde(default)]
    lexicon: RawLexicon,
    #[serde(default)]
    words: BTreeMap<String, RawEntry>,
}

/// `signs = "a.toml"` or `signs = ["a.toml", "b.toml"]`.
#[derive(Debug, Deserialize)]
#[serde(untagged, expecting = "a path or a list of paths")]
enum SignFiles {
    One(PathBuf),
    Many(Vec<PathBuf>),
}

impl SignFiles {
    fn paths(&self) -> &[PathBuf] {
        match self {
            SignFiles::One(p) => std::slice::from_ref(p),
            SignFiles::Many(ps) => ps,
        }
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLexicon {
    /// Function words the sign language does not sign, beyond the built-in lists.
    #[serde(default)]
    omit: Vec<String>,
    /// Variant → base word.
    #[serde(default)]
    synonyms: BTreeMap<String, String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEntry {
    bvh: Option<PathBuf>,
    /// Landmarks (a `.pose` file) solved onto the avatar instead of captured joint rotations.
    pose: Option<PathBuf>,
    start: Option<u32>,
    end: Option<u32>,
    pos: Option<String>,
    #[serde(default)]
    synonyms: Vec<String>,
    /// Edited from this word instead of captured.
    base: Option<String>,
    hand: Option<String>,
    handshape: Option<String>,
    palm: Option<String>,
    rotate: Option<String>,
    location: Option<String>,
    /// For a word that is both recorded here and described in a sign file: which to use,
    /// `recording` (the default) or `description`.
    prefer: Option<String>,
}

/// One word of the dictionary.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    pub gloss: String,
    /// The captured motion (a BVH file, or a `.pose` landmark file when `pose` is set); empty
    /// when the sign is generated from `generated`.
    pub bvh: PathBuf,
    /// `bvh` is a `.pose` landmark file, solved onto the avatar's rig
    /// ([`crate::import::pose_solve`]).
    pub pose: bool,
    pub generated: Option<crate::generate::SignDescription>,
    /// Edits applied in order to the motion of `bvh` or `generated` (the root of a `base`
    /// chain), the root's first.
    pub edits: Vec<crate::edit::Edit>,
    /// Useful span, frames, both ends included; `None` ends mean the clip's own ends.
    pub start: Option<u32>,
    pub end: Option<u32>,
    pub part_of_speech: String,
    pub synonyms: Vec<String>,
}

impl Entry {
    /// A word made from a recording: `path` is a `.bvh` capture, or `.pose` landmarks when
    /// `pose`; every frame used, no edit, no part of speech or synonym.
    pub fn recorded(gloss: impl Into<String>, path: impl Into<PathBuf>, pose: bool) -> Entry {
        Entry {
            gloss: gloss.into(),
            bvh: path.into(),
            pose,
            generated: None,
            edits: Vec::new(),
            start: None,
            end: None,
            part_of_speech: String::new(),
            synonyms: Vec::new(),
        }
    }

    /// A word generated from its description.
    pub fn described(
        gloss: impl Into<String>,
        description: crate::generate::SignDescription,
    ) -> Entry {
        Entry {
            generated: Some(description),
            ..Entry::recorded(gloss, PathBuf::new(), false)
        }
    }
}

/// The words in a stable order (sorted by gloss), whatever order the source listed them in.
#[derive(Clone, Debug)]
pub struct Dictionary {
    pub entries: Vec<Entry>,
    pub avatar: Option<PathBuf>,
    /// Extra variant → base word mappings.
    pub synonyms: Vec<(String, String)>,
    pub function_words: Vec<String>,
    /// The review file the dictionary names, if any, and its verdicts (empty without one).
    pub review_path: Option<PathBuf>,
    pub reviews: signrt::review::ReviewFile,
    /// The report's lines on the recordings read: for a folder, each word's recording and why it
    /// was chosen, files left out ([`crate::recordings`]); for a dictionary file, each word both
    /// recorded and described and which of the two is used.
    pub recording_notes: Vec<String>,
}

impl Dictionary {
    /// Only the entries `words` names (and the synonyms of those): a preview of a few signs
    /// builds in seconds. Names that are no entry are returned.
    pub fn retain_words(&mut self, words: &[String]) -> Vec<String> {
        let missing = words
            .iter()
            .filter(|w| !self.entries.iter().any(|e| &e.gloss == *w))
            .cloned()
            .collect();
        self.entries.retain(|e| words.contains(&e.gloss));
        let kept: std::collections::HashSet<&str> =
            self.entries.iter().map(|e| e.gloss.as_str()).collect();
        self.synonyms
            .retain(|(_, base)| kept.contains(base.as_str()));
        missing
    }

    /// Glosses the review file judges that are no entry of the dictionary (a word renamed or
    /// removed since it was reviewed): their verdicts go nowhere, so the build warns about them.
    pub fn unmatched_reviews(&self) -> Vec<&str> {
        self.reviews
            .reviews
            .keys()
            .filter(|g| !self.entries.iter().any(|e| &e.gloss == *g))
            .map(String::as_str)
            .collect()
    }
}

impl Dictionary {
    /// Reads a TOML dictionary file, or a folder of recordings (`.bvh`, `.pose`, videos: one
    /// word per file, named by the file stem; [`crate::recordings`]).
    pub fn load(path: &Path) -> Result<Dictionary, DictionaryError> {
        Self::load_with(path, &crate::recordings::RecordingOptions::default())
    }

    /// [`Dictionary::load`] with the choices for a folder of recordings (an index of the
    /// dataset's names, the signer to take, progress while videos are read).
    pub fn load_with(
        path: &Path,
        recording: &crate::recordings::RecordingOptions,
    ) -> Result<Dictionary, DictionaryError> {
        let io = |source| DictionaryError::Io {
            path: path.display().to_string(),
            source,
        };
        let dict = if path.is_dir() {
            let (choices, mut recording_notes) = crate::recordings::collect(path, recording)?;
            let mut entries = Vec::new();
            for c in choices {
                let r = c.recording;
                if c.of > 1 {
                    recording_notes.push(format!(
                        "{}: {} of {} recordings, {}",
                        r.word,
                        r.found.display(),
                        c.of,
                        c.why
                    ));
                }
                entries.push(Entry::recorded(r.word, r.path, r.pose));
            }
            entries.sort_by(|a, b| a.gloss.cmp(&b.gloss));
            // Landmarks are solved onto an avatar's rig: the built-in one (a folder names none).
            let avatar = entries.iter().any(|e| e.pose).then(default_avatar_path);
            Dictionary {
                entries,
                avatar,
                synonyms: Vec::new(),
                function_words: Vec::new(),
                review_path: None,
                reviews: Default::default(),
                recording_notes,
            }
        } else {
            let text = std::fs::read_to_string(path).map_err(io)?;
            Self::parse(&text, path)?
        };
        if dict.entries.is_empty() {
            return Err(DictionaryError::Empty {
                path: path.display().to_string(),
            });
        }
        Ok(dict)
    }

    /// Parses TOML text; BVH paths are resolved against the file's folder.
    ///
    /// Every problem is reported, not only the first: a bad word, a sign file that does not
    /// read, a sign described twice… each becomes one item of [`DictionaryError::Problems`]
    /// (a TOML syntax error stops the parse at once: what follows it cannot be read).
    pub fn parse(text: &str, path: &Path) -> Result<Dictionary, DictionaryError> {
        let file: File = toml::from_str(text).map_err(|e| DictionaryError::Toml {
            path: path.display().to_string(),
            message: e.to_string().trim_end().replace('\n', " "),
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        let mut problems: Vec<DictionaryError> = Vec::new();
        let mut entries = Vec::new();
        // Edited words, resolved once every captured and described word is known.
        let mut pending: Vec<(String, String, crate::edit::Edit, RawEntry)> = Vec::new();
        // Words recorded here whose description (in a sign file) is to be used instead.
        let mut prefer_description: std::collections::BTreeSet<String> = Default::default();
        // What was decided for words both recorded and described (the build prints it).
        let mut notes: Vec<String> = Vec::new();
        for (gloss, raw) in file.words {
            let bad = |what: &str| DictionaryError::Entry {
                path: path.display().to_string(),
                word: gloss.clone(),
                what: what.to_string(),
            };
            if gloss.trim().is_empty() || gloss.len() > 255 {
                problems.push(bad("a word must have 1 to 255 bytes"));
                continue;
            }
            if let (Some(s), Some(e)) = (raw.start, raw.end) {
                if s > e {
                    problems.push(bad("start is after end"));
                    continue;
                }
            }
            let edit_fields = RawEdit {
                hand: raw.hand.as_deref(),
                handshape: raw.handshape.as_deref(),
                palm: raw.palm.as_deref(),
                rotate: raw.rotate.as_deref(),
                location: raw.location.as_deref(),
            };
            match raw.prefer.as_deref() {
                None | Some("recording") => {}
                Some("description") => {
                    prefer_description.insert(gloss.clone());
                }
                Some(other) => {
                    problems.push(bad(&format!(
                        "prefer = {other:?}: give \"recording\" or \"description\""
                    )));
                    continue;
                }
            }
            let (captured, pose) = match (&raw.bvh, &raw.pose) {
                (Some(_), Some(_)) => {
                    problems.push(bad("give bvh or pose, not both"));
                    continue;
                }
                (Some(b), None) => (Some(b.clone()), false),
                (None, Some(p)) => (Some(p.clone()), true),
                (None, None) => (None, false),
            };
            let bvh = match (&raw.base, captured) {
                (Some(_), Some(_)) => {
                    problems.push(bad("give bvh (or pose) or base, not both"));
                    continue;
                }
                (None, None) => {
                    problems.push(bad(
                        "needs bvh (a capture), pose (landmarks) or base (a word to edit)",
                    ));
                    continue;
                }
                (Some(base), None) => {
                    match crate::edit::Edit::parse(base, &edit_fields) {
                        Ok(edit) => pending.push((gloss.clone(), base.clone(), edit, raw)),
                        Err(e) => problems.push(bad(&e.to_string())),
                    }
                    continue;
                }
                (None, Some(file)) => file,
            };
            if edit_fields.hand.is_some()
                || edit_fields.handshape.is_some()
                || edit_fields.palm.is_some()
                || edit_fields.rotate.is_some()
                || edit_fields.location.is_some()
            {
                problems.push(bad("hand, handshape, palm, rotate and location edit a base word: they need base = \"WORD\""));
                continue;
            }
            entries.push(Entry {
                start: raw.start,
                end: raw.end,
                part_of_speech: raw.pos.unwrap_or_default(),
                synonyms: raw.synonyms,
                ..Entry::recorded(gloss, base.join(&bvh), pose)
            });
        }
        let mut synonyms: Vec<(String, String)> = file.lexicon.synonyms.into_iter().collect();
        let mut function_words = file.lexicon.omit;
        // A sign file's errors, one problem each.
        let gen_errs = |e: crate::generate::GenerateError| -> Vec<DictionaryError> {
            e.into_list()
                .into_iter()
                .map(|e| DictionaryError::Toml {
                    path: path.display().to_string(),
                    message: e.to_string(),
                })
                .collect()
        };
        if let Some(signs) = &file.signs {
            // Which sign file described each generated gloss, to name both in a duplicate's error.
            let mut described: BTreeMap<String, PathBuf> = BTreeMap::new();
            let paths: Vec<PathBuf> = signs.paths().iter().map(|p| base.join(p)).collect();
            let (per_file, bad) = crate::generate::description::load_sign_files(&paths);
            for e in bad {
                problems.extend(gen_errs(e));
            }
            for (signs, described_here) in paths.iter().zip(per_file) {
                for (gloss, desc) in described_here {
                    let twice = |what: String| DictionaryError::Entry {
                        path: path.display().to_string(),
                        word: gloss.clone(),
                        what,
                    };
                    if let Some(first) = described.get(&gloss) {
                        problems.push(twice(format!(
                            "described twice, in {} and in {}",
                            first.display(),
                            signs.display()
                        )));
                        continue;
                    }
                    if let Some(k) = entries.iter().position(|e: &Entry| e.gloss == gloss) {
                        // Recorded and described: the recording is what a signer made, so it is
                        // used unless the word's table says otherwise.
                        if !prefer_description.contains(&gloss) {
                            notes.push(format!(
                                "{gloss}: recorded ({}) and described (in {}): the recording is \
                                 used (prefer = \"description\" in [words.\"{gloss}\"] for the \
                                 description)",
                                entries[k].bvh.display(),
                                signs.display()
                            ));
                            described.insert(gloss.clone(), signs.clone());
                            continue;
                        }
                        notes.push(format!(
                            "{gloss}: recorded ({}) and described (in {}): the description is \
                             used (prefer = \"description\")",
                            entries[k].bvh.display(),
                            signs.display()
                        ));
                        entries.remove(k);
                    }
                    if pending.iter().any(|p| p.0 == gloss) {
                        problems.push(twice("both edited and described".into()));
                        continue;
                    }
                    described.insert(gloss.clone(), signs.clone());
                    entries.push(Entry::described(gloss, desc));
                }
            }
            entries.sort_by(|a, b| a.gloss.cmp(&b.gloss));
            for gloss in prefer_description
                .iter()
                .filter(|g| !described.contains_key(*g))
            {
                problems.push(DictionaryError::Entry {
                    path: path.display().to_string(),
                    word: gloss.clone(),
                    what: "prefer = \"description\", but no sign file describes it".into(),
                });
            }
        } else {
            for gloss in &prefer_description {
                problems.push(DictionaryError::Entry {
                    path: path.display().to_string(),
                    word: gloss.clone(),
                    what: "prefer = \"description\", but the dictionary names no sign file".into(),
                });
            }
        }
        let resolved = resolve_edits(&entries, &pending, path, &mut problems);
        entries.extend(resolved);
        entries.sort_by(|a, b| a.gloss.cmp(&b.gloss));
        if let Some(extras) = &file.lexicon_file {
            match crate::generate::load_lexicon_extras(&base.join(extras)) {
                Ok(x) => {
                    synonyms.extend(x.synonyms);
                    function_words.extend(x.function_words);
                }
                Err(e) => problems.extend(gen_errs(e)),
            }
        }
        let avatar = match file.avatar {
            Some(a) => Some(base.join(a)),
            None => entries.iter().any(|e| e.pose).then(default_avatar_path),
        };
        let review_path = file.review.map(|r| base.join(r));
        let reviews = match &review_path {
            Some(p) => {
                let shown = p.display().to_string();
                let read = std::fs::read_to_string(p)
                    .map_err(|source| DictionaryError::Io {
                        path: shown.clone(),
                        source,
                    })
                    .and_then(|text| {
                        signrt::review::ReviewFile::parse(&text).map_err(|source| {
                            DictionaryError::Review {
                                path: shown,
                                source,
                            }
                        })
                    });
                read.unwrap_or_else(|e| {
                    problems.push(e);
                    Default::default()
                })
            }
            None => Default::default(),
        };
        match problems.len() {
            0 => {}
            1 => return Err(problems.remove(0)),
            _ => {
                return Err(DictionaryError::Problems {
                    path: path.display().to_string(),
                    problems,
                })
            }
        }
        Ok(Dictionary {
            entries,
            avatar,
            synonyms,
            function_words,
            review_path,
            reviews,
            recording_notes: notes,
        })
    }
}

use crate::edit::RawEdit;

/// The avatar landmark files are solved onto where a dictionary names none: the one this
/// checkout carries (`assets/avatar/mpfb2-body.srav`, the default dictionary's).
pub fn default_avatar_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/avatar/mpfb2-body.srav")
}

/// Each edited word as an entry: the motion of the root of its `base` chain with the chain's edits
/// in order. Unknown bases and cycles are errors naming the word.
fn resolve_edits(
    entries: &[Entry],
    pending: &[(String, String, crate::edit::Edit, RawEntry)],
    path: &Path,
    problems: &mut Vec<DictionaryError>,
) -> Vec<Entry> {
    let mut out = Vec::new();
    'words: for (gloss, _, _, raw) in pending {
        let bad = |what: String| DictionaryError::Entry {
            path: path.display().to_string(),
            word: gloss.clone(),
            what,
        };
        let mut chain = vec![gloss.as_str()];
        let mut edits = Vec::new();
        let mut word = gloss.as_str();
        let root = loop {
            if let Some(p) = pending.iter().find(|p| p.0 == word) {
                edits.push(p.2.clone());
                let base = p.1.as_str();
                if chain.contains(&base) {
                    chain.push(base);
                    problems.push(bad(format!(
                        "base words form a cycle: {}",
                        chain.join(" -> ")
                    )));
                    continue 'words;
                }
                chain.push(base);
                word = base;
            } else if let Some(e) = entries.iter().find(|e| e.gloss == word) {
                break e;
            } else {
                problems.push(bad(format!(
                    "base word {word:?} is not in the dictionary (captured, described or edited)"
                )));
                continue 'words;
            }
        };
        edits.extend(root.edits.iter().cloned().rev());
        edits.reverse();
        out.push(Entry {
            gloss: gloss.clone(),
            bvh: root.bvh.clone(),
            pose: root.pose,
            generated: root.generated.clone(),
            edits,
            start: raw.start.or(root.start),
            end: raw.end.or(root.end),
            part_of_speech: raw.pos.clone().unwrap_or_default(),
            synonyms: raw.synonyms.clone(),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_entries_and_resolves_paths() {
        let d = Dictionary::parse(
            "[words.hello]\nbvh = \"m/hello.bvh\"\nstart = 3\nend = 9\npos = \"interjection\"\nsynonyms = [\"hi\"]\n\n[words.\"你好\"]\nbvh = \"n.bvh\"\n",
            Path::new("/d/dict.toml"),
        )
        .unwrap();
        assert_eq!(d.entries.len(), 2);
        assert_eq!(d.entries[0].gloss, "hello");
        assert_eq!(d.entries[0].bvh, PathBuf::from("/d/m/hello.bvh"));
        assert_eq!((d.entries[0].start, d.entries[0].end), (Some(3), Some(9)));
        assert_eq!(d.entries[0].synonyms, vec!["hi".to_string()]);
        assert_eq!(d.entries[1].gloss, "你好");
    }

    #[test]
    fn bad_files_name_the_problem() {
        let e = Dictionary::parse(
            "[words.a]\nbvh = \"x.bvh\"\nstart = 9\nend = 3\n",
            Path::new("d.toml"),
        )
        .unwrap_err();
        assert!(e.to_string().contains("start is after end"), "{e}");
        let e =
            Dictionary::parse("[words.a]\nbvhh = \"x.bvh\"\n", Path::new("d.toml")).unwrap_err();
        assert!(e.to_string().starts_with("d.toml:"), "{e}");
        let e = Dictionary::parse("[words.a\n", Path::new("d.toml")).unwrap_err();
        assert!(matches!(e, DictionaryError::Toml { .. }));
    }

    #[test]
    fn pose_entries_name_landmark_files_and_get_the_default_avatar() {
        let d = Dictionary::parse(
            "[words.essen]\npose = \"rec/essen.pose\"\nstart = 2\n",
            Path::new("/d/dict.toml"),
        )
        .unwrap();
        let e = &d.entries[0];
        assert!(e.pose);
        assert_eq!(e.bvh, PathBuf::from("/d/rec/essen.pose"));
        assert_eq!((e.start, e.end), (Some(2), None));
        assert_eq!(d.avatar, Some(default_avatar_path()));
        assert!(default_avatar_path().exists());
        let named = Dictionary::parse(
            "avatar = \"a.srav\"\n[words.essen]\npose = \"essen.pose\"\n",
            Path::new("/d/dict.toml"),
        )
        .unwrap();
        assert_eq!(named.avatar, Some(PathBuf::from("/d/a.srav")));
        let bvh_only = Dictionary::parse("[words.a]\nbvh = \"a.bvh\"\n", Path::new("d.toml"));
        assert_eq!(bvh_only.unwrap().avatar, None);
        for (text, what) in [
            (
                "[words.a]\nbvh = \"a.bvh\"\npose = \"a.pose\"\n",
                "give bvh or pose, not both",
            ),
            (
                "[words.a]\nbase = \"b\"\npose = \"a.pose\"\nhandshape = \"fist\"\n",
                "or base, not both",
            ),
            ("[words.a]\npos = \"noun\"\n", "pose (landmarks)"),
        ] {
            let e = Dictionary::parse(text, Path::new("d.toml")).unwrap_err();
            assert!(e.to_string().contains(what), "{e}");
        }
    }

    /// A fresh folder under the system's temporary folder, for tests that need files.
    fn temp_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("signpack-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    const SIGN: &str = "source = \"test\"\nhandshape = \"flat\"\nlocation = \"neutral\"\npalm = \"down\"\ndirection = \"out\"\n";

    #[test]
    fn signs_may_be_one_file_or_a_list_and_a_gloss_only_once() {
        let d = temp_dir("sign-lists");
        std::fs::write(d.join("a.toml"), format!("[signs.\"你\"]\n{SIGN}")).unwrap();
        std::fs::write(d.join("b.toml"), format!("[signs.\"我\"]\n{SIGN}")).unwrap();
        std::fs::write(d.join("c.toml"), format!("[signs.\"你\"]\n{SIGN}")).unwrap();
        let dict = d.join("dict.toml");

        let one = Dictionary::parse("signs = \"a.toml\"\n", &dict).unwrap();
        assert_eq!(one.entries.len(), 1);
        let both = Dictionary::parse("signs = [\"b.toml\", \"a.toml\"]\n", &dict).unwrap();
        let glosses: Vec<&str> = both.entries.iter().map(|e| e.gloss.as_str()).collect();
        assert_eq!(
            glosses,
            ["你", "我"],
            "sorted by gloss, whatever the file order"
        );
        assert!(both.entries.iter().all(|e| e.generated.is_some()));

        let e = Dictionary::parse("signs = [\"a.toml\", \"b.toml\", \"c.toml\"]\n", &dict)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("\"你\"")
                && e.contains("described twice")
                && e.contains("a.toml")
                && e.contains("c.toml"),
            "{e}"
        );
        let e = Dictionary::parse("signs = 3\n", &dict)
            .unwrap_err()
            .to_string();
        assert!(e.contains("a path or a list of paths"), "{e}");
        let e = Dictionary::parse("signs = [\"a.toml\", \"missing.toml\"]\n", &dict)
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing.toml"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// Issue #23: a word both recorded and described is signed from the recording unless its
    /// table prefers the description; either way the report says which.
    #[test]
    fn a_recording_beside_a_description_is_used_unless_the_description_is_preferred() {
        let d = temp_dir("recorded-and-described");
        std::fs::write(
            d.join("a.toml"),
            format!("[signs.\"你\"]\n{SIGN}[signs.\"我\"]\n{SIGN}"),
        )
        .unwrap();
        let dict = d.join("dict.toml");
        let recorded = Dictionary::parse(
            "signs = \"a.toml\"\n[words.\"你\"]\npose = \"rec/ni.pose\"\n",
            &dict,
        )
        .unwrap();
        let ni = recorded.entries.iter().find(|e| e.gloss == "你").unwrap();
        assert!(ni.pose && ni.generated.is_none() && ni.bvh.ends_with("rec/ni.pose"));
        assert_eq!(recorded.entries.len(), 2, "one entry a word");
        assert!(
            recorded.recording_notes.len() == 1
                && recorded.recording_notes[0].contains("the recording is used"),
            "{:?}",
            recorded.recording_notes
        );
        let described = Dictionary::parse(
            "signs = \"a.toml\"\n[words.\"你\"]\npose = \"rec/ni.pose\"\nprefer = \"description\"\n",
            &dict,
        )
        .unwrap();
        let ni = described.entries.iter().find(|e| e.gloss == "你").unwrap();
        assert!(!ni.pose && ni.generated.is_some());
        assert!(described.recording_notes[0].contains("the description is used"));
        for (text, what) in [
            (
                "signs = \"a.toml\"\n[words.x]\npose = \"x.pose\"\nprefer = \"description\"\n",
                "no sign file describes it",
            ),
            (
                "[words.x]\npose = \"x.pose\"\nprefer = \"description\"\n",
                "names no sign file",
            ),
            (
                "[words.x]\npose = \"x.pose\"\nprefer = \"both\"\n",
                "give \"recording\" or \"description\"",
            ),
        ] {
            let e = Dictionary::parse(text, &dict).unwrap_err().to_string();
            assert!(e.contains(what), "{e}");
        }
        std::fs::remove_dir_all(&d).unwrap();
    }

    fn default_dictionary() -> Dictionary {
        Dictionary::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/default.toml"))
            .unwrap()
    }

    #[test]
    fn the_default_dictionary_has_the_starter_vocabulary() {
        let dict = default_dictionary();
        let letters = dict
            .entries
            .iter()
            .filter(|e| crate::lexicon_build::letter_of(&e.gloss).is_some())
            .count();
        assert_eq!(letters, 30 + 11, "manual letters and 0–10");
        // Issue #22: at least 2,000 words besides the letters and digits (issue #5 asked 400);
        // the Chinese numerals 一–十 are words too, but sign as the digits do, so they are not
        // counted here.
        let numerals = ["一", "二", "三", "四", "五", "六", "七", "八", "九", "十"];
        let words = dict
            .entries
            .iter()
            .filter(|e| crate::lexicon_build::letter_of(&e.gloss).is_none())
            .filter(|e| !numerals.contains(&e.gloss.as_str()))
            .count();
        assert!(words >= 2000, "{words} words");
        for w in [
            "你好", "我们", "妈妈", "哥哥", "今天", "明天", "小时", "分钟", "去", "来", "吃",
            "知道", "医院", "谢谢",
        ] {
            assert!(dict.entries.iter().any(|e| e.gloss == w), "{w}");
        }
        for e in &dict.entries {
            let g = e
                .generated
                .as_ref()
                .expect("every default entry is generated");
            assert!(
                g.source.contains("Deaf signers"),
                "{}: {}",
                e.gloss,
                g.source
            );
        }
    }

    #[test]
    fn every_default_sign_is_told_apart_from_every_other() {
        // A word with the same hands (shape, place, palm, direction, movement) and face as another
        // word or a letter would look the same whatever the durations. A numeral word signs as its digit
        // (checked below), and so like the letter that shares the digit's sign (B = 4, O = 0);
        // letters and digits among themselves: generate::every_letter_pose_differs_from_every_other.
        let dict = default_dictionary();
        let numeral = |g: &str| "一二三四五六七八九十".chars().any(|c| c.to_string() == g);
        let spelled = |g: &str| crate::lexicon_build::letter_of(g).is_some() || numeral(g);
        // An edited word (`base = ...`) carries its base's description and its edits.
        let signs: Vec<(&str, &crate::generate::SignDescription)> = dict
            .entries
            .iter()
            .map(|e| (e.gloss.as_str(), e.generated.as_ref().unwrap()))
            .collect();
        let edits = |g: &str| {
            dict.entries
                .iter()
                .find(|e| e.gloss == g)
                .map(|e| e.edits.as_slice())
        };
        for (i, (a, sa)) in signs.iter().enumerate() {
            for (b, sb) in &signs[i + 1..] {
                if spelled(a) && spelled(b) && !(numeral(a) && numeral(b)) {
                    continue;
                }
                // The hands of every part, and the face and head (the dictionary tells 不是 from
                // 是否 by the questioning face alone).
                let hands = |d: &crate::generate::SignDescription| {
                    d.parts()
                        .into_iter()
                        .map(|p| {
                            (
                                p.hands,
                                p.dominant.clone(),
                                p.nondominant.clone(),
                                p.nonmanual.clone(),
                            )
                        })
                        .collect::<Vec<_>>()
                };
                let same = hands(sa) == hands(sb) && edits(a) == edits(b);
                assert!(!same, "{a} and {b} have the same description");
            }
        }
        // And the numeral words really are their digits' signs.
        for (k, n) in "一二三四五六七八九十".chars().enumerate() {
            let find = |g: &str| signs.iter().find(|(x, _)| *x == g).unwrap().1;
            let (w, d) = (find(&n.to_string()), find(&(k + 1).to_string()));
            assert_eq!(
                (&w.dominant, &w.nondominant),
                (&d.dominant, &d.nondominant),
                "{n}"
            );
        }
    }

    #[test]
    fn default_synonyms_name_words_of_the_dictionary() {
        let dict = default_dictionary();
        assert!(dict.synonyms.len() >= 100, "{}", dict.synonyms.len());
        for (form, base) in &dict.synonyms {
            assert!(
                dict.entries.iter().any(|e| &e.gloss == base),
                "synonym {form} → {base}: no such word"
            );
            assert!(
                !dict.entries.iter().any(|e| &e.gloss == form),
                "synonym {form} is a word of its own"
            );
        }
        for (form, base) in [
            ("您好", "你好"),
            ("谢了", "谢谢"),
            ("母亲", "妈妈"),
            ("大伙", "大家"),
        ] {
            assert!(
                dict.synonyms.iter().any(|(f, b)| f == form && b == base),
                "{form}"
            );
        }
    }

    fn assets() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets")
    }

    /// A dictionary over the default avatar and every sign file of the default dictionary, with
    /// extra `[words]` tables.
    fn with_words(words: &str) -> Result<Dictionary, DictionaryError> {
        let a = assets();
        let default = std::fs::read_to_string(a.join("default.toml")).unwrap();
        let signs = default
            .lines()
            .find(|l| l.starts_with("signs = "))
            .expect("the default dictionary names its sign files");
        let text = format!(
            "avatar = {:?}\n{signs}\n{words}",
            a.join("avatar/mpfb2-body.srav").display().to_string(),
        );
        Dictionary::parse(&text, &a.join("edited.toml"))
    }

    #[test]
    fn edited_words_resolve_their_base_chain_and_report_bad_bases() {
        let d = with_words(
            "[words.a]\nbase = \"你好\"\nhandshape = \"fist\"\n[words.b]\nbase = \"a\"\nrotate = \"up 20\"\n",
        )
        .unwrap();
        let b = d.entries.iter().find(|e| e.gloss == "b").unwrap();
        assert_eq!(b.generated.as_ref().unwrap().name, "你好");
        assert_eq!(b.edits.len(), 2);
        assert_eq!(b.edits[0].handshape.as_deref(), Some("fist"));
        assert!(b.edits[1].orientation.is_some());
        let e = with_words("[words.a]\nbase = \"不存在\"\nhandshape = \"fist\"\n").unwrap_err();
        assert!(e.to_string().contains("is not in the dictionary"), "{e}");
        let e = with_words(
            "[words.a]\nbase = \"b\"\nhandshape = \"fist\"\n[words.b]\nbase = \"a\"\nhandshape = \"flat\"\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("cycle"), "{e}");
        let e = with_words("[words.a]\nbvh = \"x.bvh\"\nhandshape = \"fist\"\n").unwrap_err();
        assert!(e.to_string().contains("need base"), "{e}");
        let e =
            with_words("[words.\"你好\"]\nbase = \"再见\"\nhandshape = \"fist\"\n").unwrap_err();
        assert!(e.to_string().contains("both edited and described"), "{e}");
    }

    #[test]
    fn an_edited_word_builds_into_an_archive() {
        let d = with_words(
            "[words.\"你好-拳\"]\nbase = \"你好\"\nhandshape = \"fist\"\nlocation = \"chest near\"\nrotate = \"out 20\"\n",
        )
        .unwrap();
        let mut d2 = d.clone();
        d2.entries
            .retain(|e| e.gloss == "你好-拳" || e.gloss == "你好");
        let options = crate::build::BuildOptions {
            compress: crate::compress::CompressOptions::default(),
            progress: false,
            jobs: 0,
        };
        let (bytes, report) = crate::build::build_archive(&d2, &options).unwrap();
        assert_eq!(report.clips.len(), 2);
        let a = signrt::format::Archive::open(&bytes).unwrap();
        let i = a.find_clip("你好-拳").unwrap();
        let j = a.find_clip("你好").unwrap();
        assert!(a.decode_clip(i).is_ok());
        assert_ne!(a.clips()[i].byte_len(), 0);
        assert_ne!(a.clip_bytes(i), a.clip_bytes(j));
    }
}
