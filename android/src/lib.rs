//! The phone app around the runtime: SMS in, signing avatar out.
//!
//! - [`inbox`]: SMS parts → whole messages → a bounded queue (plain Rust, host-tested).
//! - [`app`]: the dictionary, player and playback queue that outlive the GL context, and what
//!   touch, pause and resume do to them (host-tested).
//! - [`bridge`]: the JNI functions the Java side calls (SMS receiver, notification tap);
//!   host-tested against OpenJDK.
//! - [`bench`]: the bench mode (`--ez bench true` on the launching intent): `signrt::bench` on
//!   the phone, its JSON to logcat and the files folder, its figures on screen (host-tested).
//! - [`stage`]: the miniquad event handler holding the GL resources (recreated with each GL
//!   context).
//! - `android` (only `target_os = "android"`): the dictionary read in place from the APK's
//!   assets and the entry point.

pub mod app;
pub mod bench;
pub mod bridge;
pub mod inbox;
pub mod shared;
pub mod stage;

#[cfg(target_os = "android")]
pub mod android;

/// Start the player (on Android: full screen on the dictionary from the APK's assets). On other
/// systems there is no SMS and no APK: it says so and returns.
pub fn run() {
    #[cfg(target_os = "android")]
    android::run();
    #[cfg(not(target_os = "android"))]
    eprintln!(
        "signrt-android: this binary is the phone app's entry point; build it with \
         `cargo quad-apk build` (see docs/phones.md). On a desktop use `signrt play`."
    );
}
