//! What defines an on-line run besides its worlds: how the robot learns ([`Mode`]) and the
//! parameters of the GA and the model it learns in ([`OnlineParams`]).

use serde::{Deserialize, Serialize};

use crate::learn::params::GaParams;
#[cfg(doc)]
use crate::sim::noisy::NoiseParams;
#[cfg(doc)]
use crate::sim::task::Task;

/// How the robot learns on-line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// Evolution in the learned model, between real legs.
    ModelBased,
    /// Every individual tried in the real world.
    ModelFree,
}

impl Mode {
    /// The mode's name in reports.
    pub fn as_str(self) -> &'static str {
        match self {
            Mode::ModelBased => "model-based",
            Mode::ModelFree => "model-free",
        }
    }
}

/// The parameters of an on-line run, plain data.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OnlineParams {
    /// The GA (its `generations` and `selection` are not used: the run goes on until it
    /// succeeds, with leg credit).
    pub ga: GaParams,
    /// Model-based: generations evolved in the model after each failed leg.
    pub generations_per_update: u32,
    /// The most real legs the run may drive.
    pub max_legs: u64,
    /// Side of the learned map's cells, m.
    pub cell: f64,
    /// Model-based: the training noise of the model, a level as `--train-noise` takes (0: the
    /// exact simulator on the learned map).
    pub model_noise: f64,
    /// Model-based: the share of MaxSteps a leg may take in the model and still count as
    /// completed (the real robot, slower and noisier than the model, keeps the margin).
    pub model_steps: f64,
    /// Model-based, with `model_noise`: the draws of the noise each controller is scored in,
    /// each generation; a leg counts only when completed in every draw, the score is their
    /// mean (one draw lets a fragile controller pass by luck).
    #[serde(default = "one_draw")]
    pub model_draws: u32,
    /// Model-based, with `model_noise`: the relative error of each IR ray's range in the
    /// model, drawn per leg ([`NoiseParams::ir_range_sd`]; 0: none).
    #[serde(default)]
    pub model_ir_noise: f64,
    /// Model-based: whether the model's tasks keep a memo of their legs
    /// ([`Task::with_leg_reuse`]; on by default): within a generation's draw of the noise (or,
    /// without noise, within an update), a leg whose controller chooses the motions of one
    /// driven before in every state that leg sensed is not simulated again. The results are
    /// the same bits either way, so it is no part of a run's definition and not written.
    #[serde(skip, default = "reuse_on")]
    pub leg_reuse: bool,
}

/// Leg reuse, on unless turned off (`--no-memo`).
fn reuse_on() -> bool {
    true
}

/// The draws of an [`OnlineParams`] that does not name them.
fn one_draw() -> u32 {
    1
}

impl Default for OnlineParams {
    fn default() -> Self {
        Self {
            ga: GaParams::default(),
            generations_per_update: 30,
            max_legs: 2_000,
            cell: 0.05,
            model_noise: 1.0,
            model_steps: 0.8,
            model_draws: 1,
            model_ir_noise: 0.1,
            leg_reuse: true,
        }
    }
}
