//! The site in a real browser: headless Chromium (driven over the DevTools protocol) loads the
//! built site from a server on 127.0.0.1.
//!
//! - The player page plays the sentence its URL names, with the controls of the desktop player;
//!   a screenshot shows the avatar (3–70 % of the canvas differs from the background) and it
//!   moves; after the first load the page asks the server for nothing.
//! - The review page lists every entry; a verdict and a comment given there are exported as
//!   `review.toml` (a real download), loaded back into a fresh browser profile, and accepted by
//!   `signpack build` through a dictionary that names the file; the verdicts land in the archive.
//!
//! Prints `skipped: …` and passes when Chromium or the wasm32 target is missing (`.ci/run`
//! installs both).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use serde_json::Value;
use signrt_web::cdp::{find_chromium, Browser};
use signrt_web::serve::Server;
use signrt_web::site::{build_site, target_dir, wasm_target_installed, SiteOptions, WasmOpt};

const W: u32 = 1100;
const H: u32 = 1000;
/// The canvas's background (`stage::CLEAR`, dde0e6).
const BACKGROUND: [u8; 3] = [0xdd, 0xe0, 0xe6];

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("signrt-web-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The site, built once per test process.
fn site() -> PathBuf {
    let out = target_dir().join("signrt-web-test-site");
    let report = build_site(&SiteOptions {
        out: out.clone(),
        wasm_opt: WasmOpt::Auto,
        verbose: false,
    })
    .unwrap_or_else(|e| panic!("building the site: {e}"));
    eprint!("{}", report.to_table());
    out
}

/// What is needed, or why the test is skipped.
fn prerequisites() -> Result<PathBuf, String> {
    let chromium = find_chromium().ok_or("skipped: no Chromium (apt-get install chromium)")?;
    if !wasm_target_installed() {
        return Err(
            "skipped: the wasm32-unknown-unknown target is not installed \
                    (rustup target add wasm32-unknown-unknown)"
                .into(),
        );
    }
    Ok(chromium)
}

fn launch(chromium: &Path, profile: &Path) -> Browser {
    let mut b = Browser::launch(chromium, profile, W, H).unwrap();
    b.timeout = Duration::from_secs(120);
    b
}

const READY: &str = "typeof signrt !== 'undefined' && typeof wasm_exports !== 'undefined' \
                     && (() => { const s = signrt.status(); return s.ready || s.error ? s : null; })()";

fn wait_ready(b: &mut Browser) -> Value {
    let s = b.wait_for(READY, 90).unwrap();
    assert!(s["error"].is_null(), "the page failed: {s}");
    s
}

fn status(b: &mut Browser) -> Value {
    b.eval("signrt.status()").unwrap()
}

/// The canvas's rectangle in CSS pixels.
fn canvas_rect(b: &mut Browser) -> (f64, f64, f64, f64) {
    let r = b
        .eval("(() => { const r = document.getElementById('glcanvas').getBoundingClientRect(); return [r.x, r.y, r.width, r.height]; })()")
        .unwrap();
    let f = |i: usize| r[i].as_f64().unwrap();
    (f(0), f(1), f(2), f(3))
}

/// Fraction of pixels differing from the background by more than 8 in some channel.
fn foreground(rgba: &[u8]) -> f64 {
    let px = rgba.len() / 4;
    let fg = rgba
        .chunks(4)
        .filter(|p| (0..3).any(|c| (p[c] as i32 - BACKGROUND[c] as i32).abs() > 8))
        .count();
    fg as f64 / px.max(1) as f64
}

fn changed(a: &[u8], b: &[u8]) -> f64 {
    let n = a.len() / 4;
    let d = a
        .chunks(4)
        .zip(b.chunks(4))
        .filter(|(p, q)| (0..3).any(|c| (p[c] as i32 - q[c] as i32).abs() > 8))
        .count();
    d as f64 / n.max(1) as f64
}

fn click(b: &mut Browser, id: &str) {
    b.eval(&format!("document.getElementById('{id}').click()"))
        .unwrap();
}

/// Set a form field as typing would, and fire its events.
fn set_value(b: &mut Browser, id: &str, value: &str) {
    let v = serde_json::to_string(value).unwrap();
    b.eval(&format!(
        "(() => {{ const e = document.getElementById('{id}'); e.value = {v};
           e.dispatchEvent(new Event('input', {{bubbles: true}}));
           e.dispatchEvent(new Event('change', {{bubbles: true}})); }})()"
    ))
    .unwrap();
}

fn assert_no_page_errors(b: &mut Browser) {
    let bad: Vec<String> = b
        .console()
        .into_iter()
        .filter(|l| l.starts_with("exception") || l.starts_with("console.error"))
        .collect();
    assert!(bad.is_empty(), "the page reported errors: {bad:#?}");
}

fn player_page(chromium: &Path, dir: &Path, work: &Path) {
    let server = Server::start(dir, 0).unwrap();
    let mut b = launch(chromium, &work.join("profile-player"));
    let text = "你好，我明天去北京。";
    let url = server.url(&format!(
        "index.html?text={}&speed=1&view=front&subtitles=0",
        "%E4%BD%A0%E5%A5%BD%EF%BC%8C%E6%88%91%E6%98%8E%E5%A4%A9%E5%8E%BB%E5%8C%97%E4%BA%AC%E3%80%82"
    ));
    b.open(&url, W, H).unwrap();
    let s = wait_ready(&mut b);
    eprintln!("ready: {s}");
    let loaded = server.requests();
    // The URL's text plays at load.
    let s = b
        .wait_for(
            "(() => { const s = signrt.status(); return s.t > 1.0 ? s : null; })()",
            60,
        )
        .unwrap();
    assert_eq!(s["text"], text, "{s}");
    assert_eq!(
        (s["view"].as_str(), s["speed"].as_f64()),
        (Some("front"), Some(1.0))
    );
    assert_eq!(s["subtitles"], false);
    assert!(s["duration"].as_f64().unwrap() > 3.0, "{s}");
    assert!(
        s["glosses"].as_array().unwrap().iter().any(|g| g == "你好"),
        "{s}"
    );

    // The avatar is on the canvas, and it moves.
    let (x, y, w, h) = canvas_rect(&mut b);
    assert!(w >= 200.0 && h >= 300.0, "canvas {w}×{h}");
    let (sw, sh, first) = b.screenshot(x, y, w, h).unwrap();
    let fraction = foreground(&first);
    eprintln!(
        "screenshot {sw}×{sh}: {:.1} % of the canvas is not background",
        fraction * 100.0
    );
    assert!(
        (0.03..=0.70).contains(&fraction),
        "{:.1} % of the canvas differs from the background",
        fraction * 100.0
    );
    b.wait_for("signrt.status().t > 2.5", 60).unwrap();
    let (_, _, later) = b.screenshot(x, y, w, h).unwrap();
    let moved = changed(&first, &later);
    assert!(
        moved > 0.002,
        "the avatar did not move ({:.3} % changed)",
        moved * 100.0
    );

    // The desktop player's controls.
    set_value(&mut b, "view", "side");
    assert_eq!(status(&mut b)["view"], "side");
    let (_, _, side) = b.screenshot(x, y, w, h).unwrap();
    assert!(
        changed(&later, &side) > 0.01,
        "the side view looks like the front"
    );
    click(&mut b, "mirror");
    assert_eq!(status(&mut b)["mirror"], true);
    set_value(&mut b, "speed", "0.5");
    assert_eq!(status(&mut b)["speed"], 0.5);
    click(&mut b, "pause");
    let t0 = status(&mut b)["t"].as_f64().unwrap();
    std::thread::sleep(Duration::from_millis(400));
    let s = status(&mut b);
    assert_eq!(
        (s["paused"].as_bool(), s["t"].as_f64()),
        (Some(true), Some(t0)),
        "{s}"
    );
    click(&mut b, "pause");
    click(&mut b, "replay");
    assert!(status(&mut b)["t"].as_f64().unwrap() < 0.5);
    click(&mut b, "subtitles");
    // The strip shows the message, the part on the hands marked (the line's `line_mark`), in
    // the highlight colour on the canvas.
    let s = b
        .wait_for(
            "(() => { const s = signrt.status(); return s.line_mark.length > 0 ? s : null; })()",
            30,
        )
        .unwrap();
    let line = s["line"].as_str().unwrap();
    assert!(
        line.contains("你好") && line.contains(s["line_mark"].as_str().unwrap()),
        "{s}"
    );
    let highlighted = |img: &[u8]| {
        img.chunks_exact(4)
            .filter(|p| p[0] > 200 && (140..235).contains(&p[1]) && p[2] < 90)
            .count()
    };
    let mut most = 0;
    for _ in 0..20 {
        let (_, _, strip) = b.screenshot(x, y, w, h).unwrap();
        most = most.max(highlighted(&strip));
        if most > 30 {
            break;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    assert!(
        most > 30,
        "no marked word on the canvas ({most} highlight pixels)"
    );
    assert!(
        highlighted(&first) == 0,
        "highlight colour without subtitles"
    );
    // A new message typed into the text box.
    set_value(&mut b, "text", "谢谢");
    click(&mut b, "play");
    let s = b
        .wait_for("(() => { const s = signrt.status(); return s.text === '谢谢' && s.duration > 0 ? s : null; })()", 30)
        .unwrap();
    assert!(
        s["glosses"].as_array().unwrap().iter().any(|g| g == "谢谢"),
        "{s}"
    );
    click(&mut b, "spell-rejected");
    assert_eq!(status(&mut b)["spell_rejected"], true);
    // Mouthing is full at load and follows the page's choice.
    assert_eq!(status(&mut b)["mouthing"], "full");
    set_value(&mut b, "mouthing", "reduced");
    assert_eq!(status(&mut b)["mouthing"], "reduced");
    // The desktop player's keys, on the focused canvas: M mirror, 1 front view.
    for code in ["KeyM", "Digit1"] {
        b.eval(&format!(
            "document.getElementById('glcanvas').dispatchEvent(new KeyboardEvent('keydown', {{code: '{code}', bubbles: true}}))"
        ))
        .unwrap();
    }
    let s = status(&mut b);
    assert_eq!(
        (s["mirror"].as_bool(), s["view"].as_str()),
        (Some(false), Some("front")),
        "{s}"
    );

    // Nothing was fetched after the first load.
    assert_eq!(
        server.requests(),
        loaded,
        "the page used the network after loading"
    );
    let fetched: Vec<String> = loaded.iter().map(|r| r.to_string()).collect();
    for f in [
        "index.html",
        "gl.js",
        "signrt.js",
        "signrt-web.wasm",
        "default.sign",
    ] {
        assert!(
            fetched.iter().any(|r| r.contains(f) && r.ends_with("200")),
            "{f}: {fetched:?}"
        );
    }
    assert_no_page_errors(&mut b);
    b.close();
}

/// The review page: verdicts exported, loaded back, built into an archive.
fn review_page(chromium: &Path, dir: &Path, work: &Path) -> PathBuf {
    let server = Server::start(dir, 0).unwrap();
    let downloads = work.join("downloads");
    std::fs::create_dir_all(&downloads).unwrap();
    let mut b = launch(chromium, &work.join("profile-review"));
    // `?review` on the player page leads to the review page.
    b.open(&server.url("index.html?review"), W, H).unwrap();
    wait_ready(&mut b);
    b.wait_for("location.pathname.endsWith('review.html')", 10)
        .unwrap();
    let rows = b
        .wait_for("document.querySelectorAll('#entries tbody tr').length", 30)
        .unwrap();
    let entries = b.eval("signrt.entries().length").unwrap();
    assert_eq!(rows, entries, "every entry is listed");
    assert!(rows.as_u64().unwrap() > 500);
    let row = b
        .eval("(() => { const tr = document.querySelector('#entries tr[data-gloss=\"你好\"]'); return [tr.cells[0].textContent, tr.cells[2].textContent, tr.cells[3].textContent]; })()")
        .unwrap();
    assert_eq!(row[0], "你好");
    assert!(
        !row[1].as_str().unwrap().is_empty(),
        "a description summary: {row}"
    );
    assert!(
        row[2].as_str().unwrap().contains("Deaf signers"),
        "the source: {row}"
    );

    // Pick 你好 (it loops), judge it wrong with a comment; then A right.
    set_value(&mut b, "reviewer", "Test Reviewer");
    b.eval("document.querySelector('#entries tr[data-gloss=\"你好\"]').click()")
        .unwrap();
    let s = b
        .wait_for("(() => { const s = signrt.status(); return s.text === '你好' && s.loop ? s : null; })()", 30)
        .unwrap();
    let d = s["duration"].as_f64().unwrap();
    b.wait_for(
        &format!(
            "signrt.status().started >= 1 && signrt.status().t > {}",
            d * 0.5
        ),
        30,
    )
    .unwrap();
    click(&mut b, "verdict-wrong");
    let comment = "palm should face \"down\"\nsecond line";
    set_value(&mut b, "comment", comment);
    b.wait_for(
        "(() => { const v = signrt.reviewJson()['你好']; return v && v.comment.includes('second line'); })()",
        10,
    )
    .unwrap();
    b.eval("document.querySelector('#entries tr[data-gloss=\"A\"]').click()")
        .unwrap();
    click(&mut b, "verdict-right");
    let counts = b
        .eval("document.getElementById('counts').textContent")
        .unwrap();
    assert!(counts.as_str().unwrap().starts_with("2 of "), "{counts}");
    // The looping sign plays again after its end.
    b.eval("document.querySelector('#entries tr[data-gloss=\"你好\"]').click()")
        .unwrap();
    b.wait_for("signrt.status().text === '你好'", 10).unwrap();
    let started = status(&mut b)["started"].as_u64().unwrap();
    b.wait_for(
        "(() => { const s = signrt.status(); return s.t >= s.duration - 0.02; })()",
        30,
    )
    .unwrap();
    let s = b
        .wait_for(
            "(() => { const s = signrt.status(); return s.t < 0.3 ? s : null; })()",
            30,
        )
        .unwrap();
    assert_eq!(
        (s["text"].as_str(), s["started"].as_u64()),
        (Some("你好"), Some(started)),
        "{s}"
    );
    assert_eq!(s["loop"], true);

    // Export: a real download of review.toml.
    b.allow_downloads(&downloads).unwrap();
    click(&mut b, "export");
    let exported = downloads.join("review.toml");
    let deadline = Instant::now() + Duration::from_secs(20);
    while !exported.is_file() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(100));
    }
    std::thread::sleep(Duration::from_millis(300));
    let text = std::fs::read_to_string(&exported).expect("review.toml downloaded");
    let file = signrt::review::ReviewFile::parse(&text).unwrap();
    let r = file.get("你好").unwrap();
    assert_eq!(r.verdict, signrt::lexicon::Verdict::Wrong);
    assert_eq!(r.comment, comment);
    assert_eq!(r.reviewer, "Test Reviewer");
    assert_eq!(r.date.len(), 10);
    assert_eq!(
        file.get("A").unwrap().verdict,
        signrt::lexicon::Verdict::Right
    );
    assert_eq!(file.reviews.len(), 2);
    // Kept in the browser: a reload shows the same verdicts.
    b.navigate(&server.url("review.html")).unwrap();
    wait_ready(&mut b);
    b.wait_for(
        "document.getElementById('counts').textContent.startsWith('2 of ')",
        20,
    )
    .unwrap();
    assert_no_page_errors(&mut b);
    b.close();

    // A fresh browser (nothing stored) continues from the exported file.
    let mut b = launch(chromium, &work.join("profile-review-2"));
    b.open(&server.url("review.html"), W, H).unwrap();
    wait_ready(&mut b);
    b.wait_for(
        "document.getElementById('counts').textContent.startsWith('0 of ')",
        20,
    )
    .unwrap();
    b.set_file_input("#load", &exported).unwrap();
    b.wait_for(
        "document.getElementById('counts').textContent.startsWith('2 of ')",
        20,
    )
    .unwrap();
    let v = b.eval("signrt.reviewJson()['你好']").unwrap();
    assert_eq!(v["verdict"], "wrong");
    assert_eq!(v["comment"], comment);
    // A file that is no review file is refused and changes nothing.
    let bad = work.join("bad.toml");
    std::fs::write(&bad, "[review.\"你好\"]\nverdict = \"perfect\"\n").unwrap();
    b.set_file_input("#load", &bad).unwrap();
    let e = b
        .wait_for("document.getElementById('error').textContent", 20)
        .unwrap();
    assert!(
        e.as_str().unwrap().contains("not right, wrong or unsure"),
        "{e}"
    );
    assert!(b
        .eval("document.getElementById('counts').textContent")
        .unwrap()
        .as_str()
        .unwrap()
        .starts_with("2 of "));
    assert_no_page_errors(&mut b);
    b.close();
    exported
}

/// `signpack build` with a dictionary that names the exported review file.
fn build_with_review(review: &Path, work: &Path) {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let q = |p: PathBuf| format!("{:?}", p.display().to_string());
    // The sign files are those of the default dictionary, so the test follows it when they move.
    let default = std::fs::read_to_string(assets.join("default.toml")).unwrap();
    let signs_line = default
        .lines()
        .find(|l| l.starts_with("signs = "))
        .expect("assets/default.toml names its sign files on one `signs = [...]` line");
    let signs: Vec<String> = signs_line
        .split('"')
        .skip(1)
        .step_by(2)
        .map(|file| q(assets.join(file)))
        .collect();
    assert!(!signs.is_empty(), "no sign file in {signs_line}");
    let dict_path = work.join("dict.toml");
    std::fs::write(
        &dict_path,
        format!(
            "avatar = {}\nsigns = [{}]\nreview = {}\n",
            q(assets.join("avatar/mpfb2-body.srav")),
            signs.join(", "),
            q(review.to_path_buf())
        ),
    )
    .unwrap();
    let mut dict = signpack::dictionary::Dictionary::load(&dict_path).unwrap();
    assert_eq!(dict.reviews.reviews.len(), 2);
    // The reviewed words and the letters that spell 你好 (N-I H-A-O) are enough to check.
    let keep = ["你好", "A", "N", "I", "H", "O"];
    dict.entries.retain(|e| keep.contains(&e.gloss.as_str()));
    let options = signpack::build::BuildOptions {
        compress: signpack::compress::CompressOptions::default(),
        progress: false,
        jobs: 0,
    };
    let (bytes, report) = signpack::build::build_archive(&dict, &options).unwrap();
    assert_eq!(report.reviewed, (1, 1, 0));
    let archive = signrt::format::Archive::open(&bytes).unwrap();
    let lexicon = signrt::lexicon::Lexicon::parse(archive.lexicon_bytes().unwrap()).unwrap();
    let verdict = |g: &str| lexicon.verdict(archive.find_clip(g).unwrap() as u32);
    assert_eq!(verdict("你好"), Some(signrt::lexicon::Verdict::Wrong));
    assert_eq!(verdict("A"), Some(signrt::lexicon::Verdict::Right));
    assert_eq!(verdict("N"), None);
    let stats =
        signpack::stats::stats(&bytes, &signpack::stats::StatsOptions { source: None }).unwrap();
    assert_eq!(
        (stats.total.review.reviewed, stats.total.review.wrong),
        (2, 1)
    );
    // Judged wrong, so spelled when asked.
    let mut player = signrt::player::Player::new(&archive, None).unwrap();
    let tp = signrt::text::plan_text_with(
        &mut player,
        &lexicon,
        &archive,
        "你好",
        &signrt::plan::PlanOptions::default(),
        &signrt::text::TextOptions {
            spell_rejected: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(tp.glosses.iter().any(|g| g == "N-I"), "{:?}", tp.glosses);
}

#[test]
fn player_and_review_pages_in_headless_chromium() {
    let chromium = match prerequisites() {
        Ok(c) => c,
        Err(why) => {
            println!("{why}");
            return;
        }
    };
    let dir = site();
    let work = scratch("browser");
    player_page(&chromium, &dir, &work);
    let review = review_page(&chromium, &dir, &work);
    build_with_review(&review, &work);
    let _ = std::fs::remove_dir_all(&work);
}
