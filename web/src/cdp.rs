//! Headless Chromium driven over the DevTools protocol on a pipe (`--remote-debugging-pipe`:
//! JSON messages separated by NUL bytes, Chromium reading file descriptor 3 and writing 4), so no
//! port is opened and nothing needs the network. Enough of the protocol for the browser tests and
//! the benchmark: open a page, evaluate JavaScript, take a screenshot, allow downloads, set a file
//! input's file.

use std::fs::File;
use std::io::{self, BufRead, BufReader, Write};
use std::os::fd::{AsRawFd, OwnedFd};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use base64::Engine;
use serde_json::{json, Value};

#[derive(Debug, thiserror::Error)]
pub enum CdpError {
    #[error("starting {exe}: {source}")]
    Launch { exe: String, source: io::Error },
    #[error("the browser closed the DevTools pipe{log}")]
    Closed { log: String },
    #[error("no answer to {method} within {seconds} s")]
    Timeout { method: String, seconds: u64 },
    #[error("{method}: {message}")]
    Protocol { method: String, message: String },
    #[error("page script threw: {0}")]
    Script(String),
    #[error("waiting for `{expr}`: not true within {seconds} s (last value: {last})")]
    WaitTimeout {
        expr: String,
        seconds: u64,
        last: String,
    },
    #[error("screenshot: {0}")]
    Screenshot(String),
    #[error("{0}")]
    Io(#[from] io::Error),
}

/// The Chromium to use: `$SIGNRT_CHROMIUM`, else the first of `chromium`, `chromium-browser`,
/// `google-chrome` found on `PATH`.
pub fn find_chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("SIGNRT_CHROMIUM") {
        let p = PathBuf::from(p);
        return p.is_file().then_some(p);
    }
    let path = std::env::var_os("PATH")?;
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        for dir in std::env::split_paths(&path) {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    None
}

/// The flags every launch uses: headless, no sandbox (containers), software rendering, and
/// nothing that would reach for the network on its own.
pub const FLAGS: &[&str] = &[
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-default-apps",
    "--disable-extensions",
    "--disable-dev-shm-usage",
    "--no-first-run",
    "--no-default-browser-check",
    "--hide-scrollbars",
    "--mute-audio",
    "--remote-debugging-pipe",
];

pub struct Browser {
    child: Child,
    to: File,
    from: Receiver<Value>,
    next_id: u64,
    session: Option<String>,
    /// Events received while waiting for answers (kept for `events`).
    events: Vec<Value>,
    log: PathBuf,
    pub timeout: Duration,
}

impl Browser {
    /// Start `exe` with a fresh profile in `profile` (created), a window of `width × height`.
    pub fn launch(
        exe: &Path,
        profile: &Path,
        width: u32,
        height: u32,
    ) -> Result<Browser, CdpError> {
        std::fs::create_dir_all(profile)?;
        let (our_read, their_write) = std::io::pipe()?;
        let (their_read, our_write) = std::io::pipe()?;
        let their_read: OwnedFd = their_read.into();
        let their_write: OwnedFd = their_write.into();
        let (r, w) = (their_read.as_raw_fd(), their_write.as_raw_fd());
        let log = profile.join("chromium.log");
        let mut cmd = Command::new(exe);
        cmd.args(FLAGS)
            .arg(format!("--user-data-dir={}", profile.display()))
            .arg(format!("--window-size={width},{height}"))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(File::create(&log)?);
        // SAFETY: only async-signal-safe calls between fork and exec. The pipe ends are first
        // duplicated above 10 (so that moving them to 3 and 4 cannot clobber each other), then
        // put on 3 and 4 without close-on-exec.
        unsafe {
            cmd.pre_exec(move || {
                let hr = libc::fcntl(r, libc::F_DUPFD_CLOEXEC, 10);
                let hw = libc::fcntl(w, libc::F_DUPFD_CLOEXEC, 10);
                if hr < 0 || hw < 0 || libc::dup2(hr, 3) < 0 || libc::dup2(hw, 4) < 0 {
                    return Err(io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let child = cmd.spawn().map_err(|source| CdpError::Launch {
            exe: exe.display().to_string(),
            source,
        })?;
        drop((their_read, their_write));
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(our_read);
            let mut buf = Vec::new();
            loop {
                buf.clear();
                match reader.read_until(0, &mut buf) {
                    Ok(0) | Err(_) => break,
                    Ok(_) => {
                        if buf.last() == Some(&0) {
                            buf.pop();
                        }
                        if let Ok(v) = serde_json::from_slice::<Value>(&buf) {
                            if tx.send(v).is_err() {
                                break;
                            }
                        }
                    }
                }
            }
        });
        Ok(Browser {
            child,
            to: File::from(OwnedFd::from(our_write)),
            from: rx,
            next_id: 1,
            session: None,
            events: Vec::new(),
            log,
            timeout: Duration::from_secs(60),
        })
    }

    fn log_tail(&self) -> String {
        let text = std::fs::read_to_string(&self.log).unwrap_or_default();
        let lines: Vec<&str> = text.lines().rev().take(8).collect();
        if lines.is_empty() {
            String::new()
        } else {
            let mut l = lines;
            l.reverse();
            format!("; its log ends:\n{}", l.join("\n"))
        }
    }

    fn send(&mut self, method: &str, params: Value, session: bool) -> Result<Value, CdpError> {
        let id = self.next_id;
        self.next_id += 1;
        let mut msg = json!({ "id": id, "method": method, "params": params });
        if session {
            if let Some(s) = &self.session {
                msg["sessionId"] = json!(s);
            }
        }
        let mut bytes = serde_json::to_vec(&msg).expect("JSON");
        bytes.push(0);
        if self.to.write_all(&bytes).is_err() {
            return Err(CdpError::Closed {
                log: self.log_tail(),
            });
        }
        let deadline = Instant::now() + self.timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.from.recv_timeout(left) {
                Ok(v) if v.get("id").and_then(Value::as_u64) == Some(id) => {
                    if let Some(e) = v.get("error") {
                        return Err(CdpError::Protocol {
                            method: method.into(),
                            message: e["message"].as_str().unwrap_or("?").to_string(),
                        });
                    }
                    return Ok(v.get("result").cloned().unwrap_or(Value::Null));
                }
                Ok(v) => {
                    if self.events.len() < 10_000 {
                        self.events.push(v);
                    }
                }
                Err(RecvTimeoutError::Timeout) => {
                    return Err(CdpError::Timeout {
                        method: method.into(),
                        seconds: self.timeout.as_secs(),
                    })
                }
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(CdpError::Closed {
                        log: self.log_tail(),
                    })
                }
            }
        }
    }

    /// A browser-level command.
    pub fn call(&mut self, method: &str, params: Value) -> Result<Value, CdpError> {
        self.send(method, params, false)
    }

    /// A command to the page opened by [`Browser::open`].
    pub fn page(&mut self, method: &str, params: Value) -> Result<Value, CdpError> {
        self.send(method, params, true)
    }

    /// Open `url` in a new tab of `width × height` CSS pixels and attach to it; later page
    /// commands go there. Console messages and exceptions are collected ([`Browser::console`]).
    pub fn open(&mut self, url: &str, width: u32, height: u32) -> Result<(), CdpError> {
        let t = self.call("Target.createTarget", json!({ "url": "about:blank" }))?;
        let target = t["targetId"].as_str().unwrap_or("").to_string();
        let a = self.call(
            "Target.attachToTarget",
            json!({ "targetId": target, "flatten": true }),
        )?;
        self.session = a["sessionId"].as_str().map(str::to_string);
        self.page("Runtime.enable", json!({}))?;
        self.page("Page.enable", json!({}))?;
        self.page(
            "Emulation.setDeviceMetricsOverride",
            json!({ "width": width, "height": height, "deviceScaleFactor": 1, "mobile": false }),
        )?;
        self.navigate(url)
    }

    /// Load `url` in the attached page.
    pub fn navigate(&mut self, url: &str) -> Result<(), CdpError> {
        let r = self.page("Page.navigate", json!({ "url": url }))?;
        if let Some(e) = r.get("errorText").and_then(Value::as_str) {
            return Err(CdpError::Protocol {
                method: "Page.navigate".into(),
                message: format!("{url}: {e}"),
            });
        }
        Ok(())
    }

    /// Evaluate `expr` in the page (promises awaited) and return its value as JSON.
    pub fn eval(&mut self, expr: &str) -> Result<Value, CdpError> {
        let r = self.page(
            "Runtime.evaluate",
            json!({ "expression": expr, "returnByValue": true, "awaitPromise": true }),
        )?;
        if let Some(e) = r.get("exceptionDetails") {
            let text = e["exception"]["description"]
                .as_str()
                .or(e["text"].as_str())
                .unwrap_or("?");
            return Err(CdpError::Script(text.to_string()));
        }
        Ok(r["result"].get("value").cloned().unwrap_or(Value::Null))
    }

    /// Evaluate `expr` every 50 ms until it is truthy (its value returned) or `seconds` pass.
    pub fn wait_for(&mut self, expr: &str, seconds: u64) -> Result<Value, CdpError> {
        let deadline = Instant::now() + Duration::from_secs(seconds);
        let mut last = Value::Null;
        while Instant::now() < deadline {
            match self.eval(expr) {
                Ok(v) if truthy(&v) => return Ok(v),
                Ok(v) => last = v,
                Err(CdpError::Script(e)) => last = Value::String(e),
                Err(e) => return Err(e),
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        Err(CdpError::WaitTimeout {
            expr: expr.into(),
            seconds,
            last: last.to_string(),
        })
    }

    /// A PNG screenshot of the page region `(x, y, w, h)` in CSS pixels, decoded to RGBA rows.
    pub fn screenshot(
        &mut self,
        x: f64,
        y: f64,
        w: f64,
        h: f64,
    ) -> Result<(u32, u32, Vec<u8>), CdpError> {
        let r = self.page(
            "Page.captureScreenshot",
            json!({ "format": "png",
                    "clip": { "x": x, "y": y, "width": w, "height": h, "scale": 1 } }),
        )?;
        let data = r["data"].as_str().unwrap_or("");
        let png = base64::engine::general_purpose::STANDARD
            .decode(data)
            .map_err(|e| CdpError::Screenshot(e.to_string()))?;
        decode_png(&png).map_err(CdpError::Screenshot)
    }

    /// Downloads go to `dir` (the page's `<a download>` links).
    pub fn allow_downloads(&mut self, dir: &Path) -> Result<(), CdpError> {
        self.call(
            "Browser.setDownloadBehavior",
            json!({ "behavior": "allow", "downloadPath": dir.display().to_string(),
                    "eventsEnabled": true }),
        )?;
        Ok(())
    }

    /// Give the `<input type=file>` matched by `selector` the file `path` (as a user picking
    /// it would), which fires its `change` event.
    pub fn set_file_input(&mut self, selector: &str, path: &Path) -> Result<(), CdpError> {
        let doc = self.page("DOM.getDocument", json!({}))?;
        let root = doc["root"]["nodeId"].clone();
        let node = self.page(
            "DOM.querySelector",
            json!({ "nodeId": root, "selector": selector }),
        )?;
        self.page(
            "DOM.setFileInputFiles",
            json!({ "files": [path.display().to_string()], "nodeId": node["nodeId"] }),
        )?;
        Ok(())
    }

    /// Console messages and uncaught exceptions of the page so far, one line each.
    pub fn console(&mut self) -> Vec<String> {
        while let Ok(v) = self.from.try_recv() {
            self.events.push(v);
        }
        self.events
            .iter()
            .filter_map(|e| match e["method"].as_str()? {
                "Runtime.consoleAPICalled" => {
                    let args: Vec<String> = e["params"]["args"]
                        .as_array()?
                        .iter()
                        .map(|a| {
                            a["value"]
                                .as_str()
                                .map(str::to_string)
                                .unwrap_or_else(|| a["description"].to_string())
                        })
                        .collect();
                    Some(format!(
                        "console.{}: {}",
                        e["params"]["type"].as_str().unwrap_or("log"),
                        args.join(" ")
                    ))
                }
                "Runtime.exceptionThrown" => Some(format!(
                    "exception: {}",
                    e["params"]["exceptionDetails"]["exception"]["description"]
                        .as_str()
                        .or(e["params"]["exceptionDetails"]["text"].as_str())
                        .unwrap_or("?")
                )),
                _ => None,
            })
            .collect()
    }

    /// Close the browser (and wait for it).
    pub fn close(mut self) {
        let _ = self.call("Browser.close", json!({}));
        let deadline = Instant::now() + Duration::from_secs(10);
        while Instant::now() < deadline {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

fn truthy(v: &Value) -> bool {
    match v {
        Value::Null => false,
        Value::Bool(b) => *b,
        Value::Number(n) => n.as_f64().is_some_and(|x| x != 0.0),
        Value::String(s) => !s.is_empty(),
        _ => true,
    }
}

/// RGBA8 rows of a PNG (RGB and RGBA, 8 bits).
pub fn decode_png(bytes: &[u8]) -> Result<(u32, u32, Vec<u8>), String> {
    let mut decoder = png::Decoder::new(io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(|e| e.to_string())?;
    let mut buf = vec![0; reader.output_buffer_size().ok_or("PNG too large")?];
    let info = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    let (w, h) = (info.width, info.height);
    let rgba = match info.color_type {
        png::ColorType::Rgba => buf[..(w * h * 4) as usize].to_vec(),
        png::ColorType::Rgb => buf[..(w * h * 3) as usize]
            .chunks(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect(),
        other => return Err(format!("unexpected PNG colour type {other:?}")),
    };
    Ok((w, h, rgba))
}
