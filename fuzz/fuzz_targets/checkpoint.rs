//! Checkpoints: any JSON state is refused with a `FieldError` or resumes to a state that
//! continues for a generation without panicking.
#![no_main]

use gatebot_core::learn::evolve::{Checkpoint, Evolution};
use gatebot_core::learn::params::GaParams;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::task::Task;
use gatebot_core::sim::world::World;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(checkpoint) = serde_json::from_slice::<Checkpoint>(data) else {
        return;
    };
    let model = ModelParams {
        max_steps: 30,
        ..ModelParams::default()
    };
    let world = World::builtin("convex", &model).unwrap();
    let ga = GaParams {
        population: 4,
        tournament: 2,
        generations: 5,
        ..GaParams::default()
    };
    let evolution = Evolution::new(Task::new(world, model).unwrap(), ga, checkpoint.seed).unwrap();
    if let Ok(state) = evolution.resume(&checkpoint) {
        if !evolution.is_finished(&state) {
            let _ = evolution.next(&state);
        }
    }
});
