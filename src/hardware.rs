//! The hardware tools, run as processes (paper §5–6: the evolved bits "downloaded into the
//! robot evolvable hardware board"):
//!
//! - [`Verilated`]: a Verilator model of the FPGA's fabric (`gatebot_top`, blank), built once
//!   into a cache directory with a small C++ harness and driven over pipes. A controller is
//!   loaded by clocking its bits through the configuration chain and latching them; each
//!   motion is one evaluation of the circuit. It is the core's
//!   [`Circuit`], for hardware in the loop.
//! - [`build_fpga`]: the FPGA project's synthesis, place and route and packing (Yosys,
//!   nextpnr-ice40, icepack), in a scratch directory, its results moved into the project only
//!   when every step succeeded.
//!
//! Every tool is looked up on `PATH`; [`find`] says whether it is there.

use std::cell::{Cell, RefCell};
use std::io::{BufRead as _, BufReader, Write as _};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

use anyhow::{Context as _, bail};
use gatebot_core::ehw::export::Provenance;
use gatebot_core::ehw::fpga::{self, Board, Report};
use gatebot_core::sim::circuit::Circuit;

use crate::files::write_atomic;
use crate::input::bad;

/// The executable `name` on `PATH`.
pub fn find(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join(name))
        .find(|p| is_executable(p))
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

/// The C++ harness around the Verilated `gatebot_top`. One command a line on stdin, one
/// answer a line on stdout: `shift BITS` (one rising edge of `cfg_clk` a bit, `cfg_latch_n`
/// high) → `ok`; `latch` (one edge with `cfg_latch_n` low) → `ok`; `eval X` (the inputs, no
/// clock) → the outputs `y`; `cycles` → the clock edges given so far.
const HARNESS: &str = r#"// gatebot's hardware-in-the-loop harness around the Verilated gatebot_top
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include "Vgatebot_top.h"
#include "verilated.h"

int main(int argc, char** argv) {
  VerilatedContext context;
  context.commandArgs(argc, argv);
  Vgatebot_top top{&context};
  unsigned long long cycles = 0;
  top.cfg_clk = 0;
  top.cfg_in = 0;
  top.cfg_latch_n = 1;
  top.x = 0;
  top.eval();
  auto edge = [&]() {
    top.cfg_clk = 1;
    top.eval();
    top.cfg_clk = 0;
    top.eval();
    ++cycles;
  };
  std::ios::sync_with_stdio(false);
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.rfind("shift ", 0) == 0) {
      top.cfg_latch_n = 1;
      for (size_t k = 6; k < line.size(); ++k) {
        top.cfg_in = line[k] == '1';
        edge();
      }
      std::cout << "ok\n";
    } else if (line == "latch") {
      top.cfg_latch_n = 0;
      edge();
      top.cfg_latch_n = 1;
      top.eval();
      std::cout << "ok\n";
    } else if (line.rfind("eval ", 0) == 0) {
      top.x = (unsigned)std::atoi(line.c_str() + 5) & 0xff;
      top.eval();
      std::cout << (unsigned)top.y << "\n";
    } else if (line == "cycles") {
      std::cout << cycles << "\n";
    } else {
      std::cout << "error unknown command\n";
    }
    std::cout.flush();
  }
  top.final();
  return 0;
}
"#;

/// The harness's executable in its build directory.
const HARNESS_BIN: &str = "gatebot-hil";

/// A 64-bit FNV-1a digest, naming a cached build by what went into it.
fn digest(parts: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for part in parts {
        for &b in *part {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
        h = (h ^ 0xff).wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// A running Verilator model of the fabric, driven over pipes.
pub struct Verilated {
    child: Child,
    pipes: RefCell<Option<(ChildStdin, BufReader<ChildStdout>)>>,
    /// The first failure while the simulator asked for motions, reported by [`Self::finish`].
    failure: RefCell<Option<String>>,
    motions: Cell<u64>,
}

impl Verilated {
    /// Builds the model (once: it is cached by its sources and Verilator's version) and
    /// starts it, blank. Without Verilator on `PATH`, bad input naming `--hardware`.
    pub fn start() -> anyhow::Result<Self> {
        let Some(verilator) = find("verilator") else {
            return bad(
                "--hardware verilator",
                "verilator is not on PATH; install it (Debian: apt-get install verilator)",
            );
        };
        let binary = build_harness(&verilator)?;
        let mut child = Command::new(&binary)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .with_context(|| format!("cannot start {}", binary.display()))?;
        let stdin = child.stdin.take().context("the model's stdin")?;
        let stdout = BufReader::new(child.stdout.take().context("the model's stdout")?);
        Ok(Self {
            child,
            pipes: RefCell::new(Some((stdin, stdout))),
            failure: RefCell::new(None),
            motions: Cell::new(0),
        })
    }

    /// Sends `command` and reads the answer line.
    fn ask(&self, command: &str) -> anyhow::Result<String> {
        let mut pipes = self.pipes.borrow_mut();
        let (stdin, stdout) = pipes.as_mut().context("the model has stopped")?;
        stdin
            .write_all(command.as_bytes())
            .and_then(|()| stdin.write_all(b"\n"))
            .and_then(|()| stdin.flush())
            .context("cannot write to the Verilator model")?;
        let mut answer = String::new();
        let n = stdout
            .read_line(&mut answer)
            .context("cannot read from the Verilator model")?;
        if n == 0 {
            bail!("the Verilator model stopped answering");
        }
        let answer = answer.trim_end().to_string();
        if answer.starts_with("error") {
            bail!("the Verilator model refused {command:?}: {answer}");
        }
        Ok(answer)
    }

    /// Shifts `bits` in through the configuration chain (bit 0 first), without latching them:
    /// the outputs stay those of the fuses latched before.
    pub fn shift(&self, bits: &[bool]) -> anyhow::Result<()> {
        let line: String = bits.iter().map(|&b| if b { '1' } else { '0' }).collect();
        self.ask(&format!("shift {line}")).map(drop)
    }

    /// One clock with the latch high: the fuses take the chain.
    pub fn latch(&self) -> anyhow::Result<()> {
        self.ask("latch").map(drop)
    }

    /// A download: `bits` shifted in and latched.
    pub fn load(&self, bits: &[bool]) -> anyhow::Result<()> {
        self.shift(bits)?;
        self.latch()
    }

    /// The clock cycles given so far.
    pub fn cycles(&self) -> anyhow::Result<u64> {
        let answer = self.ask("cycles")?;
        answer
            .parse()
            .with_context(|| format!("the Verilator model answered {answer:?} to cycles"))
    }

    /// The outputs for inputs `x`, or the failure.
    pub fn eval(&self, x: u8) -> anyhow::Result<u8> {
        let answer = self.ask(&format!("eval {x}"))?;
        answer
            .parse()
            .with_context(|| format!("the Verilator model answered {answer:?} to eval {x}"))
    }

    /// After a run: (clock cycles, motions asked), or the first failure while asking.
    pub fn finish(&self) -> anyhow::Result<(u64, u64)> {
        if let Some(failure) = self.failure.borrow_mut().take() {
            bail!("{failure}");
        }
        Ok((self.cycles()?, self.motions.get()))
    }
}

/// Every motion from the circuit; a failure is kept for [`Verilated::finish`] (the simulator
/// cannot take an error), and the motions after it are 0.
impl Circuit for Verilated {
    fn outputs(&self, x: u8) -> u8 {
        if self.failure.borrow().is_some() {
            return 0;
        }
        self.motions.set(self.motions.get() + 1);
        match self.eval(x) {
            Ok(y) => y,
            Err(e) => {
                *self.failure.borrow_mut() = Some(format!("{e:#}"));
                0
            }
        }
    }
}

impl Drop for Verilated {
    fn drop(&mut self) {
        // closing stdin ends the harness's loop
        self.pipes.get_mut().take();
        let _ = self.child.wait();
    }
}

/// The harness built by Verilator, from the cache when it was built before: a directory in
/// the system's temporary directory named by the digest of the sources and Verilator's
/// version, built in a scratch directory and renamed into place, so that two gatebots never
/// see half a build.
fn build_harness(verilator: &Path) -> anyhow::Result<PathBuf> {
    let top = fpga::top(&[false; fpga::BITS], &Provenance::new("blank"));
    let version = Command::new(verilator)
        .arg("--version")
        .output()
        .with_context(|| format!("cannot run {}", verilator.display()))?
        .stdout;
    let key = digest(&[top.as_bytes(), HARNESS.as_bytes(), &version]);
    let temp = std::env::temp_dir();
    let cache = temp.join(format!("gatebot-verilator-{key:016x}"));
    let binary = cache.join("obj").join(HARNESS_BIN);
    if is_executable(&binary) {
        return Ok(binary);
    }
    let _ = writeln!(
        std::io::stderr(),
        "gatebot: building the Verilator model of the fabric (once; kept in {})",
        cache.display()
    );
    let scratch = tempfile::Builder::new()
        .prefix("gatebot-verilator-build-")
        .tempdir_in(&temp)
        .context("cannot make a directory for the Verilator build")?;
    std::fs::write(scratch.path().join("gatebot_top.v"), &top)?;
    std::fs::write(scratch.path().join("harness.cpp"), HARNESS)?;
    let out = Command::new(verilator)
        .args([
            "--cc",
            "--exe",
            "--build",
            "-j",
            "1",
            "-Wno-fatal",
            "--top-module",
            fpga::TOP,
            "--Mdir",
            "obj",
            "-o",
            HARNESS_BIN,
            "gatebot_top.v",
            "harness.cpp",
        ])
        .current_dir(scratch.path())
        .output()
        .with_context(|| format!("cannot run {}", verilator.display()))?;
    if !out.status.success() {
        let text = String::from_utf8_lossy(&out.stderr);
        let tail: Vec<&str> = text.lines().rev().take(5).collect();
        bail!(
            "verilator could not build the model: {}",
            tail.into_iter().rev().collect::<Vec<_>>().join(" / ")
        );
    }
    let built = scratch.keep();
    if cache.exists() && !is_executable(&binary) {
        // a cache left without its binary (a build removed half-way) would never be replaced
        let _ = std::fs::remove_dir_all(&cache);
    }
    if std::fs::rename(&built, &cache).is_err() {
        // another gatebot built it first; ours goes
        let _ = std::fs::remove_dir_all(&built);
    }
    if !is_executable(&binary) {
        bail!("the Verilator build left no {}", binary.display());
    }
    Ok(binary)
}

/// The programs of the FPGA build that are not on `PATH`.
pub fn missing_fpga_tools(board: Board) -> Vec<&'static str> {
    fpga::build_steps(board)
        .into_iter()
        .map(|s| s.program)
        .filter(|p| find(p).is_none())
        .collect()
}

/// Builds the project in `dir` (its files written already): each step of
/// [`fpga::build_steps`] in a scratch directory inside `dir`; then the files it made are
/// renamed into `dir`, and the report of the tools read. A failed step leaves `dir` as it was.
pub fn build_fpga(dir: &Path, board: Board) -> anyhow::Result<Report> {
    let scratch = tempfile::Builder::new()
        .prefix(".gatebot-build-")
        .tempdir_in(dir)
        .with_context(|| format!("cannot make a build directory in {}", dir.display()))?;
    let work = scratch.path();
    for name in fpga::PROJECT_FILES {
        std::fs::copy(dir.join(name), work.join(name))
            .with_context(|| format!("cannot copy {name} into the build directory"))?;
    }
    for step in fpga::build_steps(board) {
        let out = Command::new(step.program)
            .args(&step.args)
            .current_dir(work)
            .output()
            .with_context(|| format!("cannot run {}", step.program))?;
        if !out.status.success() || !work.join(step.output).is_file() {
            let text = String::from_utf8_lossy(&out.stderr);
            let last = text
                .lines()
                .rev()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("");
            bail!("{} failed ({}): {}", step.program, out.status, last.trim());
        }
    }
    let read = |name: &str| {
        std::fs::read_to_string(work.join(name)).with_context(|| format!("cannot read {name}"))
    };
    let report = Report::from_tools(board, &read("yosys.log")?, &read("nextpnr-report.json")?)
        .map_err(|e| anyhow::anyhow!("the tools' report: {e}"))?;
    for name in fpga::BUILD_FILES {
        std::fs::rename(work.join(name), dir.join(name))
            .with_context(|| format!("cannot move {name} into {}", dir.display()))?;
    }
    Ok(report)
}

/// Writes `report.json` into `dir`.
pub fn write_report(dir: &Path, report: &serde_json::Value) -> anyhow::Result<()> {
    let mut text = serde_json::to_string_pretty(report)?;
    text.push('\n');
    write_atomic(&dir.join("report.json"), text.as_bytes(), false)
}

#[cfg(test)]
mod tests {
    use gatebot_core::ehw::fpga::fabric_bits;
    use gatebot_core::ehw::handcoded;
    use gatebot_core::ehw::pla::Pla;
    use gatebot_core::learn::ga::{self, Purpose};
    use gatebot_core::learn::params::GaParams;
    use gatebot_core::sim::circuit::InTheLoop;
    use gatebot_core::sim::params::ModelParams;
    use gatebot_core::sim::task::{Controller, Task, Trajectory};
    use gatebot_core::sim::world::World;

    use super::*;

    /// The model, or `None` (after saying so) without Verilator outside CI.
    fn model() -> Option<Verilated> {
        if find("verilator").is_none() {
            assert!(
                std::env::var("CI").map_or(true, |v| v != "true"),
                "verilator not found and CI=true"
            );
            let _ = writeln!(std::io::stderr(), "SKIPPED: verilator not found");
            return None;
        }
        Some(Verilated::start().unwrap())
    }

    /// The model, with a second controller shifted in at motion `shift_at` and latched at
    /// motion `latch_at`, as a board being downloaded into while the robot drives.
    struct Downloading<'a> {
        model: &'a Verilated,
        second: Vec<bool>,
        shift_at: u64,
        latch_at: u64,
        asked: Cell<u64>,
    }

    impl Circuit for Downloading<'_> {
        fn outputs(&self, x: u8) -> u8 {
            let k = self.asked.get();
            self.asked.set(k + 1);
            if k == self.shift_at {
                self.model.shift(&self.second).unwrap();
            }
            if k == self.latch_at {
                self.model.latch().unwrap();
            }
            self.model.outputs(x)
        }
    }

    /// An episode in `concave` on the model, the hand-coded controller loaded first and a
    /// random one shifted in at motion 30 and latched at 60: every motion before the latch is
    /// the first controller's, every one after it the second's.
    #[test]
    fn a_download_mid_episode_changes_the_motions_from_the_latch_on() {
        let Some(v) = model() else {
            return;
        };
        let first = Controller::from_pla(&handcoded::pla()).unwrap();
        let mut rng = ga::stream(3, 0, 0, Purpose::Init);
        let pla = ga::random_individual(&mut rng, &GaParams::default(), 8, 3).unwrap();
        let second = Controller::from_pla(&pla).unwrap();
        v.load(&fabric_bits(&handcoded::pla()).unwrap()).unwrap();
        let circuit = Downloading {
            model: &v,
            second: fabric_bits(&pla).unwrap(),
            shift_at: 30,
            latch_at: 60,
            asked: Cell::new(0),
        };
        let params = ModelParams::default();
        let world = World::builtin("concave", &params).unwrap();
        let task = Task::new(world, params).unwrap();
        let wired = InTheLoop::new(task.scene().clone(), &circuit);
        let hil = task.in_simulator(task.world().clone(), wired);
        let mut t = Trajectory::default();
        hil.run(&first, &mut t);
        assert!(t.steps.len() > 60, "{} steps", t.steps.len());
        for (k, s) in t.steps.iter().enumerate() {
            let by = if k < 60 { &first } else { &second };
            assert_eq!(s.motion, by.motion(s.inputs), "step {k}");
        }
        let differ = t.steps[60..]
            .iter()
            .filter(|s| first.motion(s.inputs) != s.motion)
            .count();
        assert!(differ > 0, "the second controller drove differently");
        assert_eq!(v.finish().unwrap().0, 2 * fpga::SHIFT_CYCLES as u64);
    }

    fn outputs_of(v: &Verilated) -> Vec<u8> {
        (0..=255u8).map(|x| v.eval(x).unwrap()).collect()
    }

    fn table_of(pla: &Pla) -> Vec<u8> {
        pla.motion_table().to_vec()
    }

    /// Loaded through the chain, the model computes the controller's truth table; a second
    /// controller shifted in half-way changes nothing until the latch, and everything after.
    #[test]
    fn a_controller_shifted_in_mid_episode_takes_over_at_the_latch() {
        let Some(v) = model() else {
            return;
        };
        assert!(outputs_of(&v).iter().all(|&y| y == 0), "blank fabric");
        let first = handcoded::pla();
        let mut rng = ga::stream(7, 0, 0, Purpose::Init);
        let second = ga::random_individual(&mut rng, &GaParams::default(), 8, 3).unwrap();
        assert_ne!(table_of(&first), table_of(&second));
        v.load(&fabric_bits(&first).unwrap()).unwrap();
        assert_eq!(v.cycles().unwrap(), fpga::SHIFT_CYCLES as u64);
        let before: Vec<u8> = (0..128u8).map(|x| v.eval(x).unwrap()).collect();
        assert_eq!(before, table_of(&first)[..128]);
        v.shift(&fabric_bits(&second).unwrap()).unwrap();
        assert_eq!(outputs_of(&v), table_of(&first), "not latched yet");
        v.latch().unwrap();
        let after: Vec<u8> = (128..=255u8).map(|x| v.eval(x).unwrap()).collect();
        assert_eq!(after, table_of(&second)[128..]);
        assert_eq!(outputs_of(&v), table_of(&second));
        assert_eq!(v.cycles().unwrap(), 2 * fpga::SHIFT_CYCLES as u64);
    }
}
