//! Running the built `gatebot` binary in temporary directories.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A `gatebot` command whose working directory is `dir`, so that nothing lands in the repo.
pub fn command(dir: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gatebot"));
    c.current_dir(dir);
    c
}

/// Runs `gatebot ARGS` in `dir` to completion.
pub fn gatebot(dir: &Path, args: &[&str]) -> Output {
    command(dir).args(args).output().expect("gatebot runs")
}

/// The exit code, failing the test on a signal.
pub fn code(out: &Output) -> i32 {
    out.status.code().expect("gatebot exited, not killed")
}

pub fn stdout(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).expect("stdout is UTF-8")
}

pub fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).expect("stderr is UTF-8")
}

/// Asserts a clean failure: exit `exit` (not 101, a panic), and one line on stderr, starting
/// with `gatebot: `, that contains every one of `words`.
pub fn assert_one_line_error(out: &Output, exit: i32, words: &[&str]) {
    let err = stderr(out);
    assert_eq!(code(out), exit, "exit {exit}: stderr {err:?}");
    assert_eq!(err.lines().count(), 1, "one line: {err:?}");
    assert!(err.starts_with("gatebot: "), "{err:?}");
    for word in words {
        assert!(err.contains(word), "names {word:?}: {err:?}");
    }
    assert!(!err.contains("panicked"), "{err:?}");
}

/// Asserts exit 0, showing stderr otherwise.
pub fn assert_ok(out: &Output) {
    assert_eq!(code(out), 0, "stderr: {}", stderr(out));
}

/// A file of the repository, e.g. `worlds/convex.toml`.
pub fn repo_file(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Writes `text` to `dir/name` and returns the path as a string.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// Every file of `dir` (not recursing: folders are left out), sorted by name, with its bytes.
pub fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_type().unwrap().is_file())
        .map(|e| {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            (name, std::fs::read(e.path()).unwrap())
        })
        .collect();
    v.sort();
    v
}

/// Asserts that two run directories hold the same files, byte for byte.
pub fn assert_same_files(a: &Path, b: &Path) {
    let (fa, fb) = (files(a), files(b));
    let names = |f: &[(String, Vec<u8>)]| f.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&fa), names(&fb), "the same file names");
    for ((name, x), (_, y)) in fa.iter().zip(&fb) {
        if x == y {
            continue;
        }
        let at = x.iter().zip(y).take_while(|(p, q)| p == q).count();
        let line = x[..at].iter().filter(|&&c| c == b'\n').count() + 1;
        let around = |t: &[u8]| {
            let from = at.saturating_sub(60);
            String::from_utf8_lossy(&t[from..(at + 60).min(t.len())]).into_owned()
        };
        panic!(
            "{name} differs at byte {at} (line {line}):\n  {}: …{}…\n  {}: …{}…",
            a.display(),
            around(x),
            b.display(),
            around(y)
        );
    }
}

/// The JSON in `path`.
pub fn read_json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}
