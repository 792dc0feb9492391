//! `signpack stats`: what an archive holds and how well it keeps its source.

use std::collections::HashMap;
use std::path::PathBuf;

use serde::Serialize;
use signrt::format::Archive;
use signrt::lexicon::Verdict;
use signrt::Transform;

use crate::dictionary::Dictionary;
use crate::metric::{clip_errors, source_world, ErrorStats};
use crate::source::check_same_skeleton;

pub struct StatsOptions {
    /// The dictionary source to measure errors against.
    pub source: Option<PathBuf>,
}

#[derive(Serialize, Clone, Debug)]
pub struct ClipStats {
    pub word: String,
    pub frames: u32,
    pub frames_kept: usize,
    pub bytes: usize,
    pub seconds: f64,
    pub bytes_per_second: f64,
    /// Raw size (10 × f32 per joint per frame) over coded size.
    pub ratio: f64,
    pub max_error_mm: Option<f32>,
    pub p99_error_mm: Option<f32>,
    /// The review verdict stored in the lexicon (`right`, `wrong`, `unsure`); null when not reviewed.
    pub verdict: Option<&'static str>,
}

/// How many of the archive's signs Deaf signers have reviewed, from the lexicon's sign notes.
#[derive(Serialize, Clone, Debug, Default, PartialEq, Eq)]
pub struct ReviewCounts {
    pub signs: usize,
    pub reviewed: usize,
    pub right: usize,
    pub wrong: usize,
    pub unsure: usize,
}

#[derive(Serialize, Clone, Debug)]
pub struct Totals {
    pub words: usize,
    pub joints: usize,
    pub frames: u64,
    pub frames_kept: usize,
    pub seconds: f64,
    /// Bytes of clip streams only.
    pub clip_bytes: usize,
    /// Bytes of the whole archive file: skeleton, index, lexicon, avatar and zip directory included.
    pub archive_bytes: usize,
    pub archive_bytes_per_second: f64,
    pub archive_bytes_per_word: f64,
    pub ratio: f64,
    pub max_error_mm: Option<f32>,
    pub p99_error_mm: Option<f32>,
    /// The avatar entry (decoded length; 0 without an avatar), its face shapes and their stored
    /// vertex offsets in all.
    pub avatar_bytes: usize,
    pub face_shapes: usize,
    pub face_offsets: usize,
    pub review: ReviewCounts,
    /// Entries made from motion capture or a signer's recording, and generated from
    /// descriptions, by the archive's sign notes (`None` without notes).
    pub captured: Option<usize>,
    pub generated: Option<usize>,
}

#[derive(Serialize, Clone, Debug)]
pub struct Stats {
    pub clips: Vec<ClipStats>,
    pub total: Totals,
}

#[derive(Debug, thiserror::Error)]
pub enum StatsError {
    #[error(transparent)]
    Archive(#[from] signrt::format::ArchiveError),
    #[error(transparent)]
    Dictionary(#[from] crate::dictionary::DictionaryError),
    #[error(transparent)]
    Source(#[from] crate::source::SourceError),
    #[error(transparent)]
    Build(#[from] Box<crate::build::BuildError>),
    #[error(transparent)]
    Lexicon(#[from] signrt::lexicon::LexiconError),
}

pub fn stats(bytes: &[u8], options: &StatsOptions) -> Result<Stats, StatsError> {
    let archive = Archive::open(bytes)?;
    let skeleton = archive.skeleton();
    let sources: HashMap<String, crate::dictionary::Entry> = match &options.source {
        Some(p) => Dictionary::load(p)?
            .entries
            .into_iter()
            .map(|e| (e.gloss.clone(), e))
            .collect(),
        None => HashMap::new(),
    };
    let lexicon = archive
        .lexicon_bytes()
        .map(signrt::lexicon::Lexicon::parse)
        .transpose()?;
    let mut review = ReviewCounts {
        signs: archive.clips().len(),
        ..Default::default()
    };
    let mut clips = Vec::new();
    let mut all = ErrorStats::default();
    let mut measured = false;
    for (i, info) in archive.clips().iter().enumerate() {
        let clip = archive.decode_clip(i)?;
        let seconds = clip.frame_count() as f64 * clip.frame_time() as f64;
        let raw = clip.frame_count() as f64 * skeleton.len() as f64 * 40.0;
        let (mut max, mut p99) = (None, None);
        if let Some(entry) = sources.get(&info.gloss) {
            let (s, source) = crate::build::load_source(entry, Some(skeleton)).map_err(Box::new)?;
            check_same_skeleton(skeleton, &s, &source.translation_channels, &entry.bvh)?;
            let world = source_world(skeleton, &source);
            let frames = source.frame_count().min(clip.frame_count() as usize);
            let e = clip_errors(skeleton, &world, frames, |f, out: &mut [Transform]| {
                clip.sample_frame(f as f32, out)
            });
            max = Some(e.max() * 1000.0);
            p99 = Some(e.p99() * 1000.0);
            all.extend(&e);
            measured = true;
        }
        let verdict = lexicon.as_ref().and_then(|l| l.verdict(i as u32));
        match verdict {
            Some(Verdict::Right) => review.right += 1,
            Some(Verdict::Wrong) => review.wrong += 1,
            Some(Verdict::Unsure) => review.unsure += 1,
            None => {}
        }
        review.reviewed += verdict.is_some() as usize;
        clips.push(ClipStats {
            verdict: verdict.map(Verdict::name),
            word: info.gloss.clone(),
            frames: clip.frame_count(),
            frames_kept: clip.key_frames().len(),
            bytes: info.byte_len(),
            seconds,
            bytes_per_second: info.byte_len() as f64 / seconds.max(1e-9),
            ratio: raw / info.byte_len().max(1) as f64,
            max_error_mm: max,
            p99_error_mm: p99,
        });
    }
    let seconds: f64 = clips.iter().map(|c| c.seconds).sum();
    let frames: u64 = clips.iter().map(|c| c.frames as u64).sum();
    let clip_bytes = clips.iter().map(|c| c.bytes).sum();
    let total = Totals {
        words: clips.len(),
        joints: skeleton.len(),
        frames,
        frames_kept: clips.iter().map(|c| c.frames_kept).sum(),
        seconds,
        clip_bytes,
        archive_bytes: bytes.len(),
        archive_bytes_per_second: bytes.len() as f64 / seconds.max(1e-9),
        archive_bytes_per_word: bytes.len() as f64 / clips.len().max(1) as f64,
        ratio: frames as f64 * skeleton.len() as f64 * 40.0 / bytes.len() as f64,
        max_error_mm: measured.then(|| all.max() * 1000.0),
        p99_error_mm: measured.then(|| all.p99() * 1000.0),
        avatar_bytes: 0,
        face_shapes: 0,
        face_offsets: 0,
        review,
        captured: None,
        generated: None,
    };
    let mut total = total;
    if let Some(notes) = archive.notes()? {
        let captured = (0..notes.len())
            .filter(|&i| {
                notes
                    .get(i)
                    .is_some_and(|n| crate::notes::is_captured(n.source))
            })
            .count();
        total.captured = Some(captured);
        total.generated = Some(notes.len() - captured);
    }
    if let Some(a) = archive.avatar_bytes()? {
        total.avatar_bytes = a.len();
        if let Ok(avatar) = signrt::Avatar::decode(&a) {
            total.face_shapes = avatar.mesh.face.len();
            total.face_offsets = avatar
                .mesh
                .face
                .shapes
                .iter()
                .map(|s| s.vertices.len())
                .sum();
        }
    }
    Ok(Stats { clips, total })
}

impl Stats {
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    pub fn to_table(&self) -> String {
        let mm = |v: Option<f32>| v.map_or("-".to_string(), |v| format!("{v:.3}"));
        let mut s = format!(
            "{:<32} {:>6} {:>6} {:>8} {:>7} {:>6} {:>8} {:>8} {:>7}\n",
            "word", "frames", "kept", "bytes", "B/s", "ratio", "max mm", "p99 mm", "review"
        );
        for c in &self.clips {
            s += &format!(
                "{:<32} {:>6} {:>6} {:>8} {:>7.0} {:>6.1} {:>8} {:>8} {:>7}\n",
                c.word,
                c.frames,
                c.frames_kept,
                c.bytes,
                c.bytes_per_second,
                c.ratio,
                mm(c.max_error_mm),
                mm(c.p99_error_mm),
                c.verdict.unwrap_or("-")
            );
        }
        let t = &self.total;
        s += &format!(
            "total: {} words, {} joints, {:.1} s, {} frames ({} kept); clips {} B; archive {} B = {:.0} B/s, {:.0} B/word, {:.1}:1 against raw; max {} mm, p99 {} mm\n",
            t.words, t.joints, t.seconds, t.frames, t.frames_kept, t.clip_bytes, t.archive_bytes,
            t.archive_bytes_per_second, t.archive_bytes_per_word, t.ratio, mm(t.max_error_mm), mm(t.p99_error_mm)
        );
        if let (Some(c), Some(g)) = (t.captured, t.generated) {
            s += &format!("entries: {c} captured or recorded, {g} generated from descriptions\n");
        }
        let r = &t.review;
        s += &format!(
            "review: {} of {} signs reviewed by Deaf signers: {} right, {} wrong, {} unsure\n",
            r.reviewed, r.signs, r.right, r.wrong, r.unsure
        );
        s
    }
}
