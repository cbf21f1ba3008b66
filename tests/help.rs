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

/// Every error of the flag parser is one line naming where to read more, exit 2 (issue 15,
/// item 6); help itself is still the full text, exit 0.
#[test]
fn flag_errors_are_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &[&str]); 6] = [
        (
            &["evolve", "--wrold", "x"],
            &[
                "'--wrold'",
                "similar argument exists: '--world'",
                "gatebot evolve --help",
            ],
        ),
        (&["run"], &["--controller", "gatebot run --help"]),
        (&["evolve", "--seed", "abc"], &["'abc'", "--seed"]),
        (&["evolve", "--threads", "0"], &["--threads", "at least 1"]),
        (&["frob"], &["'frob'", "gatebot --help"]),
        (
            &["evolve", "--resume", "d", "--seed", "2"],
            &["--seed", "--resume"],
        ),
    ];
    for (args, words) in cases {
        let o = gatebot(tmp.path(), args);
        crate::common::assert_one_line_error(&o, 2, words);
    }
}

/// A README Commands row's synopsis, split into its flags: each with whether it stands
/// outside brackets (shown as required). `-o` is read as `--output`.
fn synopsis_flags(synopsis: &str) -> Vec<(String, bool)> {
    let mut depth = 0i32;
    let mut flags = Vec::new();
    for word in synopsis.split(' ') {
        let flag = word.trim_matches(|c| c == '[' || c == ']');
        let opened = word.len() - word.trim_start_matches('[').len();
        depth += opened as i32;
        if flag.starts_with('-') && flag != "..." {
            let long = if flag == "-o" { "--output" } else { flag };
            flags.push((long.to_string(), depth == 0));
        }
        depth -= (word.len() - word.trim_end_matches(']').len()) as i32;
    }
    flags
}

/// The README's Commands table agrees with `--help` (issue 15, item 8): each command's rows
/// list exactly the flags its help lists, and a flag shown outside brackets in every row is
/// exactly one that clap requires.
#[test]
fn readme_commands_table_agrees_with_help() {
    let readme = std::fs::read_to_string(crate::common::repo_file("README.md")).unwrap();
    let mut rows: std::collections::BTreeMap<String, Vec<Vec<(String, bool)>>> = Default::default();
    for line in readme.lines().filter(|l| l.starts_with("| `gatebot ")) {
        let synopsis = line.split('`').nth(1).unwrap().replace("\\|", "|");
        let command = synopsis.split(' ').nth(1).unwrap().to_string();
        rows.entry(command)
            .or_default()
            .push(synopsis_flags(&synopsis));
    }
    let tmp = tempfile::tempdir().unwrap();
    for (command, forms) in &rows {
        let help = stdout(&gatebot(tmp.path(), &[command, "--help"]));
        let mut listed: Vec<String> = help
            .lines()
            .filter_map(|l| {
                let l = l.trim_start().trim_start_matches("-o, ");
                let flag = l.split([' ', ',']).next()?;
                (flag.starts_with("--") && flag != "--help").then(|| flag.to_string())
            })
            .collect();
        listed.sort();
        let usage = help.lines().find(|l| l.starts_with("Usage: ")).unwrap();
        let mut required: Vec<String> = synopsis_flags(usage)
            .into_iter()
            .filter_map(|(f, outside)| outside.then_some(f))
            .collect();
        required.sort();
        let mut in_readme: Vec<String> = forms.iter().flatten().map(|(f, _)| f.clone()).collect();
        in_readme.sort();
        in_readme.dedup();
        assert_eq!(
            in_readme, listed,
            "`gatebot {command}`: README flags vs --help"
        );
        let mut shown_required: Vec<String> = in_readme
            .iter()
            .filter(|f| forms.iter().all(|row| row.contains(&((*f).clone(), true))))
            .cloned()
            .collect();
        shown_required.sort();
        assert_eq!(
            shown_required, required,
            "`gatebot {command}`: flags the README shows as required vs clap's"
        );
    }
    assert!(
        rows.len() >= 10,
        "every command has a row: {:?}",
        rows.keys()
    );
}
