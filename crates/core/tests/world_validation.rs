//! Every rejection rule of the world format (SPEC §3) names its field. The bad worlds live in
//! `tests/bad-worlds/*.toml`; each starts with comment lines `# expect-field: FIELD` and
//! `# expect-reason: PHRASE`, so the corpus grows by adding a file.

use std::path::{Path, PathBuf};

use gatebot_core::error::FieldError;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::world::{RESTARTS, World};

fn corpus_dir(kind: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join(kind)
}

fn parse(text: &str) -> Result<World, FieldError> {
    World::from_toml(text, "file", &ModelParams::default())
}

/// The text of `bad-worlds/NAME.toml`.
fn bad_world(name: &str) -> String {
    let path = corpus_dir("bad-worlds").join(format!("{name}.toml"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The value of the header comment `# KEY: value`.
fn header<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    let prefix = format!("# {key}:");
    text.lines()
        .find_map(|l| l.strip_prefix(prefix.as_str()))
        .map(str::trim)
}

/// Parses `text` and checks that it is rejected on `field` with a reason containing `phrase`,
/// and that the message is one line of the form `field: reason`.
fn assert_rejected(name: &str, text: &str, field: &str, phrase: &str) {
    let err = match parse(text) {
        Ok(w) => panic!("{name}: accepted a bad world: {w:?}"),
        Err(e) => e,
    };
    assert_eq!(err.field, field, "{name}: field of {err}");
    assert!(
        err.reason.contains(phrase),
        "{name}: reason {:?} lacks {phrase:?}",
        err.reason
    );
    let message = err.to_string();
    assert_eq!(message, format!("{}: {}", err.field, err.reason));
    assert!(
        !message.contains('\n'),
        "{name}: message on several lines: {message:?}"
    );
}

/// Checks `bad-worlds/NAME.toml` against the expectation given here, and its header against the
/// same expectation (so the corpus file and the test say the same thing).
fn check(name: &str, field: &str, phrase: &str) {
    let text = bad_world(name);
    assert_eq!(header(&text, "expect-field"), Some(field), "{name}: header");
    assert_eq!(
        header(&text, "expect-reason"),
        Some(phrase),
        "{name}: header"
    );
    assert_rejected(name, &text, field, phrase);
}

/// Every file of the corpus is rejected as its header says (files added later included).
#[test]
fn every_bad_world_is_rejected_as_its_header_says() {
    let mut count = 0;
    for entry in std::fs::read_dir(corpus_dir("bad-worlds")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&path).unwrap();
        let field =
            header(&text, "expect-field").unwrap_or_else(|| panic!("{name}: no expect-field"));
        let phrase =
            header(&text, "expect-reason").unwrap_or_else(|| panic!("{name}: no expect-reason"));
        assert_rejected(&name, &text, field, phrase);
        count += 1;
    }
    assert!(count >= 20, "only {count} bad worlds found");
}

/// The control: a world listing 64 good new positions is accepted and keeps them in order.
#[test]
fn listed_restarts_are_accepted() {
    let text =
        std::fs::read_to_string(corpus_dir("good-worlds").join("listed-restarts.toml")).unwrap();
    let w = parse(&text).unwrap();
    let r = w.restarts.as_ref().expect("restarts listed");
    assert_eq!(r.len(), RESTARTS);
    assert_eq!((r[3].x, r[3].y), (1.7, 0.5));
    assert_eq!(w.restart_positions(&ModelParams::default()).unwrap(), *r);
    assert_eq!(w.name, "file", "no name: the default name");
}

/// The control for the single-rule files: the shared base world, without the fault, is valid.
#[test]
fn base_world_is_accepted() {
    let text = bad_world("unknown-key-top-level").replace("colour = \"red\"", "");
    let w = parse(&text).unwrap();
    assert_eq!(w.obstacles.len(), 1);
}

/// A top-level key the format does not have.
#[test]
fn unknown_top_level_key() {
    check("unknown-key-top-level", "colour", "unknown field");
}

/// A key inside an `[[obstacle]]` table that the format does not have.
#[test]
fn unknown_key_in_obstacle() {
    check("unknown-key-in-obstacle", "color", "unknown field");
}

/// TOML `nan` as a start coordinate.
#[test]
fn nan_coordinate() {
    check("nan-start", "start.x", "finite");
}

/// TOML `inf` as the arena width.
#[test]
fn infinite_arena_width() {
    check("inf-arena-width", "arena.width", "finite");
}

/// TOML `-inf` as an obstacle coordinate names the point and the axis.
#[test]
fn infinite_obstacle_point() {
    check("inf-obstacle-point", "obstacle[0].points[2].y", "finite");
}

/// TOML `nan` as the start heading.
#[test]
fn nan_heading() {
    check("nan-heading", "start.heading_deg", "finite");
}

/// A polygon of fewer than 3 points.
#[test]
fn polygon_with_two_points() {
    check(
        "two-point-polygon",
        "obstacle[0].points",
        "at least 3 points",
    );
}

/// A polygon of collinear points has zero area.
#[test]
fn polygon_with_zero_area() {
    check("collinear-polygon", "obstacle[1].points", "zero area");
}

/// A bow-tie polygon has crossing edges.
#[test]
fn polygon_with_crossing_edges() {
    check("bow-tie", "obstacle[0].points", "edges 1 and 3 cross");
}

/// A polygon that repeats a point names the repeated point.
#[test]
fn polygon_with_repeated_point() {
    check(
        "repeated-point",
        "obstacle[0].points[2]",
        "repeats the point before it",
    );
}

/// An obstacle point outside the arena.
#[test]
fn obstacle_outside_arena() {
    check(
        "obstacle-outside-arena",
        "obstacle[0].points[1]",
        "outside the 4 × 4 arena",
    );
}

/// A start outside the arena.
#[test]
fn start_outside_arena() {
    check("start-outside-arena", "start", "outside the 4 × 4 arena");
}

/// A target outside the arena.
#[test]
fn target_outside_arena() {
    check("target-outside-arena", "target", "outside the 4 × 4 arena");
}

/// A start closer than a robot radius to an obstacle.
#[test]
fn start_near_obstacle() {
    check(
        "start-near-obstacle",
        "start",
        "closer than the robot radius",
    );
}

/// A start closer than a robot radius to a wall.
#[test]
fn start_near_wall() {
    check("start-near-wall", "start", "closer than the robot radius");
}

/// A start inside an obstacle.
#[test]
fn start_inside_obstacle() {
    check("start-inside-obstacle", "start", "lies inside obstacle[0]");
}

/// A new position closer than a robot radius to a wall names its index.
#[test]
fn restart_near_wall() {
    check(
        "restart-near-wall",
        "restarts[3]",
        "closer than the robot radius",
    );
}

/// A `restarts` list that is not exactly 64 long.
#[test]
fn restarts_count_not_64() {
    check(
        "restarts-count",
        "restarts",
        "must list exactly 64 positions, found 63",
    );
}

/// A target inside an obstacle.
#[test]
fn target_inside_obstacle() {
    check(
        "target-inside-obstacle",
        "target",
        "lies inside obstacle[0]",
    );
}

/// A negative arena width.
#[test]
fn negative_arena_width() {
    check(
        "negative-arena-width",
        "arena.width",
        "must be in (0, 1000] metres",
    );
}

/// A missing required key (no target): the TOML error has the whole file as its place, so the
/// field is `line 1` and the reason names the missing key.
#[test]
fn missing_target() {
    check("missing-target", "target", "missing field `target`");
}

/// `restarts` after an `[[obstacle]]` table belongs to that table in TOML, so it is an unknown
/// key there (SPEC §3: restarts come before any obstacle).
#[test]
fn restarts_after_obstacle_is_unknown_key() {
    let good =
        std::fs::read_to_string(corpus_dir("good-worlds").join("listed-restarts.toml")).unwrap();
    let (head, restarts) = good.split_once("restarts = ").unwrap();
    let text = format!(
        "{head}[[obstacle]]\npoints = [[1.0, 1.0], [1.5, 1.0], [1.5, 1.5], [1.0, 1.5]]\nrestarts = {restarts}"
    );
    assert_rejected(
        "restarts-after-obstacle",
        &text,
        "restarts",
        "unknown field",
    );
}
