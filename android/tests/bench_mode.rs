//! The phone app's bench mode end to end without a phone: the app's own miniquad handler
//! (`Stage`, what the APK runs) under Xvfb + Mesa llvmpipe in a 360×640 window, asked for a bench
//! the way the JNI bridge asks (`bench::request`), with an SMS waiting. Checked: the bench runs at
//! 480×800 and at the window's size, its JSON goes to stderr under the logcat tag (one line) and
//! to `bench.json` in the folder asked for, the figures are on screen (text pixels read back),
//! playback waits meanwhile, and after a tap the waiting SMS plays.
//!
//! The parent process runs the GL part as a child (one `miniquad::start` per process) and
//! checks its output; with no `DISPLAY` it re-runs itself under `xvfb-run`, else skips. Prints
//! `N passed, N failed`.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use miniquad::{EventHandler, MouseButton};
use serde_json::Value;
use signrt_android::bench::{self, BenchRequest, JSON_FILE, LOG_TAG};
use signrt_android::inbox::SmsPart;
use signrt_android::shared::{with_app, with_inbox};
use signrt_android::stage::Stage;

// As in the APK's binary (src/main.rs): the bench reports the peak heap.
#[global_allocator]
static A: signrt::alloc_stats::Counting = signrt::alloc_stats::Counting;

static DICT: &[u8] = include_bytes!("../../assets/default.sign");

const CHILD_VAR: &str = "SIGNRT_BENCH_MODE_CHILD";
const WINDOW: (i32, i32) = (360, 640);
/// Frames per loop: enough to exercise every path, few enough for a test.
const FRAMES: usize = 6;
const SMS: &str = "你好";

fn dictionary() -> Result<&'static [u8], String> {
    Ok(DICT)
}

fn never() -> Result<&'static [u8], String> {
    Err("the dictionary must not be opened again".into())
}

fn out_dir() -> PathBuf {
    std::env::temp_dir().join(format!("signrt-bench-mode-{}", std::process::id()))
}

fn main() -> ExitCode {
    if let Ok(dir) = std::env::var(CHILD_VAR) {
        child(PathBuf::from(dir));
    }
    if std::env::var_os("DISPLAY").is_none_or(|d| d.is_empty()) {
        let has_xvfb = std::env::var_os("PATH")
            .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join("xvfb-run").is_file()));
        if !has_xvfb {
            println!("skipped: no display and no xvfb-run (install xvfb)");
            return ExitCode::SUCCESS;
        }
        let exe = std::env::current_exe().expect("own path");
        let ok = Command::new("xvfb-run")
            .args(["-a", "-s", "-screen 0 1024x768x24"])
            .arg(exe)
            .status()
            .is_ok_and(|s| s.success());
        return if ok {
            ExitCode::SUCCESS
        } else {
            ExitCode::FAILURE
        };
    }
    parent()
}

fn parent() -> ExitCode {
    let dir = out_dir();
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let exe = std::env::current_exe().expect("own path");
    let (so, se) = (dir.join("child.stdout"), dir.join("child.stderr"));
    let mut child = Command::new(exe)
        .env(CHILD_VAR, dir.join("files"))
        .env("LP_NUM_THREADS", "0")
        .stdout(std::fs::File::create(&so).unwrap())
        .stderr(std::fs::File::create(&se).unwrap())
        .spawn()
        .expect("start the GL child");
    let start = std::time::Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break Some(s),
            Ok(None) if start.elapsed().as_secs() > 300 => {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            Ok(None) => std::thread::sleep(std::time::Duration::from_millis(50)),
            Err(_) => break None,
        }
    };
    let stdout = std::fs::read_to_string(&so).unwrap_or_default();
    let stderr = std::fs::read_to_string(&se).unwrap_or_default();
    let (mut passed, mut failed) = (0, 0);
    let mut check = |name: &str, r: Result<String, String>| match r {
        Ok(d) => {
            passed += 1;
            println!("{name} ... ok ({d})");
        }
        Err(e) => {
            failed += 1;
            println!("{name} ... FAILED: {e}");
        }
    };
    for line in stdout.lines() {
        if let Some(rest) = line.strip_prefix("ok: ") {
            check(rest, Ok("in the GL process".into()));
        } else if let Some(rest) = line.strip_prefix("FAILED: ") {
            check(rest, Err("in the GL process".into()));
        } else if line.starts_with("screen: ") {
            println!("{line}");
        }
    }
    if status.is_none_or(|s| !s.success()) {
        check(
            "the GL process ran to its end",
            Err(format!("{status:?}; stderr tail:\n{}", tail(&stderr, 15))),
        );
    }
    check(
        "the JSON line and bench.json",
        json_checks(&stderr, &dir.join("files")),
    );
    println!("{passed} passed, {failed} failed");
    if failed == 0 {
        let _ = std::fs::remove_dir_all(&dir);
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn tail(s: &str, n: usize) -> String {
    let v: Vec<&str> = s.lines().collect();
    v[v.len().saturating_sub(n)..].join("\n")
}

/// The log has one line under the tag, it is the file's JSON, and it says what was measured.
fn json_checks(stderr: &str, files: &Path) -> Result<String, String> {
    let prefix = format!("{LOG_TAG}: ");
    let lines: Vec<&str> = stderr
        .lines()
        .filter_map(|l| l.strip_prefix(&prefix))
        .collect();
    if lines.len() != 1 {
        return Err(format!("{} lines under {LOG_TAG}, want 1", lines.len()));
    }
    let file = std::fs::read_to_string(files.join(JSON_FILE))
        .map_err(|e| format!("{}: {e}", files.join(JSON_FILE).display()))?;
    if file.trim_end() != lines[0] {
        return Err("bench.json differs from the logged line".into());
    }
    let v: Value = serde_json::from_str(lines[0]).map_err(|e| e.to_string())?;
    let want = |ok: bool, what: &str| {
        if ok {
            Ok(())
        } else {
            Err(format!("{what}: {v}"))
        }
    };
    want(v["profile"] == "phone", "profile phone")?;
    want(v["width"] == 480 && v["height"] == 800, "480x800 first")?;
    want(v["paced_hz"].as_f64() == Some(60.0), "paced at 60 Hz")?;
    want(
        v["fps_frames"].as_u64() == Some(FRAMES as u64),
        "frames per loop",
    )?;
    want(
        v["gl_renderer"].as_str().is_some_and(|s| !s.is_empty()),
        "GL_RENDERER",
    )?;
    want(
        v["cpu_model"].is_string() && v["cpus_online"].is_u64(),
        "CPU",
    )?;
    let other = v["other_sizes"].as_array().cloned().unwrap_or_default();
    want(
        other.len() == 1 && other[0]["width"] == WINDOW.0 && other[0]["height"] == WINDOW.1,
        "the screen's size second",
    )?;
    for runs in [&v["runs"], &other[0]["runs"]] {
        let n = runs.as_object().map_or(0, |r| r.len());
        want(n == 6, "six loops at each size")?;
        for (k, r) in runs.as_object().into_iter().flatten() {
            let fps = r["fps"].as_f64().unwrap_or(0.0);
            want(fps > 0.0 && fps <= 60.5, &format!("{k}: paced fps"))?;
        }
    }
    Ok(format!(
        "{} bytes, headline {} fps at 480x800, {} fps at {}x{}",
        lines[0].len(),
        v["headless_fps"],
        other[0]["headless_fps"],
        WINDOW.0,
        WINDOW.1
    ))
}

// --- the GL process ---

#[derive(Debug)]
enum Phase {
    Start,
    Benching { frames: usize },
    Showing,
    Playing { frames: usize },
}

struct Driver {
    stage: Stage,
    phase: Phase,
    files: PathBuf,
    results: Vec<(String, Result<(), String>)>,
}

impl Driver {
    fn check(&mut self, name: &str, r: Result<(), String>) {
        self.results.push((name.to_string(), r));
    }

    fn done(&self) -> ! {
        let mut ok = true;
        for (name, r) in &self.results {
            match r {
                Ok(()) => println!("ok: {name}"),
                Err(e) => {
                    ok = false;
                    println!("FAILED: {name}: {e}");
                }
            }
        }
        std::process::exit(if ok { 0 } else { 1 });
    }
}

/// Pixels of the default framebuffer that are text (the strip's white glyphs). With
/// `SIGNRT_BENCH_SCREEN=FILE.ppm` the screen is also written there, to look at.
fn text_pixels() -> usize {
    let (w, h) = (WINDOW.0 as usize, WINDOW.1 as usize);
    let mut px = vec![0u8; w * h * 4];
    // SAFETY: the GL context is current (inside draw) and `px` holds w × h RGBA pixels.
    unsafe {
        miniquad::gl::glReadPixels(
            0,
            0,
            w as i32,
            h as i32,
            miniquad::gl::GL_RGBA,
            miniquad::gl::GL_UNSIGNED_BYTE,
            px.as_mut_ptr().cast(),
        )
    };
    if let Some(path) = std::env::var_os("SIGNRT_BENCH_SCREEN") {
        // Binary PPM, rows top to bottom.
        let mut ppm = format!("P6 {w} {h} 255\n").into_bytes();
        for y in (0..h).rev() {
            for p in px[y * w * 4..(y + 1) * w * 4].chunks(4) {
                ppm.extend_from_slice(&p[..3]);
            }
        }
        let _ = std::fs::write(path, ppm);
    }
    px.chunks(4)
        .filter(|p| p[0] > 200 && p[1] > 200 && p[2] > 200)
        .count()
}

impl EventHandler for Driver {
    fn update(&mut self) {
        self.stage.update();
    }

    fn draw(&mut self) {
        match self.phase {
            Phase::Start => {
                bench::request(BenchRequest::from_intent(
                    FRAMES as i32,
                    self.files.to_str(),
                ));
                with_inbox(|i| {
                    i.deliver(&[SmsPart {
                        sender: "+1",
                        body: SMS,
                        timestamp_ms: 0,
                    }])
                });
                self.stage.draw();
                let running = self.stage.benching();
                self.check("the request starts the bench at the next frame", {
                    if running {
                        Ok(())
                    } else {
                        Err("not benching".into())
                    }
                });
                if !running {
                    self.done();
                }
                self.phase = Phase::Benching { frames: 1 };
            }
            Phase::Benching { frames } => {
                self.stage.draw();
                if let Some(lines) = self.stage.bench_lines().map(<[String]>::to_vec) {
                    let text = text_pixels();
                    let want = [
                        "480x800:",
                        "360x640:",
                        "TAP TO CONTINUE",
                        "SAVED bench.json",
                    ];
                    let missing: Vec<&str> = want
                        .iter()
                        .copied()
                        .filter(|w| !lines.iter().any(|l| l.starts_with(w)))
                        .collect();
                    self.check(
                        "the figures are on screen",
                        if missing.is_empty() && text > 500 {
                            Ok(())
                        } else {
                            Err(format!(
                                "missing {missing:?}, {text} text pixels: {lines:?}"
                            ))
                        },
                    );
                    for l in &lines {
                        println!("screen: {l}");
                    }
                    let (t, pending) = with_app(never, |a| a.kiosk.time())
                        .map(|t| (t, with_inbox(|i| i.pending())))
                        .unwrap_or((-1.0, 0));
                    self.check(
                        "playback waits while the bench runs (the SMS stays queued)",
                        if t == 0.0 && pending == 1 {
                            Ok(())
                        } else {
                            Err(format!("time {t}, {pending} pending"))
                        },
                    );
                    self.phase = Phase::Showing;
                } else if !self.stage.benching() {
                    self.check("the bench finishes", Err("ended without figures".into()));
                    self.done();
                } else if frames > 2000 {
                    self.check("the bench finishes", Err("still running".into()));
                    self.done();
                } else {
                    self.phase = Phase::Benching { frames: frames + 1 };
                }
            }
            Phase::Showing => {
                self.stage
                    .mouse_button_down_event(MouseButton::Left, 100.0, 100.0);
                let gone = !self.stage.benching();
                self.check("a tap leaves the figures", {
                    if gone {
                        Ok(())
                    } else {
                        Err("still showing".into())
                    }
                });
                self.stage.draw();
                self.phase = Phase::Playing { frames: 0 };
            }
            Phase::Playing { frames } => {
                self.stage.draw();
                if frames < 30 {
                    self.phase = Phase::Playing { frames: frames + 1 };
                    return;
                }
                let state = with_app(never, |a| {
                    (a.kiosk.current().map(str::to_string), a.kiosk.time())
                });
                self.check(
                    "then the waiting SMS plays",
                    match state {
                        Ok((Some(m), t)) if m == SMS && t > 0.0 => Ok(()),
                        other => Err(format!("{other:?}")),
                    },
                );
                self.done();
            }
        }
    }
}

fn child(files: PathBuf) -> ! {
    let conf = miniquad::conf::Conf {
        window_title: "signrt bench mode test".into(),
        window_width: WINDOW.0,
        window_height: WINDOW.1,
        ..Default::default()
    };
    miniquad::start(conf, move || {
        let ctx = miniquad::window::new_rendering_backend();
        match Stage::new(ctx, dictionary) {
            Ok(stage) => Box::new(Driver {
                stage,
                phase: Phase::Start,
                files: files.clone(),
                results: Vec::new(),
            }),
            Err(e) => {
                println!("FAILED: the stage starts: {e}");
                std::process::exit(1);
            }
        }
    });
    println!("FAILED: the event loop ended before the test did");
    std::process::exit(2);
}
