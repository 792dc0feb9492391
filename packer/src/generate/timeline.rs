//! A generated sign's timeline: rest → transition in → hold at the start → movement → hold →
//! transition back to rest, as frame counts ([`Timeline`]) and the phase each frame is in
//! ([`Phase`]), with the minimum-jerk easing every phase follows ([`min_jerk`]). The planner
//! ([`super::hand_plan`]), the per-frame solve ([`super::solve`]) and the clip's assembly
//! ([`super::motion`]) all read phases from here.

/// Minimum-jerk easing 0 → 1.
pub fn min_jerk(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
}

/// The phase a frame is in, with its local parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Phase {
    In(f64),
    Sign(f64),
    Out(f64),
}

/// A clip's frame counts: the transition in, each of the two holds, the movement and the
/// transition out (the clip has one frame more than their sum: both ends are included).
pub(super) struct Timeline {
    pub(super) frames_in: usize,
    pub(super) frames_hold: usize,
    pub(super) frames_move: usize,
    pub(super) frames_out: usize,
}

impl Timeline {
    /// The clip's frames.
    pub(super) fn total(&self) -> usize {
        self.frames_in + 2 * self.frames_hold + self.frames_move + self.frames_out + 1
    }
    /// The phase frame `i` is in: the holds are the movement's ends (`Sign(0)` and `Sign(1)`).
    pub(super) fn phase(&self, i: usize) -> Phase {
        let a = self.frames_in;
        let b = a + 2 * self.frames_hold + self.frames_move;
        if i <= a {
            Phase::In(i as f64 / a.max(1) as f64)
        } else if i <= b {
            let k = i - a;
            let u = k.saturating_sub(self.frames_hold) as f64 / self.frames_move.max(1) as f64;
            Phase::Sign(u.min(1.0))
        } else {
            Phase::Out((i - b) as f64 / self.frames_out.max(1) as f64)
        }
    }
}
