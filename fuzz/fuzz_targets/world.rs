//! World validation and one short episode: any text either is refused with a `FieldError` or
//! gives a world in which the hand-coded controller runs an episode without panicking.
#![no_main]

use gatebot_core::ehw::handcoded;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::task::{Controller, Task};
use gatebot_core::sim::world::World;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let model = ModelParams {
        max_steps: 50,
        ..ModelParams::default()
    };
    let Ok(world) = World::from_toml(text, "fuzz", &model) else {
        return;
    };
    let Ok(task) = Task::new(world, model) else {
        return;
    };
    let controller = Controller::from_pla(&handcoded::pla()).unwrap();
    let e = task.evaluate(&controller);
    assert!(e.reaches <= 64 && e.fitness.is_finite());
});
