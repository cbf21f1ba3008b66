//! Reality against what a physical robot must do: move as commanded in the open (the exact
//! model's arc, once the wheels are up to speed), stop at a wall without passing it at any
//! speed, read IR distances that fall with the distance to an obstacle, give the same leg from
//! the same seed, and drive whole episodes.

use super::*;
use gatebot_core::ehw::handcoded;
use gatebot_core::sim::geom::wrap_angle;
use gatebot_core::sim::robot::{Scene, Step};
use gatebot_core::sim::task::{Controller, Task};
use std::f64::consts::PI;

fn open() -> World {
    let text = r#"
arena = { width = 4.0, height = 4.0 }
start = { x = 1.0, y = 2.0, heading_deg = 0.0 }
target = { x = 3.5, y = 2.0 }
"#;
    World::from_toml(text, "open", &ModelParams::default()).unwrap()
}

fn reality(world: &World, level: f64, seed: u64) -> Reality {
    Reality::new(
        world,
        ModelParams::default(),
        RealityParams::default(),
        level,
        seed,
    )
}

/// Drives `motion` for `steps` control periods from `pose`: the poses after each, and whether
/// it hit.
fn drive(r: &Reality, pose: Pose, motion: Motion, steps: usize) -> (Vec<Pose>, bool) {
    let mut robot = r.place(pose);
    let mut poses = Vec::new();
    for _ in 0..steps {
        let (_, _, hit) = r.step(&mut robot, |_| motion);
        poses.push(r.pose(&robot));
        if hit {
            return (poses, true);
        }
    }
    (poses, false)
}

#[test]
fn without_noise_forward_moves_a_step_length_a_motion_once_up_to_speed() {
    let world = open();
    let r = reality(&world, 0.0, 1);
    let (poses, hit) = drive(&r, world.start, Motion::Forward, 12);
    assert!(!hit);
    let step = ModelParams::default().step_length;
    // from rest the wheels lag a little; then each motion moves one step length
    let last = poses[11].x - poses[10].x;
    assert!((last - step).abs() < 0.02 * step, "{last}");
    assert!(poses[0].x - world.start.x < step, "momentum builds up");
    assert!(
        poses
            .iter()
            .all(|p| (p.y - 2.0).abs() < 1e-6 && p.heading.abs() < 1e-6)
    );
}

#[test]
fn a_rotation_turns_in_place() {
    let world = open();
    let r = reality(&world, 0.0, 1);
    // five motions of 0.2 rad each in the exact model; the wheels' lag loses a little
    let (poses, hit) = drive(&r, world.start, Motion::RotationLeft, 5);
    assert!(!hit);
    let end = poses.last().unwrap();
    assert!((end.x - world.start.x).abs() < 1e-6 && (end.y - 2.0).abs() < 1e-6);
    assert!(end.heading > 0.8 && end.heading < 1.0, "{end:?}");
}

#[test]
fn without_noise_each_motion_up_to_speed_follows_the_exact_models_arc() {
    let world = open();
    let model = ModelParams::default();
    let r = reality(&world, 0.0, 1);
    let scene = Scene::new(world.edges(), world.target, &model);
    let centre = Pose::new(2.0, 2.0, 0.3);
    for motion in Motion::ALL {
        // eight periods from the centre: the wheels' lag has died out by the last
        let (poses, hit) = drive(&r, centre, motion, 8);
        assert!(!hit, "{motion:?}");
        let (before, after) = (poses[6], poses[7]);
        let Step::Moved(exact) = scene.advance(&Frame::new(before), motion) else {
            panic!("{motion:?} hit in the open");
        };
        let travel = |a: Pose, b: Pose| a.position().dist(b.position());
        let turn = |a: Pose, b: Pose| wrap_angle(b.heading - a.heading);
        let (real_travel, exact_travel) = (travel(before, after), travel(before, exact.pose));
        let (real_turn, exact_turn) = (turn(before, after), turn(before, exact.pose));
        assert!(
            (real_travel - exact_travel).abs() <= 0.01 * model.step_length,
            "{motion:?}: travel {real_travel} against {exact_travel}"
        );
        assert!(
            (real_turn - exact_turn).abs() <= 0.01 * exact_turn.abs().max(0.01),
            "{motion:?}: turn {real_turn} against {exact_turn}"
        );
        assert!(
            after.position().dist(exact.pose.position()) <= 0.02 * model.step_length,
            "{motion:?}: ends at {after:?}, the exact model at {:?}",
            exact.pose
        );
    }
}

#[test]
fn at_every_speed_a_robot_driven_into_a_wall_stops_there() {
    let world = open();
    let radius = ModelParams::default().robot_radius();
    // the default 0.2 m/s, then 1 and 3 m/s (a period of 15, 3 and 1 physics steps)
    for control_period in [0.25, 0.05, 0.0167] {
        let params = RealityParams {
            control_period,
            ..RealityParams::default()
        };
        let r = Reality::new(&world, ModelParams::default(), params, 0.0, 1);
        // what one physics step moves the robot at full speed
        let tick = r.nominal_speed() / params.physics_hz;
        for (motion, heading) in [(Motion::Forward, 0.0), (Motion::Backward, PI)] {
            let (poses, hit) = drive(&r, Pose::new(2.0, 2.0, heading), motion, 400);
            let end = poses.last().unwrap();
            let label = format!("{control_period} s, {motion:?}: {end:?}");
            assert!(hit, "{label}");
            // the bumpers stop it within a physics step of the wall, never through it
            assert!(end.x <= 4.0 - radius + tick, "{label}");
            assert!(end.x > 4.0 - radius - 0.005, "{label}");
        }
    }
}

#[test]
fn without_noise_an_ir_reading_falls_with_the_distance_and_switches_at_the_range() {
    let world = open();
    let model = ModelParams::default();
    let r = reality(&world, 0.0, 1);
    let radius = model.robot_radius();
    let mut last = f64::INFINITY;
    // facing the wall at x = 4: sensor 0 looks straight at it
    // gaps from 55.5 cm down to 1.5 cm, none within rounding of the 30 cm range
    for i in 0..55 {
        let gap = 0.555 - 0.01 * f64::from(i);
        let pose = Pose::new(4.0 - radius - gap, 2.0, 0.0);
        let mut robot = r.place(pose);
        let reading = r.ir_distance(&robot, &pose, 0);
        assert!((reading - gap).abs() < 1e-9, "{gap}: {reading}");
        assert!(reading < last, "{gap}: {reading} after {last}");
        last = reading;
        let bit = r.ir_bits(&mut robot, &pose) & 1 == 1;
        assert_eq!(bit, gap < model.sensor_range, "{gap}");
    }
}

#[test]
fn forward_into_a_wall_is_a_hit_and_the_robot_does_not_pass_it() {
    let world = open();
    let r = reality(&world, 1.0, 3);
    let (poses, hit) = drive(&r, world.start, Motion::Forward, 200);
    assert!(hit, "{:?}", poses.last());
    let end = poses.last().unwrap();
    let radius = ModelParams::default().robot_radius();
    assert!(end.x <= 4.0 - radius + 0.005, "{end:?}");
    assert!(end.x > 4.0 - radius - 0.05, "{end:?}");
}

#[test]
fn the_same_seed_gives_the_same_leg_and_another_seed_another() {
    let world = World::builtin("concave", &ModelParams::default()).unwrap();
    let controller = Controller::from_pla(&handcoded::pla()).unwrap();
    let run = |seed| {
        let r = reality(&world, 1.0, seed);
        let mut robot = r.place(world.start);
        (0..150)
            .map(|_| {
                let (inputs, motion, hit) = r.step(&mut robot, |x| controller.motion(x));
                (inputs, motion, hit, r.pose(&robot))
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(run(7), run(7));
    assert_ne!(run(7), run(8));
}

#[test]
fn the_task_runs_whole_episodes_in_reality() {
    let model = ModelParams::default();
    let world = World::builtin("convex", &model).unwrap();
    let controller = Controller::from_pla(&handcoded::pla()).unwrap();
    for level in [0.0, 1.0] {
        let r = reality(&world, level, 5);
        let task = Task::with_simulator(world.clone(), model, r).unwrap();
        let episode = task.evaluate(&controller);
        assert!(episode.steps > 0);
        // the hand-coded controller completes every leg of convex in the exact simulator;
        // in reality it must still reach targets
        assert!(episode.reaches >= 1, "noise {level}: {episode:?}");
    }
}

/// The encoders' errors change what they count and nothing else: the robot's poses, readings
/// and hits are the same bits with them and without; without them the counts are the wheels'
/// travel (in the open, up to speed, a step length a motion); with them a leg's dead
/// reckoning is a few per cent off, and a bump counts travel the body did not make.
#[test]
fn encoder_errors_change_the_counts_but_not_the_motion() {
    let world = open();
    let exact_counts = RealityParams {
        encoder_scale_sd: 0.0,
        encoder_noise_sd: 0.0,
        wheel_slip: 0.0,
        ..RealityParams::default()
    };
    let counting = |params: RealityParams| {
        let r = Reality::new(&world, ModelParams::default(), params, 1.0, 5);
        let mut robot = r.place(world.start);
        let mut trace = Vec::new();
        for _ in 0..60 {
            let (inputs, _, hit) = r.step(&mut robot, |_| Motion::Forward);
            trace.push((inputs, r.pose(&robot), hit, r.encoders(&robot).unwrap()));
        }
        trace
    };
    let (exact, erring) = (counting(exact_counts), counting(RealityParams::default()));
    let motion = |t: &[(u8, Pose, bool, (f64, f64))]| -> Vec<(u8, Pose, bool)> {
        t.iter().map(|s| (s.0, s.1, s.2)).collect()
    };
    assert_eq!(motion(&exact), motion(&erring));
    let sums = |t: &[(u8, Pose, bool, (f64, f64))]| {
        t.iter()
            .fold((0.0, 0.0), |(l, r), s| (l + s.3.0, r + s.3.1))
    };
    let ((el, er), (rl, rr)) = (sums(&exact), sums(&erring));
    assert!((el - er).abs() < 0.05 * el, "{el} {er}");
    assert!(((rl - el) / el).abs() < 0.1 && rl != el, "{rl} {el}");
    assert!(
        (rl - rr).abs() > 1e-6,
        "the wheels' scales differ: {rl} {rr}"
    );
    // a bump into the wall ahead: the counts go on though the body stops
    let wall = Pose::new(3.7, 2.0, 0.0);
    let slipping = RealityParams {
        wheel_slip: 1.0,
        ..exact_counts
    };
    let bumped = |params: RealityParams| {
        let r = Reality::new(&world, ModelParams::default(), params, 1.0, 1);
        let mut robot = r.place(wall);
        loop {
            let (_, _, hit) = r.step(&mut robot, |_| Motion::Forward);
            if hit {
                return r.encoders(&robot).unwrap();
            }
        }
    };
    let (still, slipped) = (bumped(exact_counts), bumped(slipping));
    assert!(
        slipped.0 > still.0 && slipped.1 > still.1,
        "{still:?} {slipped:?}"
    );
}
