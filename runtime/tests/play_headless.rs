//! `signrt play --headless` renders ceil(plan duration × fps) frames (summed over messages) into
//! a y4m file. Runs the binary under `xvfb-run` when DISPLAY is unset; skips (with a message)
//! when neither a display nor xvfb-run is available, except on CI (`CI` set), where that fails.

use std::path::PathBuf;
use std::process::Command;

fn have(cmd: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {cmd} >/dev/null 2>&1")])
        .status()
        .map(|s| s.success())
        .unwrap_or(false)
}

fn signrt(args: &[&str]) -> Option<std::process::Output> {
    let bin = env!("CARGO_BIN_EXE_signrt");
    let mut cmd = if std::env::var_os("DISPLAY").is_some() {
        Command::new(bin)
    } else if have("xvfb-run") {
        let mut c = Command::new("xvfb-run");
        c.args(["-a", "-s", "-screen 0 640x480x24", bin]);
        c
    } else {
        signrt::testkit::skip_unless_ci(
            "no DISPLAY and no xvfb-run; install xvfb (.ci/apt-packages.txt) to run this test",
        );
        return None;
    };
    Some(cmd.args(args).output().expect("run signrt"))
}

#[test]
fn headless_y4m_has_one_frame_per_tick_of_the_plan() {
    let dir = std::env::temp_dir().join(format!("signrt-play-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out: PathBuf = dir.join("out.y4m");
    let fps = 24u32;
    let Some(o) = signrt(&[
        "play",
        "--headless",
        "--out",
        out.to_str().unwrap(),
        "--size",
        "120x200",
        "--fps",
        &fps.to_string(),
        "大家 好 AB",
    ]) else {
        return;
    };
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "signrt failed: {stderr}");
    let duration: f32 = stderr
        .lines()
        .find_map(|l| l.strip_prefix("plan duration: "))
        .and_then(|d| d.trim_end_matches(" s").parse().ok())
        .unwrap_or_else(|| panic!("no plan duration in: {stderr}"));
    assert!(duration > 1.0, "a real plan: {duration} s");
    let bytes = std::fs::read(&out).unwrap();
    let (header, frames) = signrt::output::y4m_frames(&bytes).expect("a y4m stream");
    assert!(header.contains("W120 H200"), "{header}");
    let want = ((duration as f64 * fps as f64 - 1e-6).ceil() as usize).max(1);
    assert_eq!(frames, want, "ceil({duration} s × {fps} fps)");
    let _ = std::fs::remove_dir_all(&dir);
}
