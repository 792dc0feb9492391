//! The APK's entry: cargo-quad-apk builds this binary as `libplayer.so` and appends miniquad's
//! `quad_main`, which calls `main` when the activity is created.

fn main() {
    signrt_android::run();
}
