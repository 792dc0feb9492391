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

/// Messages the queue holds waiting. A reader feeding the queue ([`Kiosk::has_room`]) waits
/// while it is full rather than dropping a message or growing without bound: a kiosk fed faster
/// than it signs keeps its memory, and its source (a pipe) waits.
pub const MAX_QUEUED: usize = 32;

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
    /// Orbit added to the view preset (radians).
    pub yaw: f32,
    pub pitch: f32,
    /// Whether the window should be fullscreen.
    pub fullscreen: bool,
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
            yaw: 0.0,
            pitch: 0.0,
            fullscreen: false,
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

    /// Whether the queue has room for another message (fewer than [`MAX_QUEUED`] wait).
    pub fn has_room(&self) -> bool {
        self.queue.len() < MAX_QUEUED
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

/// A key of the player, independent of the windowing library.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Key {
    /// A printable key, as its character (letters in either case, digits, `+`, `=`, `-`).
    Char(char),
    Space,
    Left,
    Right,
    Up,
    Down,
    Escape,
}

/// What a key or gesture asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    TogglePause,
    Replay,
    /// One speed step up (+1) or down (-1).
    Speed(i32),
    View(View),
    ToggleMirror,
    ToggleFullscreen,
    /// Turn the camera by these angles (radians) around the avatar.
    Orbit {
        yaw: f32,
        pitch: f32,
    },
    Quit,
}

/// Radians one arrow key press turns the camera.
pub const ORBIT_STEP: f32 = 0.1;
/// Radians per pixel of mouse / touch drag.
pub const DRAG_RADIANS_PER_PIXEL: f32 = 0.01;
/// The camera never goes over the top or under the feet.
pub const MAX_PITCH: f32 = 1.4;

/// The key map listed by `signrt play --help`: Space pause/resume, R replay, + / - speed,
/// 1 front, 2 three-quarter, 3 side, M mirror, F fullscreen, arrows orbit, Esc or Q quit.
pub fn action_for_key(key: Key) -> Option<Action> {
    Some(match key {
        Key::Space => Action::TogglePause,
        Key::Left => Action::Orbit {
            yaw: -ORBIT_STEP,
            pitch: 0.0,
        },
        Key::Right => Action::Orbit {
            yaw: ORBIT_STEP,
            pitch: 0.0,
        },
        Key::Up => Action::Orbit {
            yaw: 0.0,
            pitch: ORBIT_STEP,
        },
        Key::Down => Action::Orbit {
            yaw: 0.0,
            pitch: -ORBIT_STEP,
        },
        Key::Escape => Action::Quit,
        Key::Char(c) => match c.to_ascii_lowercase() {
            'r' => Action::Replay,
            '+' | '=' => Action::Speed(1),
            '-' | '_' => Action::Speed(-1),
            '1' => Action::View(View::Front),
            '2' => Action::View(View::ThreeQuarter),
            '3' => Action::View(View::Side),
            'm' => Action::ToggleMirror,
            'f' => Action::ToggleFullscreen,
            'q' => Action::Quit,
            _ => return None,
        },
    })
}

/// The [`Key`] of a miniquad key code: the key map every miniquad front end (the desktop window,
/// the browser page) shares.
#[cfg(feature = "render")]
pub fn key_of(code: miniquad::KeyCode) -> Option<Key> {
    use miniquad::KeyCode;
    Some(match code {
        KeyCode::Space => Key::Space,
        KeyCode::Left => Key::Left,
        KeyCode::Right => Key::Right,
        KeyCode::Up => Key::Up,
        KeyCode::Down => Key::Down,
        KeyCode::Escape => Key::Escape,
        KeyCode::KpAdd | KeyCode::Equal => Key::Char('+'),
        KeyCode::KpSubtract | KeyCode::Minus => Key::Char('-'),
        KeyCode::Key1 | KeyCode::Kp1 => Key::Char('1'),
        KeyCode::Key2 | KeyCode::Kp2 => Key::Char('2'),
        KeyCode::Key3 | KeyCode::Kp3 => Key::Char('3'),
        KeyCode::R => Key::Char('r'),
        KeyCode::M => Key::Char('m'),
        KeyCode::F => Key::Char('f'),
        KeyCode::Q => Key::Char('q'),
        _ => return None,
    })
}

/// A mouse or touch drag of (dx, dy) pixels: dragging right turns the avatar with the pointer
/// (camera yaw decreases), dragging down raises the camera.
pub fn action_for_drag(dx: f32, dy: f32) -> Action {
    Action::Orbit {
        yaw: -dx * DRAG_RADIANS_PER_PIXEL,
        pitch: dy * DRAG_RADIANS_PER_PIXEL,
    }
}

impl Kiosk {
    /// Apply an action to the playback and view state. Returns false for [`Action::Quit`]
    /// (the app should close); fullscreen is recorded in [`Kiosk::fullscreen`] for the app to
    /// apply to its window.
    pub fn apply(&mut self, action: Action) -> bool {
        match action {
            Action::TogglePause => self.toggle_pause(),
            Action::Replay => self.replay(),
            Action::Speed(d) => self.step_speed(d),
            Action::View(v) => {
                // A preset resets the orbit: "front" means the front.
                self.view = v;
                self.yaw = 0.0;
                self.pitch = 0.0;
            }
            Action::ToggleMirror => self.toggle_mirror(),
            Action::ToggleFullscreen => self.fullscreen = !self.fullscreen,
            Action::Orbit { yaw, pitch } => {
                if yaw.is_finite() && pitch.is_finite() {
                    self.yaw += yaw;
                    self.pitch = (self.pitch + pitch).clamp(-MAX_PITCH, MAX_PITCH);
                }
            }
            Action::Quit => return false,
        }
        true
    }

    /// The camera for the current view, orbit and mirror.
    pub fn camera(&self) -> crate::render::Camera {
        let mut c = crate::render::Camera::preset(self.view).with_mirror(self.mirror);
        c.yaw += self.yaw;
        c.pitch = (c.pitch + self.pitch).clamp(-MAX_PITCH, MAX_PITCH);
        c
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

    #[test]
    fn every_listed_key_does_what_help_says() {
        let mut k = Kiosk::new();
        k.push("a");
        k.advance(0.0);
        drive(&mut k, 4.0);
        k.advance(2.0);
        let key = |k: &mut Kiosk, key: Key| {
            let a = action_for_key(key).unwrap_or_else(|| panic!("{key:?} is unmapped"));
            k.apply(a)
        };
        // Space: pause and resume.
        assert!(key(&mut k, Key::Space));
        assert!(k.paused);
        k.advance(1.0);
        assert_eq!(k.time(), 2.0);
        key(&mut k, Key::Space);
        assert!(!k.paused);
        // + and - (and = / keypad forms): speed steps, replanned.
        key(&mut k, Key::Char('+'));
        assert_eq!(k.speed(), 1.25);
        assert!(k.plan_request().is_some());
        k.planned(3.2);
        key(&mut k, Key::Char('='));
        assert_eq!(k.speed(), 1.5);
        k.planned(2.7);
        key(&mut k, Key::Char('-'));
        key(&mut k, Key::Char('-'));
        assert_eq!(k.speed(), 1.0);
        k.planned(4.0);
        // R: replay from the start.
        assert!(k.time() > 0.0);
        key(&mut k, Key::Char('r'));
        assert_eq!(k.time(), 0.0);
        // 1 / 2 / 3: camera presets; each gives a different camera.
        key(&mut k, Key::Char('2'));
        assert_eq!(k.view, View::ThreeQuarter);
        let three_quarter = k.camera();
        key(&mut k, Key::Char('3'));
        assert_eq!(k.view, View::Side);
        let side = k.camera();
        key(&mut k, Key::Char('1'));
        assert_eq!(k.view, View::Front);
        let front = k.camera();
        assert_ne!(front.yaw, side.yaw);
        assert_ne!(front.yaw, three_quarter.yaw);
        assert_ne!(side.yaw, three_quarter.yaw);
        // M: mirror on and off, carried to the camera.
        key(&mut k, Key::Char('M'));
        assert!(k.mirror && k.camera().mirror);
        key(&mut k, Key::Char('m'));
        assert!(!k.mirror && !k.camera().mirror);
        // F: fullscreen toggles.
        key(&mut k, Key::Char('f'));
        assert!(k.fullscreen);
        key(&mut k, Key::Char('F'));
        assert!(!k.fullscreen);
        // Arrows orbit; a preset resets the orbit.
        key(&mut k, Key::Right);
        key(&mut k, Key::Up);
        assert!((k.camera().yaw - (front.yaw + ORBIT_STEP)).abs() < 1e-6);
        assert!((k.camera().pitch - (front.pitch + ORBIT_STEP)).abs() < 1e-6);
        key(&mut k, Key::Left);
        key(&mut k, Key::Down);
        assert!((k.camera().yaw - front.yaw).abs() < 1e-6);
        key(&mut k, Key::Left);
        key(&mut k, Key::Char('1'));
        assert_eq!(k.camera().yaw, front.yaw);
        // Esc and Q quit; other keys do nothing.
        assert!(!key(&mut k, Key::Escape));
        assert!(!key(&mut k, Key::Char('q')));
        assert_eq!(action_for_key(Key::Char('z')), None);
    }

    #[test]
    fn drag_orbits_and_pitch_is_clamped() {
        let mut k = Kiosk::new();
        let front = k.camera();
        k.apply(action_for_drag(50.0, 0.0));
        assert!((k.camera().yaw - (front.yaw - 0.5)).abs() < 1e-6);
        for _ in 0..100 {
            k.apply(action_for_drag(0.0, 40.0));
        }
        assert!(k.camera().pitch <= MAX_PITCH);
        assert!(k.camera().pitch > 1.0);
        for _ in 0..200 {
            k.apply(action_for_drag(0.0, -40.0));
        }
        assert!(k.camera().pitch >= -MAX_PITCH);
        assert!(k.camera().pitch < -1.0);
        k.apply(action_for_drag(f32::NAN, 0.0));
        assert!(k.camera().yaw.is_finite());
    }
}
