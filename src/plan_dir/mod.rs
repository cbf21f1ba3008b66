//! The directory of a plan of jobs, which `reproduce`, `sweep`, `job` and `slurm` share:
//! `plan.json` (written once when the directory is claimed), `job-list.json` (`--plan-only`)
//! and `jobs/`, one file a finished job with everything that defines it. A job is run only
//! when `jobs/` holds no result of the same definition, so a rerun, `--resume` or a job array
//! keeps every finished job. [`reproduction`] and [`sweep`] run the two kinds of plan's jobs.

pub(crate) mod reproduction;
pub(crate) mod sweep;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::Context;
use gatebot_core::experiments::plan::Plan;
use gatebot_core::experiments::sweep::{Grid, SweepPlan};
use indicatif::{ProgressBar, ProgressStyle};
use serde::de::DeserializeOwned;

use crate::files::{OutDir, create_dir, write_atomic};
use crate::input::{bad, read_json};

/// The plan file in a reproduction's (or a sweep's) directory.
pub(crate) const PLAN: &str = "plan.json";

/// The job list of a plan: `job-list.json`, for scripts and job arrays.
const JOB_LIST: &str = "job-list.json";

/// What one job did: ran, or found its result already there.
pub(crate) enum Ran {
    Now,
    Before,
}

/// The plan in a directory: a reproduction's or a sweep's.
pub(crate) enum PlanIn {
    Reproduction(Plan),
    Sweep(Grid),
}

/// The plan in `dir`, by the `format` of its `plan.json`.
pub(crate) fn read_any_plan(dir: &Path) -> anyhow::Result<PlanIn> {
    let path = dir.join(PLAN);
    if !path.exists() {
        return bad(
            dir.display(),
            format!(
                "no {PLAN}: make one with `gatebot reproduce --plan-only` or `gatebot sweep \
                 --plan-only`"
            ),
        );
    }
    let plan: serde_json::Value = read_json(&path)?;
    if plan["format"] == SweepPlan::FORMAT {
        Ok(PlanIn::Sweep(sweep::read_plan(dir)?))
    } else {
        Ok(PlanIn::Reproduction(reproduction::read_plan(dir)?))
    }
}

/// Runs job `index` of `plan` in `dir`, unless it finished before; returns the job's file in
/// `jobs/` and what it did.
pub(crate) fn run_job(plan: &PlanIn, dir: &Path, index: usize) -> anyhow::Result<(String, Ran)> {
    match plan {
        PlanIn::Reproduction(plan) => {
            reproduction::run_job(plan, dir, index).map(|(job, ran)| (job.file_name(), ran))
        }
        PlanIn::Sweep(grid) => sweep::run_job(grid, dir, index),
    }
}

/// Claims the output directory: refuses an earlier reproduction unless `force`, which clears
/// its runs; writes the plan.
pub(crate) fn prepare_out_dir(
    out: &Path,
    plan: &impl serde::Serialize,
    force: bool,
) -> anyhow::Result<OutDir> {
    let held = OutDir::lock(out)?;
    if out.join(PLAN).exists() {
        if !force {
            return bad(
                out.display(),
                "holds a plan already; use --resume to continue it or --force to replace it",
            );
        }
        let jobs = out.join("jobs");
        if jobs.exists() {
            std::fs::remove_dir_all(&jobs)
                .with_context(|| format!("cannot clear {}", jobs.display()))?;
        }
    }
    create_dir(&out.join("jobs"))?;
    let mut text = serde_json::to_string_pretty(plan)?;
    text.push('\n');
    write_atomic(&out.join(PLAN), text.as_bytes(), true)?;
    Ok(held)
}

/// The plan of kind `format` (version 1) in `dir`'s `plan.json`, and its path; makes `jobs/`
/// if it is missing.
fn read_plan_file<T: DeserializeOwned>(
    dir: &Path,
    format: &str,
    stamp: impl Fn(&T) -> (String, u32),
) -> anyhow::Result<(T, PathBuf)> {
    let path = dir.join(PLAN);
    if !path.exists() {
        return bad(dir.display(), format!("no {PLAN} to resume from"));
    }
    let plan: T = read_json(&path)?;
    if stamp(&plan) != (format.to_string(), 1) {
        return bad(
            path.display(),
            format!("format: expected {format} version 1"),
        );
    }
    create_dir(&dir.join("jobs"))?;
    Ok((plan, path))
}

/// Writes `job-list.json` of the jobs `list` (each with its `index` and `file`) into `out`.
pub(crate) fn write_list(out: &Path, list: Vec<serde_json::Value>) -> anyhow::Result<()> {
    let json = serde_json::json!({"format": "gatebot-job-list", "version": 1, "jobs": list});
    let mut text = serde_json::to_string_pretty(&json)?;
    text.push('\n');
    write_atomic(&out.join(JOB_LIST), text.as_bytes(), true)
}

/// `--collect-only` with jobs `missing` of `total` in `out`: refused, naming how many and the
/// first.
pub(crate) fn refuse_unfinished(
    out: &Path,
    missing: &[String],
    total: usize,
) -> anyhow::Result<()> {
    match missing.first() {
        None => Ok(()),
        Some(first) => bad(
            out.display(),
            format!(
                "{} of {total} jobs are not finished (first: {first}); run them with `gatebot \
                 job {} INDEX`, or resume without --collect-only",
                missing.len(),
                out.display()
            ),
        ),
    }
}

/// A job file if there is one; a file that does not parse is bad input.
fn read_job<T: DeserializeOwned>(path: &Path) -> anyhow::Result<Option<T>> {
    if !path.exists() {
        return Ok(None);
    }
    read_json(path).map(Some)
}

/// One bar over the whole plan, counted in generations; a random search counts as one
/// evolution's worth.
struct Progress {
    bar: ProgressBar,
    generations: u64,
    runs: usize,
    done: AtomicUsize,
}

impl Progress {
    fn new(runs: usize, generations: u32) -> Self {
        let generations = u64::from(generations);
        let bar = ProgressBar::new(runs as u64 * generations);
        bar.set_style(
            ProgressStyle::with_template(
                "reproduce [{bar:30}] {percent:>3}%  {msg}  {elapsed_precise} ETA {eta}",
            )
            .expect("a valid template")
            .progress_chars("=> "),
        );
        bar.set_message(format!("0/{runs} runs"));
        Self {
            bar,
            generations,
            runs,
            done: AtomicUsize::new(0),
        }
    }

    /// A run finished after showing `shown` of its generations.
    fn finished(&self, shown: u64) {
        self.bar.inc(self.generations.saturating_sub(shown));
        let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.bar.set_message(format!("{n}/{} runs", self.runs));
    }
}
