//! The bodies of the fuzz targets over the packer's readers (`fuzz/fuzz_targets/`), as plain
//! functions, so that `cargo test` replays every input the fuzzer ever kept
//! (`tests/fuzz-regressions/<target>/`) through exactly the code the fuzzer ran (the runtime's
//! readers are in [`signrt::fuzz`]).
//!
//! Each body takes arbitrary bytes, must not panic, hang or allocate without bound, and checks
//! what a successful read promises.
//!
//! - [`bvh`]: a BVH file: parsed, written back and parsed again (the same), made a skeleton and
//!   a source clip as `signpack build` does.
//! - [`pose`]: a `.pose` landmark file, solved onto the default avatar's rig as `signpack build`
//!   solves it (files of at most [`MAX_SOLVED_FRAMES`] frames).
//! - [`description`]: a sign description file (TOML), each sign (the first few) generated on the
//!   default avatar as `signpack build` generates it.
//! - [`dictionary`]: a dictionary TOML file, in a folder that holds nothing (so every path it
//!   names is missing).
//! - [`draft`]: a sign's description in the national dictionary's words (打法, UTF-8), drafted
//!   as `signpack draft` drafts it: the draft must be a description of the format (it parses,
//!   its handshapes are the table's) whatever the text.

use std::path::Path;
use std::sync::OnceLock;

use signrt::{Skeleton, Transform};

use crate::dictionary::{Dictionary, Entry};
use crate::import::bvh;
use crate::import::pose::PoseFile;
use signrt::bvh::Numbers;

/// The default avatar, whose skeleton described signs are generated on.
pub static DEFAULT_AVATAR: &[u8] = include_bytes!("../../assets/avatar/mpfb2-body.srav");

/// At most this many signs of one description file are generated (each takes milliseconds).
pub const MAX_GENERATED: usize = 2;

pub fn bvh(data: &[u8]) {
    let Ok(b) = bvh::parse(data, Path::new("fuzz.bvh")) else {
        return;
    };
    let channels = b.channel_count();
    assert!(b.frame_time.is_finite() && b.frame_time > 0.0);
    assert!(b.frames.iter().all(|f| f.len() == channels));
    assert!(b
        .joints
        .iter()
        .enumerate()
        .all(|(i, j)| j.parent.is_none_or(|p| p < i)));
    let text = b.to_text(Numbers::Exact);
    let back = bvh::parse(text.as_bytes(), Path::new("fuzz.bvh"))
        .unwrap_or_else(|e| panic!("written BVH does not parse: {e}\n{text}"));
    assert_eq!(back, b, "BVH write / parse round trip");
    let path = Path::new("fuzz.bvh");
    let Ok(skeleton) = crate::source::bvh_skeleton(&b, path) else {
        return;
    };
    if let Ok(clip) = crate::source::bvh_clip(&b, path) {
        assert_eq!(clip.frame_count(), b.frames.len());
        check_clip(&skeleton, &clip);
    }
}

/// Files longer than this are read but not solved (solving takes about a millisecond a frame).
pub const MAX_SOLVED_FRAMES: usize = 16;

pub fn pose(data: &[u8]) {
    let path = Path::new("fuzz.pose");
    let Ok(p) = PoseFile::parse(data, path) else {
        return;
    };
    let points: usize = p.components.iter().map(|c| c.points.len()).sum();
    assert!(
        p.frames.iter().all(|f| f.len() == points),
        "{points} points a frame"
    );
    assert!(p.fps.is_finite() && p.fps > 0.0);
    for (k, c) in p.components.iter().enumerate() {
        assert!(c.first_point + c.points.len() <= points);
        let inside =
            |&(a, b): &(u16, u16)| (a as usize) < c.points.len() && (b as usize) < c.points.len();
        assert!(c.limbs.iter().all(inside));
        assert!(
            p.components[..k].iter().all(|o| o.name != c.name),
            "{:?} twice",
            c.name
        );
        if let Some(name) = c.points.first() {
            assert_eq!(p.point_index(&c.name, name), Some(c.first_point));
        }
    }
    let _ = p.frames.iter().flatten().filter(|l| l.present()).count();
    if p.frame_count() <= MAX_SOLVED_FRAMES {
        let skeleton = avatar_skeleton();
        if let Ok(solved) = crate::import::pose_solve::solve(&p, path, avatar_rig()) {
            assert_eq!(solved.clip.frame_count(), p.frame_count());
            check_clip(skeleton, &solved.clip);
        }
    }
}

fn avatar_rig() -> &'static crate::generate::Rig {
    static R: OnceLock<crate::generate::Rig> = OnceLock::new();
    R.get_or_init(|| crate::generate::Rig::new(avatar_skeleton()).expect("the avatar's rig"))
}

fn avatar_skeleton() -> &'static Skeleton {
    static S: OnceLock<Skeleton> = OnceLock::new();
    S.get_or_init(|| {
        signrt::Avatar::decode(DEFAULT_AVATAR)
            .expect("the default avatar decodes")
            .skeleton
    })
}

pub fn description(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(signs) = crate::generate::parse_signs(text, "fuzz.toml") else {
        return;
    };
    let skeleton = avatar_skeleton();
    for (gloss, desc) in signs.into_iter().take(MAX_GENERATED) {
        let entry = Entry::described(gloss, desc);
        if let Ok((s, clip)) = crate::build::load_source(&entry, Some(skeleton)) {
            assert_eq!(&s, skeleton);
            assert!(clip.frame_count() >= 1);
            check_clip(&s, &clip);
        }
    }
}

pub fn draft(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let sign = crate::reference::RefSign {
        id: 1,
        headword: "x".into(),
        description: text.to_string(),
        image_path: String::new(),
        meanings: Vec::new(),
    };
    let d = crate::draft::draft("x", &sign, &crate::draft::DraftContext::default());
    let (read, clauses) = d.clause_counts();
    assert!(read <= clauses);
    // Marks quote the text; the draft without them must be a description of the format.
    let _ = d.to_toml(true);
    if d.parts.is_empty() {
        return;
    }
    let toml = d.to_toml(false);
    let signs = crate::generate::parse_signs(&toml, "draft.toml")
        .unwrap_or_else(|e| panic!("the draft does not parse: {e}\n{toml}"));
    assert_eq!(signs.len(), 1);
    let lib = crate::generate::HandshapeLibrary::builtin();
    for part in signs[0].1.parts() {
        for hand in std::iter::once(&part.dominant).chain(&part.nondominant) {
            for shape in std::iter::once(&hand.handshape).chain(&hand.end_handshape) {
                assert!(
                    lib.get(shape).is_ok(),
                    "handshape {shape:?} is not in the table"
                );
            }
        }
    }
}

pub fn dictionary(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(d) = Dictionary::parse(text, Path::new("/nonexistent/signpack-fuzz/dict.toml")) else {
        return;
    };
    assert!(
        d.entries.windows(2).all(|w| w[0].gloss < w[1].gloss),
        "entries sorted by gloss, each once"
    );
    for e in &d.entries {
        assert!(
            !e.gloss.trim().is_empty() && e.gloss.len() <= 255,
            "{:?}",
            e.gloss
        );
        if let (Some(s), Some(t)) = (e.start, e.end) {
            assert!(s <= t, "{}: span {s}..={t}", e.gloss);
        }
    }
}

/// A source clip's frames are whole and finite.
fn check_clip(skeleton: &Skeleton, clip: &crate::source::SourceClip) {
    let n = skeleton.len();
    assert!(clip.frame_time.is_finite() && clip.frame_time > 0.0);
    assert!(clip.rotations.iter().all(|f| f.len() == n));
    assert!(clip.translations.iter().all(|f| f.len() == n));
    let mut pose = vec![Transform::IDENTITY; n];
    for f in 0..clip.frame_count() {
        clip.local_pose(f, &mut pose);
        for t in &pose {
            assert!(
                t.rotation.is_finite() && t.translation.is_finite(),
                "frame {f}: {t:?}"
            );
        }
    }
    if let Some(face) = &clip.face {
        assert_eq!(face.len(), clip.frame_count());
        assert!(face.iter().flatten().all(|w| w.is_finite()));
    }
}
