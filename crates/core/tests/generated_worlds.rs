//! The world generator: every world it makes is valid, keeps the worlds' rules, reads back
//! from its own file, and is a pure function of its seed; bad recipes name their field; and
//! an evolution in generated worlds is bit-identical on any thread count and through a
//! checkpoint, with the worlds drawn afresh as it says.

use std::sync::Arc;

use gatebot_core::learn::evolve::{Draws, Evolution, State};
use gatebot_core::learn::params::GaParams;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::rules;
use gatebot_core::sim::world::{RESTARTS, World};
use gatebot_core::sim::worldgen::{self, Recipe, Shape, TargetPlace};

fn model() -> ModelParams {
    ModelParams::default()
}

/// 400 seeds of the default recipe, the first 200 of training's range and of the held-out
/// range, keep every rule (see [`assert_generated_worlds_keep_every_rule`]).
#[test]
fn four_hundred_generated_worlds_keep_every_rule() {
    assert_generated_worlds_keep_every_rule(200);
}

/// The same for 2,000 seeds.
#[test]
#[ignore = "slow tier (about a minute): cargo test -- --ignored"]
fn two_thousand_generated_worlds_keep_every_rule() {
    assert_generated_worlds_keep_every_rule(1000);
}

/// The first `n` seeds of training's range and of the held-out range, under the default
/// recipe: each world is valid as a file says (it reads back equal from its own TOML), breaks
/// no rule, makes its 64 new positions, and fits the recipe; and concave shapes are drawn.
fn assert_generated_worlds_keep_every_rule(n: u64) {
    let (recipe, m) = (Recipe::default(), model());
    let mut shapes_seen = 0usize;
    for seed in (0..n).chain(worldgen::HELD_OUT..worldgen::HELD_OUT + n) {
        let w = worldgen::generate(&recipe, seed, &m).unwrap_or_else(|e| panic!("{seed}: {e}"));
        let back = World::from_toml(&w.to_toml(&worldgen::header(seed)), "x", &m).unwrap();
        assert_eq!(back, w, "seed {seed} reads back from its file");
        assert_eq!(rules::check(&w, &m), vec![], "seed {seed}");
        assert_eq!(w.restart_positions(&m).unwrap().len(), RESTARTS);
        assert!((3.0..=8.0).contains(&w.width) && (3.0..=6.0).contains(&w.height));
        assert!((1..=12).contains(&w.obstacles.len()), "seed {seed}");
        for (i, o) in w.obstacles.iter().enumerate() {
            assert!(
                gatebot_core::sim::geom::polygon_area2(o) > 0.0,
                "seed {seed}: obstacle[{i}] is counter-clockwise"
            );
            for p in o {
                let wall = p.x.min(p.y).min(w.width - p.x).min(w.height - p.y);
                assert!(
                    wall >= recipe.min_gap,
                    "seed {seed}: obstacle[{i}] near a wall"
                );
            }
        }
        shapes_seen += w.obstacles.iter().filter(|o| !rules::is_convex(o)).count();
    }
    assert!(
        shapes_seen as u64 > n,
        "concave shapes are drawn: {shapes_seen}"
    );
}

/// A seed is one world, whatever else was generated before it; other seeds give others.
#[test]
fn a_world_is_a_function_of_its_seed() {
    let (r, m) = (Recipe::default(), model());
    let late = worldgen::generate(&r, 41, &m).unwrap();
    let _ = worldgen::generate(&r, 40, &m).unwrap();
    assert_eq!(worldgen::generate(&r, 41, &m).unwrap(), late);
    let others: Vec<World> = (42..52)
        .map(|s| worldgen::generate(&r, s, &m).unwrap())
        .collect();
    assert!(others.iter().all(|w| w.obstacles != late.obstacles));
}

/// Golden: the first world of seed 1 of the default recipe, as its file, pinned by a digest of
/// its text (IEEE arithmetic and square roots only, so the same on every platform).
#[test]
fn generated_world_digest_is_unchanged() {
    let w = worldgen::generate(&Recipe::default(), 1, &model()).unwrap();
    let text = w.to_toml("");
    // FNV-1a, 64 bits
    let digest = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    });
    assert_eq!(format!("{digest:016x}"), "a490c5fdad71964f", "{text}");
}

/// Training seeds never reach the held-out range.
#[test]
fn training_never_draws_a_held_out_seed() {
    for run in [0, 1, 2, u64::MAX] {
        for index in [0, 1, 1 << 19, u64::MAX] {
            assert!(worldgen::training_seed(run, index) < worldgen::HELD_OUT);
        }
    }
    assert_ne!(worldgen::training_seed(1, 0), worldgen::training_seed(2, 0));
    assert_ne!(worldgen::training_seed(1, 0), worldgen::training_seed(1, 1));
}

/// A recipe narrowed to one shape and one target place makes only those.
#[test]
fn a_recipe_is_followed() {
    let recipe = Recipe {
        arena_width: [4.0, 4.0],
        arena_height: [5.0, 5.0],
        obstacles: [3, 3],
        shapes: vec![Shape::U],
        targets: vec![TargetPlace::Open],
        ..Recipe::default()
    };
    recipe.validate().unwrap();
    for seed in 0..50 {
        let w = worldgen::generate(&recipe, seed, &model()).unwrap();
        assert_eq!((w.width, w.height, w.obstacles.len()), (4.0, 5.0, 3));
        assert!(
            w.obstacles
                .iter()
                .all(|o| o.len() == 8 && !rules::is_convex(o))
        );
        let t = w.target;
        assert!(
            t.x >= 1.0 && t.x <= 3.0 && t.y >= 1.0 && t.y <= 4.0,
            "seed {seed}: {t:?}"
        );
    }
}

/// Recipes that cannot be: min above max, obstacles that cannot fit, unknown keys, no shapes.
#[test]
fn impossible_recipes_name_their_field() {
    let field = |text: &str| Recipe::from_toml(text).unwrap_err().field;
    assert_eq!(field("arena_height = [5.0, 4.0]"), "arena_height");
    assert_eq!(field("obstacles = [9, 3]"), "obstacles");
    assert_eq!(
        field("arena_width = [3.0, 3.0]\narena_height = [3.0, 3.0]\nobstacles = [40, 40]"),
        "obstacles"
    );
    assert_eq!(
        field("arena_width = [3.0, 3.0]\nmin_gap = 1.5"),
        "obstacles"
    );
    assert_eq!(field("obstacle = [1, 2]"), "obstacle");
    assert_eq!(field("shapes = []"), "shapes");
    let star = Recipe::from_toml("shapes = [\"star\"]")
        .unwrap_err()
        .to_string();
    assert!(star.contains("unknown variant `star`"), "{star}");
    assert_eq!(field("min_gap = 0.1"), "min_gap");
}

fn drawn(every: u32) -> Evolution {
    drawn_with(every, 0.0, 7)
}

fn drawn_with(every: u32, replay: f64, generations: u32) -> Evolution {
    let draws = Draws {
        recipe: Recipe::default(),
        count: 3,
        every,
        replay,
    };
    let ga = GaParams {
        generations,
        stop_when_solved: false,
        ..GaParams::default()
    };
    Evolution::in_drawn_worlds(draws, model(), ga, 5).unwrap()
}

fn run_on(threads: usize, ev: &Evolution, mut after: impl FnMut(&State) + Send) -> State {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| ev.run(&mut after))
}

/// Drawn afresh every 3 generations: generations 0–2 share their worlds, 3 has new ones; a run
/// is the same on 1 and 2 threads, and resumed from generation 4 it ends where it would have.
#[test]
fn evolution_in_generated_worlds_is_deterministic_and_redraws() {
    let ev = drawn(3);
    let mut samples: Vec<Arc<[gatebot_core::sim::task::Task]>> = Vec::new();
    let mut checkpoint = None;
    let one = run_on(1, &ev, |s| {
        samples.push(s.sample.clone());
        if s.generation == 4 {
            checkpoint = Some(s.checkpoint(5));
        }
    });
    let names = |s: &Arc<[gatebot_core::sim::task::Task]>| -> Vec<String> {
        s.iter().map(|t| t.world().name.clone()).collect()
    };
    assert_eq!(samples.len(), 7);
    assert_eq!(names(&samples[0]), names(&samples[2]));
    assert_ne!(names(&samples[2]), names(&samples[3]));
    assert_eq!(names(&samples[3]), names(&samples[5]));
    assert_eq!(names(&samples[0]).len(), 3);
    assert!(names(&samples[0]).iter().all(|n| n.starts_with("gen-")));
    let two = run_on(2, &ev, |_| {});
    assert_eq!(two.generations_csv(), one.generations_csv());
    assert_eq!(two.best.0, one.best.0);
    let resumed = ev.resume(&checkpoint.unwrap()).unwrap();
    let end = ev.run_from(resumed, |_| {});
    assert_eq!(end.generations_csv(), one.generations_csv());
    assert_eq!(
        (end.best.0.clone(), end.best.2),
        (one.best.0.clone(), one.best.2)
    );
    // the best is scored in its own draw's worlds: 64 legs a world at most
    assert!(one.best.1.legs.unwrap() as usize <= 3 * RESTARTS);
}

/// With replay, each later draw takes two of its three worlds from the buffer of worlds its
/// champions half failed (neither solved nor wholly failed), by training index, and draws the third afresh from the draw's own range;
/// the buffer holds every world scored so far; the run is the same on 1 and 2 threads and
/// through a checkpoint's JSON.
#[test]
fn replay_draws_again_the_worlds_the_champion_failed() {
    let ev = drawn_with(2, 0.6, 9);
    let mut replays = Vec::new();
    let mut checkpoint = None;
    let one = run_on(1, &ev, |s| {
        replays.push(s.replay.clone().unwrap());
        if s.generation == 5 {
            checkpoint = Some(serde_json::to_string(&s.checkpoint(5)).unwrap());
        }
    });
    // draw d's fresh worlds come from training indices d·12 to d·12 + 11
    let fresh_range = |d: u64| d * 12..(d + 1) * 12;
    assert!(replays[0].levels.is_empty());
    assert!(
        replays[0]
            .current
            .iter()
            .all(|i| fresh_range(0).contains(i))
    );
    let mut replayed_in_all = 0;
    for g in [2, 4, 6, 8] {
        let (before, now) = (&replays[g - 1], &replays[g]);
        let d = g as u64 / 2;
        let learnable: Vec<u64> = now
            .levels
            .iter()
            .filter(|l| l.failure > 0.0 && l.failure < 1.0)
            .map(|l| l.index)
            .collect();
        let replayed: Vec<u64> = now
            .current
            .iter()
            .copied()
            .filter(|i| !fresh_range(d).contains(i))
            .collect();
        assert_eq!(replayed.len(), 2.min(learnable.len()), "generation {g}");
        assert!(
            replayed.iter().all(|i| learnable.contains(i)),
            "generation {g}"
        );
        assert!(
            before
                .current
                .iter()
                .all(|i| now.levels.iter().any(|l| l.index == *i))
        );
        assert_eq!(now.current.len(), 3);
        replayed_in_all += replayed.len();
    }
    assert!(
        replayed_in_all >= 4,
        "a young run fails most worlds: {replayed_in_all}"
    );
    let two = run_on(2, &ev, |_| {});
    assert_eq!(two.generations_csv(), one.generations_csv());
    assert_eq!(two.replay, one.replay);
    let checkpoint = serde_json::from_str(&checkpoint.unwrap()).unwrap();
    let end = ev.run_from(ev.resume(&checkpoint).unwrap(), |_| {});
    assert_eq!(end.generations_csv(), one.generations_csv());
    assert_eq!(end.replay, one.replay);
    assert_eq!(ev.champion(&end).unwrap().0, ev.champion(&one).unwrap().0);
    // a checkpoint without the buffer does not resume a run that replays
    let plain = drawn(2).initial().checkpoint(5);
    assert_eq!(ev.resume(&plain).unwrap_err().field, "replay");
}

/// Never re-drawn (`every` 0), every generation is scored in the first draw's worlds.
#[test]
fn every_zero_keeps_the_first_draw() {
    let ev = drawn(0);
    let first = ev.worlds_of_draw(0);
    let end = run_on(2, &ev, |s| {
        assert!(Arc::ptr_eq(&s.sample, &first) || s.sample.len() == first.len());
    });
    let names = |s: &[gatebot_core::sim::task::Task]| -> Vec<String> {
        s.iter().map(|t| t.world().name.clone()).collect()
    };
    assert_eq!(names(&end.sample), names(&first));
}

/// The recipe `recipes/NAME.toml` shipped with the project.
fn shipped(name: &str) -> Recipe {
    let path = format!("{}/../../recipes/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    Recipe::from_toml(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Every family shipped in `recipes/` makes worlds that keep every rule, within its ranges;
/// `sparse` is the default recipe's keys and `mixture` the built-in mixture; the mixture draws
/// seed `s` from family `s mod 5`, the world the family alone makes of that seed.
#[test]
fn the_shipped_families_keep_every_rule_and_mix_by_seed() {
    let m = model();
    assert_eq!(shipped("sparse"), Recipe::default());
    let families = ["sparse", "clutter", "corridors", "packed", "large"].map(shipped);
    let mixture = shipped("mixture");
    assert_eq!(mixture.families, families);
    assert_eq!(mixture, Recipe::mixture());
    for seed in worldgen::HELD_OUT..worldgen::HELD_OUT + 30 {
        let w = worldgen::generate(&mixture, seed, &m).unwrap_or_else(|e| panic!("{seed}: {e}"));
        let family = &families[(seed % 5) as usize];
        assert_eq!(w, worldgen::generate(family, seed, &m).unwrap());
        assert_eq!(rules::check(&w, &m), vec![], "seed {seed}");
        assert_eq!(w.restart_positions(&m).unwrap().len(), RESTARTS);
        let [lo, hi] = family.obstacles;
        assert!(
            (lo as usize..=hi as usize).contains(&w.obstacles.len()),
            "seed {seed}"
        );
        assert!((family.arena_width[0]..=family.arena_width[1]).contains(&w.width));
        assert!((family.arena_height[0]..=family.arena_height[1]).contains(&w.height));
    }
}

/// With `aligned = 1` every bar and wall lies along the axes: each edge is horizontal or
/// vertical (to the millimetre the generator rounds to).
#[test]
fn aligned_obstacles_lie_along_the_axes() {
    let recipe = Recipe::from_toml("shapes = [\"bar\", \"wall\"]\naligned = 1.0").unwrap();
    for seed in 0..20 {
        let w = worldgen::generate(&recipe, seed, &model()).unwrap();
        for o in &w.obstacles {
            for (a, b) in o.iter().zip(o.iter().cycle().skip(1)) {
                let (dx, dy) = ((a.x - b.x).abs(), (a.y - b.y).abs());
                assert!(dx < 2e-3 || dy < 2e-3, "seed {seed}: {a:?}–{b:?}");
            }
        }
    }
}

/// A mixture's keys belong in its families; a family names its index; no mixture nests.
#[test]
fn bad_mixtures_name_their_field() {
    let field = |text: &str| Recipe::from_toml(text).unwrap_err().field;
    assert_eq!(field("min_gap = 0.5\n[[family]]\nmin_gap = 0.4"), "family");
    assert_eq!(
        field("[[family]]\nmin_gap = 0.4\n[[family]]\nobstacles = [9, 3]"),
        "family[1].obstacles"
    );
    assert_eq!(field("[[family]]\n[[family.family]]"), "family[0].family");
    assert_eq!(field("aligned = 1.5"), "aligned");
    let mixture = Recipe::from_toml("[[family]]\nmin_gap = 0.4\n[[family]]\n").unwrap();
    assert_eq!(mixture.family_of(4).min_gap, 0.4);
    assert_eq!(mixture.family_of(3).min_gap, 0.6);
}
