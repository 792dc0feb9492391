//! The shell commands of the project's documents (README.md, CONTRIBUTING.md, docs/*.md) that
//! call its binaries, read out of their fenced `sh` blocks, for the tests that run them as
//! written (`runtime/tests/doc_commands.rs` for `signrt`, `packer/tests/doc_commands.rs` for
//! `signpack`). Included by path (`#[path]`) from both, so there is one reader.
//!
//! A block whose first line is a comment beginning `# needs:` needs something a fresh clone does
//! not have (a phone, a Raspberry Pi, Python tools, the shared data): its commands are not read.
//! In the others, each line (a trailing `\` joins the next) that calls a binary, as
//! `cargo run [--release] -p signrt --`, `./target/release/signrt` or plain `signrt`, optionally
//! after `xvfb-run -a`, environment assignments and `printf '…' |` / `echo "…" |` for its
//! stdin, becomes a [`DocCommand`]. A line that goes on after the command (`&&`, `|`, `>`) is
//! marked `complex`: its flags are checked but it is not run.

use std::path::{Path, PathBuf};

/// One command of a document.
#[derive(Clone, Debug, PartialEq)]
pub struct DocCommand {
    /// The document and the line the command is on (1-based).
    pub file: PathBuf,
    pub line: usize,
    /// `signrt`, `signpack` or another binary's name (`signrt-site`).
    pub program: String,
    pub args: Vec<String>,
    /// What `printf`/`echo` pipes into it.
    pub stdin: Option<String>,
    /// Run under `xvfb-run -a`.
    pub xvfb: bool,
    /// Environment assignments before it (`LP_NUM_THREADS=0`).
    pub env: Vec<(String, String)>,
    /// The line does more than the command (a pipe after it, `&&`, a redirect, `taskset`).
    pub complex: bool,
}

impl DocCommand {
    /// `file:line: program args…`, for messages.
    pub fn describe(&self) -> String {
        format!(
            "{}:{}: {} {}",
            self.file.display(),
            self.line,
            self.program,
            self.args.join(" ")
        )
    }

    /// The subcommand (the first argument that is no option).
    pub fn subcommand(&self) -> Option<&str> {
        self.args
            .iter()
            .find(|a| !a.starts_with('-'))
            .map(String::as_str)
    }

    /// Each `--flag` it uses (without `=value`).
    pub fn flags(&self) -> Vec<&str> {
        self.args
            .iter()
            .filter(|a| a.starts_with("--") && a.len() > 2)
            .map(|a| a.split('=').next().unwrap_or(a))
            .collect()
    }
}

/// The repository's documents: README.md, CONTRIBUTING.md and every docs/*.md, sorted.
pub fn documents(repo: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = ["README.md", "CONTRIBUTING.md"]
        .iter()
        .map(|f| repo.join(f))
        .filter(|p| p.exists())
        .collect();
    let mut docs: Vec<PathBuf> = std::fs::read_dir(repo.join("docs"))
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    out.extend(docs);
    out
}

/// Every command of `text` (the document `file`).
pub fn commands_in(file: &Path, text: &str) -> Vec<DocCommand> {
    let mut out = Vec::new();
    let mut lines = text.lines().enumerate().peekable();
    while let Some((_, l)) = lines.next() {
        let fence = l.trim_start();
        let Some(lang) = fence.strip_prefix("```") else {
            continue;
        };
        let shell = matches!(lang.trim(), "sh" | "bash" | "shell" | "console");
        let mut first = true;
        let mut skip = !shell;
        let mut pending: Option<(usize, String)> = None;
        for (n, l) in lines.by_ref() {
            let t = l.trim();
            if t.starts_with("```") {
                break;
            }
            if first {
                first = false;
                if t.starts_with("# needs:") {
                    skip = true;
                }
            }
            if skip {
                continue;
            }
            let (start, mut joined) = pending.take().unwrap_or((n + 1, String::new()));
            if let Some(head) = t.strip_suffix('\\') {
                joined.push_str(head);
                joined.push(' ');
                pending = Some((start, joined));
                continue;
            }
            joined.push_str(t);
            if let Some(c) = parse_line(file, start, &joined) {
                out.push(c);
            }
        }
    }
    out
}

/// Every command of every document of `repo`.
pub fn all_commands(repo: &Path) -> Vec<DocCommand> {
    documents(repo)
        .iter()
        .flat_map(|f| {
            let text = std::fs::read_to_string(f).unwrap_or_default();
            let rel = f.strip_prefix(repo).unwrap_or(f).to_path_buf();
            commands_in(&rel, &text)
        })
        .collect()
}

/// Shell words of `s`: whitespace-separated, with '…' and "…" quoting (and \ escapes inside
/// double quotes); operators (`|`, `&&`, `>`, `;`) are words of their own when spaced.
fn words(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut started = false;
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\'' => {
                started = true;
                for c in chars.by_ref() {
                    if c == '\'' {
                        break;
                    }
                    cur.push(c);
                }
            }
            '"' => {
                started = true;
                while let Some(c) = chars.next() {
                    match c {
                        '"' => break,
                        '\\' => {
                            if let Some(n) = chars.next() {
                                cur.push(n);
                            }
                        }
                        c => cur.push(c),
                    }
                }
            }
            c if c.is_whitespace() => {
                if started {
                    out.push(std::mem::take(&mut cur));
                    started = false;
                }
            }
            c => {
                started = true;
                cur.push(c);
            }
        }
    }
    if started {
        out.push(cur);
    }
    out
}

/// The binary a word names, if it is one of the project's: `signrt`, `./target/release/signrt`,
/// `target/debug/signpack`, ….
fn binary_name(word: &str) -> Option<&str> {
    let name = word.rsplit('/').next().unwrap_or(word);
    let ok = matches!(name, "signrt" | "signpack" | "signrt-site");
    let path_ok = !word.contains('/') || word.contains("target/");
    (ok && path_ok).then_some(name)
}

fn parse_line(file: &Path, line: usize, text: &str) -> Option<DocCommand> {
    if text.starts_with('#') {
        return None;
    }
    let w = words(text);
    let mut i = 0;
    let mut stdin = None;
    let mut env = Vec::new();
    let mut xvfb = false;
    let mut complex = false;
    // printf '…' | / echo "…" |
    if matches!(w.first().map(String::as_str), Some("printf" | "echo")) {
        let bar = w.iter().position(|x| x == "|")?;
        let body = w[1..bar].join(" ");
        stdin = Some(if w[0] == "printf" {
            body.replace("\\n", "\n").replace("\\t", "\t")
        } else {
            body + "\n"
        });
        i = bar + 1;
    }
    while let Some((k, v)) = w.get(i).and_then(|x| x.split_once('=')) {
        if k.is_empty()
            || !k
                .chars()
                .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
        {
            break;
        }
        env.push((k.to_string(), v.to_string()));
        i += 1;
    }
    if w.get(i).map(String::as_str) == Some("xvfb-run") {
        xvfb = true;
        i += 1;
        while w.get(i).is_some_and(|x| x.starts_with('-')) {
            i += 1;
        }
    }
    if w.get(i).map(String::as_str) == Some("taskset") {
        complex = true;
        i += 3;
    }
    let program;
    if w.get(i).map(String::as_str) == Some("cargo")
        && w.get(i + 1).map(String::as_str) == Some("run")
    {
        // cargo run [--release] -p PKG [--bin BIN] [--features F] -- ARGS
        let dashes = w[i..].iter().position(|x| x == "--")? + i;
        let opts = &w[i + 2..dashes];
        let pkg = opts
            .iter()
            .position(|x| x == "-p")
            .and_then(|k| opts.get(k + 1))?;
        let bin = opts
            .iter()
            .position(|x| x == "--bin")
            .and_then(|k| opts.get(k + 1));
        if opts.iter().any(|x| x == "--example") {
            return None;
        }
        let name = bin.unwrap_or(pkg);
        program = binary_name(name)?.to_string();
        i = dashes + 1;
    } else {
        program = binary_name(w.get(i)?)?.to_string();
        i += 1;
    }
    let mut args = Vec::new();
    for x in &w[i..] {
        if matches!(
            x.as_str(),
            "|" | "&&" | "||" | ";" | ">" | ">>" | "2>" | "<"
        ) || x.starts_with('>')
        {
            complex = true;
            break;
        }
        args.push(x.clone());
    }
    Some(DocCommand {
        file: file.to_path_buf(),
        line,
        program,
        args,
        stdin,
        xvfb,
        env,
        complex,
    })
}

/// What became of one command in [`check`].
#[derive(Clone, Debug, PartialEq)]
pub enum Checked {
    /// Its subcommand and flags exist (`--help` lists them); not run, for the reason given.
    FlagsOnly(String),
    /// Run, and it succeeded in this many seconds.
    Ran(f64),
}

/// Checks `cmd` against the binary `bin`: its subcommand's `--help` must succeed and name every
/// flag the command uses; then, unless `not_run` gives a reason, the command runs as written from `repo`
/// (stdin and environment as the line gives them, under `xvfb-run -a` when it says so, `/tmp/`
/// paths moved into `scratch`), and must exit 0 within `timeout_s`. Not run (flags only): a
/// complex line, an `xvfb-run` line without xvfb-run installed, and a line that reads a
/// `/tmp/` file made by a command not run here (another binary's, or one too slow to run).
pub fn check(
    cmd: &DocCommand,
    bin: &Path,
    repo: &Path,
    scratch: &Path,
    not_run: Option<&str>,
    timeout_s: u64,
) -> Result<Checked, String> {
    use std::process::{Command, Stdio};
    let sub = cmd.subcommand();
    let mut help = Command::new(bin);
    help.args(sub).arg("--help");
    let out = help
        .output()
        .map_err(|e| format!("{}: cannot run {}: {e}", cmd.describe(), bin.display()))?;
    let text = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(format!(
            "{}: `{} --help` fails",
            cmd.describe(),
            sub.unwrap_or("")
        ));
    }
    for flag in cmd.flags() {
        if !text.contains(flag) {
            return Err(format!("{}: {flag} is not a flag of it", cmd.describe()));
        }
    }
    let scratch_path = |a: &str| match a.strip_prefix("/tmp/") {
        Some(rest) => scratch.join(rest).display().to_string(),
        None => a.to_string(),
    };
    let args: Vec<String> = cmd.args.iter().map(|a| scratch_path(a)).collect();
    if let Some(why) = not_run {
        return Ok(Checked::FlagsOnly(why.to_string()));
    }
    if cmd.complex {
        return Ok(Checked::FlagsOnly(
            "the line does more than the command".into(),
        ));
    }
    let has_xvfb = Command::new("xvfb-run")
        .arg("--help")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok();
    if cmd.xvfb && !has_xvfb {
        return Ok(Checked::FlagsOnly("xvfb-run is not installed".into()));
    }
    // An input in /tmp that this run has not made comes from another binary's command.
    let mut after_output_flag = false;
    for (raw, a) in cmd.args.iter().zip(&args) {
        let is_output = after_output_flag;
        after_output_flag = matches!(raw.as_str(), "-o" | "--output" | "--out" | "--face-csv");
        if raw.starts_with("/tmp/") && !is_output && !Path::new(a).exists() {
            return Ok(Checked::FlagsOnly(format!(
                "{raw} is made by a command not run here"
            )));
        }
    }
    // Outputs in /tmp go to the scratch folder; their folders exist as a user's /tmp does.
    for a in &args {
        if let Some(parent) = Path::new(a).parent().filter(|p| p.starts_with(scratch)) {
            let _ = std::fs::create_dir_all(parent);
        }
    }
    let mut c = if cmd.xvfb {
        let mut c = Command::new("xvfb-run");
        c.arg("-a").arg(bin);
        c
    } else {
        Command::new(bin)
    };
    c.args(&args)
        .current_dir(repo)
        .envs(cmd.env.iter().map(|(k, v)| (k.as_str(), v.as_str())))
        .stdin(if cmd.stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let t0 = std::time::Instant::now();
    let mut child = c
        .spawn()
        .map_err(|e| format!("{}: cannot start: {e}", cmd.describe()))?;
    if let (Some(input), Some(mut pipe)) = (&cmd.stdin, child.stdin.take()) {
        use std::io::Write;
        let _ = pipe.write_all(input.as_bytes());
    }
    // Read the output on threads so a full pipe cannot stall the child.
    let mut out_pipe = child.stdout.take();
    let mut err_pipe = child.stderr.take();
    let out_t = std::thread::spawn(move || {
        let mut s = Vec::new();
        if let Some(p) = out_pipe.as_mut() {
            let _ = std::io::Read::read_to_end(p, &mut s);
        }
        s
    });
    let err_t = std::thread::spawn(move || {
        let mut s = Vec::new();
        if let Some(p) = err_pipe.as_mut() {
            let _ = std::io::Read::read_to_end(p, &mut s);
        }
        s
    });
    let status = loop {
        if let Some(st) = child.try_wait().map_err(|e| e.to_string())? {
            break st;
        }
        if t0.elapsed().as_secs() > timeout_s {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!(
                "{}: still running after {timeout_s} s",
                cmd.describe()
            ));
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let (_, err) = (
        out_t.join().unwrap_or_default(),
        err_t.join().unwrap_or_default(),
    );
    if !status.success() {
        return Err(format!(
            "{}: exit {:?}: {}",
            cmd.describe(),
            status.code(),
            String::from_utf8_lossy(&err).lines().last().unwrap_or("")
        ));
    }
    Ok(Checked::Ran(t0.elapsed().as_secs_f64()))
}

/// Every command of `repo`'s documents that calls `program`, checked against the binary `bin`
/// ([`check`], each one's reason not to run from `not_run`, ten minutes at most for each run) with
/// a line each on stdout; `/tmp/` paths go to a scratch folder removed afterwards. Returns how
/// many there were, how many ran, and the failures.
pub fn check_program(
    repo: &Path,
    program: &str,
    bin: &Path,
    not_run: impl Fn(&DocCommand) -> Option<&'static str>,
) -> (usize, usize, Vec<String>) {
    let commands: Vec<DocCommand> = all_commands(repo)
        .into_iter()
        .filter(|c| c.program == program)
        .collect();
    let scratch =
        std::env::temp_dir().join(format!("{program}-doc-commands-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&scratch);
    let (mut ran, mut flags_only, mut failures) = (0, 0, Vec::new());
    for c in &commands {
        match check(c, bin, repo, &scratch, not_run(c), 600) {
            Ok(Checked::Ran(s)) => {
                ran += 1;
                println!("ran ({s:.1} s): {}", c.describe());
            }
            Ok(Checked::FlagsOnly(why)) => {
                flags_only += 1;
                println!("flags checked, not run ({why}): {}", c.describe());
            }
            Err(e) => failures.push(e),
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    println!("{ran} run, {flags_only} checked for their flags");
    (commands.len(), ran, failures)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_become_commands() {
        let doc = "text\n```sh\n# build\ncargo run --release -p signrt -- plan \"你好，我\"\n\
                   xvfb-run -a ./target/release/signrt play --headless --out /tmp/f/ \\\n  --view side \"你好\"\n\
                   printf '你好\\n谢谢\\n' | cargo run --release -p signrt -- play --simulate\n\
                   LP_NUM_THREADS=0 cargo test -p x\n\
                   cargo run -p signrt-web --bin signrt-site -- build\n\
                   signpack stats a.sign > out.txt\n```\n\
                   ```sh\n# needs: a phone\nsignrt plan x\n```\n";
        let c = commands_in(Path::new("d.md"), doc);
        assert_eq!(c.len(), 5, "{c:#?}");
        assert_eq!((c[0].program.as_str(), c[0].line), ("signrt", 4));
        assert_eq!(c[0].args, ["plan", "你好，我"]);
        assert!(
            c[1].xvfb
                && c[1]
                    .args
                    .ends_with(&["--view".to_string(), "side".into(), "你好".into()])
        );
        assert_eq!(c[1].flags(), ["--headless", "--out", "--view"]);
        assert_eq!(c[2].stdin.as_deref(), Some("你好\n谢谢\n"));
        assert_eq!(c[3].program, "signrt-site");
        assert!(c[4].complex && c[4].args == ["stats", "a.sign"]);
        assert_eq!(c[4].subcommand(), Some("stats"));
    }
}
