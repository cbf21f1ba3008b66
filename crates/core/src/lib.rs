//! # gatebot-core
//!
//! The pure core of gatebot, after Keymeulen, Iwata, Konaka, Suzuki, Kuniyoshi and Higuchi,
//! *Robot Learning using Gate-Level Evolvable Hardware* (EWLR-6, 1998): a mobile robot whose
//! reactive controller is a programmable logic array evolved by a genetic algorithm.
//!
//! It is grouped by the paper's concepts, each folder using only those before it:
//!
//! | module | the paper's | holds |
//! |---|---|---|
//! | [`ehw`] | evolvable hardware (§5) | the PLA and its architecture bits, hardware export, the fabric and the iCE40 project, exact minimization, the hand-coded controller, sets of input states |
//! | [`sim`] | the robot and its world (§2, §7) | geometry, the robot's sensors and motions, worlds and their rules, the world generator, the task and its episode, the model parameters, the `Simulator` and `WorldModel` seams, training noise, faults, hardware in the loop |
//! | [`learn`] | learning (§4, §6) | the genetic operators, the evolution loop and its checkpoints, level replay, the GA's parameters and the run configuration, the definition of a run, on-line learning |
//! | [`experiments`] | the experiments (§7) | a reproduction's plan, jobs, experiments and seeds' runs, random search, replays in unseen worlds, transfer to reality, the on-line section, sweeps, statistics; a controller assessed in a world, and minimized |
//!
//! [`error`] (the one error of a field) and [`rng`] (the one random generator) sit beside them
//! and use none of them.
//!
//! The path of data: a world file becomes a [`sim::world::World`]; with a
//! [`sim::params::ModelParams`] it becomes a [`sim::task::Task`]; a [`ehw::pla::Pla`] (the
//! EHW's architecture bits) becomes a [`sim::task::Controller`] (its truth table) that the task
//! scores by running an episode; the [`learn::evolve::Evolution`] breeds PLAs with the operators
//! of [`learn::ga`] until one reaches every target.
//!
//! The core does no file I/O, draws nothing and prints nothing; randomness is always passed in.
//!
//! The [`prelude`] brings the types a library user starts from:
//!
//! ```
//! use gatebot_core::prelude::*;
//!
//! let model = ModelParams::default();
//! let world = World::builtin("convex", &model).unwrap();
//! let task = Task::new(world, model).unwrap();
//! let result = task.evaluate(&Controller::from_pla(&handcoded::pla()).unwrap());
//! println!("{} of 64 targets, {}", result.reaches, result.outcome.as_str());
//! # assert!(result.reaches <= 64);
//! ```

#![warn(missing_docs)]
#![deny(unsafe_code)]

pub mod ehw;
pub mod error;
pub mod experiments;
pub mod learn;
pub mod rng;
pub mod sim;

/// The dozen types a library user needs, for `use gatebot_core::prelude::*`: the circuit
/// ([`Pla`](prelude::Pla), the [`handcoded`](prelude::handcoded) table), the world and its
/// task, the world models, the GA and its run, and on-line learning.
pub mod prelude {
    pub use crate::ehw::handcoded;
    pub use crate::ehw::pla::Pla;
    pub use crate::error::FieldError;
    pub use crate::learn::evolve::{Evolution, State};
    pub use crate::learn::online::{Mode, Online, OnlineParams, OnlineRun};
    pub use crate::learn::params::{GaParams, RunConfig};
    pub use crate::sim::noisy::NoiseParams;
    pub use crate::sim::params::ModelParams;
    pub use crate::sim::task::{Controller, Evaluation, Task};
    pub use crate::sim::world::World;
    pub use crate::sim::world_model::{Exact, WorldModel};
}

/// The version of gatebot, written into every output.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The version of the numeric model: raised with every change that changes results (the
/// simulator's arithmetic, the GA, the defaults, the built-in worlds). The golden test pins it
/// with its digest, and `docs/reproduction.md` names the version it was made with. Version 5:
/// training in generated worlds draws from the mixture of five families
/// ([`sim::worldgen::Recipe::mixture`]) for 1000 generations.
pub const MODEL_VERSION: u32 = 5;
