//! `signrt bench`: archive size per word and per second of motion, clip decode and pose times,
//! CPU time per frame, headless frames per second at 480×800, peak heap and resident memory.

use std::time::Instant;

use miniquad::RenderingBackend;
use signrt::render::{window_conf, Camera, Offscreen, Renderer, SubtitleStyle, View, Viewport};

use crate::play::run_miniquad;
use signrt::signer::Signer;

#[global_allocator]
static ALLOCATOR: signrt::alloc_stats::Counting = signrt::alloc_stats::Counting;

/// Measure the runtime on a dictionary (the one given with --dict, else the demo).
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Frames rendered in each timed loop (render and export, with and without MSAA, and two
    /// profiling loops).
    #[arg(long, default_value_t = 300)]
    pub frames: usize,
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
    let mut n = 0;
    for part in list.split(',') {
        match part.split_once('-') {
            Some((a, b)) => n += b.parse::<usize>().ok()? + 1 - a.parse::<usize>().ok()?,
            None => n += 1,
        }
    }
    Some(n)
}

/// Words in the benchmark sentence.
pub const SENTENCE_WORDS: usize = 20;

/// The benchmark sentence: the first [`SENTENCE_WORDS`] signed words of the dictionary that are
/// not letters or numbers (so each is one sign, not a spelling), separated by spaces.
pub fn sentence(archive: &signrt::format::Archive) -> (String, usize) {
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

struct Run {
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

/// One timed loop's result.
struct Timed {
    samples: i32,
    fps: f64,
    /// Per frame, µs: sampling, palette (retarget + FK), uniform and subtitle preparation (ours,
    /// no GL), GL calls (driver; llvmpipe shades vertices here), finish (glFinish or read-back).
    sample_us: f64,
    palette_us: f64,
    prepare_us: f64,
    submit_us: f64,
    finish_us: f64,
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
            prepare_us: mean(self.prepare_us, o.prepare_us),
            submit_us: mean(self.submit_us, o.submit_us),
            finish_us: mean(self.finish_us, o.finish_us),
        }
    }
}

struct Figures {
    archive_bytes: usize,
    clip_bytes: usize,
    words: usize,
    motion_s: f64,
    decode_us: f64,
    pose_us: f64,
    sentence_words: usize,
    sentence_s: f32,
    runs: Vec<Timed>,
    frames: usize,
    size: (u32, u32),
    vertices: usize,
    triangles: usize,
    renderer: String,
    cpus: Option<usize>,
    lp_num_threads: Option<String>,
    peak_heap: usize,
    vm_hwm_kib: Option<u64>,
    joints_matched: usize,
    avatar_joints: usize,
}

const CLEAR: [f32; 4] = [0.86, 0.88, 0.9, 1.0];

#[allow(clippy::too_many_arguments)]
fn timed(
    ctx: &mut dyn RenderingBackend,
    signer: &mut Signer,
    renderer: &mut Renderer,
    tp: &signrt::text::TextPlan,
    text: &str,
    run: &Run,
    size: (u32, u32),
    frames: usize,
) -> Result<Timed, String> {
    let plan = &tp.plan;
    let mut off = Offscreen::new(ctx, size.0, size.1, run.samples);
    let camera = Camera::preset(View::Front);
    let style = SubtitleStyle::default();
    let vp = match run.scene {
        Scene::VertexOnly => Viewport::full(1, 1),
        _ => off.viewport(),
    };
    let mut line = String::with_capacity(256);
    let mut frame = |k: usize, t: &mut [f64; 5]| -> Result<(), String> {
        // 60 frames per second of the sentence, looping.
        let steps = ((plan.duration * 60.0) as usize).max(1);
        let time = (k % steps) as f32 / 60.0;
        let s0 = Instant::now();
        signrt::subtitle::subtitle_line(&mut line, text, tp, &signer.lexicon, time);
        let a = Instant::now();
        // The avatar's clock runs on across loops of the sentence (blinks and breathing).
        signer.set_clock(k as f32 / 60.0);
        signer.sample(plan, time)?;
        let b = Instant::now();
        let palette = signer.skin();
        let c = Instant::now();
        if run.scene != Scene::ClearOnly {
            renderer.prepare(palette, &camera, vp);
            renderer.prepare_subtitle(&line, vp, &style);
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
        Ok(())
    };
    // Warm up: shader variants compiled, buffers resident.
    let mut t = [0.0; 5];
    for k in 0..10 {
        frame(k, &mut t)?;
    }
    let mut t = [0.0; 5];
    let start = Instant::now();
    for k in 0..frames {
        frame(k, &mut t)?;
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
        prepare_us: us(t[2]),
        submit_us: us(t[3]),
        finish_us: us(t[4]),
    })
}

fn measure(
    ctx: &mut dyn RenderingBackend,
    dict: &'static signrt::format::Archive<'static>,
    frames: usize,
) -> Result<Figures, String> {
    let archive = dict;
    let n = archive.clips().len();
    if n == 0 {
        return Err("the dictionary has no clips".into());
    }
    let clip_bytes: usize = (0..n).map(|i| archive.clip_bytes(i).len()).sum();
    // Decode time: every clip, repeated.
    let mut motion_s = 0.0;
    for i in 0..n {
        motion_s += archive
            .decode_clip(i)
            .map_err(|e| e.to_string())?
            .duration() as f64;
    }
    let reps = (2000 / n).max(3);
    let t0 = Instant::now();
    for _ in 0..reps {
        for i in 0..n {
            std::hint::black_box(archive.decode_clip(i).map_err(|e| e.to_string())?);
        }
    }
    let decode_us = t0.elapsed().as_secs_f64() * 1e6 / (reps * n) as f64;

    let mut signer = Signer::new(archive).map_err(|e| e.to_string())?;
    let (text, sentence_words) = sentence(archive);
    let tp = signer.plan_glossed(&text, 1.0)?;
    let plan = tp.plan.clone();
    let steps = ((plan.duration * 60.0) as usize).max(60);
    let ts: Vec<f32> = (0..steps)
        .map(|k| plan.duration * k as f32 / steps as f32)
        .collect();
    // Pose time on the archive rig (sample + FK + palette in the player).
    let t0 = Instant::now();
    for round in 0..5 {
        for (k, &t) in ts.iter().enumerate() {
            signer.set_clock((round * steps + k) as f32 / 60.0);
            signer.sample(&plan, t)?;
        }
    }
    let pose_us = t0.elapsed().as_secs_f64() * 1e6 / (5 * steps) as f64;

    let mut renderer =
        Renderer::new(ctx, &signer.avatar.mesh).map_err(|e| format!("renderer: {e}"))?;
    let size = (480u32, 800u32);
    // The loops take turns in ROUNDS rounds, so a change in the machine's load (other jobs on a
    // shared machine) spreads over all of them instead of falling on one.
    const ROUNDS: usize = 3;
    let per_round = frames.div_ceil(ROUNDS).max(1);
    let mut sums: Vec<Option<Timed>> = RUNS.iter().map(|_| None).collect();
    for round in 0..ROUNDS {
        for (run, sum) in RUNS.iter().zip(&mut sums) {
            let t = timed(
                ctx,
                &mut signer,
                &mut renderer,
                &tp,
                &text,
                run,
                size,
                per_round,
            )?;
            *sum = Some(match sum.take() {
                None => t,
                Some(s) => s.merge(round, &t),
            });
        }
    }
    let runs: Vec<Timed> = sums.into_iter().flatten().collect();
    let frames = per_round * ROUNDS;
    renderer.delete(ctx);
    Ok(Figures {
        archive_bytes: archive.byte_len(),
        clip_bytes,
        words: n,
        motion_s,
        decode_us,
        pose_us,
        sentence_words,
        sentence_s: plan.duration,
        runs,
        frames,
        size,
        vertices: signer.avatar.mesh.vertex_count(),
        triangles: signer.avatar.mesh.triangle_count(),
        renderer: ctx.info().gl_version_string.clone(),
        cpus: allowed_cpus(),
        lp_num_threads: std::env::var("LP_NUM_THREADS").ok(),
        peak_heap: signrt::alloc_stats::peak(),
        vm_hwm_kib: vm_hwm_kib(),
        joints_matched: signer.retarget.matched(),
        avatar_joints: signer.avatar.skeleton.len(),
    })
}

fn json_str(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 => o.push_str(&format!("\\u{:04x}", c as u32)),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

fn report(f: &Figures, json: bool) -> String {
    let per_word = f.clip_bytes as f64 / f.words as f64;
    let per_second = f.clip_bytes as f64 / f.motion_s.max(1e-9);
    // The headline run: render-only, no MSAA.
    let r = &f.runs[0];
    let cpu = r.sample_us + r.palette_us + r.prepare_us;
    let hwm = f.vm_hwm_kib.map(|k| k.to_string());
    let lp = f.lp_num_threads.as_deref().unwrap_or("unset");
    if json {
        let mut s = format!(
            concat!(
                "{{\"archive_bytes\":{},\"clip_bytes\":{},\"words\":{},\"motion_seconds\":{:.3},",
                "\"bytes_per_word\":{:.1},\"bytes_per_second_of_motion\":{:.1},",
                "\"clip_decode_us\":{:.2},\"pose_us\":{:.2},",
                "\"sentence_words\":{},\"sentence_seconds\":{:.3},",
                "\"frame_cpu_us\":{{\"sampling\":{:.2},\"palette\":{:.2},\"prepare\":{:.2},\"total\":{:.2},",
                "\"draw_submission\":{:.2}}},",
                "\"headless_fps\":{:.1},\"fps_frames\":{},\"width\":{},\"height\":{},",
                "\"vertices\":{},\"triangles\":{},\"gl\":{},\"cpus\":{},\"lp_num_threads\":{},"
            ),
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
            r.sample_us,
            r.palette_us,
            r.prepare_us,
            cpu,
            r.submit_us,
            r.fps,
            f.frames,
            f.size.0,
            f.size.1,
            f.vertices,
            f.triangles,
            json_str(&f.renderer),
            f.cpus.map(|c| c.to_string()).as_deref().unwrap_or("null"),
            f.lp_num_threads
                .as_deref()
                .map(json_str)
                .as_deref()
                .unwrap_or("null"),
        );
        s.push_str("\"runs\":{");
        for (i, (run, t)) in RUNS.iter().zip(&f.runs).enumerate() {
            if i > 0 {
                s.push(',');
            }
            s.push_str(&format!(
                concat!(
                    "{}:{{\"fps\":{:.1},\"msaa_samples\":{},\"read_back\":{},\"ms_per_frame\":{:.3},",
                    "\"cpu_us\":{:.2},\"gl_calls_us\":{:.2},\"finish_us\":{:.2}}}"
                ),
                json_str(run.key),
                t.fps,
                t.samples,
                run.finish == Finish::ReadBack,
                1e3 / t.fps.max(1e-9),
                t.sample_us + t.palette_us + t.prepare_us,
                t.submit_us,
                t.finish_us,
            ));
        }
        s.push_str(&format!(
            "}},\"peak_heap_bytes\":{},\"vm_hwm_kib\":{},\"avatar_joints\":{},\"joints_retargeted\":{}}}",
            f.peak_heap,
            hwm.as_deref().unwrap_or("null"),
            f.avatar_joints,
            f.joints_matched,
        ));
        s
    } else {
        let mut s = format!(
            "archive            {} bytes ({} in {} clips, {:.2} s of motion)\n\
             per word           {:.1} bytes\n\
             per second         {:.1} bytes of motion\n\
             clip decode        {:.2} us\n\
             pose               {:.2} us (sample + FK + palette, archive rig)\n\
             sentence           {} words, {:.2} s; avatar {} vertices, {} triangles\n\
             frame CPU          {:.2} us outside GL = sampling {:.2} + palette {:.2} (retarget, FK) + prepare {:.2} (uniforms, subtitle)\n\
             GL calls           {:.2} us (draw submission; llvmpipe shades vertices here)\n\
             GL                 {}; {} CPU(s) allowed, LP_NUM_THREADS {}\n\
             {}x{}, {} frames each    fps   ms/frame  GL calls us  finish us\n",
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
            r.submit_us,
            f.renderer,
            f.cpus.map(|c| c.to_string()).as_deref().unwrap_or("?"),
            lp,
            f.size.0,
            f.size.1,
            f.frames,
        );
        for (run, t) in RUNS.iter().zip(&f.runs) {
            let label = if run.samples > 1 && t.samples != run.samples {
                format!("{} (fell back to {})", run.label, t.samples)
            } else {
                run.label.to_string()
            };
            s.push_str(&format!(
                "  {:<26} {:>6.1} {:>9.2} {:>12.0} {:>10.0}\n",
                label,
                t.fps,
                1e3 / t.fps.max(1e-9),
                t.submit_us,
                t.finish_us
            ));
        }
        s.push_str(&format!(
            "peak heap          {} bytes\n\
             resident (VmHWM)   {} KiB\n\
             retargeted         {} of {} avatar joints",
            f.peak_heap,
            hwm.as_deref().unwrap_or("?"),
            f.joints_matched,
            f.avatar_joints,
        ));
        s
    }
}

struct Bench {
    ctx: Box<dyn RenderingBackend>,
    dict: &'static signrt::format::Archive<'static>,
    args: BenchArgs,
    done: bool,
}

impl miniquad::EventHandler for Bench {
    fn update(&mut self) {}

    fn draw(&mut self) {
        if self.done {
            return;
        }
        self.done = true;
        match measure(&mut *self.ctx, self.dict, self.args.frames) {
            Ok(f) => println!("{}", report(&f, self.args.json)),
            Err(e) => crate::play::fail_now(e),
        }
        miniquad::window::order_quit();
    }
}

pub fn run(args: BenchArgs, dict: &[u8]) -> Result<(), String> {
    let archive = crate::play::leak_archive(dict)?;
    let conf = miniquad::conf::Conf {
        sample_count: 1,
        ..window_conf("signrt bench", 64, 64)
    };
    run_miniquad(conf, move |ctx| {
        Ok(Box::new(Bench {
            ctx,
            dict: archive,
            args,
            done: false,
        }))
    })
}
