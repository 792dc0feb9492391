//! `signpack`: build, inspect and export signrt dictionary archives.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use signpack::build::BuildOptions;
use signpack::check::{check, CheckOptions};
use signpack::compress::{CompressOptions, Reduction};
use signpack::stats::{stats, StatsOptions};

#[derive(Parser)]
#[command(
    name = "signpack",
    version,
    about = "Builds signrt sign-dictionary archives from sign descriptions and recordings"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum ReductionArg {
    /// Drop frames while the SLERP reconstruction stays within the tolerance (default).
    Error,
    /// The reference method: drop the fraction --drop of frames with the smallest weight Q_i.
    Weight,
}

#[derive(Subcommand)]
enum Command {
    /// Build an archive from a dictionary file (TOML) or a folder of .bvh / .pose files.
    ///
    /// Input: a dictionary TOML (sign descriptions, the avatar, the lexicon; assets/signs/README.md)
    /// or a folder of recordings, one word per file named by the word (.pose landmarks are solved
    /// onto the avatar). Output: one .sign archive (-o), with a line per clip on stderr and the
    /// totals and build time at the end.
    #[command(
        after_help = "Examples:\n  signpack build assets/default.toml -o assets/default.sign\n  \
                            signpack build assets/default.toml --only 明天,知道 -o /tmp/preview.sign\n  \
                            signpack build recordings/ --index recordings/index.csv -o mine.sign"
    )]
    Build {
        /// Dictionary TOML file, or a folder of recordings (.bvh, .pose, or .mp4 / .mov / .webm
        /// videos read with pose-format's video_to_pose), one word per file named by its stem.
        source: PathBuf,
        /// Archive to write (replaced atomically).
        #[arg(short, long)]
        output: PathBuf,
        /// Max error of any joint's virtual vertices (3 cm out along X and Y), millimetres.
        #[arg(long, default_value_t = 1.0)]
        tolerance_mm: f32,
        /// How keyframes are chosen.
        #[arg(long, value_enum, default_value_t = ReductionArg::Error)]
        reduction: ReductionArg,
        /// With --reduction weight: the fraction of frames to drop (0 to 1).
        #[arg(long, default_value_t = 0.5)]
        drop: f64,
        /// No per-clip progress lines.
        #[arg(short, long)]
        quiet: bool,
        /// Clips made at once (threads); default one per core.
        #[arg(short, long, default_value_t = 0)]
        jobs: usize,
        /// Build only these words (comma-separated) and their synonyms: a preview of a few signs
        /// to look at (`--only 明天,知道`); the archive is not the dictionary's.
        #[arg(long, value_delimiter = ',')]
        only: Vec<String>,
        /// For a folder of recordings: a CSV naming each recording's word (columns file or file
        /// stem, word, and optionally signer, view, variant), so a dataset named by ids builds
        /// without renaming.
        #[arg(long, value_name = "FILE.csv")]
        index: Option<PathBuf>,
        /// For a folder with several recordings of a word: take this signer's (a name from the
        /// index) or the N-th (1-based, in file-name order) instead of the steadiest.
        #[arg(long, value_name = "NAME|N")]
        signer: Option<String>,
    },
    /// Sizes of an archive: per clip and in total, frames kept, bytes, ratio against raw.
    ///
    /// Input: an archive (and with --source the dictionary it was built from). Output, on
    /// stdout: per clip and in total, frames kept, bytes, bytes per second, ratio against raw,
    /// and the error against the source when --source is given; --json for one JSON object.
    #[command(after_help = "Example:\n  signpack stats assets/default.sign")]
    Stats {
        archive: PathBuf,
        /// The dictionary the archive was built from, to measure errors against.
        #[arg(long)]
        source: Option<PathBuf>,
        /// One JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// How the avatar's skin deforms over every frame of every clip.
    ///
    /// Input: an archive (and optionally another avatar). Output, on stdout: the skinned
    /// triangles' edge stretch against rest (p99, max) and the count of inverted triangles (see
    /// `skin_quality.rs`); --json for one JSON object.
    #[command(after_help = "Example:\n  signpack skinning assets/default.sign")]
    Skinning {
        archive: PathBuf,
        /// Measure this avatar (`.srav`) instead of the archive's own.
        #[arg(long)]
        avatar: Option<PathBuf>,
        /// One JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// How the archive's signing looks, measured; and, with --reference, against the national
    /// dictionary.
    ///
    /// Input: an archive, and optionally its source dictionary (--source), sentences to plan
    /// (--sentences), real signers' .pose files (--real-pose) and the national dictionary's
    /// database (--reference). Per entry and in total: the elbow's
    /// rise (median, max), the contact point's distance from its place and the hand's orientation
    /// error at the holds (with --source), joint-limit violations; over planned sentences (with
    /// --sentences), frames with an elbow above the shoulder, wrist speed and jerk at the
    /// planner's seams against inside signs, seconds per Han character and per spelled letter;
    /// real signers' figures beside them (with --real-pose). Ends with issue #10's targets, each
    /// met or not; exits non-zero when one is not met and --strict is given. Output, on stdout:
    /// tables, or one JSON object with --json.
    #[command(
        after_help = "Example:\n  signpack check assets/default.sign --source assets/default.toml"
    )]
    Check {
        archive: PathBuf,
        /// The dictionary the archive was built from: where each hand should be and how it
        /// should be turned (the contact and orientation figures need it).
        #[arg(long)]
        source: Option<PathBuf>,
        /// A text corpus to plan and play at speed 1, one message per line (repeatable).
        #[arg(long)]
        sentences: Vec<PathBuf>,
        /// Take this tab-separated column of each corpus line (1-based), e.g. 2 for Tatoeba's
        /// Chinese sentences or the SMS corpus' messages.
        #[arg(long)]
        column: Option<usize>,
        /// Skip each corpus' first line (a header).
        #[arg(long)]
        header: bool,
        /// Plan at most this many messages of each corpus, evenly spread over it.
        #[arg(long)]
        max_sentences: Option<usize>,
        /// MediaPipe .pose files (or folders of them) of real signers, measured the same way.
        #[arg(long)]
        real_pose: Vec<PathBuf>,
        /// The national CSL dictionary (SQLite, ../shared/data/reference/csl-dictionary.db):
        /// every entry of --source compared with the sign its source cites (`ref = ID`) on hands,
        /// place, handshape, repetition and parts, per entry and in total (needs --source).
        #[arg(long)]
        reference: Option<PathBuf>,
        /// One JSON object instead of a table.
        #[arg(long)]
        json: bool,
        /// Exit with status 1 when a target is not met.
        #[arg(long)]
        strict: bool,
    },
    /// Draft sign descriptions from the national CSL dictionary's descriptions.
    ///
    /// Input: words, and the dictionary's database (../shared/data/reference, or --reference).
    /// Output, on stdout: for each WORD, read from its official description (打法) in
    /// 《国家通用手语词典》, a description in this project's TOML format
    /// (assets/signs/README.md), with every clause the reader could not read marked by a comment
    /// that quotes it. A draft is where an entry starts: look at the dictionary's drawing and
    /// the rendered sign, correct it, and delete the marks (they quote the book, which must never
    /// be committed).
    #[command(after_help = "Example:\n  signpack draft 明天 知道")]
    Draft {
        /// Words of the dictionary to draft; `WORD/2` drafts the word's second sign (②).
        words: Vec<String>,
        /// The dictionary's database (SQLite); default ../shared/data/reference/csl-dictionary.db.
        #[arg(long)]
        reference: Option<PathBuf>,
        /// Which of a word's signs (①②…, 1-based) where it has several; default the first.
        #[arg(long)]
        variant: Option<u32>,
        /// The dictionary (TOML) whose entries a part may name as a whole sign
        /// (`sign = "医生"`); default assets/default.toml where it exists.
        #[arg(long)]
        dictionary: Option<PathBuf>,
        /// Also print each clause with what was read of it.
        #[arg(long)]
        clauses: bool,
        /// Print the descriptions only, without the comments that mark unread clauses (and quote
        /// them): for a file the entries are then corrected in by hand.
        #[arg(long)]
        no_marks: bool,
        /// Instead of drafting words: the reader's coverage over every sign of the dictionary
        /// (signs drafted with no unread clause, clauses read) and its most frequent unread
        /// phrases.
        #[arg(long)]
        coverage: bool,
    },
    /// Write one word's decoded clip as BVH (and its face as CSV).
    ///
    /// Input: an archive and a word. Output: OUT.bvh with the source's frame count and frame
    /// time; a clip with a face also gets OUT.face.csv beside it (a row per frame, the 52 face
    /// weights).
    #[command(after_help = "Example:\n  signpack export assets/default.sign 你好 -o nihao.bvh")]
    Export {
        archive: PathBuf,
        word: String,
        #[arg(short, long)]
        output: PathBuf,
    },
}

/// What `signpack` with no arguments prints: the most common commands.
const SHORT_USAGE: &str = "signpack: builds signrt dictionary archives (sign descriptions or recordings in, one .sign out)

  signpack build assets/default.toml -o assets/default.sign   build the default dictionary
  signpack build recordings/ -o mine.sign                     a folder of .pose/.bvh files, one word each
  signpack check assets/default.sign                          how the signing looks, measured

Commands: build, stats, skinning, check, draft, export. `signpack COMMAND --help` says more.
";

fn main() -> ExitCode {
    if std::env::args_os().len() <= 1 {
        eprint!("{SHORT_USAGE}");
        return ExitCode::from(2);
    }
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("signpack: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<(), Box<dyn std::error::Error>> {
    match cli.command {
        Command::Build {
            source,
            output,
            tolerance_mm,
            reduction,
            drop,
            quiet,
            jobs,
            only,
            index,
            signer,
        } => {
            if !(tolerance_mm.is_finite() && tolerance_mm > 0.0) {
                return Err("--tolerance-mm must be a positive number".into());
            }
            if !(0.0..=1.0).contains(&drop) {
                return Err("--drop must lie between 0 and 1".into());
            }
            let options = BuildOptions {
                compress: CompressOptions {
                    tolerance_m: tolerance_mm / 1000.0,
                    reduction: match reduction {
                        ReductionArg::Error => Reduction::ErrorBounded,
                        ReductionArg::Weight => Reduction::Weight { drop },
                    },
                    ..Default::default()
                },
                progress: !quiet,
                jobs,
            };
            let only = (!only.is_empty()).then_some(only.as_slice());
            let recording = signpack::recordings::RecordingOptions {
                index,
                signer,
                progress: !quiet,
            };
            let report =
                signpack::build::build_recordings(&source, &output, &options, only, &recording)?;
            if !report.unmatched_reviews.is_empty() {
                eprintln!(
                    "warning: the review file judges {} gloss(es) the dictionary does not have (not stored): {}",
                    report.unmatched_reviews.len(),
                    report.unmatched_reviews.join(", ")
                );
            }
            let (right, wrong, unsure) = report.reviewed;
            if right + wrong + unsure > 0 {
                eprintln!(
                    "review: {} of {} signs reviewed ({right} right, {wrong} wrong, {unsure} unsure)",
                    right + wrong + unsure,
                    report.clips.len()
                );
            }
            let seconds: f64 = report.clips.iter().map(|c| c.seconds).sum();
            let max = report
                .clips
                .iter()
                .map(|c| c.max_error_m)
                .fold(0.0, f32::max);
            eprintln!(
                "wrote {}: {} words, {} B ({:.0} B/s of motion), max error {:.3} mm, in {:.1} s on {} threads",
                output.display(),
                report.clips.len(),
                report.archive_bytes,
                report.archive_bytes as f64 / seconds.max(1e-9),
                max * 1000.0,
                report.seconds,
                report.threads
            );
        }
        Command::Stats {
            archive,
            source,
            json,
        } => {
            let bytes =
                std::fs::read(&archive).map_err(|e| format!("{}: {e}", archive.display()))?;
            let report = stats(&bytes, &StatsOptions { source })?;
            if json {
                println!("{}", report.to_json());
            } else {
                print!("{}", report.to_table());
            }
        }
        Command::Skinning {
            archive,
            avatar,
            json,
        } => {
            let bytes =
                std::fs::read(&archive).map_err(|e| format!("{}: {e}", archive.display()))?;
            let avatar = match &avatar {
                Some(p) => {
                    let b = std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()))?;
                    Some(signrt::Avatar::decode(&b).map_err(|e| format!("{}: {e}", p.display()))?)
                }
                None => None,
            };
            let q = signpack::skin_quality::measure(&bytes, avatar.as_ref())?;
            if json {
                println!("{}", q.to_json());
            } else {
                print!("{}", q.to_table());
            }
        }
        Command::Check {
            archive,
            source,
            sentences,
            column,
            header,
            max_sentences,
            real_pose,
            reference,
            json,
            strict,
        } => {
            let bytes =
                std::fs::read(&archive).map_err(|e| format!("{}: {e}", archive.display()))?;
            let options = CheckOptions {
                source,
                sentences,
                column,
                header,
                max_sentences,
                real_pose,
                reference,
            };
            let report = check(&bytes, &options)?;
            if json {
                println!("{}", report.to_json());
            } else {
                print!("{}", report.to_table());
            }
            let missed = report.targets.iter().filter(|t| !t.met).count();
            if strict && missed > 0 {
                return Err(format!("{missed} of {} targets not met", report.targets.len()).into());
            }
        }
        Command::Draft {
            words,
            reference,
            variant,
            dictionary,
            clauses,
            no_marks,
            coverage,
        } => {
            let path = reference.unwrap_or_else(signpack::reference::default_path);
            let reference = signpack::reference::Reference::open(&path)?;
            if coverage {
                print!("{}", signpack::draft::coverage_report(&reference, 40));
                return Ok(());
            }
            if words.is_empty() {
                return Err(
                    "give the words to draft (signpack draft 明天 知道), or --coverage".into(),
                );
            }
            let dict_path = dictionary.or_else(|| {
                let p = PathBuf::from("assets/default.toml");
                p.is_file().then_some(p)
            });
            let glosses: Vec<String> = match dict_path {
                Some(p) => signpack::dictionary::Dictionary::load(&p)?
                    .entries
                    .into_iter()
                    .map(|e| e.gloss)
                    .collect(),
                None => Vec::new(),
            };
            let ctx =
                signpack::draft::DraftContext::new(&reference, glosses.iter().map(String::as_str));
            let mut failed = Vec::new();
            for spec in &words {
                let (word, variant) = match spec.rsplit_once('/') {
                    Some((w, k)) if k.parse::<u32>().is_ok() => (w, k.parse().ok()),
                    _ => (spec.as_str(), variant),
                };
                match signpack::draft::draft_word(&reference, word, variant, &ctx) {
                    Ok(d) => {
                        if clauses {
                            for (k, part) in d.parts.iter().enumerate() {
                                for (i, c) in part.clauses.iter().enumerate() {
                                    let mark = if c.unread.is_empty() {
                                        "read"
                                    } else {
                                        "UNREAD"
                                    };
                                    println!(
                                        "# {}.{} {mark}: 「{}」 {:?}",
                                        k + 1,
                                        i + 1,
                                        c.text,
                                        c.facts
                                    );
                                }
                            }
                        }
                        println!("{}", d.to_toml(!no_marks));
                    }
                    Err(e) => {
                        eprintln!("signpack draft: {e}");
                        failed.push(word.to_string());
                    }
                }
            }
            if !failed.is_empty() {
                return Err(
                    format!("{} of {} words not drafted", failed.len(), words.len()).into(),
                );
            }
        }
        Command::Export {
            archive,
            word,
            output,
        } => {
            let bytes =
                std::fs::read(&archive).map_err(|e| format!("{}: {e}", archive.display()))?;
            let a = signrt::format::Archive::open(&bytes)?;
            let i = a
                .find_clip(&word)
                .ok_or_else(|| format!("{}: no word {word:?}", archive.display()))?;
            let clip = a.decode_clip(i)?;
            let bvh = signrt::export::clip_bvh(a.skeleton(), &clip);
            let text = bvh.to_text(signrt::bvh::Numbers::Exact);
            signpack::build::write_atomic(&output, text.as_bytes())?;
            if clip.has_face() {
                let csv = signrt::export::clip_face_csv(&clip);
                let path = signrt::export::face_csv_path(&output);
                signpack::build::write_atomic(&path, csv.as_bytes())?;
            }
        }
    }
    Ok(())
}
