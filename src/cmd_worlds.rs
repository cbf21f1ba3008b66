//! `gatebot worlds`: lists the built-in worlds by group (the paper's, the test worlds, the
//! hand-made held-out worlds), checks a world file
//! (`--check`: it must load and make its 64 new positions, and each of the worlds' rules it
//! breaks is a warning, or an error with `--strict`), or writes generated worlds
//! (`--generate N --out DIR`).

use std::path::Path;

use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::rules;
use gatebot_core::sim::world;
use gatebot_core::sim::worldgen;
use gatebot_render::text;
use serde_json::json;

use crate::args::WorldsArgs;
use crate::files::{OutDir, write_atomic};
use crate::input::{bad, load_recipe, load_world, load_world_from_flag};

pub fn worlds(args: &WorldsArgs) -> anyhow::Result<()> {
    if let Some(n) = args.generate {
        return generate(args, n);
    }
    let model = ModelParams::default();
    let sources = match &args.check {
        Some(path) => vec![load_world_from_flag(
            &path.display().to_string(),
            "--check",
        )?],
        None => world::GROUPS
            .iter()
            .flat_map(|g| g.worlds)
            .map(|(name, _)| load_world(name))
            .collect::<anyhow::Result<_>>()?,
    };
    let mut worlds = Vec::new();
    for source in &sources {
        let w = source.world(&model).or_else(|e| bad(&source.spec, e))?;
        if let Err(e) = w.restart_positions(&model) {
            return bad(&source.spec, e);
        }
        worlds.push(w);
    }
    let broken: Vec<Vec<rules::Broken>> = worlds.iter().map(|w| rules::check(w, &model)).collect();
    if let (true, Some(path), Some(first)) = (args.strict, &args.check, broken[0].first()) {
        let more = broken[0].len() - 1;
        let also = if more > 0 {
            format!(" (and {more} more broken rules)")
        } else {
            String::new()
        };
        return bad(path.display(), format!("{first}{also}"));
    }
    if args.json {
        let rows: Vec<_> = worlds
            .iter()
            .zip(&sources)
            .zip(&broken)
            .map(|((w, s), b)| text::world_json(w, &s.spec, b))
            .collect();
        outln!("{}", serde_json::to_string_pretty(&rows)?)?;
        return Ok(());
    }
    let mut heading = None;
    for ((w, source), broken) in worlds.iter().zip(&sources).zip(&broken) {
        if args.check.is_some() {
            outln!("{}", text::check_line(w, broken.len()))?;
        } else {
            let group = world::group(&source.spec);
            if let Some(g) = group.filter(|g| heading != Some(g.key)) {
                outln!("{}", text::group_heading(g))?;
                heading = Some(g.key);
            }
            outln!("  {}", text::world_line(w))?;
        }
        for b in broken {
            eprintln!("gatebot: warning: {}: {b}", source.spec);
        }
    }
    Ok(())
}

/// `--generate N`: worlds of generator seeds SEED.. written as `gen-SEED.toml` into `--out`.
fn generate(args: &WorldsArgs, n: u32) -> anyhow::Result<()> {
    let model = ModelParams::default();
    let recipe = load_recipe(args.recipe.as_ref())?;
    let out = args.out.as_deref().expect("clap requires --out");
    let first = args.seed.unwrap_or(worldgen::HELD_OUT);
    let Some(last) = first.checked_add(u64::from(n)) else {
        return bad("--seed", "SEED + N is beyond the largest seed");
    };
    let seeds: Vec<u64> = (first..last).collect();
    let path = |seed: u64| out.join(format!("gen-{seed}.toml"));
    let _held = OutDir::lock(out)?;
    if !args.force
        && let Some(taken) = seeds.iter().map(|&s| path(s)).find(|p| p.exists())
    {
        return bad(taken.display(), "exists already; use --force to replace it");
    }
    let mut written = Vec::new();
    for &seed in &seeds {
        let world = match worldgen::generate(&recipe, seed, &model) {
            Ok(w) => w,
            Err(e) => return bad(recipe_name(args.recipe.as_deref()), e),
        };
        written.push((seed, world));
    }
    for (seed, world) in &written {
        let text = world.to_toml(&worldgen::header(*seed));
        write_atomic(&path(*seed), text.as_bytes(), false)?;
    }
    if args.json {
        let rows: Vec<_> = written
            .iter()
            .map(|(seed, w)| {
                json!({
                    "seed": seed,
                    "file": path(*seed).display().to_string(),
                    "name": w.name,
                    "arena": { "width": w.width, "height": w.height },
                    "obstacles": w.obstacles.len(),
                })
            })
            .collect();
        outln!("{}", serde_json::to_string_pretty(&rows)?)?;
        return Ok(());
    }
    outln!(
        "wrote {n} worlds into {}/: gen-{first}.toml … gen-{}.toml (generator seeds {first}..{})",
        out.display(),
        last - 1,
        last - 1
    )
}

fn recipe_name(recipe: Option<&Path>) -> String {
    recipe.map_or("the built-in recipe".into(), |p| p.display().to_string())
}
