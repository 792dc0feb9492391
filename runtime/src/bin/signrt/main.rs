//! TEMPORARY main for the `play` branch: dispatches `play` and `bench` only. The CLI branch's
//! main.rs (with `plan` / `export`) replaces this file at merge; keep logic in play.rs / bench.rs.

mod bench;
mod play;

use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(name = "signrt", about = "Offline sign-language synthesis")]
struct Cli {
    /// Dictionary archive (default: the built-in demo archive with the avatar, `write` builds).
    #[arg(long, global = true)]
    dict: Option<PathBuf>,
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand, Debug)]
enum Cmd {
    Play(play::PlayArgs),
    Bench(bench::BenchArgs),
}

fn demo_dict() -> Result<Vec<u8>, String> {
    #[cfg(feature = "write")]
    {
        let s = signrt::testkit::skeleton();
        let (_, bytes) = signrt::testkit::demo_archive();
        let a = signrt::format::Archive::open(&bytes).map_err(|e| e.to_string())?;
        let mut w = signrt::format::ArchiveWriter::new(s);
        for (i, c) in a.clips().iter().enumerate() {
            w.clips.push(signrt::format::ClipRecord {
                gloss: c.gloss.clone(),
                part_of_speech: c.part_of_speech.clone(),
                frame_count: c.frame_count,
                span: c.span,
                data: a.clip_bytes(i).to_vec(),
            });
        }
        w.avatar = Some(
            include_bytes!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../assets/avatar/mpfb2-body.srav"
            ))
            .to_vec(),
        );
        w.to_bytes().map_err(|e| e.to_string())
    }
    #[cfg(not(feature = "write"))]
    Err("no --dict given (the demo dictionary needs a `write` build)".into())
}

fn main() {
    let cli = Cli::parse();
    let dict = match &cli.dict {
        Some(p) => std::fs::read(p).map_err(|e| format!("{}: {e}", p.display())),
        None => demo_dict(),
    };
    let r = dict.and_then(|d| match cli.cmd {
        Cmd::Play(a) => play::run(a, &d),
        Cmd::Bench(a) => bench::run(a, &d),
    });
    if let Err(e) = r {
        eprintln!("signrt: {e}");
        std::process::exit(1);
    }
}
