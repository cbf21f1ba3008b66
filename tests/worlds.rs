//! `gatebot worlds`: listing the built-in worlds and checking a world file.

use crate::common::{assert_ok, gatebot, repo_file, stdout, write};

/// `worlds` lists every world a user can name, under its group's heading: the paper's, the
/// test worlds, the hand-made held-out worlds.
#[test]
fn lists_every_world_by_group() {
    let tmp = tempfile::tempdir().unwrap();
    let o = gatebot(tmp.path(), &["worlds"]);
    assert_ok(&o);
    let listed: Vec<String> = stdout(&o)
        .lines()
        .map(|l| match l.strip_prefix("  ") {
            Some(world) => world.split_whitespace().next().unwrap().to_string(),
            None => l.to_string(),
        })
        .collect();
    let expected = [
        "the paper's worlds:",
        "convex",
        "concave",
        "complex",
        "test worlds:",
        "open4",
        "corridor",
        "centre6",
        "tall",
        "cross5",
        "held-out worlds:",
        "small3",
        "open4x5",
        "wall5",
        "tees6x4",
        "clutter6x5",
        "zigzag3.5x6",
        "pockets7x5",
        "wide8x6",
    ];
    assert_eq!(listed, expected);
}

/// `worlds --json` gives every world its group, beside the fields it always had; a checked
/// file has none.
#[test]
fn json_lists_every_world_with_its_group() {
    let tmp = tempfile::tempdir().unwrap();
    let o = gatebot(tmp.path(), &["worlds", "--json"]);
    assert_ok(&o);
    let rows: Vec<serde_json::Value> = serde_json::from_str(&stdout(&o)).unwrap();
    let groups: Vec<(&str, &str)> = rows
        .iter()
        .map(|r| (r["name"].as_str().unwrap(), r["group"].as_str().unwrap()))
        .collect();
    assert_eq!(groups.len(), 16);
    assert_eq!(groups[0], ("convex", "paper"));
    assert_eq!(groups[3], ("open4", "test"));
    assert_eq!(groups[15], ("wide8x6", "holdout"));
    for field in [
        "source",
        "arena",
        "obstacles",
        "start",
        "target",
        "restarts",
    ] {
        assert!(rows.iter().all(|r| r.get(field).is_some()), "{field}");
    }
    let file = repo_file("worlds/convex.toml");
    let o = gatebot(
        tmp.path(),
        &["worlds", "--check", file.to_str().unwrap(), "--json"],
    );
    assert_ok(&o);
    let rows: Vec<serde_json::Value> = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(rows[0]["group"].is_null(), "{}", rows[0]);
}

/// `worlds --check worlds/convex.toml` accepts the shipped file.
#[test]
fn check_accepts_shipped_world() {
    let tmp = tempfile::tempdir().unwrap();
    for name in ["convex", "concave", "complex"] {
        let path = repo_file(&format!("worlds/{name}.toml"));
        let o = gatebot(tmp.path(), &["worlds", "--check", path.to_str().unwrap()]);
        assert_ok(&o);
        assert!(
            stdout(&o).starts_with(&format!("ok: {name} ")),
            "{name}: {}",
            stdout(&o)
        );
    }
}

/// A world whose start is walled off from its target loads with a warning (every leg would
/// be stuck), and is refused with `--strict`.
#[test]
fn check_warns_of_a_target_walled_off_from_the_start() {
    let tmp = tempfile::tempdir().unwrap();
    let text = "arena = { width = 4.0, height = 4.0 }\nstart = { x = 0.4, y = 0.4 }\n\
                target = { x = 2.0, y = 3.5 }\n[[obstacle]]\npoints = [[0.0, 2.0], [4.0, 2.0], \
                [4.0, 2.3], [0.0, 2.3]]\n";
    let world = write(tmp.path(), "walled.toml", text);
    let o = gatebot(tmp.path(), &["worlds", "--check", &world]);
    assert_ok(&o);
    // valid, but not "ok": every leg would end stuck
    assert!(
        stdout(&o).starts_with("valid, with 1 warning: walled "),
        "{}",
        stdout(&o)
    );
    let err = crate::common::stderr(&o);
    assert_eq!(
        err.trim_end(),
        format!(
            "gatebot: warning: {world}: target: walled off from the start: no gap the robot \
             fits through leads there, so every leg ends stuck"
        )
    );
    crate::common::assert_one_line_error(
        &gatebot(tmp.path(), &["worlds", "--check", &world, "--strict"]),
        2,
        &[&world, "target: walled off from the start"],
    );
}

/// A world that breaks a rule loads with one warning per broken rule (exit 0), and is refused
/// with `--strict` (exit 2, one line naming the file and the obstacle).
#[test]
fn check_warns_of_broken_rules_and_strict_refuses() {
    let tmp = tempfile::tempdir().unwrap();
    let text = "arena = { width = 4.0, height = 4.0 }\nstart = { x = 0.4, y = 0.4 }\n\
                target = { x = 1.5, y = 0.6 }\n[[obstacle]]\npoints = [[1.0, 1.0], [2.0, 1.0], \
                [2.0, 1.6], [1.8, 1.6], [1.8, 1.2], [1.2, 1.2], [1.2, 1.6], [1.0, 1.6]]\n\
                [[obstacle]]\npoints = [[3.0, 3.0], [3.5, 3.0], [3.25, 3.3]]\n";
    let world = write(tmp.path(), "trap.toml", text);
    let o = gatebot(tmp.path(), &["worlds", "--check", &world]);
    assert_ok(&o);
    assert!(
        stdout(&o).starts_with("valid, with 4 warnings: trap "),
        "{}",
        stdout(&o)
    );
    let warnings: Vec<String> = crate::common::stderr(&o)
        .lines()
        .filter(|l| l.contains("warning"))
        .map(String::from)
        .collect();
    // the U opens away from the target; the triangle's corners are 50.2°, 50.2° and 79.6°
    assert_eq!(warnings.len(), 4, "{warnings:?}");
    assert!(warnings[3].contains("obstacle[1].points[2]: a 79.6° corner"));
    assert!(warnings[0].contains("obstacle[0]") && warnings[0].contains("away from the target"));
    crate::common::assert_one_line_error(
        &gatebot(tmp.path(), &["worlds", "--check", &world, "--strict"]),
        2,
        &[&world, "obstacle[0]", "and 3 more"],
    );
    let good = repo_file("worlds/concave.toml");
    assert_ok(&gatebot(
        tmp.path(),
        &["worlds", "--check", good.to_str().unwrap(), "--strict"],
    ));
}

/// `worlds --generate 3 --out DIR` writes three world files that check clean and read back;
/// the same command again is refused without --force, and gives the same files with it.
#[test]
fn generate_writes_worlds_that_check() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("gen");
    let args = [
        "worlds",
        "--generate",
        "3",
        "--seed",
        "7",
        "--out",
        out.to_str().unwrap(),
    ];
    assert_ok(&gatebot(tmp.path(), &args));
    let files = crate::common::files(&out);
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["gen-7.toml", "gen-8.toml", "gen-9.toml"]);
    for name in &names {
        let path = out.join(name);
        let o = gatebot(
            tmp.path(),
            &["worlds", "--check", path.to_str().unwrap(), "--strict"],
        );
        assert_ok(&o);
    }
    crate::common::assert_one_line_error(
        &gatebot(tmp.path(), &args),
        2,
        &["gen-7.toml", "--force"],
    );
    let mut forced = args.to_vec();
    forced.push("--force");
    assert_ok(&gatebot(tmp.path(), &forced));
    assert_eq!(crate::common::files(&out), files);
}

/// A recipe with an unknown key or an impossible range is one line, exit 2, naming the field.
#[test]
fn bad_recipes_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("gen");
    for (text, field) in [
        ("colour = 1\n", "colour"),
        ("arena_width = [6.0, 4.0]\n", "arena_width"),
        (
            "arena_width = [3.0, 3.0]\narena_height = [3.0, 3.0]\nobstacles = [40, 50]\n",
            "cannot fit",
        ),
    ] {
        let recipe = write(tmp.path(), "recipe.toml", text);
        let args = [
            "worlds",
            "--generate",
            "2",
            "--recipe",
            &recipe,
            "--out",
            out.to_str().unwrap(),
        ];
        crate::common::assert_one_line_error(&gatebot(tmp.path(), &args), 2, &[&recipe, field]);
        let args = [
            "evolve",
            "--worlds",
            "generated",
            "--recipe",
            &recipe,
            "--out",
            out.to_str().unwrap(),
        ];
        crate::common::assert_one_line_error(&gatebot(tmp.path(), &args), 2, &[&recipe, field]);
    }
    assert!(!out.exists(), "nothing was written");
}
