//! `--help` exits 0 and documents the flags of SPEC §4.

use crate::common::{assert_ok, gatebot, stdout};

/// Runs `gatebot ARGS` (a help request), expects exit 0, and checks that its text names every
/// one of `words`.
fn assert_help_names(args: &[&str], words: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let o = gatebot(tmp.path(), args);
    assert_ok(&o);
    let text = stdout(&o);
    for word in words {
        assert!(text.contains(word), "{args:?} mentions {word}: {text}");
    }
}

/// `gatebot --help` names the subcommands.
#[test]
fn top_level_help() {
    assert_help_names(&["--help"], &["evolve", "run", "worlds"]);
}

/// `gatebot evolve --help` names every flag of SPEC §4.
#[test]
fn evolve_help() {
    assert_help_names(
        &["evolve", "--help"],
        &[
            "--world",
            "--seed",
            "--generations",
            "--threads",
            "--out",
            "--config",
            "--resume",
        ],
    );
}

/// `gatebot run --help` names every flag of SPEC §4.
#[test]
fn run_help() {
    assert_help_names(
        &["run", "--help"],
        &["--controller", "--world", "--out", "--json"],
    );
}

/// `gatebot reproduce --help` names its flags (issue: reproduce the paper).
#[test]
fn reproduce_help() {
    assert_help_names(
        &["reproduce", "--help"],
        &[
            "--seeds",
            "--quick",
            "--out",
            "--resume",
            "--threads",
            "--force",
        ],
    );
}
