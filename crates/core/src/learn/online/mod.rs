//! On-line evolution (the paper's outlook, §7.2 and its Conclusion: evolution "in an internal
//! model of the environment learned during the robot's interaction with the environment"): the
//! robot acts in the real world, a [`WorldModel`] it never reads but through its sensors, on
//! the off-line task — leg after leg from the 64 new positions in turn — until it completes 64
//! legs in a row.
//!
//! - **Model-based** ([`Mode::ModelBased`]): as it moves, the robot builds a [`LearnedMap`]
//!   from its readings at the pose its odometry gives (the exact arc its wheel encoders
//!   measured, or else of the motion it commanded, from the known pose it was placed at; it
//!   drifts from the real pose), and checks its sensors against the map ([`SensorCheck`]).
//!   After each leg it fails, the GA evolves in the exact simulator on the learned map, and
//!   the best controller is downloaded. A sensor found failed is left out of the map and
//!   disconnected from every controller's AND array; a motor found weak ([`MotorCheck`])
//!   makes the model's robot drive with the wheels' gains measured.
//! - **Model-free** ([`Mode::ModelFree`]): every individual of the GA is tried on the real
//!   robot, its 64 legs each from its new position; the baseline.
//!
//! Both score with leg credit (the off-line default). Each real leg is its own draw of the
//! real world, keyed by the seed and the leg (model-based) or the individual (model-free), so
//! a run is the same bits on any thread count.
//!
//! The folder, a concept a file: [`params`] (what defines a run), [`runner`] ([`Online`], the
//! run to make, and its observer), `model_based` and `model_free` (the two ways to learn),
//! `ga` (the on-line GA on the crate's own operators), [`map`] (the learned map, itself a
//! world model), [`diagnosis`] (the sensor and motor checks) and [`record`] (what a run did,
//! and its file).

#[cfg(doc)]
use crate::sim::world_model::WorldModel;

pub mod diagnosis;
mod ga;
pub mod map;
mod model_based;
mod model_free;
pub mod params;
pub mod record;
pub mod runner;

pub use diagnosis::{MotorCheck, SensorCheck};
pub use map::{Agreement, LearnedMap};
pub use params::{Mode, OnlineParams};
pub use record::{Download, MapRecord, OnlineRun, RealStep, Record, Trial};
pub use runner::{Online, OnlineObserver};
