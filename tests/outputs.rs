//! What a writing command may replace (issue 15, items 1 and 1b): no file it writes is replaced
//! without `--force`, and a directory another gatebot is writing into is refused at once.

use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

use crate::common::{assert_ok, assert_one_line_error, command, gatebot};

/// A 2-generation evolve run in `dir/run`; returns the run directory's name.
fn small_run(dir: &Path) -> &'static str {
    assert_ok(&gatebot(
        dir,
        &["evolve", "--generations", "2", "--out", "run"],
    ));
    "run"
}

/// The bytes of `dir/name`.
fn bytes(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap()
}

/// `run --out` and `map --out` into an evolve run refuse to replace its pictures and leave
/// them as they were; with `--force` they replace them.
#[test]
fn replays_and_maps_do_not_replace_a_run_s_pictures_unasked() {
    let tmp = tempfile::tempdir().unwrap();
    let run = small_run(tmp.path());
    let dir = tmp.path().join(run);
    let (report, map) = (bytes(&dir, "report.html"), bytes(&dir, "map.svg"));
    let replay = ["run", "--controller", "handcoded", "--world", "concave"];
    let o = gatebot(tmp.path(), &[&replay[..], &["--out", run]].concat());
    assert_one_line_error(&o, 2, &["run: holds trajectory.svg already", "--force"]);
    let o = gatebot(
        tmp.path(),
        &["map", "--controller", "handcoded", "--out", run],
    );
    assert_one_line_error(&o, 2, &["run: holds map.svg already", "--force"]);
    assert_eq!(bytes(&dir, "report.html"), report, "report.html untouched");
    assert_eq!(bytes(&dir, "map.svg"), map, "map.svg untouched");
    assert!(!dir.join("summary.json").exists(), "nothing written");

    assert_ok(&gatebot(
        tmp.path(),
        &[&replay[..], &["--out", run, "--force"]].concat(),
    ));
    assert_ne!(bytes(&dir, "report.html"), report, "replaced when asked");
}

/// A second `minimize` into the same directory, and `export -o`/`import -o` onto an
/// existing file, are refused without `--force`.
#[test]
fn single_outputs_are_not_replaced_unasked() {
    let tmp = tempfile::tempdir().unwrap();
    let minimize = ["minimize", "--controller", "handcoded", "--out", "m"];
    assert_ok(&gatebot(tmp.path(), &minimize));
    let o = gatebot(tmp.path(), &minimize);
    assert_one_line_error(&o, 2, &["m: holds minimized.json already"]);
    assert_ok(&gatebot(
        tmp.path(),
        &[&minimize[..], &["--force"]].concat(),
    ));

    let export = ["export", "--controller", "handcoded", "--format", "pla"];
    assert_ok(&gatebot(
        tmp.path(),
        &[&export[..], &["-o", "c.pla"]].concat(),
    ));
    std::fs::write(tmp.path().join("mine.pla"), "keep").unwrap();
    let o = gatebot(tmp.path(), &[&export[..], &["-o", "mine.pla"]].concat());
    assert_one_line_error(&o, 2, &["mine.pla: exists already", "--force"]);
    assert_eq!(bytes(tmp.path(), "mine.pla"), b"keep");
    // `--out` is still read as `-o`
    let forced = [&export[..], &["--out", "mine.pla", "--force"]].concat();
    assert_ok(&gatebot(tmp.path(), &forced));
    assert_eq!(bytes(tmp.path(), "mine.pla"), bytes(tmp.path(), "c.pla"));

    let import = ["import", "--pla", "c.pla", "-o", "c.json"];
    assert_ok(&gatebot(tmp.path(), &import));
    let o = gatebot(tmp.path(), &import);
    assert_one_line_error(&o, 2, &["c.json: exists already"]);
    assert_ok(&gatebot(tmp.path(), &[&import[..], &["--force"]].concat()));
}

/// `map` and `minimize` write under `runs/`, as `evolve` does, in a directory named after
/// the controller.
#[test]
fn maps_and_minimizations_default_to_runs() {
    let tmp = tempfile::tempdir().unwrap();
    assert_ok(&gatebot(tmp.path(), &["map", "--controller", "handcoded"]));
    assert!(tmp.path().join("runs/map-handcoded/map-full.png").is_file());
    let run = small_run(tmp.path());
    let best = format!("{run}/best.json");
    assert_ok(&gatebot(tmp.path(), &["minimize", "--controller", &best]));
    assert!(
        tmp.path()
            .join("runs/minimize-run-best/minimized.pla")
            .is_file()
    );
}

/// While a directory's lock is held (on Unix, a lock on the directory itself), every writing
/// command refuses it at once with one line naming the directory; once released, it is free
/// again.
#[cfg(unix)]
#[test]
fn a_locked_directory_is_refused_at_once() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("d");
    std::fs::create_dir(&dir).unwrap();
    let lock = std::fs::File::open(&dir).unwrap();
    lock.try_lock().unwrap();
    let attempts: [&[&str]; 5] = [
        &["evolve", "--generations", "1", "--out", "d"],
        &["run", "--controller", "handcoded", "--out", "d"],
        &["map", "--controller", "handcoded", "--out", "d"],
        &["minimize", "--controller", "handcoded", "--out", "d"],
        &["reproduce", "--quick", "--out", "d"],
    ];
    for args in attempts {
        let o = gatebot(tmp.path(), args);
        assert_one_line_error(&o, 2, &["d: another gatebot command is writing here"]);
    }
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "nothing written"
    );
    drop(lock);
    assert_ok(&gatebot(
        tmp.path(),
        &["run", "--controller", "handcoded", "--out", "d"],
    ));
}

/// Two `evolve` runs into one directory: the second, and a `--resume` beside the live run,
/// are refused at once (not after a whole run).
#[test]
fn a_second_evolve_into_a_live_run_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let mut live = command(tmp.path())
        .args(["evolve", "--generations", "100000", "--out", "live"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let checkpoint = tmp.path().join("live/checkpoint.json");
    let deadline = Instant::now() + Duration::from_secs(60);
    while !checkpoint.exists() {
        assert!(
            Instant::now() < deadline,
            "the live run writes a checkpoint"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let second = ["evolve", "--generations", "1", "--out", "live", "--force"];
    let resume = ["evolve", "--resume", "live"];
    for args in [&second[..], &resume[..]] {
        let started = Instant::now();
        let o = gatebot(tmp.path(), args);
        assert_one_line_error(&o, 2, &["live: another gatebot command is writing here"]);
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "refused at once"
        );
    }
    live.kill().unwrap();
    live.wait().unwrap();
    // the lock went with the process
    assert_ok(&gatebot(
        tmp.path(),
        &[
            "run",
            "--controller",
            "handcoded",
            "--out",
            "live",
            "--force",
        ],
    ));
}
