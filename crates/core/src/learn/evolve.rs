//! The evolution loop of paper §4 and §6: a population of architecture-bit strings, each
//! evaluated in the task, bred by tournament selection, row-wise crossover and mutation, the
//! best kept by elitism, until the best reaches every target or the generation limit.
//! Selection compares a [`Scored`] individual's score: the paper's fitness, plus by default
//! the legs it completes on its own ([`Selection::LegCredit`]). Beyond the paper, an
//! evolution may also train in other worlds ([`Evolution::also_in`]): the legs its controller
//! completes there count too. And it may train in several worlds at once, each scored as the one
//! world is and summed ([`Evolution::in_worlds`]), or in worlds drawn by the generator and
//! drawn afresh every so many generations ([`Evolution::in_drawn_worlds`]). With training noise
//! ([`Evolution::with_noise`], Jakobi's remedy for the real world) every evaluation runs in
//! the exact simulator with noise ([`Noisy`]), drawn afresh for each generation.
//!
//! Evaluation runs in parallel (rayon, on whatever pool the caller installs); every random draw
//! comes from a stream keyed by (seed, generation, individual, purpose), so a run is
//! bit-identical on any number of threads. A [`State`] is everything a run needs to continue:
//! [`State::checkpoint`] and [`Evolution::resume`] carry it through a file.

use std::sync::Arc;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::ehw::pla::Pla;
use crate::error::FieldError;
use crate::learn::ga::{self, Purpose, best_index};
use crate::learn::params::{GaParams, Selection};
use crate::learn::replay::Replay;
use crate::rng;
use crate::sim::memo::{ReuseCounter, ReuseStats};
use crate::sim::noisy::{NoiseParams, Noisy};
use crate::sim::params::ModelParams;
use crate::sim::simulator::Simulator;
use crate::sim::task::{Controller, Evaluation, Outcome, Task};
use crate::sim::world::RESTARTS;

mod draws;
pub use draws::{Draws, VALIDATION_WORLDS};
use draws::{draw, validation_worlds};

/// One line of `generations.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GenerationStats {
    /// Generation number, 0 for the initial population.
    pub generation: u32,
    /// Fitness (the paper's) of the generation's best individual, the one of highest score.
    pub best_fitness: f64,
    /// Reaches of the generation's best individual.
    pub best_reaches: u32,
    /// Total steps of the generation's best individual.
    pub best_steps: u64,
    /// Mean fitness (the paper's) of the generation.
    pub mean_fitness: f64,
    /// Episodes simulated so far (elites are not simulated again).
    pub evaluations: u64,
    /// Robot steps of those episodes so far (the steps of a leg taken from the memo count
    /// as if driven, so that the count is the same with leg reuse and without).
    pub robot_steps: u64,
}

impl GenerationStats {
    /// The header of `generations.csv`.
    pub const CSV_HEADER: &'static str =
        "generation,best_fitness,best_reaches,best_steps,mean_fitness,evaluations,robot_steps";

    /// The line of `generations.csv` (no newline). Fitness is printed exactly (shortest
    /// round-trip form).
    pub fn csv_line(&self) -> String {
        format!(
            "{},{},{},{},{},{},{}",
            self.generation,
            self.best_fitness,
            self.best_reaches,
            self.best_steps,
            self.mean_fitness,
            self.evaluations,
            self.robot_steps
        )
    }
}

/// What the GA knows of one individual: its episode, and the score it is selected on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scored {
    /// The paper's episode (its `fitness` is the paper's Φ plus the reaches).
    pub episode: Evaluation,
    /// With [`Selection::LegCredit`], the legs completed when each is driven on its own.
    pub legs: Option<u32>,
    /// Robot steps of the legs that score it (driven, or taken from the memo).
    pub steps: u64,
    /// What selection and elitism compare: the episode's fitness, plus `legs`.
    pub score: f64,
}

impl Selection {
    /// Scores `controller` in `task`: the episode alone, or with every leg after its first
    /// failure driven too.
    pub fn score<S: Simulator + Sync>(self, task: &Task<S>, controller: &Controller) -> Scored {
        match self {
            Selection::Paper => {
                let episode = task.evaluate(controller);
                Scored {
                    episode,
                    legs: None,
                    steps: episode.steps,
                    score: episode.fitness,
                }
            }
            Selection::LegCredit => {
                let a = task.assess(controller);
                Scored {
                    episode: a.episode,
                    legs: Some(a.legs),
                    steps: a.steps,
                    score: a.episode.fitness + f64::from(a.legs),
                }
            }
        }
    }
}

impl Scored {
    /// Several worlds' scores as one: the episodes' reaches, steps, last-leg steps and
    /// fitness summed, their distances averaged, the outcome `done` only when every world's
    /// is (else the first other one); legs, steps and score summed.
    fn summed(worlds: &[Scored]) -> Scored {
        let n = worlds.len() as f64;
        let episode = Evaluation {
            reaches: worlds.iter().map(|w| w.episode.reaches).sum(),
            steps: worlds.iter().map(|w| w.episode.steps).sum(),
            leg_steps: worlds.iter().map(|w| w.episode.leg_steps).sum(),
            distance: worlds.iter().map(|w| w.episode.distance).sum::<f64>() / n,
            outcome: worlds
                .iter()
                .map(|w| w.episode.outcome)
                .find(|o| *o != Outcome::Done)
                .unwrap_or(Outcome::Done),
            fitness: worlds.iter().map(|w| w.episode.fitness).sum(),
        };
        Scored {
            episode,
            legs: worlds.iter().map(|w| w.legs).sum(),
            steps: worlds.iter().map(|w| w.steps).sum(),
            score: worlds.iter().map(|w| w.score).sum(),
        }
    }
}

/// Where an evolution trains.
#[derive(Debug, Clone)]
enum Training {
    /// The paper: one world, the evolution's task (and the legs of `also`).
    One,
    /// Several worlds, each scored as one world is, summed.
    Several(Arc<[Task]>),
    /// Worlds drawn by the generator.
    Drawn(Draws),
}

/// An evolution: the task, the GA parameters and the seed.
///
/// # Example
///
/// ```
/// use gatebot_core::prelude::*;
///
/// let model = ModelParams::default();
/// let task = Task::new(World::builtin("convex", &model).unwrap(), model).unwrap();
/// let ga = GaParams { population: 10, generations: 3, ..GaParams::default() };
/// let evolution = Evolution::new(task, ga, 7).unwrap();
/// let mut generations = Vec::new();
/// let last = evolution.run(|state| generations.push(state.generation));
/// assert_eq!(generations, [0, 1, 2]);
/// assert_eq!(last.generations_csv().lines().count(), 1 + 3); // the header, a line each
/// let (best, _scored, _generation) = &last.best;
///
/// // step by step, the same bits
/// let first = evolution.initial();
/// let second = evolution.next(&first);
/// assert!(!evolution.is_finished(&second));
/// assert_eq!(evolution.next(&second).best.0, *best);
/// ```
#[derive(Debug, Clone)]
pub struct Evolution {
    task: Task,
    /// Other worlds whose legs also count in the score (none in the paper).
    also: Vec<Task>,
    training: Training,
    /// In drawn worlds, the worlds that choose between the best of each draw.
    validation: Arc<[Task]>,
    /// Training noise, when every evaluation is noisy (none in the paper).
    noise: Option<NoiseParams>,
    /// Whether the tasks keep a memo of their legs ([`Task::with_leg_reuse`]; on by default).
    leg_reuse: bool,
    /// Where the memos count what they save.
    reuse: ReuseCounter,
    ga: GaParams,
    seed: u64,
}

/// A generation, evaluated, and the run's history so far.
#[derive(Debug, Clone)]
pub struct State {
    /// The generation number of `population`.
    pub generation: u32,
    /// The individuals.
    pub population: Vec<Pla>,
    /// Their scores, in the same order.
    pub evaluations: Vec<Scored>,
    /// One entry per generation so far.
    pub history: Vec<GenerationStats>,
    /// The best individual found so far (by score), its score and generation; in drawn
    /// worlds, since the last draw (scores in other worlds do not compare).
    pub best: (Pla, Scored, u32),
    /// The worlds this generation was scored in: the task alone in the paper's evolution.
    pub sample: Arc<[Task]>,
    /// In drawn worlds, the best of the draws that ended so far as the validation worlds
    /// score them ([`Evolution::champion`]): its bits, score there and generation.
    pub champion: Option<(Pla, Scored, u32)>,
    /// With replay, the worlds kept to replay and the current draw's, by training index.
    pub replay: Option<Replay>,
}

/// A [`State`] as plain data, for a checkpoint file. Evaluations are not stored: they are
/// recomputed on resume, which is exact because evaluation is deterministic.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint {
    /// The seed of the run.
    pub seed: u64,
    /// The generation of `population`.
    pub generation: u32,
    /// Architecture bits of each individual.
    pub population: Vec<String>,
    /// One entry per generation so far.
    pub history: Vec<GenerationStats>,
    /// Architecture bits of the best individual so far.
    pub best: String,
    /// Generation in which it was found.
    pub best_generation: u32,
    /// In drawn worlds, the architecture bits and generation of the champion so far.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub champion: Option<(String, u32)>,
    /// With replay, the worlds kept to replay and the current draw's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replay: Option<Replay>,
}

impl Evolution {
    /// An evolution of `task` with `ga` from `seed`.
    ///
    /// # Errors
    ///
    /// A [`FieldError`] naming the first field of `ga` out of its range (`ga.population`,
    /// `ga.tournament`, …), as [`GaParams::validate`] finds it.
    pub fn new(task: Task, ga: GaParams, seed: u64) -> Result<Self, FieldError> {
        ga.validate()?;
        let reuse = ReuseCounter::default();
        Ok(Self {
            task: task.with_leg_reuse(&reuse),
            also: Vec::new(),
            training: Training::One,
            validation: Arc::from(Vec::new()),
            noise: None,
            leg_reuse: true,
            reuse,
            ga,
            seed,
        })
    }

    /// An evolution in several worlds at once (beyond the paper): each individual is scored
    /// in every world as [`Evolution::new`] scores it in one, and the scores are summed; what
    /// is reported is summed too (reaches of `64 × worlds`). The first world is the task.
    ///
    /// # Errors
    ///
    /// A [`FieldError`] naming `worlds` when `tasks` is empty; else [`Evolution::new`]'s.
    pub fn in_worlds(tasks: Vec<Task>, ga: GaParams, seed: u64) -> Result<Self, FieldError> {
        let Some(first) = tasks.first().cloned() else {
            return Err(FieldError::new("worlds", "at least one world is needed"));
        };
        let evolution = Self::new(first, ga, seed)?;
        Ok(Self {
            training: Training::Several(tasks.into()),
            ..evolution
        }
        .with_leg_reuse(true))
    }

    /// An evolution in worlds drawn by the generator (beyond the paper), scored as
    /// [`Evolution::in_worlds`] scores its worlds. World `j` of draw `d` comes from the
    /// generator's seed [`crate::sim::worldgen::training_seed`]`(seed, d · 4 · count + j)`,
    /// taking the first `count` of `j = 0, 1, …` that the recipe can make (with replay, a
    /// share of each later draw is taken again from earlier draws). The task is the first
    /// world of the first draw.
    ///
    /// # Errors
    ///
    /// A [`FieldError`] naming, in this order: `train.worlds` when `draws.count` is not in
    /// 1..=10000; `train.replay` when `draws.replay` is not in 0..=1; `recipe` when the recipe
    /// does not validate or the generator cannot make a single world of it; else
    /// [`Evolution::new`]'s.
    pub fn in_drawn_worlds(
        draws: Draws,
        model: ModelParams,
        ga: GaParams,
        seed: u64,
    ) -> Result<Self, FieldError> {
        if !(1..=10_000).contains(&draws.count) {
            return Err(FieldError::new("train.worlds", "must be in 1..=10000"));
        }
        if !(0.0..=1.0).contains(&draws.replay) {
            return Err(FieldError::new("train.replay", "must be a share in 0..=1"));
        }
        draws
            .recipe
            .validate()
            .map_err(|e| FieldError::new("recipe", e.to_string()))?;
        let first = draw(&draws, &model, seed, 0, draws.count);
        let Some((_, task)) = first.first().cloned() else {
            return Err(FieldError::new(
                "recipe",
                "the generator cannot make a single world of it",
            ));
        };
        let validation = validation_worlds(&draws, &model, seed).into();
        Ok(Self {
            training: Training::Drawn(draws),
            validation,
            ..Self::new(task, ga, seed)?
        }
        .with_leg_reuse(true))
    }

    /// The same evolution, training also in `worlds`: to its score each individual adds the
    /// legs it completes there, each of the 64 driven on its own (beyond the paper, which
    /// trains in one world). What is reported (the episode, its fitness, its reaches) is still
    /// that of the main task.
    pub fn also_in(self, worlds: Vec<Task>) -> Self {
        let also = worlds.into_iter().map(|t| self.prepared(t)).collect();
        Self { also, ..self }
    }

    /// The same evolution with leg reuse on (the default) or off: with it, every task keeps a
    /// memo of the legs driven in it ([`Task::with_leg_reuse`]), so that a leg whose
    /// controller chooses the motions of one driven before in every state that leg sensed is
    /// not simulated again. The results are the same bits either way; only the time differs.
    pub fn with_leg_reuse(self, on: bool) -> Self {
        let evolution = Self {
            leg_reuse: on,
            ..self
        };
        let tasks = |tasks: &[Task]| -> Arc<[Task]> {
            tasks
                .iter()
                .map(|t| evolution.prepared(t.clone()))
                .collect()
        };
        let training = match &evolution.training {
            Training::Several(t) => Training::Several(tasks(t)),
            other => other.clone(),
        };
        Self {
            task: evolution.prepared(evolution.task.clone()),
            also: evolution
                .also
                .iter()
                .map(|t| evolution.prepared(t.clone()))
                .collect(),
            validation: tasks(&evolution.validation),
            training,
            ..evolution
        }
    }

    /// `task` with a fresh memo of its legs when this evolution reuses legs, else without.
    fn prepared(&self, task: Task) -> Task {
        if self.leg_reuse {
            task.with_leg_reuse(&self.reuse)
        } else {
            task.without_leg_reuse()
        }
    }

    /// What leg reuse has saved in this evolution so far, over every generation run by it
    /// and its clones (nothing without leg reuse, or with training noise, whose draws are
    /// each individual's own).
    pub fn reuse_stats(&self) -> ReuseStats {
        self.reuse.stats()
    }

    /// The same evolution with training noise: every individual of generation `g` is scored
    /// in each world with `noise` drawn from (seed, `g`, its bits), the elite too, so that no
    /// score is kept from luck; the champion of drawn worlds is still chosen without noise.
    pub fn with_noise(self, noise: NoiseParams) -> Self {
        Self {
            noise: Some(noise),
            ..self
        }
    }

    /// The task.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// The GA parameters.
    pub fn params(&self) -> &GaParams {
        &self.ga
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The draw that generation `generation` is scored in (always 0 but in drawn worlds).
    pub fn draw_of(&self, generation: u32) -> u32 {
        match &self.training {
            Training::Drawn(d) if d.every > 0 => generation / d.every,
            _ => 0,
        }
    }

    /// In drawn worlds, the controller to keep after `state`: of the best of every draw so far
    /// (the draw of `state` included), the one that scores highest in the validation worlds,
    /// a fixed set drawn once (the first of equals). The best of one draw is chosen by the
    /// worlds of that draw alone; the validation worlds make the last choice fair between
    /// draws. `None` in other evolutions: there `state.best` is the one to keep.
    pub fn champion(&self, state: &State) -> Option<(Pla, Scored, u32)> {
        let Training::Drawn(_) = self.training else {
            return None;
        };
        let (pla, _, generation) = &state.best;
        let candidate = (pla.clone(), self.validate(pla), *generation);
        match &state.champion {
            Some(c) if c.1.score >= candidate.1.score => Some(c.clone()),
            _ => Some(candidate),
        }
    }

    /// The score of `pla` in the validation worlds (drawn worlds only; empty otherwise).
    fn validate(&self, pla: &Pla) -> Scored {
        self.evaluate_in(pla, &self.validation, None)
    }

    /// In drawn worlds, the validation worlds that choose the champion; else none.
    pub fn validation(&self) -> Arc<[Task]> {
        self.validation.clone()
    }

    /// Generation 0: random individuals, evaluated.
    pub fn initial(&self) -> State {
        // every constructor validates `self.ga`, and the field is private
        let population = ga::initial_population(&self.ga, self.seed);
        let (sample, replay) = self.first_sample();
        let evaluations = self.evaluate_all(&population, &sample, 0);
        let fresh = vec![true; population.len()];
        State {
            replay,
            ..State::first(population, evaluations, &fresh, sample)
        }
    }

    /// Whether the run stops after `state`: the last generation is done, or the best reached
    /// every target (unless `stop_when_solved` is off; never in drawn worlds, nor with
    /// training noise).
    pub fn is_finished(&self, state: &State) -> bool {
        // in drawn worlds one draw solved is not the end: fresh worlds come; with noise, one
        // noisy episode solved may be luck
        let endless = matches!(self.training, Training::Drawn(_)) || self.noise.is_some();
        let solved =
            !endless && state.best.1.episode.reaches as usize >= RESTARTS * state.sample.len();
        (solved && self.ga.stop_when_solved) || state.generation + 1 >= self.ga.generations
    }

    /// The next generation: the elite carried over unchanged (and not simulated again, unless
    /// new worlds were drawn), the rest bred from `state` and evaluated.
    pub fn next(&self, state: &State) -> State {
        let generation = state.generation + 1;
        let (sample, replay) = self.sample_after(state);
        let redrawn = !Arc::ptr_eq(&sample, &state.sample);
        let rescore = redrawn || self.noise.is_some();
        let scores = scores_of(&state.evaluations);
        let elite = self.ga.elitism.then(|| best_index(&scores));
        let first = usize::from(elite.is_some());
        let bred = ga::bred(
            &state.population,
            &scores,
            &self.ga,
            self.seed,
            generation,
            first,
        );
        let bred_evaluations = self.evaluate_all(&bred, &sample, generation);
        let mut population = Vec::with_capacity(self.ga.population);
        let mut evaluations = Vec::with_capacity(self.ga.population);
        let mut fresh = Vec::with_capacity(self.ga.population);
        if let Some(e) = elite {
            let elite = state.population[e].clone();
            evaluations.push(if rescore {
                self.evaluate_one(&elite, &sample, generation)
            } else {
                state.evaluations[e]
            });
            population.push(elite);
            fresh.push(rescore);
        }
        population.extend(bred);
        evaluations.extend(bred_evaluations);
        fresh.resize(population.len(), true);
        let champion = if redrawn {
            self.champion(state)
        } else {
            state.champion.clone()
        };
        let next = state.successor(
            generation,
            population,
            evaluations,
            &fresh,
            sample,
            rescore,
            champion,
        );
        State { replay, ..next }
    }

    /// Runs from `state` until [`Evolution::is_finished`], calling `after` with each new state.
    pub fn run_from(&self, mut state: State, mut after: impl FnMut(&State)) -> State {
        while !self.is_finished(&state) {
            state = self.next(&state);
            after(&state);
        }
        state
    }

    /// A whole run from generation 0, calling `after` with every state including the first.
    pub fn run(&self, mut after: impl FnMut(&State)) -> State {
        let state = self.initial();
        after(&state);
        self.run_from(state, after)
    }

    /// The state saved in `checkpoint`, with its evaluations recomputed. The checkpoint must
    /// fit this evolution: its seed, population size, row count and history.
    ///
    /// # Errors
    ///
    /// A [`FieldError`] naming the first field that does not fit: `seed` (not the
    /// run's), `population` (not `ga.population` individuals), `generation` (not below
    /// `ga.generations`), `history` (not generations 0..=`generation` in order),
    /// `best_generation` (later than `generation`), `population[i]` (bits that do not decode
    /// as a robot-sized PLA of `ga.rows` rows), `replay` (given to a run that replays no
    /// worlds, or missing from one that does), `replay.current` (worlds the recipe does not
    /// make), `best` or `champion` (bits that do not decode).
    pub fn resume(&self, checkpoint: &Checkpoint) -> Result<State, FieldError> {
        if checkpoint.seed != self.seed {
            return Err(FieldError::new(
                "seed",
                format!("is {}, the run's is {}", checkpoint.seed, self.seed),
            ));
        }
        if checkpoint.population.len() != self.ga.population {
            return Err(FieldError::new(
                "population",
                format!(
                    "holds {} individuals, the run has {}",
                    checkpoint.population.len(),
                    self.ga.population
                ),
            ));
        }
        if checkpoint.generation >= self.ga.generations {
            return Err(FieldError::new(
                "generation",
                format!(
                    "{} is beyond the run's {} generations",
                    checkpoint.generation, self.ga.generations
                ),
            ));
        }
        let numbered = checkpoint
            .history
            .iter()
            .enumerate()
            .all(|(g, h)| h.generation as usize == g);
        if checkpoint.history.len() != checkpoint.generation as usize + 1 || !numbered {
            return Err(FieldError::new(
                "history",
                format!(
                    "must hold generations 0..={} in order",
                    checkpoint.generation
                ),
            ));
        }
        if checkpoint.best_generation > checkpoint.generation {
            return Err(FieldError::new(
                "best_generation",
                "is later than the checkpoint's generation",
            ));
        }
        let decode = |field: &str, bits: &str| {
            Pla::from_bit_string(self.ga.rows, Pla::ROBOT_INPUTS, Pla::ROBOT_OUTPUTS, bits)
                .map_err(|e| FieldError::new(field, e.to_string()))
        };
        let population = checkpoint
            .population
            .iter()
            .enumerate()
            .map(|(i, b)| decode(&format!("population[{i}]"), b))
            .collect::<Result<Vec<_>, _>>()?;
        let (sample, replay) = match (self.replays(), &checkpoint.replay) {
            (None, None) => (
                self.worlds_of_draw(self.draw_of(checkpoint.generation)),
                None,
            ),
            (Some(draws), Some(replay)) => {
                let sample = self
                    .worlds_at(draws, &replay.current)
                    .filter(|s| s.len() == replay.current.len() && !s.is_empty())
                    .ok_or_else(|| {
                        FieldError::new("replay.current", "names worlds the recipe does not make")
                    })?;
                (sample, Some(replay.clone()))
            }
            (Some(_), None) => {
                return Err(FieldError::new(
                    "replay",
                    "is missing: the run replays worlds",
                ));
            }
            (None, Some(_)) => {
                return Err(FieldError::new(
                    "replay",
                    "is given: the run replays no worlds",
                ));
            }
        };
        let evaluations = self.evaluate_all(&population, &sample, checkpoint.generation);
        let best = decode("best", &checkpoint.best)?;
        let best_eval = self.evaluate_one(&best, &sample, checkpoint.best_generation);
        let champion = match &checkpoint.champion {
            Some((bits, generation)) => {
                let pla = decode("champion", bits)?;
                let scored = self.validate(&pla);
                Some((pla, scored, *generation))
            }
            None => None,
        };
        Ok(State {
            generation: checkpoint.generation,
            population,
            evaluations,
            history: checkpoint.history.clone(),
            best: (best, best_eval, checkpoint.best_generation),
            sample,
            champion,
            replay,
        })
    }

    /// The score of `pla` in the worlds of `sample` in generation `generation` (which keys
    /// its training noise, if any).
    fn evaluate_one(&self, pla: &Pla, sample: &[Task], generation: u32) -> Scored {
        let noise = self
            .noise
            .map(|noise| (noise, noise_seed(self.seed, generation, pla)));
        self.evaluate_in(pla, sample, noise)
    }

    /// The score of `pla` in the worlds of `sample`, with `noise` from its seed or without.
    fn evaluate_in(&self, pla: &Pla, sample: &[Task], noise: Option<(NoiseParams, u64)>) -> Scored {
        let controller = Controller::from_pla(pla).expect("individuals are robot-sized");
        let selection = self.ga.selection;
        // world k of the evaluation gets noise seed `seed + k`
        let noisy = |task: &Task, k: usize| {
            noise.map(|(params, seed)| Noisy::task(task, params, seed.wrapping_add(k as u64)))
        };
        let score = |task: &Task, k: usize| match noisy(task, k) {
            None => selection.score(task, &controller),
            Some(noisy) => selection.score(&noisy, &controller),
        };
        if let Training::One = self.training {
            let mut scored = score(&self.task, 0);
            for (k, task) in self.also.iter().enumerate() {
                let legs = match noisy(task, k + 1) {
                    None => task.assess(&controller),
                    Some(noisy) => noisy.assess(&controller),
                };
                scored.score += f64::from(legs.legs);
                scored.steps += legs.steps;
            }
            return scored;
        }
        let worlds: Vec<Scored> = sample
            .iter()
            .enumerate()
            .map(|(k, task)| score(task, k))
            .collect();
        Scored::summed(&worlds)
    }

    /// Evaluates generation `generation` in parallel, keeping order.
    fn evaluate_all(&self, population: &[Pla], sample: &[Task], generation: u32) -> Vec<Scored> {
        population
            .par_iter()
            .map(|p| self.evaluate_one(p, sample, generation))
            .collect()
    }
}

/// The seed of the training noise of `pla` in generation `generation` of a run of `seed`: from
/// the individual's bits, not its place, so that the same individual meets the same noise
/// when a resumed run scores it again.
fn noise_seed(seed: u64, generation: u32, pla: &Pla) -> u64 {
    let mut rng = ga::stream(seed, generation, 0, Purpose::Noise);
    let draw = rand::Rng::next_u64(&mut rng);
    rng::fnv1a(draw, pla.to_bit_string().bytes())
}

impl State {
    fn first(
        population: Vec<Pla>,
        evaluations: Vec<Scored>,
        fresh: &[bool],
        sample: Arc<[Task]>,
    ) -> Self {
        let b = best_index(&scores_of(&evaluations));
        let best = (population[b].clone(), evaluations[b], 0);
        let mut state = Self {
            generation: 0,
            population,
            evaluations,
            history: Vec::new(),
            best,
            sample,
            champion: None,
            replay: None,
        };
        state.record(fresh);
        state
    }

    /// The state after this one: generation `generation` scored in `sample`, `rescored` when
    /// its scores do not compare with earlier ones (new worlds, or training noise).
    #[allow(clippy::too_many_arguments)]
    fn successor(
        &self,
        generation: u32,
        population: Vec<Pla>,
        evaluations: Vec<Scored>,
        fresh: &[bool],
        sample: Arc<[Task]>,
        rescored: bool,
        champion: Option<(Pla, Scored, u32)>,
    ) -> Self {
        let b = best_index(&scores_of(&evaluations));
        // scores in other worlds or with other noise do not compare with the best's: the
        // best is then this generation's
        let best = if rescored || evaluations[b].score > self.best.1.score {
            (population[b].clone(), evaluations[b], generation)
        } else {
            self.best.clone()
        };
        let mut state = Self {
            generation,
            population,
            evaluations,
            history: self.history.clone(),
            best,
            sample,
            champion,
            replay: None,
        };
        state.record(fresh);
        state
    }

    /// Appends this generation's statistics; `fresh` marks the individuals simulated now.
    fn record(&mut self, fresh: &[bool]) {
        let b = best_index(&scores_of(&self.evaluations));
        let fitness: Vec<f64> = self.evaluations.iter().map(|e| e.episode.fitness).collect();
        let best = &self.evaluations[b].episode;
        let (prev_evals, prev_steps) = self
            .history
            .last()
            .map_or((0, 0), |h| (h.evaluations, h.robot_steps));
        let simulated = self.evaluations.iter().zip(fresh).filter(|(_, f)| **f);
        let (evals, steps) = simulated.fold((0u64, 0u64), |(n, s), (e, _)| (n + 1, s + e.steps));
        self.history.push(GenerationStats {
            generation: self.generation,
            best_fitness: fitness[b],
            best_reaches: best.reaches,
            best_steps: best.steps,
            mean_fitness: fitness.iter().sum::<f64>() / fitness.len() as f64,
            evaluations: prev_evals + evals,
            robot_steps: prev_steps + steps,
        });
    }

    /// The state as plain data for a checkpoint file.
    pub fn checkpoint(&self, seed: u64) -> Checkpoint {
        Checkpoint {
            seed,
            generation: self.generation,
            population: self.population.iter().map(Pla::to_bit_string).collect(),
            history: self.history.clone(),
            best: self.best.0.to_bit_string(),
            best_generation: self.best.2,
            champion: self
                .champion
                .as_ref()
                .map(|(pla, _, generation)| (pla.to_bit_string(), *generation)),
            replay: self.replay.clone(),
        }
    }

    /// The whole `generations.csv`: header and one line per generation.
    pub fn generations_csv(&self) -> String {
        let mut s = String::from(GenerationStats::CSV_HEADER);
        s.push('\n');
        for h in &self.history {
            s.push_str(&h.csv_line());
            s.push('\n');
        }
        s
    }
}

fn scores_of(evaluations: &[Scored]) -> Vec<f64> {
    evaluations.iter().map(|e| e.score).collect()
}
