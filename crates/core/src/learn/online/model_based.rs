//! Model-based on-line evolution (paper §7.2's outlook): as it moves, the robot builds a
//! [`LearnedMap`] from its readings at the pose its odometry gives (the exact arc its wheel
//! encoders measured, or else of the motion it commanded, from the known pose it was placed
//! at; it drifts from the real pose), and checks its sensors against the map
//! ([`SensorCheck`]). After each leg it fails, and after each leg in which it found a sensor
//! failed though it reached the target, the GA evolves in the exact simulator on the learned
//! map, and the best controller is downloaded: a fault diagnosed is reality saying the
//! controller must change, before the leg it would fail. A sensor found failed is left out of
//! the map and disconnected from every controller's AND array; a motor found weak
//! ([`MotorCheck`]) makes the model's robot drive with the wheels' gains measured (from the
//! next update: a weak motor alone starts none).

use rayon::prelude::*;

use crate::ehw::pla::Pla;
use crate::learn::ga::best_index;
use crate::learn::online::diagnosis::{MotorCheck, SensorCheck};
use crate::learn::online::ga::{OnlineGa, score};
use crate::learn::online::map::LearnedMap;
use crate::learn::online::params::{Mode, OnlineParams};
use crate::learn::online::record::{Download, OnlineRun, RealStep, Streak, Trial};
use crate::learn::online::runner::{Online, OnlineObserver, key_of};
use crate::sim::fault::{Fault, FaultKind, Faulty, Onset};
use crate::sim::geom::Segment;
use crate::sim::memo::ReuseCounter;
use crate::sim::noisy::{NoiseParams, Noisy};
use crate::sim::robot::{Pose, Scene};
use crate::sim::simulator::Simulator;
use crate::sim::task::{Controller, Task};
use crate::sim::world::RESTARTS;
use crate::sim::world_model::WorldModel;

impl<M: WorldModel> Online<'_, M> {
    /// Model-based on-line evolution: the robot drives leg after leg in the real world,
    /// learning its map and checking its sensors and motors; after each leg it fails or found
    /// a sensor failed in, the GA evolves in the learned model and the best is downloaded.
    pub(super) fn model_based(&self, observer: &mut dyn OnlineObserver) -> OnlineRun {
        let (task, real, params, seed, fault) =
            (self.task, self.real, &self.params, self.seed, self.fault);
        let start = self.start.clone();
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
        let mut table =
            Controller::from_pla(&controller).expect("on-line individuals are robot-sized");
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
            let real_leg = real
                .with_motors(task, key_of(seed, 0, leg), gains)
                .map_simulator(|s| Faulty::new(s, fault, from));
            let simulator = real_leg.simulator();
            let start = leg_start(task, leg);
            let mut robot = simulator.place(start);
            motors.placed();
            let mut believed = start;
            let (mut motions, mut reached, mut hit) = (0u32, false, false);
            // a sensor found failed in this leg: an update after it, reached or not
            let mut found_failed = false;
            while motions < model.max_steps && !reached && !hit {
                let (inputs, motion, bumped) = simulator.step(&mut robot, |x| table.motion(x));
                motions += 1;
                run.real_motions += 1;
                let motion_number = run.real_motions - 1;
                if run.fault_onset.is_none() && fault.is_some_and(|f| f.active(leg, motion_number))
                {
                    run.fault_onset = Some((leg, motion_number));
                }
                let failed = check.check(&mut map, &believed, inputs, &model);
                if failed != 0 {
                    found_failed = true;
                    let (earlier, at) = run.diagnosed.unwrap_or((0, run.real_motions));
                    run.diagnosed = Some((earlier | failed, at));
                    ga.disconnect(failed);
                    // the circuit on the robot is rewired at once, as every individual is
                    controller.disconnect_inputs(u32::from(failed));
                    table = Controller::from_pla(&controller)
                        .expect("on-line individuals are robot-sized");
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
            if !reached || found_failed {
                if !reached {
                    ga.failed_in_reality(&table, (leg % RESTARTS as u64) as usize);
                }
                observer.model_starts();
                let in_model = map
                    .with_motors(task, 0, motors.gains())
                    .with_max_steps(model_steps);
                let bodies = map.bodies();
                let (best, legs) = evolve_in_model(&mut ga, &in_model, &bodies, params, &mut run);
                observer.model_ends();
                if best != controller {
                    controller = best;
                    table = Controller::from_pla(&controller)
                        .expect("on-line individuals are robot-sized");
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
}

/// Where leg `leg` of an on-line run starts: the new positions in turn, the world's start
/// first.
fn leg_start<S: Simulator>(task: &Task<S>, leg: u64) -> Pose {
    task.leg_start((leg % RESTARTS as u64) as usize)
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
        let elite = scored[best_index(&scores)];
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
    let best = best_index(&scores);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Over several draws an individual scores their mean and keeps only the legs of its worst
    /// draw; over one draw, that draw itself.
    #[test]
    fn several_draws_give_the_mean_score_and_the_fewest_legs() {
        let draws = vec![vec![(10.0, 64), (3.0, 2)], vec![(6.0, 60), (5.0, 7)]];
        assert_eq!(in_every_draw(&draws), vec![(8.0, 60), (4.0, 2)]);
        assert_eq!(in_every_draw(&draws[..1]), draws[0]);
    }
}
