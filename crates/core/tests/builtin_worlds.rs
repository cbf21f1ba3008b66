//! The built-in worlds follow the paper's worlds (a), (b), (c) as SPEC §1 and §2 fix them, and
//! every shipped world (built-in and held-out) is fair to a reactive robot with ray sensors.

use gatebot_core::geom::{Segment, Vec2, convex_hull, polygon_area2};
use gatebot_core::params::ModelParams;
use gatebot_core::world::{BUILTIN, TEST, World, polygon_edges};

fn builtin(name: &str) -> World {
    World::builtin(name, &ModelParams::default())
        .unwrap()
        .unwrap()
}

/// Whether the polygon turns the same way at every corner.
fn is_convex(poly: &[Vec2]) -> bool {
    let n = poly.len();
    let turns: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b, c) = (poly[i], poly[(i + 1) % n], poly[(i + 2) % n]);
            (b - a).cross(c - b)
        })
        .collect();
    turns.iter().all(|&t| t >= 0.0) || turns.iter().all(|&t| t <= 0.0)
}

/// Shortest distance between two polygons' edges.
fn gap(p: &[Vec2], q: &[Vec2]) -> f64 {
    let (ep, eq): (Vec<Segment>, Vec<Segment>) = (polygon_edges(p), polygon_edges(q));
    ep.iter()
        .flat_map(|a| eq.iter().map(move |b| a.dist_to_segment(b)))
        .fold(f64::INFINITY, f64::min)
}

/// Every world gatebot ships: the built-in worlds and the held-out test worlds.
fn shipped() -> Vec<World> {
    BUILTIN
        .iter()
        .chain(&TEST)
        .map(|(n, _)| builtin(n))
        .collect()
}

/// The interior angle at corner `i` of a counter-clockwise polygon, in degrees, when the
/// corner is convex.
fn convex_corner_angle(poly: &[Vec2], i: usize) -> Option<f64> {
    let n = poly.len();
    let (a, b, c) = (poly[(i + n - 1) % n], poly[i], poly[(i + 1) % n]);
    if (b - a).cross(c - b) <= 0.0 {
        return None;
    }
    let (u, v) = (a - b, c - b);
    Some((u.dot(v) / (u.norm() * v.norm())).acos().to_degrees())
}

/// No corner is sharper than 80°. The 10 IR rays are 36° apart; a tip sharper than about 72°
/// that points between two rays touches the robot before either ray meets it, so a leg
/// starting in front of it is lost whatever the controller does (in `convex` before model
/// version 4, the commonest blocker of the GA).
#[test]
fn no_shipped_corner_is_sharper_than_80_degrees() {
    for w in shipped() {
        for (k, poly) in w.obstacles.iter().enumerate() {
            assert!(
                polygon_area2(poly) > 0.0,
                "{}: obstacle[{k}] is clockwise",
                w.name
            );
            for i in 0..poly.len() {
                if let Some(angle) = convex_corner_angle(poly, i) {
                    assert!(
                        angle >= 80.0,
                        "{}: obstacle[{k}] corner {i} is {angle:.0}°",
                        w.name
                    );
                }
            }
        }
    }
}

/// No convex obstacle is narrower than 14 cm, the gap between two neighbouring rays 10 cm out
/// from the robot (2 · 0.225 m · sin 18°): a thinner bar seen end-on slips between the rays
/// until it touches (the thin bar of `convex` before model version 4).
#[test]
fn no_shipped_convex_obstacle_is_thinner_than_the_ray_gap() {
    for w in shipped() {
        for (k, poly) in w.obstacles.iter().enumerate().filter(|(_, p)| is_convex(p)) {
            // a convex polygon's width is least across one of its edges
            let width = polygon_edges(poly)
                .iter()
                .map(|e| {
                    let along = (e.b - e.a) * (1.0 / (e.b - e.a).norm());
                    poly.iter()
                        .map(|&v| along.cross(v - e.a).abs())
                        .fold(0.0, f64::max)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                width >= 0.14,
                "{}: obstacle[{k}] is {width:.3} m wide",
                w.name
            );
        }
    }
}

/// Every horseshoe opens towards the target. A horseshoe here is a pocket walled on three or
/// more sides (a U or C: the convex-hull edge across its mouth skips three or more polygon
/// edges) that is deeper than the IR range, so that a robot in its mouth cannot sense its
/// floor. The paper's worlds have "no overly complex shapes such as horseshoes", in which a
/// reactive robot turning towards a target behind the floor is trapped. Shallower pockets (the
/// U of `concave`, 0.30 m) and two-walled corners (L, V, T, plus) may face any way.
#[test]
fn every_shipped_horseshoe_opens_towards_the_target() {
    let range = ModelParams::default().sensor_range;
    let mut horseshoes = 0;
    for w in shipped() {
        for (k, poly) in w.obstacles.iter().enumerate() {
            let n = poly.len();
            let index = |p: Vec2| poly.iter().position(|q| (*q - p).norm() < 1e-12).unwrap();
            let hull = convex_hull(poly);
            for (h, &p) in hull.iter().enumerate() {
                let q = hull[(h + 1) % hull.len()];
                let walls = (index(q) + n - index(p)) % n;
                let mouth_line = Segment::new(p, q);
                let depth = (0..walls)
                    .map(|j| mouth_line.dist_to_point(poly[(index(p) + j) % n]))
                    .fold(0.0, f64::max);
                if walls < 3 || depth <= range + 1e-3 {
                    continue;
                }
                horseshoes += 1;
                let outward = Vec2::new(q.y - p.y, p.x - q.x);
                let mouth = (p + q) * 0.5;
                assert!(
                    outward.dot(w.target - mouth) > 0.0,
                    "{}: obstacle[{k}]'s pocket between {p:?} and {q:?} opens away from the target",
                    w.name
                );
            }
        }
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
