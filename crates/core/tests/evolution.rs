//! Evolution runs are bit-identical on any thread count and through a checkpoint, and the elite
//! never gets worse (SPEC §2).

use gatebot_core::learn::evolve::{Checkpoint, Evolution, GenerationStats, State};
use gatebot_core::learn::params::{GaParams, Selection};
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::task::Task;
use gatebot_core::sim::world::World;

const SEED: u64 = 3;

fn evolution(ga: GaParams) -> Evolution {
    let model = ModelParams::default();
    let world = World::builtin("convex", &model).unwrap();
    Evolution::new(Task::new(world, model).unwrap(), ga, SEED).unwrap()
}

/// Population 20, 15 generations.
fn short() -> GaParams {
    GaParams {
        population: 20,
        generations: 15,
        ..GaParams::default()
    }
}

/// `ev` run whole on a pool of `threads` threads.
pub(crate) fn run_on(threads: usize, ev: &Evolution) -> State {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| ev.run(|_| {}))
}

/// What must be equal between two runs: the whole history and the best individual.
fn fingerprint(s: &State) -> (u32, String, String, u32) {
    (
        s.generation,
        s.generations_csv(),
        s.best.0.to_bit_string(),
        s.best.2,
    )
}

/// 1, 2 and 4 worker threads give the same history and the same best bits.
#[test]
fn thread_count_does_not_change_the_run() {
    let ev = evolution(short());
    let one = run_on(1, &ev);
    assert_eq!(one.history.len(), one.generation as usize + 1);
    assert!(one.generation >= 1, "the run bred at least one generation");
    for threads in [2, 4] {
        let other = run_on(threads, &ev);
        assert_eq!(fingerprint(&other), fingerprint(&one), "{threads} threads");
        assert_eq!(other.population, one.population, "{threads} threads");
    }
}

/// Resuming from the checkpoint of generation 7 ends in the same state as the uninterrupted run.
#[test]
fn resume_from_generation_7_matches_uninterrupted() {
    let ev = evolution(short());
    let mut at7: Option<State> = None;
    let full = ev.run(|s| {
        if s.generation == 7 {
            at7 = Some(s.clone());
        }
    });
    let at7 = at7.expect("the run reaches generation 7 (it did not solve before)");
    let checkpoint = at7.checkpoint(SEED);
    assert_eq!(checkpoint.generation, 7);
    let resumed = ev.resume(&checkpoint).unwrap();
    assert_eq!(resumed.population, at7.population);
    assert_eq!(
        resumed.evaluations, at7.evaluations,
        "evaluations recomputed exactly"
    );
    assert_eq!(fingerprint(&resumed), fingerprint(&at7));
    let finished = ev.run_from(resumed, |_| {});
    assert_eq!(fingerprint(&finished), fingerprint(&full));
    assert_eq!(finished.population, full.population);
}

/// The same resume through the checkpoint's JSON text, as the CLI's checkpoint file carries it:
/// the history's fitness values must come back exactly.
#[test]
fn resume_through_checkpoint_json_matches_uninterrupted() {
    let ev = evolution(short());
    let mut text = None;
    let full = ev.run(|s| {
        if s.generation == 7 {
            text = Some(serde_json::to_string(&s.checkpoint(SEED)).unwrap());
        }
    });
    let checkpoint: Checkpoint = serde_json::from_str(&text.unwrap()).unwrap();
    let finished = ev.run_from(ev.resume(&checkpoint).unwrap(), |_| {});
    assert_eq!(finished.generations_csv(), full.generations_csv());
    assert_eq!(finished.best.0.to_bit_string(), full.best.0.to_bit_string());
}

/// A checkpoint's history survives JSON exactly, for a fitness value that needs all 17
/// significant digits (serde_json without `float_roundtrip` reads it back one ulp off).
#[test]
fn checkpoint_json_keeps_fitness_exactly() {
    let stats = GenerationStats {
        generation: 0,
        best_fitness: 13.036014864120727,
        best_reaches: 13,
        best_steps: 1000,
        mean_fitness: 0.1 + 0.2,
        evaluations: 20,
        robot_steps: 5000,
    };
    let checkpoint = Checkpoint {
        seed: SEED,
        generation: 0,
        population: vec![],
        history: vec![stats],
        best: String::new(),
        best_generation: 0,
        champion: None,
        replay: None,
    };
    let text = serde_json::to_string(&checkpoint).unwrap();
    let back: Checkpoint = serde_json::from_str(&text).unwrap();
    assert_eq!(back.history[0].csv_line(), stats.csv_line());
    assert_eq!(back, checkpoint);
}

/// With elitism the best score of each generation never decreases, and the run's best is the
/// best of its history. With the paper's selection the score is the fitness, so the best
/// fitness of `generations.csv` never decreases either.
#[test]
fn elite_score_never_decreases() {
    for selection in [Selection::Paper, Selection::LegCredit] {
        let ga = GaParams {
            selection,
            ..short()
        };
        assert!(ga.elitism);
        let mut scores = Vec::new();
        let state = evolution(ga).run(|s| {
            let best = s
                .evaluations
                .iter()
                .map(|e| e.score)
                .fold(f64::MIN, f64::max);
            scores.push(best);
        });
        assert!(
            scores.windows(2).all(|w| w[0] <= w[1]),
            "{selection:?}: best score decreased: {scores:?}"
        );
        assert_eq!(state.best.1.score, *scores.last().unwrap());
        let g = state.best.2 as usize;
        assert_eq!(
            state.history[g].best_fitness, state.best.1.episode.fitness,
            "found in its generation"
        );
        if selection == Selection::Paper {
            let fitness: Vec<f64> = state.history.iter().map(|h| h.best_fitness).collect();
            assert_eq!(fitness, scores, "the score is the paper's fitness");
        }
        assert!(
            state
                .history
                .iter()
                .enumerate()
                .all(|(i, h)| h.generation as usize == i)
        );
    }
}

/// Training also in other worlds adds, to every individual's score, the legs it completes
/// there; what is reported is still the main world's episode. The run stays the same on 1 or
/// 2 threads.
#[test]
fn also_in_adds_the_legs_of_the_other_worlds() {
    use gatebot_core::sim::task::Controller;
    let model = ModelParams::default();
    let task = |name| Task::new(World::builtin(name, &model).unwrap(), model).unwrap();
    let ga = GaParams {
        generations: 3,
        ..short()
    };
    let plain = Evolution::new(task("convex"), ga, SEED).unwrap();
    let also = plain.clone().also_in(vec![task("concave"), task("open4")]);
    let state = run_on(1, &also);
    assert_eq!(fingerprint(&state), fingerprint(&run_on(2, &also)));
    for (pla, scored) in state.population.iter().zip(&state.evaluations) {
        let c = Controller::from_pla(pla).unwrap();
        let main = ga.selection.score(plain.task(), &c);
        let legs = |name| task(name).assess(&c);
        let (concave, open4) = (legs("concave"), legs("open4"));
        // added world by world, in order, as the score is
        let expected = main.score + f64::from(concave.legs) + f64::from(open4.legs);
        assert_eq!(scored.score, expected);
        assert_eq!(scored.episode, main.episode);
        assert_eq!(scored.steps, main.steps + concave.steps + open4.steps);
    }
}
