//! The world generator (beyond the paper): from a seed and a [`Recipe`], a valid [`World`]
//! that keeps the worlds' rules ([`crate::sim::rules`]), for training controllers that must work in
//! worlds they have never seen, and for held-out worlds from seeds training never draws.
//!
//! A world is drawn in this order: the arena's size, the target (in a corner, along a wall or
//! in the open), the obstacles one by one (each a shape of the recipe, turned and placed at
//! random, kept only when it leaves `min_gap` to the walls and to every other obstacle, keeps
//! clear of the target, and breaks no rule), then a start pose anywhere free. Coordinates are
//! rounded to the millimetre, and the world is its own world file read back
//! ([`World::from_toml`] of [`World::to_toml`]), so a generated world and the file written
//! from it are the same world. A draw that fails (too few obstacles fit, or too few new
//! positions are reachable) is drawn again from the same stream.
//!
//! A recipe may instead be a mixture of families, each a recipe of its own (`[[family]]`
//! tables): the world of seed `s` is drawn from family `s mod n`, so that consecutive seeds,
//! as a draw of training worlds takes them, go through the families in turn.
//!
//! Same seed, same world on any platform: the generator uses only IEEE arithmetic and square
//! roots (turns are random unit vectors, not angles) and a keyed ChaCha stream.

use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::error::FieldError;
use crate::rng::Prng;
use crate::sim::geom::{Segment, Vec2, point_in_polygon};
use crate::sim::params::ModelParams;
use crate::sim::rules;
use crate::sim::world::{World, polygon_edges};

/// The shapes an obstacle can take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    /// A convex polygon: a rectangle with some corners cut, perhaps sheared (4–8 corners).
    Polygon,
    /// A triangle with its three tips cut (a convex hexagon).
    Triangle,
    /// A short bar: `size` long, `thickness` thick.
    Bar,
    /// A wall: a long bar, `wall_length` long.
    Wall,
    /// An L: two arms of `size` at a right angle.
    L,
    /// A T: a bar of `size` with a stem from its middle.
    T,
    /// A U or C: a floor and two arms; deeper than the IR range, it opens towards the target.
    U,
}

/// Where the target is put.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TargetPlace {
    /// 0.35–0.6 m from two walls, in one of the four corners.
    Corner,
    /// 0.35–0.6 m from one wall, at least 1 m from the corners.
    Wall,
    /// At least 1 m from every wall.
    Open,
}

/// How to draw worlds: plain data, every field with a default. Ranges are `[min, max]`,
/// inclusive, in metres unless said.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Recipe {
    /// Arena width (x extent).
    pub arena_width: [f64; 2],
    /// Arena height (y extent).
    pub arena_height: [f64; 2],
    /// How many obstacles to try to place; fewer may fit, but never fewer than the minimum.
    pub obstacles: [u32; 2],
    /// The shapes to draw from, each equally likely (list one twice to weigh it double).
    pub shapes: Vec<Shape>,
    /// The longest side of a polygon, triangle, bar, L arm, T bar or U.
    pub size: [f64; 2],
    /// The length of a wall.
    pub wall_length: [f64; 2],
    /// The thickness of bars, walls and the arms of L, T and U (at least 0.14, the rule).
    pub thickness: [f64; 2],
    /// The least gap between two obstacles, and between an obstacle and a wall.
    pub min_gap: f64,
    /// The places the target is drawn from, each equally likely.
    pub targets: Vec<TargetPlace>,
    /// The share of obstacles laid along the arena's axes (turned by a multiple of 90°), as
    /// walls, corridors and furniture are; the rest are turned at random (default 0).
    #[serde(skip_serializing_if = "is_zero")]
    pub aligned: f64,
    /// A mixture: the families the worlds are drawn from in turn (`[[family]]` tables, each
    /// a whole recipe); the recipe's own keys are then not used, and none may be given.
    #[serde(rename = "family", skip_serializing_if = "Vec::is_empty")]
    pub families: Vec<Recipe>,
}

/// Whether a share is 0: a recipe that aligns nothing writes no `aligned`, as before there
/// was any.
fn is_zero(share: &f64) -> bool {
    *share == 0.0
}

impl Default for Recipe {
    fn default() -> Self {
        Self {
            arena_width: [3.0, 8.0],
            arena_height: [3.0, 6.0],
            obstacles: [1, 12],
            shapes: vec![
                Shape::Polygon,
                Shape::Triangle,
                Shape::Bar,
                Shape::Wall,
                Shape::L,
                Shape::T,
                Shape::U,
            ],
            size: [0.35, 1.2],
            wall_length: [1.2, 3.0],
            thickness: [0.15, 0.3],
            min_gap: 0.6,
            targets: vec![TargetPlace::Corner, TargetPlace::Wall, TargetPlace::Open],
            aligned: 0.0,
            families: Vec::new(),
        }
    }
}

impl Recipe {
    /// The built-in mixture, the default recipe of training in generated worlds and of
    /// `worlds --generate`: five families drawn in turn (seed `s` from family `s mod 5`),
    /// written out as `recipes/mixture.toml`, each family also a file of its own there.
    /// - sparse: [`Recipe::default`], 1–12 obstacles of seven shapes, gaps from 0.6 m;
    /// - clutter: 8–30 small polygons, triangles and bars, gaps from 0.35 m;
    /// - corridors: 4–10 × 3–8 m arenas, 2–8 walls up to 7 m long, mostly along the axes;
    /// - packed: 2.5–7 × 2.5–6 m arenas, 3–14 L, T, U and bars, gaps from 0.4 m;
    /// - large: 6–10 × 5–8 m arenas, 8–28 obstacles of seven shapes.
    pub fn mixture() -> Self {
        use Shape::{Bar, L, Polygon, T, Triangle, U, Wall};
        let sparse = Self::default();
        let clutter = Self {
            obstacles: [8, 30],
            shapes: vec![Polygon, Triangle, Bar, Polygon],
            size: [0.25, 0.6],
            thickness: [0.15, 0.2],
            min_gap: 0.35,
            aligned: 0.3,
            ..Self::default()
        };
        let corridors = Self {
            arena_width: [4.0, 10.0],
            arena_height: [3.0, 8.0],
            obstacles: [2, 8],
            shapes: vec![Wall, Wall, Wall, Bar],
            size: [0.4, 1.0],
            wall_length: [1.5, 7.0],
            min_gap: 0.4,
            aligned: 0.8,
            ..Self::default()
        };
        let packed = Self {
            arena_width: [2.5, 7.0],
            arena_height: [2.5, 6.0],
            obstacles: [3, 14],
            shapes: vec![L, T, U, L, T, Bar],
            size: [0.5, 1.2],
            min_gap: 0.4,
            aligned: 0.5,
            ..Self::default()
        };
        let large = Self {
            arena_width: [6.0, 10.0],
            arena_height: [5.0, 8.0],
            obstacles: [8, 28],
            shapes: vec![Polygon, Triangle, Bar, Wall, L, T, U],
            wall_length: [1.5, 5.0],
            min_gap: 0.4,
            aligned: 0.4,
            ..Self::default()
        };
        Self {
            families: vec![sparse, clutter, corridors, packed, large],
            ..Self::default()
        }
    }
}

/// The target keeps at least this from every obstacle, metres.
const TARGET_CLEARANCE: f64 = 0.45;
/// Tries to place one obstacle before giving up on it.
const PLACEMENT_TRIES: usize = 60;
/// Draws of a whole world before the recipe is declared impossible.
const WORLD_TRIES: usize = 40;
/// The stream of the generator's ChaCha (distinct from the GA's purposes).
const STREAM: u64 = 0x5747_454E; // "WGEN"

impl Recipe {
    /// Parses a recipe's TOML text and validates it.
    pub fn from_toml(text: &str) -> Result<Self, FieldError> {
        let recipe: Self = toml::from_str(text).map_err(|e| {
            // a recipe's only tables are its families, whose keys are a recipe's own
            let e = crate::sim::world::toml_error(text, &e, &[]);
            FieldError::new(e.field, e.reason)
        })?;
        if !recipe.families.is_empty() {
            let outside = Self {
                families: Vec::new(),
                ..recipe.clone()
            };
            if outside != Self::default() {
                return Err(FieldError::new(
                    "family",
                    "a mixture's keys go inside its [[family]] tables, none before them",
                ));
            }
        }
        recipe.validate()?;
        Ok(recipe)
    }

    /// The family the world of `seed` is drawn from: the recipe itself, or family `seed mod
    /// n` of a mixture.
    pub fn family_of(&self, seed: u64) -> &Recipe {
        match self.families.len() {
            0 => self,
            n => &self.families[(seed % n as u64) as usize],
        }
    }

    /// Checks every range, and that the smallest arena can hold the fewest obstacles; of a
    /// mixture, every family (`family[i].FIELD`), none a mixture itself.
    pub fn validate(&self) -> Result<(), FieldError> {
        if !self.families.is_empty() {
            if self.families.len() > 64 {
                return Err(FieldError::new("family", "at most 64 families"));
            }
            for (i, family) in self.families.iter().enumerate() {
                let named =
                    |e: FieldError| FieldError::new(format!("family[{i}].{}", e.field), e.reason);
                if !family.families.is_empty() {
                    return Err(named(FieldError::new(
                        "family",
                        "a family cannot be a mixture",
                    )));
                }
                family.validate().map_err(named)?;
            }
            return Ok(());
        }
        range("arena_width", self.arena_width, 2.0, 50.0)?;
        range("arena_height", self.arena_height, 2.0, 50.0)?;
        range("size", self.size, 0.14, 10.0)?;
        range("wall_length", self.wall_length, 0.14, 50.0)?;
        range("thickness", self.thickness, rules::MIN_WIDTH, 2.0)?;
        let [lo, hi] = self.obstacles;
        if lo > hi || hi > 500 {
            return Err(FieldError::new(
                "obstacles",
                format!("must be [min, max] with min <= max <= 500, found [{lo}, {hi}]"),
            ));
        }
        if !(self.min_gap.is_finite() && (0.3..=5.0).contains(&self.min_gap)) {
            return Err(FieldError::new(
                "min_gap",
                format!(
                    "must be in [0.3, 5] metres (the robot is 0.25 m wide), found {}",
                    self.min_gap
                ),
            ));
        }
        if self.shapes.is_empty() {
            return Err(FieldError::new("shapes", "must name at least one shape"));
        }
        if self.targets.is_empty() {
            return Err(FieldError::new("targets", "must name at least one place"));
        }
        if !(0.0..=1.0).contains(&self.aligned) {
            return Err(FieldError::new(
                "aligned",
                format!("must be a share in [0, 1], found {}", self.aligned),
            ));
        }
        if self.size[0] < self.thickness[1] + 0.05 {
            return Err(FieldError::new(
                "size",
                format!(
                    "its min {} must exceed thickness's max {} by 0.05 at least (the arms of \
                     L and T)",
                    self.size[0], self.thickness[1]
                ),
            ));
        }
        self.validate_fit()
    }

    /// The fewest obstacles must fit into the smallest arena: each needs its smallest
    /// footprint plus the gap around it.
    fn validate_fit(&self) -> Result<(), FieldError> {
        if self.obstacles[0] == 0 {
            return Ok(());
        }
        let (w, h) = (self.arena_width[0], self.arena_height[0]);
        let inner = (w - 2.0 * self.min_gap).min(h - 2.0 * self.min_gap);
        let smallest = self.smallest_extent();
        if inner < smallest {
            return Err(FieldError::new(
                "obstacles",
                format!(
                    "cannot fit: a {w} × {h} m arena with {} m gaps to the walls leaves no room \
                     for a {smallest} m obstacle",
                    self.min_gap
                ),
            ));
        }
        let footprint = (smallest + self.min_gap) * (self.thickness[0] + self.min_gap);
        let room = (w - self.min_gap) * (h - self.min_gap);
        let fewest = f64::from(self.obstacles[0]);
        if fewest * footprint > room {
            return Err(FieldError::new(
                "obstacles",
                format!(
                    "cannot fit: {fewest} obstacles with {} m gaps need more than the {w} × {h} m \
                     of the smallest arena",
                    self.min_gap
                ),
            ));
        }
        Ok(())
    }

    /// The longest side of the smallest shape the recipe can draw.
    fn smallest_extent(&self) -> f64 {
        self.shapes
            .iter()
            .map(|s| match s {
                Shape::Wall => self.wall_length[0],
                _ => self.size[0],
            })
            .fold(f64::INFINITY, f64::min)
    }
}

/// The first generator seed of the held-out range: training never draws a seed at or above it
/// ([`training_seed`] stays below), so worlds from `HELD_OUT..` are never seen in training.
pub const HELD_OUT: u64 = 1 << 40;

/// The generator seed of training world `index` of the run of `run_seed`: the run seed's low
/// 20 bits, then the index's low 20 bits, always below [`HELD_OUT`].
pub fn training_seed(run_seed: u64, index: u64) -> u64 {
    (run_seed & 0xF_FFFF) << 20 | (index & 0xF_FFFF)
}

/// The world of `seed` under `recipe` for a robot of `model`; its name is `gen-SEED`. The
/// recipe must be valid ([`Recipe::validate`]).
pub fn generate(recipe: &Recipe, seed: u64, model: &ModelParams) -> Result<World, FieldError> {
    let recipe = recipe.family_of(seed);
    let mut rng = Prng::seed_from_u64(seed);
    rng.set_stream(STREAM);
    let name = format!("gen-{seed}");
    for _ in 0..WORLD_TRIES {
        if let Some(world) = Draw::new(recipe, model, &mut rng).world(&name) {
            return Ok(world);
        }
    }
    Err(FieldError::new(
        "recipe",
        format!("no valid world in {WORLD_TRIES} draws for seed {seed}: the recipe is too tight"),
    ))
}

/// The header comment of a generated world's file.
pub fn header(seed: u64) -> String {
    format!(
        "Generated by gatebot (world generator, seed {seed}); edit it freely.\n\
         Units metres, x right, y up; polygons counter-clockwise."
    )
}

/// One draw of a world in progress.
struct Draw<'a> {
    recipe: &'a Recipe,
    model: &'a ModelParams,
    rng: &'a mut Prng,
    width: f64,
    height: f64,
}

impl<'a> Draw<'a> {
    fn new(recipe: &'a Recipe, model: &'a ModelParams, rng: &'a mut Prng) -> Self {
        let width = decimetres(uniform(rng, recipe.arena_width));
        let height = decimetres(uniform(rng, recipe.arena_height));
        Self {
            recipe,
            model,
            rng,
            width,
            height,
        }
    }

    /// The whole world, or `None` when this draw cannot make one.
    fn world(mut self, name: &str) -> Option<World> {
        let target = self.target();
        let count = self
            .rng
            .random_range(self.recipe.obstacles[0]..=self.recipe.obstacles[1]);
        let mut obstacles: Vec<Vec<Vec2>> = Vec::new();
        for _ in 0..count {
            if let Some(poly) = self.obstacle(target, &obstacles) {
                obstacles.push(poly);
            }
        }
        if obstacles.len() < self.recipe.obstacles[0] as usize {
            return None;
        }
        let start = self.start(target, &obstacles)?;
        let world = World {
            name: name.to_string(),
            width: self.width,
            height: self.height,
            start,
            target,
            obstacles,
            restarts: None,
        };
        // the world is its own file read back, so that the file written from it is equal
        let world = World::from_toml(&world.to_toml(""), name, self.model).ok()?;
        world.restart_positions(self.model).ok()?;
        Some(world)
    }

    fn target(&mut self) -> Vec2 {
        let (w, h) = (self.width, self.height);
        let place = self.recipe.targets[self.rng.random_range(0..self.recipe.targets.len())];
        let near = |rng: &mut Prng| uniform(rng, [0.35, 0.6]);
        let p = match place {
            TargetPlace::Corner => {
                let (dx, dy) = (near(self.rng), near(self.rng));
                let x = if self.rng.random::<bool>() {
                    dx
                } else {
                    w - dx
                };
                let y = if self.rng.random::<bool>() {
                    dy
                } else {
                    h - dy
                };
                Vec2::new(x, y)
            }
            TargetPlace::Wall => {
                let d = near(self.rng);
                let along_x = uniform(self.rng, [1.0, w - 1.0]);
                let along_y = uniform(self.rng, [1.0, h - 1.0]);
                match self.rng.random_range(0..4) {
                    0 => Vec2::new(along_x, d),
                    1 => Vec2::new(along_x, h - d),
                    2 => Vec2::new(d, along_y),
                    _ => Vec2::new(w - d, along_y),
                }
            }
            TargetPlace::Open => Vec2::new(
                uniform(self.rng, [1.0, w - 1.0]),
                uniform(self.rng, [1.0, h - 1.0]),
            ),
        };
        Vec2::new(millimetres(p.x), millimetres(p.y))
    }

    /// One obstacle that fits among `placed`, or `None` after [`PLACEMENT_TRIES`].
    fn obstacle(&mut self, target: Vec2, placed: &[Vec<Vec2>]) -> Option<Vec<Vec2>> {
        for _ in 0..PLACEMENT_TRIES {
            let shape = self.recipe.shapes[self.rng.random_range(0..self.recipe.shapes.len())];
            let local = self.shape(shape);
            let centre = Vec2::new(
                uniform(self.rng, [0.0, self.width]),
                uniform(self.rng, [0.0, self.height]),
            );
            let turn = if self.recipe.aligned > 0.0
                && uniform(self.rng, [0.0, 1.0]) < self.recipe.aligned
            {
                // along the axes: one of the four exact quarter turns
                [
                    Vec2::new(1.0, 0.0),
                    Vec2::new(0.0, 1.0),
                    Vec2::new(-1.0, 0.0),
                    Vec2::new(0.0, -1.0),
                ][self.rng.random_range(0..4)]
            } else if shape == Shape::U && pocket_depth(&local) > self.model.sensor_range {
                // a deep U opens towards the target (its mouth is local +y), give or take
                let to = target - centre;
                let towards = to * (1.0 / to.norm().max(1e-9));
                rotate(Vec2::new(towards.y, -towards.x), self.unit_within(0.6))
            } else {
                self.unit()
            };
            let poly: Vec<Vec2> = local
                .iter()
                .map(|&p| {
                    let q = centre + rotate(p, turn);
                    Vec2::new(millimetres(q.x), millimetres(q.y))
                })
                .collect();
            if self.fits(&poly, target, placed) {
                return Some(poly);
            }
        }
        None
    }

    /// Whether `poly` keeps the gaps, clears the target, is simple and breaks no rule.
    fn fits(&self, poly: &[Vec2], target: Vec2, placed: &[Vec<Vec2>]) -> bool {
        let gap = self.recipe.min_gap;
        let walls_ok = poly
            .iter()
            .all(|p| p.x.min(p.y).min(self.width - p.x).min(self.height - p.y) >= gap);
        walls_ok
            && !point_in_polygon(target, poly)
            && distance_to_point(poly, target) >= TARGET_CLEARANCE
            && placed.iter().all(|q| polygon_gap(poly, q) >= gap)
            && is_simple(poly)
            && self.keeps_rules(poly, target)
    }

    fn keeps_rules(&self, poly: &[Vec2], target: Vec2) -> bool {
        rules::check_obstacle(0, poly, target, self.model).is_empty()
    }

    /// A start pose anywhere free: a robot radius plus the restart clearance from every wall
    /// and obstacle, two reach radii from the target, heading a multiple of 15°.
    fn start(&mut self, target: Vec2, obstacles: &[Vec<Vec2>]) -> Option<crate::sim::robot::Pose> {
        let clearance = self.model.robot_radius() + self.model.restart_clearance;
        for _ in 0..200 {
            let p = Vec2::new(
                millimetres(uniform(self.rng, [clearance, self.width - clearance])),
                millimetres(uniform(self.rng, [clearance, self.height - clearance])),
            );
            let free = obstacles
                .iter()
                .all(|o| !point_in_polygon(p, o) && distance_to_point(o, p) >= clearance);
            if free && p.dist(target) >= 2.0 * self.model.reach_radius {
                let degrees = f64::from(self.rng.random_range(0..24u32) * 15);
                return Some(crate::sim::robot::Pose::new(p.x, p.y, degrees.to_radians()));
            }
        }
        None
    }

    /// A shape in its own frame, around the origin, counter-clockwise.
    fn shape(&mut self, shape: Shape) -> Vec<Vec2> {
        let r = self.recipe;
        let size = uniform(self.rng, r.size);
        let t = uniform(self.rng, r.thickness);
        let points = match shape {
            Shape::Polygon => self.polygon(size),
            Shape::Triangle => self.triangle(size),
            Shape::Bar => rectangle(size, t),
            Shape::Wall => rectangle(uniform(self.rng, r.wall_length), t),
            Shape::L => {
                let b = uniform(self.rng, [r.size[0], size]);
                vec![(0.0, 0.0), (size, 0.0), (size, t), (t, t), (t, b), (0.0, b)]
            }
            Shape::T => {
                let stem = uniform(self.rng, [0.5 * size, size]);
                let (a, s) = (size / 2.0, t / 2.0);
                vec![
                    (-s, -stem),
                    (s, -stem),
                    (s, 0.0),
                    (a, 0.0),
                    (a, t),
                    (-a, t),
                    (-a, 0.0),
                    (-s, 0.0),
                ]
            }
            Shape::U => {
                let size = size.max(2.0 * t + 0.3);
                let depth = uniform(self.rng, [t + 0.15, (0.8 * size).max(t + 0.15)]);
                vec![
                    (0.0, 0.0),
                    (size, 0.0),
                    (size, depth),
                    (size - t, depth),
                    (size - t, t),
                    (t, t),
                    (t, depth),
                    (0.0, depth),
                ]
            }
        };
        centred(points)
    }

    /// A rectangle `a` by `b` (b within half to all of a), each corner cut with probability
    /// 0.6, sheared a little with probability 0.3.
    fn polygon(&mut self, a: f64) -> Vec<(f64, f64)> {
        let b = uniform(self.rng, [(0.5 * a).max(rules::MIN_WIDTH + 0.02), a]);
        let corners = [
            (0.0, 0.0, 1.0, 1.0),
            (a, 0.0, -1.0, 1.0),
            (a, b, -1.0, -1.0),
            (0.0, b, 1.0, -1.0),
        ];
        let mut points = Vec::new();
        for (k, &(x, y, sx, sy)) in corners.iter().enumerate() {
            if self.rng.random::<f64>() < 0.6 {
                let (cx, cy) = (
                    uniform(self.rng, [0.1, 0.4]) * a,
                    uniform(self.rng, [0.1, 0.4]) * b,
                );
                // counter-clockwise: corners 0 and 2 come along x first, 1 and 3 along y
                let (along_y, along_x) = ((x, y + sy * cy), (x + sx * cx, y));
                if k % 2 == 0 {
                    points.extend([along_y, along_x]);
                } else {
                    points.extend([along_x, along_y]);
                }
            } else {
                points.push((x, y));
            }
        }
        if self.rng.random::<f64>() < 0.3 {
            let k = uniform(self.rng, [-0.3, 0.3]);
            for p in &mut points {
                p.0 += k * p.1;
            }
        }
        points
    }

    /// A triangle on a base `a`, apex 0.5–1 `a` high, its three tips cut 4–8 cm back.
    fn triangle(&mut self, a: f64) -> Vec<(f64, f64)> {
        let apex = Vec2::new(
            uniform(self.rng, [-0.3, 0.3]) * a,
            uniform(self.rng, [0.5, 1.0]) * a,
        );
        let tips = [Vec2::new(-a / 2.0, 0.0), Vec2::new(a / 2.0, 0.0), apex];
        let cut = uniform(self.rng, [0.04, 0.08]);
        let mut points = Vec::new();
        for k in 0..3 {
            let (prev, tip, next) = (tips[(k + 2) % 3], tips[k], tips[(k + 1) % 3]);
            let towards = |q: Vec2| tip + (q - tip) * (cut / q.dist(tip));
            let (p, n) = (towards(prev), towards(next));
            points.extend([(p.x, p.y), (n.x, n.y)]);
        }
        points
    }

    /// A random unit vector, uniform in angle.
    fn unit(&mut self) -> Vec2 {
        loop {
            let v = Vec2::new(
                uniform(self.rng, [-1.0, 1.0]),
                uniform(self.rng, [-1.0, 1.0]),
            );
            let n2 = v.dot(v);
            if (0.01..=1.0).contains(&n2) {
                return v * (1.0 / n2.sqrt());
            }
        }
    }

    /// A random unit vector within about `spread` radians of +x.
    fn unit_within(&mut self, spread: f64) -> Vec2 {
        let v = Vec2::new(1.0, uniform(self.rng, [-spread, spread]));
        v * (1.0 / v.norm())
    }
}

/// A uniform draw from `[lo, hi]` by IEEE arithmetic alone.
fn uniform(rng: &mut Prng, [lo, hi]: [f64; 2]) -> f64 {
    let unit = (rng.random::<u64>() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    lo + (hi - lo) * unit
}

fn millimetres(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0 + 0.0
}

fn decimetres(v: f64) -> f64 {
    (v * 10.0).round() / 10.0
}

/// `p` turned by the unit vector `u` (its angle).
fn rotate(p: Vec2, u: Vec2) -> Vec2 {
    Vec2::new(u.x * p.x - u.y * p.y, u.y * p.x + u.x * p.y)
}

fn rectangle(a: f64, b: f64) -> Vec<(f64, f64)> {
    vec![(0.0, 0.0), (a, 0.0), (a, b), (0.0, b)]
}

/// The points moved so that their bounding box is centred on the origin.
fn centred(points: Vec<(f64, f64)>) -> Vec<Vec2> {
    let (mut lo, mut hi) = (Vec2::new(f64::MAX, f64::MAX), Vec2::new(f64::MIN, f64::MIN));
    for &(x, y) in &points {
        lo = Vec2::new(lo.x.min(x), lo.y.min(y));
        hi = Vec2::new(hi.x.max(x), hi.y.max(y));
    }
    let mid = (lo + hi) * 0.5;
    points.iter().map(|&(x, y)| Vec2::new(x, y) - mid).collect()
}

/// How deep the pocket of a U in its own frame is (its mouth faces +y): the outer depth less
/// the floor.
fn pocket_depth(u: &[Vec2]) -> f64 {
    // points 0..8 as in `Draw::shape`: floor from y0 to y5, arms up to y2
    u[2].y - u[5].y
}

fn distance_to_point(poly: &[Vec2], p: Vec2) -> f64 {
    polygon_edges(poly)
        .iter()
        .map(|e| e.dist_to_point(p))
        .fold(f64::INFINITY, f64::min)
}

/// The gap between two polygons: 0 when one lies in the other, else the nearest edges'.
fn polygon_gap(p: &[Vec2], q: &[Vec2]) -> f64 {
    if point_in_polygon(p[0], q) || point_in_polygon(q[0], p) {
        return 0.0;
    }
    let (ep, eq): (Vec<Segment>, Vec<Segment>) = (polygon_edges(p), polygon_edges(q));
    ep.iter()
        .flat_map(|a| eq.iter().map(move |b| a.dist_to_segment(b)))
        .fold(f64::INFINITY, f64::min)
}

/// Whether no two non-adjacent edges meet (rounding to the millimetre can fold a thin arm).
fn is_simple(poly: &[Vec2]) -> bool {
    let edges = polygon_edges(poly);
    let n = edges.len();
    (0..n).all(|a| {
        (a + 2..n)
            .filter(|&b| !(a == 0 && b == n - 1))
            .all(|b| !edges[a].intersects(&edges[b]))
    })
}

fn range(field: &str, [lo, hi]: [f64; 2], min: f64, max: f64) -> Result<(), FieldError> {
    if lo.is_finite() && hi.is_finite() && min <= lo && lo <= hi && hi <= max {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be [min, max] with {min} <= min <= max <= {max}, found [{lo}, {hi}]"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_recipe_is_valid() {
        Recipe::default().validate().unwrap();
        assert_eq!(Recipe::from_toml("").unwrap(), Recipe::default());
    }

    #[test]
    fn a_seed_is_one_world() {
        let (r, m) = (Recipe::default(), ModelParams::default());
        let a = generate(&r, 7, &m).unwrap();
        assert_eq!(a, generate(&r, 7, &m).unwrap());
        assert_ne!(a, generate(&r, 8, &m).unwrap());
        assert_eq!(a.name, "gen-7");
    }
}
