//! Choosing one quantisation step per track by its effect on the error after forward kinematics.
//!
//! A step is judged where it shows: a shoulder's rotation error is seen at the fingertips. We start
//! from an analytic guess (step ∝ tolerance / lever arm / chain depth), scale every step together
//! until the clip just meets the budget, then coarsen track by track while it still does.

use glam::{DQuat, Quat, Vec3};
use signrt::codec::{
    dequantize_rotation, dequantize_translation, quantize_rotation, quantize_translation, step,
    QuantTrack, MAX_STEP_EXPONENT,
};
use signrt::{Skeleton, Transform};

use crate::metric::{joint_error, SHELL_M};
use crate::source::SourceClip;

/// Finest step tried: 2^(−26) rad ≈ 1.5e-8, beyond f32's resolution of a unit quaternion.
const FINEST: u8 = 104;

/// Quantised tracks and the local pose they decode to, frame by frame.
pub struct Quantized {
    pub rotations: Vec<QuantTrack>,
    pub translations: Vec<QuantTrack>,
    /// `[frame * joints + joint]`: the decoded local pose of every frame.
    pub local: Vec<Transform>,
}

/// One track quantised at one step: integer triples, and the rotations or translations they decode
/// to (the other list empty), frame by frame.
type TrackValues = (Vec<[i32; 3]>, Vec<Quat>, Vec<Vec3>);

/// Which of a joint's two tracks.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Part {
    Rotation,
    Translation,
}

struct Track {
    joint: usize,
    part: Part,
    exponent: u8,
}

struct Problem<'a> {
    skeleton: &'a Skeleton,
    source: &'a SourceClip,
    source_world: &'a [Transform],
    n: usize,
    frames: usize,
}

impl Problem<'_> {
    /// The integer values and decoded locals of one track at one exponent, or `None` when the step
    /// is too fine to represent.
    fn quantize(&self, joint: usize, part: Part, exponent: u8) -> Option<TrackValues> {
        let st = step(exponent);
        let rest = self.skeleton.rest()[joint];
        let mut values = Vec::with_capacity(self.frames);
        let (mut rots, mut trs) = (Vec::new(), Vec::new());
        for f in 0..self.frames {
            match part {
                Part::Rotation => {
                    let q = self.source.rotations[f][joint];
                    let k = quantize_rotation(rest.rotation, [q.w, q.x, q.y, q.z], st)?;
                    rots.push(dequantize_rotation(rest.rotation, k, st));
                    values.push(k);
                }
                Part::Translation => {
                    let t = self.source.translations[f][joint];
                    let k = quantize_translation(rest.translation, t.to_array(), st)?;
                    trs.push(dequantize_translation(rest.translation, k, st));
                    values.push(k);
                }
            }
        }
        Some((values, rots, trs))
    }

    /// Max error over all frames of `local`, stopping early once it passes `limit`.
    fn max_error(&self, local: &[Transform], limit: f32) -> f32 {
        let n = self.n;
        let mut world = vec![Transform::IDENTITY; n];
        let mut worst = 0.0f32;
        for f in 0..self.frames {
            self.skeleton
                .local_to_world(&local[f * n..(f + 1) * n], &mut world);
            for (s, d) in self.source_world[f * n..(f + 1) * n].iter().zip(&world) {
                worst = worst.max(joint_error(s, d));
            }
            if worst > limit {
                return worst;
            }
        }
        worst
    }
}

/// Whether a track never leaves the rest pose (then it costs nothing and is not quantised).
fn is_rest(source: &SourceClip, skeleton: &Skeleton, joint: usize, part: Part) -> bool {
    let rest = skeleton.rest()[joint];
    (0..source.frame_count()).all(|f| match part {
        Part::Rotation => {
            let r = rest.rotation;
            let q = source.rotations[f][joint];
            let d = DQuat::from_xyzw(r.x as f64, r.y as f64, r.z as f64, r.w as f64)
                .dot(q)
                .abs();
            d > 1.0 - 1e-12
        }
        Part::Translation => {
            let t = source.translations[f][joint];
            let r = rest.translation;
            (t.x - r.x as f64).abs() < 1e-7
                && (t.y - r.y as f64).abs() < 1e-7
                && (t.z - r.z as f64).abs() < 1e-7
        }
    })
}

/// Lever arm of each joint: the farthest any descendant's virtual vertex gets from it, over the clip.
fn levers(skeleton: &Skeleton, source_world: &[Transform], frames: usize) -> Vec<f32> {
    let n = skeleton.len();
    let mut lever = vec![SHELL_M; n];
    for f in 0..frames {
        let w = &source_world[f * n..(f + 1) * n];
        for d in 0..n {
            let mut a = Some(d);
            while let Some(j) = a {
                let l = w[j].translation.distance(w[d].translation) + SHELL_M;
                lever[j] = lever[j].max(l);
                a = skeleton.parent(j);
            }
        }
    }
    lever
}

/// Chooses steps so that the decoded clip (every frame kept) stays within `budget_m` of the source.
pub fn quantize(
    skeleton: &Skeleton,
    source: &SourceClip,
    source_world: &[Transform],
    budget_m: f32,
) -> Quantized {
    let n = skeleton.len();
    let frames = source.frame_count();
    let p = Problem {
        skeleton,
        source,
        source_world,
        n,
        frames,
    };
    let lever = levers(skeleton, source_world, frames);
    let mut tracks = Vec::new();
    for j in 0..n {
        for part in [Part::Rotation, Part::Translation] {
            if !is_rest(source, skeleton, j, part) {
                tracks.push(Track {
                    joint: j,
                    part,
                    exponent: 0,
                });
            }
        }
    }
    // Chain depth in animated tracks: errors along a chain add up.
    let per_joint: Vec<usize> = (0..n)
        .map(|j| tracks.iter().filter(|t| t.joint == j).count())
        .collect();
    let depth = |j: usize| {
        let mut d = 0;
        let mut a = Some(j);
        while let Some(k) = a {
            d += per_joint[k];
            a = skeleton.parent(k);
        }
        d.max(1) as f32
    };
    for t in &mut tracks {
        let share = budget_m / depth(t.joint) / 0.87;
        let s = match t.part {
            Part::Rotation => share / lever[t.joint],
            Part::Translation => share,
        };
        t.exponent = ((-4.0 * (s as f64).log2()).ceil()).clamp(0.0, FINEST as f64) as u8;
    }

    let mut local = vec![Transform::IDENTITY; n * frames];
    for f in 0..frames {
        local[f * n..(f + 1) * n].copy_from_slice(skeleton.rest());
    }
    let apply = |local: &mut [Transform], t: &Track, rots: &[Quat], trs: &[Vec3]| {
        for f in 0..frames {
            let l = &mut local[f * n + t.joint];
            match t.part {
                Part::Rotation => l.rotation = rots[f],
                Part::Translation => l.translation = trs[f],
            }
        }
    };
    let set_all = |local: &mut [Transform], tracks: &[Track], shift: i32| -> bool {
        for t in tracks {
            let e = (t.exponent as i32 + shift).clamp(0, FINEST as i32) as u8;
            match p.quantize(t.joint, t.part, e) {
                Some((_, r, tr)) => apply(local, t, &r, &tr),
                None => return false,
            }
        }
        true
    };

    // One shift for every track: the coarsest that meets the budget.
    let feasible = |local: &mut [Transform], shift: i32| {
        set_all(local, &tracks, shift) && p.max_error(local, budget_m) <= budget_m
    };
    let (mut lo, mut hi) = (-24i32, 24i32); // lo: coarser, maybe infeasible; hi: finer
    while !feasible(&mut local, hi) && hi < FINEST as i32 {
        hi += 8;
    }
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if feasible(&mut local, mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    for t in &mut tracks {
        t.exponent = (t.exponent as i32 + hi).clamp(0, FINEST as i32) as u8;
    }
    set_all(&mut local, &tracks, 0);

    // Coarsen track by track while the budget holds.
    for _pass in 0..3 {
        let mut changed = false;
        for t in tracks.iter_mut() {
            loop {
                if t.exponent == 0 {
                    break;
                }
                let trial = Track {
                    joint: t.joint,
                    part: t.part,
                    exponent: t.exponent - 1,
                };
                let Some((_, r, tr)) = p.quantize(trial.joint, trial.part, trial.exponent) else {
                    break;
                };
                let mut candidate = local.clone();
                apply(&mut candidate, &trial, &r, &tr);
                if p.max_error(&candidate, budget_m) <= budget_m {
                    local = candidate;
                    *t = trial;
                    changed = true;
                } else {
                    break;
                }
            }
        }
        if !changed {
            break;
        }
    }

    let mut rotations = vec![QuantTrack::default(); n];
    let mut translations = vec![QuantTrack::default(); n];
    for t in &tracks {
        debug_assert!(t.exponent <= MAX_STEP_EXPONENT);
        let (values, _, _) = p
            .quantize(t.joint, t.part, t.exponent)
            .expect("exponent checked above");
        let q = QuantTrack {
            step_exponent: t.exponent,
            values,
        };
        match t.part {
            Part::Rotation => rotations[t.joint] = q,
            Part::Translation => translations[t.joint] = q,
        }
    }
    Quantized {
        rotations,
        translations,
        local,
    }
}
