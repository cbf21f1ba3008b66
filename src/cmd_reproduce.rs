//! `gatebot reproduce`: every experiment of the paper over many seeds (paper §7), with the
//! random-search baseline, replays on unseen worlds, the hand-coded controller and ablations.
//!
//! The plan is a list of runs (experiment × seed, then random search × seed). Each finished
//! run is written at once to `jobs/` in the output directory, with everything that defines it,
//! so `--resume` (or a rerun after a kill) keeps every finished run and a run is never reused
//! for a different definition. The tables and figures are then made from the runs.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::Context;
use gatebot_core::experiments::jobs::{
    self, EvolutionDef, EvolutionJob, Job, SearchDef, SearchJob, TRAINING,
};
use gatebot_core::experiments::online::{self, OnlineDef, OnlineJob};
use gatebot_core::experiments::plan::{Findings, MAX_SEEDS, Plan, curve_worlds};
use gatebot_core::experiments::replays::{Curve, Replays};
use gatebot_core::experiments::reproduce::{Experiment, RandomSearch, SeedRun};
use gatebot_core::experiments::sim_to_real::SimToReal;
use gatebot_core::learn::online::Record;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::task::Task;
use gatebot_core::sim::world::World;
use gatebot_reality::{RealityModel, RealityParams};
use gatebot_render as render;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::de::DeserializeOwned;

use crate::args::ReproduceArgs;
use crate::cmd_cluster::Ran;
use crate::files::{OutDir, create_dir, write_atomic};
use crate::input::{bad, read_json};

/// The plan file in a reproduction's (or a sweep's) directory.
pub(crate) const PLAN: &str = "plan.json";

pub fn reproduce(args: &ReproduceArgs) -> anyhow::Result<()> {
    let (plan, held) = match &args.plan.resume {
        Some(dir) => {
            let held = OutDir::lock(dir)?;
            (read_plan(dir)?, held)
        }
        None => {
            if !(1..=MAX_SEEDS).contains(&args.seeds) {
                return bad("--seeds", format!("must be 1 to {MAX_SEEDS}"));
            }
            let mut plan = Plan::new(args.seeds, args.generations, args.quick);
            if let Some(n) = args.online_seeds {
                plan.online_seeds = n;
            }
            let out = args
                .plan
                .out
                .clone()
                .unwrap_or(PathBuf::from("runs/reproduce"));
            if let Err(e) = plan.check() {
                let flag = if e.field == "online_seeds" {
                    "--online-seeds"
                } else {
                    "--generations"
                };
                return bad(flag, e);
            }
            let held = prepare_out_dir(&out, &plan, args.plan.force)?;
            (plan, held)
        }
    };
    let out = held.path();
    if args.plan.plan_only {
        return write_job_list(&plan, out);
    }
    if args.plan.collect_only {
        refuse_unfinished(out, &missing_jobs(&plan, out)?, jobs::all(&plan).len())?;
    }
    let pool = crate::worker_pool(args.plan.threads)?;
    let started = Instant::now();
    let tasks = reproduction_tasks()?;
    let leg_reuse = !args.no_memo;
    let (runs, online, random) = pool.install(|| run_plan(&plan, &tasks, out, leg_reuse))?;
    let findings = Findings {
        plan,
        runs,
        random,
        online,
        tasks,
        seconds: started.elapsed().as_secs_f64(),
        resumed: args.plan.resume.is_some(),
        threads: pool.current_num_threads(),
        machine: machine(),
    };
    let headline = write_up(&findings, out)?;
    outln!(
        "{headline}\nWrote {}/: reproduction.json, reproduction.md, reproduction.html, \
         figures/ and jobs/.",
        out.display()
    )?;
    Ok(())
}

/// The tasks of every world a reproduction uses, by name.
pub(crate) fn reproduction_tasks() -> anyhow::Result<BTreeMap<String, Task>> {
    let model = ModelParams::default();
    let mut tasks = BTreeMap::new();
    for name in curve_worlds() {
        let world = World::builtin(name, &model).expect("listed")?;
        tasks.insert(name.to_string(), Task::new(world, model)?);
    }
    Ok(tasks)
}

/// The job list of a plan: `job-list.json`, for scripts and job arrays.
const JOB_LIST: &str = "job-list.json";

/// `--plan-only`: writes `job-list.json` beside the plan and says how to run the jobs.
fn write_job_list(plan: &Plan, out: &Path) -> anyhow::Result<()> {
    let all = jobs::all(plan);
    let list: Vec<serde_json::Value> = all
        .iter()
        .enumerate()
        .map(|(index, job)| {
            serde_json::json!({
                "index": index,
                "kind": match job { Job::Evolution(_) => "evolution", Job::Online(_) => "online", Job::Search { .. } => "random-search" },
                "file": format!("jobs/{}", job.file_name()),
                "after": job.after(),
            })
        })
        .collect();
    write_list(out, list)?;
    let searches = all.iter().filter(|j| j.after().is_some()).count();
    let online = all.iter().filter(|j| matches!(j, Job::Online(_))).count();
    let evolutions = all.len() - searches - online;
    outln!(
        "{} jobs: {evolutions} evolutions (0–{}), {online} on-line runs in reality ({}–{}), \
         then {searches} random searches, each after its evolution. Run one with `gatebot job \
         {dir} INDEX`, all on Slurm with `gatebot slurm {dir} --submit`, then `gatebot \
         reproduce --resume {dir} --collect-only`.",
        all.len(),
        evolutions - 1,
        evolutions,
        evolutions + online - 1,
        dir = out.display()
    )?;
    Ok(())
}

/// Writes `job-list.json` of the jobs `list` (each with its `index` and `file`) into `out`.
pub(crate) fn write_list(out: &Path, list: Vec<serde_json::Value>) -> anyhow::Result<()> {
    let json = serde_json::json!({"format": "gatebot-job-list", "version": 1, "jobs": list});
    let mut text = serde_json::to_string_pretty(&json)?;
    text.push('\n');
    write_atomic(&out.join(JOB_LIST), text.as_bytes(), true)
}

/// The files of the jobs of `plan` not finished in `out` (finished for another definition
/// counts as not finished).
fn missing_jobs(plan: &Plan, out: &Path) -> anyhow::Result<Vec<String>> {
    let all = jobs::all(plan);
    let mut missing = Vec::new();
    for job in &all {
        let done = match job {
            Job::Evolution(definition) => finished_evolution(definition, out)?.is_some(),
            Job::Online(definition) => finished_online(definition, out)?.is_some(),
            Job::Search {
                world, evolution, ..
            } => match finished_evolution(evolution, out)? {
                Some(run) => finished_search(world, &SearchDef::after(world, &run), out)?.is_some(),
                None => false,
            },
        };
        if !done {
            missing.push(job.file_name());
        }
    }
    Ok(missing)
}

/// Runs job `index` of `plan` in `out`, unless it finished before; a search whose evolution
/// has not finished is refused, naming it.
pub(crate) fn run_job(plan: &Plan, out: &Path, index: usize) -> anyhow::Result<(Job, Ran)> {
    let all = jobs::all(plan);
    let Some(job) = all.get(index).cloned() else {
        return bad(
            "INDEX",
            format!(
                "the plan in {} has jobs 0 to {}",
                out.display(),
                all.len() - 1
            ),
        );
    };
    let tasks = reproduction_tasks()?;
    let progress = Progress::new(1, plan.generations);
    let ran = match &job {
        Job::Evolution(definition) => {
            if finished_evolution(definition, out)?.is_some() {
                Ran::Before
            } else {
                evolve(definition.as_ref().clone(), &tasks, out, true, &progress)?;
                Ran::Now
            }
        }
        Job::Online(definition) => {
            if finished_online(definition, out)?.is_some() {
                Ran::Before
            } else {
                run_online(definition, &tasks, out, true, &progress)?;
                Ran::Now
            }
        }
        Job::Search {
            world,
            after,
            evolution: e,
        } => {
            let Some(run) = finished_evolution(e, out)? else {
                return bad(
                    format!("job {index}"),
                    format!(
                        "random search {} needs job {after} ({}) finished first",
                        job.file_name(),
                        e.file_name()
                    ),
                );
            };
            let definition = SearchDef::after(world, &run);
            if finished_search(world, &definition, out)?.is_some() {
                Ran::Before
            } else {
                search(world, &definition, &tasks[*world], out, &progress)?;
                Ran::Now
            }
        }
    };
    progress.bar.finish_and_clear();
    Ok((job, ran))
}

/// Writes the write-up of `findings` into `out`: the JSON, Markdown, HTML and figures;
/// returns its one-line summary.
fn write_up(findings: &Findings, out: &Path) -> anyhow::Result<String> {
    let replays = Replays::measure(findings)?;
    let curve = Curve::measure(findings)?;
    let real = in_reality(findings)?;
    let write_up =
        render::reproduction::write_up(findings, &replays, curve.as_ref(), real.as_ref())?;
    create_dir(&out.join("figures"))?;
    for f in &write_up.figures {
        write_atomic(&out.join("figures").join(&f.file), f.svg.as_bytes(), false)?;
    }
    write_atomic(
        &out.join("reproduction.json"),
        write_up.json.as_bytes(),
        true,
    )?;
    write_atomic(
        &out.join("reproduction.md"),
        write_up.markdown.as_bytes(),
        true,
    )?;
    write_atomic(
        &out.join("reproduction.html"),
        write_up.html.as_bytes(),
        true,
    )?;
    Ok(write_up.headline)
}

/// The sim-to-real section's controllers driven in reality (its default parameters), with a
/// progress bar.
fn in_reality(findings: &Findings) -> anyhow::Result<Option<SimToReal>> {
    let bar = ProgressBar::new(SimToReal::cells(findings) as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "in reality [{bar:30}] {pos}/{len} controller × world × noise  {elapsed_precise} \
             ETA {eta}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    let real = SimToReal::measure(
        findings,
        |level| RealityModel::new(RealityParams::default(), level),
        || bar.inc(1),
    )?;
    bar.finish_and_clear();
    Ok(real)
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

pub(crate) fn read_plan(dir: &Path) -> anyhow::Result<Plan> {
    let (plan, path) = read_plan_file(dir, Plan::FORMAT, |p: &Plan| (p.format.clone(), p.version))?;
    if let Err(e) = plan.check() {
        return bad(path.display(), e);
    }
    Ok(plan)
}

/// The plan of kind `format` (version 1) in `dir`'s `plan.json`, and its path; makes `jobs/`
/// if it is missing.
pub(crate) fn read_plan_file<T: DeserializeOwned>(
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

type Runs = (
    Vec<(Experiment, Vec<SeedRun>)>,
    Vec<(OnlineDef, Record)>,
    Vec<(String, Vec<RandomSearch>)>,
);

/// Runs every evolution of the plan, its on-line runs, then random search in each training
/// world with the budget the GA spent on the same seed; finished runs found in `jobs/` are
/// kept.
fn run_plan(
    plan: &Plan,
    tasks: &BTreeMap<String, Task>,
    out: &Path,
    leg_reuse: bool,
) -> anyhow::Result<Runs> {
    let evolutions = jobs::evolutions(plan);
    let online = plan.online();
    let progress = Progress::new(
        evolutions.len() + online.len() + TRAINING.len() * plan.seeds.len(),
        plan.generations,
    );
    let runs: Vec<SeedRun> = evolutions
        .into_par_iter()
        .map(|definition| evolve(definition, tasks, out, leg_reuse, &progress))
        .collect::<anyhow::Result<_>>()?;
    let runs = jobs::runs_by_experiment(plan, runs);
    let records: Vec<Record> = online
        .par_iter()
        .map(|definition| run_online(definition, tasks, out, leg_reuse, &progress))
        .collect::<anyhow::Result<_>>()?;
    let online = online.into_iter().zip(records).collect();
    let searches = jobs::searches(&runs);
    let found: Vec<RandomSearch> = searches
        .par_iter()
        .map(|(w, definition)| search(w, definition, &tasks[*w], out, &progress))
        .collect::<anyhow::Result<_>>()?;
    progress.bar.finish_and_clear();
    Ok((runs, online, jobs::searches_by_world(&searches, found)))
}

/// One bar over the whole plan, counted in generations; a random search counts as one
/// evolution's worth.
pub(crate) struct Progress {
    pub(crate) bar: ProgressBar,
    generations: u64,
    runs: usize,
    done: AtomicUsize,
}

impl Progress {
    pub(crate) fn new(runs: usize, generations: u32) -> Self {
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
    pub(crate) fn finished(&self, shown: u64) {
        self.bar.inc(self.generations.saturating_sub(shown));
        let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.bar.set_message(format!("{n}/{} runs", self.runs));
    }
}

/// One evolution: its finished job from `jobs/` when it has the same definition, else run
/// (with leg reuse or without) and kept there.
fn evolve(
    definition: EvolutionDef,
    tasks: &BTreeMap<String, Task>,
    out: &Path,
    leg_reuse: bool,
    progress: &Progress,
) -> anyhow::Result<SeedRun> {
    if let Some(run) = finished_evolution(&definition, out)? {
        progress.finished(0);
        return Ok(run);
    }
    let path = out.join("jobs").join(definition.file_name());
    let mut shown = 0;
    let after = |_: &_| {
        progress.bar.inc(1);
        shown += 1;
    };
    let run = definition.run(tasks, leg_reuse, after)?;
    let job = EvolutionJob { definition, run };
    write_atomic(&path, serde_json::to_string(&job)?.as_bytes(), true)?;
    progress.finished(shown);
    Ok(job.run)
}

/// One random search in `world`, kept in `jobs/` as an evolution is.
fn search(
    world: &str,
    definition: &SearchDef,
    task: &Task,
    out: &Path,
    progress: &Progress,
) -> anyhow::Result<RandomSearch> {
    if let Some(found) = finished_search(world, definition, out)? {
        progress.finished(0);
        return Ok(found);
    }
    let path = out.join("jobs").join(definition.file_name(world));
    let search = definition.run(task)?;
    let job = SearchJob {
        definition: definition.clone(),
        search,
    };
    write_atomic(&path, serde_json::to_string(&job)?.as_bytes(), true)?;
    progress.finished(0);
    Ok(job.search)
}

/// One on-line run in reality at its default parameters (with leg reuse in the model or
/// without), kept in `jobs/` as an evolution is (its progress counted as one run's).
fn run_online(
    definition: &OnlineDef,
    tasks: &BTreeMap<String, Task>,
    out: &Path,
    leg_reuse: bool,
    progress: &Progress,
) -> anyhow::Result<Record> {
    if let Some(record) = finished_online(definition, out)? {
        progress.finished(0);
        return Ok(record);
    }
    let path = out.join("jobs").join(definition.file_name());
    let task = &tasks[online::WORLD];
    let real = RealityModel::new(RealityParams::default(), f64::from(definition.noise))
        .with_seed(definition.seed);
    let record = definition.run(task, &real, leg_reuse, &mut ());
    let job = OnlineJob {
        definition: definition.clone(),
        record,
    };
    write_atomic(&path, serde_json::to_string(&job)?.as_bytes(), true)?;
    progress.finished(0);
    Ok(job.record)
}

/// The on-line run of `definition` kept in `out`'s `jobs/`, if it finished with that
/// definition.
fn finished_online(definition: &OnlineDef, out: &Path) -> anyhow::Result<Option<Record>> {
    let path = out.join("jobs").join(definition.file_name());
    Ok(read_job::<OnlineJob>(&path)?
        .filter(|job| job.definition == *definition)
        .map(|job| job.record))
}

/// The run of `definition` kept in `out`'s `jobs/`, if it finished with that definition.
fn finished_evolution(definition: &EvolutionDef, out: &Path) -> anyhow::Result<Option<SeedRun>> {
    let path = out.join("jobs").join(definition.file_name());
    match read_job::<EvolutionJob>(&path)? {
        Some(job) if job.definition == *definition => {
            if let Err(e) = job.run.best_pla() {
                return bad(path.display(), format!("run.best: {e}"));
            }
            Ok(Some(job.run))
        }
        _ => Ok(None),
    }
}

/// The search of `definition` in `world` kept in `out`'s `jobs/`, if it finished with that
/// definition.
fn finished_search(
    world: &str,
    definition: &SearchDef,
    out: &Path,
) -> anyhow::Result<Option<RandomSearch>> {
    let path = out.join("jobs").join(definition.file_name(world));
    Ok(read_job::<SearchJob>(&path)?
        .filter(|job| job.definition == *definition)
        .map(|job| job.search))
}

/// A job file if there is one; a file that does not parse is bad input.
pub(crate) fn read_job<T: DeserializeOwned>(path: &Path) -> anyhow::Result<Option<T>> {
    if !path.exists() {
        return Ok(None);
    }
    read_json(path).map(Some)
}
/// The processor and system, for the record.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "an unknown processor".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!(
        "{cpu} ({cores} cores, {} {})",
        std::env::consts::OS,
        std::env::consts::ARCH
    )
}
