//! The tracking-avoiding task and its fitness (paper §6.2, SPEC §2).
//!
//! An episode starts at the world's start pose; each step senses, looks the motion up in the
//! controller's truth table, and moves. After each reach the robot is moved to the next of the
//! 64 new positions; the episode ends after the 64th reach (`done`), on a hit (`hit`), or when a
//! leg lasts `max_steps` (`stuck`). The fitness is
//! `reaches + 0.5 (1 − D/EnvDim) + 0.5 (1 − s/MaxSteps)`, with `s = MaxSteps` on a hit.
//!
//! [`Task::evaluate`] is a pure function of the controller. [`Task::run`] takes an
//! [`Observer`], whose methods do nothing by default, to record what happened.
//! [`Task::leg_visits`] drives each of the 64 legs on its own and records, with [`StateSet`],
//! which of the 256 input states it senses. [`Task::with_leg_reuse`] gives a task a memo of
//! the legs driven in it ([`crate::sim::memo`]): a leg whose controller agrees with one driven
//! before on every state that leg sensed is taken from it, not simulated, with the same bits.
//!
//! ```
//! use gatebot_core::prelude::*;
//! use gatebot_core::sim::robot::Motion::{RotationLeft, RotationRight};
//! use gatebot_core::sim::task::{Observer, StepRecord};
//!
//! /// Counts the steps that turn in place.
//! struct Rotations(u64);
//! impl Observer for Rotations {
//!     fn step(&mut self, step: &StepRecord) {
//!         self.0 += u64::from(matches!(step.motion, RotationLeft | RotationRight));
//!     }
//! }
//!
//! let model = ModelParams::default();
//! let task = Task::new(World::builtin("convex", &model).unwrap(), model).unwrap();
//! let controller = Controller::from_pla(&handcoded::pla()).unwrap();
//! let mut rotations = Rotations(0);
//! let episode = task.run(&controller, &mut rotations);
//! assert_eq!(episode, task.evaluate(&controller));
//! assert!(rotations.0 <= episode.steps);
//! ```

use std::sync::Arc;

use crate::ehw::pla::{ControllerError, Pla};
use crate::ehw::states::StateSet;
use crate::error::FieldError;
use crate::sim::memo::{self, LegEnd, LegMemo, LegOutcome, MotionPlanes, ReuseCounter, StateBits};
use crate::sim::params::ModelParams;
use crate::sim::robot::{Motion, Pose, Scene};
use crate::sim::simulator::Simulator;
use crate::sim::world::{RESTARTS, World};

use rayon::prelude::*;

/// The reactive controller as the robot runs it: the motion code for each of the 256 input
/// states, computed once from the EHW's truth table.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Controller {
    table: [u8; 256],
}

impl Controller {
    /// The controller computed by a robot-sized (8 inputs, 3 outputs) PLA.
    ///
    /// # Errors
    ///
    /// [`ControllerError::NotRobotSized`], with the PLA's sizes, when it has not 8 inputs and
    /// 3 outputs.
    ///
    /// # Example
    ///
    /// ```
    /// use gatebot_core::prelude::*;
    ///
    /// let pla = handcoded::pla();
    /// assert_eq!(Controller::from_pla(&pla).unwrap().table(), &pla.motion_table());
    /// assert!(Controller::from_pla(&Pla::empty(4, 6, 3).unwrap()).is_err());
    /// ```
    pub fn from_pla(pla: &Pla) -> Result<Self, ControllerError> {
        if pla.inputs() != Pla::ROBOT_INPUTS || pla.outputs() != Pla::ROBOT_OUTPUTS {
            return Err(ControllerError::NotRobotSized {
                inputs: pla.inputs(),
                outputs: pla.outputs(),
            });
        }
        Ok(Self {
            table: pla.motion_table(),
        })
    }

    /// The controller of any motion table (a learner's, not wired by a PLA): the motion for
    /// each input state, the low 3 bits of each entry read as its code.
    pub fn from_table(table: [u8; 256]) -> Self {
        Self {
            table: table.map(|m| m & 7),
        }
    }

    /// The motion for input state `x` (Σ xi·2^i).
    pub fn motion(&self, x: u8) -> Motion {
        Motion::from_code(self.table[x as usize])
    }

    /// The motion code of every input state.
    pub fn table(&self) -> &[u8; 256] {
        &self.table
    }
}

/// How an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Outcome {
    /// All 64 targets reached.
    Done,
    /// The robot touched a wall or obstacle.
    Hit,
    /// A leg lasted `max_steps` without a reach (a loop, in the paper's words).
    Stuck,
}

impl Outcome {
    /// `done`, `hit` or `stuck`, as in the summaries.
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Done => "done",
            Outcome::Hit => "hit",
            Outcome::Stuck => "stuck",
        }
    }
}

/// The result of one episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Targets reached (0..=64).
    pub reaches: u32,
    /// Steps over all legs.
    pub steps: u64,
    /// Steps of the last leg.
    pub leg_steps: u32,
    /// Distance from the robot's centre to the target at the end.
    pub distance: f64,
    /// How it ended.
    pub outcome: Outcome,
    /// The fitness Φ plus one per reach.
    pub fitness: f64,
}

/// An episode, and how many of the 64 legs complete when each is driven on its own.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Assessment {
    /// The paper's episode.
    pub episode: Evaluation,
    /// Legs completed when each of the 64 is driven on its own from its new position: the
    /// episode's reaches plus the later legs that reach.
    pub legs: u32,
    /// Of the 64 legs driven on their own, those that ended in a hit (the others that failed
    /// ran out of steps: stuck).
    pub hits: u32,
    /// Robot steps of the 64 legs, each driven once or taken from the task's memo (the
    /// episode's legs are its first ones).
    pub steps: u64,
}

/// One simulated step, as an [`Observer`] sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    /// Leg number: 0 from the start, k after the k-th reach.
    pub leg: u32,
    /// Pose before the step.
    pub from: Pose,
    /// The input state sensed there.
    pub inputs: u8,
    /// The motion the controller chose.
    pub motion: Motion,
    /// The pose after the step; equal to `from` on a hit.
    pub to: Pose,
    /// Whether the step was a hit.
    pub hit: bool,
}

/// Watches an episode. Every method does nothing by default; `()` watches nothing.
pub trait Observer {
    /// The episode starts at `pose`.
    fn start(&mut self, _pose: &Pose) {}
    /// One step was simulated.
    fn step(&mut self, _step: &StepRecord) {}
    /// The `k`-th reach (1-based); the robot is moved to `next` unless it was the last.
    fn reach(&mut self, _k: u32, _next: Option<&Pose>) {}
    /// The episode ended.
    fn end(&mut self, _evaluation: &Evaluation) {}
}

impl Observer for () {}

/// One leg driven: how it ended, the robot then, and its steps.
struct Leg<R> {
    end: LegEnd,
    robot: R,
    steps: u32,
}

/// A world made ready for episodes: its simulator (by default the exact one, [`Scene`]), the
/// 64 new positions, and the model; with [`Task::with_leg_reuse`], the memo of the legs
/// driven in it, shared by its clones.
#[derive(Debug, Clone)]
pub struct Task<S = Scene> {
    world: World,
    model: ModelParams,
    simulator: S,
    restarts: Vec<Pose>,
    memo: Option<Arc<LegMemo>>,
}

impl Task {
    /// The task in `world` for a robot of `model`, in the exact simulator. An episode with an
    /// [`Observer`]: [the module's example](self).
    ///
    /// # Errors
    ///
    /// A [`FieldError`] naming `restarts` when `world` lists no new positions and the free
    /// space reachable from its start holds fewer than 64 candidates for them
    /// ([`generate_restarts`](crate::sim::world::generate_restarts)).
    ///
    /// # Example
    ///
    /// ```
    /// use gatebot_core::prelude::*;
    ///
    /// let model = ModelParams::default();
    /// let task = Task::new(World::builtin("concave", &model).unwrap(), model).unwrap();
    /// let controller = Controller::from_pla(&handcoded::pla()).unwrap();
    /// let (episode, assessed) = (task.evaluate(&controller), task.assess(&controller));
    /// assert_eq!(assessed.episode, episode);
    /// assert!(assessed.legs >= episode.reaches); // and the later legs that reach on their own
    /// ```
    pub fn new(world: World, model: ModelParams) -> Result<Self, FieldError> {
        let scene = Scene::new(world.edges(), world.target, &model);
        Self::with_simulator(world, model, scene)
    }

    /// The exact simulator's scene.
    pub fn scene(&self) -> &Scene {
        &self.simulator
    }

    /// The task of built-in world `name` for the default robot, for tests.
    #[cfg(test)]
    pub(crate) fn builtin(name: &str) -> Self {
        let model = ModelParams::default();
        let world = World::builtin(name, &model).unwrap();
        Self::new(world, model).unwrap()
    }
}

impl<S: Simulator> Task<S> {
    /// The task in `world` for a robot of `model`, driven in `simulator` (a model of that
    /// world).
    ///
    /// # Errors
    ///
    /// As [`Task::new`]'s.
    pub fn with_simulator(
        world: World,
        model: ModelParams,
        simulator: S,
    ) -> Result<Self, FieldError> {
        let restarts = world.restart_positions(&model)?;
        Ok(Self {
            world,
            model,
            simulator,
            restarts,
            memo: None,
        })
    }

    /// The same task with a memo of its legs (none before): each leg asked of
    /// [`Task::evaluate`] or [`Task::assess`] is taken from a leg driven before whose
    /// controller chose the same motion in every state that leg sensed, and simulated only
    /// when there is none. The results are the same bits; the clones of the task share the
    /// memo. What it saves is counted in `counter`. `Task::run`, which reports every step
    /// to its observer, always simulates.
    pub fn with_leg_reuse(self, counter: &ReuseCounter) -> Self {
        Self {
            memo: Some(Arc::new(LegMemo::new(RESTARTS, counter.clone()))),
            ..self
        }
    }

    /// The same task without a memo of its legs.
    pub fn without_leg_reuse(self) -> Self {
        Self { memo: None, ..self }
    }

    /// The same task in another model of its world: `world` (as that model has it) with this
    /// task's robot model and new positions.
    pub fn in_simulator<T: Simulator>(&self, world: World, simulator: T) -> Task<T> {
        Task {
            world,
            model: self.model,
            simulator,
            restarts: self.restarts.clone(),
            memo: None,
        }
    }

    /// The same task in its simulator as `change` makes it (a fault, a weak motor), its world
    /// and new positions kept; without a memo of its legs: they are other legs.
    pub fn map_simulator<T: Simulator>(self, change: impl FnOnce(S) -> T) -> Task<T> {
        Task {
            world: self.world,
            model: self.model,
            simulator: change(self.simulator),
            restarts: self.restarts,
            memo: None,
        }
    }

    /// The same task with legs cut at `max_steps` motions instead of the model's MaxSteps (a
    /// memo of its legs starts empty: they are other legs).
    pub fn with_max_steps(mut self, max_steps: u32) -> Self {
        self.model.max_steps = max_steps;
        if let Some(memo) = &self.memo {
            let counter = memo.counter().clone();
            self = self.with_leg_reuse(&counter);
        }
        self
    }

    /// The simulator episodes run in.
    pub fn simulator(&self) -> &S {
        &self.simulator
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The robot model.
    pub fn model(&self) -> &ModelParams {
        &self.model
    }

    /// The 64 new positions, in the order the robot is moved to them.
    pub fn restarts(&self) -> &[Pose] {
        &self.restarts
    }

    /// The fitness of a controller: one episode with nothing watching (with a memo, its legs
    /// taken from it where they can be).
    pub fn evaluate(&self, controller: &Controller) -> Evaluation {
        let Some(memo) = &self.memo else {
            return self.run(controller, &mut ());
        };
        let motions = MotionPlanes::of(controller.table());
        let mut legs = Vec::new();
        for k in 0..RESTARTS {
            let leg = self.leg_outcome(controller, k, Some((memo, &motions)));
            legs.push(leg);
            if leg.end != LegEnd::Reached {
                break;
            }
        }
        self.episode_of(&legs)
    }

    /// Leg `k` driven on its own (leg 0 from the start, leg k from new position k): taken from
    /// `memo` when a leg driven before fits `motions` (the controller's), else simulated (and
    /// kept there).
    fn leg_outcome(
        &self,
        controller: &Controller,
        k: usize,
        memo: Option<(&LegMemo, &MotionPlanes)>,
    ) -> LegOutcome {
        let Some((memo, motions)) = memo else {
            return self.drive_alone(controller, k, &mut ());
        };
        if let Some(outcome) = memo.find(k, motions) {
            return outcome;
        }
        let mut sensed = Sensed::default();
        let outcome = self.drive_alone(controller, k, &mut sensed);
        memo.keep(k, motions, sensed.0, outcome);
        outcome
    }

    /// Leg `k` simulated on its own from its start, reported to `observer`.
    fn drive_alone<O: Observer>(
        &self,
        controller: &Controller,
        k: usize,
        observer: &mut O,
    ) -> LegOutcome {
        let robot = self.simulator.place(self.leg_start(k));
        let leg = self.drive_leg(controller, robot, k as u32, observer);
        LegOutcome {
            end: leg.end,
            steps: leg.steps,
            pose: self.simulator.pose(&leg.robot),
        }
    }

    /// Each of the 64 legs driven on its own, as [`Task::assess`] counts them (leg 0 from the
    /// start, leg k from new position k): whether it reached, and which input states it met.
    pub fn leg_visits(&self, controller: &Controller) -> Vec<LegVisit> {
        (0..RESTARTS)
            .map(|k| {
                let mut visited = StateSet::default();
                let start = self.simulator.place(self.leg_start(k));
                let leg = self.drive_leg(controller, start, 0, &mut visited);
                LegVisit {
                    reached: leg.end == LegEnd::Reached,
                    visited,
                }
            })
            .collect()
    }

    /// The input states `controller` senses over the 64 legs, each driven on its own.
    pub fn states_sensed(&self, controller: &Controller) -> StateSet {
        LegVisit::sensed(&self.leg_visits(controller))
    }

    /// Drives one leg (number `leg`) from `robot` until a reach, a hit or `max_steps` steps,
    /// reporting every step to `observer`.
    fn drive_leg<O: Observer + ?Sized>(
        &self,
        controller: &Controller,
        mut robot: S::Robot,
        leg: u32,
        observer: &mut O,
    ) -> Leg<S::Robot> {
        let mut steps = 0u32;
        let end = loop {
            let from = self.simulator.pose(&robot);
            let (inputs, motion, hit) = self.simulator.step(&mut robot, |x| controller.motion(x));
            steps += 1;
            let to = self.simulator.pose(&robot);
            observer.step(&StepRecord {
                leg,
                from,
                inputs,
                motion,
                to,
                hit,
            });
            if hit {
                break LegEnd::Hit;
            }
            // a reach on the last allowed step counts
            if self.reached(&to) {
                break LegEnd::Reached;
            }
            if steps >= self.model.max_steps {
                break LegEnd::Stuck;
            }
        };
        Leg { end, robot, steps }
    }

    /// Whether the robot's centre is within the reach radius of the target, compared
    /// squared, without a square root.
    pub fn reached(&self, pose: &Pose) -> bool {
        let to = pose.position() - self.world.target;
        to.dot(to) <= self.model.reach_radius * self.model.reach_radius
    }

    /// One episode of `controller`, reported to `observer`: legs driven one after another
    /// from the start and then from the new positions, until the 64th reach or a failed leg:
    /// [`Task::evaluate`]'s result ([the module's example](self)).
    pub fn run<O: Observer + ?Sized>(
        &self,
        controller: &Controller,
        observer: &mut O,
    ) -> Evaluation {
        let mut robot = self.simulator.place(self.world.start);
        let mut reaches = 0u32;
        let mut steps = 0u64;
        observer.start(&self.world.start);
        let (outcome, leg_steps) = loop {
            let leg = self.drive_leg(controller, robot, reaches, observer);
            steps += u64::from(leg.steps);
            robot = leg.robot;
            match leg.end {
                LegEnd::Hit => break (Outcome::Hit, leg.steps),
                LegEnd::Stuck => break (Outcome::Stuck, leg.steps),
                LegEnd::Reached => {}
            }
            reaches += 1;
            if reaches as usize == RESTARTS {
                observer.reach(reaches, None);
                break (Outcome::Done, leg.steps);
            }
            let next = self.restarts[reaches as usize - 1];
            observer.reach(reaches, Some(&next));
            robot = self.simulator.place(next);
        };
        let end = self.simulator.pose(&robot);
        let evaluation = self.evaluation(reaches, steps, leg_steps, &end, outcome);
        observer.end(&evaluation);
        evaluation
    }

    /// The episode's result and fitness from its reaches, its steps, the steps of its last
    /// leg, where the robot ended and how.
    fn evaluation(
        &self,
        reaches: u32,
        steps: u64,
        leg_steps: u32,
        end: &Pose,
        outcome: Outcome,
    ) -> Evaluation {
        let max_steps = self.model.max_steps;
        let distance = end.position().dist(self.world.target);
        let s = if outcome == Outcome::Hit {
            max_steps
        } else {
            leg_steps
        };
        let fitness = reaches as f64
            + 0.5 * (1.0 - distance / self.world.env_dim())
            + 0.5 * (1.0 - s as f64 / max_steps as f64);
        Evaluation {
            reaches,
            steps,
            leg_steps,
            distance,
            outcome,
            fitness,
        }
    }

    /// The episode read off legs driven on their own, in order: it drives the same legs and
    /// stops at the first that fails (`legs` may end there).
    fn episode_of(&self, legs: &[LegOutcome]) -> Evaluation {
        let failed = legs.iter().position(|l| l.end != LegEnd::Reached);
        let episode_legs = &legs[..failed.map_or(legs.len(), |f| f + 1)];
        let last = &episode_legs[episode_legs.len() - 1];
        let outcome = match last.end {
            LegEnd::Hit => Outcome::Hit,
            LegEnd::Stuck => Outcome::Stuck,
            LegEnd::Reached => Outcome::Done,
        };
        let reaches = failed.unwrap_or(legs.len()) as u32;
        self.evaluation(
            reaches,
            steps_of(episode_legs),
            last.steps,
            &last.pose,
            outcome,
        )
    }

    /// Where leg `k` starts: the start for leg 0, new position k for leg k.
    ///
    /// # Panics
    ///
    /// When `k` > 64.
    pub fn leg_start(&self, k: usize) -> Pose {
        if k == 0 {
            self.world.start
        } else {
            self.restarts[k - 1]
        }
    }
}

impl<S: Simulator + Sync> Task<S> {
    /// The episode of `controller`, and how many of the 64 legs it completes when each is
    /// driven on its own: leg 0 from the start, leg k from new position k, each until a reach,
    /// a hit or `max_steps`. Each leg starts at rest from a fixed pose, so the legs do not
    /// depend on one another: all 64 are driven on their own, in parallel (rayon, on the
    /// caller's pool), and the episode, which drives the same legs in the same order and stops
    /// at the first failure, is read off them. Gathered in order, the result is the same on
    /// any number of threads, and the same as [`Task::evaluate`]'s episode.
    pub fn assess(&self, controller: &Controller) -> Assessment {
        let memo = self.memo.as_deref();
        let motions = memo.map(|_| MotionPlanes::of(controller.table()));
        let legs: Vec<LegOutcome> = (0..RESTARTS)
            .into_par_iter()
            .map(|k| self.leg_outcome(controller, k, memo.zip(motions.as_ref())))
            .collect();
        Assessment {
            episode: self.episode_of(&legs),
            legs: legs.iter().filter(|l| l.end == LegEnd::Reached).count() as u32,
            hits: legs.iter().filter(|l| l.end == LegEnd::Hit).count() as u32,
            steps: steps_of(&legs),
        }
    }
}

/// The robot steps of `legs`.
fn steps_of(legs: &[LegOutcome]) -> u64 {
    legs.iter().map(|l| u64::from(l.steps)).sum()
}

/// The input states a leg sensed, as the memo keeps them.
#[derive(Default)]
struct Sensed(StateBits);

impl Observer for Sensed {
    fn step(&mut self, step: &StepRecord) {
        memo::insert(&mut self.0, step.inputs);
    }
}

impl Observer for StateSet {
    fn step(&mut self, step: &StepRecord) {
        self.insert(step.inputs);
    }
}

/// One of the 64 legs driven on its own: whether it reached, and the input states it sensed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LegVisit {
    /// Whether the leg reached the target (rather than hit or ran out of steps).
    pub reached: bool,
    /// The input states sensed on the way.
    pub visited: StateSet,
}

impl LegVisit {
    /// The states sensed in any of `legs`.
    pub fn sensed(legs: &[LegVisit]) -> StateSet {
        let mut all = StateSet::default();
        for leg in legs {
            all.add(&leg.visited);
        }
        all
    }

    /// Of `legs` ([`Task::leg_visits`]), the number that reach: the legs completed on their own.
    pub fn reached_count(legs: &[LegVisit]) -> u32 {
        legs.iter().filter(|l| l.reached).count() as u32
    }

    /// The reaches of the paper's episode over `legs`: it drives the same legs in the same
    /// order and stops at the first that fails ([`Task::assess`]).
    pub fn episode_reaches(legs: &[LegVisit]) -> u32 {
        legs.iter().take_while(|l| l.reached).count() as u32
    }
}

/// An [`Observer`] that keeps the whole episode: every step and every reach.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// The start pose.
    pub start: Pose,
    /// Every step in order.
    pub steps: Vec<StepRecord>,
    /// For each reach, the index into `steps` of the step that reached.
    pub reaches: Vec<usize>,
    /// The result, once the episode ended.
    pub evaluation: Option<Evaluation>,
}

impl Observer for Trajectory {
    fn start(&mut self, pose: &Pose) {
        self.start = *pose;
    }
    fn step(&mut self, step: &StepRecord) {
        self.steps.push(*step);
    }
    fn reach(&mut self, _k: u32, _next: Option<&Pose>) {
        self.reaches.push(self.steps.len() - 1);
    }
    fn end(&mut self, evaluation: &Evaluation) {
        self.evaluation = Some(*evaluation);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ehw::pla::Row;

    fn task() -> Task {
        let text = r#"
arena = { width = 4.0, height = 4.0 }
start = { x = 1.01, y = 2.0, heading_deg = 0.0 }
target = { x = 3.0, y = 2.0 }
"#;
        let world = World::from_toml(text, "open", &ModelParams::default()).unwrap();
        Task::new(world, ModelParams::default()).unwrap()
    }

    fn constant(motion: u32) -> Controller {
        Controller::from_pla(
            &Pla::from_rows(
                8,
                3,
                vec![Row {
                    direct: 0,
                    inverse: 0,
                    or: motion,
                }],
            )
            .unwrap(),
        )
        .unwrap()
    }

    #[test]
    fn forward_reaches_the_first_target_then_behaves() {
        let t = task();
        let mut tr = Trajectory::default();
        let e = t.run(&constant(0), &mut tr);
        // 1.99 m ahead with a 0.3 m reach radius: 1.69 m at 5 cm a step takes 34 steps
        assert_eq!(tr.reaches.first(), Some(&33));
        assert!(e.reaches >= 1);
        assert_eq!(e.steps as usize, tr.steps.len());
        assert_eq!(tr.evaluation, Some(e));
    }

    #[test]
    fn rotation_forever_is_stuck_with_fitness_from_distance() {
        let t = task();
        let e = t.evaluate(&constant(3));
        assert_eq!(e.outcome, Outcome::Stuck);
        assert_eq!(e.steps, 400);
        assert_eq!(e.reaches, 0);
        let expected = 0.5 * (1.0 - 1.99 / 32f64.sqrt());
        assert!((e.fitness - expected).abs() < 1e-12);
    }

    #[test]
    fn a_hit_counts_as_max_steps() {
        let t = task();
        let e = t.evaluate(&constant(7)); // backward into the wall behind
        assert_eq!(e.outcome, Outcome::Hit);
        assert_eq!(e.reaches, 0);
        let expected = 0.5 * (1.0 - e.distance / 32f64.sqrt());
        assert!((e.fitness - expected).abs() < 1e-12);
        // 1.01 − 0.125 = 0.885 m of room at 5 cm a step: the 18th step hits
        assert_eq!(e.steps, 18);
    }

    #[test]
    fn leg_visits_count_the_legs_and_the_episode() {
        let t = task();
        for c in [constant(0), constant(1), constant(3)] {
            let legs = t.leg_visits(&c);
            let a = t.assess(&c);
            assert_eq!(LegVisit::reached_count(&legs), a.legs);
            assert_eq!(LegVisit::episode_reaches(&legs), a.episode.reaches);
        }
    }

    /// A controller whose every input state gets a random motion.
    fn random_controller(rng: &mut crate::rng::Prng) -> Controller {
        use rand::RngExt;
        Controller {
            table: std::array::from_fn(|_| rng.random_range(0..8)),
        }
    }

    #[test]
    fn assess_reads_the_episode_off_the_legs_driven_on_their_own() {
        use rand::SeedableRng;
        let model = ModelParams::default();
        let mut rng = crate::rng::Prng::seed_from_u64(16);
        for name in ["convex", "concave"] {
            let world = World::builtin(name, &model).unwrap();
            let t = Task::new(world, model).unwrap();
            let mut controllers: Vec<Controller> =
                (0..40).map(|_| random_controller(&mut rng)).collect();
            controllers.push(Controller::from_pla(&crate::ehw::handcoded::pla()).unwrap());
            let mut outcomes = Vec::new();
            for c in &controllers {
                let a = t.assess(c);
                assert_eq!(a.episode, t.evaluate(c), "{name}");
                let legs = t.leg_visits(c);
                assert_eq!(a.legs, LegVisit::reached_count(&legs), "{name}");
                outcomes.push(a.episode.outcome);
            }
            assert!(outcomes.contains(&Outcome::Hit), "{name}: {outcomes:?}");
        }
    }

    /// `parent` with a few motion-table entries changed, as breeding changes them.
    fn mutated(parent: &Controller, rng: &mut crate::rng::Prng) -> Controller {
        use rand::RngExt;
        let mut table = *parent.table();
        for _ in 0..rng.random_range(0..4) {
            table[rng.random_range(0..256)] = rng.random_range(0..8);
        }
        Controller::from_table(table)
    }

    #[test]
    fn a_memo_of_the_legs_gives_the_same_results_and_reuses_legs() {
        use rand::SeedableRng;
        let model = ModelParams::default();
        let mut rng = crate::rng::Prng::seed_from_u64(41);
        for name in ["convex", "concave"] {
            let world = World::builtin(name, &model).unwrap();
            let plain = Task::new(world, model).unwrap();
            let counter = ReuseCounter::default();
            let memo = plain.clone().with_leg_reuse(&counter);
            let mut family = vec![Controller::from_pla(&crate::ehw::handcoded::pla()).unwrap()];
            for _ in 0..10 {
                family.push(random_controller(&mut rng));
            }
            for i in 0..60 {
                let parent = family[i % family.len()].clone();
                family.push(mutated(&parent, &mut rng));
            }
            for c in &family {
                assert_eq!(memo.assess(c), plain.assess(c), "{name}");
                assert_eq!(memo.evaluate(c), plain.evaluate(c), "{name}");
            }
            // asked again, every leg is known
            let before = counter.stats();
            for c in &family {
                assert_eq!(memo.assess(c), plain.assess(c), "{name}");
            }
            let after = counter.stats();
            assert_eq!(after.legs_driven, before.legs_driven, "{name}");
            assert_eq!(
                after.legs_reused - before.legs_reused,
                (family.len() * RESTARTS) as u64
            );
            // and the mutants found legs of their parents the first time
            assert!(
                before.legs_reused > before.legs_driven / 4,
                "{name}: {before:?}"
            );
        }
    }

    #[test]
    fn a_task_cut_shorter_forgets_its_legs() {
        let counter = ReuseCounter::default();
        let t = task().with_leg_reuse(&counter);
        let turn = constant(3);
        assert_eq!(t.evaluate(&turn).steps, 400);
        let short = t.clone().with_max_steps(50);
        assert_eq!(short.evaluate(&turn).steps, 50);
        assert_eq!(t.evaluate(&turn).steps, 400);
        assert_eq!(counter.stats().legs_reused, 1);
    }

    #[test]
    fn evaluation_is_deterministic() {
        let t = task();
        let c = constant(1);
        assert_eq!(t.evaluate(&c), t.evaluate(&c));
    }

    #[test]
    fn robot_size_is_required() {
        let pla = Pla::empty(5, 6, 3).unwrap();
        assert!(matches!(
            Controller::from_pla(&pla),
            Err(ControllerError::NotRobotSized { .. })
        ));
    }

    #[test]
    fn a_state_set_observes_the_states_sensed() {
        let mut v = StateSet::default();
        let pose = Pose::default();
        let record = StepRecord {
            leg: 0,
            from: pose,
            inputs: 7,
            motion: Motion::from_code(0),
            to: pose,
            hit: false,
        };
        v.step(&record);
        v.step(&StepRecord {
            inputs: 9,
            ..record
        });
        assert!(v.contains(7) && v.contains(9));
        assert_eq!(v.count(), 2);
    }
}
