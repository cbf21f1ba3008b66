//! `gatebot run`: replaying the hand-coded controller and an evolved one (SPEC §4).

use crate::common::{assert_ok, gatebot, stdout};

/// The keys the summary of `run --json` has at least.
const KEYS: [&str; 5] = ["world", "reaches", "steps", "outcome", "fitness"];

fn summary(dir: &std::path::Path, controller: &str) -> serde_json::Value {
    let o = gatebot(
        dir,
        &[
            "run",
            "--controller",
            controller,
            "--world",
            "convex",
            "--json",
        ],
    );
    assert_ok(&o);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("stdout is JSON");
    for key in KEYS {
        assert!(!v[key].is_null(), "summary lacks {key}: {v}");
    }
    assert_eq!(v["world"], "convex");
    let outcome = v["outcome"].as_str().unwrap();
    assert!(["done", "hit", "stuck"].contains(&outcome), "{outcome}");
    let (reaches, fitness) = (
        v["reaches"].as_u64().unwrap(),
        v["fitness"].as_f64().unwrap(),
    );
    assert!(reaches <= 64);
    assert!(
        fitness >= reaches as f64 && fitness <= reaches as f64 + 1.0,
        "{v}"
    );
    v
}

/// `run --controller handcoded --world convex --json` prints the summary, the same each time.
#[test]
fn handcoded_summary() {
    let tmp = tempfile::tempdir().unwrap();
    let first = summary(tmp.path(), "handcoded");
    assert!(first["steps"].as_u64().unwrap() > 0);
    assert_eq!(summary(tmp.path(), "handcoded"), first, "deterministic");
}

/// An evolved best.json replays, and scores what the run recorded for it.
#[test]
fn evolved_controller_replays() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    assert_ok(&gatebot(
        tmp.path(),
        &[
            "evolve",
            "--generations",
            "3",
            "--out",
            out.to_str().unwrap(),
        ],
    ));
    let best = out.join("best.json");
    let v = summary(tmp.path(), best.to_str().unwrap());
    let file = crate::common::read_json(&best);
    assert_eq!(v["reaches"], file["reaches"]);
    assert_eq!(v["steps"], file["steps"]);
    assert_eq!(v["outcome"], file["outcome"]);
}

/// The built-in `concave` world's task and the hand-coded controller.
fn concave_and_handcoded() -> (
    gatebot_core::sim::task::Task,
    gatebot_core::sim::task::Controller,
) {
    use gatebot_core::sim::params::ModelParams;
    use gatebot_core::sim::task::{Controller, Task};
    use gatebot_core::sim::world::World;
    let model = ModelParams::default();
    let world = World::builtin("concave", &model).unwrap().unwrap();
    let hand = Controller::from_pla(&gatebot_core::ehw::handcoded::pla()).unwrap();
    (Task::new(world, model).unwrap(), hand)
}

/// `map --world W` fades in map-full exactly the states the controller never senses in W's
/// 64 legs (and the legend's sample); without `--world` nothing is faded.
#[test]
fn map_with_a_world_fades_the_states_never_sensed_there() {
    let tmp = tempfile::tempdir().unwrap();
    let veils = |args: &[&str]| {
        let dir = tmp.path().join(args.len().to_string());
        let out = dir.to_str().unwrap();
        let mut all = vec!["map", "--controller", "handcoded", "--out", out];
        all.extend(args);
        assert_ok(&gatebot(tmp.path(), &all));
        let svg = std::fs::read_to_string(dir.join("map-full.svg")).unwrap();
        (svg.matches("class=\"unsensed\"").count(), svg)
    };
    let (task, hand) = concave_and_handcoded();
    let sensed = task.states_sensed(&hand).count();
    assert!(sensed > 0 && sensed < 256, "{sensed}");
    let (n, svg) = veils(&["--world", "concave"]);
    assert_eq!(n, 256 - sensed + 1);
    assert!(svg.contains("never sensed in concave"));
    assert_eq!(veils(&[]).0, 0);
}

/// `run --json` also counts the 64 legs driven on their own and the input states sensed in
/// them, as the library does.
#[test]
fn run_counts_the_legs_driven_on_their_own() {
    let tmp = tempfile::tempdir().unwrap();
    let o = gatebot(
        tmp.path(),
        &[
            "run",
            "--controller",
            "handcoded",
            "--world",
            "concave",
            "--json",
        ],
    );
    assert_ok(&o);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let (task, hand) = concave_and_handcoded();
    assert_eq!(v["legs"], task.assess(&hand).legs);
    assert_eq!(v["input_states"], task.states_sensed(&hand).count());
    assert!(
        v["legs"].as_u64().unwrap() > v["reaches"].as_u64().unwrap(),
        "{v}"
    );
}
