//! Integration tests of gatebot-render: the figures as SVG, PNG and recorded primitives, the
//! report, and the report in a real browser.

mod browser;
mod geometry;
mod online;
mod png_output;
mod report;
mod svg_output;

use gatebot_core::ehw::handcoded;
use gatebot_core::ehw::pla::{Pla, Row};
use gatebot_core::learn::evolve::{Evolution, GenerationStats};
use gatebot_core::learn::params::GaParams;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::robot::Motion;
use gatebot_core::sim::task::{Controller, Task, Trajectory};
use gatebot_core::sim::world::World;

/// The built-in worlds.
pub const WORLDS: [&str; 3] = ["convex", "concave", "complex"];

/// The task of a built-in world with the default model.
pub fn builtin(name: &str) -> Task {
    let model = ModelParams::default();
    let world = World::builtin(name, &model).unwrap();
    Task::new(world, model).unwrap()
}

/// The task of a world written as TOML.
pub fn task_from(text: &str) -> Task {
    let model = ModelParams::default();
    let world = World::from_toml(text, "tiny", &model).unwrap();
    Task::new(world, model).unwrap()
}

/// The hand-coded controller of the paper's Fig. 11.
pub fn handcoded() -> Controller {
    Controller::from_pla(&handcoded::pla()).unwrap()
}

/// A controller that always chooses `motion`.
pub fn constant(motion: Motion) -> Controller {
    let row = Row {
        direct: 0,
        inverse: 0,
        or: motion as u32,
    };
    Controller::from_pla(&Pla::from_rows(8, 3, vec![row]).unwrap()).unwrap()
}

/// One recorded episode.
pub fn episode(task: &Task, controller: &Controller) -> Trajectory {
    let mut t = Trajectory::default();
    task.run(controller, &mut t);
    t
}

/// The history of a short evolution on `convex`.
pub fn short_history(generations: u32) -> Vec<GenerationStats> {
    let ga = GaParams {
        generations,
        ..GaParams::default()
    };
    let evolution = Evolution::new(builtin("convex"), ga, 1).unwrap();
    evolution.run(|_| {}).history
}
