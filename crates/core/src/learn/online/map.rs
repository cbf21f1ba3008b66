//! The robot's learned model of its world (paper §7.2's outlook, issue 18): an occupancy grid
//! built from its own readings only — the six IR bits and the bumpers, placed by where the
//! robot believes it is (odometry) — the target's place from its camera, and the world they
//! make, in which the exact simulator can evolve controllers. The arena's size is given (the
//! robot is placed at known new positions inside it); the obstacles and the target are not.
//!
//! Each cell holds evidence per sensor, counted in whole steps: a ray of a proximity bit that
//! reads 0 saw every cell along it free (−1 each); a bit that reads 1 saw something along one
//! of its rays, which is not known, so every cell along them not yet known free gets +1; a
//! bump puts +4 on the
//! cell just ahead of the rim; a cell the robot's body covered was free (−8 each step). A cell
//! is occupied when the evidence of the sensors the robot trusts, its bumps and its body is
//! above 0.
//!
//! The target: each step's camera sector votes for every cell in that sector seen from the
//! believed pose; the estimate is the centre of the cells with the most votes until the robot
//! first reaches the target, then the mean of the believed poses at its reaches. The robot's
//! checks of its own sensors and motors against the map are [`super::diagnosis`]'s.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::sim::geom::{Segment, Vec2};
use crate::sim::params::ModelParams;
use crate::sim::robot::{FOLD, Frame, Motion, Pose, RAY_BEARINGS_DEG, Scene, target_sector};
use crate::sim::task::Task;
use crate::sim::world::World;
use crate::sim::world_model::{WorldModel, with_motors};

/// Evidence a bump adds to the cell ahead of the robot.
const BUMP: i16 = 4;

/// The evidence layers of a cell: one per proximity input, then the bumps', then the robot's
/// own body's.
const LAYERS: usize = 8;

/// The bumps' layer.
const BUMPS: usize = 6;

/// The body's layer: where the robot has been is free.
const BODY: usize = 7;

/// Evidence the robot's body takes from each cell it covers, each step.
const BODY_FREE: i16 = -8;

/// Evidence of the rest of the map that makes a prediction sure.
const SURE: i32 = 3;

/// The part of the sensor range within which an occupied cell must lie to predict a 1.
const SURE_RANGE: f64 = 0.7;

/// The learned occupancy grid of an arena, and the target's votes.
#[derive(Debug, Clone, PartialEq)]
pub struct LearnedMap {
    width: f64,
    height: f64,
    cell: f64,
    columns: usize,
    rows: usize,
    /// Per cell, the evidence of each layer.
    evidence: Vec<[i16; LAYERS]>,
    /// The proximity inputs whose readings count (bit i = input xi).
    trusted: u8,
    /// Per cell, the camera's votes for the target being there.
    votes: Vec<u32>,
    /// The believed positions at the reaches, summed, and how many.
    reaches: (Vec2, u32),
}

impl LearnedMap {
    /// An empty map of a `width` × `height` arena in square cells of side `cell`, every
    /// sensor trusted.
    pub fn new(width: f64, height: f64, cell: f64) -> Self {
        let columns = (width / cell).ceil().max(1.0) as usize;
        let rows = (height / cell).ceil().max(1.0) as usize;
        Self {
            width,
            height,
            cell,
            columns,
            rows,
            evidence: vec![[0; LAYERS]; columns * rows],
            trusted: 0x3f,
            votes: vec![0; columns * rows],
            reaches: (Vec2::new(0.0, 0.0), 0),
        }
    }

    /// The cell holding `p`, if it is inside the arena.
    fn cell_of(&self, p: Vec2) -> Option<usize> {
        if p.x < 0.0 || p.y < 0.0 || p.x >= self.width || p.y >= self.height {
            return None;
        }
        let (c, r) = ((p.x / self.cell) as usize, (p.y / self.cell) as usize);
        (c < self.columns && r < self.rows).then(|| r * self.columns + c)
    }

    /// The cells along the rays of proximity input `bit` from `pose`, out to `reach` beyond
    /// the rim, each once per ray, in order along it.
    fn cells_along(&self, pose: &Pose, bit: usize, rim: f64, reach: f64) -> Vec<usize> {
        let samples = (reach / (self.cell / 2.0)).ceil().max(1.0) as usize;
        let mut cells = Vec::new();
        for dir in ray_directions(pose, bit) {
            let mut last = None;
            for s in 1..=samples {
                let d = rim + reach * s as f64 / samples as f64;
                let here = self.cell_of(pose.position() + dir * d);
                if let Some(c) = here.filter(|_| here != last) {
                    cells.push(c);
                }
                last = here;
            }
        }
        cells
    }

    /// What the robot sensed, `inputs` (its 8 input bits), at the pose it believes it has,
    /// `pose`: the 6 proximity bits as evidence, the target sector as votes.
    pub fn observe(&mut self, pose: &Pose, inputs: u8, model: &ModelParams) {
        for bit in 0..6 {
            let seen = inputs & (1 << bit) != 0;
            for c in self.cells_along(pose, bit, model.robot_radius(), model.sensor_range) {
                // what is known free is not what a 1 saw: it saw something beyond
                if seen && self.evidence_without(c, 0) < 0 {
                    continue;
                }
                let e = &mut self.evidence[c][bit];
                *e = e.saturating_add(if seen { 1 } else { -1 });
            }
        }
        self.covered(pose, model.robot_radius());
        let frame = Frame::new(*pose);
        let sector = inputs >> 6;
        for k in 0..self.votes.len() {
            if target_sector(&frame, self.centre(k)) == sector {
                self.votes[k] += 1;
            }
        }
    }

    /// The cells whose centres the robot's disc covers at `pose` are free: a 1 of a sensor
    /// spreads over every cell along its rays, and the near ones are where the robot drives.
    fn covered(&mut self, pose: &Pose, radius: f64) {
        let (x, y) = (pose.x, pose.y);
        let span = |v: f64, limit: usize| {
            let first = ((v - radius) / self.cell).floor().max(0.0) as usize;
            let last = (((v + radius) / self.cell).floor().max(0.0) as usize).min(limit - 1);
            first..=last
        };
        for r in span(y, self.rows) {
            for c in span(x, self.columns) {
                let k = r * self.columns + c;
                if self.centre(k).dist(pose.position()) <= radius {
                    let e = &mut self.evidence[k][BODY];
                    *e = e.saturating_add(BODY_FREE);
                }
            }
        }
    }

    /// The robot, believing itself at `pose`, bumped into something trying `motion`: when it
    /// was going straight, forward or backward, the cell just beyond its rim that way is
    /// occupied (an arc or a turn touches somewhere round its side, which is not known).
    pub fn bumped(&mut self, pose: &Pose, motion: Motion, model: &ModelParams) {
        let ahead = match motion {
            Motion::Forward => 1.0,
            Motion::Backward => -1.0,
            _ => return,
        };
        let dir = Vec2::new(pose.heading.cos(), pose.heading.sin()) * ahead;
        let p = pose.position() + dir * (model.robot_radius() + self.cell / 2.0);
        if let Some(c) = self.cell_of(p) {
            let e = &mut self.evidence[c][BUMPS];
            *e = e.saturating_add(BUMP);
        }
    }

    /// The robot reached the target believing itself at `pose`.
    pub fn reached(&mut self, pose: &Pose) {
        let (sum, n) = self.reaches;
        self.reaches = (sum + pose.position(), n + 1);
    }

    /// Stops counting the readings of the proximity inputs of `mask`, past and future.
    pub fn distrust(&mut self, mask: u8) {
        self.trusted &= !mask;
    }

    /// The proximity inputs whose readings count.
    pub fn trusted(&self) -> u8 {
        self.trusted
    }

    /// The evidence of cell `c` from the trusted sensors other than those of `leave_out`, the
    /// bumps and the body.
    fn evidence_without(&self, c: usize, leave_out: u8) -> i32 {
        let counted = self.trusted & !leave_out;
        let e = &self.evidence[c];
        let sensors: i32 = (0..6)
            .filter(|b| counted & (1 << b) != 0)
            .map(|b| i32::from(e[b]))
            .sum();
        sensors + i32::from(e[BUMPS]) + i32::from(e[BODY])
    }

    fn is_occupied(&self, c: usize) -> bool {
        self.evidence_without(c, 0) > 0
    }

    /// What the rest of the map says proximity input `bit` should read at `pose`, where it is
    /// sure: 1 when the other sensors, the bumps and the body together hold a cell well inside
    /// its range along its rays occupied (evidence 3 or more, 2 cells to 0.7 of the range
    /// beyond the rim: not the cells by the rim, where every sensor's rays meet, nor the far
    /// ones, where a sensor's threshold and a little drift of the pose decide), 0 when they
    /// hold every cell along them out to the range free as surely and no ray leaves the arena
    /// (its wall, which the robot was told of, lies beyond the cells); unknown otherwise.
    pub fn predicted(&self, pose: &Pose, bit: usize, model: &ModelParams) -> Option<bool> {
        let rim = model.robot_radius() + 2.0 * self.cell;
        let reach = SURE_RANGE * model.sensor_range - 2.0 * self.cell;
        let near = self.cells_along(pose, bit, rim, reach);
        if near
            .iter()
            .any(|&c| self.evidence_without(c, 1 << bit) >= SURE)
        {
            return Some(true);
        }
        let (rim, reach) = (model.robot_radius(), model.sensor_range + self.cell);
        if self.leaves_arena(pose, bit, rim + reach) {
            return None;
        }
        let all = self.cells_along(pose, bit, rim, reach);
        let free = !all.is_empty()
            && all
                .iter()
                .all(|&c| self.evidence_without(c, 1 << bit) <= -SURE);
        free.then_some(false)
    }

    /// Whether a ray of proximity input `bit` from `pose` ends outside the arena within
    /// `length` of the centre (the arena is a rectangle, so such a ray meets its wall).
    fn leaves_arena(&self, pose: &Pose, bit: usize, length: f64) -> bool {
        ray_directions(pose, bit).any(|dir| self.cell_of(pose.position() + dir * length).is_none())
    }

    /// Whether the cell holding `p` is occupied.
    pub fn occupied(&self, p: Vec2) -> bool {
        self.cell_of(p).is_some_and(|c| self.is_occupied(c))
    }

    /// The centres of the occupied cells.
    pub fn occupied_cells(&self) -> Vec<Vec2> {
        (0..self.evidence.len())
            .filter(|&c| self.is_occupied(c))
            .map(|c| self.centre(c))
            .collect()
    }

    /// The side of a cell, m.
    pub fn cell(&self) -> f64 {
        self.cell
    }

    fn centre(&self, k: usize) -> Vec2 {
        let (c, r) = (k % self.columns, k / self.columns);
        Vec2::new((c as f64 + 0.5) * self.cell, (r as f64 + 0.5) * self.cell)
    }

    /// Where the robot believes the target is: the mean of its believed positions at its
    /// reaches, or before the first the centre of the cells the camera voted for most (the
    /// arena's centre before any vote).
    pub fn target(&self) -> Vec2 {
        let (sum, n) = self.reaches;
        if n > 0 {
            return sum * (1.0 / f64::from(n));
        }
        let most = self.votes.iter().copied().max().unwrap_or(0);
        if most == 0 {
            return Vec2::new(self.width / 2.0, self.height / 2.0);
        }
        let best: Vec<Vec2> = (0..self.votes.len())
            .filter(|&k| self.votes[k] == most)
            .map(|k| self.centre(k))
            .collect();
        let sum = best.iter().fold(Vec2::new(0.0, 0.0), |a, &p| a + p);
        sum * (1.0 / best.len() as f64)
    }

    /// The runs of occupied cells in row `r`, as column spans `[first, end)`.
    fn occupied_runs(&self, r: usize) -> Vec<(usize, usize)> {
        runs(self.columns, |c| self.is_occupied(r * self.columns + c))
    }

    /// The rectangle of columns `span` over rows `rows` (`[first, end)`), in metres.
    fn rectangle(&self, span: (usize, usize), rows: (usize, usize)) -> Vec<Vec2> {
        // rounded to the nanometre, so that the world file reads 0.85, not 0.8500000000000001
        let nm = |v: f64| (v * 1e9).round() / 1e9;
        let x = |c: usize| nm(c as f64 * self.cell).min(self.width);
        let y = |r: usize| nm(r as f64 * self.cell).min(self.height);
        vec![
            Vec2::new(x(span.0), y(rows.0)),
            Vec2::new(x(span.1), y(rows.0)),
            Vec2::new(x(span.1), y(rows.1)),
            Vec2::new(x(span.0), y(rows.1)),
        ]
    }

    /// The world the map makes of `world` (its arena, start and new positions): its obstacles
    /// the occupied cells as rectangles — each row's runs of them, a run carried on down the
    /// rows below while they have the same run — and its target [`LearnedMap::target`].
    pub fn world(&self, world: &World) -> World {
        let mut obstacles = Vec::new();
        // the runs still growing down the rows, with the row each began at
        let mut open: Vec<((usize, usize), usize)> = Vec::new();
        for r in 0..=self.rows {
            let runs = if r < self.rows {
                self.occupied_runs(r)
            } else {
                Vec::new()
            };
            let mut next = Vec::new();
            for (span, first_row) in open {
                if runs.contains(&span) {
                    next.push((span, first_row));
                } else {
                    obstacles.push(self.rectangle(span, (first_row, r)));
                }
            }
            for span in runs {
                if !next.iter().any(|(s, _)| *s == span) {
                    next.push((span, r));
                }
            }
            open = next;
        }
        World {
            name: format!("{}-learned", world.name),
            obstacles,
            target: self.target(),
            ..world.clone()
        }
    }

    /// Whether cell (column `c`, row `r`) is occupied; outside the grid it is not.
    fn occupied_at(&self, c: isize, r: isize) -> bool {
        let inside = c >= 0 && r >= 0 && (c as usize) < self.columns && (r as usize) < self.rows;
        inside && self.is_occupied(r as usize * self.columns + c as usize)
    }

    /// The outline of the occupied cells: every side between an occupied cell and a free one,
    /// runs of them along a line as one segment. The same obstacles as
    /// [`LearnedMap::world`]'s rectangles for the robot's disc and rays, without the sides
    /// between two occupied cells, which nothing outside can touch.
    pub fn outline(&self) -> Vec<Segment> {
        self.outline_sides().into_iter().map(|(s, _)| s).collect()
    }

    /// The learned obstacles as bodies: the [`LearnedMap::outline`] of each set of occupied
    /// cells that touch (at a side or a corner), which training noise moves as one, as reality
    /// moves an obstacle whole.
    pub fn bodies(&self) -> Vec<Vec<Segment>> {
        let (labels, count) = self.body_labels();
        let mut bodies = vec![Vec::new(); count];
        for (segment, cell) in self.outline_sides() {
            bodies[labels[cell]].push(segment);
        }
        bodies
    }

    /// Each occupied cell's body (the cells that touch it at a side or a corner, and theirs),
    /// numbered from 0 in the order of their first cell, and how many bodies there are; free
    /// cells get `usize::MAX`.
    fn body_labels(&self) -> (Vec<usize>, usize) {
        let mut labels = vec![usize::MAX; self.evidence.len()];
        let mut count = 0;
        for first in 0..labels.len() {
            if labels[first] != usize::MAX || !self.is_occupied(first) {
                continue;
            }
            labels[first] = count;
            let mut queue = VecDeque::from([first]);
            while let Some(k) = queue.pop_front() {
                let (c, r) = ((k % self.columns) as isize, (k / self.columns) as isize);
                for (dc, dr) in [
                    (-1, -1),
                    (0, -1),
                    (1, -1),
                    (-1, 0),
                    (1, 0),
                    (-1, 1),
                    (0, 1),
                    (1, 1),
                ] {
                    let (nc, nr) = (c + dc, r + dr);
                    if !self.occupied_at(nc, nr) {
                        continue;
                    }
                    let n = nr as usize * self.columns + nc as usize;
                    if labels[n] == usize::MAX {
                        labels[n] = count;
                        queue.push_back(n);
                    }
                }
            }
            count += 1;
        }
        (labels, count)
    }

    /// The [`LearnedMap::outline`]'s segments, each with an occupied cell it bounds (every
    /// cell along a run lies in one body: two in a row on its occupied side touch at a side,
    /// on opposite sides at a corner).
    fn outline_sides(&self) -> Vec<(Segment, usize)> {
        let nm = |v: f64| (v * 1e9).round() / 1e9;
        let at = |c: usize, r: usize| {
            Vec2::new(
                nm(c as f64 * self.cell).min(self.width),
                nm(r as f64 * self.cell).min(self.height),
            )
        };
        // a side of cell (c, r) on the outline: occupied on one side of it and not the other
        let side = |c: usize, r: usize, dc: isize, dr: isize| {
            let (c, r) = (c as isize, r as isize);
            self.occupied_at(c, r) != self.occupied_at(c - dc, r - dr)
        };
        // the occupied one of cell (c, r) and the cell before it
        let occupied = |c: usize, r: usize, dc: usize, dr: usize| {
            if self.occupied_at(c as isize, r as isize) {
                r * self.columns + c
            } else {
                (r - dr) * self.columns + (c - dc)
            }
        };
        let mut sides = Vec::new();
        // horizontal sides: between row r − 1 and row r, along the columns
        for r in 0..=self.rows {
            for (first, end) in runs(self.columns, |c| side(c, r, 0, 1)) {
                let segment = Segment::new(at(first, r), at(end, r));
                sides.push((segment, occupied(first, r, 0, 1)));
            }
        }
        // vertical sides: between column c − 1 and column c, along the rows
        for c in 0..=self.columns {
            for (first, end) in runs(self.rows, |r| side(c, r, 1, 0)) {
                let segment = Segment::new(at(c, first), at(c, end));
                sides.push((segment, occupied(c, first, 1, 0)));
            }
        }
        sides
    }
}

/// The learned model as a world model: the exact simulator on the arena's walls and the
/// occupied cells' [`LearnedMap::outline`], with the target where the robot believes it is,
/// from the task's new positions (the task's world is [`LearnedMap::world`]); the GA evolves
/// controllers in it without touching the real world. The map is what the robot knows now:
/// every key draws the same model; `motors` are the wheels' gains the robot measured
/// ([`MotorCheck::gains`](super::diagnosis::MotorCheck::gains)).
impl WorldModel for LearnedMap {
    type Sim = Scene;

    fn with_motors(&self, task: &Task, _key: u64, motors: [f64; 2]) -> Task {
        let world = self.world(task.world());
        let walls = World {
            obstacles: Vec::new(),
            ..world.clone()
        };
        let mut edges = walls.edges();
        edges.extend(self.outline());
        let scene = with_motors(Scene::new(edges, world.target, task.model()), motors);
        task.in_simulator(world, scene)
    }
}

/// The unit directions, in the world, of the rays of proximity input `bit` from `pose`.
fn ray_directions(pose: &Pose, bit: usize) -> impl Iterator<Item = Vec2> + '_ {
    RAY_BEARINGS_DEG
        .iter()
        .enumerate()
        .filter(move |&(k, _)| FOLD[bit] & (1 << k) != 0)
        .map(|(_, bearing)| {
            let angle = pose.heading - bearing.to_radians();
            Vec2::new(angle.cos(), angle.sin())
        })
}

/// How near a learned cell must lie to a true edge to agree with it, m (two cells).
pub const AGREEMENT_TOLERANCE: f64 = 0.1;

/// How well a learned map agrees with the true world, where the robot has been.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Agreement {
    /// Of the occupied cells, the share whose centre lies within [`AGREEMENT_TOLERANCE`] of a
    /// true obstacle's edge or a wall.
    pub precision: f64,
    /// Of the true edges where the robot has been (points a cell apart along every obstacle
    /// and wall, each within the sensors' reach of a real position), the share with an
    /// occupied cell within [`AGREEMENT_TOLERANCE`].
    pub recall: f64,
}

impl LearnedMap {
    /// The map against `world`, the true world, where the robot was at `visited`.
    pub fn agreement(&self, world: &World, visited: &[Vec2], model: &ModelParams) -> Agreement {
        let edges = world.edges();
        let occupied: Vec<usize> = (0..self.evidence.len())
            .filter(|&k| self.is_occupied(k))
            .collect();
        let near_edge = |p: Vec2| {
            edges
                .iter()
                .any(|e| e.dist_to_point(p) <= AGREEMENT_TOLERANCE)
        };
        let precise = occupied
            .iter()
            .filter(|&&k| near_edge(self.centre(k)))
            .count();
        let mut was_near = vec![false; self.evidence.len()];
        for &p in visited {
            if let Some(k) = self.cell_of(p) {
                was_near[k] = true;
            }
        }
        let reach = model.robot_radius() + model.sensor_range;
        let (mut seen, mut found) = (0usize, 0usize);
        for e in &edges {
            let n = (e.b - e.a).norm() / self.cell;
            for i in 0..=n.ceil() as usize {
                let p = e.a + (e.b - e.a) * (i as f64 / n.ceil().max(1.0));
                if !self.any_cell_near(p, reach, |k| was_near[k]) {
                    continue;
                }
                seen += 1;
                found += usize::from(
                    self.any_cell_near(p, AGREEMENT_TOLERANCE, |k| self.is_occupied(k)),
                );
            }
        }
        let share = |a: usize, b: usize| if b == 0 { 0.0 } else { a as f64 / b as f64 };
        Agreement {
            precision: share(precise, occupied.len()),
            recall: share(found, seen),
        }
    }

    /// Whether a cell whose centre lies within `radius` of `p` is `wanted`.
    fn any_cell_near(&self, p: Vec2, radius: f64, wanted: impl Fn(usize) -> bool) -> bool {
        let span = |v: f64, n: usize| {
            let lo = ((v - radius) / self.cell).floor().max(0.0) as usize;
            let hi = (((v + radius) / self.cell).floor() as usize).min(n - 1);
            lo..=hi
        };
        span(p.y, self.rows).any(|r| {
            span(p.x, self.columns).any(|c| {
                let k = r * self.columns + c;
                self.centre(k).dist(p) <= radius && wanted(k)
            })
        })
    }
}

/// The maximal runs of `0..n` on which `side` holds, each as `(first, end)`: `first` the
/// first index of the run, `end` one past its last.
fn runs(n: usize, side: impl Fn(usize) -> bool) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut first = None;
    for k in 0..=n {
        match (k < n && side(k), first) {
            (true, None) => first = Some(k),
            (false, Some(f)) => {
                runs.push((f, k));
                first = None;
            }
            _ => {}
        }
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ehw::handcoded;
    use crate::sim::noisy::{NoiseParams, Noisy};
    use crate::sim::simulator::Simulator;
    use crate::sim::task::Controller;

    /// A sensor whose rays leave the arena within its range is not predicted to read 0, even
    /// where every cell along them is free: the arena's wall lies beyond them (a working right
    /// sensor beside the wall reads 1 there). In the open, the same free cells predict 0.
    #[test]
    fn a_ray_that_meets_the_arena_wall_is_not_predicted_free() {
        let model = ModelParams::default();
        let mut map = LearnedMap::new(2.0, 2.0, 0.05);
        for i in 0..15 {
            for j in 0..15 {
                for heading in [0.0, 1.6, 3.1, -1.6] {
                    let pose =
                        Pose::new(0.3 + 0.1 * f64::from(i), 0.3 + 0.1 * f64::from(j), heading);
                    map.observe(&pose, 0, &model);
                }
            }
        }
        let right = 4;
        let north = std::f64::consts::FRAC_PI_2;
        assert_eq!(
            map.predicted(&Pose::new(1.0, 1.0, north), right, &model),
            Some(false)
        );
        let by_the_east_wall = Pose::new(2.0 - model.robot_radius() - 0.05, 1.0, north);
        assert_eq!(map.predicted(&by_the_east_wall, right, &model), None);
        // the left sensor's rays there stay in the arena, over the same free cells
        assert_eq!(map.predicted(&by_the_east_wall, 0, &model), Some(false));
    }

    /// The hand-coded controller's legs in `concave`, sensing with the exact simulator and
    /// knowing its pose exactly: what it marks occupied lies near a true obstacle or wall.
    #[test]
    fn a_map_from_exact_readings_marks_what_is_near_obstacles() {
        let task = Task::builtin("concave");
        let model = *task.model();
        let world = task.world().clone();
        let controller = Controller::from_pla(&handcoded::pla()).unwrap();
        let mut map = LearnedMap::new(world.width, world.height, 0.05);
        let scene = task.simulator();
        for start in task.restarts().iter().take(16) {
            let mut robot = scene.place(*start);
            for _ in 0..200 {
                let pose = scene.pose(&robot);
                let (inputs, motion, hit) =
                    Simulator::step(scene, &mut robot, |i| controller.motion(i));
                map.observe(&pose, inputs, &model);
                if hit {
                    map.bumped(&pose, motion, &model);
                    break;
                }
            }
        }
        let cells = map.occupied_cells();
        assert!(cells.len() > 20, "{} cells", cells.len());
        let near = cells
            .iter()
            .filter(|&&p| world.clearance(p) < model.sensor_range + 0.05)
            .count();
        assert!(
            near as f64 >= 0.9 * cells.len() as f64,
            "{near} of {} occupied cells near an obstacle",
            cells.len()
        );
        // where the robot has been, the map agrees with the world
        let visited: Vec<Vec2> = task
            .restarts()
            .iter()
            .take(16)
            .map(|p| p.position())
            .collect();
        let agreement = map.agreement(&world, &visited, &model);
        assert!(agreement.precision >= 0.5, "{agreement:?}");
        assert!((0.0..=1.0).contains(&agreement.recall), "{agreement:?}");
        let empty = LearnedMap::new(world.width, world.height, 0.05);
        assert_eq!(empty.agreement(&world, &visited, &model).recall, 0.0);
        let learned = map.world(&world);
        assert_eq!(learned.width, world.width);
        assert!(!learned.obstacles.is_empty());
        // the model the GA would evolve in: the same new positions, the learned obstacles
        let model_task = map.task(&task, 0);
        assert_eq!(model_task.restarts(), task.restarts());
        assert_eq!(model_task.world().obstacles, learned.obstacles);
        let legs = model_task.assess(&controller).legs;
        assert!(legs <= 64);
    }

    /// The map of `task`'s world in cells of `cell` m, from what the robot senses standing at
    /// each of the first `starts` new positions.
    fn seen_from_starts(task: &Task, cell: f64, starts: usize) -> LearnedMap {
        let world = task.world();
        let mut map = LearnedMap::new(world.width, world.height, cell);
        for start in task.restarts().iter().take(starts) {
            map.observe(
                start,
                task.simulator().sense(&Frame::new(*start)),
                task.model(),
            );
        }
        map
    }

    /// The rectangles of the learned world cover exactly the occupied cells.
    #[test]
    fn the_learned_world_is_the_occupied_cells() {
        let task = Task::builtin("concave");
        let world = task.world().clone();
        let map = seen_from_starts(&task, 0.1, 8);
        let learned = map.world(&world);
        let inside = |p: Vec2| {
            learned
                .obstacles
                .iter()
                .any(|r| p.x > r[0].x && p.x < r[2].x && p.y > r[0].y && p.y < r[2].y)
        };
        let mut occupied = 0;
        for k in 0..map.evidence.len() {
            let p = map.centre(k);
            assert_eq!(inside(p), map.is_occupied(k), "cell at {p:?}");
            occupied += usize::from(map.is_occupied(k));
        }
        assert!(occupied > 0);
        assert!(learned.obstacles.len() < occupied, "runs merged");
    }

    /// A map of a 1 m square in 10 cm cells with `cells` (column, row) occupied by bumps.
    fn map_of(cells: &[(usize, usize)]) -> LearnedMap {
        let mut map = LearnedMap::new(1.0, 1.0, 0.1);
        for &(c, r) in cells {
            map.evidence[r * map.columns + c][BUMPS] = BUMP;
        }
        map
    }

    /// Cells that touch at a side or a corner are one body; the bodies' edges are the
    /// outline's, each round its own cells.
    #[test]
    fn cells_that_touch_are_one_body() {
        let map = map_of(&[(1, 1), (2, 1), (1, 2), (3, 2), (6, 6), (7, 6), (9, 0)]);
        let bodies = map.bodies();
        let ends = |body: &Vec<Segment>| {
            let mut b = [
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ];
            for p in body.iter().flat_map(|s| [s.a, s.b]) {
                b = [b[0].min(p.x), b[1].max(p.x), b[2].min(p.y), b[3].max(p.y)];
            }
            b
        };
        let boxes: Vec<_> = bodies.iter().map(ends).collect();
        assert_eq!(
            boxes,
            [
                [0.9, 1.0, 0.0, 0.1],
                [0.1, 0.4, 0.1, 0.3],
                [0.6, 0.8, 0.6, 0.7]
            ]
        );
        let mut outline = map.outline();
        let mut all = bodies.concat();
        let key = |s: &Segment| [s.a.x, s.a.y, s.b.x, s.b.y].map(f64::to_bits);
        outline.sort_by_key(key);
        all.sort_by_key(key);
        assert_eq!(all, outline);
    }

    /// Before the first reach the camera's votes place the target; after, the believed poses
    /// at the reaches do.
    #[test]
    fn the_target_is_where_the_camera_and_the_reaches_put_it() {
        let task = Task::builtin("concave");
        let world = task.world().clone();
        let mut map = seen_from_starts(&task, 0.1, 12);
        let seen = map.target();
        assert!(
            seen.dist(world.target) < 1.0,
            "{seen:?} vs {:?}",
            world.target
        );
        map.reached(&Pose::new(1.0, 2.0, 0.0));
        map.reached(&Pose::new(2.0, 2.0, 1.0));
        assert_eq!(map.target(), Vec2::new(1.5, 2.0));
    }

    /// The model on the outline drives every leg as the exact simulator on the learned world's
    /// rectangles does.
    #[test]
    fn the_outline_is_the_same_obstacles_as_the_rectangles() {
        let task = Task::builtin("concave");
        let model = *task.model();
        let world = task.world().clone();
        let map = seen_from_starts(&task, 0.05, 20);
        let outline = map.task(&task, 0);
        let learned = map.world(&world);
        let scene = Scene::new(learned.edges(), learned.target, &model);
        let rectangles = task.in_simulator(learned, scene);
        assert!(map.outline().len() < 4 * rectangles.world().obstacles.len());
        let controller = Controller::from_pla(&handcoded::pla()).unwrap();
        assert_eq!(outline.assess(&controller), rectangles.assess(&controller));
    }

    /// The learned bodies of a map that saw `concave` from its first new positions.
    fn learned() -> (Task, Vec<Vec<Segment>>) {
        let task = Task::builtin("concave");
        let map = seen_from_starts(&task, 0.05, 20);
        (map.task(&task, 0), map.bodies())
    }

    #[test]
    fn bodies_without_noise_are_the_learned_model() {
        let (model, bodies) = learned();
        assert!(bodies.len() > 1);
        let noisy = Noisy::with_bodies(&model, &bodies, NoiseParams::at_level(0.0), 4);
        let handcoded = Controller::from_pla(&handcoded::pla()).unwrap();
        assert_eq!(noisy.assess(&handcoded), model.assess(&handcoded));
    }

    /// Each body moves as one rigid piece, the walls stay, and two bodies move apart.
    #[test]
    fn each_body_moves_whole() {
        let (model, bodies) = learned();
        let noisy = Noisy::with_bodies(&model, &bodies, NoiseParams::at_level(1.0), 4);
        let edges = noisy.simulator().scene().edges();
        let walls = 4;
        assert_eq!(edges[..walls], model.world().edges()[..walls]);
        let mut moved = &edges[walls..];
        let mut shifts = Vec::new();
        for body in &bodies {
            let (now, rest) = moved.split_at(body.len());
            moved = rest;
            let ends = |b: &[Segment]| b.iter().flat_map(|s| [s.a, s.b]).collect::<Vec<_>>();
            let (before, after) = (ends(body), ends(now));
            for (i, j) in [(0, before.len() - 1), (1, before.len() / 2)] {
                let d = (before[i] - before[j]).norm() - (after[i] - after[j]).norm();
                assert!(d.abs() < 1e-12, "a body keeps its shape");
            }
            let shift = after[0] - before[0];
            assert!(shift.norm() > 0.0 && shift.norm() < 0.2, "{shift:?}");
            shifts.push(shift);
        }
        assert!(moved.is_empty());
        assert!(shifts.windows(2).any(|w| w[0] != w[1]));
    }
}
