//! Training in drawn worlds (beyond the paper): which generated worlds each generation of an
//! [`Evolution`] is scored in. World `j` of draw `d` comes from the generator's seed
//! [`worldgen::training_seed`]`(seed, d · 4 · count + j)`; with replay, a share of each later
//! draw is taken again from the worlds the run's champions failed ([`crate::learn::replay`]).
//! The validation worlds, which choose between the draws' best, come from the end of the
//! run's training range.

use std::sync::Arc;

use rayon::prelude::*;

use super::{Evolution, Scored, State, Training};
use crate::learn::ga::{self, Purpose};
use crate::learn::replay::Replay;
use crate::sim::params::ModelParams;
use crate::sim::task::{Controller, Task};
use crate::sim::world::RESTARTS;
use crate::sim::worldgen::{self, Recipe};

/// Worlds drawn by the generator to train in (beyond the paper): `count` of them at a time,
/// drawn afresh every `every` generations (never, for 0), each generation scored in the
/// worlds of its draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Draws {
    /// How the worlds are drawn.
    pub recipe: Recipe,
    /// Worlds per draw.
    pub count: u32,
    /// Generations between two draws; 0 keeps the first draw for the whole run.
    pub every: u32,
    /// The share of each later draw's worlds replayed from the worlds the run failed
    /// ([`crate::learn::replay`]); 0, the default, draws every world afresh.
    pub replay: f64,
}

impl Evolution {
    /// The worlds of draw `d` (see [`Evolution::draw_of`]): the task alone, the several
    /// worlds, or the generator's.
    pub fn worlds_of_draw(&self, d: u32) -> Arc<[Task]> {
        match &self.training {
            Training::One => Arc::from(vec![self.task.clone()]),
            Training::Several(tasks) => tasks.clone(),
            Training::Drawn(draws) => draw(draws, self.task.model(), self.seed, d, draws.count)
                .into_iter()
                .map(|(_, t)| self.prepared(t))
                .collect(),
        }
    }

    /// The drawn worlds' replay share: above 0 only in drawn worlds with replay.
    pub(super) fn replays(&self) -> Option<&Draws> {
        match &self.training {
            Training::Drawn(draws) if draws.replay > 0.0 => Some(draws),
            _ => None,
        }
    }

    /// The worlds of the training indices `indices`, in their order, ready to score; `None`
    /// where the recipe makes no world.
    pub(super) fn worlds_at(&self, draws: &Draws, indices: &[u64]) -> Option<Arc<[Task]>> {
        indices
            .par_iter()
            .map(|&i| world_at(&draws.recipe, self.task.model(), self.seed, i))
            .collect::<Option<Vec<Task>>>()
            .map(|tasks| tasks.into_iter().map(|t| self.prepared(t)).collect())
    }

    /// The worlds of generation 0, and with replay the buffer (empty) and their indices.
    pub(super) fn first_sample(&self) -> (Arc<[Task]>, Option<Replay>) {
        let Some(draws) = self.replays() else {
            return (self.worlds_of_draw(0), None);
        };
        let worlds = draw(draws, self.task.model(), self.seed, 0, draws.count);
        let replay = Replay {
            levels: Vec::new(),
            current: worlds.iter().map(|(i, _)| *i).collect(),
        };
        let sample = worlds.into_iter().map(|(_, t)| self.prepared(t)).collect();
        (sample, Some(replay))
    }

    /// The worlds of the generation after `state`, and its replay: `state`'s own unless a new
    /// draw is due.
    pub(super) fn sample_after(&self, state: &State) -> (Arc<[Task]>, Option<Replay>) {
        let d = self.draw_of(state.generation + 1);
        if d == self.draw_of(state.generation) {
            return (state.sample.clone(), state.replay.clone());
        }
        match (self.replays(), &state.replay) {
            (Some(draws), Some(replay)) => self.replayed_draw(draws, state, replay, d),
            _ => (self.worlds_of_draw(d), None),
        }
    }

    /// Draw `d` with replay: the worlds of the draw that ends scored by its best and kept in
    /// the buffer, then the draw's share of replayed worlds picked from it (a stream keyed by
    /// the draw), the rest drawn afresh.
    fn replayed_draw(
        &self,
        draws: &Draws,
        state: &State,
        replay: &Replay,
        d: u32,
    ) -> (Arc<[Task]>, Option<Replay>) {
        let controller = Controller::from_pla(&state.best.0).expect("individuals are robot-sized");
        let failures: Vec<(u64, f64)> = state
            .sample
            .par_iter()
            .zip(replay.current.par_iter())
            .map(|(task, &i)| (i, failure(self.ga.selection.score(task, &controller))))
            .collect();
        let levels = replay.scored(&failures, self.draw_of(state.generation));
        let wanted = (draws.replay * f64::from(draws.count)).round() as usize;
        let mut rng = ga::stream(self.seed, d, 0, Purpose::Replay);
        let (model, seed) = (self.task.model(), self.seed);
        let mut worlds: Vec<(u64, Task)> = Replay::pick(&levels, wanted, d, &mut rng)
            .into_iter()
            .filter_map(|i| world_at(&draws.recipe, model, seed, i).map(|t| (i, t)))
            .collect();
        let fresh = draws.count - worlds.len() as u32;
        worlds.extend(draw(draws, model, seed, d, fresh));
        let current = worlds.iter().map(|(i, _)| *i).collect();
        let sample = worlds.into_iter().map(|(_, t)| self.prepared(t)).collect();
        (sample, Some(Replay { levels, current }))
    }
}

/// Validation worlds of a run in drawn worlds.
pub const VALIDATION_WORLDS: u32 = 32;

/// The validation worlds of a run of `seed`: the first [`VALIDATION_WORLDS`] the recipe can
/// make from the last indices of the run's training seeds ([`worldgen::training_seed`]`(seed,
/// 2^20 − 128 + j)`), which no draw reaches before its 2^20 / (4 · count)-th.
pub(super) fn validation_worlds(draws: &Draws, model: &ModelParams, seed: u64) -> Vec<Task> {
    let base = (1 << 20) - 4 * u64::from(VALIDATION_WORLDS);
    let worlds = worlds_from(&draws.recipe, model, seed, base, VALIDATION_WORLDS);
    worlds.into_iter().map(|(_, task)| task).collect()
}

/// The worlds of draw `d` of `draws` for a run of `seed` (see [`Evolution::in_drawn_worlds`]),
/// each with its training index; the first `count` of them when some are replayed.
pub(super) fn draw(
    draws: &Draws,
    model: &ModelParams,
    seed: u64,
    d: u32,
    count: u32,
) -> Vec<(u64, Task)> {
    let base = u64::from(d) * 4 * u64::from(draws.count);
    worlds_from(&draws.recipe, model, seed, base, count)
}

/// The world of training index `index` of a run of `seed`, if the recipe makes one there.
fn world_at(recipe: &Recipe, model: &ModelParams, seed: u64, index: u64) -> Option<Task> {
    let world = worldgen::generate(recipe, worldgen::training_seed(seed, index), model).ok()?;
    Task::new(world, *model).ok()
}

/// The share of the 64 legs and of the 64 targets of the episode that `scored` did not
/// complete, 0 to 1 (the legs are the episode's reaches under the paper's selection).
fn failure(scored: Scored) -> f64 {
    let legs = scored.legs.unwrap_or(scored.episode.reaches);
    1.0 - f64::from(legs + scored.episode.reaches) / (2 * RESTARTS) as f64
}

/// The first `count` worlds the recipe makes from training indices `base + j`, `j` below
/// `4 · count`, each with its index; made in parallel, in order.
fn worlds_from(
    recipe: &Recipe,
    model: &ModelParams,
    seed: u64,
    base: u64,
    count: u32,
) -> Vec<(u64, Task)> {
    let count = u64::from(count);
    let make = |j: u64| world_at(recipe, model, seed, base + j).map(|t| (base + j, t));
    let mut tasks: Vec<(u64, Task)> = (0..count).into_par_iter().filter_map(make).collect();
    let mut j = count;
    while tasks.len() < count as usize && j < 4 * count {
        tasks.extend(make(j));
        j += 1;
    }
    tasks
}
