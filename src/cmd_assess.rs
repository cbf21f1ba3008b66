//! `gatebot assess`: how a controller generalises. In each world of a list or a directory, the
//! 64 legs driven on their own (the generalisation measure), the paper's episode (reaches and
//! outcome) and the input states sensed; then the means over the worlds.

use gatebot_core::experiments::assess::WorldAssessment;
use gatebot_render::text;
use rayon::prelude::*;

use crate::args::AssessArgs;
use crate::input::{load_config, load_robot_controller, load_world_list, task_in};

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
            .map(|task| WorldAssessment::of(task, &controller))
            .collect()
    });
    if args.json {
        let specs: Vec<String> = sources.iter().map(|s| s.spec.clone()).collect();
        let summary = text::assessment_json(&args.controller, &rows, &specs);
        outln!("{}", serde_json::to_string_pretty(&summary)?)
    } else {
        outln!("{}", text::assessment_table(&args.controller, &rows))
    }
}
