//! The kiosk soak, short (the long one is docs/robustness.md's command, "Kiosk soak"): `signrt play
//! --simulate` reads hundreds of real messages (Tatoeba's Chinese sentences and English SMS from
//! `../shared/data/text`, or a fixed mix of messages when it is absent) from stdin through the
//! kiosk's queue, plans, poses, faces and subtitles every frame on a simulated clock, and
//! reports each message it starts and its memory. Every message is played, once, in order; none
//! fails; the heap beyond the opened signer (its clip cache, bounded by `CLIP_CACHE_BYTES`, and
//! the message playing) stays within `CORE_HEAP_BUDGET_BYTES`; nothing grows from the first half
//! of the run to the second.

use std::io::Write;
use std::process::{Command, Stdio};

use signrt::player::CLIP_CACHE_BYTES;
use signrt::CORE_HEAP_BUDGET_BYTES;

/// How much more heap the second half of a run may hold at a message's start than the first
/// half did: messages differ (a 900-character SMS spelled letter by letter holds a plan of about
/// 300 KB); a leak of a few hundred bytes a message would pass this after a thousand messages.
const SECOND_HALF_ALLOWANCE_BYTES: usize = 256 * 1024;

fn messages() -> Vec<String> {
    let shared = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/text");
    let column = |file: &str, skip: usize, col: usize, every: usize| -> Option<Vec<String>> {
        let text = std::fs::read_to_string(shared.join(file)).ok()?;
        Some(
            text.lines()
                .skip(skip)
                .step_by(every)
                .filter_map(|l| l.split('\t').nth(col))
                .map(|s| s.trim_start_matches('\u{feff}').to_string())
                .collect(),
        )
    };
    match (
        column("tatoeba-cmn-en.tsv", 0, 1, 97),
        column("sms-spam-collection-en.tsv", 1, 1, 29),
    ) {
        (Some(mut zh), Some(sms)) => {
            zh.extend(sms);
            zh
        }
        _ => {
            println!(
                "note: {} not found; a fixed mix of messages instead of Tatoeba and SMS",
                shared.display()
            );
            let fixed = [
                "你好，我明天去北京。",
                "张先生的电话是13812345678吗？",
                "Hello world, see you at 5!",
                "他不是老师。",
                "谁来了？",
            ];
            fixed
                .iter()
                .cycle()
                .take(400)
                .map(|s| s.to_string())
                .collect()
        }
    }
}

fn field(v: &serde_json::Value, name: &str) -> u64 {
    v[name].as_u64().unwrap_or_else(|| panic!("{name} in {v}"))
}

#[test]
fn every_message_is_played_in_order_and_memory_stays_flat() {
    let messages = messages();
    assert!(messages.len() >= 400, "{} messages", messages.len());
    let mut child = Command::new(env!("CARGO_BIN_EXE_signrt"))
        .args(["play", "--simulate", "--fps", "15"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run signrt");
    let mut stdin = child.stdin.take().unwrap();
    let input = messages.join("\n") + "\n\n   \n";
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap().expect("stdin written");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "signrt failed: {stderr}");
    let lines: Vec<serde_json::Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    let (done, started) = lines.split_last().expect("a report");
    println!("{done}");
    assert_eq!(done["done"], true);

    // Every message, once, in order (blank lines are no messages).
    let want: Vec<&str> = messages
        .iter()
        .map(|m| m.trim())
        .filter(|m| !m.is_empty())
        .collect();
    assert_eq!(field(done, "messages_in") as usize, want.len());
    assert_eq!(field(done, "messages_played") as usize, want.len());
    assert_eq!(field(done, "messages_failed"), 0, "{stderr}");
    let got: Vec<&str> = started
        .iter()
        .map(|m| m["text"].as_str().unwrap())
        .collect();
    assert_eq!(got, want, "played in order");
    assert!(started.windows(2).all(|w| {
        field(&w[1], "frames") > field(&w[0], "frames")
            && w[1]["clock_s"].as_f64() > w[0]["clock_s"].as_f64()
    }));

    // The heap beyond the opened signer: the clip cache (bounded) and the message playing.
    let baseline = field(done, "heap_baseline") as usize;
    let growth = field(done, "heap_live_max") as usize - baseline;
    let cache = field(done, "clip_cache_bytes") as usize;
    assert!(cache <= CLIP_CACHE_BYTES, "cache {cache} B");
    assert!(
        growth <= CORE_HEAP_BUDGET_BYTES,
        "heap grew {growth} B beyond the signer (budget {CORE_HEAP_BUDGET_BYTES} B, cache {cache} B)"
    );
    // Nothing accumulates: the second half of the run holds no more than the first held
    // (the cache fills within the first half), in heap and in resident memory.
    let half = started.len() / 2;
    let max_of = |s: &[serde_json::Value], f: &str| s.iter().map(|m| field(m, f)).max().unwrap();
    let (h1, h2) = (
        max_of(&started[..half], "heap_live"),
        max_of(&started[half..], "heap_live"),
    );
    assert!(
        h2 <= h1 + SECOND_HALF_ALLOWANCE_BYTES as u64,
        "heap at message starts: first half at most {h1} B, second half {h2} B"
    );
    if started[0]["rss_kib"].is_u64() {
        let (r1, r2) = (
            max_of(&started[..half], "rss_kib"),
            max_of(&started[half..], "rss_kib"),
        );
        assert!(
            r2 <= r1 + 1024,
            "resident: first half {r1} KiB, second {r2} KiB"
        );
    }
}
