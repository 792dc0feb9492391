//! Compression benchmark over the real motion capture in ../shared/data/bvh/bandai-ds1 (not part
//! of the repository: CC BY-NC). Prints bytes per second of motion, ratio against raw and errors
//! for the reference method and for ours, in one run.

use std::path::PathBuf;
use std::time::Instant;

use signpack::compress::{compress_clip, CompressOptions};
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
    for drop in [0.0, 0.5, 0.75, 0.9] {
        reference(&clips, drop, seconds, raw);
    }
    for tol in [0.1f32, 0.5, 1.0, 2.0] {
        run(
            format!("ours, tolerance {tol} mm"),
            CompressOptions {
                tolerance_m: tol / 1000.0,
                ..Default::default()
            },
        );
    }
    // The whole archive file at the default tolerance: skeleton, index, lexicon and zip directory included.
    let dict = signpack::dictionary::Dictionary::load(&dir).expect("dictionary");
    let options = signpack::build::BuildOptions {
        compress: CompressOptions::default(),
        progress: false,
        jobs: 0,
    };
    let (bytes, report) = signpack::build::build_archive(&dict, &options).expect("build");
    let clip_bytes: usize = report.clips.iter().map(|c| c.bytes).sum();
    println!(
        "whole archive at 1 mm: {} B = {:.0} B/s, {:.1}:1 against raw ({} B clips, {} B skeleton/index/lexicon/zip)",
        bytes.len(), bytes.len() as f64 / seconds, raw as f64 / bytes.len() as f64, clip_bytes, bytes.len() - clip_bytes
    );
}

/// The reference method: drop frames by weight Q_i, store the kept frames' channel values as f32,
/// deflate each clip (as its zip did); rebuild dropped frames by SLERP from the unquantised keys.
fn reference(
    clips: &[(signrt::Skeleton, signpack::source::SourceClip)],
    drop: f64,
    seconds: f64,
    raw: usize,
) {
    use std::io::Write;
    let t = Instant::now();
    let mut bytes = 0;
    let mut errors = signpack::metric::ErrorStats::default();
    for (s, c) in clips {
        let kept = signpack::reduce::weight_drop(&c.rotation_dofs, drop);
        let n = s.len();
        let mut data = Vec::new();
        for f in (0..c.frame_count()).filter(|&f| kept[f]) {
            data.extend_from_slice(&(f as u16).to_le_bytes());
            for v in &c.rotation_dofs[f] {
                data.extend_from_slice(&(*v as f32).to_le_bytes());
            }
            // The root's and hips' positions move; the other joints' position channels repeat their offsets.
            for (j, t) in c.translations[f].iter().enumerate().take(2) {
                if c.translation_channels[j] {
                    for x in t.to_array() {
                        data.extend_from_slice(&(x as f32).to_le_bytes());
                    }
                }
            }
        }
        let mut z = flate2::write::DeflateEncoder::new(Vec::new(), flate2::Compression::best());
        z.write_all(&data).expect("deflate");
        bytes += z.finish().expect("deflate").len();
        let mut local = vec![signrt::Transform::IDENTITY; n * c.frame_count()];
        for f in 0..c.frame_count() {
            c.local_pose(f, &mut local[f * n..(f + 1) * n]);
        }
        let keys: Vec<usize> = (0..c.frame_count()).filter(|&f| kept[f]).collect();
        let world = signpack::metric::source_world(s, c);
        let e = signpack::metric::clip_errors(
            s,
            &world,
            c.frame_count(),
            |f, out: &mut [signrt::Transform]| {
                let k = keys.partition_point(|&k| k <= f).max(1) - 1;
                if keys[k] == f || k + 1 >= keys.len() {
                    out[..n].copy_from_slice(&local[keys[k] * n..(keys[k] + 1) * n]);
                } else {
                    signpack::reduce::reconstruct(&local, n, keys[k], keys[k + 1], f, out);
                }
            },
        );
        errors.extend(&e);
    }
    println!(
        "{:<28} {:>9} {:>8.0} {:>7.1} {:>9.3} {:>9.3} {:>8.1}",
        format!("reference Q_i, drop {:.0} %", drop * 100.0),
        bytes,
        bytes as f64 / seconds,
        raw as f64 / bytes as f64,
        errors.max() * 1000.0,
        errors.p99() * 1000.0,
        t.elapsed().as_secs_f64()
    );
}
