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
use gatebot_core::experiments::reproduce::{self, Experiment, RandomSearch, SeedRun};
use gatebot_core::learn::params::GaParams;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::task::Task;
use gatebot_core::sim::world::{self, World};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::args::ReproduceArgs;
use crate::files::{create_dir, write_atomic};
use crate::input::{bad, read_json};
use crate::reproduction_doc;

/// The plan file in a reproduction directory.
const PLAN: &str = "plan.json";

/// Most seeds of a reproduction.
const MAX_SEEDS: u64 = 1000;

/// What a reproduction runs; stored in `plan.json` so that `--resume` needs nothing else.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    pub format: String,
    pub version: u32,
    /// Seeds of every experiment.
    pub seeds: Vec<u64>,
    /// Most generations of each evolution.
    pub generations: u32,
    /// Whether this is the `--quick` smoke test.
    pub quick: bool,
}

impl Plan {
    const FORMAT: &'static str = "gatebot-reproduction-plan";
    /// Seeds of a full reproduction unless `--seeds` says otherwise.
    pub const DEFAULT_SEEDS: u64 = 10;
    /// Seeds and generations of the `--quick` smoke test.
    pub const QUICK: (u64, u32) = (2, 60);

    /// Generations of each evolution unless `--generations` says otherwise: the quick test's,
    /// or the GA's default (500).
    pub fn default_generations(quick: bool) -> u32 {
        if quick {
            Self::QUICK.1
        } else {
            GaParams::default().generations
        }
    }

    fn from_args(args: &ReproduceArgs) -> Self {
        let seeds = if args.quick {
            Self::QUICK.0
        } else {
            args.seeds
        };
        Self {
            format: Self::FORMAT.into(),
            version: 1,
            seeds: (1..=seeds).collect(),
            generations: args
                .generations
                .unwrap_or(Self::default_generations(args.quick)),
            quick: args.quick,
        }
    }

    /// Seeds of the generalisation curve: its runs cost 1–16 times a paper run's.
    pub const CURVE_SEEDS: usize = 3;

    /// The paper's experiments, then the generalisation curve (in the quick smoke test, only
    /// its one generated world and the drawn ones).
    pub fn experiments(&self) -> Vec<Experiment> {
        let fixed: &[u32] = if self.quick {
            &reproduce::CURVE_FIXED[..1]
        } else {
            &reproduce::CURVE_FIXED
        };
        let mut all = reproduce::experiments(self.generations);
        all.extend(reproduce::curve_experiments(self.generations, fixed));
        all
    }

    /// The seeds `experiment` runs with: every seed, but the first [`Plan::CURVE_SEEDS`] (one
    /// in the quick smoke test) for the generalisation curve.
    pub fn seeds_of(&self, experiment: &Experiment) -> &[u64] {
        if experiment.generated.is_none() {
            return &self.seeds;
        }
        let n = if self.quick { 1 } else { Self::CURVE_SEEDS };
        &self.seeds[..n.min(self.seeds.len())]
    }

    /// Bad input from `source` unless the seeds are 1 to [`MAX_SEEDS`] different ones and the
    /// generations valid (the flags cannot give other seeds; a `plan.json` can).
    fn check(&self, source: impl std::fmt::Display) -> anyhow::Result<()> {
        if self.seeds.is_empty() || self.seeds.len() as u64 > MAX_SEEDS {
            return bad(source, format!("seeds: must hold 1 to {MAX_SEEDS} seeds"));
        }
        let mut distinct = self.seeds.clone();
        distinct.sort_unstable();
        distinct.dedup();
        if distinct.len() != self.seeds.len() {
            return bad(source, "seeds: must all differ");
        }
        match self.experiments()[0].ga.validate() {
            Ok(()) => Ok(()),
            Err(e) => bad(source, e),
        }
    }
}

/// Everything a reproduction found, before it is written up.
pub struct Findings {
    pub plan: Plan,
    /// Per experiment, its runs in seed order.
    pub runs: Vec<(Experiment, Vec<SeedRun>)>,
    /// Random search on each training world, in seed order, on the GA's budget of that seed.
    pub random: Vec<(String, Vec<RandomSearch>)>,
    /// The tasks of every world, by name.
    pub tasks: BTreeMap<String, Task>,
    /// Wall time of this invocation.
    pub seconds: f64,
    /// Whether it resumed an earlier one, whose finished runs were reused and are not in
    /// `seconds`.
    pub resumed: bool,
    pub threads: usize,
}

/// The worlds evolved controllers are replayed in: the built-in ones, then the test worlds.
pub fn replay_worlds() -> Vec<&'static str> {
    world::BUILTIN
        .iter()
        .chain(&world::TEST)
        .map(|(name, _)| *name)
        .collect()
}

/// The worlds of the generalisation curve, none of them trained in: the replay worlds, then
/// the hand-made held-out worlds.
pub fn curve_worlds() -> Vec<&'static str> {
    let mut worlds = replay_worlds();
    worlds.extend(world::HOLDOUT.iter().map(|(name, _)| *name));
    worlds
}

pub fn reproduce(args: &ReproduceArgs) -> anyhow::Result<()> {
    let (plan, out) = match &args.resume {
        Some(dir) => (read_plan(dir)?, dir.clone()),
        None => {
            if !(1..=MAX_SEEDS).contains(&args.seeds) {
                return bad("--seeds", format!("must be 1 to {MAX_SEEDS}"));
            }
            let plan = Plan::from_args(args);
            let out = args.out.clone().unwrap_or(PathBuf::from("runs/reproduce"));
            plan.check("--generations")?;
            prepare_out_dir(&out, &plan, args.force)?;
            (plan, out)
        }
    };
    let pool = crate::worker_pool(args.threads)?;
    let started = Instant::now();
    let model = ModelParams::default();
    let mut tasks = BTreeMap::new();
    for name in curve_worlds() {
        let world = World::builtin(name, &model).expect("listed")?;
        tasks.insert(name.to_string(), Task::new(world, model)?);
    }
    let (runs, random) = pool.install(|| run_plan(&plan, &tasks, &out))?;
    let findings = Findings {
        plan,
        runs,
        random,
        tasks,
        seconds: started.elapsed().as_secs_f64(),
        resumed: args.resume.is_some(),
        threads: pool.current_num_threads(),
    };
    let headline = reproduction_doc::write(&findings, &out)?;
    outln!(
        "{headline}\nWrote {}/: reproduction.json, reproduction.md, reproduction.html, \
         figures/ and jobs/.",
        out.display()
    )?;
    Ok(())
}

/// Refuses to overwrite an earlier reproduction unless `force`, which clears its runs;
/// writes the plan.
fn prepare_out_dir(out: &Path, plan: &Plan, force: bool) -> anyhow::Result<()> {
    if out.join(PLAN).exists() {
        if !force {
            return bad(
                out.display(),
                "holds a reproduction already; use --resume to continue it or --force to \
                 replace it",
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
    write_atomic(&out.join(PLAN), text.as_bytes(), true)
}

fn read_plan(dir: &Path) -> anyhow::Result<Plan> {
    let path = dir.join(PLAN);
    if !path.exists() {
        return bad(dir.display(), format!("no {PLAN} to resume from"));
    }
    let plan: Plan = read_json(&path)?;
    if plan.format != Plan::FORMAT || plan.version != 1 {
        return bad(
            path.display(),
            format!("format: expected {} version 1", Plan::FORMAT),
        );
    }
    plan.check(path.display())?;
    create_dir(&dir.join("jobs"))?;
    Ok(plan)
}

/// What defines an evolution run: a job file is reused only for the same definition.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct EvolutionDef {
    model_version: u32,
    experiment: Experiment,
    world_text: String,
    /// The TOML of the experiment's `also` worlds, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    also_texts: Vec<String>,
    seed: u64,
}

/// A finished evolution run in `jobs/`.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct EvolutionJob {
    definition: EvolutionDef,
    run: SeedRun,
}

/// What defines a random search.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SearchDef {
    model_version: u32,
    world_text: String,
    ga: GaParams,
    seed: u64,
    budget: u64,
}

/// A finished random search in `jobs/`.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SearchJob {
    definition: SearchDef,
    search: RandomSearch,
}

type Runs = (
    Vec<(Experiment, Vec<SeedRun>)>,
    Vec<(String, Vec<RandomSearch>)>,
);

/// The worlds evolution is trained in, where random search is compared with it.
const TRAINING: [&str; 2] = ["convex", "concave"];

/// Runs every evolution of the plan, then random search in each training world with the
/// budget the GA spent on the same seed; finished runs found in `jobs/` are kept.
fn run_plan(plan: &Plan, tasks: &BTreeMap<String, Task>, out: &Path) -> anyhow::Result<Runs> {
    let experiments = plan.experiments();
    let evolutions: usize = experiments.iter().map(|e| plan.seeds_of(e).len()).sum();
    let progress = Progress::new(
        evolutions + TRAINING.len() * plan.seeds.len(),
        plan.generations,
    );
    let runs = evolve_all(plan, experiments, tasks, out, &progress)?;
    let random = search_all(plan, &runs, tasks, out, &progress)?;
    progress.bar.finish_and_clear();
    Ok((runs, random))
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

/// Every experiment × seed, in parallel; per experiment, its runs in seed order.
fn evolve_all(
    plan: &Plan,
    experiments: Vec<Experiment>,
    tasks: &BTreeMap<String, Task>,
    out: &Path,
    progress: &Progress,
) -> anyhow::Result<Vec<(Experiment, Vec<SeedRun>)>> {
    let jobs: Vec<(usize, u64)> = (0..experiments.len())
        .flat_map(|e| plan.seeds_of(&experiments[e]).iter().map(move |&s| (e, s)))
        .collect();
    let finished: Vec<SeedRun> = jobs
        .par_iter()
        .map(|&(e, seed)| {
            let experiment = &experiments[e];
            let path = out
                .join("jobs")
                .join(format!("{}-seed{seed}.json", experiment.name));
            let definition = EvolutionDef {
                model_version: gatebot_core::MODEL_VERSION,
                experiment: experiment.clone(),
                world_text: world_text(experiment)?,
                also_texts: experiment
                    .also
                    .iter()
                    .map(|w| world::builtin(w).expect("built in").into())
                    .collect(),
                seed,
            };
            if let Some(job) = read_job::<EvolutionJob>(&path)?
                && job.definition == definition
            {
                if let Err(e) = job.run.best_pla() {
                    return bad(path.display(), format!("run.best: {e}"));
                }
                progress.finished(0);
                return Ok(job.run);
            }
            let mut shown = 0;
            let after = |_: &_| {
                progress.bar.inc(1);
                shown += 1;
            };
            let run = if experiment.generated.is_some() {
                reproduce::evolve_generated(&ModelParams::default(), experiment, seed, after)?
            } else {
                let also: Vec<Task> = experiment.also.iter().map(|w| tasks[w].clone()).collect();
                let task = &tasks[&experiment.world];
                reproduce::evolve_seed(task, also, experiment, seed, after)?
            };
            let job = EvolutionJob { definition, run };
            write_atomic(&path, serde_json::to_string(&job)?.as_bytes(), true)?;
            progress.finished(shown);
            Ok(job.run)
        })
        .collect::<anyhow::Result<_>>()?;
    let mut finished = finished.into_iter();
    Ok(experiments
        .into_iter()
        .map(|e| {
            let n = plan.seeds_of(&e).len();
            (e, finished.by_ref().take(n).collect())
        })
        .collect())
}

/// What an experiment evolves in, as text for its job's definition: its world's TOML, or for
/// generated worlds the recipe (JSON).
fn world_text(experiment: &Experiment) -> anyhow::Result<String> {
    Ok(match world::builtin(&experiment.world) {
        Some(text) => text.into(),
        None => format!(
            "recipe {}",
            serde_json::to_string(&gatebot_core::sim::worldgen::Recipe::default())?
        ),
    })
}

/// Random search in each training world for every seed, in parallel, on the budget of robot
/// steps the GA spent on that seed.
fn search_all(
    plan: &Plan,
    runs: &[(Experiment, Vec<SeedRun>)],
    tasks: &BTreeMap<String, Task>,
    out: &Path,
    progress: &Progress,
) -> anyhow::Result<Vec<(String, Vec<RandomSearch>)>> {
    let searches: Vec<(&str, u64, u64)> = TRAINING
        .iter()
        .flat_map(|&w| {
            let (_, seed_runs) = runs.iter().find(|(e, _)| e.name == w).expect("planned");
            seed_runs.iter().map(move |r| (w, r.seed, r.training_steps))
        })
        .collect();
    let ga = GaParams::default();
    let found: Vec<RandomSearch> = searches
        .par_iter()
        .map(|&(w, seed, budget)| {
            let path = out.join("jobs").join(format!("random-{w}-seed{seed}.json"));
            let definition = SearchDef {
                model_version: gatebot_core::MODEL_VERSION,
                world_text: world::builtin(w).expect("built in").into(),
                ga,
                seed,
                budget,
            };
            if let Some(job) = read_job::<SearchJob>(&path)?
                && job.definition == definition
            {
                progress.finished(0);
                return Ok(job.search);
            }
            let search = reproduce::random_search(&tasks[w], &ga, seed, budget)?;
            let job = SearchJob { definition, search };
            write_atomic(&path, serde_json::to_string(&job)?.as_bytes(), true)?;
            progress.finished(0);
            Ok(job.search)
        })
        .collect::<anyhow::Result<_>>()?;
    let mut found = found.into_iter();
    Ok(TRAINING
        .iter()
        .map(|w| {
            (
                w.to_string(),
                found.by_ref().take(plan.seeds.len()).collect(),
            )
        })
        .collect())
}

/// A job file if there is one; a file that does not parse is bad input.
fn read_job<T: DeserializeOwned>(path: &Path) -> anyhow::Result<Option<T>> {
    if !path.exists() {
        return Ok(None);
    }
    read_json(path).map(Some)
}
