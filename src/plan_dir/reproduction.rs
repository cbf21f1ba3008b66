//! A reproduction's jobs in its plan directory: its plan, and each evolution, on-line run
//! (from a random controller, or from the prior an evolution found) and random search run and
//! kept in `jobs/`, or taken from there when it finished before with the same definition.

use std::collections::BTreeMap;
use std::path::Path;

use gatebot_core::experiments::jobs::{
    self, EvolutionDef, EvolutionJob, Job, SearchDef, SearchJob, TRAINING,
};
use gatebot_core::experiments::online::{self, OnlineDef, OnlineJob};
use gatebot_core::experiments::plan::{Plan, curve_worlds, prior_run};
use gatebot_core::experiments::reproduce::{Experiment, RandomSearch, SeedRun};
use gatebot_core::learn::online::Record;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::task::Task;
use gatebot_core::sim::world::World;
use gatebot_reality::{RealityModel, RealityParams};
use rayon::prelude::*;

use super::{Progress, Ran, read_job, read_plan_file};
use crate::files::write_atomic;
use crate::input::bad;

/// The tasks of every world a reproduction uses, by name.
pub(crate) fn reproduction_tasks() -> anyhow::Result<BTreeMap<String, Task>> {
    let model = ModelParams::default();
    let mut tasks = BTreeMap::new();
    for name in curve_worlds() {
        let world = World::builtin(name, &model)?;
        tasks.insert(name.to_string(), Task::new(world, model)?);
    }
    Ok(tasks)
}

/// The reproduction's plan in `dir`, from its `plan.json`.
pub(crate) fn read_plan(dir: &Path) -> anyhow::Result<Plan> {
    let (plan, path) = read_plan_file(dir, Plan::FORMAT, |p: &Plan| (p.format.clone(), p.version))?;
    if let Err(e) = plan.check() {
        return bad(path.display(), e);
    }
    Ok(plan)
}

/// The files of the jobs of `plan` not finished in `out` (finished for another definition
/// counts as not finished).
pub(crate) fn missing_jobs(plan: &Plan, out: &Path) -> anyhow::Result<Vec<String>> {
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
            Job::Adapt {
                template,
                evolution,
                ..
            } => match finished_evolution(evolution, out)? {
                Some(run) => finished_online(&from_prior(template, &run)?, out)?.is_some(),
                None => false,
            },
        };
        if !done {
            missing.push(job.file_name());
        }
    }
    Ok(missing)
}

/// Runs job `index` of `plan` in `out`, unless it finished before; a search or an on-line run
/// from a prior whose evolution has not finished is refused, naming it.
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
            let run = waited_for(e, out, (index, &job), *after)?;
            let definition = SearchDef::after(world, &run);
            if finished_search(world, &definition, out)?.is_some() {
                Ran::Before
            } else {
                search(world, &definition, &tasks[*world], out, &progress)?;
                Ran::Now
            }
        }
        Job::Adapt {
            template,
            after,
            evolution: e,
        } => {
            let run = waited_for(e, out, (index, &job), *after)?;
            let definition = from_prior(template, &run)?;
            if finished_online(&definition, out)?.is_some() {
                Ran::Before
            } else {
                run_online(&definition, &tasks, out, true, &progress)?;
                Ran::Now
            }
        }
    };
    progress.bar.finish_and_clear();
    Ok((job, ran))
}

/// The finished evolution `e`, job `after`, that job `index` waits for; refused, naming both,
/// when it has not finished.
fn waited_for(
    e: &EvolutionDef,
    out: &Path,
    (index, job): (usize, &Job),
    after: usize,
) -> anyhow::Result<SeedRun> {
    let what = match job {
        Job::Adapt { .. } => "on-line run from the prior",
        _ => "random search",
    };
    match finished_evolution(e, out)? {
        Some(run) => Ok(run),
        None => bad(
            format!("job {index}"),
            format!(
                "{what} {} needs job {after} ({}) finished first",
                job.file_name(),
                e.file_name()
            ),
        ),
    }
}

/// A whole plan's results: each experiment's runs, the on-line runs and each world's random
/// searches.
pub(crate) type Runs = (
    Vec<(Experiment, Vec<SeedRun>)>,
    Vec<(OnlineDef, Record)>,
    Vec<(String, Vec<RandomSearch>)>,
);

/// Runs every evolution of the plan, its on-line runs in reality, then random search in
/// each training world with the budget the GA spent on the same seed and the on-line runs
/// from the prior; finished runs found in `jobs/` are kept.
pub(crate) fn run_plan(
    plan: &Plan,
    tasks: &BTreeMap<String, Task>,
    out: &Path,
    leg_reuse: bool,
) -> anyhow::Result<Runs> {
    let evolutions = jobs::evolutions(plan);
    let online = plan.online();
    let templates = plan.online_from_prior();
    let progress = Progress::new(
        evolutions.len() + online.len() + TRAINING.len() * plan.seeds.len() + templates.len(),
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
    let mut online: Vec<(OnlineDef, Record)> = online.into_iter().zip(records).collect();
    let searches = jobs::searches(&runs);
    let found: Vec<RandomSearch> = searches
        .par_iter()
        .map(|(w, definition)| search(w, definition, &tasks[*w], out, &progress))
        .collect::<anyhow::Result<_>>()?;
    let from_prior: Vec<OnlineDef> = match prior_run(&runs) {
        Some(run) => templates
            .iter()
            .map(|t| from_prior(t, run))
            .collect::<anyhow::Result<_>>()?,
        None => Vec::new(),
    };
    let records: Vec<Record> = from_prior
        .par_iter()
        .map(|definition| run_online(definition, tasks, out, leg_reuse, &progress))
        .collect::<anyhow::Result<_>>()?;
    online.extend(from_prior.into_iter().zip(records));
    progress.bar.finish_and_clear();
    Ok((runs, online, jobs::searches_by_world(&searches, found)))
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
    let real = RealityModel::new(RealityParams::default(), f64::from(definition.noise))
        .with_seed(definition.seed);
    let record = definition.run(&tasks[online::WORLD], &real, leg_reuse, &mut ());
    let job = OnlineJob {
        definition: definition.clone(),
        record,
    };
    write_atomic(&path, serde_json::to_string(&job)?.as_bytes(), true)?;
    progress.finished(0);
    Ok(job.record)
}

/// The on-line run `template` started from the best of `run`.
fn from_prior(template: &OnlineDef, run: &SeedRun) -> anyhow::Result<OnlineDef> {
    Ok(template.clone().from_prior(&run.best_pla()?))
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
