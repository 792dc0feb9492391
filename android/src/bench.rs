//! The phone app's bench mode, GL-free parts: the request (from the launching intent, through
//! `BenchBridge.java` and [`crate::bridge`]), and what is done with the figures: one line of JSON
//! in logcat under [`LOG_TAG`], the same JSON in [`JSON_FILE`] in the app's files folder, and the
//! lines shown on screen. The measuring is `signrt::bench` (profile `phone`), the code
//! `signrt bench` runs on a desktop; [`crate::stage`] steps it in the GL context.
//!
//! ```sh
//! adb shell am start -n org.signrt.player/.MainActivity --ez bench true [--ei frames 180]
//! adb logcat -d -s signrt-bench:I -v raw          # the JSON, one line
//! adb pull /sdcard/Android/data/org.signrt.player/files/bench.json
//! ```

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use signrt::bench::{profile::PHONE_FRAMES, report, summary_lines, Figures, Profile};

/// The logcat tag of the JSON line (`adb logcat -s signrt-bench`).
pub const LOG_TAG: &str = "signrt-bench";

/// The JSON's file name in the files folder the request names.
pub const JSON_FILE: &str = "bench.json";

/// Longest message one logcat entry keeps whole: liblog's payload is 4068 bytes for the
/// priority (1), the tag and the message with their NULs, so 4068 − 1 − 13 − 1 with this tag;
/// a longer JSON goes out in numbered parts instead.
pub const LOGCAT_LINE_MAX: usize = 4068 - 1 - (LOG_TAG.len() + 1) - 1;

/// Most frames per loop a request may ask for (a paced loop of 3000 frames takes 50 s; with
/// 36 loops that is already half an hour).
pub const MAX_FRAMES: usize = 3000;

/// How long the figures stay on screen before playback goes on (a tap goes on at once).
pub const SHOW_SECONDS: f64 = 60.0;

/// A bench asked for by the launching intent.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BenchRequest {
    /// Frames per loop.
    pub frames: usize,
    /// Where `bench.json` goes (`getExternalFilesDir`, else `getFilesDir`); `None`: logcat only.
    pub out_dir: Option<PathBuf>,
}

impl BenchRequest {
    /// From the intent's extras: `frames` ≤ 0 means the default ([`PHONE_FRAMES`]), more than
    /// [`MAX_FRAMES`] is cut to it; an empty folder name means none.
    pub fn from_intent(frames: i32, out_dir: Option<&str>) -> BenchRequest {
        let frames = if frames <= 0 {
            PHONE_FRAMES
        } else {
            (frames as usize).min(MAX_FRAMES)
        };
        BenchRequest {
            frames,
            out_dir: out_dir.filter(|d| !d.trim().is_empty()).map(PathBuf::from),
        }
    }

    /// The profile for a screen of `screen` physical pixels.
    pub fn profile(&self, screen: (u32, u32)) -> Profile {
        Profile::phone(screen, self.frames)
    }
}

static REQUEST: Mutex<Option<BenchRequest>> = Mutex::new(None);

/// Ask for a bench (the JNI bridge calls this; a second request before the first started
/// replaces it).
pub fn request(r: BenchRequest) {
    *REQUEST.lock().unwrap_or_else(|p| p.into_inner()) = Some(r);
}

/// The pending request, if any (the stage takes it when it can start).
pub fn take_request() -> Option<BenchRequest> {
    REQUEST.lock().unwrap_or_else(|p| p.into_inner()).take()
}

/// Write `json` (and a newline) to `dir/bench.json`, through a temporary file so a reader never
/// sees half of it. Returns the path.
pub fn save(dir: &Path, json: &str) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    let path = dir.join(JSON_FILE);
    let tmp = dir.join(format!("{JSON_FILE}.tmp"));
    std::fs::write(&tmp, format!("{json}\n"))?;
    std::fs::rename(&tmp, &path)?;
    Ok(path)
}

/// The log messages for `json`: the JSON itself when it fits [`LOGCAT_LINE_MAX`], else
/// `part i/n: …` pieces to be joined (cut on character boundaries).
pub fn log_lines(json: &str) -> Vec<String> {
    if json.len() <= LOGCAT_LINE_MAX {
        return vec![json.to_string()];
    }
    let room = LOGCAT_LINE_MAX - 32;
    let mut parts = Vec::new();
    let mut rest = json;
    while !rest.is_empty() {
        let mut cut = room.min(rest.len());
        while !rest.is_char_boundary(cut) {
            cut -= 1;
        }
        parts.push(&rest[..cut]);
        rest = &rest[cut..];
    }
    let n = parts.len();
    parts
        .iter()
        .enumerate()
        .map(|(i, p)| format!("part {}/{n}: {p}", i + 1))
        .collect()
}

/// One message under `tag`: logcat (priority INFO) on Android, `tag: message` on stderr
/// elsewhere (where the host test reads it).
pub fn write_log(tag: &str, message: &str) {
    #[cfg(target_os = "android")]
    {
        use miniquad::native::android::ndk_sys;
        if let (Ok(t), Ok(m)) = (std::ffi::CString::new(tag), std::ffi::CString::new(message)) {
            // SAFETY: two valid NUL-terminated strings for __android_log_write.
            unsafe {
                ndk_sys::__android_log_write(
                    ndk_sys::android_LogPriority_ANDROID_LOG_INFO as _,
                    t.as_ptr(),
                    m.as_ptr(),
                )
            };
        }
    }
    #[cfg(not(target_os = "android"))]
    eprintln!("{tag}: {message}");
}

/// What became of a finished bench: the JSON and where it went, and the lines for the screen.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Outcome {
    pub json: String,
    /// The file written, or why it could not be.
    pub saved: Result<PathBuf, String>,
    pub lines: Vec<String>,
}

/// Log the figures as JSON under [`LOG_TAG`], save them next to the request's folder, and make
/// the screen's lines (the figures, where the file went, how to go on).
pub fn complete(figures: &Figures, request: &BenchRequest) -> Outcome {
    let json = report(figures, true);
    for line in log_lines(&json) {
        write_log(LOG_TAG, &line);
    }
    let saved = match &request.out_dir {
        Some(dir) => save(dir, &json).map_err(|e| format!("{}: {e}", dir.display())),
        None => Err("no files folder given".to_string()),
    };
    let mut lines = vec!["SIGNRT BENCH DONE".to_string()];
    lines.extend(summary_lines(figures));
    lines.push(match &saved {
        Ok(_) => format!("SAVED {JSON_FILE}, LOGCAT {LOG_TAG}"),
        Err(_) => format!("NOT SAVED; LOGCAT {LOG_TAG}"),
    });
    lines.push("TAP TO CONTINUE".to_string());
    Outcome { json, saved, lines }
}

/// The screen's lines while the bench runs.
pub fn progress_lines(
    done: usize,
    total: usize,
    next: Option<&str>,
    sizes: &[(u32, u32)],
) -> Vec<String> {
    let mut v = vec![
        "SIGNRT BENCH".to_string(),
        format!("LOOP {} OF {total}", (done + 1).min(total)),
    ];
    if let Some(n) = next {
        v.push(n.to_string());
    }
    let s: Vec<String> = sizes.iter().map(|(w, h)| format!("{w}x{h}")).collect();
    v.push(format!("AT {}", s.join(" AND ")));
    v.push("PLEASE WAIT".to_string());
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use signrt::bench::profile::REFERENCE_SIZE;

    #[test]
    fn intent_extras_become_a_request() {
        let r = BenchRequest::from_intent(0, Some("/data/files"));
        assert_eq!(r.frames, PHONE_FRAMES);
        assert_eq!(r.out_dir.as_deref(), Some(Path::new("/data/files")));
        assert_eq!(BenchRequest::from_intent(-5, None).frames, PHONE_FRAMES);
        assert_eq!(BenchRequest::from_intent(60, Some("")).out_dir, None);
        assert_eq!(BenchRequest::from_intent(i32::MAX, None).frames, MAX_FRAMES);
        let p = BenchRequest::from_intent(90, None).profile((1080, 2400));
        assert_eq!(p.sizes, vec![REFERENCE_SIZE, (1080, 2400)]);
        assert_eq!(p.frames, 90);
    }

    #[test]
    fn the_phone_json_fits_one_logcat_line() {
        // Two sizes, every loop, and device strings as long as phones give.
        let f = Figures::example(Profile::phone((1440, 3200), PHONE_FRAMES));
        let json = report(&f, true);
        println!("phone JSON: {} bytes of {LOGCAT_LINE_MAX}", json.len());
        assert!(json.len() <= LOGCAT_LINE_MAX, "{} bytes", json.len());
        assert_eq!(log_lines(&json), vec![json.clone()]);
    }

    #[test]
    fn a_longer_json_goes_out_in_parts_that_join_up() {
        let json = format!("{{\"x\":\"{}\"}}", "你".repeat(3 * LOGCAT_LINE_MAX));
        let lines = log_lines(&json);
        assert!(lines.len() > 1);
        let mut joined = String::new();
        for (i, l) in lines.iter().enumerate() {
            assert!(l.len() <= LOGCAT_LINE_MAX, "{}", l.len());
            let prefix = format!("part {}/{}: ", i + 1, lines.len());
            joined.push_str(l.strip_prefix(&prefix).expect("numbered"));
        }
        assert_eq!(joined, json);
    }

    #[test]
    fn complete_saves_the_json_and_says_where() {
        let dir = std::env::temp_dir().join(format!("signrt-bench-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let f = Figures::example(Profile::phone((720, 1600), 30));
        let out = complete(&f, &BenchRequest::from_intent(30, dir.to_str()));
        let path = out.saved.clone().expect("saved");
        assert_eq!(path, dir.join(JSON_FILE));
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.trim_end(), out.json);
        let v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
        assert_eq!(v["profile"], "phone");
        assert!(out.lines.iter().any(|l| l.starts_with("720x1600")));
        assert_eq!(
            out.lines.last().map(String::as_str),
            Some("TAP TO CONTINUE")
        );
        // A folder that cannot be made: said on screen, the app goes on.
        let blocked = dir.join(JSON_FILE).join("sub");
        let out = complete(&f, &BenchRequest::from_intent(30, blocked.to_str()));
        assert!(out.saved.is_err());
        assert!(out.lines.iter().any(|l| l.starts_with("NOT SAVED")));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
