//! `gatebot map`: a controller's sensor→motion map (paper Fig. 7), on its own.

use crate::args::MapArgs;
use crate::figures;
use crate::files::create_dir;
use crate::input::load_robot_controller;

pub fn map(args: &MapArgs) -> anyhow::Result<()> {
    let (_, _, controller) = load_robot_controller(&args.controller)?;
    create_dir(&args.out)?;
    figures::write_map(&args.out, controller.table())?;
    outln!(
        "Wrote {} in {}.",
        figures::MAP.join(", "),
        args.out.display()
    )?;
    Ok(())
}
