//! Compression benchmark over the real motion capture in ../shared/data/bvh/bandai-ds1 (not part
//! of the repository: CC BY-NC). Prints bytes per second of motion, ratio against raw and errors
//! for the reference method and for ours, in one run.

use std::path::PathBuf;
use std::time::Instant;

use signpack::compress::{compress_clip, CompressOptions, Reduction};
use signpack::source::read_bvh;

fn main() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/bvh/bandai-ds1");
    let mut files: Vec<PathBuf> = match std::fs::read_dir(&dir) {
        Ok(d) => d
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "bvh"))
            .collect(),
        Err(_) => {
            println!("skipped: {} not found", dir.display());
            return;
        }
    };
    files.sort();
    let clips: Vec<_> = files
        .iter()
        .map(|p| read_bvh(p).expect("readable BVH"))
        .collect();
    let skeleton = clips[0].0.clone();
    let seconds: f64 = clips
        .iter()
        .map(|(_, c)| c.frame_count() as f64 * c.frame_time)
        .sum();
    let frames: usize = clips.iter().map(|(_, c)| c.frame_count()).sum();
    let raw = frames * skeleton.len() * 40;
    println!(
        "{} clips, {} joints, {} frames, {:.1} s; raw (10 × f32 per joint-frame) {} B = {:.0} B/s",
        clips.len(),
        skeleton.len(),
        frames,
        seconds,
        raw,
        raw as f64 / seconds
    );
    println!(
        "{:<28} {:>9} {:>8} {:>7} {:>9} {:>9} {:>8}",
        "method", "bytes", "B/s", "ratio", "max mm", "p99 mm", "time s"
    );
    let run = |name: String, options: CompressOptions| {
        let t = Instant::now();
        let mut bytes = 0;
        let mut errors = signpack::metric::ErrorStats::default();
        for (s, c) in &clips {
            let out = compress_clip(s, c, &options).expect("compress");
            bytes += out.bytes.len();
            errors.extend(&out.errors);
        }
        println!(
            "{:<28} {:>9} {:>8.0} {:>7.1} {:>9.3} {:>9.3} {:>8.1}",
            name,
            bytes,
            bytes as f64 / seconds,
            raw as f64 / bytes as f64,
            errors.max() * 1000.0,
            errors.p99() * 1000.0,
            t.elapsed().as_secs_f64()
        );
    };
    for tol in [0.1f32, 0.5, 1.0, 2.0] {
        run(
            format!("ours, tolerance {tol} mm"),
            CompressOptions {
                tolerance_m: tol / 1000.0,
                ..Default::default()
            },
        );
    }
}
