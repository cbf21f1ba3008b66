//! Reality: a second, independent model of the robot in its world, standing in for the real
//! one of the paper's §7.2, which "differs from the simulated world on at least three aspects".
//! The robot is a rapier2d rigid body (a disc with mass) driven through its two wheels' speeds,
//! which follow each command with a lag and a delay, so it moves continuously, carries momentum
//! from one motion into the next and really stops or slides on contact; its IR sensors are
//! cones of rays with noisy readings and per-sensor thresholds, its camera sees the target's
//! bearing with noise; every obstacle is moved and turned a little each leg. How much of each
//! is [`RealityParams`], scaled by one noise level.
//!
//! [`Reality`] implements the core's [`Simulator`], so the task, its fitness and every
//! experiment run in it unchanged; [`RealityModel`] is reality as the core's `WorldModel`, a
//! draw for each key. Each leg is its own physics world, seeded from the
//! reality's seed and the leg's start, on one thread: the same bits on any thread count.

mod odometry;
pub mod params;

use gatebot_core::rng::{Prng, normal};
use gatebot_core::sim::geom::{Vec2, moved_polygon};
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::robot::{Frame, Motion, Pose, RAY_BEARINGS_DEG, fold_rays, target_sector};
use gatebot_core::sim::simulator::{Simulator, leg_stream};
use gatebot_core::sim::task::Task;
use gatebot_core::sim::world::World;
use gatebot_core::sim::world_model::WorldModel;
use rand::RngExt;
use rapier2d_f64::prelude::*;

pub use params::RealityParams;

use odometry::Encoders;

/// A world as reality simulates it: its obstacles, the robot model and the noise.
///
/// # Example
///
/// A few motions of the hand-coded controller from the world's start, driven through the
/// core's [`Simulator`]:
///
/// ```
/// use gatebot_core::prelude::*;
/// use gatebot_core::sim::simulator::Simulator;
/// use gatebot_reality::{Reality, RealityParams};
///
/// let model = ModelParams::default();
/// let world = World::builtin("convex", &model).unwrap();
/// let reality = Reality::new(&world, model, RealityParams::default(), 1.0, 7);
/// let controller = Controller::from_pla(&handcoded::pla()).unwrap();
/// let mut robot = reality.place(world.start);
/// for _ in 0..5 {
///     let (_inputs, _motion, hit) = reality.step(&mut robot, |x| controller.motion(x));
///     assert!(!hit);
/// }
/// let moved = reality.pose(&robot).position().dist(world.start.position());
/// assert!(moved > 0.0 && moved <= 5.0 * model.step_length * 1.5);
/// ```
#[derive(Debug, Clone)]
pub struct Reality {
    width: f64,
    height: f64,
    obstacles: Vec<Vec<Vec2>>,
    target: Vec2,
    model: ModelParams,
    params: RealityParams,
    seed: u64,
    /// A failed motor's gain on each wheel, left and right (1 when they work).
    motors: [f64; 2],
}

/// The robot in reality during one leg: its physics world and what is random about the leg.
pub struct RealRobot {
    physics: PhysicsWorld,
    body: RigidBodyHandle,
    rng: Prng,
    /// Each wheel's gain this leg, left and right.
    gains: [f64; 2],
    /// Each IR sensor's switching distance this leg, m.
    thresholds: [f64; 10],
    /// The wheels' speeds now, m/s, left and right.
    wheels: [f64; 2],
    /// The command the motors follow, and the one they follow after the delay.
    command: [f64; 2],
    /// The wheel encoders, and what they counted in the last step, m, left and right.
    encoders: Encoders,
    counted: [f64; 2],
}

impl Reality {
    /// `world` in reality for a robot of `model`, with `params` at noise `level`, its random
    /// differences drawn from `seed`.
    pub fn new(
        world: &World,
        model: ModelParams,
        params: RealityParams,
        level: f64,
        seed: u64,
    ) -> Self {
        Self {
            width: world.width,
            height: world.height,
            obstacles: world.obstacles.clone(),
            target: world.target,
            model,
            params: params.at_noise(level),
            seed,
            motors: [1.0; 2],
        }
    }

    /// The same reality with its wheels' speeds multiplied by `gains` (left, right): a motor
    /// that fails.
    pub fn with_motors(self, gains: [f64; 2]) -> Self {
        Self {
            motors: gains,
            ..self
        }
    }

    /// The speed of a wheel travelling one step length in one control period (as many whole
    /// physics steps as the period rounds to), m/s.
    fn nominal_speed(&self) -> f64 {
        let held = f64::from(self.params.steps_per_motion()) / self.params.physics_hz;
        self.model.step_length / held
    }

    /// The random stream of the leg starting at `pose`.
    fn leg_rng(&self, pose: &Pose) -> Prng {
        leg_stream(self.seed ^ 0x9e37_79b9_7f4a_7c15, pose)
    }

    /// The random stream of the encoders' errors in the leg starting at `pose`.
    fn odometry_rng(&self, pose: &Pose) -> Prng {
        leg_stream(self.seed ^ 0x3c6e_f372_fe94_f82b, pose)
    }

    /// The arena's walls and this leg's obstacles, moved and turned by `rng`.
    fn build_world(&self, rng: &mut Prng) -> PhysicsWorld {
        let mut physics = PhysicsWorld {
            gravity: Vector::ZERO,
            ..PhysicsWorld::default()
        };
        physics.integration_parameters.dt = 1.0 / self.params.physics_hz;
        // the wheels set the body's velocity every physics step, and a contact ends the motion:
        // one solver iteration keeps the robot out of the walls
        physics.integration_parameters.num_solver_iterations = 1;
        let (w, h) = (self.width, self.height);
        let corners = [(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)].map(|(x, y)| Vector::new(x, y));
        // each wall its own collider, so that the broad phase pairs the robot only with those
        // near it
        for i in 0..4 {
            physics.insert_collider(
                ColliderBuilder::segment(corners[i], corners[(i + 1) % 4]),
                None,
            );
        }
        for polygon in &self.obstacles {
            let shift = Vec2::new(
                normal(rng) * self.params.obstacle_shift_sd,
                normal(rng) * self.params.obstacle_shift_sd,
            );
            let turn = (normal(rng) * self.params.obstacle_turn_sd_deg).to_radians();
            let moved: Vec<Vector> = moved_polygon(polygon, shift, turn)
                .iter()
                .map(|q| Vector::new(q.x, q.y))
                .collect();
            physics.insert_collider(closed_polyline(&moved), None);
        }
        physics
    }

    /// What IR sensor `k` (bearing [`RAY_BEARINGS_DEG`]`[k]`) of the robot at `pose` would
    /// read without noise: the distance from the robot's rim to the nearest obstacle across
    /// its cone, up to twice the model's sensor range (infinite beyond).
    pub fn ir_distance(&self, robot: &RealRobot, pose: &Pose, k: usize) -> f64 {
        let radius = self.model.robot_radius();
        let reach = self.model.sensor_range * 2.0;
        let filter = QueryFilter::default().exclude_rigid_body(robot.body);
        let rays = self.params.ir_rays.max(1);
        let mut nearest = f64::INFINITY;
        for i in 0..rays {
            let spread = if rays == 1 {
                0.0
            } else {
                -1.0 + 2.0 * f64::from(i) / f64::from(rays - 1)
            };
            let angle = pose.heading
                - (RAY_BEARINGS_DEG[k] + spread * self.params.ir_cone_deg).to_radians();
            let dir = Vector::new(angle.cos(), angle.sin());
            let origin = Vector::new(pose.x, pose.y) + dir * radius;
            if let Some((_, toi)) =
                robot
                    .physics
                    .cast_ray(&Ray::new(origin, dir), reach, true, filter)
            {
                nearest = nearest.min(toi);
            }
        }
        nearest
    }

    /// The 10 IR bits of the robot at `pose`: bit k set when sensor k reads, with noise, its
    /// [`Reality::ir_distance`] nearer than its threshold, and does not miss it.
    fn ir_bits(&self, robot: &mut RealRobot, pose: &Pose) -> u16 {
        let mut bits = 0u16;
        for k in 0..RAY_BEARINGS_DEG.len() {
            let distance = self.ir_distance(robot, pose, k);
            let reading = distance * (1.0 + normal(&mut robot.rng) * self.params.ir_reading_sd);
            let missed = robot.rng.random_range(0.0..1.0) < self.params.ir_miss;
            if reading < robot.thresholds[k] && !missed {
                bits |= 1 << k;
            }
        }
        bits
    }

    /// The camera's target sector from `pose`: the true bearing, turned by noise.
    fn sector(&self, robot: &mut RealRobot, pose: &Pose) -> u8 {
        let seen = pose.heading + (normal(&mut robot.rng) * self.params.camera_sd_deg).to_radians();
        target_sector(
            &Frame::new(Pose {
                heading: seen,
                ..*pose
            }),
            self.target,
        )
    }

    /// Whether the robot's disc touches a wall or an obstacle, within a millimetre (its
    /// bumpers): the nearest point of any of them to its centre.
    fn bumped(&self, robot: &RealRobot) -> bool {
        const BUMPER: f64 = 1e-3;
        let centre = robot.physics.bodies[robot.body].translation();
        let reach = self.model.robot_radius() + BUMPER;
        let filter = QueryFilter::default().exclude_rigid_body(robot.body);
        robot
            .physics
            .project_point(centre, reach, true, filter)
            .is_some_and(|(_, p)| p.point.distance(centre) <= reach)
    }
}

/// Reality as a world model: the draw keyed `key` is reality at noise `level` whose random
/// differences are drawn from `seed ^ key`; its motors fail as `motors` say.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RealityModel {
    /// Reality's parameters at noise level 1.
    pub params: RealityParams,
    /// The noise level its parameters are scaled to.
    pub level: f64,
    /// Mixed into every key (0: the key is the seed of reality's random differences).
    pub seed: u64,
}

impl RealityModel {
    /// Reality of `params` at noise `level`, each key the seed of its random differences.
    ///
    /// # Example
    ///
    /// The hand-coded controller's episode in one draw of reality, its legs cut at 50 motions
    /// to keep it short:
    ///
    /// ```
    /// use gatebot_core::prelude::*;
    /// use gatebot_reality::{RealityModel, RealityParams};
    ///
    /// let model = ModelParams::default();
    /// let task = Task::new(World::builtin("convex", &model).unwrap(), model).unwrap();
    /// let controller = Controller::from_pla(&handcoded::pla()).unwrap();
    /// let real = RealityModel::new(RealityParams::default(), 1.0).with_seed(3);
    /// let episode = real.task(&task, 0).with_max_steps(50).evaluate(&controller);
    /// // the same key, the same bits
    /// assert_eq!(episode, real.task(&task, 0).with_max_steps(50).evaluate(&controller));
    /// assert!(episode.reaches <= 64);
    /// ```
    pub fn new(params: RealityParams, level: f64) -> Self {
        Self {
            params,
            level,
            seed: 0,
        }
    }

    /// The same reality with `seed` mixed into every key (an on-line run's own draws).
    pub fn with_seed(self, seed: u64) -> Self {
        Self { seed, ..self }
    }
}

impl WorldModel for RealityModel {
    type Sim = Reality;

    fn with_motors(&self, task: &Task, key: u64, motors: [f64; 2]) -> Task<Reality> {
        let world = task.world();
        let reality = Reality::new(
            world,
            *task.model(),
            self.params,
            self.level,
            self.seed ^ key,
        )
        .with_motors(motors);
        task.in_simulator(world.clone(), reality)
    }
}

impl Simulator for Reality {
    type Robot = RealRobot;

    fn place(&self, pose: Pose) -> RealRobot {
        let mut rng = self.leg_rng(&pose);
        let mut physics = self.build_world(&mut rng);
        let radius = self.model.robot_radius();
        let mass = self.params.mass;
        let (body, _) = physics.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(pose.x, pose.y))
                .rotation(pose.heading)
                .can_sleep(false),
            ColliderBuilder::ball(radius)
                .mass_properties(MassProperties::new(
                    Vector::ZERO,
                    mass,
                    0.5 * mass * radius * radius,
                ))
                .friction(0.3),
        );
        // a step of no time, so that queries see every collider
        let dt = physics.integration_parameters.dt;
        physics.integration_parameters.dt = 0.0;
        physics.step();
        physics.integration_parameters.dt = dt;
        let gains = [0; 2].map(|_| 1.0 + normal(&mut rng) * self.params.wheel_gain_sd);
        let thresholds = [0; 10].map(|_| {
            self.model.sensor_range * (1.0 + normal(&mut rng) * self.params.ir_threshold_sd)
        });
        RealRobot {
            physics,
            body,
            rng,
            gains,
            thresholds,
            wheels: [0.0; 2],
            command: [0.0; 2],
            encoders: Encoders::new(self.odometry_rng(&pose), &self.params),
            counted: [0.0; 2],
        }
    }

    fn encoders(&self, robot: &RealRobot) -> Option<(f64, f64)> {
        Some((robot.counted[0], robot.counted[1]))
    }

    fn pose(&self, robot: &RealRobot) -> Pose {
        let body = &robot.physics.bodies[robot.body];
        let t = body.translation();
        Pose::new(t.x, t.y, body.rotation().angle())
    }

    fn step(&self, robot: &mut RealRobot, decide: impl FnOnce(u8) -> Motion) -> (u8, Motion, bool) {
        let pose = self.pose(robot);
        let inputs = fold_rays(self.ir_bits(robot, &pose)) | self.sector(robot, &pose) << 6;
        let motion = decide(inputs);
        let (l, r) = motion.wheel_travel();
        let speed = self.nominal_speed();
        let next = [l, r].map(|travel| travel * speed);
        let next = [0, 1].map(|w| {
            next[w]
                * robot.gains[w]
                * self.motors[w]
                * (1.0 + normal(&mut robot.rng) * self.params.command_sd)
        });
        let dt = 1.0 / self.params.physics_hz;
        let follow = (dt / self.params.motor_time_constant).min(1.0);
        let diameter = self.model.robot_diameter;
        let mut hit = false;
        robot.encoders.start_motion();
        let ticks = self.params.steps_per_motion();
        for tick in 0..ticks {
            if tick == self.params.motor_delay_steps {
                robot.command = next;
            }
            for w in 0..2 {
                robot.wheels[w] += (robot.command[w] - robot.wheels[w]) * follow;
            }
            let [vl, vr] = robot.wheels;
            // the encoders count what the wheels really turn: the leg's gain differences and a
            // failed motor are the motors', which they see
            for w in 0..2 {
                robot.encoders.turn(w, robot.wheels[w] * dt);
            }
            let body = &mut robot.physics.bodies[robot.body];
            let heading = body.rotation().angle();
            let ahead = Vector::new(heading.cos(), heading.sin());
            body.set_linvel(ahead * ((vl + vr) / 2.0), true);
            body.set_angvel((vr - vl) / diameter, true);
            robot.physics.step();
            if self.bumped(robot) {
                hit = true;
                let left = f64::from(ticks - tick - 1) * dt;
                let unturned = [0, 1].map(|w| robot.command[w] * left);
                robot.encoders.slip(unturned, self.params.wheel_slip);
                break;
            }
        }
        if self.params.motor_delay_steps >= self.params.steps_per_motion() {
            robot.command = next;
        }
        robot.counted = robot.encoders.counted(&self.params);
        if hit {
            // the bumpers stop the motors
            robot.wheels = [0.0; 2];
            robot.command = [0.0; 2];
            let body = &mut robot.physics.bodies[robot.body];
            body.set_linvel(Vector::ZERO, true);
            body.set_angvel(0.0, true);
        }
        (inputs, motion, hit)
    }
}

/// A closed ring of segments through `points`.
fn closed_polyline(points: &[Vector]) -> ColliderBuilder {
    let n = points.len() as u32;
    let ring = (0..n).map(|i| [i, (i + 1) % n]).collect();
    ColliderBuilder::polyline(points.to_vec(), Some(ring))
}

#[cfg(test)]
mod tests;
