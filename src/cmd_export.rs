//! `gatebot export`: a controller as files that hardware tools read (paper §5: the best
//! architecture bits are "downloaded into the robot evolvable hardware board"). The text comes
//! from `gatebot_core::ehw::export`; this command only picks the format and the destination.

use std::io::Write as _;

use anyhow::Context as _;
use gatebot_core::ehw::export::{self, Provenance};

use crate::args::{ExportArgs, ExportFormat};
use crate::files::{refuse_existing, write_atomic};
use crate::input::load_controller;

pub fn export(args: &ExportArgs) -> anyhow::Result<()> {
    let (file, pla) = load_controller(&args.controller)?;
    let provenance = Provenance::from_file(&args.controller, &file);
    let (text, what) = match args.format {
        ExportFormat::Verilog => (export::verilog(&pla, &provenance), "module gatebot_ctrl"),
        ExportFormat::Fabric => (export::fabric(&pla, &provenance), "module gatebot_ehw"),
        ExportFormat::Bitstream => (export::bitstream(&pla), "bitstream"),
        ExportFormat::Pla => (export::berkeley_pla(&pla, &provenance), "Berkeley PLA"),
    };
    match &args.output {
        Some(path) => {
            refuse_existing(path, args.force)?;
            write_atomic(path, text.as_bytes(), false)?;
            outln!(
                "Wrote {} ({what}; {} rows, {} inputs, {} outputs, {} architecture bits).",
                path.display(),
                pla.rows(),
                pla.inputs(),
                pla.outputs(),
                pla.bit_len()
            )?;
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
