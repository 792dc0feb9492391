//! The functions the page calls (wasm32 only), all plain exports. Bytes go in through an inbox
//! the page fills (`signrt_inbox(len)` returns where to write), text comes out through an outbox
//! (`signrt_outbox()`, `signrt_outbox_len()`). Every function that takes or gives text returns 0
//! on success and 1 on error, the outbox then holding the message. `web/static/signrt.js` wraps
//! them; the calls are documented in `web/README.md`.

use std::cell::RefCell;

use crate::app;
use crate::player::parse_commands;

thread_local! {
    static INBOX: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
    static OUTBOX: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
}

fn take_inbox() -> Vec<u8> {
    INBOX.with(|b| std::mem::take(&mut *b.borrow_mut()))
}

fn inbox_text() -> Result<String, String> {
    String::from_utf8(take_inbox()).map_err(|_| "the text is not UTF-8".to_string())
}

/// Put `result` in the outbox: 0 with the text, or 1 with the error.
fn reply(result: Result<String, String>) -> i32 {
    let (code, text) = match result {
        Ok(t) => (0, t),
        Err(e) => (1, e),
    };
    OUTBOX.with(|b| *b.borrow_mut() = text.into_bytes());
    code
}

/// The version gl.js's plugin loader checks against `signrt.js`'s plugin (`signrt`, version 1).
#[no_mangle]
pub extern "C" fn signrt_crate_version() -> u32 {
    1
}

/// A buffer of `len` bytes for the page to write the next call's input into.
#[no_mangle]
pub extern "C" fn signrt_inbox(len: usize) -> *mut u8 {
    INBOX.with(|b| {
        let mut b = b.borrow_mut();
        b.clear();
        b.resize(len, 0);
        b.as_mut_ptr()
    })
}

#[no_mangle]
pub extern "C" fn signrt_outbox() -> *const u8 {
    OUTBOX.with(|b| b.borrow().as_ptr())
}

#[no_mangle]
pub extern "C" fn signrt_outbox_len() -> usize {
    OUTBOX.with(|b| b.borrow().len())
}

/// The inbox holds the dictionary archive (the page fetched it): open it, make the player.
#[no_mangle]
pub extern "C" fn signrt_set_archive() -> i32 {
    reply(app::set_archive(take_inbox()).map(|_| String::new()))
}

/// The inbox holds one JSON object of commands (`player::parse_commands`).
#[no_mangle]
pub extern "C" fn signrt_command() -> i32 {
    reply((|| {
        let text = inbox_text()?;
        let v: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| format!("command: {e}"))?;
        for c in parse_commands(&v)? {
            app::command(c)?;
        }
        Ok(String::new())
    })())
}

/// The outbox gets the player's state as JSON.
#[no_mangle]
pub extern "C" fn signrt_status() -> i32 {
    reply(Ok(app::status_json()))
}

/// The outbox gets every entry of the dictionary as a JSON array.
#[no_mangle]
pub extern "C" fn signrt_entries() -> i32 {
    reply(app::entries())
}

/// The inbox holds one verdict as JSON; the outbox gets the review file's new text.
#[no_mangle]
pub extern "C" fn signrt_review_set() -> i32 {
    reply(inbox_text().and_then(|t| app::review_set(&t)))
}

/// The inbox holds a review file's text; the outbox gets how many verdicts it has.
#[no_mangle]
pub extern "C" fn signrt_review_load() -> i32 {
    reply(inbox_text().and_then(|t| app::review_load(&t).map(|n| n.to_string())))
}

/// The outbox gets the review file (`review.toml`).
#[no_mangle]
pub extern "C" fn signrt_review_toml() -> i32 {
    reply(Ok(app::review_toml()))
}

/// The outbox gets the session's verdicts as JSON (gloss → verdict, comment, reviewer, date).
#[no_mangle]
pub extern "C" fn signrt_review_json() -> i32 {
    reply(Ok(app::review_json()))
}

/// Draw `frames` frames back to back at the next animation frame and time them (status `bench`).
#[no_mangle]
pub extern "C" fn signrt_bench(frames: u32) {
    app::bench(frames.clamp(1, 10_000));
}

/// Start the stage. The page calls `signrt_set_archive` first (in gl.js's plugin `on_init`).
pub fn start() {
    let conf = miniquad::conf::Conf {
        high_dpi: true,
        ..signrt::render::window_conf("signrt", 480, 800)
    };
    miniquad::start(conf, || {
        Box::new(crate::stage::Stage::new(
            miniquad::window::new_rendering_backend(),
        ))
    });
}
