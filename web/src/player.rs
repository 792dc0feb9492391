//! The browser player's state without GL: what the page's controls ask for ([`Command`]), the
//! playback state they change (the desktop player's [`Kiosk`]: pause, replay, speed steps, view,
//! mirror), the plan being played (text, or one sign of the dictionary for the review page) and the
//! pose and subtitle line of the moment. The miniquad stage draws it; tests drive it on the host.

use serde_json::{json, Value};
use signrt::format::Archive;
use signrt::kiosk::{Action, Kiosk, HOLD_AFTER, SPEEDS};
use signrt::plan::{self, Plan, PlanInput, PlanOptions, SignKind};
use signrt::render::View;
use signrt::signer::{Signer, SignerError};
use signrt::subtitle::subtitle_line_marked;
use signrt::text::TextPlan;
use signrt::Transform;

/// What the page asks the player to do.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Sign this text now (what was playing stops).
    Play(String),
    /// Play clip `index` of the archive alone (the review page).
    PlaySign(usize),
    /// Playback speed; the nearest of the player's steps ([`SPEEDS`], 0.5 to 2) is taken.
    Speed(f32),
    View(View),
    Mirror(bool),
    Subtitles(bool),
    /// Start the message again after it has ended and held (the review page loops the sign).
    Loop(bool),
    Pause(bool),
    TogglePause,
    Replay,
    /// Spell words whose sign reviewers judged wrong; the message playing is planned again.
    SpellRejected(bool),
    /// How much the mouth says (`full`, `reduced`, `off`); the message playing is planned again.
    Mouthing(signrt::mouthing::MouthingMode),
    /// A key or drag of the desktop player's map (orbit, view presets, speed steps, …).
    Action(Action),
}

/// The commands of one JSON object from the page, in a fixed order (settings before playing, so
/// that `{"speed": 0.5, "play": "你好"}` plays at half speed): `speed` (number), `view` (`front`,
/// `three-quarter`, `side`), `mirror`, `subtitles`, `loop`, `spell_rejected`, `pause` (booleans),
/// `mouthing` (`full`, `reduced`, `off`), `toggle_pause`, `replay` (true), `sign` (clip index), `play` (text). Unknown keys are errors.
pub fn parse_commands(v: &Value) -> Result<Vec<Command>, String> {
    let map = v.as_object().ok_or("a command is a JSON object")?;
    const KEYS: [&str; 12] = [
        "speed",
        "view",
        "mirror",
        "subtitles",
        "loop",
        "spell_rejected",
        "mouthing",
        "pause",
        "toggle_pause",
        "replay",
        "sign",
        "play",
    ];
    if let Some(k) = map.keys().find(|k| !KEYS.contains(&k.as_str())) {
        return Err(format!(
            "unknown command {k:?} (known: {})",
            KEYS.join(", ")
        ));
    }
    let flag = |k: &str, x: &Value| {
        x.as_bool()
            .ok_or_else(|| format!("{k}: expected true or false, got {x}"))
    };
    let mut out = Vec::new();
    for k in KEYS {
        let Some(x) = map.get(k) else { continue };
        out.push(match k {
            "speed" => Command::Speed(
                x.as_f64()
                    .filter(|s| (0.5..=2.0).contains(s))
                    .ok_or_else(|| format!("speed: expected 0.5 to 2, got {x}"))?
                    as f32,
            ),
            "view" => {
                Command::View(x.as_str().and_then(parse_view).ok_or_else(|| {
                    format!("view: expected front, three-quarter or side, got {x}")
                })?)
            }
            "mirror" => Command::Mirror(flag(k, x)?),
            "subtitles" => Command::Subtitles(flag(k, x)?),
            "loop" => Command::Loop(flag(k, x)?),
            "spell_rejected" => Command::SpellRejected(flag(k, x)?),
            "mouthing" => Command::Mouthing(
                x.as_str()
                    .and_then(signrt::mouthing::MouthingMode::from_name)
                    .ok_or_else(|| format!("mouthing: expected full, reduced or off, got {x}"))?,
            ),
            "pause" => Command::Pause(flag(k, x)?),
            "toggle_pause" => Command::TogglePause,
            "replay" => Command::Replay,
            "sign" => Command::PlaySign(
                x.as_u64()
                    .ok_or_else(|| format!("sign: expected an entry index, got {x}"))?
                    as usize,
            ),
            _ => Command::Play(
                x.as_str()
                    .ok_or_else(|| format!("play: expected text, got {x}"))?
                    .to_string(),
            ),
        });
    }
    Ok(out)
}

/// The view named as the URL and the desktop player's `--view` name it.
pub fn parse_view(s: &str) -> Option<View> {
    match s.trim().to_ascii_lowercase().as_str() {
        "front" | "1" => Some(View::Front),
        "three-quarter" | "threequarter" | "3/4" | "2" => Some(View::ThreeQuarter),
        "side" | "3" => Some(View::Side),
        _ => None,
    }
}

pub fn view_name(v: View) -> &'static str {
    match v {
        View::Front => "front",
        View::ThreeQuarter => "three-quarter",
        View::Side => "side",
    }
}

/// Seconds a looping sign rests on its last pose before it starts again (on top of the
/// kiosk's own hold).
pub const LOOP_PAUSE: f32 = 0.3;

/// What the stage draws of one frame.
pub struct WebFrame<'a> {
    pub palette: &'a [Transform],
    pub face: &'a signrt::face::FaceWeights,
    /// The subtitle line (empty when subtitles are off or no message plays).
    pub line: &'a str,
    /// The byte range of `line` on the hands (the word signed, or the letter spelled).
    pub mark: std::ops::Range<usize>,
}

pub struct WebPlayer {
    pub signer: Signer<'static>,
    pub kiosk: Kiosk,
    plan: Option<TextPlan>,
    /// The clip played alone (review page), while it is the message.
    sign: Option<usize>,
    pub subtitles: bool,
    pub looping: bool,
    /// Seconds the kiosk has been idle at the end of the message (for looping).
    idle_for: f32,
    line: String,
    /// The mark of `line` at the last frame (the status reports it).
    mark: std::ops::Range<usize>,
    /// The last planning error, shown by the page.
    pub error: Option<String>,
    empty: Plan,
}

impl WebPlayer {
    pub fn new(archive: &'static Archive<'static>) -> Result<WebPlayer, SignerError> {
        Ok(WebPlayer {
            signer: Signer::new(archive)?,
            kiosk: Kiosk::new(),
            plan: None,
            sign: None,
            subtitles: true,
            looping: false,
            idle_for: 0.0,
            line: String::new(),
            mark: 0..0,
            error: None,
            empty: Plan::empty(),
        })
    }

    pub fn apply(&mut self, command: Command) {
        match command {
            Command::Play(text) => {
                self.sign = None;
                self.kiosk.play_now(&text);
            }
            Command::PlaySign(index) => match self.signer.archive.clips().get(index) {
                Some(c) => {
                    self.sign = Some(index);
                    self.kiosk.play_now(&c.gloss);
                }
                None => self.error = Some(format!("no sign {index} in the dictionary")),
            },
            Command::Speed(s) => self.set_speed(s),
            Command::View(v) => {
                self.kiosk.apply(Action::View(v));
            }
            Command::Mirror(m) => self.kiosk.mirror = m,
            Command::Subtitles(s) => self.subtitles = s,
            Command::Loop(l) => self.looping = l,
            Command::Pause(p) => self.kiosk.paused = p,
            Command::TogglePause => self.kiosk.toggle_pause(),
            Command::Replay => {
                self.kiosk.replay();
                self.idle_for = 0.0;
            }
            Command::SpellRejected(s) => {
                if self.signer.text_options.spell_rejected != s {
                    self.signer.text_options.spell_rejected = s;
                    self.replan();
                }
            }
            Command::Mouthing(m) => {
                if self.signer.text_options.mouthing != m {
                    self.signer.text_options.mouthing = m;
                    self.replan();
                }
            }
            // Quit means nothing in a page; fullscreen is the stage's to apply.
            Command::Action(a) => {
                self.kiosk.apply(a);
            }
        }
    }

    /// The message playing (not a single sign of the review page) planned again with the new
    /// text options.
    fn replan(&mut self) {
        if let (Some(text), None) = (self.kiosk.current().map(str::to_string), self.sign) {
            self.kiosk.play_now(&text);
        }
    }

    /// The kiosk's speed step nearest to `speed` (NaN and infinities are ignored).
    fn set_speed(&mut self, speed: f32) {
        if !speed.is_finite() {
            return;
        }
        let target = SPEEDS
            .iter()
            .copied()
            .min_by(|a, b| (a - speed).abs().total_cmp(&(b - speed).abs()))
            .unwrap_or(1.0);
        while self.kiosk.speed() < target - 1e-3 {
            self.kiosk.step_speed(1);
        }
        while self.kiosk.speed() > target + 1e-3 {
            self.kiosk.step_speed(-1);
        }
    }

    /// Time moves on by `dt` seconds; the message is planned when the kiosk asks for a plan, and
    /// started again when looping and it has ended.
    pub fn advance(&mut self, dt: f32) {
        // The life layer (blinks, breathing) goes on while paused and between messages, as in
        // the desktop player.
        self.signer.advance_clock(dt);
        self.kiosk.advance(dt);
        if let Some(req) = self.kiosk.plan_request() {
            let planned = match self.sign {
                Some(clip) => self.plan_sign(clip, req.speed),
                None => self
                    .signer
                    .plan_glossed(&req.text, req.speed)
                    .map_err(|e| e.to_string()),
            };
            match planned {
                Ok(p) => {
                    self.kiosk.planned(p.plan.duration);
                    self.plan = Some(p);
                    self.error = None;
                }
                Err(e) => {
                    self.kiosk.planned(0.0);
                    self.plan = None;
                    self.error = Some(e);
                }
            }
            self.idle_for = 0.0;
        }
        if self.kiosk.idle() && self.kiosk.current().is_some() && !self.kiosk.paused {
            self.idle_for += dt.max(0.0);
            if self.looping && self.idle_for >= HOLD_AFTER + LOOP_PAUSE {
                self.kiosk.replay();
                self.idle_for = 0.0;
            }
        } else {
            self.idle_for = 0.0;
        }
    }

    /// One sign of the dictionary alone, as the planner plays a one-word message.
    fn plan_sign(&mut self, clip: usize, speed: f32) -> Result<TextPlan, String> {
        let gloss = self.signer.archive.clips()[clip].gloss.clone();
        let inputs = [PlanInput::Sign {
            clip,
            src: 0..gloss.len(),
            kind: SignKind::Sign,
        }];
        let options = PlanOptions {
            speed,
            ..PlanOptions::default()
        };
        let plan =
            plan::plan(&mut self.signer.player, &inputs, &options).map_err(|e| e.to_string())?;
        self.signer
            .player
            .prepare(&plan)
            .map_err(|e| e.to_string())?;
        let n = plan.items.len();
        Ok(TextPlan {
            plan,
            glosses: vec![gloss; n],
            letters: vec![None; n],
        })
    }

    /// The frame now ([`WebFrame`]: the avatar's skinning palette and face, the subtitle line and
    /// its mark).
    pub fn frame(&mut self) -> Result<WebFrame<'_>, String> {
        self.frame_at(self.kiosk.time())
    }

    /// [`WebPlayer::frame`] at `t` seconds into the message instead of the playback time (the
    /// benchmark samples the plan at its own pace).
    pub fn frame_at(&mut self, t: f32) -> Result<WebFrame<'_>, String> {
        self.line.clear();
        let mut mark = 0..0;
        let plan = match &self.plan {
            Some(p) if self.kiosk.current().is_some() => {
                if self.subtitles {
                    let text = self.kiosk.current().unwrap_or("");
                    mark = subtitle_line_marked(&mut self.line, text, p, &self.signer.lexicon, t)
                        .unwrap_or(0..0);
                }
                &p.plan
            }
            _ => &self.empty,
        };
        if self.subtitles && self.kiosk.paused && !self.line.is_empty() {
            self.line.push_str("  [PAUSED]");
        }
        self.mark = mark.clone();
        let (palette, face) = self.signer.frame(plan, t).map_err(|e| e.to_string())?;
        Ok(WebFrame {
            palette,
            face,
            line: &self.line,
            mark,
        })
    }

    /// Seconds of the message planned (0 before a plan).
    pub fn duration(&self) -> f32 {
        self.plan.as_ref().map_or(0.0, |p| p.plan.duration)
    }

    /// The playback state the page shows (and the tests read).
    pub fn status(&self) -> Value {
        let duration = self.plan.as_ref().map_or(0.0, |p| p.plan.duration);
        json!({
            "text": self.kiosk.current(),
            "sign": self.sign,
            "t": self.kiosk.time(),
            "duration": duration,
            "playing": self.kiosk.current().is_some() && !self.kiosk.idle() && !self.kiosk.paused,
            "paused": self.kiosk.paused,
            "speed": self.kiosk.speed(),
            "view": view_name(self.kiosk.view),
            "mirror": self.kiosk.mirror,
            "subtitles": self.subtitles,
            "loop": self.looping,
            "spell_rejected": self.signer.text_options.spell_rejected,
            "mouthing": self.signer.text_options.mouthing.name(),
            "started": self.kiosk.started,
            "line": self.line,
            // The part of the line on the hands, as the line's text (empty when none).
            "line_mark": self.line.get(self.mark.clone()).unwrap_or(""),
            "glosses": self.plan.as_ref().map(|p| {
                p.plan
                    .items
                    .iter()
                    .zip(&p.glosses)
                    .filter(|(it, _)| it.kind != signrt::plan::ItemKind::Transition)
                    .map(|(_, g)| g.as_str())
                    .collect::<Vec<_>>()
            }),
            "error": self.error,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn player() -> WebPlayer {
        WebPlayer::new(crate::default_archive()).unwrap()
    }

    fn run(p: &mut WebPlayer, seconds: f32) {
        let steps = (seconds * 60.0).ceil() as usize;
        for _ in 0..steps {
            p.advance(1.0 / 60.0);
            p.frame().unwrap();
        }
    }

    #[test]
    fn controls_drive_the_playback_as_on_the_desktop() {
        let mut p = player();
        p.apply(Command::Speed(1.4));
        assert_eq!(p.kiosk.speed(), 1.5, "the nearest speed step");
        p.apply(Command::Speed(f32::NAN));
        assert_eq!(p.kiosk.speed(), 1.5);
        p.apply(Command::Speed(1.0));
        p.apply(Command::Play("你好，我明天去北京。".into()));
        run(&mut p, 0.5);
        let s = p.status();
        assert_eq!(s["text"], "你好，我明天去北京。");
        let duration = s["duration"].as_f64().unwrap();
        assert!(duration > 2.0, "{s}");
        assert!(s["playing"].as_bool().unwrap());
        let f = p.frame().unwrap();
        assert!(
            f.line.starts_with("你好, 我明天去北京") && !f.mark.is_empty(),
            "{s}"
        );
        assert!(f.palette.len() > 10 && f.face.len() == 52);
        let t0 = p.kiosk.time();
        p.apply(Command::Pause(true));
        run(&mut p, 0.5);
        assert_eq!(p.kiosk.time(), t0, "paused");
        assert!(p.frame().unwrap().line.ends_with("[PAUSED]"));
        p.apply(Command::TogglePause);
        p.apply(Command::Subtitles(false));
        run(&mut p, 0.2);
        assert!(p.kiosk.time() > t0);
        assert_eq!(p.frame().unwrap().line, "", "subtitles off");
        p.apply(Command::Replay);
        assert_eq!(p.kiosk.time(), 0.0);
        p.apply(Command::View(View::Side));
        p.apply(Command::Mirror(true));
        let s = p.status();
        assert_eq!(
            (s["view"].as_str(), s["mirror"].as_bool()),
            (Some("side"), Some(true))
        );
        // Played to the end it stops (no loop) and stays on its last pose.
        run(&mut p, duration as f32 + HOLD_AFTER + 1.0);
        assert!(p.kiosk.idle());
        assert_eq!(p.status()["started"], 1);
    }

    #[test]
    fn one_sign_loops_for_review() {
        let mut p = player();
        let index = p.signer.archive.find_clip("你好").unwrap();
        p.apply(Command::Loop(true));
        p.apply(Command::PlaySign(index));
        run(&mut p, 0.1);
        let s = p.status();
        assert_eq!(s["sign"], index);
        assert_eq!(s["glosses"][0], "你好");
        let d = s["duration"].as_f64().unwrap() as f32;
        assert!(d > 0.3 && d < 5.0, "{s}");
        // After its end, the hold and the loop pause it starts again at 0.
        run(&mut p, d + HOLD_AFTER + LOOP_PAUSE + 0.1);
        assert!(p.kiosk.time() < d, "looped: t = {}", p.kiosk.time());
        assert!(!p.kiosk.idle());
        p.apply(Command::PlaySign(usize::MAX));
        assert!(p.error.is_some());
    }

    #[test]
    fn page_commands_parse_in_a_fixed_order_and_bad_ones_say_why() {
        let v: Value = serde_json::from_str(
            r#"{"play": "你好", "speed": 0.5, "view": "side", "mirror": true, "subtitles": false}"#,
        )
        .unwrap();
        assert_eq!(
            parse_commands(&v).unwrap(),
            vec![
                Command::Speed(0.5),
                Command::View(View::Side),
                Command::Mirror(true),
                Command::Subtitles(false),
                Command::Play("你好".into()),
            ]
        );
        let err = |s: &str| parse_commands(&serde_json::from_str(s).unwrap()).unwrap_err();
        assert!(err(r#"{"speed": 3}"#).contains("0.5 to 2"));
        assert!(err(r#"{"view": "top"}"#).contains("front, three-quarter or side"));
        assert!(err(r#"{"mirror": 1}"#).contains("true or false"));
        assert!(err(r#"{"mouthing": "loud"}"#).contains("full, reduced or off"));
        assert!(err(r#"{"jump": 1}"#).contains("unknown command"));
        assert!(err(r#"[1]"#).contains("JSON object"));
    }

    #[test]
    fn spell_rejected_replans_the_message() {
        let mut p = player();
        p.apply(Command::Play("你好".into()));
        run(&mut p, 0.1);
        let signed = p.status()["glosses"].clone();
        p.apply(Command::SpellRejected(true));
        run(&mut p, 0.1);
        assert_eq!(p.status()["spell_rejected"], true);
        // Nothing in the default dictionary is judged wrong yet: the same signs.
        assert_eq!(p.status()["glosses"], signed);
        assert_eq!(p.status()["started"], 2, "planned again");
        assert!(
            parse_view("three-quarter") == Some(View::ThreeQuarter) && parse_view("x").is_none()
        );
    }

    #[test]
    fn mouthing_replans_the_message() {
        use signrt::mouthing::MouthingMode;
        let mut p = player();
        p.apply(Command::Play("你好".into()));
        run(&mut p, 0.1);
        let said = |p: &WebPlayer| p.plan.as_ref().unwrap().plan.mouthing.syllables.len();
        assert_eq!(
            (p.status()["mouthing"].as_str(), said(&p)),
            (Some("full"), 2)
        );
        let v: Value = serde_json::from_str(r#"{"mouthing": "off"}"#).unwrap();
        assert_eq!(
            parse_commands(&v).unwrap(),
            vec![Command::Mouthing(MouthingMode::Off)]
        );
        p.apply(Command::Mouthing(MouthingMode::Off));
        run(&mut p, 0.1);
        assert_eq!(
            (p.status()["mouthing"].as_str(), said(&p)),
            (Some("off"), 0)
        );
        assert_eq!(p.status()["started"], 2, "planned again");
    }
}
