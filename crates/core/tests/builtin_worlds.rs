//! The built-in worlds follow the paper's worlds (a), (b), (c) as SPEC §1 and §2 fix them, and
//! every shipped world (built-in and held-out) is fair to a reactive robot with ray sensors.

use gatebot_core::sim::geom::{Segment, Vec2, polygon_area2};
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::rules::{self, is_convex};
use gatebot_core::sim::world::{BUILTIN, HOLDOUT, TEST, World, polygon_edges};

fn builtin(name: &str) -> World {
    World::builtin(name, &ModelParams::default()).unwrap()
}

/// Shortest distance between two polygons' edges.
fn gap(p: &[Vec2], q: &[Vec2]) -> f64 {
    let (ep, eq): (Vec<Segment>, Vec<Segment>) = (polygon_edges(p), polygon_edges(q));
    ep.iter()
        .flat_map(|a| eq.iter().map(move |b| a.dist_to_segment(b)))
        .fold(f64::INFINITY, f64::min)
}

/// Every world gatebot ships: the built-in worlds, the test worlds and the hand-made held-out
/// worlds of `worlds/holdout/`.
fn shipped() -> Vec<World> {
    BUILTIN
        .iter()
        .chain(&TEST)
        .chain(&HOLDOUT)
        .map(|(n, _)| builtin(n))
        .collect()
}

/// `world::HOLDOUT` is every file of `worlds/holdout/`, by its name.
#[test]
fn the_holdout_worlds_are_the_files() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/holdout");
    let mut files: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let path = e.unwrap().path();
            let name = path.file_stem().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(&path).unwrap())
        })
        .collect();
    files.sort();
    let mut listed: Vec<(String, String)> = HOLDOUT
        .iter()
        .map(|(n, t)| (n.to_string(), t.to_string()))
        .collect();
    listed.sort();
    assert_eq!(listed, files);
    for (name, _) in HOLDOUT {
        assert_eq!(builtin(name).name, name);
    }
}

/// Every shipped world keeps the worlds' rules ([`rules::check`]): no corner sharper than 80°
/// (a tip between two IR rays touches the robot before either ray meets it; in `convex` before
/// model version 4, the commonest blocker of the GA), no convex obstacle thinner than 14 cm (a
/// thinner bar seen end-on slips between the rays), and every horseshoe deeper than the IR
/// range opens towards the target (the U of `corridor`, the U of `tall`, the C and V of
/// `centre6` were turned round). Shallower pockets (the U of `concave`, 0.30 m) may face away.
#[test]
fn every_shipped_world_keeps_the_rules() {
    let model = ModelParams::default();
    let mut horseshoes = 0;
    for w in shipped() {
        for (k, poly) in w.obstacles.iter().enumerate() {
            assert!(
                polygon_area2(poly) > 0.0,
                "{}: obstacle[{k}] is clockwise",
                w.name
            );
            horseshoes += rules::count_horseshoes(poly, &model);
        }
        let broken = rules::check(&w, &model);
        assert!(broken.is_empty(), "{}: {broken:?}", w.name);
    }
    assert!(
        horseshoes >= 3,
        "the worlds hold deep U and C shapes: {horseshoes}"
    );
}

/// Every built-in world parses, is named after itself, and has generated or listed restarts.
#[test]
fn builtin_worlds_are_valid() {
    let model = ModelParams::default();
    for (name, _) in BUILTIN {
        let w = builtin(name);
        assert_eq!(w.name, name);
        assert_eq!(w.restart_positions(&model).unwrap().len(), 64, "{name}");
    }
}

/// The three worlds are different worlds.
#[test]
fn builtin_worlds_differ() {
    let [a, b, c] = ["convex", "concave", "complex"].map(builtin);
    assert_ne!(
        a.obstacles, b.obstacles,
        "convex and concave have the same obstacles"
    );
    assert_ne!(
        a.obstacles, c.obstacles,
        "convex and complex have the same obstacles"
    );
    assert_ne!(
        b.obstacles, c.obstacles,
        "concave and complex have the same obstacles"
    );
}

/// World (a): 9 convex obstacles, gaps between them and to the walls above the robot diameter
/// plus twice the sensor range (0.85 m), so the robot senses one at a time.
#[test]
fn convex_world_has_nine_separated_convex_obstacles() {
    let w = builtin("convex");
    let m = ModelParams::default();
    let min_gap = m.robot_diameter + 2.0 * m.sensor_range;
    assert_eq!(w.obstacles.len(), 9, "paper's world (a) has 9 obstacles");
    for (i, o) in w.obstacles.iter().enumerate() {
        assert!(is_convex(o), "obstacle[{i}] is not convex");
        for p in o {
            let wall = p.x.min(p.y).min(w.width - p.x).min(w.height - p.y);
            assert!(wall > min_gap, "obstacle[{i}] is {wall} m from a wall");
        }
        for (j, q) in w.obstacles.iter().enumerate().skip(i + 1) {
            let g = gap(o, q);
            assert!(g > min_gap, "obstacles {i} and {j} are {g} m apart");
        }
    }
}

/// World (b): 5 convex and 4 concave obstacles.
#[test]
fn concave_world_has_five_convex_and_four_concave_obstacles() {
    let w = builtin("concave");
    let concave = w.obstacles.iter().filter(|o| !is_convex(o)).count();
    assert_eq!((w.obstacles.len() - concave, concave), (5, 4));
}

/// A name no shipped world has is an error naming `world` and listing the names there are.
#[test]
fn an_unknown_builtin_name_is_an_error_that_lists_the_names() {
    let err = World::builtin("convexx", &ModelParams::default()).unwrap_err();
    assert_eq!(err.field, "world");
    assert!(err.reason.contains("`convexx`"), "{}", err.reason);
    for (name, _) in BUILTIN.iter().chain(&TEST).chain(&HOLDOUT) {
        assert!(err.reason.contains(name), "{name} in {}", err.reason);
    }
}
