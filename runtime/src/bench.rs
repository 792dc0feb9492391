//! The benchmark behind `signrt bench` and the phone app's bench mode: archive size per word and
//! per second of motion, clip decode and pose times, CPU time per frame, headless frames per
//! second at 480×800 (and at any other size a [`Profile`] names), peak heap and resident memory,
//! and what it ran on ([`Device`], GL strings). One [`Figures`], printed by [`report`] as a table
//! or as JSON with the same fields on every device.
//!
//! A front end makes a [`Bench`] inside its GL context and calls [`Bench::step`] once per frame
//! it is given (each step is one timed loop, so a phone can show progress between loops), then
//! [`Bench::finish`]; [`measure`] does all of it at once.

use std::time::{Duration, Instant};

use crate::render::{Camera, Offscreen, Renderer, SubtitleStyle, View, Viewport};
use miniquad::RenderingBackend;

use crate::format::Archive;
use crate::signer::Signer;
use crate::text::TextPlan;

pub mod device;
mod error;
mod example;
mod figures;
mod json;
pub mod profile;
mod stepper;
mod summary;
#[cfg(test)]
mod tests;

pub use device::Device;
pub use error::BenchError;
pub use figures::SizeFigures;
pub use profile::{Pacer, Pacing, Profile, ProfileName, REFERENCE_SIZE};
pub use stepper::Bench;
pub use summary::{summary_lines, SUMMARY_LINE_CHARS};

/// Words in the benchmark sentence.
pub const SENTENCE_WORDS: usize = 20;

/// The benchmark sentence: the first [`SENTENCE_WORDS`] signed words of the dictionary that are
/// not letters or numbers (so each is one sign, not a spelling), separated by spaces.
pub fn sentence(archive: &crate::format::Archive) -> (String, usize) {
    let words: Vec<&str> = archive
        .clips()
        .iter()
        .map(|c| c.gloss.as_str())
        .filter(|g| !g.chars().all(|c| c.is_ascii_alphanumeric()))
        .take(SENTENCE_WORDS)
        .collect();
    (words.join(" "), words.len())
}

/// How one timed loop finishes each frame.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Finish {
    /// `glFinish`: the frame is rasterised, nothing is read back (what a display needs).
    Wait,
    /// `glReadPixels` into memory and flip to top-down rows (what an export needs).
    ReadBack,
}

/// What a timed loop draws.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Scene {
    /// The avatar and the subtitle strip, full viewport.
    Full,
    /// Clear only: the cost of the pass itself (clear, resolve, finish).
    ClearOnly,
    /// The avatar into a 1×1 viewport: vertex shading and clipping, almost no pixels.
    VertexOnly,
}

/// One kind of timed loop; `key` names it in the JSON's `runs`.
#[derive(Debug, PartialEq)]
pub struct Run {
    label: &'static str,
    key: &'static str,
    samples: i32,
    finish: Finish,
    scene: Scene,
}

const RUNS: [Run; 6] = [
    Run {
        label: "render, no MSAA",
        key: "render",
        samples: 1,
        finish: Finish::Wait,
        scene: Scene::Full,
    },
    Run {
        label: "render, MSAA 4",
        key: "render_msaa4",
        samples: 4,
        finish: Finish::Wait,
        scene: Scene::Full,
    },
    Run {
        label: "export, no MSAA",
        key: "export",
        samples: 1,
        finish: Finish::ReadBack,
        scene: Scene::Full,
    },
    Run {
        label: "export, MSAA 4",
        key: "export_msaa4",
        samples: 4,
        finish: Finish::ReadBack,
        scene: Scene::Full,
    },
    Run {
        label: "profile: clear only",
        key: "clear_only",
        samples: 1,
        finish: Finish::Wait,
        scene: Scene::ClearOnly,
    },
    Run {
        label: "profile: vertices only",
        key: "vertex_only",
        samples: 1,
        finish: Finish::Wait,
        scene: Scene::VertexOnly,
    },
];

/// The face drawn in the benchmark: the motion's where it moves, else a test face that keeps
/// moving (jaw, smile, brows; a blink every 3 s), so the face blend runs every frame.
fn bench_face(motion: &crate::face::FaceWeights, t: f32, out: &mut crate::face::FaceWeights) {
    *out = *motion;
    if crate::face_shapes::is_active(motion) {
        return;
    }
    let ch = |n: &str| crate::face::face_channel(n).expect("channel name");
    let s = (t * 3.0).sin() * 0.5 + 0.5;
    out[ch("jawOpen")] = 0.4 * s;
    out[ch("mouthSmileLeft")] = 0.3 * (1.0 - s);
    out[ch("mouthSmileRight")] = 0.3 * (1.0 - s);
    out[ch("browInnerUp")] = 0.5 * s;
    let blink = if t % 3.0 < 0.15 { 1.0 } else { 0.0 };
    out[ch("eyeBlinkLeft")] = blink;
    out[ch("eyeBlinkRight")] = blink;
}

/// One timed loop's result.
#[derive(Clone, Debug)]
pub struct Timed {
    samples: i32,
    fps: f64,
    /// Per frame, µs: sampling, palette (retarget + FK), uniform and subtitle preparation (ours,
    /// no GL), GL calls (driver; llvmpipe shades vertices here), finish (glFinish or read-back).
    sample_us: f64,
    palette_us: f64,
    /// Face blend (CPU, the vertices the shapes move) inside `prepare_us`.
    face_us: f64,
    prepare_us: f64,
    submit_us: f64,
    finish_us: f64,
    run: &'static Run,
    /// Each frame's work, ms: from its preparation to its finish (no pacing sleep).
    frame_ms: Vec<f32>,
    /// Each frame's CPU time outside GL and its face blend, µs (what `cpu_us` and `face_us`
    /// average): their median is the figure a preemption on a shared machine does not move.
    cpu_frame_us: Vec<f32>,
    face_frame_us: Vec<f32>,
    /// Vsync ticks that passed with no new frame (paced loops; 0 unpaced).
    missed: u64,
}

impl Timed {
    /// Combine with one more loop of the same length; `self` already holds `n` loops.
    fn merge(&self, n: usize, o: &Timed) -> Timed {
        let (n, m) = (n as f64, n as f64 + 1.0);
        let mean = |a: f64, b: f64| (a * n + b) / m;
        Timed {
            samples: self.samples.min(o.samples),
            // Frames over total time: the harmonic mean of equal-length loops.
            fps: m / (n / self.fps.max(1e-9) + 1.0 / o.fps.max(1e-9)),
            sample_us: mean(self.sample_us, o.sample_us),
            palette_us: mean(self.palette_us, o.palette_us),
            face_us: mean(self.face_us, o.face_us),
            prepare_us: mean(self.prepare_us, o.prepare_us),
            submit_us: mean(self.submit_us, o.submit_us),
            finish_us: mean(self.finish_us, o.finish_us),
            run: self.run,
            frame_ms: [&self.frame_ms[..], &o.frame_ms[..]].concat(),
            cpu_frame_us: [&self.cpu_frame_us[..], &o.cpu_frame_us[..]].concat(),
            face_frame_us: [&self.face_frame_us[..], &o.face_frame_us[..]].concat(),
            missed: self.missed + o.missed,
        }
    }
}

/// Everything a bench measured (read with the accessors in `bench/figures.rs`).
#[derive(Clone, Debug)]
pub struct Figures {
    archive_bytes: usize,
    clip_bytes: usize,
    words: usize,
    motion_s: f64,
    decode_us: f64,
    pose_us: f64,
    sentence_words: usize,
    sentence_s: f32,
    /// One per size of the profile, in its order (the first is [`REFERENCE_SIZE`]).
    sizes: Vec<SizeFigures>,
    frames: usize,
    vertices: usize,
    triangles: usize,
    face_shapes: usize,
    face_vertices: usize,
    /// `GL_VERSION`.
    renderer: String,
    /// CPUs this process may run on.
    cpus: Option<usize>,
    lp_num_threads: Option<String>,
    /// `None` when the binary does not install [`crate::alloc_stats::Counting`].
    peak_heap: Option<usize>,
    vm_hwm_kib: Option<u64>,
    joints_matched: usize,
    avatar_joints: usize,
    profile: Profile,
    /// `GL_RENDERER` and `GL_VENDOR`: the GPU and its driver.
    gl_renderer: Option<String>,
    gl_vendor: Option<String>,
    device: Device,
    /// The core the front end pinned the process to (low-end profile), if it did.
    pinned_cpu: Option<usize>,
}

fn vm_hwm_kib() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// CPUs this process may run on (1 under `taskset -c 0`).
fn allowed_cpus() -> Option<usize> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let list = s
        .lines()
        .find_map(|l| l.strip_prefix("Cpus_allowed_list:"))?
        .trim();
    device::cpu_list_len(list)
}

const CLEAR: [f32; 4] = [0.86, 0.88, 0.9, 1.0];

#[allow(clippy::too_many_arguments)]
fn timed(
    ctx: &mut dyn RenderingBackend,
    signer: &mut Signer,
    renderer: &mut Renderer,
    tp: &crate::text::TextPlan,
    text: &str,
    run: &'static Run,
    size: (u32, u32),
    frames: usize,
    pacing: Pacing,
) -> Result<Timed, BenchError> {
    let plan = &tp.plan;
    let mut off = Offscreen::new(ctx, size.0, size.1, run.samples);
    let camera = Camera::preset(View::Front);
    let style = SubtitleStyle::default();
    let vp = match run.scene {
        Scene::VertexOnly => Viewport::full(1, 1),
        _ => off.viewport(),
    };
    let mut line = String::with_capacity(256);
    let mut face = crate::face::NEUTRAL_FACE;
    // Returns the frame's work, its CPU time outside GL and its face blend, seconds.
    let mut frame = |k: usize, t: &mut [f64; 6]| -> Result<(f64, f64, f64), BenchError> {
        // 60 frames per second of the sentence, looping.
        let steps = ((plan.duration * 60.0) as usize).max(1);
        let time = (k % steps) as f32 / 60.0;
        let s0 = Instant::now();
        let mark =
            crate::subtitle::subtitle_line_marked(&mut line, text, tp, &signer.lexicon, time)
                .unwrap_or(0..0);
        let a = Instant::now();
        // The avatar's clock runs on across loops of the sentence (blinks and breathing).
        signer.set_clock(k as f32 / 60.0);
        signer.sample(plan, time)?;
        let b = Instant::now();
        signer.skin();
        let c = Instant::now();
        let mut face_s = 0.0;
        if run.scene != Scene::ClearOnly {
            // The face always moves here (the motion's face, or else a test face), so its blend
            // is part of every frame's cost.
            bench_face(signer.face(), time, &mut face);
            let f0 = Instant::now();
            renderer.set_face(&face);
            face_s = f0.elapsed().as_secs_f64();
            t[5] += face_s;
            let palette = signer.palette();
            renderer.prepare(palette, &camera, vp);
            renderer.prepare_subtitle_marked(&line, mark, vp, &style);
        }
        let d = Instant::now();
        off.begin(ctx, CLEAR);
        if run.scene != Scene::ClearOnly {
            renderer.submit(ctx);
            renderer.submit_subtitle(ctx);
        }
        let e = Instant::now();
        match run.finish {
            Finish::Wait => {
                ctx.end_render_pass();
                // SAFETY: a GL context is current on this thread (inside miniquad's loop).
                unsafe { miniquad::gl::glFinish() };
            }
            Finish::ReadBack => {
                std::hint::black_box(off.finish(ctx));
            }
        }
        let f = Instant::now();
        for (acc, (x, y)) in t.iter_mut().zip([(a, b), (b, c), (c, d), (d, e), (e, f)]) {
            *acc += (y - x).as_secs_f64();
        }
        // The subtitle line is part of the preparation.
        t[2] += (a - s0).as_secs_f64();
        Ok(((f - s0).as_secs_f64(), (d - s0).as_secs_f64(), face_s))
    };
    // Warm up: shader variants compiled, buffers resident.
    let mut t = [0.0; 6];
    for k in 0..10 {
        frame(k, &mut t)?;
    }
    let mut t = [0.0; 6];
    let mut frame_ms = Vec::with_capacity(frames);
    let mut cpu_frame_us = Vec::with_capacity(frames);
    let mut face_frame_us = Vec::with_capacity(frames);
    let start = Instant::now();
    let mut pacer = pacing.hz().map(|hz| Pacer::new(hz, 0.0));
    for k in 0..frames {
        let (work, cpu, face) = frame(k, &mut t)?;
        frame_ms.push((work * 1e3) as f32);
        cpu_frame_us.push((cpu * 1e6) as f32);
        face_frame_us.push((face * 1e6) as f32);
        if let Some(p) = pacer.as_mut() {
            let wait = p.after_frame(start.elapsed().as_secs_f64());
            std::thread::sleep(Duration::from_secs_f64(wait));
        }
    }
    let elapsed = start.elapsed().as_secs_f64();
    let us = |x: f64| x * 1e6 / frames.max(1) as f64;
    let samples = off.samples();
    off.delete(ctx);
    Ok(Timed {
        samples,
        fps: frames as f64 / elapsed.max(1e-9),
        sample_us: us(t[0]),
        palette_us: us(t[1]),
        face_us: us(t[5]),
        prepare_us: us(t[2]),
        submit_us: us(t[3]),
        finish_us: us(t[4]),
        run,
        frame_ms,
        cpu_frame_us,
        face_frame_us,
        missed: pacer.map_or(0, |p| p.missed()),
    })
}

/// The loops take turns in ROUNDS rounds at each size, so a change in the machine's load (other
/// jobs on a shared machine, a phone warming up) spreads over all of them instead of falling
/// on one.
const ROUNDS: usize = 3;

/// Figures that need no GL: the archive's sizes, clip decode and pose times.
struct Motion {
    clip_bytes: usize,
    motion_s: f64,
    decode_us: f64,
    pose_us: f64,
}

fn measure_motion(
    archive: &Archive,
    signer: &mut Signer,
    tp: &TextPlan,
) -> Result<Motion, BenchError> {
    let n = archive.clips().len();
    if n == 0 {
        return Err(BenchError::NoClips);
    }
    let decode = |index: usize| {
        archive
            .decode_clip(index)
            .map_err(|source| BenchError::Decode { index, source })
    };
    let clip_bytes: usize = (0..n).map(|i| archive.clip_bytes(i).len()).sum();
    // Decode time: every clip, repeated.
    let mut motion_s = 0.0;
    for i in 0..n {
        motion_s += decode(i)?.duration() as f64;
    }
    let reps = (2000 / n).max(3);
    let t0 = Instant::now();
    for _ in 0..reps {
        for i in 0..n {
            std::hint::black_box(decode(i)?);
        }
    }
    let decode_us = t0.elapsed().as_secs_f64() * 1e6 / (reps * n) as f64;

    let plan = &tp.plan;
    let steps = ((plan.duration * 60.0) as usize).max(60);
    let ts: Vec<f32> = (0..steps)
        .map(|k| plan.duration * k as f32 / steps as f32)
        .collect();
    // Pose time on the archive rig (sample + FK + palette in the player).
    let t0 = Instant::now();
    for round in 0..5 {
        for (k, &t) in ts.iter().enumerate() {
            signer.set_clock((round * steps + k) as f32 / 60.0);
            signer.sample(plan, t)?;
        }
    }
    let pose_us = t0.elapsed().as_secs_f64() * 1e6 / (5 * steps) as f64;
    Ok(Motion {
        clip_bytes,
        motion_s,
        decode_us,
        pose_us,
    })
}

/// Every loop of `profile` at once (what a front end that need not show progress calls).
pub fn measure(
    ctx: &mut dyn RenderingBackend,
    dict: &'static Archive<'static>,
    profile: Profile,
) -> Result<Figures, BenchError> {
    let mut bench = Bench::new(ctx, dict, profile)?;
    while !bench.is_done() {
        bench.step(ctx)?;
    }
    bench.finish(ctx)
}

/// The figures as text (a table) or as one JSON object (`json`; the fields are listed in
/// `bench/json.rs` and are an interface: add, don't rename).
pub fn report(f: &Figures, json: bool) -> String {
    if json {
        return json::to_json(f);
    }
    let per_word = f.clip_bytes as f64 / f.words as f64;
    let per_second = f.clip_bytes as f64 / f.motion_s.max(1e-9);
    // The headline run: render-only, no MSAA, at the reference size.
    let r = &f.reference().runs[0];
    let cpu = r.cpu_us();
    let hwm = f.vm_hwm_kib.map(|k| k.to_string());
    let lp = f.lp_num_threads.as_deref().unwrap_or("unset");
    let or_q = |s: &Option<String>| s.clone().unwrap_or_else(|| "?".into());
    {
        let mut s = format!(
            "archive            {} bytes ({} in {} clips, {:.2} s of motion)\n\
             per word           {:.1} bytes\n\
             per second         {:.1} bytes of motion\n\
             clip decode        {:.2} us\n\
             pose               {:.2} us (sample + FK + palette, archive rig)\n\
             sentence           {} words, {:.2} s; avatar {} vertices, {} triangles\n\
             frame CPU          {:.2} us outside GL = sampling {:.2} + palette {:.2} (retarget, FK) + prepare {:.2} (face blend {:.2} over {} vertices, uniforms, subtitle)\n\
             frame CPU, median  {:.2} us outside GL (p95 {:.2}), face blend {:.2} (the mean counts the frames another job preempted)\n\
             GL calls           {:.2} us (draw submission; llvmpipe shades vertices here)\n\
             GL                 {}; {} ({})\n\
             device             {} {}, {}; CPU {}\n\
             CPUs               {} online, {} allowed{}, LP_NUM_THREADS {}\n\
             profile            {}: {}, {}\n",
            f.archive_bytes,
            f.clip_bytes,
            f.words,
            f.motion_s,
            per_word,
            per_second,
            f.decode_us,
            f.pose_us,
            f.sentence_words,
            f.sentence_s,
            f.vertices,
            f.triangles,
            cpu,
            r.sample_us,
            r.palette_us,
            r.prepare_us,
            r.face_us,
            f.face_vertices,
            r.cpu_us_quantile(0.5),
            r.cpu_us_quantile(0.95),
            r.face_us_quantile(0.5),
            r.submit_us,
            f.renderer,
            or_q(&f.gl_renderer),
            or_q(&f.gl_vendor),
            f.device.os,
            f.device.arch,
            or_q(&f.device.model),
            or_q(&f.device.cpu_model),
            f.device.cpus_online.map(|c| c.to_string()).as_deref().unwrap_or("?"),
            f.cpus.map(|c| c.to_string()).as_deref().unwrap_or("?"),
            f.pinned_cpu.map(|c| format!(" (pinned to CPU {c})")).unwrap_or_default(),
            lp,
            f.profile.name.as_str(),
            match f.profile.pacing.hz() {
                Some(hz) => format!("frames paced at {hz} Hz"),
                None => "unpaced".to_string(),
            },
            if f.profile.msaa { "with the MSAA loops" } else { "no MSAA" },
        );
        let paced = f.profile.pacing.hz().is_some();
        for size in &f.sizes {
            s.push_str(&format!(
                "{}x{}, {} frames each    fps   ms/frame  GL calls us  finish us  work ms  p95 ms{}\n",
                size.width,
                size.height,
                f.frames,
                if paced { "  missed" } else { "" },
            ));
            for t in &size.runs {
                let run = t.run;
                let label = if run.samples > 1 && t.samples != run.samples {
                    format!("{} (fell back to {})", run.label, t.samples)
                } else {
                    run.label.to_string()
                };
                s.push_str(&format!(
                    "  {:<26} {:>6.1} {:>9.2} {:>12.0} {:>10.0} {:>8.2} {:>7.2}",
                    label,
                    t.fps,
                    t.ms_per_frame(),
                    t.submit_us,
                    t.finish_us,
                    t.frame_ms_mean(),
                    t.frame_ms_quantile(0.95),
                ));
                if paced {
                    s.push_str(&format!(" {:>7}", t.missed));
                }
                s.push('\n');
            }
        }
        s.push_str(&format!(
            "peak heap          {} bytes\n\
             resident (VmHWM)   {} KiB\n\
             retargeted         {} of {} avatar joints",
            f.peak_heap
                .map(|b| b.to_string())
                .as_deref()
                .unwrap_or("? (no counting allocator)"),
            hwm.as_deref().unwrap_or("?"),
            f.joints_matched,
            f.avatar_joints,
        ));
        s
    }
}
