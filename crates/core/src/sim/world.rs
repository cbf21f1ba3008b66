//! The robot's world (paper §2, §7; SPEC §3): a rectangular arena with walls, polygonal
//! obstacles (convex or concave), a start pose, the target (the coloured ball), and the 64 new
//! positions the robot is moved to after each reach.
//!
//! [`World::from_toml`] parses the TOML world format and validates it completely; every
//! rejection is a [`WorldError`] naming the field. The built-in worlds `convex`, `concave` and
//! `complex` follow the paper's worlds (a), (b) and (c) (Figs. 6, 9, 10).

use serde::Deserialize;

use crate::error::{FieldError, line_column, misplaced_key};
use crate::sim::geom::{Segment, Vec2, convex_hull, point_in_polygon, polygon_area2};
use crate::sim::params::ModelParams;
use crate::sim::robot::Pose;

/// A world file that is malformed or describes an impossible world; the field is a path into
/// the file: `obstacle[2].points[1]`, `start`, `arena.width`.
pub type WorldError = FieldError;

/// Number of new positions (restarts) of the task: the paper's 64.
pub const RESTARTS: usize = 64;

/// Bounds that keep validation and restart generation small.
const MAX_ARENA_SIDE: f64 = 1000.0;
const MAX_OBSTACLES: usize = 10_000;
const MAX_EDGES: usize = 100_000;
const MAX_POLYGON_POINTS: usize = 1000;

/// The built-in worlds: name and TOML text.
pub const BUILTIN: [(&str, &str); 3] = [
    ("convex", include_str!("../../../../worlds/convex.toml")),
    ("concave", include_str!("../../../../worlds/concave.toml")),
    ("complex", include_str!("../../../../worlds/complex.toml")),
];

/// The test worlds (`worlds/test/`): never used in training, only to see how evolved
/// controllers generalise. Name and TOML text; each is also a built-in world by its name.
pub const TEST: [(&str, &str); 5] = [
    ("open4", include_str!("../../../../worlds/test/open4.toml")),
    (
        "corridor",
        include_str!("../../../../worlds/test/corridor.toml"),
    ),
    (
        "centre6",
        include_str!("../../../../worlds/test/centre6.toml"),
    ),
    ("tall", include_str!("../../../../worlds/test/tall.toml")),
    (
        "cross5",
        include_str!("../../../../worlds/test/cross5.toml"),
    ),
];

/// The hand-made held-out worlds (`worlds/holdout/`), made by hands that never saw the world
/// generator: 3 × 3 m to 8 × 6 m, never trained in by any experiment. Name and TOML text;
/// each is also a built-in world by its name.
pub const HOLDOUT: [(&str, &str); 8] = [
    (
        "small3",
        include_str!("../../../../worlds/holdout/small3.toml"),
    ),
    (
        "open4x5",
        include_str!("../../../../worlds/holdout/open4x5.toml"),
    ),
    (
        "wall5",
        include_str!("../../../../worlds/holdout/wall5.toml"),
    ),
    (
        "tees6x4",
        include_str!("../../../../worlds/holdout/tees6x4.toml"),
    ),
    (
        "clutter6x5",
        include_str!("../../../../worlds/holdout/clutter6x5.toml"),
    ),
    (
        "zigzag3.5x6",
        include_str!("../../../../worlds/holdout/zigzag3.5x6.toml"),
    ),
    (
        "pockets7x5",
        include_str!("../../../../worlds/holdout/pockets7x5.toml"),
    ),
    (
        "wide8x6",
        include_str!("../../../../worlds/holdout/wide8x6.toml"),
    ),
];

/// A group of the worlds gatebot ships, each a built-in world by its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Group {
    /// Its key in JSON: `paper`, `test` or `holdout`.
    pub key: &'static str,
    /// Its title in what gatebot prints: `the paper's worlds`.
    pub title: &'static str,
    /// Its worlds: name and TOML text.
    pub worlds: &'static [(&'static str, &'static str)],
}

/// The worlds gatebot ships, in groups, as `gatebot worlds` lists them: the paper's, the
/// test worlds, the hand-made held-out worlds.
pub const GROUPS: [Group; 3] = [
    Group {
        key: "paper",
        title: "the paper's worlds",
        worlds: &BUILTIN,
    },
    Group {
        key: "test",
        title: "test worlds",
        worlds: &TEST,
    },
    Group {
        key: "holdout",
        title: "held-out worlds",
        worlds: &HOLDOUT,
    },
];

/// The group of [`GROUPS`] that holds the built-in world `name`.
pub fn group(name: &str) -> Option<&'static Group> {
    GROUPS
        .iter()
        .find(|g| g.worlds.iter().any(|(n, _)| *n == name))
}

/// Whether `name` is safe as part of a file name: it can never lead out of a directory.
fn is_plain_name(name: &str) -> bool {
    (1..=64).contains(&name.len())
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

/// The TOML text of a built-in world, test world or hand-made held-out world.
pub fn builtin(name: &str) -> Option<&'static str> {
    GROUPS
        .iter()
        .flat_map(|g| g.worlds)
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// Every built-in world's name, group by group: `the paper's worlds: convex, …; test worlds: …`.
pub fn builtin_names() -> String {
    let groups: Vec<String> = GROUPS
        .iter()
        .map(|g| {
            let names: Vec<&str> = g.worlds.iter().map(|(n, _)| *n).collect();
            format!("{}: {}", g.title, names.join(", "))
        })
        .collect();
    groups.join("; ")
}

/// A validated world.
#[derive(Debug, Clone, PartialEq)]
pub struct World {
    /// The world's name.
    pub name: String,
    /// Arena width (x extent), metres.
    pub width: f64,
    /// Arena height (y extent), metres.
    pub height: f64,
    /// Where every episode starts.
    pub start: Pose,
    /// The target the robot must reach.
    pub target: Vec2,
    /// Obstacles as simple polygons.
    pub obstacles: Vec<Vec<Vec2>>,
    /// The 64 new positions when the file lists them; otherwise they are generated.
    pub restarts: Option<Vec<Pose>>,
}

/// The keys of a world file's top level, which must come before its first `[[obstacle]]`.
const TOP_LEVEL: [&str; 6] = ["name", "arena", "start", "target", "restarts", "obstacle"];

/// The largest start or restart heading a file may give, degrees either way.
pub const MAX_HEADING_DEG: f64 = 360.0;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WorldToml {
    name: Option<String>,
    arena: ArenaToml,
    start: StartToml,
    target: PointToml,
    restarts: Option<Vec<Vec<f64>>>,
    #[serde(default, rename = "obstacle")]
    obstacles: Vec<ObstacleToml>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ArenaToml {
    width: f64,
    height: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StartToml {
    x: f64,
    y: f64,
    #[serde(default)]
    heading_deg: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PointToml {
    x: f64,
    y: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObstacleToml {
    points: Vec<Vec<f64>>,
}

impl World {
    /// Parses and validates a world file. `default_name` is used when the file has no `name`
    /// (SPEC: the file name without extension). The robot size comes from `model`.
    pub fn from_toml(
        text: &str,
        default_name: &str,
        model: &ModelParams,
    ) -> Result<Self, WorldError> {
        let raw: WorldToml = toml::from_str(text).map_err(|e| toml_error(text, &e, &TOP_LEVEL))?;
        for (i, o) in raw.obstacles.iter().enumerate() {
            for (k, p) in o.points.iter().enumerate() {
                tuple(&format!("obstacle[{i}].points[{k}]"), p, "[x, y]")?;
            }
        }
        for (k, p) in raw.restarts.iter().flatten().enumerate() {
            tuple(&format!("restarts[{k}]"), p, "[x, y, heading_deg]")?;
        }
        // degrees are checked before conversion so that the message names the file's value
        heading("start.heading_deg", raw.start.heading_deg)?;
        for (k, p) in raw.restarts.iter().flatten().enumerate() {
            heading(&format!("restarts[{k}].heading_deg"), p[2])?;
        }
        let name = match raw.name {
            Some(name) if !is_plain_name(&name) => {
                return Err(WorldError::new(
                    "name",
                    "must be 1 to 64 letters, digits, '-', '_' or '.', not starting with '.' \
                     (it names output directories)",
                ));
            }
            Some(name) => name,
            None if is_plain_name(default_name) => default_name.to_string(),
            None => "world".to_string(),
        };
        let world = Self {
            name,
            width: raw.arena.width,
            height: raw.arena.height,
            start: Pose::new(raw.start.x, raw.start.y, raw.start.heading_deg.to_radians()),
            target: Vec2::new(raw.target.x, raw.target.y),
            obstacles: raw
                .obstacles
                .iter()
                .map(|o| o.points.iter().map(|p| Vec2::new(p[0], p[1])).collect())
                .collect(),
            restarts: raw.restarts.map(|r| {
                r.iter()
                    .map(|p| Pose::new(p[0], p[1], p[2].to_radians()))
                    .collect()
            }),
        };
        world.validate(model)?;
        Ok(world)
    }

    /// A built-in world by name.
    pub fn builtin(name: &str, model: &ModelParams) -> Option<Result<Self, WorldError>> {
        builtin(name).map(|text| Self::from_toml(text, name, model))
    }

    /// The world as a world file (SPEC §3), after a header of `#` comment lines. Headings are
    /// written in degrees to 1e-9, so a world read from a file, or made by the generator
    /// from such a file's text, reads back equal.
    pub fn to_toml(&self, header: &str) -> String {
        let degrees = |radians: f64| (radians.to_degrees() * 1e9).round() / 1e9 + 0.0;
        let mut s = String::new();
        for line in header.lines() {
            s.push_str(&format!("# {line}\n"));
        }
        s.push_str(&format!("name = \"{}\"\n", self.name));
        s.push_str(&format!(
            "arena = {{ width = {:?}, height = {:?} }}\n",
            self.width, self.height
        ));
        s.push_str(&format!(
            "start = {{ x = {:?}, y = {:?}, heading_deg = {:?} }}\n",
            self.start.x,
            self.start.y,
            degrees(self.start.heading)
        ));
        s.push_str(&format!(
            "target = {{ x = {:?}, y = {:?} }}\n",
            self.target.x, self.target.y
        ));
        if let Some(restarts) = &self.restarts {
            s.push_str("restarts = [\n");
            for p in restarts {
                s.push_str(&format!(
                    "  [{:?}, {:?}, {:?}],\n",
                    p.x,
                    p.y,
                    degrees(p.heading)
                ));
            }
            s.push_str("]\n");
        }
        for poly in &self.obstacles {
            let points: Vec<String> = poly
                .iter()
                .map(|p| format!("[{:?}, {:?}]", p.x, p.y))
                .collect();
            s.push_str(&format!(
                "\n[[obstacle]]\npoints = [{}]\n",
                points.join(", ")
            ));
        }
        s
    }

    /// EnvDim of the fitness: the arena diagonal.
    pub fn env_dim(&self) -> f64 {
        self.width.hypot(self.height)
    }

    /// The four walls of the arena, then every obstacle edge.
    pub fn edges(&self) -> Vec<Segment> {
        let (w, h) = (self.width, self.height);
        let corners = [
            Vec2::new(0.0, 0.0),
            Vec2::new(w, 0.0),
            Vec2::new(w, h),
            Vec2::new(0.0, h),
        ];
        let mut edges = polygon_edges(&corners);
        for poly in &self.obstacles {
            edges.extend(polygon_edges(poly));
        }
        edges
    }

    /// Distance from `p` to the nearest wall or obstacle edge.
    pub fn clearance(&self, p: Vec2) -> f64 {
        self.edges()
            .iter()
            .map(|e| e.dist_to_point(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether `p` is strictly inside some obstacle.
    pub fn inside_obstacle(&self, p: Vec2) -> bool {
        self.obstacles.iter().any(|o| point_in_polygon(p, o))
    }

    fn validate(&self, model: &ModelParams) -> Result<(), WorldError> {
        for (field, v) in [("arena.width", self.width), ("arena.height", self.height)] {
            finite(field, v)?;
            if v <= 0.0 || v > MAX_ARENA_SIDE {
                return Err(WorldError::new(
                    field,
                    format!("must be in (0, {MAX_ARENA_SIDE}] metres, found {v}"),
                ));
            }
        }
        if self.obstacles.len() > MAX_OBSTACLES {
            return Err(WorldError::new(
                "obstacle",
                format!("more than {MAX_OBSTACLES} obstacles"),
            ));
        }
        let edges: usize = self.obstacles.iter().map(Vec::len).sum();
        if edges > MAX_EDGES {
            return Err(WorldError::new(
                "obstacle",
                format!("more than {MAX_EDGES} points in all"),
            ));
        }
        for (i, poly) in self.obstacles.iter().enumerate() {
            self.validate_polygon(i, poly)?;
        }
        self.validate_point("start", self.start.position())?;
        finite("target.x", self.target.x)?;
        finite("target.y", self.target.y)?;
        self.inside_arena("target", self.target)?;
        if let Some(i) = self
            .obstacles
            .iter()
            .position(|o| point_in_polygon(self.target, o))
        {
            return Err(WorldError::new(
                "target",
                format!("lies inside obstacle[{i}]"),
            ));
        }
        self.validate_pose("start", &self.start, model)?;
        if let Some(restarts) = &self.restarts {
            if restarts.len() != RESTARTS {
                return Err(WorldError::new(
                    "restarts",
                    format!(
                        "must list exactly {RESTARTS} positions, found {}",
                        restarts.len()
                    ),
                ));
            }
            for (k, pose) in restarts.iter().enumerate() {
                let field = format!("restarts[{k}]");
                self.validate_point(&field, pose.position())?;
                finite(&field, pose.heading)?;
                self.validate_pose(&field, pose, model)?;
            }
        }
        Ok(())
    }

    fn validate_polygon(&self, i: usize, poly: &[Vec2]) -> Result<(), WorldError> {
        let field = format!("obstacle[{i}].points");
        if poly.len() < 3 {
            return Err(WorldError::new(
                field,
                format!("a polygon needs at least 3 points, found {}", poly.len()),
            ));
        }
        if poly.len() > MAX_POLYGON_POINTS {
            return Err(WorldError::new(
                field,
                format!("more than {MAX_POLYGON_POINTS} points"),
            ));
        }
        for (k, p) in poly.iter().enumerate() {
            self.validate_point(&format!("{field}[{k}]"), *p)?;
        }
        let n = poly.len();
        for k in 0..n {
            if poly[k] == poly[(k + 1) % n] {
                return Err(WorldError::new(
                    format!("{field}[{}]", (k + 1) % n),
                    "repeats the point before it",
                ));
            }
        }
        let along = poly[1] - poly[0];
        if poly.iter().all(|p| (*p - poly[0]).cross(along) == 0.0) {
            return Err(WorldError::new(field, "the polygon has zero area"));
        }
        let edges = polygon_edges(poly);
        for a in 0..n {
            for b in a + 1..n {
                let adjacent = b == a + 1 || (a == 0 && b == n - 1);
                let crossing = if adjacent {
                    // adjacent edges may share only their common end: fold-backs overlap
                    folds_back(&edges[a], &edges[b])
                } else {
                    edges[a].intersects(&edges[b])
                };
                if crossing {
                    return Err(WorldError::new(
                        field,
                        format!("edges {a} and {b} cross: the polygon is not simple"),
                    ));
                }
            }
        }
        let area = polygon_area2(poly) / 2.0;
        if area.abs() < 1e-9 {
            return Err(WorldError::new(field, "the polygon has zero area"));
        }
        Ok(())
    }

    fn validate_point(&self, field: &str, p: Vec2) -> Result<(), WorldError> {
        finite(&format!("{field}.x"), p.x)?;
        finite(&format!("{field}.y"), p.y)?;
        self.inside_arena(field, p)
    }

    fn inside_arena(&self, field: &str, p: Vec2) -> Result<(), WorldError> {
        if p.x < 0.0 || p.x > self.width || p.y < 0.0 || p.y > self.height {
            return Err(WorldError::new(
                field,
                format!(
                    "({}, {}) lies outside the {} × {} arena",
                    p.x, p.y, self.width, self.height
                ),
            ));
        }
        Ok(())
    }

    fn validate_pose(
        &self,
        field: &str,
        pose: &Pose,
        model: &ModelParams,
    ) -> Result<(), WorldError> {
        let p = pose.position();
        if let Some(i) = self.obstacles.iter().position(|o| point_in_polygon(p, o)) {
            return Err(WorldError::new(field, format!("lies inside obstacle[{i}]")));
        }
        let clearance = self.clearance(p);
        if clearance < model.robot_radius() {
            return Err(WorldError::new(
                field,
                format!(
                    "is {clearance:.3} m from a wall or obstacle, closer than the robot radius {:.3} m",
                    model.robot_radius()
                ),
            ));
        }
        Ok(())
    }
}

impl World {
    /// Whether a robot of `model` can drive from the start to within reach of the target
    /// through the free space that the new positions are drawn from (grid cells with a robot
    /// radius of clearance, neighbour to neighbour). A cell reaches when its centre lies within
    /// the reach radius of the target widened by half a cell's diagonal, so that the coarse
    /// grid of a huge arena never calls a reachable target unreachable.
    pub fn target_reachable(&self, model: &ModelParams) -> bool {
        let grid = FreeGrid::new(self);
        let within = model.reach_radius + grid.step * std::f64::consts::FRAC_1_SQRT_2;
        grid.reachable_from(self.start.position(), model.robot_radius())
            .into_iter()
            .any(|cell| grid.center(cell).dist(self.target) <= within)
    }

    /// The 64 new positions of the task: the file's `restarts` when it lists them, otherwise
    /// generated by [`generate_restarts`].
    pub fn restart_positions(&self, model: &ModelParams) -> Result<Vec<Pose>, WorldError> {
        match &self.restarts {
            Some(r) => Ok(r.clone()),
            None => generate_restarts(self, model),
        }
    }
}

/// Generates the 64 new positions, spread evenly over the free space the robot can reach from
/// the start (SPEC §2), deterministically.
///
/// - Candidates are the points of a grid (5 cm, coarser in huge arenas) whose clearance from
///   every wall and obstacle is at least a robot radius + `restart_clearance`, that lie at
///   least two reach radii from the target, and that the robot can reach from the start
///   (through grid points with a robot radius of clearance).
/// - Farthest-point sampling picks 64 of them, seeded with the target as if it were already
///   chosen, so the positions cover the arena evenly and none crowds the target.
/// - The shaping bias of the paper: they are ordered from the nearest to the target to the
///   farthest, so the first legs are short and later ones add harder situations.
/// - Heading of position k: the direction of the target turned by k golden angles (137.5°),
///   so the robot starts with the target in every sector in turn.
pub fn generate_restarts(world: &World, model: &ModelParams) -> Result<Vec<Pose>, WorldError> {
    let grid = FreeGrid::new(world);
    let min_target = 2.0 * model.reach_radius;
    let min_clearance = model.robot_radius() + model.restart_clearance;
    // no new position in a concave obstacle's pocket: the clearance holds from every
    // obstacle's convex hull, not only from its edges
    let hulls: Vec<Vec<Vec2>> = world.obstacles.iter().map(|o| convex_hull(o)).collect();
    let hull_edges: Vec<Segment> = hulls.iter().flat_map(|h| polygon_edges(h)).collect();
    let outside_pockets = |p: &Vec2| {
        !hulls.iter().any(|h| point_in_polygon(*p, h))
            && hull_edges
                .iter()
                .all(|e| e.dist_to_point(*p) >= min_clearance)
    };
    let candidates: Vec<Vec2> = grid
        .reachable_from(world.start.position(), model.robot_radius())
        .into_iter()
        .filter(|&cell| grid.clearance[cell] >= min_clearance)
        .map(|cell| grid.center(cell))
        .filter(|p| p.dist(world.target) >= min_target)
        .filter(outside_pockets)
        .collect();
    if candidates.len() < RESTARTS {
        return Err(WorldError::new(
            "restarts",
            format!(
                "the free space reachable from the start holds only {} candidate new positions; \
                 list {RESTARTS} under `restarts`",
                candidates.len()
            ),
        ));
    }
    let mut nearest: Vec<f64> = candidates.iter().map(|p| p.dist(world.target)).collect();
    let mut chosen = Vec::with_capacity(RESTARTS);
    for _ in 0..RESTARTS {
        let (best, _) = nearest
            .iter()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |acc, (i, &d)| {
                    if d > acc.1 { (i, d) } else { acc }
                },
            );
        let p = candidates[best];
        chosen.push(p);
        for (d, q) in nearest.iter_mut().zip(&candidates) {
            *d = d.min(q.dist(p));
        }
    }
    chosen.sort_by(|a, b| a.dist(world.target).total_cmp(&b.dist(world.target)));
    let golden = 137.507_764_050_037_85_f64.to_radians();
    Ok(chosen
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let to_target = (world.target - *p).angle();
            Pose::new(
                p.x,
                p.y,
                crate::sim::geom::wrap_angle(to_target + k as f64 * golden),
            )
        })
        .collect())
}

/// A grid over the arena with the clearance of each cell's centre (0 inside an obstacle).
struct FreeGrid {
    step: f64,
    nx: usize,
    ny: usize,
    clearance: Vec<f64>,
}

impl FreeGrid {
    /// At most this many cells, so that huge arenas stay cheap.
    const MAX_CELLS: f64 = 250_000.0;

    fn new(world: &World) -> Self {
        let step = 0.05f64.max((world.width * world.height / Self::MAX_CELLS).sqrt());
        let nx = ((world.width / step) as usize).max(1);
        let ny = ((world.height / step) as usize).max(1);
        let edges = world.edges();
        let mut grid = Self {
            step,
            nx,
            ny,
            clearance: Vec::new(),
        };
        grid.clearance = (0..nx * ny)
            .map(|cell| {
                let p = grid.center(cell);
                if world.inside_obstacle(p) {
                    0.0
                } else {
                    edges
                        .iter()
                        .map(|e| e.dist_to_point(p))
                        .fold(f64::INFINITY, f64::min)
                }
            })
            .collect();
        grid
    }

    fn center(&self, cell: usize) -> Vec2 {
        let (i, j) = (cell % self.nx, cell / self.nx);
        Vec2::new((i as f64 + 0.5) * self.step, (j as f64 + 0.5) * self.step)
    }

    /// The cells with at least `clearance` connected (4-neighbour) through such cells to the
    /// one nearest `p`, in index order: where a robot needing that clearance can go from `p`.
    fn reachable_from(&self, p: Vec2, clearance: f64) -> Vec<usize> {
        let free: Vec<bool> = self.clearance.iter().map(|c| *c >= clearance).collect();
        let Some(seed) = (0..free.len())
            .filter(|&c| free[c])
            .min_by(|&a, &b| self.center(a).dist(p).total_cmp(&self.center(b).dist(p)))
        else {
            return Vec::new();
        };
        let mut seen = vec![false; free.len()];
        let mut queue = std::collections::VecDeque::from([seed]);
        seen[seed] = true;
        while let Some(c) = queue.pop_front() {
            let (i, j) = (c % self.nx, c / self.nx);
            let neighbours = [
                (i > 0).then(|| c - 1),
                (i + 1 < self.nx).then(|| c + 1),
                (j > 0).then(|| c - self.nx),
                (j + 1 < self.ny).then(|| c + self.nx),
            ];
            for n in neighbours.into_iter().flatten() {
                if free[n] && !seen[n] {
                    seen[n] = true;
                    queue.push_back(n);
                }
            }
        }
        (0..seen.len()).filter(|&c| seen[c]).collect()
    }
}

/// Whether two edges that share an end overlap along a line (the polygon doubles back).
fn folds_back(e: &Segment, f: &Segment) -> bool {
    let (u, v) = (e.b - e.a, f.b - f.a);
    u.cross(v) == 0.0 && u.dot(v) < 0.0
}

/// The closed ring of edges of a polygon.
pub fn polygon_edges(points: &[Vec2]) -> Vec<Segment> {
    let n = points.len();
    (0..n)
        .map(|i| Segment::new(points[i], points[(i + 1) % n]))
        .collect()
}

/// Checks that `values` has as many numbers as `shape` (`[x, y]`) names.
fn tuple(field: &str, values: &[f64], shape: &str) -> Result<(), WorldError> {
    let expected = shape.split(',').count();
    if values.len() == expected {
        Ok(())
    } else {
        Err(WorldError::new(
            field,
            format!("must be {shape}, found {} numbers", values.len()),
        ))
    }
}

/// A heading in degrees: finite and within ±[`MAX_HEADING_DEG`].
fn heading(field: &str, degrees: f64) -> Result<(), WorldError> {
    finite(field, degrees)?;
    if degrees.abs() > MAX_HEADING_DEG {
        return Err(WorldError::new(
            field,
            format!("must be within ±{MAX_HEADING_DEG}°, found {degrees:?}"),
        ));
    }
    Ok(())
}

fn finite(field: &str, v: f64) -> Result<(), WorldError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(WorldError::new(
            field,
            format!("must be a finite number, found {v}"),
        ))
    }
}

/// A TOML error as a one-line [`WorldError`]: the field is the key the message names (with
/// the table it sits in, when the error points at an inline table), else the key at the error's
/// place; the reason carries the line and column, and the hint of [`misplaced_key`] when one
/// of the `top_level` keys was written below a table header.
pub(crate) fn toml_error(text: &str, e: &toml::de::Error, top_level: &[&str]) -> WorldError {
    let message = e.message().trim().replace('\n', " ");
    let Some(span) = e.span() else {
        return WorldError::new("file", message);
    };
    let (line, column) = line_column(text, span.start);
    let snippet = text.get(span.clone()).unwrap_or("").trim();
    let named = ["missing field `", "unknown field `"]
        .iter()
        .find_map(|p| message.strip_prefix(p))
        .and_then(|rest| rest.split('`').next());
    let field = match (named, key_before(text, span.start)) {
        (Some(name), Some(table)) => format!("{table}.{name}"),
        (Some(name), None) => name.to_string(),
        (None, Some(key)) => key.to_string(),
        (None, None) if is_key(snippet) => snippet.to_string(),
        (None, None) => format!("line {line}"),
    };
    let hint = misplaced_key(text, span.start, &message, top_level)
        .map_or_else(String::new, |h| format!("; {h}"));
    WorldError::new(
        field,
        format!("{message} (line {line}, column {column}){hint}"),
    )
}

fn is_key(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 40
        && s.chars()
            .all(|c| c.is_alphanumeric() || c == '_' || c == '-')
}

/// The key whose value starts at `offset`, as `start` in `start = { x = 1 }`.
fn key_before(text: &str, offset: usize) -> Option<&str> {
    let head = text.get(..offset)?;
    let head = head[head.rfind('\n').map_or(0, |i| i + 1)..].trim_end();
    let head = head.strip_suffix('=')?.trim_end();
    let key = head
        .rsplit(|c: char| !(c.is_alphanumeric() || c == '_' || c == '-'))
        .next()?;
    is_key(key).then_some(key)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
name = "tiny"
arena = { width = 4.0, height = 4.0 }
start = { x = 0.4, y = 3.6, heading_deg = 0.0 }
target = { x = 3.4, y = 2.0 }
[[obstacle]]
points = [[1.0, 1.0], [1.5, 1.0], [1.5, 1.5], [1.0, 1.5]]
"#;

    fn parse(text: &str) -> Result<World, WorldError> {
        World::from_toml(text, "file", &ModelParams::default())
    }

    #[test]
    fn good_world_parses() {
        let w = parse(GOOD).unwrap();
        assert_eq!(w.name, "tiny");
        assert_eq!(w.edges().len(), 8);
        assert!((w.env_dim() - 32f64.sqrt()).abs() < 1e-12);
        assert!(w.restarts.is_none());
    }

    #[test]
    fn builtin_worlds_are_valid() {
        for (name, _) in BUILTIN {
            let w = World::builtin(name, &ModelParams::default())
                .unwrap()
                .unwrap();
            assert_eq!(w.name, name);
        }
    }

    #[test]
    fn generated_restarts_are_clear_spread_and_ordered() {
        let model = ModelParams::default();
        let w = parse(GOOD).unwrap();
        let r = w.restart_positions(&model).unwrap();
        assert_eq!(r.len(), RESTARTS);
        for p in &r {
            assert!(w.clearance(p.position()) >= model.robot_radius() + 0.05 - 1e-12);
            assert!(p.position().dist(w.target) >= 2.0 * model.reach_radius);
            assert!(!w.inside_obstacle(p.position()));
        }
        let d: Vec<f64> = r.iter().map(|p| p.position().dist(w.target)).collect();
        assert!(d.windows(2).all(|w| w[0] <= w[1]), "near to far");
        // evenly spread: no two closer than a third of the even spacing of 64 points
        let spacing = (16.0f64 / 64.0).sqrt();
        for (i, a) in r.iter().enumerate() {
            for b in &r[i + 1..] {
                assert!(a.position().dist(b.position()) > spacing / 3.0);
            }
        }
        assert_eq!(r, w.restart_positions(&model).unwrap(), "deterministic");
    }

    #[test]
    fn a_top_level_key_below_an_obstacle_says_where_it_belongs() {
        let text = format!("{GOOD}restarts = []\n");
        let err = parse(&text).unwrap_err();
        assert_eq!(err.field, "restarts");
        assert!(
            err.reason.ends_with(
                "; `restarts` must come before the first `[[obstacle]]` (TOML puts the keys \
                 after a table header inside that table)"
            ),
            "{err}"
        );
        let err = parse(&format!("{GOOD}colour = 1\n")).unwrap_err();
        assert!(!err.reason.contains("must come before"), "{err}");
    }

    #[test]
    fn headings_beyond_a_full_turn_either_way_are_refused() {
        let start = "heading_deg = 0.0";
        for ok in ["360.0", "-360.0", "-90.5"] {
            parse(&GOOD.replace(start, &format!("heading_deg = {ok}"))).unwrap();
        }
        let err = parse(&GOOD.replace(start, "heading_deg = 1e300")).unwrap_err();
        assert_eq!(
            err,
            WorldError::new("start.heading_deg", "must be within ±360°, found 1e300")
        );
        let err = parse(&GOOD.replace(start, "heading_deg = -360.5")).unwrap_err();
        assert_eq!(err.field, "start.heading_deg");
        let rows: Vec<String> = (0..RESTARTS)
            .map(|k| {
                format!(
                    "[{}, 3.5, {}]",
                    0.3 + 0.05 * k as f64,
                    if k == 9 { 720 } else { 0 }
                )
            })
            .collect();
        let listed = GOOD.replace(
            "[[obstacle]]",
            &format!("restarts = [{}]\n[[obstacle]]", rows.join(", ")),
        );
        let err = parse(&listed).unwrap_err();
        assert_eq!(
            err,
            WorldError::new(
                "restarts[9].heading_deg",
                "must be within ±360°, found 720.0"
            )
        );
    }

    #[test]
    fn every_shipped_world_has_a_group() {
        let key = |name| group(name).map(|g| g.key);
        assert_eq!(key("convex"), Some("paper"));
        assert_eq!(key("cross5"), Some("test"));
        assert_eq!(key("wide8x6"), Some("holdout"));
        assert_eq!(key("nope"), None);
        let listed: usize = GROUPS.iter().map(|g| g.worlds.len()).sum();
        assert_eq!(listed, BUILTIN.len() + TEST.len() + HOLDOUT.len());
    }

    #[test]
    fn name_defaults_to_file_name() {
        let w = parse(&GOOD.replace("name = \"tiny\"", "")).unwrap();
        assert_eq!(w.name, "file");
    }
}
