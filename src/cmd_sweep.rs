//! `gatebot sweep --config-grid FILE`: evolution over seeds × worlds × every combination of
//! the `[model]` and `[ga]` values a grid lists, as a plan of jobs like a reproduction's
//! (`plan.json`, `jobs/`, `--plan-only`, `gatebot job`, `gatebot slurm`, `--resume`,
//! `--collect-only`); the results are `sweep.csv`, `sweep.json` and a figure per parameter.

use std::path::{Path, PathBuf};

use gatebot_core::experiments::reproduce::SeedRun;
use gatebot_core::experiments::sweep::{Grid, SweepDef, SweepJob, SweepPlan};
use gatebot_render::sweep;
use rayon::prelude::*;

use crate::args::SweepArgs;
use crate::cmd_cluster::Ran;
use crate::cmd_reproduce::{
    Progress, prepare_out_dir, read_job, read_plan_file, refuse_unfinished, write_list,
};
use crate::files::{OutDir, create_dir, write_atomic};
use crate::input::{bad, read_text};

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
        let mut missing = Vec::new();
        for def in &jobs {
            if finished(def, out)?.is_none() {
                missing.push(def.file_name());
            }
        }
        refuse_unfinished(out, &missing, jobs.len())?;
    }
    let pool = crate::worker_pool(args.plan.threads)?;
    let generations = jobs.first().map_or(0, |d| d.ga.generations);
    let progress = Progress::new(jobs.len(), generations);
    let runs: Vec<(SweepDef, SeedRun)> = pool.install(|| {
        jobs.into_par_iter()
            .map(|def| {
                let run = run_one(&def, out, &progress)?.0;
                Ok((def, run))
            })
            .collect::<anyhow::Result<_>>()
    })?;
    progress.bar.finish_and_clear();
    write_results(&grid, &runs, out)
}

/// The grid of a grid file's `text`, read from `source`.
fn parse_grid(text: &str, source: &str) -> anyhow::Result<Grid> {
    Grid::from_toml(text).or_else(|e| bad(source, e))
}

/// Every run of `grid`.
fn grid_jobs(grid: &Grid) -> anyhow::Result<Vec<SweepDef>> {
    grid.jobs().or_else(|e| bad("grid", e))
}

/// The grid of the sweep in `dir`, from its `plan.json`.
pub(crate) fn read_plan(dir: &Path) -> anyhow::Result<Grid> {
    let stamp = |p: &SweepPlan| (p.format.clone(), p.version);
    let (plan, path) = read_plan_file(dir, SweepPlan::FORMAT, stamp)?;
    parse_grid(&plan.grid, &format!("{}: grid", path.display()))
}

/// Runs job `index` of the sweep of `grid` in `out`, unless it finished before.
pub(crate) fn run_job(grid: &Grid, out: &Path, index: usize) -> anyhow::Result<(String, Ran)> {
    let jobs = grid_jobs(grid)?;
    let Some(def) = jobs.get(index) else {
        return bad(
            "INDEX",
            format!(
                "the plan in {} has jobs 0 to {}",
                out.display(),
                jobs.len() - 1
            ),
        );
    };
    let progress = Progress::new(1, def.ga.generations);
    let (_, ran) = run_one(def, out, &progress)?;
    progress.bar.finish_and_clear();
    Ok((def.file_name(), ran))
}

/// One run: its finished job from `jobs/` when it has the same definition, else run and kept.
fn run_one(def: &SweepDef, out: &Path, progress: &Progress) -> anyhow::Result<(SeedRun, Ran)> {
    if let Some(run) = finished(def, out)? {
        progress.finished(0);
        return Ok((run, Ran::Before));
    }
    let mut shown = 0;
    let run = def.run(|_| {
        progress.bar.inc(1);
        shown += 1;
    })?;
    let job = SweepJob {
        definition: def.clone(),
        run,
    };
    let path = out.join("jobs").join(def.file_name());
    write_atomic(&path, serde_json::to_string(&job)?.as_bytes(), true)?;
    progress.finished(shown);
    Ok((job.run, Ran::Now))
}

/// The run of `def` kept in `out`'s `jobs/`, if it finished with that definition.
fn finished(def: &SweepDef, out: &Path) -> anyhow::Result<Option<SeedRun>> {
    let path = out.join("jobs").join(def.file_name());
    Ok(read_job::<SweepJob>(&path)?
        .filter(|job| job.definition == *def)
        .map(|job| job.run))
}

/// `sweep.csv`, `sweep.json` and `figures/sweep-AXIS.svg`.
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
    let solved = runs.iter().filter(|(_, r)| r.solved()).count();
    outln!(
        "{} runs, {solved} reaching all 64 targets. Wrote {}/: sweep.csv, sweep.json, jobs/ and \
         {} figures in figures/.",
        runs.len(),
        out.display(),
        figures.len()
    )?;
    Ok(())
}
