//! From a message to the avatar's first pose, on the built-in dictionary (`assets/default.sign`), and the heap the
//! runtime core needs while it plans and plays every sentence of the Tatoeba Chinese column. Prints figures;
//! asserts nothing about time.
//!
//! `cargo bench -p signrt --bench sms`; `SIGNRT_BENCH_ARCHIVES=a.sign,b.sign cargo bench -p signrt --bench
//! sms` also measures those archives' open and first-pose times in the same run, after the built-in one (an
//! archive of another size, to compare ratios within one run).
//!
//! - **SMS → first pose, cold**: a 70-character Chinese message (real sentences from
//!   `../shared/data/text/tatoeba-cmn-en.tsv` joined and cut at 70 characters; a fixed message when the data is
//!   absent), with the archive and lexicon open (an app opens them once) but a new player, so every clip the plan
//!   needs is decoded: segmentation, planning, clip decoding and the first `pose_at`.
//! - **Plan alone**: the same messages planned again with the clips cached (segmentation and planning only).
//! - **Peak heap**: live heap above what was live before the archive was opened, over planning each sentence and
//!   sampling its whole plan at 30 fps; the archive bytes themselves are static (`include_bytes!`), not heap.

use std::hint::black_box;
use std::time::Instant;

use signrt::format::Archive;
use signrt::lexicon::Lexicon;
use signrt::plan::PlanOptions;
use signrt::player::Player;
use signrt::text::plan_text;

#[global_allocator]
static A: signrt::alloc_stats::Counting = signrt::alloc_stats::Counting;

static DICT: &[u8] = include_bytes!("../../assets/default.sign");

/// The SMS length the issue asks about: one UCS-2 SMS segment holds 70 characters.
const SMS_CHARS: usize = 70;

fn percentile(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[((v.len() - 1) as f64 * p).round() as usize]
}

/// Opening an archive and parsing its lexicon, the median of 21 runs (one is at the mercy of the
/// machine's noise), milliseconds.
fn open_median_ms(bytes: &[u8]) -> f64 {
    let mut times: Vec<f64> = (0..21)
        .map(|_| {
            let t = Instant::now();
            let a = Archive::open(bytes).expect("archive opens");
            black_box(Lexicon::parse(a.lexicon_bytes().expect("lexicon entry")).expect("lexicon"));
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    percentile(&mut times, 0.5)
}

/// Each message planned on a new player (every clip it needs decoded) to its first pose:
/// milliseconds each, and the clip decodes in all.
fn first_poses(archive: &Archive, lexicon: &Lexicon, messages: &[String]) -> (Vec<f64>, u64) {
    let opts = PlanOptions::default();
    let mut cold = Vec::new();
    let mut decodes = 0u64;
    for m in messages {
        let t = Instant::now();
        let mut player = Player::new(archive, None).expect("player");
        let tp = plan_text(&mut player, lexicon, archive, m, &opts).expect("plan");
        black_box(player.pose_at(&tp.plan, 0.0).expect("pose"));
        cold.push(t.elapsed().as_secs_f64() * 1e3);
        decodes += player.decode_count();
    }
    (cold, decodes)
}

fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data/text/tatoeba-cmn-en.tsv");
    let data = std::fs::read_to_string(&path).ok();
    let lines: Vec<&str> = match &data {
        Some(d) => d.lines().filter_map(|l| l.split('\t').nth(1)).collect(),
        None => {
            eprintln!(
                "note: {} not found; timing one fixed message and skipping the corpus heap figure",
                path.display()
            );
            Vec::new()
        }
    };

    // 70-character messages from consecutive sentences.
    let mut messages: Vec<String> = Vec::new();
    let mut cur = String::new();
    for l in &lines {
        for c in l.chars() {
            cur.push(c);
            if cur.chars().count() == SMS_CHARS {
                messages.push(std::mem::take(&mut cur));
            }
        }
        if messages.len() == 300 {
            break;
        }
    }
    if messages.is_empty() {
        let fixed = "你好，我明天去北京。今天天气很好，我们一起去学校吧？谢谢你的帮助，再见！";
        messages.push(fixed.chars().cycle().take(SMS_CHARS).collect());
    }

    let base = signrt::alloc_stats::live();
    let archive = Archive::open(DICT).expect("built-in dictionary opens");
    let lexicon = Lexicon::parse(archive.lexicon_bytes().expect("lexicon entry")).expect("lexicon");
    let open_ms = open_median_ms(DICT);
    let opts = PlanOptions::default();
    let (mut decoded, mut keys) = (0usize, 0usize);
    let t = Instant::now();
    for i in 0..archive.clips().len() {
        let c = archive.decode_clip(i).expect("clip decodes");
        decoded += c.heap_bytes();
        keys += c.key_frames().len();
    }
    let decode_us = t.elapsed().as_secs_f64() * 1e6 / archive.clips().len() as f64;
    println!(
        "built-in dictionary: {} bytes, {} clips, {} skeleton joints; open + lexicon parse {:.3} ms",
        DICT.len(),
        archive.clips().len(),
        archive.skeleton().len(),
        open_ms
    );
    println!(
        "decoded clips: {:.0} bytes and {:.1} keyframes each on average ({} bytes for all), {:.1} µs to decode one",
        decoded as f64 / archive.clips().len() as f64,
        keys as f64 / archive.clips().len() as f64,
        decoded,
        decode_us
    );

    // Cold: a new player per message.
    let (mut cold, decodes) = first_poses(&archive, &lexicon, &messages);
    // Warm: one player that has seen every message.
    let mut player = Player::new(&archive, None).expect("player");
    for m in &messages {
        plan_text(&mut player, &lexicon, &archive, m, &opts).expect("plan");
    }
    let mut warm = Vec::new();
    for _ in 0..5 {
        for m in &messages {
            let t = Instant::now();
            black_box(plan_text(&mut player, &lexicon, &archive, m, &opts).expect("plan"));
            warm.push(t.elapsed().as_secs_f64() * 1e3);
        }
    }
    println!(
        "{} messages of {SMS_CHARS} characters ({:.1} clip decodes each when cold)",
        messages.len(),
        decodes as f64 / messages.len() as f64
    );
    println!(
        "SMS -> first pose, cold clip cache: median {:.3} ms, p95 {:.3} ms, max {:.3} ms",
        percentile(&mut cold, 0.5),
        percentile(&mut cold, 0.95),
        percentile(&mut cold, 1.0)
    );
    println!(
        "plan alone (segment + plan, clips cached): median {:.3} ms, p95 {:.3} ms",
        percentile(&mut warm, 0.5),
        percentile(&mut warm, 0.95)
    );
    drop(player);

    // Other archives, in the same run: open and first pose.
    for path in std::env::var("SIGNRT_BENCH_ARCHIVES")
        .unwrap_or_default()
        .split(',')
        .filter(|p| !p.is_empty())
    {
        let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let other = Archive::open(&bytes).expect("archive opens");
        let lex = Lexicon::parse(other.lexicon_bytes().expect("lexicon entry")).expect("lexicon");
        let open = open_median_ms(&bytes);
        let (mut cold, _) = first_poses(&other, &lex, &messages);
        println!(
            "{path}: {} bytes, {} clips; open + lexicon parse {open:.3} ms; SMS -> first pose, cold: median {:.3} ms, p95 {:.3} ms",
            bytes.len(),
            other.clips().len(),
            percentile(&mut cold, 0.5),
            percentile(&mut cold, 0.95)
        );
    }

    if lines.is_empty() {
        return;
    }
    // The whole column, sentence by sentence, as a phone would play it: one player, its bounded cache.
    signrt::alloc_stats::reset_peak();
    let mut player = Player::new(&archive, None).expect("player");
    let (mut frames, mut seconds) = (0u64, 0f64);
    let t = Instant::now();
    for l in &lines {
        let tp = plan_text(&mut player, &lexicon, &archive, l, &opts).expect("plan");
        let n = (tp.plan.duration * 30.0).ceil() as u32;
        for f in 0..=n {
            black_box(player.pose_at(&tp.plan, f as f32 / 30.0).expect("pose"));
        }
        frames += n as u64 + 1;
        seconds += tp.plan.duration as f64;
    }
    let wall = t.elapsed().as_secs_f64();
    let peak = signrt::alloc_stats::peak() - base;
    println!(
        "whole Tatoeba column: {} sentences, {:.0} s of signing, {} frames at 30 fps, in {:.1} s",
        lines.len(),
        seconds,
        frames,
        wall
    );
    println!(
        "peak heap beyond the archive bytes: {} bytes ({:.2} MB; clip cache budget {} bytes, {} bytes cached at the end)",
        peak,
        peak as f64 / 1e6,
        signrt::player::CLIP_CACHE_BYTES,
        player.cached_bytes()
    );
}
