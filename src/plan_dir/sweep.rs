//! A sweep's jobs in its plan directory: its grid, and each run (a point of the grid × world ×
//! seed) run and kept in `jobs/`, or taken from there when it finished before with the same
//! definition.

use std::path::Path;

use gatebot_core::experiments::reproduce::SeedRun;
use gatebot_core::experiments::sweep::{Grid, SweepDef, SweepJob, SweepPlan};
use rayon::prelude::*;

use super::{Progress, Ran, read_job, read_plan_file};
use crate::files::write_atomic;
use crate::input::bad;

/// The grid of a grid file's `text`, read from `source`.
pub(crate) fn parse_grid(text: &str, source: &str) -> anyhow::Result<Grid> {
    Grid::from_toml(text).or_else(|e| bad(source, e))
}

/// Every run of `grid`.
pub(crate) fn grid_jobs(grid: &Grid) -> anyhow::Result<Vec<SweepDef>> {
    grid.jobs().or_else(|e| bad("grid", e))
}

/// The grid of the sweep in `dir`, from its `plan.json`.
pub(crate) fn read_plan(dir: &Path) -> anyhow::Result<Grid> {
    let stamp = |p: &SweepPlan| (p.format.clone(), p.version);
    let (plan, path) = read_plan_file(dir, SweepPlan::FORMAT, stamp)?;
    parse_grid(&plan.grid, &format!("{}: grid", path.display()))
}

/// The files of the runs `jobs` not finished in `out`.
pub(crate) fn missing_jobs(jobs: &[SweepDef], out: &Path) -> anyhow::Result<Vec<String>> {
    let mut missing = Vec::new();
    for def in jobs {
        if finished(def, out)?.is_none() {
            missing.push(def.file_name());
        }
    }
    Ok(missing)
}

/// Every run of `jobs` in `out`, in order: the finished ones kept, the rest run.
pub(crate) fn run_all(jobs: Vec<SweepDef>, out: &Path) -> anyhow::Result<Vec<(SweepDef, SeedRun)>> {
    let generations = jobs.first().map_or(0, |d| d.ga.generations);
    let progress = Progress::new(jobs.len(), generations);
    let runs = jobs
        .into_par_iter()
        .map(|def| {
            let run = run_one(&def, out, &progress)?.0;
            Ok((def, run))
        })
        .collect::<anyhow::Result<_>>()?;
    progress.bar.finish_and_clear();
    Ok(runs)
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
