//! What a reproduction runs and what it found: the [`Plan`] (seeds and generations, and from
//! them the experiments and the seeds each runs with), the worlds its controllers are replayed
//! in, and the [`Findings`] (every seed's run and random search) that the write-up is made
//! from.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::ehw::pla::{ControllerError, Pla};
use crate::error::FieldError;
use crate::experiments::online::{FAULTS, OnlineDef, QUICK_FAULTS};
use crate::experiments::reproduce::{self, Experiment, RandomSearch, SeedRun, Spread};
use crate::learn::online::{Mode, OnlineParams, Record};
use crate::learn::params::{GENERATED_GENERATIONS, GaParams};
use crate::sim::task::{Controller, Task};
use crate::sim::world;

/// The world the generalisation controllers were trained in.
pub const TRAINED_ON: &str = "concave";

/// The experiment whose first seed's best is the on-line section's prior: the generalist
/// trained in drawn generated worlds.
pub const PRIOR: &str = reproduce::GENERATED_REDRAWN;

/// Most seeds of a reproduction.
pub const MAX_SEEDS: u64 = 1000;

/// What a reproduction runs; stored in `plan.json` so that `--resume` needs nothing else.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// `gatebot-reproduction-plan`.
    pub format: String,
    /// The plan file's version, 1.
    pub version: u32,
    /// Seeds of every experiment.
    pub seeds: Vec<u64>,
    /// Most generations of each evolution in given worlds, and with training noise.
    pub generations: u32,
    /// Most generations of each evolution in generated worlds without training noise (the
    /// generalisation curve).
    #[serde(default = "generated_default")]
    pub generated_generations: u32,
    /// Whether this is the `--quick` smoke test.
    pub quick: bool,
    /// How many of the seeds, from the first, the on-line section runs with
    /// ([`Plan::online`]); 0 (as in a plan written before it): no on-line section.
    #[serde(default)]
    pub online_seeds: u64,
}

/// The generalisation curve's generations in a plan written before they were its own.
fn generated_default() -> u32 {
    GENERATED_GENERATIONS
}

impl Plan {
    /// The `format` of a plan file.
    pub const FORMAT: &'static str = "gatebot-reproduction-plan";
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

    /// The plan of seeds 1 to `seeds` (the quick test's two when `quick`) with at most
    /// `generations` generations (by default [`Plan::default_generations`], and
    /// [`GENERATED_GENERATIONS`] for the generalisation curve), its on-line section over every
    /// seed (the quick test: over its first).
    pub fn new(seeds: u64, generations: Option<u32>, quick: bool) -> Self {
        let seeds = if quick { Self::QUICK.0 } else { seeds };
        Self {
            format: Self::FORMAT.into(),
            version: 1,
            seeds: (1..=seeds).collect(),
            generations: generations.unwrap_or(Self::default_generations(quick)),
            generated_generations: generations.unwrap_or(if quick {
                Self::QUICK.1
            } else {
                GENERATED_GENERATIONS
            }),
            quick,
            online_seeds: if quick { 1 } else { seeds },
        }
    }

    /// Seeds of the generalisation curve: its runs cost 1–16 times a paper run's.
    pub const CURVE_SEEDS: usize = 3;

    /// Seeds of the generated-world evolution with training noise: with no early stop, eight
    /// worlds and the noise, a seed costs about 40 CPU-minutes.
    pub const GENERATED_NOISE_SEEDS: usize = 1;

    /// The paper's experiments, then the generalisation curve (in the quick smoke test, only
    /// its one generated world and the drawn ones), then the experiments trained with noise
    /// (in the quick smoke test, only in `concave`).
    pub fn experiments(&self) -> Vec<Experiment> {
        let fixed: &[u32] = if self.quick {
            &reproduce::CURVE_FIXED[..1]
        } else {
            &reproduce::CURVE_FIXED
        };
        let mut all = reproduce::experiments(self.generations);
        all.extend(reproduce::curve_experiments(
            self.generated_generations,
            fixed,
        ));
        all.extend(reproduce::noise_experiments(self.generations, !self.quick));
        all
    }

    /// The seeds `experiment` runs with: every seed, but the first [`Plan::CURVE_SEEDS`] (one
    /// in the quick smoke test) in generated worlds, and the first
    /// [`Plan::GENERATED_NOISE_SEEDS`] there with training noise.
    pub fn seeds_of(&self, experiment: &Experiment) -> &[u64] {
        if experiment.generated.is_none() {
            return &self.seeds;
        }
        let n = if self.quick {
            1
        } else if experiment.noise > 0.0 {
            Self::GENERATED_NOISE_SEEDS
        } else {
            Self::CURVE_SEEDS
        };
        &self.seeds[..n.min(self.seeds.len())]
    }

    /// Checks that the seeds are 1 to [`MAX_SEEDS`] different ones and the generations valid
    /// (the flags cannot give other seeds; a `plan.json` can).
    pub fn check(&self) -> Result<(), FieldError> {
        if self.seeds.is_empty() || self.seeds.len() as u64 > MAX_SEEDS {
            return Err(FieldError::new(
                "seeds",
                format!("must hold 1 to {MAX_SEEDS} seeds"),
            ));
        }
        if self.online_seeds > self.seeds.len() as u64 {
            return Err(FieldError::new(
                "online_seeds",
                format!("must be at most the plan's {} seeds", self.seeds.len()),
            ));
        }
        let mut distinct = self.seeds.clone();
        distinct.sort_unstable();
        distinct.dedup();
        if distinct.len() != self.seeds.len() {
            return Err(FieldError::new("seeds", "must all differ"));
        }
        let experiments = self.experiments();
        experiments[0].ga.validate()?;
        match experiments.iter().find(|e| e.generated.is_some()) {
            Some(e) => e.ga.validate().map_err(|e| FieldError {
                field: e.field.replace("ga.generations", "generated_generations"),
                ..e
            }),
            None => Ok(()),
        }
    }
}

impl Plan {
    /// The section's runs from a random controller, configuration by configuration
    /// (model-based, model-free, then model-based with each fault), each over the plan's first
    /// `online_seeds` seeds. Model-free is given 50 generations (64,000 legs). The quick smoke
    /// test's runs have a population of 4 and a few legs.
    pub fn online(&self) -> Vec<OnlineDef> {
        self.online_runs(false)
    }

    /// The section's runs from the generalist prior, before it is known: model-based with each
    /// fault over the same seeds, each to be started with [`OnlineDef::from_prior`] from the
    /// best of [`PRIOR`]'s first seed.
    pub fn online_from_prior(&self) -> Vec<OnlineDef> {
        self.online_runs(true)
    }

    /// The on-line runs from a random controller, or (`from_prior`) the faults' runs alone.
    fn online_runs(&self, from_prior: bool) -> Vec<OnlineDef> {
        let p = OnlineParams::default();
        let n = (self.online_seeds as usize).min(self.seeds.len());
        let seeds = &self.seeds[..n];
        let (population, based_legs, free_legs, per_update, faults) = if self.quick {
            (4, 6, 4 * 64, 2, QUICK_FAULTS)
        } else {
            let free_legs = 50 * p.ga.population as u64 * 64;
            let per_update = p.generations_per_update;
            (p.ga.population, p.max_legs, free_legs, per_update, FAULTS)
        };
        let mut configurations = if from_prior {
            Vec::new()
        } else {
            vec![
                (Mode::ModelBased, None, based_legs),
                (Mode::ModelFree, None, free_legs),
            ]
        };
        configurations.extend(
            faults
                .iter()
                .map(|f| (Mode::ModelBased, Some(*f), based_legs)),
        );
        configurations
            .into_iter()
            .flat_map(|(mode, fault, legs)| {
                seeds
                    .iter()
                    .map(move |&s| OnlineDef::of(mode, fault, s, (population, legs, per_update)))
            })
            .collect()
    }
}

/// Everything a reproduction found, before it is written up.
pub struct Findings {
    /// What was run.
    pub plan: Plan,
    /// Per experiment, its runs in seed order.
    pub runs: Vec<(Experiment, Vec<SeedRun>)>,
    /// Random search on each training world, in seed order, on the GA's budget of that seed.
    pub random: Vec<(String, Vec<RandomSearch>)>,
    /// The on-line runs, in the order of [`Plan::online`].
    pub online: Vec<(OnlineDef, Record)>,
    /// The tasks of every world, by name.
    pub tasks: BTreeMap<String, Task>,
    /// Wall time of this invocation.
    pub seconds: f64,
    /// Whether it resumed an earlier one, whose finished runs were reused and are not in
    /// `seconds`.
    pub resumed: bool,
    /// Worker threads it ran on.
    pub threads: usize,
    /// The processor and system it ran on, for the record.
    pub machine: String,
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

impl Findings {
    /// The experiment named `name`, if the plan ran it.
    pub fn experiment(&self, name: &str) -> Option<&Experiment> {
        self.runs.iter().map(|(e, _)| e).find(|e| e.name == name)
    }

    /// The runs of experiment `name` in seed order (none if the plan did not run it).
    pub fn runs_of(&self, name: &str) -> &[SeedRun] {
        self.runs
            .iter()
            .find(|(e, _)| e.name == name)
            .map_or(&[], |(_, r)| r.as_slice())
    }

    /// The best individual of each run of experiment `name`, in seed order.
    pub fn best_plas(&self, name: &str) -> Result<Vec<Pla>, ControllerError> {
        self.runs_of(name).iter().map(SeedRun::best_pla).collect()
    }
}

/// The run whose best is the on-line section's prior: [`PRIOR`]'s first seed's, if the plan
/// ran it.
pub fn prior_run(runs: &[(Experiment, Vec<SeedRun>)]) -> Option<&SeedRun> {
    runs.iter()
        .find(|(e, _)| e.name == PRIOR)
        .and_then(|(_, r)| r.first())
}

/// The controllers of `plas`.
pub fn controllers(plas: &[Pla]) -> Result<Vec<Controller>, ControllerError> {
    plas.iter().map(Controller::from_pla).collect()
}

/// The generation at which each solved run of `runs` first reached every target, spread.
pub fn solved_at(runs: &[SeedRun]) -> Option<Spread> {
    Spread::of(runs.iter().filter_map(|r| r.solved_at.map(f64::from)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_section_is_each_configuration_over_the_seeds() {
        let plan = Plan::new(3, Some(5), false);
        let defs = plan.online();
        assert_eq!(defs.len(), 5 * 3);
        assert_eq!(defs[0].file_name(), "online-model-based-none-seed1.json");
        assert_eq!(defs[3].file_name(), "online-model-free-none-seed1.json");
        assert_eq!(defs[6].file_name(), "online-model-based-blind-seed1.json");
        let mut names: Vec<String> = defs.iter().map(OnlineDef::file_name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), defs.len(), "every run has a file of its own");
        let quick = Plan::new(10, None, true).online();
        assert_eq!(quick.len(), 5);
        let none = Plan {
            online_seeds: 0,
            ..plan.clone()
        };
        assert!(none.online().is_empty());
        assert!(none.check().is_ok());
        let more = Plan {
            online_seeds: 4,
            ..plan
        };
        assert_eq!(more.check().unwrap_err().field, "online_seeds");
        assert!(
            quick
                .iter()
                .all(|d| d.seed == 1 && d.params.max_legs <= 1_280)
        );
    }
}
