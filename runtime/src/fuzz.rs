//! The bodies of the fuzz targets over the runtime's readers (`fuzz/fuzz_targets/`), as plain
//! functions (feature `write`), so that `cargo test` replays every input the fuzzer ever kept
//! (`tests/fuzz-regressions/<target>/`) through exactly the code the fuzzer ran.
//!
//! Each body takes arbitrary bytes. It must not panic, hang or allocate without bound on any of
//! them; on input that reads, it checks what a successful read promises (a decoded clip samples to
//! finite unit rotations, a plan covers its text…), so a broken promise is a finding too.
//!
//! - [`archive`]: the bytes are an archive file: [`Archive::open`], then every entry decoded
//!   (clips, lexicon with its review statuses, avatar with its face shapes, anchors, notes).
//! - [`entries`]: the bytes are the entries of an archive ([`encode_entries`]), written into a
//!   zip with correct checksums before [`archive`] reads it: mutations reach the entries'
//!   decoders instead of stopping at the CRC.
//! - [`text`]: the bytes are a message: segmented and planned on the built-in dictionary
//!   ([`crate::text::plan_text`], with the non-manual rules), then sampled.

use std::cell::RefCell;
use std::io::{Cursor, Read, Write};
use std::sync::OnceLock;

use glam::Quat;

use crate::face::NEUTRAL_FACE;
use crate::format::Archive;
use crate::lexicon::{Letter, Lexicon, WordId, LETTER_COUNT};
use crate::plan::{HandJoints, PlanOptions, MAX_PLAN_ITEMS};
use crate::player::Player;
use crate::skeleton::Transform;

/// The built-in dictionary, as the `signrt` binary embeds it.
pub static DEFAULT_ARCHIVE: &[u8] = include_bytes!("../../assets/default.sign");

/// Texts every parsed lexicon segments: scripts, digits, punctuation, spaces, emoji.
const SAMPLE_TEXTS: [&str; 3] = [
    "你好，我明天去北京。張先生的電話是13812345678嗎？",
    "Hello   world, AB ab 2026! ＡＢＣ　１２３",
    "😀\u{200b}\t\n不是不去，没关系……谁？",
];

/// Opens `data` as an archive and, if it opens, decodes every entry.
pub fn archive(data: &[u8]) {
    if let Ok(a) = Archive::open(data) {
        read_everything(&a);
    }
}

/// Reads the entries encoded in `data` (see [`encode_entries`]) into a zip archive with valid
/// checksums, then [`archive`].
pub fn entries(data: &[u8]) {
    archive(&entries_to_zip(data));
}

fn read_everything(a: &Archive) {
    let skeleton = a.skeleton();
    let n = skeleton.len();
    let hands = HandJoints::resolve(skeleton)
        .ok()
        .map(|h| [h.elbow_l, h.wrist_l, h.elbow_r, h.wrist_r]);
    let mut pose = vec![Transform::IDENTITY; n];
    let mut face = NEUTRAL_FACE;
    for (i, info) in a.clips().iter().enumerate() {
        let _ = a.clip_frame_time(i);
        if let Some(h) = hands {
            for end in [false, true] {
                if let Some(p) = a.span_anchor(i, end, h) {
                    assert!(p.iter().all(|v| v.is_finite()), "anchor of clip {i}");
                }
            }
        }
        let Ok(clip) = a.decode_clip(i) else { continue };
        assert_eq!(clip.frame_count(), info.frame_count as u32);
        assert_eq!(clip.joint_count(), n);
        let keys = clip.key_frames();
        assert_eq!(keys.first(), Some(&0));
        assert_eq!(keys.last().map(|&k| k as u32), Some(clip.frame_count() - 1));
        assert!(keys.windows(2).all(|w| w[0] < w[1]), "keys ascend");
        assert!(clip.frame_time() > 0.0 && clip.frame_time().is_finite());
        let last = clip.frame_count() as f32 - 1.0;
        for frame in [
            0.0,
            info.span.0 as f32,
            info.span.1 as f32,
            last * 0.37,
            last,
            last + 9.0,
        ] {
            clip.sample_frame(frame, &mut pose);
            for t in &pose {
                assert!(finite_unit(t.rotation), "clip {i} frame {frame}: {t:?}");
                assert!(t.translation.is_finite(), "clip {i} frame {frame}: {t:?}");
            }
            clip.sample_face_frame(frame, &mut face);
            assert!(face.iter().all(|w| w.is_finite()), "clip {i} face");
        }
    }
    if let Some(bytes) = a.lexicon_bytes() {
        if let Ok(lex) = Lexicon::parse(bytes) {
            exercise_lexicon(&lex, a.clips().len());
        }
    }
    if let Ok(Some(notes)) = a.notes() {
        assert_eq!(notes.len(), a.clips().len());
        for i in 0..notes.len() {
            let n = notes.get(i).expect("a note per clip");
            let _ = (n.description.len(), n.source.len());
        }
        assert!(notes.get(notes.len()).is_none());
    }
    if let Ok(Some(bytes)) = a.avatar_bytes() {
        if let Ok(avatar) = crate::Avatar::decode(&bytes) {
            let palette = avatar.rest_palette();
            assert!(palette.iter().all(|t| t.translation.is_finite()));
            let mesh = &avatar.mesh;
            assert!(mesh
                .indices
                .iter()
                .all(|&i| (i as usize) < mesh.vertex_count()));
            // The face shapes (avatar v2) blended in at full weight, as the renderer does.
            let moved = mesh.face.moved_vertices();
            let mut local = vec![u16::MAX; mesh.vertex_count()];
            for (k, &v) in moved.iter().enumerate() {
                local[v as usize] = k as u16;
            }
            let mut face_positions: Vec<[f32; 3]> =
                moved.iter().map(|&v| mesh.positions[v as usize]).collect();
            crate::face_shapes::blend_into(&mesh.face, &[1.0; 52], &local, &mut face_positions);
            assert!(face_positions.iter().flatten().all(|x| x.is_finite()));
            let retarget = crate::retarget::Retarget::new(skeleton, &avatar.skeleton);
            let mut out = vec![Transform::IDENTITY; avatar.skeleton.len()];
            retarget.apply(skeleton.rest(), &mut out);
        }
    }
}

fn finite_unit(q: Quat) -> bool {
    q.is_finite() && (q.length() - 1.0).abs() < 1e-3
}

/// Segments the sample texts and reads every table entry a segmentation can reach.
fn exercise_lexicon(lex: &Lexicon, clips: usize) {
    let mut segments = Vec::new();
    for text in SAMPLE_TEXTS {
        segments.clear();
        if lex.segment(text, &mut segments).is_ok() {
            let mut at = 0;
            for s in &segments {
                assert_eq!(s.src.start, at, "segments are contiguous");
                assert!(s.src.end > s.src.start, "segments are not empty");
                at = s.src.end;
            }
            assert_eq!(at, text.len(), "segments cover the text");
        }
        for c in text.chars() {
            let _ = lex.pinyin(c);
            let _ = lex.simplify(c);
        }
        let _ = lex.find(text);
        segments.clear();
        if lex.spell(text, 7, &mut segments).is_ok() {
            let mut at = 7;
            for s in &segments {
                assert_eq!(s.src.start, at, "spelled segments are contiguous");
                at = s.src.end;
            }
            assert_eq!(at, 7 + text.len(), "spelled segments cover the text");
        }
    }
    for sign in (0..lex.review_statuses().min(4096) as u32).chain([u32::MAX]) {
        let _ = lex.verdict(sign);
    }
    // Every entry, bounded so a huge table cannot make one input slow.
    for i in (0..lex.len().min(4096) as u32).chain([u32::MAX]) {
        if let Some(w) = lex.word(WordId(i)) {
            let _ = lex.lookup(w.form);
            let _ = w.sign.map(|s| s as usize >= clips);
        }
    }
    for l in 0..LETTER_COUNT {
        if let Some(letter) = Letter::from_index(l) {
            let _ = lex.letter_sign(letter);
        }
    }
}

/// The entry names [`encode_entries`] codes as one byte (low nibble); 8 and up are an unknown
/// name, which the reader must refuse.
const NAMES: [&str; 8] = [
    "header", "skeleton", "index", "clips", "lexicon", "avatar", "anchors", "notes",
];
/// Separates the entries of [`encode_entries`]: four bytes that none of the seeds' entries hold,
/// so that a mutation inside one entry leaves the others whole.
pub const ENTRY_SEPARATOR: &[u8; 4] = b"\xF5\xE1\xF5\x01";
/// High bit of an entry's first byte: deflate it (else stored).
const DEFLATE: u8 = 0x80;

/// The entries of the zip archive `zip`, in the [`entries`] input format: for each entry, its
/// code byte (name, [`DEFLATE`] if the archive deflated it) and its bytes, separated by
/// [`ENTRY_SEPARATOR`]. For seeding the fuzzer from real archives; `None` if `zip` is no zip.
pub fn encode_entries(zip: &[u8]) -> Option<Vec<u8>> {
    let mut z = zip::ZipArchive::new(Cursor::new(zip)).ok()?;
    let mut out = Vec::new();
    for i in 0..z.len() {
        let mut f = z.by_index(i).ok()?;
        let name = f.name_raw().to_vec();
        let code = NAMES.iter().position(|n| n.as_bytes() == name).unwrap_or(8) as u8;
        let deflate = f.compression() != zip::CompressionMethod::Stored;
        let mut data = Vec::new();
        f.read_to_end(&mut data).ok()?;
        if i > 0 {
            out.extend_from_slice(ENTRY_SEPARATOR);
        }
        out.push(code | if deflate { DEFLATE } else { 0 });
        out.extend_from_slice(&data);
    }
    Some(out)
}

/// The zip archive of the entries in `data` (see [`encode_entries`]); deflated entries use the
/// fastest level, which the reader cannot tell from the writer's.
pub fn entries_to_zip(data: &[u8]) -> Vec<u8> {
    let mut zip = zip::ZipWriter::new(Cursor::new(Vec::new()));
    let stored = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .last_modified_time(zip::DateTime::default());
    let deflated = stored
        .compression_method(zip::CompressionMethod::Deflated)
        .compression_level(Some(1));
    let mut rest = data;
    let mut k = 0;
    while !rest.is_empty() || k == 0 {
        let (part, next) = match find(rest, ENTRY_SEPARATOR) {
            Some(at) => (&rest[..at], &rest[at + ENTRY_SEPARATOR.len()..]),
            None => (rest, &[][..]),
        };
        rest = next;
        k += 1;
        let Some((&code, body)) = part.split_first() else {
            continue;
        };
        let name = match NAMES.get((code & 0x0F) as usize) {
            Some(n) => n.to_string(),
            None => format!("x{}", code & 0x0F),
        };
        let options = if code & DEFLATE != 0 {
            deflated
        } else {
            stored
        };
        // A repeated name is refused by the zip writer: the first one counts.
        if zip.start_file(name, options).is_ok() {
            let _ = zip.write_all(body);
        }
    }
    zip.finish().map(|c| c.into_inner()).unwrap_or_default()
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

/// The built-in dictionary opened once per process, for [`text`].
struct Dictionary {
    archive: &'static Archive<'static>,
    lexicon: Lexicon<'static>,
}

fn dictionary() -> &'static Dictionary {
    static D: OnceLock<Dictionary> = OnceLock::new();
    D.get_or_init(|| {
        let archive: &'static Archive<'static> = Box::leak(Box::new(
            Archive::open(DEFAULT_ARCHIVE).expect("the built-in dictionary opens"),
        ));
        let lexicon = Lexicon::parse(archive.lexicon_bytes().expect("it has a lexicon"))
            .expect("its lexicon parses");
        Dictionary { archive, lexicon }
    })
}

thread_local! {
    static PLAYER: RefCell<Player<'static>> =
        RefCell::new(Player::new(dictionary().archive, None).expect("a player on the built-in dictionary"));
}

/// Plans `data` (as text; invalid UTF-8 replaced, as a message reader would) on the built-in
/// dictionary at a speed taken from the first byte, checks the plan's promises, and samples it.
pub fn text(data: &[u8]) {
    let d = dictionary();
    let (speed, body) = match data.split_first() {
        Some((&s, rest)) => (0.25 + s as f32 / 100.0, rest),
        None => (1.0, data),
    };
    let text = String::from_utf8_lossy(body);
    let options = PlanOptions {
        speed,
        ..PlanOptions::default()
    };
    PLAYER.with_borrow_mut(|player| {
        let tp = crate::text::plan_text(player, &d.lexicon, d.archive, &text, &options)
            .unwrap_or_else(|e| panic!("planning {text:?}: {e}"));
        let plan = &tp.plan;
        assert!(plan.items.len() <= MAX_PLAN_ITEMS);
        assert_eq!(tp.glosses.len(), plan.items.len());
        assert_eq!(tp.letters.len(), plan.items.len());
        let joined: String = plan.items.iter().map(|i| &text[i.src.clone()]).collect();
        assert_eq!(joined, text, "the items' sources are the text");
        assert!(plan.duration.is_finite() && plan.duration >= 0.0);
        let mut t = 0.0f32;
        for it in &plan.items {
            assert!(
                it.start.is_finite() && it.dur.is_finite() && it.dur >= 0.0,
                "{it:?}"
            );
            assert!(it.start + 1e-3 >= t, "items in time order: {it:?}");
            t = it.start;
        }
        for nm in &plan.nonmanual {
            assert!(nm.start >= -1e-3 && nm.dur >= 0.0, "{nm:?}");
            assert!(
                nm.start + nm.dur <= plan.duration + 1e-2,
                "{nm:?} in {}",
                plan.duration
            );
        }
        for k in 0..=4 {
            let at = plan.duration * k as f32 / 4.0;
            let palette = player
                .pose_live(plan, at, at)
                .expect("the plan's clips decode");
            assert!(palette.iter().all(|p| p.translation.is_finite()));
            assert!(player.face().iter().all(|w| w.is_finite()));
        }
    });
}
