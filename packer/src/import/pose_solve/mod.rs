//! Landmarks of a real signer (a `.pose` file) → motion of the avatar's rig.
//!
//! One job per module, run in this order by [`solve`]:
//! [`normalise`] (the signer's front view in shoulder widths) → [`depth`] (Z where the file's
//! can be trusted, else from bone lengths) → [`smooth`] (missing frames filled, jitter removed
//! without lag) → the solve proper on the generator's [`Rig`], within its joint limits:
//! [`head`] (the head's turn), [`arms`] (wrists placed relative to the body, or to the face near
//! it; elbows turned to the signer's), [`hands`] (the wrist's orientation from the palm, the 15
//! finger joints). [`face`] reads brows, blinks and the jaw as the clip's face track.
//! [`front_view`] measures the result against the source.

pub mod arms;
pub mod avatar;
pub mod depth;
pub mod face;
pub mod front_view;
pub mod hands;
pub mod head;
pub mod normalise;
pub mod smooth;

use std::path::{Path, PathBuf};

use glam::DQuat;

use crate::generate::body::CONTACT_ALLOWANCE_M;
use crate::generate::{Rig, Side};
use crate::import::pose::PoseFile;
use crate::source::SourceClip;
use arms::{arm_targets, face_contact_shift, ArmSolver};
use avatar::AvatarBody;
use depth::DepthReport;
use hands::HandSolver;
use normalise::Signer;

#[derive(Debug, thiserror::Error)]
pub enum SolveError {
    #[error("{path}: {what}")]
    Layout { path: PathBuf, what: String },
    #[error("{path}: frame {frame}: the solve gave a non-finite rotation")]
    NotFinite { path: PathBuf, frame: usize },
}

/// Rounds of moving a hand out of the body before the solve settles for what it has.
const BODY_ROUNDS: usize = 4;

/// The deepest of the hand's points (finger joints, fingertips, palm centre) in the avatar's
/// body, and the way out there.
fn deepest_hand_point(
    rig: &Rig,
    avatar: &AvatarBody,
    side: Side,
    local: &[DQuat],
) -> (f64, glam::DVec3) {
    let world = rig.fk(local);
    let arm = rig.arm(side);
    arm.fingers
        .iter()
        .flatten()
        .map(|&j| world[j].1)
        .chain((0..5).map(|f| rig.tip_in(&world, side, f)))
        .chain(std::iter::once(rig.palm_centre(&world, side)))
        .map(|p| avatar.deepest(p))
        .fold(
            (f64::MIN, glam::DVec3::Z),
            |a, b| if b.0 > a.0 { b } else { a },
        )
}

/// A solved clip, with what is needed to judge it.
#[derive(Clone, Debug)]
pub struct Solved {
    pub clip: SourceClip,
    /// The source as read (front view, before depth and smoothing): what errors are measured
    /// against.
    pub source: Signer,
    pub depth: DepthReport,
    /// Frames on which each hand (`[left, right]`) was filled rather than seen.
    pub filled_hand_frames: [usize; 2],
    /// The clip against the source in the front view.
    pub errors: front_view::FrontViewErrors,
}

impl Solved {
    /// One line for progress: what was seen, how depth was found, the errors.
    pub fn summary(&self) -> String {
        let frames = self.source.frames;
        let hands: Vec<String> = [("left", 0), ("right", 1)]
            .iter()
            .map(|&(name, s)| match &self.source.hands[s] {
                Some(h) => format!("{name} hand on {}/{frames}", h.present_frames()),
                None => format!("no {name} hand"),
            })
            .collect();
        let method = |m: Option<depth::DepthMethod>| match m {
            Some(depth::DepthMethod::Measured) => "Z",
            Some(depth::DepthMethod::World) => "world Z",
            Some(depth::DepthMethod::BoneLengthsSignedByZ) => "bone lengths (sign from Z)",
            Some(depth::DepthMethod::BoneLengths) => "bone lengths",
            None => "-",
        };
        let (w, e, f) = self.errors.medians();
        let unseen = match self.source.unseen_arm {
            Some(0) => "; the left arm is never seen: it rests",
            Some(_) => "; the right arm is never seen: it rests",
            None => "",
        };
        format!(
            "{frames} frames at {:.2} fps, {}{unseen}; depth: arms {}, hands {} / {}; against the \
             source (front view, median): wrist {w:.3}, elbow {e:.3} shoulder widths, fingers {f:.1}°",
            self.source.fps,
            hands.join(", "),
            method(Some(self.depth.arms)),
            method(self.depth.hands[0]),
            method(self.depth.hands[1]),
        )
    }
}

/// Solves a `.pose` file onto the rig: one clip frame per source frame, at the source's rate.
pub fn solve(pose: &PoseFile, path: &Path, rig: &Rig) -> Result<Solved, SolveError> {
    let source = normalise::normalise(pose, path)?;
    let mut signer = source.clone();
    let depth = depth::recover_depth(&mut signer);
    smooth::fill_and_smooth(&mut signer);
    let mut clip = solve_signer(&signer, rig, path)?;
    let errors = front_view::measure(&source, rig, &clip);
    // The face from the mesh as read (a blink is three or four frames: the smoothing the hands
    // get would flatten it; [`face`] smooths its weights itself).
    clip.face = source
        .face
        .as_ref()
        .map(|f| face::face_weights(f, source.fps));
    let filled_hand_frames = std::array::from_fn(|s| {
        signer.hands[s]
            .as_ref()
            .map_or(0, |h| h.present.iter().filter(|&&p| !p).count())
    });
    Ok(Solved {
        clip,
        source,
        depth,
        filled_hand_frames,
        errors,
    })
}

/// The solve proper on a signer whose depth is known and whose gaps are filled.
pub fn solve_signer(signer: &Signer, rig: &Rig, path: &Path) -> Result<SourceClip, SolveError> {
    let avatar = AvatarBody::new(rig);
    let sides = [Side::Left, Side::Right];
    let mut arm_solvers = sides.map(|s| ArmSolver::new(rig, &avatar, s));
    let mut hand_solvers = sides.map(|s| HandSolver::new(rig, s));
    let turns = head::head_turns(signer);
    let idle = rig.idle_rotation();
    let mut rotations: Vec<Vec<DQuat>> = Vec::with_capacity(signer.frames);
    for (f, turn) in turns.iter().enumerate() {
        let mut local = rig.rest_rotation.clone();
        head::pose_head(rig, *turn, &mut local);
        for s in 0..2 {
            if signer.unseen_arm == Some(s) {
                // Never seen: the arm hangs beside the body and the hand relaxes, as the
                // generator's idle pose has them.
                let arm = rig.arm(sides[s]);
                for j in [arm.clavicle, arm.upperarm, arm.lowerarm, arm.hand] {
                    local[j] = idle[j];
                }
                hand_solvers[s].rest_fingers(rig, &mut local);
                continue;
            }
            let shift = face_contact_shift(signer, f, s, &avatar, *turn);
            let (mut wrist, elbow) = arm_targets(signer, f, s, &avatar, shift);
            let hand = signer.hands[s].as_ref().map(|h| h.points[f].as_slice());
            // The arm and hand, then, while a finger or the palm is in the body, again with the
            // wrist moved out of it (the deepest point's way out), as the generator does.
            for round in 0..=BODY_ROUNDS {
                arm_solvers[s].solve(rig, &avatar, wrist, elbow, &mut local);
                hand_solvers[s].solve_wrist(rig, hand, &mut local);
                match hand {
                    Some(points) => hand_solvers[s].solve_fingers(rig, points, &mut local),
                    None => hand_solvers[s].rest_fingers(rig, &mut local),
                }
                crate::generate::limits::clamp_arm(rig, &hand_solvers[s].joints, &mut local);
                let (depth, out) = deepest_hand_point(rig, &avatar, sides[s], &local);
                let over = depth - CONTACT_ALLOWANCE_M;
                if over <= 0.0 || round == BODY_ROUNDS {
                    break;
                }
                wrist += out * (over + 2e-3);
            }
        }
        if let Some(prev) = rotations.last() {
            for (q, p) in local.iter_mut().zip(prev) {
                if q.dot(*p) < 0.0 {
                    *q = -*q;
                }
            }
        }
        if local.iter().any(|q| !q.is_finite()) {
            return Err(SolveError::NotFinite {
                path: path.to_path_buf(),
                frame: f,
            });
        }
        rotations.push(local);
    }
    let n = rotations.len();
    Ok(SourceClip {
        frame_time: 1.0 / signer.fps,
        translations: vec![rig.rest_translation.clone(); n],
        rotation_dofs: vec![Vec::new(); n],
        translation_channels: vec![false; rig.parents.len()],
        rotations,
        face: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::test_rig::rig;
    use crate::generate::{HandshapeLibrary, FINGERS};
    use crate::import::pose::{mediapipe, Component, Landmark, PointFormat};
    use glam::DVec3;

    /// What a landmark model would write for `clip` on the avatar, seen from the front by an
    /// orthographic camera 1000 px per metre: shoulders where [`avatar`] says MediaPipe sees
    /// them, elbows, wrists and hand points at the joints (the fingertips past the end joints).
    /// `depth`: Z as MediaPipe writes it (hands relative to the wrist, and world landmarks), or
    /// none at all (flattened, as in preprocessed lexicons).
    pub(crate) fn landmarks_of(rig: &Rig, clip: &SourceClip, depth: bool) -> PoseFile {
        let avatar = AvatarBody::new(rig);
        let width = 1000.0;
        let component = |name: &str, points: &[&str], first: usize| Component {
            name: name.into(),
            format: PointFormat::Xyzc,
            points: points.iter().map(|p| p.to_string()).collect(),
            limbs: Vec::new(),
            colors: Vec::new(),
            first_point: first,
        };
        let mut components = vec![
            component(mediapipe::BODY, &mediapipe::ARM_POINTS, 0),
            component(mediapipe::LEFT_HAND, &mediapipe::HAND_POINTS, 6),
            component(mediapipe::RIGHT_HAND, &mediapipe::HAND_POINTS, 27),
        ];
        if depth {
            components.push(component(mediapipe::BODY_WORLD, &mediapipe::ARM_POINTS, 48));
        }
        let px = |p: DVec3, z0: f64| Landmark {
            x: (500.0 + p.x * width) as f32,
            y: (500.0 - p.y * width) as f32,
            z: if depth { (-(p.z - z0)) as f32 } else { 0.0 },
            confidence: 1.0,
        };
        let frames = clip
            .rotations
            .iter()
            .map(|rot| {
                let w = rig.fk(rot);
                let arm = |s: Side| rig.arm(s);
                let landmark_shoulder = |s: Side| {
                    let j = w[arm(s).upperarm].1;
                    avatar.mid + (j - avatar.mid) * avatar::SHOULDER_LANDMARK_SHARE
                };
                let body = [
                    landmark_shoulder(Side::Left),
                    landmark_shoulder(Side::Right),
                    w[arm(Side::Left).lowerarm].1,
                    w[arm(Side::Right).lowerarm].1,
                    w[arm(Side::Left).hand].1,
                    w[arm(Side::Right).hand].1,
                ];
                let mut row: Vec<Landmark> = body.iter().map(|&p| px(p, 0.0)).collect();
                for side in [Side::Left, Side::Right] {
                    let a = arm(side);
                    let wrist = w[a.hand].1;
                    row.push(px(wrist, wrist.z));
                    for f in 0..FINGERS.len() {
                        for k in 0..3 {
                            row.push(px(w[a.fingers[f][k]].1, wrist.z));
                        }
                        row.push(px(rig.tip_in(&w, side, f), wrist.z));
                    }
                }
                if depth {
                    // Metres from the hips, X and Y multiplied by the picture's size as the
                    // pose-format writer does.
                    row.extend(body.iter().map(|p| Landmark {
                        x: (p.x * width) as f32,
                        y: (-p.y * width) as f32,
                        z: -p.z as f32,
                        confidence: 1.0,
                    }));
                }
                row
            })
            .collect();
        PoseFile {
            version: 0.2,
            width: width as u16,
            height: width as u16,
            depth: 0,
            components,
            fps: (1.0 / clip.frame_time) as f32,
            people: 1,
            frames,
        }
    }

    /// A few default-dictionary signs (one- and two-handed, at the face and in front of the
    /// body, with different handshapes) on the avatar: their own landmarks solve back to them.
    fn generated_signs(rig: &Rig) -> Vec<(String, SourceClip)> {
        let dict = crate::dictionary::Dictionary::load(
            &Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/default.toml"),
        )
        .unwrap();
        let lib = HandshapeLibrary::builtin();
        ["你好", "谢谢", "吃", "朋友", "学习", "A", "5"]
            .iter()
            .map(|&g| {
                let e = dict.entries.iter().find(|e| e.gloss == g).unwrap();
                let (clip, _) = crate::generate::generate_spanned(
                    e.generated.as_ref().unwrap(),
                    rig,
                    &lib,
                    25.0,
                )
                .unwrap();
                (g.to_string(), clip)
            })
            .collect()
    }

    #[test]
    fn generated_signs_come_back_from_their_own_landmarks() {
        let rig = rig();
        for depth in [true, false] {
            let mut all = front_view::FrontViewErrors::default();
            for (gloss, clip) in generated_signs(&rig) {
                let pose = landmarks_of(&rig, &clip, depth);
                let solved = solve(&pose, Path::new(&gloss), &rig).unwrap();
                assert_eq!(solved.clip.frame_count(), clip.frame_count());
                let (w, e, f) = solved.errors.medians();
                println!("{gloss} (Z {depth}): wrist {w:.4}, elbow {e:.4}, fingers {f:.2}°");
                all.extend(&solved.errors);
            }
            let (w, e, f) = all.medians();
            println!("all (Z {depth}): wrist {w:.4}, elbow {e:.4}, fingers {f:.2}°");
            // Measured: with Z wrist 0.001, elbow 0.003, fingers 1.8°; flattened 0.001, 0.020,
            // 1.9° (the elbow's depth then comes from bone lengths).
            let elbow_bound = if depth { 0.01 } else { 0.04 };
            assert!(
                w <= 0.005 && e <= elbow_bound && f <= 4.0,
                "Z {depth}: {w} {e} {f}"
            );
        }
    }

    /// Whatever the landmarks, the solve stays within the generator's joint limits and finite:
    /// the avatar's signs, and the same landmarks with every hand shuffled into nonsense (each
    /// point swapped with another of its hand, frame by frame).
    #[test]
    fn any_landmarks_solve_within_the_joint_limits() {
        let rig = rig();
        for (gloss, clip) in generated_signs(&rig).into_iter().take(3) {
            let mut pose = landmarks_of(&rig, &clip, false);
            for (f, row) in pose.frames.iter_mut().enumerate() {
                for hand in [6usize, 27] {
                    for k in 1..21 {
                        let other = 1 + (k * 7 + f * 3) % 20;
                        row.swap(hand + k, hand + other);
                    }
                }
            }
            let solved = solve(&pose, Path::new(&gloss), &rig).unwrap();
            let bad = front_view::limit_violations(&rig, &solved.clip, 1e-6);
            assert!(bad.is_empty(), "{gloss}: {}", bad.join("\n"));
        }
    }

    /// A clip of one frame (a photograph) solves: one frame out, within the limits.
    #[test]
    fn a_single_frame_solves() {
        let rig = rig();
        let (_, clip) = generated_signs(&rig).remove(0);
        let mut pose = landmarks_of(&rig, &clip, false);
        pose.frames.truncate(1);
        let solved = solve(&pose, Path::new("one"), &rig).unwrap();
        assert_eq!(solved.clip.frame_count(), 1);
        assert!(front_view::limit_violations(&rig, &solved.clip, 1e-6).is_empty());
    }

    /// Hands missing on some frames (the detector lost them) and a frame with no person at all
    /// are filled: one clip frame per source frame, each finite, the hands' gaps counted.
    #[test]
    fn missing_hands_and_frames_are_filled() {
        let rig = rig();
        let (_, clip) = generated_signs(&rig).remove(0);
        let mut pose = landmarks_of(&rig, &clip, true);
        let n = pose.frames.len();
        for (f, row) in pose.frames.iter_mut().enumerate() {
            let gone = |l: &mut Landmark| l.confidence = 0.0;
            if f % 3 == 0 {
                row[27..48].iter_mut().for_each(gone);
            }
            if f < n / 2 {
                row[6..27].iter_mut().for_each(gone);
            }
            if f == n / 3 {
                row.iter_mut().for_each(gone);
            }
        }
        let solved = solve(&pose, Path::new("gaps"), &rig).unwrap();
        assert_eq!(solved.clip.frame_count(), n);
        assert!(front_view::limit_violations(&rig, &solved.clip, 1e-6).is_empty());
        let filled = solved.filled_hand_frames;
        assert_eq!(
            filled[1],
            (0..n).filter(|f| f % 3 == 0 || *f == n / 3).count()
        );
        assert_eq!(filled[0], n / 2 + usize::from(n / 3 >= n / 2));
        // The right hand, filled on every third frame, stays near the avatar's own motion.
        let (w, _, f) = solved.errors.medians();
        assert!(w < 0.01 && f < 6.0, "{w} {f}");
    }
}
