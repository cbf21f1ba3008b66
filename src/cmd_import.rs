//! `gatebot import`: a Berkeley (espresso) PLA becomes a controller file, one row per cube, so
//! that circuits designed or minimized elsewhere run in the simulator.

use gatebot_core::ehw::export;
use gatebot_core::ehw::pla::{ControllerFile, Pla};
use serde_json::json;

use crate::args::ImportArgs;
use crate::files::{refuse_existing, write_atomic};
use crate::input::{bad, read_text};

pub fn import(args: &ImportArgs) -> anyhow::Result<()> {
    refuse_existing(&args.output, args.force)?;
    let text = read_text(&args.pla)?;
    let parsed = match export::parse_berkeley_pla(&text) {
        Ok(p) => p,
        Err(e) => return bad(args.pla.display(), e),
    };
    let pla = match parsed.to_pla() {
        Ok(p) => p,
        Err(e) => return bad(args.pla.display(), e),
    };
    let mut extra = serde_json::Map::new();
    extra.insert(
        "imported_from".into(),
        json!(args.pla.display().to_string()),
    );
    extra.insert("pla_inputs".into(), json!(parsed.input_names));
    extra.insert("pla_outputs".into(), json!(parsed.output_names));
    extra.insert("gatebot_version".into(), json!(gatebot_core::VERSION));
    let file = ControllerFile::new(&pla, extra);
    write_atomic(&args.output, file.to_json().as_bytes(), false)?;
    outln!(
        "{}: {} cubes, {} inputs, {} outputs. Wrote {} ({} rows).",
        args.pla.display(),
        parsed.cubes.len(),
        parsed.inputs,
        parsed.outputs,
        args.output.display(),
        pla.rows()
    )?;
    let dc = parsed.dont_care_cubes();
    if dc > 0 {
        outln!(
            "Note: {dc} cubes have don't-care outputs (-); those outputs are not connected, \
             so the controller gives 0 there."
        )?;
    }
    if (parsed.inputs, parsed.outputs) != (Pla::ROBOT_INPUTS, Pla::ROBOT_OUTPUTS) {
        outln!(
            "Note: the robot needs 8 inputs and 3 outputs; this controller can be exported and \
             minimized, but not run."
        )?;
    }
    Ok(())
}
