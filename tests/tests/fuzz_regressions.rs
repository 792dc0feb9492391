//! The fuzz targets' bodies (`signrt::fuzz`, `signpack::fuzz`) as ordinary tests: every input the
//! fuzzer kept (`tests/fuzz-regressions/<target>/`: crashes found by `.ci/run`'s short runs and
//! by the campaigns, each fixed) and every seed of the corpora (`signrt_tests::fuzz_seeds`) is
//! replayed through the target's body, the very function the fuzzer runs. A fixed bug stays
//! fixed; a target that breaks on real data is caught without nightly or cargo-fuzz.

use std::path::{Path, PathBuf};

use signrt_tests::fuzz_seeds::{body, seeds, TARGETS};

/// Runs `f` on `bytes`, turning a panic into the message.
fn replay(f: fn(&[u8]), bytes: &[u8]) -> Result<(), String> {
    std::panic::catch_unwind(|| f(bytes)).map_err(|p| {
        p.downcast_ref::<String>()
            .cloned()
            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "panic".into())
    })
}

fn kept_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz-regressions")
}

#[test]
fn every_kept_fuzz_input_passes() {
    let mut failures = Vec::new();
    let mut replayed = 0;
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(kept_dir())
        .expect("tests/fuzz-regressions exists")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    for dir in dirs {
        let target = dir.file_name().unwrap().to_string_lossy().into_owned();
        let f = body(&target).unwrap_or_else(|| {
            panic!("tests/fuzz-regressions/{target}: no fuzz target of that name ({TARGETS:?})")
        });
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_file())
            .collect();
        files.sort();
        for file in files {
            let bytes = std::fs::read(&file).unwrap();
            replayed += 1;
            if let Err(e) = replay(f, &bytes) {
                failures.push(format!("{}: {e}", file.display()));
            }
        }
    }
    println!("{replayed} kept fuzz inputs replayed");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_seed_passes() {
    let mut failures = Vec::new();
    let all = seeds();
    for t in TARGETS {
        let f = body(t).expect("a target");
        let mine: Vec<_> = all.iter().filter(|s| s.target == t).collect();
        for s in &mine {
            if let Err(e) = replay(f, &s.bytes) {
                failures.push(format!("{t}/{}: {e}", s.name));
            }
        }
        // The repository's own assets seed every target but the real-data ones.
        if !["bvh", "pose"].contains(&t) {
            assert!(!mine.is_empty(), "{t} has no seeds");
        }
        println!("{t}: {} seeds replayed", mine.len());
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
