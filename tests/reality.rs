//! Reality and training for it: `gatebot run --reality` (the episode and its legs in the
//! physics stand-in for the real world, reported with the same fields as in the exact
//! simulator), `assess --reality` (the transfer ratio), the `[reality]` table, and `evolve
//! --train-noise` (deterministic on any thread count, and through a resume).

use crate::common::{assert_ok, assert_same_files, code, gatebot, stderr, stdout, write};

fn run_json(dir: &std::path::Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "run",
        "--controller",
        "handcoded",
        "--world",
        "convex",
        "--json",
    ];
    args.extend(extra);
    let out = gatebot(dir, &args);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    serde_json::from_str(&stdout(&out)).unwrap()
}

#[test]
fn reality_reports_the_same_fields_and_is_the_same_from_the_same_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let exact = run_json(tmp.path(), &[]);
    let real = run_json(tmp.path(), &["--reality", "--noise", "1", "--seed", "4"]);
    for field in [
        "reaches",
        "steps",
        "outcome",
        "fitness",
        "legs",
        "input_states",
    ] {
        assert!(real.get(field).is_some(), "{field}: {real}");
    }
    assert_eq!(real["reality"], true);
    assert_eq!(
        (real["noise"].as_u64(), real["seed"].as_u64()),
        (Some(1), Some(4))
    );
    assert!(exact.get("reality").is_none());
    // the hand-coded controller completes convex's legs in reality too (measured: 64 of 64)
    assert!(real["legs"].as_u64().unwrap() >= 60, "{real}");
    assert_ne!(
        real["steps"], exact["steps"],
        "reality is not the exact simulator"
    );
    let again = run_json(tmp.path(), &["--reality", "--noise", "1", "--seed", "4"]);
    assert_eq!(real, again);
}

/// `run --reality` says in its line that it ran in reality, at which noise and seed; the
/// exact simulator's line says nothing of reality.
#[test]
fn the_reality_line_names_reality_its_noise_and_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let line = |extra: &[&str]| {
        let mut args = vec!["run", "--controller", "handcoded", "--world", "convex"];
        args.extend(extra);
        let out = gatebot(tmp.path(), &args);
        assert_ok(&out);
        stdout(&out)
    };
    let real = line(&["--reality", "--noise", "2", "--seed", "4"]);
    assert!(
        real.starts_with("handcoded in convex, in reality (noise 2, seed 4): "),
        "{real}"
    );
    let exact = line(&[]);
    assert!(exact.starts_with("handcoded in convex: "), "{exact}");
    assert!(!exact.contains("reality"), "{exact}");
}

#[test]
fn noise_is_0_1_or_2_and_only_with_reality() {
    let tmp = tempfile::tempdir().unwrap();
    for extra in [
        &["--reality", "--noise", "3"][..],
        &["--noise", "1"][..],
        &["--seed", "2"][..],
    ] {
        let mut args = vec!["run", "--controller", "handcoded"];
        args.extend(extra);
        let out = gatebot(tmp.path(), &args);
        assert_eq!(code(&out), 2, "{extra:?}");
        assert_eq!(stderr(&out).lines().count(), 1, "{}", stderr(&out));
    }
}

#[test]
fn assess_reality_gives_each_worlds_transfer_ratio_over_the_seeds() {
    let tmp = tempfile::tempdir().unwrap();
    let args = [
        "assess",
        "--controller",
        "handcoded",
        "--worlds",
        "convex,concave",
        "--reality",
        "--seeds",
        "2",
        "--json",
    ];
    let out = gatebot(tmp.path(), &args);
    assert_ok(&out);
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(
        (v["reality"].as_bool(), v["noise"].as_u64()),
        (Some(true), Some(1))
    );
    let (mut exact, mut real) = (0.0, 0.0);
    for w in v["worlds"].as_array().unwrap() {
        let legs: Vec<f64> = w["reality_legs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["legs"].as_f64().unwrap())
            .collect();
        assert_eq!(legs.len(), 2, "{w}");
        let mean = (legs[0] + legs[1]) / 2.0;
        let e = w["exact_legs"].as_f64().unwrap();
        assert_eq!(w["reality_mean"].as_f64(), Some(mean), "{w}");
        assert_eq!(w["transfer"].as_f64(), Some(mean / e), "{w}");
        (exact, real) = (exact + e, real + mean);
    }
    // the hand-coded controller completes every leg of convex in the exact simulator
    assert_eq!(v["worlds"][0]["exact_legs"], 64);
    assert_eq!(v["transfer"].as_f64(), Some(real / exact));
    // the table says the same
    let text = stdout(&gatebot(tmp.path(), &args[..args.len() - 1]));
    assert!(
        text.contains(&format!("transfer ratio {:.2}", real / exact)),
        "{text}"
    );
}

#[test]
fn the_reality_table_of_the_config_changes_reality() {
    let tmp = tempfile::tempdir().unwrap();
    let base = run_json(tmp.path(), &["--reality", "--noise", "0"]);
    let defaults = write(tmp.path(), "defaults.toml", "[reality]\nmass = 2.0\n");
    let same = run_json(
        tmp.path(),
        &["--reality", "--noise", "0", "--config", &defaults],
    );
    assert_eq!(same, base, "the defaults written out are the defaults");
    let slow = write(
        tmp.path(),
        "slow.toml",
        "[reality]\nmotor_time_constant = 0.2\n",
    );
    let other = run_json(
        tmp.path(),
        &["--reality", "--noise", "0", "--config", &slow],
    );
    assert_ne!(
        other["steps"], base["steps"],
        "a slower motor is another reality"
    );
    // the exact simulator reads the same file and lets the table be
    let exact = run_json(tmp.path(), &["--config", &slow]);
    assert_eq!(exact, run_json(tmp.path(), &[]));
}

/// Evolves with training noise into `dir`; the extra flags after.
fn evolve_noisy(tmp: &std::path::Path, dir: &str, extra: &[&str]) {
    let mut args = vec![
        "evolve",
        "--world",
        "concave",
        "--train-noise",
        "1",
        "--out",
        dir,
    ];
    args.extend(extra);
    assert_ok(&gatebot(tmp, &args));
}

#[test]
fn training_noise_gives_the_same_run_on_any_thread_count_and_through_a_resume() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path();
    evolve_noisy(p, "one", &["--generations", "6", "--threads", "1"]);
    evolve_noisy(p, "two", &["--generations", "6", "--threads", "2"]);
    assert_same_files(&p.join("one"), &p.join("two"));
    evolve_noisy(p, "resumed", &["--generations", "3"]);
    let args = ["evolve", "--resume", "resumed", "--generations", "6"];
    assert_ok(&gatebot(p, &args));
    assert_same_files(&p.join("one"), &p.join("resumed"));
    // and it is not the exact run
    assert_ok(&gatebot(
        p,
        &[
            "evolve",
            "--world",
            "concave",
            "--generations",
            "6",
            "--out",
            "exact",
        ],
    ));
    let csv = |d: &str| std::fs::read_to_string(p.join(d).join("generations.csv")).unwrap();
    assert_ne!(csv("one"), csv("exact"));
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p.join("one/run.json")).unwrap()).unwrap();
    assert_eq!(run["config"]["train"]["noise"], 1.0);
}

#[test]
fn a_training_noise_out_of_range_is_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    for level in ["-1", "5", "nan", "x"] {
        let out = gatebot(
            tmp.path(),
            &["evolve", "--train-noise", level, "--generations", "1"],
        );
        assert_eq!(code(&out), 2, "{level}");
        assert_eq!(stderr(&out).lines().count(), 1, "{}", stderr(&out));
        assert!(
            !tmp.path().join("runs").exists(),
            "{level}: nothing written"
        );
    }
}

#[test]
fn run_reality_out_draws_the_exact_episode_beside_realitys() {
    let tmp = tempfile::tempdir().unwrap();
    let args = [
        "run",
        "--controller",
        "handcoded",
        "--reality",
        "--legs",
        "1-4",
        "--out",
        "out",
    ];
    assert_ok(&gatebot(tmp.path(), &args));
    let out = tmp.path().join("out");
    let svg = std::fs::read_to_string(out.join("transfer.svg")).unwrap();
    assert!(svg.contains("handcoded, exact simulator"), "the left title");
    assert!(
        svg.contains("handcoded, reality (noise 1, seed 1)"),
        "the right title"
    );
    assert!(
        std::fs::read(out.join("transfer.png"))
            .unwrap()
            .starts_with(b"\x89PNG")
    );
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(report.contains(r#"<figure id="transfer">"#));
    // in the exact simulator there is no transfer figure
    assert_ok(&gatebot(
        tmp.path(),
        &["run", "--controller", "handcoded", "--out", "exact"],
    ));
    assert!(!tmp.path().join("exact/transfer.svg").exists());
}
