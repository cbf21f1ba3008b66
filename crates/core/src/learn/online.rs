//! On-line evolution (the paper's outlook, §7.2 and its Conclusion: evolution "in an internal
//! model of the environment learned during the robot's interaction with the environment"): the
//! robot acts in the real world, a [`Simulator`] it never reads but through its sensors, on the
//! off-line task — leg after leg from the 64 new positions in turn — until it completes 64
//! legs in a row.
//!
//! - **Model-based** ([`Mode::ModelBased`]): as it moves, the robot builds a [`LearnedMap`]
//!   from its readings at the pose its odometry gives (the exact arc its wheel encoders
//!   measured, or else of the motion it commanded, from the known pose it was placed at; it
//!   drifts from the real pose), and checks its
//!   sensors against the map ([`SensorCheck`]). After each leg it fails, the GA evolves in the
//!   exact simulator on the learned map, and the best controller is downloaded. A sensor found
//!   failed is left out of the map and disconnected from every controller's AND array; a
//!   motor found weak ([`MotorCheck`]) makes the model's robot drive with the wheels' gains
//!   measured.
//! - **Model-free** ([`Mode::ModelFree`]): every individual of the GA is tried on the real
//!   robot, its 64 legs each from its new position; the baseline.
//!
//! Both score with leg credit (the off-line default). Each real leg is its own draw of the
//! real world, keyed by the seed and the leg (model-based) or the individual (model-free), so
//! a run is the same bits on any thread count.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::ehw::pla::Pla;
use crate::learn::ga::{self, Purpose};
use crate::learn::params::GaParams;
#[cfg(doc)]
use crate::learn::params::Selection;
use crate::sim::fault::{Fault, FaultKind, Faulty, Onset};
use crate::sim::geom::Segment;
use crate::sim::learned::{Agreement, LearnedMap, MotorCheck, SensorCheck};
use crate::sim::memo::ReuseCounter;
use crate::sim::noisy::{NoiseParams, Noisy};
use crate::sim::robot::{Pose, Scene};
use crate::sim::simulator::Simulator;
use crate::sim::task::{Controller, Task};
use crate::sim::world::RESTARTS;

/// How the robot learns on-line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// Evolution in the learned model, between real legs.
    ModelBased,
    /// Every individual tried in the real world.
    ModelFree,
}

impl Mode {
    /// The mode's name in reports.
    pub fn as_str(self) -> &'static str {
        match self {
            Mode::ModelBased => "model-based",
            Mode::ModelFree => "model-free",
        }
    }
}

/// The parameters of an on-line run, plain data.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OnlineParams {
    /// The GA (its `generations` and `selection` are not used: the run goes on until it
    /// succeeds, with leg credit).
    pub ga: GaParams,
    /// Model-based: generations evolved in the model after each failed leg.
    pub generations_per_update: u32,
    /// The most real legs the run may drive.
    pub max_legs: u64,
    /// Side of the learned map's cells, m.
    pub cell: f64,
    /// Model-based: the training noise of the model, a level as `--train-noise` takes (0: the
    /// exact simulator on the learned map).
    pub model_noise: f64,
    /// Model-based: the share of MaxSteps a leg may take in the model and still count as
    /// completed (the real robot, slower and noisier than the model, keeps the margin).
    pub model_steps: f64,
    /// Model-based, with `model_noise`: the draws of the noise each controller is scored in,
    /// each generation; a leg counts only when completed in every draw, the score is their
    /// mean (one draw lets a fragile controller pass by luck).
    #[serde(default = "one_draw")]
    pub model_draws: u32,
    /// Model-based, with `model_noise`: the relative error of each IR ray's range in the
    /// model, drawn per leg ([`NoiseParams::ir_range_sd`]; 0: none).
    #[serde(default)]
    pub model_ir_noise: f64,
    /// Model-based: whether the model's tasks keep a memo of their legs
    /// ([`Task::with_leg_reuse`]; on by default): within a generation's draw of the noise (or,
    /// without noise, within an update), a leg whose controller chooses the motions of one
    /// driven before in every state that leg sensed is not simulated again. The results are
    /// the same bits either way, so it is no part of a run's definition and not written.
    #[serde(skip, default = "reuse_on")]
    pub leg_reuse: bool,
}

/// Leg reuse, on unless turned off (`--no-memo`).
fn reuse_on() -> bool {
    true
}

/// The draws of an [`OnlineParams`] that does not name them.
fn one_draw() -> u32 {
    1
}

impl Default for OnlineParams {
    fn default() -> Self {
        Self {
            ga: GaParams::default(),
            generations_per_update: 30,
            max_legs: 2_000,
            cell: 0.05,
            model_noise: 1.0,
            model_steps: 0.8,
            model_draws: 1,
            model_ir_noise: 0.1,
            leg_reuse: true,
        }
    }
}

/// A trial on the real robot: one leg (model-based), or an individual's 64 legs, each from its
/// new position (model-free).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Trial {
    /// Legs driven.
    pub legs: u32,
    /// Legs that reached the target.
    pub reached: u32,
    /// Legs that ended on a hit.
    pub hits: u32,
    /// Real motions.
    pub motions: u64,
    /// Whether the fault was on at its end.
    pub faulty: bool,
}

/// A controller downloaded to the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Download {
    /// Real legs driven before it.
    pub after_legs: u64,
    /// Real motions before it.
    pub after_motions: u64,
    /// The controller.
    pub pla: Pla,
    /// Its legs in the model it was chosen in (of 64; model-free: in reality).
    pub model_legs: u32,
}

/// A real motion of a model-based run: where the robot was and where it believed it was.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RealStep {
    /// The leg.
    pub leg: u64,
    /// Its true pose after the motion.
    pub pose: Pose,
    /// The pose its odometry gave.
    pub believed: Pose,
    /// Whether it hit.
    pub hit: bool,
}

/// What an on-line run did.
#[derive(Debug, Clone, PartialEq)]
pub struct OnlineRun {
    /// How it learned.
    pub mode: Mode,
    /// The fault, if any.
    pub fault: Option<Fault>,
    /// Motions executed in the real world (the paper's "interactions").
    pub real_motions: u64,
    /// Real legs that ended on a hit.
    pub real_hits: u64,
    /// Controllers scored in the model (model-based).
    pub model_evaluations: u64,
    /// Robot steps in the model (model-based; a leg taken from the model's memo counts its
    /// steps).
    pub model_robot_steps: u64,
    /// Every trial, in order.
    pub trials: Vec<Trial>,
    /// Real legs up to the end of the first 64 in a row.
    pub legs_to_first_success: Option<u64>,
    /// Real motions up to the end of the first 64 legs in a row.
    pub real_motions_to_first_success: Option<u64>,
    /// The real leg and motion the fault started at.
    pub fault_onset: Option<(u64, u64)>,
    /// Real motions from the fault's onset to the end of 64 legs in a row, all after it.
    pub real_motions_to_recover: Option<u64>,
    /// The sensors the robot found failed (bit i = input xi), and the real motion it found the
    /// first; the circuit on the robot is rewired then (a download).
    pub diagnosed: Option<(u8, u64)>,
    /// Model-based: the real motion at which the robot found a motor weak ([`MotorCheck`]),
    /// and the wheels' gains (left, right) it measured at the end, with which its model's
    /// robot drove in the last update.
    pub weak_motor: Option<(u64, [f64; 2])>,
    /// The controllers downloaded, in order; the first is the one it started with.
    pub downloads: Vec<Download>,
    /// Model-based: the learned map at the end.
    pub map: Option<LearnedMap>,
    /// Model-based: how well the map agrees with the true world where the robot has been.
    pub agreement: Option<Agreement>,
    /// Model-based: every real motion.
    pub trajectory: Vec<RealStep>,
}

impl OnlineRun {
    /// The controller the robot ended with.
    pub fn controller(&self) -> &Pla {
        &self.downloads[self.downloads.len() - 1].pla
    }

    /// With a sensor fault: whether the final controller moves the same whatever the failed
    /// sensors read (its motion table unchanged when those inputs flip).
    pub fn ignores_failed(&self) -> Option<bool> {
        let mask = self.fault.map_or(0, |f| f.sensors());
        (mask != 0).then(|| {
            let table = self.controller().motion_table();
            (0..=255u8).all(|x| table[usize::from(x)] == table[usize::from(x & !mask)])
        })
    }

    /// Whether it completed 64 legs in a row (after the fault, with one).
    pub fn succeeded(&self) -> bool {
        match self.fault {
            None => self.legs_to_first_success.is_some(),
            Some(_) => self.real_motions_to_recover.is_some(),
        }
    }
}

/// An on-line run as plain data, for a file: its numbers and trials, when it downloaded, and
/// (model-based) what it learned; what its figures and a reproduction's on-line section read.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// How it learned.
    pub mode: Mode,
    /// The fault's spec, if any.
    pub fault: Option<String>,
    /// Whether it completed 64 legs in a row (after the fault, with one).
    pub succeeded: bool,
    /// Motions executed in the real world.
    pub real_motions: u64,
    /// Real legs that ended on a hit.
    pub real_hits: u64,
    /// Controllers scored in the model.
    pub model_evaluations: u64,
    /// Robot steps simulated in the model.
    pub model_robot_steps: u64,
    /// Real legs up to the end of the first 64 in a row.
    pub legs_to_first_success: Option<u64>,
    /// Real motions up to the end of the first 64 in a row.
    pub real_motions_to_first_success: Option<u64>,
    /// The real leg and motion the fault started at.
    pub fault_onset: Option<(u64, u64)>,
    /// Real motions from the fault's onset to the end of 64 legs in a row after it.
    pub real_motions_to_recover: Option<u64>,
    /// The sensors found failed (bit i = input xi), and the real motion the first was.
    pub diagnosed: Option<(u8, u64)>,
    /// The real motion at which a motor was found weak, and the wheels' gains measured at the
    /// end.
    #[serde(default)]
    pub weak_motor: Option<(u64, [f64; 2])>,
    /// The final controller's architecture bits.
    pub controller: String,
    /// With a sensor fault: whether the final controller moves the same whatever the failed
    /// sensors read (its motion table unchanged when those inputs flip).
    pub ignores_failed: Option<bool>,
    /// Every trial, in order.
    pub trials: Vec<Trial>,
    /// The real legs driven before each download after the first.
    pub downloads: Vec<u64>,
    /// Model-based: the learned map and the last legs' paths.
    pub map: Option<MapRecord>,
}

/// What a model-based run learned, as its figure draws it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapRecord {
    /// Side of a cell, m.
    pub cell: f64,
    /// The occupied cells' centres.
    pub occupied: Vec<[f64; 2]>,
    /// Where the robot believes the target is.
    pub target: [f64; 2],
    /// How well the map agrees with the true world where the robot has been.
    pub agreement: Agreement,
    /// The real motions of the last legs: leg, true position, believed position.
    pub path: Vec<(u64, [f64; 2], [f64; 2])>,
}

impl OnlineRun {
    /// The run as a [`Record`], with the paths of its last `last_legs` legs.
    pub fn record(&self, last_legs: u64) -> Record {
        let last = self.trajectory.last().map_or(0, |s| s.leg);
        let first = last.saturating_sub(last_legs.saturating_sub(1));
        let learned = self.map.as_ref().zip(self.agreement);
        let map = learned.map(|(map, agreement)| MapRecord {
            cell: map.cell(),
            occupied: map.occupied_cells().iter().map(|p| [p.x, p.y]).collect(),
            target: [map.target().x, map.target().y],
            agreement,
            path: self
                .trajectory
                .iter()
                .filter(|s| s.leg >= first)
                .map(|s| (s.leg, [s.pose.x, s.pose.y], [s.believed.x, s.believed.y]))
                .collect(),
        });
        Record {
            mode: self.mode,
            fault: self.fault.map(|f| f.spec()),
            succeeded: self.succeeded(),
            real_motions: self.real_motions,
            real_hits: self.real_hits,
            model_evaluations: self.model_evaluations,
            model_robot_steps: self.model_robot_steps,
            legs_to_first_success: self.legs_to_first_success,
            real_motions_to_first_success: self.real_motions_to_first_success,
            fault_onset: self.fault_onset,
            real_motions_to_recover: self.real_motions_to_recover,
            diagnosed: self.diagnosed,
            weak_motor: self.weak_motor,
            controller: self.controller().to_bit_string(),
            ignores_failed: self.ignores_failed(),
            trials: self.trials.clone(),
            downloads: self
                .downloads
                .iter()
                .skip(1)
                .map(|d| d.after_legs)
                .collect(),
            map,
        }
    }
}

impl Record {
    /// Real legs driven.
    pub fn real_legs(&self) -> u64 {
        self.trials.iter().map(|t| u64::from(t.legs)).sum()
    }
}

/// What an on-line run reports as it goes (every method does nothing by default).
pub trait OnlineObserver {
    /// A real leg (model-based) or an individual's 64 (model-free) ended; `legs` so far.
    fn legs(&mut self, _legs: u64, _motions: u64) {}
    /// Evolution in the model starts.
    fn model_starts(&mut self) {}
    /// Evolution in the model ends.
    fn model_ends(&mut self) {}
}

impl OnlineObserver for () {}

/// The real world as the on-line robot meets it: the model of one real leg (or of one
/// individual's trial), drawn for `key` with the wheels' gains `gains` (left, right).
pub trait RealWorld: Sync {
    /// The model of the real world.
    type Sim: Simulator + Sync;
    /// The real world of the leg keyed `key`.
    fn leg(&self, key: u64, gains: [f64; 2]) -> Self::Sim;
}

impl<S: Simulator + Sync, F: Fn(u64, [f64; 2]) -> S + Sync> RealWorld for F {
    type Sim = S;
    fn leg(&self, key: u64, gains: [f64; 2]) -> S {
        self(key, gains)
    }
}

/// The key of a real leg or trial: the seed and the two numbers that name it, mixed.
fn key_of(seed: u64, a: u64, b: u64) -> u64 {
    let mut k = seed ^ 0x6a09_e667_f3bc_c908;
    for x in [a, b] {
        k = (k ^ x).wrapping_mul(0x9e37_79b9_7f4a_7c15).rotate_left(31);
    }
    k
}

/// The GA of an on-line run: its population and how many generations it has bred, so that
/// every offspring has a stream of its own.
struct OnlineGa {
    ga: GaParams,
    seed: u64,
    generation: u32,
    population: Vec<Pla>,
    /// The inputs disconnected from every individual.
    disconnected: u8,
    /// Each motion table that failed a leg in reality, and the new positions (bit k: leg k of
    /// the cycle) it failed from. A table, not the fuse bits: every circuit with the same
    /// table drives the robot the same way, so reality has judged them all.
    real_failures: Vec<(Controller, u64)>,
}

impl OnlineGa {
    /// Generation 0, drawn from `seed`, with `start` as its first individual if given.
    fn new(ga: GaParams, seed: u64, start: Option<Pla>) -> Self {
        let mut population: Vec<Pla> = (0..ga.population)
            .map(|i| {
                let mut rng = ga::stream(seed, 0, i, Purpose::Init);
                // the CLI validates the GA parameters before the run, which bounds `rows`
                // and `init_or`
                ga::random_individual(&mut rng, &ga, Pla::ROBOT_INPUTS, Pla::ROBOT_OUTPUTS)
                    .expect("validated GA parameters draw robot-sized individuals")
            })
            .collect();
        if let Some(start) = start {
            population[0] = start;
        }
        Self {
            ga,
            seed,
            generation: 0,
            population,
            disconnected: 0,
            real_failures: Vec::new(),
        }
    }

    /// Records that `table` failed, in reality, the leg from new position `position` (0–63).
    fn failed_in_reality(&mut self, table: &Controller, position: usize) {
        let bit = 1u64 << position;
        match self.real_failures.iter_mut().find(|(t, _)| t == table) {
            Some((_, positions)) => *positions |= bit,
            None => self.real_failures.push((table.clone(), bit)),
        }
    }

    /// `scored` (score and legs in the model of each of `population`) with what reality
    /// showed: a leg an individual's motion table failed in reality counts as failed,
    /// whatever the model says, so that no circuit with the table the model misjudged is
    /// chosen again for it.
    fn corrected(&self, population: &[Pla], scored: Vec<(f64, u32)>) -> Vec<(f64, u32)> {
        scored
            .into_iter()
            .zip(population)
            .map(|((score, legs), pla)| {
                let table = Controller::from_pla(pla).expect("on-line individuals are robot-sized");
                let failed = self
                    .real_failures
                    .iter()
                    .find(|(t, _)| *t == table)
                    .map_or(0, |(_, positions)| positions.count_ones());
                (score - f64::from(failed), legs.saturating_sub(failed))
            })
            .collect()
    }

    /// Disconnects `mask`'s inputs from every individual, now and after.
    fn disconnect(&mut self, mask: u8) {
        self.disconnected |= mask;
        for pla in &mut self.population {
            pla.disconnect_inputs(u32::from(mask));
        }
    }

    /// The population bred from `scores` (the elite first, unchanged).
    fn breed(&mut self, scores: &[f64]) -> Vec<Pla> {
        self.generation += 1;
        let elite = best_of(scores);
        let mut next = vec![self.population[elite].clone()];
        for i in 1..self.ga.population {
            let mut rng = ga::stream(self.seed, self.generation, i, Purpose::Breed);
            let mut child = ga::offspring(&self.population, scores, &mut rng, &self.ga);
            child.disconnect_inputs(u32::from(self.disconnected));
            next.push(child);
        }
        next
    }
}

/// The index of the best score (the first of equals).
fn best_of(scores: &[f64]) -> usize {
    let mut best = 0;
    for (i, &s) in scores.iter().enumerate() {
        if s > scores[best] {
            best = i;
        }
    }
    best
}

/// A controller's score in `task` as [`Selection::LegCredit`] scores it (the episode's fitness
/// plus the legs completed each on its own), its legs, robot steps and hits.
fn score<S: Simulator + Sync>(task: &Task<S>, pla: &Pla) -> (f64, u32, u64, u32) {
    // every individual is robot-sized: drawn so, or checked when read
    let controller = Controller::from_pla(pla).expect("on-line individuals are robot-sized");
    let a = task.assess(&controller);
    (
        a.episode.fitness + f64::from(a.legs),
        a.legs,
        a.steps,
        a.hits,
    )
}

/// Where leg `leg` of an on-line run starts: the new positions in turn, the world's start
/// first.
fn leg_start<S: Simulator>(task: &Task<S>, leg: u64) -> Pose {
    task.leg_start((leg % RESTARTS as u64) as usize)
}

/// Counts legs reached in a row, and the real motions before the first of them.
#[derive(Debug, Default)]
struct Streak {
    run: u64,
    first_after: u64,
}

impl Streak {
    /// A leg, which started after `before` motions, `reached` or not: when it ends 64 in a
    /// row, the motions before their first.
    fn leg(&mut self, before: u64, reached: bool) -> Option<u64> {
        if !reached {
            self.run = 0;
            return None;
        }
        if self.run == 0 {
            self.first_after = before;
        }
        self.run += 1;
        (self.run >= RESTARTS as u64).then_some(self.first_after)
    }
}

/// The motion of leg `leg`, which starts after `motions` real motions, from which `fault`'s
/// sensors fail (0: from its start; `u64::MAX`: not in this leg).
fn from_motion(fault: Option<&Fault>, leg: u64, motions: u64) -> u64 {
    match fault.map(|f| f.onset) {
        None => u64::MAX,
        Some(Onset::Leg(n)) if leg >= n => 0,
        Some(Onset::Leg(_)) => u64::MAX,
        Some(Onset::Step(n)) => n.saturating_sub(motions),
    }
}

/// Model-based on-line evolution of `task`'s robot in `real`, from `start` (or a random
/// controller drawn from `seed`), with `fault`.
pub fn model_based<S: Simulator + Sync, R: RealWorld>(
    task: &Task<S>,
    real: &R,
    params: &OnlineParams,
    seed: u64,
    start: Option<Pla>,
    fault: Option<Fault>,
    observer: &mut dyn OnlineObserver,
) -> OnlineRun {
    let model = *task.model();
    let world = task.world();
    let mut map = LearnedMap::new(world.width, world.height, params.cell);
    let mut check = SensorCheck::default();
    let mut motors = MotorCheck::default();
    let mut weak_found = None;
    // odometry: the exact arc of the wheels' travel (the scene's walls are not used)
    let odometry = Scene::new(Vec::new(), world.target, &model);
    let mut ga = OnlineGa::new(params.ga, seed, start);
    let mut controller = ga.population[0].clone();
    let mut table = Controller::from_pla(&controller).expect("on-line individuals are robot-sized");
    let mut run = OnlineRun::empty(Mode::ModelBased, fault);
    run.downloads.push(Download {
        after_legs: 0,
        after_motions: 0,
        pla: controller.clone(),
        model_legs: 0,
    });
    let mut streak = Streak::default();
    let model_steps = (f64::from(model.max_steps) * params.model_steps).round() as u32;
    for leg in 0..params.max_legs {
        let before = run.real_motions;
        let gains = match fault {
            Some(f) if matches!(f.kind, FaultKind::Motor(_)) && f.active(leg, before) => {
                f.wheel_gains()
            }
            _ => [1.0; 2],
        };
        let from = from_motion(fault.as_ref(), leg, before);
        let simulator = Faulty::new(real.leg(key_of(seed, 0, leg), gains), fault, from);
        let start = leg_start(task, leg);
        let mut robot = simulator.place(start);
        motors.placed();
        let mut believed = start;
        let (mut motions, mut reached, mut hit) = (0u32, false, false);
        while motions < model.max_steps && !reached && !hit {
            let (inputs, motion, bumped) = simulator.step(&mut robot, |x| table.motion(x));
            motions += 1;
            run.real_motions += 1;
            let motion_number = run.real_motions - 1;
            if run.fault_onset.is_none() && fault.is_some_and(|f| f.active(leg, motion_number)) {
                run.fault_onset = Some((leg, motion_number));
            }
            let failed = check.check(&mut map, &believed, inputs, &model);
            if failed != 0 {
                let (earlier, at) = run.diagnosed.unwrap_or((0, run.real_motions));
                run.diagnosed = Some((earlier | failed, at));
                ga.disconnect(failed);
                // the circuit on the robot is rewired at once, as every individual is
                controller.disconnect_inputs(u32::from(failed));
                table =
                    Controller::from_pla(&controller).expect("on-line individuals are robot-sized");
                let model_legs = run.downloads.last().map_or(0, |d| d.model_legs);
                run.downloads.push(Download {
                    after_legs: leg,
                    after_motions: run.real_motions,
                    pla: controller.clone(),
                    model_legs,
                });
            }
            map.observe(&believed, inputs, &model);
            hit = bumped;
            let counted = simulator.encoders(&robot);
            if let Some((left, right)) = counted.filter(|_| !hit) {
                let (l, r) = motion.wheel_travel();
                let commanded = [l * model.step_length, r * model.step_length];
                if motors.record(commanded, [left, right]) {
                    weak_found = Some(run.real_motions);
                }
            }
            believed = match counted {
                Some((left, right)) => odometry.pose_after_wheels(&believed, left, right),
                None if hit => believed,
                None => odometry.pose_after(&believed, motion, 1.0),
            };
            if hit {
                map.bumped(&believed, motion, &model);
            }
            let pose = simulator.pose(&robot);
            reached = !hit && task.reached(&pose);
            if reached {
                map.reached(&believed);
            }
            run.trajectory.push(RealStep {
                leg,
                pose,
                believed,
                hit,
            });
        }
        run.real_hits += u64::from(hit);
        run.trials.push(Trial {
            legs: 1,
            reached: u32::from(reached),
            hits: u32::from(hit),
            motions: u64::from(motions),
            faulty: fault.is_some_and(|f| f.active(leg, run.real_motions - 1)),
        });
        observer.legs(leg + 1, run.real_motions);
        if run.record_streak(&mut streak, leg, before, reached) {
            break;
        }
        if !reached {
            ga.failed_in_reality(&table, (leg % RESTARTS as u64) as usize);
            observer.model_starts();
            let in_model = map.task(task, motors.gains()).with_max_steps(model_steps);
            let bodies = map.bodies();
            let (best, legs) = evolve_in_model(&mut ga, &in_model, &bodies, params, &mut run);
            observer.model_ends();
            if best != controller {
                controller = best;
                table =
                    Controller::from_pla(&controller).expect("on-line individuals are robot-sized");
                run.downloads.push(Download {
                    after_legs: leg + 1,
                    after_motions: run.real_motions,
                    pla: controller.clone(),
                    model_legs: legs,
                });
            }
        }
    }
    run.weak_motor = weak_found.map(|found| (found, motors.gains()));
    let visited: Vec<_> = run.trajectory.iter().map(|s| s.pose.position()).collect();
    run.agreement = Some(map.agreement(world, &visited, &model));
    run.map = Some(map);
    run
}

/// Up to `params.generations_per_update` generations of `ga` in `model`: the population
/// scored there (each leg it failed in reality counted as failed), bred and scored again,
/// until the best completes all 64 legs; the best at the end and its legs. With
/// `params.model_noise` each generation is scored in the model with training noise
/// ([`Noisy`]) drawn for it, the elite too.
fn evolve_in_model(
    ga: &mut OnlineGa,
    model: &Task,
    bodies: &[Vec<Segment>],
    params: &OnlineParams,
    run: &mut OnlineRun,
) -> (Pla, u32) {
    let noise = (params.model_noise > 0.0).then(|| NoiseParams {
        ir_range_sd: params.model_ir_noise,
        ..NoiseParams::at_level(params.model_noise)
    });
    let seed = ga.seed;
    let counter = ReuseCounter::default();
    let exact = with_memo(model.clone(), params, &counter);
    let score_in = |ga: &OnlineGa, population: &[Pla], run: &mut OnlineRun| {
        let scored = match noise {
            Some(noise) => {
                let draws: Vec<_> = (0..params.model_draws.max(1))
                    .map(|d| {
                        let key = key_of(seed, u64::from(ga.generation), u64::MAX - u64::from(d));
                        let noisy = Noisy::with_bodies(model, bodies, noise, key);
                        let noisy = with_memo(noisy, params, &counter);
                        score_all(&noisy, population, run)
                    })
                    .collect();
                in_every_draw(&draws)
            }
            None => score_all(&exact, population, run),
        };
        ga.corrected(population, scored)
    };
    let mut scored = score_in(ga, &ga.population, run);
    for _ in 0..params.generations_per_update {
        let scores: Vec<f64> = scored.iter().map(|s| s.0).collect();
        let elite = scored[best_of(&scores)];
        if elite.1 as usize == RESTARTS {
            break;
        }
        let next = ga.breed(&scores);
        scored = if noise.is_some() {
            score_in(ga, &next, run)
        } else {
            // the elite is not scored again: the model has not changed
            let mut bred = score_in(ga, &next[1..], run);
            bred.insert(0, elite);
            bred
        };
        ga.population = next;
    }
    let scores: Vec<f64> = scored.iter().map(|s| s.0).collect();
    let best = best_of(&scores);
    (ga.population[best].clone(), scored[best].1)
}

/// `task` with a memo of its legs counted in `counter`, when `params` reuse legs.
fn with_memo<S: Simulator>(
    task: Task<S>,
    params: &OnlineParams,
    counter: &ReuseCounter,
) -> Task<S> {
    if params.leg_reuse {
        task.with_leg_reuse(counter)
    } else {
        task
    }
}

/// Each individual's score and legs over several draws of the model: the mean score, and the
/// fewest legs of any draw.
fn in_every_draw(draws: &[Vec<(f64, u32)>]) -> Vec<(f64, u32)> {
    let n = draws.len() as f64;
    (0..draws[0].len())
        .map(|i| {
            let score = draws.iter().map(|d| d[i].0).sum::<f64>() / n;
            let legs = draws.iter().map(|d| d[i].1).min().unwrap_or(0);
            (score, legs)
        })
        .collect()
}

/// Each of `population` scored in `model`, in parallel, order kept; counted in `run`.
fn score_all<S: Simulator + Sync>(
    model: &Task<S>,
    population: &[Pla],
    run: &mut OnlineRun,
) -> Vec<(f64, u32)> {
    let scored: Vec<(f64, u32, u64)> = population
        .par_iter()
        .map(|p| {
            let (s, legs, steps, _) = score(model, p);
            (s, legs, steps)
        })
        .collect();
    run.model_evaluations += scored.len() as u64;
    run.model_robot_steps += scored.iter().map(|s| s.2).sum::<u64>();
    scored.into_iter().map(|(s, legs, _)| (s, legs)).collect()
}

/// Model-free on-line evolution of `task`'s robot in `real`: every individual tried on the
/// real robot, its 64 legs each from its new position, until one completes all 64 (after the
/// fault, with one), or the generation that drives the `max_legs`-th leg ends. A fault takes
/// effect from the first generation that starts at or after its onset.
pub fn model_free<S: Simulator + Sync, R: RealWorld>(
    task: &Task<S>,
    real: &R,
    params: &OnlineParams,
    seed: u64,
    start: Option<Pla>,
    fault: Option<Fault>,
    observer: &mut dyn OnlineObserver,
) -> OnlineRun {
    let mut ga = OnlineGa::new(params.ga, seed, start);
    let mut run = OnlineRun::empty(Mode::ModelFree, fault);
    let mut legs = 0u64;
    while legs < params.max_legs {
        let on = fault.is_some_and(|f| f.active(legs, run.real_motions));
        if on && run.fault_onset.is_none() {
            run.fault_onset = Some((legs, run.real_motions));
        }
        let (gains, from) = match fault.filter(|_| on) {
            Some(f) => (f.wheel_gains(), 0),
            None => ([1.0; 2], u64::MAX),
        };
        let generation = u64::from(ga.generation);
        let trials: Vec<(f64, u32, u64, u32)> = ga
            .population
            .par_iter()
            .enumerate()
            .map(|(i, pla)| {
                let simulator = Faulty::new(
                    real.leg(key_of(seed, generation + 1, i as u64), gains),
                    fault,
                    from,
                );
                score(&task.in_simulator(task.world().clone(), simulator), pla)
            })
            .collect();
        for (i, &(_, reached, motions, hits)) in trials.iter().enumerate() {
            run.real_motions += motions;
            run.real_hits += u64::from(hits);
            legs += RESTARTS as u64;
            run.trials.push(Trial {
                legs: RESTARTS as u32,
                reached,
                hits,
                motions,
                faulty: on,
            });
            observer.legs(legs, run.real_motions);
            let best = run.downloads.last().map_or(0, |d| d.model_legs);
            if reached > best || run.downloads.is_empty() {
                run.downloads.push(Download {
                    after_legs: legs,
                    after_motions: run.real_motions,
                    pla: ga.population[i].clone(),
                    model_legs: reached,
                });
            }
            if reached as usize == RESTARTS && run.succeed(legs, on) {
                if run.controller() != &ga.population[i] {
                    run.downloads.push(Download {
                        after_legs: legs,
                        after_motions: run.real_motions,
                        pla: ga.population[i].clone(),
                        model_legs: reached,
                    });
                }
                return run;
            }
        }
        let scores: Vec<f64> = trials.iter().map(|t| t.0).collect();
        ga.population = ga.breed(&scores);
    }
    run
}

impl OnlineRun {
    fn empty(mode: Mode, fault: Option<Fault>) -> Self {
        Self {
            mode,
            fault,
            real_motions: 0,
            real_hits: 0,
            model_evaluations: 0,
            model_robot_steps: 0,
            trials: Vec::new(),
            legs_to_first_success: None,
            real_motions_to_first_success: None,
            fault_onset: None,
            real_motions_to_recover: None,
            diagnosed: None,
            weak_motor: None,
            downloads: Vec::new(),
            map: None,
            agreement: None,
            trajectory: Vec::new(),
        }
    }

    /// Leg `leg`, started after `before` motions, `reached` or not, counted in `streak`;
    /// whether the run is over.
    fn record_streak(&mut self, streak: &mut Streak, leg: u64, before: u64, reached: bool) -> bool {
        match streak.leg(before, reached) {
            Some(first_motions) => {
                let after_fault = self
                    .fault_onset
                    .is_some_and(|(_, onset)| first_motions >= onset);
                self.succeed(leg + 1, after_fault)
            }
            None => false,
        }
    }

    /// 64 legs in a row end after `legs` real legs, and all of them after the fault's onset
    /// or not: records the first success, and the recovery; whether the run is over (with no
    /// fault, at the first success; with one, at the recovery).
    fn succeed(&mut self, legs: u64, after_fault: bool) -> bool {
        if self.legs_to_first_success.is_none() {
            self.legs_to_first_success = Some(legs);
            self.real_motions_to_first_success = Some(self.real_motions);
        }
        match (self.fault, self.fault_onset) {
            (None, _) => true,
            (Some(_), Some((_, onset))) if after_fault => {
                self.real_motions_to_recover = Some(self.real_motions - onset);
                true
            }
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::params::ModelParams;
    use crate::sim::world::World;

    fn task(name: &str) -> Task {
        let model = ModelParams::default();
        Task::new(World::builtin(name, &model).unwrap().unwrap(), model).unwrap()
    }

    /// Small runs in the exact model on the map (no training noise there: faster, and what
    /// these tests check is not the noise's).
    fn params(max_legs: u64) -> OnlineParams {
        OnlineParams {
            generations_per_update: 2,
            max_legs,
            model_noise: 0.0,
            ..OnlineParams::default()
        }
    }

    /// The exact simulator as the real world: every leg the same scene.
    fn exact(task: &Task) -> impl Fn(u64, [f64; 2]) -> Scene + Sync + '_ {
        |_, _| task.scene().clone()
    }

    fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(f)
    }

    #[test]
    fn a_run_is_the_same_on_one_thread_and_on_three() {
        let task = task("concave");
        let fault = Fault::parse("blind:F,FL@leg=4").ok();
        let run = |threads| {
            in_pool(threads, || {
                model_based(&task, &exact(&task), &params(10), 3, None, fault, &mut ())
            })
        };
        let one = run(1);
        assert_eq!(one.trials.len(), 10);
        assert!(one.model_evaluations > 0);
        assert_eq!(one.fault_onset.map(|o| o.0), Some(4));
        assert!(one.trials[4..].iter().all(|t| t.faulty));
        assert_eq!(run(3), one);
        let free = |threads| {
            in_pool(threads, || {
                model_free(
                    &task,
                    &exact(&task),
                    &params(3 * 64),
                    3,
                    None,
                    None,
                    &mut (),
                )
            })
        };
        // a generation is tried whole: 20 individuals
        let one = free(1);
        assert_eq!(one.trials.len(), 20);
        assert_eq!(free(2), one);
    }

    /// Leg reuse in the model moves no bit: with and without it, in the exact model and with
    /// training noise (two draws), on 1 and 2 threads, a run is the same.
    #[test]
    fn a_run_is_the_same_with_and_without_leg_reuse() {
        let task = task("concave");
        let fault = Fault::parse("stuck1:R@leg=3").ok();
        let noisy = OnlineParams {
            model_noise: 1.0,
            model_draws: 2,
            ..params(6)
        };
        for base in [params(8), noisy] {
            let run = |threads, leg_reuse| {
                let params = OnlineParams { leg_reuse, ..base };
                in_pool(threads, || {
                    model_based(&task, &exact(&task), &params, 5, None, fault, &mut ())
                })
            };
            let without = run(1, false);
            assert!(without.model_evaluations > 0);
            assert_eq!(run(1, true), without);
            assert_eq!(run(2, true), without);
        }
    }

    /// A leg failed in reality counts against every circuit with the failed motion table, its
    /// twin with other fuse bits too, and against no other table.
    #[test]
    fn a_real_failure_counts_against_every_circuit_with_its_table() {
        let ga = OnlineGa::new(GaParams::default(), 4, None);
        let pla = ga.population[1].clone();
        let flipped = |changes_table: bool| {
            (0..pla.bit_len()).find_map(|k| {
                let mut other = pla.clone();
                other.set_bit(k, !other.bit(k));
                (changes_table != (other.motion_table() == pla.motion_table())).then_some(other)
            })
        };
        let twin = flipped(false).expect("a fuse that changes no motion");
        let other = flipped(true).expect("a fuse that changes a motion");
        assert_ne!(twin, pla);
        let mut ga = ga;
        let table = Controller::from_pla(&pla).unwrap();
        ga.failed_in_reality(&table, 5);
        ga.failed_in_reality(&table, 9);
        ga.failed_in_reality(&table, 5);
        let scored = ga.corrected(&[pla, twin, other], vec![(70.0, 64); 3]);
        assert_eq!(scored, vec![(68.0, 62), (68.0, 62), (70.0, 64)]);
    }

    /// Over several draws an individual scores their mean and keeps only the legs of its worst
    /// draw; over one draw, that draw itself.
    #[test]
    fn several_draws_give_the_mean_score_and_the_fewest_legs() {
        let draws = vec![vec![(10.0, 64), (3.0, 2)], vec![(6.0, 60), (5.0, 7)]];
        assert_eq!(in_every_draw(&draws), vec![(8.0, 60), (4.0, 2)]);
        assert_eq!(in_every_draw(&draws[..1]), draws[0]);
    }

    /// The hand-coded controller completes every leg of `convex` in the exact simulator: on-line
    /// from it, model-free or model-based, the first 64 legs are the success.
    #[test]
    fn a_controller_that_works_succeeds_at_once() {
        let task = task("convex");
        let start = Some(crate::ehw::handcoded::pla());
        let free = model_free(
            &task,
            &exact(&task),
            &params(640),
            1,
            start.clone(),
            None,
            &mut (),
        );
        assert!(free.succeeded());
        assert_eq!(free.legs_to_first_success, Some(64));
        let based = model_based(&task, &exact(&task), &params(640), 1, start, None, &mut ());
        assert!(based.succeeded());
        assert_eq!(based.legs_to_first_success, Some(64));
        assert_eq!(based.trials.len(), 64);
        assert_eq!(based.model_evaluations, 0);
        assert_eq!(
            based.real_motions_to_first_success,
            Some(based.real_motions)
        );
        assert_eq!(based.controller(), &crate::ehw::handcoded::pla());
    }

    /// A blind front in `convex` from leg 0, in the exact simulator: the robot finds it out,
    /// and every controller bred after no longer reads those inputs.
    #[test]
    fn a_blind_sensor_found_is_disconnected() {
        let task = task("concave");
        let fault = Fault::parse("blind:F,FL@leg=0").ok();
        let mut small = params(200);
        small.ga.population = 6;
        small.generations_per_update = 1;
        let run = model_based(&task, &exact(&task), &small, 2, None, fault, &mut ());
        let (found, _) = run.diagnosed.expect("the blind sensors found");
        assert_eq!(found & !0b0110, 0, "only F and FL found: {found:06b}");
        let last = Controller::from_pla(run.controller()).unwrap();
        for x in 0..=255u8 {
            assert_eq!(last.motion(x), last.motion(x & !found), "state {x}");
        }
        // the final controller ignores the blinded sensors when both were found
        let ignores = run.ignores_failed();
        assert!(ignores.is_some());
        if found == 0b0110 {
            assert_eq!(ignores, Some(true));
        }
        // its record: the run's numbers, kept through a file
        let record = run.record(4);
        assert_eq!(record.ignores_failed, ignores);
        assert_eq!(record.real_legs(), run.trials.len() as u64);
        assert_eq!(record.downloads.len(), run.downloads.len() - 1);
        let map = record.map.as_ref().unwrap();
        let legs: Vec<u64> = map.path.iter().map(|p| p.0).collect();
        let last_leg = run.trajectory.last().unwrap().leg;
        assert!(
            legs.iter().all(|&l| l + 4 > last_leg),
            "only the last 4 legs' path"
        );
        assert_eq!(
            legs.len(),
            run.trajectory
                .iter()
                .filter(|s| s.leg + 4 > last_leg)
                .count()
        );
        let text = serde_json::to_string(&record).unwrap();
        assert_eq!(serde_json::from_str::<Record>(&text).unwrap(), record);
    }
}
