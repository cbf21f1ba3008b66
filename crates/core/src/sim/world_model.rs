//! The one way to make a world model: a [`WorldModel`] gives, for a task and a key, the task
//! in a model of its world — the exact scene ([`Exact`]), training noise
//! ([`NoiseParams`](crate::sim::noisy::NoiseParams)), the map a robot learns on-line, reality
//! (`gatebot-reality`). Each draw of a noisy model is named by its key, so a leg or an
//! evaluation is the same bits on any thread; the transfer measures, the sim-to-real section
//! and the on-line runs all take a model through this seam.

use crate::sim::robot::Scene;
use crate::sim::simulator::Simulator;
use crate::sim::task::Task;

/// Both motors sound: the wheels' speeds multiplied by 1.
pub const SOUND_MOTORS: [f64; 2] = [1.0, 1.0];

/// A model of a task's world, drawn anew for each key.
///
/// # Example
///
/// ```
/// use gatebot_core::prelude::*;
///
/// /// The legs `controller` completes on their own in draws 0, 1 and 2 of `real`.
/// fn legs(real: &impl WorldModel, task: &Task, controller: &Controller) -> Vec<u32> {
///     (0..3).map(|key| real.task(task, key).assess(controller).legs).collect()
/// }
///
/// let model = ModelParams::default();
/// let task = Task::new(World::builtin("concave", &model).unwrap(), model).unwrap();
/// let controller = Controller::from_pla(&handcoded::pla()).unwrap();
/// // the exact model: every draw the task itself
/// assert_eq!(legs(&Exact, &task, &controller), [task.assess(&controller).legs; 3]);
/// // training noise: each draw its own, the same bits for the same key
/// let noise = NoiseParams::at_level(1.0);
/// assert_eq!(legs(&noise, &task, &controller), legs(&noise, &task, &controller));
/// ```
pub trait WorldModel: Sync {
    /// The simulator the model's legs are driven in.
    type Sim: Simulator + Sync;

    /// `task` (its world, robot and new positions) in this model, drawn for `key`, with the
    /// wheels' speeds multiplied by `motors` (left, right; [`SOUND_MOTORS`]: as the model has
    /// them).
    ///
    /// # Panics
    ///
    /// [`Exact`]'s and [`NoiseParams`](crate::sim::noisy::NoiseParams)'s, when `motors` is not
    /// [`SOUND_MOTORS`] and a gain of the task's scene times its factor in `motors` is not in
    /// [0, 1] ([`with_motors`]); for a task's own scene, when a factor is outside [0, 1].
    fn with_motors(&self, task: &Task, key: u64, motors: [f64; 2]) -> Task<Self::Sim>;

    /// `task` in this model, drawn for `key`, with sound motors.
    fn task(&self, task: &Task, key: u64) -> Task<Self::Sim> {
        self.with_motors(task, key, SOUND_MOTORS)
    }
}

/// The exact simulator as a world model: every key the task's own scene.
///
/// # Example
///
/// ```
/// use gatebot_core::prelude::*;
///
/// let model = ModelParams::default();
/// let task = Task::new(World::builtin("convex", &model).unwrap(), model).unwrap();
/// let weak = Exact.with_motors(&task, 0, [1.0, 0.5]); // the right wheel at half speed
/// assert_eq!(weak.simulator().wheel_gains(), [1.0, 0.5]);
/// assert_eq!(weak.restarts(), task.restarts());
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Exact;

impl WorldModel for Exact {
    type Sim = Scene;

    fn with_motors(&self, task: &Task, _key: u64, motors: [f64; 2]) -> Task {
        let scene = with_motors(task.scene().clone(), motors);
        task.in_simulator(task.world().clone(), scene)
    }
}

/// `scene` with its wheels' speeds multiplied by `motors` (unchanged when both are sound).
///
/// # Panics
///
/// When `motors` is not [`SOUND_MOTORS`] and a gain of `scene` times its factor in `motors`
/// is not in [0, 1] ([`Scene::with_wheel_gains`]).
pub fn with_motors(scene: Scene, motors: [f64; 2]) -> Scene {
    if motors == SOUND_MOTORS {
        return scene;
    }
    let [left, right] = scene.wheel_gains();
    scene.with_wheel_gains([left * motors[0], right * motors[1]])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ehw::handcoded;
    use crate::sim::task::Controller;

    /// The exact model is the task itself, whatever the key; a weak motor changes its legs.
    #[test]
    fn the_exact_model_is_the_task_and_a_weak_motor_changes_it() {
        let task = Task::builtin("concave");
        let controller = Controller::from_pla(&handcoded::pla()).unwrap();
        let assessed = task.assess(&controller);
        assert_eq!(Exact.task(&task, 7).assess(&controller), assessed);
        let weak = Exact.with_motors(&task, 7, [1.0, 0.5]);
        assert_eq!(weak.simulator().wheel_gains(), [1.0, 0.5]);
        assert_ne!(weak.assess(&controller), assessed);
    }
}
