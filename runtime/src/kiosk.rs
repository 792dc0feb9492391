//! Playback state of the on-screen signer, without GL: a queue of messages played one after the
//! other, pause, replay, speed steps, mirror and camera view.
//!
//! The app drives it once per frame: [`Kiosk::advance`] with the elapsed seconds, then, when
//! [`Kiosk::plan_request`] asks for one, plans the text at the given speed and reports the
//! plan's duration with [`Kiosk::planned`]. [`Kiosk::time`] is where to sample the plan.

use std::collections::VecDeque;

use crate::render::View;

/// Speed steps for `+` / `-` (the planner clamps to 0.5..2).
pub const SPEEDS: [f32; 7] = [0.5, 0.625, 0.75, 1.0, 1.25, 1.5, 2.0];
const NORMAL_SPEED: usize = 3;

/// Seconds a finished message stays on its last pose before the next one starts.
pub const HOLD_AFTER: f32 = 1.0;

/// What [`Kiosk::plan_request`] asks the app to plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanRequest {
    pub text: String,
    pub speed: f32,
}

#[derive(Clone, Debug)]
pub struct Kiosk {
    queue: VecDeque<String>,
    current: Option<String>,
    t: f32,
    /// Duration of the current plan; `None` while it is to be (re)planned.
    duration: Option<f32>,
    /// Fraction of the old plan played when a replan was asked for (kept across speed changes).
    progress: f32,
    pub paused: bool,
    speed: usize,
    pub mirror: bool,
    pub view: View,
    /// Messages started so far.
    pub started: usize,
}

impl Default for Kiosk {
    fn default() -> Self {
        Kiosk::new()
    }
}

impl Kiosk {
    pub fn new() -> Kiosk {
        Kiosk {
            queue: VecDeque::new(),
            current: None,
            t: 0.0,
            duration: None,
            progress: 0.0,
            paused: false,
            speed: NORMAL_SPEED,
            mirror: false,
            view: View::Front,
            started: 0,
        }
    }

    /// Queue a message (blank ones are ignored). The first one starts at the next advance.
    pub fn push(&mut self, text: &str) {
        let text = text.trim();
        if !text.is_empty() {
            self.queue.push_back(text.to_string());
        }
    }

    pub fn queued(&self) -> usize {
        self.queue.len()
    }

    /// The message playing (or last played).
    pub fn current(&self) -> Option<&str> {
        self.current.as_deref()
    }

    /// Seconds into the current plan, to sample at.
    pub fn time(&self) -> f32 {
        match self.duration {
            Some(d) => self.t.min(d),
            None => 0.0,
        }
    }

    pub fn speed(&self) -> f32 {
        SPEEDS[self.speed]
    }

    /// Whether the current message has played to its end and nothing is queued.
    pub fn idle(&self) -> bool {
        self.queue.is_empty()
            && match (self.current.as_ref(), self.duration) {
                (None, _) => true,
                (Some(_), Some(d)) => self.t >= d,
                (Some(_), None) => false,
            }
    }

    /// Move time on by `dt` seconds (not while paused or waiting for a plan); start the next
    /// queued message when the current one has ended and held for [`HOLD_AFTER`].
    pub fn advance(&mut self, dt: f32) {
        let dt = if dt.is_finite() { dt.max(0.0) } else { 0.0 };
        match self.duration {
            None if self.current.is_some() => return,
            None => {}
            Some(d) => {
                if !self.paused {
                    self.t = (self.t + dt).min(d + HOLD_AFTER);
                }
                if self.t < d + HOLD_AFTER || self.queue.is_empty() {
                    return;
                }
            }
        }
        if let Some(next) = self.queue.pop_front() {
            self.current = Some(next);
            self.t = 0.0;
            self.progress = 0.0;
            self.duration = None;
            self.started += 1;
        }
    }

    /// The text to plan now, if any (after a new message or a speed change).
    pub fn plan_request(&self) -> Option<PlanRequest> {
        match (&self.current, self.duration) {
            (Some(text), None) => Some(PlanRequest {
                text: text.clone(),
                speed: self.speed(),
            }),
            _ => None,
        }
    }

    /// The plan asked for has `duration` seconds. Playback continues at the same fraction.
    pub fn planned(&mut self, duration: f32) {
        let d = if duration.is_finite() {
            duration.max(0.0)
        } else {
            0.0
        };
        self.t = self.progress * d;
        self.duration = Some(d);
    }

    /// Play the current message again from its start.
    pub fn replay(&mut self) {
        self.t = 0.0;
        self.progress = 0.0;
        self.paused = false;
    }

    pub fn toggle_pause(&mut self) {
        self.paused = !self.paused;
    }

    /// One speed step up (`+1`) or down (`-1`); the current message is replanned.
    pub fn step_speed(&mut self, dir: i32) {
        let new = (self.speed as i32 + dir).clamp(0, SPEEDS.len() as i32 - 1) as usize;
        if new == self.speed {
            return;
        }
        self.speed = new;
        if let Some(d) = self.duration {
            self.progress = if d > 0.0 { (self.t / d).min(1.0) } else { 0.0 };
            if self.current.is_some() {
                self.duration = None;
            }
        }
    }

    pub fn toggle_mirror(&mut self) {
        self.mirror = !self.mirror;
    }

    /// Start `text` at once in place of the current message (a tapped notification, or a
    /// replay of a message played in several parts). The queue is emptied and its texts are
    /// returned, so that the caller decides what becomes of them. Blank text changes nothing.
    pub fn play_now(&mut self, text: &str) -> Vec<String> {
        let text = text.trim();
        if text.is_empty() {
            return Vec::new();
        }
        self.current = Some(text.to_string());
        self.t = 0.0;
        self.progress = 0.0;
        self.duration = None;
        self.paused = false;
        self.started += 1;
        self.queue.drain(..).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drive(k: &mut Kiosk, dur: f32) {
        if let Some(r) = k.plan_request() {
            assert!(!r.text.is_empty());
            k.planned(dur);
        }
    }

    #[test]
    fn messages_play_in_turn() {
        let mut k = Kiosk::new();
        assert!(k.idle());
        k.push("hello world");
        k.push("   ");
        k.push("second");
        assert_eq!(k.queued(), 2);
        k.advance(0.1);
        assert_eq!(k.current(), Some("hello world"));
        assert_eq!(
            k.plan_request(),
            Some(PlanRequest {
                text: "hello world".into(),
                speed: 1.0
            })
        );
        k.advance(5.0);
        assert_eq!(k.time(), 0.0, "no time passes before the plan exists");
        k.planned(2.0);
        k.advance(1.5);
        assert!((k.time() - 1.5).abs() < 1e-6);
        k.advance(1.0);
        assert_eq!(k.time(), 2.0, "clamped to the end while holding");
        assert_eq!(k.current(), Some("hello world"));
        k.advance(1.0);
        assert_eq!(k.current(), Some("second"));
        assert_eq!(k.started, 2);
        drive(&mut k, 1.0);
        assert!(!k.idle());
        k.advance(1.0);
        assert!(k.idle());
        k.advance(10.0);
        assert_eq!(k.current(), Some("second"), "the last message stays");
    }

    #[test]
    fn pause_replay_speed_and_mirror() {
        let mut k = Kiosk::new();
        k.push("a");
        k.advance(0.0);
        drive(&mut k, 4.0);
        k.advance(1.0);
        k.toggle_pause();
        k.advance(1.0);
        assert_eq!(k.time(), 1.0);
        k.toggle_pause();
        k.advance(1.0);
        assert_eq!(k.time(), 2.0);
        // Faster: replanned, same fraction of the message played.
        k.step_speed(1);
        assert_eq!(k.speed(), 1.25);
        let r = k.plan_request().expect("replan");
        assert_eq!(r.speed, 1.25);
        k.planned(3.2);
        assert!((k.time() - 1.6).abs() < 1e-5);
        for _ in 0..10 {
            k.step_speed(1);
        }
        assert_eq!(k.speed(), 2.0);
        k.planned(2.0);
        for _ in 0..10 {
            k.step_speed(-1);
        }
        assert_eq!(k.speed(), 0.5);
        k.planned(8.0);
        k.replay();
        assert_eq!(k.time(), 0.0);
        assert!(!k.mirror);
        k.toggle_mirror();
        assert!(k.mirror);
    }

    #[test]
    fn play_now_replaces_the_current_message_and_returns_the_queue() {
        let mut k = Kiosk::new();
        k.push("a");
        k.advance(0.0);
        drive(&mut k, 4.0);
        k.advance(2.0);
        k.push("b");
        k.toggle_pause();
        assert!(k.play_now("  ").is_empty(), "blank changes nothing");
        assert_eq!(k.current(), Some("a"));
        assert_eq!(k.play_now("now"), vec!["b".to_string()]);
        assert_eq!(k.current(), Some("now"));
        assert!(!k.paused);
        assert_eq!(k.queued(), 0);
        assert_eq!(k.time(), 0.0);
        assert_eq!(k.plan_request().map(|r| r.text), Some("now".to_string()));
        drive(&mut k, 1.0);
        k.advance(0.5);
        assert!((k.time() - 0.5).abs() < 1e-6);
    }
}
