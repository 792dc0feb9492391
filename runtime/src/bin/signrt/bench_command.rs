//! `signrt bench`: the command-line front of [`signrt::bench`] (the measuring code lives in the
//! library, so the phone app runs the same and prints the same JSON).

use miniquad::{PassAction, RenderingBackend};
use signrt::bench::{report, Bench, Profile, ProfileName};
use signrt::render::window_conf;

use crate::play::{parse_size, run_miniquad};

#[global_allocator]
static ALLOCATOR: signrt::alloc_stats::Counting = signrt::alloc_stats::Counting;

/// Which profile `--profile` names.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProfileArg {
    /// 480×800, with and without 4× MSAA, frames unpaced, on the cores the process is given.
    Default,
    /// Like a low-end phone: pinned to one core (sched_setaffinity, before the GL driver starts
    /// its threads), 480×800, no MSAA, frames paced at 60 Hz as on a phone's vsync.
    LowEnd,
}

/// Measure the runtime on a dictionary (the one given with --dict, else the built-in one):
/// archive size, clip decode and pose times, CPU per frame, frames per second offscreen, peak
/// heap. Each loop waits for its frames to finish (glFinish or read-back).
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Print one JSON object instead of a table (the same fields as the phone app's bench mode).
    #[arg(long)]
    pub json: bool,
    /// Frames rendered in each timed loop (render and export, with and without MSAA, and two
    /// profiling loops), over three rounds.
    #[arg(long, default_value_t = signrt::bench::profile::DESKTOP_FRAMES)]
    pub frames: usize,
    /// `low-end` makes the figures comparable with a phone's (see docs/performance.md).
    #[arg(long, value_enum, default_value = "default")]
    pub profile: ProfileArg,
    /// Also measure at WxH (repeatable), after 480x800: a kiosk's screen, say `1920x1080`.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Vec<(u32, u32)>,
    /// How much the avatar's mouth says while the benchmark sentence plays: full, reduced or off
    /// (compare the face blend's cost with and without it).
    #[arg(long, default_value = "full", value_name = "full|reduced|off")]
    pub mouthing: signrt::mouthing::MouthingMode,
}

impl BenchArgs {
    fn profile(&self) -> Profile {
        let frames = self.frames.max(1);
        let mut p = match self.profile {
            ProfileArg::Default => Profile::desktop(frames),
            ProfileArg::LowEnd => Profile::low_end(frames),
        };
        for &s in &self.size {
            p.add_size(s);
        }
        p.mouthing = self.mouthing;
        p
    }
}

/// Runs one timed loop per frame miniquad gives it (progress on stderr), then prints.
struct Stepper {
    ctx: Box<dyn RenderingBackend>,
    bench: Option<Bench>,
    json: bool,
    pinned_cpu: Option<usize>,
}

impl Stepper {
    fn step(&mut self) -> Result<bool, String> {
        let Some(bench) = self.bench.as_mut() else {
            return Ok(true);
        };
        if !bench.is_done() {
            let (i, n) = bench.progress();
            if let Some(what) = bench.next_loop() {
                eprintln!("signrt bench: loop {}/{n}: {what}", i + 1);
            }
            bench.step(&mut *self.ctx).map_err(|e| e.to_string())?;
            return Ok(false);
        }
        let Some(bench) = self.bench.take() else {
            return Ok(true);
        };
        let mut f = bench.finish(&mut *self.ctx).map_err(|e| e.to_string())?;
        f.set_pinned_cpu(self.pinned_cpu);
        println!("{}", report(&f, self.json));
        Ok(true)
    }
}

impl miniquad::EventHandler for Stepper {
    fn update(&mut self) {}

    fn draw(&mut self) {
        match self.step() {
            Ok(false) => {
                self.ctx
                    .begin_default_pass(PassAction::clear_color(0.0, 0.0, 0.0, 1.0));
                self.ctx.end_render_pass();
                self.ctx.commit_frame();
            }
            Ok(true) => miniquad::window::order_quit(),
            Err(e) => crate::play::fail_now(e),
        }
    }
}

pub fn run(args: BenchArgs, dict: &[u8]) -> Result<(), String> {
    let archive = crate::play::leak_archive(dict)?;
    let profile = args.profile();
    // Before the window: the GL driver's threads (llvmpipe's rasterisers) inherit the mask.
    let pinned_cpu = if profile.one_core {
        let cpu = signrt::bench::device::pin_to_one_cpu().map_err(|e| {
            format!(
                "--profile {}: cannot pin to one CPU: {e}",
                ProfileName::LowEnd.as_str()
            )
        })?;
        eprintln!("signrt bench: pinned to CPU {cpu} (sched_setaffinity)");
        Some(cpu)
    } else {
        None
    };
    let json = args.json;
    let conf = miniquad::conf::Conf {
        sample_count: 1,
        ..window_conf("signrt bench", 64, 64)
    };
    run_miniquad(conf, move |mut ctx| {
        let bench = Bench::new(&mut *ctx, archive, profile).map_err(|e| e.to_string())?;
        Ok(Box::new(Stepper {
            ctx,
            bench: Some(bench),
            json,
            pinned_cpu,
        }))
    })
}
