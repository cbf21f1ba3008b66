//! Leg reuse moves no bit: an evolution with it (the default) and without it
//! (`Evolution::with_leg_reuse(false)`, the CLI's `--no-memo`) give the same history, the same
//! population, the same best and the same checkpoint, on 1 and 2 threads and through a resume,
//! in one world (with leg credit and with the paper's fitness), in several, in generated worlds
//! and with training noise; and where legs repeat, it does take them from the memo.

use gatebot_core::learn::evolve::{Draws, Evolution, State};
use gatebot_core::learn::params::{GaParams, Selection};
use gatebot_core::sim::noisy::NoiseParams;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::task::Task;
use gatebot_core::sim::world::World;
use gatebot_core::sim::worldgen::Recipe;

use crate::evolution::run_on;

const SEED: u64 = 7;

fn task(name: &str) -> Task {
    let model = ModelParams::default();
    Task::new(World::builtin(name, &model).unwrap(), model).unwrap()
}

fn ga(generations: u32) -> GaParams {
    GaParams {
        generations,
        stop_when_solved: false,
        ..GaParams::default()
    }
}

/// Everything a run writes: `generations.csv`, the checkpoint's JSON (population, history,
/// best and champion) and the scores of the last generation.
fn files(state: &State) -> (String, String, String) {
    (
        state.generations_csv(),
        serde_json::to_string(&state.checkpoint(SEED)).unwrap(),
        format!("{:?}", state.evaluations),
    )
}

/// The run with reuse on 1 and 2 threads equals the run without on 1 thread; returns the
/// share of legs the memo gave.
fn same_with_and_without(ev: &Evolution) -> f64 {
    let without = run_on(1, &ev.clone().with_leg_reuse(false));
    for threads in [1, 2] {
        let with = ev.clone().with_leg_reuse(true);
        let state = run_on(threads, &with);
        assert_eq!(files(&state), files(&without), "{threads} threads");
        if threads == 1 {
            return with.reuse_stats().leg_rate();
        }
    }
    unreachable!()
}

#[test]
fn one_world_is_the_same_with_and_without_reuse() {
    let ev = Evolution::new(task("concave"), ga(25), SEED).unwrap();
    let rate = same_with_and_without(&ev);
    assert!(rate > 0.3, "legs reused in concave: {rate}");
    // the same through a resume from generation 9
    let with = ev.clone().with_leg_reuse(true);
    let mut at9 = None;
    let full = with.run(|s| {
        if s.generation == 9 {
            at9 = Some(s.checkpoint(SEED));
        }
    });
    let resumed = with.resume(&at9.unwrap()).unwrap();
    let finished = with.run_from(resumed, |_| {});
    assert_eq!(files(&finished), files(&full));
}

#[test]
fn the_papers_fitness_is_the_same_with_and_without_reuse() {
    let paper = GaParams {
        selection: Selection::Paper,
        ..ga(25)
    };
    let ev = Evolution::new(task("convex"), paper, SEED).unwrap();
    assert!(same_with_and_without(&ev) > 0.3);
}

#[test]
fn several_and_other_worlds_are_the_same_with_and_without_reuse() {
    let several = Evolution::in_worlds(vec![task("convex"), task("concave")], ga(8), SEED).unwrap();
    assert!(same_with_and_without(&several) > 0.0);
    let also = Evolution::new(task("convex"), ga(8), SEED)
        .unwrap()
        .also_in(vec![task("open4")]);
    assert!(same_with_and_without(&also) > 0.0);
}

#[test]
fn generated_worlds_are_the_same_with_and_without_reuse() {
    let draws = Draws {
        recipe: Recipe::default(),
        count: 3,
        every: 4,
        replay: 0.0,
    };
    let ev = Evolution::in_drawn_worlds(draws, ModelParams::default(), ga(10), SEED).unwrap();
    assert!(same_with_and_without(&ev) > 0.2);
    // resumed in the middle of the second draw
    let mut at5 = None;
    let full = ev.run(|s| {
        if s.generation == 5 {
            at5 = Some(s.checkpoint(SEED));
        }
    });
    let finished = ev.run_from(ev.resume(&at5.unwrap()).unwrap(), |_| {});
    assert_eq!(files(&finished), files(&full));
}

#[test]
fn training_noise_is_the_same_with_and_without_reuse() {
    let ev = Evolution::new(task("concave"), ga(4), SEED)
        .unwrap()
        .with_noise(NoiseParams::at_level(1.0));
    // each individual meets its own noise: no leg of one is another's
    assert_eq!(same_with_and_without(&ev), 0.0);
}
