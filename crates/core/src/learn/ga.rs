//! The genetic operators of paper §6.1 on the EHW's architecture bits: random initialisation,
//! the five mutation kinds, row-wise crossover and tournament selection. Randomness is always
//! passed in; [`stream`] derives the generator of one (seed, generation, individual, purpose).
//!
//! Read as the paper's Fig. 4 explains: a row's *support* is the hypercube of input states where
//! its product is 1. Removing an AND connection grows the support along that input; setting a
//! connection shrinks it, or *translates* it when it turns a direct fuse into an inverse one; an
//! OR connection adds the row's support to the output's support.

use rand::{RngExt, SeedableRng};

use crate::ehw::pla::{ControllerError, Pla, Row};
use crate::error::FieldError;
use crate::learn::params::{GaParams, MutationReading, MutationWeights};
pub use crate::rng::Prng;
use crate::sim::params::probability;

/// What a random stream is used for; part of its key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    /// Drawing an initial individual.
    Init = 1,
    /// Selection, crossover and mutation of one offspring.
    Breed = 2,
    /// Random search (a baseline that draws fresh individuals).
    Sample = 3,
    /// Training noise (with the individual's bits: `learn::evolve`).
    Noise = 4,
    /// The worlds a draw replays (`learn::replay`; the draw in place of the generation).
    Replay = 5,
}

/// The generator keyed by (seed, generation, individual, purpose): a ChaCha8 stream, so results
/// do not depend on the order in which individuals are made, nor on the thread count. The key
/// is `generation · 2^24 + individual · 2^4 + purpose`: a generation has fewer than 2^20
/// individuals (a population is at most 10,000), and random search, which draws far more,
/// draws them all in generation 0, so no two streams of one purpose share a key.
pub fn stream(seed: u64, generation: u32, individual: usize, purpose: Purpose) -> Prng {
    let mut rng = Prng::seed_from_u64(seed);
    rng.set_stream((generation as u64) << 24 | (individual as u64) << 4 | purpose as u64);
    rng
}

/// Sample `i` of `seed`: a robot-sized random individual drawn like the first generation, from
/// the stream (seed, 0, i, [`Purpose::Sample`]) — for random search and benchmarks.
///
/// # Errors
///
/// As [`random_individual`]: `ga.rows` out of range, or `ga.init_or` not a probability.
pub fn sample(seed: u64, i: usize, ga: &GaParams) -> Result<Pla, FieldError> {
    let mut rng = stream(seed, 0, i, Purpose::Sample);
    random_individual(&mut rng, ga, Pla::ROBOT_INPUTS, Pla::ROBOT_OUTPUTS)
}

/// A random individual: per (row, input) a direct fuse with probability `init_direct`, an
/// inverse one with `init_inverse`, else none; per (row, output) an OR fuse with `init_or`.
///
/// # Errors
///
/// What the drawing needs of `ga` and the sizes, checked before anything is drawn (so `rng`
/// is left as it was): `ga.rows`, `inputs` or `outputs` outside the controller's
/// [`Limits`](crate::ehw::pla::Limits), or `ga.init_or` not a probability. A `ga` that passes
/// [`GaParams::validate`] never fails with robot-sized controllers.
pub fn random_individual(
    rng: &mut Prng,
    ga: &GaParams,
    inputs: usize,
    outputs: usize,
) -> Result<Pla, FieldError> {
    let mut pla = Pla::empty(ga.rows, inputs, outputs).map_err(|e| match e {
        ControllerError::Size {
            field,
            value,
            min,
            max,
        } => FieldError::new(
            if field == "rows" { "ga.rows" } else { field },
            format!("{value} is out of range {min}..={max}"),
        ),
        // Pla::empty checks the sizes alone
        other => FieldError::new("ga.rows", other.to_string()),
    })?;
    probability("ga.init_or", ga.init_or)?;
    for row in pla.rows_mut() {
        for i in 0..inputs {
            let u: f64 = rng.random();
            if u < ga.init_direct {
                row.direct |= 1 << i;
            } else if u < ga.init_direct + ga.init_inverse {
                row.inverse |= 1 << i;
            }
        }
        for j in 0..outputs {
            if rng.random_bool(ga.init_or) {
                row.or |= 1 << j;
            }
        }
    }
    Ok(pla)
}

/// The five mutation kinds of paper §6.1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mutation {
    /// OR array: disconnect the row from one output.
    OrRemove,
    /// OR array: connect the row to one output.
    OrSet,
    /// AND array: disconnect one input (both fuses): the support grows.
    AndRemove,
    /// AND array: connect one input directly (clearing its inverse fuse).
    AndSetDirect,
    /// AND array: connect one input inversely (clearing its direct fuse).
    AndSetInverse,
}

impl Mutation {
    /// The five kinds: OR remove, OR set, AND remove, AND set direct, AND set inverse.
    pub const ALL: [Mutation; 5] = [
        Mutation::OrRemove,
        Mutation::OrSet,
        Mutation::AndRemove,
        Mutation::AndSetDirect,
        Mutation::AndSetInverse,
    ];

    /// A kind among `kinds`, drawn by weight. Some kind of `kinds` must have a weight.
    pub fn choose(rng: &mut Prng, weights: &MutationWeights, kinds: &[Mutation]) -> Mutation {
        let total: f64 = kinds.iter().map(|k| k.weight(weights)).sum();
        let mut u = rng.random::<f64>() * total;
        for kind in kinds {
            let wk = kind.weight(weights);
            if u < wk {
                return *kind;
            }
            u -= wk;
        }
        // rounding left u at the total: the last kind with a weight
        *kinds
            .iter()
            .rev()
            .find(|k| k.weight(weights) > 0.0)
            .unwrap_or(&kinds[0])
    }

    /// This kind's weight.
    pub fn weight(self, weights: &MutationWeights) -> f64 {
        match self {
            Mutation::OrRemove => weights.or_remove,
            Mutation::OrSet => weights.or_set,
            Mutation::AndRemove => weights.and_remove,
            Mutation::AndSetDirect => weights.and_set_direct,
            Mutation::AndSetInverse => weights.and_set_inverse,
        }
    }

    /// Applies this mutation to `row` at input or output `at`.
    pub fn apply(self, row: &mut Row, at: usize) {
        let bit = 1u32 << at;
        match self {
            Mutation::OrRemove => row.or &= !bit,
            Mutation::OrSet => row.or |= bit,
            Mutation::AndRemove => {
                row.direct &= !bit;
                row.inverse &= !bit;
            }
            Mutation::AndSetDirect => {
                row.direct |= bit;
                row.inverse &= !bit;
            }
            Mutation::AndSetInverse => {
                row.inverse |= bit;
                row.direct &= !bit;
            }
        }
    }

    /// Whether the kind acts on the OR array (an output) rather than the AND array (an input).
    pub fn on_or_array(self) -> bool {
        matches!(self, Mutation::OrRemove | Mutation::OrSet)
    }
}

/// Mutates an offspring as `ga.mutation_reading` reads the paper's "mutation rate": per row,
/// or per row and array. Each mutation is one kind drawn by weight, at an input (AND array) or
/// output (OR array) drawn uniformly.
pub fn mutate(pla: &mut Pla, rng: &mut Prng, ga: &GaParams) {
    let (inputs, outputs) = (pla.inputs(), pla.outputs());
    let w = &ga.mutation_weights;
    let and_array = [
        Mutation::AndRemove,
        Mutation::AndSetDirect,
        Mutation::AndSetInverse,
    ];
    let or_array = [Mutation::OrRemove, Mutation::OrSet];
    for row in pla.rows_mut() {
        match ga.mutation_reading {
            MutationReading::PerRow => {
                if rng.random_bool(ga.mutation_rate) {
                    let kind = Mutation::choose(rng, w, &Mutation::ALL);
                    let n = if kind.on_or_array() { outputs } else { inputs };
                    kind.apply(row, rng.random_range(0..n));
                }
            }
            MutationReading::PerArray => {
                if rng.random_bool(ga.mutation_rate) {
                    let kind = Mutation::choose(rng, w, &and_array);
                    kind.apply(row, rng.random_range(0..inputs));
                }
                if rng.random_bool(ga.mutation_rate) {
                    let kind = Mutation::choose(rng, w, &or_array);
                    kind.apply(row, rng.random_range(0..outputs));
                }
            }
        }
    }
}

/// Row-wise uniform crossover (paper Fig. 5): each row of the child comes whole from one parent.
pub fn crossover(a: &Pla, b: &Pla, rng: &mut Prng) -> Pla {
    let mut child = a.clone();
    for (row, other) in child.rows_mut().iter_mut().zip(b.row_slice()) {
        if rng.random_bool(0.5) {
            *row = *other;
        }
    }
    child
}

/// Tournament selection: `size` individuals drawn at random (with replacement); the fittest
/// wins, the first drawn among equals.
pub fn tournament(fitness: &[f64], size: usize, rng: &mut Prng) -> usize {
    let mut best = rng.random_range(0..fitness.len());
    for _ in 1..size {
        let c = rng.random_range(0..fitness.len());
        if fitness[c] > fitness[best] {
            best = c;
        }
    }
    best
}

/// One offspring: tournament-selected parent(s), crossover with probability `crossover`, then
/// mutation.
pub fn offspring(population: &[Pla], fitness: &[f64], rng: &mut Prng, ga: &GaParams) -> Pla {
    let a = tournament(fitness, ga.tournament, rng);
    let mut child = if rng.random_bool(ga.crossover) {
        let b = tournament(fitness, ga.tournament, rng);
        crossover(&population[a], &population[b], rng)
    } else {
        population[a].clone()
    };
    mutate(&mut child, rng, ga);
    child
}

/// Generation 0 of `seed`: `ga.population` random individuals, individual `i` drawn from the
/// stream (seed, 0, i, [`Purpose::Init`]).
///
/// # Panics
///
/// When `ga` does not pass [`GaParams::validate`] (which bounds `rows` and `init_or`): every
/// caller validates it first.
pub fn initial_population(ga: &GaParams, seed: u64) -> Vec<Pla> {
    (0..ga.population)
        .map(|i| {
            let mut rng = stream(seed, 0, i, Purpose::Init);
            random_individual(&mut rng, ga, Pla::ROBOT_INPUTS, Pla::ROBOT_OUTPUTS)
                .expect("validated GA parameters draw robot-sized individuals")
        })
        .collect()
}

/// Generation 0 around a prior: `prior` itself, then `ga.population − 1` of its neighbours,
/// neighbour `i` the prior mutated (as an offspring is, again until a fuse changes, at most
/// [`NEIGHBOUR_TRIES`] times) from the stream (seed, 0, i, [`Purpose::Init`]): a GA that
/// starts from what the robot already knows.
pub fn around(prior: &Pla, ga: &GaParams, seed: u64) -> Vec<Pla> {
    (0..ga.population)
        .map(|i| {
            let mut neighbour = prior.clone();
            let mut rng = stream(seed, 0, i, Purpose::Init);
            for _ in 0..NEIGHBOUR_TRIES * usize::from(i > 0) {
                mutate(&mut neighbour, &mut rng, ga);
                if neighbour != *prior {
                    break;
                }
            }
            neighbour
        })
        .collect()
}

/// The most mutations [`around`] tries for a neighbour that differs from its prior.
pub const NEIGHBOUR_TRIES: usize = 100;

/// The offspring `first..ga.population` of generation `generation`, bred from `population`
/// scored `fitness`, offspring `i` from the stream (seed, generation, i, [`Purpose::Breed`]);
/// the places before `first` are the elite's.
pub fn bred(
    population: &[Pla],
    fitness: &[f64],
    ga: &GaParams,
    seed: u64,
    generation: u32,
    first: usize,
) -> Vec<Pla> {
    (first..ga.population)
        .map(|i| {
            let mut rng = stream(seed, generation, i, Purpose::Breed);
            offspring(population, fitness, &mut rng, ga)
        })
        .collect()
}

/// The index of the highest score, the first among equals.
pub fn best_index(scores: &[f64]) -> usize {
    let mut best = 0;
    for (i, f) in scores.iter().enumerate() {
        if *f > scores[best] {
            best = i;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ehw::pla::{Bitset, Limits};

    /// Around a prior the population is the prior, then neighbours of it: each a few fuses
    /// away, the same for the same seed.
    #[test]
    fn around_a_prior_are_the_prior_and_its_neighbours() {
        let prior = crate::ehw::handcoded::pla();
        let ga = GaParams::default();
        let population = around(&prior, &ga, 7);
        assert_eq!(population.len(), ga.population);
        assert_eq!(population[0], prior);
        let bits = prior.to_bit_string();
        let distance = |p: &Pla| {
            let other = p.to_bit_string();
            bits.chars()
                .zip(other.chars())
                .filter(|(a, b)| a != b)
                .count()
        };
        let moved: Vec<usize> = population[1..].iter().map(distance).collect();
        assert!(
            moved.iter().filter(|&&d| d > 0).count() > ga.population / 2,
            "{moved:?}"
        );
        assert!(moved.iter().all(|&d| d < 40), "{moved:?}");
        assert_eq!(around(&prior, &ga, 7), population);
    }

    fn support(row: Row) -> Bitset {
        Pla::from_rows(8, 3, vec![row]).unwrap().row_supports()[0].clone()
    }

    fn random_row(rng: &mut Prng) -> Row {
        let ga = GaParams {
            rows: 1,
            ..Default::default()
        };
        random_individual(rng, &ga, 8, 3).unwrap().row_slice()[0]
    }

    #[test]
    fn and_remove_never_shrinks_the_support() {
        let mut rng = stream(1, 0, 0, Purpose::Init);
        for _ in 0..500 {
            let row = random_row(&mut rng);
            let at = rng.random_range(0..8);
            let mut m = row;
            Mutation::AndRemove.apply(&mut m, at);
            assert!(support(row).is_subset(&support(m)));
            if (row.direct | row.inverse) >> at & 1 == 1 && !row.is_contradictory() {
                assert_eq!(
                    support(m).count(),
                    2 * support(row).count(),
                    "doubles along x{at}"
                );
            }
        }
    }

    #[test]
    fn flipping_direct_to_inverse_translates_the_support() {
        let mut rng = stream(2, 0, 0, Purpose::Init);
        for _ in 0..500 {
            let row = random_row(&mut rng);
            let Some(at) = (0..8).find(|i| row.direct >> i & 1 == 1 && row.inverse >> i & 1 == 0)
            else {
                continue;
            };
            let mut m = row;
            Mutation::AndSetInverse.apply(&mut m, at);
            let (before, after) = (support(row), support(m));
            assert_eq!(before.count(), after.count(), "same size");
            // moved: each state x maps to x with bit `at` flipped
            for x in before.iter() {
                assert!(after.get(x ^ 1 << at));
                assert!(!after.get(x));
            }
        }
    }

    #[test]
    fn and_set_clears_the_opposite_fuse() {
        let mut row = Row {
            direct: 0,
            inverse: 1 << 3,
            or: 1,
        };
        Mutation::AndSetDirect.apply(&mut row, 3);
        assert_eq!((row.direct, row.inverse), (1 << 3, 0));
    }

    #[test]
    fn or_set_adds_the_row_support_to_the_output() {
        let mut rng = stream(3, 0, 0, Purpose::Init);
        let ga = GaParams::default();
        for _ in 0..50 {
            let mut pla = random_individual(&mut rng, &ga, 8, 3).unwrap();
            let r = rng.random_range(0..pla.rows());
            let j = rng.random_range(0..3);
            let before = pla.truth_table();
            let row_support = pla.row_supports()[r].clone();
            Mutation::OrSet.apply(&mut pla.rows_mut()[r], j);
            let after = pla.truth_table();
            for x in 0..256 {
                let expect = before.support(j).get(x) || row_support.get(x);
                assert_eq!(after.support(j).get(x), expect);
            }
            for k in (0..3).filter(|&k| k != j) {
                assert_eq!(before.support(k), after.support(k));
            }
        }
    }

    #[test]
    fn initialisation_matches_its_probabilities() {
        let ga = GaParams {
            rows: 2000,
            ..Default::default()
        };
        let pla = random_individual(&mut stream(4, 0, 0, Purpose::Init), &ga, 8, 3).unwrap();
        let n = (2000 * 8) as f64;
        let direct: u32 = pla.row_slice().iter().map(|r| r.direct.count_ones()).sum();
        let inverse: u32 = pla.row_slice().iter().map(|r| r.inverse.count_ones()).sum();
        let or: u32 = pla.row_slice().iter().map(|r| r.or.count_ones()).sum();
        assert!((direct as f64 / n - 0.3).abs() < 0.02);
        assert!((inverse as f64 / n - 0.3).abs() < 0.02);
        assert!((or as f64 / 6000.0 - 0.5).abs() < 0.03);
        assert!(pla.row_slice().iter().all(|r| !r.is_contradictory()));
    }

    #[test]
    fn unvalidated_params_or_sizes_are_errors_and_draw_nothing() {
        let ga = GaParams::default();
        let cases = [
            (GaParams { rows: 0, ..ga }, 8, 3, "ga.rows"),
            (
                GaParams {
                    rows: Limits::MAX_ROWS + 1,
                    ..ga
                },
                8,
                3,
                "ga.rows",
            ),
            (ga, 0, 3, "inputs"),
            (ga, Limits::MAX_INPUTS + 1, 3, "inputs"),
            (ga, 8, 40, "outputs"),
            (GaParams { init_or: 1.5, ..ga }, 8, 3, "ga.init_or"),
            (
                GaParams {
                    init_or: f64::NAN,
                    ..ga
                },
                8,
                3,
                "ga.init_or",
            ),
        ];
        for (params, inputs, outputs, field) in cases {
            let mut rng = stream(8, 0, 0, Purpose::Init);
            let e = random_individual(&mut rng, &params, inputs, outputs).unwrap_err();
            assert_eq!(e.field, field, "{e}");
            assert_eq!(rng, stream(8, 0, 0, Purpose::Init), "nothing drawn");
        }
        assert_eq!(
            sample(1, 0, &GaParams { rows: 0, ..ga }).unwrap_err().field,
            "ga.rows"
        );
    }

    #[test]
    fn mutation_kinds_follow_their_weights() {
        let w = MutationWeights::default();
        let mut rng = stream(5, 0, 0, Purpose::Breed);
        let mut counts = [0u32; 5];
        for _ in 0..45_000 {
            let k = Mutation::choose(&mut rng, &w, &Mutation::ALL);
            counts[Mutation::ALL.iter().position(|m| *m == k).unwrap()] += 1;
        }
        // weights 1 1 0.5 1 1 of 4.5: 10000, 10000, 5000, 10000, 10000
        for (c, e) in counts.iter().zip([10_000, 10_000, 5_000, 10_000, 10_000]) {
            assert!((*c as i64 - e).abs() < 500, "{counts:?}");
        }
    }

    #[test]
    fn crossover_takes_whole_rows() {
        let ga = GaParams::default();
        let a = random_individual(&mut stream(6, 0, 0, Purpose::Init), &ga, 8, 3).unwrap();
        let b = random_individual(&mut stream(6, 0, 1, Purpose::Init), &ga, 8, 3).unwrap();
        let c = crossover(&a, &b, &mut stream(6, 1, 0, Purpose::Breed));
        let mut from_b = 0;
        for ((rc, ra), rb) in c.row_slice().iter().zip(a.row_slice()).zip(b.row_slice()) {
            assert!(rc == ra || rc == rb);
            from_b += (rc == rb && rc != ra) as u32;
        }
        assert!(from_b > 10 && from_b < 40);
    }

    #[test]
    fn tournament_of_whole_population_picks_the_best_often() {
        let fitness = [0.1, 5.0, 0.3, 0.2];
        let mut rng = stream(7, 0, 0, Purpose::Breed);
        let wins = (0..1000)
            .filter(|_| tournament(&fitness, 5, &mut rng) == 1)
            .count();
        // P(best drawn at least once in 5 of 4) = 1 − 0.75^5 ≈ 0.763
        assert!((700..830).contains(&wins), "{wins}");
    }

    #[test]
    fn streams_differ_by_every_key_part() {
        let draw = |mut r: Prng| r.random::<u64>();
        let base = draw(stream(1, 2, 3, Purpose::Breed));
        assert_eq!(base, draw(stream(1, 2, 3, Purpose::Breed)));
        assert_ne!(base, draw(stream(2, 2, 3, Purpose::Breed)));
        assert_ne!(base, draw(stream(1, 3, 3, Purpose::Breed)));
        assert_ne!(base, draw(stream(1, 2, 4, Purpose::Breed)));
        assert_ne!(base, draw(stream(1, 2, 3, Purpose::Init)));
        // the key as every run so far has drawn it
        let mut keyed = Prng::seed_from_u64(1);
        keyed.set_stream(2 << 24 | 3 << 4 | Purpose::Breed as u64);
        assert_eq!(base, draw(keyed));
    }

    #[test]
    fn random_search_never_repeats_its_samples() {
        let ga = GaParams::default();
        let i = 5;
        for far in [i + (1 << 20), i + (1 << 24), i + (1 << 40)] {
            assert_ne!(
                sample(7, i, &ga).unwrap(),
                sample(7, far, &ga).unwrap(),
                "{far}"
            );
        }
    }
}
