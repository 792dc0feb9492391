//! The committed default archive (`assets/default.sign`, embedded in the `signrt` binary) is what
//! its sources build: rebuilt here from `assets/default.toml` and compared byte for byte.

use std::path::Path;

use signpack::build::{build_archive, BuildOptions};
use signpack::compress::CompressOptions;
use signpack::dictionary::Dictionary;

#[test]
fn default_archive_is_rebuilt_byte_identical_from_its_sources() {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let dict = Dictionary::load(&assets.join("default.toml")).unwrap();
    let options = BuildOptions {
        compress: CompressOptions::default(),
        progress: false,
        jobs: 0,
    };
    let (bytes, report) = build_archive(&dict, &options).unwrap();
    let committed = std::fs::read(assets.join("default.sign")).unwrap();
    assert!(
        bytes == committed,
        "assets/default.sign is stale: run `cargo run --release -p signpack -- build assets/default.toml -o assets/default.sign`"
    );
    // Every entry built, within the default tolerance, and the archive opens with lexicon and avatar.
    assert!(report.clips.len() >= 100);
    assert!(report.clips.iter().all(|c| c.max_error_m <= 0.001 * 1.0001));
    let a = signrt::format::Archive::open(&committed).unwrap();
    assert!(a.lexicon_bytes().is_some() && a.avatar_bytes().unwrap().is_some());
}
