//! `signrt play`: a window that signs text (or each line of stdin in turn), or, with
//! `--headless --out PATH`, the same frames rendered offscreen into a PNG sequence, MP4, GIF or
//! y4m.

use std::io::BufRead;
use std::path::PathBuf;
use std::sync::mpsc::{self, Receiver};
use std::sync::Mutex;
use std::time::Instant;

use miniquad::{window, EventHandler, KeyCode, KeyMods, MouseButton, PassAction, RenderingBackend};
use signrt::face::FaceWeights;
use signrt::format::Archive;
use signrt::kiosk::{action_for_drag, action_for_key, key_of, Action, Kiosk, MAX_QUEUED};
use signrt::output::{self, FrameWriter};
use signrt::playback::{KioskPlayback, Started};
use signrt::render::{window_conf, Camera, Offscreen, Renderer, SubtitleStyle, View, Viewport};
use signrt::signer::Signer;
use signrt::subtitle::subtitle_line_marked;
use signrt::text::TextPlan;

const KEYS: &str = "Keys: Space pause/resume, R replay, + / - speed, 1 front, 2 three-quarter, \
3 side, M mirror, F fullscreen, arrows or mouse drag / touch orbit, Esc or Q quit.";

/// Sign TEXT in a window (or each line of stdin in turn), or render it headless to a file.
#[derive(clap::Args, Debug)]
#[command(after_help = KEYS)]
pub struct PlayArgs {
    /// The text to sign; without it, each line of stdin is signed in turn (kiosk queue).
    pub text: Option<String>,
    /// Render offscreen to --out and exit instead of opening an interactive window.
    #[arg(long, requires = "out")]
    pub headless: bool,
    /// Kiosk soak: run the kiosk (TEXT, or each line of stdin in turn, through the same queue,
    /// plans, poses, faces and subtitles as the window) on a simulated clock of --fps frames a
    /// second, as fast as the CPU allows, drawing nothing (no window, no GL). Prints one JSON
    /// line per message started ({"message", "text", "duration_s", "clock_s", "frames",
    /// "heap_live", "heap_peak", "rss_kib"}) and a last one with the totals ({"done", ...}).
    #[arg(long, conflicts_with_all = ["headless", "out"])]
    pub simulate: bool,
    /// Headless output: a path ending in `/` (numbered PNG sequence), `.mp4` (H.264, to share:
    /// phones, browsers, TVs), `.gif` (one shared palette, only changed pixels per frame) or
    /// `.y4m` (raw YUV for other encoders).
    /// Frames = sum over messages of ceil(plan duration × fps), at t = k / fps.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Picture size WxH (window size when interactive): 480x800, or 360x600 for a `.gif`.
    #[arg(long, value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// Headless frames per second: 30, or 15 for a `.gif` (GIF has no inter-frame motion coding:
    /// 15 fps at 360x600 keeps a GIF of a 6 s message under 1.5 MB while the avatar breathes).
    #[arg(long)]
    pub fps: Option<u32>,
    /// Background: hex RGB (`dde0e6`, `#dde0e6`) or `transparent`.
    #[arg(long, default_value = "dde0e6", value_parser = parse_background)]
    pub background: [f32; 4],
    /// Playback speed (0.5 to 2).
    #[arg(long, default_value_t = 1.0)]
    pub speed: f32,
    /// Camera: front, three-quarter or side.
    #[arg(long, default_value = "front", value_parser = parse_view)]
    pub view: View,
    /// Mirror the picture left-right.
    #[arg(long)]
    pub mirror: bool,
    /// Start fullscreen.
    #[arg(long)]
    pub fullscreen: bool,
    /// Interactive: quit once every message has played (default: stay open).
    #[arg(long)]
    pub exit_when_done: bool,
    /// No subtitle strip.
    #[arg(long)]
    pub no_subtitle: bool,
    /// Spell words whose sign Deaf reviewers judged wrong instead of signing them.
    #[arg(long)]
    pub spell_rejected: bool,
    /// How much the mouth says of the signed words (口型, from their pinyin): full (every
    /// syllable), reduced (each word's stressed syllable at half amplitude) or off.
    #[arg(long, default_value = "full", value_name = "full|reduced|off")]
    pub mouthing: signrt::mouthing::MouthingMode,
    /// Hold face channels at fixed weights over the motion's, e.g. `jawOpen=1,eyeBlinkLeft=0.5`
    /// (ARKit names, see `runtime/src/face.rs`): to look at the avatar's face shapes.
    #[arg(long, value_parser = parse_face, default_value = "")]
    pub face: FaceOverride,
}

fn is_gif(out: &std::path::Path) -> bool {
    out.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gif"))
}

/// Picture size of a headless render: the one asked for, else 480×800 (360×600 for a GIF).
pub fn headless_size(asked: Option<(u32, u32)>, out: &std::path::Path) -> (u32, u32) {
    asked.unwrap_or(if is_gif(out) { (360, 600) } else { (480, 800) })
}

/// Frames per second of a headless render: the one asked for, else 30 (15 for a GIF).
pub fn headless_fps(asked: Option<u32>, out: &std::path::Path) -> u32 {
    asked.unwrap_or(if is_gif(out) { 15 } else { 30 }).max(1)
}

/// Channels held at fixed weights (`--face`).
pub type FaceOverride = Vec<(usize, f32)>;

pub fn parse_face(s: &str) -> Result<FaceOverride, String> {
    s.split(',')
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            let (name, w) = p
                .split_once('=')
                .ok_or_else(|| format!("face {p:?}: expected CHANNEL=WEIGHT"))?;
            let c = signrt::face::face_channel(name.trim()).ok_or_else(|| {
                format!("face channel {name:?}: not an ARKit name (e.g. jawOpen)")
            })?;
            let w: f32 = w
                .trim()
                .parse()
                .ok()
                .filter(|w: &f32| (0.0..=1.0).contains(w))
                .ok_or_else(|| format!("face weight {w:?}: expected 0 to 1"))?;
            Ok((c, w))
        })
        .collect()
}

/// The motion's face with the `--face` channels replaced.
fn with_face_override(face: &FaceWeights, over: &FaceOverride) -> FaceWeights {
    let mut f = *face;
    for &(c, w) in over {
        f[c] = w;
    }
    f
}

pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("size {s:?}: expected WxH"))?;
    let p = |v: &str| {
        v.trim()
            .parse::<u32>()
            .ok()
            .filter(|&n| (1..=8192).contains(&n))
    };
    match (p(w), p(h)) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => Err(format!("size {s:?}: expected WxH with 1..8192 pixels each")),
    }
}

pub fn parse_background(s: &str) -> Result<[f32; 4], String> {
    if s.eq_ignore_ascii_case("transparent") {
        return Ok([0.0; 4]);
    }
    let hex = s.trim_start_matches('#');
    let v = (hex.len() == 6)
        .then(|| u32::from_str_radix(hex, 16).ok())
        .flatten()
        .ok_or_else(|| format!("background {s:?}: expected RRGGBB hex or `transparent`"))?;
    let c = |shift: u32| ((v >> shift) & 0xff) as f32 / 255.0;
    Ok([c(16), c(8), c(0), 1.0])
}

fn parse_view(s: &str) -> Result<View, String> {
    match s.to_ascii_lowercase().as_str() {
        "front" | "1" => Ok(View::Front),
        "three-quarter" | "threequarter" | "3/4" | "2" => Ok(View::ThreeQuarter),
        "side" | "3" => Ok(View::Side),
        _ => Err(format!("view {s:?}: front, three-quarter or side")),
    }
}

static FAILURE: Mutex<Option<String>> = Mutex::new(None);

pub fn fail_now(msg: String) {
    fail(msg)
}

fn fail(msg: String) {
    if let Ok(mut f) = FAILURE.lock() {
        f.get_or_insert(msg);
    }
    window::order_quit();
}

pub fn leak_archive(dict: &[u8]) -> Result<&'static Archive<'static>, String> {
    let bytes: &'static [u8] = Box::leak(dict.to_vec().into_boxed_slice());
    let a = Archive::open(bytes).map_err(|e| format!("dictionary: {e}"))?;
    Ok(Box::leak(Box::new(a)))
}

/// Starts miniquad with `make` building the handler; returns the first failure, if any.
pub fn run_miniquad<F>(conf: miniquad::conf::Conf, make: F) -> Result<(), String>
where
    F: 'static + FnOnce(Box<dyn RenderingBackend>) -> Result<Box<dyn EventHandler>, String>,
{
    miniquad::start(conf, move || {
        let ctx = window::new_rendering_backend();
        match make(ctx) {
            Ok(h) => h,
            Err(e) => {
                fail(e);
                Box::new(Quit)
            }
        }
    });
    match FAILURE.lock().ok().and_then(|mut f| f.take()) {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

struct Quit;

impl EventHandler for Quit {
    fn update(&mut self) {
        window::order_quit();
    }
    fn draw(&mut self) {}
}

pub fn run(args: PlayArgs, dict: &[u8]) -> Result<(), String> {
    if !(args.speed.is_finite() && (0.5..=2.0).contains(&args.speed)) {
        return Err(format!("speed {}: expected 0.5 to 2", args.speed));
    }
    let archive = leak_archive(dict)?;
    if args.simulate {
        return simulate(&args, archive);
    }
    if args.headless {
        let out = args.out.clone().ok_or("--headless needs --out PATH")?;
        let texts: Vec<String> = match &args.text {
            Some(t) => vec![t.clone()],
            None => std::io::stdin()
                .lock()
                .lines()
                .map_while(Result::ok)
                .filter(|l| !l.trim().is_empty())
                .collect(),
        };
        if texts.is_empty() {
            return Err("nothing to sign: give TEXT or lines on stdin".into());
        }
        return run_miniquad(
            miniquad::conf::Conf {
                sample_count: 1,
                ..window_conf("signrt play (headless)", 64, 64)
            },
            move |mut ctx| {
                let mut signer = Signer::new(archive).map_err(|e| e.to_string())?;
                signer.text_options.spell_rejected = args.spell_rejected;
                signer.text_options.mouthing = args.mouthing;
                let renderer = Renderer::new(&mut *ctx, &signer.avatar.mesh)
                    .map_err(|e| format!("renderer: {e}"))?;
                let mut plans = Vec::new();
                for t in &texts {
                    let p = signer
                        .plan_glossed(t, args.speed)
                        .map_err(|e| e.to_string())?;
                    eprintln!("plan duration: {} s", p.plan.duration);
                    plans.push((t.clone(), p));
                }
                let (w, h) = headless_size(args.size, &out);
                let offscreen = Offscreen::new(&mut *ctx, w, h, 4);
                let fps = headless_fps(args.fps, &out);
                let writer = output::open(&out, w, h, (fps, 1))
                    .map_err(|e| format!("{}: {e}", out.display()))?;
                Ok(Box::new(Headless {
                    ctx,
                    renderer,
                    signer,
                    offscreen,
                    writer: Some(writer),
                    plans,
                    message: 0,
                    frame: 0,
                    total: 0,
                    fps,
                    camera: Camera::preset(args.view).with_mirror(args.mirror),
                    clear: args.background,
                    subtitles: !args.no_subtitle,
                    line: String::new(),
                    out,
                    face_override: args.face.clone(),
                }))
            },
        );
    }

    let rx = if args.text.is_none() {
        // Bounded: while the kiosk's queue is full the reader waits (and so does the pipe
        // feeding it), so a kiosk fed faster than it signs neither drops a message nor grows.
        let (tx, rx) = mpsc::sync_channel(MAX_QUEUED);
        std::thread::spawn(move || {
            for line in std::io::stdin().lock().lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        Some(rx)
    } else {
        None
    };
    eprintln!("signrt play: {KEYS}");
    let (w, h) = args.size.unwrap_or((480, 800));
    let conf = miniquad::conf::Conf {
        fullscreen: args.fullscreen,
        window_resizable: true,
        ..window_conf("signrt", w as i32, h as i32)
    };
    run_miniquad(conf, move |mut ctx| {
        let playback = kiosk_playback(&args, archive)?;
        let renderer = Renderer::new(&mut *ctx, &playback.signer.avatar.mesh)
            .map_err(|e| format!("renderer: {e}"))?;
        Ok(Box::new(Interactive {
            ctx,
            renderer,
            playback,
            rx,
            last: miniquad::date::now(),
            drag: None,
            clear: args.background,
            subtitles: !args.no_subtitle,
            exit_when_done: args.exit_when_done,
            stdin_open: args.text.is_none(),
            line: String::new(),
            face_override: args.face.clone(),
        }))
    })
}

/// The kiosk of `signrt play` (window or `--simulate`): the signer on `archive`, the speed,
/// view and mirror asked for, and TEXT queued if given.
fn kiosk_playback(
    args: &PlayArgs,
    archive: &'static Archive<'static>,
) -> Result<KioskPlayback<'static>, String> {
    let mut signer = Signer::new(archive).map_err(|e| e.to_string())?;
    signer.text_options.spell_rejected = args.spell_rejected;
    signer.text_options.mouthing = args.mouthing;
    let mut kiosk = Kiosk::new();
    kiosk.mirror = args.mirror;
    kiosk.view = args.view;
    kiosk.fullscreen = args.fullscreen;
    while kiosk.speed() < args.speed - 1e-3 && kiosk.speed() < 2.0 {
        kiosk.step_speed(1);
    }
    while kiosk.speed() > args.speed + 1e-3 && kiosk.speed() > 0.5 {
        kiosk.step_speed(-1);
    }
    if let Some(t) = &args.text {
        kiosk.push(t);
    }
    Ok(KioskPlayback::new(signer, kiosk))
}

/// Resident memory of this process in KiB (VmRSS), where /proc says.
fn rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn json_opt(v: Option<u64>) -> String {
    v.map_or("null".into(), |v| v.to_string())
}

/// `signrt play --simulate`: the kiosk on a simulated clock, drawing nothing (see `--help`).
/// Messages come from TEXT or stdin as the queue has room (so a long input is never all in
/// memory); the run ends when the input has ended and the last message has played.
fn simulate(args: &PlayArgs, archive: &'static Archive<'static>) -> Result<(), String> {
    use std::io::Write;
    let fps = args.fps.unwrap_or(30).max(1);
    let dt = 1.0 / fps as f32;
    let mut playback = kiosk_playback(args, archive)?;
    let mut input: Box<dyn Iterator<Item = String>> = match &args.text {
        Some(_) => Box::new(std::iter::empty()),
        None => Box::new(std::io::stdin().lock().lines().map_while(Result::ok)),
    };
    let started_at = Instant::now();
    let baseline = signrt::alloc_stats::live();
    let rss_first = rss_kib();
    let (mut messages_in, mut played, mut failed) = (args.text.is_some() as usize, 0, 0);
    let (mut frames, mut heap_max, mut rss_max) = (0u64, baseline, rss_first.unwrap_or(0));
    let mut ended = args.text.is_some();
    let mut line = String::new();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let write_err = |e: std::io::Error| format!("writing the soak report: {e}");
    loop {
        while !ended && playback.kiosk.has_room() {
            match input.next() {
                Some(l) if l.trim().is_empty() => {}
                Some(l) => {
                    messages_in += 1;
                    playback.kiosk.push(&l);
                }
                None => ended = true,
            }
        }
        if let Some(s) = playback.update(dt) {
            let (text, duration) = match s {
                Started::Message { text, duration } => (text, duration),
                Started::Failed { text, error } => {
                    eprintln!("signrt play: cannot sign {text:?}: {error}");
                    failed += 1;
                    (text, 0.0)
                }
            };
            played += 1;
            let rss = rss_kib();
            rss_max = rss_max.max(rss.unwrap_or(0));
            writeln!(
                out,
                "{{\"message\":{played},\"text\":{},\"duration_s\":{duration},\"clock_s\":{},\
                 \"frames\":{frames},\"heap_live\":{},\"heap_peak\":{},\"rss_kib\":{}}}",
                crate::json_string(&text),
                playback.signer.clock(),
                signrt::alloc_stats::live(),
                signrt::alloc_stats::peak(),
                json_opt(rss)
            )
            .map_err(write_err)?;
        }
        let subtitle = (!args.no_subtitle).then_some(&mut line);
        playback.frame(subtitle).map_err(|e| e.to_string())?;
        frames += 1;
        heap_max = heap_max.max(signrt::alloc_stats::live());
        if ended && playback.kiosk.idle() {
            break;
        }
    }
    let rss_end = rss_kib();
    writeln!(
        out,
        "{{\"done\":true,\"messages_in\":{messages_in},\"messages_played\":{played},\
         \"messages_failed\":{failed},\"frames\":{frames},\"simulated_s\":{},\"wall_s\":{:.3},\
         \"heap_baseline\":{baseline},\"heap_live_max\":{heap_max},\"heap_live_end\":{},\
         \"heap_peak\":{},\"clip_cache_bytes\":{},\"rss_kib_first\":{},\"rss_kib_max\":{},\
         \"rss_kib_end\":{}}}",
        playback.signer.clock(),
        started_at.elapsed().as_secs_f64(),
        signrt::alloc_stats::live(),
        signrt::alloc_stats::peak(),
        playback.signer.player.cached_bytes(),
        json_opt(rss_first),
        rss_max.max(rss_end.unwrap_or(0)),
        json_opt(rss_end)
    )
    .map_err(write_err)?;
    out.flush().map_err(write_err)?;
    eprintln!(
        "signrt play --simulate: {played} of {messages_in} messages played ({failed} could not be \
         signed), {frames} frames, {:.0} s simulated in {:.1} s; heap beyond the opened signer: \
         at most {} B (clip cache {} B), resident {} -> {} KiB",
        playback.signer.clock(),
        started_at.elapsed().as_secs_f64(),
        heap_max.saturating_sub(baseline),
        playback.signer.player.cached_bytes(),
        json_opt(rss_first),
        json_opt(rss_end)
    );
    Ok(())
}

struct Headless {
    ctx: Box<dyn RenderingBackend>,
    renderer: Renderer,
    signer: Signer<'static>,
    offscreen: Offscreen,
    writer: Option<Box<dyn FrameWriter>>,
    plans: Vec<(String, TextPlan)>,
    message: usize,
    frame: usize,
    total: usize,
    fps: u32,
    camera: Camera,
    clear: [f32; 4],
    subtitles: bool,
    line: String,
    out: PathBuf,
    face_override: FaceOverride,
}

/// Frames rendered for a plan: ceil(duration × fps), at least one.
pub fn frame_count(duration: f32, fps: u32) -> usize {
    ((duration as f64 * fps as f64 - 1e-6).ceil() as usize).max(1)
}

impl Headless {
    fn step(&mut self) -> Result<bool, String> {
        let Some((text, tp)) = self.plans.get(self.message) else {
            let n = self
                .writer
                .take()
                .map(|w| w.finish())
                .transpose()
                .map_err(|e| e.to_string())?
                .unwrap_or(0);
            eprintln!("signrt play: wrote {n} frames to {}", self.out.display());
            return Ok(true);
        };
        let plan = &tp.plan;
        if self.frame >= frame_count(plan.duration, self.fps) {
            self.message += 1;
            self.frame = 0;
            return Ok(false);
        }
        let t = self.frame as f32 / self.fps as f32;
        // The avatar's clock runs through all messages: blinks and breathing go on.
        self.signer.set_clock(self.total as f32 / self.fps as f32);
        let mut mark = 0..0;
        if self.subtitles {
            mark = subtitle_line_marked(&mut self.line, text, tp, &self.signer.lexicon, t)
                .unwrap_or(0..0);
        }
        let (palette, face) = self.signer.frame(plan, t).map_err(|e| e.to_string())?;
        self.renderer
            .set_face(&with_face_override(face, &self.face_override));
        let style = SubtitleStyle::default();
        let ctx = &mut *self.ctx;
        self.offscreen.begin(ctx, self.clear);
        let vp = self.offscreen.viewport();
        self.renderer.draw(ctx, palette, &self.camera, vp);
        if self.subtitles && !self.line.is_empty() {
            self.renderer
                .draw_subtitle_marked(ctx, &self.line, mark, vp, &style);
        }
        let rgba = self.offscreen.finish(ctx);
        if let Some(w) = self.writer.as_mut() {
            w.write_frame(rgba).map_err(|e| e.to_string())?;
        }
        self.frame += 1;
        self.total += 1;
        Ok(false)
    }
}

impl EventHandler for Headless {
    fn update(&mut self) {}

    fn draw(&mut self) {
        for _ in 0..16 {
            match self.step() {
                Ok(false) => {}
                Ok(true) => {
                    window::order_quit();
                    return;
                }
                Err(e) => {
                    fail(e);
                    return;
                }
            }
        }
        self.ctx
            .begin_default_pass(PassAction::clear_color(0.0, 0.0, 0.0, 1.0));
        self.ctx.end_render_pass();
        self.ctx.commit_frame();
    }
}

struct Interactive {
    ctx: Box<dyn RenderingBackend>,
    renderer: Renderer,
    playback: KioskPlayback<'static>,
    rx: Option<Receiver<String>>,
    last: f64,
    drag: Option<(f32, f32)>,
    clear: [f32; 4],
    subtitles: bool,
    exit_when_done: bool,
    stdin_open: bool,
    line: String,
    face_override: FaceOverride,
}

impl Interactive {
    /// Keys and drags go through the GL-free state (`Kiosk::apply`, tested there); only the
    /// window calls (fullscreen, quit) happen here.
    fn act(&mut self, action: Action) {
        let kiosk = &mut self.playback.kiosk;
        let fullscreen = kiosk.fullscreen;
        if !kiosk.apply(action) {
            window::order_quit();
        }
        if kiosk.fullscreen != fullscreen {
            window::set_fullscreen(kiosk.fullscreen);
        }
    }
}

impl EventHandler for Interactive {
    fn update(&mut self) {
        let now = miniquad::date::now();
        let dt = (now - self.last).clamp(0.0, 0.25) as f32;
        self.last = now;
        if let Some(rx) = &self.rx {
            while self.playback.kiosk.has_room() {
                match rx.try_recv() {
                    Ok(line) => self.playback.kiosk.push(&line),
                    Err(mpsc::TryRecvError::Empty) => break,
                    Err(mpsc::TryRecvError::Disconnected) => {
                        self.stdin_open = false;
                        break;
                    }
                }
            }
        }
        // One line per message: a kiosk's journal says what it signed, and when. A message that
        // cannot be signed is skipped, not the player (a kiosk stays up).
        match self.playback.update(dt) {
            Some(Started::Message { text, duration }) => {
                eprintln!("signrt play: signing {text:?} ({duration:.2} s)")
            }
            Some(Started::Failed { text, error }) => {
                eprintln!("signrt play: cannot sign {text:?}: {error}")
            }
            None => {}
        }
        if self.exit_when_done && !self.stdin_open && self.playback.kiosk.idle() {
            window::order_quit();
        }
    }

    fn draw(&mut self) {
        let (w, h) = window::screen_size();
        let vp = Viewport::full(w as i32, h as i32);
        let [r, g, b, a] = self.clear;
        self.ctx
            .begin_default_pass(PassAction::clear_color(r, g, b, a));
        let line = self.subtitles.then_some(&mut self.line);
        let camera = self.playback.kiosk.camera();
        let mut mark = 0..0;
        match self.playback.frame(line) {
            Ok((palette, face, m)) => {
                mark = m;
                self.renderer
                    .set_face(&with_face_override(face, &self.face_override));
                self.renderer.draw(&mut *self.ctx, palette, &camera, vp)
            }
            Err(e) => fail(e.to_string()),
        }
        if self.subtitles {
            use std::fmt::Write;
            let kiosk = &self.playback.kiosk;
            if kiosk.paused {
                self.line.push_str("  [PAUSED]");
            }
            if kiosk.speed() != 1.0 {
                let _ = write!(self.line, "  x{}", kiosk.speed());
            }
            if !self.line.is_empty() {
                self.renderer.draw_subtitle_marked(
                    &mut *self.ctx,
                    &self.line,
                    mark,
                    vp,
                    &SubtitleStyle::default(),
                );
            }
        }
        self.ctx.end_render_pass();
        self.ctx.commit_frame();
    }

    fn key_down_event(&mut self, key: KeyCode, _mods: KeyMods, _repeat: bool) {
        if let Some(action) = key_of(key).and_then(action_for_key) {
            self.act(action);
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
            self.act(action_for_drag(x - px, y - py));
            self.drag = Some((x, y));
        }
    }
}
