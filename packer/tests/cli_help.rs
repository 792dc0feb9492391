//! `signpack`'s help: every command says what it does, its input and output, and gives an
//! example; with no arguments a short usage names the most common command.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_signpack");

#[test]
fn help_explains_each_command_with_an_example() {
    for sub in ["build", "stats", "skinning", "check", "draft", "export"] {
        let out = Command::new(BIN).args([sub, "--help"]).output().unwrap();
        assert!(out.status.success(), "{sub}");
        let s = String::from_utf8(out.stdout).unwrap();
        assert!(s.contains("Input:") && s.contains("Output"), "{sub}: {s}");
        assert!(
            s.contains("Example") && s.contains(&format!("signpack {sub} ")),
            "{sub}: {s}"
        );
    }
    let out = Command::new(BIN).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let usage = String::from_utf8(out.stderr).unwrap();
    assert!(
        usage.contains("signpack build assets/default.toml") && usage.lines().count() <= 12,
        "{usage}"
    );
}
