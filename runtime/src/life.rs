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
pub const DEFAULT_SEED: u64 = 0x005E_ED0F_11FE;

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
    /// letter ([`may_blink`]); `signing`: a sign is playing ([`crate::plan::Plan::is_signing`]).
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
    if !(0.0..BLINK_S).contains(&u) {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Blink starts and lengths (seconds the lids are not open) over `seconds` at `fps`.
    fn blinks(life: &mut Life, seconds: f32, fps: f32, plan: &Plan) -> Vec<(f32, f32)> {
        let mut out: Vec<(f32, f32)> = Vec::new();
        let mut closed_since: Option<f32> = None;
        for k in 0..(seconds * fps) as usize {
            let t = k as f32 / fps;
            let f = life.step(t, may_blink(plan, t), false);
            match (f.blink > 0.0, closed_since) {
                (true, None) => closed_since = Some(t),
                (false, Some(s)) => {
                    out.push((s, t - s));
                    closed_since = None;
                }
                _ => {}
            }
        }
        out
    }

    #[test]
    fn blinks_come_every_2_to_6_seconds_and_last_about_0_15_s() {
        let fps = 240.0;
        let mut life = Life::default();
        let seen = blinks(&mut life, 1800.0, fps, &Plan::empty());
        // 30 minutes at a mean interval of 4 s.
        assert!((400..=500).contains(&seen.len()), "{} blinks", seen.len());
        let intervals: Vec<f32> = seen.windows(2).map(|w| w[1].0 - w[0].0).collect();
        let (min, max) = intervals
            .iter()
            .fold((f32::MAX, 0.0f32), |(a, b), &x| (a.min(x), b.max(x)));
        let mean = intervals.iter().sum::<f32>() / intervals.len() as f32;
        eprintln!(
            "{} blinks, interval min {min:.2} s, mean {mean:.2} s, max {max:.2} s",
            seen.len()
        );
        assert!(min >= BLINK_MIN_INTERVAL_S - 1e-3 && max <= BLINK_MAX_INTERVAL_S + 1.0 / fps);
        assert!(min < 2.2 && max > 5.8, "the whole range is used");
        assert!((mean - 4.0).abs() < 0.25, "mean {mean}");
        for &(_, len) in &seen {
            // The lids are off 0 for the blink's whole length, to one frame.
            assert!((len - BLINK_S).abs() <= 1.5 / fps, "blink of {len} s");
        }
        // Fully shut at the middle of a blink.
        assert!((blink_weight(BLINK_CLOSE_S) - 1.0).abs() < 1e-6);
        assert_eq!(blink_weight(BLINK_S), 0.0);
        assert_eq!(blink_weight(-0.01), 0.0);
    }

    #[test]
    fn blinks_are_seeded_and_restart_with_the_clock() {
        let empty = Plan::empty();
        let a = blinks(&mut Life::new(7), 120.0, 60.0, &empty);
        let b = blinks(&mut Life::new(7), 120.0, 60.0, &empty);
        let c = blinks(&mut Life::new(8), 120.0, 60.0, &empty);
        assert_eq!(a, b, "same seed, same blinks");
        assert_ne!(a, c, "another seed, other blinks");
        // A clock set back starts the schedule again, as a new life would.
        let mut life = Life::new(7);
        blinks(&mut life, 50.0, 60.0, &empty);
        assert_eq!(blinks(&mut life, 120.0, 60.0, &empty), a);
        // NaN clocks count as 0 and do not poison the state.
        let mut life = Life::new(7);
        let f = life.step(f32::NAN, true, false);
        assert!(f.blink.is_finite() && f.breath.is_finite());
    }

    #[test]
    fn breathing_moves_more_at_rest_than_while_signing() {
        let mut rest = Life::default();
        let mut signing = Life::default();
        let (mut r, mut s) = ((f32::MAX, f32::MIN), (f32::MAX, f32::MIN));
        for k in 0..(20.0 * 60.0) as usize {
            let t = k as f32 / 60.0;
            let a = rest.step(t, true, false).breath;
            let b = signing.step(t, true, true).breath;
            r = (r.0.min(a), r.1.max(a));
            s = (s.0.min(b), s.1.max(b));
        }
        assert!((r.1 - r.0 - BREATH_RAD).abs() < 0.02 * BREATH_RAD, "{r:?}");
        assert!(
            (s.1 - s.0 - SIGNING_SHARE * BREATH_RAD).abs() < 0.02 * BREATH_RAD,
            "{s:?}"
        );
        // From signing to rest takes REST_RAMP_S.
        let mut life = Life::default();
        for k in 0..60 {
            life.step(k as f32 / 60.0, true, true);
        }
        assert_eq!(life.rest, 0.0);
        for k in 60..60 + (REST_RAMP_S * 30.0) as usize {
            life.step(k as f32 / 60.0, true, false);
        }
        assert!((life.rest - 0.5).abs() < 0.05, "{}", life.rest);
    }
}

#[cfg(all(test, feature = "write"))]
mod plan_tests {
    use super::*;
    use crate::format::Archive;
    use crate::plan::{plan, PlanInput, PlanOptions, SignKind};
    use crate::player::Player;
    use crate::testkit;

    /// A minute of spelled words between signs and pauses (words of 6 to 10 letters: at 0.37 s a
    /// letter, a quarter of the time or more is spelling).
    fn spelling_plan(a: &Archive, player: &mut Player) -> Plan {
        let c = |g: &str| a.find_clip(g).unwrap();
        let mut input = Vec::new();
        for k in 0..40 {
            let word = match k % 3 {
                0 => "ABAABAAB",
                1 => "BABABA",
                _ => "ABBAABBAAB",
            };
            let letters = word.chars().map(|l| Some(c(&l.to_string()))).collect();
            input.push(PlanInput::Spell {
                letters,
                src: 3 * k..3 * k + 1,
            });
            input.push(PlanInput::Sign {
                clip: c(if k % 2 == 0 { "好" } else { "我" }),
                src: 3 * k + 1..3 * k + 2,
                kind: SignKind::Sign,
            });
            input.push(PlanInput::Pause {
                long: k % 4 == 0,
                question: false,
                src: 3 * k + 2..3 * k + 3,
            });
        }
        plan(player, &input, &PlanOptions::default()).unwrap()
    }

    #[test]
    fn no_blink_covers_a_spelled_letter() {
        let (_, bytes) = testkit::demo_archive();
        let a = Archive::open(&bytes).unwrap();
        let mut player = Player::new(&a, None).unwrap();
        let p = spelling_plan(&a, &mut player);
        let letters: Vec<(f32, f32)> = p
            .items
            .iter()
            .filter(|i| i.kind == ItemKind::Spell)
            .map(|i| (i.start + LETTER_ONSET_S, i.end()))
            .collect();
        let spelled: f32 = letters.iter().map(|l| l.1 - l.0).sum();
        assert!(
            spelled > 0.25 * p.duration,
            "a good share spelled: {spelled} of {} s",
            p.duration
        );
        // Through the player, as playback runs it: clock = plan time.
        let fps = 120.0;
        let mut blinks = Vec::new();
        let mut open = true;
        let lid = crate::face::face_channel("eyeBlinkLeft").unwrap();
        for k in 0..=(p.duration * fps) as usize {
            let t = k as f32 / fps;
            player.pose_live(&p, t, t).unwrap();
            let closed = player.face()[lid] > 0.0;
            if closed {
                for &(s, e) in &letters {
                    assert!(
                        !(s < t && t < e),
                        "lids moving at {t} s, inside a letter {s}..{e}"
                    );
                }
            }
            if closed && open {
                blinks.push(t);
            }
            open = !closed;
        }
        let longest_gap = blinks.windows(2).map(|w| w[1] - w[0]).fold(0.0, f32::max);
        eprintln!(
            "{} blinks in {:.1} s ({spelled:.1} s of letters), longest gap {longest_gap:.2} s",
            blinks.len(),
            p.duration
        );
        assert!(
            blinks.len() as f32 >= p.duration / 8.0,
            "blinks still happen"
        );
    }

    #[test]
    fn the_idle_avatar_breathes_and_blinks() {
        let (s, bytes) = testkit::demo_archive();
        let a = Archive::open(&bytes).unwrap();
        let mut player = Player::new(&a, None).unwrap();
        let empty = Plan::empty();
        let head = s.find("Head").unwrap();
        let hand = s.find("Hand_R").unwrap();
        let lid = crate::face::face_channel("eyeBlinkRight").unwrap();
        let (mut lo, mut hi) = (glam::Vec3::splat(f32::MAX), glam::Vec3::splat(f32::MIN));
        let mut hand_travel = 0.0f32;
        let mut blinked = false;
        let mut still = Vec::new();
        player.pose_at(&empty, 0.0).unwrap();
        let rest_hand = player.local_to_model()[hand].translation;
        for k in 0..600 {
            let clock = k as f32 / 30.0;
            player.pose_live(&empty, 0.0, clock).unwrap();
            let world = player.local_to_model();
            let p = world[head].translation;
            lo = lo.min(p);
            hi = hi.max(p);
            hand_travel = hand_travel.max((world[hand].translation - rest_hand).length());
            blinked |= player.face()[lid] > 0.9;
            if k % 100 == 0 {
                player.pose_at(&empty, 0.0).unwrap();
                still.push(player.local_to_model()[head]);
            }
        }
        let range_mm = (hi - lo).length() * 1000.0;
        eprintln!(
            "idle 20 s: head moves over {range_mm:.2} mm, hand {:.2} mm",
            hand_travel * 1000.0
        );
        assert!(range_mm > 2.0, "the head moves: {range_mm} mm");
        assert!(hand_travel < 0.012, "a resting hand stays near its place");
        assert!(blinked, "a blink in 20 s");
        assert!(
            still.windows(2).all(|w| w[0] == w[1]),
            "without life: the same pose"
        );
    }
}
