//! The page's one player: the archive, the [`WebPlayer`], the review session and what the stage
//! measured, in one thread-local (wasm runs on one thread, and the page calls in only between
//! frames). The exported functions in `wasm.rs` and the miniquad stage both go through here; the
//! functions are plain Rust, so the host tests call them too.

use std::cell::RefCell;

use serde_json::{json, Value};
use signrt::format::Archive;
use signrt::lexicon::Lexicon;

use crate::player::{Command, WebPlayer};
use crate::review::{entries_json, ReviewSession};

/// A benchmark the page asked for: `frames` frames drawn back to back, each waited for.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Bench {
    #[default]
    None,
    Pending {
        frames: u32,
    },
    Done {
        frames: u32,
        width: i32,
        height: i32,
        /// Milliseconds from the first frame's start to the last one's end.
        total_ms: f64,
        /// Milliseconds of the slowest frame.
        max_ms: f64,
    },
}

/// What the stage reports about drawing.
#[derive(Clone, Debug, Default)]
pub struct Drawing {
    /// Frames drawn since start.
    pub frames: u64,
    /// Frames per second the display got over the last whole second.
    pub fps: f32,
    pub width: i32,
    pub height: i32,
    pub gl_version: String,
    /// Set when the renderer could not be made (shader rejected, no avatar).
    pub error: Option<String>,
}

#[derive(Default)]
pub struct App {
    pub archive: Option<&'static Archive<'static>>,
    pub player: Option<WebPlayer>,
    pub review: ReviewSession,
    pub drawing: Drawing,
    pub bench: Bench,
    /// Why the archive could not be used.
    pub error: Option<String>,
}

thread_local! {
    static APP: RefCell<App> = RefCell::new(App::default());
}

/// Run `f` on the page's state.
pub fn with<R>(f: impl FnOnce(&mut App) -> R) -> R {
    APP.with(|a| f(&mut a.borrow_mut()))
}

/// Open `bytes` as the dictionary (kept for the page's lifetime) and make the player. The page
/// calls it once, before the stage starts.
pub fn set_archive(bytes: Vec<u8>) -> Result<(), String> {
    let result = (|| -> Result<_, String> {
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        let archive = Archive::open(bytes).map_err(|e| format!("dictionary: {e}"))?;
        let archive: &'static Archive<'static> = Box::leak(Box::new(archive));
        let player = WebPlayer::new(archive).map_err(|e| format!("dictionary: {e}"))?;
        Ok((archive, player))
    })();
    with(|app| match result {
        Ok((archive, player)) => {
            app.archive = Some(archive);
            app.player = Some(player);
            app.error = None;
            Ok(())
        }
        Err(e) => {
            app.error = Some(e.clone());
            Err(e)
        }
    })
}

/// Apply a command of the page's controls.
pub fn command(c: Command) -> Result<(), String> {
    with(|app| match app.player.as_mut() {
        Some(p) => {
            p.apply(c);
            Ok(())
        }
        None => Err(app
            .error
            .clone()
            .unwrap_or_else(|| "no dictionary loaded".into())),
    })
}

/// The player's state and the stage's figures, as one JSON object.
pub fn status_json() -> String {
    with(|app| {
        let mut v = match &app.player {
            Some(p) => p.status(),
            None => json!({}),
        };
        let d = &app.drawing;
        let bench = match app.bench {
            Bench::None => Value::Null,
            Bench::Pending { frames } => json!({ "pending": frames }),
            Bench::Done {
                frames,
                width,
                height,
                total_ms,
                max_ms,
            } => json!({
                "frames": frames,
                "width": width,
                "height": height,
                "ms_per_frame": total_ms / frames.max(1) as f64,
                "fps": frames as f64 * 1000.0 / total_ms.max(1e-9),
                "max_ms": max_ms,
            }),
        };
        if let Value::Object(m) = &mut v {
            m.insert("ready".into(), json!(app.player.is_some() && d.frames > 0));
            m.insert("frames".into(), json!(d.frames));
            m.insert("fps".into(), json!(d.fps));
            m.insert("canvas".into(), json!([d.width, d.height]));
            m.insert("gl".into(), json!(d.gl_version));
            m.insert("bench".into(), bench);
            let error = app.error.clone().or_else(|| d.error.clone());
            if error.is_some() {
                m.insert("error".into(), json!(error));
            }
            if let Some(a) = app.archive {
                m.insert("entries".into(), json!(a.clips().len()));
                m.insert("archive_bytes".into(), json!(a.byte_len()));
            }
        }
        v.to_string()
    })
}

/// Every entry of the dictionary, for the review page (see [`entries_json`]).
pub fn entries() -> Result<String, String> {
    with(|app| {
        let archive = app.archive.ok_or("no dictionary loaded")?;
        let bytes = archive
            .lexicon_bytes()
            .ok_or("the dictionary has no lexicon")?;
        let lexicon = Lexicon::parse(bytes).map_err(|e| e.to_string())?;
        Ok(entries_json(archive, &lexicon)?.to_string())
    })
}

/// Set one verdict from the page's JSON (see [`ReviewSession::set`]); returns the review file's
/// new text, which the page stores.
pub fn review_set(json_text: &str) -> Result<String, String> {
    let v: Value = serde_json::from_str(json_text).map_err(|e| format!("verdict: {e}"))?;
    with(|app| {
        app.review.set(&v)?;
        Ok(app.review.toml())
    })
}

/// Replace the session's verdicts with a review file's; returns how many it holds.
pub fn review_load(text: &str) -> Result<usize, String> {
    with(|app| app.review.load(text))
}

pub fn review_toml() -> String {
    with(|app| app.review.toml())
}

pub fn review_json() -> String {
    with(|app| app.review.json().to_string())
}

/// Ask the stage to draw `frames` frames back to back at the canvas size and time them.
pub fn bench(frames: u32) {
    with(|app| app.bench = Bench::Pending { frames });
}
