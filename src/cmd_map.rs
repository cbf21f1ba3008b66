//! `gatebot map`: a controller's sensor→motion map (paper Fig. 7), on its own; with
//! `--world`, the full map fades the input states the controller never senses there.

use gatebot_render::text;

use crate::args::MapArgs;
use crate::figures;
use crate::files::OutDir;
use crate::input::{load_config, load_robot_controller, load_task, out_dir_for};

pub fn map(args: &MapArgs) -> anyhow::Result<()> {
    let (_, _, controller) = load_robot_controller(&args.input.controller)?;
    let sensed = match &args.world {
        Some(spec) => {
            let task = load_task(spec, load_config(args.config.as_ref())?.model)?;
            Some((task.states_sensed(&controller), task.world().name.clone()))
        }
        None => None,
    };
    let dir = out_dir_for(args.out.as_ref(), "map", &args.input.controller);
    let held = OutDir::claim(&dir, &figures::MAP, args.force)?;
    let sensed_ref = sensed.as_ref().map(|(v, w)| (v, w.as_str()));
    figures::write_map(held.path(), controller.table(), sensed_ref)?;
    outln!(
        "{}",
        text::wrote_line(&figures::MAP, &dir.display().to_string())
    )?;
    Ok(())
}
