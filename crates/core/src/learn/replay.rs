//! Prioritised level replay (beyond the paper; Jiang, Grefenstette and Rocktäschel, 2021):
//! training in generated worlds that goes back to the worlds its champion fails.
//!
//! A run in drawn worlds keeps a buffer of the worlds it has trained in, each with how badly
//! the best individual of its draw did there: its *failure* `f`, the share of the 64 legs and
//! of the 64 targets of the episode it did not complete. A world's priority is its
//! *learnability* `f (1 − f)` (Rutherford et al., 2024: a success rate `p` scored `p (1 − p)`),
//! highest where the champion half succeeds: neither solved nor hopeless. When new worlds are
//! drawn, a share of them is taken again from the buffer, the rest fresh from the generator.
//! Which are taken is drawn at random (a keyed stream: the same run, the same worlds) with the
//! probability PLR gives a level: a mixture of a rank-based priority (temperature
//! [`TEMPERATURE`]) and of its staleness, the draws since it was last scored (weight
//! [`STALENESS`]), so that old scores are checked again. Worlds are named by their training index ([`crate::sim::worldgen::training_seed`]),
//! so the buffer is plain data that a checkpoint keeps.

use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::rng::Prng;

/// Most worlds in the buffer; past it the least learnable (then the longest unscored) leave.
pub const CAPACITY: usize = 64;
/// The temperature β of the rank-based priority `(1 / rank)^(1 / β)`.
pub const TEMPERATURE: f64 = 0.3;
/// The weight ρ of staleness in a level's probability (PLR's mixture `(1 − ρ) P_S + ρ P_C`).
pub const STALENESS: f64 = 0.3;

/// One world of the buffer.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Level {
    /// Its training index: the world is the recipe's of `training_seed(seed, index)`.
    pub index: u64,
    /// The share of legs and episode targets the best of its last draw failed, 0 to 1.
    pub failure: f64,
    /// The draw that last scored it.
    pub scored_in: u32,
}

/// The buffer and the worlds of the current draw, by training index.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Replay {
    /// The worlds kept, in the order they entered.
    pub levels: Vec<Level>,
    /// The training indices of the current draw's worlds, in its order.
    pub current: Vec<u64>,
}

impl Replay {
    /// The buffer after draw `draw` ended, its worlds scored: each `(index, failure)` is
    /// updated or enters; then, past [`CAPACITY`], the least learnable leave (the longest
    /// unscored first among equals).
    pub fn scored(&self, scores: &[(u64, f64)], draw: u32) -> Vec<Level> {
        let mut levels = self.levels.clone();
        for &(index, failure) in scores {
            let level = Level {
                index,
                failure,
                scored_in: draw,
            };
            match levels.iter_mut().find(|l| l.index == index) {
                Some(l) => *l = level,
                None => levels.push(level),
            }
        }
        while levels.len() > CAPACITY {
            let out = (0..levels.len())
                .min_by(|&a, &b| {
                    let (a, b) = (&levels[a], &levels[b]);
                    learnability(a.failure)
                        .total_cmp(&learnability(b.failure))
                        .then(a.scored_in.cmp(&b.scored_in))
                })
                .expect("the buffer is not empty");
            levels.remove(out);
        }
        levels
    }

    /// `count` distinct training indices to replay in draw `draw`, drawn from `rng` among the
    /// levels neither solved nor wholly failed (fewer when fewer are), by PLR's probability.
    pub fn pick(levels: &[Level], count: usize, draw: u32, rng: &mut Prng) -> Vec<u64> {
        let mut open: Vec<Level> = levels
            .iter()
            .copied()
            .filter(|l| learnability(l.failure) > 0.0)
            .collect();
        let mut picked = Vec::with_capacity(count.min(open.len()));
        while picked.len() < count && !open.is_empty() {
            let weights = probabilities(&open, draw);
            let mut u = rng.random::<f64>() * weights.iter().sum::<f64>();
            let mut chosen = open.len() - 1;
            for (i, w) in weights.iter().enumerate() {
                if u < *w {
                    chosen = i;
                    break;
                }
                u -= w;
            }
            picked.push(open.remove(chosen).index);
        }
        picked
    }
}

/// A world's priority: `f (1 − f)` of its failure `f`, 0 when solved or wholly failed.
fn learnability(failure: f64) -> f64 {
    failure * (1.0 - failure)
}

/// PLR's probability of each level in draw `draw`: `(1 − ρ) P_S + ρ P_C`, `P_S` by the rank
/// of its learnability (the highest first, the earlier among equals), `P_C` by the draws since
/// it was scored (uniform when none is stale).
fn probabilities(levels: &[Level], draw: u32) -> Vec<f64> {
    let mut order: Vec<usize> = (0..levels.len()).collect();
    order.sort_by(|&a, &b| {
        learnability(levels[b].failure).total_cmp(&learnability(levels[a].failure))
    });
    let mut by_rank = vec![0.0; levels.len()];
    for (rank, &i) in order.iter().enumerate() {
        by_rank[i] = (1.0 / (rank + 1) as f64).powf(1.0 / TEMPERATURE);
    }
    let rank_total: f64 = by_rank.iter().sum();
    let stale: Vec<f64> = levels
        .iter()
        .map(|l| f64::from(draw.saturating_sub(l.scored_in)))
        .collect();
    let stale_total: f64 = stale.iter().sum();
    (0..levels.len())
        .map(|i| {
            let p_c = if stale_total > 0.0 {
                stale[i] / stale_total
            } else {
                1.0 / levels.len() as f64
            };
            (1.0 - STALENESS) * by_rank[i] / rank_total + STALENESS * p_c
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn level(index: u64, failure: f64, scored_in: u32) -> Level {
        Level {
            index,
            failure,
            scored_in,
        }
    }

    /// A world scored again is updated in place; past the capacity the least learnable
    /// leave: the solved and the wholly failed first.
    #[test]
    fn the_buffer_keeps_the_most_learnable_worlds() {
        let replay = Replay {
            levels: (0..CAPACITY as u64).map(|i| level(i, 0.3, 0)).collect(),
            current: Vec::new(),
        };
        let levels = replay.scored(&[(3, 0.0), (100, 0.5), (101, 1.0)], 1);
        assert_eq!(levels.len(), CAPACITY);
        assert!(levels.iter().all(|l| l.index != 3 && l.index != 101));
        assert!(levels.contains(&level(100, 0.5, 1)));
        let again = Replay {
            levels,
            current: Vec::new(),
        }
        .scored(&[(100, 0.2)], 2);
        assert_eq!(again.iter().filter(|l| l.index == 100).count(), 1);
        assert!(again.contains(&level(100, 0.2, 2)));
    }

    /// Solved and wholly failed worlds are never replayed; the picks are distinct, as many as
    /// asked for, the same from the same stream, and lean to the half-failed.
    #[test]
    fn picks_are_distinct_learnable_and_lean_to_half_failed() {
        let mut levels: Vec<Level> = (0..20).map(|i| level(i, i as f64 / 40.0, 3)).collect();
        levels.push(level(20, 1.0, 3));
        let stream = || Prng::seed_from_u64(7);
        let picked = Replay::pick(&levels, 4, 4, &mut stream());
        assert_eq!(picked, Replay::pick(&levels, 4, 4, &mut stream()));
        assert_eq!(picked.len(), 4);
        assert!(!picked.contains(&0) && !picked.contains(&20));
        let mut distinct = picked.clone();
        distinct.sort_unstable();
        distinct.dedup();
        assert_eq!(distinct.len(), 4);
        assert_eq!(Replay::pick(&levels[..3], 5, 4, &mut stream()).len(), 2);
        let mut rng = stream();
        let half = (0..1000)
            .filter(|_| Replay::pick(&levels, 1, 4, &mut rng) == [19])
            .count();
        assert!(half > 500, "{half}");
    }

    /// The probabilities sum to one; staleness lifts a level left unscored.
    #[test]
    fn probabilities_mix_rank_and_staleness() {
        let stale = probabilities(&[level(0, 0.5, 9), level(1, 0.5, 2)], 10);
        let even = probabilities(&[level(0, 0.5, 9), level(1, 0.5, 9)], 10);
        let fresh = probabilities(&[level(0, 0.5, 10), level(1, 0.5, 10)], 10);
        for p in [&stale, &even, &fresh] {
            assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12, "{p:?}");
        }
        assert!(stale[1] > even[1], "{stale:?} {even:?}");
        assert!(even[0] > even[1], "the first of equal failures ranks first");
        assert_eq!(even, fresh);
    }
}
