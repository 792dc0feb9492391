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

/// The message the GIF and MP4 budgets are stated for (a greeting, signed words and a name
/// partly spelled: 6.4 s as W-A-NG 小 M-I-NG; 6.8 s since issue #22's dictionary signs 王 and 小,
/// 王小 M-I-NG; `你好，我叫张。` took 6.3 s before fingerspelling got faster).
const SIX_SECOND_MESSAGE: &str = "你好，我叫王小明。";
/// A GIF at the GIF defaults (360×600, 15 fps) stays under this many bytes per second of the
/// message: 1.5 MB for a 6 s message (the default dictionary's signs move the arms more than
/// spelling does: 194 KB/s when the name was spelled, 231 KB/s with it signed).
const GIF_BUDGET_BYTES_PER_S: f64 = 250_000.0;

fn plan_duration(stderr: &str) -> f32 {
    stderr
        .lines()
        .find_map(|l| l.strip_prefix("plan duration: "))
        .and_then(|d| d.trim_end_matches(" s").parse().ok())
        .unwrap_or_else(|| panic!("no plan duration in: {stderr}"))
}

/// The shared palette, frame differencing and the GIF defaults (360×600, 15 fps) keep a GIF of
/// a 6 s message under 1.5 MB (13.4 MB with a palette per frame at 480×800, 30 fps), and every
/// frame is there.
#[test]
fn gif_of_a_six_second_message_at_the_gif_defaults_fits_the_budget() {
    let dir = std::env::temp_dir().join(format!("signrt-gif-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("msg.gif");
    let Some(o) = signrt(&[
        "play",
        "--headless",
        "--out",
        out.to_str().unwrap(),
        SIX_SECOND_MESSAGE,
    ]) else {
        return;
    };
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "signrt failed: {stderr}");
    let duration = plan_duration(&stderr);
    assert!((5.5..7.5).contains(&duration), "{duration} s");
    let size = std::fs::metadata(&out).unwrap().len();
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts
        .read_info(std::io::BufReader::new(std::fs::File::open(&out).unwrap()))
        .unwrap();
    assert_eq!((dec.width(), dec.height()), (360, 600));
    let mut frames = 0;
    while dec.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    assert_eq!(
        frames,
        ((duration as f64 * 15.0 - 1e-6).ceil() as usize).max(1)
    );
    println!("{SIX_SECOND_MESSAGE}: {duration} s, {frames} frames, {size} bytes");
    assert!(
        size as f64 <= GIF_BUDGET_BYTES_PER_S * duration as f64,
        "{size} bytes for {duration} s"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--out x.mp4`: H.264 (Constrained Baseline, yuv420p) that ffprobe reads with the plan's
/// frame count and ffmpeg decodes without an error.
#[test]
fn mp4_plays_in_ffmpeg() {
    if !have("ffprobe") || !have("ffmpeg") {
        println!("skipped: ffprobe/ffmpeg not installed");
        return;
    }
    let dir = std::env::temp_dir().join(format!("signrt-mp4-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("msg.mp4");
    let Some(o) = signrt(&[
        "play",
        "--headless",
        "--out",
        out.to_str().unwrap(),
        "--size",
        "240x400",
        "--fps",
        "25",
        "大家 好",
    ]) else {
        return;
    };
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "signrt failed: {stderr}");
    let duration = plan_duration(&stderr);
    let probe = Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-count_frames",
            "-show_entries",
            "stream=codec_name,profile,width,height,pix_fmt,nb_read_frames,r_frame_rate",
            "-of",
            "default=nw=1",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let info = String::from_utf8_lossy(&probe.stdout);
    assert!(
        probe.status.success(),
        "{}",
        String::from_utf8_lossy(&probe.stderr)
    );
    let want = ((duration as f64 * 25.0 - 1e-6).ceil() as usize).max(1);
    for field in [
        "codec_name=h264".to_string(),
        "profile=Constrained Baseline".into(),
        "width=240".into(),
        "height=400".into(),
        "pix_fmt=yuv420p".into(),
        "r_frame_rate=25/1".into(),
        format!("nb_read_frames={want}"),
    ] {
        assert!(info.lines().any(|l| l == field), "{field} not in:\n{info}");
    }
    let decode = Command::new("ffmpeg")
        .args(["-v", "error", "-i"])
        .arg(&out)
        .args(["-f", "null", "-"])
        .output()
        .unwrap();
    assert!(
        decode.status.success() && decode.stderr.is_empty(),
        "ffmpeg: {}",
        String::from_utf8_lossy(&decode.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// An odd size is refused with a message, not a broken file.
#[test]
fn mp4_refuses_odd_sizes() {
    let dir = std::env::temp_dir().join(format!("signrt-mp4odd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("odd.mp4");
    let Some(o) = signrt(&[
        "play",
        "--headless",
        "--out",
        out.to_str().unwrap(),
        "--size",
        "121x200",
        "好",
    ]) else {
        return;
    };
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(stderr.contains("even"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}
