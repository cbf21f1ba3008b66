//! `gatebot evolve`: the files of a run directory (SPEC §4), thread-count independence, and
//! refusing to overwrite a run.

use gatebot_core::ehw::pla::ControllerFile;
use gatebot_core::learn::evolve::GenerationStats;

use crate::common::{assert_ok, assert_same_files, code, gatebot, read_json, stderr};

/// `evolve --generations 8 --out DIR` writes run.json, best.json (a 950-bit controller file),
/// generations.csv (header and one line per generation) and checkpoint.json, and exits 0.
#[test]
fn evolve_writes_the_run_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let o = gatebot(
        tmp.path(),
        &[
            "evolve",
            "--generations",
            "8",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_ok(&o);

    let run = read_json(&out.join("run.json"));
    assert_eq!(run["world"], "convex");
    assert_eq!(run["seed"], 1);
    let summary = &run["summary"];
    for key in ["reaches", "steps", "outcome", "fitness", "generations"] {
        assert!(
            !summary[key].is_null(),
            "run.json summary lacks {key}: {run}"
        );
    }
    let solved = summary["solved"].as_bool().expect("summary.solved");

    let text = std::fs::read_to_string(out.join("best.json")).unwrap();
    let (file, pla) = ControllerFile::parse(&text).expect("best.json is a controller file");
    assert_eq!(file.format, "gatebot-controller");
    assert_eq!((file.rows, file.inputs, file.outputs), (50, 8, 3));
    assert_eq!(file.bits.len(), 950);
    assert_eq!(pla.bit_len(), 950);
    assert_eq!(file.extra["reaches"], summary["reaches"]);

    let csv = std::fs::read_to_string(out.join("generations.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], GenerationStats::CSV_HEADER);
    let rows = lines.len() - 1;
    if solved {
        assert!((1..=8).contains(&rows), "{csv}");
    } else {
        assert_eq!(rows, 8, "{csv}");
    }
    for (g, line) in lines[1..].iter().enumerate() {
        assert!(line.starts_with(&format!("{g},")), "line {g}: {line}");
        assert_eq!(line.split(',').count(), 7, "line {g}: {line}");
    }
    assert_eq!(summary["generations"], rows);

    let checkpoint = read_json(&out.join("checkpoint.json"));
    assert_eq!(checkpoint["state"]["generation"], rows - 1);
}

/// `--threads 1` and `--threads 2` write byte-identical run directories.
#[test]
fn thread_count_does_not_change_the_files() {
    let tmp = tempfile::tempdir().unwrap();
    let dirs = ["t1", "t2"].map(|d| tmp.path().join(d));
    for (threads, dir) in ["1", "2"].iter().zip(&dirs) {
        let o = gatebot(
            tmp.path(),
            &[
                "evolve",
                "--generations",
                "6",
                "--seed",
                "5",
                "--threads",
                threads,
                "--out",
                dir.to_str().unwrap(),
            ],
        );
        assert_ok(&o);
    }
    for f in ["best.json", "generations.csv", "run.json"] {
        assert!(dirs[0].join(f).exists(), "{f} written");
    }
    assert_same_files(&dirs[0], &dirs[1]);
}

/// `--no-memo` (every leg simulated) writes the same bits as leg reuse (the default): in one
/// world, in generated worlds across a redraw, and with training noise.
#[test]
fn leg_reuse_does_not_change_the_files() {
    let tmp = tempfile::tempdir().unwrap();
    let runs: [&[&str]; 3] = [
        &["--world", "concave", "--generations", "8"],
        &["--worlds", "generated", "--generations", "12"],
        &[
            "--world",
            "concave",
            "--generations",
            "3",
            "--train-noise",
            "1",
        ],
    ];
    for (k, run) in runs.iter().enumerate() {
        let dirs = ["memo", "no-memo"].map(|d| tmp.path().join(format!("{d}{k}")));
        for (flag, dir) in [None, Some("--no-memo")].iter().zip(&dirs) {
            let mut args = vec!["evolve", "--seed", "2", "--out", dir.to_str().unwrap()];
            args.extend(run.iter());
            args.extend(flag.iter());
            assert_ok(&gatebot(tmp.path(), &args));
        }
        assert!(dirs[0].join("checkpoint.json").exists());
        assert_same_files(&dirs[0], &dirs[1]);
    }
}

/// Evolving into a directory that holds a run exits 2 with one line on stderr naming it,
/// leaves the run alone, and succeeds with `--force`.
#[test]
fn existing_run_needs_force() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let out_s = out.to_str().unwrap();
    assert_ok(&gatebot(
        tmp.path(),
        &["evolve", "--generations", "2", "--out", out_s],
    ));
    let before = std::fs::read(out.join("run.json")).unwrap();

    let again = gatebot(
        tmp.path(),
        &["evolve", "--generations", "3", "--out", out_s],
    );
    assert_eq!(code(&again), 2);
    let err = stderr(&again);
    assert_eq!(err.lines().count(), 1, "one line: {err:?}");
    assert!(err.contains(out_s), "names the directory: {err:?}");
    assert_eq!(
        std::fs::read(out.join("run.json")).unwrap(),
        before,
        "run left alone"
    );

    let forced = gatebot(
        tmp.path(),
        &["evolve", "--generations", "3", "--out", out_s, "--force"],
    );
    assert_ok(&forced);
    let run = read_json(&out.join("run.json"));
    assert_eq!(run["summary"]["generations"], 3, "replaced by the new run");
}

/// An output directory that cannot be created (a file stands in its way) is a clear one-line
/// error with exit 1, not a panic, and nothing is written.
#[test]
fn unwritable_output_directory_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let blocker = crate::common::write(tmp.path(), "blocker", "a file, not a directory\n");
    let out = format!("{blocker}/run");
    let result =
        crate::common::gatebot(tmp.path(), &["evolve", "--generations", "2", "--out", &out]);
    assert_eq!(crate::common::code(&result), 1);
    let err = crate::common::stderr(&result);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("cannot create directory") && err.contains("run"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
}
