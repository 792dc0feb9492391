//! Every `signpack` command of README.md, CONTRIBUTING.md and docs/ works as written (issue 24):
//! its subcommand and flags exist, and the quick ones run from the repository root and succeed
//! (`stats`, `export`, and `build` of a few words with `--only`); the full build, `check` and
//! `skinning` are checked for their flags only (minutes in a debug build). Blocks marked
//! `# needs:` are left out (see `tests/src/doc_commands.rs`).

#[path = "../../tests/src/doc_commands.rs"]
mod doc_commands;

use doc_commands::{all_commands, check, Checked};

const BIN: &str = env!("CARGO_BIN_EXE_signpack");

#[test]
fn the_documents_signpack_commands_run_as_written() {
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let commands: Vec<_> = all_commands(&repo)
        .into_iter()
        .filter(|c| c.program == "signpack")
        .collect();
    assert!(
        commands.len() >= 5,
        "{} signpack commands in the documents",
        commands.len()
    );
    let scratch =
        std::env::temp_dir().join(format!("signpack-doc-commands-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    let (mut ran, mut flags_only, mut failures) = (0, 0, Vec::new());
    for c in &commands {
        let not_run = match c.subcommand() {
            Some("stats" | "export") => None,
            // A preview of a few words runs; the whole dictionary takes minutes in a debug build
            // (and the test `default_dictionary` rebuilds it byte for byte).
            Some("build") if c.args.iter().any(|a| a == "--only") => None,
            Some("build") => Some("the whole dictionary: minutes in a debug build"),
            Some("check" | "skinning") => Some("over every entry: minutes in a debug build"),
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
    assert!(ran >= 2, "only {ran} commands ran");
}
