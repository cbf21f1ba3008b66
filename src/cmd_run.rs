//! `gatebot run`: replays one controller in one world, with no learning, and reports what
//! happened (SPEC §4); `--out DIR` also keeps the trajectory (CSV and pictures) and a report.

use std::fmt::Write as _;
use std::path::Path;

use gatebot_core::ehw::states::StateSet;
use gatebot_core::sim::task::{Controller, Evaluation, LegVisit, Task, Trajectory};
use serde_json::json;

use crate::args::RunArgs;
use crate::figures;
use crate::files::{create_dir, write_atomic};
use crate::input::{load_config, load_robot_controller, load_task};

pub fn run(args: &RunArgs) -> anyhow::Result<()> {
    let config = load_config(args.config.as_ref())?;
    let task = load_task(&args.world, config.model)?;
    let (_, _, controller) = load_robot_controller(&args.controller)?;
    let mut trajectory = Trajectory::default();
    let eval = task.run(&controller, &mut trajectory);
    let legs = Legs::of(&task, &controller);
    let summary = summary(&task, &args.controller, &eval, &legs);
    if let Some(dir) = &args.out {
        create_dir(dir)?;
        write_replay(dir, &summary, &trajectory)?;
        figures::write_trajectory(dir, &task, &trajectory, &args.controller)?;
        let mut report =
            gatebot_render::Report::new(&task, &trajectory, &args.controller, controller.table());
        report.sensed = Some(&legs.sensed);
        figures::write_report(dir, &report)?;
    }
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&summary)?)?;
    } else {
        outln!(
            "{} in {}: {} of 64 targets reached, {} steps, {} (fitness {:.4}); {}/64 legs \
             driven on their own, {} of 256 input states sensed in them.",
            args.controller,
            task.world().name,
            eval.reaches,
            eval.steps,
            eval.outcome.as_str(),
            eval.fitness,
            legs.reached,
            legs.sensed.count()
        )?;
    }
    Ok(())
}

/// The 64 legs driven on their own (as `evolve`'s leg credit and the reproduction's
/// generalisation count them): how many reach, and the input states sensed in them.
pub struct Legs {
    pub reached: u32,
    pub sensed: StateSet,
}

impl Legs {
    pub fn of(task: &Task, controller: &Controller) -> Self {
        let legs = task.leg_visits(controller);
        Legs {
            reached: LegVisit::reached_count(&legs),
            sensed: LegVisit::sensed(&legs),
        }
    }
}

/// The replay summary of SPEC §4, with the legs driven on their own.
fn summary(task: &Task, controller: &str, eval: &Evaluation, legs: &Legs) -> serde_json::Value {
    json!({
        "world": task.world().name,
        "controller": controller,
        "reaches": eval.reaches,
        "steps": eval.steps,
        "outcome": eval.outcome.as_str(),
        "fitness": eval.fitness,
        "leg_steps": eval.leg_steps,
        "distance": eval.distance,
        "legs": legs.reached,
        "input_states": legs.sensed.count(),
        "gatebot_version": gatebot_core::VERSION,
    })
}

/// `summary.json` and `trajectory.csv` (one line per step) in `dir`.
fn write_replay(dir: &Path, summary: &serde_json::Value, t: &Trajectory) -> anyhow::Result<()> {
    let mut text = serde_json::to_string_pretty(summary)?;
    text.push('\n');
    write_atomic(&dir.join("summary.json"), text.as_bytes(), false)?;
    let mut csv = String::from("step,leg,x,y,heading,inputs,motion,hit\n");
    for (k, s) in t.steps.iter().enumerate() {
        writeln!(
            csv,
            "{k},{},{},{},{},{},{},{}",
            s.leg, s.to.x, s.to.y, s.to.heading, s.inputs, s.motion as u8, s.hit as u8
        )?;
    }
    write_atomic(&dir.join("trajectory.csv"), csv.as_bytes(), false)
}
