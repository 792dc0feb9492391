//! The fuzz targets by name, and their seed corpora, made at run time from the repository's
//! assets and the real data in `../shared/data` (which may not be copied into the repository).
//! `cargo run --release -p signrt-tests --example fuzz_seeds -- fuzz/seeds` writes them for the
//! fuzzer; `tests/fuzz_regressions.rs` replays them, and every kept crash input, through the
//! targets' bodies. Seeds are small enough for the fuzzer's `-max_len` (long real files are cut
//! down to a few frames, whole but short). Missing shared data is said (`skipped: …`) and left out.

use std::path::{Path, PathBuf};

use signpack::dictionary::{Dictionary, Entry};
use signrt::format::{Archive, ArchiveWriter, ClipRecord};
use signrt::lexicon::{Letter, LexiconBuilder};

/// Every fuzz target, as `fuzz/fuzz_targets/<name>.rs` names it.
pub const TARGETS: [&str; 8] = [
    "archive",
    "entries",
    "text",
    "bvh",
    "pose",
    "description",
    "dictionary",
    "draft",
];

/// The body of fuzz target `name` (`None` for a name that is no target).
pub fn body(name: &str) -> Option<fn(&[u8])> {
    Some(match name {
        "archive" => signrt::fuzz::archive,
        "entries" => signrt::fuzz::entries,
        "text" => signrt::fuzz::text,
        "bvh" => signpack::fuzz::bvh,
        "pose" => signpack::fuzz::pose,
        "description" => signpack::fuzz::description,
        "dictionary" => signpack::fuzz::dictionary,
        "draft" => signpack::fuzz::draft,
        _ => return None,
    })
}

/// One seed: its target, a file name, its bytes.
pub struct Seed {
    pub target: &'static str,
    pub name: String,
    pub bytes: Vec<u8>,
}

struct Seeds {
    seeds: Vec<Seed>,
}

impl Seeds {
    fn put(&mut self, target: &'static str, name: &str, bytes: &[u8]) {
        self.seeds.push(Seed {
            target,
            name: name.to_string(),
            bytes: bytes.to_vec(),
        });
    }
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn shared(rel: &str) -> Option<PathBuf> {
    let p = repo().join("../shared/data").join(rel);
    if p.exists() {
        Some(p)
    } else {
        println!("skipped: {} not found", p.display());
        None
    }
}

/// Every target's seeds.
pub fn seeds() -> Vec<Seed> {
    let mut s = Seeds { seeds: Vec::new() };
    archives(&mut s);
    texts(&mut s);
    bvh(&mut s);
    pose(&mut s);
    descriptions(&mut s);
    dictionaries(&mut s);
    drafts(&mut s);
    s.seeds
}

/// An archive of the default archive's clips `picks`, with a lexicon of their glosses and,
/// optionally, the synthetic box-man avatar.
fn mini_archive(a: &Archive, picks: &[usize], avatar: bool) -> Vec<u8> {
    let mut w = ArchiveWriter::new(a.skeleton().clone());
    let mut lex = LexiconBuilder::new();
    for (k, &i) in picks.iter().enumerate() {
        let info = &a.clips()[i];
        w.clips.push(ClipRecord {
            gloss: info.gloss.clone(),
            part_of_speech: info.part_of_speech.clone(),
            frame_count: info.frame_count,
            span: info.span,
            data: a.clip_bytes(i).to_vec(),
        });
        match signpack::lexicon_build::letter_of(&info.gloss) {
            Some(l) => {
                lex.letter(l, k as u32);
            }
            None => {
                lex.word(&info.gloss, k as u32, 100 + k as u64, Some("n"));
            }
        }
        for c in info.gloss.chars() {
            if let Some(p) = signpack::lexicon_source::plain_pinyin(c) {
                lex.pinyin(c, &p);
            }
        }
    }
    if let Some(first) = w
        .clips
        .iter()
        .find(|c| signpack::lexicon_build::letter_of(&c.gloss).is_none())
    {
        lex.synonym("同义", &first.gloss.clone(), Some(5));
    }
    lex.function_word("的", 1000).function_word("the", 1000);
    lex.letter(Letter::A, 0);
    for (t, s) in [('們', '们'), ('謝', '谢'), ('張', '张')] {
        lex.traditional(t, s).pinyin(s, "x");
    }
    if avatar {
        // Review verdicts (lexicon v2) and notes (archive v4) ride with the avatar seeds.
        use signrt::lexicon::Verdict;
        for (k, v) in [Some(Verdict::Right), Some(Verdict::Wrong), None]
            .iter()
            .enumerate()
        {
            if k < picks.len() {
                lex.sign_verdict(k as u32, *v);
            }
        }
        let notes: Vec<(String, String)> = picks
            .iter()
            .map(|&i| (format!("描述 {i}"), "seed".to_string()))
            .collect();
        w.notes = Some(signrt::format::encode_notes(&notes));
    }
    w.lexicon = Some(lex.build().expect("seed lexicon"));
    if avatar {
        let (skeleton, mut mesh) = signrt::render::synth::box_man();
        // Two face shapes (avatar v2): a blink-like and a jaw-like offset on a few vertices.
        use signrt::face_shapes::{FaceShape, FaceShapes};
        mesh.face = FaceShapes {
            shapes: [(8u8, 0.002f32), (24, -0.01)]
                .iter()
                .map(|&(channel, d)| FaceShape {
                    channel,
                    vertices: (0..mesh.vertex_count() as u16).step_by(7).collect(),
                    offsets: (0..mesh.vertex_count())
                        .step_by(7)
                        .map(|_| [0.0, d, 0.0])
                        .collect(),
                })
                .collect(),
        };
        let mut world = vec![signrt::Transform::IDENTITY; skeleton.len()];
        skeleton.rest_world(&mut world);
        let inverse_bind = world.iter().map(signrt::Transform::inverse).collect();
        w.avatar = Some(
            signrt::Avatar {
                skeleton,
                inverse_bind,
                mesh,
            }
            .encode(),
        );
    }
    w.to_bytes().expect("seed archive")
}

fn archives(s: &mut Seeds) {
    let default = signrt::fuzz::DEFAULT_ARCHIVE;
    let a = Archive::open(default).expect("the default archive");
    let find = |g: &str| a.find_clip(g).unwrap_or(0);
    let mut made: Vec<(String, Vec<u8>)> = vec![("default.sign".into(), default.to_vec())];
    let sets: [(&str, Vec<usize>, bool); 4] = [
        ("one.sign", vec![find("你好")], false),
        (
            "letters.sign",
            vec![find("A"), find("ZH"), find("3")],
            false,
        ),
        (
            "face.sign",
            vec![find("高兴"), find("同意"), find("惊讶")],
            true,
        ),
        (
            "words.sign",
            (0..a.clips().len()).step_by(73).collect(),
            true,
        ),
    ];
    for (name, picks, avatar) in sets {
        made.push((name.into(), mini_archive(&a, &picks, avatar)));
    }
    made.push((
        "demo.sign".into(),
        signrt::testkit::demo_archive_with_lexicon().1,
    ));
    if let Some(dir) = shared("bvh/bandai-ds1") {
        // Two real motion captures (22 joints, no fingers), packed as `signpack build` packs them.
        let entries = ["dataset-1_bow_normal_001", "dataset-1_bye_childish_001"]
            .map(|g| Entry::recorded(g, dir.join(format!("{g}.bvh")), false))
            .to_vec();
        let dict = Dictionary {
            entries,
            avatar: None,
            synonyms: Vec::new(),
            function_words: Vec::new(),
            review_path: None,
            reviews: Default::default(),
            recording_notes: Vec::new(),
        };
        let options = signpack::build::BuildOptions {
            compress: Default::default(),
            progress: false,
            jobs: 0,
        };
        let (bytes, _) = signpack::build::build_archive(&dict, &options).expect("bandai archive");
        made.push(("bandai.sign".into(), bytes));
    }
    for (name, bytes) in &made {
        s.put("archive", name, bytes);
        let e = signrt::fuzz::encode_entries(bytes).expect("a zip");
        s.put("entries", name, &e);
    }
}

fn texts(s: &mut Seeds) {
    // One speed byte (75: speed 1.0, see signrt::fuzz::text), then the message.
    let put = |s: &mut Seeds, name: String, text: &str| {
        let mut b = vec![75u8];
        b.extend_from_slice(text.as_bytes());
        s.put("text", &name, &b);
    };
    let fixed = [
        "你好，我明天去北京。",
        "你去不去？",
        "他不是老师，我没有钱。",
        "是。对，我去。",
        "谁来了？多少钱？",
        "張先生的電話是13812345678嗎？",
        "Hello, AB ab 2026! ＡＢＣ",
        "😀👍🏽\u{200b}\t零宽",
        "……！？。，",
        " ",
    ];
    for (i, t) in fixed.iter().enumerate() {
        put(s, format!("fixed-{i}"), t);
    }
    put(s, "budget".into(), &"大家好，张AB 😀".repeat(600));
    if let Some(p) = shared("text/tatoeba-cmn-en.tsv") {
        let data = std::fs::read_to_string(p).expect("tatoeba");
        for (i, line) in data.lines().enumerate().step_by(97) {
            let mut cols = line.split('\t');
            let (en, zh) = (cols.next().unwrap_or(""), cols.next().unwrap_or(""));
            put(s, format!("tatoeba-{i}-zh"), zh);
            if i % 3 == 0 {
                put(s, format!("tatoeba-{i}-en"), en);
            }
        }
    }
    if let Some(p) = shared("text/sms-spam-collection-en.tsv") {
        let data = std::fs::read_to_string(p).expect("sms");
        for (i, line) in data.lines().skip(1).enumerate().step_by(37) {
            put(s, format!("sms-{i}"), line.split('\t').nth(1).unwrap_or(""));
        }
    }
}

fn bvh(s: &mut Seeds) {
    use signrt::bvh::Numbers;
    if let Some(dir) = shared("bvh/bandai-ds1") {
        let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
            .expect("bandai")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "bvh"))
            .collect();
        files.sort();
        for (k, f) in files.iter().enumerate() {
            let mut b = signpack::import::bvh::read(f).expect("bandai BVH");
            // The whole hierarchy and a few frames: the same structure in a few kilobytes.
            b.frames.truncate(if k % 5 == 0 { 12 } else { 3 });
            let name = f.file_stem().unwrap().to_string_lossy();
            s.put(
                "bvh",
                &format!("{name}.bvh"),
                b.to_text(Numbers::Exact).as_bytes(),
            );
        }
    }
    // The default archive's skeleton (53 joints, fingers) with some of its signs.
    let a = Archive::open(signrt::fuzz::DEFAULT_ARCHIVE).expect("default archive");
    for g in ["你好", "A", "高兴"] {
        if let Some(i) = a.find_clip(g) {
            let clip = a.decode_clip(i).expect("default clip");
            let mut b = signrt::export::clip_bvh(a.skeleton(), &clip);
            b.frames.truncate(4);
            s.put(
                "bvh",
                &format!("default-{g}.bvh"),
                b.to_text(Numbers::Exact).as_bytes(),
            );
        }
    }
}

/// A v0.1 or v0.2 `.pose` file cut down to its first `keep` frames (header, then the data block
/// and the confidence block of those frames), or `None` for v0.0.
fn trim_pose(bytes: &[u8], keep: usize) -> Option<Vec<u8>> {
    let p = signpack::import::pose::PoseFile::parse(bytes, Path::new("x")).ok()?;
    let v = (p.version * 10.0).round() as i32;
    if v == 0 {
        return None;
    }
    let points: usize = p.components.iter().map(|c| c.points.len()).sum();
    let dims = p.components.iter().map(|c| c.format.dims()).max()?;
    let frames = p.frame_count();
    let (data_len, conf_len) = (p.people * points * dims * 4, p.people * points * 4);
    let body_head = if v == 1 { 6 } else { 10 };
    let body = body_head + frames * (data_len + conf_len);
    let header = bytes.len().checked_sub(body)?;
    let keep = keep.min(frames);
    let mut out = bytes[..header + body_head].to_vec();
    if v == 1 {
        out[header + 2..header + 4].copy_from_slice(&(keep as u16).to_le_bytes());
    } else {
        out[header + 4..header + 8].copy_from_slice(&(keep as u32).to_le_bytes());
    }
    let data = header + body_head;
    let conf = data + frames * data_len;
    out.extend_from_slice(&bytes[data..data + keep * data_len]);
    out.extend_from_slice(&bytes[conf..conf + keep * conf_len]);
    Some(out)
}

fn pose(s: &mut Seeds) {
    let Some(dir) = shared("pose") else { return };
    for sub in ["pose-format", "dummy-lexicon"] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(dir.join(sub))
            .expect("pose folder")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "pose"))
            .collect();
        files.sort();
        for f in files {
            let bytes = std::fs::read(&f).expect("pose file");
            let name = f.file_stem().unwrap().to_string_lossy().into_owned();
            match trim_pose(&bytes, 2) {
                Some(t) => {
                    signpack::import::pose::PoseFile::parse(&t, &f).expect("a trimmed file reads");
                    s.put("pose", &format!("{name}-2.pose"), &t);
                }
                // v0.0 (OpenPose): frames are not fixed-size; kept whole.
                None => s.put("pose", &format!("{name}.pose"), &bytes),
            }
        }
    }
}

fn descriptions(s: &mut Seeds) {
    // Signs of the default descriptions (every file of them), two per seed file, every ninth
    // pair (each chunk starts at a `[signs.X]` header; `[signs.X.nondominant]` and
    // `[[signs.X.part]]` stay with their sign).
    let dir = repo().join("assets/signs");
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .expect("assets/signs")
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".toml") && (n.starts_with("csl") || n.starts_with("words-")))
        .collect();
    files.sort();
    for file in &files {
        let text = std::fs::read_to_string(dir.join(file)).expect("signs");
        let mut chunks: Vec<String> = Vec::new();
        for line in text.lines() {
            let starts = line.starts_with("[signs.") && !line.contains(".nondominant]");
            if starts || chunks.is_empty() {
                chunks.push(String::new());
            }
            let c = chunks.last_mut().expect("a chunk");
            c.push_str(line);
            c.push('\n');
        }
        for (k, pair) in chunks.chunks(2).enumerate().step_by(9) {
            s.put(
                "description",
                &format!("{file}-{k}"),
                pair.concat().as_bytes(),
            );
        }
    }
}

fn dictionaries(s: &mut Seeds) {
    let default = std::fs::read(repo().join("assets/default.toml")).expect("default.toml");
    s.put("dictionary", "default.toml", &default);
    let lexicon = std::fs::read(repo().join("assets/signs/lexicon.toml")).expect("lexicon.toml");
    s.put("dictionary", "lexicon.toml", &lexicon);
    let made = [
        "[words.hello]\nbvh = \"motions/hello.bvh\"\nstart = 12\nend = 80\npos = \"interjection\"\nsynonyms = [\"hi\"]\n\n[words.\"你好\"]\nbvh = \"n.bvh\"\n",
        "[words.bye]\nbase = \"hello\"\nhandshape = \"fist\"\nrotate = \"out 30\"\nlocation = \"chest near\"\nhand = \"nondominant\"\n[words.hello]\nbvh = \"h.bvh\"\n",
        "[words.a]\nbase = \"b\"\npalm = \"down\"\n[words.b]\nbase = \"a\"\nhandshape = \"flat\"\n",
        "avatar = \"a.srav\"\nsigns = [\"x.toml\", \"y.toml\"]\nlexicon_file = \"l.toml\"\n[lexicon]\nomit = [\"的\"]\n[lexicon.synonyms]\n\"您好\" = \"你好\"\n",
    ];
    for (i, t) in made.iter().enumerate() {
        s.put("dictionary", &format!("made-{i}.toml"), t.as_bytes());
    }
}

/// Descriptions in the national dictionary's vocabulary: a few made up here (always), and every
/// 25th sign of the shared reference (read at run time, never copied in).
fn drafts(s: &mut Seeds) {
    let made_up = [
        "一手伸食指，以指尖点太阳穴两下，指尖朝上。",
        "右手伸拇、小指；左手横伸；右手由上往下移到左手掌心。",
        "（一）双手掌心向下平伸，同时按动一下。\n（二）双手搭成“∨”形。\n（可根据实际表示）",
        "右拳向下砸左拳一下，双手握拳，头微偏，面露思考表情。",
        "指尖朝前，一手五指撮合置于嘴部，边张开边向前移动，再做弧形移动向下。",
        "，，；。（（））“”",
    ];
    for (k, t) in made_up.iter().enumerate() {
        s.put("draft", &format!("made-up-{k}.txt"), t.as_bytes());
    }
    let Some(db) = shared("reference/csl-dictionary.db") else {
        return;
    };
    let reference = signpack::reference::Reference::open(&db).expect("the shared reference reads");
    for sign in reference.signs().iter().step_by(25) {
        s.put(
            "draft",
            &format!("ref-{}.txt", sign.id),
            sign.description.as_bytes(),
        );
    }
}
