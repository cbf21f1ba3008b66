//! What the hardware path prints and writes (paper §5–6, the EHW board): the FPGA build's
//! report and its summary line, and the hardware-in-the-loop fields of a replay or an
//! assessment. Text for people and JSON for scripts, from the same numbers.

use gatebot_core::ehw::fpga::{Report, SHIFT_CYCLES};
use gatebot_core::ehw::pla::Pla;
use serde_json::{Value, json};

/// How a run used the circuit it was driven by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CircuitUse {
    /// The circuit (`verilator`).
    pub hardware: &'static str,
    /// Clock cycles given to it (the downloads through its configuration chain).
    pub clock_cycles: u64,
    /// Motions it was asked for.
    pub motions: u64,
}

/// `summary` (an object: `run --json`'s or `assess --json`'s) with the circuit's fields.
pub fn with_circuit(mut summary: Value, used: &CircuitUse) -> Value {
    if let Value::Object(fields) = &mut summary {
        fields.insert("hardware".into(), used.hardware.into());
        fields.insert("clock_cycles".into(), used.clock_cycles.into());
        fields.insert("hardware_motions".into(), used.motions.into());
    }
    summary
}

/// The line after a replay's or an assessment's own: who drove and what it took.
pub fn circuit_line(used: &CircuitUse) -> String {
    let model = match used.hardware {
        "verilator" => "Verilator",
        other => other,
    };
    format!(
        "Every motion from the {model} model of the fabric: {} motions; the controller clocked \
         in through the configuration chain in {} clock cycles.",
        used.motions, used.clock_cycles
    )
}

/// The line `gatebot export --out FILE` ends with: the file, what it holds (`what`), and its
/// size. `rows` is how many of `pla`'s rows the file holds: a Berkeley PLA leaves out the rows
/// that never make an output 1, and then the line says so.
pub fn export_line(path: &str, what: &str, pla: &Pla, rows: usize) -> String {
    let size = match pla.rows().saturating_sub(rows) {
        0 => format!(
            "{rows} rows, {} inputs, {} outputs, {} architecture bits",
            pla.inputs(),
            pla.outputs(),
            pla.bit_len()
        ),
        other => format!(
            "{rows} rows, {} inputs, {} outputs; the controller's other {other} of its {} rows \
             never make an output 1 and are left out",
            pla.inputs(),
            pla.outputs(),
            pla.rows()
        ),
    };
    format!("Wrote {path} ({what}; {size}).")
}

/// `report.json` of an FPGA build: the board, the device's and the design's sizes, the
/// clock nextpnr closes, the paths to the outputs, and the time a download takes at it.
pub fn fpga_report_json(r: &Report, build_seconds: f64) -> Value {
    let (device, package) = r.board.device();
    json!({
        "board": r.board.name(),
        "device": device,
        "package": package,
        "luts": r.luts,
        "flip_flops": r.flip_flops,
        "logic_cells": r.logic_cells,
        "logic_cells_available": r.board.logic_cells(),
        "fmax_mhz": r.fmax_mhz,
        "input_to_output_ns": r.input_to_output_ns,
        "fuse_to_output_ns": r.fuse_to_output_ns,
        "config_bits": Report::CONFIG_BITS,
        "download_cycles": SHIFT_CYCLES,
        "download_us": r.download_us(),
        "build_seconds": build_seconds,
        "gatebot_version": gatebot_core::VERSION,
    })
}

/// The line after a build.
pub fn fpga_built_line(dir: &str, r: &Report, build_seconds: f64) -> String {
    let delay = r.input_to_output_ns.map_or(String::new(), |ns| {
        format!(", sensors to motors {ns:.1} ns")
    });
    format!(
        "Built {dir}/gatebot.bin for the {} in {build_seconds:.0} s: {} LUTs and {} flip-flops \
         in {} of {} logic cells; the configuration clock closes at {:.1} MHz{delay}; a new \
         controller ({} bits) downloads in {:.2} µs. report.json has the numbers.",
        r.board.name(),
        r.luts,
        r.flip_flops,
        r.logic_cells,
        r.board.logic_cells(),
        r.fmax_mhz,
        Report::CONFIG_BITS,
        r.download_us()
    )
}

/// The line after writing a project without building it: which tools are missing, and how
/// to build it.
pub fn fpga_project_line(dir: &str, missing: &[&str]) -> String {
    format!(
        "Wrote the FPGA project in {dir} ({} not found, so not built); build it with `make -C \
         {dir}` once Yosys, nextpnr-ice40 and icepack are installed (Debian: apt-get install \
         yosys nextpnr-ice40 fpga-icestorm).",
        missing.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use gatebot_core::ehw::fpga::Board;

    #[test]
    fn the_report_has_the_fields_of_the_issue() {
        let r = Report {
            board: Board::Icebreaker,
            luts: 1176,
            flip_flops: 1900,
            logic_cells: 2566,
            fmax_mhz: 172.0,
            input_to_output_ns: Some(33.4),
            fuse_to_output_ns: None,
        };
        let v = fpga_report_json(&r, 40.0);
        for k in [
            "luts",
            "flip_flops",
            "fmax_mhz",
            "config_bits",
            "download_us",
        ] {
            assert!(v[k].is_number(), "{k}: {v}");
        }
        assert_eq!(v["config_bits"], 950);
        assert!(fpga_built_line("out", &r, 40.0).contains("2566 of 5280 logic cells"));
        let used = CircuitUse {
            hardware: "verilator",
            clock_cycles: 951,
            motions: 12,
        };
        let s = with_circuit(json!({"reaches": 3}), &used);
        assert_eq!(s["hardware"], "verilator");
        assert_eq!(s["clock_cycles"], 951);
        assert_eq!(s["reaches"], 3);
    }
}
