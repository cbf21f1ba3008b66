//! Episodes on the built-in `convex` world: determinism, what an observer sees, and the fitness
//! formula of SPEC §2.

use gatebot_core::ehw::handcoded;
use gatebot_core::ehw::pla::{Pla, Row};
use gatebot_core::ehw::states::StateSet;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::task::{
    Controller, Evaluation, Observer, Outcome, StepRecord, Task, Trajectory,
};
use gatebot_core::sim::world::{RESTARTS, World};

fn convex() -> Task {
    let model = ModelParams::default();
    let world = World::builtin("convex", &model).unwrap();
    Task::new(world, model).unwrap()
}

fn handcoded() -> Controller {
    Controller::from_pla(&handcoded::pla()).unwrap()
}

/// A controller that does motion `code` in every state.
fn constant(code: u32) -> Controller {
    let row = Row {
        direct: 0,
        inverse: 0,
        or: code,
    };
    Controller::from_pla(&Pla::from_rows(8, 3, vec![row]).unwrap()).unwrap()
}

/// The fitness of SPEC §2 computed from an evaluation's parts.
fn expected_fitness(task: &Task, e: &Evaluation) -> f64 {
    let max = task.model().max_steps as f64;
    let s = if e.outcome == Outcome::Hit {
        max
    } else {
        e.leg_steps as f64
    };
    e.reaches as f64 + 0.5 * (1.0 - e.distance / task.world().env_dim()) + 0.5 * (1.0 - s / max)
}

/// Runs `controller` with a [`Trajectory`] and checks what it saw against the evaluation.
fn observed(task: &Task, controller: &Controller) -> (Evaluation, Trajectory) {
    let mut t = Trajectory::default();
    let e = task.run(controller, &mut t);
    assert_eq!(t.evaluation, Some(e), "the observer saw the end");
    assert_eq!(t.start, task.world().start, "the observer saw the start");
    assert_eq!(t.steps.len() as u64, e.steps, "one step record per step");
    assert_eq!(
        t.reaches.len() as u32,
        e.reaches,
        "one reach event per reach"
    );
    (e, t)
}

/// The hand-coded controller replays deterministically: the same evaluation twice, with and
/// without an observer, and the same trajectory.
#[test]
fn handcoded_replays_deterministically() {
    let task = convex();
    let c = handcoded();
    let first = task.evaluate(&c);
    assert_eq!(task.evaluate(&c), first);
    let (e1, t1) = observed(&task, &c);
    let (e2, t2) = observed(&task, &c);
    assert_eq!(e1, first);
    assert_eq!(e2, first);
    assert_eq!(t1, t2);
    assert!(first.steps > 0);
}

/// The observer sees the legs in order: each step is tagged with the reaches before it, the
/// step after the k-th reach starts at new position k, and the last step ends the episode
/// where the evaluation says.
#[test]
fn observer_sees_legs_and_restarts() {
    let task = convex();
    let (e, t) = observed(&task, &handcoded());
    assert!(
        e.reaches >= 1,
        "the hand-coded controller reaches the first target in convex"
    );
    let mut leg = 0;
    for (k, step) in t.steps.iter().enumerate() {
        assert_eq!(step.leg, leg, "step {k}");
        if step.hit {
            assert_eq!(step.to, step.from, "step {k}: a hit does not move");
        }
        if t.reaches.contains(&k) {
            leg += 1;
            if let Some(next) = t.steps.get(k + 1) {
                assert_eq!(
                    next.from,
                    task.restarts()[leg as usize - 1],
                    "leg {leg} start"
                );
            }
        } else if let Some(next) = t.steps.get(k + 1) {
            assert_eq!(next.from, step.to, "step {k} continues from where it ended");
        }
    }
    let last = t.steps.last().unwrap();
    assert!((last.to.position().dist(task.world().target) - e.distance).abs() < 1e-12);
    if e.outcome == Outcome::Done {
        assert_eq!(e.reaches as usize, RESTARTS);
        assert_eq!(
            t.reaches.last(),
            Some(&(t.steps.len() - 1)),
            "the 64th reach ends it"
        );
    }
    let since_last_reach = t.steps.len() - t.reaches.last().map_or(0, |r| r + 1);
    if e.outcome != Outcome::Done {
        assert_eq!(e.leg_steps as usize, since_last_reach);
    }
}

/// On a hit the last step is the hit, and its `to` equals its `from`: the robot stays.
#[test]
fn hit_leaves_the_robot_where_it_was() {
    let task = convex();
    // the start faces +x near the upper-left corner: backward runs into the left wall
    let (e, t) = observed(&task, &constant(7));
    assert_eq!(e.outcome, Outcome::Hit);
    let last = t.steps.last().unwrap();
    assert!(last.hit);
    assert_eq!(last.to, last.from);
    assert!(
        t.steps[..t.steps.len() - 1]
            .iter()
            .all(|s| !s.hit && s.to != s.from)
    );
    assert!(
        (last.from.position().dist(task.world().target) - e.distance).abs() < 1e-12,
        "the distance is measured from the pose before the hit"
    );
}

/// Fitness = reaches + 0.5 (1 − D/EnvDim) + 0.5 (1 − s/400), with s = 400 on a hit, else the
/// steps of the last leg: for a hit, a stuck and the hand-coded episode.
#[test]
fn fitness_follows_the_formula() {
    let task = convex();
    assert_eq!(task.model().max_steps, 400);
    let cases = [
        ("backward", constant(7), Some(Outcome::Hit)),
        ("rotation", constant(3), Some(Outcome::Stuck)),
        ("handcoded", handcoded(), None),
    ];
    for (name, c, outcome) in cases {
        let e = task.evaluate(&c);
        if let Some(o) = outcome {
            assert_eq!(e.outcome, o, "{name}");
        }
        let want = expected_fitness(&task, &e);
        assert!(
            (e.fitness - want).abs() < 1e-12,
            "{name}: {} vs {want}",
            e.fitness
        );
        assert!(e.fitness >= e.reaches as f64 && e.fitness <= e.reaches as f64 + 1.0);
    }
    // a hit scores no step bonus at all; a stuck leg of 400 steps scores none either
    let hit = task.evaluate(&constant(7));
    let d = hit.distance / task.world().env_dim();
    assert!((hit.fitness - 0.5 * (1.0 - d)).abs() < 1e-12);
    let stuck = task.evaluate(&constant(3));
    assert_eq!((stuck.steps, stuck.leg_steps, stuck.reaches), (400, 400, 0));
}

/// Leg `k` driven on its own, as the first leg of a world whose start is that leg's start:
/// whether it reached, and its steps.
fn leg_alone(task: &Task, k: usize, c: &Controller) -> (bool, u64) {
    struct FirstLeg(u64);
    impl Observer for FirstLeg {
        fn step(&mut self, step: &StepRecord) {
            self.0 += u64::from(step.leg == 0);
        }
    }
    let mut world = task.world().clone();
    if k > 0 {
        world.start = task.restarts()[k - 1];
    }
    world.restarts = Some(task.restarts().to_vec());
    let alone = Task::new(world, *task.model()).unwrap();
    let mut first = FirstLeg(0);
    let e = alone.run(c, &mut first);
    (e.reaches > 0, first.0)
}

/// `assess` drives only the legs after the episode's first failure, because the episode's
/// legs are the same legs: driving each of the 64 on its own must count the same legs and the
/// same steps, and a done episode completes all 64.
#[test]
fn assess_counts_what_every_leg_driven_on_its_own_does() {
    let model = ModelParams::default();
    for name in ["convex", "concave", "complex"] {
        let world = World::builtin(name, &model).unwrap();
        let task = Task::new(world, model).unwrap();
        for c in [handcoded(), constant(0), constant(1)] {
            let a = task.assess(&c);
            assert_eq!(a.episode, task.evaluate(&c));
            let legs: Vec<(bool, u64)> = (0..RESTARTS).map(|k| leg_alone(&task, k, &c)).collect();
            let reached = legs.iter().filter(|l| l.0).count() as u32;
            assert_eq!(a.legs, reached, "{name}: legs reached");
            assert_eq!(
                a.steps,
                legs.iter().map(|l| l.1).sum::<u64>(),
                "{name}: steps"
            );
            assert!(a.legs >= a.episode.reaches);
            if a.episode.outcome == Outcome::Done {
                assert_eq!(a.legs, RESTARTS as u32);
            }
        }
    }
    let hand_concave = {
        let world = World::builtin("concave", &model).unwrap();
        let task = Task::new(world, model).unwrap();
        (
            task.evaluate(&handcoded()).reaches,
            task.assess(&handcoded()).legs,
        )
    };
    assert!(
        hand_concave.1 > hand_concave.0,
        "the hand-coded controller fails one leg of concave, not all after it: {hand_concave:?}"
    );
}

/// `leg_visits` drives the legs that `assess` counts: as many reach, and a done episode, which
/// drives the same 64 legs one after another, senses exactly the states the legs sensed.
#[test]
fn leg_visits_are_the_legs_assess_counts() {
    let model = ModelParams::default();
    for name in ["convex", "concave"] {
        let world = World::builtin(name, &model).unwrap();
        let task = Task::new(world, model).unwrap();
        for c in [handcoded(), constant(0), constant(3)] {
            let legs = task.leg_visits(&c);
            assert_eq!(legs.len(), RESTARTS);
            let reached = legs.iter().filter(|l| l.reached).count() as u32;
            assert_eq!(reached, task.assess(&c).legs, "{name}");
            let mut union = StateSet::default();
            for l in &legs {
                assert!(l.visited.count() > 0, "every leg senses at least once");
                union.add(&l.visited);
            }
            let mut episode = StateSet::default();
            if task.run(&c, &mut episode).outcome == Outcome::Done {
                assert_eq!(union, episode, "{name}");
            }
            assert!(
                episode.count_outside(&union) == 0,
                "the episode's legs are among them"
            );
        }
    }
    // the hand-coded controller completes convex, so the equality above was checked
    assert_eq!(convex().evaluate(&handcoded()).outcome, Outcome::Done);
}
