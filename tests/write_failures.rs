//! Outputs that cannot be written: a full disk, a read-only directory, standard output on a
//! full disk or a closed pipe. Each failure is one line on stderr naming what could not be
//! written and exit code 1, never a panic (101), and no file of a run directory is left
//! half-written.
//!
//! A full disk is simulated with a file-size limit (`ulimit -f`, with `SIGXFSZ` ignored so
//! that a write past it fails with `EFBIG`), which holds for root too. A read-only directory
//! is a `chmod 0555` one where that stops this process (not root), else `/sys`, where even
//! root cannot create files; where neither stops it, the test says `SKIPPED`.

use std::fs;
use std::io::Write as _;
use std::os::unix::fs::PermissionsExt as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use crate::common::{
    assert_ok, assert_one_line_error, assert_same_files, code, files, gatebot, stderr,
};

/// `gatebot ARGS` in `dir` with files limited to `blocks` blocks of `ulimit -f`.
fn limited(dir: &Path, blocks: u64, args: &[&str]) -> Command {
    let mut c = Command::new("sh");
    c.current_dir(dir)
        .arg("-c")
        .arg(r#"trap "" XFSZ; ulimit -f "$0" && exec "$@""#)
        .arg(blocks.to_string())
        .arg(env!("CARGO_BIN_EXE_gatebot"))
        .args(args);
    c
}

/// The bytes in one block of `ulimit -f` (POSIX says 512), measured: the length of a
/// 1000-byte write under a limit of one block.
fn block_bytes(dir: &Path) -> u64 {
    let probe = dir.join("block-probe");
    let status = Command::new("sh")
        .current_dir(dir)
        .arg("-c")
        .arg(r#"trap "" XFSZ; ulimit -f 1 && printf "%01000d" 0 > block-probe"#)
        .stderr(Stdio::null())
        .status()
        .expect("sh runs");
    let bytes = fs::metadata(&probe).map(|m| m.len()).unwrap_or(0);
    fs::remove_file(&probe).unwrap();
    assert!(
        !status.success() && matches!(bytes, 512 | 1024),
        "ulimit -f 1 should cut a 1000-byte write at one block: {status}, {bytes} bytes"
    );
    bytes
}

/// Asserts a clean failure: exit 1, not a panic, and one line on stderr that contains `names`.
fn assert_one_line_failure(out: &Output, names: &str) {
    assert_one_line_error(out, 1, &[names]);
}

/// Asserts that no temporary file of `write_atomic` (`.gatebot-*.tmp`) is left in `dir`.
fn assert_no_temp_files(dir: &Path) {
    for (name, _) in files(dir) {
        assert!(!name.ends_with(".tmp"), "temporary file left: {name}");
    }
}

/// With no room for even the first checkpoint, a new run fails with one line naming
/// `checkpoint.json`, and its directory holds no file, not even a temporary one.
#[test]
fn full_disk_on_a_new_run_names_the_file_and_leaves_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let out_s = out.to_str().unwrap();
    let result = limited(
        tmp.path(),
        1,
        &["evolve", "--generations", "2", "--out", out_s],
    )
    .output()
    .unwrap();
    assert_one_line_failure(&result, &format!("cannot write {out_s}/checkpoint.json"));
    assert_eq!(files(&out), vec![], "nothing in the run directory");
}

/// A `--force` run over a complete run stops on a full disk partway through its final files:
/// every file is then whole, either the earlier run's or the new run's (byte for byte what
/// an unhindered new run writes), the file it failed on and `run.json` are still the earlier
/// run's, and no temporary file is left. Resuming it with room ends with the new run's files.
#[test]
fn full_disk_during_force_leaves_each_file_old_or_new_and_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let (out, fresh) = (tmp.path().join("run"), tmp.path().join("fresh"));
    let (out_s, fresh_s) = (out.to_str().unwrap(), fresh.to_str().unwrap());
    let new_run = [
        "evolve",
        "--generations",
        "3",
        "--seed",
        "2",
        "--threads",
        "1",
    ];
    assert_ok(&gatebot(
        tmp.path(),
        &[
            "evolve",
            "--generations",
            "3",
            "--seed",
            "1",
            "--out",
            out_s,
        ],
    ));
    assert_ok(&gatebot(
        tmp.path(),
        &[&new_run[..], &["--out", fresh_s][..]].concat(),
    ));
    let (old, new) = (files(&out), files(&fresh));
    let names = |f: &[(String, Vec<u8>)]| f.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&old), names(&new), "both runs write the same files");
    let size = |name: &str| new.iter().find(|(n, _)| n == name).unwrap().1.len() as u64;

    // room for what is written after every generation, not for the larger final figures
    let block = block_bytes(tmp.path());
    let per_generation = [
        "checkpoint.json",
        "generations.csv",
        "best.json",
        "fitness.svg",
    ];
    let largest = per_generation.iter().map(|n| size(n)).max().unwrap();
    let blocks = (largest * 5 / 4).div_ceil(block);
    let result = limited(
        tmp.path(),
        blocks,
        &[&new_run[..], &["--out", out_s, "--force"][..]].concat(),
    )
    .output()
    .unwrap();
    let prefix = format!("gatebot: cannot write {out_s}/");
    let err = stderr(&result);
    let failed = err
        .strip_prefix(&prefix)
        .and_then(|rest| rest.split(':').next())
        .unwrap_or_else(|| panic!("names a file of the run: {err:?}"))
        .to_string();
    assert_one_line_failure(&result, &failed);
    assert!(
        size(&failed) > blocks * block,
        "failed on {failed}, which fits in the limit"
    );

    let after = files(&out);
    assert_eq!(
        names(&after),
        names(&old),
        "the same files, and no temporary one"
    );
    assert_no_temp_files(&out);
    for ((name, bytes), ((_, was), (_, fresh_bytes))) in after.iter().zip(old.iter().zip(&new)) {
        assert!(
            bytes == was || bytes == fresh_bytes,
            "{name} is neither the earlier run's nor the new run's"
        );
    }
    let is_new = |name: &str| {
        let pick = |f: &[(String, Vec<u8>)]| f.iter().find(|(n, _)| n == name).unwrap().1.clone();
        pick(&after) == pick(&new) && pick(&new) != pick(&old)
    };
    assert!(is_new("checkpoint.json"), "the checkpoint is the new run's");
    assert!(!is_new(&failed), "{failed} is still the earlier run's");
    assert!(!is_new("run.json"), "run.json is still the earlier run's");

    assert_ok(&gatebot(tmp.path(), &["evolve", "--resume", out_s]));
    assert_same_files(&out, &fresh);
}

/// A directory this process cannot create files in, or `None` after printing `SKIPPED`.
fn read_only_dir(tmp: &Path) -> Option<PathBuf> {
    let chmodded = tmp.join("read-only");
    fs::create_dir(&chmodded).unwrap();
    fs::set_permissions(&chmodded, fs::Permissions::from_mode(0o555)).unwrap();
    for dir in [chmodded, PathBuf::from("/sys")] {
        let probe = dir.join(".gatebot-write-probe");
        match fs::File::create(&probe) {
            Ok(_) => {
                let _ = fs::remove_file(&probe);
            }
            Err(_) if dir.is_dir() => return Some(dir),
            Err(_) => {}
        }
    }
    // straight to stderr, not through eprintln!, so that libtest's capture does not hide it
    let _ = writeln!(
        std::io::stderr(),
        "SKIPPED: no read-only directory (this process can write a chmod 0555 one and /sys)"
    );
    None
}

/// Every command that writes files, pointed at a read-only directory (and `evolve` also at a
/// directory to be created in it), fails with one line naming the path, and writes nothing.
#[test]
fn read_only_output_directory_is_one_line_naming_the_path() {
    let tmp = tempfile::tempdir().unwrap();
    let Some(ro) = read_only_dir(tmp.path()) else {
        return;
    };
    let ro_s = ro.to_str().unwrap();
    let pla = tmp.path().join("handcoded.pla");
    assert_ok(&gatebot(
        tmp.path(),
        &[
            "export",
            "--controller",
            "handcoded",
            "--format",
            "pla",
            "-o",
            pla.to_str().unwrap(),
        ],
    ));
    let in_ro = |name: &str| format!("{ro_s}/{name}");
    let (run_dir, verilog, json) = (in_ro("run"), in_ro("c.v"), in_ro("c.json"));
    let cases: Vec<(Vec<&str>, String)> = vec![
        (
            vec!["evolve", "--generations", "1", "--out", ro_s],
            in_ro("checkpoint.json"),
        ),
        (
            vec!["evolve", "--generations", "1", "--out", &run_dir],
            run_dir.clone(),
        ),
        (
            vec![
                "run",
                "--controller",
                "handcoded",
                "--world",
                "convex",
                "--out",
                ro_s,
            ],
            in_ro("summary.json"),
        ),
        (
            vec!["map", "--controller", "handcoded", "--out", ro_s],
            in_ro("map.svg"),
        ),
        (
            vec!["minimize", "--controller", "handcoded", "--out", ro_s],
            in_ro("minimized.json"),
        ),
        (
            vec![
                "export",
                "--controller",
                "handcoded",
                "--format",
                "verilog",
                "-o",
                &verilog,
            ],
            verilog.clone(),
        ),
        (
            vec!["import", "--pla", pla.to_str().unwrap(), "-o", &json],
            json.clone(),
        ),
    ];
    for (args, path) in &cases {
        let result = gatebot(tmp.path(), args);
        assert_one_line_failure(&result, path);
        assert!(!Path::new(path).exists(), "{path} was not written");
    }
    if ro.starts_with(tmp.path()) {
        assert_eq!(files(&ro), vec![], "nothing written in {ro_s}");
        fs::set_permissions(&ro, fs::Permissions::from_mode(0o755)).unwrap();
    }
}

/// Standard output on a full disk is one line saying so, for a summary line, JSON and an
/// export, and not a panic.
#[test]
fn full_disk_on_standard_output_is_an_error() {
    let tmp = tempfile::tempdir().unwrap();
    let commands: [&[&str]; 4] = [
        &["worlds"],
        &["worlds", "--json"],
        &["run", "--controller", "handcoded", "--world", "convex"],
        &["export", "--controller", "handcoded", "--format", "verilog"],
    ];
    for args in commands {
        let stdout = fs::File::create(tmp.path().join("stdout")).unwrap();
        let result = limited(tmp.path(), 0, args)
            .stdout(stdout)
            .output()
            .unwrap();
        assert_one_line_failure(&result, "cannot write to standard output");
    }
}

/// Standard output closed by its reader (`gatebot worlds --json | head -c 0`) ends the
/// command quietly with exit 0, as a closed pipe does for other tools, and not in a panic.
#[test]
fn closed_standard_output_is_not_a_panic() {
    let tmp = tempfile::tempdir().unwrap();
    let mut child = crate::common::command(tmp.path())
        .args(["worlds", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // closed before gatebot (still starting up) writes
    drop(child.stdout.take());
    let result = child.wait_with_output().unwrap();
    assert_eq!(code(&result), 0, "stderr: {}", stderr(&result));
    assert_eq!(stderr(&result), "");
}
