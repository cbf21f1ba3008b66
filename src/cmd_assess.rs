//! `gatebot assess`: how a controller generalises. In each world of a list or a directory, the
//! 64 legs driven on their own (the generalisation measure), the paper's episode (reaches and
//! outcome) and the input states sensed; then the means over the worlds.

use gatebot_core::learn::run::WorldSource;
use gatebot_core::sim::task::{Controller, Task};
use gatebot_core::sim::world::RESTARTS;
use rayon::prelude::*;
use serde_json::json;

use crate::args::AssessArgs;
use crate::cmd_run::Legs;
use crate::input::{load_config, load_robot_controller, load_world_list, task_in};

/// One world's assessment.
struct WorldAssessment {
    name: String,
    source: String,
    legs: u32,
    reaches: u32,
    outcome: &'static str,
    steps: u64,
    input_states: usize,
}

pub fn assess(args: &AssessArgs) -> anyhow::Result<()> {
    let config = load_config(args.config.as_ref())?;
    let (_, _, controller) = load_robot_controller(&args.controller)?;
    let sources = load_world_list(&args.worlds)?;
    let tasks = sources
        .iter()
        .map(|source| task_in(source, config.model))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let pool = crate::worker_pool(None)?;
    let rows: Vec<WorldAssessment> = pool.install(|| {
        tasks
            .par_iter()
            .zip(&sources)
            .map(|(task, source)| assess_world(task, source, &controller))
            .collect()
    });
    let n = rows.len() as f64;
    let legs = rows.iter().map(|r| r.legs as f64).sum::<f64>() / n;
    let reaches = rows.iter().map(|r| f64::from(r.reaches)).sum::<f64>() / n;
    let percent = |x: f64| 100.0 * x / RESTARTS as f64;
    if args.json {
        let worlds: Vec<_> = rows
            .iter()
            .map(|r| {
                json!({
                    "world": r.name,
                    "source": r.source,
                    "legs": r.legs,
                    "reaches": r.reaches,
                    "outcome": r.outcome,
                    "steps": r.steps,
                    "input_states": r.input_states,
                })
            })
            .collect();
        let summary = json!({
            "controller": args.controller,
            "worlds": worlds,
            "mean": {
                "legs": legs,
                "legs_percent": percent(legs),
                "reaches": reaches,
                "reaches_percent": percent(reaches),
            },
            "gatebot_version": gatebot_core::VERSION,
        });
        outln!("{}", serde_json::to_string_pretty(&summary)?)?;
        return Ok(());
    }
    outln!(
        "{:<24} {:>5} {:>8}  {:<7} {:>7} {:>7}",
        "world",
        "legs",
        "reaches",
        "outcome",
        "steps",
        "states"
    )?;
    for r in &rows {
        outln!(
            "{:<24} {:>5} {:>8}  {:<7} {:>7} {:>7}",
            r.name,
            r.legs,
            r.reaches,
            r.outcome,
            r.steps,
            r.input_states
        )?;
    }
    outln!(
        "{} in {} worlds: {:.1}% of the legs driven on their own ({legs:.1} of {RESTARTS} a \
         world), {:.1}% of the targets in episodes ({reaches:.1} of {RESTARTS}).",
        args.controller,
        rows.len(),
        percent(legs),
        percent(reaches),
    )
}

fn assess_world(task: &Task, source: &WorldSource, controller: &Controller) -> WorldAssessment {
    let legs = Legs::of(task, controller);
    let episode = task.evaluate(controller);
    WorldAssessment {
        name: task.world().name.clone(),
        source: source.spec.clone(),
        legs: legs.reached,
        reaches: episode.reaches,
        outcome: episode.outcome.as_str(),
        steps: episode.steps,
        input_states: legs.sensed.count(),
    }
}
