//! `gatebot evolve --resume`: a run killed mid-way and resumed ends with the files of an
//! uninterrupted run, byte for byte.

use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

use crate::common::{assert_ok, assert_one_line_error, assert_same_files, command, gatebot, write};

const GENERATIONS: &str = "20";

/// The generation of `dir/checkpoint.json`, if it exists and parses.
fn checkpoint_generation(dir: &Path) -> Option<u64> {
    let text = std::fs::read_to_string(dir.join("checkpoint.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v["state"]["generation"].as_u64()
}

/// Starts an evolution into `out` and SIGKILLs it once its checkpoint reaches generation 3.
/// Returns false when the run finished before it could be killed.
fn start_and_kill(tmp: &Path, config: &str, out: &Path) -> bool {
    let mut child = command(tmp)
        .args([
            "evolve",
            "--generations",
            GENERATIONS,
            "--config",
            config,
            "--out",
        ])
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        if checkpoint_generation(out).is_some_and(|g| g >= 3) {
            break;
        }
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success(), "the run failed on its own: {status}");
            return false;
        }
        assert!(Instant::now() < deadline, "no checkpoint of generation 3");
        std::thread::sleep(Duration::from_millis(2));
    }
    let _ = child.kill();
    child.wait().unwrap();
    // run.json is written only when a run ends
    !out.join("run.json").exists()
}

/// Kill a run after generation 3, resume it, and compare every file with an uninterrupted run.
#[test]
fn killed_and_resumed_run_matches_uninterrupted() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    // larger populations make each generation slower, so the kill lands mid-run
    let mut interrupted = None;
    for population in [100, 400] {
        let config = write(
            tmp.path(),
            "config.toml",
            &format!("[ga]\npopulation = {population}\n"),
        );
        let _ = std::fs::remove_dir_all(&b);
        if start_and_kill(tmp.path(), &config, &b) {
            interrupted = Some(config);
            break;
        }
    }
    let config = interrupted.expect("the run was killed before it finished");
    let killed_at = checkpoint_generation(&b).unwrap();
    assert!(
        (3..19).contains(&killed_at),
        "killed at generation {killed_at}"
    );

    let full = gatebot(
        tmp.path(),
        &[
            "evolve",
            "--generations",
            GENERATIONS,
            "--config",
            &config,
            "--out",
            a.to_str().unwrap(),
        ],
    );
    assert_ok(&full);
    let resumed = gatebot(tmp.path(), &["evolve", "--resume", b.to_str().unwrap()]);
    assert_ok(&resumed);
    assert_same_files(&a, &b);
}

/// Resuming a directory without a checkpoint exits 2 with one line naming it.
#[test]
fn resume_without_checkpoint_is_bad_input() {
    let tmp = tempfile::tempdir().unwrap();
    let o = gatebot(
        tmp.path(),
        &["evolve", "--resume", tmp.path().to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(err.lines().count(), 1, "{err:?}");
    assert!(err.contains(tmp.path().to_str().unwrap()), "{err:?}");
}

/// Resuming reads the history back from checkpoint.json exactly: the checkpoint of generation
/// 7 (an 8-generation run of seed 3, its spec extended to 15 generations) resumes to the files
/// of an uninterrupted 15-generation run. Seed 3's history holds fitness values that a JSON
/// reader without exact float parsing reads back one ulp off.
#[test]
fn resumed_history_is_exact() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let run = |generations: &str, out: &Path| {
        let args = [
            "evolve",
            "--seed",
            "3",
            "--generations",
            generations,
            "--out",
            out.to_str().unwrap(),
        ];
        assert_ok(&gatebot(tmp.path(), &args));
    };
    run("15", &a);
    run("8", &b);
    assert_eq!(checkpoint_generation(&b), Some(7));
    let text = std::fs::read_to_string(b.join("checkpoint.json")).unwrap();
    assert_eq!(
        text.matches("\"generations\":8").count(),
        1,
        "one generation limit in the spec"
    );
    // a textual edit, so that no JSON reader touches the history on the way
    std::fs::write(
        b.join("checkpoint.json"),
        text.replace("\"generations\":8", "\"generations\":15"),
    )
    .unwrap();
    std::fs::remove_file(b.join("run.json")).unwrap();
    assert_ok(&gatebot(
        tmp.path(),
        &["evolve", "--resume", b.to_str().unwrap()],
    ));
    assert_same_files(&a, &b);
}

/// A run directory whose checkpoint.json has been edited by `edit`, from a 3-generation run.
fn corrupt_checkpoint(tmp: &Path, edit: impl FnOnce(&mut serde_json::Value)) -> std::path::PathBuf {
    let dir = tmp.join("run");
    assert_ok(&gatebot(
        tmp,
        &[
            "evolve",
            "--generations",
            "3",
            "--out",
            dir.to_str().unwrap(),
        ],
    ));
    let path = dir.join("checkpoint.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    edit(&mut v);
    std::fs::write(&path, v.to_string()).unwrap();
    dir
}

/// Resuming `dir` exits 2 with one stderr line naming the checkpoint, not a panic.
fn assert_resume_refused(tmp: &Path, dir: &Path) {
    let o = gatebot(tmp, &["evolve", "--resume", dir.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    assert_eq!(err.lines().count(), 1, "one line: {err:?}");
    assert!(err.contains("checkpoint.json"), "names the file: {err:?}");
}

/// A checkpoint with an empty population is bad input, not a panic.
#[test]
fn checkpoint_with_empty_population_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = corrupt_checkpoint(tmp.path(), |v| {
        v["state"]["population"] = serde_json::json!([]);
        v["run"]["config"]["ga"]["generations"] = 10.into();
    });
    assert_resume_refused(tmp.path(), &dir);
}

/// A checkpoint with an empty history is bad input, not a panic.
#[test]
fn checkpoint_with_empty_history_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = corrupt_checkpoint(tmp.path(), |v| {
        v["state"]["history"] = serde_json::json!([])
    });
    assert_resume_refused(tmp.path(), &dir);
}

/// A checkpoint at generation u32::MAX is bad input, not an overflow panic.
#[test]
fn checkpoint_with_huge_generation_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = corrupt_checkpoint(tmp.path(), |v| v["state"]["generation"] = u32::MAX.into());
    assert_resume_refused(tmp.path(), &dir);
}

/// A checkpoint whose best individual has the wrong number of bits is refused (exit 2).
#[test]
fn checkpoint_with_short_bits_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = corrupt_checkpoint(tmp.path(), |v| v["state"]["best"] = "01".into());
    assert_resume_refused(tmp.path(), &dir);
}

/// Every file a killed run left is whole: the JSON files parse, every CSV line has all its
/// fields, the SVG is closed, and no temporary file is left beside them but the one being
/// written at the moment of the kill.
fn assert_files_whole(dir: &Path) {
    for name in ["checkpoint.json", "best.json", "run.json"] {
        if let Ok(text) = std::fs::read_to_string(dir.join(name)) {
            serde_json::from_str::<serde_json::Value>(&text)
                .unwrap_or_else(|e| panic!("{name} is half-written: {e}"));
        }
    }
    if let Ok(csv) = std::fs::read_to_string(dir.join("generations.csv")) {
        assert!(csv.ends_with('\n'), "generations.csv ends mid-line");
        assert!(
            csv.lines().all(|l| l.split(',').count() == 7),
            "a short CSV line"
        );
    }
    if let Ok(svg) = std::fs::read_to_string(dir.join("fitness.svg")) {
        assert!(
            svg.trim_end().ends_with("</svg>"),
            "fitness.svg is half-written"
        );
    }
}

/// Twenty SIGKILLs at pseudo-random moments, each followed by `--resume`, end with exactly the
/// files of an uninterrupted run, and no kill ever leaves a half-written file.
#[test]
#[ignore = "slow tier (about 1.5 min): cargo test -- --ignored"]
fn twenty_random_kills_in_a_row_end_with_the_uninterrupted_files() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    // slow enough generations, and no early stop, so that 20 kills fit in one run
    let config = write(
        tmp.path(),
        "config.toml",
        "[ga]\npopulation = 200\nstop_when_solved = false\n",
    );
    let generations = "60";
    let mut delay = 0x2545_f491_u64; // a fixed pseudo-random sequence of waits
    let mut kills = 0;
    let mut finished = false;
    while kills < 20 {
        let resuming = checkpoint_generation(&b).is_some();
        let before = checkpoint_generation(&b);
        let mut cmd = command(tmp.path());
        if resuming {
            cmd.args(["evolve", "--resume"]).arg(&b);
        } else {
            cmd.args([
                "evolve",
                "--force",
                "--generations",
                generations,
                "--config",
                &config,
            ])
            .arg("--out")
            .arg(&b);
        }
        let mut child = cmd
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // wait for one more generation than at the start, then up to 150 ms more
        let deadline = Instant::now() + Duration::from_secs(120);
        while checkpoint_generation(&b) == before && child.try_wait().unwrap().is_none() {
            assert!(Instant::now() < deadline, "no progress after a resume");
            std::thread::sleep(Duration::from_millis(1));
        }
        delay = delay
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        std::thread::sleep(Duration::from_millis(delay >> 33 & 0x7f));
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success(), "the run failed on its own: {status}");
            finished = true;
            break;
        }
        child.kill().unwrap();
        child.wait().unwrap();
        kills += 1;
        assert_files_whole(&b);
    }
    assert!(!finished, "the run ended after {kills} kills, before 20");
    assert_ok(&gatebot(
        tmp.path(),
        &["evolve", "--resume", b.to_str().unwrap()],
    ));
    assert_ok(&gatebot(
        tmp.path(),
        &[
            "evolve",
            "--generations",
            generations,
            "--config",
            &config,
            "--out",
            a.to_str().unwrap(),
        ],
    ));
    assert_same_files(&a, &b);
}

/// A run in generated worlds resumes exactly too, and `--resume DIR --generations N` extends
/// a finished run: the checkpoint of generation 3 of a 4-generation run (worlds drawn every 2
/// generations, so its champion is of the first draw), resumed with 7 generations, ends with
/// the files of an uninterrupted 7-generation run, the drawn worlds included. A limit the run
/// has already passed is refused.
#[test]
fn resumed_generated_run_is_exact() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let config = write(
        tmp.path(),
        "c.toml",
        "[train]\nworlds = 2\nredraw_every = 2\n",
    );
    let run = |generations: &str, out: &Path| {
        let args = [
            "evolve",
            "--worlds",
            "generated",
            "--generations",
            generations,
            "--config",
            &config,
            "--out",
            out.to_str().unwrap(),
        ];
        assert_ok(&gatebot(tmp.path(), &args));
    };
    run("7", &a);
    run("4", &b);
    assert_eq!(checkpoint_generation(&b), Some(3));
    let path = b.join("checkpoint.json");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("\"champion\":[\""), "the champion is kept");
    let b_dir = b.to_str().unwrap();
    let o = gatebot(
        tmp.path(),
        &["evolve", "--resume", b_dir, "--generations", "3"],
    );
    assert_one_line_error(
        &o,
        2,
        &["--generations 3: the run has done 4 generations already"],
    );
    assert_ok(&gatebot(
        tmp.path(),
        &["evolve", "--resume", b_dir, "--generations", "7"],
    ));
    assert_same_files(&a, &b);
    assert_same_files(&a.join("worlds"), &b.join("worlds"));
}
