//! The robot's learned model of its world (paper §7.2's outlook, issue 18): an occupancy grid
//! built from its own readings only — the six IR bits and the bumpers, placed by where the
//! robot believes it is (odometry) — and the world it makes, in which the exact simulator
//! can evolve controllers. The arena's size is given (the robot is placed at known new
//! positions inside it); the obstacles are not.
//!
//! Each cell holds evidence, counted in whole steps: a ray of a proximity bit that reads 0
//! saw every cell along it free (−1 each); a bit that reads 1 saw something along one of its
//! rays, which is not known, so every cell along them gets +1; a bump puts +4 on the cell just
//! ahead of the rim. A cell is occupied when its evidence is above 0.

use crate::sim::geom::Vec2;
use crate::sim::params::ModelParams;
use crate::sim::robot::{FOLD, Motion, Pose, RAY_BEARINGS_DEG, Scene};
use crate::sim::simulator::Simulator;
use crate::sim::task::Task;
use crate::sim::world::World;

/// Evidence a bump adds to the cell ahead of the robot.
const BUMP: i16 = 4;

/// The learned occupancy grid of an arena.
#[derive(Debug, Clone, PartialEq)]
pub struct LearnedMap {
    width: f64,
    height: f64,
    cell: f64,
    columns: usize,
    rows: usize,
    evidence: Vec<i16>,
}

impl LearnedMap {
    /// An empty map of a `width` × `height` arena in square cells of side `cell`.
    pub fn new(width: f64, height: f64, cell: f64) -> Self {
        let columns = (width / cell).ceil().max(1.0) as usize;
        let rows = (height / cell).ceil().max(1.0) as usize;
        Self {
            width,
            height,
            cell,
            columns,
            rows,
            evidence: vec![0; columns * rows],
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

    fn add(&mut self, p: Vec2, amount: i16) {
        if let Some(k) = self.cell_of(p) {
            self.evidence[k] = self.evidence[k].saturating_add(amount);
        }
    }

    /// What the robot sensed, `inputs` (its 8 input bits; the 6 proximity bits are read), at
    /// the pose it believes it has, `pose`.
    pub fn observe(&mut self, pose: &Pose, inputs: u8, model: &ModelParams) {
        let rim = model.robot_radius();
        let samples = (model.sensor_range / (self.cell / 2.0)).ceil().max(1.0) as usize;
        for (bit, rays) in FOLD.iter().enumerate() {
            let seen = inputs & (1 << bit) != 0;
            for (k, bearing) in RAY_BEARINGS_DEG.iter().enumerate() {
                if rays & (1 << k) == 0 {
                    continue;
                }
                let angle = pose.heading - bearing.to_radians();
                let dir = Vec2::new(angle.cos(), angle.sin());
                let mut last = None;
                for s in 1..=samples {
                    let d = rim + model.sensor_range * s as f64 / samples as f64;
                    let p = pose.position() + dir * d;
                    let here = self.cell_of(p);
                    if here.is_some() && here != last {
                        self.add(p, if seen { 1 } else { -1 });
                    }
                    last = here;
                }
            }
        }
    }

    /// The robot, believing itself at `pose`, bumped into something trying `motion`.
    pub fn bumped(&mut self, pose: &Pose, motion: Motion, model: &ModelParams) {
        let (l, r) = motion.wheel_travel();
        let forward = l + r;
        let dir = Vec2::new(pose.heading.cos(), pose.heading.sin());
        let ahead = if forward >= 0.0 { dir } else { dir * -1.0 };
        let p = pose.position() + ahead * (model.robot_radius() + self.cell / 2.0);
        self.add(p, BUMP);
    }

    /// Whether the cell holding `p` is occupied.
    pub fn occupied(&self, p: Vec2) -> bool {
        self.cell_of(p).is_some_and(|k| self.evidence[k] > 0)
    }

    /// The centres of the occupied cells.
    pub fn occupied_cells(&self) -> Vec<Vec2> {
        (0..self.evidence.len())
            .filter(|&k| self.evidence[k] > 0)
            .map(|k| self.centre(k))
            .collect()
    }

    fn centre(&self, k: usize) -> Vec2 {
        let (c, r) = (k % self.columns, k / self.columns);
        Vec2::new((c as f64 + 0.5) * self.cell, (r as f64 + 0.5) * self.cell)
    }

    /// The world the map makes of `world` (its arena, start, target and new positions; its
    /// obstacles replaced by the occupied cells, each row's runs of them as one rectangle).
    pub fn world(&self, world: &World) -> World {
        let mut obstacles = Vec::new();
        for r in 0..self.rows {
            let mut c = 0;
            while c < self.columns {
                if self.evidence[r * self.columns + c] <= 0 {
                    c += 1;
                    continue;
                }
                let first = c;
                while c < self.columns && self.evidence[r * self.columns + c] > 0 {
                    c += 1;
                }
                let (x0, x1) = (
                    first as f64 * self.cell,
                    (c as f64 * self.cell).min(self.width),
                );
                let (y0, y1) = (
                    r as f64 * self.cell,
                    ((r + 1) as f64 * self.cell).min(self.height),
                );
                obstacles.push(vec![
                    Vec2::new(x0, y0),
                    Vec2::new(x1, y0),
                    Vec2::new(x1, y1),
                    Vec2::new(x0, y1),
                ]);
            }
        }
        World {
            name: format!("{} (learned)", world.name),
            obstacles,
            ..world.clone()
        }
    }
}

impl LearnedMap {
    /// `task` in the learned model: the exact simulator on [`LearnedMap::world`], from the
    /// same new positions, where the GA can evolve controllers without touching the real
    /// world.
    pub fn task<S: Simulator>(&self, task: &Task<S>) -> Task {
        let world = self.world(task.world());
        let scene = Scene::new(world.edges(), world.target, task.model());
        task.in_simulator(world, scene)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ehw::handcoded;
    use crate::sim::task::Controller;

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
        let learned = map.world(&world);
        assert_eq!(learned.width, world.width);
        assert!(!learned.obstacles.is_empty());
        // the model the GA would evolve in: the same new positions, the learned obstacles
        let model_task = map.task(&task);
        assert_eq!(model_task.restarts(), task.restarts());
        assert_eq!(model_task.world().obstacles, learned.obstacles);
        let legs = model_task.assess(&controller).legs;
        assert!(legs <= 64);
    }
}
