//! The miniquad event handler: the GL resources of one context (renderer, buffers, shaders)
//! and nothing else. Everything that must survive the context — dictionary, player, queue —
//! is in [`crate::shared`]; a new context (activity recreated) builds a new `Stage` over it.
//!
//! On Android, miniquad keeps its EGL context while the surface is destroyed and recreated
//! (app in the background and back): `update` keeps being called without `draw`, and the same
//! `Stage` draws again once the surface is back. When the activity is destroyed the render
//! thread and its context end; the next `onCreate` starts miniquad again and so a new `Stage`.

use miniquad::{window, EventHandler, MouseButton, PassAction, RenderingBackend, TouchPhase};
use signrt::bench::Bench;
use signrt::render::{Camera, Renderer, SubtitleStyle, Viewport};

use crate::app::{controls, Control};
use crate::bench::{self, BenchRequest};
use crate::shared::{self, with_app, with_inbox};

/// Where the dictionary's bytes come from (the APK asset on Android).
pub type DictionarySource = fn() -> Result<&'static [u8], String>;

pub struct Stage {
    ctx: Box<dyn RenderingBackend>,
    renderer: Renderer,
    dictionary: DictionarySource,
    last: f64,
    subtitle: String,
    status: String,
    reported: Option<String>,
    bench: BenchMode,
}

/// The bench mode (see [`crate::bench`]): while it runs or shows its figures, playback waits
/// (messages keep queueing); then the player goes on as before.
enum BenchMode {
    Off,
    /// One timed loop per frame; the screen shows which.
    Running {
        bench: Box<Bench>,
        request: BenchRequest,
    },
    /// The figures, until `until` (seconds, miniquad's clock) or a tap.
    Showing {
        lines: Vec<String>,
        until: f64,
    },
}

/// Write one line to the platform log (logcat on Android, stderr elsewhere).
pub fn log(msg: &str) {
    #[cfg(target_os = "android")]
    {
        if let Ok(c) = std::ffi::CString::new(format!("signrt: {msg}")) {
            // SAFETY: a valid NUL-terminated string for __android_log_write.
            unsafe { miniquad::native::android::console_error(c.as_ptr()) };
        }
    }
    #[cfg(not(target_os = "android"))]
    eprintln!("signrt: {msg}");
}

impl Stage {
    /// GL resources for this context over the shared app state (opened now if this is the
    /// process's first context).
    pub fn new(
        mut ctx: Box<dyn RenderingBackend>,
        dictionary: DictionarySource,
    ) -> Result<Stage, String> {
        let renderer = with_app(dictionary, |app| {
            let n = app.attach_gl();
            log(&format!("GL context {n}: creating renderer"));
            Renderer::new(&mut *ctx, &app.signer.avatar().mesh)
        })?
        .map_err(|e| format!("renderer: {e}"))?;
        Ok(Stage {
            ctx,
            renderer,
            dictionary,
            last: miniquad::date::now(),
            subtitle: String::new(),
            status: String::new(),
            reported: None,
            bench: BenchMode::Off,
        })
    }

    /// Whether the bench mode has the screen (running, or showing its figures).
    pub fn benching(&self) -> bool {
        !matches!(self.bench, BenchMode::Off)
    }

    /// The lines on screen while the bench mode has it.
    pub fn bench_lines(&self) -> Option<&[String]> {
        match &self.bench {
            BenchMode::Showing { lines, .. } => Some(lines),
            _ => None,
        }
    }

    fn start_bench(&mut self, request: BenchRequest) {
        let (w, h) = window::screen_size();
        let profile = request.profile((w.round() as u32, h.round() as u32));
        log(&format!(
            "bench: {} frames per loop at {:?}",
            profile.frames, profile.sizes
        ));
        let archive = match with_app(self.dictionary, |app| app.signer.archive()) {
            Ok(a) => a,
            Err(e) => return self.show_failure(e),
        };
        match Bench::new(&mut *self.ctx, archive, profile) {
            Ok(b) => {
                self.bench = BenchMode::Running {
                    bench: Box::new(b),
                    request,
                }
            }
            Err(e) => self.show_failure(e.to_string()),
        }
    }

    fn show_failure(&mut self, e: String) {
        log(&format!("bench failed: {e}"));
        self.bench = BenchMode::Showing {
            lines: vec![
                "SIGNRT BENCH FAILED".to_string(),
                e,
                "TAP TO CONTINUE".to_string(),
            ],
            until: miniquad::date::now() + bench::SHOW_SECONDS,
        };
    }

    /// A frame of the bench mode: the next timed loop (offscreen) and the screen's lines.
    /// Returns false when the bench mode does not have the screen.
    fn bench_frame(&mut self) -> bool {
        if let BenchMode::Off = self.bench {
            match bench::take_request() {
                Some(r) => self.start_bench(r),
                None => return false,
            }
        }
        let now = miniquad::date::now();
        let lines = match &mut self.bench {
            BenchMode::Off => return false,
            BenchMode::Running { bench, .. } if !bench.is_done() => {
                if let Err(e) = bench.step(&mut *self.ctx) {
                    self.show_failure(e.to_string());
                    return true;
                }
                let (done, total) = bench.progress();
                bench::progress_lines(
                    done,
                    total,
                    bench.next_loop().as_deref(),
                    &bench.profile().sizes,
                )
            }
            BenchMode::Running { .. } => {
                let BenchMode::Running { bench, request } =
                    std::mem::replace(&mut self.bench, BenchMode::Off)
                else {
                    return false;
                };
                match bench.finish(&mut *self.ctx) {
                    Ok(figures) => {
                        let out = bench::complete(&figures, &request);
                        match &out.saved {
                            Ok(p) => log(&format!("bench: wrote {}", p.display())),
                            Err(e) => log(&format!("bench: JSON not saved: {e}")),
                        }
                        self.bench = BenchMode::Showing {
                            lines: out.lines.clone(),
                            until: now + bench::SHOW_SECONDS,
                        };
                        out.lines
                    }
                    Err(e) => {
                        self.show_failure(e.to_string());
                        return true;
                    }
                }
            }
            BenchMode::Showing { lines, until } => {
                if now > *until {
                    self.bench = BenchMode::Off;
                    self.last = now;
                    return false;
                }
                lines.clone()
            }
        };
        self.draw_lines(&lines);
        true
    }

    /// Lines of text down the screen from the top, each as large as the screen allows and as
    /// fits its width.
    fn draw_lines(&mut self, lines: &[String]) {
        let (w, h) = window::screen_size();
        let (wi, hi) = (w as i32, h as i32);
        self.ctx
            .begin_default_pass(PassAction::clear_color(0.1, 0.1, 0.12, 1.0));
        let s = controls::scale(w, h);
        let strip = 13 * s as i32;
        for (i, line) in lines.iter().enumerate() {
            let y = hi - (i as i32 + 1) * strip;
            if y < 0 {
                break;
            }
            // 6 font pixels per character and 4 of margin.
            let chars = line.chars().count() as f32;
            let fit = ((w / (6.0 * chars + 4.0)).floor() as u32).clamp(1, s);
            let style = SubtitleStyle {
                scale: fit,
                ..SubtitleStyle::default()
            };
            let vp = Viewport {
                x: 0,
                y,
                width: wi,
                height: strip,
            };
            self.renderer
                .draw_subtitle(&mut *self.ctx, line, vp, &style);
        }
        self.ctx.end_render_pass();
        self.ctx.commit_frame();
    }

    fn report(&mut self, e: String) {
        if self.reported.as_ref() != Some(&e) {
            log(&e);
            self.reported = Some(e);
        }
    }

    fn tap(&mut self, x: f32, y: f32) {
        match self.bench {
            BenchMode::Off => {}
            // The figures have been seen: playback goes on.
            BenchMode::Showing { .. } => {
                self.bench = BenchMode::Off;
                self.last = miniquad::date::now();
                return;
            }
            BenchMode::Running { .. } => return,
        }
        let (w, h) = window::screen_size();
        if let Some(c) = controls::hit(x, y, w, h) {
            if let Err(e) = with_app(self.dictionary, |app| app.control(c)) {
                self.report(e);
            }
        }
    }
}

impl EventHandler for Stage {
    fn update(&mut self) {
        let now = miniquad::date::now();
        let dt = (now - self.last).clamp(0.0, 0.25) as f32;
        self.last = now;
        if self.benching() {
            // Playback waits for the bench (the inbox still takes messages).
            return;
        }
        if let Err(e) = with_app(self.dictionary, |app| shared::update(app, dt)) {
            self.report(e);
        }
    }

    fn draw(&mut self) {
        if self.bench_frame() {
            return;
        }
        let (w, h) = window::screen_size();
        let (wi, hi) = (w as i32, h as i32);
        self.ctx
            .begin_default_pass(PassAction::clear_color(0.87, 0.88, 0.9, 1.0));
        let ctx = &mut *self.ctx;
        let renderer = &mut self.renderer;
        let (subtitle, status) = (&mut self.subtitle, &mut self.status);
        let drawn = with_app(self.dictionary, |app| {
            let camera = Camera::preset(app.kiosk.view).with_mirror(app.kiosk.mirror);
            let result = match app.frame() {
                Ok((palette, face)) => {
                    renderer.set_face(face);
                    renderer.draw(ctx, palette, &camera, Viewport::full(wi, hi));
                    Ok(())
                }
                Err(e) => Err(e.to_string()),
            };
            let mark = app.subtitle(subtitle).unwrap_or(0..0);
            with_inbox(|inbox| app.status(inbox, status));
            (result, app.kiosk.paused, mark)
        });
        let s = controls::scale(w, h);
        let bar = controls::bar_height(w, h) as i32;
        let style = SubtitleStyle {
            scale: s,
            ..SubtitleStyle::default()
        };
        let (paused, mark) = match drawn {
            Ok((Ok(()), paused, mark)) => (paused, mark),
            Ok((Err(e), paused, mark)) => {
                self.report(e);
                (paused, mark)
            }
            Err(e) => {
                self.report(e);
                (false, 0..0)
            }
        };
        // Status along the top, the sign's gloss just above the control bar.
        let strip = 13 * s as i32;
        let top = Viewport {
            x: 0,
            y: hi - strip,
            width: wi,
            height: strip,
        };
        if !self.status.is_empty() {
            self.renderer
                .draw_subtitle(&mut *self.ctx, &self.status, top, &style);
        }
        if !self.subtitle.is_empty() {
            let above_bar = Viewport {
                x: 0,
                y: bar,
                width: wi,
                height: hi - bar,
            };
            self.renderer.draw_subtitle_marked(
                &mut *self.ctx,
                &self.subtitle,
                mark,
                above_bar,
                &SubtitleStyle::default(),
            );
        }
        for (i, (control, label)) in controls::BUTTONS.iter().enumerate() {
            let label = match control {
                Control::PauseResume if paused => "PLAY",
                _ => label,
            };
            let (x, bw) = controls::button_x(i, w);
            let vp = Viewport {
                x: x as i32,
                y: 0,
                width: bw as i32,
                height: bar,
            };
            self.renderer
                .draw_subtitle(&mut *self.ctx, label, vp, &style);
        }
        self.ctx.end_render_pass();
        self.ctx.commit_frame();
    }

    fn touch_event(&mut self, phase: TouchPhase, _id: u64, x: f32, y: f32) {
        if phase == TouchPhase::Started {
            self.tap(x, y);
        }
    }

    // Desktop runs of the same stage (and emulators with a mouse).
    fn mouse_button_down_event(&mut self, button: MouseButton, x: f32, y: f32) {
        if button == MouseButton::Left {
            self.tap(x, y);
        }
    }

    fn window_minimized_event(&mut self) {
        let _ = with_app(self.dictionary, |app| app.on_pause());
    }

    fn window_restored_event(&mut self) {
        let _ = with_app(self.dictionary, |app| app.on_resume());
        self.last = miniquad::date::now();
    }
}

/// Shown when the app cannot start (no dictionary, no renderer): a dark red screen, and the
/// reason in the log once. There is no font without the avatar's renderer.
pub struct Failed {
    pub ctx: Box<dyn RenderingBackend>,
}

impl EventHandler for Failed {
    fn update(&mut self) {}

    fn draw(&mut self) {
        self.ctx
            .begin_default_pass(PassAction::clear_color(0.4, 0.05, 0.05, 1.0));
        self.ctx.end_render_pass();
        self.ctx.commit_frame();
    }
}
