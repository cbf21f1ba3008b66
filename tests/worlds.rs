//! `gatebot worlds`: listing the built-in worlds and checking a world file.

use crate::common::{assert_ok, gatebot, repo_file, stdout, write};

/// `worlds` lists convex, concave and complex.
#[test]
fn lists_builtin_worlds() {
    let tmp = tempfile::tempdir().unwrap();
    let o = gatebot(tmp.path(), &["worlds"]);
    assert_ok(&o);
    let text = stdout(&o);
    for name in ["convex", "concave", "complex"] {
        assert!(
            text.lines().any(|l| l.starts_with(name)),
            "lists {name}: {text}"
        );
    }
}

/// `worlds --check worlds/convex.toml` accepts the shipped file.
#[test]
fn check_accepts_shipped_world() {
    let tmp = tempfile::tempdir().unwrap();
    for name in ["convex", "concave", "complex"] {
        let path = repo_file(&format!("worlds/{name}.toml"));
        let o = gatebot(tmp.path(), &["worlds", "--check", path.to_str().unwrap()]);
        assert_ok(&o);
        assert!(stdout(&o).contains(name), "{name}: {}", stdout(&o));
    }
}

/// `worlds` lists the test worlds of `worlds/test/` too.
#[test]
fn lists_test_worlds() {
    let tmp = tempfile::tempdir().unwrap();
    let o = gatebot(tmp.path(), &["worlds"]);
    let text = stdout(&o);
    for name in ["open4", "corridor", "centre6", "tall", "cross5"] {
        assert!(
            text.lines().any(|l| l.starts_with(name)),
            "lists {name}: {text}"
        );
    }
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
