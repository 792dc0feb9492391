//! Pose sampling (`Player::pose_at`: the local pose, as playback and export use it) on the 53-joint
//! test rig (µs per frame), and planning time for a 20-item input; then the same sampling on the
//! built-in dictionary (53 joints) for a real sentence, in µs and, when valgrind is installed, in
//! instructions per frame counted by callgrind (the stable figure: the bench runs itself under
//! `valgrind --tool=callgrind` with collection switched on inside the function measured only), for
//! `Player::pose_at`, `Player::pose_live` (with the life layer: blinks and breathing, as playback
//! runs) and, apart, the archive rig's model-space step `Player::skin` (forward kinematics and
//! palette) that only callers wanting it pay for. The sentence is a question, so the non-manual
//! layer is at work too. Prints figures; asserts nothing about time.
//!
//! `cargo bench -p signrt --features write --bench pose`

use std::hint::black_box;
use std::time::Instant;

use signrt::format::Archive;
use signrt::plan::{plan, PlanInput, PlanOptions, SignKind};
use signrt::player::Player;

static DICT: &[u8] = include_bytes!("../../assets/default.sign");
const SENTENCE: &str = "你好，我明天去北京看朋友。我们一起吃饭，好吗？";
/// Frames the callgrind child samples.
const COUNTED_FRAMES: usize = 2000;
const CHILD_ENV: &str = "SIGNRT_POSE_CALLGRIND_CHILD";

/// What a frame of the callgrind child runs.
#[derive(Clone, Copy, PartialEq)]
enum Step {
    /// `pose_at`: sampling and the non-manual layer.
    PoseAt,
    /// `pose_live`: that and the life layer.
    PoseLive,
    /// `pose_at`, then `skin` (counted alone): the archive rig's FK and palette.
    Skin,
}

impl Step {
    const ALL: [Step; 3] = [Step::PoseAt, Step::PoseLive, Step::Skin];

    /// The function callgrind counts.
    fn function(self) -> &'static str {
        match self {
            Step::PoseAt => "pose_at",
            Step::PoseLive => "pose_live",
            Step::Skin => "skin",
        }
    }

    fn what(self) -> &'static str {
        match self {
            Step::PoseAt => "pose_at (sample + non-manual)",
            Step::PoseLive => "pose_live (sample + non-manual + life)",
            Step::Skin => "skin (FK + palette of the archive rig, after pose_at)",
        }
    }
}

/// The built-in dictionary, a planned sentence, every clip decoded: what the frame loop sees;
/// each frame runs `step`.
fn sample_default(frames: usize, step: Step) -> (usize, f32, f64) {
    let archive = Archive::open(DICT).expect("built-in dictionary");
    let lexicon = signrt::lexicon::Lexicon::parse(archive.lexicon_bytes().expect("lexicon"))
        .expect("lexicon parses");
    let mut player = Player::new(&archive, None).expect("player");
    let tp = signrt::text::plan_text(
        &mut player,
        &lexicon,
        &archive,
        SENTENCE,
        &PlanOptions::default(),
    )
    .expect("plan");
    player.prepare(&tp.plan).expect("prepare");
    let t0 = Instant::now();
    for f in 0..frames {
        let t = (f % 6000) as f32 / 6000.0 * tp.plan.duration;
        match step {
            Step::PoseLive => {
                let clock = f as f32 / 60.0;
                black_box(
                    player
                        .pose_live(&tp.plan, black_box(t), clock)
                        .expect("pose"),
                );
            }
            Step::PoseAt => {
                black_box(player.pose_at(&tp.plan, black_box(t)).expect("pose"));
            }
            Step::Skin => {
                black_box(player.pose_at(&tp.plan, black_box(t)).expect("pose"));
                black_box(player.skin());
            }
        }
    }
    let us = t0.elapsed().as_secs_f64() * 1e6 / frames as f64;
    (archive.skeleton().len(), tp.plan.duration, us)
}

/// Instructions per frame in `step`'s function from a callgrind run of this binary, or why there
/// is none.
fn callgrind_per_frame(step: Step) -> Result<f64, String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let function = step.function();
    let out = std::process::Command::new("valgrind")
        .args([
            "--tool=callgrind",
            "--callgrind-out-file=/dev/null",
            &format!("--toggle-collect=*Player*{function}*"),
        ])
        .arg(&exe)
        .env(CHILD_ENV, function)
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
    if let Some(function) = std::env::var_os(CHILD_ENV) {
        let step = Step::ALL
            .into_iter()
            .find(|s| function == s.function())
            .expect("a step's function name");
        sample_default(COUNTED_FRAMES, step);
        return;
    }
    let (skeleton, bytes) = signrt::testkit::demo_archive();
    let archive = Archive::open(&bytes).expect("demo archive");
    let c = |g: &str| archive.find_clip(g).expect("gloss");
    let words = ["大家", "好", "我", "学习"];
    let mut input = Vec::new();
    for i in 0..20 {
        let src = i * 3..i * 3 + 3;
        input.push(match i % 7 {
            3 => PlanInput::Pause {
                long: false,
                question: false,
                src,
            },
            5 => PlanInput::Spell {
                letters: vec![Some(c("A")), Some(c("B"))],
                src,
            },
            6 => PlanInput::Omit { src },
            _ => PlanInput::Sign {
                clip: c(words[i % 4]),
                src,
                kind: SignKind::Sign,
            },
        });
    }
    let opts = PlanOptions::default();

    // Cold: a fresh player decodes every clip while planning.
    let t0 = Instant::now();
    let mut player = Player::new(&archive, None).expect("player");
    let p = plan(&mut player, &input, &opts).expect("plan");
    let cold = t0.elapsed();
    let decoded_planning = player.decode_count();
    player.prepare(&p).expect("prepare");

    let runs = 2000;
    let t0 = Instant::now();
    for _ in 0..runs {
        black_box(plan(&mut player, black_box(&input), &opts).expect("plan"));
    }
    let warm = t0.elapsed() / runs;

    let frames = 200_000usize;
    let t0 = Instant::now();
    for f in 0..frames {
        let t = (f % 6000) as f32 / 6000.0 * p.duration;
        black_box(player.pose_at(&p, black_box(t)).expect("pose"));
    }
    let per_frame = t0.elapsed().as_secs_f64() * 1e6 / frames as f64;

    println!(
        "skeleton: {} joints; plan: {} inputs -> {} items, {:.2} s",
        skeleton.len(),
        input.len(),
        p.items.len(),
        p.duration
    );
    println!(
        "plan, cold cache ({} clips, {} decoded while planning): {:.1} µs",
        p.clips().len(),
        decoded_planning,
        cold.as_secs_f64() * 1e6
    );
    println!("plan, warm cache: {:.1} µs", warm.as_secs_f64() * 1e6);
    println!("pose_at (sample): {per_frame:.3} µs per frame");
    println!("cached clip bytes: {}", player.cached_bytes());

    let (joints, duration, us) = sample_default(200_000, Step::PoseAt);
    let (_, _, live_us) = sample_default(200_000, Step::PoseLive);
    let (_, _, skin_us) = sample_default(200_000, Step::Skin);
    println!(
        "built-in dictionary ({joints} joints), {:?} ({duration:.1} s): pose_at {us:.3} µs, \
         pose_live {live_us:.3} µs, pose_at + skin {skin_us:.3} µs per frame",
        SENTENCE
    );
    for step in Step::ALL {
        let what = step.what();
        match callgrind_per_frame(step) {
            Ok(n) => println!("callgrind: {n:.0} instructions per {what}, {COUNTED_FRAMES} frames"),
            Err(e) => println!("callgrind: skipped: {e}"),
        }
    }
}
