//! Training noise (beyond the paper; Jakobi's "envelope of noise", and the paper's own remedy
//! for a real world that "differs from the simulated world", §7.2): the exact simulator with
//! the robot sensing from a pose a little off its own, so that IR bits near their threshold
//! and sectors near their boundary flip; every motion turned a little before and after, so
//! the robot ends a little off the exact arc; and every obstacle moved and turned a little for
//! each evaluation. A controller evolved in it cannot rely on the exact model's coincidences.
//!
//! [`Noisy`] is a [`Simulator`]: the task, its fitness and the GA run in it unchanged. All its
//! randomness comes from one seed, per leg keyed by the leg's start, so an evaluation gives the
//! same bits on any thread count.

use crate::rng::{Prng, normal};
use crate::sim::geom::{Segment, Vec2, moved_polygon, wrap_angle};
use crate::sim::params::ModelParams;
use crate::sim::robot::{Frame, Motion, Pose, Scene, Step};
use crate::sim::simulator::{Simulator, leg_stream};
use crate::sim::task::Task;
use crate::sim::world::World;
use crate::sim::world_model::{WorldModel, with_motors};
use rand::SeedableRng;

/// How much noise training adds, as standard deviations at noise level 1 (lengths in metres,
/// angles in degrees). [`NoiseParams::at_level`] scales them all.
///
/// # Example
///
/// ```
/// use gatebot_core::prelude::*;
///
/// let model = ModelParams::default();
/// let task = Task::new(World::builtin("concave", &model).unwrap(), model).unwrap();
/// let controller = Controller::from_pla(&handcoded::pla()).unwrap();
/// let noise = NoiseParams::at_level(2.0); // twice the default envelope
/// assert_eq!(noise.obstacle_shift, 2.0 * NoiseParams::default().obstacle_shift);
/// // as a world model: draw 5 of the task, its obstacles moved, its new positions kept
/// let noisy = noise.task(&task, 5);
/// assert_ne!(noisy.world().obstacles, task.world().obstacles);
/// assert_eq!(noisy.restarts(), task.restarts());
/// assert_eq!(noisy.assess(&controller), noise.task(&task, 5).assess(&controller));
/// // at level 0 it is the exact simulator, bit for bit
/// let quiet = NoiseParams::at_level(0.0).task(&task, 5);
/// assert_eq!(quiet.assess(&controller), task.assess(&controller));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseParams {
    /// Per step: how far from the robot's position it senses.
    pub sense_shift: f64,
    /// Per step: how far from the robot's heading it senses.
    pub sense_turn_deg: f64,
    /// Per step: the heading turned before the motion and again after it.
    pub motion_turn_deg: f64,
    /// Per obstacle and evaluation: how far it is moved.
    pub obstacle_shift: f64,
    /// Per obstacle and evaluation: how far it is turned about its centre.
    pub obstacle_turn_deg: f64,
    /// Per IR ray and leg: the relative error of its range, as reality's thresholds differ
    /// from sensor to sensor for a whole leg (0 at every level unless set; the per-step
    /// shifts above flip bits near a threshold only now and then).
    pub ir_range_sd: f64,
}

impl Default for NoiseParams {
    /// Level 1: about the differences of `gatebot-reality` at its default noise (2 cm and 2°
    /// on obstacles, a few degrees on the camera, IR thresholds off by 10% of 30 cm).
    fn default() -> Self {
        Self {
            sense_shift: 0.02,
            sense_turn_deg: 3.0,
            motion_turn_deg: 2.0,
            obstacle_shift: 0.02,
            obstacle_turn_deg: 2.0,
            ir_range_sd: 0.0,
        }
    }
}

impl NoiseParams {
    /// The default envelope scaled by `level` (0: no noise).
    pub fn at_level(level: f64) -> Self {
        let d = Self::default();
        Self {
            sense_shift: d.sense_shift * level,
            sense_turn_deg: d.sense_turn_deg * level,
            motion_turn_deg: d.motion_turn_deg * level,
            obstacle_shift: d.obstacle_shift * level,
            obstacle_turn_deg: d.obstacle_turn_deg * level,
            ir_range_sd: d.ir_range_sd * level,
        }
    }
}

/// The exact simulator of one evaluation with training noise: its scene (obstacles moved), the
/// noise and the seed of its legs.
#[derive(Debug, Clone)]
pub struct Noisy {
    scene: Scene,
    noise: NoiseParams,
    seed: u64,
    /// The IR rays' range without error, m.
    range: f64,
}

/// The most an IR ray's range errs with [`NoiseParams::ir_range_sd`], as a share of it.
const IR_RANGE_ERROR_MAX: f64 = 0.3;

/// The robot in a noisy leg: where it is, and the leg's random stream.
#[derive(Debug, Clone)]
pub struct NoisyRobot {
    frame: Frame,
    rng: Prng,
    /// Each IR ray's range in this leg, when they err.
    ranges: Option<[f64; 10]>,
}

impl Noisy {
    /// `task` for one evaluation with `noise`: every obstacle moved and turned by a draw from
    /// `seed`, the legs' noise drawn from it too; the new positions and the wheels stay
    /// `task`'s.
    pub fn task(task: &Task, noise: NoiseParams, seed: u64) -> Task<Self> {
        let mut rng = Prng::seed_from_u64(seed);
        let mut moved = task.world().clone();
        for polygon in &mut moved.obstacles {
            let shift = obstacle_shift(&mut rng, &noise);
            *polygon = moved_polygon(polygon, shift, obstacle_turn(&mut rng, &noise));
        }
        let edges = moved.edges();
        Self::in_edges(task, moved, edges, noise, seed)
    }

    /// [`Noisy::task`] with `task`'s obstacles given as `bodies`, each a set of edges moved
    /// and turned as one about the mean of its ends (a learned map's bodies: an obstacle
    /// the robot found cell by cell moves whole, as in reality, with no crack between its
    /// cells); the arena's walls stay.
    pub fn with_bodies(
        task: &Task,
        bodies: &[Vec<Segment>],
        noise: NoiseParams,
        seed: u64,
    ) -> Task<Self> {
        let mut rng = Prng::seed_from_u64(seed);
        let walls = World {
            obstacles: Vec::new(),
            ..task.world().clone()
        };
        let mut edges = walls.edges();
        for body in bodies {
            let ends: Vec<Vec2> = body.iter().flat_map(|s| [s.a, s.b]).collect();
            let shift = obstacle_shift(&mut rng, &noise);
            let moved = moved_polygon(&ends, shift, obstacle_turn(&mut rng, &noise));
            edges.extend(moved.chunks(2).map(|e| Segment::new(e[0], e[1])));
        }
        Self::in_edges(task, task.world().clone(), edges, noise, seed)
    }

    /// The scene its legs are driven in, the obstacles as moved for this evaluation.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// `task` in a noisy scene of `edges` (the obstacles as moved for this evaluation; `world`
    /// as the task then holds it).
    fn in_edges(
        task: &Task,
        world: World,
        edges: Vec<Segment>,
        noise: NoiseParams,
        seed: u64,
    ) -> Task<Self> {
        let range = task.model().sensor_range;
        // a scene whose broad phase holds every edge a ray at its longest can meet
        let model = ModelParams {
            sensor_range: if noise.ir_range_sd > 0.0 {
                range * (1.0 + IR_RANGE_ERROR_MAX)
            } else {
                range
            },
            ..*task.model()
        };
        let scene = Scene::new(edges, world.target, &model)
            .with_wheel_gains(task.simulator().wheel_gains());
        let noisy = Self {
            scene,
            noise,
            seed,
            range,
        };
        task.in_simulator(world, noisy)
    }

    /// `frame` moved by `shift` and turned by `turn` radians (with no turn its heading's
    /// vector kept as it is, so that without noise this is the exact simulator, bit for bit).
    fn off(frame: &Frame, shift: Vec2, turn: f64) -> Frame {
        let pose = Pose {
            x: frame.pose.x + shift.x,
            y: frame.pose.y + shift.y,
            heading: frame.pose.heading,
        };
        if turn == 0.0 {
            return Frame { pose, ..*frame };
        }
        Frame::new(Pose {
            heading: wrap_angle(pose.heading + turn),
            ..pose
        })
    }
}

/// A draw of how far an obstacle is moved.
fn obstacle_shift(rng: &mut Prng, noise: &NoiseParams) -> Vec2 {
    Vec2::new(
        normal(rng) * noise.obstacle_shift,
        normal(rng) * noise.obstacle_shift,
    )
}

/// A draw of how far an obstacle is turned about its centre, in radians.
fn obstacle_turn(rng: &mut Prng, noise: &NoiseParams) -> f64 {
    turn(rng, noise.obstacle_turn_deg)
}

/// A draw of a normal angle of `sd_deg` degrees, in radians.
fn turn(rng: &mut Prng, sd_deg: f64) -> f64 {
    (normal(rng) * sd_deg).to_radians()
}

/// Training noise as a world model: the draw keyed `key` is [`Noisy::task`]'s of that seed.
/// Its `with_motors` panics as [`with_motors`] does.
impl WorldModel for NoiseParams {
    type Sim = Noisy;

    fn with_motors(&self, task: &Task, key: u64, motors: [f64; 2]) -> Task<Noisy> {
        Noisy::task(task, *self, key).map_simulator(|noisy| Noisy {
            scene: with_motors(noisy.scene, motors),
            ..noisy
        })
    }
}

impl Simulator for Noisy {
    type Robot = NoisyRobot;

    fn place(&self, pose: Pose) -> NoisyRobot {
        let mut rng = leg_stream(self.seed ^ 0x2545_f491_4f6c_dd1d, &pose);
        let sd = self.noise.ir_range_sd;
        let ranges = (sd > 0.0).then(|| {
            let error = IR_RANGE_ERROR_MAX;
            [0; 10].map(|_| self.range * (1.0 + (normal(&mut rng) * sd).clamp(-error, error)))
        });
        NoisyRobot {
            frame: Frame::new(pose),
            rng,
            ranges,
        }
    }

    fn pose(&self, robot: &NoisyRobot) -> Pose {
        robot.frame.pose
    }

    fn step(
        &self,
        robot: &mut NoisyRobot,
        decide: impl FnOnce(u8) -> Motion,
    ) -> (u8, Motion, bool) {
        let n = &self.noise;
        let rng = &mut robot.rng;
        let shift = Vec2::new(normal(rng) * n.sense_shift, normal(rng) * n.sense_shift);
        let seen = Self::off(&robot.frame, shift, turn(rng, n.sense_turn_deg));
        let inputs = match &robot.ranges {
            Some(ranges) => self.scene.sense_fast_with_ranges(&seen, ranges),
            None => self.scene.sense_fast(&seen),
        };
        let motion = decide(inputs);
        let still = Vec2::new(0.0, 0.0);
        let from = Self::off(&robot.frame, still, turn(rng, n.motion_turn_deg));
        match self.scene.advance_fast(&from, motion) {
            Step::Moved(next) => {
                robot.frame = Self::off(&next, still, turn(rng, n.motion_turn_deg));
                (inputs, motion, false)
            }
            Step::Hit => (inputs, motion, true),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ehw::handcoded;
    use crate::sim::task::Controller;

    fn handcoded() -> Controller {
        Controller::from_pla(&handcoded::pla()).unwrap()
    }

    #[test]
    fn at_level_zero_it_is_the_exact_simulator() {
        let task = Task::builtin("concave");
        let exact = task.assess(&handcoded());
        let noisy = Noisy::task(&task, NoiseParams::at_level(0.0), 9);
        assert_eq!(noisy.assess(&handcoded()), exact);
    }

    #[test]
    fn noise_is_fixed_by_its_seed() {
        let task = Task::builtin("concave");
        let noisy =
            |seed| Noisy::task(&task, NoiseParams::at_level(1.0), seed).assess(&handcoded());
        let a = noisy(3);
        assert_eq!(a, noisy(3));
        assert!((4..8).any(|s| noisy(s) != a));
    }

    /// IR ranges that err for a whole leg change what the robot senses, and so its legs, the
    /// same way for the same seed.
    #[test]
    fn ir_ranges_that_err_change_the_legs() {
        let task = Task::builtin("concave");
        let level = NoiseParams::at_level(1.0);
        let erring = NoiseParams {
            ir_range_sd: 0.1,
            ..level
        };
        let a = Noisy::task(&task, erring, 3).assess(&handcoded());
        assert_eq!(a, Noisy::task(&task, erring, 3).assess(&handcoded()));
        assert_ne!(a, Noisy::task(&task, level, 3).assess(&handcoded()));
    }

    #[test]
    fn obstacles_move_a_little_and_the_new_positions_stay() {
        let task = Task::builtin("concave");
        let noisy = Noisy::task(&task, NoiseParams::at_level(1.0), 5);
        assert_eq!(noisy.restarts(), task.restarts());
        let (moved, exact) = (&noisy.world().obstacles, &task.world().obstacles);
        assert_ne!(moved, exact);
        for (a, b) in moved.iter().zip(exact) {
            for (p, q) in a.iter().zip(b) {
                assert!((*p - *q).norm() < 0.3, "{p:?} {q:?}");
            }
        }
    }
}
