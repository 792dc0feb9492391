//! Writes the testkit's demo archive with its demo lexicon (six clips: 大家 好 我 学习 and the
//! letters A, B) to a file, by default `assets/default.sign`: a placeholder default dictionary
//! for `signrt` until the real one is packed.
//!
//! `cargo run -p signrt --example make_demo_archive --features write [-- OUT]`

fn main() {
    let out = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/default.sign").to_string()
    });
    let (_, bytes) = signrt::testkit::demo_archive_with_lexicon();
    if let Err(e) = std::fs::write(&out, &bytes) {
        eprintln!("make_demo_archive: cannot write {out}: {e}");
        std::process::exit(1);
    }
    println!("wrote {out} ({} bytes)", bytes.len());
}
