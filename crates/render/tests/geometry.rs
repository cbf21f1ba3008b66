//! The geometry of the trajectory figure, checked on the recorded primitives: the hit cross
//! sits on an obstacle edge where the robot's disc touches it, the loop of a stuck robot is
//! highlighted, and every episode ending is marked.

use gatebot_core::sim::geom::Vec2;
use gatebot_core::sim::robot::Motion;
use gatebot_core::sim::task::{Outcome, Task};
use gatebot_render::recording::Item;
use gatebot_render::{EvolutionFigure, LegSet, TrajectoryFigure, record};

use crate::{builtin, constant, episode, handcoded, short_history, task_from};

/// A 2 × 2 m arena with a square obstacle ahead of the start and a triangle below it.
const TINY: &str = r#"
arena = { width = 2.0, height = 2.0 }
start = { x = 0.3, y = 1.0, heading_deg = 0.0 }
target = { x = 1.7, y = 1.7 }
[[obstacle]]
points = [[1.0, 0.8], [1.3, 0.8], [1.3, 1.2], [1.0, 1.2]]
[[obstacle]]
points = [[0.9, 0.2], [1.5, 0.3], [1.1, 0.55]]
"#;

/// Distance from `p` to the nearest wall or obstacle edge of `task`.
fn clearance(task: &Task, p: Vec2) -> f64 {
    task.scene()
        .edges()
        .iter()
        .map(|e| e.dist_to_point(p))
        .fold(f64::INFINITY, f64::min)
}

/// `TINY` with the start moved to `(x, y, heading_deg)`.
fn tiny_from(x: f64, y: f64, heading_deg: f64) -> Task {
    task_from(&TINY.replace(
        "start = { x = 0.3, y = 1.0, heading_deg = 0.0 }",
        &format!("start = {{ x = {x}, y = {y}, heading_deg = {heading_deg} }}"),
    ))
}

/// The hit cross's centre and the touching robot's centre and radius, in world metres.
fn hit_marks(figure: &TrajectoryFigure<'_>) -> (Vec2, Vec2, f64) {
    let frame = figure.frame();
    let rec = record(figure);
    let lines: Vec<_> = rec.with_class("hit").collect();
    assert_eq!(lines.len(), 2, "a cross is two lines");
    let (a, b) = match lines[0] {
        Item::Line(a, b, _) => (*a, *b),
        other => panic!("not a line: {other:?}"),
    };
    let cross = frame.to_world(((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0));
    let robot = rec.with_class("robot-end").find_map(|i| match i {
        Item::Circle(c, r, _) => Some((*c, *r)),
        _ => None,
    });
    let (c, r) = robot.expect("the robot is drawn where it touches");
    (cross, frame.to_world(c), r / frame.scale)
}

#[test]
fn the_hit_cross_is_on_an_edge_where_the_disc_touches() {
    let cases = [
        ((0.3, 1.0, 0.0), Motion::Forward),   // head on into the square
        ((0.3, 1.6, 0.0), Motion::Backward),  // backwards into the west wall
        ((0.6, 0.9, -40.0), Motion::Forward), // at a slant into the triangle
        ((0.35, 1.0, 90.0), Motion::ForwardLeft), // an arc into the west wall
        ((0.7, 1.0, 0.0), Motion::BackwardRight), // a backward arc
        ((0.8, 0.8, 0.0), Motion::ForwardRight), // an arc into the square or triangle
    ];
    let mut checked = 0;
    for ((x, y, h), motion) in cases {
        let task = tiny_from(x, y, h);
        let t = episode(&task, &constant(motion));
        if t.evaluation.unwrap().outcome != Outcome::Hit {
            continue;
        }
        let figure = TrajectoryFigure::new(&task, &t, "constant");
        let px = 1.0 / figure.frame().scale;
        let radius = task.model().robot_radius();
        let (cross, centre, r) = hit_marks(&figure);
        // the cross is on an edge (within a pixel of rounding) ...
        assert!(
            clearance(&task, cross) < px,
            "{motion:?}: cross {cross:?} is {} m from any edge",
            clearance(&task, cross)
        );
        // ... one robot radius from the touching robot's centre, which touches an edge
        assert!((r - radius).abs() < 1e-9);
        assert!(
            (cross.dist(centre) - radius).abs() < px,
            "{motion:?}: cross {} m from the centre",
            cross.dist(centre)
        );
        assert!((clearance(&task, centre) - radius).abs() < px);
        checked += 1;
    }
    assert!(checked >= 5, "only {checked} hits checked");
}

#[test]
fn the_touching_pose_is_within_one_step_of_the_last_pose() {
    let task = task_from(TINY);
    let t = episode(&task, &constant(Motion::Forward));
    let last = t.steps.last().unwrap();
    assert!(last.hit);
    let (touch, at) = TrajectoryFigure::new(&task, &t, "forward").hit().unwrap();
    let d = touch.position().dist(last.from.position());
    assert!(d > 0.0 && d <= task.model().step_length + 1e-12, "{d}");
    // the square's west face is x = 1.0, the robot drives along y = 1.0
    assert!(
        (at.x - 1.0).abs() < 1e-6 && (at.y - 1.0).abs() < 1e-6,
        "{at:?}"
    );
}

#[test]
fn a_stuck_robot_has_its_loop_highlighted() {
    let task = task_from(TINY);
    let t = episode(&task, &constant(Motion::RotationLeft));
    assert_eq!(t.evaluation.unwrap().outcome, Outcome::Stuck);
    let rec = record(&TrajectoryFigure::new(&task, &t, "spin"));
    // turning in place, the loop is a ring round the robot
    let ring: Vec<_> = rec.with_class("loop").collect();
    assert!(matches!(ring[..], [Item::Circle(..)]), "{ring:?}");
    assert_eq!(rec.with_class("hit").count(), 0);
    // a robot circling about its standing wheel: the loop is the circle
    let t = episode(&task, &constant(Motion::ForwardLeft));
    assert_eq!(t.evaluation.unwrap().outcome, Outcome::Stuck);
    let rec = record(&TrajectoryFigure::new(&task, &t, "circle"));
    let points = rec.with_class("loop").map(|i| i.points().len()).next();
    assert!(points > Some(10), "the circling loop has {points:?} points");
}

#[test]
fn the_legend_names_world_controller_and_result() {
    let task = builtin("convex");
    let t = episode(&task, &handcoded());
    let e = t.evaluation.unwrap();
    let rec = record(&TrajectoryFigure::new(&task, &t, "handcoded"));
    let texts = rec.texts();
    for want in [
        "convex".to_string(),
        "handcoded".to_string(),
        format!("{} / 64", e.reaches),
        e.steps.to_string(),
        e.outcome.as_str().to_string(),
        format!("{:.4}", e.fitness),
    ] {
        assert!(
            texts.contains(&want.as_str()),
            "legend lacks {want}: {texts:?}"
        );
    }
    assert_eq!(rec.with_class("legend").count(), 1);
}

#[test]
fn restart_markers_sit_on_the_new_positions() {
    let task = builtin("convex");
    let t = episode(&task, &handcoded());
    let figure = TrajectoryFigure::new(&task, &t, "handcoded");
    let frame = figure.frame();
    let rec = record(&figure);
    let centres: Vec<_> = rec
        .with_class("restart")
        .map(|i| frame.to_world(i.points()[0]))
        .collect();
    assert_eq!(centres.len(), 64);
    for (c, p) in centres.iter().zip(task.restarts()) {
        assert!(c.dist(p.position()) < 1e-9);
    }
    let labels: Vec<&str> = rec
        .with_class("restart-label")
        .filter_map(|i| match i {
            Item::Text(_, s, _) => Some(s.as_str()),
            _ => None,
        })
        .collect();
    assert_eq!(labels.first(), Some(&"1"));
    assert_eq!(labels.last(), Some(&"64"));
}

#[test]
fn everything_is_drawn_inside_the_canvas() {
    let task = task_from(TINY);
    let t = episode(&task, &constant(Motion::Forward));
    let rec = record(&TrajectoryFigure::new(&task, &t, "forward"));
    for item in &rec.items {
        for p in item.points() {
            assert!(
                (0.0..=rec.width).contains(&p.0) && (0.0..=rec.height).contains(&p.1),
                "{item:?}"
            );
        }
    }
}

#[test]
fn an_episode_not_yet_run_still_draws() {
    let task = task_from(TINY);
    let empty = gatebot_core::sim::task::Trajectory {
        start: task.world().start,
        ..Default::default()
    };
    let rec = record(&TrajectoryFigure::new(&task, &empty, "none"));
    assert_eq!(rec.with_class("restart").count(), 64);
    assert_eq!(rec.with_class("hit").count(), 0);
    assert!(rec.texts().contains(&"running"));
    let html = gatebot_render::report_html(&gatebot_render::Report::new(
        &task, &empty, "none", &[0; 256],
    ));
    assert!(html.contains("var STEPS = 0"));
}

/// The texts of the legend's keys.
fn keys(rec: &gatebot_render::Recording) -> Vec<String> {
    rec.with_class("legend-key")
        .filter_map(|i| match i {
            Item::Text(_, s, _) => Some(s.clone()),
            _ => None,
        })
        .collect()
}

/// The legend keys only what happened: no hit or stuck key when the episode did neither, the
/// hit's keys for a hit, the loop's for a stuck robot.
#[test]
fn the_legend_keys_only_outcomes_that_happened() {
    let task = builtin("convex");
    let t = episode(&task, &handcoded());
    assert_eq!(t.evaluation.unwrap().outcome, Outcome::Done);
    let done = keys(&record(&TrajectoryFigure::new(&task, &t, "handcoded"))).join(" | ");
    assert!(done.contains("reached the target"), "{done}");
    assert!(!done.contains("hit") && !done.contains("stuck"), "{done}");

    let tiny = task_from(TINY);
    let t = episode(&tiny, &constant(Motion::Forward));
    assert_eq!(t.evaluation.unwrap().outcome, Outcome::Hit);
    let hit = keys(&record(&TrajectoryFigure::new(&tiny, &t, "forward"))).join(" | ");
    assert!(
        hit.contains("hit an obstacle") && hit.contains("contact point"),
        "{hit}"
    );
    assert!(!hit.contains("stuck") && !hit.contains("reached"), "{hit}");

    let t = episode(&tiny, &constant(Motion::RotationLeft));
    assert_eq!(t.evaluation.unwrap().outcome, Outcome::Stuck);
    let stuck = keys(&record(&TrajectoryFigure::new(&tiny, &t, "spin"))).join(" | ");
    assert!(
        stuck.contains("got stuck") && stuck.contains("last 120 steps"),
        "{stuck}"
    );
    assert!(!stuck.contains("hit"), "{stuck}");
}

/// A leg filter draws those legs and no other, each tagged with its number; leaving out the
/// last leg leaves out how it ended too.
#[test]
fn a_leg_filter_draws_only_those_legs() {
    let task = builtin("concave");
    let t = episode(&task, &handcoded());
    assert_eq!(t.evaluation.unwrap().outcome, Outcome::Stuck);
    let driven = gatebot_render::trajectory::legs(&t).len() as u32;
    assert!(driven > 6, "{driven}");
    let chosen = [1, 2, 3, 6]
        .into_iter()
        .fold(LegSet::NONE, |s, n| s.with(n).unwrap());
    let rec = record(&TrajectoryFigure::new(&task, &t, "handcoded").legs(chosen));
    assert_eq!(rec.with_class("path").count(), 4);
    let labels: Vec<&str> = rec
        .with_class("leg-label")
        .filter_map(|i| match i {
            Item::Text(_, s, _) => Some(s.as_str()),
            _ => None,
        })
        .collect();
    assert_eq!(labels, ["1", "2", "3", "6"]);
    assert_eq!(
        rec.with_class("loop").count(),
        0,
        "the stuck leg is not drawn"
    );
    assert!(!keys(&rec).join(" ").contains("stuck"));
    assert!(
        rec.texts()
            .contains(&format!("1–3, 6 of {driven}").as_str())
    );
    // every leg: one path and one tag each, and the loop of the last
    let all = record(&TrajectoryFigure::new(&task, &t, "handcoded"));
    assert_eq!(all.with_class("path").count() as u32, driven);
    assert_eq!(all.with_class("leg-label").count() as u32, driven);
    assert_eq!(all.with_class("loop").count(), 1);
}

/// A leg filter naming legs an episode never drove labels only the legs it has: `1–3, 10` of
/// a one-leg episode is `1 of 1`, and `10` alone `none of 1`.
#[test]
fn a_leg_filter_labels_only_the_legs_driven() {
    let task = builtin("convex");
    let t = episode(&task, &constant(Motion::Forward));
    assert_eq!(
        gatebot_render::trajectory::legs(&t).len(),
        1,
        "one leg, then a hit"
    );
    let set = |legs: &[u32]| legs.iter().fold(LegSet::NONE, |s, &n| s.with(n).unwrap());
    let texts = |legs: LegSet| {
        let rec = record(&TrajectoryFigure::new(&task, &t, "forward").legs(legs));
        rec.texts()
            .into_iter()
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let drawn = |legs: &[u32]| {
        texts(set(legs))
            .into_iter()
            .filter(|s| s.ends_with(" of 1"))
            .collect::<Vec<_>>()
    };
    assert_eq!(drawn(&[1, 2, 3, 10]), ["1 of 1"]);
    assert_eq!(drawn(&[10]), ["none of 1"]);
}

/// A long controller name is wrapped in the legend, not cut: every character is shown.
#[test]
fn a_long_controller_name_is_wrapped_whole() {
    let task = builtin("convex");
    let t = episode(&task, &handcoded());
    let name = "runs/generated-seed12345/best.json, best of generation 499";
    let rec = record(&TrajectoryFigure::new(&task, &t, name));
    let values: Vec<&str> = rec
        .with_class("legend-value")
        .filter_map(|i| match i {
            Item::Text(_, s, _) => Some(s.as_str()),
            _ => None,
        })
        .collect();
    let joined = values.concat().replace(' ', "");
    assert!(joined.contains(&name.replace(' ', "")), "{values:?}");
    assert!(!values.iter().any(|v| v.contains('…')), "{values:?}");
}

/// The start's and the target's labels cover no new position's marker or number.
#[test]
fn the_start_and_target_labels_keep_clear_of_the_new_positions() {
    for name in crate::WORLDS {
        let task = builtin(name);
        let t = episode(&task, &handcoded());
        let rec = record(&TrajectoryFigure::new(&task, &t, "handcoded"));
        let boxes: Vec<(f64, f64, f64, f64)> = rec
            .with_class("label-box")
            .map(|i| {
                let p = i.points();
                (p[0].0, p[0].1, p[2].0, p[2].1)
            })
            .collect();
        assert_eq!(boxes.len(), 2);
        for marker in rec.with_class("restart") {
            let c = marker.points()[0];
            for b in &boxes {
                let inside = (b.0 - 4.0..=b.2 + 4.0).contains(&c.0)
                    && (b.1 - 4.0..=b.3 + 4.0).contains(&c.1);
                assert!(!inside, "{name}: a label covers the new position at {c:?}");
            }
        }
    }
}

/// Both panels of the evolution curve hold every value drawn in them, also when every
/// target is reached and the best fitness goes past 64.
#[test]
fn the_evolution_axes_hold_every_value() {
    let mut history = short_history(4);
    history[3].best_fitness = 64.93;
    history[3].best_reaches = 64;
    history[3].best_steps = 6370;
    let rec = record(&EvolutionFigure::new(&history));
    let panel = |class: &str| {
        let p = rec.with_class(class).next().expect("a panel").points();
        (p[0].1, p[2].1)
    };
    for (curve, class) in [
        ("best-fitness", "fitness-panel"),
        ("mean-fitness", "fitness-panel"),
        ("best-steps", "steps-panel"),
    ] {
        let (top, bottom) = panel(class);
        let points = rec.with_class(curve).next().expect("a curve").points();
        assert_eq!(points.len(), 4);
        for p in points {
            assert!(
                (top - 1e-9..=bottom + 1e-9).contains(&p.1),
                "{curve}: {p:?} outside {top}..{bottom}"
            );
        }
    }
    assert_eq!(rec.with_class("all-reached").count(), 1);
}
