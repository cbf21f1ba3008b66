//! The jobs of a reproduction: one evolution (experiment × seed), one on-line run (its
//! configuration × seed) or one random search (world × seed, on the budget the GA spent on
//! that seed). A job's definition holds everything its
//! result depends on — the model version, the experiment, the worlds' text, the seed — so a
//! finished job kept in a file is reused only for the same definition. The command line reads
//! and writes the job files; running one is here.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::error::FieldError;
use crate::experiments::online::OnlineDef;
use crate::experiments::plan::{PRIOR, Plan};
use crate::experiments::reproduce::{self, Experiment, RandomSearch, SeedRun};
use crate::learn::evolve::State;
use crate::learn::params::GaParams;
use crate::sim::params::ModelParams;
use crate::sim::task::Task;
use crate::sim::world;
use crate::sim::worldgen::Recipe;

/// The worlds evolution is trained in, where random search is compared with it.
pub const TRAINING: [&str; 2] = ["convex", "concave"];

/// What defines an evolution run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvolutionDef {
    /// The model version the run was made with.
    pub model_version: u32,
    /// The experiment.
    pub experiment: Experiment,
    /// The TOML of its world, or for generated worlds `recipe` and the recipe's JSON.
    pub world_text: String,
    /// The TOML of the experiment's `also` worlds, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub also_texts: Vec<String>,
    /// The seed.
    pub seed: u64,
}

impl EvolutionDef {
    /// The run of `experiment` with `seed` in this model version. Its worlds are built in.
    pub fn of(experiment: &Experiment, seed: u64) -> Self {
        let builtin = |w: &str| world::builtin(w).unwrap_or_default().to_string();
        let world_text = match world::builtin(&experiment.world) {
            Some(text) => text.into(),
            None => format!(
                "recipe {}",
                serde_json::to_string(&Recipe::mixture()).expect("a recipe prints as JSON")
            ),
        };
        Self {
            model_version: crate::MODEL_VERSION,
            experiment: experiment.clone(),
            world_text,
            also_texts: experiment.also.iter().map(|w| builtin(w)).collect(),
            seed,
        }
    }

    /// Runs the evolution in `tasks` (the tasks of every world, by name), with leg reuse or
    /// without (the same bits), calling `after` after every generation; an error when the
    /// experiment's parameters are out of range.
    pub fn run(
        &self,
        tasks: &BTreeMap<String, Task>,
        leg_reuse: bool,
        after: impl FnMut(&State),
    ) -> Result<SeedRun, FieldError> {
        let experiment = &self.experiment;
        if experiment.generated.is_some() {
            let model = ModelParams::default();
            reproduce::evolve_generated(&model, experiment, self.seed, leg_reuse, after)
        } else {
            let also: Vec<Task> = experiment.also.iter().map(|w| tasks[w].clone()).collect();
            let task = &tasks[&experiment.world];
            reproduce::evolve_seed(task, also, experiment, self.seed, leg_reuse, after)
        }
    }
}

/// A finished evolution run, as `jobs/` keeps it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvolutionJob {
    /// What defines it.
    pub definition: EvolutionDef,
    /// What it found.
    pub run: SeedRun,
}

/// What defines a random search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchDef {
    /// The model version the search was made with.
    pub model_version: u32,
    /// The TOML of its world.
    pub world_text: String,
    /// The GA's parameters, which say how an individual is drawn.
    pub ga: GaParams,
    /// The seed.
    pub seed: u64,
    /// Robot steps it may spend.
    pub budget: u64,
}

impl SearchDef {
    /// Random search in the built-in world `world` with `seed` on `budget` robot steps.
    pub fn of(world: &str, ga: &GaParams, seed: u64, budget: u64) -> Self {
        Self {
            model_version: crate::MODEL_VERSION,
            world_text: world::builtin(world).unwrap_or_default().into(),
            ga: *ga,
            seed,
            budget,
        }
    }

    /// Random search in `world` on the budget of robot steps `run` (its evolution of the
    /// same seed there) spent, with the GA's default way of drawing an individual.
    pub fn after(world: &str, run: &SeedRun) -> Self {
        Self::of(world, &GaParams::default(), run.seed, run.training_steps)
    }

    /// Runs the search in `task`, the task of its world.
    pub fn run(&self, task: &Task) -> Result<RandomSearch, FieldError> {
        reproduce::random_search(task, &self.ga, self.seed, self.budget)
    }
}

/// A finished random search, as `jobs/` keeps it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchJob {
    /// What defines it.
    pub definition: SearchDef,
    /// What it found.
    pub search: RandomSearch,
}

/// One job of a plan, as `gatebot job DIR INDEX` runs it: an evolution, an on-line run, a
/// random search, which runs on the budget of robot steps its world's evolution of the same
/// seed spent, or an on-line run from the prior that an evolution found.
#[derive(Debug, Clone, PartialEq)]
pub enum Job {
    /// An evolution.
    Evolution(Box<EvolutionDef>),
    /// An on-line run in the real world.
    Online(Box<OnlineDef>),
    /// Random search in `world`, after job `after`, the evolution of the same seed there,
    /// finished.
    Search {
        /// A [`TRAINING`] world.
        world: &'static str,
        /// The index of the evolution whose budget it spends.
        after: usize,
        /// That evolution.
        evolution: Box<EvolutionDef>,
    },
    /// An on-line run started from the best of job `after`, the [`PRIOR`] evolution's first
    /// seed, finished.
    Adapt {
        /// The run, before its prior is set ([`OnlineDef::from_prior`]).
        template: Box<OnlineDef>,
        /// The index of the evolution whose best is the prior.
        after: usize,
        /// That evolution.
        evolution: Box<EvolutionDef>,
    },
}

impl Job {
    /// Its result's file name in `jobs/`.
    pub fn file_name(&self) -> String {
        match self {
            Job::Evolution(definition) => definition.file_name(),
            Job::Online(definition) => definition.file_name(),
            Job::Search {
                world, evolution, ..
            } => search_file(world, evolution.seed),
            Job::Adapt { template, .. } => template.file_name_from_prior(),
        }
    }

    /// The job it waits for, if any.
    pub fn after(&self) -> Option<usize> {
        match self {
            Job::Evolution(_) | Job::Online(_) => None,
            Job::Search { after, .. } | Job::Adapt { after, .. } => Some(*after),
        }
    }
}

/// Every job of `plan`, numbered as a job array numbers them: its [`evolutions`], its on-line
/// runs ([`Plan::online`]), then one random search per [`TRAINING`] world and seed (in the
/// order [`searches`] gives them) and the on-line runs from the prior
/// ([`Plan::online_from_prior`]).
pub fn all(plan: &Plan) -> Vec<Job> {
    let evolutions = evolutions(plan);
    let mut searches = Vec::new();
    for world in TRAINING {
        for (after, e) in evolutions.iter().enumerate() {
            if e.experiment.name == world {
                searches.push(Job::Search {
                    world,
                    after,
                    evolution: Box::new(e.clone()),
                });
            }
        }
    }
    let prior = evolutions
        .iter()
        .position(|e| e.experiment.name == PRIOR && Some(&e.seed) == plan.seeds.first());
    let adaptations: Vec<Job> = prior
        .into_iter()
        .flat_map(|after| {
            plan.online_from_prior()
                .into_iter()
                .map(move |d| (after, d))
        })
        .map(|(after, d)| Job::Adapt {
            template: Box::new(d),
            after,
            evolution: Box::new(evolutions[after].clone()),
        })
        .collect();
    evolutions
        .into_iter()
        .map(|e| Job::Evolution(Box::new(e)))
        .chain(plan.online().into_iter().map(|d| Job::Online(Box::new(d))))
        .chain(searches)
        .chain(adaptations)
        .collect()
}

/// Every evolution of `plan`: each experiment with each of its seeds, in order.
pub fn evolutions(plan: &Plan) -> Vec<EvolutionDef> {
    plan.experiments()
        .iter()
        .flat_map(|e| plan.seeds_of(e).iter().map(|&s| EvolutionDef::of(e, s)))
        .collect()
}

/// The finished `runs` of [`evolutions`], in its order, grouped by experiment.
pub fn runs_by_experiment(plan: &Plan, runs: Vec<SeedRun>) -> Vec<(Experiment, Vec<SeedRun>)> {
    let mut runs = runs.into_iter();
    plan.experiments()
        .into_iter()
        .map(|e| {
            let n = plan.seeds_of(&e).len();
            (e, runs.by_ref().take(n).collect())
        })
        .collect()
}

/// Every random search of `plan`, after its evolutions `runs`: in each [`TRAINING`] world,
/// one a seed, on the budget of robot steps the GA spent on that seed there; with the world's
/// name.
pub fn searches(runs: &[(Experiment, Vec<SeedRun>)]) -> Vec<(&'static str, SearchDef)> {
    TRAINING
        .iter()
        .flat_map(|&w| {
            let seed_runs = runs.iter().find(|(e, _)| e.name == w).map(|(_, r)| r);
            seed_runs
                .into_iter()
                .flatten()
                .map(move |r| (w, SearchDef::after(w, r)))
        })
        .collect()
}

/// The finished `found` of [`searches`], in its order, grouped by world.
pub fn searches_by_world(
    searches: &[(&'static str, SearchDef)],
    found: Vec<RandomSearch>,
) -> Vec<(String, Vec<RandomSearch>)> {
    let mut grouped: Vec<(String, Vec<RandomSearch>)> = Vec::new();
    for ((w, _), search) in searches.iter().zip(found) {
        match grouped.last_mut() {
            Some((last, list)) if last == w => list.push(search),
            _ => grouped.push((w.to_string(), vec![search])),
        }
    }
    grouped
}

impl EvolutionDef {
    /// Its job file's name in `jobs/`.
    pub fn file_name(&self) -> String {
        format!("{}-seed{}.json", self.experiment.name, self.seed)
    }
}

impl SearchDef {
    /// Its job file's name in `jobs/`, for the search in `world`.
    pub fn file_name(&self, world: &str) -> String {
        search_file(world, self.seed)
    }
}

/// The job file of the random search in `world` with `seed`.
fn search_file(world: &str, seed: u64) -> String {
    format!("random-{world}-seed{seed}.json")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_job_list_is_the_evolutions_then_the_searches_in_their_order() {
        let plan = Plan::new(3, Some(5), false);
        let jobs = all(&plan);
        let evolutions = evolutions(&plan);
        let online = plan.online();
        let from_prior = plan.online_from_prior();
        assert_eq!(from_prior.len(), 3 * 3, "each fault over the seeds");
        assert_eq!(
            jobs.len(),
            evolutions.len() + online.len() + TRAINING.len() * 3 + from_prior.len()
        );
        for (job, e) in jobs.iter().zip(&evolutions) {
            assert_eq!(job, &Job::Evolution(Box::new(e.clone())));
            assert_eq!(job.file_name(), e.file_name());
            assert_eq!(job.after(), None);
        }
        for (job, d) in jobs[evolutions.len()..].iter().zip(&online) {
            assert_eq!(job, &Job::Online(Box::new(d.clone())));
            assert_eq!(job.file_name(), d.file_name());
            assert_eq!(job.after(), None);
        }
        // the searches as `searches` makes them from finished runs, with the same files
        let runs: Vec<SeedRun> = evolutions
            .iter()
            .map(|e| SeedRun {
                experiment: e.experiment.name.clone(),
                seed: e.seed,
                solved_at: None,
                generations: 1,
                reaches: 0,
                steps: 0,
                outcome: "hit".into(),
                fitness: 0.0,
                training_steps: 1000 + e.seed,
                best: String::new(),
                history: Vec::new(),
            })
            .collect();
        let grouped = runs_by_experiment(&plan, runs);
        let defs = searches(&grouped);
        let (listed, last) = jobs[evolutions.len() + online.len()..].split_at(defs.len());
        for (job, (world, def)) in listed.iter().zip(&defs) {
            assert_eq!(job.file_name(), def.file_name(world));
            let after = job.after().unwrap();
            assert_eq!(evolutions[after].experiment.name, *world);
            assert_eq!(evolutions[after].seed, def.seed);
        }
        // last, the runs from the prior, each after the generalist's first seed, named as
        // they are once started from it
        let prior = crate::ehw::handcoded::pla();
        for (job, d) in last.iter().zip(&from_prior) {
            let after = job.after().unwrap();
            assert_eq!(
                (
                    evolutions[after].experiment.name.as_str(),
                    evolutions[after].seed
                ),
                (PRIOR, 1)
            );
            assert_eq!(job.file_name(), d.clone().from_prior(&prior).file_name());
            assert!(
                job.file_name().contains("-prior-seed"),
                "{}",
                job.file_name()
            );
        }
    }
}
