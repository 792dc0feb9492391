//! A folder of recordings → one recording per word (issue #23): what `signpack build DIR` reads.
//!
//! - **Files**: `.bvh` motion capture, `.pose` landmarks, and videos (`.mp4`, `.mov`, `.webm`),
//!   which become landmarks with pose-format's `video_to_pose` ([`VIDEO_TOOL_ENV`] or on the
//!   `PATH`), cached beside the video as `VIDEO.pose` (`essen.mp4` → `essen.mp4.pose`) and reused
//!   while it is newer than the video.
//! - **Words**: a file's stem, or what an index names ([`Index`]: `--index FILE.csv`, columns
//!   `file` (a file name or stem), `word`, and optionally `signer`, `view`, `variant`), so a
//!   dataset named by sign ids builds without renaming. With an index, files it does not name are
//!   left out (and said so). Side views (`view` = `left` or `right`) are not used yet.
//! - **One recording per word**: several files of one word (signers, takes) become one entry: the
//!   steadiest landmark recording (fewest frames without the signing hand, then the least jitter of
//!   its wrist), or the one `--signer` names (a signer's name from the index, or a 1-based number
//!   among the word's recordings in file-name order). Each choice is reported. Two `.bvh` files of
//!   one word are still an error: there is nothing to judge them by.

use std::path::{Path, PathBuf};

use crate::import::pose::{mediapipe, PoseFile};

/// The variable naming the `video_to_pose` program.
pub const VIDEO_TOOL_ENV: &str = "VIDEO_TO_POSE";

/// How to install the video tool (the error says it).
pub const VIDEO_TOOL_INSTALL: &str =
    "pip install pose-format \"mediapipe==0.10.21\" (Python 3.11), \
     then set VIDEO_TO_POSE to its video_to_pose or put it on the PATH (docs/recordings.md, \
     \"The recipe\")";

/// Video file extensions read through `video_to_pose`.
pub const VIDEO_EXTENSIONS: [&str; 3] = ["mp4", "mov", "webm"];

#[derive(Debug, thiserror::Error)]
pub enum RecordingsError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}:{line}: {what}")]
    Index {
        path: String,
        line: usize,
        what: String,
    },
    #[error(
        "{video}: reading a video needs video_to_pose, which was not found; install: {install}"
    )]
    NoVideoTool {
        video: String,
        install: &'static str,
    },
    #[error("{video}: video_to_pose failed: {stderr}")]
    VideoTool { video: String, stderr: String },
    #[error("{word}: two files for one word, one of them motion capture (only landmark recordings are compared): {first} and {second}")]
    TwoCaptures {
        word: String,
        first: String,
        second: String,
    },
    #[error("{path}: {what}")]
    Pose { path: String, what: String },
}

/// Choices for reading a folder.
#[derive(Clone, Debug, Default)]
pub struct RecordingOptions {
    /// `--index FILE.csv`.
    pub index: Option<PathBuf>,
    /// `--signer NAME|N`.
    pub signer: Option<String>,
    /// Progress per video converted, on stderr.
    pub progress: bool,
}

/// One row of an index.
#[derive(Clone, Debug, PartialEq)]
pub struct IndexRow {
    pub file: String,
    pub word: String,
    pub signer: Option<String>,
    pub view: Option<String>,
    pub variant: Option<String>,
}

/// `--index FILE.csv`: a header naming the columns (`file`, `word`, optionally `signer`, `view`,
/// `variant`, in any order), then a row per recording; cells are trimmed, `"…"` quotes taken off.
#[derive(Clone, Debug, PartialEq)]
pub struct Index {
    pub rows: Vec<IndexRow>,
}

impl Index {
    pub fn parse(text: &str, path: &Path) -> Result<Index, RecordingsError> {
        let err = |line: usize, what: String| RecordingsError::Index {
            path: path.display().to_string(),
            line,
            what,
        };
        let cells = |l: &str| -> Vec<String> {
            l.split(',')
                .map(|c| c.trim().trim_matches('"').trim().to_string())
                .collect()
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (_, header) = lines.next().ok_or_else(|| err(1, "empty index".into()))?;
        let header: Vec<String> = cells(header).iter().map(|c| c.to_lowercase()).collect();
        let col = |name: &str| header.iter().position(|h| h == name);
        let (Some(file), Some(word)) = (col("file"), col("word")) else {
            return Err(err(
                1,
                format!(
                    "the header must name the columns file and word (and optionally signer, \
                     view, variant); it has {header:?}"
                ),
            ));
        };
        let (signer, view, variant) = (col("signer"), col("view"), col("variant"));
        let mut rows = Vec::new();
        for (n, l) in lines {
            let c = cells(l);
            let get =
                |k: Option<usize>| k.and_then(|k| c.get(k)).filter(|s| !s.is_empty()).cloned();
            let (Some(f), Some(w)) = (get(Some(file)), get(Some(word))) else {
                return Err(err(n + 1, format!("a row needs a file and a word: {l:?}")));
            };
            let view = get(view).map(|v| v.to_lowercase());
            if let Some(v) = &view {
                if !matches!(v.as_str(), "front" | "left" | "right") {
                    return Err(err(
                        n + 1,
                        format!("view {v:?} is not front, left or right"),
                    ));
                }
            }
            rows.push(IndexRow {
                file: f,
                word: w,
                signer: get(signer),
                view,
                variant: get(variant),
            });
        }
        Ok(Index { rows })
    }

    /// The row naming `file` (by its name, or its stem; for a video's landmarks, the video's).
    pub fn row_for(&self, file: &Path) -> Option<&IndexRow> {
        let name = file.file_name()?.to_string_lossy();
        let stem = file.file_stem()?.to_string_lossy();
        self.rows.iter().find(|r| r.file == name || r.file == stem)
    }
}

/// One recording found in the folder.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// The file as found (`essen.mp4`, `essen.pose`, `essen.bvh`).
    pub found: PathBuf,
    /// What the build reads: the `.bvh` or `.pose` (a video's cached landmarks).
    pub path: PathBuf,
    pub pose: bool,
    pub word: String,
    pub signer: Option<String>,
    pub variant: Option<String>,
}

/// How steady a landmark recording is: frames without the signing hand, and the median jitter
/// of that hand's wrist (the second difference of its position, in shoulder widths).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steadiness {
    pub frames: usize,
    pub lost_hand_frames: usize,
    pub jitter: f64,
}

impl Steadiness {
    /// Fewer lost hand frames first, then less jitter.
    fn better_than(&self, other: &Steadiness) -> bool {
        (self.lost_hand_frames, self.jitter) < (other.lost_hand_frames, other.jitter)
    }
}

/// Measures a `.pose` file's steadiness (MediaPipe's hands; a file without them counts every
/// frame as lost).
pub fn steadiness(pose: &PoseFile) -> Steadiness {
    let frames = pose.frame_count();
    let body = pose.point_indices(mediapipe::BODY, mediapipe::ARM_POINTS);
    let width = |f: usize| {
        body.map_or(1.0, |ix| {
            let (l, r) = (pose.frames[f][ix[0]], pose.frames[f][ix[1]]);
            (((l.x - r.x).powi(2) + (l.y - r.y).powi(2)).sqrt() as f64).max(1e-6)
        })
    };
    let mut best: Option<Steadiness> = None;
    for hand in [mediapipe::LEFT_HAND, mediapipe::RIGHT_HAND] {
        let Some(points) = pose.point_indices::<1>(hand, ["WRIST"]) else {
            continue;
        };
        let w = points[0];
        let seen: Vec<Option<(f64, f64)>> = (0..frames)
            .map(|f| {
                let l = pose.frames[f][w];
                l.present()
                    .then(|| (l.x as f64 / width(f), l.y as f64 / width(f)))
            })
            .collect();
        let lost = seen.iter().filter(|s| s.is_none()).count();
        let mut second: Vec<f64> = seen
            .windows(3)
            .filter_map(|t| match (t[0], t[1], t[2]) {
                (Some(a), Some(b), Some(c)) => {
                    Some(((a.0 - 2.0 * b.0 + c.0).powi(2) + (a.1 - 2.0 * b.1 + c.1).powi(2)).sqrt())
                }
                _ => None,
            })
            .collect();
        second.sort_by(f64::total_cmp);
        let jitter = second
            .get(second.len() / 2)
            .copied()
            .unwrap_or(f64::INFINITY);
        let s = Steadiness {
            frames,
            lost_hand_frames: lost,
            jitter,
        };
        // The signing hand: the one seen most.
        if best.is_none_or(|b| lost < b.lost_hand_frames) {
            best = Some(s);
        }
    }
    best.unwrap_or(Steadiness {
        frames,
        lost_hand_frames: frames,
        jitter: f64::INFINITY,
    })
}

/// The word's recording chosen, and why (a line of the build's report).
#[derive(Clone, Debug, PartialEq)]
pub struct Choice {
    pub recording: Recording,
    /// How many recordings the word had.
    pub of: usize,
    pub why: String,
}

/// Reads `dir`'s recordings and chooses one per word (see the module docs). Returns the choices
/// sorted by word, and the report's other lines (files left out, side views, fallbacks).
pub fn collect(
    dir: &Path,
    options: &RecordingOptions,
) -> Result<(Vec<Choice>, Vec<String>), RecordingsError> {
    let io = |p: &Path| {
        let p = p.display().to_string();
        move |source| RecordingsError::Io { path: p, source }
    };
    let index = match &options.index {
        Some(p) => Some(Index::parse(
            &std::fs::read_to_string(p).map_err(io(p))?,
            p,
        )?),
        None => None,
    };
    let mut notes = Vec::new();
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(io(dir))?
        .map(|e| e.map(|e| e.path()).map_err(io(dir)))
        .collect::<Result<_, _>>()?;
    files.sort();
    let ext = |p: &Path| {
        p.extension()
            .map(|x| x.to_string_lossy().to_lowercase())
            .unwrap_or_default()
    };
    let is_video = |p: &Path| VIDEO_EXTENSIONS.contains(&ext(p).as_str());
    // A video's cached landmarks (`essen.mp4.pose`) are the video's, not a recording of their own.
    let is_cache =
        |p: &Path| ext(p) == "pose" && p.file_stem().is_some_and(|s| is_video(Path::new(s)));
    let videos: Vec<&PathBuf> = files.iter().filter(|p| is_video(p)).collect();
    let mut recordings = Vec::new();
    let mut converted = 0;
    for p in &files {
        let kind = ext(p);
        if !(kind == "bvh" || kind == "pose" || is_video(p)) || is_cache(p) {
            continue;
        }
        let row = index.as_ref().map(|ix| ix.row_for(p));
        let (word, signer, variant) = match row {
            Some(None) => {
                notes.push(format!("{}: not in the index, left out", p.display()));
                continue;
            }
            Some(Some(r)) => {
                if r.view.as_deref().is_some_and(|v| v != "front") {
                    notes.push(format!(
                        "{}: a side view ({}), not used yet (only front views are solved)",
                        p.display(),
                        r.view.as_deref().unwrap_or("")
                    ));
                    continue;
                }
                (r.word.clone(), r.signer.clone(), r.variant.clone())
            }
            None => (
                p.file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                None,
                None,
            ),
        };
        let path = if is_video(p) {
            converted += 1;
            video_landmarks(p, options.progress, converted, videos.len())?
        } else {
            p.clone()
        };
        recordings.push(Recording {
            found: p.clone(),
            pose: ext(&path) == "pose",
            path,
            word,
            signer,
            variant,
        });
    }
    let mut words: Vec<String> = recordings.iter().map(|r| r.word.clone()).collect();
    words.sort();
    words.dedup();
    let mut choices = Vec::new();
    for word in words {
        let mine: Vec<&Recording> = recordings.iter().filter(|r| r.word == word).collect();
        let captures: Vec<&&Recording> = mine.iter().filter(|r| !r.pose).collect();
        if captures.len() > 1 || (captures.len() == 1 && mine.len() > 1) {
            let other = mine
                .iter()
                .find(|r| r.found != captures[0].found)
                .expect("two");
            return Err(RecordingsError::TwoCaptures {
                word,
                first: captures[0].found.display().to_string(),
                second: other.found.display().to_string(),
            });
        }
        if mine.len() == 1 {
            choices.push(Choice {
                recording: mine[0].clone(),
                of: 1,
                why: "the only recording".into(),
            });
            continue;
        }
        let named = options
            .signer
            .as_deref()
            .and_then(|s| match s.parse::<usize>() {
                Ok(n) if n >= 1 => mine
                    .get(n - 1)
                    .map(|r| (*r, format!("number {n} (--signer)"))),
                _ => mine
                    .iter()
                    .find(|r| r.signer.as_deref() == Some(s))
                    .map(|r| (*r, format!("signer {s} (--signer)"))),
            });
        if let (Some(s), None) = (&options.signer, &named) {
            notes.push(format!(
                "{word}: no recording of signer {s}: the steadiest of {} is used",
                mine.len()
            ));
        }
        let (chosen, why) = match named {
            Some(n) => n,
            None => {
                let mut best: Option<(&Recording, Steadiness)> = None;
                for r in &mine {
                    let pose = PoseFile::read(&r.path).map_err(|e| RecordingsError::Pose {
                        path: r.path.display().to_string(),
                        what: e.to_string(),
                    })?;
                    let s = steadiness(&pose);
                    if best.is_none_or(|(_, b)| s.better_than(&b)) {
                        best = Some((r, s));
                    }
                }
                let (r, s) = best.expect("two or more");
                (
                    r,
                    format!(
                        "the steadiest: signing hand lost on {} of {} frames, wrist jitter {:.4} \
                         shoulder widths",
                        s.lost_hand_frames, s.frames, s.jitter
                    ),
                )
            }
        };
        choices.push(Choice {
            recording: chosen.clone(),
            of: mine.len(),
            why,
        });
    }
    Ok((choices, notes))
}

/// The cached landmarks of `video` (`VIDEO.pose` beside it), made with `video_to_pose` when
/// missing or older than the video.
fn video_landmarks(
    video: &Path,
    progress: bool,
    k: usize,
    n: usize,
) -> Result<PathBuf, RecordingsError> {
    let mut name = video.file_name().unwrap_or_default().to_os_string();
    name.push(".pose");
    let cache = video.with_file_name(name);
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    if let (Some(c), Some(v)) = (modified(&cache), modified(video)) {
        if c >= v {
            if progress {
                eprintln!(
                    "[{k}/{n}] {}: landmarks cached in {}",
                    video.display(),
                    cache.display()
                );
            }
            return Ok(cache);
        }
    }
    let tool = std::env::var_os(VIDEO_TOOL_ENV)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("video_to_pose"));
    if progress {
        eprintln!("[{k}/{n}] {}: video_to_pose …", video.display());
    }
    let tmp = cache.with_extension("pose.tmp");
    let out = std::process::Command::new(&tool)
        .arg("-i")
        .arg(video)
        .args(["--format", "mediapipe", "-o"])
        .arg(&tmp)
        .output()
        .map_err(|_| RecordingsError::NoVideoTool {
            video: video.display().to_string(),
            install: VIDEO_TOOL_INSTALL,
        })?;
    if !out.status.success() || !tmp.exists() {
        let _ = std::fs::remove_file(&tmp);
        let stderr = String::from_utf8_lossy(&out.stderr);
        return Err(RecordingsError::VideoTool {
            video: video.display().to_string(),
            stderr: stderr.lines().last().unwrap_or("no output").to_string(),
        });
    }
    std::fs::rename(&tmp, &cache).map_err(|source| RecordingsError::Io {
        path: cache.display().to_string(),
        source,
    })?;
    Ok(cache)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_index_names_its_columns_and_refuses_bad_rows() {
        let p = Path::new("index.csv");
        let ix = Index::parse(
            "# a dataset\nword, file, signer, view\n你好, 0001, A, front\n谢谢, \"0002.pose\", B,\n",
            p,
        )
        .unwrap();
        assert_eq!(ix.rows.len(), 2);
        assert_eq!(ix.rows[0].word, "你好");
        assert_eq!(ix.rows[1].file, "0002.pose");
        assert_eq!(ix.rows[1].view, None);
        assert_eq!(
            ix.row_for(Path::new("/d/0001.mp4"))
                .unwrap()
                .signer
                .as_deref(),
            Some("A")
        );
        assert_eq!(ix.row_for(Path::new("/d/0002.pose")).unwrap().word, "谢谢");
        assert!(ix.row_for(Path::new("/d/0003.pose")).is_none());
        for bad in [
            "",
            "file,signer\n1,A\n",
            "file,word\n1,\n",
            "file,word,view\n1,x,top\n",
        ] {
            let e = Index::parse(bad, p).unwrap_err().to_string();
            assert!(e.starts_with("index.csv:"), "{e}");
        }
    }
}
