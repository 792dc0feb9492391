//! The solver's third job: frames where a part is missing are filled, and jitter is removed.
//!
//! **Filling:** a part missing on some frames (a hand the detector lost, mostly) is interpolated
//! linearly between the frames around the gap, a hand in its wrist-relative shape; before the
//! first frame that has it and after the last, it holds that frame.
//!
//! **Smoothing:** the One-Euro filter (Casiez, Roussel and Vogel, CHI 2012) on every coordinate:
//! a low-pass filter whose cutoff rises with the speed, so holds lose their jitter and fast
//! movements keep their speed. A causal filter still lags where a fast movement stops (its
//! cutoff falls as the speed does, and it arrives at the hold late); offline there is no need to
//! be causal, so the filter runs forward and then backward over the result, which cancels the
//! lag: a hold is reached on the frame the source reaches it.

use glam::DVec3;

use super::normalise::{Signer, Track};

/// One-Euro parameters, in the front view's units (shoulder widths) and seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OneEuro {
    /// Cutoff at rest, Hz.
    pub min_cutoff: f64,
    /// How fast the cutoff rises with speed, Hz per (shoulder width per second).
    pub beta: f64,
    /// Cutoff of the speed estimate, Hz.
    pub speed_cutoff: f64,
}

impl OneEuro {
    /// Chosen on the shared samples' arms (`cargo run --example` in docs/recordings.md's figures):
    /// of the settings tried (cutoff 1–3 Hz, β 0–3) this one smooths most for how far it moves
    /// the points from the source: frame-to-frame roughness (the second difference's median) down
    /// to 30 %, the points moved by 0.010 shoulder widths (median; 0.042 at the 90th percentile).
    pub const ARMS: OneEuro = OneEuro {
        min_cutoff: 1.0,
        beta: 3.0,
        speed_cutoff: 1.0,
    };
    /// The hand's shape, relative to the wrist, and the face: as the arms.
    pub const HANDS: OneEuro = OneEuro::ARMS;

    fn alpha(cutoff: f64, dt: f64) -> f64 {
        let tau = 1.0 / (std::f64::consts::TAU * cutoff);
        1.0 / (1.0 + tau / dt)
    }

    /// One causal pass over `x`, in place.
    fn pass(&self, x: &mut [f64], dt: f64) {
        let Some(&first) = x.first() else { return };
        let (mut prev, mut speed) = (first, 0.0);
        for v in x.iter_mut().skip(1) {
            let raw_speed = (*v - prev) / dt;
            speed += Self::alpha(self.speed_cutoff, dt) * (raw_speed - speed);
            let cutoff = self.min_cutoff + self.beta * speed.abs();
            prev += Self::alpha(cutoff, dt) * (*v - prev);
            *v = prev;
        }
    }

    /// Forward then backward: no lag.
    pub fn filter(&self, x: &mut [f64], dt: f64) {
        self.pass(x, dt);
        x.reverse();
        self.pass(x, dt);
        x.reverse();
    }
}

/// Fills the frames `track` lacks. Hands are filled in their wrist-relative shape (`relative`):
/// their wrist point itself follows the frames around it like any other point.
pub fn fill(track: &mut Track) {
    let frames = track.present.len();
    let known: Vec<usize> = (0..frames).filter(|&f| track.present[f]).collect();
    let (Some(&first), Some(&last)) = (known.first(), known.last()) else {
        return;
    };
    for f in 0..first {
        track.points[f] = track.points[first].clone();
    }
    for f in last + 1..frames {
        track.points[f] = track.points[last].clone();
    }
    for pair in known.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        for f in a + 1..b {
            let t = (f - a) as f64 / (b - a) as f64;
            track.points[f] = track.points[a]
                .iter()
                .zip(&track.points[b])
                .map(|(p, q)| p.lerp(*q, t))
                .collect();
        }
    }
}

/// Smooths every coordinate of every point of `track` over its frames.
pub fn smooth_track(track: &mut Track, filter: &OneEuro, dt: f64) {
    let frames = track.points.len();
    let Some(points) = track.points.first().map(|p| p.len()) else {
        return;
    };
    let mut column = vec![0.0; frames];
    for p in 0..points {
        for axis in 0..3 {
            for (f, c) in column.iter_mut().enumerate() {
                *c = track.points[f][p][axis];
            }
            filter.filter(&mut column, dt);
            for (f, c) in column.iter().enumerate() {
                track.points[f][p][axis] = *c;
            }
        }
    }
}

/// Frames over which the hand model's wrist offset fades in before a hand appears and out after
/// it is lost (a quarter of a second at 24 fps).
const OFFSET_FADE_FRAMES: usize = 6;

/// The hand model's wrist less the body model's on the frames with the hand, interpolated
/// between them and faded to zero over [`OFFSET_FADE_FRAMES`] outside them.
fn wrist_offsets(arm_wrists: &[DVec3], hand: &Track) -> Vec<DVec3> {
    let frames = arm_wrists.len();
    let mut t = Track {
        points: (0..frames)
            .map(|f| {
                let mut d = hand.points[f][0] - arm_wrists[f];
                d.z = 0.0;
                vec![d]
            })
            .collect(),
        present: hand.present.clone(),
        has_z: false,
    };
    fill(&mut t);
    let known: Vec<usize> = (0..frames).filter(|&f| hand.present[f]).collect();
    let (Some(&first), Some(&last)) = (known.first(), known.last()) else {
        return vec![DVec3::ZERO; frames];
    };
    let fade = |d: usize| (1.0 - d as f64 / OFFSET_FADE_FRAMES as f64).max(0.0);
    (0..frames)
        .map(|f| {
            let w = if f < first {
                fade(first - f)
            } else if f > last {
                fade(f - last)
            } else {
                1.0
            };
            t.points[f][0] * w
        })
        .collect()
}

/// Fills and smooths every part of `signer`. Hands are smoothed in their wrist-relative shape.
pub fn fill_and_smooth(signer: &mut Signer) {
    let dt = 1.0 / signer.fps.max(1.0);
    fill(&mut signer.arms);
    for side in 0..2 {
        if let Some(hand) = &signer.hands[side] {
            let arm_wrists: Vec<DVec3> = signer
                .arms
                .points
                .iter()
                .map(|p| p[super::normalise::wrist(side)])
                .collect();
            signer.hand_wrist_offset[side] = wrist_offsets(&arm_wrists, hand);
        }
    }
    smooth_track(&mut signer.arms, &OneEuro::ARMS, dt);
    for offsets in signer.hand_wrist_offset.iter_mut() {
        let mut t = Track {
            points: offsets.iter().map(|&d| vec![d]).collect(),
            present: vec![true; offsets.len()],
            has_z: false,
        };
        smooth_track(&mut t, &OneEuro::ARMS, dt);
        *offsets = t.points.into_iter().map(|p| p[0]).collect();
    }
    for hand in signer.hands.iter_mut().flatten() {
        fill(hand);
        let wrists: Vec<DVec3> = hand.points.iter().map(|p| p[0]).collect();
        for (pts, w) in hand.points.iter_mut().zip(&wrists) {
            for p in pts.iter_mut() {
                *p -= *w;
            }
        }
        smooth_track(hand, &OneEuro::HANDS, dt);
    }
    for part in [signer.face.as_mut(), signer.head.as_mut()]
        .into_iter()
        .flatten()
    {
        fill(part);
        smooth_track(part, &OneEuro::ARMS, dt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic noise in [-1, 1].
    fn noise(i: usize) -> f64 {
        let x = (i as f64 * 12.9898).sin() * 43_758.545_3;
        2.0 * (x - x.floor()) - 1.0
    }

    /// Hold at 0, a fast move (0.25 s) to 1 shoulder width, hold: with jitter of ±0.02 on top.
    /// Smoothed, the holds keep their place from their first frame (no lag), their
    /// frame-to-frame jitter drops to under a fifth, and the move keeps its timing.
    #[test]
    fn holds_come_without_lag_and_without_jitter() {
        let fps = 25.0;
        let clean: Vec<f64> = (0..75)
            .map(|i| {
                let t = i as f64 / fps;
                let u = ((t - 1.0) / 0.25).clamp(0.0, 1.0);
                u * u * (3.0 - 2.0 * u)
            })
            .collect();
        let noisy: Vec<f64> = clean
            .iter()
            .enumerate()
            .map(|(i, c)| c + 0.02 * noise(i))
            .collect();
        let mut x = noisy.clone();
        OneEuro::ARMS.filter(&mut x, 1.0 / fps);
        let hold_end = 32; // 1.25 s: the move is over.
        let err = |a: &[f64], r: std::ops::Range<usize>| {
            r.clone().map(|i| (a[i] - clean[i]).abs()).sum::<f64>() / r.len() as f64
        };
        // Frame-to-frame jitter (the second difference) at the hold mostly gone, and the hold
        // no farther from the clean signal than the noisy one.
        let rough = |a: &[f64]| {
            (40..74)
                .map(|i| (a[i + 1] - 2.0 * a[i] + a[i - 1]).abs())
                .sum::<f64>()
                / 34.0
        };
        let (before, after) = (rough(&noisy), rough(&x));
        assert!(after < 0.2 * before, "jitter {before:.4} -> {after:.4}");
        assert!(err(&x, 40..75) <= err(&noisy, 40..75));
        // The first frames of the hold are already there (a causal filter would still be
        // arriving).
        for (i, v) in x.iter().enumerate().skip(hold_end).take(3) {
            assert!((v - 1.0).abs() < 0.03, "frame {i}: {v}");
        }
        // Half-way crossing at the same frame as the clean movement's.
        let cross = |a: &[f64]| a.iter().position(|&v| v > 0.5).unwrap();
        assert!(cross(&x).abs_diff(cross(&clean)) <= 1);
        // And a causal pass alone lags through the move and into the hold (0.1 shoulder widths
        // behind at the move's last frames): the reason for the backward pass.
        let mut causal = noisy.clone();
        OneEuro::ARMS.pass(&mut causal, 1.0 / fps);
        assert!(err(&x, 24..36) < 0.5 * err(&causal, 24..36));
    }

    #[test]
    fn gaps_are_interpolated_and_ends_held() {
        let mut t = Track {
            points: (0..6).map(|f| vec![DVec3::splat(f as f64)]).collect(),
            present: vec![false, true, false, false, true, false],
            has_z: true,
        };
        fill(&mut t);
        let x: Vec<f64> = t.points.iter().map(|p| p[0].x).collect();
        assert_eq!(x, [1.0, 1.0, 2.0, 3.0, 4.0, 4.0]);
        assert_eq!(t.present, [false, true, false, false, true, false]);
    }
}
