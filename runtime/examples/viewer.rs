//! A window showing the synthetic box man signing: the renderer as an app uses it.
//!
//! `cargo run -p signrt --example viewer [-- --frames N]`
//! Keys: 1 front, 2 three-quarter, 3 side, M mirror, arrows orbit, Esc quit.

use miniquad::{window, EventHandler, KeyCode, KeyMods, PassAction, RenderingBackend};
use signrt::render::{synth, window_conf, Camera, Renderer, SubtitleStyle, View, Viewport};
use signrt::skeleton::{Skeleton, Transform};

struct App {
    ctx: Box<dyn RenderingBackend>,
    renderer: Renderer,
    skel: Skeleton,
    camera: Camera,
    palette: Vec<Transform>,
    t: f64,
    frames_left: Option<u64>,
}

impl EventHandler for App {
    fn update(&mut self) {
        self.t = miniquad::date::now();
        let local = synth::box_man_pose(&self.skel, (self.t * 2.0) as f32);
        // A real player writes into buffers made once; this demo allocates for brevity.
        self.palette = synth::palette(&self.skel, &local);
    }

    fn draw(&mut self) {
        let (w, h) = window::screen_size();
        let vp = Viewport::full(w as i32, h as i32);
        self.ctx
            .begin_default_pass(PassAction::clear_color(0.86, 0.88, 0.90, 1.0));
        self.renderer
            .draw(&mut *self.ctx, &self.palette, &self.camera, vp);
        let label = if self.camera.mirror {
            "BOX MAN (MIRROR)"
        } else {
            "BOX MAN"
        };
        self.renderer
            .draw_subtitle(&mut *self.ctx, label, vp, &SubtitleStyle::default());
        self.ctx.end_render_pass();
        self.ctx.commit_frame();
        if let Some(n) = self.frames_left.as_mut() {
            *n = n.saturating_sub(1);
            if *n == 0 {
                window::order_quit();
            }
        }
    }

    fn key_down_event(&mut self, key: KeyCode, _mods: KeyMods, _repeat: bool) {
        let mirror = self.camera.mirror;
        match key {
            KeyCode::Key1 => self.camera = Camera::preset(View::Front).with_mirror(mirror),
            KeyCode::Key2 => self.camera = Camera::preset(View::ThreeQuarter).with_mirror(mirror),
            KeyCode::Key3 => self.camera = Camera::preset(View::Side).with_mirror(mirror),
            KeyCode::M => self.camera.mirror = !mirror,
            KeyCode::Left => self.camera.yaw -= 0.1,
            KeyCode::Right => self.camera.yaw += 0.1,
            KeyCode::Up => self.camera.pitch = (self.camera.pitch + 0.1).min(1.4),
            KeyCode::Down => self.camera.pitch = (self.camera.pitch - 0.1).max(-1.4),
            KeyCode::Escape => window::order_quit(),
            _ => {}
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let frames_left = args
        .iter()
        .position(|a| a == "--frames")
        .and_then(|i| args.get(i + 1))
        .and_then(|n| n.parse().ok());
    miniquad::start(window_conf("signrt viewer", 480, 480), move || {
        let mut ctx = window::new_rendering_backend();
        let (skel, mesh) = synth::box_man();
        let renderer = match Renderer::new(&mut *ctx, &mesh) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("signrt viewer: {e}");
                std::process::exit(1);
            }
        };
        let palette = synth::palette(&skel, skel.rest());
        Box::new(App {
            ctx,
            renderer,
            skel,
            camera: Camera::preset(View::ThreeQuarter),
            palette,
            t: 0.0,
            frames_left,
        })
    });
}
