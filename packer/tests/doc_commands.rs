//! Every `signpack` command of README.md, CONTRIBUTING.md and docs/ works as written (issue 24):
//! its subcommand and flags exist, and the quick ones run from the repository root and succeed
//! (`stats`, `export`, and `build` of a few words with `--only`); the full build, `check` and
//! `skinning` are checked for their flags only (minutes in a debug build). Blocks marked
//! `# needs:` are left out (see `tests/src/doc_commands.rs`).

#[path = "../../tests/src/doc_commands.rs"]
mod doc_commands;

const BIN: &str = env!("CARGO_BIN_EXE_signpack");

#[test]
fn the_documents_signpack_commands_run_as_written() {
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let (commands, ran, failures) =
        doc_commands::check_program(&repo, "signpack", std::path::Path::new(BIN), |c| {
            match c.subcommand() {
                Some("stats" | "export") => None,
                // A preview of a few words runs; the whole dictionary takes minutes in a debug
                // build (and the test `default_dictionary` rebuilds it byte for byte).
                Some("build") if c.args.iter().any(|a| a == "--only") => None,
                Some("build") => Some("the whole dictionary: minutes in a debug build"),
                Some("check" | "skinning") => Some("over every entry: minutes in a debug build"),
                _ => Some("not a command this test runs"),
            }
        });
    assert!(
        commands >= 5,
        "{commands} signpack commands in the documents"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(ran >= 2, "only {ran} commands ran");
}
