//! `gatebot sweep --config-grid FILE`: evolution over seeds × worlds × every combination of
//! the `[model]` and `[ga]` values a grid lists, as a plan of jobs like a reproduction's
//! (`plan.json`, `jobs/`, `--plan-only`, `gatebot job`, `gatebot slurm`, `--resume`,
//! `--collect-only`); the results are `sweep.csv`, `sweep.json` and a figure per parameter.

use std::path::{Path, PathBuf};

use gatebot_core::experiments::reproduce::SeedRun;
use gatebot_core::experiments::sweep::{Grid, SweepDef, SweepPlan};
use gatebot_render::sweep;

use crate::args::SweepArgs;
use crate::files::{OutDir, create_dir, write_atomic};
use crate::input::{bad, read_text};
use crate::plan_dir::sweep::{grid_jobs, missing_jobs, parse_grid, read_plan, run_all};
use crate::plan_dir::{prepare_out_dir, refuse_unfinished, write_list};

pub fn sweep(args: &SweepArgs) -> anyhow::Result<()> {
    let (grid, held) = match (&args.plan.resume, &args.config_grid) {
        (Some(dir), _) => {
            let held = OutDir::lock(dir)?;
            (read_plan(dir)?, held)
        }
        (None, Some(file)) => {
            let text = read_text(file)?;
            let grid = parse_grid(&text, &file.display().to_string())?;
            let out = args.plan.out.clone().unwrap_or(PathBuf::from("runs/sweep"));
            let held = prepare_out_dir(&out, &SweepPlan::new(&text), args.plan.force)?;
            (grid, held)
        }
        (None, None) => return bad("--config-grid", "give a grid file, or --resume DIR"),
    };
    let out = held.path();
    let jobs = grid_jobs(&grid)?;
    if args.plan.plan_only {
        let list = jobs
            .iter()
            .enumerate()
            .map(|(index, def)| {
                serde_json::json!({"index": index, "kind": "evolution", "file": format!("jobs/{}", def.file_name()), "after": null})
            })
            .collect();
        write_list(out, list)?;
        outln!(
            "{} jobs ({} points × {} worlds × {} seeds). Run one with `gatebot job {dir} INDEX`, \
             all on Slurm with `gatebot slurm {dir} --submit`, then `gatebot sweep --resume \
             {dir} --collect-only`.",
            jobs.len(),
            grid.points().len(),
            grid.worlds.len(),
            grid.seeds.len(),
            dir = out.display()
        )?;
        return Ok(());
    }
    if args.plan.collect_only {
        refuse_unfinished(out, &missing_jobs(&jobs, out)?, jobs.len())?;
    }
    let pool = args.plan.threads.pool()?;
    let runs = pool.install(|| run_all(jobs, out))?;
    write_results(&grid, &runs, out)
}

/// `sweep.csv`, `sweep.json` and `figures/sweep-AXIS.svg` and `.png`.
fn write_results(grid: &Grid, runs: &[(SweepDef, SeedRun)], out: &Path) -> anyhow::Result<()> {
    write_atomic(
        &out.join("sweep.csv"),
        sweep::csv(grid, runs).as_bytes(),
        true,
    )?;
    write_atomic(
        &out.join("sweep.json"),
        sweep::json(grid, runs).as_bytes(),
        true,
    )?;
    let figures = sweep::figures(grid, runs);
    create_dir(&out.join("figures"))?;
    for f in &figures {
        write_atomic(&out.join("figures").join(&f.file), f.svg.as_bytes(), false)?;
    }
    for (file, png) in sweep::pngs(grid, runs)? {
        write_atomic(&out.join("figures").join(file), &png, false)?;
    }
    outln!(
        "{}",
        sweep::done_line(runs, &out.display().to_string(), figures.len())
    )?;
    Ok(())
}
