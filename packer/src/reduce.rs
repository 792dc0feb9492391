//! Keyframe reduction: which whole frames to keep. Dropped frames are rebuilt at run time by SLERP
//! between the kept neighbours, exactly as [`reconstruct`] does here.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use signrt::clip::slerp_shortest;
use signrt::{Skeleton, Transform};

use crate::face::FaceBound;
use crate::metric::joint_error;

/// The local pose at frame `g` rebuilt from kept frames `a < g < b` of `local` (`[frame * n + joint]`),
/// the same interpolation the runtime's `Clip::sample_frame` performs.
pub fn reconstruct(
    local: &[Transform],
    n: usize,
    a: usize,
    b: usize,
    g: usize,
    out: &mut [Transform],
) {
    let w = (g - a) as f32 / (b - a) as f32;
    for j in 0..n {
        let p = local[a * n + j];
        let q = local[b * n + j];
        out[j] = Transform {
            rotation: slerp_shortest(p.rotation, q.rotation, w),
            translation: p.translation.lerp(q.translation, w),
        };
    }
}

/// Largest error over the frames strictly between `a` and `b` when both are kept and all between dropped.
fn span_error(
    skeleton: &Skeleton,
    source_world: &[Transform],
    local: &[Transform],
    a: usize,
    b: usize,
) -> f32 {
    let n = skeleton.len();
    let mut pose = vec![Transform::IDENTITY; n];
    let mut world = vec![Transform::IDENTITY; n];
    let mut worst = 0.0f32;
    for g in a + 1..b {
        reconstruct(local, n, a, b, g, &mut pose);
        skeleton.local_to_world(&pose, &mut world);
        for (s, d) in source_world[g * n..(g + 1) * n].iter().zip(&world) {
            worst = worst.max(joint_error(s, d));
        }
    }
    worst
}

/// Error-bounded reduction: drop whole frames, cheapest first, while the SLERP reconstruction from
/// the kept neighbours stays within `tolerance_m` of the source. `local` holds the decoded
/// (quantised) pose of every frame, so the bound covers quantisation and dropping together. With
/// a `face`, a frame is dropped only if the face's linear reconstruction also stays within its
/// tolerance (its error counts as the same share of `tolerance_m`).
pub fn error_bounded(
    skeleton: &Skeleton,
    source_world: &[Transform],
    local: &[Transform],
    tolerance_m: f32,
    face: Option<FaceBound>,
) -> Vec<bool> {
    let n = skeleton.len();
    let frames = local.len() / n.max(1);
    let mut kept = vec![true; frames];
    if frames < 3 {
        return kept;
    }
    let mut prev: Vec<usize> = (0..frames).map(|f| f.saturating_sub(1)).collect();
    let mut next: Vec<usize> = (0..frames).map(|f| (f + 1).min(frames - 1)).collect();
    let cost = |prev: &[usize], next: &[usize], f: usize| {
        let joints = span_error(skeleton, source_world, local, prev[f], next[f]);
        match &face {
            Some(b) if b.tolerance > 0.0 => {
                let face = b.span_error(prev[f], next[f]) / b.tolerance * tolerance_m;
                joints.max(face)
            }
            _ => joints,
        }
    };
    // Costs as ordered integers (nanometres) so the heap is deterministic; stale entries are skipped.
    let key = |c: f32| (c as f64 * 1e9) as u64;
    let mut current = vec![u64::MAX; frames];
    let mut heap = BinaryHeap::new();
    for (f, c) in current.iter_mut().enumerate().take(frames - 1).skip(1) {
        *c = key(cost(&prev, &next, f));
        heap.push(Reverse((*c, f)));
    }
    let limit = key(tolerance_m);
    while let Some(Reverse((c, f))) = heap.pop() {
        if !kept[f] || c != current[f] {
            continue;
        }
        if c > limit {
            break;
        }
        kept[f] = false;
        let (a, b) = (prev[f], next[f]);
        next[a] = b;
        prev[b] = a;
        for g in [a, b] {
            if g > 0 && g < frames - 1 {
                current[g] = key(cost(&prev, &next, g));
                heap.push(Reverse((current[g], g)));
            }
        }
    }
    kept
}

/// The reference method's keyframe weight Q_i = δ(i−1, i) + δ(i, i+1), where δ sums the squared
/// differences of every rotational degree of freedom (degrees, as captured). Virtual copies of the
/// first and last frame make their outer δ zero; they are kept regardless.
pub fn keyframe_weights(rotation_dofs: &[Vec<f64>]) -> Vec<f64> {
    let frames = rotation_dofs.len();
    let delta = |a: usize, b: usize| -> f64 {
        rotation_dofs[a]
            .iter()
            .zip(&rotation_dofs[b])
            .map(|(x, y)| (x - y) * (x - y))
            .sum()
    };
    (0..frames)
        .map(|i| {
            let before = if i > 0 { delta(i - 1, i) } else { 0.0 };
            let after = if i + 1 < frames { delta(i, i + 1) } else { 0.0 };
            before + after
        })
        .collect()
}

/// The reference method: drop the fraction `drop` of frames with the smallest weight (first and
/// last always kept; ties broken by frame order for determinism).
pub fn weight_drop(rotation_dofs: &[Vec<f64>], drop: f64) -> Vec<bool> {
    let frames = rotation_dofs.len();
    let mut kept = vec![true; frames];
    if frames < 3 {
        return kept;
    }
    let q = keyframe_weights(rotation_dofs);
    let mut inner: Vec<usize> = (1..frames - 1).collect();
    inner.sort_by(|&a, &b| q[a].total_cmp(&q[b]).then(a.cmp(&b)));
    let count = ((frames as f64 * drop.clamp(0.0, 1.0)).round() as usize).min(inner.len());
    for &f in &inner[..count] {
        kept[f] = false;
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_follow_the_definition() {
        let dofs = vec![
            vec![0.0, 0.0],
            vec![1.0, 0.0],
            vec![1.0, 2.0],
            vec![1.0, 2.0],
        ];
        // δ(0,1) = 1, δ(1,2) = 4, δ(2,3) = 0.
        assert_eq!(keyframe_weights(&dofs), vec![1.0, 5.0, 4.0, 0.0]);
        let kept = weight_drop(&dofs, 0.25);
        assert_eq!(kept, vec![true, true, false, true]);
    }

    #[test]
    fn first_and_last_are_always_kept() {
        let dofs: Vec<Vec<f64>> = (0..10).map(|i| vec![i as f64]).collect();
        let kept = weight_drop(&dofs, 1.0);
        assert!(kept[0] && kept[9]);
        assert_eq!(kept.iter().filter(|k| **k).count(), 2);
    }
}
