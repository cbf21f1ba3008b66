//! `gatebot map`: a controller's sensor→motion map (paper Fig. 7), on its own; with
//! `--world`, the full map fades the input states the controller never senses there.

use crate::args::MapArgs;
use crate::figures;
use crate::files::create_dir;
use crate::input::{load_config, load_robot_controller, load_task};

pub fn map(args: &MapArgs) -> anyhow::Result<()> {
    let (_, _, controller) = load_robot_controller(&args.controller)?;
    let sensed = match &args.world {
        Some(spec) => {
            let task = load_task(spec, load_config(args.config.as_ref())?.model)?;
            Some((task.states_sensed(&controller), task.world().name.clone()))
        }
        None => None,
    };
    create_dir(&args.out)?;
    let sensed_ref = sensed.as_ref().map(|(v, w)| (v, w.as_str()));
    figures::write_map(&args.out, controller.table(), sensed_ref)?;
    outln!(
        "Wrote {} in {}.",
        figures::MAP.join(", "),
        args.out.display()
    )?;
    Ok(())
}
