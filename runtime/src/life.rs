//! Life: what a person does while signing and between messages without meaning anything by it
//! — blinking and breathing — layered on top of the motion (never stored in clips).
//!
//! It runs on a clock of its own (seconds the player has been showing the avatar), not on the
//! plan's time: a kiosk holds the last pose of a message and waits for the next one while its
//! clock goes on, and the avatar keeps blinking and breathing. Deterministic: the same seed and
//! the same sequence of clock readings give the same blinks; nothing is allocated.
//!
//! - **Blinks** every [`BLINK_MIN_INTERVAL_S`] … [`BLINK_MAX_INTERVAL_S`] (uniform, seeded),
//!   each [`BLINK_S`] long (closing over [`BLINK_CLOSE_S`], opening over the rest). A blink that
//!   is due while it would cover the part of a spelled letter that shows the letter (all of the
//!   letter item but its first [`LETTER_ONSET_S`]) waits until it would not.
//! - **Breathing** lifts the chest (a pitch of the upper spine, [`BREATH_RAD`], every
//!   [`BREATH_PERIOD_S`]), and a slower **sway** rolls the trunk and turns the neck a little.
//!   At rest (no sign playing) they are full; while signing, [`SIGNING_SHARE`] of it, so that the
//!   hands stay where the signs put them (a few millimetres at most). The change between the two
//!   takes [`REST_RAMP_S`].

use crate::face::{face_channel_index, FaceWeights};
use crate::nonmanual::BodyJoints;
use crate::plan::{ItemKind, Plan};
use crate::skeleton::Transform;

/// How long a blink takes.
pub const BLINK_S: f32 = 0.15;
/// Of which the lids close over the first part.
pub const BLINK_CLOSE_S: f32 = 0.06;
pub const BLINK_MIN_INTERVAL_S: f32 = 2.0;
pub const BLINK_MAX_INTERVAL_S: f32 = 6.0;
/// A spelled letter's first moments (the hand moving into the letter) may be blinked over; the
/// rest of the letter may not.
pub const LETTER_ONSET_S: f32 = 0.05;
/// One breath (about 15 a minute at rest).
pub const BREATH_PERIOD_S: f32 = 4.0;
/// Chest lift at the upper spine, radians at the peak of a breath.
pub const BREATH_RAD: f32 = 0.6 * core::f32::consts::PI / 180.0;
/// Sway: trunk roll and neck turn, radians, and their periods (not multiples of each other or of
/// the breath, so the idle motion does not visibly repeat).
pub const SWAY_ROLL_RAD: f32 = 0.4 * core::f32::consts::PI / 180.0;
pub const SWAY_ROLL_PERIOD_S: f32 = 9.7;
pub const SWAY_YAW_RAD: f32 = 0.8 * core::f32::consts::PI / 180.0;
pub const SWAY_YAW_PERIOD_S: f32 = 7.3;
/// Share of the breathing and sway while signing.
pub const SIGNING_SHARE: f32 = 0.35;
/// Time to go from signing to rest and back.
pub const REST_RAMP_S: f32 = 0.8;
/// The seed of [`Life::default`].
pub const DEFAULT_SEED: u64 = 0x5EED_0F_11FE;

const EYE_BLINK_LEFT: usize = face_channel_index("eyeBlinkLeft");
const EYE_BLINK_RIGHT: usize = face_channel_index("eyeBlinkRight");

/// The state of the life layer: the blink schedule and how much at rest the avatar is.
#[derive(Clone, Debug, PartialEq)]
pub struct Life {
    seed: u64,
    rng: u64,
    /// Clock of the last update; `None` before the first (or after a reset).
    last: Option<f32>,
    /// When the next blink is due.
    next_blink: f32,
    /// When the current (or last) blink started.
    blink_start: f32,
    /// 0 while signing … 1 at rest.
    rest: f32,
}

impl Default for Life {
    fn default() -> Self {
        Life::new(DEFAULT_SEED)
    }
}

/// What [`Life::step`] decided for one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LifeFrame {
    /// Eyelids: 0 open … 1 closed.
    pub blink: f32,
    /// Chest lift, trunk roll and neck turn, radians.
    pub breath: f32,
    pub roll: f32,
    pub yaw: f32,
}

impl Life {
    pub fn new(seed: u64) -> Life {
        Life {
            seed,
            rng: seed,
            last: None,
            next_blink: 0.0,
            blink_start: f32::NEG_INFINITY,
            rest: 1.0,
        }
    }

    /// Back to the state of [`Life::new`]: the next update starts the schedule again.
    pub fn reset(&mut self) {
        *self = Life::new(self.seed);
    }

    /// SplitMix64, as a number in [0, 1).
    fn uniform(&mut self) -> f32 {
        self.rng = self.rng.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.rng;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 40) as f32 / (1u64 << 24) as f32
    }

    fn interval(&mut self) -> f32 {
        BLINK_MIN_INTERVAL_S + (BLINK_MAX_INTERVAL_S - BLINK_MIN_INTERVAL_S) * self.uniform()
    }

    /// When the current or last blink started (−∞ before the first).
    pub fn last_blink_start(&self) -> f32 {
        self.blink_start
    }

    /// Advances to `clock` seconds. `may_blink`: a blink starting now would not cover a spelled
    /// letter ([`may_blink`]); `signing`: a sign is playing ([`crate::nonmanual::is_signing`]).
    /// A clock that goes back restarts the schedule.
    pub fn step(&mut self, clock: f32, may_blink: bool, signing: bool) -> LifeFrame {
        let clock = if clock.is_finite() { clock } else { 0.0 };
        let dt = match self.last {
            Some(last) if clock >= last => (clock - last).min(0.25),
            Some(_) => {
                self.reset();
                0.0
            }
            None => 0.0,
        };
        if self.last.is_none() {
            self.next_blink = clock + self.interval();
            self.rest = if signing { 0.0 } else { 1.0 };
        }
        self.last = Some(clock);
        let blinking = clock - self.blink_start < BLINK_S;
        if !blinking && clock >= self.next_blink && may_blink {
            self.blink_start = clock;
            self.next_blink = clock + self.interval();
        }
        let target = if signing { 0.0 } else { 1.0 };
        let max_step = dt / REST_RAMP_S;
        self.rest += (target - self.rest).clamp(-max_step, max_step);
        let amount = SIGNING_SHARE + (1.0 - SIGNING_SHARE) * self.rest;
        let phase = |period: f32| core::f32::consts::TAU * clock / period;
        let wave = |period: f32| phase(period).sin();
        LifeFrame {
            blink: blink_weight(clock - self.blink_start),
            breath: BREATH_RAD * 0.5 * (1.0 - phase(BREATH_PERIOD_S).cos()) * amount,
            roll: SWAY_ROLL_RAD * wave(SWAY_ROLL_PERIOD_S) * amount,
            yaw: SWAY_YAW_RAD * wave(SWAY_YAW_PERIOD_S) * amount,
        }
    }

    /// [`Life::step`], then the frame applied: lids into `face` (raised, never lowered), breath
    /// and sway onto the spine and neck of `local`.
    pub fn apply(
        &mut self,
        clock: f32,
        may_blink: bool,
        signing: bool,
        body: &BodyJoints,
        local: &mut [Transform],
        face: &mut FaceWeights,
    ) -> LifeFrame {
        let f = self.step(clock, may_blink, signing);
        face[EYE_BLINK_LEFT] = face[EYE_BLINK_LEFT].max(f.blink);
        face[EYE_BLINK_RIGHT] = face[EYE_BLINK_RIGHT].max(f.blink);
        // The chest lifts (the upper spine extends: a backward pitch); the lowest spine joint
        // carries the roll, the neck the turn.
        if let Some(j) = body.spine[2].or(body.spine[1]) {
            j.turn(local, [-f.breath, 0.0, 0.0]);
        }
        if let Some(j) = body.spine[0].or(body.spine[1]) {
            j.turn(local, [0.0, 0.0, f.roll]);
        }
        if let Some(j) = body.neck.or(body.head) {
            j.turn(local, [0.0, f.yaw, 0.0]);
        }
        f
    }
}

/// Lid closure `u` seconds into a blink: smoothstep shut over [`BLINK_CLOSE_S`], open over the
/// rest of [`BLINK_S`]; 0 outside.
pub fn blink_weight(u: f32) -> f32 {
    if !(u >= 0.0 && u < BLINK_S) {
        return 0.0;
    }
    let x = if u < BLINK_CLOSE_S {
        u / BLINK_CLOSE_S
    } else {
        1.0 - (u - BLINK_CLOSE_S) / (BLINK_S - BLINK_CLOSE_S)
    };
    x * x * (3.0 - 2.0 * x)
}

/// Whether a blink starting at `t` seconds of `plan` would stay off every spelled letter (each
/// letter item but its first [`LETTER_ONSET_S`]). Allocates nothing.
pub fn may_blink(plan: &Plan, t: f32) -> bool {
    let (from, to) = (t, t + BLINK_S);
    let first = plan.items.partition_point(|it| it.end() <= from);
    for it in &plan.items[first..] {
        if it.start >= to {
            break;
        }
        if it.kind == ItemKind::Spell && it.dur > 0.0 {
            let shown = (it.start + LETTER_ONSET_S, it.end());
            if shown.0 < to && from < shown.1 {
                return false;
            }
        }
    }
    true
}
