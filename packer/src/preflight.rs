//! The checks `signpack build` makes before any expensive work (generating, solving and, above
//! all, compressing): every problem of a dictionary that can be found without them, reported all
//! at once, so that a dictionary of thousands of words fails in seconds, not after minutes of
//! compression, and with its whole list of problems, not the first one.
//!
//! Checked here: the avatar (readable, decodes); the lexicon (every form that is empty or too
//! long, every pair of words that fold to one form, `備` and `备`; synonyms of no word); each
//! capture (the BVH or `.pose` file exists, reads and parses; a BVH skeleton is the dictionary's;
//! its span lies within its frames); each description (its handshapes are in the library) and
//! each edit; described and `.pose` signs have an avatar to be made on. What only the expensive
//! work can find (a generator or solver error) is found by [`crate::build::build_archive`] after
//! these checks, which also reports it with every other, and compresses nothing once the build
//! has failed.

use signrt::Skeleton;

use crate::build::BuildError;
use crate::dictionary::{Dictionary, Entry};
use crate::import::bvh;
use crate::source::{bvh_skeleton, check_same_skeleton};

/// What the checks read and the build uses: the avatar (bytes and decoded) and the lexicon.
pub struct Checked {
    pub avatar: Option<(Vec<u8>, signrt::Avatar)>,
    pub lexicon: Vec<u8>,
}

/// Checks `dict` (see the module docs); `Err` holds every problem found.
pub fn check(dict: &Dictionary) -> Result<Checked, Vec<BuildError>> {
    let mut problems = Vec::new();
    let avatar = match &dict.avatar {
        Some(path) => match std::fs::read(path) {
            Err(source) => {
                problems.push(BuildError::Io {
                    path: path.display().to_string(),
                    source,
                });
                None
            }
            Ok(bytes) => match signrt::Avatar::decode(&bytes) {
                Ok(a) => Some((bytes, a)),
                Err(e) => {
                    problems.push(BuildError::Avatar {
                        path: path.display().to_string(),
                        what: e.to_string(),
                    });
                    None
                }
            },
        },
        None => None,
    };
    let needs_avatar: Vec<&Entry> = dict
        .entries
        .iter()
        .filter(|e| e.pose || e.generated.is_some())
        .collect();
    if dict.avatar.is_none() {
        if let Some(first) = needs_avatar.first() {
            problems.push(BuildError::Generate {
                word: first.gloss.clone(),
                what: format!(
                    "it and {} other described or .pose signs need an avatar (`avatar = ...` in \
                     the dictionary)",
                    needs_avatar.len() - 1
                ),
            });
        }
    }

    let builder = crate::lexicon_build::lexicon_builder(dict);
    let lexicon_problems = builder.problems();
    let lexicon = if lexicon_problems.is_empty() {
        builder.build().unwrap_or_else(|e| {
            problems.push(e.into());
            Vec::new()
        })
    } else {
        problems.extend(lexicon_problems.into_iter().map(BuildError::from));
        Vec::new()
    };

    let lib = crate::generate::HandshapeLibrary::builtin();
    let handshape = |entry: &Entry, name: &str, problems: &mut Vec<BuildError>| {
        if let Err(e) = lib.get(name) {
            problems.push(BuildError::Generate {
                word: entry.gloss.clone(),
                what: e.to_string(),
            });
        }
    };
    // The archive's skeleton is the first entry's: the avatar's for a made sign, else its BVH's.
    let mut reference: Option<Skeleton> = None;
    for entry in &dict.entries {
        for edit in &entry.edits {
            if let Some(h) = &edit.handshape {
                handshape(entry, h, &mut problems);
            }
        }
        if let Some(desc) = &entry.generated {
            let hands = desc
                .parts()
                .into_iter()
                .flat_map(|p| std::iter::once(&p.dominant).chain(&p.nondominant));
            for hand in hands {
                handshape(entry, &hand.handshape, &mut problems);
                if let Some(end) = &hand.end_handshape {
                    handshape(entry, end, &mut problems);
                }
            }
        }
        if entry.pose {
            if let Err(e) = crate::import::pose::PoseFile::read(&entry.bvh) {
                problems.push(e.into());
            }
        }
        if entry.pose || entry.generated.is_some() {
            if let (None, Some((_, a))) = (&reference, &avatar) {
                reference = Some(a.skeleton.clone());
            }
            continue;
        }
        let bvh = match bvh::read(&entry.bvh) {
            Ok(b) => b,
            Err(e) => {
                problems.push(crate::source::SourceError::from(e).into());
                continue;
            }
        };
        match bvh_skeleton(&bvh, &entry.bvh) {
            Err(e) => problems.push(e.into()),
            Ok(s) => match &reference {
                None => reference = Some(s),
                Some(r) => {
                    let free: Vec<bool> = bvh
                        .joints
                        .iter()
                        .map(|j| j.channels.iter().any(|c| !c.is_rotation()))
                        .collect();
                    if let Err(e) = check_same_skeleton(r, &s, &free, &entry.bvh) {
                        problems.push(e.into());
                    }
                }
            },
        }
        let frames = bvh.frames.len();
        let start = entry.start.unwrap_or(0);
        let end = entry.end.unwrap_or(frames.saturating_sub(1) as u32);
        if frames == 0 || start > end || end as usize >= frames {
            problems.push(BuildError::Span {
                path: entry.bvh.display().to_string(),
                start,
                end,
                frames,
            });
        }
    }
    // Made signs are on the avatar's skeleton, which must then be the captures' too.
    if let (Some(path), Some((_, a)), Some(r)) = (&dict.avatar, &avatar, &reference) {
        if !needs_avatar.is_empty() {
            if let Err(e) = check_same_skeleton(r, &a.skeleton, &[], path) {
                problems.push(e.into());
            }
        }
    }
    if problems.is_empty() {
        Ok(Checked { avatar, lexicon })
    } else {
        Err(problems)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::{build_archive, BuildOptions};
    use std::path::{Path, PathBuf};

    fn temp_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("signpack-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn assets() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets")
    }

    /// A BVH of `joints` joints in a chain and `frames` frames.
    fn bvh(joints: usize, frames: usize) -> String {
        let mut t = String::from("HIERARCHY\n");
        for j in 0..joints {
            let kind = if j == 0 { "ROOT" } else { "JOINT" };
            t += &format!(
                "{kind} j{j}\n{{\nOFFSET 0 10 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
            );
        }
        t += &"}\n".repeat(joints);
        t += &format!("MOTION\nFrames: {frames}\nFrame Time: 0.0333333\n");
        for f in 0..frames {
            t += &format!("{}\n", vec![format!("{}", f % 7); 3 * joints].join(" "));
        }
        t
    }

    const SIGN: &str =
        "source = \"test\"\nlocation = \"neutral\"\npalm = \"down\"\ndirection = \"out\"\n";

    fn options() -> BuildOptions {
        BuildOptions {
            compress: Default::default(),
            progress: false,
            jobs: 0,
        }
    }

    /// Six problems of five kinds, all reported by one build before anything is compressed.
    #[test]
    fn every_problem_is_reported_before_compressing() {
        let d = temp_dir("preflight");
        std::fs::write(d.join("b.bvh"), bvh(2, 4)).unwrap();
        std::fs::write(d.join("c.bvh"), bvh(3, 4)).unwrap();
        std::fs::write(
            d.join("signs.toml"),
            format!(
                "[signs.\"谢谢\"]\nhandshape = \"flat\"\n{SIGN}\n[signs.\"謝謝\"]\nhandshape = \"flat\"\n{SIGN}\n\
                 [signs.\"新\"]\nhandshape = \"no-such-shape\"\n{SIGN}"
            ),
        )
        .unwrap();
        let toml = format!(
            "avatar = {:?}\nsigns = \"signs.toml\"\n\
             [words.a]\nbvh = \"missing.bvh\"\n[words.b]\nbvh = \"b.bvh\"\n\
             [words.c]\nbvh = \"c.bvh\"\n[words.d]\nbvh = \"b.bvh\"\nstart = 1\nend = 9\n",
            assets()
                .join("avatar/mpfb2-body.srav")
                .display()
                .to_string()
        );
        std::fs::write(d.join("dict.toml"), toml).unwrap();
        let dict = Dictionary::load(&d.join("dict.toml")).unwrap();
        let e = build_archive(&dict, &options()).unwrap_err();
        let BuildError::Checks(problems) = &e else {
            panic!("not found before compressing: {e}")
        };
        let text = e.to_string();
        for want in [
            "missing.bvh",             // a file that is not there
            "c.bvh: skeleton differs", // a capture on another skeleton
            "span 1..=9 is outside the clip's 4 frames",
            "\"謝謝\", \"谢谢\" are one form", // two words that fold to one
            "\"no-such-shape\" is not in the handshape library",
            "mpfb2-body.srav: skeleton differs", // signs made on the avatar, captures not
        ] {
            assert!(text.contains(want), "{want:?} not in:\n{text}");
        }
        assert_eq!(problems.len(), 6, "{text}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// The default dictionary with one more word whose written form folds onto one of its words
    /// (謝謝 is 谢谢 in traditional characters): the lexicon conflict is found before any of the
    /// 584 signs is generated or compressed.
    #[test]
    fn a_folded_conflict_in_the_default_dictionary_is_found_first() {
        let d = temp_dir("preflight-default");
        std::fs::write(
            d.join("more.toml"),
            format!("[signs.\"謝謝\"]\nhandshape = \"flat\"\n{SIGN}"),
        )
        .unwrap();
        let a = assets();
        let default = std::fs::read_to_string(a.join("default.toml")).unwrap();
        let files: Vec<String> = default
            .lines()
            .find_map(|l| l.strip_prefix("signs = "))
            .expect("the default dictionary names its sign files")
            .trim_matches(|c| c == '[' || c == ']')
            .split(", ")
            .map(|f| format!("{:?}", a.join(f.trim_matches('"')).display().to_string()))
            .collect();
        let toml = format!(
            "avatar = {:?}\nsigns = [{}, \"more.toml\"]\nlexicon_file = {:?}\n",
            a.join("avatar/mpfb2-body.srav").display().to_string(),
            files.join(", "),
            a.join("signs/lexicon.toml").display().to_string(),
        );
        std::fs::write(d.join("dict.toml"), toml).unwrap();
        let dict = Dictionary::load(&d.join("dict.toml")).unwrap();
        assert!(dict.entries.len() > 500);
        match check(&dict) {
            Err(p) => {
                let text: Vec<String> = p.iter().map(|e| e.to_string()).collect();
                assert_eq!(p.len(), 1, "{text:#?}");
                assert!(
                    text[0].contains("\"謝謝\", \"谢谢\" are one form"),
                    "{}",
                    text[0]
                );
            }
            Ok(_) => panic!("the conflict was not found"),
        }
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn every_bad_sign_of_every_file_is_reported() {
        let d = temp_dir("preflight-signs");
        std::fs::write(
            d.join("one.toml"),
            format!(
                "[signs.a]\nhandshape = \"flat\"\nsource = \"t\"\nlocation = \"nowhere\"\npalm = \"down\"\ndirection = \"out\"\n\
                 [signs.b]\nhandshape = \"flat\"\n{SIGN}duration = 99\n"
            ),
        )
        .unwrap();
        std::fs::write(
            d.join("two.toml"),
            format!("[signs.c]\nhandshape = \"flat\"\n{SIGN}palm2 = 1\n"),
        )
        .unwrap();
        let toml = "signs = [\"one.toml\", \"two.toml\", \"three.toml\"]\n[words.x]\nbvh = \"x.bvh\"\nstart = 5\nend = 1\n";
        let e = Dictionary::parse(toml, &d.join("dict.toml"))
            .unwrap_err()
            .to_string();
        for want in [
            "\"nowhere\" is not a place",
            "duration 99",
            "palm2",
            "three.toml",
            "start is after end",
        ] {
            assert!(e.contains(want), "{want:?} not in:\n{e}");
        }
        assert!(e.contains("5 problems"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
