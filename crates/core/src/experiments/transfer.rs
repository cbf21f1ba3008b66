//! Sim-to-real transfer (paper §7.2; the figure every evolutionary-robotics result since
//! reports): a controller's legs in another model of a world — reality, driven from several
//! seeds of its random differences — beside its legs in the exact simulator. The transfer
//! ratio is the legs kept: reality's mean ÷ the exact simulator's.
//!
//! The core knows no reality: the caller gives it as a [`WorldModel`], drawn anew for each seed.

use rayon::prelude::*;

use crate::sim::simulator::Simulator;
use crate::sim::task::{Controller, Task};
use crate::sim::world::RESTARTS;
use crate::sim::world_model::WorldModel;

/// How the 64 legs of a world, each driven on its own, ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Legs {
    /// Legs that reached the target.
    pub reached: u32,
    /// Legs that ended in a hit (the others that failed ran out of steps: stuck).
    pub hits: u32,
}

impl Legs {
    /// The legs of `task` driven by `controller`.
    pub fn of<S: Simulator + Sync>(task: &Task<S>, controller: &Controller) -> Self {
        let a = task.assess(controller);
        Self {
            reached: a.legs,
            hits: a.hits,
        }
    }

    /// Legs that ran out of steps.
    pub fn stuck(&self) -> u32 {
        RESTARTS as u32 - self.reached - self.hits
    }
}

/// One controller in one world, in the exact simulator and in reality from each seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Transfer {
    /// The world's name.
    pub world: String,
    /// The legs in the exact simulator.
    pub exact: Legs,
    /// The legs in reality, per seed.
    pub real: Vec<(u64, Legs)>,
}

impl Transfer {
    /// `controller` in `task` and in `reality`'s draw of its world for each of `seeds` (the
    /// draw's key), the seeds in parallel.
    pub fn measure(
        task: &Task,
        controller: &Controller,
        seeds: &[u64],
        reality: &impl WorldModel,
    ) -> Self {
        let real = seeds
            .par_iter()
            .map(|&seed| (seed, Legs::of(&reality.task(task, seed), controller)))
            .collect();
        Self {
            world: task.world().name.clone(),
            exact: Legs::of(task, controller),
            real,
        }
    }

    /// The mean over the seeds of `count` of reality's legs.
    fn mean(&self, count: impl Fn(&Legs) -> u32) -> f64 {
        let n = self.real.len().max(1) as f64;
        let sum: f64 = self.real.iter().map(|(_, l)| f64::from(count(l))).sum();
        sum / n
    }

    /// Reality's legs reached, their mean over the seeds.
    pub fn mean_real(&self) -> f64 {
        self.mean(|l| l.reached)
    }

    /// Reality's legs ended in a hit, their mean over the seeds.
    pub fn mean_hits(&self) -> f64 {
        self.mean(|l| l.hits)
    }

    /// Reality's legs stuck, their mean over the seeds.
    pub fn mean_stuck(&self) -> f64 {
        self.mean(Legs::stuck)
    }

    /// The transfer ratio: reality's mean legs ÷ the exact simulator's; `None` when the
    /// controller completes no leg in the exact simulator.
    pub fn ratio(&self) -> Option<f64> {
        let exact = self.exact.reached;
        (exact > 0).then(|| self.mean_real() / f64::from(exact))
    }

    /// Reality's fewest and most legs reached over the seeds.
    pub fn range(&self) -> (u32, u32) {
        let legs = self.real.iter().map(|(_, l)| l.reached);
        (legs.clone().min().unwrap_or(0), legs.max().unwrap_or(0))
    }
}

/// The transfer ratio over several worlds: their reality means summed ÷ their exact legs
/// summed (each world weighs by the legs it has to lose); `None` without an exact leg.
pub fn pooled_ratio(rows: &[Transfer]) -> Option<f64> {
    let exact: u32 = rows.iter().map(|r| r.exact.reached).sum();
    let real: f64 = rows.iter().map(Transfer::mean_real).sum();
    (exact > 0).then(|| real / f64::from(exact))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ehw::handcoded;
    use crate::sim::noisy::NoiseParams;
    use crate::sim::world_model::Exact;

    #[test]
    fn the_exact_simulator_as_its_own_reality_transfers_all() {
        let task = Task::builtin("concave");
        let controller = Controller::from_pla(&handcoded::pla()).unwrap();
        let t = Transfer::measure(&task, &controller, &[1, 2], &NoiseParams::at_level(0.0));
        assert_eq!(t.real, vec![(1, t.exact), (2, t.exact)]);
        assert_eq!(Transfer::measure(&task, &controller, &[1, 2], &Exact), t);
        assert_eq!(t.exact.reached + t.exact.hits + t.exact.stuck(), 64);
        assert_eq!(t.ratio(), Some(1.0));
        assert_eq!(pooled_ratio(&[t.clone(), t]), Some(1.0));
    }

    #[test]
    fn the_ratio_is_the_mean_over_seeds_of_the_legs_kept() {
        let legs = |reached, hits| Legs { reached, hits };
        let t = Transfer {
            world: "w".into(),
            exact: legs(50, 14),
            real: vec![(1, legs(40, 4)), (2, legs(45, 19)), (3, legs(50, 10))],
        };
        assert_eq!(t.mean_real(), 45.0);
        assert_eq!(t.mean_hits(), 11.0);
        assert_eq!(t.mean_stuck(), 8.0);
        assert_eq!(t.ratio(), Some(0.9));
        assert_eq!(t.range(), (40, 50));
        let none = Transfer {
            exact: legs(0, 64),
            real: vec![(1, legs(3, 61))],
            ..t.clone()
        };
        assert_eq!(none.ratio(), None);
        assert_eq!(pooled_ratio(&[t, none]), Some(48.0 / 50.0));
    }
}
