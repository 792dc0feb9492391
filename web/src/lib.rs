//! signrt in a browser: the player compiled to WebAssembly (WebGL 1 through miniquad's `gl.js`)
//! and the page where Deaf signers review the dictionary.
//!
//! - [`player`]: the playback state the page's controls drive (GL-free, tested on the host).
//! - [`review`]: the entry list and the reviewer's verdicts (a [`signrt::review::ReviewFile`]).
//! - [`app`]: the one player of the page, shared by the exported functions and the stage.
//! - [`stage`]: the miniquad event handler that draws each frame and runs the benchmark.
//! - `wasm` (wasm32 only): the exported functions `web/static/signrt.js` calls.
//! - [`site`], [`serve`], [`cdp`] (host only): build the static site, serve it on 127.0.0.1, and
//!   drive headless Chromium over the DevTools protocol (tests and `signrt-site bench`);
//!   [`cli`] is the `signrt-site` command over them.

pub mod app;
pub mod player;
pub mod review;
pub mod stage;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

#[cfg(not(target_arch = "wasm32"))]
pub mod cdp;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
#[cfg(not(target_arch = "wasm32"))]
pub mod serve;
#[cfg(not(target_arch = "wasm32"))]
pub mod site;

/// The default dictionary, opened once (host tests).
#[cfg(test)]
pub(crate) fn default_archive() -> &'static signrt::format::Archive<'static> {
    static BYTES: &[u8] = include_bytes!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/default.sign"
    ));
    static ARCHIVE: std::sync::OnceLock<signrt::format::Archive<'static>> =
        std::sync::OnceLock::new();
    ARCHIVE.get_or_init(|| signrt::format::Archive::open(BYTES).expect("default archive"))
}
