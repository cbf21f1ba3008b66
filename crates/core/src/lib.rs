//! # gatebot-core
//!
//! The pure core of gatebot, after Keymeulen, Iwata, Konaka, Suzuki, Kuniyoshi and Higuchi,
//! *Robot Learning using Gate-Level Evolvable Hardware* (EWLR-6, 1998): a mobile robot whose
//! reactive controller is a programmable logic array evolved by a genetic algorithm.
//!
//! The path of data: a world file becomes a [`world::World`]; with a [`params::ModelParams`]
//! it becomes a [`task::Task`]; a [`pla::Pla`] (the EHW's architecture bits) becomes a
//! [`task::Controller`] (its truth table) that the task scores by running an episode; the
//! [`evolve::Evolution`] breeds PLAs with the operators of [`ga`] until one reaches every target.
//!
//! The core does no file I/O, draws nothing and prints nothing; randomness is always passed in.
//!
//! ```
//! use gatebot_core::{params::ModelParams, task::{Controller, Task}, world::World};
//! use gatebot_core::handcoded;
//!
//! let model = ModelParams::default();
//! let world = World::builtin("convex", &model).unwrap().unwrap();
//! let task = Task::new(world, model).unwrap();
//! let controller = Controller::from_pla(&handcoded::pla()).unwrap();
//! let result = task.evaluate(&controller);
//! assert!(result.reaches <= 64);
//! ```

#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod error;
pub mod evolve;
pub mod export;
pub mod ga;
pub mod geom;
pub mod handcoded;
pub mod minimize;
pub mod params;
pub mod pla;
pub mod reproduce;
pub mod robot;
pub mod rules;
pub mod task;
pub mod world;
pub mod worldgen;

/// The version of gatebot, written into every output.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The version of the numeric model: raised with every change that changes results (the
/// simulator's arithmetic, the GA, the defaults, the built-in worlds). The golden test pins it
/// with its digest, and `docs/reproduction.md` names the version it was made with.
pub const MODEL_VERSION: u32 = 4;
