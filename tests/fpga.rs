//! The EHW on a real FPGA and the robot driven by the circuit (paper §5–6: the bits
//! "downloaded into the robot evolvable hardware board"), checked by the tools themselves:
//!
//! - `export --format fpga` builds with Yosys, nextpnr-ice40 and icepack into a bitstream for
//!   the iCE40 UP5K, and that bitstream, read back by icestorm (`iceunpack`, `icebox_vlog`)
//!   and simulated by Icarus Verilog, boots as the controller and takes another one through
//!   its configuration port; without the tools the project is written and the way to build it
//!   said; bad input is refused before anything is written.
//! - `run --hardware verilator` and `assess --hardware verilator` equal the software's runs,
//!   bit for bit, and without Verilator are one line, exit 2.
//!
//! Tools are found by `crate::tools`: absent, a test prints `SKIPPED` and passes, except under
//! CI.

use std::path::Path;
use std::process::Output;

use gatebot_core::ehw::fpga::{self, fabric_bits};
use gatebot_core::ehw::handcoded;
use gatebot_core::ehw::pla::{ControllerFile, Pla, Row};

use crate::common::{
    assert_ok, assert_one_line_error, command, gatebot, read_json, repo_file, stdout,
};
use crate::tools;

/// The arguments of `export --controller CONTROLLER --format fpga --out OUT`, then `extra`.
fn fpga_args<'a>(controller: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "export",
        "--controller",
        controller,
        "--format",
        "fpga",
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    args
}

/// The evolved `concave` controller shipped in `controllers/`.
fn evolved() -> (String, Pla) {
    let path = repo_file("controllers/evolved/concave-seed1.json");
    let text = std::fs::read_to_string(&path).unwrap();
    (
        path.display().to_string(),
        ControllerFile::parse(&text).unwrap().1,
    )
}

/// `gatebot ARGS` in `dir` with `PATH` an empty directory: no tool is found.
fn without_tools(dir: &Path, args: &[&str]) -> Output {
    let empty = dir.join("empty-path");
    std::fs::create_dir_all(&empty).unwrap();
    command(dir)
        .args(args)
        .env("PATH", &empty)
        .output()
        .expect("gatebot runs")
}

/// The names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// `name.mem`: the motion code of every input state, for `$readmemb`.
fn write_expected(dir: &Path, name: &str, pla: &Pla) {
    let text: String = pla
        .motion_table()
        .iter()
        .map(|y| format!("{y:03b}\n"))
        .collect();
    std::fs::write(dir.join(format!("{name}.mem")), text).unwrap();
}

/// The testbench of a top level instantiated by `instance`: at power-up the outputs are
/// `boot.mem`'s; then `second.txt` is shifted in (the outputs stay `boot.mem`'s until the
/// latch) and latched, and they are `second.mem`'s.
fn testbench(instance: &str) -> String {
    format!(
        "`timescale 1ns/1ns
module tb;
  reg cfg_clk = 1'b0;
  reg cfg_in = 1'b0;
  reg cfg_latch_n = 1'b1;
  reg [7:0] x = 8'd0;
  wire [2:0] y;
  reg [2:0] boot [0:255];
  reg [2:0] second [0:255];
  reg bits [0:{bits}-1];
  integer i, k;
  {instance}
  task expect_table(input integer which);
    for (i = 0; i < 256; i = i + 1) begin
      x = i;
      #1;
      if (y !== (which == 0 ? boot[i] : second[i]))
        $fatal(1, \"mismatch at x=%0d after %0d clocks: y=%b\", i, k, y);
    end
  endtask
  initial begin
    $readmemb(\"boot.mem\", boot);
    $readmemb(\"second.mem\", second);
    $readmemb(\"second.txt\", bits);
    k = 0;
    expect_table(0);
    for (k = 0; k < {bits}; k = k + 1) begin
      cfg_in = bits[k];
      #1 cfg_clk = 1'b1;
      #1 cfg_clk = 1'b0;
      if (k == {half}) expect_table(0);
    end
    expect_table(0);
    cfg_latch_n = 1'b0;
    #1 cfg_clk = 1'b1;
    #1 cfg_clk = 1'b0;
    cfg_latch_n = 1'b1;
    expect_table(1);
    $display(\"PASS boot and download\");
    $finish;
  end
endmodule
",
        bits = fpga::BITS,
        half = fpga::BITS / 2
    )
}

/// Writes `boot.mem`, `second.mem` and `second.txt` (the second controller's 950 bits).
fn write_vectors(dir: &Path, boot: &Pla, second: &Pla) {
    write_expected(dir, "boot", boot);
    write_expected(dir, "second", second);
    let bits: String = fabric_bits(second)
        .unwrap()
        .iter()
        .map(|&b| if b { "1\n" } else { "0\n" })
        .collect();
    std::fs::write(dir.join("second.txt"), bits).unwrap();
}

/// Compiles and runs the testbench over `files` in `dir`: (passed, output).
fn simulate(dir: &Path, files: &[&str]) -> (bool, String) {
    let (iverilog, vvp) = tools::iverilog().expect("checked by the caller");
    let mut args = vec!["-g2005", "-o", "sim", "tb.v"];
    args.extend_from_slice(files);
    tools::run_ok(dir, &iverilog, &args);
    let out = tools::run(dir, &vvp, &["-n", "sim"]);
    let text = tools::text(&out);
    (out.status.success() && text.contains("PASS"), text)
}

/// The instance of icebox_vlog's `chip`, whose ports keep the pcf's names (escaped).
fn chip_instance() -> String {
    let mut ports: Vec<String> = (0..8).map(|i| format!(".\\x[{i}] (x[{i}])")).collect();
    ports.extend((0..3).map(|j| format!(".\\y[{j}] (y[{j}])")));
    for p in ["cfg_clk", "cfg_in", "cfg_latch_n"] {
        ports.push(format!(".{p}({p})"));
    }
    format!("chip dut({});", ports.join(", "))
}

const TOP_INSTANCE: &str =
    "gatebot_top dut(.cfg_clk(cfg_clk), .cfg_in(cfg_in), .cfg_latch_n(cfg_latch_n), .x(x), .y(y));";

/// The export builds a bitstream for the UP5K whose report is within the device, and the
/// bitstream itself, read back and simulated, boots as the evolved controller and takes the
/// hand-coded one through the configuration port (as the project's Verilog does). Testing
/// the test: the same simulation expecting another controller at boot fails. A second build
/// gives the same bitstream, byte for byte.
#[test]
#[ignore = "slow tier (two place-and-routes, about 40 s on 2 cores): cargo test -- --ignored"]
fn fpga_bitstream_boots_as_the_controller_and_downloads_another() {
    let (Some(_), Some(_), Some((iceunpack, icebox_vlog)), Some(_)) = (
        tools::yosys(),
        tools::ice40(),
        tools::icestorm_readers(),
        tools::iverilog(),
    ) else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let (spec, pla) = evolved();
    let out = tmp.path().join("fpga");
    let o = gatebot(tmp.path(), &fpga_args(&spec, out.to_str().unwrap(), &[]));
    assert_ok(&o);
    let line = stdout(&o);
    assert!(
        line.starts_with("Built ") && line.contains("logic cells"),
        "{line}"
    );
    let report = read_json(&out.join("report.json"));
    let number = |k: &str| {
        report[k]
            .as_f64()
            .unwrap_or_else(|| panic!("{k}: {report}"))
    };
    assert!(number("luts") > 0.0 && number("luts") <= number("logic_cells"));
    assert!(number("logic_cells") <= number("logic_cells_available"));
    assert_eq!(number("logic_cells_available"), 5280.0);
    assert_eq!(number("flip_flops"), 2.0 * 950.0, "the chain and the fuses");
    assert!(
        number("fmax_mhz") > 12.0,
        "faster than the board's clock: {report}"
    );
    assert_eq!(number("config_bits"), 950.0);
    let download = 951.0 / number("fmax_mhz");
    assert!((number("download_us") - download).abs() < 1e-9, "{report}");
    let bin = std::fs::metadata(out.join("gatebot.bin")).unwrap();
    assert!(bin.len() > 100_000, "a UP5K bitstream: {} bytes", bin.len());
    eprintln!("fpga: {}", line.trim());

    let second = handcoded::pla();
    write_vectors(&out, &pla, &second);
    std::fs::write(out.join("tb.v"), testbench(TOP_INSTANCE)).unwrap();
    let (ok, text) = simulate(&out, &["gatebot_top.v"]);
    assert!(ok, "gatebot_top.v: {text}");

    tools::run_ok(&out, &iceunpack, &["gatebot.bin", "unpacked.asc"]);
    // icebox_vlog reads the pins of a pcf but not its options (the pull-ups)
    let pcf = std::fs::read_to_string(out.join("gatebot.pcf")).unwrap();
    std::fs::write(out.join("pins.pcf"), pcf.replace("-pullup yes ", "")).unwrap();
    let chip = tools::run(&out, &icebox_vlog, &["-p", "pins.pcf", "unpacked.asc"]);
    assert!(chip.status.success(), "{}", tools::text(&chip));
    std::fs::write(out.join("chip.v"), &chip.stdout).unwrap();
    std::fs::write(out.join("tb.v"), testbench(&chip_instance())).unwrap();
    let (ok, text) = simulate(&out, &["chip.v"]);
    assert!(ok, "the bitstream: {text}");
    eprintln!("fpga: the bitstream: {}", text.trim());

    write_vectors(&out, &second, &second);
    let (ok, text) = simulate(&out, &["chip.v"]);
    assert!(!ok && text.contains("mismatch at x="), "{text}");

    // the same controller builds into the same bitstream
    let again = tmp.path().join("again");
    let o = gatebot(tmp.path(), &fpga_args(&spec, again.to_str().unwrap(), &[]));
    assert_ok(&o);
    let bytes = |dir: &Path| std::fs::read(dir.join("gatebot.bin")).unwrap();
    assert!(bytes(&again) == bytes(&out), "two builds, two bitstreams");
}

/// Without the tools the project is written whole, nothing is built, and one line says how
/// to build it.
#[test]
fn fpga_export_without_the_tools_writes_the_project_and_says_how() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("project");
    let o = without_tools(
        tmp.path(),
        &fpga_args(
            "handcoded",
            out.to_str().unwrap(),
            &["--board", "icebreaker"],
        ),
    );
    assert_ok(&o);
    let text = stdout(&o);
    assert_eq!(text.lines().count(), 1, "{text}");
    assert!(text.contains("make -C") && text.contains("yosys"), "{text}");
    let mut expected: Vec<String> = fpga::PROJECT_FILES.map(String::from).to_vec();
    expected.sort();
    assert_eq!(listing(&out), expected);
    let makefile = std::fs::read_to_string(out.join("Makefile")).unwrap();
    assert!(
        makefile.contains("nextpnr-ice40 -q --up5k --package sg48"),
        "{makefile}"
    );
    let pcf = std::fs::read_to_string(out.join("gatebot.pcf")).unwrap();
    assert!(pcf.contains("set_io x[0]"), "{pcf}");
    assert!(pcf.contains("set_io -pullup yes cfg_latch_n"), "{pcf}");
    let bits = std::fs::read_to_string(out.join("bitstream.txt")).unwrap();
    assert_eq!(bits.lines().count(), 950);
    // a second export into the same project needs --force
    let again = without_tools(
        tmp.path(),
        &fpga_args("handcoded", out.to_str().unwrap(), &[]),
    );
    assert_one_line_error(&again, 2, &["holds", "already", "--force"]);
}

/// A controller that does not fit the fabric and so does not fit the board.
fn write_controller(dir: &Path, name: &str, pla: &Pla) -> String {
    let path = dir.join(name);
    std::fs::write(
        &path,
        ControllerFile::new(pla, Default::default()).to_json(),
    )
    .unwrap();
    path.display().to_string()
}

/// Bad input is one line naming the file or flag and the field, exit 2, and nothing is
/// written: an unknown board, a controller of the wrong size, a directory holding another
/// run, `--board` without `--format fpga`, no `--out`.
#[test]
fn fpga_export_refuses_bad_input_before_writing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let out = dir.join("never");
    let out_s = out.to_str().unwrap();
    let fpga_export =
        |spec: &str, extra: &[&str]| without_tools(dir, &fpga_args(spec, out_s, extra));
    let o = fpga_export("handcoded", &["--board", "ulx3s"]);
    assert_one_line_error(&o, 2, &["--board", "ulx3s", "icebreaker"]);
    let small = Pla::from_rows(5, 3, vec![Row::new(1, 0, 1)]).unwrap();
    let spec = write_controller(dir, "small.json", &small);
    assert_one_line_error(
        &fpga_export(&spec, &[]),
        2,
        &["small.json", "inputs", "has 5"],
    );
    let tall = Pla::from_rows(8, 3, vec![Row::new(1, 0, 1); 51]).unwrap();
    let spec = write_controller(dir, "tall.json", &tall);
    assert_one_line_error(
        &fpga_export(&spec, &[]),
        2,
        &["tall.json", "rows", "51", "50"],
    );
    assert!(!out.exists(), "nothing written");

    let run = dir.join("run");
    std::fs::create_dir(&run).unwrap();
    std::fs::write(run.join("run.json"), "{}").unwrap();
    let o = without_tools(
        dir,
        &fpga_args("handcoded", run.to_str().unwrap(), &["--force"]),
    );
    assert_one_line_error(&o, 2, &["run.json", "another gatebot run"]);
    assert_eq!(listing(&run), ["run.json"]);

    let file = dir.join("small.json");
    let o = without_tools(dir, &fpga_args("handcoded", file.to_str().unwrap(), &[]));
    assert_one_line_error(&o, 2, &["small.json", "is a file"]);
    let o = gatebot(
        dir,
        &[
            "export",
            "--controller",
            "handcoded",
            "--format",
            "verilog",
            "--board",
            "icebreaker",
        ],
    );
    assert_one_line_error(&o, 2, &["--board", "--format fpga"]);
    let o = gatebot(
        dir,
        &["export", "--controller", "handcoded", "--format", "fpga"],
    );
    assert_one_line_error(&o, 2, &["--out"]);
}

/// `gatebot run ARGS --json` (with `--out DIR`): the summary and `trajectory.csv`.
fn run_json(dir: &Path, args: &[&str], out: &Path) -> (serde_json::Value, Vec<u8>) {
    let mut all = vec!["run"];
    all.extend_from_slice(args);
    all.extend(["--json", "--out", out.to_str().unwrap()]);
    let o = gatebot(dir, &all);
    assert_ok(&o);
    let summary: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    (summary, std::fs::read(out.join("trajectory.csv")).unwrap())
}

/// The circuit's fields out of a summary, checked: (summary without them, motions asked).
fn without_circuit(mut v: serde_json::Value) -> (serde_json::Value, u64) {
    let fields = v.as_object_mut().unwrap();
    assert_eq!(fields.remove("hardware").unwrap(), "verilator");
    assert_eq!(fields.remove("clock_cycles").unwrap(), 951, "one download");
    let motions = fields.remove("hardware_motions").unwrap().as_u64().unwrap();
    (v, motions)
}

/// Driven by the Verilator model, the evolved controller in `concave` and the hand-coded one
/// give the software's summary (legs, reaches, steps, fitness, states) and trajectory, byte
/// for byte; the circuit was asked for every motion of the episode and of the 64 legs.
#[test]
fn hil_run_equals_the_software_run() {
    if tools::verilator().is_none() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let (evolved, _) = evolved();
    for (name, spec) in [("evolved", evolved.as_str()), ("handcoded", "handcoded")] {
        let args = ["--controller", spec, "--world", "concave"];
        let soft_dir = tmp.path().join(format!("{name}-software"));
        let (software, soft_traj) = run_json(tmp.path(), &args, &soft_dir);
        let mut hw_args = args.to_vec();
        hw_args.extend(["--hardware", "verilator"]);
        let hard_dir = tmp.path().join(format!("{name}-hardware"));
        let (hardware, hard_traj) = run_json(tmp.path(), &hw_args, &hard_dir);
        let (hardware, motions) = without_circuit(hardware);
        assert_eq!(hardware, software, "{name}");
        assert!(hard_traj == soft_traj, "{name}: trajectory.csv differs");
        let steps = software["steps"].as_u64().unwrap();
        assert!(
            motions > steps,
            "{name}: {motions} motions, episode {steps} steps"
        );
        let summary = read_json(&hard_dir.join("summary.json"));
        assert_eq!(summary["hardware"], "verilator");
        eprintln!("hil {name}: {software} ({motions} motions from the circuit)");
    }
    assert_eq!(
        read_json(&tmp.path().join("evolved-software/summary.json"))["reaches"],
        64
    );
}

/// `assess --hardware verilator` in three worlds equals the software's assessment.
#[test]
fn hil_assess_equals_the_software_assessment() {
    if tools::verilator().is_none() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let (spec, _) = evolved();
    let assess = |extra: &[&str]| {
        let mut args = vec![
            "assess",
            "--controller",
            &spec,
            "--worlds",
            "concave,convex,complex",
            "--json",
        ];
        args.extend_from_slice(extra);
        let o = gatebot(tmp.path(), &args);
        assert_ok(&o);
        serde_json::from_str::<serde_json::Value>(&stdout(&o)).unwrap()
    };
    let software = assess(&[]);
    let (hardware, motions) = without_circuit(assess(&["--hardware", "verilator"]));
    assert_eq!(hardware, software);
    assert!(motions > 0);
}

/// Without Verilator, `--hardware verilator` is one line naming it, exit 2.
#[test]
fn hil_without_verilator_is_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    for command in ["run", "assess"] {
        let world = if command == "run" {
            "--world"
        } else {
            "--worlds"
        };
        let o = without_tools(
            tmp.path(),
            &[
                command,
                "--controller",
                "handcoded",
                world,
                "concave",
                "--hardware",
                "verilator",
            ],
        );
        assert_one_line_error(&o, 2, &["--hardware verilator", "not on PATH"]);
    }
}

/// The top level passes Verilator's lint with every warning on.
#[test]
fn verilator_lints_the_top_level() {
    let Some(verilator) = tools::verilator() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let (spec, _) = evolved();
    let out = tmp.path().join("project");
    let args = fpga_args(&spec, out.to_str().unwrap(), &[]);
    assert_ok(&without_tools(tmp.path(), &args));
    let text = tools::run_ok(&out, &verilator, &["--lint-only", "-Wall", "gatebot_top.v"]);
    assert!(!text.contains("%Warning"), "{text}");
}
