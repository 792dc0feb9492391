//! The miniquad stage of the page: each animation frame it moves the player on, draws the avatar
//! and the subtitle strip into the canvas, and counts frames; on request it runs the benchmark.
//! Keys (when the canvas has focus) and drags use the desktop player's map ([`key_of`],
//! [`action_for_key`], [`action_for_drag`]). Everything else lives in [`crate::app`].

use miniquad::{window, EventHandler, KeyCode, KeyMods, MouseButton, PassAction, RenderingBackend};
use signrt::kiosk::{action_for_drag, action_for_key, key_of, Action};
use signrt::render::{Renderer, SubtitleStyle, Viewport};

use crate::app::{self, Bench};
use crate::player::{Command, WebPlayer};

/// The page's background behind the avatar (the desktop player's default, `dde0e6`).
pub const CLEAR: [f32; 4] = [221.0 / 255.0, 224.0 / 255.0, 230.0 / 255.0, 1.0];

/// Steps per second of the message the benchmark samples (as `signrt bench` does).
const BENCH_STEPS_PER_S: f32 = 60.0;
/// Frames drawn before the benchmark's clock starts (shaders compiled, buffers resident), as
/// `signrt bench` does.
const BENCH_WARM_UP: u32 = 10;

pub struct Stage {
    ctx: Box<dyn RenderingBackend>,
    renderer: Option<Renderer>,
    last: f64,
    /// Start of the current second and the frame count at its start.
    second: (f64, u64),
    drag: Option<(f32, f32)>,
    fullscreen: bool,
}

impl Stage {
    pub fn new(mut ctx: Box<dyn RenderingBackend>) -> Stage {
        let gl = ctx.info().gl_version_string.clone();
        let renderer = app::with(|app| {
            app.drawing.gl_version = gl;
            let mesh = &app.player.as_ref()?.signer.avatar.mesh;
            match Renderer::new(&mut *ctx, mesh) {
                Ok(r) => Some(r),
                Err(e) => {
                    app.drawing.error = Some(format!("renderer: {e}"));
                    None
                }
            }
        });
        let now = miniquad::date::now();
        Stage {
            ctx,
            renderer,
            last: now,
            second: (now, 0),
            drag: None,
            fullscreen: false,
        }
    }

    /// One frame of `player` at `t` into the default framebuffer.
    fn draw_frame(
        ctx: &mut dyn RenderingBackend,
        renderer: &mut Renderer,
        player: &mut WebPlayer,
        t: Option<f32>,
        vp: Viewport,
    ) {
        let [r, g, b, a] = CLEAR;
        ctx.begin_default_pass(PassAction::clear_color(r, g, b, a));
        let camera = player.kiosk.camera();
        let frame = match t {
            Some(t) => player.frame_at(t),
            None => player.frame(),
        };
        match frame {
            Ok(f) => {
                renderer.set_face(f.face);
                renderer.draw(ctx, f.palette, &camera, vp);
                if !f.line.is_empty() {
                    renderer.draw_subtitle_marked(
                        ctx,
                        f.line,
                        f.mark,
                        vp,
                        &SubtitleStyle::default(),
                    );
                }
            }
            Err(e) => player.error = Some(e),
        }
        ctx.end_render_pass();
        ctx.commit_frame();
    }

    /// Draw `frames` frames of the current message back to back, waiting for each to be
    /// rasterised (a one-pixel read-back: WebGL's `finish` may return early), and time them.
    fn bench(&mut self, player: &mut WebPlayer, frames: u32, vp: Viewport) -> Bench {
        let Some(renderer) = self.renderer.as_mut() else {
            return Bench::None;
        };
        let steps = ((player.duration() * BENCH_STEPS_PER_S) as u32).max(1);
        let mut pixel = [0u8; 4];
        let mut start = miniquad::date::now();
        let mut max_ms = 0.0f64;
        for i in 0..frames + BENCH_WARM_UP {
            if i == BENCH_WARM_UP {
                start = miniquad::date::now();
                max_ms = 0.0;
            }
            let t0 = miniquad::date::now();
            let t = (i % steps) as f32 / BENCH_STEPS_PER_S;
            Self::draw_frame(&mut *self.ctx, renderer, player, Some(t), vp);
            // SAFETY: a 1×1 RGBA read into a 4-byte buffer, on the current context.
            unsafe {
                miniquad::gl::glReadPixels(
                    0,
                    0,
                    1,
                    1,
                    miniquad::gl::GL_RGBA,
                    miniquad::gl::GL_UNSIGNED_BYTE,
                    pixel.as_mut_ptr() as *mut _,
                );
            }
            max_ms = max_ms.max((miniquad::date::now() - t0) * 1000.0);
        }
        let total_ms = (miniquad::date::now() - start) * 1000.0;
        Bench::Done {
            frames,
            width: vp.width,
            height: vp.height,
            total_ms,
            max_ms,
        }
    }
}

impl EventHandler for Stage {
    fn update(&mut self) {}

    fn draw(&mut self) {
        let now = miniquad::date::now();
        let dt = (now - self.last).clamp(0.0, 0.25) as f32;
        self.last = now;
        let (w, h) = window::screen_size();
        let vp = Viewport::full(w as i32, h as i32);
        // The player is taken out of the shared state while drawing, so that `bench` and
        // `draw_frame` can borrow the stage too; nothing else runs meanwhile (one thread).
        let (player, bench) = app::with(|app| (app.player.take(), app.bench.clone()));
        let Some(mut player) = player else {
            let [r, g, b, a] = CLEAR;
            self.ctx
                .begin_default_pass(PassAction::clear_color(r, g, b, a));
            self.ctx.end_render_pass();
            self.ctx.commit_frame();
            return;
        };
        if let Bench::Pending { frames } = bench {
            let done = self.bench(&mut player, frames, vp);
            app::with(|app| app.bench = done);
            // The benchmark's time is not playback time.
            self.last = miniquad::date::now();
        }
        player.advance(dt);
        if let Some(renderer) = self.renderer.as_mut() {
            Self::draw_frame(&mut *self.ctx, renderer, &mut player, None, vp);
        }
        app::with(|app| {
            app.player = Some(player);
            let d = &mut app.drawing;
            d.frames += 1;
            d.width = vp.width;
            d.height = vp.height;
            if now - self.second.0 >= 1.0 {
                d.fps = ((d.frames - self.second.1) as f64 / (now - self.second.0)) as f32;
                self.second = (now, d.frames);
            }
        });
    }

    fn key_down_event(&mut self, key: KeyCode, _mods: KeyMods, _repeat: bool) {
        match key_of(key).and_then(action_for_key) {
            Some(Action::ToggleFullscreen) => {
                self.fullscreen = !self.fullscreen;
                window::set_fullscreen(self.fullscreen);
            }
            // A page is closed by its tab, not by a key.
            Some(Action::Quit) | None => {}
            Some(a) => {
                let _ = app::command(Command::Action(a));
            }
        }
    }

    // Touch arrives as left-button mouse events (miniquad's default `touch_event`).
    fn mouse_button_down_event(&mut self, button: MouseButton, x: f32, y: f32) {
        if button == MouseButton::Left {
            self.drag = Some((x, y));
        }
    }

    fn mouse_button_up_event(&mut self, _button: MouseButton, _x: f32, _y: f32) {
        self.drag = None;
    }

    fn mouse_motion_event(&mut self, x: f32, y: f32) {
        if let Some((px, py)) = self.drag {
            let _ = app::command(Command::Action(action_for_drag(x - px, y - py)));
            self.drag = Some((x, y));
        }
    }
}
