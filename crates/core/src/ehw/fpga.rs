//! The EHW on a real FPGA (paper §5–6: the best chromosome is "downloaded into the robot
//! evolvable hardware board", hardware "for extremely fast real-time robot control"): the text
//! of a complete project for the iCE40 UP5K of the iCEBreaker board, which the open toolchain
//! (Yosys, nextpnr-ice40, icepack) turns into a bitstream, and the reading of what those tools
//! report. Nothing here touches the file system or runs a tool: the CLI does both.
//!
//! The top level, module `gatebot_top`, is the paper's 50-row fabric (SPEC §3: 950
//! architecture bits) with a double-buffered configuration port, so that a new controller is
//! shifted in while the robot runs on the old one:
//!
//! - `cfg_clk`, `cfg_in`, `cfg_latch_n`: on each rising edge of `cfg_clk` with `cfg_latch_n`
//!   high, the configuration chain shifts one bit in from `cfg_in` exactly as the fabric of
//!   [`crate::ehw::fabric`] does (bit 0 of the [`crate::ehw::fabric::bitstream`] first); on a
//!   rising edge with `cfg_latch_n` low the fuses that the arrays read take the chain's bits at
//!   once. A download is therefore [`SHIFT_CYCLES`] clocks, and the motors never see a
//!   half-loaded array. The three pins are pulled up, so an unconnected port neither clocks
//!   nor latches.
//! - `x[7:0]` the sensor inputs, `y[2:0]` the motion code (SPEC §2), combinational from the
//!   fuses as in [`crate::ehw::fabric::fabric`].
//! - Both registers start as the exported controller's bits, so the bitstream boots as that
//!   controller; a blank top level (all fuses 0, every output 0) is what the hardware in the
//!   loop loads controllers into through the chain.
//!
//! A smaller controller of 8 inputs and 3 outputs fits by padding: the rows it lacks are rows
//! that drive nothing, which leave its truth table as it is.

use std::fmt::Write as _;

use crate::ehw::export::Provenance;
use crate::ehw::fabric::ARRAYS;
use crate::ehw::pla::Pla;
use crate::error::FieldError;

/// Rows of the FPGA's fabric: the paper's 50.
pub const ROWS: usize = Pla::PAPER_ROWS;
/// Architecture bits of the FPGA's fabric: 50 rows × (2·8 + 3) = 950.
pub const BITS: usize = ROWS * (2 * Pla::ROBOT_INPUTS + Pla::ROBOT_OUTPUTS);
/// Clock cycles of one download: every bit shifted in, then one latch.
pub const SHIFT_CYCLES: usize = BITS + 1;

/// The top-level module's name.
pub const TOP: &str = "gatebot_top";

/// A board the project can be built for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Board {
    /// The iCEBreaker (1BitSquared): an iCE40 UP5K in the SG48 package, its 8 inputs on PMOD
    /// 1A, its outputs and configuration port on PMOD 1B.
    Icebreaker,
}

/// One signal's pin on a board.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pin {
    /// The top level's port (`x[0]`, `cfg_clk`).
    pub port: &'static str,
    /// The package pin.
    pub pin: u32,
    /// Where it is on the board (`PMOD 1A pin 1`).
    pub place: &'static str,
    /// Whether the FPGA's pull-up is on (the configuration port's pins: idle high).
    pub pullup: bool,
}

impl Board {
    /// The boards by name.
    pub const NAMES: [&'static str; 1] = ["icebreaker"];

    /// The board called `name`.
    ///
    /// # Errors
    ///
    /// A [`FieldError`] on `board` naming the boards there are.
    pub fn from_name(name: &str) -> Result<Self, FieldError> {
        match name {
            "icebreaker" => Ok(Board::Icebreaker),
            _ => Err(FieldError::new(
                "board",
                format!(
                    "unknown board {name:?}; the boards are {}",
                    Self::NAMES.join(", ")
                ),
            )),
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Board::Icebreaker => "icebreaker",
        }
    }

    /// The device as nextpnr-ice40 names it (`--up5k`), and its package (`sg48`).
    pub fn device(self) -> (&'static str, &'static str) {
        match self {
            Board::Icebreaker => ("up5k", "sg48"),
        }
    }

    /// The device's logic cells (a 4-input LUT and a flip-flop each).
    pub fn logic_cells(self) -> usize {
        match self {
            Board::Icebreaker => 5280,
        }
    }

    /// Every port's pin (the iCEBreaker's PMOD pins, as in its schematic and the icestorm
    /// examples' `icebreaker.pcf`).
    pub fn pins(self) -> &'static [Pin] {
        match self {
            Board::Icebreaker => &ICEBREAKER_PINS,
        }
    }
}

/// A pin of a board's table.
const fn pin(port: &'static str, pin: u32, place: &'static str) -> Pin {
    Pin {
        port,
        pin,
        place,
        pullup: false,
    }
}

/// A pin of a board's table with its pull-up on.
const fn pulled_up(port: &'static str, pin: u32, place: &'static str) -> Pin {
    Pin {
        port,
        pin,
        place,
        pullup: true,
    }
}

/// The iCEBreaker's pins: inputs on PMOD 1A, outputs and the configuration port on PMOD 1B.
const ICEBREAKER_PINS: [Pin; 14] = [
    pin("x[0]", 4, "PMOD 1A pin 1"),
    pin("x[1]", 2, "PMOD 1A pin 2"),
    pin("x[2]", 47, "PMOD 1A pin 3"),
    pin("x[3]", 45, "PMOD 1A pin 4"),
    pin("x[4]", 3, "PMOD 1A pin 7"),
    pin("x[5]", 48, "PMOD 1A pin 8"),
    pin("x[6]", 46, "PMOD 1A pin 9"),
    pin("x[7]", 44, "PMOD 1A pin 10"),
    pin("y[0]", 43, "PMOD 1B pin 1"),
    pin("y[1]", 38, "PMOD 1B pin 2"),
    pin("y[2]", 34, "PMOD 1B pin 3"),
    pulled_up("cfg_clk", 42, "PMOD 1B pin 7"),
    pulled_up("cfg_in", 36, "PMOD 1B pin 8"),
    pulled_up("cfg_latch_n", 32, "PMOD 1B pin 9"),
];

/// The fabric's 950 bits for `pla`: its own bits, then rows that drive nothing up to 50.
///
/// # Errors
///
/// A [`FieldError`] on `inputs`, `outputs` or `rows` when the controller does not fit the
/// fabric: other than 8 inputs and 3 outputs, or more than 50 rows.
pub fn fabric_bits(pla: &Pla) -> Result<Vec<bool>, FieldError> {
    let fit = [
        ("inputs", pla.inputs(), Pla::ROBOT_INPUTS),
        ("outputs", pla.outputs(), Pla::ROBOT_OUTPUTS),
    ];
    for (field, has, needs) in fit {
        if has != needs {
            return Err(FieldError::new(
                field,
                format!("the controller has {has}; the FPGA's fabric has {needs}"),
            ));
        }
    }
    if pla.rows() > ROWS {
        return Err(FieldError::new(
            "rows",
            format!(
                "the controller has {}; the FPGA's fabric has {ROWS}",
                pla.rows()
            ),
        ));
    }
    let mut bits: Vec<bool> = (0..pla.bit_len()).map(|k| pla.bit(k)).collect();
    bits.resize(BITS, false);
    Ok(bits)
}

/// `bits` as a Verilog literal of `BITS` bits, bit `BITS-1` first (so that bit `k` of the
/// vector is `bits[k]`).
fn literal(bits: &[bool]) -> String {
    let mut s = format!("{}'b", bits.len());
    s.extend(bits.iter().rev().map(|&b| if b { '1' } else { '0' }));
    s
}

/// The top level: module `gatebot_top(input cfg_clk, input cfg_in, input cfg_latch_n,
/// input [7:0] x, output [2:0] y)`, both registers starting as `initial` (950 bits from
/// [`fabric_bits`]; all `false` for a blank fabric).
pub fn top(initial: &[bool], provenance: &Provenance) -> String {
    debug_assert_eq!(initial.len(), BITS);
    let mut out = String::new();
    out.push_str(
        "// gatebot_top: the reconfigurable gate-level EHW (Keymeulen et al. 1998, §5, Fig. 3) on an\n\
         // FPGA, with a configuration port that downloads a new controller while the robot runs.\n",
    );
    let _ = writeln!(out, "// initial contents ({BITS} architecture bits):");
    provenance.header("//   ", &mut out);
    let _ = write!(
        out,
        "// Download: present architecture bit k on cfg_in at rising edge k of cfg_clk with\n\
         // cfg_latch_n high (bit 0 first, the order of the bitstream file; the chain shifts as\n\
         // gatebot_ehw's), then give one rising edge with cfg_latch_n low: the fuses take the\n\
         // chain at once. {SHIFT_CYCLES} clocks in all; y follows the old fuses until the latch.\n"
    );
    let _ = write!(
        out,
        "module {TOP}(input cfg_clk, input cfg_in, input cfg_latch_n, input [{}:0] x, output [{}:0] y);
  localparam integer ROWS = {ROWS};
  localparam integer N = {};
  localparam integer M = {};
  localparam integer W = 2 * N + M;
  localparam integer BITS = ROWS * W;

  // the configuration chain: a new bit enters at chain[BITS-1] and every bit moves down one
  // place per clock, so the first bit shifted in ends in chain[0]
  reg [BITS-1:0] chain = {init};
  // the fuses the arrays read: the chain, copied on a clock with cfg_latch_n low
  reg [BITS-1:0] fuse = {init};
  always @(posedge cfg_clk)
    if (!cfg_latch_n)
      fuse <= chain;
    else
      chain <= {{cfg_in, chain[BITS-1:1]}};

",
        Pla::ROBOT_INPUTS - 1,
        Pla::ROBOT_OUTPUTS - 1,
        Pla::ROBOT_INPUTS,
        Pla::ROBOT_OUTPUTS,
        init = literal(initial),
    );
    out.push_str(ARRAYS);
    out.push_str("endmodule\n");
    out
}

/// The pin constraints file (`.pcf`) of `board`.
pub fn pcf(board: Board) -> String {
    let mut out = format!(
        "# gatebot_top on the {} board: sensor inputs, motion outputs, configuration port\n",
        board.name()
    );
    for p in board.pins() {
        let pullup = if p.pullup { "-pullup yes " } else { "" };
        let port = format!("{pullup}{}", p.port);
        let _ = writeln!(out, "set_io {port:<23} {:>2}  # {}", p.pin, p.place);
    }
    out
}

/// One tool run of the build, as the `Makefile` and the CLI run it in the project directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Step {
    /// The program (`yosys`, `nextpnr-ice40`, `icepack`).
    pub program: &'static str,
    /// Its arguments.
    pub args: Vec<String>,
    /// The files it reads.
    pub inputs: &'static [&'static str],
    /// The file it makes.
    pub output: &'static str,
}

/// The project's files, in the order they are listed.
pub const PROJECT_FILES: [&str; 4] = ["gatebot_top.v", "gatebot.pcf", "Makefile", "bitstream.txt"];

/// The files a build makes: the synthesised netlist, the placed and routed design, the
/// bitstream, and the tools' logs and nextpnr's JSON report.
pub const BUILD_FILES: [&str; 6] = [
    "gatebot.json",
    "gatebot.asc",
    "gatebot.bin",
    "yosys.log",
    "nextpnr.log",
    "nextpnr-report.json",
];

/// Synthesis (Yosys `synth_ice40`, then `stat` for the cell counts), place and route
/// (nextpnr-ice40, seed 1, with a JSON report), packing (icepack).
pub fn build_steps(board: Board) -> Vec<Step> {
    let (device, package) = board.device();
    let args = |a: &[&str]| a.iter().map(|s| s.to_string()).collect();
    vec![
        Step {
            program: "yosys",
            args: args(&[
                "-q",
                "-l",
                "yosys.log",
                "-p",
                &format!("synth_ice40 -top {TOP} -json gatebot.json; stat"),
                "gatebot_top.v",
            ]),
            inputs: &["gatebot_top.v"],
            output: "gatebot.json",
        },
        Step {
            program: "nextpnr-ice40",
            args: args(&[
                "-q",
                &format!("--{device}"),
                "--package",
                package,
                "--seed",
                "1",
                "--json",
                "gatebot.json",
                "--pcf",
                "gatebot.pcf",
                "--asc",
                "gatebot.asc",
                "--log",
                "nextpnr.log",
                "--report",
                "nextpnr-report.json",
            ]),
            inputs: &["gatebot.json", "gatebot.pcf"],
            output: "gatebot.asc",
        },
        Step {
            program: "icepack",
            args: args(&["gatebot.asc", "gatebot.bin"]),
            inputs: &["gatebot.asc"],
            output: "gatebot.bin",
        },
    ]
}

/// An argument as a shell word in a Makefile recipe.
fn shell_word(arg: &str) -> String {
    let plain = arg
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || "-_./=".contains(c));
    if plain {
        arg.to_string()
    } else {
        format!("'{}'", arg.replace('\'', r"'\''"))
    }
}

/// The `Makefile`: `make` builds `gatebot.bin` by [`build_steps`], `make prog` writes it to
/// the board's flash with iceprog, `make clean` removes what the build made.
pub fn makefile(board: Board) -> String {
    let mut out = format!(
        "# gatebot_top for the {} board: make (synthesis, place and route, packing), make prog\n\
         # (iceprog writes gatebot.bin to the board's flash), make clean\n\n\
         all: gatebot.bin\n",
        board.name()
    );
    for step in build_steps(board) {
        let words: Vec<String> = step.args.iter().map(|a| shell_word(a)).collect();
        let _ = write!(
            out,
            "\n{}: {}\n\t{} {}\n",
            step.output,
            step.inputs.join(" "),
            step.program,
            words.join(" ")
        );
    }
    let _ = write!(
        out,
        "\nprog: gatebot.bin\n\ticeprog gatebot.bin\n\nclean:\n\trm -f {}\n\n.PHONY: all prog clean\n",
        BUILD_FILES.join(" ")
    );
    out
}

/// The project for `pla` on `board`: [`PROJECT_FILES`] with their text.
///
/// # Errors
///
/// What [`fabric_bits`] refuses: a controller that does not fit the fabric.
pub fn project(
    pla: &Pla,
    provenance: &Provenance,
    board: Board,
) -> Result<Vec<(&'static str, String)>, FieldError> {
    let bits = fabric_bits(pla)?;
    let mut stream = String::with_capacity(2 * BITS);
    for &b in &bits {
        stream.push(if b { '1' } else { '0' });
        stream.push('\n');
    }
    let texts = [top(&bits, provenance), pcf(board), makefile(board), stream];
    Ok(PROJECT_FILES.into_iter().zip(texts).collect())
}

/// What a build took and how fast it runs, from the tools' own reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The board.
    pub board: Board,
    /// 4-input LUTs after synthesis (Yosys `SB_LUT4`).
    pub luts: usize,
    /// Flip-flops after synthesis (Yosys `SB_DFF*`).
    pub flip_flops: usize,
    /// Logic cells placed (nextpnr `ICESTORM_LC`), of [`Board::logic_cells`].
    pub logic_cells: usize,
    /// The configuration clock's highest frequency, as nextpnr reports it (MHz).
    pub fmax_mhz: f64,
    /// The slowest path from an input pin to an output pin, as nextpnr reports it (ns): the
    /// fabric's combinational delay from a sensor to a motor.
    pub input_to_output_ns: Option<f64>,
    /// The slowest path from a fuse to an output pin (ns).
    pub fuse_to_output_ns: Option<f64>,
}

impl Report {
    /// Architecture bits of the fabric.
    pub const CONFIG_BITS: usize = BITS;

    /// Time to download a controller at [`Report::fmax_mhz`]: [`SHIFT_CYCLES`] clocks (µs).
    pub fn download_us(&self) -> f64 {
        SHIFT_CYCLES as f64 / self.fmax_mhz
    }

    /// The report of a build from Yosys's log (its last `stat`) and nextpnr's `--report` JSON.
    ///
    /// # Errors
    ///
    /// A [`FieldError`] naming what is missing from either (`yosys.log: stat`,
    /// `nextpnr-report.json: fmax`, ...).
    pub fn from_tools(board: Board, yosys_log: &str, nextpnr: &str) -> Result<Self, FieldError> {
        let (luts, flip_flops) = yosys_cells(yosys_log)?;
        let missing =
            |what: &str| FieldError::new(format!("nextpnr-report.json: {what}"), "missing");
        let json: serde_json::Value = serde_json::from_str(nextpnr)
            .map_err(|e| FieldError::new("nextpnr-report.json", e.to_string()))?;
        let logic_cells = json["utilization"]["ICESTORM_LC"]["used"]
            .as_u64()
            .ok_or_else(|| missing("utilization.ICESTORM_LC.used"))?
            as usize;
        let fmax_mhz = json["fmax"]
            .as_object()
            .and_then(|clocks| {
                clocks
                    .values()
                    .filter_map(|c| c["achieved"].as_f64())
                    .reduce(f64::min)
            })
            .filter(|f| *f > 0.0)
            .ok_or_else(|| missing("fmax"))?;
        let path = |from_async: bool| {
            json["critical_paths"].as_array().and_then(|paths| {
                paths
                    .iter()
                    .filter(|p| {
                        p["to"].as_str() == Some("<async>")
                            && (p["from"].as_str() == Some("<async>")) == from_async
                    })
                    .filter_map(|p| {
                        let steps = p["path"].as_array()?;
                        steps
                            .iter()
                            .map(|s| s["delay"].as_f64())
                            .sum::<Option<f64>>()
                    })
                    .reduce(f64::max)
            })
        };
        Ok(Self {
            board,
            luts,
            flip_flops,
            logic_cells,
            fmax_mhz,
            input_to_output_ns: path(true),
            fuse_to_output_ns: path(false),
        })
    }
}

/// The LUTs and flip-flops of the last `stat` in a Yosys log.
fn yosys_cells(log: &str) -> Result<(usize, usize), FieldError> {
    let at = log
        .rfind("Number of cells:")
        .ok_or_else(|| FieldError::new("yosys.log: stat", "missing"))?;
    let (mut luts, mut flops) = (0, 0);
    for line in log[at..].lines().skip(1) {
        let mut words = line.split_whitespace();
        let (Some(cell), Some(count)) = (words.next(), words.next()) else {
            break;
        };
        let Ok(count) = count.parse::<usize>() else {
            break;
        };
        if cell == "SB_LUT4" {
            luts += count;
        } else if cell.starts_with("SB_DFF") {
            flops += count;
        }
    }
    Ok((luts, flops))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ehw::handcoded;
    use crate::ehw::pla::Row;

    #[test]
    fn a_small_controller_is_padded_with_rows_that_drive_nothing() {
        let pla = handcoded::pla();
        let bits = fabric_bits(&pla).unwrap();
        assert_eq!(bits.len(), BITS);
        let mut padded = Pla::from_rows(8, 3, vec![Row::default(); ROWS]).unwrap();
        for (k, &b) in bits.iter().enumerate() {
            padded.set_bit(k, b);
        }
        assert_eq!(padded.truth_table(), pla.truth_table());
        assert!(bits[pla.bit_len()..].iter().all(|b| !b));
    }

    #[test]
    fn a_controller_that_does_not_fit_names_the_field() {
        let wide = Pla::from_rows(5, 3, vec![Row::default()]).unwrap();
        assert_eq!(fabric_bits(&wide).unwrap_err().field, "inputs");
        let narrow = Pla::from_rows(8, 2, vec![Row::default()]).unwrap();
        assert_eq!(fabric_bits(&narrow).unwrap_err().field, "outputs");
        let tall = Pla::from_rows(8, 3, vec![Row::default(); ROWS + 1]).unwrap();
        let e = fabric_bits(&tall).unwrap_err();
        assert_eq!(e.field, "rows");
        assert!(e.reason.contains("51"), "{e}");
        assert_eq!(Board::from_name("ulx3s").unwrap_err().field, "board");
    }

    #[test]
    fn the_top_level_starts_as_the_controller() {
        let pla = handcoded::pla();
        let bits = fabric_bits(&pla).unwrap();
        let v = top(&bits, &Provenance::new("handcoded"));
        let lit = literal(&bits);
        assert_eq!(v.matches(&lit).count(), 2, "chain and fuses");
        // bit 0 of the vector is the last character of the literal
        assert_eq!(lit.ends_with('1'), bits[0]);
        assert!(v.contains("module gatebot_top(input cfg_clk, input cfg_in, input cfg_latch_n"));
        assert!(v.contains("if (!cfg_latch_n)"));
        assert!(v.contains("chain <= {cfg_in, chain[BITS-1:1]};"));
        assert!(v.contains("fuse <= chain;"));
    }

    #[test]
    fn the_pins_are_distinct_and_cover_every_port() {
        let pins = Board::Icebreaker.pins();
        let mut numbers: Vec<u32> = pins.iter().map(|p| p.pin).collect();
        numbers.sort_unstable();
        numbers.dedup();
        assert_eq!(numbers.len(), pins.len());
        let pcf = pcf(Board::Icebreaker);
        for port in ["x[7]", "y[2]"] {
            assert!(pcf.contains(&format!("set_io {port} ")), "{pcf}");
        }
        for port in ["cfg_clk", "cfg_in", "cfg_latch_n"] {
            assert!(
                pcf.contains(&format!("set_io -pullup yes {port} ")),
                "{pcf}"
            );
        }
    }

    #[test]
    fn the_makefile_runs_the_build_steps() {
        let m = makefile(Board::Icebreaker);
        assert!(m.contains("\nall: gatebot.bin\n"));
        assert!(
            m.contains("'synth_ice40 -top gatebot_top -json gatebot.json; stat'"),
            "{m}"
        );
        assert!(m.contains("nextpnr-ice40 -q --up5k --package sg48"), "{m}");
        assert!(m.contains("\ngatebot.bin: gatebot.asc\n\ticepack gatebot.asc gatebot.bin\n"));
    }

    #[test]
    fn a_report_reads_the_tools() {
        let log = "   Number of cells:  9\n     SB_LUT4   7\n   Number of cells:  3076\n     \
                   SB_DFFE                      1900\n     SB_LUT4                      1176\n\n\
                   End of script.\n";
        let np = r#"{"utilization": {"ICESTORM_LC": {"available": 5280, "used": 2566}},
            "fmax": {"clk": {"achieved": 172.0, "constraint": 12}},
            "critical_paths": [
              {"from": "<async>", "to": "<async>", "path": [{"delay": 30.0}, {"delay": 3.5}]},
              {"from": "posedge clk", "to": "<async>", "path": [{"delay": 31.0}]}]}"#;
        let r = Report::from_tools(Board::Icebreaker, log, np).unwrap();
        assert_eq!((r.luts, r.flip_flops, r.logic_cells), (1176, 1900, 2566));
        assert_eq!(r.fmax_mhz, 172.0);
        assert_eq!(r.input_to_output_ns, Some(33.5));
        assert_eq!(r.fuse_to_output_ns, Some(31.0));
        assert!((r.download_us() - 951.0 / 172.0).abs() < 1e-12);
        let e = Report::from_tools(Board::Icebreaker, "", np).unwrap_err();
        assert_eq!(e.field, "yosys.log: stat");
        let e = Report::from_tools(Board::Icebreaker, log, "{}").unwrap_err();
        assert!(e.field.starts_with("nextpnr-report.json"), "{e}");
    }
}
