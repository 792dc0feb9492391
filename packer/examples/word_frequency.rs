//! Word frequencies in real everyday text, to choose the words of the starter dictionary (issue #5).
//!
//! Segments the Chinese column of a Tatoeba `cmn-en` export (English TAB Chinese TAB attribution) with
//! jieba (`cut`, no HMM: jieba's dictionary words only, as the packer's lexicon source does) and counts
//! the tokens. Tokens that are not all Han characters (punctuation, digits, Latin) are dropped; so are
//! the function words the signer does not sign (signpack's built-in list and `function_words` of the
//! lexicon file) and proper names (jieba tags `nr*`, `ns`, `nt`, `nz`: 汤姆, 波士顿 …).
//!
//! ```sh
//! cargo run --release -p signpack --example word_frequency -- \
//!     /work/shared/data/text/tatoeba-cmn-en.tsv assets/signs/lexicon.toml 600 > assets/signs/word-frequency.tsv
//! ```
//!
//! Output: a header line, then `rank TAB word TAB count TAB jieba-tag TAB cumulative share of the counted tokens`,
//! most frequent first, ties by word (so the list is reproducible).

use std::collections::HashMap;

use signpack::generate::load_lexicon_extras;
use signpack::lexicon_source::{JiebaSource, FUNCTION_WORDS_ZH};

/// jieba's tags for proper names: persons (nr, nrt, nrfg), places, organisations, other proper nouns.
fn is_proper_name(tag: &str) -> bool {
    tag.starts_with("nr") || matches!(tag, "ns" | "nt" | "nz")
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 2 {
        eprintln!("usage: word_frequency TATOEBA.tsv [LEXICON.toml] [TOP]");
        std::process::exit(2);
    }
    let text = std::fs::read_to_string(&args[1]).expect("read the Tatoeba file");
    let mut omit: Vec<String> = FUNCTION_WORDS_ZH.iter().map(|s| s.to_string()).collect();
    if let Some(lex) = args.get(2) {
        let x = load_lexicon_extras(std::path::Path::new(lex)).expect("read the lexicon file");
        omit.extend(x.function_words);
    }
    let top: usize = args
        .get(3)
        .map_or(600, |t| t.parse().expect("TOP is a number"));

    let src = JiebaSource::new();
    let jieba = src.jieba();
    let mut counts: HashMap<String, u64> = HashMap::new();
    let mut tags: HashMap<String, String> = HashMap::new();
    let mut total = 0u64;
    let mut lines = 0usize;
    for line in text.lines() {
        let Some(zh) = line.split('\t').nth(1) else {
            continue;
        };
        lines += 1;
        for t in jieba.tag(zh, false) {
            if !t.word.chars().all(signrt::lexicon::is_han) || omit.iter().any(|f| f == t.word) {
                continue;
            }
            if is_proper_name(t.tag) {
                continue;
            }
            total += 1;
            *counts.entry(t.word.to_string()).or_default() += 1;
            tags.entry(t.word.to_string())
                .or_insert_with(|| t.tag.to_string());
        }
    }
    let mut ranked: Vec<(String, u64)> = counts.into_iter().collect();
    ranked.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    eprintln!(
        "{lines} lines, {total} content tokens, {} distinct words",
        ranked.len()
    );
    println!("# rank\tword\tcount\ttag\tcumulative");
    let mut cum = 0u64;
    for (i, (w, n)) in ranked.iter().take(top).enumerate() {
        cum += n;
        println!(
            "{}\t{}\t{}\t{}\t{:.4}",
            i + 1,
            w,
            n,
            tags.get(w).map_or("", |t| t.as_str()),
            cum as f64 / total as f64
        );
    }
}
