//! Runs the built `signrt` binary: `plan --json` over stdin, `export` to BVH, and errors.
//! The dictionary is the testkit's demo archive with lexicon, written to a temporary file, so
//! the tests do not depend on what `assets/default.sign` holds.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_signrt");

/// A scratch directory for this test process.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("signrt-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn demo_dict(dir: &std::path::Path) -> PathBuf {
    let p = dir.join("demo.sign");
    std::fs::write(&p, signrt::testkit::demo_archive_with_lexicon().1).unwrap();
    p
}

/// The value of `"key":` in a flat JSON fragment: a string (unescaped) or a number.
fn strings_of(json: &str, key: &str) -> Vec<String> {
    let pat = format!("\"{key}\":");
    let mut out = Vec::new();
    let mut rest = json;
    while let Some(i) = rest.find(&pat) {
        rest = &rest[i + pat.len()..];
        if let Some(body) = rest.strip_prefix('"') {
            let mut s = String::new();
            let mut chars = body.char_indices();
            while let Some((_, c)) = chars.next() {
                match c {
                    '"' => break,
                    '\\' => match chars.next().unwrap().1 {
                        'n' => s.push('\n'),
                        't' => s.push('\t'),
                        'r' => s.push('\r'),
                        'u' => {
                            let hex: String = (0..4).map(|_| chars.next().unwrap().1).collect();
                            s.push(char::from_u32(u32::from_str_radix(&hex, 16).unwrap()).unwrap());
                        }
                        c => s.push(c),
                    },
                    c => s.push(c),
                }
            }
            out.push(s);
        } else {
            let end = rest.find([',', '}', ']']).unwrap_or(rest.len());
            out.push(rest[..end].to_string());
        }
    }
    out
}

#[test]
fn plan_json_over_stdin_one_object_per_line() {
    let dir = scratch("plan");
    let dict = demo_dict(&dir);
    let lines = [
        "大家好，我学习。",
        "",
        "hello \"AB\" 张三\t😀",
        "坏了吗？ 123",
    ];
    let mut child = Command::new(BIN)
        .args(["plan", "--json", "--dict"])
        .arg(&dict)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(lines.join("\n").as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let objects: Vec<&str> = stdout.lines().collect();
    assert_eq!(objects.len(), lines.len(), "{stdout}");
    for (line, obj) in lines.iter().zip(&objects) {
        assert!(obj.starts_with("{\"text\":") && obj.ends_with('}'), "{obj}");
        let (head, rest) = obj.split_once(",\"items\":").unwrap();
        // The items, then the non-manual spans (issue 13), then the duration.
        let (items, tail) = rest.split_once(",\"nonmanual\":").unwrap();
        assert_eq!(strings_of(head, "text"), [line.to_string()]);
        let srcs = strings_of(items, "src");
        assert_eq!(srcs.concat(), *line, "{obj}");
        let kinds = strings_of(items, "kind");
        assert_eq!(kinds.len(), srcs.len());
        for k in &kinds {
            assert!(
                [
                    "sign",
                    "synonym",
                    "spell",
                    "omit",
                    "pause",
                    "skip",
                    "transition"
                ]
                .contains(&k.as_str()),
                "{k}"
            );
        }
        let dur: f64 = strings_of(tail, "duration_s")[0].parse().unwrap();
        let ends: Vec<f64> = strings_of(items, "start_s")
            .iter()
            .zip(strings_of(items, "dur_s"))
            .map(|(s, d)| s.parse::<f64>().unwrap() + d.parse::<f64>().unwrap())
            .collect();
        if let Some(last) = ends.last() {
            assert!((last - dur).abs() < 1e-4, "{obj}");
        }
    }
    assert!(objects[0].contains("\"kind\":\"sign\",\"gloss\":\"大家\""));
    assert!(objects[0].contains("\"kind\":\"transition\""));
    assert!(objects[2].contains("\"gloss\":\"ZH-A-NG\""));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn plan_table_for_one_message() {
    let dir = scratch("table");
    let dict = demo_dict(&dir);
    let out = Command::new(BIN)
        .args(["plan", "大家好", "--speed", "2", "--dict"])
        .arg(&dict)
        .output()
        .unwrap();
    assert!(out.status.success());
    let s = String::from_utf8(out.stdout).unwrap();
    assert!(s.contains("sign") && s.contains("transition") && s.contains("duration"));
    let _ = std::fs::remove_dir_all(dir);
}

/// Frame count and frame time from a BVH's MOTION header, and the number of motion lines.
fn bvh_frames(bvh: &str) -> (usize, f64, usize) {
    let motion = bvh.split_once("MOTION\n").unwrap().1;
    let mut lines = motion.lines();
    let frames = lines
        .next()
        .unwrap()
        .strip_prefix("Frames: ")
        .unwrap()
        .parse()
        .unwrap();
    let ft = lines
        .next()
        .unwrap()
        .strip_prefix("Frame Time: ")
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    (frames, ft, lines.filter(|l| !l.trim().is_empty()).count())
}

fn plan_duration(dict: &std::path::Path, text: &str) -> f64 {
    let out = Command::new(BIN)
        .args(["plan", "--json", text, "--dict"])
        .arg(dict)
        .output()
        .unwrap();
    assert!(out.status.success());
    let s = String::from_utf8(out.stdout).unwrap();
    strings_of(&s, "duration_s")[0].parse().unwrap()
}

#[test]
fn export_writes_bvh_with_the_plan_frame_count() {
    let dir = scratch("export");
    let dict = demo_dict(&dir);
    let text = "大家好，我学习AB。";
    let dur = plan_duration(&dict, text);
    assert!(dur > 1.0);
    for fps in [30u32, 24] {
        let bvh = dir.join(format!("out{fps}.bvh"));
        let out = Command::new(BIN)
            .args(["export", text, "--fps", &fps.to_string(), "-o"])
            .arg(&bvh)
            .arg("--dict")
            .arg(&dict)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let s = std::fs::read_to_string(&bvh).unwrap();
        assert!(s.starts_with("HIERARCHY"));
        let (frames, ft, rows) = bvh_frames(&s);
        // `duration_s` is printed as the shortest f32; floor(duration · fps) + 1 frames.
        let expected = (dur * fps as f64 + 1e-6).floor() as usize + 1;
        assert_eq!(frames, expected);
        assert_eq!(rows, frames);
        assert!((ft - 1.0 / fps as f64).abs() < 1e-7);
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// The `"nonmanual":[…]` array of one JSON line.
fn nonmanual_of(json: &str) -> &str {
    let start = json.find("\"nonmanual\":[").expect("a nonmanual field") + 13;
    let end = start + json[start..].find(']').unwrap();
    &json[start..end]
}

#[test]
fn plan_lists_non_manual_spans_in_json_and_table() {
    let dir = scratch("nonmanual");
    let dict = demo_dict(&dir);
    let run = |args: &[&str]| {
        let out = Command::new(BIN)
            .args(args)
            .arg("--dict")
            .arg(&dict)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let q = run(&["plan", "--json", "大家好吗？"]);
    let spans = nonmanual_of(&q);
    assert_eq!(
        strings_of(spans, "kind"),
        ["brows-up", "head-forward"],
        "{q}"
    );
    let dur: f64 = strings_of(&q, "duration_s")
        .last()
        .unwrap()
        .parse()
        .unwrap();
    for (start, len) in strings_of(spans, "start_s")
        .iter()
        .zip(strings_of(spans, "dur_s"))
    {
        let (start, len): (f64, f64) = (start.parse().unwrap(), len.parse().unwrap());
        assert!(start >= 0.0 && len > 0.0 && start + len <= dur + 1e-4);
    }
    let statement = run(&["plan", "--json", "大家好。"]);
    assert!(statement.contains("\"nonmanual\":[]"), "{statement}");
    let table = run(&["plan", "大家好吗？"]);
    assert!(
        table.contains("non-manual") && table.contains("brows-up"),
        "{table}"
    );
    assert!(!run(&["plan", "大家好。"]).contains("non-manual"));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn export_writes_the_face_beside_the_bvh() {
    let dir = scratch("face");
    let dict = demo_dict(&dir);
    let text = "大家好吗？我学习。";
    let export = |extra: &[&str], out: &std::path::Path| {
        let o = Command::new(BIN)
            .args(["export", text, "-o"])
            .arg(out)
            .args(extra)
            .arg("--dict")
            .arg(&dict)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let bvh = dir.join("msg.bvh");
    export(&[], &bvh);
    let (frames, _, _) = bvh_frames(&std::fs::read_to_string(&bvh).unwrap());
    let csv = std::fs::read_to_string(dir.join("msg.face.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), frames + 1, "a row per BVH frame");
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(header.len(), 53);
    assert_eq!(&header[1..], &signrt::face::FACE_CHANNEL_NAMES[..]);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let max = |name: &str, csv: &str| {
        csv.lines()
            .skip(1)
            .map(|l| l.split(',').nth(col(name)).unwrap().parse::<f32>().unwrap())
            .fold(0.0f32, f32::max)
    };
    assert!(
        max("browInnerUp", &csv) > 0.7,
        "the question raises the brows"
    );
    for (k, l) in lines[1..].iter().enumerate() {
        let t: f64 = l.split(',').next().unwrap().parse().unwrap();
        assert!((t - k as f64 / 30.0).abs() < 1e-6);
    }
    // Elsewhere, and without the life layer: no blink, the same brows.
    let other = dir.join("other.csv");
    export(&["--face-csv", other.to_str().unwrap(), "--no-life"], &bvh);
    let still = std::fs::read_to_string(&other).unwrap();
    assert_eq!(still.lines().count(), lines.len());
    assert_eq!(max("eyeBlinkLeft", &still), 0.0);
    assert_eq!(max("browInnerUp", &still), max("browInnerUp", &csv));
    // A name without .bvh gets the suffix appended; the BVH is never overwritten.
    export(&[], &dir.join("plain"));
    assert!(dir.join("plain.face.csv").exists());
    let o = Command::new(BIN)
        .args(["export", text, "-o"])
        .arg(&bvh)
        .arg("--face-csv")
        .arg(&bvh)
        .arg("--dict")
        .arg(&dict)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let _ = std::fs::remove_dir_all(dir);
}

/// Issue 26: `plan --json` lists the syllables the mouth says (`"mouthing"`), the table shows
/// them, `--mouthing off` says none, and `export` writes them into the face CSV's mouth channels.
#[test]
fn mouthing_in_plan_json_table_and_face_csv() {
    let dir = scratch("mouthing");
    let dict = demo_dict(&dir);
    let run = |args: &[&str]| {
        let out = Command::new(BIN)
            .args(args)
            .arg("--dict")
            .arg(&dict)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    // 学习 is signed, 张三 spelled (the demo lexicon has their pinyin).
    let json = run(&["plan", "--json", "学习，张三。"]);
    let start = json.find("\"mouthing\":[").expect("a mouthing field") + 12;
    let list = &json[start..start + json[start..].find(']').unwrap()];
    assert_eq!(
        strings_of(list, "syllable"),
        ["xue", "xi", "zhang", "san"],
        "{json}"
    );
    let dur: f64 = strings_of(&json, "duration_s")
        .last()
        .unwrap()
        .parse()
        .unwrap();
    let mut last_end = 0.0;
    for (start, len) in strings_of(list, "start_s")
        .iter()
        .zip(strings_of(list, "dur_s"))
    {
        let (start, len): (f64, f64) = (start.parse().unwrap(), len.parse().unwrap());
        assert!(
            start + 1e-6 >= last_end && len > 0.0 && start + len <= dur + 1e-4,
            "{json}"
        );
        last_end = start + len;
    }
    assert!(run(&["plan", "--json", "--mouthing", "off", "学习"]).contains("\"mouthing\":[]"));
    let reduced = run(&["plan", "--json", "--mouthing", "reduced", "学习，张三。"]);
    assert_eq!(
        strings_of(&reduced, "syllable"),
        ["xi", "zhang", "san"],
        "{reduced}"
    );
    let table = run(&["plan", "学习"]);
    assert!(
        table.contains("mouthing") && table.contains("xue"),
        "{table}"
    );
    let o = Command::new(BIN)
        .args(["plan", "--mouthing", "loud", "学习"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("full, reduced or off"));
    // The face CSV: the jaw opens for the a of zhang and san with mouthing, and stays where the
    // letters put it without.
    let jaw_max = |extra: &[&str]| {
        let bvh = dir.join("m.bvh");
        run(&[
            &["export", "张三", "--no-life", "-o", bvh.to_str().unwrap()][..],
            extra,
        ]
        .concat());
        let csv = std::fs::read_to_string(dir.join("m.face.csv")).unwrap();
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let col = header.iter().position(|h| *h == "jawOpen").unwrap();
        csv.lines()
            .skip(1)
            .map(|l| l.split(',').nth(col).unwrap().parse::<f32>().unwrap())
            .fold(0.0f32, f32::max)
    };
    let (on, off) = (jaw_max(&[]), jaw_max(&["--mouthing", "off"]));
    assert!(
        on > 0.4 && off < on - 0.3,
        "jaw {on} with mouthing, {off} without"
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// The demo archive with 学习 (sign 3) judged wrong by its reviewers.
fn rejected_dict(dir: &std::path::Path) -> PathBuf {
    let (s, clips) = signrt::testkit::demo_clips();
    let mut w = signrt::testkit::archive_writer(&s, &clips);
    let mut lex = signrt::testkit::demo_lexicon();
    lex.sign_verdict(3, Some(signrt::lexicon::Verdict::Wrong));
    w.lexicon = Some(lex.build().unwrap());
    let p = dir.join("rejected.sign");
    std::fs::write(&p, w.to_bytes().unwrap()).unwrap();
    p
}

#[test]
fn spell_rejected_spells_words_judged_wrong_in_plan_and_export() {
    let dir = scratch("rejected");
    let dict = rejected_dict(&dir);
    let plan = |extra: &[&str]| {
        let out = Command::new(BIN)
            .args(["plan", "--json", "大家学习"])
            .args(extra)
            .arg("--dict")
            .arg(&dict)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let signed = plan(&[]);
    let spelled = plan(&["--spell-rejected"]);
    assert!(
        strings_of(&signed, "gloss").contains(&"学习".to_string()),
        "{signed}"
    );
    let glosses = strings_of(&spelled, "gloss");
    assert!(!glosses.contains(&"学习".to_string()), "{spelled}");
    assert!(glosses.contains(&"X-U-E".to_string()) && glosses.contains(&"X-I".to_string()));
    assert!(strings_of(&spelled, "gloss").contains(&"大家".to_string()));
    assert_eq!(strings_of(&spelled, "src").concat(), "大家学习");
    let out = Command::new(BIN)
        .args(["export", "大家学习", "--spell-rejected", "-o"])
        .arg(dir.join("out.bvh"))
        .arg("--dict")
        .arg(&dict)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn default_dictionary_plans_without_dict() {
    let out = Command::new(BIN)
        .args(["plan", "--json", "你好，世界。"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = String::from_utf8(out.stdout).unwrap();
    assert_eq!(strings_of(&s, "src").concat(), "你好，世界。");
}

fn fails_with(args: &[&str], needle: &str) {
    let out = Command::new(BIN).args(args).output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{args:?}");
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains(needle), "{err:?} lacks {needle:?}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_dictionaries_fail_with_one_line() {
    let dir = scratch("errors");
    let missing = dir.join("no-such-dict.sign");
    let missing = missing.to_str().unwrap();
    fails_with(&["plan", "大家", "--dict", missing], "no-such-dict.sign");
    fails_with(
        &["export", "大家", "-o", "/dev/null", "--dict", missing],
        "no-such-dict.sign",
    );

    let corrupt = dir.join("corrupt.sign");
    std::fs::write(&corrupt, b"PK\x03\x04 this is not an archive").unwrap();
    fails_with(
        &["plan", "大家", "--dict", corrupt.to_str().unwrap()],
        "corrupt.sign",
    );

    let (_, no_lex) = signrt::testkit::demo_archive();
    let no_lex_path = dir.join("nolex.sign");
    std::fs::write(&no_lex_path, no_lex).unwrap();
    fails_with(
        &["plan", "大家", "--dict", no_lex_path.to_str().unwrap()],
        "no lexicon",
    );

    let dict = demo_dict(&dir);
    let d = dict.to_str().unwrap();
    fails_with(&["plan", "大家", "--speed", "NaN", "--dict", d], "speed");
    fails_with(
        &[
            "export",
            "大家",
            "--fps",
            "0",
            "-o",
            "/dev/null",
            "--dict",
            d,
        ],
        "fps",
    );
    let unwritable = dir.join("no-dir").join("x.bvh");
    fails_with(
        &[
            "export",
            "大家",
            "-o",
            unwritable.to_str().unwrap(),
            "--dict",
            d,
        ],
        "x.bvh",
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn help_explains_each_subcommand() {
    for (sub, needle) in [
        ("plan", "--mouthing"),
        ("export", "--mouthing"),
        ("play", "Usage"),
        ("bench", "Usage"),
    ] {
        let out = Command::new(BIN).args([sub, "--help"]).output().unwrap();
        assert!(out.status.success());
        let s = String::from_utf8(out.stdout).unwrap();
        assert!(s.contains(needle) && s.contains("--dict"), "{sub}: {s}");
        // What it does, its input and output, and an example of it.
        assert!(
            s.contains("Input:") && s.contains("Output") && s.contains(&format!("signrt {sub}")),
            "{sub}: {s}"
        );
        assert!(s.contains("Example"), "{sub}: {s}");
    }
    // With no arguments: a short usage with the most common command, not the whole help.
    let out = Command::new(BIN).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let usage = String::from_utf8(out.stderr).unwrap();
    assert!(
        usage.contains("signrt play \"") && usage.lines().count() <= 12,
        "{usage}"
    );
}
