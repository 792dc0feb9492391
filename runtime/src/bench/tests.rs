//! The report's JSON (the interface), table and screen lines, on figures made without GL.

use super::*;
use serde_json::Value;

/// What `signrt bench --json` printed before the bench moved into the library (the
/// interface), with each field's JSON type.
const TOP_FIELDS: [(&str, &str); 26] = [
    ("archive_bytes", "number"),
    ("clip_bytes", "number"),
    ("words", "number"),
    ("motion_seconds", "number"),
    ("bytes_per_word", "number"),
    ("bytes_per_second_of_motion", "number"),
    ("clip_decode_us", "number"),
    ("pose_us", "number"),
    ("sentence_words", "number"),
    ("sentence_seconds", "number"),
    ("frame_cpu_us", "object"),
    ("headless_fps", "number"),
    ("fps_frames", "number"),
    ("width", "number"),
    ("height", "number"),
    ("vertices", "number"),
    ("triangles", "number"),
    ("gl", "string"),
    ("cpus", "number"),
    ("lp_num_threads", "string|null"),
    ("runs", "object"),
    ("peak_heap_bytes", "number"),
    ("vm_hwm_kib", "number"),
    ("avatar_joints", "number"),
    ("joints_retargeted", "number"),
    ("frame_cpu_us.total", "number"),
];
const CPU_FIELDS: [&str; 5] = ["sampling", "palette", "prepare", "total", "draw_submission"];
const RUN_FIELDS: [&str; 7] = [
    "fps",
    "msaa_samples",
    "read_back",
    "ms_per_frame",
    "cpu_us",
    "gl_calls_us",
    "finish_us",
];

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "bool",
        Value::Number(_) => "number",
        Value::String(_) => "string",
        Value::Array(_) => "array",
        Value::Object(_) => "object",
    }
}

fn parse(f: &Figures) -> Value {
    let s = report(f, true);
    assert!(!s.contains('\n'), "one line");
    serde_json::from_str(&s).unwrap_or_else(|e| panic!("{e}: {s}"))
}

/// The loop names of the top-level `runs`, in the order the text has them (serde_json's
/// `Value` sorts its keys).
fn run_keys_in_order(f: &Figures) -> Vec<&'static str> {
    let s = report(f, true);
    let runs = &s[s.find("\"runs\":{").expect("runs")..];
    let mut keys: Vec<(usize, &'static str)> = RUNS
        .iter()
        .filter_map(|r| runs.find(&format!("\"{}\":{{", r.key)).map(|i| (i, r.key)))
        .filter(|&(i, _)| i < runs.find("}}").unwrap_or(usize::MAX))
        .collect();
    keys.sort();
    keys.into_iter().map(|(_, k)| k).collect()
}

#[test]
fn json_keeps_every_field_signrt_bench_printed() {
    let v = parse(&Figures::example(Profile::desktop(300)));
    for (path, want) in TOP_FIELDS {
        let got = path.split('.').fold(&v, |v, k| &v[k]);
        assert!(
            want.split('|').any(|w| w == kind(got)),
            "{path}: {} is not {want}",
            kind(got)
        );
    }
    for k in CPU_FIELDS {
        assert_eq!(kind(&v["frame_cpu_us"][k]), "number", "frame_cpu_us.{k}");
    }
    let runs = v["runs"].as_object().expect("runs");
    let want: Vec<&str> = RUNS.iter().map(|r| r.key).collect();
    assert_eq!(
        run_keys_in_order(&Figures::example(Profile::desktop(300))),
        want,
        "every loop, in the order they always had"
    );
    for (key, run) in runs {
        for k in RUN_FIELDS {
            assert!(!run[k].is_null(), "runs.{key}.{k}");
        }
        assert_eq!(run["read_back"], Value::Bool(key.starts_with("export")));
    }
    // The headline is the render loop at 480×800.
    assert_eq!(
        (v["width"].as_u64(), v["height"].as_u64()),
        (Some(480), Some(800))
    );
    assert_eq!(v["headless_fps"], v["runs"]["render"]["fps"]);
    assert_eq!(v["profile"], "default");
    assert_eq!(v["paced_hz"], Value::Null);
    assert_eq!(v["other_sizes"], Value::Array(vec![]));
}

#[test]
fn json_adds_the_device_and_the_other_sizes() {
    let v = parse(&Figures::example(Profile::phone((1080, 2340), 180)));
    for k in [
        "gl_renderer",
        "gl_vendor",
        "cpu_model",
        "device_model",
        "os",
        "arch",
    ] {
        assert_eq!(kind(&v[k]), "string", "{k}");
    }
    assert_eq!(v["cpus_online"].as_u64(), Some(8));
    assert_eq!(v["profile"], "phone");
    assert_eq!(v["paced_hz"].as_f64(), Some(profile::PHONE_VSYNC_HZ));
    let other = v["other_sizes"].as_array().expect("other sizes");
    assert_eq!(other.len(), 1);
    assert_eq!(
        (other[0]["width"].as_u64(), other[0]["height"].as_u64()),
        (Some(1080), Some(2340))
    );
    assert_eq!(
        other[0]["runs"].as_object().map(|r| r.len()),
        Some(RUNS.len())
    );
    assert_eq!(v["runs"]["render"]["missed_vsyncs"].as_u64(), Some(12));
    assert_eq!(v["runs"]["render"]["frame_ms_max"].as_f64(), Some(33.125));
    // Low-end: no MSAA loop is reported as if it had run.
    assert_eq!(
        run_keys_in_order(&Figures::example(Profile::low_end(300))),
        ["render", "export", "clear_only", "vertex_only"]
    );
}

#[test]
fn the_table_and_the_screen_lines_show_every_size() {
    let f = Figures::example(Profile::phone((720, 1600), 180));
    let t = report(&f, false);
    assert!(t.contains("480x800, 180 frames each") && t.contains("720x1600, 180 frames each"));
    assert!(
        t.contains("missed"),
        "paced: the table counts missed vsyncs"
    );
    let lines = summary_lines(&f);
    assert!(lines.iter().any(|l| l.starts_with("480x800")));
    assert!(lines.iter().any(|l| l.starts_with("720x1600")));
    assert!(lines.iter().any(|l| l.starts_with("GPU Adreno")));
    for l in &lines {
        assert!(l.chars().count() <= SUMMARY_LINE_CHARS, "{l:?}");
        assert!(l.chars().all(crate::render::font::has_glyph), "{l:?}");
    }
}

#[test]
fn quantiles_of_the_work_per_frame() {
    let mut t = Figures::example(Profile::desktop(3)).sizes[0].runs[0].clone();
    t.frame_ms = vec![4.0, 1.0, 3.0, 2.0, 100.0];
    assert_eq!(t.frame_ms_quantile(0.5), 3.0);
    assert_eq!(t.frame_ms_quantile(1.0), 100.0);
    assert_eq!(t.frame_ms_quantile(0.0), 1.0);
    assert!((t.frame_ms_mean() - 22.0).abs() < 1e-9);
    let merged = t.merge(1, &t);
    assert_eq!(merged.frame_ms.len(), 10);
    assert_eq!(merged.missed, 2 * t.missed);
}

/// The per-frame medians (added, for the headline loop only: per loop they would not fit the
/// phone's one logcat line): the example's frames take 20, 25 and 900 µs outside GL (one
/// preempted), so the mean is 315 and the median 25; its face blends 5, 6 and 700.
#[test]
fn json_gives_per_frame_medians_that_a_preempted_frame_does_not_move() {
    let v = parse(&Figures::example(Profile::desktop(300)));
    let cpu = &v["frame_cpu_us"];
    assert_eq!(cpu["total_median"].as_f64(), Some(25.0));
    assert_eq!(cpu["total_p95"].as_f64(), Some(900.0));
    assert_eq!(cpu["face_blend_median"].as_f64(), Some(6.0));
    let text = report(&Figures::example(Profile::desktop(300)), false);
    assert!(
        text.contains("frame CPU, median  25.00 us outside GL (p95 900.00), face blend 6.00"),
        "{text}"
    );
}
