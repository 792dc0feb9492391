//! Writes the fuzz targets' seed corpora (`signrt_tests::fuzz_seeds`) into a folder:
//!
//! ```sh
//! cargo run --release -p signrt-tests --example fuzz_seeds -- fuzz/seeds
//! ```
//!
//! makes `fuzz/seeds/<target>/<name>` for every target (the folder is emptied first) and prints
//! how many seeds each got.

use std::path::PathBuf;

use signrt_tests::fuzz_seeds::{seeds, TARGETS};

fn main() {
    let root = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../fuzz/seeds")));
    for t in TARGETS {
        let _ = std::fs::remove_dir_all(root.join(t));
        std::fs::create_dir_all(root.join(t)).expect("seed folder");
    }
    let all = seeds();
    for t in TARGETS {
        let mine: Vec<_> = all.iter().filter(|s| s.target == t).collect();
        for s in &mine {
            std::fs::write(root.join(t).join(&s.name), &s.bytes).expect("seed file");
        }
        let bytes: usize = mine.iter().map(|s| s.bytes.len()).sum();
        println!("{t}: {} seeds, {bytes} bytes", mine.len());
    }
}
