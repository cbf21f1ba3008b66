//! The seam between the task and a model of the world: what an episode needs from a simulator —
//! place the robot at a pose, sense, move by one motion, say where the robot is — and nothing
//! more. The exact simulator ([`Scene`]) is the first model; a noisy physical stand-in for the
//! real world and a model the robot learns on-line plug in here, and [`Task`](super::task::Task)
//! drives an episode on any of them. `Task` is generic over its simulator and monomorphised, so
//! the exact simulator's step stays inlined in the episode loop.

use rand::SeedableRng;

use crate::rng::{self, Prng};
use crate::sim::robot::{Frame, Motion, Pose, Scene, Step};

/// A model of the robot in its world, as an episode drives it.
pub trait Simulator {
    /// The robot's state between two steps: where it is and whatever else the model carries
    /// from step to step (for the exact simulator a [`Frame`]).
    type Robot;

    /// The robot at `pose`, at rest: the start of a leg.
    fn place(&self, pose: Pose) -> Self::Robot;

    /// Where `robot` is.
    fn pose(&self, robot: &Self::Robot) -> Pose;

    /// One control step: senses the input state at `robot`, lets `decide` choose the motion
    /// from it, and moves `robot` by that motion. Returns the input state `decide` was given,
    /// the motion, and whether the robot hit a wall or obstacle. Given the same `robot` and
    /// the same motion, a step must be the same: a leg's memo
    /// ([`Task::with_leg_reuse`](super::task::Task::with_leg_reuse)) rests on it.
    fn step(
        &self,
        robot: &mut Self::Robot,
        decide: impl FnOnce(u8) -> Motion,
    ) -> (u8, Motion, bool);

    /// How far each wheel travelled in the last step (left, right, m) as the robot's wheel
    /// encoders measure it, in a model that has them; `None`: the robot knows only the motion
    /// it commanded (the exact simulator, where that is exactly what happens).
    fn encoders(&self, _robot: &Self::Robot) -> Option<(f64, f64)> {
        None
    }
}

/// The random stream of a leg that starts at `pose`, in a model whose randomness is `key`: a
/// model with noise draws each leg's from its start, so a leg is the same bits whichever
/// thread drives it, and in whatever order.
pub fn leg_stream(key: u64, pose: &Pose) -> Prng {
    let bits = [pose.x, pose.y, pose.heading].map(f64::to_bits);
    Prng::seed_from_u64(rng::mix(key, &bits, rng::FNV_PRIME, 29))
}

/// The exact simulator: a step moves the robot along the motion's exact arc, unless the swept
/// disc touches an edge, when it is a hit and the robot stays where it was.
impl Simulator for Scene {
    type Robot = Frame;

    fn place(&self, pose: Pose) -> Frame {
        Frame::new(pose)
    }

    fn pose(&self, robot: &Frame) -> Pose {
        robot.pose
    }

    #[inline]
    fn step(&self, robot: &mut Frame, decide: impl FnOnce(u8) -> Motion) -> (u8, Motion, bool) {
        let (inputs, motion, step) = Scene::step(self, robot, decide);
        match step {
            Step::Moved(next) => {
                *robot = next;
                (inputs, motion, false)
            }
            Step::Hit => (inputs, motion, true),
        }
    }
}
