//! `signrt-site` (host only): build the browser player's static site, serve it on 127.0.0.1,
//! and measure its frame rate in headless Chromium.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use crate::cdp::{find_chromium, Browser};
use crate::serve::Server;
use crate::site::{build_site, default_out, SiteOptions, WasmOpt};
use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "signrt-site",
    about = "The signrt player in a browser: build the static site, serve it, benchmark it"
)]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Build the browser player and review page as a static site.
    ///
    /// Input: this repository (the wasm is built for wasm32-unknown-unknown, profile
    /// wasm-release, then shrunk by wasm-opt -Oz when binaryen is installed) and the default
    /// dictionary. Output: the site folder (index.html, review.html, signrt.js, style.css,
    /// gl.js, signrt-web.wasm, default.sign), with each file's size, raw and gzipped.
    #[command(after_help = "Example:\n  cargo run -p signrt-web --bin signrt-site -- build")]
    Build {
        /// Output folder.
        #[arg(long, default_value_os_t = default_out())]
        out: PathBuf,
        /// Use the wasm as cargo built it, without wasm-opt.
        #[arg(long)]
        no_wasm_opt: bool,
        /// Show cargo's progress.
        #[arg(short, long)]
        verbose: bool,
    },
    /// Serve a built site on http://127.0.0.1:PORT/ until interrupted.
    ///
    /// Input: a built site folder. Output: the site over HTTP on 127.0.0.1 (any static file
    /// server does as well).
    #[command(after_help = "Example:\n  cargo run -p signrt-web --bin signrt-site -- serve")]
    Serve {
        #[arg(long, default_value_os_t = default_out())]
        dir: PathBuf,
        #[arg(long, default_value_t = 8080)]
        port: u16,
    },
    /// Frames per second of the player in headless Chromium.
    ///
    /// Input: a built site and Chromium. Output, on stdout: frames per second at 480×800 in
    /// Chromium's software WebGL for the benchmark sentence of `signrt bench` (20 words), drawn
    /// back to back with a one-pixel read-back after each frame, with and without the canvas's
    /// antialiasing; --json for one JSON object.
    #[command(
        after_help = "Example:\n  cargo run -p signrt-web --bin signrt-site -- bench --build"
    )]
    Bench {
        #[arg(long, default_value_os_t = default_out())]
        dir: PathBuf,
        /// Frames per run.
        #[arg(long, default_value_t = 300)]
        frames: u32,
        /// Build the site first.
        #[arg(long)]
        build: bool,
        /// One JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
}

/// The command's entry point.
pub fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("signrt-site: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Cmd::Build {
            out,
            no_wasm_opt,
            verbose,
        } => {
            let report = build_site(&SiteOptions {
                out,
                wasm_opt: if no_wasm_opt {
                    WasmOpt::Off
                } else {
                    WasmOpt::Auto
                },
                verbose,
            })
            .map_err(|e| e.to_string())?;
            print!("{}", report.to_table());
            Ok(())
        }
        Cmd::Serve { dir, port } => {
            if !dir.join("index.html").is_file() {
                return Err(format!(
                    "{}: no site here (build it with `signrt-site build`)",
                    dir.display()
                ));
            }
            let server = Server::start(&dir, port).map_err(|e| format!("port {port}: {e}"))?;
            println!(
                "serving {} on {} (player) and {} (review); Ctrl-C stops",
                dir.display(),
                server.url("index.html"),
                server.url("review.html")
            );
            server.wait();
            Ok(())
        }
        Cmd::Bench {
            dir,
            frames,
            build,
            json,
        } => {
            if build {
                let report = build_site(&SiteOptions {
                    out: dir.clone(),
                    wasm_opt: WasmOpt::Auto,
                    verbose: false,
                })
                .map_err(|e| e.to_string())?;
                eprint!("{}", report.to_table());
            }
            bench(&dir, frames, json)
        }
    }
}

fn bench(dir: &std::path::Path, frames: u32, json: bool) -> Result<(), String> {
    if !dir.join("index.html").is_file() {
        return Err(format!(
            "{}: no site here (build it with `signrt-site build`, or pass --build)",
            dir.display()
        ));
    }
    let exe = find_chromium().ok_or("no Chromium found (apt-get install chromium)")?;
    let version = std::process::Command::new(&exe)
        .arg("--version")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    let server = Server::start(dir, 0).map_err(|e| e.to_string())?;
    let profile = std::env::temp_dir().join(format!("signrt-bench-{}", std::process::id()));
    let mut results = Vec::new();
    for aa in [false, true] {
        let _ = std::fs::remove_dir_all(&profile);
        let mut b = Browser::launch(&exe, &profile, 1000, 1000).map_err(|e| e.to_string())?;
        b.timeout = Duration::from_secs(300);
        let url = server.url(&format!(
            "index.html?bench={frames}&aa={}&width=480&height=800",
            aa as u8
        ));
        b.open(&url, 1000, 1000).map_err(|e| e.to_string())?;
        let r = b
            .wait_for(
                "(() => { const s = typeof signrt !== 'undefined' && typeof wasm_exports !== 'undefined' && signrt.status(); \
                 return s && s.bench && s.bench.fps ? s : (s && s.error ? s : null); })()",
                600,
            )
            .map_err(|e| e.to_string())?;
        if let Some(e) = r.get("error").and_then(|e| e.as_str()) {
            return Err(format!("the page failed: {e}"));
        }
        let gl = b.eval("signrt.glRenderer()").map_err(|e| e.to_string())?;
        let got = b.eval("signrt.antialias()").map_err(|e| e.to_string())?;
        let samples = b.eval("signrt.samples()").map_err(|e| e.to_string())?;
        b.close();
        if got.as_bool() != Some(aa) {
            return Err(format!("asked for antialias {aa}, the canvas has {got}"));
        }
        let mut r = r;
        r["samples"] = samples;
        results.push((aa, r, gl.as_str().unwrap_or("").to_string()));
    }
    let _ = std::fs::remove_dir_all(&profile);
    if json {
        let runs: Vec<serde_json::Value> = results
            .iter()
            .map(|(aa, r, gl)| {
                serde_json::json!({ "antialias": aa, "samples": r["samples"], "bench": r["bench"],
                                    "renderer": gl, "canvas": r["canvas"] })
            })
            .collect();
        println!(
            "{}",
            serde_json::json!({ "chromium": version, "runs": runs })
        );
    } else {
        println!("{version}, headless, software WebGL 1 ({})", results[0].2);
        for (aa, r, _) in &results {
            let b = &r["bench"];
            println!(
                "  {}x{} canvas, antialias {:<3} ({} samples): {:>7.1} fps ({:.2} ms per frame, slowest {:.2} ms) over {} frames",
                b["width"],
                b["height"],
                if *aa { "on" } else { "off" },
                r["samples"],
                b["fps"].as_f64().unwrap_or(0.0),
                b["ms_per_frame"].as_f64().unwrap_or(0.0),
                b["max_ms"].as_f64().unwrap_or(0.0),
                b["frames"]
            );
        }
    }
    Ok(())
}
