//! Kiosk mode on the built-in dictionary: between messages the plan's time stands still, but the
//! avatar's clock runs on, so it blinks and breathes and never freezes.

use signrt::face::face_channel;
use signrt::format::Archive;
use signrt::kiosk::Kiosk;
use signrt::playback::KioskPlayback;
use signrt::signer::Signer;

static DICT: &[u8] = include_bytes!("../../assets/default.sign");

#[test]
fn the_avatar_lives_between_messages() {
    let archive = Archive::open(DICT).unwrap();
    let signer = Signer::new(&archive).unwrap();
    let head = signer.avatar.skeleton.find("head").unwrap();
    let bind = signer.avatar.inverse_bind[head].inverse();
    let lid = face_channel("eyeBlinkLeft").unwrap();
    // The window's kiosk loop (signrt::playback), without the window.
    let mut playback = KioskPlayback::new(signer, Kiosk::new());
    playback.kiosk.push("你好。");
    let dt = 1.0 / 30.0;
    let (mut idle_frames, mut blinks, mut closed) = (0usize, 0usize, false);
    let mut idle_heads: Vec<glam::Vec3> = Vec::new();
    for _ in 0..(30.0 / dt) as usize {
        playback.update(dt);
        let (palette, face, _) = playback.frame(None).unwrap();
        let head_at = palette[head].mul(&bind).translation;
        let shut = face[lid] > 0.5;
        if playback.kiosk.idle() {
            idle_frames += 1;
            // The head joint's world position: palette · bind pose.
            idle_heads.push(head_at);
        }
        blinks += (shut && !closed) as usize;
        closed = shut;
    }
    // 30 s with a short message: most of it idle, holding the last pose.
    assert!(idle_frames > 600, "{idle_frames} idle frames");
    let (lo, hi) = idle_heads.iter().fold(
        (glam::Vec3::splat(f32::MAX), glam::Vec3::splat(f32::MIN)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let moved_mm = (hi - lo).length() * 1000.0;
    let still = idle_heads
        .windows(2)
        .filter(|w| (w[1] - w[0]).length() < 1e-7)
        .count();
    println!("30 s in the kiosk: {blinks} blinks; while idle the head moves over {moved_mm:.1} mm, {still} of {} idle frames unchanged", idle_heads.len());
    assert!(moved_mm > 2.0, "the idle head moves: {moved_mm} mm");
    assert!(
        still * 20 < idle_heads.len(),
        "no long freeze: {still} still frames"
    );
    assert!((5..=15).contains(&blinks), "{blinks} blinks in 30 s");
}
