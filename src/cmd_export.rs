//! `gatebot export`: a controller as files that hardware tools read (paper §5: the best
//! architecture bits are "downloaded into the robot evolvable hardware board"). The text comes
//! from `gatebot_core::ehw::export`, `::fabric` and `::fpga`; this command only picks the
//! format and the destination, and for `--format fpga` runs the FPGA tools when they are there.

use std::io::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::Context as _;
use gatebot_core::ehw::export::{self, Provenance};
use gatebot_core::ehw::fabric;
use gatebot_core::ehw::fpga::{self, Board};
use gatebot_core::ehw::pla::Pla;
use gatebot_render::hardware as render;

use crate::args::{ExportArgs, ExportFormat};
use crate::files::{OutDir, refuse_existing, write_atomic};
use crate::hardware;
use crate::input::{bad, load_controller};

pub fn export(args: &ExportArgs) -> anyhow::Result<()> {
    let (file, pla) = load_controller(&args.input.controller)?;
    let provenance = Provenance::from_file(&args.input.controller, &file);
    if args.format != ExportFormat::Fpga && args.board.is_some() {
        return bad("--board", "is for --format fpga");
    }
    let (text, what) = match args.format {
        ExportFormat::Fpga => return fpga_project(args, &pla, &provenance),
        ExportFormat::Verilog => (export::verilog(&pla, &provenance), "module gatebot_ctrl"),
        ExportFormat::Fabric => (fabric::fabric(&pla, &provenance), "module gatebot_ehw"),
        ExportFormat::Bitstream => (fabric::bitstream(&pla), "bitstream"),
        ExportFormat::Pla => (export::berkeley_pla(&pla, &provenance), "Berkeley PLA"),
    };
    match &args.output {
        Some(path) => {
            refuse_existing(path, args.force)?;
            write_atomic(path, text.as_bytes(), false)?;
            let rows = match args.format {
                ExportFormat::Pla => export::live_rows(&pla),
                _ => pla.rows(),
            };
            let shown = path.display().to_string();
            outln!("{}", render::export_line(&shown, what, &pla, rows))?;
        }
        None => {
            let mut out = std::io::stdout().lock();
            out.write_all(text.as_bytes())
                .and_then(|()| out.flush())
                .context("cannot write to standard output")?;
        }
    }
    Ok(())
}

/// Files of another gatebot command's run: a directory holding one is not an FPGA project's.
const OTHER_RUNS: [&str; 4] = ["run.json", "checkpoint.json", "summary.json", "plan.json"];

/// `--format fpga`: the project in `--out DIR`, checked whole before anything is written;
/// built when the tools are on `PATH`.
fn fpga_project(args: &ExportArgs, pla: &Pla, provenance: &Provenance) -> anyhow::Result<()> {
    let board = match Board::from_name(args.board.as_deref().unwrap_or("icebreaker")) {
        Ok(b) => b,
        Err(e) => return bad("--board", e.reason),
    };
    let files = match fpga::project(pla, provenance, board) {
        Ok(f) => f,
        Err(e) => return bad(&args.input.controller, e),
    };
    let Some(dir) = &args.output else {
        return bad("--format fpga", "needs --out DIR, the project's directory");
    };
    if dir.exists() && !dir.is_dir() {
        return bad(dir.display(), "is a file; --format fpga writes a directory");
    }
    if let Some(other) = OTHER_RUNS.iter().find(|f| dir.join(f).exists()) {
        return bad(
            dir.display(),
            format!("holds another gatebot run ({other}); give the FPGA project its own --out"),
        );
    }
    let mut names: Vec<&str> = fpga::PROJECT_FILES.to_vec();
    names.extend(fpga::BUILD_FILES);
    names.push("report.json");
    let held = OutDir::claim(dir, &names, args.force)?;
    let dir = held.path();
    for (name, text) in &files {
        write_atomic(&dir.join(name), text.as_bytes(), false)?;
    }
    let shown = dir.display().to_string();
    let missing = hardware::missing_fpga_tools(board);
    if !missing.is_empty() {
        return outln!("{}", render::fpga_project_line(&shown, &missing));
    }
    remove_old_build(dir)?;
    let started = Instant::now();
    let report = hardware::build_fpga(dir, board)?;
    let seconds = started.elapsed().as_secs_f64();
    hardware::write_report(dir, &render::fpga_report_json(&report, seconds))?;
    outln!("{}", render::fpga_built_line(&shown, &report, seconds))
}

/// With `--force`, the build files and report of an earlier build go before a new build, so
/// that a failed build leaves none that belong to another controller.
fn remove_old_build(dir: &Path) -> anyhow::Result<()> {
    for name in fpga::BUILD_FILES.iter().chain(&["report.json"]) {
        let path = dir.join(name);
        if path.exists() {
            std::fs::remove_file(&path)
                .with_context(|| format!("cannot remove {}", path.display()))?;
        }
    }
    Ok(())
}
