//! BVH (Biovision Hierarchy) reader: file text → [`Bvh`], the document type of the runtime's
//! [`signrt::bvh`], which also holds the one writer ([`Bvh::to_text`]) and the Euler angle
//! conversions.
//!
//! The parser never panics on malformed input: every problem becomes a [`BvhError`] that
//! names the file and the 1-based line (and, inside the motion data, the 1-based frame and
//! column). It is iterative rather than recursive so that a deeply nested hostile file
//! cannot overflow the stack.

use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// The most joints a BVH file may declare: motion-capture skeletons have a few hundred at most
/// (the archive holds [`signrt::MAX_JOINTS`]).
pub const MAX_BVH_JOINTS: usize = 1024;
/// The most frames a BVH file may declare: over nine hours at 30 fps.
pub const MAX_BVH_FRAMES: usize = 1 << 20;
/// The most motion values (frames × channels) a BVH file may declare: 256 MiB as f64. Checked
/// at the `Frames:` line, before any row is read.
pub const MAX_BVH_VALUES: usize = 1 << 25;

pub use signrt::bvh::{Bvh, BvhJoint, Channel};

/// A place in a BVH file: `path:line` (1-based line).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    pub path: PathBuf,
    pub line: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.path.display(), self.line)
    }
}

/// A value in the motion data: 1-based frame and 1-based column within the frame row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cell {
    pub frame: usize,
    pub column: usize,
}

/// Displays ` in frame F, column C` for data values and nothing for hierarchy values.
struct InCell<'a>(&'a Option<Cell>);

impl fmt::Display for InCell<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(c) => write!(f, " in frame {}, column {}", c.frame, c.column),
            None => Ok(()),
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum BvhError {
    #[error("{}: {source}", .path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{at}: not valid UTF-8 (byte {column} of the line)")]
    NotUtf8 { at: Location, column: usize },
    #[error("{at}: expected {expected}, found `{found}`")]
    Unexpected {
        at: Location,
        expected: &'static str,
        found: String,
    },
    #[error("{at}: unexpected end of file, expected {expected} (truncated?)")]
    Truncated {
        at: Location,
        expected: &'static str,
    },
    #[error("{at}: bad number `{text}`{}", InCell(.cell))]
    BadNumber {
        at: Location,
        text: String,
        cell: Option<Cell>,
    },
    #[error("{at}: non-finite number `{text}`{}", InCell(.cell))]
    NonFinite {
        at: Location,
        text: String,
        cell: Option<Cell>,
    },
    #[error("{at}: expected {expected} values in frame {frame}, found {found}")]
    ValueCount {
        at: Location,
        frame: usize,
        expected: usize,
        found: usize,
    },
    #[error("{at}: file ends after {found} of {declared} frames (truncated?)")]
    TooFewFrames {
        at: Location,
        declared: usize,
        found: usize,
    },
    #[error("{at}: more frame rows than the {declared} declared by `Frames:`")]
    TooManyFrames { at: Location, declared: usize },
    #[error("{at}: bad CHANNELS: {reason}")]
    BadChannels { at: Location, reason: String },
    #[error("{at}: no MOTION section after the hierarchy")]
    MissingMotion { at: Location },
    #[error("{at}: frame time must be > 0, found {value}")]
    BadFrameTime { at: Location, value: f64 },
    #[error("{at}: duplicate joint name `{name}` (first at line {first_line})")]
    DuplicateJoint {
        at: Location,
        name: String,
        first_line: usize,
    },
    #[error("{at}: {what}: more than the {limit} a BVH file may have")]
    TooLarge {
        at: Location,
        what: String,
        limit: usize,
    },
}

impl BvhError {
    /// The 1-based line of the problem; `None` for I/O errors.
    pub fn line(&self) -> Option<usize> {
        match self {
            BvhError::Io { .. } => None,
            BvhError::NotUtf8 { at, .. }
            | BvhError::Unexpected { at, .. }
            | BvhError::Truncated { at, .. }
            | BvhError::BadNumber { at, .. }
            | BvhError::NonFinite { at, .. }
            | BvhError::ValueCount { at, .. }
            | BvhError::TooFewFrames { at, .. }
            | BvhError::TooManyFrames { at, .. }
            | BvhError::BadChannels { at, .. }
            | BvhError::MissingMotion { at }
            | BvhError::BadFrameTime { at, .. }
            | BvhError::DuplicateJoint { at, .. }
            | BvhError::TooLarge { at, .. } => Some(at.line),
        }
    }
}

/// Whitespace-separated tokens with their 1-based line numbers.
struct Tokens<'a> {
    path: &'a Path,
    lines: Vec<&'a str>,
    /// 0-based index of the line `words` comes from.
    index: usize,
    words: std::str::SplitAsciiWhitespace<'a>,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str, path: &'a Path) -> Self {
        // Split on '\n' only; a trailing '\r' (CRLF) is ASCII whitespace and vanishes below.
        let lines: Vec<&str> = text.split('\n').collect();
        let words = lines[0].split_ascii_whitespace();
        Tokens {
            path,
            lines,
            index: 0,
            words,
        }
    }

    fn at(&self, line: usize) -> Location {
        Location {
            path: self.path.to_path_buf(),
            line,
        }
    }

    /// Line reported for errors at the end of the file: the last line with any content.
    fn last_line(&self) -> usize {
        self.lines
            .iter()
            .rposition(|l| !l.trim_ascii().is_empty())
            .map_or(1, |i| i + 1)
    }

    fn next(&mut self) -> Option<(&'a str, usize)> {
        loop {
            if let Some(w) = self.words.next() {
                return Some((w, self.index + 1));
            }
            if self.index + 1 >= self.lines.len() {
                return None;
            }
            self.index += 1;
            self.words = self.lines[self.index].split_ascii_whitespace();
        }
    }

    /// The next token without consuming it.
    fn peek(&self) -> Option<&'a str> {
        self.words.clone().next().or_else(|| {
            self.lines[self.index + 1..]
                .iter()
                .find_map(|l| l.split_ascii_whitespace().next())
        })
    }

    fn expect_any(&mut self, expected: &'static str) -> Result<(&'a str, usize), BvhError> {
        self.next().ok_or_else(|| BvhError::Truncated {
            at: self.at(self.last_line()),
            expected,
        })
    }

    /// Next token, which must be `keyword` (ASCII case-insensitive).
    fn expect(&mut self, keyword: &'static str) -> Result<usize, BvhError> {
        let (word, line) = self.expect_any(keyword)?;
        if word.eq_ignore_ascii_case(keyword) {
            Ok(line)
        } else {
            Err(BvhError::Unexpected {
                at: self.at(line),
                expected: keyword,
                found: clip(word),
            })
        }
    }

    fn number(&mut self, expected: &'static str) -> Result<f64, BvhError> {
        let (word, line) = self.expect_any(expected)?;
        parse_number(word, self.path, line, None)
    }

    fn offset(&mut self) -> Result<[f64; 3], BvhError> {
        self.expect("OFFSET")?;
        Ok([
            self.number("an OFFSET value")?,
            self.number("an OFFSET value")?,
            self.number("an OFFSET value")?,
        ])
    }
}

/// A token for an error message, shortened so a garbage file cannot make a huge one.
fn clip(word: &str) -> String {
    const MAX: usize = 40;
    match word.char_indices().nth(MAX) {
        Some((end, _)) => format!("{}...", &word[..end]),
        None => word.to_string(),
    }
}

fn parse_number(word: &str, path: &Path, line: usize, cell: Option<Cell>) -> Result<f64, BvhError> {
    let at = || Location {
        path: path.to_path_buf(),
        line,
    };
    match word.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        // Rust accepts "NaN", "inf", "infinity" and overflowing literals like 1e999.
        Ok(_) => Err(BvhError::NonFinite {
            at: at(),
            text: clip(word),
            cell,
        }),
        Err(_) => Err(BvhError::BadNumber {
            at: at(),
            text: clip(word),
            cell,
        }),
    }
}

/// Reads and parses a BVH file.
pub fn read(path: &Path) -> Result<Bvh, BvhError> {
    let bytes = std::fs::read(path).map_err(|source| BvhError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&bytes, path)
}

/// Parses BVH text; `path` is used only in error messages.
pub fn parse(text: &[u8], path: &Path) -> Result<Bvh, BvhError> {
    let text = std::str::from_utf8(text).map_err(|e| {
        let good = &text[..e.valid_up_to()];
        let line_start = good.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        BvhError::NotUtf8 {
            at: Location {
                path: path.to_path_buf(),
                line: good.iter().filter(|&&b| b == b'\n').count() + 1,
            },
            column: good.len() - line_start + 1,
        }
    })?;
    let mut t = Tokens::new(text, path);
    let joints = parse_hierarchy(&mut t)?;
    let channel_count = joints.iter().map(|j| j.channels.len()).sum();
    let (frame_count, frame_time) = parse_motion_header(&mut t, channel_count)?;
    let frames = parse_frames(&t, frame_count, channel_count)?;
    Ok(Bvh {
        joints,
        frame_time,
        frames,
    })
}

fn parse_hierarchy(t: &mut Tokens) -> Result<Vec<BvhJoint>, BvhError> {
    t.expect("HIERARCHY")?;
    let mut joints: Vec<BvhJoint> = Vec::new();
    // Name -> line of its declaration; a map so hostile files with many joints stay linear.
    let mut seen: HashMap<&str, usize> = HashMap::new();
    // Joints whose `{` is open, innermost last.
    let mut open: Vec<usize> = Vec::new();
    loop {
        let expected = if open.is_empty() {
            "ROOT or MOTION"
        } else {
            "JOINT, End Site or `}`"
        };
        let Some((word, line)) = t.next() else {
            return Err(if open.is_empty() && !joints.is_empty() {
                BvhError::MissingMotion {
                    at: t.at(t.last_line()),
                }
            } else {
                BvhError::Truncated {
                    at: t.at(t.last_line()),
                    expected,
                }
            });
        };
        let keyword = |k: &str| word.eq_ignore_ascii_case(k);
        let is_joint = if open.is_empty() {
            keyword("ROOT")
        } else {
            keyword("JOINT")
        };
        if is_joint {
            if joints.len() == MAX_BVH_JOINTS {
                return Err(BvhError::TooLarge {
                    at: t.at(line),
                    what: format!("joint {}", MAX_BVH_JOINTS + 1),
                    limit: MAX_BVH_JOINTS,
                });
            }
            let (name, name_line) = t.expect_any("a joint name")?;
            if name == "{" || name == "}" {
                return Err(BvhError::Unexpected {
                    at: t.at(name_line),
                    expected: "a joint name",
                    found: clip(name),
                });
            }
            if let Some(&first_line) = seen.get(name) {
                return Err(BvhError::DuplicateJoint {
                    at: t.at(name_line),
                    name: clip(name),
                    first_line,
                });
            }
            seen.insert(name, name_line);
            t.expect("{")?;
            let offset = t.offset()?;
            let channels = parse_channels(t)?;
            joints.push(BvhJoint {
                name: name.to_string(),
                parent: open.last().copied(),
                offset,
                channels,
                end_site: None,
            });
            open.push(joints.len() - 1);
        } else if keyword("End") && !open.is_empty() {
            t.expect("Site")?;
            t.expect("{")?;
            let offset = t.offset()?;
            t.expect("}")?;
            let joint = &mut joints[*open.last().expect("checked non-empty")];
            if joint.end_site.is_some() {
                return Err(BvhError::Unexpected {
                    at: t.at(line),
                    expected: "at most one End Site per joint",
                    found: clip(word),
                });
            }
            joint.end_site = Some(offset);
        } else if word == "}" && !open.is_empty() {
            open.pop();
        } else if keyword("MOTION") && open.is_empty() && !joints.is_empty() {
            return Ok(joints);
        } else {
            return Err(BvhError::Unexpected {
                at: t.at(line),
                expected,
                found: clip(word),
            });
        }
    }
}

/// An optional `CHANNELS n name...`; a joint without the line has no channels.
fn parse_channels(t: &mut Tokens) -> Result<Vec<Channel>, BvhError> {
    if !t.peek().is_some_and(|w| w.eq_ignore_ascii_case("CHANNELS")) {
        return Ok(Vec::new());
    }
    let line = t.expect("CHANNELS")?;
    let (word, count_line) = t.expect_any("a channel count")?;
    let count: usize = word.parse().map_err(|_| BvhError::BadChannels {
        at: t.at(count_line),
        reason: format!("`{word}` is not a channel count"),
    })?;
    if count > Channel::ALL.len() {
        return Err(BvhError::BadChannels {
            at: t.at(line),
            reason: format!("{count} channels, at most 6 are possible"),
        });
    }
    let mut channels = Vec::with_capacity(count);
    for _ in 0..count {
        let (name, name_line) = t.expect_any("a channel name")?;
        let Some(c) = Channel::from_name(name) else {
            return Err(BvhError::BadChannels {
                at: t.at(name_line),
                reason: format!(
                    "{count} declared but {} named before `{name}`",
                    channels.len()
                ),
            });
        };
        if channels.contains(&c) {
            return Err(BvhError::BadChannels {
                at: t.at(name_line),
                reason: format!("{c} listed twice"),
            });
        }
        channels.push(c);
    }
    Ok(channels)
}

/// `Frames: N` and `Frame Time: T`, after `MOTION`; `channels` values per frame.
fn parse_motion_header(t: &mut Tokens, channels: usize) -> Result<(usize, f64), BvhError> {
    t.expect("Frames:")?;
    let (word, line) = t.expect_any("a frame count")?;
    let count = word.parse::<usize>().map_err(|_| BvhError::Unexpected {
        at: t.at(line),
        expected: "a frame count",
        found: clip(word),
    })?;
    if count > MAX_BVH_FRAMES {
        return Err(BvhError::TooLarge {
            at: t.at(line),
            what: format!("{count} frames"),
            limit: MAX_BVH_FRAMES,
        });
    }
    if count.saturating_mul(channels) > MAX_BVH_VALUES {
        return Err(BvhError::TooLarge {
            at: t.at(line),
            what: format!("{count} frames × {channels} channels"),
            limit: MAX_BVH_VALUES,
        });
    }
    t.expect("Frame")?;
    t.expect("Time:")?;
    let (word, line) = t.expect_any("a frame time")?;
    let time = parse_number(word, t.path, line, None)?;
    if time <= 0.0 {
        return Err(BvhError::BadFrameTime {
            at: t.at(line),
            value: time,
        });
    }
    // The data is line-oriented from here on: nothing may follow the frame time on its line.
    if let Some(extra) = t.words.next() {
        return Err(BvhError::Unexpected {
            at: t.at(line),
            expected: "end of line after the frame time",
            found: clip(extra),
        });
    }
    Ok((count, time))
}

/// One frame per non-blank line after the `Frame Time:` line.
fn parse_frames(t: &Tokens, declared: usize, channels: usize) -> Result<Vec<Vec<f64>>, BvhError> {
    let first = t.index + 1;
    let rest = t.lines.get(first..).unwrap_or(&[]);
    if channels == 0 {
        // Rows would be blank lines, indistinguishable from trailing blank lines: accept
        // any blank lines, but bound the declared count by the input size.
        if let Some(i) = rest.iter().position(|l| !l.trim_ascii().is_empty()) {
            return Err(BvhError::ValueCount {
                at: t.at(first + i + 1),
                frame: i + 1,
                expected: 0,
                found: rest[i].split_ascii_whitespace().count(),
            });
        }
        if declared > rest.len() {
            return Err(BvhError::TooFewFrames {
                at: t.at(t.last_line()),
                declared,
                found: rest.len(),
            });
        }
        return Ok(vec![Vec::new(); declared]);
    }
    // Capacity from the input, not from the (untrusted) declared count.
    let mut frames: Vec<Vec<f64>> = Vec::with_capacity(declared.min(rest.len()));
    for (i, text) in rest.iter().enumerate() {
        let line = first + i + 1;
        if text.trim_ascii().is_empty() {
            continue;
        }
        if frames.len() == declared {
            return Err(BvhError::TooManyFrames {
                at: t.at(line),
                declared,
            });
        }
        let frame = frames.len() + 1;
        let found = text.split_ascii_whitespace().count();
        // Count first: a short last row is a truncation, not a bad number.
        if found != channels {
            return Err(BvhError::ValueCount {
                at: t.at(line),
                frame,
                expected: channels,
                found,
            });
        }
        let mut row = Vec::with_capacity(channels);
        for (c, word) in text.split_ascii_whitespace().enumerate() {
            let cell = Cell {
                frame,
                column: c + 1,
            };
            row.push(parse_number(word, t.path, line, Some(cell))?);
        }
        frames.push(row);
    }
    if frames.len() < declared {
        return Err(BvhError::TooFewFrames {
            at: t.at(t.last_line()),
            declared,
            found: frames.len(),
        });
    }
    Ok(frames)
}

#[cfg(test)]
mod tests {
    use super::*;
    use signrt::bvh::Numbers;

    const P: &str = "test.bvh";

    fn parse(text: &str) -> Result<Bvh, BvhError> {
        super::parse(text.as_bytes(), Path::new(P))
    }

    /// A two-joint clip exercising mixed channel orders, counts and an End Site.
    const SMALL: &str = "HIERARCHY
ROOT Hips
{
  OFFSET 0 90 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 3 Xrotation Yrotation Zrotation
    JOINT Head
    {
      OFFSET 0 20 0.5
      CHANNELS 0
      End Site
      {
        OFFSET 0 5 0
      }
    }
  }
  JOINT Leg
  {
    OFFSET 5 -3 0
    CHANNELS 6 Zrotation Yposition Xrotation Zposition Xposition Yrotation
  }
}
MOTION
Frames: 2
Frame Time: 0.04
1 2 3 4 5 6 7 8 9 10 11 12 13 14 15
-1 -2 -3 -4 -5 -6 -7 -8 -9 -10 -11 -12 -13 -14 1.5e-7
";

    fn err(text: &str) -> BvhError {
        match parse(text) {
            Ok(_) => panic!("expected an error for:\n{text}"),
            Err(e) => e,
        }
    }

    fn err_line(text: &str) -> (BvhError, usize) {
        let e = err(text);
        let line = e.line().expect("parse errors have a line");
        (e, line)
    }

    #[test]
    fn parses_small_clip() {
        let b = parse(SMALL).unwrap();
        assert_eq!(b.joints.len(), 4);
        let names: Vec<_> = b.joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(names, ["Hips", "Spine", "Head", "Leg"]);
        let parents: Vec<_> = b.joints.iter().map(|j| j.parent).collect();
        assert_eq!(parents, [None, Some(0), Some(1), Some(0)]);
        assert_eq!(b.joints[2].offset, [0.0, 20.0, 0.5]);
        assert_eq!(b.joints[2].end_site, Some([0.0, 5.0, 0.0]));
        assert_eq!(b.joints[1].end_site, None);
        assert!(b.joints[2].channels.is_empty());
        use Channel::*;
        assert_eq!(
            b.joints[0].channels,
            [Xposition, Yposition, Zposition, Zrotation, Xrotation, Yrotation]
        );
        assert_eq!(b.joints[1].channels, [Xrotation, Yrotation, Zrotation]);
        assert_eq!(
            b.joints[3].channels,
            [Zrotation, Yposition, Xrotation, Zposition, Xposition, Yrotation]
        );
        assert_eq!(b.channel_count(), 15);
        assert_eq!(
            (0..4).map(|j| b.channel_offset(j)).collect::<Vec<_>>(),
            [0, 6, 9, 9]
        );
        assert_eq!(b.frame_time, 0.04);
        assert_eq!(b.frames.len(), 2);
        assert_eq!(b.frames[0], (1..=15).map(f64::from).collect::<Vec<_>>());
        assert_eq!(b.frames[1][14], 1.5e-7);
    }

    #[test]
    fn joint_without_channels_line() {
        let text = SMALL.replace("      CHANNELS 0\n", "");
        let b = parse(&text).unwrap();
        assert!(b.joints[2].channels.is_empty());
        assert_eq!(b, parse(SMALL).unwrap());
    }

    #[test]
    fn crlf_tabs_spaces_and_trailing_blank_lines() {
        let text = SMALL
            .replace("  ", "\t \t")
            .replace("Frame Time: ", "Frame\tTime:\t\t")
            .replace("Frames: ", "Frames:\t")
            .replace(' ', "   ")
            .replace('\n', " \t\r\n")
            + "\r\n\t \r\n\n   ";
        assert_eq!(parse(&text).unwrap(), parse(SMALL).unwrap());
    }

    #[test]
    fn no_trailing_newline_and_zero_frames() {
        let b = parse(SMALL.trim_end()).unwrap();
        assert_eq!(b.frames.len(), 2);
        let cut = SMALL.find("Frames: 2").unwrap();
        let b = parse(&format!("{}Frames: 0\nFrame Time: 0.1\n", &SMALL[..cut])).unwrap();
        assert!(b.frames.is_empty());
    }

    #[test]
    fn no_channels_at_all() {
        let text = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 2\nFrame Time: 1\n\n\n";
        let b = parse(text).unwrap();
        assert_eq!(b.frames, vec![Vec::<f64>::new(); 2]);
        let (e, line) = err_line(&text.replace("Frames: 2", "Frames: 99"));
        assert!(matches!(e, BvhError::TooFewFrames { .. }), "{e}");
        assert_eq!(line, 9);
    }

    #[test]
    fn position_channels_on_every_joint_and_multiple_roots() {
        let text = "HIERARCHY
ROOT a
{
OFFSET 1 2 3
CHANNELS 3 Zrotation Xrotation Yrotation
}
ROOT b
{
OFFSET 0 0 0
CHANNELS 3 Yposition Xposition Zposition
}
MOTION
Frames: 1
Frame Time: 0.5
1 2 3 4 5 6
";
        let b = parse(text).unwrap();
        assert_eq!(b.joints[1].parent, None);
        assert_eq!(b.channel_offset(1), 3);
        assert_eq!(parse(&b.to_text(Numbers::Exact)).unwrap(), b);
    }

    #[test]
    fn to_text_round_trips() {
        let b = parse(SMALL).unwrap();
        let text = b.to_text(Numbers::Exact);
        assert_eq!(parse(&text).unwrap(), b, "{text}");
        // f32 values and extreme magnitudes survive exactly.
        let mut b2 = b.clone();
        let mut x = 0x1234_5678_u64;
        for row in &mut b2.frames {
            for v in row.iter_mut() {
                *v = ((xorshift(&mut x) as f64 / u64::MAX as f64 - 0.5) * 720.0) as f32 as f64;
            }
        }
        b2.frames[0][0] = 1e-300;
        b2.frames[0][1] = -3.5e200;
        b2.frames[0][2] = -0.0;
        b2.frame_time = 1.0 / 30.0;
        let back = parse(&b2.to_text(Numbers::Exact)).unwrap();
        assert_eq!(back, b2);
        assert!(back.frames[0][2].is_sign_negative());
    }

    #[test]
    fn to_text_reorders_columns_of_non_dfs_joint_order() {
        // Parents-first but not depth-first: D (child of B) comes after C (child of A).
        let joint = |name: &str, parent| BvhJoint {
            name: name.to_string(),
            parent,
            offset: [0.0; 3],
            channels: vec![Channel::Yrotation],
            end_site: None,
        };
        let b = Bvh {
            joints: vec![
                joint("A", None),
                joint("B", Some(0)),
                joint("C", Some(0)),
                joint("D", Some(1)),
            ],
            frame_time: 0.5,
            frames: vec![vec![1.0, 2.0, 3.0, 4.0]],
        };
        let back = parse(&b.to_text(Numbers::Exact)).unwrap();
        let names: Vec<_> = back.joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(names, ["A", "B", "D", "C"]);
        assert_eq!(back.joints[2].parent, Some(1));
        assert_eq!(back.joints[3].parent, Some(0));
        assert_eq!(back.frames, [[1.0, 2.0, 4.0, 3.0]]);
    }

    #[test]
    fn truncated_in_hierarchy() {
        let cut = SMALL.find("      End Site").unwrap();
        let (e, line) = err_line(&SMALL[..cut]);
        assert!(matches!(e, BvhError::Truncated { .. }), "{e}");
        assert_eq!(line, 13);
        // Cut in the middle of an OFFSET.
        let cut = SMALL.find("20 0.5").unwrap() + 2;
        let (e, line) = err_line(&SMALL[..cut]);
        assert!(matches!(e, BvhError::Truncated { .. }), "{e}");
        assert_eq!(line, 12);
        assert_eq!(
            e.to_string(),
            "test.bvh:12: unexpected end of file, expected an OFFSET value (truncated?)"
        );
        let (e, _) = err_line("");
        assert!(matches!(e, BvhError::Truncated { .. }), "{e}");
    }

    #[test]
    fn missing_motion() {
        let cut = SMALL.find("MOTION").unwrap();
        let (e, line) = err_line(&SMALL[..cut]);
        assert!(matches!(e, BvhError::MissingMotion { .. }), "{e}");
        assert_eq!(line, 25);
        let (e, line) = err_line(&SMALL.replace("MOTION", "MOTIONS"));
        assert!(matches!(e, BvhError::Unexpected { .. }), "{e}");
        assert_eq!(line, 26);
    }

    #[test]
    fn truncated_in_motion_data() {
        // Missing values on the last line.
        let cut = SMALL.rfind(" -14").unwrap();
        let (e, line) = err_line(&SMALL[..cut]);
        assert_eq!(line, 30);
        assert_eq!(
            e.to_string(),
            "test.bvh:30: expected 15 values in frame 2, found 13"
        );
        // Missing whole lines.
        let cut = SMALL.find("-1 -2").unwrap();
        let (e, line) = err_line(&SMALL[..cut]);
        assert!(
            matches!(
                e,
                BvhError::TooFewFrames {
                    declared: 2,
                    found: 1,
                    ..
                }
            ),
            "{e}"
        );
        assert_eq!(line, 29);
        // Cut inside the motion header.
        let cut = SMALL.find("0.04").unwrap();
        let (e, line) = err_line(&SMALL[..cut]);
        assert!(matches!(e, BvhError::Truncated { .. }), "{e}");
        assert_eq!(line, 28);
    }

    #[test]
    fn too_many_frames() {
        let (e, line) = err_line(&format!("{SMALL}\n{}\n", "0 ".repeat(15)));
        assert!(
            matches!(e, BvhError::TooManyFrames { declared: 2, .. }),
            "{e}"
        );
        assert_eq!(line, 32);
    }

    #[test]
    fn wrong_channel_count() {
        let text = SMALL.replace(
            "CHANNELS 6 Xposition Yposition Zposition ",
            "CHANNELS 6 Yposition Zposition ",
        );
        let (e, line) = err_line(&text);
        assert!(matches!(e, BvhError::BadChannels { .. }), "{e}");
        assert_eq!(line, 6);
        assert!(
            e.to_string()
                .contains("6 declared but 5 named before `JOINT`"),
            "{e}"
        );
        for (bad, line) in [
            ("CHANNELS 7 Xposition", 5),
            ("CHANNELS -1 Xposition", 5),
            ("CHANNELS 6 Xposition Xposition", 5),
            ("CHANNELS 6 Wposition", 5),
        ] {
            let (e, l) = err_line(&SMALL.replacen("CHANNELS 6 Xposition", bad, 1));
            assert!(matches!(e, BvhError::BadChannels { .. }), "{bad}: {e}");
            assert_eq!(l, line, "{bad}");
        }
    }

    #[test]
    fn non_finite_numbers() {
        for bad in ["NaN", "nan", "inf", "-inf", "infinity", "1e999"] {
            let (e, line) = err_line(&SMALL.replace("-1 -2 -3 -4", &format!("-1 -2 {bad} -4")));
            assert!(matches!(e, BvhError::NonFinite { .. }), "{bad}: {e}");
            assert_eq!(line, 30);
            assert_eq!(
                e.to_string(),
                format!("test.bvh:30: non-finite number `{bad}` in frame 2, column 3")
            );
            let (e, line) = err_line(&SMALL.replace("OFFSET 5 -3 0", &format!("OFFSET 5 {bad} 0")));
            assert!(
                matches!(e, BvhError::NonFinite { cell: None, .. }),
                "{bad}: {e}"
            );
            assert_eq!(line, 22);
        }
    }

    #[test]
    fn bad_numbers() {
        for bad in ["1.2.3", "abc", "1,5", "--1", "0x10", "1e"] {
            let (e, line) = err_line(&SMALL.replace(" 7 8 ", &format!(" 7 {bad} ")));
            assert!(
                matches!(
                    e,
                    BvhError::BadNumber {
                        cell: Some(Cell {
                            frame: 1,
                            column: 8
                        }),
                        ..
                    }
                ),
                "{bad}: {e}"
            );
            assert_eq!(line, 29);
            let (e, line) = err_line(&SMALL.replace("OFFSET 0 10 0", &format!("OFFSET 0 {bad} 0")));
            assert!(
                matches!(e, BvhError::BadNumber { cell: None, .. }),
                "{bad}: {e}"
            );
            assert_eq!(line, 8);
        }
        let (e, line) = err_line(&SMALL.replace("Frames: 2", "Frames: 2.5"));
        assert!(matches!(e, BvhError::Unexpected { .. }), "{e}");
        assert_eq!(line, 27);
    }

    #[test]
    fn bad_frame_time() {
        for bad in ["0", "-0.1", "-0"] {
            let (e, line) =
                err_line(&SMALL.replace("Frame Time: 0.04", &format!("Frame Time: {bad}")));
            assert!(matches!(e, BvhError::BadFrameTime { .. }), "{bad}: {e}");
            assert_eq!(line, 28);
        }
        let (e, _) = err_line(&SMALL.replace("Frame Time: 0.04", "Frame Time: NaN"));
        assert!(matches!(e, BvhError::NonFinite { .. }), "{e}");
        let (e, line) = err_line(&SMALL.replace("Frame Time: 0.04", "Frame Time: 0.04 1"));
        assert!(matches!(e, BvhError::Unexpected { .. }), "{e}");
        assert_eq!(line, 28);
    }

    #[test]
    fn long_tokens_are_clipped_in_messages() {
        let long = "x".repeat(10_000);
        let e = err(&SMALL.replace("HIERARCHY", &long));
        assert!(e.to_string().len() < 120, "{e}");
        // Clipping respects UTF-8 boundaries.
        let e = err(&SMALL.replace("HIERARCHY", &"é".repeat(100)));
        assert!(e.to_string().ends_with("...`"), "{e}");
    }

    #[test]
    fn duplicate_joint_name() {
        let (e, line) = err_line(&SMALL.replace("JOINT Leg", "JOINT Spine"));
        assert!(
            matches!(e, BvhError::DuplicateJoint { first_line: 6, .. }),
            "{e}"
        );
        assert_eq!(line, 20);
    }

    #[test]
    fn structural_errors() {
        for (from, to, line) in [
            ("HIERARCHY", "HIERARCHX", 1),
            ("ROOT Hips", "JOINT Hips", 2),
            ("JOINT Spine", "ROOT Spine", 6),
            ("  OFFSET 0 90 0", "  OFFSET 0 90", 5),
            ("End Site", "End Sight", 14),
            ("JOINT Head\n    {", "JOINT Head\n    ", 12),
            ("ROOT Hips\n{", "ROOT {\n{", 2),
        ] {
            let (e, l) = err_line(&SMALL.replacen(from, to, 1));
            assert!(!matches!(e, BvhError::Io { .. }), "{from}: {e}");
            assert_eq!(l, line, "{from} -> {to}: {e}");
        }
        // A second End Site in the same joint.
        let twice = "End Site\n{\nOFFSET 0 1 0\n}\nEnd Site\n{\nOFFSET 0 1 0\n}";
        let text = SMALL.replacen("End Site\n      {\n        OFFSET 0 5 0\n      }", twice, 1);
        assert!(matches!(err(&text), BvhError::Unexpected { .. }));
        // Unbalanced braces.
        let (e, _) = err_line(&SMALL.replacen("}\nMOTION", "}\n}\nMOTION", 1));
        assert!(matches!(e, BvhError::Unexpected { .. }), "{e}");
    }

    #[test]
    fn non_utf8() {
        let mut bytes = SMALL.as_bytes().to_vec();
        let at = SMALL.find("Spine").unwrap() + 2;
        bytes[at] = 0xFF;
        let e = super::parse(&bytes, Path::new(P)).unwrap_err();
        assert!(matches!(e, BvhError::NotUtf8 { column: 11, .. }), "{e}");
        assert_eq!(e.line(), Some(6));
        assert_eq!(
            e.to_string(),
            "test.bvh:6: not valid UTF-8 (byte 11 of the line)"
        );
        // Invalid byte in the motion data.
        let mut bytes = SMALL.as_bytes().to_vec();
        let at = SMALL.rfind("-5").unwrap();
        bytes[at] = 0xC3;
        assert_eq!(
            super::parse(&bytes, Path::new(P)).unwrap_err().line(),
            Some(30)
        );
    }

    #[test]
    fn deep_nesting_does_not_overflow_the_stack() {
        let deep = |n: usize| {
            let mut text = String::from("HIERARCHY\n");
            for i in 0..n {
                let kind = if i == 0 { "ROOT" } else { "JOINT" };
                text += &format!("{kind} j{i} {{ OFFSET 0 1 0 CHANNELS 1 Zrotation\n");
            }
            text += &"} ".repeat(n);
            text + "\nMOTION\nFrames: 1\nFrame Time: 1\n" + &"0 ".repeat(n) + "\n"
        };
        let b = parse(&deep(MAX_BVH_JOINTS)).unwrap();
        assert_eq!(
            b.joints[MAX_BVH_JOINTS - 1].parent,
            Some(MAX_BVH_JOINTS - 2)
        );
        assert_eq!(parse(&b.to_text(Numbers::Exact)).unwrap(), b);
        // Deeper than any skeleton: refused at the joint past the limit, with its line.
        let e = parse(&deep(100_000)).unwrap_err();
        assert!(matches!(e, BvhError::TooLarge { .. }), "{e}");
        assert_eq!(e.line(), Some(MAX_BVH_JOINTS + 2), "{e}");
    }

    #[test]
    fn absurd_frame_counts_are_refused_at_the_frames_line() {
        let motion = SMALL.find("Frames:").unwrap();
        let line = SMALL[..motion].lines().count() + 1;
        for frames in [MAX_BVH_FRAMES + 1, usize::MAX] {
            let text = format!(
                "{}Frames: {frames}\nFrame Time: 0.1\n0 0 0\n",
                &SMALL[..motion]
            );
            let (e, l) = err_line(&text);
            assert!(matches!(e, BvhError::TooLarge { .. }), "{e}");
            assert_eq!(l, line, "{e}");
        }
        // Within the frame limit but not the value limit: 2^20 frames of 40 joints × 6 channels.
        let mut text = String::from("HIERARCHY\n");
        for i in 0..40 {
            let kind = if i == 0 { "ROOT" } else { "JOINT" };
            text += &format!(
                "{kind} j{i} {{ OFFSET 0 1 0 CHANNELS 6 Xposition Yposition Zposition \
                 Xrotation Yrotation Zrotation\n"
            );
        }
        text += &"}\n".repeat(40);
        text += &format!("MOTION\nFrames: {MAX_BVH_FRAMES}\nFrame Time: 1\n");
        let (e, l) = err_line(&text);
        assert_eq!(l, 83, "{e}");
        assert!(e.to_string().contains("channels"), "{e}");
    }

    #[test]
    fn io_error_names_the_path() {
        let e = read(Path::new("/nonexistent/dir/x.bvh")).unwrap_err();
        assert!(matches!(e, BvhError::Io { .. }));
        assert!(e.to_string().starts_with("/nonexistent/dir/x.bvh: "), "{e}");
        assert_eq!(e.line(), None);
    }

    fn xorshift(state: &mut u64) -> u64 {
        let mut x = *state;
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        *state = x;
        x
    }

    #[test]
    fn fuzz_never_panics() {
        let base = SMALL.as_bytes();
        let mut rng = 0x9E37_79B9_7F4A_7C15_u64;
        let special = b" \t\r\n{}-.e0123456789\xff\xc3";
        let mut oks = 0;
        for round in 0..4000 {
            let mut bytes = base.to_vec();
            let edits = 1 + (xorshift(&mut rng) % 4) as usize;
            for _ in 0..edits {
                let r = xorshift(&mut rng);
                let pos = (r >> 8) as usize % (bytes.len() + 1);
                match r % 5 {
                    0 => bytes.truncate(pos),
                    1 if pos < bytes.len() => bytes[pos] ^= 1 << ((r >> 40) % 8),
                    2 if pos < bytes.len() => {
                        bytes[pos] = special[(r >> 40) as usize % special.len()]
                    }
                    3 => bytes.insert(pos, special[(r >> 40) as usize % special.len()]),
                    _ if pos < bytes.len() => {
                        bytes.remove(pos);
                    }
                    _ => {}
                }
            }
            let result = std::panic::catch_unwind(|| super::parse(&bytes, Path::new(P)));
            match result {
                Ok(Ok(b)) => {
                    oks += 1;
                    // Whatever parses must also survive a write/parse round trip.
                    assert_eq!(
                        parse(&b.to_text(Numbers::Exact)).unwrap(),
                        b,
                        "round {round}"
                    );
                }
                Ok(Err(e)) => assert!(e.line().is_some(), "round {round}: {e}"),
                Err(_) => panic!(
                    "parse panicked in round {round} on:\n{}",
                    String::from_utf8_lossy(&bytes)
                ),
            }
        }
        // Sanity: the mutations are not all fatal, so both paths are exercised.
        assert!(oks > 0 && oks < 4000, "{oks} of 4000 parsed");
    }

    #[test]
    fn real_bandai_data() {
        let dir = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../shared/data/bvh/bandai-ds1"
        ));
        let Ok(entries) = std::fs::read_dir(dir) else {
            println!("SKIPPED real_bandai_data: {} not found", dir.display());
            return;
        };
        let mut files: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "bvh"))
            .collect();
        files.sort();
        assert_eq!(files.len(), 40);
        use Channel::*;
        let zxy = [
            Xposition, Yposition, Zposition, Zrotation, Xrotation, Yrotation,
        ];
        let mut total = 0;
        for f in &files {
            let b = read(f).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(b.joints.len(), 22, "{}", f.display());
            assert!(
                b.joints.iter().all(|j| j.channels == zxy),
                "{}",
                f.display()
            );
            assert_eq!(b.channel_count(), 132);
            assert!((b.frame_time - 1.0 / 30.0).abs() < 1e-6, "{}", f.display());
            total += b.frames.len();
        }
        assert_eq!(total, 9018);

        let b = read(&files[0]).unwrap();
        let back = parse(&b.to_text(Numbers::Exact)).unwrap();
        assert_eq!(back.joints, b.joints);
        assert_eq!(back.frame_time, b.frame_time);
        assert_eq!(back.frames.len(), b.frames.len());
        for (r0, r1) in b.frames.iter().zip(&back.frames) {
            for (x, y) in r0.iter().zip(r1) {
                assert!((x - y).abs() <= 1e-6 * x.abs().max(1e-300), "{x} vs {y}");
            }
        }
    }
}
