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
    /// Clips made at once, each on its own thread; 0: one per core
    /// ([`std::thread::available_parallelism`]). The archive's bytes do not depend on it.
    pub jobs: usize,
}

impl BuildOptions {
    /// The threads a build with these options uses.
    pub fn threads(&self) -> usize {
        match self.jobs {
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            n => n,
        }
    }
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
    /// Wall-clock seconds the build took, and the threads it made clips on.
    pub seconds: f64,
    pub threads: usize,
}

/// One entry made: its record for the archive, its report and the solver's note.
type Made = (ClipRecord, ClipReport, Option<String>);

/// Makes one entry's clip (generated, solved or read, then edited) and compresses it against
/// the archive's skeleton `skel` (`None`: the entry's own, for the first entry), unless
/// `failed` says the build has already failed (then it is made, to find its problems, but not
/// compressed: `Ok(None)`).
fn make_entry(
    entry: &crate::dictionary::Entry,
    avatar: Option<&Skeleton>,
    skel: Option<&Skeleton>,
    options: &BuildOptions,
    failed: &std::sync::atomic::AtomicBool,
) -> Result<(Skeleton, Option<Made>), BuildError> {
    let (s, clip, note) = load_source_noted(entry, avatar)?;
    if let Some(k) = skel {
        check_same_skeleton(k, &s, &clip.translation_channels, &entry.bvh)?;
    }
    let frames = clip.frame_count();
    let start = entry.start.unwrap_or(0);
    let end = entry.end.unwrap_or(frames.saturating_sub(1) as u32);
    if start > end || end as usize >= frames {
        return Err(BuildError::Span {
            path: entry.bvh.display().to_string(),
            start,
            end,
            frames,
        });
    }
    if failed.load(std::sync::atomic::Ordering::Relaxed) {
        return Ok((s, None));
    }
    let out = compress_clip(skel.unwrap_or(&s), &clip, &options.compress).map_err(|source| {
        BuildError::Compress {
            path: entry.bvh.display().to_string(),
            source,
        }
    })?;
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
    let face = if clip.face.is_some() {
        format!(", face max {:.4}", report.face_max_error)
    } else {
        String::new()
    };
    let line = format!(
        "{}: {} frames, {} kept, {} B, max {:.3} mm{face}",
        report.gloss,
        report.frames,
        report.kept_frames,
        report.bytes,
        report.max_error_m * 1000.0,
    );
    let note = Some(match note {
        Some(n) => format!("{line}\n    {n}"),
        None => line,
    });
    let record = ClipRecord {
        gloss: entry.gloss.clone(),
        part_of_speech: entry.part_of_speech.clone(),
        frame_count: frames as u16,
        span: (start as u16, end as u16),
        data: out.bytes,
    };
    Ok((s, Some((record, report, note))))
}

/// Builds the archive bytes for a dictionary. The entries are made and compressed on
/// [`BuildOptions::threads`] threads (the first alone, for the archive's skeleton); the archive
/// lists them in the dictionary's order whatever order they finish in, so its bytes do not
/// depend on the threads.
pub fn build_archive(
    dict: &Dictionary,
    options: &BuildOptions,
) -> Result<(Vec<u8>, BuildReport), BuildError> {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use std::sync::Mutex;

    let started = Instant::now();
    // Everything that can be checked without the expensive work, all at once.
    let checked = crate::preflight::check(dict).map_err(|p| all(p, BuildError::Checks))?;
    let avatar = checked.avatar;
    let avatar_skeleton = avatar.as_ref().map(|(_, a)| &a.skeleton);
    let total = dict.entries.len();
    let width = total.to_string().len();
    let failed = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let progress = |result: &Result<(Skeleton, Option<Made>), BuildError>, gloss: &str| {
        if !options.progress {
            return;
        }
        let k = done.fetch_add(1, Ordering::Relaxed) + 1;
        let what = match result {
            Ok((_, Some((_, _, Some(line))))) => line.clone(),
            Ok((_, None)) => format!("{gloss}: made, not compressed (the build has failed)"),
            Ok((_, Some(_))) => gloss.to_string(),
            Err(e) => format!("{gloss}: {e}"),
        };
        eprintln!(
            "[{k:>width$}/{total}] {what} ({:.1} s)",
            started.elapsed().as_secs_f64()
        );
    };
    // What only making the clips finds; once there is one, the rest are made (to find theirs)
    // but not compressed: the archive will not be written.
    type EntryResult = Result<(Skeleton, Option<Made>), BuildError>;
    let mut results: Vec<Option<EntryResult>> = (0..total).map(|_| None).collect();
    let Some(first) = dict.entries.first() else {
        return Err(BuildError::Dictionary(DictionaryError::Empty {
            path: String::new(),
        }));
    };
    let r0 = make_entry(first, avatar_skeleton, None, options, &failed);
    progress(&r0, &first.gloss);
    if r0.is_err() {
        failed.store(true, Ordering::Relaxed);
    }
    let skeleton: Option<Skeleton> = r0.as_ref().ok().map(|(s, _)| s.clone());
    results[0] = Some(r0);
    let next = AtomicUsize::new(1);
    let slots = Mutex::new(&mut results);
    std::thread::scope(|scope| {
        for _ in 0..options.threads().min(total.saturating_sub(1)).max(1) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= total {
                    break;
                }
                let entry = &dict.entries[i];
                let r = make_entry(entry, avatar_skeleton, skeleton.as_ref(), options, &failed);
                if r.is_err() {
                    failed.store(true, Ordering::Relaxed);
                }
                progress(&r, &entry.gloss);
                slots.lock().expect("no thread panics holding it")[i] = Some(r);
            });
        }
    });
    let mut problems: Vec<BuildError> = Vec::new();
    let mut records = Vec::new();
    let mut reports = Vec::new();
    for r in results.into_iter().flatten() {
        match r {
            Ok((_, Some((record, report, _)))) => {
                records.push(record);
                reports.push(report);
            }
            Ok((_, None)) => {}
            Err(e) => problems.push(e),
        }
    }
    if !problems.is_empty() {
        return Err(all(problems, BuildError::Problems));
    }
    let skeleton = skeleton.expect("the first entry was made");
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
        seconds: started.elapsed().as_secs_f64(),
        threads: options.threads(),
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
    build_only(source, out, options, None)
}

/// [`build`] with only the entries `only` names (a preview), where given.
pub fn build_only(
    source: &Path,
    out: &Path,
    options: &BuildOptions,
    only: Option<&[String]>,
) -> Result<BuildReport, BuildError> {
    build_recordings(source, out, options, only, &Default::default())
}

/// [`build_only`] with the choices for a folder of recordings ([`crate::recordings`]: an index,
/// the signer, progress while videos are read); what was read and chosen is printed on stderr.
pub fn build_recordings(
    source: &Path,
    out: &Path,
    options: &BuildOptions,
    only: Option<&[String]>,
    recording: &crate::recordings::RecordingOptions,
) -> Result<BuildReport, BuildError> {
    let mut dict = Dictionary::load_with(source, recording)?;
    for note in &dict.recording_notes {
        eprintln!("{note}");
    }
    if let Some(words) = only {
        let missing = dict.retain_words(words);
        if !missing.is_empty() {
            return Err(BuildError::Generate {
                word: missing.join(", "),
                what: "not an entry of the dictionary (--only)".into(),
            });
        }
    }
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
