//! Every `signrt` command of README.md, CONTRIBUTING.md and docs/ works as written (issue 24): its
//! subcommand and flags exist, and the quick ones run from the repository root and succeed
//! (`plan`, `export`, `play --headless` under xvfb-run, `play --simulate`); `bench` is checked for
//! its flags only (it takes minutes). Blocks marked `# needs:` are left out (see
//! `tests/src/doc_commands.rs`).

#[path = "../../tests/src/doc_commands.rs"]
mod doc_commands;

const BIN: &str = env!("CARGO_BIN_EXE_signrt");

#[test]
fn the_documents_signrt_commands_run_as_written() {
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let (commands, ran, failures) =
        doc_commands::check_program(&repo, "signrt", std::path::Path::new(BIN), |c| {
            match c.subcommand() {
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
            }
        });
    assert!(
        commands >= 10,
        "{commands} signrt commands in the documents"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(ran >= 5, "only {ran} commands ran");
}
