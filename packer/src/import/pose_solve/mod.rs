//! Landmarks of a real signer (a `.pose` file) → motion of the avatar's rig.
//!
//! One job per module, run in this order by [`solve`]:
//! [`normalise`] (the signer's front view in shoulder widths) → [`depth`] (Z where the file's
//! can be trusted, else from bone lengths) → [`smooth`] (missing frames filled, jitter removed
//! without lag) → the solve proper on the generator's [`Rig`], within its joint limits:
//! [`head`] (the head's turn), [`arms`] (wrists placed relative to the body, or to the face near
//! it; elbows turned to the signer's), [`hands`] (the wrist's orientation from the palm, the 15
//! finger joints). [`front_view`] measures the result against the source.

pub mod arms;
pub mod avatar;
pub mod depth;
pub mod front_view;
pub mod hands;
pub mod head;
pub mod normalise;
pub mod smooth;

use std::path::{Path, PathBuf};

use glam::DQuat;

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
        format!(
            "{frames} frames at {:.2} fps, {}; depth: arms {}, hands {} / {}; against the source \
             (front view, median): wrist {w:.3}, elbow {e:.3} shoulder widths, fingers {f:.1}°",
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
    let clip = solve_signer(&signer, rig, path)?;
    let errors = front_view::measure(&source, rig, &clip);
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
    let mut rotations: Vec<Vec<DQuat>> = Vec::with_capacity(signer.frames);
    for (f, turn) in turns.iter().enumerate() {
        let mut local = rig.rest_rotation.clone();
        head::pose_head(rig, *turn, &mut local);
        for s in 0..2 {
            let shift = face_contact_shift(signer, f, s, &avatar, *turn);
            let (wrist, elbow) = arm_targets(signer, f, s, &avatar, shift);
            arm_solvers[s].solve(rig, &avatar, wrist, elbow, &mut local);
            let hand = signer.hands[s].as_ref().map(|h| h.points[f].as_slice());
            hand_solvers[s].solve_wrist(rig, hand, &mut local);
            match hand {
                Some(points) => hand_solvers[s].solve_fingers(rig, points, &mut local),
                None => hand_solvers[s].rest_fingers(rig, &mut local),
            }
            crate::generate::limits::clamp_arm(rig, &hand_solvers[s].joints, &mut local);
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
    })
}
