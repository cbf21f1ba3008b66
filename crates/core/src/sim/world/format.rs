//! [`World`], a validated world, and its TOML world format (SPEC §3): parsed, checked field by
//! field, written back; its edges and clearance.

use serde::Deserialize;

use crate::error::{FieldError, line_column, misplaced_key};
use crate::sim::geom::{Segment, Vec2, point_in_polygon, polygon_area2};
use crate::sim::params::ModelParams;
use crate::sim::robot::Pose;

use super::shipped::{builtin, builtin_names};

/// Number of new positions (restarts) of the task: the paper's 64.
pub const RESTARTS: usize = 64;

/// Bounds that keep validation and restart generation small.
const MAX_ARENA_SIDE: f64 = 1000.0;
const MAX_OBSTACLES: usize = 10_000;
const MAX_EDGES: usize = 100_000;
const MAX_POLYGON_POINTS: usize = 1000;

/// Whether `name` is safe as part of a file name: it can never lead out of a directory.
fn is_plain_name(name: &str) -> bool {
    (1..=64).contains(&name.len())
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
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
    ) -> Result<Self, FieldError> {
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
                return Err(FieldError::new(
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

    /// A built-in world by name (a built-in, test or held-out world: [`builtin_names`]).
    ///
    /// # Errors
    ///
    /// A [`FieldError`] naming `world` when no world has that name, listing those that do; a
    /// shipped world is tested to read, and fails only for a robot `model` it does not fit
    /// (its new positions, as [`World::from_toml`]).
    pub fn builtin(name: &str, model: &ModelParams) -> Result<Self, FieldError> {
        match builtin(name) {
            Some(text) => Self::from_toml(text, name, model),
            None => Err(FieldError::new(
                "world",
                format!(
                    "no built-in world is named `{name}` (built-in: {})",
                    builtin_names()
                ),
            )),
        }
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

    fn validate(&self, model: &ModelParams) -> Result<(), FieldError> {
        for (field, v) in [("arena.width", self.width), ("arena.height", self.height)] {
            finite(field, v)?;
            if v <= 0.0 || v > MAX_ARENA_SIDE {
                return Err(FieldError::new(
                    field,
                    format!("must be in (0, {MAX_ARENA_SIDE}] metres, found {v}"),
                ));
            }
        }
        if self.obstacles.len() > MAX_OBSTACLES {
            return Err(FieldError::new(
                "obstacle",
                format!("more than {MAX_OBSTACLES} obstacles"),
            ));
        }
        let edges: usize = self.obstacles.iter().map(Vec::len).sum();
        if edges > MAX_EDGES {
            return Err(FieldError::new(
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
            return Err(FieldError::new(
                "target",
                format!("lies inside obstacle[{i}]"),
            ));
        }
        self.validate_pose("start", &self.start, model)?;
        if let Some(restarts) = &self.restarts {
            if restarts.len() != RESTARTS {
                return Err(FieldError::new(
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

    fn validate_polygon(&self, i: usize, poly: &[Vec2]) -> Result<(), FieldError> {
        let field = format!("obstacle[{i}].points");
        if poly.len() < 3 {
            return Err(FieldError::new(
                field,
                format!("a polygon needs at least 3 points, found {}", poly.len()),
            ));
        }
        if poly.len() > MAX_POLYGON_POINTS {
            return Err(FieldError::new(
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
                return Err(FieldError::new(
                    format!("{field}[{}]", (k + 1) % n),
                    "repeats the point before it",
                ));
            }
        }
        let along = poly[1] - poly[0];
        if poly.iter().all(|p| (*p - poly[0]).cross(along) == 0.0) {
            return Err(FieldError::new(field, "the polygon has zero area"));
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
                    return Err(FieldError::new(
                        field,
                        format!("edges {a} and {b} cross: the polygon is not simple"),
                    ));
                }
            }
        }
        let area = polygon_area2(poly) / 2.0;
        if area.abs() < 1e-9 {
            return Err(FieldError::new(field, "the polygon has zero area"));
        }
        Ok(())
    }

    fn validate_point(&self, field: &str, p: Vec2) -> Result<(), FieldError> {
        finite(&format!("{field}.x"), p.x)?;
        finite(&format!("{field}.y"), p.y)?;
        self.inside_arena(field, p)
    }

    fn inside_arena(&self, field: &str, p: Vec2) -> Result<(), FieldError> {
        if p.x < 0.0 || p.x > self.width || p.y < 0.0 || p.y > self.height {
            return Err(FieldError::new(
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
    ) -> Result<(), FieldError> {
        let p = pose.position();
        if let Some(i) = self.obstacles.iter().position(|o| point_in_polygon(p, o)) {
            return Err(FieldError::new(field, format!("lies inside obstacle[{i}]")));
        }
        let clearance = self.clearance(p);
        if clearance < model.robot_radius() {
            return Err(FieldError::new(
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
fn tuple(field: &str, values: &[f64], shape: &str) -> Result<(), FieldError> {
    let expected = shape.split(',').count();
    if values.len() == expected {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be {shape}, found {} numbers", values.len()),
        ))
    }
}

/// A heading in degrees: finite and within ±[`MAX_HEADING_DEG`].
fn heading(field: &str, degrees: f64) -> Result<(), FieldError> {
    finite(field, degrees)?;
    if degrees.abs() > MAX_HEADING_DEG {
        return Err(FieldError::new(
            field,
            format!("must be within ±{MAX_HEADING_DEG}°, found {degrees:?}"),
        ));
    }
    Ok(())
}

fn finite(field: &str, v: f64) -> Result<(), FieldError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be a finite number, found {v}"),
        ))
    }
}

/// A TOML error as a one-line [`FieldError`]: the field is the key the message names (with
/// the table it sits in, when the error points at an inline table), else the key at the error's
/// place; the reason carries the line and column, and the hint of [`misplaced_key`] when one
/// of the `top_level` keys was written below a table header.
pub(crate) fn toml_error(text: &str, e: &toml::de::Error, top_level: &[&str]) -> FieldError {
    let message = e.message().trim().replace('\n', " ");
    let Some(span) = e.span() else {
        return FieldError::new("file", message);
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
    FieldError::new(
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
    use super::super::fixtures::{GOOD, parse};
    use super::super::shipped::BUILTIN;
    use super::*;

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
            let w = World::builtin(name, &ModelParams::default()).unwrap();
            assert_eq!(w.name, name);
        }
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
            FieldError::new("start.heading_deg", "must be within ±360°, found 1e300")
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
            FieldError::new(
                "restarts[9].heading_deg",
                "must be within ±360°, found 720.0"
            )
        );
    }

    #[test]
    fn name_defaults_to_file_name() {
        let w = parse(&GOOD.replace("name = \"tiny\"", "")).unwrap();
        assert_eq!(w.name, "file");
    }
}
