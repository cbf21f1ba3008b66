//! The GA of an on-line run: the crate's one GA (its initial population and breeding,
//! [`crate::learn::ga`]), with the inputs found failed disconnected from every individual and
//! each motion table reality failed counted against every circuit that has it.

use crate::ehw::pla::Pla;
use crate::learn::ga::{self, best_index};
use crate::learn::params::GaParams;
#[cfg(doc)]
use crate::learn::params::Selection;
use crate::sim::simulator::Simulator;
use crate::sim::task::{Controller, Task};

/// The GA of an on-line run: its population and how many generations it has bred, so that
/// every offspring has a stream of its own.
pub(super) struct OnlineGa {
    pub(super) ga: GaParams,
    pub(super) seed: u64,
    pub(super) generation: u32,
    pub(super) population: Vec<Pla>,
    /// The inputs disconnected from every individual.
    disconnected: u8,
    /// Each motion table that failed a leg in reality, and the new positions (bit k: leg k of
    /// the cycle) it failed from. A table, not the fuse bits: every circuit with the same
    /// table drives the robot the same way, so reality has judged them all.
    real_failures: Vec<(Controller, u64)>,
}

impl OnlineGa {
    /// Generation 0 drawn from `seed`: around `start`, the prior, if given (it and its
    /// neighbours), else at random.
    pub(super) fn new(ga: GaParams, seed: u64, start: Option<Pla>) -> Self {
        let population = match &start {
            Some(prior) => ga::around(prior, &ga, seed),
            // the CLI validates the GA parameters before the run
            None => ga::initial_population(&ga, seed),
        };
        Self {
            ga,
            seed,
            generation: 0,
            population,
            disconnected: 0,
            real_failures: Vec::new(),
        }
    }

    /// Records that `table` failed, in reality, the leg from new position `position` (0–63).
    pub(super) fn failed_in_reality(&mut self, table: &Controller, position: usize) {
        let bit = 1u64 << position;
        match self.real_failures.iter_mut().find(|(t, _)| t == table) {
            Some((_, positions)) => *positions |= bit,
            None => self.real_failures.push((table.clone(), bit)),
        }
    }

    /// `scored` (score and legs in the model of each of `population`) with what reality
    /// showed: a leg an individual's motion table failed in reality counts as failed,
    /// whatever the model says, so that no circuit with the table the model misjudged is
    /// chosen again for it.
    pub(super) fn corrected(&self, population: &[Pla], scored: Vec<(f64, u32)>) -> Vec<(f64, u32)> {
        scored
            .into_iter()
            .zip(population)
            .map(|((score, legs), pla)| {
                let table = Controller::from_pla(pla).expect("on-line individuals are robot-sized");
                let failed = self
                    .real_failures
                    .iter()
                    .find(|(t, _)| *t == table)
                    .map_or(0, |(_, positions)| positions.count_ones());
                (score - f64::from(failed), legs.saturating_sub(failed))
            })
            .collect()
    }

    /// Disconnects `mask`'s inputs from every individual, now and after.
    pub(super) fn disconnect(&mut self, mask: u8) {
        self.disconnected |= mask;
        for pla in &mut self.population {
            pla.disconnect_inputs(u32::from(mask));
        }
    }

    /// The population bred from `scores` (the elite first, unchanged).
    pub(super) fn breed(&mut self, scores: &[f64]) -> Vec<Pla> {
        self.generation += 1;
        let elite = best_index(scores);
        let mut next = vec![self.population[elite].clone()];
        let bred = ga::bred(
            &self.population,
            scores,
            &self.ga,
            self.seed,
            self.generation,
            1,
        );
        for mut child in bred {
            child.disconnect_inputs(u32::from(self.disconnected));
            next.push(child);
        }
        next
    }
}

/// A controller's score in `task` as [`Selection::LegCredit`] scores it (the episode's fitness
/// plus the legs completed each on its own), its legs, robot steps and hits.
pub(super) fn score<S: Simulator + Sync>(task: &Task<S>, pla: &Pla) -> (f64, u32, u64, u32) {
    // every individual is robot-sized: drawn so, or checked when read
    let controller = Controller::from_pla(pla).expect("on-line individuals are robot-sized");
    let a = task.assess(&controller);
    (
        a.episode.fitness + f64::from(a.legs),
        a.legs,
        a.steps,
        a.hits,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A leg failed in reality counts against every circuit with the failed motion table, its
    /// twin with other fuse bits too, and against no other table.
    #[test]
    fn a_real_failure_counts_against_every_circuit_with_its_table() {
        let ga = OnlineGa::new(GaParams::default(), 4, None);
        let pla = ga.population[1].clone();
        let flipped = |changes_table: bool| {
            (0..pla.bit_len()).find_map(|k| {
                let mut other = pla.clone();
                other.set_bit(k, !other.bit(k));
                (changes_table != (other.motion_table() == pla.motion_table())).then_some(other)
            })
        };
        let twin = flipped(false).expect("a fuse that changes no motion");
        let other = flipped(true).expect("a fuse that changes a motion");
        assert_ne!(twin, pla);
        let mut ga = ga;
        let table = Controller::from_pla(&pla).unwrap();
        ga.failed_in_reality(&table, 5);
        ga.failed_in_reality(&table, 9);
        ga.failed_in_reality(&table, 5);
        let scored = ga.corrected(&[pla, twin, other], vec![(70.0, 64); 3]);
        assert_eq!(scored, vec![(68.0, 62), (68.0, 62), (70.0, 64)]);
    }
}
