//! The README's two commands, `cargo run --release -- evolve` and `cargo test --release
//! --workspace`, compile the dependencies once: every dependency the binary's build has is
//! built with the same features in the whole workspace's test build (crates/workspace-hack
//! turns on what the tests would add).

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

use crate::common::repo_file;

/// Each package `cargo tree ARGS` lists, by name and version, with the feature lists it is
/// built with (two when a build-time copy differs from the target's).
fn features(args: &[&str]) -> BTreeMap<String, BTreeSet<String>> {
    let out = Command::new(env!("CARGO"))
        .current_dir(repo_file(""))
        .args([
            "tree", "--frozen", "--prefix", "none", "--format", "{p}|{f}",
        ])
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut found: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for line in String::from_utf8(out.stdout).unwrap().lines() {
        let Some((package, features)) = line.split_once('|') else {
            continue;
        };
        let mut words = package.split_whitespace();
        let name_version = format!("{} {}", words.next().unwrap(), words.next().unwrap());
        let features = features.trim_end_matches(" (*)").to_string();
        found.entry(name_version).or_default().insert(features);
    }
    found
}

#[test]
fn the_binary_and_the_tests_build_the_dependencies_alike() {
    let binary = features(&["-p", "gatebot", "-e", "normal,build"]);
    let tests = features(&["--workspace", "-e", "normal,build,dev"]);
    assert!(binary.len() > 50, "{} packages", binary.len());
    let differ: Vec<String> = binary
        .iter()
        .filter(|(package, f)| tests.get(*package) != Some(f))
        .map(|(package, f)| format!("{package}: {f:?} against {:?}", tests.get(package)))
        .collect();
    assert!(
        differ.is_empty(),
        "add these to crates/workspace-hack with the tests' features:\n{}",
        differ.join("\n")
    );
}
