//! Criterion benchmarks of the three costs of evolution: the PLA's truth table (once per
//! individual), one robot step (sense, look up, move with collision) and one GA generation.
//! `cargo bench`; `gatebot bench` measures the same on a paper-scale run.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use gatebot_core::ehw::handcoded;
use gatebot_core::ehw::pla::Pla;
use gatebot_core::learn::evolve::Evolution;
use gatebot_core::learn::ga;
use gatebot_core::learn::params::GaParams;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::robot::Frame;
use gatebot_core::sim::task::{Controller, Task};
use gatebot_core::sim::world::World;

fn convex() -> Task {
    let model = ModelParams::default();
    let world = World::builtin("convex", &model).expect("convex is valid");
    Task::new(world, model).expect("convex is valid")
}

/// Random 50-row PLAs as the GA initialises them.
fn random_plas() -> Vec<Pla> {
    let ga = GaParams::default();
    (0..64)
        .map(|i| ga::sample(7, i, &ga).expect("the default GaParams are valid"))
        .collect()
}

fn truth_table(c: &mut Criterion) {
    let plas = random_plas();
    let mut i = 0;
    c.bench_function("motion_table/50 rows", |b| {
        b.iter(|| {
            i = (i + 1) % plas.len();
            black_box(&plas[i]).motion_table()
        })
    });
    c.bench_function("truth_table/50 rows", |b| {
        b.iter(|| {
            i = (i + 1) % plas.len();
            black_box(&plas[i]).truth_table()
        })
    });
}

fn robot_step(c: &mut Criterion) {
    let task = convex();
    let controller = Controller::from_pla(&handcoded::pla()).expect("robot-sized");
    let scene = task.scene();
    // the poses the hand-coded controller passes through in convex, replayed step by step
    let mut trajectory = gatebot_core::sim::task::Trajectory::default();
    task.run(&controller, &mut trajectory);
    let frames: Vec<Frame> = trajectory
        .steps
        .iter()
        .map(|s| Frame::new(s.from))
        .collect();
    let mut i = 0;
    c.bench_function("robot step/convex", |b| {
        b.iter(|| {
            i = (i + 1) % frames.len();
            scene.step(black_box(&frames[i]), |x| controller.motion(x))
        })
    });
    c.bench_function("episode/convex hand-coded", |b| {
        b.iter(|| task.evaluate(black_box(&controller)))
    });
}

fn generation(c: &mut Criterion) {
    let evolution = Evolution::new(convex(), GaParams::default(), 1).expect("valid parameters");
    let state = evolution.initial();
    c.bench_function("generation/convex, population 20", |b| {
        b.iter(|| evolution.next(black_box(&state)))
    });
}

criterion_group!(benches, truth_table, robot_step, generation);
criterion_main!(benches);
