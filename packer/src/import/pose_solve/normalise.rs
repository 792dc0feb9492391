//! The solver's first job: a `.pose` file's landmarks in the signer's **front view**, in
//! shoulder widths.
//!
//! Per frame: the origin is the midpoint of the shoulders, X runs from the right shoulder to the
//! left (the signer's left: +X, as on the avatar), Y is up (perpendicular to X in the picture,
//! toward the head, so a video recorded sideways is read upright), Z points out of the picture
//! toward the camera. The unit is the clip's median shoulder distance in the picture (one unit
//! for the whole clip, so a turn of the torso does not inflate the arms). Z is MediaPipe's, as
//! far as the file has it (× the width, as pose-format's X), relative to the shoulders for the
//! arms and to the wrist for each hand; [`super::depth`] decides whether to trust it.

use glam::{DVec2, DVec3};

use super::SolveError;
use crate::import::pose::{mediapipe, openpose, Landmark, Layout, PoseFile};

/// Arm points of [`Signer::arms`], in this order: shoulders, elbows, wrists; left then right.
pub const LEFT_SHOULDER: usize = 0;
pub const RIGHT_SHOULDER: usize = 1;
/// Index of side `s`'s (0 left, 1 right) shoulder, elbow, wrist in [`Signer::arms`].
pub fn shoulder(s: usize) -> usize {
    s
}
pub fn elbow(s: usize) -> usize {
    2 + s
}
pub fn wrist(s: usize) -> usize {
    4 + s
}

/// Face-mesh points the solver uses (MediaPipe face mesh indices, present in the full 468/478
/// mesh and in sign.mt's reduced 128-point set), in [`Signer::face`] order.
pub const FACE_POINTS: [&str; 24] = [
    "10",  // top of the forehead
    "152", // chin
    "234", // right side of the face (at the eyes)
    "454", // left side
    "33",  // right eye, outer corner
    "133", // right eye, inner corner
    "263", // left eye, outer corner
    "362", // left eye, inner corner
    "159", // right upper eyelid
    "145", // right lower eyelid
    "386", // left upper eyelid
    "374", // left lower eyelid
    "13",  // upper lip, inner
    "14",  // lower lip, inner
    "0",   // upper lip, outer
    "17",  // lower lip, outer
    "61",  // right mouth corner
    "291", // left mouth corner
    "70",  // right brow, outer
    "105", // right brow, middle
    "107", // right brow, inner
    "300", // left brow, outer
    "334", // left brow, middle
    "336", // left brow, inner
];

/// Index into [`FACE_POINTS`] by mesh index name.
pub fn face_point(name: &str) -> usize {
    FACE_POINTS
        .iter()
        .position(|p| *p == name)
        .expect("a face point the solver lists")
}

/// The confidence from which a point counts as seen rather than guessed.
pub const SEEN: f32 = 0.5;

/// One part's points over the clip.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    /// `[frame][point]`, in the front view (shoulder widths).
    pub points: Vec<Vec<DVec3>>,
    /// `[frame]`: the source has the part on this frame (otherwise its points are zero until
    /// [`super::smooth::fill`] fills them).
    pub present: Vec<bool>,
    /// The file gives a Z for these points (whether it is usable is [`super::depth`]'s call).
    pub has_z: bool,
}

impl Track {
    fn new(frames: usize, points: usize, has_z: bool) -> Track {
        Track {
            points: vec![vec![DVec3::ZERO; points]; frames],
            present: vec![false; frames],
            has_z,
        }
    }

    /// Frames the source has the part on.
    pub fn present_frames(&self) -> usize {
        self.present.iter().filter(|&&p| p).count()
    }
}

/// The signer of one clip in the front view.
#[derive(Clone, Debug, PartialEq)]
pub struct Signer {
    pub fps: f64,
    pub frames: usize,
    /// Shoulders, elbows, wrists ([`shoulder`], [`elbow`], [`wrist`]); Z relative to the
    /// shoulders' midpoint.
    pub arms: Track,
    /// `[frame][point]` of [`Signer::arms`]: the point is in the picture and the model saw it
    /// (confidence, MediaPipe's visibility, at least [`SEEN`]); elsewhere it is the model's
    /// guess (a hand below the picture, say).
    pub arms_seen: Vec<[bool; 6]>,
    /// The body model's Z of the arms from MediaPipe's world landmarks (metres, rescaled to the
    /// front view's unit), where the file has usable ones.
    pub arms_world_z: Option<Vec<[f64; 6]>>,
    /// With the world landmarks: the median 3-D length of each bone in them, `[left, right]` ×
    /// `[upper arm, forearm]`, in the front view's unit.
    pub arms_world_lengths: Option<[[f64; 2]; 2]>,
    /// `[left, right]`: 21 points in MediaPipe's order, Z relative to the hand's wrist
    /// (after [`super::smooth`], every point relative to the hand's wrist).
    pub hands: [Option<Track>; 2],
    /// `[left, right]`, per frame: the hand model's wrist less the body model's, in the picture
    /// (filled and faded in and out by [`super::smooth`]; zero before it runs). The hand model's
    /// wrist is the precise one, and the fingers hang from it.
    pub hand_wrist_offset: [Vec<DVec3>; 2],
    /// [`FACE_POINTS`] (MediaPipe files with a face mesh).
    pub face: Option<Track>,
    /// Nose, eyes, ears from the body model (the head where no face mesh is given).
    pub head: Option<Track>,
    /// The unit: the clip's median shoulder distance in the picture, pixels.
    pub unit_px: f64,
    /// The side (0 left, 1 right) whose wrist no frame has (confidence 0: out of the picture,
    /// or not in the file): that arm hangs at rest and its hand relaxes for the whole clip; its points in
    /// [`Signer::arms`] are a resting arm's ([`RESTING_ELBOW`], [`RESTING_WRIST`]), never seen.
    pub unseen_arm: Option<usize>,
}

/// Where a resting arm's elbow and wrist are, from its shoulder, in the front view's unit (the
/// shoulder width; X toward the signer's left, Y up, Z toward the camera), for the side `s`
/// (0 left, 1 right): the upper arm (about 0.8 shoulder widths) hanging down and a little out
/// and forward, the forearm (about 0.7) a little further forward, as the generator's idle pose.
pub const RESTING_ELBOW: [f64; 3] = [0.1, -0.78, 0.1];
pub const RESTING_WRIST: [f64; 3] = [0.12, -1.45, 0.3];

fn resting(point: [f64; 3], s: usize) -> DVec3 {
    let out = if s == 0 { 1.0 } else { -1.0 };
    DVec3::new(point[0] * out, point[1], point[2])
}

/// The front view of one frame: origin, axes and unit in picture coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrontView {
    pub origin: DVec2,
    /// Right shoulder → left shoulder, unit length (pixels, Y down).
    pub x_axis: DVec2,
    pub unit_px: f64,
}

impl FrontView {
    pub fn new(left_shoulder: DVec2, right_shoulder: DVec2, unit_px: f64) -> Option<FrontView> {
        let x_axis = (left_shoulder - right_shoulder).try_normalize()?;
        Some(FrontView {
            origin: (left_shoulder + right_shoulder) * 0.5,
            x_axis,
            unit_px,
        })
    }

    /// A picture point (pixels, Y down, Z away from the camera in pixels) in the front view.
    pub fn map(&self, x: f64, y: f64, z_px: f64) -> DVec3 {
        let d = DVec2::new(x, y) - self.origin;
        // Up: X turned a quarter toward the head (the picture's Y points down).
        let up = DVec2::new(self.x_axis.y, -self.x_axis.x);
        DVec3::new(d.dot(self.x_axis), d.dot(up), -z_px) / self.unit_px
    }
}

/// The median of `v` (which it sorts); 0 when empty.
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

struct Indices {
    arms: [usize; 6],
    world: Option<[usize; 6]>,
    hands: [Option<[usize; 21]>; 2],
    face: Option<[usize; 24]>,
    head: Option<[usize; 5]>,
    z_scale: Option<f64>,
}

fn indices(pose: &PoseFile, path: &std::path::Path) -> Result<Indices, SolveError> {
    let layout = pose.layout().ok_or_else(|| SolveError::Layout {
        path: path.to_path_buf(),
        what: format!(
            "no {:?} (MediaPipe Holistic) or {:?} (OpenPose) component; the file has {}",
            mediapipe::BODY,
            openpose::BODY,
            pose.components
                .iter()
                .map(|c| format!("{:?}", c.name))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    })?;
    let missing = |what: &str| SolveError::Layout {
        path: path.to_path_buf(),
        what: format!("the body component lacks {what}"),
    };
    Ok(match layout {
        Layout::MediaPipe => Indices {
            arms: pose
                .point_indices(mediapipe::BODY, mediapipe::ARM_POINTS)
                .ok_or_else(|| missing("shoulders, elbows or wrists"))?,
            world: pose.point_indices(mediapipe::BODY_WORLD, mediapipe::ARM_POINTS),
            hands: [
                pose.point_indices(mediapipe::LEFT_HAND, mediapipe::HAND_POINTS),
                pose.point_indices(mediapipe::RIGHT_HAND, mediapipe::HAND_POINTS),
            ],
            face: pose.point_indices(mediapipe::FACE, FACE_POINTS),
            head: pose.point_indices(mediapipe::BODY, mediapipe::HEAD_POINTS),
            // MediaPipe's Z is in units of the picture's width, as X was before pose-format
            // multiplied it by the width.
            z_scale: Some(pose.width as f64),
        },
        Layout::OpenPose => Indices {
            arms: pose
                .point_indices(openpose::BODY, openpose::ARM_POINTS)
                .ok_or_else(|| missing("shoulders, elbows or wrists"))?,
            world: None,
            hands: [
                pose.component_points(openpose::LEFT_HAND),
                pose.component_points(openpose::RIGHT_HAND),
            ],
            face: None,
            head: pose.point_indices(openpose::BODY, openpose::HEAD_POINTS),
            z_scale: None,
        },
    })
}

/// Reads the file's landmarks into the front view.
pub fn normalise(pose: &PoseFile, path: &std::path::Path) -> Result<Signer, SolveError> {
    let ix = indices(pose, path)?;
    let frames = pose.frame_count();
    let xy = |l: &Landmark| DVec2::new(l.x as f64, l.y as f64);
    let shoulders = |f: usize| {
        let (l, r) = (
            pose.frames[f][ix.arms[LEFT_SHOULDER]],
            pose.frames[f][ix.arms[RIGHT_SHOULDER]],
        );
        (l.present() && r.present() && xy(&l) != xy(&r)).then(|| (xy(&l), xy(&r)))
    };
    // An arm whose wrist no frame has (confidence 0 throughout: out of the picture in most
    // one-handed recordings, or not in the file) rests.
    let wrist_ever = |s: usize| (0..frames).any(|f| pose.frames[f][ix.arms[wrist(s)]].present());
    let unseen_arm = match (wrist_ever(0), wrist_ever(1)) {
        (true, true) => None,
        (false, true) => Some(0),
        (true, false) => Some(1),
        (false, false) => {
            return Err(SolveError::Layout {
                path: path.to_path_buf(),
                what: "neither wrist is seen in any frame (both out of the picture or not in \
                       the file): nothing is signed"
                    .into(),
            })
        }
    };
    let mut widths: Vec<f64> = (0..frames)
        .filter_map(shoulders)
        .map(|(l, r)| l.distance(r))
        .collect();
    if widths.is_empty() {
        return Err(SolveError::Layout {
            path: path.to_path_buf(),
            what: "no frame shows both shoulders".into(),
        });
    }
    let unit_px = median(&mut widths);
    let z_px = |l: &Landmark| ix.z_scale.map_or(0.0, |s| l.z as f64 * s);
    let has_z = ix.z_scale.is_some();
    let mut arms = Track::new(frames, 6, has_z);
    let mut arms_seen = vec![[false; 6]; frames];
    let (w, h) = (pose.width as f32, pose.height as f32);
    let in_picture = |l: &Landmark| (0.0..=w).contains(&l.x) && (0.0..=h).contains(&l.y);
    let mut hands = ix.hands.map(|h| h.map(|_| Track::new(frames, 21, has_z)));
    let mut face = ix
        .face
        .map(|_| Track::new(frames, FACE_POINTS.len(), has_z));
    let mut head = ix.head.map(|_| Track::new(frames, 5, has_z));
    let world_scale = ix.world.and_then(|w| world_scale(pose, &ix.arms, &w));
    let mut world_z = world_scale.map(|_| vec![[0.0; 6]; frames]);
    let mut world_lengths: [[Vec<f64>; 2]; 2] = Default::default();
    for f in 0..frames {
        let Some((l, r)) = shoulders(f) else { continue };
        let view = FrontView::new(l, r, unit_px).expect("distinct shoulders");
        let row = &pose.frames[f];
        let map = |l: &Landmark, z0: f64| view.map(l.x as f64, l.y as f64, z_px(l) - z0);
        let shoulder_z = 0.5 * (z_px(&row[ix.arms[0]]) + z_px(&row[ix.arms[1]]));
        let arm = ix.arms.map(|i| row[i]);
        arms_seen[f] = arm.map(|l| l.present() && l.confidence >= SEEN && in_picture(&l));
        match unseen_arm {
            None if arm.iter().all(Landmark::present) => {
                arms.points[f] = arm.iter().map(|l| map(l, shoulder_z)).collect();
                arms.present[f] = true;
            }
            Some(u) => {
                let seen = 1 - u;
                let needed = [shoulder(0), shoulder(1), elbow(seen), wrist(seen)];
                if needed.iter().all(|&k| arm[k].present()) {
                    let mut pts: Vec<DVec3> = arm.iter().map(|l| map(l, shoulder_z)).collect();
                    pts[elbow(u)] = pts[shoulder(u)] + resting(RESTING_ELBOW, u);
                    pts[wrist(u)] = pts[shoulder(u)] + resting(RESTING_WRIST, u);
                    arms.points[f] = pts;
                    arms.present[f] = true;
                }
                arms_seen[f][elbow(u)] = false;
                arms_seen[f][wrist(u)] = false;
            }
            None => {}
        }
        if let (Some(w), Some(scale), Some(out)) = (ix.world, world_scale, world_z.as_mut()) {
            let z = w.map(|i| row[i].z as f64);
            let mid = 0.5 * (z[0] + z[1]);
            // Metres → the front view's unit; MediaPipe's Z grows away from the camera.
            out[f] = z.map(|z| -(z - mid) * scale / unit_px);
            let (pw, ph) = (pose.width as f64, pose.height as f64);
            let metres = |i: usize| {
                let l = row[w[i]];
                DVec3::new(l.x as f64 / pw, l.y as f64 / ph, l.z as f64)
            };
            if w.iter().all(|&i| row[i].present()) {
                for (side, lengths) in world_lengths.iter_mut().enumerate() {
                    let chain = [shoulder(side), elbow(side), wrist(side)];
                    for k in 0..2 {
                        let d = metres(chain[k]).distance(metres(chain[k + 1]));
                        lengths[k].push(d * scale / unit_px);
                    }
                }
            }
        }
        for (side, track) in hands.iter_mut().enumerate() {
            let (Some(track), Some(h)) = (track.as_mut(), ix.hands[side]) else {
                continue;
            };
            let pts = h.map(|i| row[i]);
            if pts.iter().all(Landmark::present) {
                let z0 = z_px(&pts[0]);
                track.points[f] = pts.iter().map(|l| map(l, z0)).collect();
                track.present[f] = true;
            }
        }
        for (track, idx) in [
            (face.as_mut(), ix.face.map(|a| a.to_vec())),
            (head.as_mut(), ix.head.map(|a| a.to_vec())),
        ] {
            let (Some(track), Some(idx)) = (track, idx) else {
                continue;
            };
            let pts: Vec<Landmark> = idx.iter().map(|&i| row[i]).collect();
            if pts.iter().all(Landmark::present) {
                let z0 = pts.iter().map(z_px).sum::<f64>() / pts.len() as f64;
                track.points[f] = pts.iter().map(|l| map(l, z0)).collect();
                track.present[f] = true;
            }
        }
    }
    if arms.present_frames() == 0 {
        return Err(SolveError::Layout {
            path: path.to_path_buf(),
            what: match unseen_arm {
                None => "no frame shows both arms (shoulders, elbows and wrists)".into(),
                Some(u) => format!(
                    "no frame shows the shoulders and the {} arm (elbow and wrist)",
                    if u == 0 { "right" } else { "left" }
                ),
            },
        });
    }
    let keep = |t: Option<Track>| t.filter(|t| t.present_frames() > 0);
    if let Some(u) = unseen_arm {
        // The hand of an arm at rest relaxes: whatever the hand model guessed is not used.
        hands[u] = None;
    }
    let [left, right] = hands;
    Ok(Signer {
        fps: pose.fps as f64,
        frames,
        arms,
        arms_seen,
        arms_world_lengths: world_z
            .as_ref()
            .map(|_| world_lengths.map(|side| side.map(|mut l| median(&mut l)))),
        arms_world_z: world_z,
        hands: [keep(left), keep(right)],
        hand_wrist_offset: [vec![DVec3::ZERO; frames], vec![DVec3::ZERO; frames]],
        face: keep(face),
        head: keep(head),
        unit_px,
        unseen_arm,
    })
}

/// Pixels per metre of MediaPipe's world landmarks, from the shoulders (the writer multiplied
/// their X by the width and Y by the height: divided back here), when they look like a person's
/// (a median shoulder width of 20–60 cm).
fn world_scale(pose: &PoseFile, arms: &[usize; 6], world: &[usize; 6]) -> Option<f64> {
    let (w, h) = (pose.width as f64, pose.height as f64);
    if w <= 0.0 || h <= 0.0 {
        return None;
    }
    let mut metres = Vec::new();
    let mut ratios = Vec::new();
    for row in &pose.frames {
        let (l, r) = (row[world[0]], row[world[1]]);
        let (pl, pr) = (row[arms[0]], row[arms[1]]);
        if !(l.present() && r.present() && pl.present() && pr.present()) {
            continue;
        }
        let m = |l: Landmark| DVec3::new(l.x as f64 / w, l.y as f64 / h, l.z as f64);
        let d3 = m(l).distance(m(r));
        let d2 = m(l).truncate().distance(m(r).truncate());
        let px =
            DVec2::new(pl.x as f64, pl.y as f64).distance(DVec2::new(pr.x as f64, pr.y as f64));
        metres.push(d3);
        if d2 > 1e-3 {
            ratios.push(px / d2);
        }
    }
    let width_m = median(&mut metres);
    ((0.2..=0.6).contains(&width_m) && !ratios.is_empty()).then(|| median(&mut ratios))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_front_view_is_upright_for_any_roll_of_the_picture() {
        // Shoulders level: X is the picture's X, Y its -Y.
        let v = FrontView::new(DVec2::new(300.0, 200.0), DVec2::new(100.0, 200.0), 200.0).unwrap();
        let head = v.map(200.0, 100.0, -50.0);
        assert!(
            (head - DVec3::new(0.0, 0.5, 0.25)).length() < 1e-12,
            "{head}"
        );
        // The same signer filmed with the camera rolled a quarter turn (the left shoulder now
        // above the right in the picture): the head still comes out up.
        let v = FrontView::new(DVec2::new(200.0, 100.0), DVec2::new(200.0, 300.0), 200.0).unwrap();
        let head = v.map(100.0, 200.0, 0.0);
        assert!(
            (head - DVec3::new(0.0, 0.5, 0.0)).length() < 1e-12,
            "{head}"
        );
        assert!(FrontView::new(DVec2::ONE, DVec2::ONE, 1.0).is_none());
    }
}
