//! `gatebot minimize`: the fewest rows that compute a controller's function (exact two-level
//! minimization, `gatebot_core::experiments::minimization`), written as a controller file and a
//! Berkeley PLA. With `--dont-care unseen --world W`, the input states the controller never
//! meets in W are left free, which shows how much of the circuit the task really needs.

use gatebot_core::ehw::export::{self, Provenance};
use gatebot_core::experiments::minimization::{Minimization, MinimizationError};
use gatebot_render::text;

use crate::args::{DontCare, MinimizeArgs};
use crate::files::{OutDir, write_atomic};
use crate::input::{bad, load_config, load_controller, load_task, out_dir_for};

/// The files `minimize` writes.
const FILES: [&str; 2] = ["minimized.json", "minimized.pla"];

pub fn minimize(args: &MinimizeArgs) -> anyhow::Result<()> {
    let (file, pla) = load_controller(&args.input.controller)?;
    let world = match args.dont_care {
        Some(DontCare::Unseen) => {
            let spec = args.world.as_deref().expect("clap requires --world");
            let config = load_config(args.config.as_ref())?;
            Some(load_task(spec, config.model)?)
        }
        None => None,
    };
    let minimization = match Minimization::of(&pla, world.as_ref()) {
        Ok(m) => m,
        Err(e @ MinimizationError::Differs(_)) => return Err(e.into()),
        Err(e) => return bad(&args.input.controller, e),
    };
    let lines = text::minimization_lines(&args.input.controller, &pla, &minimization);
    outln!("{}", lines.trim_end())?;
    let out_file = minimization.file(&file, &args.input.controller);
    let dir = out_dir_for(args.out.as_ref(), "minimize", &args.input.controller);
    let held = OutDir::claim(&dir, &FILES, args.force)?;
    let json_path = held.path().join(FILES[0]);
    let pla_path = held.path().join(FILES[1]);
    write_atomic(&json_path, out_file.to_json().as_bytes(), false)?;
    let provenance = Provenance::from_file(json_path.display().to_string(), &out_file);
    let pla_text = export::berkeley_pla(&minimization.result.pla, &provenance);
    write_atomic(&pla_path, pla_text.as_bytes(), false)?;
    outln!("Wrote {} and {}.", json_path.display(), pla_path.display())?;
    Ok(())
}
