//! What the phone app holds outside the GL context: the dictionary (read in place, opened once
//! per process), the player, the playback queue and the message being signed. The GL side
//! ([`crate::stage`]) is rebuilt whenever Android gives a new context; this state is not.
//!
//! Per frame the stage calls [`App::update`] (time, inbox → queue, planning) and then
//! [`App::pose`]. Touch goes through [`controls::hit`] to [`App::control`]; activity pause and
//! resume to [`App::on_pause`] / [`App::on_resume`].

use std::sync::atomic::{AtomicUsize, Ordering};

use signrt::format::{Archive, ArchiveError};
use signrt::kiosk::Kiosk;
use signrt::mouthing::MouthingMode;
use signrt::plan::Plan;
use signrt::signer::SignerError;
use signrt::skeleton::Transform;
use signrt::text::TextPlan;
use signrt::Avatar;

use crate::inbox::{Inbox, Message};

/// Heap the phone app may hold (dictionary state, player with its clip cache, plans, a full
/// SMS queue of the longest messages); `tests/memory.rs` holds it. The dictionary itself is
/// mapped from the APK and GL buffers live in the driver: neither is heap.
pub const HEAP_BUDGET_BYTES: usize = 8 << 20;

/// How often a dictionary was opened in this process (the life-cycle test holds it at one).
static OPENS: AtomicUsize = AtomicUsize::new(0);

pub fn dictionary_opens() -> usize {
    OPENS.load(Ordering::SeqCst)
}

/// Why the app cannot start: the dictionary does not open, or holds no usable avatar or
/// lexicon. Shown on screen and in the log, never a panic.
#[derive(Debug)]
pub enum AppError {
    Archive(ArchiveError),
    Signer(SignerError),
}

impl std::error::Error for AppError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            AppError::Archive(e) => Some(e),
            AppError::Signer(e) => Some(e),
        }
    }
}

impl std::fmt::Display for AppError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AppError::Archive(e) => write!(f, "dictionary: {e}"),
            AppError::Signer(e) => write!(f, "dictionary: {e}"),
        }
    }
}

/// The archive's motion on the avatar: `signrt::signer::Signer` (the chain `signrt play` uses) on
/// a process-wide archive.
pub struct Signer {
    inner: signrt::signer::Signer<'static>,
}

impl Signer {
    /// `bytes` must stay valid for the process: on the phone they are the APK asset's mapped
    /// buffer (see `android.rs`), in tests the embedded default dictionary.
    pub fn open(bytes: &'static [u8]) -> Result<Signer, AppError> {
        let archive = Archive::open(bytes).map_err(AppError::Archive)?;
        // One archive per process, reached from the player for the rest of it.
        let archive: &'static Archive<'static> = Box::leak(Box::new(archive));
        let inner = signrt::signer::Signer::new(archive).map_err(AppError::Signer)?;
        OPENS.fetch_add(1, Ordering::SeqCst);
        Ok(Signer { inner })
    }

    /// The dictionary (the bench mode measures the same one).
    pub fn archive(&self) -> &'static Archive<'static> {
        self.inner.archive
    }

    /// The avatar the palette is for (its mesh goes to the GPU on each new GL context).
    pub fn avatar(&self) -> &Avatar {
        &self.inner.avatar
    }

    pub fn plan(&mut self, text: &str, speed: f32) -> Result<TextPlan, SignerError> {
        self.inner.plan_glossed(text, speed)
    }

    /// How much the mouth says in the plans made from now on.
    pub fn mouthing(&self) -> MouthingMode {
        self.inner.text_options.mouthing
    }

    pub fn set_mouthing(&mut self, mode: MouthingMode) {
        self.inner.text_options.mouthing = mode;
    }

    /// Skinning palette of the avatar at `t` seconds into `plan`.
    pub fn pose(&mut self, plan: &Plan, t: f32) -> Result<&[Transform], SignerError> {
        self.inner.pose(plan, t)
    }

    /// Palette and face weights at `t` seconds into `plan` (what the stage draws).
    pub fn frame(
        &mut self,
        plan: &Plan,
        t: f32,
    ) -> Result<(&[Transform], &signrt::face::FaceWeights), SignerError> {
        self.inner.frame(plan, t)
    }

    /// Moves the avatar's clock (blinks, breathing) on by `dt` seconds.
    pub fn advance_clock(&mut self, dt: f32) {
        self.inner.advance_clock(dt);
    }

    /// Bytes of decoded clips the player holds (bounded by its cache).
    pub fn cached_bytes(&self) -> usize {
        self.inner.player.cached_bytes()
    }
}

/// What a tap on the control bar (or the picture) does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    Replay,
    Slower,
    PauseResume,
    Faster,
    Mirror,
    /// The mouthing setting, in turn full → reduced → off → full (`signrt --mouthing`).
    Mouth,
}

/// The touch layout: a bar of six buttons along the bottom, the picture above it.
pub mod controls {
    use super::Control;

    pub const BUTTONS: [(Control, &str); 6] = [
        (Control::Replay, "REPLAY"),
        (Control::Slower, "SLOWER"),
        (Control::PauseResume, "PAUSE"),
        (Control::Faster, "FASTER"),
        (Control::Mirror, "MIRROR"),
        (Control::Mouth, "MOUTH"),
    ];

    /// Font pixel scale for a `w`×`h` screen: the longest label (6 characters of 6 px) and
    /// its margins fit a button's share of the width; no more than the height allows.
    pub fn scale(w: f32, h: f32) -> u32 {
        let by_width = (w / BUTTONS.len() as f32 / 44.0).floor();
        let by_height = (h / 160.0).floor();
        by_width.min(by_height).max(1.0) as u32
    }

    /// Height in pixels of the bar (one subtitle strip: 13 font pixels).
    pub fn bar_height(w: f32, h: f32) -> f32 {
        13.0 * scale(w, h) as f32
    }

    /// Button `i`'s rectangle as (x, width), in pixels from the left.
    pub fn button_x(i: usize, w: f32) -> (f32, f32) {
        let bw = w / BUTTONS.len() as f32;
        ((i as f32 * bw).floor(), bw.floor())
    }

    /// The control under a tap at (`x`, `y`) (pixels, y down) on a `w`×`h` screen. The touch
    /// target is half again as tall as the drawn bar, for fingers; a tap on the picture
    /// pauses or resumes.
    pub fn hit(x: f32, y: f32, w: f32, h: f32) -> Option<Control> {
        if !(x.is_finite() && y.is_finite()) || x < 0.0 || y < 0.0 || x > w || y > h {
            return None;
        }
        if y >= h - 1.5 * bar_height(w, h) {
            let i = ((x / w) * BUTTONS.len() as f32) as usize;
            Some(BUTTONS[i.min(BUTTONS.len() - 1)].0)
        } else {
            Some(Control::PauseResume)
        }
    }
}

/// The message being signed: its chunks and how many went into the kiosk queue.
struct Current {
    message: Message,
    chunks: Vec<String>,
    pushed: usize,
}

/// Playback of queued messages, independent of GL.
pub struct App {
    pub signer: Signer,
    pub kiosk: Kiosk,
    current: Option<Current>,
    plan: Option<TextPlan>,
    /// The activity is paused (in the background): time stands still, messages keep queueing.
    background: bool,
    /// GL contexts this state has been drawn with (one per miniquad start).
    gl_contexts: u32,
    /// The last planning failure, shown on screen until the next message.
    pub error: Option<String>,
    empty: Plan,
}

impl App {
    pub fn new(signer: Signer) -> App {
        App {
            signer,
            kiosk: Kiosk::new(),
            current: None,
            plan: None,
            background: false,
            gl_contexts: 0,
            error: None,
            empty: Plan::empty(),
        }
    }

    /// A new GL context will draw this state (its resources are the stage's, made anew).
    pub fn attach_gl(&mut self) -> u32 {
        self.gl_contexts += 1;
        self.gl_contexts
    }

    pub fn gl_contexts(&self) -> u32 {
        self.gl_contexts
    }

    pub fn on_pause(&mut self) {
        self.background = true;
    }

    pub fn on_resume(&mut self) {
        self.background = false;
    }

    pub fn in_background(&self) -> bool {
        self.background
    }

    /// The message playing (or last played).
    pub fn message(&self) -> Option<&Message> {
        self.current.as_ref().map(|c| &c.message)
    }

    /// Which chunk of the message plays, and how many it has (1-based; (0, 0) when none).
    pub fn chunk(&self) -> (usize, usize) {
        match &self.current {
            Some(c) => ((c.pushed - self.kiosk.queued()).max(1), c.chunks.len()),
            None => (0, 0),
        }
    }

    fn start(&mut self, message: Message, now: bool) {
        let chunks: Vec<String> = message.chunks().into_iter().map(String::from).collect();
        let Some(first) = chunks.first() else {
            return;
        };
        if now {
            // Whatever the kiosk had queued were later chunks of the old message.
            let _ = self.kiosk.play_now(first);
        } else {
            self.kiosk.push(first);
        }
        self.error = None;
        self.current = Some(Current {
            message,
            chunks,
            pushed: 1,
        });
    }

    /// Play `message` at once (a tapped notification).
    pub fn open_now(&mut self, message: Message) {
        self.start(message, true);
    }

    /// Advance `dt` seconds (not in the background), move the next chunk or message into the
    /// kiosk, plan what it asks for.
    pub fn update(&mut self, dt: f32, inbox: &mut Inbox) {
        if let Some(m) = inbox.take_play_now() {
            self.open_now(m);
        }
        if !self.background {
            self.kiosk.advance(dt);
            self.signer.advance_clock(dt);
        }
        let more = self
            .current
            .as_ref()
            .is_some_and(|c| c.pushed < c.chunks.len());
        if more {
            if self.kiosk.queued() == 0 {
                if let Some(c) = self.current.as_mut() {
                    self.kiosk.push(&c.chunks[c.pushed]);
                    c.pushed += 1;
                }
            }
        } else if self.kiosk.idle() {
            // The last chunk has played to its end: the next message follows (the kiosk holds
            // the last pose for a moment first).
            if let Some(m) = inbox.pop() {
                self.start(m, false);
            }
        }
        if let Some(req) = self.kiosk.plan_request() {
            match self.signer.plan(&req.text, req.speed) {
                Ok(p) => {
                    self.kiosk.planned(p.plan.duration);
                    self.plan = Some(p);
                }
                Err(e) => {
                    // Shown on screen; the message is skipped, not the app.
                    self.error = Some(e.to_string());
                    self.plan = None;
                    self.kiosk.planned(0.0);
                }
            }
        }
    }

    pub fn control(&mut self, c: Control) {
        match c {
            Control::Replay => {
                // From the message's first chunk, not only the one playing.
                if let Some(cur) = self.current.as_mut() {
                    let _ = self.kiosk.play_now(&cur.chunks[0]);
                    cur.pushed = 1;
                } else {
                    self.kiosk.replay();
                }
            }
            Control::Slower => self.kiosk.step_speed(-1),
            Control::Faster => self.kiosk.step_speed(1),
            Control::PauseResume => self.kiosk.toggle_pause(),
            Control::Mirror => self.kiosk.toggle_mirror(),
            Control::Mouth => {
                let next = match self.signer.mouthing() {
                    MouthingMode::Full => MouthingMode::Reduced,
                    MouthingMode::Reduced => MouthingMode::Off,
                    MouthingMode::Off => MouthingMode::Full,
                };
                self.signer.set_mouthing(next);
                // The part playing is planned again, from its start, with the new setting.
                // (play_now empties the kiosk's queue: the later parts follow as after a replay.)
                let part = self.chunk().0.saturating_sub(1);
                if let Some(cur) = self.current.as_mut() {
                    let part = part.min(cur.chunks.len() - 1);
                    let _ = self.kiosk.play_now(&cur.chunks[part]);
                    cur.pushed = part + 1;
                }
            }
        }
    }

    /// Avatar palette for this frame (the rest pose before the first message).
    pub fn pose(&mut self) -> Result<&[Transform], SignerError> {
        let t = self.kiosk.time();
        match &self.plan {
            Some(p) => self.signer.pose(&p.plan, t),
            None => self.signer.pose(&self.empty, 0.0),
        }
    }

    /// Avatar palette and face for this frame (rest pose, neutral face before the first
    /// message).
    pub fn frame(&mut self) -> Result<(&[Transform], &signrt::face::FaceWeights), SignerError> {
        let t = self.kiosk.time();
        match &self.plan {
            Some(p) => self.signer.frame(&p.plan, t),
            None => self.signer.frame(&self.empty, 0.0),
        }
    }

    /// The subtitle: the part of the message playing, as the window and the browser show it
    /// (`signrt::subtitle`): the text itself with the word on the hands marked, a spelled word's
    /// letters after it. Returns the byte range of the mark (to highlight).
    pub fn subtitle(&self, out: &mut String) -> Option<std::ops::Range<usize>> {
        out.clear();
        if let Some(e) = &self.error {
            out.push_str("CANNOT SIGN: ");
            out.push_str(e);
            return None;
        }
        let tp = self.plan.as_ref()?;
        let text = self.kiosk.current()?;
        signrt::subtitle::subtitle_line_marked(
            out,
            text,
            tp,
            &self.signer.inner.lexicon,
            self.kiosk.time(),
        )
    }

    /// The status strip: sender, part, waiting messages, speed, pause, mirror, overflow.
    pub fn status(&self, inbox: &Inbox, out: &mut String) {
        use std::fmt::Write;
        out.clear();
        match self.message() {
            Some(m) => {
                let _ = write!(out, "FROM {}", m.sender);
                let (i, n) = self.chunk();
                if n > 1 {
                    let _ = write!(out, " {i}/{n}");
                }
            }
            None => out.push_str("WAITING FOR SMS"),
        }
        if inbox.pending() > 0 {
            let _ = write!(out, "  +{} WAITING", inbox.pending());
        }
        if self.kiosk.speed() != 1.0 {
            let _ = write!(out, "  x{}", self.kiosk.speed());
        }
        if self.kiosk.paused {
            out.push_str("  PAUSED");
        }
        if self.kiosk.mirror {
            out.push_str("  MIRROR");
        }
        if self.signer.mouthing() != MouthingMode::Full {
            let _ = write!(
                out,
                "  MOUTH {}",
                self.signer.mouthing().name().to_uppercase()
            );
        }
        if inbox.overflowed() > 0 {
            let _ = write!(out, "  {} NOT QUEUED", inbox.overflowed());
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::inbox::{Delivery, SmsPart};

    pub(crate) static DICT: &[u8] = include_bytes!("../../assets/default.sign");

    pub(crate) fn app() -> App {
        App::new(Signer::open(DICT).expect("default dictionary"))
    }

    fn sms(inbox: &mut Inbox, sender: &str, body: &str) -> Vec<Delivery> {
        inbox.deliver(&[SmsPart {
            sender,
            body,
            timestamp_ms: 0,
        }])
    }

    /// Run frames of `dt` until `f` holds (at most `max` seconds); the seconds it took.
    fn run_until(
        app: &mut App,
        inbox: &mut Inbox,
        dt: f32,
        max: f32,
        f: impl Fn(&App) -> bool,
    ) -> f32 {
        let mut t = 0.0;
        while !f(app) {
            assert!(t < max, "condition not reached in {max} s");
            app.update(dt, inbox);
            t += dt;
        }
        t
    }

    #[test]
    fn messages_arriving_during_playback_play_in_order_none_dropped() {
        let mut app = app();
        let mut inbox = Inbox::new(1);
        sms(&mut inbox, "+1", "你好");
        app.update(0.0, &mut inbox);
        app.update(0.0, &mut inbox);
        assert_eq!(app.message().map(|m| m.text.as_str()), Some("你好"));
        // Three more arrive while the first one plays; record what starts, frame by frame.
        app.update(0.1, &mut inbox);
        for body in ["谢谢", "我明天去北京", "再见"] {
            sms(&mut inbox, "+2", body);
            app.update(0.1, &mut inbox);
        }
        assert_eq!(inbox.pending(), 3);
        assert_eq!(
            app.message().map(|m| m.text.as_str()),
            Some("你好"),
            "not cut off"
        );
        let mut seen = vec![app.kiosk.current().unwrap_or("").to_string()];
        for _ in 0..(30 * 120) {
            app.update(1.0 / 30.0, &mut inbox);
            let now = app.kiosk.current().unwrap_or("");
            if seen.last().map(String::as_str) != Some(now) {
                seen.push(now.to_string());
            }
        }
        assert_eq!(seen, ["你好", "谢谢", "我明天去北京", "再见"]);
        assert_eq!(app.kiosk.started, 4, "each message started once");
        assert_eq!(inbox.pending(), 0);
        assert!(app.error.is_none(), "{:?}", app.error);
    }

    #[test]
    fn the_archive_needs_no_alignment() {
        // In the APK the asset starts wherever zipalign put it (a multiple of 4 only).
        let mut v = vec![0u8; DICT.len() + 3];
        v[3..].copy_from_slice(DICT);
        let bytes: &'static [u8] = &Box::leak(v.into_boxed_slice())[3..];
        assert_eq!(bytes.as_ptr() as usize % 2, 1, "an odd address");
        let mut app = App::new(Signer::open(bytes).expect("open at an odd address"));
        let mut inbox = Inbox::new(1);
        sms(&mut inbox, "+1", "你好");
        for _ in 0..4 {
            app.update(0.2, &mut inbox);
        }
        assert!(app.error.is_none());
        assert!(app.pose().is_ok());
    }

    #[test]
    fn order_is_observed_frame_by_frame() {
        let mut app = app();
        let mut inbox = Inbox::new(1);
        for body in ["一", "二", "三", "四", "五"] {
            sms(&mut inbox, "+1", body);
        }
        let mut seen: Vec<String> = Vec::new();
        for _ in 0..(30 * 60) {
            app.update(1.0 / 30.0, &mut inbox);
            if let Some(m) = app.message() {
                if seen.last() != Some(&m.text) {
                    seen.push(m.text.clone());
                }
            }
        }
        assert_eq!(seen, ["一", "二", "三", "四", "五"]);
    }

    #[test]
    fn long_messages_play_every_chunk_in_turn() {
        let mut app = app();
        let mut inbox = Inbox::new(1);
        // Three chunks' worth of letters and words.
        let body = "hello ".repeat(crate::inbox::CHUNK_CHARS * 3 / 6 - 1);
        sms(&mut inbox, "+1", &body);
        let mut chunks_seen = Vec::new();
        for _ in 0..(30 * 600) {
            app.update(0.1, &mut inbox);
            let c = app.chunk();
            if chunks_seen.last() != Some(&c) {
                chunks_seen.push(c);
            }
            if c.0 == c.1 && c.1 > 0 && app.kiosk.idle() {
                break;
            }
        }
        assert_eq!(chunks_seen, vec![(1, 3), (2, 3), (3, 3)]);
        assert!(app.error.is_none());
        // Replay goes back to the first chunk.
        app.control(Control::Replay);
        app.update(0.0, &mut inbox);
        assert_eq!(app.chunk(), (1, 3));
        assert_eq!(app.kiosk.time(), 0.0);
    }

    #[test]
    fn background_stops_time_but_not_the_queue() {
        let mut app = app();
        let mut inbox = Inbox::new(1);
        sms(&mut inbox, "+1", "你好");
        app.update(0.0, &mut inbox);
        app.update(0.0, &mut inbox);
        app.update(0.5, &mut inbox);
        let t = app.kiosk.time();
        assert!(t > 0.0);
        app.on_pause();
        for body in ["谢谢", "再见"] {
            sms(&mut inbox, "+1", body);
        }
        for _ in 0..100 {
            app.update(0.25, &mut inbox);
        }
        assert_eq!(app.kiosk.time(), t, "no signing while nobody sees it");
        assert_eq!(inbox.pending(), 2, "queued, not started, not dropped");
        app.on_resume();
        app.update(0.1, &mut inbox);
        assert!(app.kiosk.time() > t);
        run_until(&mut app, &mut inbox, 0.1, 60.0, |a| {
            a.message().map(|m| m.text.as_str()) == Some("再见")
        });
    }

    #[test]
    fn touch_controls_replay_speed_mirror_pause() {
        let (w, h) = (1080.0, 2340.0);
        let bar = controls::bar_height(w, h);
        let y = h - bar / 2.0;
        let n = controls::BUTTONS.len() as f32;
        let tap = |i: usize| controls::hit((i as f32 + 0.5) * w / n, y, w, h);
        assert_eq!(tap(0), Some(Control::Replay));
        assert_eq!(tap(1), Some(Control::Slower));
        assert_eq!(tap(2), Some(Control::PauseResume));
        assert_eq!(tap(3), Some(Control::Faster));
        assert_eq!(tap(4), Some(Control::Mirror));
        assert_eq!(tap(5), Some(Control::Mouth));
        assert_eq!(controls::hit(w, h, w, h), Some(Control::Mouth), "edge");
        assert_eq!(
            controls::hit(w / 2.0, h / 3.0, w, h),
            Some(Control::PauseResume)
        );
        assert_eq!(controls::hit(-1.0, 0.0, w, h), None);
        assert_eq!(controls::hit(f32::NAN, 0.0, w, h), None);
        // The longest label fits its button.
        let s = controls::scale(w, h) as f32;
        assert!(6.0 * 6.0 * s + 4.0 * s <= controls::button_x(0, w).1);

        let mut app = app();
        let mut inbox = Inbox::new(1);
        sms(&mut inbox, "+1", "我明天去北京");
        app.update(0.0, &mut inbox);
        app.update(0.0, &mut inbox);
        app.update(1.0, &mut inbox);
        app.control(Control::Faster);
        app.update(0.0, &mut inbox);
        assert_eq!(app.kiosk.speed(), 1.25);
        app.control(Control::Slower);
        app.control(Control::Slower);
        app.update(0.0, &mut inbox);
        assert_eq!(app.kiosk.speed(), 0.75);
        app.control(Control::Mirror);
        assert!(app.kiosk.mirror);
        app.control(Control::PauseResume);
        let t = app.kiosk.time();
        app.update(1.0, &mut inbox);
        assert_eq!(app.kiosk.time(), t);
        app.control(Control::Replay);
        app.update(0.0, &mut inbox);
        assert_eq!(app.kiosk.time(), 0.0);
        assert!(!app.kiosk.paused, "replay plays");
        let mut s = String::new();
        app.status(&inbox, &mut s);
        assert_eq!(s, "FROM +1  x0.75  MIRROR");
        // MOUTH: full -> reduced -> off, each planned again at once, then full again.
        for (want, said) in [("  MOUTH REDUCED", 1), ("  MOUTH OFF", 0)] {
            app.control(Control::Mouth);
            app.update(0.0, &mut inbox);
            app.status(&inbox, &mut s);
            assert_eq!(s, format!("FROM +1  x0.75  MIRROR{want}"));
            let plan = &app.plan.as_ref().unwrap().plan;
            assert!(plan.mouthing.syllables.len() <= said * plan.items.len());
            assert_eq!(plan.mouthing.is_empty(), said == 0);
        }
        app.control(Control::Mouth);
        app.update(0.0, &mut inbox);
        assert_eq!(app.signer.mouthing(), MouthingMode::Full);
        app.update(0.5, &mut inbox);
        let mark = app.subtitle(&mut s);
        assert!(s.starts_with("我明天去北京"), "the message itself: {s:?}");
        if let Some(m) = mark {
            assert!(!s[m.clone()].is_empty() && !s[m].contains('-'), "{s:?}");
        }
        assert!(app.pose().is_ok());
        let (palette, face) = app.frame().unwrap();
        assert!(!palette.is_empty() && face.iter().all(|w| w.is_finite()));
    }
}
