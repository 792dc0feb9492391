//! Orchestration: dictionary source → compressed clips → archive file, with progress and an atomic write.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use signrt::format::{ArchiveWriter, ClipRecord};
use signrt::Skeleton;

use crate::compress::{compress_clip, CompressError, CompressOptions};
use crate::dictionary::{Dictionary, DictionaryError};
use crate::source::{check_same_skeleton, read_bvh, SourceError};

#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    #[error(transparent)]
    Dictionary(#[from] DictionaryError),
    #[error(transparent)]
    Source(#[from] SourceError),
    #[error("{path}: span {start}..={end} is outside the clip's {frames} frames")]
    Span {
        path: String,
        start: u32,
        end: u32,
        frames: usize,
    },
    #[error("{path}: {source}")]
    Compress { path: String, source: CompressError },
    #[error(transparent)]
    Lexicon(#[from] signrt::lexicon::BuildError),
    #[error("word {word:?}: {what}")]
    Generate { word: String, what: String },
    #[error(transparent)]
    Pose(#[from] crate::import::pose::PoseError),
    #[error(transparent)]
    Solve(#[from] crate::import::pose_solve::SolveError),
    #[error("{path}: not a usable avatar: {what}")]
    Avatar { path: String, what: String },
    #[error("writing the archive: {0}")]
    Write(#[from] signrt::format::WriteError),
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    /// Every problem [`crate::preflight::check`] found, before anything was compressed.
    #[error(
        "{} problems, found before compressing anything:\n{}",
        .0.len(),
        list(.0)
    )]
    Checks(Vec<BuildError>),
    /// Every problem found while making the clips (compression stops at the first).
    #[error("{} problems:\n{}", .0.len(), list(.0))]
    Problems(Vec<BuildError>),
}

fn list(problems: &[BuildError]) -> String {
    problems
        .iter()
        .map(|p| format!("  - {p}"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// `problems` as one error: itself when there is one.
fn all(mut problems: Vec<BuildError>, many: fn(Vec<BuildError>) -> BuildError) -> BuildError {
    if problems.len() == 1 {
        problems.remove(0)
    } else {
        many(problems)
    }
}

#[derive(Clone, Debug)]
pub struct BuildOptions {
    pub compress: CompressOptions,
    /// Print one line per clip on standard error.
    pub progress: bool,
}

/// What was built, clip by clip.
#[derive(Clone, Debug)]
pub struct ClipReport {
    pub gloss: String,
    pub frames: usize,
    pub kept_frames: usize,
    pub bytes: usize,
    pub seconds: f64,
    pub max_error_m: f32,
    pub p99_error_m: f32,
    /// Largest face weight error (0 for a clip without a face).
    pub face_max_error: f32,
}

#[derive(Clone, Debug)]
pub struct BuildReport {
    pub clips: Vec<ClipReport>,
    pub archive_bytes: usize,
    pub joints: usize,
    /// Verdicts of the dictionary's review file stored in the lexicon: (right, wrong, unsure).
    pub reviewed: (usize, usize, usize),
    /// Glosses the review file judges that the dictionary does not have (their verdicts are not stored).
    pub unmatched_reviews: Vec<String>,
}

/// Builds the archive bytes for a dictionary.
pub fn build_archive(
    dict: &Dictionary,
    options: &BuildOptions,
) -> Result<(Vec<u8>, BuildReport), BuildError> {
    let started = Instant::now();
    // Everything that can be checked without the expensive work, all at once.
    let checked = crate::preflight::check(dict).map_err(|p| all(p, BuildError::Checks))?;
    let avatar = checked.avatar;
    let mut skeleton: Option<Skeleton> = None;
    let mut records = Vec::new();
    let mut reports = Vec::new();
    // What only making the clips finds; once there is one, the rest are made (to find theirs)
    // but not compressed: the archive will not be written.
    let mut problems: Vec<BuildError> = Vec::new();
    let total = dict.entries.len();
    for (i, entry) in dict.entries.iter().enumerate() {
        let (s, clip, note) =
            match load_source_noted(entry, avatar.as_ref().map(|(_, a)| &a.skeleton)) {
                Ok(x) => x,
                Err(e) => {
                    problems.push(e);
                    continue;
                }
            };
        let skel = match &skeleton {
            Some(k) => {
                if let Err(e) = check_same_skeleton(k, &s, &clip.translation_channels, &entry.bvh) {
                    problems.push(e.into());
                    continue;
                }
                k
            }
            None => skeleton.insert(s),
        };
        let frames = clip.frame_count();
        let start = entry.start.unwrap_or(0);
        let end = entry.end.unwrap_or(frames.saturating_sub(1) as u32);
        if start > end || end as usize >= frames {
            problems.push(BuildError::Span {
                path: entry.bvh.display().to_string(),
                start,
                end,
                frames,
            });
            continue;
        }
        if !problems.is_empty() {
            if options.progress {
                eprintln!(
                    "[{:>width$}/{total}] {}: made, not compressed (the build has failed)",
                    i + 1,
                    entry.gloss,
                    width = total.to_string().len(),
                );
            }
            continue;
        }
        let out = match compress_clip(skel, &clip, &options.compress) {
            Ok(out) => out,
            Err(source) => {
                problems.push(BuildError::Compress {
                    path: entry.bvh.display().to_string(),
                    source,
                });
                continue;
            }
        };
        let report = ClipReport {
            gloss: entry.gloss.clone(),
            frames,
            kept_frames: out.kept_frames,
            bytes: out.bytes.len(),
            seconds: clip.frame_count() as f64 * clip.frame_time,
            max_error_m: out.errors.max(),
            p99_error_m: out.errors.p99(),
            face_max_error: out.face_max_error,
        };
        if options.progress {
            let face = if clip.face.is_some() {
                format!(", face max {:.4}", report.face_max_error)
            } else {
                String::new()
            };
            eprintln!(
                "[{:>width$}/{total}] {}: {} frames, {} kept, {} B, max {:.3} mm{face} ({:.1} s)",
                i + 1,
                report.gloss,
                report.frames,
                report.kept_frames,
                report.bytes,
                report.max_error_m * 1000.0,
                started.elapsed().as_secs_f64(),
                width = total.to_string().len(),
            );
            if let Some(note) = note {
                eprintln!("    {note}");
            }
        }
        records.push(ClipRecord {
            gloss: entry.gloss.clone(),
            part_of_speech: entry.part_of_speech.clone(),
            frame_count: frames as u16,
            span: (start as u16, end as u16),
            data: out.bytes,
        });
        reports.push(report);
    }
    if !problems.is_empty() {
        return Err(all(problems, BuildError::Problems));
    }
    let skeleton = skeleton.expect("a loaded dictionary has at least one word");
    let joints = skeleton.len();
    let mut writer = ArchiveWriter::new(skeleton);
    writer.clips = records;
    writer.lexicon = Some(checked.lexicon);
    writer.avatar = avatar.map(|(bytes, _)| bytes);
    let notes: Vec<(String, String)> = dict.entries.iter().map(crate::notes::entry_note).collect();
    writer.notes = Some(signrt::format::encode_notes(&notes));
    let bytes = writer.to_bytes()?;
    let unmatched_reviews: Vec<String> = dict
        .unmatched_reviews()
        .into_iter()
        .map(str::to_string)
        .collect();
    let matched = |v| {
        dict.reviews
            .reviews
            .iter()
            .filter(|(g, x)| x.verdict == v && !unmatched_reviews.contains(g))
            .count()
    };
    let reviewed = (
        matched(signrt::lexicon::Verdict::Right),
        matched(signrt::lexicon::Verdict::Wrong),
        matched(signrt::lexicon::Verdict::Unsure),
    );
    let report = BuildReport {
        clips: reports,
        archive_bytes: bytes.len(),
        joints,
        reviewed,
        unmatched_reviews,
    };
    Ok((bytes, report))
}

/// Frame rate of generated signs.
pub const GENERATED_FPS: f64 = 30.0;

/// The source motion of one entry: read from its BVH file, or generated from its description on
/// the avatar's skeleton. A generated clip is only its useful span (start hold, movement, end
/// hold): the planner plays nothing else of a clip, and its transitions between words stand in for
/// the generator's rise from rest and return to it, so those frames would be bytes never shown.
pub fn load_source(
    entry: &crate::dictionary::Entry,
    avatar: Option<&Skeleton>,
) -> Result<(Skeleton, crate::source::SourceClip), BuildError> {
    load_source_noted(entry, avatar).map(|(s, c, _)| (s, c))
}

/// [`load_source`], with a line on how landmarks were solved (for progress).
fn load_source_noted(
    entry: &crate::dictionary::Entry,
    avatar: Option<&Skeleton>,
) -> Result<(Skeleton, crate::source::SourceClip, Option<String>), BuildError> {
    let (skeleton, mut clip, note) = load_base_source(entry, avatar)?;
    // Edits state the hand's place and palm for the first frame of the useful span.
    let reference = entry.start.unwrap_or(0) as usize;
    for edit in &entry.edits {
        clip = crate::edit::apply_edit(&skeleton, &clip, reference, edit).map_err(|e| {
            BuildError::Generate {
                word: entry.gloss.clone(),
                what: e.to_string(),
            }
        })?;
    }
    Ok((skeleton, clip, note))
}

/// Solves a `.pose` entry's landmarks onto the avatar's rig.
pub fn solve_pose_entry(
    entry: &crate::dictionary::Entry,
    avatar: Option<&Skeleton>,
) -> Result<(Skeleton, crate::import::pose_solve::Solved), BuildError> {
    let skeleton = avatar.ok_or_else(|| BuildError::Generate {
        word: entry.gloss.clone(),
        what: "a .pose sign needs an avatar (`avatar = ...` in the dictionary)".into(),
    })?;
    let rig = crate::generate::Rig::new(skeleton).map_err(|e| BuildError::Avatar {
        path: entry.bvh.display().to_string(),
        what: e.to_string(),
    })?;
    let pose = crate::import::pose::PoseFile::read(&entry.bvh)?;
    let solved = crate::import::pose_solve::solve(&pose, &entry.bvh, &rig)?;
    Ok((skeleton.clone(), solved))
}

fn load_base_source(
    entry: &crate::dictionary::Entry,
    avatar: Option<&Skeleton>,
) -> Result<(Skeleton, crate::source::SourceClip, Option<String>), BuildError> {
    if entry.pose {
        let (skeleton, solved) = solve_pose_entry(entry, avatar)?;
        let note = solved.summary();
        return Ok((skeleton, solved.clip, Some(note)));
    }
    match &entry.generated {
        None => {
            let (s, c) = read_bvh(&entry.bvh)?;
            Ok((s, c, None))
        }
        Some(desc) => {
            let skeleton = avatar.ok_or_else(|| BuildError::Generate {
                word: entry.gloss.clone(),
                what: "a described sign needs an avatar (`avatar = ...` in the dictionary)".into(),
            })?;
            let gen_err = |e: crate::generate::GenerateError| BuildError::Generate {
                word: entry.gloss.clone(),
                what: e.to_string(),
            };
            let rig = crate::generate::Rig::new(skeleton).map_err(gen_err)?;
            let lib = crate::generate::HandshapeLibrary::builtin();
            let (clip, _) =
                crate::generate::generate_entry(desc, skeleton, &rig, &lib, GENERATED_FPS)
                    .map_err(gen_err)?;
            Ok((skeleton.clone(), clip, None))
        }
    }
}

/// Builds `source` into the archive file `out`. The bytes go to a temporary file beside `out`
/// that is renamed over it only when complete, so a failed build never leaves a partial archive.
pub fn build(source: &Path, out: &Path, options: &BuildOptions) -> Result<BuildReport, BuildError> {
    let dict = Dictionary::load(source)?;
    let (bytes, report) = build_archive(&dict, options)?;
    write_atomic(out, &bytes)?;
    Ok(report)
}

pub fn write_atomic(out: &Path, bytes: &[u8]) -> Result<(), BuildError> {
    let io = |path: &Path| {
        let path = path.display().to_string();
        move |source| BuildError::Io { path, source }
    };
    let mut tmp_name = out
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    tmp_name.push(format!(".tmp-{}", std::process::id()));
    let tmp: PathBuf = out.with_file_name(tmp_name);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(out)(e));
    }
    std::fs::rename(&tmp, out).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(out)(e)
    })
}
