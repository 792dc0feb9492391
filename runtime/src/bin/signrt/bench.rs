//! `signrt bench`: archive size per word and per second of motion, clip decode and pose times,
//! CPU time per frame, headless frames per second at 480×800, peak heap and resident memory.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use miniquad::RenderingBackend;
use signrt::render::{window_conf, Camera, Offscreen, Renderer, SubtitleStyle, View};

use crate::play::{run_miniquad, Signer};

/// The system allocator, counting live and peak bytes (for the peak heap figure).
pub struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grow(n: usize) {
    let live = LIVE.fetch_add(n, Ordering::Relaxed) + n;
    PEAK.fetch_max(live, Ordering::Relaxed);
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grow(layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            grow(layout.size());
        }
        p
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
            grow(new_size);
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Measure the runtime on a dictionary (the one given with --dict, else the demo).
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Frames rendered for the frames-per-second figure.
    #[arg(long, default_value_t = 300)]
    pub frames: usize,
}

fn vm_hwm_kib() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

struct Figures {
    archive_bytes: usize,
    clip_bytes: usize,
    words: usize,
    motion_s: f64,
    decode_us: f64,
    pose_us: f64,
    sample_us: f64,
    palette_us: f64,
    draw_us: f64,
    fps: f64,
    frames: usize,
    size: (u32, u32),
    samples: i32,
    peak_heap: usize,
    vm_hwm_kib: Option<u64>,
    joints_matched: usize,
    avatar_joints: usize,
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

    let mut signer = Signer::new(archive)?;
    let text: String = archive
        .clips()
        .iter()
        .map(|c| c.gloss.as_str())
        .collect::<Vec<_>>()
        .join(" ");
    let plan = signer.plan_text(&text, 1.0)?;
    let steps = ((plan.duration * 60.0) as usize).max(60);
    let ts: Vec<f32> = (0..steps)
        .map(|k| plan.duration * k as f32 / steps as f32)
        .collect();
    // Pose time on the archive rig (sample + FK + palette in the player).
    let t0 = Instant::now();
    for _ in 0..5 {
        for &t in &ts {
            signer.sample(&plan, t)?;
        }
    }
    let pose_us = t0.elapsed().as_secs_f64() * 1e6 / (5 * steps) as f64;

    let mut renderer =
        Renderer::new(ctx, &signer.avatar.mesh).map_err(|e| format!("renderer: {e}"))?;
    let size = (480u32, 800u32);
    let mut off = Offscreen::new(ctx, size.0, size.1, 4);
    let camera = Camera::preset(View::Front);
    let style = SubtitleStyle::default();
    let (mut sample_s, mut palette_s, mut draw_s) = (0.0f64, 0.0f64, 0.0f64);
    // Warm up (shader compile, first read-back).
    let pal = signer.pose(&plan, 0.0)?.to_vec();
    off.render(
        ctx,
        &mut renderer,
        &pal,
        &camera,
        [0.86, 0.88, 0.9, 1.0],
        None,
    );
    let start = Instant::now();
    for k in 0..frames {
        let t = plan.duration * (k % steps) as f32 / steps as f32;
        let a = Instant::now();
        signer.sample(&plan, t)?;
        let b = Instant::now();
        let palette = signer.skin();
        let c = Instant::now();
        off.begin(ctx, [0.86, 0.88, 0.9, 1.0]);
        let vp = off.viewport();
        renderer.draw(ctx, palette, &camera, vp);
        renderer.draw_subtitle(ctx, "HELLO  (SIGNED)", vp, &style);
        let d = Instant::now();
        std::hint::black_box(off.finish(ctx));
        sample_s += (b - a).as_secs_f64();
        palette_s += (c - b).as_secs_f64();
        draw_s += (d - c).as_secs_f64();
    }
    let elapsed = start.elapsed().as_secs_f64();
    let f = frames.max(1) as f64;
    Ok(Figures {
        archive_bytes: archive.byte_len(),
        clip_bytes,
        words: n,
        motion_s,
        decode_us,
        pose_us,
        sample_us: sample_s * 1e6 / f,
        palette_us: palette_s * 1e6 / f,
        draw_us: draw_s * 1e6 / f,
        fps: f / elapsed.max(1e-9),
        frames,
        size,
        samples: off.samples(),
        peak_heap: PEAK.load(Ordering::Relaxed),
        vm_hwm_kib: vm_hwm_kib(),
        joints_matched: signer.retarget.matched(),
        avatar_joints: signer.avatar.skeleton.len(),
    })
}

fn report(f: &Figures, json: bool) -> String {
    let per_word = f.clip_bytes as f64 / f.words as f64;
    let per_second = f.clip_bytes as f64 / f.motion_s.max(1e-9);
    let cpu = f.sample_us + f.palette_us + f.draw_us;
    let hwm = f.vm_hwm_kib.map(|k| k.to_string());
    if json {
        format!(
            concat!(
                "{{\"archive_bytes\":{},\"clip_bytes\":{},\"words\":{},\"motion_seconds\":{:.3},",
                "\"bytes_per_word\":{:.1},\"bytes_per_second_of_motion\":{:.1},",
                "\"clip_decode_us\":{:.2},\"pose_us\":{:.2},",
                "\"frame_cpu_us\":{{\"sampling\":{:.2},\"palette\":{:.2},\"draw_submission\":{:.2},\"total\":{:.2}}},",
                "\"headless_fps\":{:.1},\"fps_frames\":{},\"width\":{},\"height\":{},\"msaa_samples\":{},",
                "\"peak_heap_bytes\":{},\"vm_hwm_kib\":{},\"avatar_joints\":{},\"joints_retargeted\":{}}}"
            ),
            f.archive_bytes,
            f.clip_bytes,
            f.words,
            f.motion_s,
            per_word,
            per_second,
            f.decode_us,
            f.pose_us,
            f.sample_us,
            f.palette_us,
            f.draw_us,
            cpu,
            f.fps,
            f.frames,
            f.size.0,
            f.size.1,
            f.samples,
            f.peak_heap,
            hwm.as_deref().unwrap_or("null"),
            f.avatar_joints,
            f.joints_matched,
        )
    } else {
        format!(
            "archive            {} bytes ({} in {} clips, {:.2} s of motion)\n\
             per word           {:.1} bytes\n\
             per second         {:.1} bytes of motion\n\
             clip decode        {:.2} us\n\
             pose               {:.2} us (sample + FK + palette, archive rig)\n\
             frame CPU          {:.2} us = sampling {:.2} + palette {:.2} (retarget, FK) + draw submission {:.2}\n\
             headless           {:.1} frames/s at {}x{} (MSAA {}, {} frames, with read-back)\n\
             peak heap          {} bytes\n\
             resident (VmHWM)   {} KiB\n\
             retargeted         {} of {} avatar joints",
            f.archive_bytes,
            f.clip_bytes,
            f.words,
            f.motion_s,
            per_word,
            per_second,
            f.decode_us,
            f.pose_us,
            cpu,
            f.sample_us,
            f.palette_us,
            f.draw_us,
            f.fps,
            f.size.0,
            f.size.1,
            f.samples,
            f.frames,
            f.peak_heap,
            hwm.as_deref().unwrap_or("?"),
            f.joints_matched,
            f.avatar_joints,
        )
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
