//! `gatebot minimize` as an experiment: a controller's fewest rows, and — with a world — how
//! much of the circuit the task really needs. The input states the controller never senses in
//! the world's episode are left free (don't-cares); the minimized controller must then drive
//! the same episode there, and without don't-cares compute the same function everywhere. Both
//! are checked, and the minimized controller file says which was done.

use serde_json::json;
use thiserror::Error;

use crate::ehw::minimize::{self, Function, MinimizeError, Minimized, Options};
use crate::ehw::pla::{ControllerError, ControllerFile, Pla};
use crate::ehw::states::StateSet;
use crate::sim::task::{Controller, Evaluation, Task};

/// Fields of the original file that describe a run the minimized controller may not repeat
/// when don't-cares were used.
const RUN_FIELDS: [&str; 5] = ["fitness", "reaches", "steps", "outcome", "leg_steps"];

/// Why a controller could not be minimized.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MinimizationError {
    /// The minimizer refuses the PLA.
    #[error(transparent)]
    Minimize(#[from] MinimizeError),
    /// A world was given, and the PLA is no robot's controller.
    #[error(transparent)]
    Controller(#[from] ControllerError),
    /// The minimized controller does not do what the original does (a bug, never the input).
    #[error("internal error: the minimized controller {0}")]
    Differs(String),
}

/// The states a controller never sensed in a world, left free.
#[derive(Debug, Clone, PartialEq)]
pub struct Unseen {
    /// The world's name.
    pub world: String,
    /// The states the controller sensed in its episode there.
    pub sensed: StateSet,
    /// That episode, which the minimized controller drives again.
    pub episode: Evaluation,
}

/// A controller minimized.
#[derive(Debug, Clone, PartialEq)]
pub struct Minimization {
    /// The minimizer's result.
    pub result: Minimized,
    /// With a world, the states left free there and the episode both controllers drive.
    pub unseen: Option<Unseen>,
}

impl Minimization {
    /// `pla` minimized exactly; with `world`, the states it never senses in the world's
    /// episode left free. Either way the result is checked against the original.
    pub fn of(pla: &Pla, world: Option<&Task>) -> Result<Self, MinimizationError> {
        let mut function = Function::from_pla(pla)?;
        let unseen = match world {
            None => None,
            Some(task) => {
                let controller = Controller::from_pla(pla)?;
                let mut sensed = StateSet::default();
                let episode = task.run(&controller, &mut sensed);
                function.set_dont_care_outside(&sensed);
                let world = task.world().name.clone();
                Some(Unseen {
                    world,
                    sensed,
                    episode,
                })
            }
        };
        let result = minimize::minimize(&function, &Options::default());
        match (&unseen, world) {
            (Some(u), Some(task)) => {
                let again = task.evaluate(&Controller::from_pla(&result.pla)?);
                if again != u.episode {
                    let why = format!("drives another path in {}", u.world);
                    return Err(MinimizationError::Differs(why));
                }
            }
            _ if result.pla.truth_table() != pla.truth_table() => {
                return Err(MinimizationError::Differs(
                    "computes another function".into(),
                ));
            }
            _ => {}
        }
        Ok(Self { result, unseen })
    }

    /// The minimized controller's file: `original`'s fields (but those of a run it may not
    /// repeat, when states were left free), where it came from (`from`) and how.
    pub fn file(&self, original: &ControllerFile, from: &str) -> ControllerFile {
        let mut extra = original.extra.clone();
        extra.remove("terms");
        extra.remove("description");
        if self.unseen.is_some() {
            for k in RUN_FIELDS {
                extra.remove(k);
            }
        }
        let dont_care = match &self.unseen {
            None => "none".to_string(),
            Some(u) => format!("unseen in {}", u.world),
        };
        extra.insert("minimized_from".into(), json!(from));
        extra.insert("dont_care".into(), json!(dont_care));
        extra.insert("rows_before".into(), json!(original.rows));
        extra.insert("exact".into(), json!(self.result.exact));
        extra.insert("gatebot_version".into(), json!(crate::VERSION));
        ControllerFile::new(&self.result.pla, extra)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ehw::handcoded;
    use crate::sim::params::ModelParams;
    use crate::sim::world::World;

    #[test]
    fn a_controller_minimizes_to_its_function_or_to_its_episode() {
        let pla = handcoded::pla();
        let (original, _) = ControllerFile::parse(handcoded::FILE).unwrap();
        let plain = Minimization::of(&pla, None).unwrap();
        assert_eq!(plain.result.pla.truth_table(), pla.truth_table());
        let file = plain.file(&original, "handcoded");
        assert_eq!(file.extra["dont_care"], "none");
        assert_eq!(file.extra["rows_before"], pla.rows());

        let model = ModelParams::default();
        let world = World::builtin("convex", &model).unwrap();
        let task = Task::new(world, model).unwrap();
        let free = Minimization::of(&pla, Some(&task)).unwrap();
        let unseen = free.unseen.as_ref().unwrap();
        assert!(unseen.sensed.count() < 256);
        assert!(free.result.pla.rows() <= plain.result.pla.rows());
        let file = free.file(&original, "handcoded");
        assert_eq!(file.extra["dont_care"], "unseen in convex");
        assert!(RUN_FIELDS.iter().all(|k| !file.extra.contains_key(*k)));
    }
}
