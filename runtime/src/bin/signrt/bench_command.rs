//! `signrt bench`: the command-line front of [`signrt::bench`] (the measuring code lives in the
//! library, so the phone app runs the same).

use miniquad::RenderingBackend;
use signrt::bench::{measure, report};
use signrt::render::window_conf;

use crate::play::run_miniquad;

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
