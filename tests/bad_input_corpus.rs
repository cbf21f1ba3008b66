//! The corpus of malformed inputs under `tests/bad-inputs/`: one directory per format (world,
//! controller, config, reality's table of a config, pla, checkpoint, a controller that does not
//! fit the FPGA's fabric), one file per case, and beside it `NAME.expect` with
//! the one line gatebot must print (after `gatebot: `; `{file}` stands for the input's path).
//! Every case must exit 2 with exactly that line. Add a case by adding two files.

use std::fs;
use std::path::{Path, PathBuf};

use crate::common::{code, gatebot, stderr};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad-inputs")
}

/// Runs the command that reads `input` as a file of `kind`; returns the path gatebot was given.
fn run_case(kind: &str, input: &Path, dir: &Path) -> (String, std::process::Output) {
    let path = input.display().to_string();
    let out = dir.join("out");
    let out_s = out.display().to_string();
    match kind {
        "world" => (path.clone(), gatebot(dir, &["worlds", "--check", &path])),
        "controller" => (
            path.clone(),
            gatebot(dir, &["run", "--controller", &path, "--world", "convex"]),
        ),
        "config" => (
            path.clone(),
            gatebot(
                dir,
                &[
                    "evolve",
                    "--config",
                    &path,
                    "--generations",
                    "1",
                    "--out",
                    &out_s,
                ],
            ),
        ),
        "reality" => (
            path.clone(),
            gatebot(
                dir,
                &[
                    "run",
                    "--controller",
                    "handcoded",
                    "--reality",
                    "--config",
                    &path,
                ],
            ),
        ),
        "pla" => {
            let target = out.join("c.json").display().to_string();
            (
                path.clone(),
                gatebot(dir, &["import", "--pla", &path, "-o", &target]),
            )
        }
        "checkpoint" => {
            fs::create_dir_all(&out).unwrap();
            fs::copy(input, out.join("checkpoint.json")).unwrap();
            let shown = out.join("checkpoint.json").display().to_string();
            (shown, gatebot(dir, &["evolve", "--resume", &out_s]))
        }
        "fpga" => (
            path.clone(),
            gatebot(
                dir,
                &[
                    "export",
                    "--controller",
                    &path,
                    "--format",
                    "fpga",
                    "--out",
                    &out_s,
                ],
            ),
        ),
        other => panic!("unknown kind of bad input: {other}"),
    }
}

#[test]
fn every_bad_input_exits_2_with_its_expected_line() {
    let mut cases = 0;
    let mut failures = Vec::new();
    for kind in [
        "world",
        "controller",
        "config",
        "reality",
        "pla",
        "checkpoint",
        "fpga",
    ] {
        let mut files: Vec<PathBuf> = fs::read_dir(corpus().join(kind))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x != "expect"))
            .collect();
        files.sort();
        for input in files {
            let expect_path = PathBuf::from(format!("{}.expect", input.display()));
            let expected = fs::read_to_string(&expect_path)
                .unwrap_or_else(|_| panic!("{} has no .expect file", input.display()));
            let dir = tempfile::tempdir().unwrap();
            let (shown, out) = run_case(kind, &input, dir.path());
            let want = format!("gatebot: {}", expected.trim_end().replace("{file}", &shown));
            let got = stderr(&out);
            if code(&out) != 2 || got.lines().count() != 1 || got.trim_end() != want {
                failures.push(format!(
                    "{}: exit {}, stderr {got:?}, expected {want:?}",
                    input.display(),
                    code(&out)
                ));
            }
            cases += 1;
        }
    }
    assert!(cases >= 40, "the corpus holds {cases} cases, fewer than 40");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
