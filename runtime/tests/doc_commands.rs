//! Every `signrt` command of README.md, CONTRIBUTING.md and docs/ works as written (issue 24): its
//! subcommand and flags exist, and the quick ones run from the repository root and succeed
//! (`plan`, `export`, `play --headless` under xvfb-run, `play --simulate`); `bench` is checked for
//! its flags only (it takes minutes). Blocks marked `# needs:` are left out (see
//! `tests/src/doc_commands.rs`).

#[path = "../../tests/src/doc_commands.rs"]
mod doc_commands;

use doc_commands::{all_commands, check, Checked};

const BIN: &str = env!("CARGO_BIN_EXE_signrt");

#[test]
fn the_documents_signrt_commands_run_as_written() {
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let commands: Vec<_> = all_commands(&repo)
        .into_iter()
        .filter(|c| c.program == "signrt")
        .collect();
    assert!(
        commands.len() >= 10,
        "{} signrt commands in the documents",
        commands.len()
    );
    let scratch = std::env::temp_dir().join(format!("signrt-doc-commands-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    let (mut ran, mut flags_only, mut failures) = (0, 0, Vec::new());
    for c in &commands {
        let not_run = match c.subcommand() {
            Some("plan" | "export") => None,
            Some("play")
                if c.args
                    .iter()
                    .any(|a| a == "--headless" || a == "--simulate") =>
            {
                None
            }
            Some("play") => Some("a window: it needs a display and a person to close it"),
            Some("bench") => Some("the benchmark takes minutes"),
            _ => Some("not a command this test runs"),
        };
        match check(c, std::path::Path::new(BIN), &repo, &scratch, not_run, 600) {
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
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(ran >= 5, "only {ran} commands ran");
}
