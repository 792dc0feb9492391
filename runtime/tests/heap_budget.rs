//! The runtime core stays within [`signrt::CORE_HEAP_BUDGET_BYTES`] of heap beyond the archive bytes while it
//! opens the built-in dictionary and plans and plays real messages one after another (a counting global
//! allocator, per test binary, hence its own file).

use signrt::format::Archive;
use signrt::lexicon::Lexicon;
use signrt::plan::PlanOptions;
use signrt::player::Player;
use signrt::text::plan_text;

#[global_allocator]
static A: signrt::alloc_stats::Counting = signrt::alloc_stats::Counting;

static DICT: &[u8] = include_bytes!("../../assets/default.sign");

#[test]
fn planning_and_playing_messages_stays_within_the_heap_budget() {
    // Real text when the shared data is there (every 7th Tatoeba sentence, to keep the test short; the sms
    // bench runs the whole column), else a fixed mix that still exercises signs, spelling, digits and pauses.
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data/text/tatoeba-cmn-en.tsv");
    let (data, corpus) = match std::fs::read_to_string(&path) {
        Ok(d) => (d, true),
        Err(_) => {
            eprintln!(
                "note: {} not found; using fixed messages instead of Tatoeba (the cache will not fill)",
                path.display()
            );
            let fixed = "x\t你好，我明天去北京。\nx\t张先生的电话是13812345678吗？\nx\tHello world, 2026!\n";
            (fixed.repeat(300), false)
        }
    };
    let lines: Vec<String> = data
        .lines()
        .filter_map(|l| l.split('\t').nth(1))
        .step_by(if corpus { 7 } else { 1 })
        .map(str::to_owned)
        .collect();
    assert!(lines.len() >= 100);

    let base = signrt::alloc_stats::live();
    signrt::alloc_stats::reset_peak();
    let archive = Archive::open(DICT).unwrap();
    let lexicon = Lexicon::parse(archive.lexicon_bytes().unwrap()).unwrap();
    let mut player = Player::new(&archive, None).unwrap();
    let opts = PlanOptions::default();
    let mut frames = 0usize;
    for l in &lines {
        let tp = plan_text(&mut player, &lexicon, &archive, l, &opts).unwrap();
        let n = (tp.plan.duration * 10.0).ceil() as usize;
        for f in 0..=n {
            player.pose_at(&tp.plan, f as f32 / 10.0).unwrap();
        }
        frames += n + 1;
    }
    let peak = signrt::alloc_stats::peak() - base;
    eprintln!(
        "{} messages, {frames} frames: peak heap {peak} bytes beyond the archive (budget {})",
        lines.len(),
        signrt::CORE_HEAP_BUDGET_BYTES
    );
    if corpus {
        assert!(
            player.cached_bytes() > signrt::player::CLIP_CACHE_BYTES / 2,
            "the cache filled up, so the budget was really exercised"
        );
    }
    assert!(
        peak <= signrt::CORE_HEAP_BUDGET_BYTES,
        "peak heap {peak} bytes > budget {}",
        signrt::CORE_HEAP_BUDGET_BYTES
    );
}
