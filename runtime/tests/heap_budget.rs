//! The runtime core stays within [`signrt::CORE_HEAP_BUDGET_BYTES`] of heap beyond the archive bytes while it
//! opens the built-in dictionary and plans and plays real messages one after another (a counting global
//! allocator, per test binary, hence its own file).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use signrt::format::Archive;
use signrt::lexicon::Lexicon;
use signrt::plan::PlanOptions;
use signrt::player::Player;
use signrt::text::plan_text;

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(n: usize) {
    let now = LIVE.fetch_add(n, Relaxed) + n;
    PEAK.fetch_max(now, Relaxed);
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        grew(l.size());
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE.fetch_sub(l.size(), Relaxed);
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        grew(l.size());
        unsafe { System.alloc_zeroed(l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        if new >= l.size() {
            grew(new - l.size());
        } else {
            LIVE.fetch_sub(l.size() - new, Relaxed);
        }
        unsafe { System.realloc(p, l, new) }
    }
}

#[global_allocator]
static A: Counting = Counting;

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

    let base = LIVE.load(Relaxed);
    PEAK.store(base, Relaxed);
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
    let peak = PEAK.load(Relaxed) - base;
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
