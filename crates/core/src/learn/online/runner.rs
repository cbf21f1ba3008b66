//! An on-line run to make ([`Online`]): the task, the real world it is learned in (a
//! [`WorldModel`], each real leg or trial its own draw), the parameters, the seed, the
//! controller it starts from and the fault; [`Online::run`] runs it model-based or model-free
//! and reports its progress to an [`OnlineObserver`].

use crate::ehw::pla::Pla;
use crate::learn::online::params::{Mode, OnlineParams};
use crate::learn::online::record::OnlineRun;
use crate::rng;
use crate::sim::fault::Fault;
use crate::sim::task::Task;
use crate::sim::world_model::WorldModel;

/// An on-line run of a task's robot in a model of the real world.
///
/// # Example
///
/// ```
/// use gatebot_core::learn::online::{Mode, Online, OnlineParams};
/// use gatebot_core::sim::params::ModelParams;
/// use gatebot_core::sim::task::Task;
/// use gatebot_core::sim::world::World;
/// use gatebot_core::sim::world_model::Exact;
///
/// let model = ModelParams::default();
/// let task = Task::new(World::builtin("convex", &model).unwrap(), model).unwrap();
/// let params = OnlineParams { max_legs: 64, ..OnlineParams::default() };
/// let start = Some(gatebot_core::ehw::handcoded::pla());
/// // the exact simulator stands in for reality; the hand-coded table completes every leg
/// let online = Online::new(&task, &Exact, params, 1).starting_from(start);
/// assert!(online.run(Mode::ModelFree, &mut ()).succeeded());
/// ```
#[derive(Debug, Clone)]
pub struct Online<'a, M> {
    pub(super) task: &'a Task,
    pub(super) real: &'a M,
    pub(super) params: OnlineParams,
    pub(super) seed: u64,
    pub(super) start: Option<Pla>,
    pub(super) fault: Option<Fault>,
}

impl<'a, M: WorldModel> Online<'a, M> {
    /// The run of `task`'s robot in `real` with `params`, keyed by `seed`: from a random
    /// controller drawn from `seed`, with no fault.
    pub fn new(task: &'a Task, real: &'a M, params: OnlineParams, seed: u64) -> Self {
        Self {
            task,
            real,
            params,
            seed,
            start: None,
            fault: None,
        }
    }

    /// The same run from `start` (`None`: a random controller).
    pub fn starting_from(self, start: Option<Pla>) -> Self {
        Self { start, ..self }
    }

    /// The same run with `fault` (`None`: none).
    pub fn with_fault(self, fault: Option<Fault>) -> Self {
        Self { fault, ..self }
    }

    /// Runs it as `mode` learns, reporting to `observer`; the same bits on any thread count.
    pub fn run(&self, mode: Mode, observer: &mut dyn OnlineObserver) -> OnlineRun {
        match mode {
            Mode::ModelBased => self.model_based(observer),
            Mode::ModelFree => self.model_free(observer),
        }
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

/// The key of a real leg or trial: the seed and the two numbers that name it, mixed.
pub(super) fn key_of(seed: u64, a: u64, b: u64) -> u64 {
    rng::mix(seed ^ 0x6a09_e667_f3bc_c908, &[a, b], rng::GOLDEN, 31)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::online::params::OnlineParams;
    use crate::learn::online::record::Record;
    use crate::sim::fault::Fault;
    use crate::sim::params::ModelParams;
    use crate::sim::task::Controller;
    use crate::sim::world::World;
    use crate::sim::world_model::Exact;

    fn task(name: &str) -> Task {
        let model = ModelParams::default();
        Task::new(World::builtin(name, &model).unwrap(), model).unwrap()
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
                Online::new(&task, &Exact, params(10), 3)
                    .with_fault(fault)
                    .run(Mode::ModelBased, &mut ())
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
                Online::new(&task, &Exact, params(3 * 64), 3).run(Mode::ModelFree, &mut ())
            })
        };
        // never more real legs than the most: 3 of the generation's 20 individuals tried
        let one = free(1);
        assert_eq!(one.trials.len(), 3);
        assert_eq!(one.trials.iter().map(|t| t.legs).sum::<u32>(), 3 * 64);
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
                    Online::new(&task, &Exact, params, 5)
                        .with_fault(fault)
                        .run(Mode::ModelBased, &mut ())
                })
            };
            let without = run(1, false);
            assert!(without.model_evaluations > 0);
            assert_eq!(run(1, true), without);
            assert_eq!(run(2, true), without);
        }
    }

    /// The hand-coded controller completes every leg of `convex` in the exact simulator: on-line
    /// from it, model-free or model-based, the first 64 legs are the success.
    #[test]
    fn a_controller_that_works_succeeds_at_once() {
        let task = task("convex");
        let start = Some(crate::ehw::handcoded::pla());
        let free = Online::new(&task, &Exact, params(640), 1)
            .starting_from(start.clone())
            .run(Mode::ModelFree, &mut ());
        assert!(free.succeeded());
        assert_eq!(free.legs_to_first_success, Some(64));
        let based = Online::new(&task, &Exact, params(640), 1)
            .starting_from(start)
            .run(Mode::ModelBased, &mut ());
        assert!(based.succeeded());
        assert_eq!(based.legs_to_first_success, Some(64));
        assert_eq!(based.trials.len(), 64);
        assert_eq!(based.model_evaluations, 0);
        assert_eq!(
            based.real_motions_to_first_success,
            Some(based.real_motions)
        );
        assert_eq!(based.controller(), &crate::ehw::handcoded::pla());
        // the exact simulator's odometry is the motions commanded, exactly what happened
        let drift = based.odometry_drift().expect("model-based: a drift");
        assert!(drift.max < 1e-9 && drift.median <= drift.max, "{drift:?}");
        assert_eq!(free.odometry_drift(), None);
    }

    /// A fault from the start that a controller does not feel (the back sensor, which the
    /// hand-coded table never reads): model-free from that table adapts at once, its first
    /// trial the 64 legs of the recovery, none lost; the time to adapt leaves them out.
    #[test]
    fn adapting_is_counted_from_the_onset_to_the_demonstration() {
        let task = task("convex");
        let start = Some(crate::ehw::handcoded::pla());
        let fault = Fault::parse("blind:B@leg=0").ok();
        let free = Online::new(&task, &Exact, params(640), 1)
            .starting_from(start)
            .with_fault(fault)
            .run(Mode::ModelFree, &mut ());
        assert!(free.succeeded());
        assert_eq!(free.trials.len(), 1);
        assert_eq!(free.real_motions_to_adapt, Some(0));
        assert_eq!(free.real_motions_to_recover, Some(free.trials[0].motions));
        assert_eq!(free.legs_lost_after_onset(), Some(0));
        let record = free.record(0);
        assert_eq!(record.real_motions_to_adapt, Some(0));
        assert_eq!(record.legs_lost_after_onset, Some(0));
    }

    /// A sensor found failed in a leg the robot completed starts an update in the model at
    /// once: the back sensor stuck at 1 from leg 0, which the hand-coded table never reads, so
    /// every leg of `convex` is still reached. Before, only a failed leg started one, and this
    /// run evolved nothing.
    #[test]
    fn a_sensor_found_failed_starts_an_update() {
        let task = task("convex");
        let start = Some(crate::ehw::handcoded::pla());
        let fault = Fault::parse("stuck1:B@leg=0").ok();
        let mut small = params(640);
        small.ga.population = 6;
        let run = Online::new(&task, &Exact, small, 1)
            .starting_from(start)
            .with_fault(fault)
            .run(Mode::ModelBased, &mut ());
        assert!(
            run.trials.iter().all(|t| t.reached == 1),
            "every leg reached"
        );
        let (found, _) = run.diagnosed.expect("the stuck back sensor found");
        assert_eq!(found, 1 << 5, "only B found: {found:06b}");
        assert!(run.model_evaluations > 0, "an update after the diagnosis");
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
        let run = Online::new(&task, &Exact, small, 2)
            .with_fault(fault)
            .run(Mode::ModelBased, &mut ());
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
