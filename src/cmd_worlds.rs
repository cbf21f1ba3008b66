//! `gatebot worlds`: lists the built-in worlds, or validates a world file (`--check`),
//! including the generation of its 64 new positions.

use gatebot_core::params::ModelParams;
use gatebot_core::world::{self, World};
use serde_json::json;

use crate::args::WorldsArgs;
use crate::input::{WorldSource, bad};

pub fn worlds(args: &WorldsArgs) -> anyhow::Result<()> {
    let model = ModelParams::default();
    let sources = match &args.check {
        Some(path) => vec![WorldSource::load(&path.display().to_string())?],
        None => world::BUILTIN
            .iter()
            .map(|(name, _)| WorldSource::load(name))
            .collect::<anyhow::Result<_>>()?,
    };
    let mut worlds = Vec::new();
    for source in &sources {
        let w = source.world(&model)?;
        if let Err(e) = w.restart_positions(&model) {
            return bad(&source.spec, e);
        }
        worlds.push(w);
    }
    if args.json {
        let rows: Vec<_> = worlds
            .iter()
            .zip(&sources)
            .map(|(w, s)| describe(w, s))
            .collect();
        outln!("{}", serde_json::to_string_pretty(&rows)?)?;
        return Ok(());
    }
    let prefix = if args.check.is_some() { "ok: " } else { "" };
    for w in &worlds {
        outln!(
            "{prefix}{:<8} {} × {} m, {} obstacles, start ({}, {}), target ({}, {}), {} new positions",
            w.name,
            w.width,
            w.height,
            w.obstacles.len(),
            w.start.x,
            w.start.y,
            w.target.x,
            w.target.y,
            if w.restarts.is_some() {
                "64 listed"
            } else {
                "64 generated"
            },
        )?;
    }
    Ok(())
}

fn describe(w: &World, source: &WorldSource) -> serde_json::Value {
    json!({
        "name": w.name,
        "source": source.spec,
        "arena": { "width": w.width, "height": w.height },
        "obstacles": w.obstacles.len(),
        "start": { "x": w.start.x, "y": w.start.y, "heading_deg": w.start.heading.to_degrees() },
        "target": { "x": w.target.x, "y": w.target.y },
        "restarts": if w.restarts.is_some() { "listed" } else { "generated" },
    })
}
