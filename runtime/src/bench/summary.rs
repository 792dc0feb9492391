//! The figures in a few short lines for a small screen (the phone app's bench mode).

use super::{Figures, Finish, Scene};

/// Longest line [`summary_lines`] gives: legible in the 5×7 font across a phone held upright.
pub const SUMMARY_LINE_CHARS: usize = 40;

/// `s` cut to `n` characters ("..." at the end when cut).
fn fit(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        return s.to_string();
    }
    let mut o: String = s.chars().take(n.saturating_sub(3)).collect();
    o.push_str("...");
    o
}

/// The figures in short ASCII lines (at most [`SUMMARY_LINE_CHARS`]) for a small screen, the
/// phone app's bench mode: per size the frame rate and work per frame of the render loops,
/// then CPU, motion, memory, GPU and CPU names.
pub fn summary_lines(f: &Figures) -> Vec<String> {
    let paced = f.profile.pacing.hz();
    let mut v = vec![format!(
        "PROFILE {}{}",
        f.profile.name.as_str(),
        paced
            .map(|hz| format!(", PACED {hz} HZ"))
            .unwrap_or_default()
    )];
    for size in &f.sizes {
        let missed: u64 = size.runs.iter().map(|t| t.missed).sum();
        v.push(match paced {
            Some(_) => format!("{}x{}: {missed} VSYNCS MISSED", size.width, size.height),
            None => format!("{}x{}:", size.width, size.height),
        });
        for t in size.runs.iter().filter(|t| t.run.scene == Scene::Full) {
            let msaa = match (t.run.samples, t.samples) {
                (1, _) => "NO MSAA".to_string(),
                (asked, 1) => format!("MSAA {asked}->1"),
                (_, got) => format!("MSAA {got}"),
            };
            let what = if t.run.finish == Finish::ReadBack {
                "EXPORT"
            } else {
                "RENDER"
            };
            v.push(format!(
                " {what} {msaa:<9} {:>6.1} FPS {:>6.2} MS",
                t.fps,
                t.frame_ms_mean()
            ));
        }
    }
    let r = &f.reference().runs[0];
    v.push(format!(
        "CPU/FRAME {:.1} US, POSE {:.2} US",
        r.cpu_us(),
        f.pose_us
    ));
    v.push(format!("CLIP DECODE {:.1} US", f.decode_us));
    v.push(format!(
        "ARCHIVE {} B, {:.0} B/WORD",
        f.archive_bytes,
        f.clip_bytes as f64 / f.words.max(1) as f64
    ));
    v.push(format!(
        "PEAK HEAP {}, RSS {}",
        f.peak_heap
            .map(|b| format!("{:.2} MB", b as f64 / 1e6))
            .unwrap_or_else(|| "?".into()),
        f.vm_hwm_kib
            .map(|k| format!("{:.0} MB", k as f64 * 1024.0 / 1e6))
            .unwrap_or_else(|| "?".into())
    ));
    if let Some(g) = &f.gl_renderer {
        v.push(format!("GPU {g}"));
    }
    if let Some(c) = &f.device.cpu_model {
        v.push(format!("CPU {c}"));
    }
    v.push(format!(
        "{} CORES ONLINE",
        f.device
            .cpus_online
            .map(|n| n.to_string())
            .as_deref()
            .unwrap_or("?")
    ));
    v.into_iter()
        .map(|l| {
            // Only what the 5×7 font draws (it has ASCII, not "×" or "µ").
            let l: String = l
                .chars()
                .map(|c| if c.is_ascii() { c } else { '?' })
                .collect();
            fit(&l, SUMMARY_LINE_CHARS)
        })
        .collect()
}
