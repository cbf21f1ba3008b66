//! `gatebot online`: its JSON has SPEC §5's fields, `--out` writes what its help says, the
//! same seed gives the same run on 1 and 2 threads, and a bad fault is one line, exit 2.

use crate::common::{assert_ok, assert_one_line_error, gatebot, read_json, stdout};

/// A short model-based run in `convex`: 6 legs, 2 generations per update.
const SHORT: [&str; 9] = [
    "online",
    "--world",
    "convex",
    "--max-legs",
    "6",
    "--generations-per-update",
    "2",
    "--fault",
    "blind:F,FL@leg=3",
];

#[test]
fn a_short_run_reports_the_spec_fields_the_same_on_any_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |threads: &str| {
        let mut args = SHORT.to_vec();
        args.extend(["--json", "--threads", threads]);
        let out = gatebot(tmp.path(), &args);
        assert_ok(&out);
        let mut v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
        let fields = v.as_object_mut().unwrap();
        for timing in ["seconds", "model_seconds_per_real_motion"] {
            assert!(fields.remove(timing).unwrap().as_f64().unwrap() >= 0.0);
        }
        v
    };
    let one = run("1");
    for field in [
        "real_motions",
        "real_hits",
        "model_evaluations",
        "model_robot_steps",
        "legs_to_first_success",
        "real_motions_to_recover",
        "real_motions_to_adapt",
        "real_seconds_to_adapt",
        "real_seconds_to_recover",
        "legs_lost_after_onset",
    ] {
        assert!(one.get(field).is_some(), "{field} missing");
    }
    assert_eq!(one["real_legs"], 6);
    assert_eq!(one["fault"], "blind:FL,F@leg=3");
    assert_eq!(one["fault_onset"]["leg"], 3);
    // a sensor fault: whether the final controller still reads the failed sensors
    assert!(one["ignores_failed"].is_boolean());
    for key in ["map_precision", "map_recall"] {
        let share = one[key].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&share), "{key}: {share}");
    }
    assert!(one["real_motions"].as_u64().unwrap() >= 6);
    // reality's encoders err: the believed pose ends each leg off the true one
    let drift = &one["odometry_drift_m"];
    let (median, max) = (
        drift["median"].as_f64().unwrap(),
        drift["max"].as_f64().unwrap(),
    );
    assert!(0.0 < median && median <= max, "{drift}");
    assert!(one["model_evaluations"].as_u64().unwrap() > 0);
    assert_eq!(one["controller"]["format"], "gatebot-controller");
    assert_eq!(run("2"), one);
    // and without leg reuse in the model, the same bits
    let mut args = SHORT.to_vec();
    args.extend(["--json", "--no-memo"]);
    let out = gatebot(tmp.path(), &args);
    assert_ok(&out);
    let mut v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    for timing in ["seconds", "model_seconds_per_real_motion"] {
        v.as_object_mut().unwrap().remove(timing);
    }
    assert_eq!(v, one);
}

/// The text summary puts each clause on a line of its own, the time last; model-free, which
/// has no model, says nothing of time in the model.
#[test]
fn the_summary_ends_with_the_time_on_a_line_of_its_own() {
    let tmp = tempfile::tempdir().unwrap();
    let out = gatebot(tmp.path(), &SHORT);
    assert_ok(&out);
    let text = stdout(&out);
    let lines: Vec<&str> = text.lines().collect();
    let model = lines
        .iter()
        .find(|l| l.starts_with("  in the model: "))
        .unwrap();
    assert!(
        model.ends_with(" downloads") || model.ends_with(" download"),
        "{text}"
    );
    let last = lines.last().unwrap();
    assert!(
        last.starts_with("  took ") && last.ends_with(" ms in the model per real motion"),
        "{text}"
    );
    let free = [
        "online",
        "--model-free",
        "--world",
        "convex",
        "--max-legs",
        "64",
    ];
    let out = gatebot(tmp.path(), &free);
    assert_ok(&out);
    let text = stdout(&out);
    let last = text.lines().last().unwrap();
    assert!(
        last.starts_with("  took ") && last.ends_with(" s"),
        "{text}"
    );
    assert!(!text.contains("in the model"), "{text}");
}

#[test]
fn out_writes_the_run_its_figures_and_every_download() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("on");
    let mut args = SHORT.to_vec();
    args.extend(["--out", dir.to_str().unwrap()]);
    let out = gatebot(tmp.path(), &args);
    assert_ok(&out);
    // it ends saying what it wrote, as `map --out` and `bench --out` do
    let text = stdout(&out);
    let last = text.lines().last().unwrap();
    let files = last
        .strip_prefix("Wrote ")
        .and_then(|l| l.strip_suffix(&format!(" into {}/.", dir.display())))
        .unwrap_or_else(|| panic!("{text}"));
    assert_eq!(files.split(", ").count(), 9, "{last}");
    for f in files.split(", ") {
        assert!(dir.join(f).is_file(), "{f} said written: {last}");
    }
    for f in [
        "online.json",
        "controller.json",
        "downloads.json",
        "trajectory.csv",
        "learned-world.toml",
        "learned-map.svg",
        "learned-map.png",
        "legs.svg",
        "legs.png",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let summary = read_json(&dir.join("online.json"));
    let downloads = read_json(&dir.join("downloads.json"));
    assert_eq!(
        downloads.as_array().unwrap().len() as u64,
        summary["downloads"].as_u64().unwrap()
    );
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    assert_eq!(
        csv.lines().count() as u64 - 1,
        summary["real_motions"].as_u64().unwrap()
    );
    // the learned world is a world file `run` reads, and the final controller a controller
    // file
    let learned = dir.join("learned-world.toml");
    let args = [
        "run",
        "--controller",
        "handcoded",
        "--world",
        learned.to_str().unwrap(),
    ];
    assert_ok(&gatebot(tmp.path(), &args));
    let controller = dir.join("controller.json");
    let args = [
        "run",
        "--controller",
        controller.to_str().unwrap(),
        "--json",
    ];
    assert_ok(&gatebot(tmp.path(), &args));
    // a second run into the same directory is refused without --force
    let again = gatebot(tmp.path(), &args_with_out(&dir));
    assert_eq!(again.status.code(), Some(2));
}

fn args_with_out(dir: &std::path::Path) -> Vec<&str> {
    let mut args = SHORT.to_vec();
    args.extend(["--out", dir.to_str().unwrap()]);
    args
}

#[test]
fn a_bad_fault_is_one_line_naming_what_is_wrong() {
    let tmp = tempfile::tempdir().unwrap();
    for (fault, words) in [
        ("melt:F@leg=3", ["--fault", "unknown kind `melt`"]),
        ("blind:F,EYE@leg=3", ["--fault", "no sensor `EYE`"]),
        ("blind:F@leg=99", ["--fault", "after the run's end"]),
        ("stuck1:R@step=999999", ["--fault", "after the run's end"]),
        ("motor:left=2@leg=1", ["--fault", "fault.wheels"]),
        ("blind:F", ["--fault", "fault.onset"]),
    ] {
        let args = ["online", "--max-legs", "6", "--fault", fault];
        assert_one_line_error(&gatebot(tmp.path(), &args), 2, &words);
    }
    // model-free tries a controller on 64 legs: fewer is no run
    let args = ["online", "--model-free", "--max-legs", "20"];
    let words = ["--max-legs", "at least 64"];
    assert_one_line_error(&gatebot(tmp.path(), &args), 2, &words);
}

/// An odometry parameter of `[reality]` out of its range is one line naming it, exit 2.
#[test]
fn an_odometry_parameter_out_of_range_is_one_line_naming_it() {
    let tmp = tempfile::tempdir().unwrap();
    for (table, words) in [
        ("wheel_slip = 1.5", ["reality.wheel_slip", "0..=1"]),
        (
            "encoder_scale_sd = -0.1",
            ["reality.encoder_scale_sd", "≥ 0"],
        ),
        (
            "encoder_noise_sd = nan",
            ["reality.encoder_noise_sd", "≥ 0"],
        ),
    ] {
        let config = crate::common::write(tmp.path(), "c.toml", &format!("[reality]\n{table}\n"));
        let args = ["online", "--max-legs", "2", "--config", &config];
        assert_one_line_error(&gatebot(tmp.path(), &args), 2, &words);
    }
}
