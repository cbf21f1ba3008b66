//! `gatebot reproduce`: the quick smoke test of the whole reproduction, its files and the
//! claims it must hold even when small, and the tiny plan's whole sim-to-real section (the
//! slow tier: `cargo test -- --ignored`); and, on the quick plan cut to two generations,
//! thread-count independence, resuming and refusing to overwrite (the fast tier).

use std::path::Path;

use serde_json::Value;

use crate::common::{assert_ok, code, gatebot, read_json, stderr};

fn quick(dir: &Path, out: &str, extra: &[&str]) -> Value {
    reproduce(dir, &[&["--quick", "--out", out], extra].concat())
}

/// The tiny plan: every experiment and random search, for seed 1 and 2 generations, with
/// the whole sim-to-real section (every world, level and reality seed: most of its time)
/// and without the on-line section (its full runs take about 30 CPU-minutes a seed).
fn tiny(dir: &Path, out: &str, extra: &[&str]) -> Value {
    let plan = [
        "--seeds",
        "1",
        "--generations",
        "2",
        "--online-seeds",
        "0",
        "--out",
        out,
    ];
    reproduce(dir, &[&plan[..], extra].concat())
}

/// The quick plan cut to 2 generations: its seeds 1 and 2, its small sim-to-real section.
fn quick_two(dir: &Path, out: &str, extra: &[&str]) -> Value {
    quick(dir, out, &[&["--generations", "2"], extra].concat())
}

/// `gatebot reproduce ARGS` (ending in `--out DIR`), and its reproduction.json.
fn reproduce(dir: &Path, args: &[&str]) -> Value {
    assert_ok(&gatebot(dir, &[&["reproduce"], args].concat()));
    let out = args[args.iter().position(|a| *a == "--out").unwrap() + 1];
    read_json(&dir.join(out).join("reproduction.json"))
}

/// Everything but the wall time, whether it was resumed, the thread count and the machine.
fn results(mut r: Value) -> Value {
    for key in ["seconds", "resumed", "threads", "machine"] {
        r.as_object_mut().unwrap().remove(key);
    }
    r
}

/// The quick plan runs every experiment for seeds 1 and 2, random search on both training
/// worlds, and writes the JSON, the Markdown, a self-contained HTML page and the figures.
#[test]
#[ignore = "slow tier (a quick reproduction, about 1.5 min on 2 cores): cargo test -- --ignored"]
fn quick_reproduction_writes_every_table_and_figure() {
    let tmp = tempfile::tempdir().unwrap();
    let r = quick(tmp.path(), "rq", &[]);
    let out = tmp.path().join("rq");
    assert_eq!(r["format"], "gatebot-reproduction");
    assert_eq!(r["model_version"], gatebot_core::MODEL_VERSION);
    let experiments = r["experiments"].as_array().unwrap();
    let names: Vec<&str> = experiments
        .iter()
        .map(|e| e["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "convex",
            "concave",
            "paper-fitness",
            "no-crossover",
            "no-elitism",
            "uniform-mutation",
            "rows-25",
            "rows-100",
            "several-worlds",
            "generated-1",
            "generated-redrawn",
            "concave-noise"
        ]
    );
    for e in experiments {
        let runs = e["runs"].as_array().unwrap();
        // the generalisation curve runs on the first seed only in the smoke test, and training
        // noise only in concave
        let seeds = if e["world"] == "generated" { 1 } else { 2 };
        assert_eq!(runs.len(), seeds, "{}", e["name"]);
        for run in runs {
            let generations = run["generations"].as_u64().unwrap();
            assert!((1..=60).contains(&generations), "{run}");
            // a generated run's numbers are its champion's, summed over 32 validation worlds
            let targets = if e["world"] == "generated" {
                64 * 32
            } else {
                64
            };
            assert!(run["reaches"].as_u64().unwrap() <= targets);
            let bits = run["best"].as_str().unwrap().len() as u64;
            assert_eq!(bits, e["ga"]["rows"].as_u64().unwrap() * 19);
        }
    }
    // random search spends at most the GA's budget of the same seed
    for search in r["random_search"].as_array().unwrap() {
        let world = search["world"].as_str().unwrap();
        let ga = experiments.iter().find(|e| e["name"] == world).unwrap();
        for (s, run) in search["runs"]
            .as_array()
            .unwrap()
            .iter()
            .zip(ga["runs"].as_array().unwrap())
        {
            assert_eq!(s["budget"], run["training_steps"]);
            assert!(s["steps"].as_u64().unwrap() <= s["budget"].as_u64().unwrap() + 64 * 400 * 64);
            assert!(s["evaluations"].as_u64().unwrap() >= 1);
        }
    }
    // the paper's Fig. 11 claim holds whatever the seeds: the hand-coded controller reaches
    // every target among convex obstacles and fails among concave ones
    let hand = |w: &str| {
        r["handcoded"]
            .as_array()
            .unwrap()
            .iter()
            .find(|h| h["world"] == w)
            .unwrap()["reaches"]
            .as_u64()
            .unwrap()
    };
    assert_eq!(hand("convex"), 64);
    assert!(hand("concave") < 64);
    // the unseen worlds' legs beside the input states met in training: per unseen world and
    // seed, failed legs through a new state are among the failed legs
    let states = &r["generalisation"]["input_states"];
    let sensed = states["sensed_in_training"].as_array().unwrap();
    assert_eq!(sensed.len(), 2);
    assert!(
        sensed
            .iter()
            .all(|n| (1..=256).contains(&n.as_u64().unwrap()))
    );
    let worlds = states["worlds"].as_array().unwrap();
    assert_eq!(worlds.len(), 7, "every world but concave");
    for w in worlds {
        let replay = r["generalisation"]["worlds"]
            .as_array()
            .unwrap()
            .iter()
            .find(|g| g["world"] == w["world"])
            .unwrap();
        let legs = replay["legs_reached"].as_array().unwrap();
        for (u, reached) in w["per_seed"].as_array().unwrap().iter().zip(legs) {
            let failed = u["failed"].as_u64().unwrap();
            assert_eq!(failed + reached.as_u64().unwrap(), 64, "{w}");
            assert!(u["failed_through_new"].as_u64().unwrap() <= failed, "{w}");
            assert!(
                u["reached_through_new"].as_u64().unwrap() <= 64 - failed,
                "{w}"
            );
        }
    }
    // beyond the paper: trained in four worlds, replayed in all eight
    let several = &r["several_worlds"];
    let trained: Vec<&str> = several["worlds"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|w| w["trained_in"] == true)
        .map(|w| w["world"].as_str().unwrap())
        .collect();
    assert_eq!(trained, ["concave", "complex", "centre6", "tall"]);
    assert_eq!(several["worlds"].as_array().unwrap().len(), 8);
    for key in [
        "unseen_percent_legs",
        "trained_percent_legs",
        "one_world_percent_legs_there",
    ] {
        assert!(
            (0.0..=100.0).contains(&several[key].as_f64().unwrap()),
            "{key}"
        );
    }
    // the same controllers minimized beyond the states met in training: at most as many rows
    let minimized = &r["generalisation"]["minimized_beyond_training"];
    for n in minimized["rows"].as_array().unwrap() {
        assert!((1..=50).contains(&n.as_u64().unwrap()), "{minimized}");
    }
    assert_eq!(minimized["worlds"].as_array().unwrap().len(), 7);
    let percent = minimized["unseen_percent_legs"].as_f64().unwrap();
    assert!((0.0..=100.0).contains(&percent));

    // beyond the paper: the generalisation curve, in the 16 worlds none of it trained in
    let curve = &r["generalisation_curve"];
    assert_eq!(curve["worlds"].as_array().unwrap().len(), 16);
    let points = curve["points"].as_array().unwrap();
    let trained: Vec<&str> = points
        .iter()
        .map(|p| p["trained_in"].as_str().unwrap())
        .collect();
    assert_eq!(trained, ["1 world", "8 drawn every 10"]);
    for p in points {
        let legs = p["legs"].as_array().unwrap();
        assert_eq!(legs.len(), 1, "one seed");
        let per_world: Vec<u64> = legs[0]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l.as_u64().unwrap())
            .collect();
        assert_eq!(per_world.len(), 16);
        let percent = per_world.iter().sum::<u64>() as f64 / 16.0 / 64.0 * 100.0;
        assert!(
            (p["legs_percent"][0].as_f64().unwrap() - percent).abs() < 1e-9,
            "{p}"
        );
        assert!(p["episodes_percent"][0].as_f64().unwrap() <= percent + 1e-9);
    }
    for key in ["handcoded_legs_percent", "one_world_legs_percent"] {
        assert!(
            (0.0..=100.0).contains(&curve[key].as_f64().unwrap()),
            "{key}"
        );
    }

    // beyond the paper: the controllers of concave, with and without training noise, and of
    // generated worlds, in reality at its default noise; each ratio is the legs kept
    let real = &r["sim_to_real"];
    assert_eq!(real["worlds"], serde_json::json!(["concave", "complex"]));
    assert_eq!(real["levels"], serde_json::json!([1.0]));
    let groups = real["experiments"].as_array().unwrap();
    let names: Vec<&str> = groups
        .iter()
        .map(|g| g["experiment"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["concave", "concave-noise", "generated-redrawn"]);
    for g in groups {
        let level = &g["levels"][0];
        let seeds = g["seeds"].as_array().unwrap().len();
        let legs = level["legs"].as_array().unwrap();
        assert_eq!(legs.len(), seeds, "{g}");
        for (per_world, ratio) in legs.iter().zip(level["ratio"].as_array().unwrap()) {
            let (mut exact, mut real) = (0, 0);
            for w in per_world.as_array().unwrap() {
                exact += w["exact"].as_u64().unwrap();
                let reached = w["real"].as_array().unwrap();
                assert_eq!(reached.len(), 1, "one reality seed");
                real += reached[0].as_u64().unwrap();
                assert!(reached[0].as_u64().unwrap() + w["real_hits"][0].as_u64().unwrap() <= 64);
            }
            assert_eq!(ratio.as_f64().unwrap(), real as f64 / exact as f64, "{g}");
        }
    }
    assert_eq!(real["figure"]["world"], "complex");

    // the paper's outlook: on-line in reality, model-based against model-free, with faults;
    // the quick plan's runs are a few legs of seed 1, too few to succeed
    let online = &r["online"];
    assert_eq!(online["world"], "concave");
    let configurations: Vec<&str> = online["configurations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["configuration"].as_str().unwrap())
        .collect();
    assert_eq!(
        configurations,
        [
            "model-based-none",
            "model-free-none",
            "model-based-blind",
            "model-based-stuck1",
            "model-based-motor",
            "model-based-blind-prior",
            "model-based-stuck1-prior",
            "model-based-motor-prior"
        ]
    );
    for c in online["configurations"].as_array().unwrap() {
        let runs = c["runs"].as_array().unwrap();
        assert_eq!(runs.len(), 1, "{c}");
        let run = &runs[0];
        assert_eq!(run["seed"], 1);
        assert!(run["real_legs"].as_u64().unwrap() >= 1, "{run}");
        assert_eq!(c["succeeded"], u64::from(run["succeeded"] == true));
        // a run that did not succeed bounds the median from below with what it drove
        let median = &c["median_real_motions"];
        assert_eq!(median["at_least"], run["succeeded"] != true);
        assert_eq!(
            median["value"].as_f64().unwrap(),
            run["real_motions"].as_f64().unwrap()
        );
        // to adapt is counted after a fault; from the prior, the robot may not need the model
        let name = c["configuration"].as_str().unwrap();
        assert_eq!(c["from_prior"], name.ends_with("-prior"), "{c}");
        assert_eq!(
            c["median_real_motions_to_adapt"].is_object(),
            !c["fault"].is_null(),
            "{c}"
        );
        let model_steps = run["model_robot_steps"].as_u64().unwrap();
        if c["from_prior"] == false {
            assert_eq!(c["mode"] == "model-based", model_steps > 0, "{c}");
        }
        // a model-based run's map, scored against the true world
        assert_eq!(
            c["mode"] == "model-based",
            run["map_agreement"].is_object(),
            "{c}"
        );
        for key in ["precision", "recall"] {
            let share = run["map_agreement"][key].as_f64().unwrap_or(0.0);
            assert!((0.0..=1.0).contains(&share), "{run}");
        }
        // a sensor fault's final controller is checked for reading the failed sensors
        let sensor_fault = c["fault"].as_str().is_some_and(|f| !f.starts_with("motor"));
        assert_eq!(run["ignores_failed"].is_boolean(), sensor_fault, "{c}");
    }

    let md = std::fs::read_to_string(out.join("reproduction.md")).unwrap();
    assert!(
        md.contains("9. Beyond the paper: from the simulator to the real world"),
        "{md}"
    );
    assert!(
        md.contains("10. The paper's outlook: on-line evolution"),
        "{md}"
    );
    assert!(
        md.contains("8. Beyond the paper: training in generated worlds"),
        "{md}"
    );
    assert!(md.contains("The paper's claims beside ours"), "{md}");
    assert!(
        md.contains("| no-crossover") || md.contains("| `no-crossover`"),
        "{md}"
    );
    assert!(md.contains(&format!("model version {}", gatebot_core::MODEL_VERSION)));
    for fig in [
        "fig6-convex",
        "fig7-map",
        "fig8-fitness",
        "fig9-concave",
        "fig10-complex",
        "fig11-handcoded",
        "fig-generalisation-curve",
        "fig10-real",
        "online-learned-map",
        "online-legs",
    ] {
        let file = out.join("figures").join(format!("{fig}.svg"));
        let svg = std::fs::read_to_string(&file).unwrap();
        assert!(svg.contains("<svg"), "{}", file.display());
        assert!(
            md.contains(&format!("](figures/{fig}.svg)")),
            "{fig} linked"
        );
    }
    let html = std::fs::read_to_string(out.join("reproduction.html")).unwrap();
    assert_eq!(html.matches("<svg").count(), 10, "every figure inline");
    for outside in ["http://", "https://", "src=", "<link"] {
        assert!(!html.contains(outside), "self-contained: {outside}");
    }
}

/// The full plan's sim-to-real section, on the tiny plan: every world of it, the three noise
/// levels and two reality seeds a world, for each experiment's controllers.
#[test]
#[ignore = "slow tier (the whole sim-to-real section, about 40 s on 2 cores): cargo test -- --ignored"]
fn tiny_reproduction_transfers_to_every_world_level_and_reality_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let real = &tiny(tmp.path(), "rt", &[])["sim_to_real"];
    assert_eq!(
        real["worlds"],
        serde_json::json!([
            "concave", "complex", "open4", "corridor", "centre6", "tall", "cross5"
        ])
    );
    assert_eq!(real["levels"], serde_json::json!([0.0, 1.0, 2.0]));
    for g in real["experiments"].as_array().unwrap() {
        assert_eq!(g["seeds"], serde_json::json!([1]), "{g}");
        for level in g["levels"].as_array().unwrap() {
            let per_world = level["legs"][0].as_array().unwrap();
            assert_eq!(per_world.len(), 7, "{g}");
            for w in per_world {
                assert_eq!(w["real"].as_array().unwrap().len(), 2, "two reality seeds");
            }
        }
    }
}

/// One thread with leg reuse or two without it (`--no-memo`) give the same numbers; and a
/// reproduction resumed after losing runs (and its write-up) ends with the same numbers too.
#[test]
fn reproduction_is_deterministic_and_resumable() {
    let tmp = tempfile::tempdir().unwrap();
    let one = quick_two(tmp.path(), "one", &["--threads", "1"]);
    let two = quick_two(tmp.path(), "two", &["--threads", "2", "--no-memo"]);
    assert_eq!(results(one.clone()), results(two));

    let dir = tmp.path().join("one");
    for lost in [
        "jobs/concave-seed1.json",
        "jobs/random-convex-seed1.json",
        "reproduction.json",
    ] {
        std::fs::remove_file(dir.join(lost)).unwrap();
    }
    assert_ok(&gatebot(tmp.path(), &["reproduce", "--resume", "one"]));
    let resumed = read_json(&dir.join("reproduction.json"));
    assert_eq!(
        (&one["resumed"], &resumed["resumed"]),
        (&false.into(), &true.into())
    );
    assert_eq!(results(one), results(resumed));
}

/// A directory holding a reproduction is not overwritten without --force; a broken job file
/// is bad input naming the file when resuming, and cleared by --force.
#[test]
fn reproduction_refuses_to_overwrite_and_names_broken_files() {
    let tmp = tempfile::tempdir().unwrap();
    quick_two(tmp.path(), "rq", &[]);
    let again = gatebot(tmp.path(), &["reproduce", "--quick", "--out", "rq"]);
    assert_eq!(code(&again), 2);
    assert!(stderr(&again).contains("--force"), "{}", stderr(&again));

    for seeds in ["0", "18446744073709551615"] {
        let o = gatebot(
            tmp.path(),
            &["reproduce", "--seeds", seeds, "--out", "none"],
        );
        assert_eq!(code(&o), 2, "--seeds {seeds}");
        assert!(
            stderr(&o).starts_with("gatebot: --seeds: "),
            "{}",
            stderr(&o)
        );
    }
    // a plan whose seeds repeat would run the same job twice at once
    let plan = tmp.path().join("rq/plan.json");
    let original = std::fs::read_to_string(&plan).unwrap();
    let mut repeated = read_json(&plan);
    repeated["seeds"] = serde_json::json!([1, 1]);
    std::fs::write(&plan, repeated.to_string()).unwrap();
    let o = gatebot(tmp.path(), &["reproduce", "--resume", "rq"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("seeds: must all differ"),
        "{}",
        stderr(&o)
    );
    std::fs::write(&plan, original).unwrap();

    std::fs::write(tmp.path().join("rq/jobs/convex-seed1.json"), "{\"run\": 1}").unwrap();
    let broken = gatebot(tmp.path(), &["reproduce", "--resume", "rq"]);
    assert_eq!(code(&broken), 2);
    let message = stderr(&broken);
    assert!(message.contains("convex-seed1.json"), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    // --force replaces the reproduction, broken runs and all
    quick_two(tmp.path(), "rq", &["--force"]);
}

/// The committed reproduction (`docs/reproduction.md`) was made by the current model: when
/// `MODEL_VERSION` moves, run `gatebot reproduce` and copy `reproduction.md` and `figures/`
/// into `docs/`.
#[test]
fn committed_reproduction_is_of_this_model_version() {
    let doc = std::fs::read_to_string(crate::common::repo_file("docs/reproduction.md")).unwrap();
    let stamp = format!("(model version {})", gatebot_core::MODEL_VERSION);
    assert!(
        doc.contains(&stamp),
        "docs/reproduction.md is not of model version {}: make it again with `gatebot \
         reproduce` and copy reproduction.md and figures/ into docs/",
        gatebot_core::MODEL_VERSION
    );
    assert!(
        !doc.contains("--quick"),
        "the committed reproduction is a full run"
    );
    for line in doc.lines().filter(|l| l.starts_with("![")) {
        let file = line.split("](").nth(1).unwrap().trim_end_matches(')');
        assert!(
            crate::common::repo_file(&format!("docs/{file}")).exists(),
            "docs/reproduction.md links {file}, which is not committed"
        );
    }
}
