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
use crate::signer::{Signer, SignerError};
use crate::text::TextPlan;

pub mod device;
mod json;
pub mod profile;

pub use device::Device;
pub use profile::{Pacer, Pacing, Profile, ProfileName, REFERENCE_SIZE};

/// Why a bench could not run.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    #[error("the dictionary has no clips")]
    NoClips,
    #[error("clip {index}: {source}")]
    Decode {
        index: usize,
        #[source]
        source: crate::format::ArchiveError,
    },
    #[error(transparent)]
    Signer(#[from] SignerError),
    /// Planning or sampling the benchmark sentence.
    #[error("{0}")]
    Motion(String),
    #[error("renderer: {0}")]
    Renderer(#[from] crate::render::RenderError),
    #[error("the bench has {0} loops still to run")]
    Unfinished(usize),
}

impl From<String> for BenchError {
    fn from(e: String) -> BenchError {
        BenchError::Motion(e)
    }
}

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
pub enum Finish {
    /// `glFinish`: the frame is rasterised, nothing is read back (what a display needs).
    Wait,
    /// `glReadPixels` into memory and flip to top-down rows (what an export needs).
    ReadBack,
}

/// What a timed loop draws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scene {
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
    pub label: &'static str,
    pub key: &'static str,
    pub samples: i32,
    pub finish: Finish,
    pub scene: Scene,
}

pub const RUNS: [Run; 6] = [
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
#[derive(Clone, Debug)]
pub struct Timed {
    pub run: &'static Run,
    /// MSAA samples the target got (1 where the backend cannot resolve: GLES 2).
    pub samples: i32,
    /// Frames over the loop's wall time (paced loops: at most the vsync rate).
    pub fps: f64,
    /// Per frame, µs: sampling, palette (retarget + FK), uniform and subtitle preparation (ours,
    /// no GL), GL calls (driver; llvmpipe shades vertices here), finish (glFinish or read-back).
    pub sample_us: f64,
    pub palette_us: f64,
    pub prepare_us: f64,
    pub submit_us: f64,
    pub finish_us: f64,
    /// Each frame's work, ms: from its preparation to its finish (no pacing sleep).
    pub frame_ms: Vec<f32>,
    /// Vsync ticks that passed with no new frame (paced loops; 0 unpaced).
    pub missed: u64,
}

impl Timed {
    /// Combine with one more loop of the same length; `self` already holds `n` loops.
    fn merge(&self, n: usize, o: &Timed) -> Timed {
        let (n, m) = (n as f64, n as f64 + 1.0);
        let mean = |a: f64, b: f64| (a * n + b) / m;
        Timed {
            run: self.run,
            samples: self.samples.min(o.samples),
            // Frames over total time: the harmonic mean of equal-length loops.
            fps: m / (n / self.fps.max(1e-9) + 1.0 / o.fps.max(1e-9)),
            sample_us: mean(self.sample_us, o.sample_us),
            palette_us: mean(self.palette_us, o.palette_us),
            prepare_us: mean(self.prepare_us, o.prepare_us),
            submit_us: mean(self.submit_us, o.submit_us),
            finish_us: mean(self.finish_us, o.finish_us),
            frame_ms: [&self.frame_ms[..], &o.frame_ms[..]].concat(),
            missed: self.missed + o.missed,
        }
    }

    /// CPU per frame outside GL, µs (sampling + palette + preparation).
    pub fn cpu_us(&self) -> f64 {
        self.sample_us + self.palette_us + self.prepare_us
    }

    /// Milliseconds per frame from the frame rate (paced loops: the vsync interval or more).
    pub fn ms_per_frame(&self) -> f64 {
        1e3 / self.fps.max(1e-9)
    }

    /// Mean work per frame, ms: what the device needs for a frame, paced or not.
    pub fn frame_ms_mean(&self) -> f64 {
        let n = self.frame_ms.len().max(1) as f64;
        self.frame_ms.iter().map(|&x| x as f64).sum::<f64>() / n
    }

    /// The `q`-quantile of the work per frame, ms (`q` = 0.95: the 95th percentile).
    pub fn frame_ms_quantile(&self, q: f64) -> f64 {
        let mut v = self.frame_ms.clone();
        if v.is_empty() {
            return 0.0;
        }
        v.sort_by(f32::total_cmp);
        let i = ((v.len() - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize;
        v[i] as f64
    }
}

/// The loops at one picture size.
#[derive(Clone, Debug)]
pub struct SizeFigures {
    pub width: u32,
    pub height: u32,
    /// In the profile's loop order; the first is the headline (render, no MSAA).
    pub runs: Vec<Timed>,
}

impl SizeFigures {
    /// The loop named `key` (`render`, `export_msaa4`, …), if the profile ran it.
    pub fn run(&self, key: &str) -> Option<&Timed> {
        self.runs.iter().find(|t| t.run.key == key)
    }
}

/// Everything a bench measured.
#[derive(Clone, Debug)]
pub struct Figures {
    pub profile: Profile,
    pub archive_bytes: usize,
    pub clip_bytes: usize,
    pub words: usize,
    pub motion_s: f64,
    pub decode_us: f64,
    pub pose_us: f64,
    pub sentence_words: usize,
    pub sentence_s: f32,
    /// One per size of the profile, in its order (the first is [`REFERENCE_SIZE`]).
    pub sizes: Vec<SizeFigures>,
    /// Frames per loop, all rounds together.
    pub frames: usize,
    pub vertices: usize,
    pub triangles: usize,
    /// `GL_VERSION`.
    pub renderer: String,
    /// `GL_RENDERER` and `GL_VENDOR`: the GPU and its driver.
    pub gl_renderer: Option<String>,
    pub gl_vendor: Option<String>,
    pub device: Device,
    /// The core the front end pinned the process to (low-end profile), if it did.
    pub pinned_cpu: Option<usize>,
    pub lp_num_threads: Option<String>,
    /// Most heap bytes live at once in this process; `None` when the binary does not install
    /// [`crate::alloc_stats::Counting`].
    pub peak_heap: Option<usize>,
    pub vm_hwm_kib: Option<u64>,
    pub joints_matched: usize,
    pub avatar_joints: usize,
}

impl Figures {
    /// The reference size's loops (480×800): the top-level JSON fields.
    pub fn reference(&self) -> &SizeFigures {
        &self.sizes[0]
    }

    /// Figures of the shape `profile` gives, with made-up numbers and device strings as long as
    /// phones report them, for tests of what is done with them (JSON, screen lines, log lines)
    /// without a GL context. Not a measurement.
    #[doc(hidden)]
    pub fn example(profile: Profile) -> Figures {
        // Padded to `n` characters: Adreno's GL_VERSION is 79, its CPU line with the SoC 66.
        let long =
            |what: &str, n: usize| format!("{what}{}", "x".repeat(n.saturating_sub(what.len())));
        let sizes = profile
            .sizes
            .iter()
            .map(|&(width, height)| SizeFigures {
                width,
                height,
                runs: profile
                    .runs()
                    .map(|run| Timed {
                        run,
                        samples: run.samples,
                        fps: 59.94,
                        sample_us: 123.456,
                        palette_us: 123.456,
                        prepare_us: 123.456,
                        submit_us: 12345.678,
                        finish_us: 12345.678,
                        frame_ms: vec![12.5, 16.25, 33.125],
                        missed: 12,
                    })
                    .collect(),
            })
            .collect();
        Figures {
            archive_bytes: 277_661,
            clip_bytes: 110_794,
            words: 581,
            motion_s: 518.528,
            decode_us: 19.2,
            pose_us: 0.86,
            sentence_words: SENTENCE_WORDS,
            sentence_s: 20.466,
            sizes,
            frames: profile.frames,
            vertices: 6006,
            triangles: 12000,
            renderer: long("OpenGL ES 3.2 ", 100),
            gl_renderer: Some(long("Adreno (TM) 610 ", 40)),
            gl_vendor: Some(long("Qualcomm ", 20)),
            device: Device {
                os: "android",
                arch: "aarch64",
                model: Some(long("Xiaomi ", 40)),
                cpu_model: Some(long("4x Cortex-A53 + 4x Cortex-A73 ", 80)),
                cpus_online: Some(8),
                cpus_allowed: Some(8),
            },
            pinned_cpu: None,
            lp_num_threads: None,
            peak_heap: Some(12_345_678),
            vm_hwm_kib: Some(123_456),
            joints_matched: 53,
            avatar_joints: 53,
            profile,
        }
    }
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
    // Returns the frame's work, seconds.
    let mut frame = |k: usize, t: &mut [f64; 5]| -> Result<f64, String> {
        // 60 frames per second of the sentence, looping.
        let steps = ((plan.duration * 60.0) as usize).max(1);
        let time = (k % steps) as f32 / 60.0;
        let s0 = Instant::now();
        crate::subtitle::subtitle_line(&mut line, text, tp, &signer.lexicon, time);
        let a = Instant::now();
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
        Ok((f - s0).as_secs_f64())
    };
    // Warm up: shader variants compiled, buffers resident.
    let mut t = [0.0; 5];
    for k in 0..10 {
        frame(k, &mut t)?;
    }
    let mut t = [0.0; 5];
    let mut frame_ms = Vec::with_capacity(frames);
    let start = Instant::now();
    let mut pacer = pacing.hz().map(|hz| Pacer::new(hz, 0.0));
    for k in 0..frames {
        let work = frame(k, &mut t)?;
        frame_ms.push((work * 1e3) as f32);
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
        run,
        samples,
        fps: frames as f64 / elapsed.max(1e-9),
        sample_us: us(t[0]),
        palette_us: us(t[1]),
        prepare_us: us(t[2]),
        submit_us: us(t[3]),
        finish_us: us(t[4]),
        frame_ms,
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
    for _ in 0..5 {
        for &t in &ts {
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

/// One loop of the schedule: a size (index into the profile's), a round, a loop kind.
#[derive(Clone, Copy, Debug)]
struct Slot {
    size: usize,
    round: usize,
    run: &'static Run,
    /// Index of `run` among the profile's loops.
    index: usize,
}

/// A bench in progress inside one GL context: the motion figures are taken when it is made,
/// then each [`Bench::step`] runs one timed loop.
pub struct Bench {
    profile: Profile,
    archive: &'static Archive<'static>,
    signer: Signer<'static>,
    renderer: Option<Renderer>,
    tp: TextPlan,
    text: String,
    sentence_words: usize,
    motion: Motion,
    schedule: Vec<Slot>,
    next: usize,
    per_round: usize,
    /// `[size][loop]`, merged over the rounds run so far.
    sums: Vec<Vec<Option<Timed>>>,
}

impl Bench {
    /// Plan the benchmark sentence, time decoding and posing (no GL), and upload the avatar.
    /// Call with a GL context current (inside miniquad's loop).
    pub fn new(
        ctx: &mut dyn RenderingBackend,
        archive: &'static Archive<'static>,
        profile: Profile,
    ) -> Result<Bench, BenchError> {
        let mut signer = Signer::new(archive)?;
        let (text, sentence_words) = sentence(archive);
        let tp = signer.plan_glossed(&text, 1.0)?;
        let motion = measure_motion(archive, &mut signer, &tp)?;
        let renderer = Renderer::new(ctx, &signer.avatar.mesh)?;
        let runs: Vec<&'static Run> = profile.runs().collect();
        let mut schedule = Vec::new();
        for size in 0..profile.sizes.len() {
            for round in 0..ROUNDS {
                for (index, &run) in runs.iter().enumerate() {
                    schedule.push(Slot {
                        size,
                        round,
                        run,
                        index,
                    });
                }
            }
        }
        let sums = profile
            .sizes
            .iter()
            .map(|_| vec![None; runs.len()])
            .collect();
        Ok(Bench {
            per_round: profile.frames.div_ceil(ROUNDS).max(1),
            profile,
            archive,
            signer,
            renderer: Some(renderer),
            tp,
            text,
            sentence_words,
            motion,
            schedule,
            next: 0,
            sums,
        })
    }

    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// Loops run, and loops in all.
    pub fn progress(&self) -> (usize, usize) {
        (self.next, self.schedule.len())
    }

    pub fn is_done(&self) -> bool {
        self.next >= self.schedule.len()
    }

    /// What the next step times: "render, MSAA 4, 480x800, round 2/3".
    pub fn next_loop(&self) -> Option<String> {
        let s = self.schedule.get(self.next)?;
        let (w, h) = self.profile.sizes[s.size];
        Some(format!(
            "{}, {w}x{h}, round {}/{ROUNDS}",
            s.run.label,
            s.round + 1
        ))
    }

    /// Run the next timed loop (nothing once all have run).
    pub fn step(&mut self, ctx: &mut dyn RenderingBackend) -> Result<(), BenchError> {
        let (Some(&slot), Some(renderer)) = (self.schedule.get(self.next), self.renderer.as_mut())
        else {
            return Ok(());
        };
        let t = timed(
            ctx,
            &mut self.signer,
            renderer,
            &self.tp,
            &self.text,
            slot.run,
            self.profile.sizes[slot.size],
            self.per_round,
            self.profile.pacing,
        )?;
        let sum = &mut self.sums[slot.size][slot.index];
        *sum = Some(match sum.take() {
            None => t,
            Some(s) => s.merge(slot.round, &t),
        });
        self.next += 1;
        Ok(())
    }

    /// Free the GPU resources and gather the figures (with the device and GL strings).
    pub fn finish(mut self, ctx: &mut dyn RenderingBackend) -> Result<Figures, BenchError> {
        if let Some(r) = self.renderer.take() {
            r.delete(ctx);
        }
        if !self.is_done() {
            return Err(BenchError::Unfinished(self.schedule.len() - self.next));
        }
        let sizes = self
            .profile
            .sizes
            .iter()
            .zip(self.sums)
            .map(|(&(width, height), runs)| SizeFigures {
                width,
                height,
                runs: runs.into_iter().flatten().collect(),
            })
            .collect();
        let archive = self.archive;
        let signer = &self.signer;
        let counting = crate::alloc_stats::allocations() > 0;
        Ok(Figures {
            archive_bytes: archive.byte_len(),
            clip_bytes: self.motion.clip_bytes,
            words: archive.clips().len(),
            motion_s: self.motion.motion_s,
            decode_us: self.motion.decode_us,
            pose_us: self.motion.pose_us,
            sentence_words: self.sentence_words,
            sentence_s: self.tp.plan.duration,
            sizes,
            frames: self.per_round * ROUNDS,
            vertices: signer.avatar.mesh.vertex_count(),
            triangles: signer.avatar.mesh.triangle_count(),
            renderer: ctx.info().gl_version_string.clone(),
            gl_renderer: gl_string(GL_RENDERER),
            gl_vendor: gl_string(miniquad::gl::GL_VENDOR),
            device: Device::probe(),
            pinned_cpu: None,
            lp_num_threads: std::env::var("LP_NUM_THREADS").ok(),
            peak_heap: counting.then(crate::alloc_stats::peak),
            vm_hwm_kib: device::vm_hwm_kib(),
            joints_matched: signer.retarget.matched(),
            avatar_joints: signer.avatar.skeleton.len(),
            profile: self.profile,
        })
    }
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

/// `GL_RENDERER` (GLES 2 and desktop GL).
const GL_RENDERER: u32 = 0x1F01;

/// A `glGetString` value, trimmed; `None` if the driver gives none.
fn gl_string(name: u32) -> Option<String> {
    // SAFETY: a GL context is current on this thread (the front ends call the bench inside
    // miniquad's loop); glGetString returns null or a NUL-terminated string the driver owns.
    let s = unsafe {
        let p = miniquad::gl::glGetString(name);
        if p.is_null() {
            return None;
        }
        std::ffi::CStr::from_ptr(p.cast())
            .to_string_lossy()
            .into_owned()
    };
    let s = s.trim();
    (!s.is_empty()).then(|| s.to_string())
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
             frame CPU          {:.2} us outside GL = sampling {:.2} + palette {:.2} (retarget, FK) + prepare {:.2} (uniforms, subtitle)\n\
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
            r.submit_us,
            f.renderer,
            or_q(&f.gl_renderer),
            or_q(&f.gl_vendor),
            f.device.os,
            f.device.arch,
            or_q(&f.device.model),
            or_q(&f.device.cpu_model),
            f.device.cpus_online.map(|c| c.to_string()).as_deref().unwrap_or("?"),
            f.device.cpus_allowed.map(|c| c.to_string()).as_deref().unwrap_or("?"),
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

#[cfg(test)]
mod tests {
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
}
