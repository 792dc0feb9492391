//! `signrt bench --json` and the phone's `bench.json`: one object, written with serde_json.
//!
//! The fields up to `joints_retargeted` are those `signrt bench --json` printed before the bench
//! moved into the library (the top-level figures are for 480×800, [`super::REFERENCE_SIZE`]);
//! the rest were added for comparing devices (issue 17). Add fields, don't rename them.

use serde::ser::{Serialize, SerializeMap, Serializer};

use super::{Figures, Finish, SizeFigures, Timed};

/// `x` rounded to `digits` decimals (the figures are not more precise than that).
fn round(x: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (x * k).round() / k
}

#[derive(serde::Serialize)]
struct Json<'a> {
    archive_bytes: usize,
    clip_bytes: usize,
    words: usize,
    motion_seconds: f64,
    bytes_per_word: f64,
    bytes_per_second_of_motion: f64,
    clip_decode_us: f64,
    pose_us: f64,
    sentence_words: usize,
    sentence_seconds: f64,
    frame_cpu_us: FrameCpu,
    headless_fps: f64,
    fps_frames: usize,
    width: u32,
    height: u32,
    vertices: usize,
    triangles: usize,
    /// The avatar's face blend shapes, and the vertices they move (blended on the CPU).
    face_shapes: usize,
    face_vertices: usize,
    /// `GL_VERSION`.
    gl: &'a str,
    /// CPUs this process may run on.
    cpus: Option<usize>,
    lp_num_threads: Option<&'a str>,
    runs: Runs<'a>,
    peak_heap_bytes: Option<usize>,
    vm_hwm_kib: Option<u64>,
    avatar_joints: usize,
    joints_retargeted: usize,
    // Added with the phone and kiosk benches.
    /// `default`, `low-end` or `phone`.
    profile: &'a str,
    /// Frames paced on a vsync clock of this rate; null when unpaced.
    paced_hz: Option<f64>,
    msaa_runs: bool,
    pinned_cpu: Option<usize>,
    gl_renderer: Option<&'a str>,
    gl_vendor: Option<&'a str>,
    os: &'a str,
    arch: &'a str,
    device_model: Option<&'a str>,
    cpu_model: Option<&'a str>,
    cpus_online: Option<usize>,
    signrt_version: &'a str,
    /// The sizes after the first (the phone's screen), each with its own loops.
    other_sizes: Vec<Size<'a>>,
    // Added with mouthing (issue 26).
    /// `full`, `reduced` or `off`.
    mouthing: &'a str,
}

#[derive(serde::Serialize)]
struct FrameCpu {
    sampling: f64,
    palette: f64,
    prepare: f64,
    /// The face blend, part of `prepare`.
    face_blend: f64,
    total: f64,
    draw_submission: f64,
    // Added: per-frame medians and the 95th percentile (the means above count preempted frames).
    total_median: f64,
    total_p95: f64,
    face_blend_median: f64,
}

#[derive(serde::Serialize)]
struct Size<'a> {
    width: u32,
    height: u32,
    headless_fps: Option<f64>,
    runs: Runs<'a>,
}

/// The loops of one size as an object keyed by loop name, in the profile's order.
struct Runs<'a>(&'a [Timed]);

#[derive(serde::Serialize)]
struct RunJson {
    fps: f64,
    msaa_samples: i32,
    read_back: bool,
    ms_per_frame: f64,
    cpu_us: f64,
    gl_calls_us: f64,
    finish_us: f64,
    // Added: work per frame whatever the pacing, and missed vsync ticks.
    frame_ms: f64,
    frame_ms_p95: f64,
    frame_ms_max: f64,
    missed_vsyncs: u64,
}

impl Serialize for Runs<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for t in self.0 {
            m.serialize_entry(
                t.run.key,
                &RunJson {
                    fps: round(t.fps, 1),
                    msaa_samples: t.samples,
                    read_back: t.run.finish == Finish::ReadBack,
                    ms_per_frame: round(t.ms_per_frame(), 3),
                    cpu_us: round(t.cpu_us(), 2),
                    gl_calls_us: round(t.submit_us, 2),
                    finish_us: round(t.finish_us, 2),
                    frame_ms: round(t.frame_ms_mean(), 3),
                    frame_ms_p95: round(t.frame_ms_quantile(0.95), 3),
                    frame_ms_max: round(t.frame_ms_quantile(1.0), 3),
                    missed_vsyncs: t.missed,
                },
            )?;
        }
        m.end()
    }
}

fn headline(size: &SizeFigures) -> Option<f64> {
    size.run("render").map(|t| round(t.fps, 1))
}

/// One line of JSON.
pub fn to_json(f: &Figures) -> String {
    let reference = f.reference();
    let r = &reference.runs[0];
    let j = Json {
        archive_bytes: f.archive_bytes,
        clip_bytes: f.clip_bytes,
        words: f.words,
        motion_seconds: round(f.motion_s, 3),
        bytes_per_word: round(f.clip_bytes as f64 / f.words.max(1) as f64, 1),
        bytes_per_second_of_motion: round(f.clip_bytes as f64 / f.motion_s.max(1e-9), 1),
        clip_decode_us: round(f.decode_us, 2),
        pose_us: round(f.pose_us, 2),
        sentence_words: f.sentence_words,
        sentence_seconds: round(f.sentence_s as f64, 3),
        frame_cpu_us: FrameCpu {
            sampling: round(r.sample_us, 2),
            palette: round(r.palette_us, 2),
            prepare: round(r.prepare_us, 2),
            face_blend: round(r.face_us, 2),
            total: round(r.cpu_us(), 2),
            draw_submission: round(r.submit_us, 2),
            total_median: round(r.cpu_us_quantile(0.5), 2),
            total_p95: round(r.cpu_us_quantile(0.95), 2),
            face_blend_median: round(r.face_us_quantile(0.5), 2),
        },
        headless_fps: round(r.fps, 1),
        fps_frames: f.frames,
        width: reference.width,
        height: reference.height,
        vertices: f.vertices,
        triangles: f.triangles,
        face_shapes: f.face_shapes,
        face_vertices: f.face_vertices,
        gl: &f.renderer,
        cpus: f.cpus,
        lp_num_threads: f.lp_num_threads.as_deref(),
        runs: Runs(&reference.runs),
        peak_heap_bytes: f.peak_heap,
        vm_hwm_kib: f.vm_hwm_kib,
        avatar_joints: f.avatar_joints,
        joints_retargeted: f.joints_matched,
        profile: f.profile.name.as_str(),
        mouthing: f.profile.mouthing.name(),
        paced_hz: f.profile.pacing.hz(),
        msaa_runs: f.profile.msaa,
        pinned_cpu: f.pinned_cpu,
        gl_renderer: f.gl_renderer.as_deref(),
        gl_vendor: f.gl_vendor.as_deref(),
        os: f.device.os,
        arch: f.device.arch,
        device_model: f.device.model.as_deref(),
        cpu_model: f.device.cpu_model.as_deref(),
        cpus_online: f.device.cpus_online,
        signrt_version: env!("CARGO_PKG_VERSION"),
        other_sizes: f.sizes[1..]
            .iter()
            .map(|s| Size {
                width: s.width,
                height: s.height,
                headless_fps: headline(s),
                runs: Runs(&s.runs),
            })
            .collect(),
    };
    // Plain numbers, strings and maps with string keys: serialising cannot fail, but if it
    // did, the error is reported in the object's place rather than as a panic.
    serde_json::to_string(&j)
        .unwrap_or_else(|e| serde_json::json!({ "error": e.to_string() }).to_string())
}
