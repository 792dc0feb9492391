//! The kiosk set-up of `deploy/`: the script `signrt-kiosk` runs `signrt play` full screen on a
//! FIFO opened read-write, so every line written to it is signed, in order, however many writers
//! come and go (each `echo >` opens and closes it); the systemd unit is one systemd accepts.
//! The player runs under `xvfb-run` (skipped without it, except on CI, where that fails); the
//! unit check needs `systemd-analyze` (skipped without it).

use std::io::{BufRead, BufReader, Write};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

fn have(cmd: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {cmd} >/dev/null 2>&1")])
        .status()
        .is_ok_and(|s| s.success())
}

fn deploy(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../deploy")
        .join(file)
}

/// Wait up to `secs` for a line of `rx` that `f` accepts; the lines seen before it.
fn wait_for(
    rx: &mpsc::Receiver<String>,
    secs: u64,
    f: impl Fn(&str) -> bool,
) -> Result<String, String> {
    let end = std::time::Instant::now() + Duration::from_secs(secs);
    let mut seen = Vec::new();
    loop {
        let left = end.saturating_duration_since(std::time::Instant::now());
        match rx.recv_timeout(left) {
            Ok(l) if f(&l) => return Ok(l),
            Ok(l) => seen.push(l),
            Err(_) => return Err(seen.join("\n")),
        }
    }
}

#[test]
fn every_line_written_to_the_fifo_is_signed_in_order() {
    if !have("xvfb-run") || !have("mkfifo") {
        signrt::testkit::skip_unless_ci("xvfb-run or mkfifo not found");
        return;
    }
    let dir = std::env::temp_dir().join(format!("signrt-kiosk-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("run/messages");
    let mut child = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 480x800x24", "sh"])
        .arg(deploy("signrt-kiosk"))
        .args(["--size", "240x400"])
        .env("SIGNRT", env!("CARGO_BIN_EXE_signrt"))
        .env("SIGNRT_FIFO", &fifo)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        // Its own process group: xvfb-run, Xvfb and the player end together below.
        .process_group(0)
        .spawn()
        .expect("start the kiosk");
    let (tx, rx) = mpsc::channel();
    let stderr = child.stderr.take().unwrap();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let result = (|| -> Result<(), String> {
        wait_for(&rx, 30, |l| {
            l.starts_with("signrt-kiosk: signing each line")
        })
        .map_err(|e| format!("the script did not start:\n{e}"))?;
        let is_fifo = std::fs::metadata(&fifo).map_err(|e| e.to_string())?;
        use std::os::unix::fs::FileTypeExt;
        assert!(
            is_fifo.file_type().is_fifo(),
            "{} is a FIFO",
            fifo.display()
        );
        // Two writers, one after the other, each closing: the second message still arrives.
        for text in ["你好", "谢谢"] {
            let mut w = std::fs::OpenOptions::new()
                .write(true)
                .open(&fifo)
                .map_err(|e| format!("open {}: {e}", fifo.display()))?;
            writeln!(w, "{text}").map_err(|e| e.to_string())?;
        }
        for text in ["你好", "谢谢"] {
            let want = format!("signrt play: signing {text:?} (");
            wait_for(&rx, 90, |l| l.starts_with(&want))
                .map_err(|e| format!("{text} was not signed; stderr:\n{e}"))?;
        }
        Ok(())
    })();
    // End the group we started (by its id, which is the child's): xvfb-run, Xvfb, the player.
    let _ = Command::new("kill")
        .args(["-TERM", "--", &format!("-{}", child.id())])
        .status();
    for _ in 0..100 {
        if child.try_wait().ok().flatten().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    if child.try_wait().ok().flatten().is_none() {
        let _ = Command::new("kill")
            .args(["-KILL", "--", &format!("-{}", child.id())])
            .status();
        let _ = child.wait();
    }
    let _ = std::fs::remove_dir_all(&dir);
    result.unwrap();
}

#[test]
fn the_unit_is_one_systemd_accepts() {
    if !have("systemd-analyze") {
        println!("skipped: systemd-analyze not found");
        return;
    }
    let unit = deploy("signrt-kiosk.service");
    let out = Command::new("systemd-analyze")
        .arg("verify")
        .arg(&unit)
        .output()
        .expect("systemd-analyze");
    let text =
        String::from_utf8_lossy(&out.stderr).to_string() + &String::from_utf8_lossy(&out.stdout);
    // On a machine without X (this one, CI) xinit is absent; every other complaint (an unknown
    // key, a bad value) fails.
    let complaints: Vec<&str> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .filter(|l| !l.contains("Command /usr/bin/xinit is not executable"))
        .collect();
    assert!(complaints.is_empty(), "systemd-analyze verify:\n{text}");
    let s = std::fs::read_to_string(&unit).unwrap();
    for needle in [
        "ExecStart=/usr/bin/xinit /usr/local/bin/signrt-kiosk",
        "SIGNRT_FIFO=/run/signrt/messages",
        "RuntimeDirectory=signrt",
        "Restart=always",
    ] {
        assert!(s.contains(needle), "{needle}");
    }
}
