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
    let world = World::builtin("concave", &model).unwrap();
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

/// `run --legs 1-3,5 --out DIR` draws only those legs, in both figures and the report, and
/// names them in the legend; without `--legs`, every leg driven is drawn.
#[test]
fn run_legs_draws_only_the_chosen_legs() {
    let tmp = tempfile::tempdir().unwrap();
    let paths = |legs: Option<&str>| {
        let dir = tmp.path().join(legs.unwrap_or("all"));
        let out = dir.to_str().unwrap();
        let mut args = vec!["run", "--controller", "handcoded", "--world", "convex"];
        args.extend(["--out", out]);
        if let Some(spec) = legs {
            args.extend(["--legs", spec]);
        }
        assert_ok(&gatebot(tmp.path(), &args));
        let svg = std::fs::read_to_string(dir.join("trajectory.svg")).unwrap();
        let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
        assert!(dir.join("trajectory.png").is_file());
        let count = |s: &str| s.matches("class=\"path\"").count();
        assert_eq!(count(&svg), count(&html), "the report draws the same legs");
        let labels: Vec<String> = svg
            .lines()
            .filter(|l| l.contains("class=\"leg-label\""))
            .filter_map(|l| l.split('>').nth(1)?.split('<').next().map(String::from))
            .collect();
        (count(&svg), labels, svg)
    };
    let (n, labels, _) = paths(Some("1-3,5"));
    assert_eq!(n, 4);
    assert_eq!(labels, ["1", "2", "3", "5"]);
    let (all, labels, svg) = paths(None);
    assert_eq!(
        all, 64,
        "the hand-coded controller drives all 64 legs in convex"
    );
    assert_eq!(labels.len(), 64);
    assert!(
        svg.contains(">all 64<"),
        "the legend says all legs are drawn"
    );
}

/// `run --out DIR` ends saying what it wrote, as `map --out` does: every file, and no more;
/// with `--json` it prints the JSON alone.
#[test]
fn run_out_says_what_it_wrote() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, reality) in [("exact", false), ("real", true)] {
        let dir = tmp.path().join(name);
        let mut args = vec!["run", "--controller", "handcoded", "--world", "convex"];
        args.extend(["--out", dir.to_str().unwrap()]);
        if reality {
            args.push("--reality");
        }
        let out = gatebot(tmp.path(), &args);
        assert_ok(&out);
        let text = stdout(&out);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 2, "{text}");
        let files: Vec<&str> = lines[1]
            .strip_prefix("Wrote ")
            .and_then(|l| l.strip_suffix(&format!(" into {}/.", dir.display())))
            .unwrap_or_else(|| panic!("{text}"))
            .split(", ")
            .collect();
        let mut on_disk: Vec<String> = crate::common::files(&dir)
            .into_iter()
            .map(|(n, _)| n)
            .collect();
        let mut said: Vec<String> = files.iter().map(|f| f.to_string()).collect();
        on_disk.sort();
        said.sort();
        assert_eq!(said, on_disk, "{text}");
        assert_eq!(files.contains(&"transfer.svg"), reality, "{text}");
    }
    args_json_alone(tmp.path());
}

/// `run --out DIR --json` prints the JSON and nothing else.
fn args_json_alone(dir: &std::path::Path) {
    let out = dir.join("json");
    let o = gatebot(
        dir,
        &[
            "run",
            "--controller",
            "handcoded",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_ok(&o);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("stdout is JSON alone");
    assert_eq!(v["controller"], "handcoded");
}

/// A bad `--legs` is bad input: one line naming the flag and the reason, exit 2, before any
/// file is written.
#[test]
fn run_refuses_a_bad_legs_spec() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    for (spec, reason) in [
        ("0-8", "not in 1-64"),
        ("3-1", "backwards"),
        ("x", "not a leg number"),
    ] {
        let o = gatebot(
            tmp.path(),
            &[
                "run",
                "--controller",
                "handcoded",
                "--legs",
                spec,
                "--out",
                out.to_str().unwrap(),
            ],
        );
        crate::common::assert_one_line_error(&o, 2, &[&format!("--legs {spec}: "), reason]);
    }
    assert!(!out.exists());
    let o = gatebot(
        tmp.path(),
        &["evolve", "--generations", "1", "--legs", "1,,2"],
    );
    crate::common::assert_one_line_error(&o, 2, &["--legs 1,,2: ", "empty item"]);
}
