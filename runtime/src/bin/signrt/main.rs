//! `signrt`: offline sign-language synthesis from the command line.
//!
//! - `signrt plan "TEXT"` prints the timeline (or, with no TEXT, plans each line of stdin);
//!   `--json` writes one JSON object per message.
//! - `signrt export "TEXT" -o OUT.bvh` writes the composed sentence as BVH, and its face as
//!   `OUT.face.csv` beside it.
//! - `signrt play`, `signrt bench`: see their modules.
//!
//! The dictionary is the archive given with `--dict`, else the one built into the binary.
//! Errors are one line on stderr and exit code 1.

mod bench_command;
mod play;

use std::io::{BufRead, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use signrt::export::{export_plan, face_csv_path};
use signrt::format::Archive;
use signrt::lexicon::Lexicon;
use signrt::mouthing::MouthingMode;
use signrt::plan::{ItemKind, PlanOptions};
use signrt::player::Player;
use signrt::text::{plan_text_with, TextOptions, TextPlan};

/// The dictionary compiled into the binary.
static DEFAULT_DICT: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../assets/default.sign"
));

#[derive(Parser, Debug)]
#[command(
    name = "signrt",
    version,
    about = "Offline sign-language synthesis: text → sign plan → poses → avatar"
)]
struct Cli {
    /// Dictionary archive (.sign) to use instead of the built-in one.
    #[arg(long, global = true, value_name = "ARCHIVE")]
    dict: Option<PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Segment and plan text; print the timeline of signs, letters, pauses and transitions.
    ///
    /// Input: the message (or each line of stdin). Output, on stdout: a table of the plan's items
    /// (start, duration, kind, gloss, source text), its non-manual markers and the syllables the
    /// mouth says; with --json one JSON object per message.
    #[command(after_help = "Examples:\n  signrt plan \"你好，我明天去北京。\"\n  \
                            echo \"你好\" | signrt plan --json")]
    Plan(PlanArgs),
    /// Plan text and write the composed motion as BVH, and the face's weights as CSV beside it.
    ///
    /// Input: the message. Output: OUT.bvh (the avatar's joints, frame by frame at --fps) and
    /// OUT.face.csv (a row per frame: time and the 52 face weights), for Blender or another
    /// animation tool.
    #[command(after_help = "Example:\n  signrt export \"谢谢\" -o thanks.bvh")]
    Export(ExportArgs),
    /// Play text on the avatar, in a window or to files.
    ///
    /// Input: the message (or, with no TEXT, each line of stdin in turn: a kiosk). Output: a
    /// window; with --headless, frames or a video (--out frames/ | out.mp4 | out.gif | out.y4m).
    #[command(after_help = "Examples:\n  signrt play \"你好\"\n  \
                            xvfb-run -a signrt play --headless --out hello.gif \"你好\"")]
    Play(play::PlayArgs),
    /// Benchmark the runtime: archive size, decode and pose times, CPU per frame, offscreen
    /// frames per second, peak heap (the same bench and JSON as the phone app's bench mode).
    ///
    /// Input: the dictionary (--dict or the built-in one). Output, on stdout: a table, or one
    /// JSON object with --json.
    #[command(after_help = "Example:\n  xvfb-run -a signrt bench --json --profile low-end")]
    Bench(bench_command::BenchArgs),
}

/// What `signrt` with no arguments prints: the most common commands.
const SHORT_USAGE: &str = "signrt: offline sign-language synthesis (text in, a signing avatar out)

  signrt play \"你好，我明天去北京。\"        sign a message in a window
  signrt play --headless --out out.mp4 \"你好\"   … to a video (under xvfb-run without a display)
  signrt plan \"你好\"                        print the timeline of signs

Commands: plan, export, play, bench. `signrt COMMAND --help` says more; `signrt --help` lists all.
";

#[derive(clap::Args, Debug)]
struct PlanArgs {
    /// The message. Without it, each line of stdin is planned as one message.
    text: Option<String>,
    /// Signing speed, clamped to 0.5..=2 (transitions and pauses scale by 1/S, signs by 1/√S).
    #[arg(long, default_value_t = 1.0, value_name = "S")]
    speed: f32,
    /// One JSON object per message: {"text", "items": [{"kind", "gloss", "src", "start_s",
    /// "dur_s"}], "nonmanual": [{"kind", "start_s", "dur_s"}], "mouthing": [{"syllable",
    /// "start_s", "dur_s"}], "duration_s"}; the items' "src" concatenate to "text". Non-manual
    /// kinds: brows-up, brows-down, head-forward, head-shake, head-nod. Mouthing: the pinyin
    /// syllables the mouth says, each inside its sign's stroke.
    #[arg(long)]
    json: bool,
    /// Spell words whose sign Deaf reviewers judged wrong (the archive's review verdicts)
    /// instead of signing them.
    #[arg(long)]
    spell_rejected: bool,
    /// How much the mouth says of the signed words (口型, from their pinyin): full (every
    /// syllable), reduced (each word's stressed syllable at half amplitude) or off.
    #[arg(long, default_value = "full", value_name = "full|reduced|off")]
    mouthing: MouthingMode,
}

#[derive(clap::Args, Debug)]
struct ExportArgs {
    /// The message.
    text: String,
    /// Output BVH file. The face goes to OUT.face.csv beside it (OUT without `.bvh`): a row per
    /// BVH frame, `time_s` then the 52 ARKit face channels' weights (0..1).
    #[arg(short, long, value_name = "OUT.bvh")]
    output: PathBuf,
    /// Face CSV path instead of OUT.face.csv.
    #[arg(long, value_name = "FACE.csv")]
    face_csv: Option<PathBuf>,
    /// Leave out the life layer (blinks, breathing): only the message's signs and non-manual
    /// markers. By default the files hold what `signrt play` shows for the text.
    #[arg(long)]
    no_life: bool,
    /// Frames per second of the BVH motion.
    #[arg(long, default_value_t = 30.0, value_name = "N")]
    fps: f32,
    /// Signing speed, clamped to 0.5..=2.
    #[arg(long, default_value_t = 1.0, value_name = "S")]
    speed: f32,
    /// Spell words whose sign Deaf reviewers judged wrong instead of signing them.
    #[arg(long)]
    spell_rejected: bool,
    /// How much the mouth says of the signed words (口型, from their pinyin): full (every
    /// syllable), reduced (each word's stressed syllable at half amplitude) or off.
    #[arg(long, default_value = "full", value_name = "full|reduced|off")]
    mouthing: MouthingMode,
}

fn main() -> ExitCode {
    if std::env::args_os().len() <= 1 {
        eprint!("{SHORT_USAGE}");
        return ExitCode::from(2);
    }
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 1 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("signrt: {}", e.replace('\n', " "));
            ExitCode::from(1)
        }
    }
}

fn run(cli: Cli) -> Result<(), String> {
    let owned;
    let (dict, name): (&[u8], String) = match &cli.dict {
        Some(path) => {
            let file = std::fs::File::open(path)
                .map_err(|e| format!("cannot read dictionary {}: {e}", path.display()))?;
            // Read in place, as the phone reads its APK asset: pages load as clips are decoded.
            // SAFETY: the map is read-only; a file truncated by another process while we run
            // could fault, which is the accepted trade-off of every mmap reader.
            owned = unsafe { memmap2::Mmap::map(&file) }
                .map_err(|e| format!("cannot map dictionary {}: {e}", path.display()))?;
            (&owned[..], path.display().to_string())
        }
        None => (DEFAULT_DICT, "built-in dictionary".to_string()),
    };
    match cli.command {
        Command::Plan(args) => cmd_plan(args, dict, &name),
        Command::Export(args) => cmd_export(args, dict, &name),
        Command::Play(args) => play::run(args, dict),
        Command::Bench(args) => bench_command::run(args, dict),
    }
}

fn with_dict<R>(
    dict: &[u8],
    name: &str,
    f: impl FnOnce(&Archive, &Lexicon, &mut Player) -> Result<R, String>,
) -> Result<R, String> {
    let archive = Archive::open(dict).map_err(|e| format!("{name}: not a sign archive: {e}"))?;
    let lex_bytes = archive
        .lexicon_bytes()
        .ok_or_else(|| format!("{name}: the archive has no lexicon entry"))?;
    let lexicon =
        Lexicon::parse(lex_bytes).map_err(|e| format!("{name}: bad lexicon entry: {e}"))?;
    let mut player = Player::new(&archive, None).map_err(|e| format!("{name}: {e}"))?;
    f(&archive, &lexicon, &mut player)
}

fn options(speed: f32) -> Result<PlanOptions, String> {
    if !speed.is_finite() {
        return Err(format!("--speed {speed} is not a finite number"));
    }
    Ok(PlanOptions {
        speed,
        ..PlanOptions::default()
    })
}

fn cmd_plan(args: PlanArgs, dict: &[u8], name: &str) -> Result<(), String> {
    let opts = options(args.speed)?;
    let text_opts = TextOptions {
        spell_rejected: args.spell_rejected,
        mouthing: args.mouthing,
    };
    with_dict(dict, name, |archive, lexicon, player| {
        let stdout = std::io::stdout();
        let mut out = std::io::BufWriter::new(stdout.lock());
        let mut one = |text: &str, out: &mut dyn Write| -> Result<(), String> {
            let tp = plan_text_with(player, lexicon, archive, text, &opts, &text_opts)
                .map_err(|e| format!("planning {text:?}: {e}"))?;
            let s = if args.json {
                json_line(text, &tp)
            } else {
                table(text, &tp)
            };
            out.write_all(s.as_bytes())
                .and_then(|_| out.flush())
                .map_err(|e| format!("writing output: {e}"))
        };
        match &args.text {
            Some(text) => one(text, &mut out),
            None => {
                let stdin = std::io::stdin();
                for (n, line) in stdin.lock().lines().enumerate() {
                    let line = line.map_err(|e| format!("reading stdin line {}: {e}", n + 1))?;
                    let line = line.strip_suffix('\r').unwrap_or(&line);
                    one(line, &mut out)?;
                }
                Ok(())
            }
        }
    })
}

fn cmd_export(args: ExportArgs, dict: &[u8], name: &str) -> Result<(), String> {
    if !(args.fps.is_finite() && args.fps > 0.0 && args.fps <= 1000.0) {
        return Err(format!("--fps {} must be in (0, 1000]", args.fps));
    }
    let opts = options(args.speed)?;
    let text_opts = TextOptions {
        spell_rejected: args.spell_rejected,
        mouthing: args.mouthing,
    };
    let exported = with_dict(dict, name, |archive, lexicon, player| {
        let tp = plan_text_with(player, lexicon, archive, &args.text, &opts, &text_opts)
            .map_err(|e| format!("planning {:?}: {e}", args.text))?;
        export_plan(player, &tp.plan, args.fps, !args.no_life).map_err(|e| format!("{name}: {e}"))
    })?;
    let face_path = args
        .face_csv
        .clone()
        .unwrap_or_else(|| face_csv_path(&args.output));
    if face_path == args.output {
        return Err(format!(
            "the face CSV would overwrite the BVH file {}",
            args.output.display()
        ));
    }
    std::fs::write(&args.output, exported.bvh)
        .map_err(|e| format!("cannot write {}: {e}", args.output.display()))?;
    std::fs::write(&face_path, exported.face_csv)
        .map_err(|e| format!("cannot write {}: {e}", face_path.display()))
}

fn kind_name(kind: ItemKind) -> &'static str {
    match kind {
        ItemKind::Sign => "sign",
        ItemKind::Synonym => "synonym",
        ItemKind::Spell => "spell",
        ItemKind::Omit => "omit",
        ItemKind::Pause => "pause",
        ItemKind::Skip => "skip",
        ItemKind::Transition => "transition",
    }
}

/// The gloss as shown: a fingerspelled item names its letter too (`ZH-A-NG [A]`).
fn shown_gloss(tp: &TextPlan, i: usize) -> String {
    match tp.letters[i] {
        Some(l) => format!("{} [{}]", tp.glosses[i], l.name()),
        None => tp.glosses[i].clone(),
    }
}

fn table(text: &str, tp: &TextPlan) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "{text}");
    let _ = writeln!(
        s,
        "{:>8} {:>7}  {:<10}  {:<16}  src",
        "start_s", "dur_s", "kind", "gloss"
    );
    for (i, it) in tp.plan.items.iter().enumerate() {
        let src = text.get(it.src.clone()).unwrap_or("");
        let _ = writeln!(
            s,
            "{:>8.3} {:>7.3}  {:<10}  {}  {}",
            it.start,
            it.dur,
            kind_name(it.kind),
            pad(&shown_gloss(tp, i), 16),
            json_string(src)
        );
    }
    if !tp.plan.nonmanual.is_empty() {
        let _ = writeln!(s, "{:>8} {:>7}  non-manual", "start_s", "dur_s");
        for nm in &tp.plan.nonmanual {
            let _ = writeln!(s, "{:>8.3} {:>7.3}  {}", nm.start, nm.dur, nm.kind.name());
        }
    }
    if !tp.plan.mouthing.syllables.is_empty() {
        let _ = writeln!(s, "{:>8} {:>7}  mouthing", "start_s", "dur_s");
        for m in &tp.plan.mouthing.syllables {
            let _ = writeln!(s, "{:>8.3} {:>7.3}  {}", m.start, m.dur, m.syllable);
        }
    }
    let _ = writeln!(
        s,
        "duration {:.3} s, {} items{}",
        tp.plan.duration,
        tp.plan.items.len(),
        if tp.plan.truncated {
            " (truncated)"
        } else {
            ""
        }
    );
    s.push('\n');
    s
}

/// `s` padded with spaces to `width` terminal columns (wide CJK characters and emoji take two).
fn pad(s: &str, width: usize) -> String {
    let cols: usize = s
        .chars()
        .map(|c| {
            let u = c as u32;
            let wide = (0x1100..=0x115f).contains(&u)
                || (0x2e80..=0xa4cf).contains(&u)
                || (0xac00..=0xd7a3).contains(&u)
                || (0xf900..=0xfaff).contains(&u)
                || (0xfe30..=0xfe4f).contains(&u)
                || (0xff00..=0xff60).contains(&u)
                || (0xffe0..=0xffe6).contains(&u)
                || (0x1f300..=0x1faff).contains(&u)
                || (0x20000..=0x3fffd).contains(&u);
            if wide {
                2
            } else {
                1
            }
        })
        .sum();
    format!("{s}{}", " ".repeat(width.saturating_sub(cols)))
}

/// One message as `--json` writes it (field names are an interface: add, don't rename).
#[derive(serde::Serialize)]
struct MessageJson<'a> {
    text: &'a str,
    items: Vec<ItemJson<'a>>,
    nonmanual: Vec<NonManualJson>,
    mouthing: Vec<MouthingJson<'a>>,
    duration_s: f32,
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    truncated: bool,
}

#[derive(serde::Serialize)]
struct ItemJson<'a> {
    kind: &'static str,
    gloss: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    letter: Option<&'static str>,
    src: &'a str,
    start_s: f32,
    dur_s: f32,
}

#[derive(serde::Serialize)]
struct MouthingJson<'a> {
    syllable: &'a str,
    start_s: f32,
    dur_s: f32,
}

#[derive(serde::Serialize)]
struct NonManualJson {
    kind: &'static str,
    start_s: f32,
    dur_s: f32,
}

/// One message as a line of JSON (serde_json: non-finite numbers are `null`).
fn json_line(text: &str, tp: &TextPlan) -> String {
    let message = MessageJson {
        text,
        items: tp
            .plan
            .items
            .iter()
            .enumerate()
            .map(|(i, it)| ItemJson {
                kind: kind_name(it.kind),
                gloss: &tp.glosses[i],
                letter: tp.letters[i].map(|l| l.name()),
                src: text.get(it.src.clone()).unwrap_or(""),
                start_s: it.start,
                dur_s: it.dur,
            })
            .collect(),
        nonmanual: tp
            .plan
            .nonmanual
            .iter()
            .map(|nm| NonManualJson {
                kind: nm.kind.name(),
                start_s: nm.start,
                dur_s: nm.dur,
            })
            .collect(),
        mouthing: tp
            .plan
            .mouthing
            .syllables
            .iter()
            .map(|m| MouthingJson {
                syllable: &m.syllable,
                start_s: m.start,
                dur_s: m.dur,
            })
            .collect(),
        duration_s: tp.plan.duration,
        truncated: tp.plan.truncated,
    };
    let mut s = serde_json::to_string(&message).expect("plain structs serialise");
    s.push('\n');
    s
}

/// `s` as a JSON string literal.
pub(crate) fn json_string(s: &str) -> String {
    serde_json::Value::from(s).to_string()
}
