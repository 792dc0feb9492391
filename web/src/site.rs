//! Building the static site: the player compiled for `wasm32-unknown-unknown` (profile
//! `wasm-release`: opt-level "s", LTO, one codegen unit, stripped, panics abort), shrunk by
//! `wasm-opt -Oz` when binaryen is installed, next to the pages of `web/static/`, miniquad's
//! `gl.js` (from the miniquad crate's own source, so its version always matches the wasm) and the
//! default dictionary `assets/default.sign`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The wasm target.
pub const TARGET: &str = "wasm32-unknown-unknown";
/// The cargo profile of the site's wasm (workspace `Cargo.toml`).
pub const PROFILE: &str = "wasm-release";
/// `zip` pulls in getrandom, whose wasm32 backend needs wasm-bindgen's JS glue; the archive reader
/// never asks for randomness, so the wasm is built with getrandom's "unsupported" backend.
pub const WASM_CFG: &str = "--cfg=getrandom_backend=\"unsupported\"";
/// Pages and scripts copied from `web/static/`.
pub const STATIC_FILES: [&str; 4] = ["index.html", "review.html", "signrt.js", "style.css"];

#[derive(Debug, thiserror::Error)]
pub enum SiteError {
    #[error("the Rust target {TARGET} is not installed (rustup target add {TARGET})")]
    NoWasmTarget,
    #[error("`{command}` failed ({status}){stderr}")]
    Command {
        command: String,
        status: String,
        stderr: String,
    },
    #[error("cargo metadata: {0}")]
    Metadata(String),
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> SiteError + '_ {
    move |source| SiteError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Whether to run binaryen's `wasm-opt`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WasmOpt {
    /// When `wasm-opt` is on `PATH` (or `$WASM_OPT`); otherwise the wasm is used as built.
    Auto,
    Off,
}

#[derive(Clone, Debug)]
pub struct SiteOptions {
    pub out: PathBuf,
    pub wasm_opt: WasmOpt,
    /// Show cargo's progress (off: only its errors).
    pub verbose: bool,
}

/// One file of the site.
#[derive(Clone, Debug)]
pub struct SiteFile {
    pub name: String,
    pub bytes: u64,
    /// Size gzipped at level 9 (what a web server with compression sends).
    pub gzipped: u64,
}

#[derive(Clone, Debug)]
pub struct SiteReport {
    pub out: PathBuf,
    pub files: Vec<SiteFile>,
    /// The wasm's size as cargo built it, before `wasm-opt`.
    pub wasm_built_bytes: u64,
    /// `wasm-opt --version`, when it ran.
    pub wasm_opt: Option<String>,
    /// Why `wasm-opt` did not run or its output was not used, if it was looked for.
    pub wasm_opt_note: Option<String>,
}

impl SiteReport {
    pub fn file(&self, name: &str) -> Option<&SiteFile> {
        self.files.iter().find(|f| f.name == name)
    }

    pub fn to_table(&self) -> String {
        let mut s = format!("site in {}:\n", self.out.display());
        for f in &self.files {
            s += &format!(
                "  {:<18} {:>9} B  ({:>8} B gzipped)\n",
                f.name, f.bytes, f.gzipped
            );
        }
        s += &format!(
            "  wasm as built: {} B; {}\n",
            self.wasm_built_bytes,
            match (&self.wasm_opt, &self.wasm_opt_note) {
                (Some(v), _) => format!("shrunk by {v} -Oz"),
                (None, Some(n)) => n.clone(),
                (None, None) => "wasm-opt not used".into(),
            }
        );
        s
    }
}

/// The workspace root (this crate's parent folder).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("web/ is inside the workspace")
        .to_path_buf()
}

/// The default output folder, `web/dist`.
pub fn default_out() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("dist")
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())
}

/// Whether the standard library for [`TARGET`] is installed.
pub fn wasm_target_installed() -> bool {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(rustc)
        .args(["--print", "target-libdir", "--target", TARGET])
        .output();
    match out {
        Ok(o) if o.status.success() => {
            let dir = PathBuf::from(String::from_utf8_lossy(&o.stdout).trim());
            std::fs::read_dir(dir).is_ok_and(|mut d| {
                d.any(|e| e.is_ok_and(|e| e.file_name().to_string_lossy().starts_with("libstd-")))
            })
        }
        _ => false,
    }
}

/// The target folder cargo builds into (`$CARGO_TARGET_DIR`, else `target/` of the workspace).
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"))
}

fn run(mut cmd: Command, verbose: bool) -> Result<Vec<u8>, SiteError> {
    let shown = format!("{cmd:?}");
    if verbose {
        cmd.stderr(Stdio::inherit());
    } else {
        cmd.stderr(Stdio::piped());
    }
    let out = cmd
        .stdout(Stdio::piped())
        .output()
        .map_err(|e| SiteError::Command {
            command: shown.clone(),
            status: e.to_string(),
            stderr: String::new(),
        })?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let tail: Vec<&str> = err.lines().rev().take(20).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        return Err(SiteError::Command {
            command: shown,
            status: out.status.to_string(),
            stderr: if tail.is_empty() {
                String::new()
            } else {
                format!(":\n{}", tail.join("\n"))
            },
        });
    }
    Ok(out.stdout)
}

/// Build the player's wasm; returns its path.
pub fn build_wasm(verbose: bool) -> Result<PathBuf, SiteError> {
    if !wasm_target_installed() {
        return Err(SiteError::NoWasmTarget);
    }
    let root = workspace_root();
    let mut cmd = Command::new(cargo());
    cmd.args(["build", "--profile", PROFILE, "--target", TARGET])
        .args(["-p", "signrt-web", "--bin", "signrt-web"])
        .arg("--manifest-path")
        .arg(root.join("Cargo.toml"));
    if !verbose {
        cmd.arg("--quiet");
    }
    // The wasm's own flags, after whatever the caller set for every build.
    let mut flags: Vec<String> = match std::env::var("CARGO_ENCODED_RUSTFLAGS") {
        Ok(f) if !f.is_empty() => f.split('\x1f').map(str::to_string).collect(),
        _ => std::env::var("RUSTFLAGS")
            .unwrap_or_default()
            .split_whitespace()
            .map(str::to_string)
            .collect(),
    };
    flags.push(WASM_CFG.into());
    cmd.env_remove("RUSTFLAGS")
        .env("CARGO_ENCODED_RUSTFLAGS", flags.join("\x1f"))
        .env("CARGO_TARGET_DIR", target_dir());
    run(cmd, verbose)?;
    Ok(target_dir()
        .join(TARGET)
        .join(PROFILE)
        .join("signrt-web.wasm"))
}

/// miniquad's `gl.js`, from the miniquad crate the wasm was built with.
pub fn gl_js() -> Result<PathBuf, SiteError> {
    let root = workspace_root();
    let mut cmd = Command::new(cargo());
    cmd.args(["metadata", "--format-version", "1", "--manifest-path"])
        .arg(root.join("Cargo.toml"));
    let out = run(cmd, false)?;
    let meta: serde_json::Value =
        serde_json::from_slice(&out).map_err(|e| SiteError::Metadata(e.to_string()))?;
    let packages = meta["packages"]
        .as_array()
        .ok_or_else(|| SiteError::Metadata("no packages".into()))?;
    let manifest = packages
        .iter()
        .filter(|p| p["name"] == "miniquad")
        .filter_map(|p| p["manifest_path"].as_str())
        .next()
        .ok_or_else(|| SiteError::Metadata("miniquad is not a dependency".into()))?;
    let js = Path::new(manifest)
        .parent()
        .map(|d| d.join("js/gl.js"))
        .ok_or_else(|| SiteError::Metadata(format!("{manifest}: no folder")))?;
    if js.is_file() {
        Ok(js)
    } else {
        Err(SiteError::Metadata(format!(
            "{} is missing from the miniquad crate",
            js.display()
        )))
    }
}

fn find_wasm_opt() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("WASM_OPT") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join("wasm-opt"))
        .find(|p| p.is_file())
}

/// `wasm-opt -Oz` from `input` to `output`, with the wasm features Rust enables by default.
/// Returns its version, or why it did not run.
fn wasm_opt(input: &Path, output: &Path) -> Result<String, String> {
    let exe = find_wasm_opt().ok_or("wasm-opt not found (binaryen); the wasm is as built")?;
    let version = Command::new(&exe)
        .arg("--version")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .map_err(|e| format!("{}: {e}", exe.display()))?;
    let mut cmd = Command::new(&exe);
    cmd.arg("-Oz")
        .args([
            "--enable-bulk-memory",
            "--enable-mutable-globals",
            "--enable-nontrapping-float-to-int",
            "--enable-sign-ext",
            "--enable-multivalue",
            "--enable-reference-types",
        ])
        .arg(input)
        .arg("-o")
        .arg(output);
    run(cmd, false).map_err(|e| format!("{version} failed, the wasm is as built: {e}"))?;
    Ok(version)
}

fn gzipped_len(bytes: &[u8]) -> u64 {
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    let _ = gz.write_all(bytes);
    gz.finish().map(|v| v.len() as u64).unwrap_or(0)
}

/// Build the whole site into `options.out`.
pub fn build_site(options: &SiteOptions) -> Result<SiteReport, SiteError> {
    let wasm = build_wasm(options.verbose)?;
    let out = &options.out;
    std::fs::create_dir_all(out).map_err(io_err(out))?;
    let wasm_built_bytes = std::fs::metadata(&wasm).map_err(io_err(&wasm))?.len();
    let dest_wasm = out.join("signrt-web.wasm");
    let (mut wasm_opt_version, mut note) = (None, None);
    if options.wasm_opt == WasmOpt::Auto {
        let tmp = out.join("signrt-web.opt.wasm");
        match wasm_opt(&wasm, &tmp) {
            Ok(v) => {
                std::fs::rename(&tmp, &dest_wasm).map_err(io_err(&dest_wasm))?;
                wasm_opt_version = Some(v);
            }
            Err(e) => {
                let _ = std::fs::remove_file(&tmp);
                note = Some(e);
            }
        }
    }
    if wasm_opt_version.is_none() {
        std::fs::copy(&wasm, &dest_wasm).map_err(io_err(&dest_wasm))?;
    }
    let root = workspace_root();
    let static_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("static");
    let mut copies: Vec<(PathBuf, &str)> = STATIC_FILES
        .iter()
        .map(|f| (static_dir.join(f), *f))
        .collect();
    copies.push((gl_js()?, "gl.js"));
    copies.push((root.join("assets/default.sign"), "default.sign"));
    for (from, name) in &copies {
        let to = out.join(name);
        std::fs::copy(from, &to).map_err(io_err(from))?;
    }
    let mut files = Vec::new();
    for name in STATIC_FILES
        .iter()
        .copied()
        .chain(["gl.js", "signrt-web.wasm", "default.sign"])
    {
        let p = out.join(name);
        let bytes = std::fs::read(&p).map_err(io_err(&p))?;
        files.push(SiteFile {
            name: name.to_string(),
            bytes: bytes.len() as u64,
            gzipped: gzipped_len(&bytes),
        });
    }
    Ok(SiteReport {
        out: out.clone(),
        files,
        wasm_built_bytes,
        wasm_opt: wasm_opt_version,
        wasm_opt_note: note,
    })
}
