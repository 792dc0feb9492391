//! The face blend on the CPU (`render::face_blend`, what `Renderer::set_face` runs): the
//! default avatar's 52 shapes, a face that changes every frame (jaw, smile, brows, a blink: four
//! to six shapes at once), in µs per frame (the median, with warm caches and with the caches
//! flushed between frames as drawing a frame does) and, when valgrind is installed, in
//! instructions per frame counted by callgrind inside `FaceBlend::update` only (the stable
//! figure). Prints figures; asserts nothing about time.
//!
//! Mouthing (issue 26) is measured against that test face in the same run: the faces of a
//! sentence as the player gives them at 60 frames a second (its signs' faces, grammar, blinks),
//! with `--mouthing off` and `full`, median µs and callgrind instructions per frame each, and
//! their ratios to the test face's.
//!
//! `cargo bench -p signrt --bench face`

use std::hint::black_box;
use std::time::Instant;

use signrt::face::{face_channel, FaceWeights, NEUTRAL_FACE};
use signrt::format::Archive;
use signrt::render::batch;
use signrt::render::face_blend::FaceBlend;

static DICT: &[u8] = include_bytes!("../../assets/default.sign");
const COUNTED_FRAMES: usize = 2000;
const CHILD_ENV: &str = "SIGNRT_FACE_CALLGRIND_CHILD";

fn blends() -> Vec<FaceBlend> {
    let archive = Archive::open(DICT).expect("built-in dictionary");
    let bytes = archive
        .avatar_bytes()
        .expect("avatar entry")
        .expect("an avatar");
    let avatar = signrt::Avatar::decode(&bytes).expect("avatar decodes");
    let mut batches = batch::split(&avatar.mesh, signrt::render::MAX_GPU_JOINTS).expect("batches");
    batches
        .iter_mut()
        .filter_map(|b| {
            let n = batch::face_first(b, &avatar.mesh.face);
            FaceBlend::new(&b.mesh, n)
        })
        .collect()
}

/// The same test face as `signrt bench`.
fn face_at(t: f32) -> FaceWeights {
    let mut w = NEUTRAL_FACE;
    let ch = |n: &str| face_channel(n).expect("channel");
    let s = (t * 3.0).sin() * 0.5 + 0.5;
    w[ch("jawOpen")] = 0.4 * s;
    w[ch("mouthSmileLeft")] = 0.3 * (1.0 - s);
    w[ch("mouthSmileRight")] = 0.3 * (1.0 - s);
    w[ch("browInnerUp")] = 0.5 * s;
    let blink = if t % 3.0 < 0.15 { 1.0 } else { 0.0 };
    w[ch("eyeBlinkLeft")] = blink;
    w[ch("eyeBlinkRight")] = blink;
    w
}

/// The sentence whose faces are blended in the mouthing figures.
const SENTENCE: &str = "我明天去北京看朋友，你想一起去吗？";

/// Which faces a run blends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Faces {
    /// The synthetic test face of `signrt bench` ([`face_at`]).
    Test,
    /// [`SENTENCE`] played with this mouthing, at 60 frames a second.
    Sentence(signrt::mouthing::MouthingMode),
}

impl Faces {
    fn name(self) -> &'static str {
        match self {
            Faces::Test => "test",
            Faces::Sentence(m) => m.name(),
        }
    }

    fn from_name(s: &str) -> Faces {
        signrt::mouthing::MouthingMode::from_name(s).map_or(Faces::Test, Faces::Sentence)
    }

    /// `frames` faces, looping over the sentence if it is shorter.
    fn frames(self, frames: usize) -> Vec<FaceWeights> {
        match self {
            Faces::Test => (0..frames).map(|f| face_at(f as f32 / 60.0)).collect(),
            Faces::Sentence(mouthing) => {
                let archive = Archive::open(DICT).expect("built-in dictionary");
                let mut signer = signrt::signer::Signer::new(&archive).expect("signer");
                signer.text_options.mouthing = mouthing;
                let tp = signer.plan_glossed(SENTENCE, 1.0).expect("plans");
                let d = tp.plan.duration;
                (0..frames)
                    .map(|f| {
                        let t = (f as f32 / 60.0) % d;
                        signer.advance_clock(1.0 / 60.0);
                        *signer.frame(&tp.plan, t).expect("frame").1
                    })
                    .collect()
            }
        }
    }
}

/// Bytes written between two frames in the cold-cache figure: more than this machine's L2, as
/// the rasteriser's colour and depth buffers at 480x800 (3 MB) are between two frames of
/// `signrt bench`.
const EVICT_BYTES: usize = 8 << 20;

/// µs per frame of the blend alone, the median over `frames` (a shared machine preempts some
/// frames: the mean would be its load's); `cold`: with the caches flushed between frames by
/// writing [`EVICT_BYTES`] (not timed), as drawing a frame does in `signrt bench`.
fn run(faces: Faces, frames: usize, cold: bool) -> f64 {
    let mut b = blends();
    let faces = faces.frames(frames);
    let mut evict = vec![0u8; if cold { EVICT_BYTES } else { 0 }];
    let mut us = Vec::with_capacity(frames);
    for w in &faces {
        for (k, x) in evict.iter_mut().enumerate().step_by(64) {
            *x = x.wrapping_add(k as u8 | 1);
        }
        black_box(&mut evict);
        let t0 = Instant::now();
        for x in &mut b {
            black_box(x.update(black_box(w)));
        }
        us.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    us.sort_by(f64::total_cmp);
    us.get(frames / 2).copied().unwrap_or(0.0)
}

fn callgrind_per_frame(faces: Faces) -> Result<f64, String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let out = std::process::Command::new("valgrind")
        .args([
            "--tool=callgrind",
            "--callgrind-out-file=/dev/null",
            "--toggle-collect=*FaceBlend*update*",
        ])
        .arg(&exe)
        .env(CHILD_ENV, faces.name())
        .output()
        .map_err(|e| format!("valgrind not runnable ({e}); install it for this figure"))?;
    let err = String::from_utf8_lossy(&out.stderr);
    let collected = err
        .lines()
        .find_map(|l| l.split("Collected :").nth(1))
        .and_then(|n| n.trim().parse::<f64>().ok())
        .ok_or_else(|| format!("no 'Collected' line from callgrind: {}", err.trim()))?;
    Ok(collected / COUNTED_FRAMES as f64)
}

fn main() {
    if let Some(faces) = std::env::var_os(CHILD_ENV) {
        run(
            Faces::from_name(&faces.to_string_lossy()),
            COUNTED_FRAMES,
            false,
        );
        return;
    }
    let vertices: usize = blends().iter().map(FaceBlend::count).sum();
    run(Faces::Test, 200, false);
    let us = run(Faces::Test, 3000, false);
    let cold = run(Faces::Test, 1000, true);
    println!(
        "face blend: {vertices} vertices moved by 52 shapes; {us:.2} us per changed frame (median), \
         {cold:.2} us with cold caches"
    );
    use signrt::mouthing::MouthingMode;
    let (off, full) = (
        Faces::Sentence(MouthingMode::Off),
        Faces::Sentence(MouthingMode::Full),
    );
    let (us_off, us_full) = (run(off, 3000, false), run(full, 3000, false));
    println!(
        "face blend, {SENTENCE} at 60 fps: mouthing off {us_off:.2} us, full {us_full:.2} us per \
         frame (median); full / test face {:.2}, full / off {:.2}",
        us_full / us,
        us_full / us_off.max(1e-9)
    );
    let counted: Vec<Result<f64, String>> = [Faces::Test, off, full]
        .into_iter()
        .map(callgrind_per_frame)
        .collect();
    match (&counted[0], &counted[1], &counted[2]) {
        (Ok(test), Ok(off), Ok(full)) => {
            println!("face blend (callgrind): {test:.0} instructions per changed frame");
            println!(
                "face blend (callgrind), the sentence: mouthing off {off:.0}, full {full:.0} \
                 instructions per frame; full / test face {:.2}",
                full / test
            );
        }
        (Err(e), _, _) | (_, Err(e), _) | (_, _, Err(e)) => {
            println!("face blend (callgrind): skipped: {e}")
        }
    }
}
