//! The paper's experiments over many seeds (paper §7): the plan of evolutions (convex,
//! concave, and the ablations of the paper's design choices), one seed's evolution reduced to
//! the numbers a table needs, the random-search baseline on the same budget of robot steps,
//! the spread (quartiles) of a sample, and how a controller's legs in a world it never saw
//! relate to the input states it met in training; and, beyond the paper, the generalisation
//! curve: evolution in 1, 4 and 16 generated worlds and in worlds drawn afresh
//! ([`curve_experiments`]).
//!
//! Everything here is deterministic: a seed's result depends only on the experiment, the
//! world and the seed, never on the thread count or on which seeds ran before.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::ehw::minimize::{self, Function, MinimizeError};
use crate::ehw::pla::{ControllerError, Pla};
use crate::ehw::states::StateSet;
use crate::error::FieldError;
use crate::learn::evolve::{Draws, Evolution, GenerationStats, State};
use crate::learn::ga;
use crate::learn::params::{GaParams, MutationWeights, Selection, TrainParams, is_zero};
use crate::sim::noisy::NoiseParams;
use crate::sim::params::ModelParams;
use crate::sim::task::{Controller, LegVisit, Task};
use crate::sim::world::RESTARTS;
use crate::sim::worldgen::Recipe;

/// One evolution experiment: a world and GA parameters, run once per seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// Short name, also the file name of its results: `convex`, `concave`, `no-crossover`, ...
    pub name: String,
    /// Built-in world it evolves in.
    pub world: String,
    /// Other built-in worlds it also trains in, beyond the paper ([`Evolution::also_in`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub also: Vec<String>,
    /// What it shows, for the tables.
    pub what: String,
    /// The GA parameters.
    pub ga: GaParams,
    /// Beyond the paper: it trains in generated worlds (the default recipe) instead of
    /// `world`, so many at a time, drawn afresh so often ([`Evolution::in_drawn_worlds`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generated: Option<TrainParams>,
    /// Beyond the paper: the level of training noise every evaluation runs in
    /// ([`Evolution::with_noise`]); 0, the paper's exact simulator, is not written.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub noise: f64,
}

/// The `world` of an experiment in generated worlds.
pub const GENERATED: &str = "generated";

/// The fixed numbers of generated worlds of the generalisation curve (besides worlds drawn
/// afresh, the default of `gatebot evolve --worlds generated`). 64 fixed worlds would cost
/// 8 times the default run.
pub const CURVE_FIXED: [u32; 3] = [1, 4, 16];

/// The generalisation curve with at most `generations` generations: evolution in each of
/// `fixed` generated worlds, never drawn again, then in 8 drawn afresh every 10 generations
/// (the default [`TrainParams`]). Every run keeps its champion (the best of its draws in the
/// validation worlds).
pub fn curve_experiments(generations: u32, fixed: &[u32]) -> Vec<Experiment> {
    let ga = GaParams {
        generations,
        ..GaParams::default()
    };
    let point = |name: String, what: String, train: TrainParams| Experiment {
        name,
        world: GENERATED.into(),
        also: Vec::new(),
        what,
        ga,
        generated: Some(train),
        noise: 0.0,
    };
    let mut curve: Vec<Experiment> = fixed
        .iter()
        .map(|&n| {
            point(
                format!("generated-{n}"),
                format!("{n} generated worlds, the same all run"),
                TrainParams {
                    worlds: n,
                    redraw_every: 0,
                    ..TrainParams::default()
                },
            )
        })
        .collect();
    let drawn = TrainParams::default();
    curve.push(point(
        GENERATED_REDRAWN.into(),
        format!(
            "{} generated worlds drawn afresh every {} generations (the default)",
            drawn.worlds, drawn.redraw_every
        ),
        drawn,
    ));
    curve
}

/// The level of training noise of the sim-to-real experiments: about reality's default noise.
pub const TRAINING_NOISE: f64 = 1.0;

/// The experiment of the sim-to-real section trained with noise in [`ABLATION_WORLD`].
pub const CONCAVE_NOISE: &str = "concave-noise";

/// The experiment of the sim-to-real section trained with noise in generated worlds.
pub const GENERATED_NOISE: &str = "generated-noise";

/// The drawn-worlds experiment of the generalisation curve, the last of
/// [`curve_experiments`]: the generated-world controllers trained without noise.
pub const GENERATED_REDRAWN: &str = "generated-redrawn";

/// Beyond the paper, for the sim-to-real section: the paper's `concave` experiment and the
/// curve's drawn generated worlds ([`GENERATED_REDRAWN`]), each with training noise at level
/// [`TRAINING_NOISE`] (Jakobi's remedy; [`Evolution::with_noise`]), at most `generations`
/// generations; all of them when `generated` is false but the first.
pub fn noise_experiments(generations: u32, generated: bool) -> Vec<Experiment> {
    let ga = GaParams {
        generations,
        ..GaParams::default()
    };
    let mut noisy = vec![Experiment {
        name: CONCAVE_NOISE.into(),
        world: ABLATION_WORLD.into(),
        also: Vec::new(),
        what: format!("`concave` with training noise at level {TRAINING_NOISE}"),
        ga,
        generated: None,
        noise: TRAINING_NOISE,
    }];
    if generated {
        let drawn = TrainParams::default();
        noisy.push(Experiment {
            name: GENERATED_NOISE.into(),
            world: GENERATED.into(),
            also: Vec::new(),
            what: format!(
                "{} generated worlds drawn afresh every {} generations, with training noise at \
                 level {TRAINING_NOISE}",
                drawn.worlds, drawn.redraw_every
            ),
            ga,
            generated: Some(drawn),
            noise: TRAINING_NOISE,
        });
    }
    noisy
}

/// The world the ablations run in: the paper's harder world (§7.2).
pub const ABLATION_WORLD: &str = "concave";

/// The experiment beyond the paper: training in several worlds at once.
pub const SEVERAL_WORLDS: &str = "several-worlds";

/// The worlds [`SEVERAL_WORLDS`] also trains in, besides [`ABLATION_WORLD`]: the other
/// built-in world with concave obstacles, and two held-out ones of other kinds (the target in
/// the open; a tall arena with a horseshoe). The other worlds stay unseen.
pub const ALSO_TRAINED_IN: [&str; 3] = ["complex", "centre6", "tall"];

/// Generations of [`SEVERAL_WORLDS`] at most: it runs them all (it does not stop when
/// `concave` is solved, since the other worlds are still learning).
pub const SEVERAL_WORLDS_GENERATIONS: u32 = 300;

/// The experiments of a reproduction with at most `generations` generations each: evolution
/// on `convex` (§7.1) and `concave` (§7.2) with the default GA, one ablation of each of the
/// paper's design choices on [`ABLATION_WORLD`], and, beyond the paper, training in several
/// worlds at once ([`SEVERAL_WORLDS`]).
pub fn experiments(generations: u32) -> Vec<Experiment> {
    let base = GaParams {
        generations,
        ..GaParams::default()
    };
    let experiment = |name: &str, world: &str, what: &str, ga: GaParams| Experiment {
        name: name.into(),
        world: world.into(),
        also: Vec::new(),
        what: what.into(),
        ga,
        generated: None,
        noise: 0.0,
    };
    let uniform = MutationWeights {
        and_remove: 1.0,
        ..MutationWeights::default()
    };
    vec![
        experiment("convex", "convex", "paper §7.1, Figs. 6–8", base),
        experiment("concave", "concave", "paper §7.2, Fig. 9", base),
        experiment(
            "paper-fitness",
            ABLATION_WORLD,
            "selection on the paper's fitness alone (no leg credit)",
            GaParams {
                selection: Selection::Paper,
                ..base
            },
        ),
        experiment(
            "no-crossover",
            ABLATION_WORLD,
            "crossover off",
            GaParams {
                crossover: 0.0,
                ..base
            },
        ),
        experiment(
            "no-elitism",
            ABLATION_WORLD,
            "elitism off",
            GaParams {
                elitism: false,
                ..base
            },
        ),
        experiment(
            "uniform-mutation",
            ABLATION_WORLD,
            "all five mutation kinds equally likely (no \"enlarging rarer\")",
            GaParams {
                mutation_weights: uniform,
                ..base
            },
        ),
        experiment(
            "rows-25",
            ABLATION_WORLD,
            "25 AND rows instead of 50",
            GaParams { rows: 25, ..base },
        ),
        experiment(
            "rows-100",
            ABLATION_WORLD,
            "100 AND rows instead of 50",
            GaParams { rows: 100, ..base },
        ),
        Experiment {
            also: ALSO_TRAINED_IN.map(String::from).to_vec(),
            ..experiment(
                SEVERAL_WORLDS,
                ABLATION_WORLD,
                "beyond the paper: training in four worlds at once",
                GaParams {
                    generations: generations.min(SEVERAL_WORLDS_GENERATIONS),
                    stop_when_solved: false,
                    ..base
                },
            )
        },
    ]
}

/// One seed's evolution, reduced to what the tables and figures need.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeedRun {
    /// The experiment's name.
    pub experiment: String,
    /// The seed.
    pub seed: u64,
    /// The generation at which the best first reached all 64 targets, if it did.
    pub solved_at: Option<u32>,
    /// Generations run (including generation 0).
    pub generations: u32,
    /// Reaches of the best individual at the end (in generated worlds, of its champion,
    /// summed over the validation worlds; so too steps and fitness).
    pub reaches: u32,
    /// Its total steps over all legs.
    pub steps: u64,
    /// How its episode ended: `done`, `hit` or `stuck`.
    pub outcome: String,
    /// Its fitness.
    pub fitness: f64,
    /// Robot steps simulated in training until all 64 were reached (or in the whole run).
    pub training_steps: u64,
    /// Architecture bits of the best individual.
    pub best: String,
    /// One entry per generation (the evolution curve, Fig. 8).
    pub history: Vec<GenerationStats>,
}

impl SeedRun {
    /// Whether the best reached all 64 targets.
    pub fn solved(&self) -> bool {
        self.solved_at.is_some()
    }

    /// The best individual, a robot-sized PLA of as many rows as its bits make.
    pub fn best_pla(&self) -> Result<Pla, ControllerError> {
        Pla::robot_from_bit_string(&self.best)
    }
}

/// Runs `experiment` with `seed` in `task` (its world), and also in `also` (its `also`
/// worlds, in order), with leg reuse or without ([`Evolution::with_leg_reuse`]: the same
/// bits), calling `after` with each generation.
///
/// # Errors
///
/// As [`Evolution::new`]: `experiment.ga` out of its ranges.
pub fn evolve_seed(
    task: &Task,
    also: Vec<Task>,
    experiment: &Experiment,
    seed: u64,
    leg_reuse: bool,
    after: impl FnMut(&State),
) -> Result<SeedRun, FieldError> {
    let evolution = Evolution::new(task.clone(), experiment.ga, seed)?
        .also_in(also)
        .with_leg_reuse(leg_reuse);
    let evolution = with_training_noise(evolution, experiment);
    Ok(seed_run(experiment, seed, evolution.run(after)))
}

/// Runs `experiment` (one of [`curve_experiments`]) with `seed` in generated worlds for a
/// robot of `model`, with leg reuse or without, calling `after` with each generation; the
/// run's controller is its
/// champion, and its reaches, steps, outcome and fitness are the champion's in the
/// validation worlds (summed).
///
/// # Errors
///
/// As [`Evolution::in_drawn_worlds`]: `experiment.ga` or `experiment.generated` out of
/// their ranges.
pub fn evolve_generated(
    model: &ModelParams,
    experiment: &Experiment,
    seed: u64,
    leg_reuse: bool,
    after: impl FnMut(&State),
) -> Result<SeedRun, FieldError> {
    let train = experiment.generated.unwrap_or_default();
    let draws = Draws {
        recipe: Recipe::mixture(),
        count: train.worlds,
        every: train.redraw_every,
        replay: train.replay,
    };
    let evolution =
        Evolution::in_drawn_worlds(draws, *model, experiment.ga, seed)?.with_leg_reuse(leg_reuse);
    let evolution = with_training_noise(evolution, experiment);
    let mut state = evolution.run(after);
    if let Some(champion) = evolution.champion(&state) {
        state.best = champion;
    }
    Ok(SeedRun {
        solved_at: None,
        training_steps: state.history.last().map_or(0, |h| h.robot_steps),
        ..seed_run(experiment, seed, state)
    })
}

/// `evolution` with the training noise of `experiment`, if it has any.
fn with_training_noise(evolution: Evolution, experiment: &Experiment) -> Evolution {
    if experiment.noise > 0.0 {
        evolution.with_noise(NoiseParams::at_level(experiment.noise))
    } else {
        evolution
    }
}

/// A finished run's numbers.
fn seed_run(experiment: &Experiment, seed: u64, state: State) -> SeedRun {
    let (pla, scored, _) = &state.best;
    let eval = &scored.episode;
    let solved_at = state
        .history
        .iter()
        .find(|h| h.best_reaches as usize >= RESTARTS)
        .map(|h| h.generation);
    let training_steps = match solved_at {
        Some(g) => state.history[g as usize].robot_steps,
        None => {
            state
                .history
                .last()
                .expect("at least generation 0")
                .robot_steps
        }
    };
    SeedRun {
        experiment: experiment.name.clone(),
        seed,
        solved_at,
        generations: state.generation + 1,
        reaches: eval.reaches,
        steps: eval.steps,
        outcome: eval.outcome.as_str().into(),
        fitness: eval.fitness,
        training_steps,
        best: pla.to_bit_string(),
        history: state.history,
    }
}

/// The random-search baseline: fresh random individuals (the GA's initial distribution)
/// evaluated one after another until a budget of robot steps is spent or one reaches all 64.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomSearch {
    /// Built-in world searched in.
    pub world: String,
    /// The seed.
    pub seed: u64,
    /// The budget of robot steps.
    pub budget: u64,
    /// Individuals evaluated.
    pub evaluations: u64,
    /// Robot steps spent.
    pub steps: u64,
    /// Most reaches of any individual.
    pub best_reaches: u32,
    /// Best fitness of any individual (0 when none was evaluated; fitness is never below).
    pub best_fitness: f64,
    /// Robot steps spent when one first reached all 64, if one did.
    pub solved_after: Option<u64>,
}

/// Random search in `task` from `seed` on a budget of robot steps (the episode that crosses
/// the budget is finished): individual `i` comes from the stream (seed, 0, i,
/// [`ga::Purpose::Sample`]), as [`ga::sample`] draws it. Batches are evaluated in parallel and
/// read in order, so the result does not depend on the thread count.
///
/// # Errors
///
/// As [`ga::sample`]: `ga.rows` out of range, or `ga.init_or` not a probability.
pub fn random_search(
    task: &Task,
    ga: &GaParams,
    seed: u64,
    budget: u64,
) -> Result<RandomSearch, FieldError> {
    const BATCH: usize = 64;
    let mut search = RandomSearch {
        world: task.world().name.clone(),
        seed,
        budget,
        evaluations: 0,
        steps: 0,
        best_reaches: 0,
        best_fitness: 0.0,
        solved_after: None,
    };
    let mut next = 0usize;
    while search.steps < budget && search.solved_after.is_none() {
        let batch: Vec<_> = (next..next + BATCH)
            .into_par_iter()
            .map(|i| {
                let pla = ga::sample(seed, i, ga)?;
                Ok(task
                    .evaluate(&Controller::from_pla(&pla).expect("ga::sample draws robot-sized")))
            })
            .collect::<Result<_, FieldError>>()?;
        next += BATCH;
        for eval in batch {
            if search.steps >= budget {
                break;
            }
            search.evaluations += 1;
            search.steps += eval.steps;
            search.best_reaches = search.best_reaches.max(eval.reaches);
            search.best_fitness = search.best_fitness.max(eval.fitness);
            if eval.reaches as usize >= RESTARTS {
                search.solved_after = Some(search.steps);
                break;
            }
        }
    }
    Ok(search)
}

/// The spread of a sample: its size, extremes and quartiles (linear interpolation between
/// order statistics, as numpy's default).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Sample size.
    pub n: usize,
    /// Smallest value.
    pub min: f64,
    /// First quartile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile.
    pub q3: f64,
    /// Largest value.
    pub max: f64,
    /// Mean.
    pub mean: f64,
}

impl Spread {
    /// The spread of `values`; `None` when there are none.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Option<Spread> {
        let mut v: Vec<f64> = values.into_iter().collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let quantile = |q: f64| {
            let at = q * (v.len() - 1) as f64;
            let (lo, hi) = (at.floor() as usize, at.ceil() as usize);
            v[lo] + (v[hi] - v[lo]) * (at - lo as f64)
        };
        Some(Spread {
            n: v.len(),
            min: v[0],
            q1: quantile(0.25),
            median: quantile(0.5),
            q3: quantile(0.75),
            max: v[v.len() - 1],
            mean: v.iter().sum::<f64>() / v.len() as f64,
        })
    }
}

/// How the legs of a controller in one world relate to the input states it sensed in
/// training. Where it never was, its motions are whatever its rows happen to give there (the
/// paper, §7: "it is unlikely that the robot will ever experience most of them").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct StateUse {
    /// Input states its legs here sense that its legs in training never did.
    pub new_states: usize,
    /// Legs (of the 64, each driven on its own) that fail.
    pub failed: u32,
    /// Of those, the legs that sense at least one new state.
    pub failed_through_new: u32,
    /// Of the legs that reach, the ones that sense at least one new state.
    pub reached_through_new: u32,
}

/// The legs of a controller in one world ([`Task::leg_visits`]) beside `trained`, the states
/// it sensed in training.
pub fn state_use(legs: &[LegVisit], trained: &StateSet) -> StateUse {
    let mut used = StateUse {
        new_states: LegVisit::sensed(legs).count_outside(trained),
        failed: 0,
        failed_through_new: 0,
        reached_through_new: 0,
    };
    for leg in legs {
        let through_new = u32::from(leg.visited.count_outside(trained) > 0);
        if leg.reached {
            used.reached_through_new += through_new;
        } else {
            used.failed += 1;
            used.failed_through_new += through_new;
        }
    }
    used
}

/// `pla` with the input states it never sensed in training (`trained`) left free, then
/// minimized exactly (fewest rows, then fewest AND fuses): the compact disjunctive normal form
/// the paper credits with generalisation (§7). It computes what `pla` computes on every state
/// in `trained`, so it drives every training leg the same way.
pub fn minimized_beyond(pla: &Pla, trained: &StateSet) -> Result<Pla, MinimizeError> {
    let mut function = Function::from_pla(pla)?;
    function.set_dont_care_outside(trained);
    Ok(minimize::minimize(&function, &minimize::Options::default()).pla)
}

/// The mean of counts of targets reached, as a share of the 64, in percent (0 for none).
pub fn percent_of_targets(reached: impl IntoIterator<Item = f64>) -> f64 {
    Spread::of(reached).map_or(0.0, |s| target_percent(s.mean))
}

/// `count` of the 64 targets, in percent.
pub fn target_percent(count: f64) -> f64 {
    100.0 * count / RESTARTS as f64
}

/// The index of the median run of `runs` for the figures: among the solved ones the one with
/// the median generation of success, else the one with the median reaches (lower median; ties
/// to the smaller seed).
pub fn median_run(runs: &[SeedRun]) -> Option<usize> {
    let solved: Vec<usize> = (0..runs.len()).filter(|&i| runs[i].solved()).collect();
    let mut order: Vec<usize> = if solved.is_empty() {
        (0..runs.len()).collect()
    } else {
        solved
    };
    // the solved all have 64 reaches, the unsolved no generation of success
    order.sort_by_key(|&i| (runs[i].solved_at, runs[i].reaches, runs[i].seed));
    order.get(order.len().saturating_sub(1) / 2).copied()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_experiment_without_noise_is_written_as_before_noise_existed() {
        let exact = &experiments(500)[1];
        let json = serde_json::to_value(exact).unwrap();
        assert!(json.get("noise").is_none(), "{json}");
        let old: Experiment = serde_json::from_value(json).unwrap();
        assert_eq!(
            &old, exact,
            "a finished job of before is the same definition"
        );
        let noisy = noise_experiments(500, true);
        assert_eq!(noisy.len(), 2);
        for e in &noisy {
            assert_eq!(e.noise, TRAINING_NOISE);
            assert_eq!(serde_json::to_value(e).unwrap()["noise"], TRAINING_NOISE);
        }
        assert_eq!(noisy[0].world, exact.world);
        assert_eq!(noise_experiments(500, false).len(), 1);
    }

    #[test]
    fn training_noise_changes_the_run_and_runs_again_the_same() {
        let task = Task::builtin(ABLATION_WORLD);
        let ga = GaParams {
            generations: 3,
            population: 10,
            ..GaParams::default()
        };
        let exact = Experiment {
            ga,
            ..experiments(3)[1].clone()
        };
        let run = |e: &Experiment| evolve_seed(&task, Vec::new(), e, 7, true, |_| {}).unwrap();
        let base = run(&exact);
        let noisy = run(&Experiment {
            noise: TRAINING_NOISE,
            ..exact.clone()
        });
        assert_ne!(base.history, noisy.history);
        assert_eq!(noisy.generations, 3, "generations 0 to 2");
        assert_eq!(
            run(&Experiment {
                noise: TRAINING_NOISE,
                ..exact.clone()
            }),
            noisy
        );
        assert_eq!(run(&exact), base);
    }

    #[test]
    fn quartiles_interpolate_between_order_statistics() {
        let s = Spread::of([4.0, 1.0, 3.0, 2.0, 5.0]).unwrap();
        assert_eq!(
            (s.n, s.min, s.q1, s.median, s.q3, s.max),
            (5, 1.0, 2.0, 3.0, 4.0, 5.0)
        );
        let s = Spread::of([1.0, 2.0, 3.0, 4.0]).unwrap();
        assert_eq!((s.q1, s.median, s.q3, s.mean), (1.75, 2.5, 3.25, 2.5));
        assert_eq!(Spread::of([]), None);
    }

    fn run(seed: u64, solved_at: Option<u32>, reaches: u32) -> SeedRun {
        SeedRun {
            experiment: "t".into(),
            seed,
            solved_at,
            generations: 500,
            reaches,
            steps: 0,
            outcome: "hit".into(),
            fitness: 0.0,
            training_steps: 0,
            best: String::new(),
            history: Vec::new(),
        }
    }

    /// In its own training world a controller meets no new state; the counts add up.
    #[test]
    fn state_use_counts_legs_through_states_never_met() {
        use crate::sim::params::ModelParams;
        use crate::sim::world::World;
        let model = ModelParams::default();
        let task = |name| Task::new(World::builtin(name, &model).unwrap(), model);
        let (convex, complex) = (task("convex").unwrap(), task("complex").unwrap());
        let hand = Controller::from_pla(&crate::ehw::handcoded::pla()).unwrap();
        let trained = convex.states_sensed(&hand);
        let own = state_use(&convex.leg_visits(&hand), &trained);
        assert_eq!((own.new_states, own.failed_through_new), (0, 0));
        assert_eq!(own.reached_through_new, 0);
        let other = state_use(&complex.leg_visits(&hand), &trained);
        assert_eq!(
            RESTARTS as u32 - other.failed,
            complex.assess(&hand).legs,
            "failed legs"
        );
        assert!(other.failed_through_new <= other.failed);
        let mut both = trained.clone();
        both.add(&complex.states_sensed(&hand));
        assert_eq!(other.new_states, both.count() - trained.count());
        // minimized beyond the states met, the controller keeps its legs in training
        let min = Controller::from_pla(
            &minimized_beyond(&crate::ehw::handcoded::pla(), &trained).unwrap(),
        )
        .unwrap();
        assert_eq!(convex.assess(&min), convex.assess(&hand));
        // with nothing known, every leg senses a new state
        let none = state_use(&complex.leg_visits(&hand), &StateSet::default());
        assert_eq!(none.failed_through_new, none.failed);
        assert_eq!(none.reached_through_new, RESTARTS as u32 - none.failed);
    }

    #[test]
    fn the_median_run_is_the_lower_median() {
        let unsolved = [
            run(1, None, 4),
            run(2, None, 1),
            run(3, None, 3),
            run(4, None, 2),
        ];
        assert_eq!(
            median_run(&unsolved),
            Some(3),
            "reaches 1 2 3 4: the seed with 2"
        );
        let mixed = [
            run(1, Some(40), 64),
            run(2, None, 50),
            run(3, Some(10), 64),
            run(4, Some(20), 64),
        ];
        assert_eq!(
            median_run(&mixed),
            Some(3),
            "solved at 10 20 40: the seed at 20"
        );
        assert_eq!(median_run(&[]), None);
    }

    #[test]
    fn every_experiment_is_valid_and_named_once() {
        let all = experiments(500);
        for e in &all {
            e.ga.validate().unwrap();
            assert_eq!(all.iter().filter(|o| o.name == e.name).count(), 1);
        }
        assert_eq!(all[0].ga, GaParams::default());
    }
}
