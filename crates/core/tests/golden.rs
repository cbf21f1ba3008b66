//! A golden digest of one evolution: any change to the numeric model (geometry, sensing,
//! motions, fitness, GA operators, random streams) changes it. Such a change must come in its
//! own commit with the new digest and a note of why (issue: performance without changing a
//! single result). Parameters are spelled out so that changing a default does not move it.

use gatebot_core::learn::evolve::{Draws, Evolution};
use gatebot_core::learn::params::{
    GENERATED_GENERATIONS, GaParams, MutationReading, MutationWeights, RunConfig, Selection,
};
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::task::Task;
use gatebot_core::sim::world::World;
use gatebot_core::sim::worldgen::Recipe;

const WORLD: &str = include_str!("good-worlds/golden.toml");

/// FNV-1a, 64 bits: a small, dependency-free digest.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ *b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The digest of an evolution in `world` from `seed`: its `generations.csv` and best bits.
fn digest(world: &str, name: &str, seed: u64, generations: u32, selection: Selection) -> u64 {
    let model = ModelParams {
        robot_diameter: 0.25,
        sensor_range: 0.30,
        step_length: 0.05,
        reach_radius: 0.30,
        max_steps: 400,
        restart_clearance: 0.2,
    };
    let ga = GaParams {
        population: 20,
        rows: 50,
        tournament: 5,
        mutation_rate: 0.1,
        mutation_weights: MutationWeights {
            or_remove: 1.0,
            or_set: 1.0,
            and_remove: 0.5,
            and_set_direct: 1.0,
            and_set_inverse: 1.0,
        },
        mutation_reading: MutationReading::PerRow,
        crossover: 0.5,
        elitism: true,
        selection,
        init_direct: 0.3,
        init_inverse: 0.3,
        init_or: 0.5,
        generations,
        stop_when_solved: true,
    };
    let world = World::from_toml(world, name, &model).unwrap();
    let evolution = Evolution::new(Task::new(world, model).unwrap(), ga, seed).unwrap();
    let state = evolution.run(|_| {});
    let mut record = state.generations_csv();
    record.push_str(&state.best.0.to_bit_string());
    fnv1a(record.as_bytes())
}

#[test]
fn evolution_digest_is_unchanged() {
    let digest = digest(WORLD, "golden", 11, 60, Selection::Paper);
    assert_eq!(
        digest, GOLDEN,
        "the evolution changed: digest {digest:#018x}"
    );
}

/// The built-in `concave` world: its start and target lie on a grid of 5 cm steps, so the
/// target crosses sector boundaries exactly, and generated new positions are exercised too.
/// It runs with leg credit (the default selection); the `golden` world runs with the paper's.
#[test]
fn concave_evolution_digest_is_unchanged() {
    let text = gatebot_core::sim::world::builtin("concave").unwrap();
    let digest = digest(text, "concave", 3, 40, Selection::LegCredit);
    assert_eq!(
        digest, GOLDEN_CONCAVE,
        "the evolution changed: digest {digest:#018x}"
    );
}

/// The default training in generated worlds (`evolve --worlds generated`: the built-in
/// mixture of families, its draws, the champion in the validation worlds), cut to the first
/// 12 generations: unlike the runs above it follows the defaults, so a change of the default
/// recipe or training moves it.
#[test]
fn default_generated_evolution_digest_is_unchanged() {
    let config = RunConfig::for_generated_worlds(None).unwrap();
    assert_eq!(config.ga.generations, GENERATED_GENERATIONS);
    let draws = Draws {
        recipe: Recipe::mixture(),
        count: config.train.worlds,
        every: config.train.redraw_every,
        replay: 0.0,
    };
    let ga = GaParams {
        generations: 12,
        ..config.ga
    };
    let evolution = Evolution::in_drawn_worlds(draws, config.model, ga, 2).unwrap();
    let state = evolution.run(|_| {});
    let mut record = state.generations_csv();
    record.push_str(&evolution.champion(&state).unwrap().0.to_bit_string());
    let digest = fnv1a(record.as_bytes());
    assert_eq!(
        digest, GOLDEN_GENERATED,
        "the default generated-world training changed: digest {digest:#018x}"
    );
}

/// The digests of the runs above.
const GOLDEN: u64 = 0xaea8_9acf_948e_c8d6;
const GOLDEN_CONCAVE: u64 = 0x74e5_9b3a_6920_6099;
const GOLDEN_GENERATED: u64 = 0x23d0_fd32_5a80_de57;

/// The model version the digest belongs to: a new digest comes with a new
/// [`gatebot_core::MODEL_VERSION`] (and a new `docs/reproduction.md`).
const GOLDEN_MODEL_VERSION: u32 = 5;

#[test]
fn the_digest_belongs_to_this_model_version() {
    assert_eq!(
        gatebot_core::MODEL_VERSION,
        GOLDEN_MODEL_VERSION,
        "MODEL_VERSION changed: check the golden digest and make docs/reproduction.md again"
    );
}
