//! The sim-to-real section of a reproduction (paper §7.2, Fig. 10 "real environment"): the
//! controllers evolved in `concave` and in generated worlds, each without and with training
//! noise, replayed in another model of the world (reality) at several noise levels, in
//! `concave`, `complex` and the test worlds; per controller the transfer ratio (legs in
//! reality ÷ legs in the exact simulator, [`Transfer`]), and the episode of the median
//! `concave` controller in `complex`, in the exact simulator and in reality, for the figure.
//!
//! The core knows no reality: the caller gives the model of a task at a level and a seed.

use rayon::prelude::*;

use crate::ehw::pla::ControllerError;
use crate::experiments::plan::{Findings, Plan, TRAINED_ON, controllers};
use crate::experiments::reproduce::{CONCAVE_NOISE, GENERATED_NOISE, GENERATED_REDRAWN};
use crate::experiments::transfer::{Transfer, pooled_ratio};
use crate::sim::task::{Controller, Trajectory};
use crate::sim::world;
use crate::sim::world_model::WorldModel;

/// The experiments whose controllers are replayed in reality, in the section's order.
pub const EXPERIMENTS: [&str; 4] = [
    TRAINED_ON,
    CONCAVE_NOISE,
    GENERATED_REDRAWN,
    GENERATED_NOISE,
];

/// The world of the figure: the paper's Fig. 10 world.
pub const FIGURE_WORLD: &str = "complex";

/// Reality's default noise level, the one the figure and the headline ratios use.
pub const DEFAULT_LEVEL: f64 = 1.0;

/// The worlds the controllers are replayed in: `concave`, `complex` and the test worlds
/// (the quick smoke test: `concave` and `complex`).
pub fn worlds(plan: &Plan) -> Vec<&'static str> {
    let mut worlds = vec![TRAINED_ON, FIGURE_WORLD];
    if !plan.quick {
        worlds.extend(world::TEST.iter().map(|(name, _)| *name));
    }
    worlds
}

/// Reality's noise levels: 0 (the physics alone), 1 (the default) and 2 (double); the quick
/// smoke test, 1 alone.
pub fn levels(plan: &Plan) -> Vec<f64> {
    if plan.quick {
        vec![DEFAULT_LEVEL]
    } else {
        vec![0.0, 1.0, 2.0]
    }
}

/// Reality's seeds each controller is driven with, per world and level (the quick smoke
/// test, one).
pub fn seeds(plan: &Plan) -> Vec<u64> {
    if plan.quick { vec![1] } else { vec![1, 2] }
}

/// One experiment's controllers in reality.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// The experiment's name.
    pub experiment: String,
    /// What it trained in and how.
    pub what: String,
    /// Its training noise level (0: the exact simulator).
    pub training_noise: f64,
    /// Its seeds, one controller each.
    pub seeds: Vec<u64>,
    /// Per level, per seed, per world: the controller's transfer there.
    pub transfers: Vec<Vec<Vec<Transfer>>>,
}

impl Group {
    /// Per seed, its transfer ratio at level index `level` pooled over the worlds `keep`
    /// admits (a seed with no exact leg there is left out).
    pub fn ratios(&self, level: usize, keep: impl Fn(&str) -> bool) -> Vec<f64> {
        self.transfers[level]
            .iter()
            .filter_map(|per_world| {
                let kept: Vec<Transfer> = per_world
                    .iter()
                    .filter(|t| keep(&t.world))
                    .cloned()
                    .collect();
                pooled_ratio(&kept)
            })
            .collect()
    }

    /// The legs of a controller in a world at level index `level`, their mean over every seed
    /// and world: in the exact simulator, and in reality (also over reality's seeds).
    pub fn mean_legs(&self, level: usize) -> (f64, f64) {
        let all: Vec<&Transfer> = self.transfers[level].iter().flatten().collect();
        let n = all.len().max(1) as f64;
        let exact: f64 = all.iter().map(|t| f64::from(t.exact.reached)).sum();
        let real: f64 = all.iter().map(|t| t.mean_real()).sum();
        (exact / n, real / n)
    }

    /// Reality's legs lost at level index `level` over every seed and world, as the mean per
    /// 64 legs that ended in a hit and that ran out of steps.
    pub fn lost(&self, level: usize) -> (f64, f64) {
        let all: Vec<&Transfer> = self.transfers[level].iter().flatten().collect();
        let n = all.len().max(1) as f64;
        let hits: f64 = all.iter().map(|t| t.mean_hits()).sum();
        let stuck: f64 = all.iter().map(|t| t.mean_stuck()).sum();
        (hits / n, stuck / n)
    }
}

/// One controller's episode in a world, in the exact simulator and in reality.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    /// The experiment the controller came from.
    pub experiment: String,
    /// Its seed.
    pub seed: u64,
    /// The world.
    pub world: String,
    /// Reality's noise level.
    pub level: f64,
    /// Reality's seed.
    pub reality_seed: u64,
    /// The episode in the exact simulator.
    pub exact: Trajectory,
    /// The episode in reality.
    pub real: Trajectory,
}

/// The sim-to-real section: every [`EXPERIMENTS`] controller the plan ran, in reality.
#[derive(Debug, Clone, PartialEq)]
pub struct SimToReal {
    /// The worlds, in the order of each seed's transfers.
    pub worlds: Vec<&'static str>,
    /// Reality's noise levels, in the order of each group's transfers.
    pub levels: Vec<f64>,
    /// Reality's seeds each controller was driven with.
    pub reality_seeds: Vec<u64>,
    /// One group per experiment the plan ran.
    pub groups: Vec<Group>,
    /// The median `concave` controller (by its ratio at the default level) in
    /// [`FIGURE_WORLD`].
    pub figure: Option<Episode>,
}

impl SimToReal {
    /// How many controllers' worlds and levels [`SimToReal::measure`] drives (each once in
    /// the exact simulator and from every reality seed).
    pub fn cells(findings: &Findings) -> usize {
        let plan = &findings.plan;
        let controllers: usize = EXPERIMENTS.iter().map(|e| findings.runs_of(e).len()).sum();
        controllers * levels(plan).len() * worlds(plan).len()
    }

    /// Drives the [`EXPERIMENTS`] controllers of `findings` in [`worlds`] in the exact
    /// simulator and in the world model `reality(level)` for each of [`levels`], drawn for each of [`seeds`],
    /// calling `done` after each controller's world and level; `None` when the plan ran none
    /// of them.
    pub fn measure<M: WorldModel>(
        findings: &Findings,
        reality: impl Fn(f64) -> M + Sync,
        done: impl Fn() + Sync,
    ) -> Result<Option<Self>, ControllerError> {
        let plan = &findings.plan;
        let (worlds, levels, reality_seeds) = (worlds(plan), levels(plan), seeds(plan));
        let mut groups = Vec::new();
        for name in EXPERIMENTS {
            let Some(experiment) = findings.experiment(name) else {
                continue;
            };
            let runs = findings.runs_of(name);
            let evolved = controllers(&findings.best_plas(name)?)?;
            let mut cells = Vec::new();
            for l in 0..levels.len() {
                for s in 0..evolved.len() {
                    cells.extend((0..worlds.len()).map(|w| (l, s, w)));
                }
            }
            let measured: Vec<Transfer> = cells
                .par_iter()
                .map(|&(l, s, w)| {
                    let task = &findings.tasks[worlds[w]];
                    let t =
                        Transfer::measure(task, &evolved[s], &reality_seeds, &reality(levels[l]));
                    done();
                    t
                })
                .collect();
            let mut measured = measured.into_iter();
            let transfers = (0..levels.len())
                .map(|_| {
                    (0..evolved.len())
                        .map(|_| measured.by_ref().take(worlds.len()).collect())
                        .collect()
                })
                .collect();
            groups.push(Group {
                experiment: name.into(),
                what: experiment.what.clone(),
                training_noise: experiment.noise,
                seeds: runs.iter().map(|r| r.seed).collect(),
                transfers,
            });
        }
        if groups.is_empty() {
            return Ok(None);
        }
        let mut found = Self {
            worlds,
            levels,
            reality_seeds,
            groups,
            figure: None,
        };
        found.figure = found.median_episode(findings, &reality)?;
        Ok(Some(found))
    }

    /// The index of `level` among the levels, if it was measured.
    pub fn level_index(&self, level: f64) -> Option<usize> {
        self.levels.iter().position(|&l| l == level)
    }

    /// The episode of the `concave` controller of median ratio (pooled over the worlds at the
    /// default level) in [`FIGURE_WORLD`], in the exact simulator and in reality.
    fn median_episode<M: WorldModel>(
        &self,
        findings: &Findings,
        reality: &impl Fn(f64) -> M,
    ) -> Result<Option<Episode>, ControllerError> {
        let (Some(group), Some(level)) = (
            self.groups.iter().find(|g| g.experiment == TRAINED_ON),
            self.level_index(DEFAULT_LEVEL),
        ) else {
            return Ok(None);
        };
        let ratios: Vec<(f64, u64)> = group.transfers[level]
            .iter()
            .zip(&group.seeds)
            .map(|(per_world, &seed)| (pooled_ratio(per_world).unwrap_or(0.0), seed))
            .collect();
        let Some(seed) = median_seed(ratios) else {
            return Ok(None);
        };
        let index = group
            .seeds
            .iter()
            .position(|&s| s == seed)
            .expect("a seed of the group");
        let plas = findings.best_plas(TRAINED_ON)?;
        let controller = Controller::from_pla(&plas[index])?;
        let task = &findings.tasks[FIGURE_WORLD];
        let reality_seed = self.reality_seeds[0];
        let (mut exact, mut real) = (Trajectory::default(), Trajectory::default());
        task.run(&controller, &mut exact);
        reality(DEFAULT_LEVEL)
            .task(task, reality_seed)
            .run(&controller, &mut real);
        Ok(Some(Episode {
            experiment: TRAINED_ON.into(),
            seed,
            world: FIGURE_WORLD.into(),
            level: DEFAULT_LEVEL,
            reality_seed,
            exact,
            real,
        }))
    }
}

/// The seed of the median of `(value, seed)` pairs (the lower of the two middle ones; ties by
/// seed).
fn median_seed(mut values: Vec<(f64, u64)>) -> Option<u64> {
    values.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    values.get(values.len().saturating_sub(1) / 2).map(|v| v.1)
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::*;
    use crate::ehw::handcoded;
    use crate::ehw::pla::Pla;
    use crate::experiments::reproduce::{self, SeedRun};
    use crate::sim::noisy::NoiseParams;
    use crate::sim::task::Task;

    /// Findings of a quick plan whose `concave` runs are the hand-coded controller and two
    /// mutants of it, one a seed.
    fn findings() -> Findings {
        let plan = Plan::new(3, Some(10), true);
        let experiment = reproduce::experiments(10)
            .into_iter()
            .find(|e| e.name == TRAINED_ON)
            .unwrap();
        let hand = handcoded::pla();
        let mutant = |k: usize| {
            let mut bits: Vec<char> = hand.to_bit_string().chars().collect();
            bits[k] = if bits[k] == '1' { '0' } else { '1' };
            bits.into_iter().collect::<String>()
        };
        let run = |seed: u64, best: String| SeedRun {
            experiment: TRAINED_ON.into(),
            seed,
            solved_at: None,
            generations: 1,
            reaches: 0,
            steps: 0,
            outcome: "stuck".into(),
            fitness: 0.0,
            training_steps: 0,
            best,
            history: Vec::new(),
        };
        let runs = vec![
            run(1, hand.to_bit_string()),
            run(2, mutant(3)),
            run(3, mutant(2 * Pla::ROBOT_INPUTS + 1)),
        ];
        let tasks: BTreeMap<String, Task> = worlds(&plan)
            .into_iter()
            .map(|w| (w.to_string(), Task::builtin(w)))
            .collect();
        Findings {
            plan,
            runs: vec![(experiment, runs)],
            random: Vec::new(),
            online: Vec::new(),
            tasks,
            seconds: 0.0,
            resumed: false,
            threads: 1,
            machine: String::new(),
        }
    }

    #[test]
    fn the_exact_simulator_as_reality_keeps_every_leg_and_the_same_episode() {
        let f = findings();
        let s = SimToReal::measure(&f, |_| NoiseParams::at_level(0.0), || {})
            .unwrap()
            .unwrap();
        assert_eq!(s.groups.len(), 1, "only the experiments the plan ran");
        assert_eq!(SimToReal::cells(&f), 3 * s.levels.len() * s.worlds.len());
        let g = &s.groups[0];
        assert_eq!(g.seeds, vec![1, 2, 3]);
        assert_eq!(g.transfers[0].len(), 3);
        assert_eq!(g.transfers[0][0].len(), s.worlds.len());
        for ratio in g.ratios(0, |_| true) {
            assert_eq!(ratio, 1.0);
        }
        assert_eq!(g.lost(0).0 + g.lost(0).1, {
            let t = g.transfers[0].iter().flatten();
            let n = t.clone().count() as f64;
            t.map(|t| f64::from(64 - t.exact.reached)).sum::<f64>() / n
        });
        let (exact, real) = g.mean_legs(0);
        assert_eq!(exact, real);
        assert_eq!(64.0 - exact, g.lost(0).0 + g.lost(0).1);
        let e = s.figure.as_ref().unwrap();
        assert_eq!(e.world, FIGURE_WORLD);
        assert_eq!(e.exact, e.real);
    }

    #[test]
    fn noise_moves_the_ratio_and_the_figure_is_the_median_seed() {
        let f = findings();
        let s = SimToReal::measure(&f, |level| NoiseParams::at_level(2.0 * level), || {})
            .unwrap()
            .unwrap();
        let g = &s.groups[0];
        let all: Vec<f64> = g.ratios(0, |_| true);
        assert!(all.iter().any(|&r| r != 1.0), "{all:?}");
        let mut sorted: Vec<(f64, u64)> = all.iter().copied().zip(g.seeds.clone()).collect();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
        let e = s.figure.as_ref().unwrap();
        assert_eq!(e.seed, sorted[1].1);
        assert_ne!(e.exact, e.real);
        let concave_only = g.ratios(0, |w| w == TRAINED_ON);
        assert_eq!(concave_only.len(), 3);
        assert_eq!(concave_only[0], g.transfers[0][0][0].ratio().unwrap());
    }

    #[test]
    fn the_median_seed_is_the_lower_middle_and_ties_go_by_seed() {
        assert_eq!(median_seed(vec![(0.9, 4), (0.5, 2), (1.0, 1)]), Some(4));
        assert_eq!(
            median_seed(vec![(0.9, 4), (0.5, 2), (1.0, 1), (0.7, 3)]),
            Some(3)
        );
        assert_eq!(median_seed(vec![(1.0, 5), (1.0, 2), (1.0, 9)]), Some(5));
        assert_eq!(median_seed(Vec::new()), None);
    }
}
