//! The archive: the zip container and its own entries (`runtime/FORMAT.md`, the one specification
//! of every byte; the `lexicon` and `avatar` entries are read by [`crate::lexicon`] and
//! [`crate::avatar`], all through [`crate::bytes`]).
//!
//! An archive is a zip file. Its entries, each with the zip CRC-32 that [`Archive::open`] checks:
//! `header` (magic and version), `skeleton`, `index` (one record per clip), `clips` (the clip
//! streams back to back, stored uncompressed so they are read in place), and optionally `lexicon`,
//! `avatar`, `anchors` and `notes` (each sign's description summary and source, for review).

mod bytes;
mod notes;
mod skeleton;
#[cfg(feature = "write")]
mod write;

#[cfg(feature = "write")]
pub use notes::encode_notes;
pub use notes::{SignNote, SignNotes};
#[cfg(feature = "write")]
pub use write::{ArchiveWriter, ClipRecord, WriteError};

use std::borrow::Cow;
use std::io::{Cursor, Read};
use std::ops::Range;

use crate::clip::Clip;
use crate::codec::{decode_clip, CodecError};
use crate::skeleton::{Skeleton, SkeletonError};
use bytes::Reader;

/// The first eight bytes of the `header` entry.
pub const MAGIC: [u8; 8] = *b"SIGNRT\x1a\x00";
/// The newest format version this runtime reads and writes: version 3 with the optional `notes`
/// entry (FORMAT.md §11). The writer writes it exactly when the archive has notes.
pub const VERSION: u16 = 4;
/// The oldest format version this runtime reads (and writes, for an archive without notes):
/// version 3, the clip streams with face tracks.
pub const OLDEST_VERSION: u16 = 3;

/// Reading one entry of an archive (inflating it, then decoding it: the index's records, a clip
/// stream, the avatar) allocates at most this many times the bytes the entry occupies in the file,
/// plus [`ENTRY_SLACK_BYTES`], whatever the bytes say: a deflated entry inflates to at most
/// [`MAX_INFLATION`] times its size, an index record of at least 12 bytes becomes one
/// [`ClipInfo`] (72 bytes and its strings), a clip stream decodes into at most
/// [`crate::codec::MAX_DECODE_EXPANSION`] times its bytes, an avatar into about twice its
/// inflated bytes. Held with a counting allocator by `runtime/tests/entry_bounds.rs`.
pub const MAX_ENTRY_EXPANSION: usize = 128;
/// See [`MAX_ENTRY_EXPANSION`]: what reading an entry may allocate whatever its size (the
/// skeleton's at most 64 joints, the lexicon's lookup tables, a clip's fixed costs).
pub const ENTRY_SLACK_BYTES: usize = 64 * 1024;

/// A deflated entry may inflate to at most this many times its compressed size, plus
/// [`INFLATION_SLACK_BYTES`]: deflate can reach about 1000 : 1, so without this bound a few
/// kilobytes could claim (and make the reader allocate) megabytes. The default archive's entries
/// inflate by at most 6.4 (`notes`, descriptive text; the binary entries 2.5); the writer stores
/// an entry that would deflate better than this instead.
pub const MAX_INFLATION: u64 = 16;
/// See [`MAX_INFLATION`]: the allowance for short entries, whose deflate headers dominate.
pub const INFLATION_SLACK_BYTES: u64 = 4096;
/// The largest entry the reader inflates, whatever its compressed size.
pub const MAX_INFLATED_BYTES: u64 = 64 << 20;

/// Whether a deflated entry of `compressed` bytes may claim `uncompressed` bytes (FORMAT.md §1.2).
pub fn inflation_allowed(compressed: u64, uncompressed: u64) -> bool {
    uncompressed <= MAX_INFLATED_BYTES
        && uncompressed <= compressed.saturating_mul(MAX_INFLATION) + INFLATION_SLACK_BYTES
}

pub(crate) const ENTRY_HEADER: &str = "header";
pub(crate) const ENTRY_SKELETON: &str = "skeleton";
pub(crate) const ENTRY_INDEX: &str = "index";
pub(crate) const ENTRY_CLIPS: &str = "clips";
pub(crate) const ENTRY_LEXICON: &str = "lexicon";
pub(crate) const ENTRY_AVATAR: &str = "avatar";
pub(crate) const ENTRY_ANCHORS: &str = "anchors";
pub(crate) const ENTRY_NOTES: &str = "notes";

#[derive(Debug, thiserror::Error)]
pub enum ArchiveError {
    #[error("not a signrt archive: {0}")]
    NotAnArchive(String),
    /// The zip container itself cannot be read.
    #[error("not a signrt archive: {0}")]
    Zip(#[source] zip::result::ZipError),
    #[error("not a signrt archive: entry `{name}`: {source}")]
    ZipEntry {
        name: &'static str,
        #[source]
        source: zip::result::ZipError,
    },
    #[error("archive entry `{0}` is missing")]
    MissingEntry(&'static str),
    #[error("archive entry `{entry}` is corrupt: checksum {found:08x}, expected {expected:08x}")]
    Checksum {
        entry: &'static str,
        expected: u32,
        found: u32,
    },
    #[error(
        "archive format version {found} is not supported (this runtime reads versions {OLDEST_VERSION} to {VERSION})"
    )]
    Version { found: u16 },
    #[error("archive entry `{entry}` is malformed at byte {offset}: {what}")]
    Malformed {
        entry: &'static str,
        offset: usize,
        what: &'static str,
    },
    #[error("archive skeleton is invalid: {0}")]
    Skeleton(#[from] SkeletonError),
    #[error("clip {index} ({gloss}) is corrupt: {source}")]
    Clip {
        index: usize,
        gloss: String,
        source: CodecError,
    },
}

/// One clip's index record.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ClipInfo {
    pub gloss: String,
    /// Part of speech, if the source said (`noun`, `verb`, …); empty otherwise.
    pub part_of_speech: String,
    /// The useful span in source frames, both ends included: what a sentence plays.
    pub span: (u16, u16),
    pub frame_count: u16,
    data: Range<usize>,
}

impl ClipInfo {
    /// Bytes of this clip's stream.
    pub fn byte_len(&self) -> usize {
        self.data.len()
    }
}

/// An opened archive over borrowed bytes (a memory map or an asset buffer). Opening reads the
/// header, skeleton and index; clips are decoded on request.
pub struct Archive<'a> {
    bytes: &'a [u8],
    skeleton: Skeleton,
    clips: Vec<ClipInfo>,
    clip_data: &'a [u8],
    lexicon: Option<Cow<'a, [u8]>>,
    /// Whether there is an `avatar` entry; its bytes are read (and checked) only on request, since
    /// only a renderer needs them.
    has_avatar: bool,
    /// Whether there is a `notes` entry; read only on request (the review page).
    has_notes: bool,
    anchors: Option<Anchors<'a>>,
}

/// The `anchors` entry (FORMAT.md §10): each clip's elbow and wrist positions at both ends of its
/// useful span, so that planning a sentence needs no clip decoded.
#[derive(Debug)]
struct Anchors<'a> {
    step: f32,
    joints: [usize; 4],
    data: Cow<'a, [u8]>,
}

/// Bytes per clip in `anchors`: two ends × four joints × three i16.
pub(crate) const ANCHOR_CLIP_LEN: usize = 2 * 4 * 3 * 2;
pub(crate) const ANCHOR_HEADER_LEN: usize = 12;

impl<'a> Anchors<'a> {
    fn read(data: Cow<'a, [u8]>, clips: usize, joints: usize) -> Result<Self, ArchiveError> {
        let bad = |offset, what| ArchiveError::Malformed {
            entry: ENTRY_ANCHORS,
            offset,
            what,
        };
        if data.len() != ANCHOR_HEADER_LEN + clips * ANCHOR_CLIP_LEN {
            return Err(bad(0, "length is not 12 + 48 bytes per clip"));
        }
        // The length is checked: the header's reads cannot run short.
        let mut r = crate::bytes::Reader::new(&data);
        let step = r.f32().unwrap_or(f32::NAN);
        if !(step.is_finite() && step > 0.0) {
            return Err(bad(0, "step is not a positive number"));
        }
        // Every count times the step must be a finite position (the planner measures distances
        // on them): a step near f32::MAX passes the test above and makes them infinite.
        if !(step * 32768.0).is_finite() {
            return Err(bad(0, "step makes positions infinite"));
        }
        let mut js = [0usize; 4];
        for (k, j) in js.iter_mut().enumerate() {
            *j = r.u16().map_or(usize::MAX, usize::from);
            if *j >= joints {
                return Err(bad(4 + 2 * k, "joint index out of range"));
            }
        }
        Ok(Anchors {
            step,
            joints: js,
            data,
        })
    }

    fn get(&self, clip: usize, end: bool) -> Option<[glam::Vec3; 4]> {
        let o = ANCHOR_HEADER_LEN + clip * ANCHOR_CLIP_LEN + end as usize * (ANCHOR_CLIP_LEN / 2);
        let b = self.data.get(o..o + ANCHOR_CLIP_LEN / 2)?;
        let v = |k: usize| crate::bytes::i16_at(b, 2 * k).unwrap_or(0) as f32 * self.step;
        Some(core::array::from_fn(|j| {
            glam::Vec3::new(v(3 * j), v(3 * j + 1), v(3 * j + 2))
        }))
    }
}

impl<'a> Archive<'a> {
    pub fn open(bytes: &'a [u8]) -> Result<Archive<'a>, ArchiveError> {
        let mut zip = zip::ZipArchive::new(Cursor::new(bytes)).map_err(ArchiveError::Zip)?;
        let header = entry(&mut zip, bytes, ENTRY_HEADER)?
            .ok_or(ArchiveError::MissingEntry(ENTRY_HEADER))?;
        read_header(&header)?;
        // An unknown name is corruption (a newer writer is caught by the version above): a renamed optional entry must not
        // vanish silently.
        const KNOWN: [&str; 8] = [
            ENTRY_HEADER,
            ENTRY_SKELETON,
            ENTRY_INDEX,
            ENTRY_CLIPS,
            ENTRY_LEXICON,
            ENTRY_AVATAR,
            ENTRY_ANCHORS,
            ENTRY_NOTES,
        ];
        if let Some(name) = zip
            .file_names_raw()
            .find(|n| !KNOWN.iter().any(|k| k.as_bytes() == *n))
        {
            return Err(ArchiveError::NotAnArchive(format!(
                "unknown entry {:?}",
                String::from_utf8_lossy(name)
            )));
        }
        let skel = entry(&mut zip, bytes, ENTRY_SKELETON)?
            .ok_or(ArchiveError::MissingEntry(ENTRY_SKELETON))?;
        let skeleton = skeleton::decode(&skel)?;
        let clip_data = match entry(&mut zip, bytes, ENTRY_CLIPS)? {
            Some(Cow::Borrowed(b)) => b,
            Some(Cow::Owned(_)) => {
                return Err(ArchiveError::Malformed {
                    entry: ENTRY_CLIPS,
                    offset: 0,
                    what: "clips must be stored uncompressed",
                })
            }
            None => return Err(ArchiveError::MissingEntry(ENTRY_CLIPS)),
        };
        let index =
            entry(&mut zip, bytes, ENTRY_INDEX)?.ok_or(ArchiveError::MissingEntry(ENTRY_INDEX))?;
        let clips = read_index(&index, clip_data.len())?;
        let lexicon = entry(&mut zip, bytes, ENTRY_LEXICON)?;
        let has_avatar = zip.index_for_name(ENTRY_AVATAR).is_some();
        let has_notes = zip.index_for_name(ENTRY_NOTES).is_some();
        let anchors = match entry(&mut zip, bytes, ENTRY_ANCHORS)? {
            Some(a) => Some(Anchors::read(a, clips.len(), skeleton.len())?),
            None => None,
        };
        Ok(Archive {
            bytes,
            skeleton,
            clips,
            clip_data,
            lexicon,
            has_avatar,
            has_notes,
            anchors,
        })
    }

    /// Total bytes of the archive file.
    pub fn byte_len(&self) -> usize {
        self.bytes.len()
    }

    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    pub fn clips(&self) -> &[ClipInfo] {
        &self.clips
    }

    pub fn find_clip(&self, gloss: &str) -> Option<usize> {
        self.clips.iter().position(|c| c.gloss == gloss)
    }

    /// The coded bytes of clip `index`.
    pub fn clip_bytes(&self, index: usize) -> &'a [u8] {
        &self.clip_data[self.clips[index].data.clone()]
    }

    /// Decodes clip `index` (allocates the clip's key arrays).
    pub fn decode_clip(&self, index: usize) -> Result<Clip, ArchiveError> {
        let info = &self.clips[index];
        let clip = decode_clip(self.clip_bytes(index), &self.skeleton).map_err(|source| {
            ArchiveError::Clip {
                index,
                gloss: info.gloss.clone(),
                source,
            }
        })?;
        if clip.frame_count() != info.frame_count as u32 {
            return Err(ArchiveError::Clip {
                index,
                gloss: info.gloss.clone(),
                source: CodecError::Corrupt("frame count differs from the index"),
            });
        }
        Ok(clip)
    }

    /// The lexicon entry's bytes, if the archive has one.
    pub fn lexicon_bytes(&self) -> Option<&[u8]> {
        self.lexicon.as_deref()
    }

    /// The avatar entry's bytes, if the archive has one: borrowed when stored, inflated when
    /// deflated, CRC-checked either way. Read on each call and not kept by the archive, so a
    /// planner that draws nothing never holds the mesh; a renderer reads it once to upload.
    pub fn avatar_bytes(&self) -> Result<Option<Cow<'a, [u8]>>, ArchiveError> {
        if !self.has_avatar {
            return Ok(None);
        }
        let mut zip = zip::ZipArchive::new(Cursor::new(self.bytes)).map_err(ArchiveError::Zip)?;
        entry(&mut zip, self.bytes, ENTRY_AVATAR)
    }

    /// The `notes` entry (each clip's description summary and source), if the archive has one:
    /// inflated, CRC-checked and validated on each call, not kept by the archive (only the review
    /// page asks for it).
    pub fn notes(&self) -> Result<Option<SignNotes<'a>>, ArchiveError> {
        if !self.has_notes {
            return Ok(None);
        }
        let mut zip = zip::ZipArchive::new(Cursor::new(self.bytes)).map_err(ArchiveError::Zip)?;
        match entry(&mut zip, self.bytes, ENTRY_NOTES)? {
            Some(data) => Ok(Some(SignNotes::read(data, self.clips.len())?)),
            None => Ok(None),
        }
    }

    /// The stored world positions of joints `[elbow_l, wrist_l, elbow_r, wrist_r]` at the start
    /// (`end = false`) or end of `clip`'s useful span, when the archive has an `anchors` entry for
    /// exactly these joints.
    pub fn span_anchor(
        &self,
        clip: usize,
        end: bool,
        joints: [usize; 4],
    ) -> Option<[glam::Vec3; 4]> {
        let a = self.anchors.as_ref()?;
        if a.joints != joints {
            return None;
        }
        a.get(clip, end)
    }

    /// Whether the archive stores span anchors (planning then decodes no clip).
    pub fn has_anchors(&self) -> bool {
        self.anchors.is_some()
    }

    /// Seconds between the source frames of `clip`, read from its stream's header without decoding the clip.
    pub fn clip_frame_time(&self, index: usize) -> Result<f32, ArchiveError> {
        let info = &self.clips[index];
        crate::codec::peek_frame_time(&self.clip_data[info.data.clone()]).map_err(|source| {
            ArchiveError::Clip {
                index,
                gloss: info.gloss.clone(),
                source,
            }
        })
    }
}

/// An entry's bytes: borrowed from the archive when stored, inflated otherwise. The CRC-32 is
/// checked either way.
fn entry<'a>(
    zip: &mut zip::ZipArchive<Cursor<&'a [u8]>>,
    bytes: &'a [u8],
    name: &'static str,
) -> Result<Option<Cow<'a, [u8]>>, ArchiveError> {
    let malformed = |what| ArchiveError::Malformed {
        entry: name,
        offset: 0,
        what,
    };
    let mut file = match zip.by_name(name) {
        Ok(f) => f,
        Err(zip::result::ZipError::FileNotFound) => return Ok(None),
        Err(source) => return Err(ArchiveError::ZipEntry { name, source }),
    };
    let expected = file.crc32();
    if file.compression() == zip::CompressionMethod::Stored {
        let start = file.data_start().ok_or(malformed("no data offset"))? as usize;
        let len = file.compressed_size() as usize;
        let data = start
            .checked_add(len)
            .and_then(|end| bytes.get(start..end))
            .ok_or(malformed("data runs past the end of the archive"))?;
        let found = crc32fast::hash(data);
        if found != expected {
            return Err(ArchiveError::Checksum {
                entry: name,
                expected,
                found,
            });
        }
        Ok(Some(Cow::Borrowed(data)))
    } else {
        // Bound the size by the compressed bytes, so a corrupt header cannot make us allocate
        // more than MAX_INFLATION times what the entry occupies.
        let size = file.size();
        if size > MAX_INFLATED_BYTES {
            return Err(malformed("entry larger than 64 MiB"));
        }
        if !inflation_allowed(file.compressed_size(), size) {
            return Err(malformed(
                "entry claims to inflate to more than 16 times its compressed size",
            ));
        }
        let mut out = Vec::with_capacity(size as usize);
        // Never inflate past the claimed size: one byte more shows the claim is false.
        let read = (&mut file).take(size + 1).read_to_end(&mut out);
        // zip checks the CRC only when it reaches the size the header claims; a corrupt size
        // would slip past it, so check the inflated bytes ourselves.
        let found = crc32fast::hash(&out);
        if read.is_err() || out.len() as u64 != size || found != expected {
            return Err(ArchiveError::Checksum {
                entry: name,
                expected,
                found,
            });
        }
        Ok(Some(Cow::Owned(out)))
    }
}

fn read_header(b: &[u8]) -> Result<(), ArchiveError> {
    let mut r = Reader::new(b, ENTRY_HEADER);
    if r.bytes(8)? != MAGIC {
        return Err(ArchiveError::NotAnArchive("bad magic in header".into()));
    }
    let version = r.u16()?;
    if !(OLDEST_VERSION..=VERSION).contains(&version) {
        return Err(ArchiveError::Version { found: version });
    }
    r.finish()
}

fn read_index(b: &[u8], clip_bytes: usize) -> Result<Vec<ClipInfo>, ArchiveError> {
    let mut r = Reader::new(b, ENTRY_INDEX);
    let count = r.u32()? as usize;
    // Each record is at least 12 bytes (two empty strings' lengths, three u16, one u32): reject
    // counts the entry cannot hold before allocating.
    if count > b.len() / 12 {
        return Err(r.error("clip count larger than the index"));
    }
    let mut clips = Vec::with_capacity(count);
    let mut offset = 0usize;
    for _ in 0..count {
        let gloss = r.str8()?.to_owned();
        let part_of_speech = r.str8()?.to_owned();
        let frame_count = r.u16()?;
        let span = (r.u16()?, r.u16()?);
        let len = r.u32()? as usize;
        if frame_count == 0 || span.0 > span.1 || span.1 >= frame_count {
            return Err(r.error("span outside the clip"));
        }
        let end = offset
            .checked_add(len)
            .filter(|&e| e <= clip_bytes)
            .ok_or_else(|| r.error("clip data past the end of `clips`"))?;
        clips.push(ClipInfo {
            gloss,
            part_of_speech,
            span,
            frame_count,
            data: offset..end,
        });
        offset = end;
    }
    if offset != clip_bytes {
        return Err(r.error("`clips` holds bytes no clip owns"));
    }
    r.finish()?;
    Ok(clips)
}

#[cfg(all(test, feature = "write"))]
mod tests {
    use super::*;
    use crate::codec::{encode_clip, QuantTrack, QuantizedClip};
    use crate::skeleton::Transform;
    use glam::{Quat, Vec3};

    fn archive() -> (Skeleton, Vec<u8>) {
        let rest = vec![
            Transform::IDENTITY,
            Transform {
                rotation: Quat::from_rotation_x(0.3),
                translation: Vec3::new(0.0, 0.5, 0.0),
            },
        ];
        let s =
            Skeleton::new(vec!["root".into(), "arm".into()], vec![None, Some(0)], rest).unwrap();
        let mut w = ArchiveWriter::new(s.clone());
        for (g, frames) in [("hello", 20usize), ("你好", 31)] {
            let q = QuantizedClip {
                frame_time: 1.0 / 30.0,
                kept: vec![true; frames],
                rotations: vec![
                    QuantTrack::default(),
                    QuantTrack {
                        step_exponent: 40,
                        values: (0..frames as i32).map(|f| [f, -f, 3]).collect(),
                    },
                ],
                translations: vec![QuantTrack::default(); 2],
                face: Vec::new(),
            };
            w.clips.push(ClipRecord {
                gloss: g.into(),
                part_of_speech: "noun".into(),
                frame_count: frames as u16,
                span: (2, frames as u16 - 3),
                data: encode_clip(&q),
            });
        }
        w.lexicon = Some(b"lexicon bytes".to_vec());
        (s, w.to_bytes().unwrap())
    }

    #[test]
    fn round_trip_and_determinism() {
        let (s, bytes) = archive();
        assert_eq!(bytes, archive().1, "same input, same bytes");
        let a = Archive::open(&bytes).unwrap();
        assert_eq!(a.skeleton(), &s);
        assert_eq!(a.clips().len(), 2);
        let i = a.find_clip("你好").unwrap();
        assert_eq!(a.clips()[i].span, (2, 28));
        let clip = a.decode_clip(i).unwrap();
        assert_eq!(clip.frame_count(), 31);
        assert_eq!(a.lexicon_bytes(), Some(&b"lexicon bytes"[..]));
        assert!(a.avatar_bytes().unwrap().is_none());
    }

    #[test]
    fn notes_make_a_version_4_archive_read_on_request() {
        let (_, plain) = archive();
        let at = plain.windows(8).position(|w| w == MAGIC).unwrap();
        assert_eq!(&plain[at + 8..at + 10], &[3, 0], "no notes: version 3");
        assert!(Archive::open(&plain).unwrap().notes().unwrap().is_none());

        let (s, _) = archive();
        let mut w = ArchiveWriter::new(s);
        w.clips = {
            let (_, b) = archive();
            let a = Archive::open(&b).unwrap();
            (0..a.clips().len())
                .map(|i| ClipRecord {
                    gloss: a.clips()[i].gloss.clone(),
                    part_of_speech: String::new(),
                    frame_count: a.clips()[i].frame_count,
                    span: a.clips()[i].span,
                    data: a.clip_bytes(i).to_vec(),
                })
                .collect()
        };
        w.notes = Some(encode_notes(&[("one".into(), "src".into())]));
        assert!(
            matches!(w.to_bytes(), Err(WriteError::Notes(_))),
            "one note for two clips"
        );
        w.notes = Some(encode_notes(&[
            ("flat at chest".into(), "src".into()),
            ("fist at neutral".into(), "src".into()),
        ]));
        let bytes = w.to_bytes().unwrap();
        let at = bytes.windows(8).position(|w| w == MAGIC).unwrap();
        assert_eq!(&bytes[at + 8..at + 10], &[4, 0], "notes: version 4");
        let a = Archive::open(&bytes).unwrap();
        let notes = a.notes().unwrap().unwrap();
        assert_eq!(notes.get(1).unwrap().description, "fist at neutral");
        assert_eq!(notes.get(0).unwrap().source, "src");
    }

    #[test]
    fn anchors_are_checked_and_read_back() {
        let (skeleton, bytes) = crate::testkit::demo_archive();
        let a = Archive::open(&bytes).unwrap();
        let stored = a.anchors.as_ref().expect("the writer stores anchors");
        let n = a.clips().len();
        let ok = stored.data.to_vec();
        assert_eq!(ok.len(), ANCHOR_HEADER_LEN + n * ANCHOR_CLIP_LEN);
        let read = |b: Vec<u8>| Anchors::read(Cow::Owned(b), n, skeleton.len());
        assert!(read(ok.clone()).is_ok());
        assert!(read(ok[..ok.len() - 1].to_vec()).is_err(), "short");
        let mut b = ok.clone();
        b[0..4].copy_from_slice(&(-1.0f32).to_le_bytes());
        assert!(read(b).is_err(), "negative step");
        let mut b = ok.clone();
        b[0..4].copy_from_slice(&f32::NAN.to_le_bytes());
        assert!(read(b).is_err(), "NaN step");
        // Found by fuzzing (tests/fuzz-regressions/entries/): a finite step so large that the
        // counts times it are infinite.
        let mut b = ok.clone();
        b[0..4].copy_from_slice(&f32::MAX.to_le_bytes());
        assert!(read(b).is_err(), "step near f32::MAX");
        let mut b = ok.clone();
        b[0..4].copy_from_slice(&(f32::MAX / 32768.0).to_le_bytes());
        assert!(
            read(b).is_ok(),
            "the largest step whose positions are all finite"
        );
        let mut b = ok.clone();
        b[10..12].copy_from_slice(&(skeleton.len() as u16).to_le_bytes());
        assert!(read(b).is_err(), "joint out of range");
        // Another joint set than the planner's: not used.
        let h = crate::joints::HandJoints::resolve(&skeleton).unwrap();
        let joints = h.indices();
        assert!(a.span_anchor(0, false, joints).is_some());
        assert!(a.span_anchor(0, false, [0, 1, 2, 3]).is_none());
        assert!(
            a.span_anchor(n, false, joints).is_none(),
            "past the last clip"
        );
    }

    /// Every stored byte of every entry is covered by the entry's CRC-32 (FORMAT.md §1.2), and
    /// CRC-32 detects every single-bit error: each flip is a checksum error naming that entry.
    /// In a deflated entry a flip may instead land in the padding bits after the deflate stream's
    /// last block, which inflate never reads: then the entry's bytes come out unchanged. Clip
    /// streams, the lexicon and the avatar have no checksum of their own; this is theirs.
    #[test]
    fn every_flip_in_an_entry_is_caught() {
        let (s, clips) = crate::testkit::demo_clips();
        let mut w = crate::testkit::archive_writer(&s, &clips);
        w.lexicon = Some(crate::testkit::demo_lexicon().build().unwrap());
        w.avatar = Some((0..600u32).map(|i| (i * i % 251) as u8).collect());
        let bytes = w.to_bytes().unwrap();
        let clean = Archive::open(&bytes).unwrap();
        assert!(clean.has_anchors() && clean.lexicon_bytes().is_some());
        let mut zip = zip::ZipArchive::new(Cursor::new(&bytes[..])).unwrap();
        let mut entries = Vec::new();
        for i in 0..zip.len() {
            let f = zip.by_index(i).unwrap();
            let stored = f.compression() == zip::CompressionMethod::Stored;
            let (start, len) = (
                f.data_start().unwrap() as usize,
                f.compressed_size() as usize,
            );
            entries.push((f.name().unwrap().to_string(), stored, start..start + len));
        }
        assert_eq!(entries.len(), 7, "{entries:?}");
        let (mut flips, mut unread) = (0, 0);
        for (name, stored, range) in &entries {
            for at in range.clone() {
                for bit in 0..8 {
                    let mut b = bytes.clone();
                    b[at] ^= 1 << bit;
                    flips += 1;
                    let result = Archive::open(&b).and_then(|a| {
                        a.avatar_bytes()?;
                        Ok(a)
                    });
                    match result {
                        Err(ArchiveError::Checksum { entry, .. }) if entry == name => {}
                        Ok(a) if !stored => {
                            // Unread padding: everything reads as before.
                            unread += 1;
                            assert_eq!(a.skeleton(), clean.skeleton(), "{name}");
                            assert_eq!(a.clips(), clean.clips(), "{name}");
                            assert_eq!(a.lexicon_bytes(), clean.lexicon_bytes(), "{name}");
                            assert_eq!(a.avatar_bytes().unwrap(), clean.avatar_bytes().unwrap());
                            let o = a.anchors.as_ref().map(|x| x.data.to_vec());
                            assert_eq!(o, clean.anchors.as_ref().map(|x| x.data.to_vec()));
                        }
                        other => panic!(
                            "{name} (stored: {stored}) byte {} bit {bit}: {:?}",
                            at - range.start,
                            other.err()
                        ),
                    }
                }
            }
        }
        // Padding is at most 7 bits at the end of each deflate stream.
        assert!(
            unread <= 7 * entries.len(),
            "{unread} of {flips} flips unread"
        );
    }

    /// A deflated entry may not claim more than MAX_INFLATION times its compressed size: 64 MiB
    /// of zeros deflate to 64 KB; the reader refuses them before allocating, and the writer
    /// stores such an entry instead of deflating it.
    #[test]
    fn deflate_bombs_are_refused_and_never_written() {
        use std::io::Write;
        let (_, good) = archive();
        let zeros = vec![0u8; MAX_INFLATED_BYTES as usize];
        // Rebuild `good` with a lexicon entry of zeros, deflated whatever the ratio.
        let mut src = zip::ZipArchive::new(Cursor::new(&good[..])).unwrap();
        let mut out = zip::ZipWriter::new(Cursor::new(Vec::new()));
        for i in 0..src.len() {
            let f = src.by_index(i).unwrap();
            let name = f.name().unwrap().to_string();
            if name == ENTRY_LEXICON {
                let o = zip::write::SimpleFileOptions::default()
                    .compression_method(zip::CompressionMethod::Deflated);
                out.start_file(name, o).unwrap();
                out.write_all(&zeros).unwrap();
            } else {
                out.raw_copy_file(f).unwrap();
            }
        }
        let bomb = out.finish().unwrap().into_inner();
        assert!(bomb.len() < 200_000, "{} bytes", bomb.len());
        match Archive::open(&bomb) {
            Err(ArchiveError::Malformed { entry, what, .. }) => {
                assert_eq!(entry, ENTRY_LEXICON);
                assert!(what.contains("inflate"), "{what}");
            }
            other => panic!("{:?}", other.err()),
        }
        // The writer keeps such an entry readable by storing it.
        let (s, _) = archive();
        let mut w = ArchiveWriter::new(s);
        w.lexicon = Some(vec![0u8; 1 << 20]);
        let bytes = w.to_bytes().unwrap();
        let a = Archive::open(&bytes).unwrap();
        assert_eq!(a.lexicon_bytes().map(<[u8]>::len), Some(1 << 20));
        let mut z = zip::ZipArchive::new(Cursor::new(&bytes[..])).unwrap();
        let f = z.by_name(ENTRY_LEXICON).unwrap();
        assert_eq!(f.compression(), zip::CompressionMethod::Stored);
    }

    #[test]
    fn rejects_truncated_corrupt_and_wrong_version() {
        let (_, bytes) = archive();
        for len in (0..bytes.len()).step_by(7) {
            assert!(Archive::open(&bytes[..len]).is_err(), "truncated to {len}");
        }
        let original = Archive::open(&bytes).unwrap();
        let content = |a: &Archive| {
            let clips: Vec<_> = (0..a.clips().len())
                .map(|i| a.clip_bytes(i).to_vec())
                .collect();
            (
                a.skeleton().clone(),
                a.clips().to_vec(),
                clips,
                a.lexicon_bytes().map(<[u8]>::to_vec),
                a.anchors.as_ref().map(|x| x.data.to_vec()),
            )
        };
        let want = content(&original);
        let mut seed = 0x2545f4914f6cdd1du64;
        for _ in 0..4000 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let mut b = bytes.clone();
            let k = seed as usize % b.len();
            b[k] ^= 1 << ((seed >> 32) % 8);
            // Either an error, or a flip in zip metadata that does not matter (a timestamp, an
            // attribute): then every byte we read must be the original. Never different data.
            if let Ok(a) = Archive::open(&b) {
                let c = content(&a);
                assert!(c.0 == want.0, "skeleton {k}");
                assert!(c.1 == want.1, "index {k} {:?} {:?}", c.1, want.1);
                assert!(c.2 == want.2, "clips {k}");
                assert!(c.3 == want.3, "lex {k} {:?} {:?}", c.3, want.3);
                assert!(c.4 == want.4, "anchors {k}");
            }
        }

        // A future version: patch the version field of the stored header and its CRC.
        let at = bytes.windows(8).position(|w| w == MAGIC).unwrap();
        let mut b = bytes.clone();
        b[at + 8] = (VERSION + 1) as u8;
        let new_crc = crc32fast::hash(&b[at..at + 10]);
        let old_crc = crc32fast::hash(&bytes[at..at + 10]).to_le_bytes();
        for i in 0..b.len() - 4 {
            if b[i..i + 4] == old_crc {
                b[i..i + 4].copy_from_slice(&new_crc.to_le_bytes());
            }
        }
        assert!(matches!(
            Archive::open(&b),
            Err(ArchiveError::Version { found }) if found == VERSION + 1
        ));
    }
}
