//! `signrt bench` end to end under Xvfb (llvmpipe): the JSON of each profile parses and says
//! what it measured: the default profile every loop at 480×800, `--profile low-end` one core, no
//! MSAA loop and frames paced at 60 Hz, `--size` one more size. Few frames: this checks what is
//! reported, not how fast (docs/performance.md has the figures). Skips when there is neither a
//! display nor xvfb-run.

use std::process::Command;

use serde_json::Value;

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

fn bench_json(args: &[&str]) -> Option<Value> {
    let mut all = vec!["bench", "--json", "--frames", "3"];
    all.extend_from_slice(args);
    let o = signrt(&all)?;
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "signrt {all:?} failed: {stderr}");
    assert!(
        stderr.contains("signrt bench: loop 1/"),
        "progress on stderr: {stderr}"
    );
    let stdout = String::from_utf8(o.stdout).expect("UTF-8");
    assert_eq!(stdout.lines().count(), 1, "one line: {stdout}");
    Some(serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{e}: {stdout}")))
}

fn run_keys(v: &Value) -> Vec<String> {
    let mut k: Vec<String> = v["runs"]
        .as_object()
        .expect("runs")
        .keys()
        .cloned()
        .collect();
    k.sort();
    k
}

#[test]
fn default_profile_reports_every_loop_at_480x800() {
    let Some(v) = bench_json(&[]) else { return };
    assert_eq!(v["profile"], "default");
    assert_eq!(
        (v["width"].as_u64(), v["height"].as_u64()),
        (Some(480), Some(800))
    );
    assert_eq!(
        run_keys(&v),
        [
            "clear_only",
            "export",
            "export_msaa4",
            "render",
            "render_msaa4",
            "vertex_only"
        ]
    );
    assert_eq!(v["fps_frames"].as_u64(), Some(3));
    assert!(v["headless_fps"].as_f64().is_some_and(|f| f > 0.0), "{v}");
    assert_eq!(v["paced_hz"], Value::Null);
    assert_eq!(v["pinned_cpu"], Value::Null);
    assert!(
        v["peak_heap_bytes"].as_u64().is_some_and(|b| b > 0),
        "the binary counts its heap"
    );
    // The device: llvmpipe here, and the CPU the kernel names.
    let renderer = v["gl_renderer"].as_str().expect("GL_RENDERER");
    assert!(!renderer.is_empty());
    assert!(
        v["cpu_model"].as_str().is_some_and(|c| !c.is_empty()),
        "{v}"
    );
    assert!(v["cpus_online"].as_u64().is_some_and(|n| n >= 1));
    assert_eq!(v["os"], std::env::consts::OS);
    // A clip's motion and size are the archive's, whatever the GPU.
    assert!(v["bytes_per_word"]
        .as_f64()
        .is_some_and(|b| b > 10.0 && b < 2000.0));
}

#[test]
fn low_end_profile_is_one_core_no_msaa_paced_at_60_hz() {
    if !cfg!(target_os = "linux") {
        return;
    }
    let Some(v) = bench_json(&["--profile", "low-end"]) else {
        return;
    };
    assert_eq!(v["profile"], "low-end");
    assert_eq!(
        v["cpus"].as_u64(),
        Some(1),
        "pinned before the GL driver started: {v}"
    );
    assert!(v["pinned_cpu"].as_u64().is_some(), "{v}");
    assert_eq!(v["paced_hz"].as_f64(), Some(60.0));
    assert_eq!(v["msaa_runs"], Value::Bool(false));
    assert_eq!(
        run_keys(&v),
        ["clear_only", "export", "render", "vertex_only"]
    );
    for (key, r) in v["runs"].as_object().unwrap() {
        assert_eq!(r["msaa_samples"].as_u64(), Some(1), "{key}");
        // Paced: never faster than the vsync clock (a little slack for rounding).
        assert!(
            r["fps"].as_f64().is_some_and(|f| f > 0.0 && f <= 60.5),
            "{key}: {r}"
        );
        assert!(
            r["frame_ms"].as_f64().is_some_and(|ms| ms > 0.0),
            "{key}: {r}"
        );
        assert!(r["missed_vsyncs"].as_u64().is_some(), "{key}: {r}");
    }
}

#[test]
fn size_adds_a_picture_size_after_480x800() {
    let Some(v) = bench_json(&["--size", "320x240"]) else {
        return;
    };
    assert_eq!(
        (v["width"].as_u64(), v["height"].as_u64()),
        (Some(480), Some(800))
    );
    let other = v["other_sizes"].as_array().expect("other_sizes");
    assert_eq!(other.len(), 1, "{v}");
    assert_eq!(
        (other[0]["width"].as_u64(), other[0]["height"].as_u64()),
        (Some(320), Some(240))
    );
    assert_eq!(other[0]["runs"].as_object().map(|r| r.len()), Some(6));
}

#[test]
fn bad_profile_and_size_are_clear_errors() {
    let bin = env!("CARGO_BIN_EXE_signrt");
    for (args, needle) in [
        (&["bench", "--profile", "fast"][..], "low-end"),
        (&["bench", "--size", "0x800"][..], "1..8192"),
    ] {
        let o = Command::new(bin).args(args).output().expect("run signrt");
        assert!(!o.status.success(), "{args:?}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(needle), "{args:?}: {e}");
    }
}
