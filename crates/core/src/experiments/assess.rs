//! How one controller does in one world, as `gatebot run` and `gatebot assess` report it: the
//! paper's episode, the 64 legs each driven on its own (the generalisation measure), and the
//! input states sensed in them.

use rayon::prelude::*;

use crate::ehw::states::StateSet;
use crate::sim::simulator::Simulator;
use crate::sim::task::{Controller, Evaluation, LegVisit, Task};

/// A controller in one world.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldAssessment {
    /// The world's name.
    pub world: String,
    /// The paper's episode.
    pub episode: Evaluation,
    /// Legs completed, each of the 64 driven on its own.
    pub legs: u32,
    /// The input states sensed in those legs.
    pub sensed: StateSet,
}

impl WorldAssessment {
    /// `controller` in `task`: its episode and its 64 legs.
    pub fn of(task: &Task, controller: &Controller) -> Self {
        Self::with_episode(task, controller, task.evaluate(controller))
    }

    /// `controller` in `task`, whose `episode` there was already run: its 64 legs beside it.
    pub fn with_episode<S: Simulator>(
        task: &Task<S>,
        controller: &Controller,
        episode: Evaluation,
    ) -> Self {
        let legs = task.leg_visits(controller);
        Self {
            world: task.world().name.clone(),
            episode,
            legs: LegVisit::reached_count(&legs),
            sensed: LegVisit::sensed(&legs),
        }
    }
}

/// Many controllers in `task`, in parallel (rayon, on the caller's pool), in their order: the
/// batch of Python's `Task.evaluate_batch` and of `gatebot bench`'s batch row.
pub fn batch(task: &Task, controllers: &[Controller]) -> Vec<WorldAssessment> {
    controllers
        .par_iter()
        .map(|c| WorldAssessment::of(task, c))
        .collect()
}

/// The means over `rows` of the legs completed and of the episode's reaches (each of 64).
pub fn means(rows: &[WorldAssessment]) -> (f64, f64) {
    let n = rows.len().max(1) as f64;
    let legs = rows.iter().map(|r| f64::from(r.legs)).sum::<f64>() / n;
    let reaches = rows
        .iter()
        .map(|r| f64::from(r.episode.reaches))
        .sum::<f64>()
        / n;
    (legs, reaches)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ehw::handcoded;

    #[test]
    fn a_batch_is_each_controller_assessed_in_order_on_any_pool() {
        let task = Task::builtin("concave");
        let mut controllers = vec![Controller::from_pla(&handcoded::pla()).unwrap()];
        controllers.extend((0..5u8).map(|k| {
            Controller::from_table(std::array::from_fn(|x| (x as u8).wrapping_mul(k + 3) >> 5))
        }));
        let one_by_one: Vec<WorldAssessment> = controllers
            .iter()
            .map(|c| WorldAssessment::of(&task, c))
            .collect();
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            assert_eq!(pool.install(|| batch(&task, &controllers)), one_by_one);
        }
        assert_ne!(one_by_one[0], one_by_one[1], "the controllers differ");
    }
}
