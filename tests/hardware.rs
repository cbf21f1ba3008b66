//! The hardware path checked by real EDA tools (paper §5: the evolved bits "downloaded into the
//! robot evolvable hardware board"). Every file comes from the `gatebot` binary:
//!
//! - Icarus Verilog simulates `gatebot_ctrl` and `gatebot_ehw` (after shifting the bitstream
//!   in through its configuration chain) on every input state against the Rust truth table,
//!   and a changed fuse makes those simulations fail;
//! - ABC's `cec` proves the PLA and the Verilog equivalent, and the minimized controller
//!   equivalent to the original;
//! - Yosys synthesises both modules (the cell counts are printed);
//! - Verilator lints both with `-Wall` (unused inputs allowed).
//!
//! Tools are found by `crate::tools`: absent, a test prints `SKIPPED` and passes, except
//! under CI.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use gatebot_core::ehw::pla::{ControllerFile, Pla, Row};
use gatebot_core::learn::ga::{self, Purpose};
use gatebot_core::learn::params::GaParams;

use crate::common::{assert_ok, gatebot, repo_file, stdout};
use crate::tools;

/// A controller under test, written as a controller file in the test's directory.
struct Case {
    name: String,
    /// The controller file (or `handcoded`).
    spec: String,
    pla: Pla,
}

/// The evolved convex controller of tests/data, the hand-coded one, two GA-initialised random
/// ones, and a random one of another size (5 inputs, 2 outputs, 7 rows).
fn cases(dir: &Path) -> Vec<Case> {
    let mut v = Vec::new();
    let evolved = repo_file("tests/data/evolved-convex.json");
    let text = std::fs::read_to_string(&evolved).unwrap();
    v.push(Case {
        name: "evolved".into(),
        spec: evolved.display().to_string(),
        pla: ControllerFile::parse(&text).unwrap().1,
    });
    v.push(Case {
        name: "handcoded".into(),
        spec: "handcoded".into(),
        pla: gatebot_core::ehw::handcoded::pla(),
    });
    for seed in [1, 2] {
        let mut rng = ga::stream(seed, 0, 0, Purpose::Init);
        let pla = ga::random_individual(&mut rng, &GaParams::default(), 8, 3).unwrap();
        v.push(write_case(dir, &format!("random{seed}"), pla));
    }
    let mut rng = ga::stream(3, 0, 0, Purpose::Init);
    let small = GaParams {
        rows: 7,
        ..GaParams::default()
    };
    v.push(write_case(
        dir,
        "random-5x2",
        ga::random_individual(&mut rng, &small, 5, 2).unwrap(),
    ));
    v
}

/// Writes `pla` as `dir/NAME.json`.
fn write_case(dir: &Path, name: &str, pla: Pla) -> Case {
    let path = dir.join(format!("{name}.json"));
    let text = ControllerFile::new(&pla, Default::default()).to_json();
    std::fs::write(&path, text).unwrap();
    Case {
        name: name.into(),
        spec: path.display().to_string(),
        pla,
    }
}

/// A fresh directory `dir/sub`.
fn subdir(dir: &Path, sub: &str) -> PathBuf {
    let d = dir.join(sub);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `gatebot export --controller SPEC --format FORMAT -o dir/FILE`.
fn export(dir: &Path, spec: &str, format: &str, file: &str) -> PathBuf {
    let out = dir.join(file);
    assert_ok(&gatebot(
        dir,
        &[
            "export",
            "--controller",
            spec,
            "--format",
            format,
            "-o",
            out.to_str().unwrap(),
        ],
    ));
    out
}

/// `expected.mem` for `$readmemb`: the outputs `y[m-1]..y[0]` of every input state in order.
fn write_expected(dir: &Path, pla: &Pla) {
    let tt = pla.truth_table();
    let mut s = String::new();
    for x in 0..1u32 << pla.inputs() {
        let y = tt.output(x);
        for j in (0..pla.outputs()).rev() {
            s.push(if y >> j & 1 == 1 { '1' } else { '0' });
        }
        s.push('\n');
    }
    std::fs::write(dir.join("expected.mem"), s).unwrap();
}

/// The testbench of `gatebot_ctrl`: every input state, `$fatal` on the first mismatch.
fn ctrl_testbench(pla: &Pla) -> String {
    format!(
        "`timescale 1ns/1ns
module tb;
  localparam integer N = {n};
  localparam integer M = {m};
  reg [N-1:0] x;
  wire [M-1:0] y;
  reg [M-1:0] expected [0:(1<<N)-1];
  integer i;
  gatebot_ctrl dut(.x(x), .y(y));
  initial begin
    $readmemb(\"expected.mem\", expected);
    for (i = 0; i < (1<<N); i = i + 1) begin
      x = i;
      #1;
      if (y !== expected[i])
        $fatal(1, \"mismatch at x=%0d: y=%b, expected %b\", i, y, expected[i]);
    end
    $display(\"PASS %0d states\", 1<<N);
    $finish;
  end
endmodule
",
        n = pla.inputs(),
        m = pla.outputs()
    )
}

/// The testbench of `gatebot_ehw`: shifts `bitstream.txt` in (bit 0 first), checks that fuse
/// k holds bit k and every input state, then clocks with `cfg_en` low and checks again.
fn ehw_testbench(pla: &Pla) -> String {
    format!(
        "`timescale 1ns/1ns
module tb;
  localparam integer N = {n};
  localparam integer M = {m};
  localparam integer BITS = {bits};
  reg cfg_clk = 1'b0;
  reg cfg_en = 1'b0;
  reg cfg_in = 1'b0;
  reg [N-1:0] x = 0;
  wire [M-1:0] y;
  reg bits [0:BITS-1];
  reg [M-1:0] expected [0:(1<<N)-1];
  integer i, k;
  gatebot_ehw dut(.cfg_clk(cfg_clk), .cfg_en(cfg_en), .cfg_in(cfg_in), .x(x), .y(y));
  task check;
    begin
      for (k = 0; k < BITS; k = k + 1)
        if (dut.fuse[k] !== bits[k])
          $fatal(1, \"fuse %0d is %b, bit %0d of the bitstream is %b\", k, dut.fuse[k], k, bits[k]);
      for (i = 0; i < (1<<N); i = i + 1) begin
        x = i;
        #1;
        if (y !== expected[i])
          $fatal(1, \"mismatch at x=%0d: y=%b, expected %b\", i, y, expected[i]);
      end
    end
  endtask
  initial begin
    $readmemb(\"bitstream.txt\", bits);
    $readmemb(\"expected.mem\", expected);
    #1 cfg_en = 1'b1;
    for (k = 0; k < BITS; k = k + 1) begin
      cfg_in = bits[k];
      #1 cfg_clk = 1'b1;
      #1 cfg_clk = 1'b0;
    end
    cfg_en = 1'b0;
    check;
    // with cfg_en low, clock edges and cfg_in change nothing
    for (k = 0; k < 37; k = k + 1) begin
      cfg_in = k[0];
      #1 cfg_clk = 1'b1;
      #1 cfg_clk = 1'b0;
    end
    check;
    $display(\"PASS %0d states after %0d clocks\", 1<<N, BITS);
    $finish;
  end
endmodule
",
        n = pla.inputs(),
        m = pla.outputs(),
        bits = pla.bit_len()
    )
}

/// Compiles `files` with Icarus Verilog in `dir` and runs the simulation: (passed, output).
fn simulate(dir: &Path, iverilog: &Path, vvp: &Path, files: &[&str]) -> (bool, String) {
    let mut args = vec!["-g2005", "-o", "sim"];
    args.extend_from_slice(files);
    tools::run_ok(dir, iverilog, &args);
    let out = tools::run(dir, vvp, &["-n", "sim"]);
    let text = tools::text(&out);
    (out.status.success() && text.contains("PASS"), text)
}

/// `gatebot_ctrl` of `spec` simulated against the truth table of `expect`.
fn simulate_ctrl(dir: &Path, spec: &str, expect: &Pla) -> (bool, String) {
    let (iverilog, vvp) = tools::iverilog().expect("checked by the caller");
    export(dir, spec, "verilog", "gatebot_ctrl.v");
    write_expected(dir, expect);
    std::fs::write(dir.join("tb.v"), ctrl_testbench(expect)).unwrap();
    simulate(dir, &iverilog, &vvp, &["tb.v", "gatebot_ctrl.v"])
}

/// `gatebot_ehw` sized for `spec`, loaded with the bitstream of `spec`, simulated against the
/// bitstream and truth table of `expect`.
fn simulate_ehw(dir: &Path, spec: &str, expect: &Pla) -> (bool, String) {
    let (iverilog, vvp) = tools::iverilog().expect("checked by the caller");
    export(dir, spec, "fabric", "gatebot_ehw.v");
    export(dir, spec, "bitstream", "bitstream.txt");
    write_expected(dir, expect);
    std::fs::write(dir.join("tb.v"), ehw_testbench(expect)).unwrap();
    simulate(dir, &iverilog, &vvp, &["tb.v", "gatebot_ehw.v"])
}

/// `pla` with the first architecture bit flipped that changes its truth table.
fn with_changed_fuse(pla: &Pla) -> (usize, Pla) {
    let tt = pla.truth_table();
    (0..pla.bit_len())
        .find_map(|k| {
            let mut p = pla.clone();
            p.set_bit(k, !p.bit(k));
            (p.truth_table() != tt).then_some((k, p))
        })
        .expect("some fuse matters")
}

/// Simulates every case with `simulate` (one of the two modules), in a directory `prefix-NAME`.
fn simulate_every_case(prefix: &str, simulate: fn(&Path, &str, &Pla) -> (bool, String)) {
    if tools::iverilog().is_none() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    for case in cases(tmp.path()) {
        let dir = subdir(tmp.path(), &format!("{prefix}-{}", case.name));
        let (ok, text) = simulate(&dir, &case.spec, &case.pla);
        assert!(ok, "{}: {text}", case.name);
        eprintln!("{prefix} {}: {}", case.name, text.trim());
    }
}

#[test]
fn icarus_ctrl_matches_the_truth_table() {
    simulate_every_case("ctrl", simulate_ctrl);
}

#[test]
fn icarus_fabric_matches_the_truth_table() {
    simulate_every_case("ehw", simulate_ehw);
}

/// Testing the tests: the circuit of a controller with one fuse changed fails the simulation
/// of the original's truth table, in both modules.
#[test]
fn icarus_catches_a_changed_fuse() {
    if tools::iverilog().is_none() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let cases = cases(tmp.path());
    for case in &cases[..2] {
        let (k, changed) = with_changed_fuse(&case.pla);
        let changed = write_case(tmp.path(), &format!("{}-changed", case.name), changed);
        let dir = subdir(tmp.path(), &format!("ctrl-{}", changed.name));
        let (ok, text) = simulate_ctrl(&dir, &changed.spec, &case.pla);
        assert!(
            !ok && text.contains("mismatch"),
            "{} fuse {k}: {text}",
            case.name
        );
        let dir = subdir(tmp.path(), &format!("ehw-{}", changed.name));
        let (ok, text) = simulate_ehw(&dir, &changed.spec, &case.pla);
        assert!(
            !ok && text.contains("mismatch"),
            "{} fuse {k}: {text}",
            case.name
        );
    }
    // and shifting the bitstream in the wrong order (bit 0 last) fails the fuse check
    let case = &cases[0];
    let dir = subdir(tmp.path(), "ehw-reversed");
    let (iverilog, vvp) = tools::iverilog().unwrap();
    export(&dir, &case.spec, "fabric", "gatebot_ehw.v");
    export(&dir, &case.spec, "bitstream", "bitstream.txt");
    write_expected(&dir, &case.pla);
    let tb = ehw_testbench(&case.pla).replace("cfg_in = bits[k];", "cfg_in = bits[BITS-1-k];");
    std::fs::write(dir.join("tb.v"), tb).unwrap();
    let (ok, text) = simulate(&dir, &iverilog, &vvp, &["tb.v", "gatebot_ehw.v"]);
    assert!(!ok && text.contains("of the bitstream"), "reversed: {text}");
}

/// Yosys's reading of `gatebot_ctrl.v` as BLIF, with `x[i]`, `y[j]` renamed `xi`, `yj` as in
/// the PLA's `.ilb` and `.ob`, so that ABC matches inputs and outputs by name.
fn verilog_to_blif(dir: &Path, yosys: &Path, pla: &Pla) -> PathBuf {
    tools::run_ok(
        dir,
        yosys,
        &[
            "-q",
            "-p",
            "read_verilog gatebot_ctrl.v; synth -top gatebot_ctrl; write_blif ctrl.blif",
        ],
    );
    let mut blif = std::fs::read_to_string(dir.join("ctrl.blif")).unwrap();
    let inputs: Vec<String> = (0..pla.inputs()).map(|i| format!("x[{i}]")).collect();
    let outputs: Vec<String> = (0..pla.outputs()).map(|j| format!("y[{j}]")).collect();
    assert!(
        blif.contains(&format!(".inputs {}", inputs.join(" "))),
        "{blif}"
    );
    assert!(
        blif.contains(&format!(".outputs {}", outputs.join(" "))),
        "{blif}"
    );
    for i in 0..pla.inputs() {
        blif = blif.replace(&format!("x[{i}]"), &format!("x{i}"));
    }
    for j in 0..pla.outputs() {
        blif = blif.replace(&format!("y[{j}]"), &format!("y{j}"));
    }
    std::fs::write(dir.join("ctrl-named.blif"), blif).unwrap();
    dir.join("ctrl-named.blif")
}

/// ABC's `cec` of two files in `dir`: whether it printed that they are equivalent. (ABC exits
/// 0 whatever it finds.)
fn cec(dir: &Path, abc: &Path, a: &str, b: &str, by_order: bool) -> (bool, String) {
    let flag = if by_order { "-n " } else { "" };
    let text = tools::run_ok(dir, abc, &["-c", &format!("cec {flag}{a} {b}")]);
    let equivalent = text.contains("Networks are equivalent");
    let not = text.contains("NOT EQUIVALENT");
    assert!(equivalent != not, "cec {a} {b}: no verdict:\n{text}");
    (equivalent, text)
}

#[test]
fn abc_proves_the_pla_and_the_verilog_equivalent() {
    let (Some(yosys), Some(abc)) = (tools::yosys(), tools::abc()) else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let cases = cases(tmp.path());
    for case in &cases {
        let dir = subdir(tmp.path(), &format!("cec-{}", case.name));
        export(&dir, &case.spec, "verilog", "gatebot_ctrl.v");
        export(&dir, &case.spec, "pla", "ctrl.pla");
        verilog_to_blif(&dir, &yosys, &case.pla);
        let (eq, text) = cec(&dir, &abc, "ctrl-named.blif", "ctrl.pla", false);
        assert!(eq, "{}: {text}", case.name);
        // testing the test: a PLA with one fuse changed is not equivalent
        let (k, changed) = with_changed_fuse(&case.pla);
        let changed = write_case(&dir, "changed", changed);
        export(&dir, &changed.spec, "pla", "changed.pla");
        let (eq, text) = cec(&dir, &abc, "ctrl-named.blif", "changed.pla", false);
        assert!(!eq, "{} with fuse {k} changed: {text}", case.name);
    }
}

/// `gatebot minimize` on `spec` into `dir/min`: the minimized controller.
fn minimize(dir: &Path, spec: &str) -> (PathBuf, Pla, String) {
    let out = dir.join("min");
    let o = gatebot(
        dir,
        &[
            "minimize",
            "--controller",
            spec,
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_ok(&o);
    let json = out.join("minimized.json");
    let text = std::fs::read_to_string(&json).unwrap();
    (json, ControllerFile::parse(&text).unwrap().1, stdout(&o))
}

#[test]
fn abc_proves_the_minimized_controller_equivalent() {
    let Some(abc) = tools::abc() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    for case in cases(tmp.path()) {
        let dir = subdir(tmp.path(), &format!("min-{}", case.name));
        export(&dir, &case.spec, "pla", "original.pla");
        let (json, min, _) = minimize(&dir, &case.spec);
        assert_eq!(min.truth_table(), case.pla.truth_table(), "{}", case.name);
        export(&dir, json.to_str().unwrap(), "pla", "minimized.pla");
        let (eq, text) = cec(&dir, &abc, "original.pla", "minimized.pla", false);
        assert!(eq, "{}: {text}", case.name);
        // testing the test
        let (_, changed) = with_changed_fuse(&min);
        let changed = write_case(&dir, "changed", changed);
        export(&dir, &changed.spec, "pla", "changed.pla");
        assert!(!cec(&dir, &abc, "original.pla", "changed.pla", false).0);
    }
    // Keane's robot table against its 13-row minimization (inputs named s1.. in the file, so
    // matched by order)
    let dir = subdir(tmp.path(), "robot1");
    std::fs::copy(
        repo_file("tests/data/robot1_in.esp"),
        dir.join("robot1.pla"),
    )
    .unwrap();
    assert_ok(&gatebot(
        &dir,
        &["import", "--pla", "robot1.pla", "-o", "robot1.json"],
    ));
    let (json, min, _) = minimize(&dir, "robot1.json");
    assert_eq!(min.rows(), 13);
    export(&dir, json.to_str().unwrap(), "pla", "robot1-min.pla");
    let (eq, text) = cec(&dir, &abc, "robot1.pla", "robot1-min.pla", true);
    assert!(eq, "robot1: {text}");
}

/// The cell count of the last `stat` in a Yosys log, and the number of flip-flop cells.
fn cells(log: &str) -> (usize, usize) {
    let at = log.rfind("Number of cells:").expect("stat printed");
    let tail = &log[at..];
    let total = tail
        .split_whitespace()
        .nth(3)
        .and_then(|n| n.parse().ok())
        .expect("a count");
    let flops = tail
        .lines()
        .skip(1)
        .take_while(|l| l.trim_start().starts_with('$'))
        .filter(|l| l.contains("DFF"))
        .filter_map(|l| l.split_whitespace().nth(1)?.parse::<usize>().ok())
        .sum();
    (total, flops)
}

/// Yosys `synth` of `module` in `dir/file`, checked, with its cell counts.
fn synth(dir: &Path, yosys: &Path, file: &str, module: &str) -> (usize, usize) {
    let script = format!("read_verilog {file}; synth -top {module}; check -assert; stat");
    cells(&tools::run_ok(dir, yosys, &["-p", &script]))
}

/// Both modules synthesise for the evolved and hand-coded controllers and their minimized
/// forms; the fabric has one flip-flop per architecture bit. The cell counts are printed.
#[test]
fn yosys_synthesises_both_modules() {
    let Some(yosys) = tools::yosys() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let mut jobs = Vec::new();
    for case in cases(tmp.path()).into_iter().take(2) {
        let dir = subdir(tmp.path(), &format!("yosys-{}", case.name));
        let (json, min, _) = minimize(&dir, &case.spec);
        jobs.push((
            case.name.clone(),
            case.spec.clone(),
            case.pla.clone(),
            dir.clone(),
        ));
        jobs.push((
            format!("{} minimized", case.name),
            json.display().to_string(),
            min,
            subdir(&dir, "min-synth"),
        ));
    }
    let results: Vec<(String, usize, usize, usize, usize)> = std::thread::scope(|s| {
        let handles: Vec<_> = jobs
            .iter()
            .map(|(name, spec, pla, dir)| {
                let yosys = &yosys;
                s.spawn(move || {
                    export(dir, spec, "verilog", "gatebot_ctrl.v");
                    export(dir, spec, "fabric", "gatebot_ehw.v");
                    let (ctrl, ctrl_flops) = synth(dir, yosys, "gatebot_ctrl.v", "gatebot_ctrl");
                    let (ehw, flops) = synth(dir, yosys, "gatebot_ehw.v", "gatebot_ehw");
                    assert_eq!(ctrl_flops, 0, "{name}: gatebot_ctrl is combinational");
                    assert_eq!(flops, pla.bit_len(), "{name}: one flip-flop per fuse");
                    assert!(ctrl > 0 && ehw > flops, "{name}");
                    (name.clone(), pla.rows(), ctrl, ehw, flops)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let mut table = String::from(
        "Yosys synth cell counts:\n  controller           rows  gatebot_ctrl  gatebot_ehw (flip-flops)\n",
    );
    for (name, rows, ctrl, ehw, flops) in &results {
        let _ = writeln!(
            table,
            "  {name:<20} {rows:>4}  {ctrl:>12}  {ehw:>11} ({flops})"
        );
    }
    eprint!("{table}");
}

#[test]
fn verilator_lints_both_modules() {
    let Some(verilator) = tools::verilator() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    for case in cases(tmp.path()) {
        let dir = subdir(tmp.path(), &format!("lint-{}", case.name));
        for (format, file) in [("verilog", "gatebot_ctrl.v"), ("fabric", "gatebot_ehw.v")] {
            export(&dir, &case.spec, format, file);
            let text = tools::run_ok(
                &dir,
                &verilator,
                &["--lint-only", "-Wall", "-Wno-UNUSED", file],
            );
            assert!(!text.contains("%Warning"), "{} {file}: {text}", case.name);
        }
    }
}

/// The minimized evolved controller has fewer rows, and says so.
#[test]
fn minimize_reports_rows_before_and_after() {
    let tmp = tempfile::tempdir().unwrap();
    let case = cases(tmp.path()).remove(0);
    let (_, min, out) = minimize(tmp.path(), &case.spec);
    assert!(min.rows() < case.pla.rows());
    assert!(
        out.contains(&format!("{} rows before", case.pla.rows())),
        "{out}"
    );
    assert!(out.contains(&format!("{} rows after", min.rows())), "{out}");
    assert!(out.contains("exact"), "{out}");
    // a controller whose every row is constant 0 minimizes to one row driving nothing
    let zero = write_case(
        tmp.path(),
        "zero",
        Pla::from_rows(
            8,
            3,
            vec![Row {
                direct: 1,
                inverse: 1,
                or: 7,
            }],
        )
        .unwrap(),
    );
    let dir = subdir(tmp.path(), "zero");
    let (_, min, _) = minimize(&dir, &zero.spec);
    assert_eq!(min.rows(), 1);
    assert_eq!(min.truth_table(), zero.pla.truth_table());
}
