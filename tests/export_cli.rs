//! `gatebot export`, `gatebot import` and `gatebot minimize` as commands: outputs, files, the
//! PLA round trip and bad input (exit 2, one line naming the file, line and field). The EDA
//! tools check the same outputs in `hardware`.

use std::path::Path;

use gatebot_core::ehw::pla::{ControllerFile, Pla};

use crate::common::{assert_ok, code, gatebot, repo_file, stderr, stdout, write};

const FORMATS: [&str; 4] = ["verilog", "fabric", "bitstream", "pla"];

fn evolved() -> String {
    repo_file("tests/data/evolved-convex.json")
        .display()
        .to_string()
}

fn read_controller(path: &Path) -> Pla {
    ControllerFile::parse(&std::fs::read_to_string(path).unwrap())
        .unwrap()
        .1
}

/// Exit 2 with one stderr line containing every phrase.
fn assert_bad(dir: &Path, args: &[&str], phrases: &[&str]) {
    let o = gatebot(dir, args);
    let err = stderr(&o);
    assert_eq!(code(&o), 2, "{args:?}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: one line: {err}"
    );
    for p in phrases {
        assert!(err.contains(p), "{args:?}: says {p:?}: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

/// Every format: stdout without --out, the same bytes in the file with --out.
#[test]
fn export_to_stdout_and_to_a_file() {
    let tmp = tempfile::tempdir().unwrap();
    for (k, spec) in ["handcoded".to_string(), evolved()].iter().enumerate() {
        for format in FORMATS {
            let o = gatebot(
                tmp.path(),
                &["export", "--controller", spec, "--format", format],
            );
            assert_ok(&o);
            let text = stdout(&o);
            assert!(!text.is_empty());
            let out = tmp.path().join(format!("out{k}.{format}"));
            let o = gatebot(
                tmp.path(),
                &[
                    "export",
                    "--controller",
                    spec,
                    "--format",
                    format,
                    "-o",
                    out.to_str().unwrap(),
                ],
            );
            assert_ok(&o);
            assert!(stdout(&o).starts_with("Wrote "), "{}", stdout(&o));
            assert_eq!(
                std::fs::read_to_string(&out).unwrap(),
                text,
                "{spec} {format}"
            );
        }
    }
    let o = gatebot(
        tmp.path(),
        &["export", "--controller", "handcoded", "--format", "verilog"],
    );
    let text = stdout(&o);
    assert!(text.contains("module gatebot_ctrl(input [7:0] x, output [2:0] y);"));
    assert!(text.contains("// controller: handcoded"));
    assert!(text.contains(&format!("gatebot {}", gatebot_core::VERSION)));
}

/// `export --format pla -o FILE` counts the rows the file holds (its `.p`), and says how many
/// of the controller's rows it left out.
#[test]
fn export_pla_counts_the_rows_it_wrote() {
    let tmp = tempfile::tempdir().unwrap();
    for spec in ["handcoded".to_string(), evolved()] {
        let out = tmp.path().join("c.pla");
        let args = [
            "export",
            "--controller",
            &spec,
            "--format",
            "pla",
            "-o",
            out.to_str().unwrap(),
            "--force",
        ];
        let o = gatebot(tmp.path(), &args);
        assert_ok(&o);
        let text = std::fs::read_to_string(&out).unwrap();
        let cubes: usize = text
            .lines()
            .find_map(|l| l.strip_prefix(".p "))
            .unwrap()
            .parse()
            .unwrap();
        let said = stdout(&o);
        assert!(
            said.contains(&format!("(Berkeley PLA; {cubes} rows, ")),
            "{said}"
        );
        let rows = if spec == "handcoded" {
            gatebot_core::ehw::handcoded::pla().rows()
        } else {
            read_controller(Path::new(&spec)).rows()
        };
        // the evolved controller has rows that drive nothing (44 of its 50 drive an output)
        assert_eq!(cubes < rows, spec != "handcoded", "{said}");
        if cubes < rows {
            assert!(
                said.contains(&format!("other {} of its {rows} rows", rows - cubes)),
                "{said}"
            );
        } else {
            assert!(said.contains("architecture bits"), "{said}");
        }
    }
}

#[test]
fn export_refuses_bad_input() {
    let tmp = tempfile::tempdir().unwrap();
    assert_bad(
        tmp.path(),
        &["export", "--controller", "nope.json", "--format", "pla"],
        &["nope.json"],
    );
    let o = gatebot(
        tmp.path(),
        &["export", "--controller", "handcoded", "--format", "vhdl"],
    );
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    let bad = write(tmp.path(), "bad.json", "{\"format\": \"x\"}");
    assert_bad(
        tmp.path(),
        &["export", "--controller", &bad, "--format", "verilog"],
        &["bad.json"],
    );
}

/// export --format pla, then import: the same truth table, one row per live row.
#[test]
fn import_round_trips_an_exported_pla() {
    let tmp = tempfile::tempdir().unwrap();
    for (k, spec) in ["handcoded".to_string(), evolved()].iter().enumerate() {
        let original = if spec == "handcoded" {
            gatebot_core::ehw::handcoded::pla()
        } else {
            read_controller(Path::new(spec))
        };
        let pla_file = tmp.path().join(format!("c{k}.pla"));
        let json = tmp.path().join(format!("c{k}.json"));
        assert_ok(&gatebot(
            tmp.path(),
            &[
                "export",
                "--controller",
                spec,
                "--format",
                "pla",
                "-o",
                pla_file.to_str().unwrap(),
            ],
        ));
        let o = gatebot(
            tmp.path(),
            &[
                "import",
                "--pla",
                pla_file.to_str().unwrap(),
                "-o",
                json.to_str().unwrap(),
            ],
        );
        assert_ok(&o);
        let back = read_controller(&json);
        assert_eq!(back.truth_table(), original.truth_table(), "{spec}");
        let live = original
            .row_slice()
            .iter()
            .filter(|r| r.or != 0 && !r.is_contradictory())
            .count();
        assert_eq!(back.rows(), live);
        // and the imported controller runs
        assert_ok(&gatebot(
            tmp.path(),
            &["run", "--controller", json.to_str().unwrap(), "--json"],
        ));
    }
}

#[test]
fn import_refuses_bad_pla_files() {
    let tmp = tempfile::tempdir().unwrap();
    let cases: [(&str, &[&str]); 5] = [
        (".i 8\n.o 3\n10 110\n", &["line 3", "cube"]),
        (".i 99\n", &["line 1", ".i", "out of range"]),
        (".o 3\n", &["line 1", ".o", "after .i"]),
        ("# nothing\n", &["line 1", ".i", "missing"]),
        (".i 2\n.o 1\n.type fr\n", &["line 3", ".type"]),
    ];
    for (k, (text, phrases)) in cases.iter().enumerate() {
        let file = write(tmp.path(), &format!("bad{k}.pla"), text);
        let mut all = vec![file.as_str()];
        all.extend_from_slice(phrases);
        assert_bad(
            tmp.path(),
            &["import", "--pla", &file, "-o", "c.json"],
            &all,
        );
        assert!(!tmp.path().join("c.json").exists());
    }
    assert_bad(
        tmp.path(),
        &["import", "--pla", "missing.pla", "-o", "c.json"],
        &["missing.pla"],
    );
}

/// Keane's table imports as 256 rows and minimizes to 13.
#[test]
fn robot1_imports_and_minimizes_to_13_rows() {
    let tmp = tempfile::tempdir().unwrap();
    let esp = repo_file("tests/data/robot1_in.esp");
    let o = gatebot(
        tmp.path(),
        &[
            "import",
            "--pla",
            esp.to_str().unwrap(),
            "-o",
            "robot1.json",
        ],
    );
    assert_ok(&o);
    assert!(stdout(&o).contains("256 cubes"), "{}", stdout(&o));
    let pla = read_controller(&tmp.path().join("robot1.json"));
    assert_eq!(pla.rows(), 256);
    let o = gatebot(
        tmp.path(),
        &["minimize", "--controller", "robot1.json", "--out", "min"],
    );
    assert_ok(&o);
    let out = stdout(&o);
    assert!(out.contains("256 rows before"), "{out}");
    assert!(out.contains("13 rows after"), "{out}");
    let min = read_controller(&tmp.path().join("min/minimized.json"));
    assert_eq!(min.rows(), 13);
    assert_eq!(min.truth_table(), pla.truth_table());
    let text = std::fs::read_to_string(tmp.path().join("min/minimized.pla")).unwrap();
    assert!(text.contains(".p 13\n"), "{text}");
}

/// With --dont-care unseen, the result says it may act differently elsewhere, records how it
/// was made, and is no bigger than the strict minimization.
#[test]
fn minimize_with_unseen_dont_cares() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = evolved();
    let o = gatebot(
        tmp.path(),
        &[
            "minimize",
            "--controller",
            &spec,
            "--dont-care",
            "unseen",
            "--world",
            "convex",
            "--out",
            "dc",
        ],
    );
    assert_ok(&o);
    let out = stdout(&o);
    assert!(out.contains("may act differently"), "{out}");
    assert!(out.contains("never visited in convex"), "{out}");
    assert!(out.contains("same path"), "{out}");
    let v = crate::common::read_json(&tmp.path().join("dc/minimized.json"));
    assert_eq!(v["dont_care"], "unseen in convex");
    assert!(v["fitness"].is_null(), "run fields are dropped: {v}");
    assert_eq!(v["world"], "convex");
    assert_ok(&gatebot(
        tmp.path(),
        &["minimize", "--controller", &spec, "--out", "strict"],
    ));
    let dc = read_controller(&tmp.path().join("dc/minimized.json"));
    let strict = read_controller(&tmp.path().join("strict/minimized.json"));
    assert!(dc.rows() <= strict.rows());
    let s = crate::common::read_json(&tmp.path().join("strict/minimized.json"));
    assert_eq!(s["dont_care"], "none");
    assert_eq!(s["exact"], true);
    // the don't-care controller replays the original's run in convex
    let run = |c: &str| {
        let o = gatebot(tmp.path(), &["run", "--controller", c, "--json"]);
        assert_ok(&o);
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        (
            v["reaches"].clone(),
            v["steps"].clone(),
            v["outcome"].clone(),
        )
    };
    assert_eq!(run("dc/minimized.json"), run(&spec));
}

#[test]
fn minimize_usage_errors() {
    let tmp = tempfile::tempdir().unwrap();
    for args in [
        &[
            "minimize",
            "--controller",
            "handcoded",
            "--dont-care",
            "unseen",
        ][..],
        &["minimize", "--controller", "handcoded", "--world", "convex"],
        &[
            "minimize",
            "--controller",
            "handcoded",
            "--dont-care",
            "all",
            "--world",
            "convex",
        ],
    ] {
        let o = gatebot(tmp.path(), args);
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
    }
    assert_bad(
        tmp.path(),
        &[
            "minimize",
            "--controller",
            "handcoded",
            "--dont-care",
            "unseen",
            "--world",
            "nowhere",
        ],
        &["nowhere"],
    );
    // a controller of another size minimizes, but cannot be run for --dont-care
    let pla = Pla::empty(2, 5, 2).unwrap();
    let file = write(
        tmp.path(),
        "small.json",
        &ControllerFile::new(&pla, Default::default()).to_json(),
    );
    assert_ok(&gatebot(
        tmp.path(),
        &["minimize", "--controller", &file, "--out", "small"],
    ));
    assert_bad(
        tmp.path(),
        &[
            "minimize",
            "--controller",
            &file,
            "--dont-care",
            "unseen",
            "--world",
            "convex",
        ],
        &["small.json", "8 inputs"],
    );
}
