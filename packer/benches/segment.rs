//! Segmentation throughput, load time and dictionary memory: signrt's lexicon vs jieba-rs (`cut`, no HMM), on the
//! Chinese column of tatoeba. Prints figures; asserts nothing about time.
//!
//! `cargo bench -p signpack --bench segment`

use std::hint::black_box;
use std::time::{Duration, Instant};

use signpack::lexicon_source::JiebaSource;
use signrt::lexicon::{Lexicon, Segment};

#[global_allocator]
static A: signrt::alloc_stats::Counting = signrt::alloc_stats::Counting;

/// Run `f` over all lines until at least `min` has passed; MB/s.
fn throughput(lines: &[&str], bytes: usize, min: Duration, mut f: impl FnMut(&str)) -> f64 {
    let t = Instant::now();
    let mut reps = 0;
    while reps == 0 || t.elapsed() < min {
        for l in lines {
            f(l);
        }
        reps += 1;
    }
    (bytes * reps) as f64 / t.elapsed().as_secs_f64() / 1e6
}

fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data/text/tatoeba-cmn-en.tsv");
    let Ok(data) = std::fs::read_to_string(&path) else {
        eprintln!("skipped: {} not found", path.display());
        return;
    };
    let lines: Vec<&str> = data.lines().filter_map(|l| l.split('\t').nth(1)).collect();
    let text_bytes: usize = lines.iter().map(|l| l.len()).sum();
    println!(
        "text: {} lines, {:.2} MB (tatoeba Chinese column)",
        lines.len(),
        text_bytes as f64 / 1e6
    );

    // Our lexicon: the top 5,000 jieba words (by frequency) that jieba cuts from tatoeba, plus the pinyin table.
    let src = JiebaSource::new();
    let words = src.words_in(lines.iter().copied(), 5000);
    let bytes = src.builder(&words, 0).build().expect("lexicon builds");
    drop(src);

    // Load: the entry bytes as read from the archive, then parse (checks everything).
    let before = signrt::alloc_stats::live();
    let t = Instant::now();
    let n = 50;
    for _ in 0..n {
        let owned = black_box(bytes.clone());
        black_box(Lexicon::parse(&owned).expect("parses").len());
    }
    let our_load = t.elapsed().as_secs_f64() * 1e3 / n as f64;
    let owned = bytes.clone();
    let lex = Lexicon::parse(&owned).expect("parses");
    let our_heap = signrt::alloc_stats::live() - before + std::mem::size_of::<Lexicon>();
    println!(
        "signrt lexicon: {} words + {} function words/synonyms, {} trie nodes, {} pinyin chars, {} t2s pairs: {} bytes",
        words.len(),
        lex.len() - words.len(),
        lex.trie_nodes(),
        lex.pinyin_chars(),
        lex.t2s_pairs(),
        bytes.len()
    );

    let before = signrt::alloc_stats::live();
    let t = Instant::now();
    let jieba = jieba_rs::Jieba::new();
    let jieba_load = t.elapsed().as_secs_f64() * 1e3;
    let jieba_heap = signrt::alloc_stats::live() - before;

    // Rounds alternate between the three so that load from other processes hits all of them alike; the best
    // round of each is reported (the least disturbed one).
    let min = Duration::from_millis(400);
    let mut out: Vec<Segment> = Vec::with_capacity(1024);
    let (mut ours, mut fmm, mut jb) = (0f64, 0f64, 0f64);
    for _ in 0..5 {
        ours = ours.max(throughput(&lines, text_bytes, min, |l| {
            out.clear();
            black_box(lex.segment(l, &mut out).ok());
        }));
        fmm = fmm.max(throughput(&lines, text_bytes, min, |l| {
            out.clear();
            black_box(lex.segment_fmm(l, &mut out).ok());
        }));
        jb = jb.max(throughput(&lines, text_bytes, min, |l| {
            black_box(jieba.cut(l, false).len());
        }));
    }

    // One 100 KB message.
    let mut long = String::new();
    for l in &lines {
        if long.len() > 100_000 {
            break;
        }
        long.push_str(l);
    }
    let t = Instant::now();
    out.clear();
    lex.segment(&long, &mut out).expect("segments");
    let long_ms = t.elapsed().as_secs_f64() * 1e3;
    let long_segments = out.len();

    // Agreement with jieba: share of jieba's token boundaries we also cut at.
    let (mut agree, mut all) = (0usize, 0usize);
    for l in &lines {
        out.clear();
        lex.segment(l, &mut out).ok();
        let ours: std::collections::HashSet<usize> = out.iter().map(|s| s.src.end).collect();
        for tok in jieba.cut(l, false) {
            all += 1;
            agree += ours.contains(&tok.byte_end) as usize;
        }
    }

    println!();
    println!(
        "{:<28} {:>10} {:>12} {:>14}",
        "", "MB/s", "load ms", "heap bytes"
    );
    println!(
        "{:<28} {:>10.1} {:>12.3} {:>14}",
        "signrt segment (scored)", ours, our_load, our_heap
    );
    println!(
        "{:<28} {:>10.1} {:>12} {:>14}",
        "signrt segment_fmm", fmm, "", ""
    );
    println!(
        "{:<28} {:>10.1} {:>12.1} {:>14}",
        "jieba-rs cut(hmm=false)", jb, jieba_load, jieba_heap
    );
    println!();
    println!(
        "segmentation {:.2}x jieba's throughput; load {:.0}x faster, {:.0}x less memory than jieba",
        ours / jb,
        jieba_load / our_load,
        jieba_heap as f64 / our_heap as f64
    );
    println!(
        "{} KB message: {:.2} ms ({} segments)",
        long.len() / 1000,
        long_ms,
        long_segments
    );
    println!(
        "boundary agreement with jieba: {:.1}% of {} jieba tokens",
        100.0 * agree as f64 / all as f64,
        all
    );
}
