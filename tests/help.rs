//! `--help` exits 0 and documents the flags of SPEC §4.

use crate::common::{assert_ok, gatebot, stdout};

fn help(args: &[&str]) -> String {
    let tmp = tempfile::tempdir().unwrap();
    let o = gatebot(tmp.path(), args);
    assert_ok(&o);
    stdout(&o)
}

/// `gatebot --help` names the subcommands.
#[test]
fn top_level_help() {
    let text = help(&["--help"]);
    for word in ["evolve", "run", "worlds"] {
        assert!(text.contains(word), "mentions {word}: {text}");
    }
}

/// `gatebot evolve --help` names every flag of SPEC §4.
#[test]
fn evolve_help() {
    let text = help(&["evolve", "--help"]);
    for flag in [
        "--world",
        "--seed",
        "--generations",
        "--threads",
        "--out",
        "--config",
        "--resume",
    ] {
        assert!(text.contains(flag), "mentions {flag}: {text}");
    }
}

/// `gatebot run --help` names every flag of SPEC §4.
#[test]
fn run_help() {
    let text = help(&["run", "--help"]);
    for flag in ["--controller", "--world", "--out", "--json"] {
        assert!(text.contains(flag), "mentions {flag}: {text}");
    }
}

/// `gatebot reproduce --help` names its flags (issue: reproduce the paper).
#[test]
fn reproduce_help() {
    let text = help(&["reproduce", "--help"]);
    for flag in [
        "--seeds",
        "--quick",
        "--out",
        "--resume",
        "--threads",
        "--force",
    ] {
        assert!(text.contains(flag), "mentions {flag}: {text}");
    }
}
