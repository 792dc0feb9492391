//! The archive writer (feature `write`). The same inputs always give the same bytes: entries in a
//! fixed order, fixed timestamps, fixed compression settings.

use std::io::{Cursor, Write};

use super::bytes::Writer;
use super::*;
use crate::skeleton::Transform;

/// One clip to store: its gloss, the coded stream and its index fields.
#[derive(Clone, Debug)]
pub struct ClipRecord {
    pub gloss: String,
    pub part_of_speech: String,
    pub frame_count: u16,
    pub span: (u16, u16),
    pub data: Vec<u8>,
}

#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error("gloss {0:?} is longer than 255 bytes")]
    LongGloss(String),
    #[error("gloss {0:?} appears twice")]
    DuplicateGloss(String),
    #[error("clip {gloss:?}: span {span:?} lies outside its {frame_count} frames")]
    BadSpan {
        gloss: String,
        span: (u16, u16),
        frame_count: u16,
    },
    #[error("clip {gloss:?} does not decode: {source}")]
    BadClip {
        gloss: String,
        source: crate::codec::CodecError,
    },
    #[error("notes: {0}")]
    Notes(ArchiveError),
    #[error("zip: {0}")]
    Zip(#[from] zip::result::ZipError),
    #[error("io: {0}")]
    Io(#[from] std::io::Error),
}

/// The zip of `entries` (name, bytes, deflate?), in order, with fixed timestamps and settings.
fn write_zip(entries: &[(&str, &[u8], bool)]) -> Result<Vec<u8>, WriteError> {
    let mut zip = zip::ZipWriter::new(Cursor::new(Vec::new()));
    let stored = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .last_modified_time(zip::DateTime::default());
    let deflated = stored
        .compression_method(zip::CompressionMethod::Deflated)
        .compression_level(Some(9));
    for (name, data, compress) in entries {
        zip.start_file(*name, if *compress { deflated } else { stored })?;
        zip.write_all(data)?;
    }
    Ok(zip.finish()?.into_inner())
}

/// Everything an archive holds, gathered before writing.
pub struct ArchiveWriter {
    pub skeleton: Skeleton,
    pub clips: Vec<ClipRecord>,
    pub lexicon: Option<Vec<u8>>,
    pub avatar: Option<Vec<u8>>,
    /// The `notes` entry ([`super::encode_notes`], one note per clip); with it the archive is
    /// version 4, without it version 3.
    pub notes: Option<Vec<u8>>,
}

impl ArchiveWriter {
    pub fn new(skeleton: Skeleton) -> Self {
        ArchiveWriter {
            skeleton,
            clips: Vec::new(),
            lexicon: None,
            avatar: None,
            notes: None,
        }
    }

    pub fn to_bytes(&self) -> Result<Vec<u8>, WriteError> {
        for (i, c) in self.clips.iter().enumerate() {
            if c.gloss.len() > 255 || c.part_of_speech.len() > 255 {
                return Err(WriteError::LongGloss(c.gloss.clone()));
            }
            if self.clips[..i].iter().any(|o| o.gloss == c.gloss) {
                return Err(WriteError::DuplicateGloss(c.gloss.clone()));
            }
            if c.frame_count == 0 || c.span.0 > c.span.1 || c.span.1 >= c.frame_count {
                return Err(WriteError::BadSpan {
                    gloss: c.gloss.clone(),
                    span: c.span,
                    frame_count: c.frame_count,
                });
            }
        }
        if let Some(n) = &self.notes {
            super::SignNotes::read(std::borrow::Cow::Borrowed(n), self.clips.len())
                .map_err(WriteError::Notes)?;
        }
        let anchors = self.anchors()?;
        let mut header = Writer::default();
        header.out.extend_from_slice(&MAGIC);
        header.u16(if self.notes.is_some() {
            VERSION
        } else {
            OLDEST_VERSION
        });

        let mut index = Writer::default();
        index.u32(self.clips.len() as u32);
        for c in &self.clips {
            index.str8(&c.gloss);
            index.str8(&c.part_of_speech);
            index.u16(c.frame_count);
            index.u16(c.span.0);
            index.u16(c.span.1);
            index.u32(c.data.len() as u32);
        }
        let clips: Vec<u8> = self
            .clips
            .iter()
            .flat_map(|c| c.data.iter().copied())
            .collect();

        let skeleton = skeleton::encode(&self.skeleton);
        // (name, bytes, deflate?): deflate only where it pays; the entropy-coded clips never shrink.
        let mut entries: Vec<(&str, &[u8], bool)> = vec![
            (ENTRY_HEADER, &header.out, false),
            (ENTRY_SKELETON, &skeleton, true),
            (ENTRY_INDEX, &index.out, true),
            (ENTRY_CLIPS, &clips, false),
        ];
        if let Some(l) = &self.lexicon {
            entries.push((ENTRY_LEXICON, l, true));
        }
        if let Some(a) = &self.avatar {
            entries.push((ENTRY_AVATAR, a, true));
        }
        if let Some(a) = &anchors {
            entries.push((ENTRY_ANCHORS, a, true));
        }
        if let Some(n) = &self.notes {
            entries.push((ENTRY_NOTES, n, true));
        }
        let bytes = write_zip(&entries)?;
        // An entry that deflates better than the reader's MAX_INFLATION allows (long runs of
        // equal bytes) is stored instead, so that every archive written can be read.
        let mut zip = zip::ZipArchive::new(Cursor::new(&bytes[..]))?;
        let mut changed = false;
        for e in entries.iter_mut().filter(|e| e.2) {
            let f = zip.by_name(e.0)?;
            if !inflation_allowed(f.compressed_size(), f.size()) {
                e.2 = false;
                changed = true;
            }
        }
        if changed {
            return write_zip(&entries);
        }
        Ok(bytes)
    }

    /// The `anchors` entry (FORMAT.md §10): every clip decoded as the runtime decodes it, sampled at both ends of
    /// its span as the planner samples it, and the hand joints' world positions quantised to i16 with one step for
    /// the whole archive. `None` when the skeleton has no joints the planner recognises as elbows and wrists.
    fn anchors(&self) -> Result<Option<Vec<u8>>, WriteError> {
        let Ok(h) = crate::joints::HandJoints::resolve(&self.skeleton) else {
            return Ok(None);
        };
        let joints = h.indices();
        if joints.iter().any(|&j| j > u16::MAX as usize) {
            return Ok(None);
        }
        let n = self.skeleton.len();
        let (mut local, mut world) = (vec![Transform::IDENTITY; n], vec![Transform::IDENTITY; n]);
        let mut positions = Vec::with_capacity(2 * self.clips.len());
        for c in &self.clips {
            let clip = crate::codec::decode_clip(&c.data, &self.skeleton).map_err(|source| {
                WriteError::BadClip {
                    gloss: c.gloss.clone(),
                    source,
                }
            })?;
            for frame in [c.span.0, c.span.1] {
                clip.sample(frame as f32 * clip.frame_time(), &mut local);
                self.skeleton.local_to_world(&local, &mut world);
                positions.push(h.positions(&world));
            }
        }
        let max = positions
            .iter()
            .flatten()
            .map(|v| v.abs().max_element())
            .fold(0.0f32, f32::max);
        if !max.is_finite() {
            return Ok(None);
        }
        let step = if max > 0.0 { max / 32767.0 } else { 1.0 };
        let mut out = Writer::default();
        out.f32(step);
        for j in joints {
            out.u16(j as u16);
        }
        for v in positions.iter().flatten() {
            for x in v.to_array() {
                let q = (x / step).round().clamp(-32767.0, 32767.0) as i16;
                out.i16(q);
            }
        }
        Ok(Some(out.out))
    }
}
