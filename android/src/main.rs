//! The APK's entry: cargo-quad-apk builds this binary as `libplayer.so` and appends miniquad's
//! `quad_main`, which calls `main` when the activity is created.

// Counts heap bytes (a few atomic adds per allocation) so the bench mode can report the peak.
#[global_allocator]
static ALLOCATOR: signrt::alloc_stats::Counting = signrt::alloc_stats::Counting;

fn main() {
    signrt_android::run();
}
