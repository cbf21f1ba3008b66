//! Model-free on-line evolution, the baseline: every individual of the GA is tried on the
//! real robot, its 64 legs each from its new position.

use rayon::prelude::*;

use crate::learn::online::ga::{OnlineGa, score};
use crate::learn::online::params::Mode;
use crate::learn::online::record::{Download, OnlineRun, Trial};
use crate::learn::online::runner::{Online, OnlineObserver, key_of};
use crate::sim::fault::Faulty;
use crate::sim::world::RESTARTS;
use crate::sim::world_model::WorldModel;

impl<M: WorldModel> Online<'_, M> {
    /// Model-free on-line evolution, the baseline: every individual tried on the
    /// real robot, its 64 legs each from its new position, until one completes all 64 (after the
    /// fault, with one), or no whole trial fits in the `max_legs` real legs left (the last
    /// generation may be tried in part). A fault takes effect from the first generation that
    /// starts at or after its onset.
    pub(super) fn model_free(&self, observer: &mut dyn OnlineObserver) -> OnlineRun {
        let (task, real, params, seed, fault) =
            (self.task, self.real, &self.params, self.seed, self.fault);
        let start = self.start.clone();
        let mut ga = OnlineGa::new(params.ga, seed, start);
        let mut run = OnlineRun::empty(Mode::ModelFree, fault);
        let mut legs = 0u64;
        loop {
            let room = (params.max_legs.saturating_sub(legs) / RESTARTS as u64) as usize;
            let tried = room.min(ga.population.len());
            if tried == 0 {
                break;
            }
            let on = fault.is_some_and(|f| f.active(legs, run.real_motions));
            if on && run.fault_onset.is_none() {
                run.fault_onset = Some((legs, run.real_motions));
            }
            let (gains, from) = match fault.filter(|_| on) {
                Some(f) => (f.wheel_gains(), 0),
                None => ([1.0; 2], u64::MAX),
            };
            let generation = u64::from(ga.generation);
            let trials: Vec<(f64, u32, u64, u32)> = ga.population[..tried]
                .par_iter()
                .enumerate()
                .map(|(i, pla)| {
                    let key = key_of(seed, generation + 1, i as u64);
                    let trial = real
                        .with_motors(task, key, gains)
                        .map_simulator(|s| Faulty::new(s, fault, from));
                    score(&trial, pla)
                })
                .collect();
            for (i, &(_, reached, motions, hits)) in trials.iter().enumerate() {
                run.real_motions += motions;
                run.real_hits += u64::from(hits);
                legs += RESTARTS as u64;
                run.trials.push(Trial {
                    legs: RESTARTS as u32,
                    reached,
                    hits,
                    motions,
                    faulty: on,
                });
                observer.legs(legs, run.real_motions);
                let best = run.downloads.last().map_or(0, |d| d.model_legs);
                if reached > best || run.downloads.is_empty() {
                    run.downloads.push(Download {
                        after_legs: legs,
                        after_motions: run.real_motions,
                        pla: ga.population[i].clone(),
                        model_legs: reached,
                    });
                }
                let began = run.real_motions - motions;
                if reached as usize == RESTARTS && run.succeed(legs, on, began) {
                    if run.controller() != &ga.population[i] {
                        run.downloads.push(Download {
                            after_legs: legs,
                            after_motions: run.real_motions,
                            pla: ga.population[i].clone(),
                            model_legs: reached,
                        });
                    }
                    return run;
                }
            }
            if tried < ga.population.len() {
                break;
            }
            let scores: Vec<f64> = trials.iter().map(|t| t.0).collect();
            ga.population = ga.breed(&scores);
        }
        run
    }
}
