//! An archive entry cannot make the reader allocate more than
//! [`MAX_ENTRY_EXPANSION`] × the bytes it occupies in the file + [`ENTRY_SLACK_BYTES`]
//! (`signrt::format`), measured with a counting allocator: on the real archives, on entries made
//! to be as bad as the format allows (deflate bombs, an index of the shortest records, clip
//! streams that claim the most key data), and on thousands of corrupted archives.
//!
//! One test function: the counting allocator sees every thread, so nothing may run beside it.

use std::io::{Cursor, Write};

use signrt::alloc_stats;
use signrt::codec::{decode_clip, DECODE_SLACK_BYTES, MAX_DECODE_EXPANSION};
use signrt::format::{
    Archive, ArchiveError, ENTRY_SLACK_BYTES, MAX_ENTRY_EXPANSION, MAX_INFLATED_BYTES,
};

#[global_allocator]
static A: alloc_stats::Counting = alloc_stats::Counting;

static DICT: &[u8] = include_bytes!("../../assets/default.sign");

/// Peak heap allocated while `f` runs, beyond what was live before.
fn peak_during<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let base = alloc_stats::live();
    alloc_stats::reset_peak();
    let r = f();
    (r, alloc_stats::peak().saturating_sub(base))
}

fn entry_bound(stored: usize) -> usize {
    MAX_ENTRY_EXPANSION * stored + ENTRY_SLACK_BYTES
}

/// (name, bytes in the file, deflated) of every entry.
fn stored(archive: &[u8]) -> Vec<(String, usize, bool)> {
    let mut z = zip::ZipArchive::new(Cursor::new(archive)).unwrap();
    (0..z.len())
        .map(|i| {
            let f = z.by_index_raw(i).unwrap();
            let deflated = f.compression() != zip::CompressionMethod::Stored;
            (
                f.name().unwrap().to_string(),
                f.compressed_size() as usize,
                deflated,
            )
        })
        .collect()
}

/// A zip of `entries` (name, bytes, deflate?), deflated whatever the ratio.
fn zip_of(entries: &[(&str, &[u8], bool)]) -> Vec<u8> {
    let mut z = zip::ZipWriter::new(Cursor::new(Vec::new()));
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let deflated = stored.compression_method(zip::CompressionMethod::Deflated);
    for (name, data, deflate) in entries {
        z.start_file(*name, if *deflate { deflated } else { stored })
            .unwrap();
        z.write_all(data).unwrap();
    }
    z.finish().unwrap().into_inner()
}

/// The entries of `archive` as (name, bytes, deflated).
fn entries_of(archive: &[u8]) -> Vec<(String, Vec<u8>, bool)> {
    use std::io::Read;
    let mut z = zip::ZipArchive::new(Cursor::new(archive)).unwrap();
    (0..z.len())
        .map(|i| {
            let mut f = z.by_index(i).unwrap();
            let mut data = Vec::new();
            f.read_to_end(&mut data).unwrap();
            let deflated = f.compression() != zip::CompressionMethod::Stored;
            (f.name().unwrap().to_string(), data, deflated)
        })
        .collect()
}

/// The largest share of its bound that one kind of read used.
struct Worst {
    what: &'static str,
    share: f64,
    at: (usize, usize),
}

impl Worst {
    fn new(what: &'static str) -> Worst {
        Worst {
            what,
            share: 0.0,
            at: (0, 0),
        }
    }

    fn see(&mut self, peak: usize, bound: usize) {
        let share = peak as f64 / bound as f64;
        if share > self.share {
            self.share = share;
            self.at = (peak, bound);
        }
    }
}

#[test]
fn no_entry_allocates_more_than_its_bound() {
    let demo = signrt::testkit::demo_archive_with_lexicon().1;
    let archives: Vec<&[u8]> = vec![DICT, &demo];
    let mut open_worst = Worst::new("open (every entry but clips and avatar)");
    let mut clip_worst = Worst::new("clip decode");
    let mut avatar_worst = Worst::new("avatar read + decode");

    // How much the real entries inflate, against MAX_INFLATION.
    {
        use std::io::Read;
        let mut z = zip::ZipArchive::new(Cursor::new(DICT)).unwrap();
        let mut ratios = Vec::new();
        for i in 0..z.len() {
            let mut f = z.by_index(i).unwrap();
            if f.compression() != zip::CompressionMethod::Stored {
                let mut v = Vec::new();
                f.read_to_end(&mut v).unwrap();
                ratios.push(format!(
                    "{} {:.2}",
                    f.name().unwrap(),
                    v.len() as f64 / f.compressed_size() as f64
                ));
            }
        }
        println!(
            "default archive, inflation of each deflated entry (limit {}): {}",
            signrt::format::MAX_INFLATION,
            ratios.join(", ")
        );
    }

    // Real archives: opening reads every entry but `clips` (read in place) and `avatar` (on
    // request); each clip and the avatar are read on their own.
    for bytes in &archives {
        let sizes = stored(bytes);
        let read: usize = sizes
            .iter()
            .filter(|e| e.0 != "clips" && e.0 != "avatar")
            .map(|e| e.1)
            .sum();
        let (a, peak) = peak_during(|| Archive::open(bytes).unwrap());
        assert!(peak <= entry_bound(read), "open: {peak} B for {read} B");
        open_worst.see(peak, entry_bound(read));
        let (_, lex_peak) = peak_during(|| {
            signrt::lexicon::Lexicon::parse(a.lexicon_bytes().unwrap()).unwrap();
        });
        assert_eq!(lex_peak, 0, "the lexicon is read in place");
        for i in 0..a.clips().len() {
            let n = a.clip_bytes(i).len();
            let (_, peak) = peak_during(|| a.decode_clip(i).unwrap());
            let bound = MAX_DECODE_EXPANSION * n + DECODE_SLACK_BYTES;
            assert!(peak <= bound, "clip {i}: {peak} B from {n} B");
            assert!(bound <= entry_bound(n));
            clip_worst.see(peak, bound);
        }
        if let Some(avatar) = sizes.iter().find(|e| e.0 == "avatar") {
            let (_, peak) = peak_during(|| {
                signrt::Avatar::decode(&a.avatar_bytes().unwrap().unwrap()).unwrap()
            });
            assert!(peak <= entry_bound(avatar.1), "avatar: {peak} B");
            avatar_worst.see(peak, entry_bound(avatar.1));
        }
    }

    // Deflate bombs: 64 MiB of zeros in each entry that may be deflated.
    let parts = entries_of(&demo);
    let zeros = vec![0u8; MAX_INFLATED_BYTES as usize];
    for bomb in ["skeleton", "index", "lexicon", "avatar", "anchors"] {
        let mut list: Vec<(&str, &[u8], bool)> = parts
            .iter()
            .filter(|e| e.0 != bomb)
            .map(|e| (e.0.as_str(), &e.1[..], e.2))
            .collect();
        list.push((bomb, &zeros, true));
        let zip = zip_of(&list);
        let bomb_stored = stored(&zip).iter().find(|e| e.0 == bomb).unwrap().1;
        let (r, peak) =
            peak_during(|| Archive::open(&zip).and_then(|a| a.avatar_bytes().map(|_| ())));
        assert!(
            matches!(r, Err(ArchiveError::Malformed { entry, .. }) if entry == bomb),
            "{bomb}: {:?}",
            r.err()
        );
        assert!(
            peak <= entry_bound(bomb_stored),
            "{bomb} bomb: {peak} B for {bomb_stored} B"
        );
    }

    // The index of the shortest records (12 bytes: empty gloss and part of speech, one frame,
    // no clip bytes), stored and deflated: the records become ClipInfos of 72 bytes.
    let n = 50_000u32;
    let mut index = n.to_le_bytes().to_vec();
    for _ in 0..n {
        index.extend_from_slice(&[0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0]);
    }
    let skeleton = parts.iter().find(|e| e.0 == "skeleton").unwrap();
    let header = parts.iter().find(|e| e.0 == "header").unwrap();
    for deflate in [false, true] {
        let zip = zip_of(&[
            ("header", &header.1, false),
            ("skeleton", &skeleton.1, true),
            ("index", &index, deflate),
            ("clips", &[], false),
        ]);
        let index_stored = stored(&zip).iter().find(|e| e.0 == "index").unwrap().1;
        let (r, peak) = peak_during(|| Archive::open(&zip).map(|a| a.clips().len()));
        if !deflate {
            assert_eq!(r.unwrap(), n as usize, "the stored index opens");
        }
        // Deflated, 600 KB of one repeated record shrink far more than 16 times: refused.
        let read = stored(&zip).iter().map(|e| e.1).sum::<usize>();
        assert!(
            peak <= entry_bound(read),
            "index: {peak} B for {index_stored} B"
        );
        open_worst.see(peak, entry_bound(read));
    }

    // Clip streams of garbage, and real streams corrupted, on the default skeleton.
    let a = Archive::open(DICT).unwrap();
    let skeleton = a.skeleton();
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    for round in 0..3000 {
        let stream: Vec<u8> = if round % 2 == 0 {
            let len = 2 * (1 + rnd() as usize % 2048);
            (0..len).map(|_| rnd() as u8).collect()
        } else {
            let i = rnd() as usize % a.clips().len();
            let mut b = a.clip_bytes(i).to_vec();
            let k = rnd() as usize % b.len();
            b[k] ^= 1 << (rnd() % 8);
            b
        };
        let n = stream.len();
        let (_, peak) = peak_during(|| decode_clip(&stream, skeleton));
        let bound = MAX_DECODE_EXPANSION * n + DECODE_SLACK_BYTES;
        assert!(peak <= bound, "round {round}: {peak} B from {n} B");
        clip_worst.see(peak, bound);
    }

    // Corrupted archives, through the fuzz target's body (open, every clip, lexicon, avatar):
    // whatever they say, at most the bound of the whole file.
    let seeds: Vec<Vec<u8>> = archives
        .iter()
        .map(|b| signrt::fuzz::encode_entries(b).unwrap())
        .collect();
    let mut opened = 0;
    for round in 0..400 {
        let mut e = seeds[round % seeds.len()].clone();
        for _ in 0..1 + rnd() % 8 {
            let k = rnd() as usize % e.len();
            match rnd() % 4 {
                0 => e[k] ^= 1 << (rnd() % 8),
                1 => e[k] = 0xFF,
                2 => e.truncate(k.max(1)),
                _ => {
                    let end = (k + 1 + rnd() as usize % 64).min(e.len());
                    let copy = e[k..end].to_vec();
                    e.splice(k..k, copy);
                }
            }
        }
        let zip = signrt::fuzz::entries_to_zip(&e);
        opened += Archive::open(&zip).is_ok() as usize;
        let (_, peak) = peak_during(|| signrt::fuzz::archive(&zip));
        assert!(
            peak <= entry_bound(zip.len()),
            "round {round}: {peak} B from a {}-byte archive",
            zip.len()
        );
    }
    assert!(opened > 0, "some corrupted archives still open");

    for w in [open_worst, clip_worst, avatar_worst] {
        println!(
            "{}: at most {:.0} % of its bound ({} of {} B)",
            w.what,
            w.share * 100.0,
            w.at.0,
            w.at.1
        );
    }
}
