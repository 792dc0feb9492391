//! `.pose` landmark files (pose-format, as written by sign.mt's tools and `video_to_pose`).
//!
//! Versions 0.1 and 0.2 (MediaPipe Holistic and others) and 0.0 (OpenPose 2-D) are read. The
//! layout, little-endian throughout (a string is a u16 byte length then UTF-8):
//!
//! - header: f32 version; u16 width, height, depth; u16 component count; per component its
//!   name, its point format (`XYZC`, `XYC`: C is the confidence, the rest are the dimensions),
//!   u16 point, limb and colour counts, the point names, the limbs as u16 pairs, the colours as
//!   three u16;
//! - body, v0.1: u16 fps, u16 frames (a count that overflows for long files, so the frames are
//!   counted from the bytes left), u16 people; v0.2: f32 fps, u32 frames, u16 people; then
//!   f32 `data[frames][people][points][dims]` and f32 `confidence[frames][people][points]`, where
//!   `points` is the sum over the components and `dims` the largest format's length less one;
//! - body, v0.0 (OpenPose): u16 fps, u16 frames, then per frame a u16 person count and per
//!   person an i16 id and `points × (X, Y, C)` as f32 (the first person is kept).
//!
//! Values are as the file has them (MediaPipe's X, Y in pixels, Z unscaled); what they mean is
//! the solver's business. A point with confidence 0 is missing. Nothing here panics on bad
//! input: every problem is a [`PoseError`] naming the file and the byte offset where it was
//! found, and counts are checked against the bytes present before anything is allocated.

use std::path::{Path, PathBuf};

/// The most points a file may declare over all its components (MediaPipe Holistic has 576).
pub const MAX_POINTS: usize = 4096;
/// The most components a file may declare.
pub const MAX_COMPONENTS: usize = 64;
/// The most people kept per frame in the body block (the solver uses the first).
pub const MAX_PEOPLE: usize = 16;
/// The most landmarks (frames × points) a file may hold: 64 MiB of [`Landmark`]s, over seven
/// minutes of MediaPipe Holistic (576 points) at 24 fps. Checked before the frames are allocated,
/// since a v0.0 frame without people takes 2 bytes of file but a whole row of missing points.
pub const MAX_LANDMARKS: usize = 1 << 22;

#[derive(Debug, thiserror::Error)]
pub enum PoseError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: byte {offset}: {what}")]
    Malformed {
        path: PathBuf,
        offset: usize,
        what: String,
    },
}

/// How a component's points are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointFormat {
    /// X, Y, Z and a confidence.
    Xyzc,
    /// X, Y and a confidence.
    Xyc,
}

impl PointFormat {
    /// Coordinates per point (the confidence not counted).
    pub fn dims(self) -> usize {
        match self {
            PointFormat::Xyzc => 3,
            PointFormat::Xyc => 2,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    pub name: String,
    pub format: PointFormat,
    pub points: Vec<String>,
    pub limbs: Vec<(u16, u16)>,
    pub colors: Vec<[u16; 3]>,
    /// Index of the component's first point among all the file's points.
    pub first_point: usize,
}

/// A point of one frame: its coordinates (z = 0 for 2-D formats) and confidence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Landmark {
    pub x: f32,
    pub y: f32,
    pub z: f32,
    pub confidence: f32,
}

impl Landmark {
    /// Present in the frame: a confidence above 0 and finite coordinates.
    pub fn present(&self) -> bool {
        self.confidence > 0.0 && self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

/// A whole `.pose` file: the header and the first person's landmarks on every frame.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseFile {
    /// The format version as stored (0.0, 0.1 or 0.2; compare rounded).
    pub version: f32,
    pub width: u16,
    pub height: u16,
    pub depth: u16,
    pub components: Vec<Component>,
    pub fps: f32,
    /// People the body block holds per frame (the first is kept).
    pub people: usize,
    /// `[frame][point]`, all components' points in order.
    pub frames: Vec<Vec<Landmark>>,
}

impl PoseFile {
    pub fn read(path: &Path) -> Result<PoseFile, PoseError> {
        let bytes = std::fs::read(path).map_err(|source| PoseError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        PoseFile::parse(&bytes, path)
    }

    /// Parses the bytes of a file; `path` only names it in errors.
    pub fn parse(bytes: &[u8], path: &Path) -> Result<PoseFile, PoseError> {
        let mut r = Reader { bytes, at: 0, path };
        let version = r.f32("version")?;
        if !version.is_finite() {
            return Err(r.bad(0, format!("version {version} is not a number")));
        }
        let v = (version * 10.0).round() as i32;
        if !(0..=2).contains(&v) || (version - v as f32 / 10.0).abs() > 1e-3 {
            return Err(r.bad(
                0,
                format!("version {version}: only 0.0, 0.1 and 0.2 are known"),
            ));
        }
        let width = r.u16("width")?;
        let height = r.u16("height")?;
        let depth = r.u16("depth")?;
        let count_at = r.at;
        let count = r.u16("component count")? as usize;
        if count == 0 || count > MAX_COMPONENTS {
            return Err(r.bad(
                count_at,
                format!("{count} components (1..={MAX_COMPONENTS} allowed)"),
            ));
        }
        let mut components = Vec::with_capacity(count);
        let mut total = 0usize;
        for _ in 0..count {
            let name_at = r.at;
            let name = r.string("component name")?;
            // Points are found by component and point name: two components of one name would
            // make the second unreachable.
            if components.iter().any(|c: &Component| c.name == name) {
                return Err(r.bad(name_at, format!("component {name:?} appears twice")));
            }
            let format_at = r.at;
            let format = match r.string("point format")?.as_str() {
                "XYZC" => PointFormat::Xyzc,
                "XYC" => PointFormat::Xyc,
                other => {
                    return Err(r.bad(
                        format_at,
                        format!("component {name:?}: point format {other:?} (XYZC or XYC known)"),
                    ))
                }
            };
            let counts_at = r.at;
            let points = r.u16("point count")? as usize;
            let limbs = r.u16("limb count")? as usize;
            let colors = r.u16("colour count")? as usize;
            total += points;
            if total > MAX_POINTS {
                return Err(r.bad(
                    counts_at,
                    format!("more than {MAX_POINTS} points in all (component {name:?})"),
                ));
            }
            // Each name takes at least its 2-byte length: refuse counts the bytes cannot hold.
            r.need(
                2 * points + 4 * limbs + 6 * colors,
                "point names, limbs and colours",
            )?;
            let mut names = Vec::with_capacity(points);
            for _ in 0..points {
                names.push(r.string("point name")?);
            }
            let mut limb_list = Vec::with_capacity(limbs);
            for _ in 0..limbs {
                let at = r.at;
                let (a, b) = (r.u16("limb")?, r.u16("limb")?);
                if a as usize >= points || b as usize >= points {
                    return Err(r.bad(
                        at,
                        format!("component {name:?}: limb ({a}, {b}) names a point past {points}"),
                    ));
                }
                limb_list.push((a, b));
            }
            let mut color_list = Vec::with_capacity(colors);
            for _ in 0..colors {
                color_list.push([r.u16("colour")?, r.u16("colour")?, r.u16("colour")?]);
            }
            components.push(Component {
                name,
                format,
                points: names,
                limbs: limb_list,
                colors: color_list,
                first_point: total - points,
            });
        }
        let dims = components
            .iter()
            .map(|c| c.format.dims())
            .max()
            .unwrap_or(2);
        let (fps, people, frames) = match v {
            0 => {
                let formats: Vec<PointFormat> = components
                    .iter()
                    .flat_map(|c| std::iter::repeat_n(c.format, c.points.len()))
                    .collect();
                r.body_v0(&formats)?
            }
            _ => r.body_v1(v, total, dims)?,
        };
        Ok(PoseFile {
            version,
            width,
            height,
            depth,
            components,
            fps,
            people,
            frames,
        })
    }

    /// The component named `name`.
    pub fn component(&self, name: &str) -> Option<&Component> {
        self.components.iter().find(|c| c.name == name)
    }

    /// Index among all points of `point` in component `component`.
    pub fn point_index(&self, component: &str, point: &str) -> Option<usize> {
        let c = self.component(component)?;
        c.points
            .iter()
            .position(|p| p == point)
            .map(|k| c.first_point + k)
    }

    pub fn frame_count(&self) -> usize {
        self.frames.len()
    }

    /// Indices among all points of `names` in component `component`, in the order given; `None`
    /// when the component or any of the names is absent.
    pub fn point_indices<const N: usize>(
        &self,
        component: &str,
        names: [&str; N],
    ) -> Option<[usize; N]> {
        let c = self.component(component)?;
        let mut out = [0; N];
        for (slot, name) in out.iter_mut().zip(names) {
            *slot = c.first_point + c.points.iter().position(|p| p == name)?;
        }
        Some(out)
    }

    /// Indices of a component's points in its own order, when it has exactly `N` of them (a hand
    /// of 21 points, whatever its point names).
    pub fn component_points<const N: usize>(&self, component: &str) -> Option<[usize; N]> {
        let c = self.component(component)?;
        (c.points.len() == N).then(|| std::array::from_fn(|k| c.first_point + k))
    }

    /// Which landmark model wrote the file, by its component names.
    pub fn layout(&self) -> Option<Layout> {
        if self.component(mediapipe::BODY).is_some() {
            Some(Layout::MediaPipe)
        } else if self.component(openpose::BODY).is_some() {
            Some(Layout::OpenPose)
        } else {
            None
        }
    }
}

/// The landmark models whose files the solver understands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// MediaPipe Holistic (`video_to_pose --format mediapipe`, sign.mt's lexicons): X, Y in
    /// pixels, Z unscaled (multiply by the width).
    MediaPipe,
    /// OpenPose BODY_25 with hands and face, 2-D.
    OpenPose,
}

/// MediaPipe Holistic's components and point names as pose-format writes them.
pub mod mediapipe {
    pub const BODY: &str = "POSE_LANDMARKS";
    /// Metres from the hips, except that the writer multiplied X by the width and Y by the height.
    pub const BODY_WORLD: &str = "POSE_WORLD_LANDMARKS";
    /// The face mesh: points named by their mesh index (all 468 or 478, or a subset).
    pub const FACE: &str = "FACE_LANDMARKS";
    /// The signer's own left hand.
    pub const LEFT_HAND: &str = "LEFT_HAND_LANDMARKS";
    pub const RIGHT_HAND: &str = "RIGHT_HAND_LANDMARKS";
    /// The 21 hand points, in MediaPipe's order (also OpenPose's).
    pub const HAND_POINTS: [&str; 21] = [
        "WRIST",
        "THUMB_CMC",
        "THUMB_MCP",
        "THUMB_IP",
        "THUMB_TIP",
        "INDEX_FINGER_MCP",
        "INDEX_FINGER_PIP",
        "INDEX_FINGER_DIP",
        "INDEX_FINGER_TIP",
        "MIDDLE_FINGER_MCP",
        "MIDDLE_FINGER_PIP",
        "MIDDLE_FINGER_DIP",
        "MIDDLE_FINGER_TIP",
        "RING_FINGER_MCP",
        "RING_FINGER_PIP",
        "RING_FINGER_DIP",
        "RING_FINGER_TIP",
        "PINKY_MCP",
        "PINKY_PIP",
        "PINKY_DIP",
        "PINKY_TIP",
    ];
    /// Shoulders, elbows and wrists, left then right.
    pub const ARM_POINTS: [&str; 6] = [
        "LEFT_SHOULDER",
        "RIGHT_SHOULDER",
        "LEFT_ELBOW",
        "RIGHT_ELBOW",
        "LEFT_WRIST",
        "RIGHT_WRIST",
    ];
    /// Head points of the full 33-point body: nose, eyes (outer corners), ears.
    pub const HEAD_POINTS: [&str; 5] = [
        "NOSE",
        "LEFT_EYE_OUTER",
        "RIGHT_EYE_OUTER",
        "LEFT_EAR",
        "RIGHT_EAR",
    ];
}

/// OpenPose's components and point names as pose-format writes them.
pub mod openpose {
    pub const BODY: &str = "pose_keypoints_2d";
    pub const LEFT_HAND: &str = "hand_left_keypoints_2d";
    pub const RIGHT_HAND: &str = "hand_right_keypoints_2d";
    /// Shoulders, elbows and wrists, left then right (as [`super::mediapipe::ARM_POINTS`]).
    pub const ARM_POINTS: [&str; 6] = [
        "LShoulder",
        "RShoulder",
        "LElbow",
        "RElbow",
        "LWrist",
        "RWrist",
    ];
    /// Nose, eyes, ears (as [`super::mediapipe::HEAD_POINTS`]).
    pub const HEAD_POINTS: [&str; 5] = ["Nose", "LEye", "REye", "LEar", "REar"];
}

/// `frames × points` within [`MAX_LANDMARKS`], or an error naming the frame count at `at`.
fn check_landmarks(r: &Reader, at: usize, frames: usize, points: usize) -> Result<(), PoseError> {
    if frames.saturating_mul(points) > MAX_LANDMARKS {
        return Err(r.bad(
            at,
            format!(
                "{frames} frames × {points} points is more than the {MAX_LANDMARKS} landmarks \
                 a file may hold"
            ),
        ));
    }
    Ok(())
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
    path: &'a Path,
}

impl Reader<'_> {
    fn bad(&self, offset: usize, what: String) -> PoseError {
        PoseError::Malformed {
            path: self.path.to_path_buf(),
            offset,
            what,
        }
    }

    fn left(&self) -> usize {
        self.bytes.len() - self.at
    }

    fn need(&self, n: usize, what: &str) -> Result<(), PoseError> {
        if n > self.left() {
            Err(self.bad(
                self.at,
                format!(
                    "file ends in {what}: {n} bytes needed, {} left",
                    self.left()
                ),
            ))
        } else {
            Ok(())
        }
    }

    fn take<const N: usize>(&mut self, what: &str) -> Result<[u8; N], PoseError> {
        self.need(N, what)?;
        let mut out = [0u8; N];
        out.copy_from_slice(&self.bytes[self.at..self.at + N]);
        self.at += N;
        Ok(out)
    }

    fn u16(&mut self, what: &str) -> Result<u16, PoseError> {
        self.take::<2>(what).map(u16::from_le_bytes)
    }

    fn i16(&mut self, what: &str) -> Result<i16, PoseError> {
        self.take::<2>(what).map(i16::from_le_bytes)
    }

    fn u32(&mut self, what: &str) -> Result<u32, PoseError> {
        self.take::<4>(what).map(u32::from_le_bytes)
    }

    fn f32(&mut self, what: &str) -> Result<f32, PoseError> {
        self.take::<4>(what).map(f32::from_le_bytes)
    }

    fn f32_at(&self, offset: usize) -> f32 {
        let b = &self.bytes[offset..offset + 4];
        f32::from_le_bytes([b[0], b[1], b[2], b[3]])
    }

    fn string(&mut self, what: &str) -> Result<String, PoseError> {
        let at = self.at;
        let n = self.u16(what)? as usize;
        self.need(n, what)?;
        let s = std::str::from_utf8(&self.bytes[self.at..self.at + n])
            .map_err(|e| self.bad(at, format!("{what} is not UTF-8: {e}")))?
            .to_string();
        self.at += n;
        Ok(s)
    }

    /// The v0.1 / v0.2 body: one data block, then one confidence block.
    fn body_v1(
        &mut self,
        v: i32,
        points: usize,
        dims: usize,
    ) -> Result<(f32, usize, Vec<Vec<Landmark>>), PoseError> {
        let fps_at = self.at;
        let (fps, stored_frames) = if v == 1 {
            let fps = self.u16("fps")? as f32;
            (fps, self.u16("frame count")? as usize)
        } else {
            let fps = self.f32("fps")?;
            (fps, self.u32("frame count")? as usize)
        };
        if !(fps.is_finite() && fps > 0.0 && fps <= 1000.0) {
            return Err(self.bad(fps_at, format!("fps {fps} (0 < fps ≤ 1000 expected)")));
        }
        let people_at = self.at;
        let people = self.u16("people count")? as usize;
        if people == 0 || people > MAX_PEOPLE {
            return Err(self.bad(
                people_at,
                format!("{people} people (1..={MAX_PEOPLE} allowed)"),
            ));
        }
        let per_frame = people * points * (dims + 1) * 4;
        if points == 0 {
            return Err(self.bad(people_at, "no points in any component".into()));
        }
        // v0.1 stores the frame count in 16 bits, which overflows (and some writers leave it
        // stale): the bytes left decide. v0.2's count must agree with them.
        let frames = self.left() / per_frame;
        if !self.left().is_multiple_of(per_frame) {
            return Err(self.bad(
                self.at,
                format!(
                    "{} bytes of body is not a whole number of frames of {per_frame} bytes \
                     ({people} people × {points} points × ({dims} coordinates + confidence) × 4)",
                    self.left()
                ),
            ));
        }
        if v == 2 && stored_frames != frames {
            return Err(self.bad(
                fps_at + 4,
                format!("frame count {stored_frames}, but the body holds {frames} frames"),
            ));
        }
        check_landmarks(self, fps_at, frames, points)?;
        let data = self.at;
        let conf = data + frames * people * points * dims * 4;
        let mut out = Vec::with_capacity(frames);
        for f in 0..frames {
            let mut frame = Vec::with_capacity(points);
            for p in 0..points {
                let d = data + ((f * people) * points + p) * dims * 4;
                let c = conf + ((f * people) * points + p) * 4;
                frame.push(Landmark {
                    x: self.f32_at(d),
                    y: self.f32_at(d + 4),
                    z: if dims > 2 { self.f32_at(d + 8) } else { 0.0 },
                    confidence: self.f32_at(c),
                });
            }
            out.push(frame);
        }
        self.at = self.bytes.len();
        Ok((fps, people, out))
    }

    /// The v0.0 (OpenPose) body: per frame a person count, per person an id and each point's
    /// coordinates and confidence interleaved, as its component's format says.
    fn body_v0(
        &mut self,
        formats: &[PointFormat],
    ) -> Result<(f32, usize, Vec<Vec<Landmark>>), PoseError> {
        let fps = self.u16("fps")? as f32;
        let frames_at = self.at;
        let frames = self.u16("frame count")? as usize;
        // A frame takes at least its 2-byte person count.
        if 2 * frames > self.left() {
            return Err(self.bad(frames_at, format!("{frames} frames do not fit the file")));
        }
        check_landmarks(self, frames_at, frames, formats.len())?;
        let fps = if fps > 0.0 { fps } else { 24.0 };
        let person_bytes = 2 + formats.iter().map(|f| 4 * (f.dims() + 1)).sum::<usize>();
        let missing = Landmark {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            confidence: 0.0,
        };
        let mut out = Vec::with_capacity(frames);
        let mut most = 0;
        for _ in 0..frames {
            let people_at = self.at;
            let people = self.u16("people count")? as usize;
            most = most.max(people);
            if people * person_bytes > self.left() {
                return Err(self.bad(people_at, format!("{people} people do not fit the file")));
            }
            let mut frame = vec![missing; formats.len()];
            for person in 0..people {
                let _id = self.i16("person id")?;
                for (slot, format) in frame.iter_mut().zip(formats) {
                    let x = self.f32("x")?;
                    let y = self.f32("y")?;
                    let z = if format.dims() > 2 {
                        self.f32("z")?
                    } else {
                        0.0
                    };
                    let confidence = self.f32("confidence")?;
                    if person == 0 {
                        *slot = Landmark {
                            x,
                            y,
                            z,
                            confidence,
                        };
                    }
                }
            }
            out.push(frame);
        }
        if self.left() != 0 {
            return Err(self.bad(
                self.at,
                format!("{} bytes after the last frame", self.left()),
            ));
        }
        Ok((fps, most, out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shared(rel: &str) -> Option<PathBuf> {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../shared/data/pose")
            .join(rel);
        if p.exists() {
            Some(p)
        } else {
            println!("skipped: {} not found", p.display());
            None
        }
    }

    /// A small v0.2 file: one XYZC component of two points and one XYC component of one point,
    /// `frames` frames of one person.
    fn tiny_v02(frames: u32) -> Vec<u8> {
        let mut b = Vec::new();
        let s = |b: &mut Vec<u8>, t: &str| {
            b.extend((t.len() as u16).to_le_bytes());
            b.extend(t.as_bytes());
        };
        b.extend(0.2f32.to_le_bytes());
        for v in [640u16, 480, 0, 2] {
            b.extend(v.to_le_bytes());
        }
        s(&mut b, "BODY");
        s(&mut b, "XYZC");
        for v in [2u16, 1, 0] {
            b.extend(v.to_le_bytes());
        }
        s(&mut b, "A");
        s(&mut b, "B");
        b.extend(0u16.to_le_bytes());
        b.extend(1u16.to_le_bytes());
        s(&mut b, "FLAT");
        s(&mut b, "XYC");
        for v in [1u16, 0, 1] {
            b.extend(v.to_le_bytes());
        }
        s(&mut b, "C");
        for v in [255u16, 0, 0] {
            b.extend(v.to_le_bytes());
        }
        b.extend(25.0f32.to_le_bytes());
        b.extend(frames.to_le_bytes());
        b.extend(1u16.to_le_bytes());
        for f in 0..frames {
            for p in 0..3 {
                for d in 0..3 {
                    b.extend((100.0 * f as f32 + 10.0 * p as f32 + d as f32).to_le_bytes());
                }
            }
        }
        for f in 0..frames {
            for p in 0..3 {
                b.extend(if f == 1 && p == 2 { 0.0f32 } else { 0.9 }.to_le_bytes());
            }
        }
        b
    }

    #[test]
    fn reads_a_small_v02_file_point_for_point() {
        let pose = PoseFile::parse(&tiny_v02(3), Path::new("tiny.pose")).unwrap();
        assert_eq!(pose.components.len(), 2);
        assert_eq!(pose.components[1].first_point, 2);
        assert_eq!(pose.components[1].format, PointFormat::Xyc);
        assert_eq!(pose.components[0].limbs, vec![(0, 1)]);
        assert_eq!(pose.components[1].colors, vec![[255, 0, 0]]);
        assert_eq!(pose.fps, 25.0);
        assert_eq!(pose.frame_count(), 3);
        assert_eq!(pose.point_index("FLAT", "C"), Some(2));
        let l = pose.frames[2][1];
        assert_eq!((l.x, l.y, l.z), (210.0, 211.0, 212.0));
        assert!(pose.frames[2][2].present());
        assert!(!pose.frames[1][2].present());
    }

    #[test]
    fn every_truncation_and_a_wrong_frame_count_are_errors_with_an_offset() {
        let good = tiny_v02(3);
        for n in 0..good.len() {
            match PoseFile::parse(&good[..n], Path::new("cut.pose")) {
                Err(PoseError::Malformed { path, offset, .. }) => {
                    assert_eq!(path, Path::new("cut.pose"));
                    assert!(offset <= n, "offset {offset} past the end {n}");
                }
                // Cutting whole frames off the end leaves a file whose count disagrees.
                other => panic!("{n} bytes: {other:?}"),
            }
        }
        let mut wrong = good.clone();
        let at = wrong.len() - 3 * 4 * 4 * 3 - 6;
        wrong[at..at + 4].copy_from_slice(&7u32.to_le_bytes());
        let e = PoseFile::parse(&wrong, Path::new("w.pose")).unwrap_err();
        assert!(e.to_string().contains("frame count 7"), "{e}");
    }

    #[test]
    fn absurd_counts_are_refused_before_allocating() {
        let mut b = tiny_v02(1);
        // The first component's point count (after version, 4 × u16, "BODY", "XYZC").
        let at = 4 + 8 + 6 + 6;
        b[at..at + 2].copy_from_slice(&u16::MAX.to_le_bytes());
        let e = PoseFile::parse(&b, Path::new("big.pose")).unwrap_err();
        assert!(e.to_string().contains("byte"), "{e}");
        let mut b = tiny_v02(1);
        b[0..4].copy_from_slice(&7.5f32.to_le_bytes());
        assert!(PoseFile::parse(&b, Path::new("v.pose"))
            .unwrap_err()
            .to_string()
            .contains("version"));
    }

    #[test]
    fn a_component_name_given_twice_is_an_error() {
        // tiny_v02 names its components BODY and FLAT: make both BODY.
        let mut b = tiny_v02(1);
        let at = b.windows(4).position(|w| w == b"FLAT").unwrap();
        b[at..at + 4].copy_from_slice(b"BODY");
        let e = PoseFile::parse(&b, Path::new("twice.pose")).unwrap_err();
        assert!(e.to_string().contains("\"BODY\" appears twice"), "{e}");
    }

    #[test]
    fn frames_without_people_cannot_claim_gigabytes() {
        // v0.0 (OpenPose): 4096 points and 65,535 frames with nobody in them take 140 KB of
        // file but would be 4 GiB of missing landmarks.
        let v0 = |frames: u16| {
            let mut b = Vec::new();
            let s = |b: &mut Vec<u8>, t: &str| {
                b.extend((t.len() as u16).to_le_bytes());
                b.extend(t.as_bytes());
            };
            b.extend(0.0f32.to_le_bytes());
            for v in [640u16, 480, 0, 1] {
                b.extend(v.to_le_bytes());
            }
            s(&mut b, "pose_keypoints_2d");
            s(&mut b, "XYC");
            for v in [4096u16, 0, 0] {
                b.extend(v.to_le_bytes());
            }
            for _ in 0..4096 {
                s(&mut b, "");
            }
            b.extend(25u16.to_le_bytes());
            b.extend(frames.to_le_bytes());
            b.extend(vec![0u8; 2 * frames as usize]);
            b
        };
        let e = PoseFile::parse(&v0(u16::MAX), Path::new("empty.pose"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("landmarks") && e.contains("65535 frames"), "{e}");
        let few = PoseFile::parse(&v0(100), Path::new("empty.pose")).unwrap();
        assert_eq!(few.frame_count(), 100);
        assert!(few.frames.iter().flatten().all(|l| !l.present()));
    }

    #[test]
    fn reads_every_shared_sample() {
        let Some(dir) = shared("") else { return };
        let mut seen = 0;
        for sub in ["pose-format", "dummy-lexicon"] {
            let mut files: Vec<_> = std::fs::read_dir(dir.join(sub))
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|e| e == "pose"))
                .collect();
            files.sort();
            for path in files {
                let pose = PoseFile::read(&path).unwrap_or_else(|e| panic!("{e}"));
                assert!(pose.frame_count() > 0, "{}", path.display());
                let name = path.file_name().unwrap().to_string_lossy();
                if name == "openpose.pose" {
                    assert!((pose.version - 0.0).abs() < 1e-6);
                    assert_eq!(pose.components[0].name, "pose_keypoints_2d");
                    assert_eq!(pose.components[0].points.len(), 25);
                } else {
                    // A MediaPipe hand (either) is present on some frames, in pixels inside
                    // the picture.
                    let wrists = ["RIGHT_HAND_LANDMARKS", "LEFT_HAND_LANDMARKS"]
                        .map(|c| pose.point_index(c, "WRIST").expect("both hands"));
                    let present: Vec<_> = pose
                        .frames
                        .iter()
                        .flat_map(|f| wrists.map(|w| f[w]))
                        .filter(|l| l.present())
                        .collect();
                    assert!(!present.is_empty(), "{name}: no hand");
                    for l in present {
                        assert!(
                            l.x > -0.5 * pose.width as f32 && l.x < 1.5 * pose.width as f32,
                            "{name}: {l:?}"
                        );
                    }
                }
                seen += 1;
            }
        }
        assert_eq!(seen, 13);
    }

    #[test]
    fn points_are_found_by_component_and_name() {
        let pose = PoseFile::parse(&tiny_v02(2), Path::new("tiny.pose")).unwrap();
        assert_eq!(pose.point_indices("BODY", ["B", "A"]), Some([1, 0]));
        assert_eq!(pose.point_indices("FLAT", ["C"]), Some([2]));
        assert_eq!(pose.point_indices("BODY", ["A", "C"]), None, "C is FLAT's");
        assert_eq!(pose.point_indices("NONE", ["A"]), None);
        assert_eq!(pose.component_points::<2>("BODY"), Some([0, 1]));
        assert_eq!(pose.component_points::<3>("BODY"), None);
        assert_eq!(
            pose.layout(),
            None,
            "neither MediaPipe's nor OpenPose's names"
        );
    }

    /// Every byte of a small file set to each of a few values, and every truncation: the reader
    /// answers with a file or an error naming the file, and never panics.
    #[test]
    fn corrupted_bytes_never_panic() {
        let good = tiny_v02(3);
        for at in 0..good.len() {
            for v in [0u8, 1, 0x7f, 0x80, 0xff] {
                let mut b = good.clone();
                b[at] = v;
                if let Err(e) = PoseFile::parse(&b, Path::new("c.pose")) {
                    assert!(e.to_string().starts_with("c.pose: byte "), "{e}");
                }
            }
        }
    }

    #[test]
    fn the_shared_samples_have_the_solvers_components() {
        let Some(dir) = shared("") else { return };
        let mediapipe = PoseFile::read(&dir.join("pose-format/mediapipe.pose")).unwrap();
        assert_eq!(mediapipe.layout(), Some(Layout::MediaPipe));
        assert!(mediapipe
            .point_indices(mediapipe::BODY, mediapipe::ARM_POINTS)
            .is_some());
        assert!(mediapipe
            .point_indices(mediapipe::RIGHT_HAND, mediapipe::HAND_POINTS)
            .is_some());
        // v0.1 reduced holistic: no world landmarks, no head points in the body.
        assert!(mediapipe.component(mediapipe::BODY_WORLD).is_none());
        assert!(mediapipe
            .point_indices(mediapipe::BODY, mediapipe::HEAD_POINTS)
            .is_none());
        let full = PoseFile::read(&dir.join("pose-format/viewer-example.pose")).unwrap();
        assert!(full
            .point_indices(mediapipe::BODY_WORLD, mediapipe::ARM_POINTS)
            .is_some());
        assert!(full
            .point_indices(mediapipe::BODY, mediapipe::HEAD_POINTS)
            .is_some());
        let openpose = PoseFile::read(&dir.join("pose-format/openpose.pose")).unwrap();
        assert_eq!(openpose.layout(), Some(Layout::OpenPose));
        assert!(openpose
            .point_indices(openpose::BODY, openpose::ARM_POINTS)
            .is_some());
        assert!(openpose
            .component_points::<21>(openpose::LEFT_HAND)
            .is_some());
    }

    #[test]
    fn v01_frame_count_comes_from_the_bytes() {
        let Some(path) = shared("pose-format/mediapipe_long.pose") else {
            return;
        };
        let pose = PoseFile::read(&path).unwrap();
        assert_eq!(pose.frame_count(), 278);
        assert_eq!(pose.fps, 24.0);
        assert_eq!(pose.components.len(), 4);
        assert_eq!(pose.components[0].points.len(), 8);
    }
}
