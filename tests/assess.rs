//! `gatebot assess`: a controller's legs and episodes in many worlds, and training in many
//! worlds from the command line (`evolve --worlds`).

use crate::common::{assert_ok, assert_one_line_error, gatebot, read_json, repo_file, stdout};

/// The JSON of `assess` agrees world by world with `run --json`, and its means are theirs.
#[test]
fn assess_agrees_with_run() {
    let tmp = tempfile::tempdir().unwrap();
    let test = repo_file("worlds/test");
    let list = format!("concave,{}", test.display());
    let o = gatebot(
        tmp.path(),
        &[
            "assess",
            "--controller",
            "handcoded",
            "--worlds",
            &list,
            "--json",
        ],
    );
    assert_ok(&o);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let worlds = v["worlds"].as_array().unwrap();
    assert_eq!(worlds.len(), 6, "concave and the five test worlds");
    let mut legs = 0.0;
    for w in worlds {
        let source = w["source"].as_str().unwrap();
        let r = gatebot(
            tmp.path(),
            &[
                "run",
                "--controller",
                "handcoded",
                "--world",
                source,
                "--json",
            ],
        );
        let run: serde_json::Value = serde_json::from_str(&stdout(&r)).unwrap();
        for field in [
            "world",
            "legs",
            "reaches",
            "outcome",
            "steps",
            "input_states",
        ] {
            assert_eq!(w[field], run[field], "{source}: {field}");
        }
        legs += w["legs"].as_f64().unwrap();
    }
    assert_eq!(v["mean"]["legs"].as_f64().unwrap(), legs / 6.0);
    // concave's shallow U stops the hand-coded controller (the paper's Fig. 11)
    assert_eq!(
        (worlds[0]["world"].as_str(), worlds[0]["outcome"].as_str()),
        (Some("concave"), Some("stuck"))
    );
}

/// A `--worlds` list naming a missing file is one line, exit 2, for assess and for evolve.
#[test]
fn a_missing_world_in_the_list_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let list = "convex,nowhere/missing.toml";
    assert_one_line_error(
        &gatebot(
            tmp.path(),
            &["assess", "--controller", "handcoded", "--worlds", list],
        ),
        2,
        &["nowhere/missing.toml"],
    );
    assert_one_line_error(
        &gatebot(
            tmp.path(),
            &["evolve", "--worlds", list, "--generations", "2"],
        ),
        2,
        &["nowhere/missing.toml"],
    );
    assert!(!tmp.path().join("runs").exists());
    assert_one_line_error(
        &gatebot(
            tmp.path(),
            &[
                "assess",
                "--controller",
                "handcoded",
                "--worlds",
                "convex,nope",
            ],
        ),
        2,
        &["--worlds nope", "no such file or built-in world"],
    );
}

/// `evolve --worlds generated` writes its run under runs/generated-seedN/ with the worlds it
/// drew, which run.json lists; the same run on 1 and 2 threads writes the same files.
#[test]
fn evolve_in_generated_worlds() {
    let tmp = tempfile::tempdir().unwrap();
    let config = crate::common::write(
        tmp.path(),
        "c.toml",
        "[train]\nworlds = 2\nredraw_every = 2\n",
    );
    let run = |threads: &str, out: &str| {
        let args = [
            "evolve",
            "--worlds",
            "generated",
            "--seed",
            "4",
            "--generations",
            "5",
            "--config",
            &config,
            "--threads",
            threads,
            "--out",
            out,
        ];
        assert_ok(&gatebot(tmp.path(), &args));
    };
    run("1", "runs/generated-seed4");
    let dir = tmp.path().join("runs/generated-seed4");
    let v = read_json(&dir.join("run.json"));
    assert_eq!(v["training"]["kind"], "generated");
    // the kept controller is scored in the 32 validation worlds, which chose it
    assert_eq!(v["summary"]["worlds"], 32);
    assert_eq!(v["summary"]["targets"], 2048);
    // generations 0-1, 2-3 and 4 have draws of their own: 6 worlds
    let listed: Vec<&str> = v["training"]["worlds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert_eq!(listed.len(), 6, "{listed:?}");
    for file in &listed {
        let path = dir.join(file);
        assert_ok(&gatebot(
            tmp.path(),
            &["worlds", "--check", path.to_str().unwrap(), "--strict"],
        ));
    }
    run("2", "two");
    let two = tmp.path().join("two");
    let kept = |d: &std::path::Path| {
        crate::common::files(d)
            .into_iter()
            .filter(|(n, _)| n.ends_with(".csv") || n == "best.json")
            .collect::<Vec<_>>()
    };
    assert_eq!(kept(&two), kept(&dir));
    assert_eq!(
        crate::common::files(&two.join("worlds")),
        crate::common::files(&dir.join("worlds"))
    );
}

/// `evolve --worlds A,B` trains in both: the run's name joins them, reaches are of 128.
#[test]
fn evolve_in_listed_worlds() {
    let tmp = tempfile::tempdir().unwrap();
    let args = ["evolve", "--worlds", "convex,open4", "--generations", "3"];
    assert_ok(&gatebot(tmp.path(), &args));
    let v = read_json(&tmp.path().join("runs/convex+open4-seed1/run.json"));
    assert_eq!(
        v["training"]["worlds"],
        serde_json::json!(["convex", "open4"])
    );
    assert_eq!(v["summary"]["targets"], 128);
}
