//! GPU tests without a GPU: every case runs inside one `miniquad::start` (it can start only once
//! per process) under Xvfb + Mesa llvmpipe, once per GL mode:
//!
//! - `glx`: desktop GL through GLX (what a developer's X session gives);
//! - `gles2`: EGL with `MESA_GLES_VERSION_OVERRIDE=2.0`, a real OpenGL ES 2.0 context, so the
//!   GLSL 100 shaders compile and run at the phone floor.
//!
//! The parent process runs each mode as a child process and prints `N passed, N failed`. With no
//! `DISPLAY` it re-runs itself under `xvfb-run` if that exists, else skips (exit 0) — except on
//! CI (`CI` set, see `signrt::testkit::on_ci`), where no display is a failure: CI must draw.
//!
//! Environment: `UPDATE_GOLDEN=1` (exactly; never on CI, where it fails) rewrites
//! `tests/golden/*.png`; `SIGNRT_GPU_MODES=glx` (or `gles2`) runs one mode.

use signrt::output::{self, FrameWriter};
use signrt::render::{
    self, skin_cpu_dq, synth, Camera, Offscreen, Renderer, SubtitleStyle, View, Viewport,
};
use signrt::skeleton::Transform;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

// Allocation counting (for the allocation-free draw case).
#[global_allocator]
static GLOBAL: signrt::alloc_stats::Counting = signrt::alloc_stats::Counting;

const MODE_VAR: &str = "SIGNRT_GPU_MODE";
const RESULT_TAG: &str = "SIGNRT-GPU-RESULT";

/// GPU vs CPU skinned positions: the 16-bit capture quantises to 8 m / 65535 = 0.12 mm, so
/// ±0.06 mm from rounding; float differences between the shader and the CPU are ~1e-6 m. 0.5 mm
/// leaves margin and is still 20× below the 1 cm negative control.
const POS_TOL_M: f32 = 0.5e-3;
/// Normals: quantisation 3e-5 over ±1; 2e-3 covers mediump-free highp rounding.
const NORMAL_TOL: f32 = 2e-3;
/// Golden images: a pixel is "off" when any channel differs by more than 3; at most 0.5 % of
/// pixels may be off.
const GOLDEN_CHANNEL_TOL: u8 = 3;
const GOLDEN_MAX_OFF: f64 = 0.005;

fn main() -> ExitCode {
    if let Ok(mode) = std::env::var(MODE_VAR) {
        run_child(&mode); // exits
    }
    if std::env::var_os("DISPLAY").is_none_or(|d| d.is_empty()) {
        if which("xvfb-run") {
            let exe = std::env::current_exe().expect("own path");
            let status = Command::new("xvfb-run")
                .args(["-a", "-s", "-screen 0 1024x768x24"])
                .arg(exe)
                .args(std::env::args_os().skip(1))
                .status();
            return match status {
                Ok(s) if s.success() => ExitCode::SUCCESS,
                Ok(s) => {
                    eprintln!("gpu tests under xvfb-run exited with {s}");
                    ExitCode::FAILURE
                }
                Err(e) => {
                    eprintln!("could not start xvfb-run: {e}");
                    ExitCode::FAILURE
                }
            };
        }
        if signrt::testkit::on_ci() {
            println!(
                "gpu tests FAILED: no display and no xvfb-run (install .ci/apt-packages.txt); \
                 CI is set, where rendering tests must run"
            );
            return ExitCode::FAILURE;
        }
        println!("gpu tests skipped: no display (run under xvfb-run)");
        return ExitCode::SUCCESS;
    }
    let modes = std::env::var("SIGNRT_GPU_MODES").unwrap_or_else(|_| "glx,gles2".into());
    let (mut passed, mut failed) = (0usize, 0usize);
    for mode in modes.split(',').map(str::trim).filter(|m| !m.is_empty()) {
        let exe = std::env::current_exe().expect("own path");
        let mut cmd = Command::new(exe);
        cmd.env(MODE_VAR, mode);
        if std::env::var_os("LP_NUM_THREADS").is_none() {
            cmd.env("LP_NUM_THREADS", "0");
        }
        if mode == "gles2" {
            cmd.env("MESA_GLES_VERSION_OVERRIDE", "2.0");
        }
        let out = run_with_timeout(cmd, mode, CHILD_TIMEOUT);
        let out = match out {
            Ok(o) => o,
            Err(e) => {
                println!("[{mode}] FAILED: {e}");
                failed += 1;
                continue;
            }
        };
        let stdout = String::from_utf8_lossy(&out.stdout);
        let mut got = None;
        for line in stdout.lines() {
            if let Some(rest) = line.strip_prefix(RESULT_TAG) {
                let v: Vec<usize> = rest
                    .split_whitespace()
                    .filter_map(|t| t.parse().ok())
                    .collect();
                if v.len() == 2 {
                    got = Some((v[0], v[1]));
                }
            } else {
                println!("{line}");
            }
        }
        match got {
            Some((p, f)) if out.status.success() || f > 0 => {
                passed += p;
                failed += f;
            }
            _ => {
                let err = String::from_utf8_lossy(&out.stderr);
                println!(
                    "[{mode}] FAILED: the GL process ended without a result ({})",
                    out.status
                );
                for l in err
                    .lines()
                    .rev()
                    .take(15)
                    .collect::<Vec<_>>()
                    .into_iter()
                    .rev()
                {
                    println!("[{mode}]   {l}");
                }
                failed += 1;
            }
        }
    }
    println!("{passed} passed, {failed} failed");
    if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// A GL process that hangs (driver deadlock, a window that never draws) fails instead of
/// stalling CI.
const CHILD_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(180);

/// Run `cmd` with stdout/stderr in files (no pipe to fill up), killing it after `timeout`.
fn run_with_timeout(
    mut cmd: Command,
    mode: &str,
    timeout: std::time::Duration,
) -> Result<std::process::Output, String> {
    let dir = out_dir();
    let (o, e) = (
        dir.join(format!("{mode}.stdout")),
        dir.join(format!("{mode}.stderr")),
    );
    let file = |p: &Path| std::fs::File::create(p).map_err(|err| format!("{}: {err}", p.display()));
    cmd.stdout(file(&o)?).stderr(file(&e)?);
    let mut child = cmd
        .spawn()
        .map_err(|err| format!("could not start: {err}"))?;
    let start = std::time::Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break s,
            Ok(None) if start.elapsed() > timeout => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!("timed out after {} s", timeout.as_secs()));
            }
            Ok(None) => std::thread::sleep(std::time::Duration::from_millis(20)),
            Err(err) => return Err(format!("wait: {err}")),
        }
    };
    Ok(std::process::Output {
        status,
        stdout: std::fs::read(&o).unwrap_or_default(),
        stderr: std::fs::read(&e).unwrap_or_default(),
    })
}

fn which(prog: &str) -> bool {
    std::env::var_os("PATH")
        .map(|p| std::env::split_paths(&p).any(|d| d.join(prog).is_file()))
        .unwrap_or(false)
}

fn run_child(mode: &str) -> ! {
    let mut conf = miniquad::conf::Conf {
        window_title: format!("signrt gpu tests ({mode})"),
        window_width: 64,
        window_height: 64,
        ..Default::default()
    };
    conf.platform.linux_x11_gl = match mode {
        "gles2" => miniquad::conf::LinuxX11Gl::EGLOnly,
        _ => miniquad::conf::LinuxX11Gl::GLXOnly,
    };
    let mode = mode.to_string();
    miniquad::start(conf, move || Box::new(Stage { mode: mode.clone() }));
    // start returns only if the window closed before a test ran.
    println!("[?] the event loop ended before the tests ran");
    std::process::exit(2);
}

struct Stage {
    mode: String,
}

impl miniquad::EventHandler for Stage {
    fn update(&mut self) {}
    fn draw(&mut self) {
        let mut ctx = miniquad::window::new_rendering_backend();
        let mut t = Tests {
            mode: self.mode.clone(),
            passed: 0,
            failed: 0,
        };
        t.run(&mut *ctx);
        println!("{RESULT_TAG} {} {}", t.passed, t.failed);
        std::process::exit(if t.failed == 0 { 0 } else { 1 });
    }
}

type Ctx = dyn miniquad::RenderingBackend;
type CaseResult = Result<String, String>;

struct Tests {
    mode: String,
    passed: usize,
    failed: usize,
}

impl Tests {
    fn case(&mut self, name: &str, f: impl FnOnce() -> CaseResult) {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
            .unwrap_or_else(|p| Err(format!("panicked: {}", panic_text(&p))));
        match r {
            Ok(detail) => {
                self.passed += 1;
                println!("[{}] {name} ... ok ({detail})", self.mode);
            }
            Err(why) => {
                self.failed += 1;
                println!("[{}] {name} ... FAILED: {why}", self.mode);
            }
        }
    }

    fn run(&mut self, ctx: &mut Ctx) {
        let gles2 = self.mode == "gles2";
        self.case("context", || context_info(ctx, gles2));
        self.case("skin 56-joint chain: GPU = CPU dual quaternions", || {
            let (skel, mesh) = synth::joint_chain(56, 8);
            let pal = synth::palette(&skel, &synth::chain_pose(&skel, 0.9));
            compare_skinning(ctx, &mesh, &pal, &pal, 1)
        });
        self.case(
            "negative control: joint 53 moved 1 cm on the GPU is detected",
            || {
                let (skel, mesh) = synth::joint_chain(56, 8);
                let pal = synth::palette(&skel, &synth::chain_pose(&skel, 0.9));
                let mut moved = pal.clone();
                moved[53].translation.y += 0.01;
                match compare_skinning(ctx, &mesh, &moved, &pal, 1) {
                    Ok(d) => Err(format!("comparison did not notice: {d}")),
                    Err(e) if e.contains("position") => Ok(format!("detected: {e}")),
                    Err(e) => Err(format!("failed for another reason: {e}")),
                }
            },
        );
        self.case("skin 64-joint chain: split into draws, GPU = CPU", || {
            let (skel, mesh) = synth::joint_chain(64, 8);
            let pal = synth::palette(&skel, &synth::chain_pose(&skel, 2.1));
            compare_skinning(ctx, &mesh, &pal, &pal, 2)
        });
        self.case("skin box man: GPU = CPU", || {
            let (skel, mesh) = synth::box_man();
            let pal = synth::palette(&skel, &synth::box_man_pose(&skel, 0.7));
            compare_skinning(ctx, &mesh, &pal, &pal, 1)
        });
        self.case(
            "golden image: box man, three-quarter view, subtitle",
            || {
                golden(
                    ctx,
                    !gles2 || std::env::var_os("SIGNRT_GPU_MODES").is_some(),
                )
            },
        );
        self.case(
            "golden images: the default avatar signing (3 poses, front and three-quarter)",
            || {
                avatar_goldens(
                    ctx,
                    !gles2 || std::env::var_os("SIGNRT_GPU_MODES").is_some(),
                )
            },
        );
        self.case(
            "mirror = horizontal flip (winding and culling follow)",
            || mirror(ctx),
        );
        self.case("transparent background", || transparent(ctx));
        self.case("subtitle draws Chinese glyphs (not '?')", || {
            cjk_subtitle(ctx)
        });
        self.case(
            "subtitle: the whole message, the word on the hands marked, a long one scrolled to it",
            || marked_subtitle(ctx),
        );
        self.case("headless export: N frames in y4m, gif, png", || {
            export(ctx, 12)
        });
        self.case("offscreen MSAA when offered", || msaa(ctx, gles2));
        self.case("per-frame draw allocates nothing", || allocation_free(ctx));
        self.case(
            "bench, phone profile: every loop at 480x800 and 96x160, the device named",
            || bench_phone_profile(ctx, gles2),
        );
        self.case(
            "face shapes: jawOpen and eyeBlink move mouth and lids, weights 0 give the neutral picture",
            || face_pictures(ctx),
        );
        self.case(
            "face shapes blended then GPU-skinned = CPU blend + dual quaternions",
            || face_skinning(ctx),
        );
        self.case(
            "non-manuals on screen: 你去吗？ moves head and brows against 你去。, nothing else",
            || question_face(ctx),
        );
        self.case(
            "mouthing on screen: 爸爸 opens and closes the mouth against --mouthing off, nothing else",
            || mouthing_face(ctx),
        );
        if let Some(dir) = std::env::var_os("SIGNRT_GPU_PREVIEW") {
            // Not a test: larger pictures to look at.
            for (name, cam) in [
                ("front", Camera::preset(View::Front)),
                ("three_quarter", Camera::preset(View::ThreeQuarter)),
                ("side", Camera::preset(View::Side)),
                (
                    "front_mirror",
                    Camera::preset(View::Front).with_mirror(true),
                ),
            ] {
                if let Ok(img) = box_man_frame(ctx, 384, &cam, 0.7, BG, Some("PREVIEW ni hao")) {
                    let path = Path::new(&dir).join(format!("{name}.png"));
                    if let Ok(f) = std::fs::File::create(&path) {
                        let _ = output::write_png(std::io::BufWriter::new(f), 384, 384, &img);
                    }
                }
            }
        }
    }
}

fn panic_text(p: &Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "?".into())
}

fn context_info(ctx: &mut Ctx, gles2: bool) -> CaseResult {
    let info = ctx.info();
    let mut max_vectors = 0;
    unsafe {
        // GL_MAX_VERTEX_UNIFORM_VECTORS (GLES 2, and desktop GL via ARB_ES2_compatibility)
        miniquad::gl::glGetIntegerv(0x8DFB, &mut max_vectors)
    };
    let v = info.gl_version_string.clone();
    if gles2 && !v.starts_with("OpenGL ES 2") {
        return Err(format!("asked for GLES 2.0 and got {v:?}"));
    }
    Ok(format!("{v}; max vertex uniform vectors {max_vectors}"))
}

/// Capture GPU skinning with `gpu_palette` and compare with the CPU reference on `cpu_palette`.
fn compare_skinning(
    ctx: &mut Ctx,
    mesh: &signrt::mesh::SkinnedMesh,
    gpu_palette: &[Transform],
    cpu_palette: &[Transform],
    min_draws: usize,
) -> CaseResult {
    let mut r = Renderer::new(ctx, mesh).map_err(|e| e.to_string())?;
    let n = mesh.vertex_count();
    let (mut gp, mut gn) = (vec![[0.0; 3]; n], vec![[0.0; 3]; n]);
    r.capture_skinned(ctx, gpu_palette, &mut gp, &mut gn)
        .map_err(|e| e.to_string())?;
    let draws = r.draw_count();
    r.delete(ctx);
    let (mut cp, mut cn) = (vec![[0.0; 3]; n], vec![[0.0; 3]; n]);
    skin_cpu_dq(mesh, cpu_palette, &mut Vec::new(), &mut cp, &mut cn);
    let d = |a: [f32; 3], b: [f32; 3]| glam::Vec3::from(a).distance(glam::Vec3::from(b));
    let (mut pmax, mut pat, mut nmax) = (0.0f32, 0, 0.0f32);
    let mut max_joint = 0;
    for i in 0..n {
        if gp[i][0].is_nan() {
            return Err(format!("vertex {i} was not captured"));
        }
        let e = d(gp[i], cp[i]);
        if e > pmax {
            pmax = e;
            pat = i;
        }
        nmax = nmax.max(d(gn[i], cn[i]));
        max_joint = max_joint.max(*mesh.joints[i].iter().max().unwrap_or(&0));
    }
    let detail = format!(
        "{n} vertices, joints up to {max_joint}, {draws} draw(s); max position error {:.4} mm (vertex {pat}), normal {:.5}",
        pmax * 1000.0,
        nmax
    );
    if draws < min_draws {
        return Err(format!("expected ≥ {min_draws} draws: {detail}"));
    }
    if pmax > POS_TOL_M {
        return Err(format!(
            "position error over {} mm: {detail}",
            POS_TOL_M * 1000.0
        ));
    }
    if nmax > NORMAL_TOL {
        return Err(format!("normal error over {NORMAL_TOL}: {detail}"));
    }
    Ok(detail)
}

fn box_man_frame(
    ctx: &mut Ctx,
    size: u32,
    camera: &Camera,
    phase: f32,
    clear: [f32; 4],
    subtitle: Option<&str>,
) -> Result<Vec<u8>, String> {
    let (skel, mesh) = synth::box_man();
    let pal = synth::palette(&skel, &synth::box_man_pose(&skel, phase));
    let mut r = Renderer::new(ctx, &mesh).map_err(|e| e.to_string())?;
    let mut target = Offscreen::new(ctx, size, size, 1);
    let style = SubtitleStyle::default();
    let img = target
        .render(
            ctx,
            &mut r,
            &pal,
            camera,
            clear,
            subtitle.map(|s| (s, &style)),
        )
        .to_vec();
    target.delete(ctx);
    r.delete(ctx);
    Ok(img)
}

const BG: [f32; 4] = [0.86, 0.88, 0.90, 1.0];

/// The default archive's avatar (with its 52 face shapes).
fn default_avatar() -> Result<signrt::Avatar, String> {
    let bytes = include_bytes!("../../assets/default.sign");
    let archive = signrt::format::Archive::open(bytes).map_err(|e| e.to_string())?;
    let avatar = archive
        .avatar_bytes()
        .map_err(|e| e.to_string())?
        .ok_or("the default archive has no avatar")?;
    signrt::Avatar::decode(&avatar).map_err(|e| e.to_string())
}

fn face_weights(pairs: &[(&str, f32)]) -> signrt::face::FaceWeights {
    let mut w = signrt::face::NEUTRAL_FACE;
    for (n, v) in pairs {
        w[signrt::face::face_channel(n).expect("channel")] = *v;
    }
    w
}

/// A close-up of the real avatar's face at rest: neutral, then jaw open and eyes shut, then
/// neutral again. The second picture differs around the mouth and around each eye (where the
/// shapes' vertices project), the third is the first, pixel for pixel.
fn face_pictures(ctx: &mut Ctx) -> CaseResult {
    const SIZE: u32 = 192;
    let avatar = default_avatar()?;
    let mut r = Renderer::new(ctx, &avatar.mesh).map_err(|e| e.to_string())?;
    let head = avatar.skeleton.find("head").ok_or("no head joint")?;
    let mut world = vec![Transform::IDENTITY; avatar.skeleton.len()];
    avatar.skeleton.rest_world(&mut world);
    let cam = Camera::preset(View::Front).framing(
        world[head].translation + glam::Vec3::new(0.0, 0.03, 0.0),
        0.14,
    );
    let pal = avatar.rest_palette();
    let mut target = Offscreen::new(ctx, SIZE, SIZE, 1);
    let neutral = target.render(ctx, &mut r, &pal, &cam, BG, None).to_vec();
    r.set_face(&face_weights(&[
        ("jawOpen", 1.0),
        ("eyeBlinkLeft", 1.0),
        ("eyeBlinkRight", 1.0),
    ]));
    let moved = target.render(ctx, &mut r, &pal, &cam, BG, None).to_vec();
    r.set_face(&signrt::face::NEUTRAL_FACE);
    let back = target.render(ctx, &mut r, &pal, &cam, BG, None).to_vec();
    let face_vertices = r.face_vertices();
    target.delete(ctx);
    r.delete(ctx);
    // Pixels changed within 14 px of where a shape's vertices project, and anywhere.
    let vp = cam.view_proj(1.0);
    let project = |name: &str| -> (f32, f32) {
        let shape = avatar
            .mesh
            .face
            .shape(signrt::face::face_channel(name).expect("channel"))
            .expect("shape");
        // Where the visible surface moves most: the centroid weighted by how far each vertex
        // moves, over the front 3 cm of what the shape moves (not the tongue inside).
        let front = shape
            .vertices
            .iter()
            .map(|&v| avatar.mesh.positions[v as usize][2])
            .fold(f32::MIN, f32::max);
        let (mut c, mut total) = (glam::Vec3::ZERO, 0.0);
        for (&v, o) in shape.vertices.iter().zip(&shape.offsets) {
            if avatar.mesh.positions[v as usize][2] < front - 0.03 {
                continue;
            }
            let m = glam::Vec3::from(*o).length();
            c += glam::Vec3::from(avatar.mesh.positions[v as usize]) * m;
            total += m;
        }
        let c = c / total;
        let p = vp * c.extend(1.0);
        let (x, y) = (p.x / p.w, p.y / p.w);
        ((x * 0.5 + 0.5) * SIZE as f32, (0.5 - y * 0.5) * SIZE as f32)
    };
    let changed_near = |(cx, cy): (f32, f32)| {
        (0..(SIZE * SIZE) as usize)
            .filter(|&i| {
                let (x, y) = ((i % SIZE as usize) as f32, (i / SIZE as usize) as f32);
                (x - cx).hypot(y - cy) < 14.0
                    && neutral[i * 4..i * 4 + 3] != moved[i * 4..i * 4 + 3]
            })
            .count()
    };
    let (pm, pl, pr) = (
        project("jawOpen"),
        project("eyeBlinkLeft"),
        project("eyeBlinkRight"),
    );
    let inside = |(x, y): (f32, f32)| {
        (14.0..SIZE as f32 - 14.0).contains(&x) && (14.0..SIZE as f32 - 14.0).contains(&y)
    };
    if !(inside(pm) && inside(pl) && inside(pr)) {
        return Err(format!(
            "the close-up misses mouth or eyes: {pm:?} {pl:?} {pr:?}"
        ));
    }
    let (mouth, left, right) = (changed_near(pm), changed_near(pl), changed_near(pr));
    for (name, img) in [("face_neutral", &neutral), ("face_moved", &moved)] {
        if let Ok(f) = std::fs::File::create(out_dir().join(format!("{name}.png"))) {
            let _ = output::write_png(std::io::BufWriter::new(f), SIZE, SIZE, img);
        }
    }
    let (all, _) = diff(&neutral, &moved);
    let detail = format!(
        "{face_vertices} face vertices; changed px: {all} in all, {mouth} at the mouth ({:.0}, {:.0}), {left} and {right} at the eyes ({:.0}, {:.0}), ({:.0}, {:.0})",
        pm.0, pm.1, pl.0, pl.1, pr.0, pr.1
    );
    if back != neutral {
        return Err(format!(
            "weights 0 after a face do not give the neutral picture: {detail}"
        ));
    }
    if mouth < 60 || left < 20 || right < 20 {
        return Err(detail);
    }
    Ok(detail)
}

/// GPU-skinned positions of the blended face = CPU blend then CPU dual-quaternion skinning,
/// with the head turned (the face moves with it).
fn face_skinning(ctx: &mut Ctx) -> CaseResult {
    let avatar = default_avatar()?;
    let s = &avatar.skeleton;
    let mut local = s.rest().to_vec();
    let head = s.find("head").ok_or("no head joint")?;
    local[head].rotation *= glam::Quat::from_rotation_y(0.5) * glam::Quat::from_rotation_x(0.2);
    let mut world = vec![Transform::IDENTITY; s.len()];
    s.local_to_world(&local, &mut world);
    let mut pal = vec![Transform::IDENTITY; s.len()];
    signrt::skeleton::skinning_palette(&world, &avatar.inverse_bind, &mut pal);
    let w = face_weights(&[
        ("jawOpen", 0.7),
        ("mouthSmileLeft", 1.0),
        ("eyeBlinkRight", 0.5),
    ]);
    let mut r = Renderer::new(ctx, &avatar.mesh).map_err(|e| e.to_string())?;
    r.set_face(&w);
    let n = avatar.mesh.vertex_count();
    let (mut gp, mut gn) = (vec![[0.0; 3]; n], vec![[0.0; 3]; n]);
    r.capture_skinned(ctx, &pal, &mut gp, &mut gn)
        .map_err(|e| e.to_string())?;
    r.delete(ctx);
    let mut blended = avatar.mesh.clone();
    let all: Vec<u16> = (0..n as u16).collect();
    signrt::face_shapes::blend_into(&avatar.mesh.face, &w, &all, &mut blended.positions);
    let (mut cp, mut cn) = (vec![[0.0; 3]; n], vec![[0.0; 3]; n]);
    skin_cpu_dq(&blended, &pal, &mut Vec::new(), &mut cp, &mut cn);
    let (mut max, mut moved) = (0.0f32, 0.0f32);
    for i in 0..n {
        let g = glam::Vec3::from(gp[i]);
        max = max.max(g.distance(glam::Vec3::from(cp[i])));
        moved = moved.max(
            glam::Vec3::from(blended.positions[i])
                .distance(glam::Vec3::from(avatar.mesh.positions[i])),
        );
    }
    let detail = format!(
        "{n} vertices; shapes move up to {:.1} mm; GPU vs CPU max {:.4} mm",
        moved * 1000.0,
        max * 1000.0
    );
    if moved < 0.005 {
        return Err(format!("the face hardly moved: {detail}"));
    }
    if max > POS_TOL_M {
        return Err(detail);
    }
    Ok(detail)
}

/// Pixel coordinates (`w`×`h`, y down) of model-space `p` under `vp`.
fn to_pixel(vp: glam::Mat4, p: glam::Vec3, w: u32, h: u32) -> (f32, f32) {
    let c = vp * p.extend(1.0);
    let (x, y) = (c.x / c.w, c.y / c.w);
    ((x * 0.5 + 0.5) * w as f32, (0.5 - y * 0.5) * h as f32)
}

/// A box of pixels: x0, y0, x1, y1 (inclusive).
type PixelBox = (i32, i32, i32, i32);

/// The box round the pixels of `vertices` skinned by `palette`, `margin` px wider each side.
fn skinned_box(
    mesh: &signrt::mesh::SkinnedMesh,
    palette: &[Transform],
    vertices: impl Iterator<Item = usize>,
    vp: glam::Mat4,
    (w, h): (u32, u32),
    margin: i32,
) -> PixelBox {
    let mut skinned = vec![[0.0f32; 3]; mesh.vertex_count()];
    skin_cpu_dq(mesh, palette, &mut Vec::new(), &mut skinned, &mut []);
    let mut b = (i32::MAX, i32::MAX, i32::MIN, i32::MIN);
    for v in vertices {
        let (x, y) = to_pixel(vp, glam::Vec3::from(skinned[v]), w, h);
        b = (
            b.0.min(x.floor() as i32),
            b.1.min(y.floor() as i32),
            b.2.max(x.ceil() as i32),
            b.3.max(y.ceil() as i32),
        );
    }
    (b.0 - margin, b.1 - margin, b.2 + margin, b.3 + margin)
}

/// `vertices` and every vertex of a triangle that has one of them: what a change of `vertices`
/// can repaint (a triangle's pixels interpolate all three of its corners).
fn with_triangles(mesh: &signrt::mesh::SkinnedMesh, vertices: &[usize]) -> Vec<usize> {
    let mut touched = vec![false; mesh.vertex_count()];
    for &v in vertices {
        touched[v] = true;
    }
    let mut out = touched.clone();
    for t in mesh.indices.chunks_exact(3) {
        if t.iter().any(|&v| touched[v as usize]) {
            for &v in t {
                out[v as usize] = true;
            }
        }
    }
    (0..out.len()).filter(|&v| out[v]).collect()
}

fn union(a: PixelBox, b: PixelBox) -> PixelBox {
    (a.0.min(b.0), a.1.min(b.1), a.2.max(b.2), a.3.max(b.3))
}

/// Pixels of `a` and `b` (`w` wide, RGBA) that differ (any channel), inside and outside `area`.
fn changed_in_and_out(a: &[u8], b: &[u8], w: u32, area: PixelBox) -> (usize, usize) {
    let (mut inside, mut outside) = (0, 0);
    for (i, (p, q)) in a.chunks_exact(4).zip(b.chunks_exact(4)).enumerate() {
        if p[..3] == q[..3] {
            continue;
        }
        let (x, y) = ((i as u32 % w) as i32, (i as u32 / w) as i32);
        if (area.0..=area.2).contains(&x) && (area.1..=area.3).contains(&y) {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    (inside, outside)
}

/// Issue 13 on screen. "你去吗？" (a yes/no question: brows up, head forward over the clause)
/// against "你去。" (the same signs, no non-manual), the real avatar, full body, front view, the
/// avatar's own clock fixed, at moments inside both signs once the onset ramp is over:
///
/// 1. question vs statement: pixels change inside the box round the head and neck (the vertices
///    skinned to them and the triangles they are in, under either pose: the neck's skin reaches
///    the collar), many of them, and not one pixel outside it: arms, hands and body are drawn
///    the same;
/// 2. the question's pose with the statement's face vs the question: the face alone changes,
///    only inside the box round the vertices of the face shapes whose weight differs (the brows,
///    and the eyes kept on the viewer) and their triangles, and enough pixels to see;
/// 3. the statement drawn twice is the same picture (what "no pixel outside" rests on).
///
/// The pictures are in `target/tmp/gpu/question_*.png`.
fn question_face(ctx: &mut Ctx) -> CaseResult {
    const SIZE: (u32, u32) = (360, 600);
    const CLOCK_S: f32 = 1.0;
    /// Box margin, px: antialiasing-free edges move by at most a pixel beyond a vertex.
    const MARGIN: i32 = 2;
    let (w, h) = SIZE;
    let bytes = include_bytes!("../../assets/default.sign");
    let archive = signrt::format::Archive::open(bytes).map_err(|e| e.to_string())?;
    let mut signer = signrt::signer::Signer::new(&archive).map_err(|e| e.to_string())?;
    let question = signer
        .plan_glossed("你去吗？", 1.0)
        .map_err(|e| e.to_string())?;
    let statement = signer
        .plan_glossed("你去。", 1.0)
        .map_err(|e| e.to_string())?;
    use signrt::nonmanual::NonManualKind;
    let kinds: Vec<NonManualKind> = question.plan.nonmanual.iter().map(|s| s.kind).collect();
    if !kinds.contains(&NonManualKind::BrowsUp) || !kinds.contains(&NonManualKind::HeadForward) {
        return Err(format!("the question's plan marks {kinds:?}"));
    }
    if !statement.plan.nonmanual.is_empty() {
        return Err(format!(
            "the statement's plan marks {:?}",
            statement.plan.nonmanual
        ));
    }
    if (question.plan.duration - statement.plan.duration).abs() > 1e-6 {
        return Err("the two plans' timings differ".into());
    }
    let mesh = signer.avatar.mesh.clone();
    let skel = &signer.avatar.skeleton;
    let head_joints: Vec<usize> = (0..skel.len())
        .filter(|&j| {
            let n = skel.name(j).to_ascii_lowercase();
            n.contains("head") || n.contains("neck")
        })
        .collect();
    if head_joints.is_empty() {
        return Err("no head or neck joint".into());
    }
    let on_head: Vec<usize> = (0..mesh.vertex_count())
        .filter(|&v| {
            (0..mesh.joints[v].len()).any(|k| {
                mesh.weights[v][k] > 0 && head_joints.contains(&(mesh.joints[v][k] as usize))
            })
        })
        .collect();
    let on_head_only = on_head.clone();
    let on_head = with_triangles(&mesh, &on_head);
    let cam = Camera::preset(View::Front);
    let vp = cam.view_proj(w as f32 / h as f32);
    let mut r = Renderer::new(ctx, &mesh).map_err(|e| e.to_string())?;
    let mut target = Offscreen::new(ctx, w, h, 1);
    let mut draw = |ctx: &mut Ctx, pal: &[Transform], face: &signrt::face::FaceWeights| {
        r.set_face(face);
        target.render(ctx, &mut r, pal, &cam, BG, None).to_vec()
    };
    let mut details = Vec::new();
    let mut failures = Vec::new();
    // Inside 你 (0–0.7 s) and 去 (0.73–1.43 s), after the 0.1–0.2 s onset.
    for t in [0.4f32, 1.1] {
        signer.set_clock(CLOCK_S);
        let (pal, face) = signer
            .frame(&statement.plan, t)
            .map_err(|e| e.to_string())?;
        let (pal_s, face_s) = (pal.to_vec(), *face);
        signer.set_clock(CLOCK_S);
        let (pal, face) = signer.frame(&question.plan, t).map_err(|e| e.to_string())?;
        let (pal_q, face_q) = (pal.to_vec(), *face);
        let moved_channels: Vec<usize> = (0..face_q.len())
            .filter(|&c| face_q[c] != face_s[c])
            .collect();
        let names: Vec<&str> = moved_channels
            .iter()
            .map(|&c| signrt::face::FACE_CHANNEL_NAMES[c])
            .collect();
        if !names.iter().any(|n| n.starts_with("brow")) {
            failures.push(format!(
                "t {t}: the question's face moves no brow: {names:?}"
            ));
            continue;
        }
        let img_s = draw(ctx, &pal_s, &face_s);
        let img_s2 = draw(ctx, &pal_s, &face_s);
        let img_q = draw(ctx, &pal_q, &face_q);
        let img_pose_only = draw(ctx, &pal_q, &face_s);
        for (name, img) in [
            ("statement", &img_s),
            ("question", &img_q),
            ("question_pose_statement_face", &img_pose_only),
        ] {
            let path = out_dir().join(format!("question_{name}_{t}s.png"));
            if let Ok(f) = std::fs::File::create(path) {
                let _ = output::write_png(std::io::BufWriter::new(f), w, h, img);
            }
        }
        if img_s != img_s2 {
            failures.push(format!("t {t}: the statement drawn twice differs"));
            continue;
        }
        // 1. Head and neck only: off them, every vertex is skinned to the same place (so the
        //    arms and hands inside the head box are the same too), and every pixel is the same.
        let skin = |pal: &[Transform]| {
            let mut p = vec![[0.0f32; 3]; mesh.vertex_count()];
            skin_cpu_dq(&mesh, pal, &mut Vec::new(), &mut p, &mut []);
            p
        };
        let (ps, pq) = (skin(&pal_s), skin(&pal_q));
        let mut is_head = vec![false; mesh.vertex_count()];
        for &v in &on_head_only {
            is_head[v] = true;
        }
        let body_moved = (0..mesh.vertex_count())
            .filter(|&v| !is_head[v])
            .map(|v| (glam::Vec3::from(ps[v]) - glam::Vec3::from(pq[v])).length())
            .fold(0.0f32, f32::max);
        if body_moved > 1e-6 {
            failures.push(format!(
                "t {t}: off the head and neck a vertex moved {body_moved} m"
            ));
        }
        let head_box = union(
            skinned_box(&mesh, &pal_s, on_head.iter().copied(), vp, SIZE, MARGIN),
            skinned_box(&mesh, &pal_q, on_head.iter().copied(), vp, SIZE, MARGIN),
        );
        let area = ((head_box.2 - head_box.0 + 1) * (head_box.3 - head_box.1 + 1)) as usize;
        let (inside, outside) = changed_in_and_out(&img_s, &img_q, w, head_box);
        // 2. The face alone, within the shapes that moved.
        let face_vertices: Vec<usize> = mesh
            .face
            .shapes
            .iter()
            .filter(|s| moved_channels.contains(&(s.channel as usize)))
            .flat_map(|s| s.vertices.iter().map(|&v| v as usize))
            .collect();
        let face_vertices = with_triangles(&mesh, &face_vertices);
        let face_box = skinned_box(&mesh, &pal_q, face_vertices.into_iter(), vp, SIZE, MARGIN);
        let (face_in, face_out) = changed_in_and_out(&img_pose_only, &img_q, w, face_box);
        details.push(format!(
            "t {t}: {inside} px changed in the head box {head_box:?} ({area} px), {outside} outside; \
             face alone ({}): {face_in} px in {face_box:?}, {face_out} outside",
            names.join(" ")
        ));
        if outside > 0 {
            failures.push(format!(
                "t {t}: {outside} px changed outside the head and neck"
            ));
        }
        if inside * 10 < area {
            failures.push(format!(
                "t {t}: only {inside} of {area} px of the head changed"
            ));
        }
        if face_out > 0 {
            failures.push(format!(
                "t {t}: the face shapes changed {face_out} px outside their box"
            ));
        }
        if face_in < 20 {
            failures.push(format!("t {t}: the brows changed only {face_in} px"));
        }
    }
    target.delete(ctx);
    r.delete(ctx);
    if failures.is_empty() {
        Ok(details.join("; "))
    } else {
        Err(format!("{}; {}", failures.join("; "), details.join("; ")))
    }
}

/// Issue 26 on screen. 爸爸 (b, a, b, a) with its mouthing against the same plan with mouthing
/// off, the real avatar, front view, the avatar's own clock fixed:
///
/// 1. inside each syllable's vowel the jaw is open and inside the second b the lips press with
///    the jaw nearer closed than in the a before it (the face's weights);
/// 2. at the vowels, mouthing vs off: the pose is the same, only mouth and jaw channels differ,
///    enough pixels change inside the box round the vertices of those shapes (and their
///    triangles), and not one outside it;
/// 3. the closure and the vowel before it are different pictures of the mouth.
///
/// The pictures are in `target/tmp/gpu/mouthing_*.png`.
fn mouthing_face(ctx: &mut Ctx) -> CaseResult {
    use signrt::mouthing::MouthingMode;
    const SIZE: (u32, u32) = (360, 600);
    const CLOCK_S: f32 = 1.0;
    const MARGIN: i32 = 2;
    let (w, h) = SIZE;
    let bytes = include_bytes!("../../assets/default.sign");
    let archive = signrt::format::Archive::open(bytes).map_err(|e| e.to_string())?;
    let mut signer = signrt::signer::Signer::new(&archive).map_err(|e| e.to_string())?;
    signer.text_options.mouthing = MouthingMode::Off;
    let off = signer
        .plan_glossed("爸爸", 1.0)
        .map_err(|e| e.to_string())?;
    signer.text_options.mouthing = MouthingMode::Full;
    let on = signer
        .plan_glossed("爸爸", 1.0)
        .map_err(|e| e.to_string())?;
    let said: Vec<&str> = on
        .plan
        .mouthing
        .syllables
        .iter()
        .map(|m| m.syllable.as_str())
        .collect();
    if said != ["ba", "ba"] || !off.plan.mouthing.is_empty() {
        return Err(format!(
            "爸爸 mouths {said:?}; off mouths {:?}",
            off.plan.mouthing.syllables
        ));
    }
    let syl = &on.plan.mouthing.syllables;
    // The vowel's middle: a follows b's first 0.36 of the syllable; the second b's middle.
    let vowel_times = [0, 1].map(|k| syl[k].start + 0.7 * syl[k].dur);
    let closure = syl[1].start + 0.18 * syl[1].dur;
    let mesh = signer.avatar.mesh.clone();
    let cam = Camera::preset(View::Front);
    let vp = cam.view_proj(w as f32 / h as f32);
    let mut r = Renderer::new(ctx, &mesh).map_err(|e| e.to_string())?;
    let mut target = Offscreen::new(ctx, w, h, 1);
    let mut draw = |ctx: &mut Ctx, pal: &[Transform], face: &signrt::face::FaceWeights| {
        r.set_face(face);
        target.render(ctx, &mut r, pal, &cam, BG, None).to_vec()
    };
    let ch = |n: &str| signrt::face::face_channel(n).expect("channel");
    let frame = |signer: &mut signrt::signer::Signer, plan: &signrt::plan::Plan, t: f32| {
        signer.set_clock(CLOCK_S);
        signer
            .frame(plan, t)
            .map(|(pal, face)| (pal.to_vec(), *face))
            .map_err(|e| e.to_string())
    };
    let (mut details, mut failures) = (Vec::new(), Vec::new());
    let mut vowel_pictures: Vec<(Vec<u8>, PixelBox)> = Vec::new();
    for t in vowel_times {
        let (pal_on, face_on) = frame(&mut signer, &on.plan, t)?;
        let (pal_off, face_off) = frame(&mut signer, &off.plan, t)?;
        if pal_on != pal_off {
            failures.push(format!("t {t}: mouthing moved a joint"));
        }
        let moved: Vec<usize> = (0..face_on.len())
            .filter(|&c| face_on[c] != face_off[c])
            .collect();
        let names: Vec<&str> = moved
            .iter()
            .map(|&c| signrt::face::FACE_CHANNEL_NAMES[c])
            .collect();
        if let Some(n) = names
            .iter()
            .find(|n| !n.starts_with("mouth") && !n.starts_with("jaw"))
        {
            failures.push(format!("t {t}: mouthing moved {n}"));
        }
        if face_on[ch("jawOpen")] < 0.4 {
            failures.push(format!(
                "t {t}: the a opens the jaw only {}",
                face_on[ch("jawOpen")]
            ));
        }
        let img_on = draw(ctx, &pal_on, &face_on);
        let img_off = draw(ctx, &pal_off, &face_off);
        for (name, img) in [("on", &img_on), ("off", &img_off)] {
            let path = out_dir().join(format!("mouthing_{name}_{t:.2}s.png"));
            if let Ok(f) = std::fs::File::create(path) {
                let _ = output::write_png(std::io::BufWriter::new(f), w, h, img);
            }
        }
        let vertices: Vec<usize> = mesh
            .face
            .shapes
            .iter()
            .filter(|s| moved.contains(&(s.channel as usize)))
            .flat_map(|s| s.vertices.iter().map(|&v| v as usize))
            .collect();
        let vertices = with_triangles(&mesh, &vertices);
        let mouth_box = skinned_box(&mesh, &pal_on, vertices.into_iter(), vp, SIZE, MARGIN);
        let (inside, outside) = changed_in_and_out(&img_off, &img_on, w, mouth_box);
        details.push(format!(
            "t {t:.2}: {inside} px changed in the mouth box {mouth_box:?}, {outside} outside ({})",
            names.join(" ")
        ));
        if outside > 0 {
            failures.push(format!("t {t}: {outside} px changed outside the mouth box"));
        }
        if inside < 40 {
            failures.push(format!("t {t}: only {inside} px of the mouth changed"));
        }
        vowel_pictures.push((img_on, mouth_box));
    }
    let (pal_b, face_b) = frame(&mut signer, &on.plan, closure)?;
    let face_a = frame(&mut signer, &on.plan, vowel_times[0])?.1;
    let (jaw_a, jaw_b) = (face_a[ch("jawOpen")], face_b[ch("jawOpen")]);
    if !(face_b[ch("mouthPressLeft")] > 0.3 && jaw_b < 0.5 * jaw_a) {
        failures.push(format!(
            "t {closure}: b presses the lips {} with the jaw at {jaw_b} (a: {jaw_a})",
            face_b[ch("mouthPressLeft")]
        ));
    }
    let img_b = draw(ctx, &pal_b, &face_b);
    if let Ok(f) = std::fs::File::create(out_dir().join(format!("mouthing_b_{closure:.2}s.png"))) {
        let _ = output::write_png(std::io::BufWriter::new(f), w, h, &img_b);
    }
    // The same pose with the vowel's face: the closure against the open mouth, face alone.
    let img_a = draw(ctx, &pal_b, &face_a);
    let (closed_vs_open, elsewhere) = changed_in_and_out(&img_a, &img_b, w, vowel_pictures[0].1);
    details.push(format!(
        "b vs a: {closed_vs_open} px of the mouth box differ, {elsewhere} outside"
    ));
    if closed_vs_open < 40 {
        failures.push("the closure looks like the vowel".into());
    }
    target.delete(ctx);
    r.delete(ctx);
    if failures.is_empty() {
        Ok(details.join("; "))
    } else {
        Err(format!("{}; {}", failures.join("; "), details.join("; ")))
    }
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("golden")
}

fn out_dir() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("gpu");
    let _ = std::fs::create_dir_all(&d);
    d
}

/// (pixels off, max channel difference)
fn diff(a: &[u8], b: &[u8]) -> (usize, u8) {
    let mut off = 0;
    let mut max = 0;
    for (p, q) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        let m = p
            .iter()
            .zip(q)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        max = max.max(m);
        if m > GOLDEN_CHANNEL_TOL {
            off += 1;
        }
    }
    (off, max)
}

/// What comparing a picture with its golden image gave.
enum Golden {
    /// Rewritten (`UPDATE_GOLDEN=1`).
    Updated(PathBuf),
    /// Within the tolerance: pixels off, largest channel difference.
    Matches(usize, u8),
}

/// Compares `img` (`w`×`h` RGBA) with `tests/golden/NAME.png`, or rewrites it when asked to
/// (`UPDATE_GOLDEN=1` exactly, never on CI) and `may_update`. A mismatch leaves the picture in
/// `target/tmp/gpu/NAME.actual.png` and is an error.
fn check_golden(
    name: &str,
    w: u32,
    h: u32,
    img: &[u8],
    may_update: bool,
) -> Result<Golden, String> {
    let path = golden_dir().join(format!("{name}.png"));
    if signrt::testkit::update_golden().map_err(|e| e.to_string())? && may_update {
        let f = std::fs::File::create(&path).map_err(|e| e.to_string())?;
        output::write_png(std::io::BufWriter::new(f), w, h, img).map_err(|e| e.to_string())?;
        return Ok(Golden::Updated(path));
    }
    let want = read_golden(name, w, h)?;
    let (off, max) = diff(img, &want);
    let total = (w * h) as usize;
    if off as f64 > GOLDEN_MAX_OFF * total as f64 {
        let actual = out_dir().join(format!("{name}.actual.png"));
        if let Ok(f) = std::fs::File::create(&actual) {
            let _ = output::write_png(std::io::BufWriter::new(f), w, h, img);
        }
        return Err(format!(
            "{name}: {off} of {total} pixels differ by > {GOLDEN_CHANNEL_TOL} (limit {:.1} %), \
             max Δ {max}; actual image in {}",
            GOLDEN_MAX_OFF * 100.0,
            actual.display()
        ));
    }
    Ok(Golden::Matches(off, max))
}

/// The pixels of `tests/golden/NAME.png`, which must be `w`×`h`.
fn read_golden(name: &str, w: u32, h: u32) -> Result<Vec<u8>, String> {
    let path = golden_dir().join(format!("{name}.png"));
    let bytes = std::fs::read(&path).map_err(|e| {
        format!(
            "{}: {e} (run with UPDATE_GOLDEN=1 to create it)",
            path.display()
        )
    })?;
    let (gw, gh, want) = output::read_png(&bytes).map_err(|e| e.to_string())?;
    if (gw, gh) != (w, h) {
        return Err(format!("{name}: golden is {gw}×{gh}, expected {w}×{h}"));
    }
    Ok(want)
}

fn passes(img: &[u8], want: &[u8], pixels: u32) -> bool {
    diff(img, want).0 as f64 <= GOLDEN_MAX_OFF * pixels as f64
}

fn golden(ctx: &mut Ctx, may_update: bool) -> CaseResult {
    const SIZE: u32 = 128;
    const NAME: &str = "box_man_3q_128";
    let img = box_man_frame(
        ctx,
        SIZE,
        &Camera::preset(View::ThreeQuarter),
        0.7,
        BG,
        Some("HELLO 123"),
    )?;
    let (off, max) = match check_golden(NAME, SIZE, SIZE, &img, may_update)? {
        Golden::Updated(path) => return Ok(format!("rewrote {}", path.display())),
        Golden::Matches(off, max) => (off, max),
    };
    // Negative control: a slightly different pose must not pass the same comparison.
    let other = box_man_frame(
        ctx,
        SIZE,
        &Camera::preset(View::ThreeQuarter),
        0.8,
        BG,
        Some("HELLO 123"),
    )?;
    let want = read_golden(NAME, SIZE, SIZE)?;
    if passes(&other, &want, SIZE * SIZE) {
        return Err("a pose 0.1 rad later also passes".into());
    }
    Ok(format!(
        "{off} of {} pixels differ by > {GOLDEN_CHANNEL_TOL}, max Δ {max}; a pose 0.1 rad later fails",
        SIZE * SIZE
    ))
}

/// The real avatar's golden images: (name, message, fraction of the plan's duration) of the
/// default dictionary, each in the front and the three-quarter view. Chosen to hold a sign at
/// the mouth (你好), a spelled letter (张 → ZH) and a sign with a face (高兴 smiles).
const AVATAR_POSES: [(&str, &str, f32); 3] = [
    ("nihao", "你好", 0.45),
    ("zhang", "张", 0.2),
    ("gaoxing", "高兴", 0.5),
];
const AVATAR_GOLDEN_SIZE: (u32, u32) = (144, 240);
/// The avatar's own clock (blinks, breathing) is set, so the pictures do not depend on timing.
const AVATAR_GOLDEN_CLOCK_S: f32 = 1.0;

/// The default dictionary's avatar at each of [`AVATAR_POSES`], front and three-quarter.
fn avatar_goldens(ctx: &mut Ctx, may_update: bool) -> CaseResult {
    let (w, h) = AVATAR_GOLDEN_SIZE;
    let bytes = include_bytes!("../../assets/default.sign");
    let archive = signrt::format::Archive::open(bytes).map_err(|e| e.to_string())?;
    let mut signer = signrt::signer::Signer::new(&archive).map_err(|e| e.to_string())?;
    let mut r = Renderer::new(ctx, &signer.avatar.mesh).map_err(|e| e.to_string())?;
    let mut target = Offscreen::new(ctx, w, h, 1);
    let mut pictures: Vec<(String, Vec<u8>)> = Vec::new();
    for (name, text, at) in AVATAR_POSES {
        let tp = signer.plan_glossed(text, 1.0).map_err(|e| e.to_string())?;
        signer.set_clock(AVATAR_GOLDEN_CLOCK_S);
        let (palette, face) = signer
            .frame(&tp.plan, tp.plan.duration * at)
            .map_err(|e| e.to_string())?;
        r.set_face(face);
        let palette = palette.to_vec();
        for (view, cam) in [("front", View::Front), ("3q", View::ThreeQuarter)] {
            let img = target
                .render(ctx, &mut r, &palette, &Camera::preset(cam), BG, None)
                .to_vec();
            pictures.push((format!("avatar_{name}_{view}_{w}x{h}"), img));
        }
    }
    target.delete(ctx);
    r.delete(ctx);
    let mut worst = (0usize, 0u8);
    let mut updated = 0;
    for (name, img) in &pictures {
        match check_golden(name, w, h, img, may_update)? {
            Golden::Updated(_) => updated += 1,
            Golden::Matches(off, max) => worst = (worst.0.max(off), worst.1.max(max)),
        }
    }
    if updated > 0 {
        return Ok(format!("rewrote {updated} avatar golden images"));
    }
    // Negative control: no picture passes for another pose's or view's golden, so the
    // tolerance tells these apart.
    for (name, img) in &pictures {
        for (other, _) in pictures.iter().filter(|(o, _)| o != name) {
            if passes(img, &read_golden(other, w, h)?, w * h) {
                return Err(format!("{name} also passes as {other}"));
            }
        }
    }
    Ok(format!(
        "{} pictures; at most {} of {} pixels differ by > {GOLDEN_CHANNEL_TOL}, max Δ {}; none passes as another",
        pictures.len(),
        worst.0,
        w * h,
        worst.1
    ))
}

fn mirror(ctx: &mut Ctx) -> CaseResult {
    const SIZE: u32 = 96;
    let cam = Camera::preset(View::ThreeQuarter);
    let a = box_man_frame(ctx, SIZE, &cam, 0.3, BG, None)?;
    let b = box_man_frame(ctx, SIZE, &cam.with_mirror(true), 0.3, BG, None)?;
    let s = SIZE as usize;
    let mut flipped = vec![0u8; a.len()];
    for y in 0..s {
        for x in 0..s {
            let (src, dst) = ((y * s + x) * 4, (y * s + (s - 1 - x)) * 4);
            flipped[dst..dst + 4].copy_from_slice(&a[src..src + 4]);
        }
    }
    let bg_px = a.chunks_exact(4).filter(|p| p[..3] == b[..3]).count();
    let (off, max) = diff(&flipped, &b);
    let detail = format!("{off} of {} pixels off, max Δ {max}", s * s);
    if a == b || bg_px == s * s {
        return Err("mirrored and plain pictures are identical".into());
    }
    if off as f64 > GOLDEN_MAX_OFF * (s * s) as f64 {
        return Err(detail);
    }
    Ok(detail)
}

fn cjk_subtitle(ctx: &mut Ctx) -> CaseResult {
    // 256 px high: 12.8 px text in a 19 px strip.
    const SIZE: u32 = 256;
    let cam = Camera::front();
    let blank = box_man_frame(ctx, SIZE, &cam, 0.0, BG, Some("    "))?;
    let han = box_man_frame(ctx, SIZE, &cam, 0.0, BG, Some("你好"))?;
    let other = box_man_frame(ctx, SIZE, &cam, 0.0, BG, Some("明天"))?;
    let unknown = box_man_frame(ctx, SIZE, &cam, 0.0, BG, Some("??"))?;
    // Pixels of the strip (the bottom 20 rows) that the text changed.
    let inked = |img: &[u8]| -> usize {
        let from = ((SIZE - 20) * SIZE * 4) as usize;
        img[from..]
            .chunks_exact(4)
            .zip(blank[from..].chunks_exact(4))
            .filter(|(p, q)| p[..3] != q[..3])
            .count()
    };
    let (h, o, u) = (inked(&han), inked(&other), inked(&unknown));
    let detail = format!("text pixels in the strip: 你好 {h}, 明天 {o}, ?? {u}");
    if h < 40 || o < 40 {
        return Err(detail);
    }
    if han == other || han == unknown {
        return Err(format!("different characters draw the same: {detail}"));
    }
    Ok(detail)
}

/// Issue 24 on screen: the strip under the real avatar at 480×800 (the phone's and the browser's
/// size) shows the message, with the word on the hands in the highlight colour.
///
/// 1. 你好，我明天去北京。 at a moment in 你好 and one in 北京: highlight pixels in the strip at
///    both, their centre further right in 北京, and white text pixels beside them (the rest of the
///    message is shown);
/// 2. a message too long for the strip, at its last word: the highlight is still on screen, near
///    the right (the line scrolled), and at its first word near the left.
///
/// The pictures are in `target/tmp/gpu/subtitle_*.png`.
fn marked_subtitle(ctx: &mut Ctx) -> CaseResult {
    const SIZE: (u32, u32) = (480, 800);
    let (w, h) = SIZE;
    let bytes = include_bytes!("../../assets/default.sign");
    let archive = signrt::format::Archive::open(bytes).map_err(|e| e.to_string())?;
    let mut signer = signrt::signer::Signer::new(&archive).map_err(|e| e.to_string())?;
    let mesh = signer.avatar.mesh.clone();
    let cam = Camera::preset(View::Front);
    let style = SubtitleStyle::default();
    let mut r = Renderer::new(ctx, &mesh).map_err(|e| e.to_string())?;
    let mut target = Offscreen::new(ctx, w, h, 1);
    // Pixels of the strip (the bottom 60 rows: 40 px text in a 60 px band): highlight (yellow)
    // and text (white), with the mean x of the highlight.
    let strip = |img: &[u8]| {
        let (mut hi, mut white, mut sum_x) = (0usize, 0usize, 0f64);
        for y in h - 60..h {
            for x in 0..w {
                let p = &img[((y * w + x) * 4) as usize..][..4];
                if p[0] > 200 && (150..235).contains(&p[1]) && p[2] < 90 {
                    hi += 1;
                    sum_x += x as f64;
                } else if p[0] > 200 && p[1] > 200 && p[2] > 200 {
                    white += 1;
                }
            }
        }
        (hi, white, if hi > 0 { sum_x / hi as f64 } else { -1.0 })
    };
    let mut shot = |ctx: &mut Ctx,
                    signer: &mut signrt::signer::Signer,
                    text: &str,
                    word: &str,
                    name: &str|
     -> Result<(usize, usize, f64, String), String> {
        let tp = signer.plan_glossed(text, 1.0).map_err(|e| e.to_string())?;
        let item = tp
            .plan
            .items
            .iter()
            .position(|it| text.get(it.src.clone()) == Some(word))
            .ok_or_else(|| format!("{word} is not an item of {text}"))?;
        let t = tp.plan.items[item].start + 0.5 * tp.plan.items[item].dur;
        let mut line = String::new();
        let mark = signrt::subtitle::subtitle_line_marked(&mut line, text, &tp, &signer.lexicon, t)
            .ok_or_else(|| format!("nothing marked at {t} ({word})"))?;
        if &line[mark.clone()] != word {
            return Err(format!("{line:?} marks {:?} during {word}", &line[mark]));
        }
        let (pal, face) = signer.frame(&tp.plan, t).map_err(|e| e.to_string())?;
        let pal = pal.to_vec();
        r.set_face(face);
        let img = target
            .render_marked(ctx, &mut r, &pal, &cam, BG, Some((&line, mark, &style)))
            .to_vec();
        if let Ok(f) = std::fs::File::create(out_dir().join(format!("subtitle_{name}.png"))) {
            let _ = output::write_png(std::io::BufWriter::new(f), w, h, &img);
        }
        let (hi, white, x) = strip(&img);
        Ok((hi, white, x, line))
    };
    let text = "你好，我明天去北京。";
    let (hi_a, white_a, x_a, line) = shot(ctx, &mut signer, text, "你好", "first")?;
    let (hi_b, white_b, x_b, _) = shot(ctx, &mut signer, text, "北京", "last")?;
    let mut details = vec![format!(
        "{line:?}: 你好 marked {hi_a} px at x {x_a:.0} with {white_a} px of text, 北京 {hi_b} px at x {x_b:.0} with {white_b}"
    )];
    let mut failures = Vec::new();
    if hi_a < 100 || hi_b < 100 || white_a < 300 || white_b < 300 {
        failures.push("too few marked or text pixels".to_string());
    }
    if x_b < x_a + 100.0 {
        failures.push("the mark did not move along the line".to_string());
    }
    let long = "我明天去北京看朋友，你想一起去吗？我们坐火车去，早上八点出发，晚上回家。";
    let (hi_s, _, x_s, line) = shot(ctx, &mut signer, long, "我", "long_first")?;
    let (hi_e, _, x_e, _) = shot(ctx, &mut signer, long, "回家", "long_last")?;
    details.push(format!(
        "{} characters: the first word marked {hi_s} px at x {x_s:.0}, the last {hi_e} px at x {x_e:.0}",
        line.chars().count()
    ));
    if hi_s < 50 || hi_e < 50 {
        failures.push("a word of the long message is not on screen".to_string());
    }
    if !(x_s < 0.3 * w as f64 && x_e > 0.5 * w as f64) {
        failures.push("the long line did not scroll to its end".to_string());
    }
    target.delete(ctx);
    r.delete(ctx);
    if failures.is_empty() {
        Ok(details.join("; "))
    } else {
        Err(format!("{}; {}", failures.join("; "), details.join("; ")))
    }
}

fn transparent(ctx: &mut Ctx) -> CaseResult {
    const SIZE: u32 = 64;
    let img = box_man_frame(ctx, SIZE, &Camera::front(), 0.0, [0.0; 4], None)?;
    let alpha = |x: u32, y: u32| img[((y * SIZE + x) * 4 + 3) as usize];
    let opaque = img.chunks_exact(4).filter(|p| p[3] == 255).count();
    let clear = img.chunks_exact(4).filter(|p| p[3] == 0).count();
    if alpha(0, 0) != 0 || alpha(SIZE / 2, SIZE / 2) != 255 {
        return Err(format!(
            "corner alpha {}, centre alpha {}",
            alpha(0, 0),
            alpha(SIZE / 2, SIZE / 2)
        ));
    }
    if opaque + clear != img.len() / 4 {
        return Err("some pixels are partly transparent without MSAA".into());
    }
    Ok(format!("{opaque} opaque, {clear} transparent pixels"))
}

fn export(ctx: &mut Ctx, frames: usize) -> CaseResult {
    const SIZE: u32 = 64;
    let (skel, mesh) = synth::box_man();
    let mut r = Renderer::new(ctx, &mesh).map_err(|e| e.to_string())?;
    let mut target = Offscreen::new(ctx, SIZE, SIZE, 1);
    let dir = out_dir().join("export");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let fps = (25, 1);
    let paths = [dir.join("clip.y4m"), dir.join("clip.gif"), dir.join("png")];
    let mut writers: Vec<Box<dyn FrameWriter>> = paths
        .iter()
        .map(|p| output::open(p, SIZE, SIZE, fps))
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    let cam = Camera::front();
    let mut first = Vec::new();
    let mut changed = 0;
    for i in 0..frames {
        let phase = i as f32 / frames as f32 * std::f32::consts::TAU;
        let pal = synth::palette(&skel, &synth::box_man_pose(&skel, phase));
        let img = target.render(ctx, &mut r, &pal, &cam, BG, None);
        if i == 0 {
            first = img.to_vec();
        } else if img != first.as_slice() {
            changed += 1;
        }
        for w in &mut writers {
            w.write_frame(img).map_err(|e| e.to_string())?;
        }
    }
    target.delete(ctx);
    r.delete(ctx);
    let counts: Vec<usize> = writers
        .into_iter()
        .map(|w| w.finish())
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    // Read back what is on disk.
    let y4m = std::fs::read(&paths[0]).map_err(|e| e.to_string())?;
    let (_, y4m_frames) = output::y4m_frames(&y4m).ok_or("y4m does not parse")?;
    let gif_bytes = std::fs::read(&paths[1]).map_err(|e| e.to_string())?;
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts
        .read_info(std::io::Cursor::new(gif_bytes))
        .map_err(|e| e.to_string())?;
    let mut gif_frames = 0;
    while dec.read_next_frame().map_err(|e| e.to_string())?.is_some() {
        gif_frames += 1;
    }
    let png_frames = std::fs::read_dir(&paths[2])
        .map_err(|e| e.to_string())?
        .filter(|e| {
            e.as_ref()
                .map(|e| e.path().extension().is_some_and(|x| x == "png"))
                .unwrap_or(false)
        })
        .count();
    let detail = format!(
        "writers {counts:?}; on disk y4m {y4m_frames}, gif {gif_frames}, png {png_frames}; {changed} frames differ from the first"
    );
    if counts.iter().any(|&c| c != frames)
        || y4m_frames != frames
        || gif_frames != frames
        || png_frames != frames
    {
        return Err(detail);
    }
    if changed < frames / 2 {
        return Err(format!("the animation hardly moves: {detail}"));
    }
    Ok(detail)
}

fn msaa(ctx: &mut Ctx, gles2: bool) -> CaseResult {
    const SIZE: u32 = 64;
    let (skel, mesh) = synth::box_man();
    let pal = synth::palette(&skel, &synth::box_man_pose(&skel, 0.7));
    let mut r = Renderer::new(ctx, &mesh).map_err(|e| e.to_string())?;
    let mut t = Offscreen::new(ctx, SIZE, SIZE, 4);
    let samples = t.samples();
    let img = t
        .render(ctx, &mut r, &pal, &Camera::front(), BG, None)
        .to_vec();
    t.delete(ctx);
    r.delete(ctx);
    let bg = [(BG[0] * 255.0).round() as u8, (BG[1] * 255.0).round() as u8];
    let covered = img
        .chunks_exact(4)
        .filter(|p| p[0].abs_diff(bg[0]) > 2 || p[1].abs_diff(bg[1]) > 2)
        .count();
    let resolve = ctx.info().features.resolve_attachments;
    let detail =
        format!("resolve offered: {resolve}, samples used {samples}, {covered} covered px");
    if covered < 200 {
        return Err(format!("nothing drawn: {detail}"));
    }
    if gles2 && samples != 1 {
        return Err(format!(
            "GLES 2 cannot resolve, expected fallback: {detail}"
        ));
    }
    if !gles2 && resolve && samples != 4 {
        return Err(detail);
    }
    Ok(detail)
}

fn allocation_free(ctx: &mut Ctx) -> CaseResult {
    let (skel, mesh) = synth::box_man();
    let pal = synth::palette(&skel, &synth::box_man_pose(&skel, 0.7));
    let mut r = Renderer::new(ctx, &mesh).map_err(|e| e.to_string())?;
    let t = Offscreen::new(ctx, 64, 64, 1);
    let cam = Camera::preset(View::ThreeQuarter);
    let style = SubtitleStyle::default();
    let vp: Viewport = t.viewport();
    // Warm up (driver-side lazy state).
    t.begin(ctx, BG);
    r.draw(ctx, &pal, &cam, vp);
    r.draw_subtitle(ctx, "WARM UP", vp, &style);
    ctx.end_render_pass();
    t.begin(ctx, BG);
    let before = signrt::alloc_stats::allocations();
    for _ in 0..10 {
        r.draw(ctx, &pal, &cam, vp);
        r.draw_subtitle(ctx, "HELLO WORLD", vp, &style);
    }
    let after = signrt::alloc_stats::allocations();
    ctx.end_render_pass();
    t.delete(ctx);
    r.delete(ctx);
    let _ = render::MAX_GPU_JOINTS;
    if after != before {
        return Err(format!("{} allocations in 10 draws", after - before));
    }
    Ok("0 allocations in 10 draw + subtitle calls".into())
}

/// The phone app's bench (the library's, profile `phone`) in this context: at the phone floor
/// (gles2) the MSAA loops fall back to one sample and say so; the GL strings and the loops'
/// figures are there. Few frames: what is measured, not how fast.
fn bench_phone_profile(ctx: &mut Ctx, gles2: bool) -> CaseResult {
    use signrt::bench::{measure, report, Profile};
    static DICT: &[u8] = include_bytes!("../../assets/default.sign");
    let archive: &'static signrt::format::Archive<'static> = Box::leak(Box::new(
        signrt::format::Archive::open(DICT).map_err(|e| e.to_string())?,
    ));
    let f = measure(ctx, archive, Profile::phone((96, 160), 3)).map_err(|e| e.to_string())?;
    let sizes: Vec<(u32, u32)> = f.sizes().iter().map(|s| (s.width, s.height)).collect();
    if sizes != [(480, 800), (96, 160)] {
        return Err(format!("sizes {sizes:?}"));
    }
    for size in f.sizes() {
        if size.runs.len() != 6 {
            return Err(format!(
                "{} loops at {}x{}",
                size.runs.len(),
                size.width,
                size.height
            ));
        }
        for t in &size.runs {
            if !(t.fps() > 0.0 && t.fps() <= 60.5) || t.frame_ms().len() != f.frames() {
                return Err(format!(
                    "{}: {} fps, {} frames",
                    t.run().key(),
                    t.fps(),
                    t.frame_ms().len()
                ));
            }
            let resolve = ctx.info().features.resolve_attachments;
            let want = if resolve { t.run().samples() } else { 1 };
            if t.samples() != want || (gles2 && t.samples() != 1) {
                return Err(format!(
                    "{}: {} samples (resolve {resolve})",
                    t.run().key(),
                    t.samples()
                ));
            }
        }
    }
    let renderer = f.gl_renderer().ok_or("no GL_RENDERER")?;
    if gles2 && !f.gl_version().starts_with("OpenGL ES 2") {
        return Err(format!("GL_VERSION {:?}", f.gl_version()));
    }
    let json = report(&f, true);
    if !json.contains("\"other_sizes\":[{\"width\":96,\"height\":160") {
        return Err(format!("JSON: {json}"));
    }
    Ok(format!(
        "{renderer}; {} ({}), {} bytes of JSON",
        f.gl_version(),
        f.reference().runs[1].samples(),
        json.len()
    ))
}
