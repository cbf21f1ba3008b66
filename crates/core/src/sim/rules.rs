//! The worlds' rules (docs/model.md, "The worlds' rules"): four properties that make a world fair to a
//! reactive robot with ten IR rays, beyond what a world file must be to load at all.
//!
//! - **No corner sharper than 80°.** The rays are 36° apart; a sharper tip that points between
//!   two rays touches the robot before either ray meets it.
//! - **No convex obstacle thinner than 14 cm**, the gap between two neighbouring rays 10 cm out
//!   from the robot (2 · 0.225 m · sin 18°): a thinner bar seen end-on slips between the rays.
//! - **Every horseshoe opens towards the target.** A horseshoe is a pocket walled on three or
//!   more sides (a U or C: the convex-hull edge across its mouth skips three or more polygon
//!   edges) deeper than the IR range; a reactive robot that turns towards a target behind its
//!   floor is trapped in it (the paper's worlds have "no overly complex shapes such as
//!   horseshoes"). Shallower pockets and two-walled corners (L, V, T) may face any way.
//! - **The target can be reached from the start**, through the free space the new positions
//!   are drawn from ([`World::target_reachable`]); where walls cut it off, every leg is stuck.
//!
//! [`check`] lists every broken rule of a world and `gatebot worlds --check` prints them; the
//! generator ([`crate::sim::worldgen`]) keeps only obstacles that break none
//! ([`check_obstacle`]), and its gaps between obstacles leave the default robot a way to the
//! target. The angle test compares
//! cosines, so it needs no trigonometry and gives the same answer on every platform.

use crate::sim::geom::{Segment, Vec2, convex_hull, polygon_area2};
use crate::sim::params::ModelParams;
use crate::sim::world::{World, polygon_edges};

/// The sharpest convex corner allowed, in degrees.
pub const MIN_CORNER_DEG: f64 = 80.0;
/// cos 80°: a corner is too sharp when the cosine of its angle is above this.
const COS_MIN_CORNER: f64 = 0.173_648_177_666_930_4;
/// The thinnest convex obstacle allowed, metres.
pub const MIN_WIDTH: f64 = 0.14;

/// One rule a world breaks, with the obstacle it is about.
#[derive(Debug, Clone, PartialEq)]
pub enum Broken {
    /// A convex corner sharper than 80°.
    SharpCorner {
        /// Index of the obstacle.
        obstacle: usize,
        /// Index of the corner in its points.
        corner: usize,
        /// Its interior angle, degrees.
        degrees: f64,
    },
    /// A convex obstacle thinner than 14 cm.
    ThinObstacle {
        /// Index of the obstacle.
        obstacle: usize,
        /// Its least width, metres.
        width: f64,
    },
    /// A horseshoe deeper than the IR range whose mouth faces away from the target.
    HorseshoeAway {
        /// Index of the obstacle.
        obstacle: usize,
        /// The pocket's depth, metres.
        depth: f64,
    },
    /// No way a robot fits through leads from the start to within reach of the target.
    TargetUnreachable,
}

impl std::fmt::Display for Broken {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Broken::SharpCorner {
                obstacle,
                corner,
                degrees,
            } => write!(
                f,
                "obstacle[{obstacle}].points[{corner}]: a {degrees:.1}° corner, sharper than \
                 {MIN_CORNER_DEG}°: it can touch the robot between two IR rays"
            ),
            Broken::ThinObstacle { obstacle, width } => write!(
                f,
                "obstacle[{obstacle}]: {width:.3} m wide, thinner than {MIN_WIDTH} m: seen \
                 end-on it slips between two IR rays"
            ),
            Broken::HorseshoeAway { obstacle, depth } => write!(
                f,
                "obstacle[{obstacle}]: a pocket {depth:.2} m deep, deeper than the IR range, \
                 opens away from the target: a reactive robot is trapped in it"
            ),
            Broken::TargetUnreachable => write!(
                f,
                "target: walled off from the start: no gap the robot fits through leads \
                 there, so every leg ends stuck"
            ),
        }
    }
}

/// Every rule `world` breaks: obstacle by obstacle, then whether the target can be reached.
pub fn check(world: &World, model: &ModelParams) -> Vec<Broken> {
    let mut broken: Vec<Broken> = world
        .obstacles
        .iter()
        .enumerate()
        .flat_map(|(k, poly)| check_obstacle(k, poly, world.target, model))
        .collect();
    if !world.target_reachable(model) {
        broken.push(Broken::TargetUnreachable);
    }
    broken
}

/// The rules obstacle `k`, `poly`, breaks in a world whose target is at `target`: its corners,
/// its width, and where its horseshoes open.
pub fn check_obstacle(k: usize, poly: &[Vec2], target: Vec2, model: &ModelParams) -> Vec<Broken> {
    let mut broken: Vec<Broken> = sharp_corners(k, poly).collect();
    if is_convex(poly) {
        let width = convex_width(poly);
        if width < MIN_WIDTH {
            broken.push(Broken::ThinObstacle { obstacle: k, width });
        }
    }
    broken.extend(
        horseshoes(poly, model.sensor_range)
            .filter(|h| !h.opens_towards(target))
            .map(|h| Broken::HorseshoeAway {
                obstacle: k,
                depth: h.depth,
            }),
    );
    broken
}

/// Whether the polygon turns the same way at every corner.
pub fn is_convex(poly: &[Vec2]) -> bool {
    let n = poly.len();
    let turns: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b, c) = (poly[i], poly[(i + 1) % n], poly[(i + 2) % n]);
            (b - a).cross(c - b)
        })
        .collect();
    turns.iter().all(|&t| t >= 0.0) || turns.iter().all(|&t| t <= 0.0)
}

/// The corners of `poly` (either orientation) that are convex and sharper than 80°.
fn sharp_corners(obstacle: usize, poly: &[Vec2]) -> impl Iterator<Item = Broken> + '_ {
    let n = poly.len();
    let orientation = polygon_area2(poly).signum();
    (0..n).filter_map(move |i| {
        let (a, b, c) = (poly[(i + n - 1) % n], poly[i], poly[(i + 1) % n]);
        // a convex corner turns the polygon's own way
        if (b - a).cross(c - b) * orientation <= 0.0 {
            return None;
        }
        let (u, v) = (a - b, c - b);
        let cos = u.dot(v) / (u.norm() * v.norm());
        (cos > COS_MIN_CORNER).then(|| Broken::SharpCorner {
            obstacle,
            corner: i,
            degrees: cos.clamp(-1.0, 1.0).acos().to_degrees(),
        })
    })
}

/// The least width of a convex polygon: it is least across one of its edges.
pub fn convex_width(poly: &[Vec2]) -> f64 {
    polygon_edges(poly)
        .iter()
        .map(|e| {
            let along = (e.b - e.a) * (1.0 / (e.b - e.a).norm());
            poly.iter()
                .map(|&v| along.cross(v - e.a).abs())
                .fold(0.0, f64::max)
        })
        .fold(f64::INFINITY, f64::min)
}

/// A pocket of a polygon walled on three or more sides and deeper than the IR range.
#[derive(Debug, Clone, Copy)]
struct Horseshoe {
    /// The convex-hull edge across the mouth, with the polygon on its left (hull order).
    mouth: Segment,
    depth: f64,
}

impl Horseshoe {
    /// Whether the target lies beyond the mouth line, on the side away from the pocket.
    fn opens_towards(&self, target: Vec2) -> bool {
        let (p, q) = (self.mouth.a, self.mouth.b);
        let outward = Vec2::new(q.y - p.y, p.x - q.x);
        outward.dot(target - (p + q) * 0.5) > 0.0
    }
}

/// The horseshoes of `poly` (counter-clockwise or not) deeper than `range`.
fn horseshoes(poly: &[Vec2], range: f64) -> impl Iterator<Item = Horseshoe> {
    let n = poly.len();
    // hull order is counter-clockwise: walk the polygon that way too
    let ccw: Vec<Vec2> = if polygon_area2(poly) >= 0.0 {
        poly.to_vec()
    } else {
        poly.iter().rev().copied().collect()
    };
    let hull = convex_hull(&ccw);
    let index = |p: Vec2| ccw.iter().position(|q| *q == p);
    let mut found = Vec::new();
    for (h, &p) in hull.iter().enumerate() {
        let q = hull[(h + 1) % hull.len()];
        let (Some(ip), Some(iq)) = (index(p), index(q)) else {
            continue;
        };
        let walls = (iq + n - ip) % n;
        let mouth = Segment::new(p, q);
        let depth = (0..walls)
            .map(|j| mouth.dist_to_point(ccw[(ip + j) % n]))
            .fold(0.0, f64::max);
        if walls >= 3 && depth > range + 1e-3 {
            found.push(Horseshoe { mouth, depth });
        }
    }
    found.into_iter()
}

/// The number of horseshoes (pockets walled on three sides, deeper than the IR range) of a
/// polygon, whichever way they open.
pub fn count_horseshoes(poly: &[Vec2], model: &ModelParams) -> usize {
    horseshoes(poly, model.sensor_range).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world(obstacles: &str, target: (f64, f64)) -> World {
        let text = format!(
            "arena = {{ width = 4.0, height = 4.0 }}\nstart = {{ x = 0.4, y = 0.4 }}\n\
             target = {{ x = {}, y = {} }}\n{obstacles}",
            target.0, target.1
        );
        World::from_toml(&text, "w", &ModelParams::default()).unwrap()
    }

    const U_OPEN_UP: &str = "[[obstacle]]\npoints = [[1.0, 1.0], [2.0, 1.0], [2.0, 1.6], \
        [1.8, 1.6], [1.8, 1.2], [1.2, 1.2], [1.2, 1.6], [1.0, 1.6]]\n";

    #[test]
    fn a_deep_u_must_open_towards_the_target() {
        let m = ModelParams::default();
        assert_eq!(check(&world(U_OPEN_UP, (1.5, 3.0)), &m), vec![]);
        let away = check(&world(U_OPEN_UP, (1.5, 0.4)), &m);
        assert!(
            matches!(away[..], [Broken::HorseshoeAway { obstacle: 0, depth }] if (depth - 0.4).abs() < 1e-9),
            "{away:?}"
        );
    }

    #[test]
    fn sharp_tips_and_thin_bars_are_named() {
        let m = ModelParams::default();
        let tip = "[[obstacle]]\npoints = [[1.0, 1.0], [2.0, 1.0], [1.5, 1.5]]\n";
        let broken = check(&world(tip, (3.0, 3.0)), &m);
        // a 90° apex and two 45° base corners
        assert_eq!(broken.len(), 2, "{broken:?}");
        assert!(
            broken
                .iter()
                .all(|b| matches!(b, Broken::SharpCorner { degrees, .. }
            if (degrees - 45.0).abs() < 1e-6))
        );
        let bar = "[[obstacle]]\npoints = [[1.0, 1.0], [2.0, 1.0], [2.0, 1.1], [1.0, 1.1]]\n";
        let broken = check(&world(bar, (3.0, 3.0)), &m);
        assert!(
            matches!(broken[..], [Broken::ThinObstacle { obstacle: 0, width }] if (width - 0.1).abs() < 1e-9),
            "{broken:?}"
        );
        assert!(
            broken[0]
                .to_string()
                .starts_with("obstacle[0]: 0.100 m wide")
        );
    }

    #[test]
    fn a_target_walled_off_from_the_start_is_named() {
        let m = ModelParams::default();
        // a wall across the arena from side to side, start below it, target above
        let wall = "[[obstacle]]\npoints = [[0.0, 2.0], [4.0, 2.0], [4.0, 2.3], [0.0, 2.3]]\n";
        assert_eq!(
            check(&world(wall, (2.0, 3.5)), &m),
            vec![Broken::TargetUnreachable]
        );
        assert!(
            Broken::TargetUnreachable
                .to_string()
                .starts_with("target: walled off from the start")
        );
        // a gap of 0.5 m at its end lets the robot through
        let gap = "[[obstacle]]\npoints = [[0.0, 2.0], [3.5, 2.0], [3.5, 2.3], [0.0, 2.3]]\n";
        assert_eq!(check(&world(gap, (2.0, 3.5)), &m), vec![]);
    }

    #[test]
    fn clockwise_polygons_are_judged_alike() {
        let m = ModelParams::default();
        let cw = "[[obstacle]]\npoints = [[1.0, 1.6], [1.2, 1.6], [1.2, 1.2], [1.8, 1.2], \
            [1.8, 1.6], [2.0, 1.6], [2.0, 1.0], [1.0, 1.0]]\n";
        assert_eq!(check(&world(cw, (1.5, 3.0)), &m), vec![]);
        assert_eq!(check(&world(cw, (1.5, 0.4)), &m).len(), 1);
    }
}
