//! Pose sampling with forward kinematics and palette on the 53-joint test rig (µs per frame), and
//! planning time for a 20-item input. Prints figures; asserts nothing about time.
//!
//! `cargo bench -p signrt --features write --bench pose`

use std::hint::black_box;
use std::time::Instant;

use signrt::format::Archive;
use signrt::plan::{plan, PlanInput, PlanOptions, SignKind};
use signrt::player::Player;

fn main() {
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
        "plan, cold cache (decodes {} clips): {:.1} µs",
        p.clips().len(),
        cold.as_secs_f64() * 1e6
    );
    println!("plan, warm cache: {:.1} µs", warm.as_secs_f64() * 1e6);
    println!("pose_at (sample + FK + palette): {per_frame:.3} µs per frame");
    println!("cached clip bytes: {}", player.cached_bytes());
}
