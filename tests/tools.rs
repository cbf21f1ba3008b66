//! The EDA tools the hardware tests drive — Icarus Verilog, Yosys, ABC, Verilator and the iCE40
//! toolchain (nextpnr-ice40, icestorm) — found in one place. A missing tool skips its test with
//! a visible `SKIPPED: … not found` line, except under CI (`CI=true`), where `.ci/run` installs
//! them and a missing tool is a failure. The message goes straight to stderr, so it shows
//! without `--nocapture`.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The first of `names` that is an executable file on `PATH`.
fn on_path(names: &[&str]) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    names.iter().find_map(|name| {
        std::env::split_paths(&path)
            .map(|dir| dir.join(name))
            .find(|p| is_executable(p))
    })
}

#[cfg(unix)]
fn is_executable(p: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    p.metadata()
        .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
}

#[cfg(not(unix))]
fn is_executable(p: &Path) -> bool {
    p.is_file()
}

/// Whether this is a CI run, where every tool must be present.
fn under_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true")
}

/// The tool `what`, by the first of `names` found; `None` (after printing `SKIPPED`) when
/// absent outside CI; a panic when absent under CI.
fn find(what: &str, names: &[&str]) -> Option<PathBuf> {
    if let Some(p) = on_path(names) {
        return Some(p);
    }
    assert!(
        !under_ci(),
        "{what} not found (looked for {}) and CI=true: .ci/run installs it",
        names.join(", ")
    );
    // straight to stderr, not through eprintln!, so that libtest's capture does not hide it
    let _ = writeln!(std::io::stderr(), "SKIPPED: {what} not found");
    None
}

/// Icarus Verilog: the compiler `iverilog` and the simulator `vvp`.
pub fn iverilog() -> Option<(PathBuf, PathBuf)> {
    Some((find("iverilog", &["iverilog"])?, find("vvp", &["vvp"])?))
}

/// Yosys.
pub fn yosys() -> Option<PathBuf> {
    find("yosys", &["yosys"])
}

/// Berkeley ABC; Debian names it `berkeley-abc`, a source build `abc`.
pub fn abc() -> Option<PathBuf> {
    find("abc", &["berkeley-abc", "abc"])
}

/// Verilator.
pub fn verilator() -> Option<PathBuf> {
    find("verilator", &["verilator"])
}

/// The iCE40 toolchain of the FPGA build: nextpnr-ice40 and icestorm's icepack (Yosys is
/// [`yosys`]).
pub fn ice40() -> Option<(PathBuf, PathBuf)> {
    Some((
        find("nextpnr-ice40", &["nextpnr-ice40"])?,
        find("icepack", &["icepack"])?,
    ))
}

/// icestorm's iceunpack and icebox_vlog: a bitstream back to the FPGA's configuration, and
/// that as Verilog, to simulate what the bitstream holds.
pub fn icestorm_readers() -> Option<(PathBuf, PathBuf)> {
    Some((
        find("iceunpack", &["iceunpack"])?,
        find("icebox_vlog", &["icebox_vlog"])?,
    ))
}

/// Runs `program ARGS` in `dir` to completion.
pub fn run(dir: &Path, program: &Path, args: &[&str]) -> Output {
    Command::new(program)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| panic!("{} cannot run: {e}", program.display()))
}

/// stdout and stderr of a tool run, for messages and for reading results.
pub fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// Runs a tool and asserts that it exits 0, returning its output text.
pub fn run_ok(dir: &Path, program: &Path, args: &[&str]) -> String {
    let out = run(dir, program, args);
    let t = text(&out);
    assert!(
        out.status.success(),
        "{} {args:?} failed ({}):\n{t}",
        program.display(),
        out.status
    );
    t
}
