//! The definition of a run: where it trains (the paper's one world, listed worlds or generated
//! ones), its seed and its configuration ([`RunSpec`]), plain data stored in a checkpoint so
//! that a run resumes from it alone ([`CheckpointFile`]); the [`Evolution`] it defines
//! ([`RunSpec::evolution`]); and the controller a run keeps at its end ([`kept`]).
//!
//! A world is kept as the TOML text the user gave ([`WorldSource`]), not as the parsed world:
//! reading it from a file is the caller's.

use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use thiserror::Error;

use crate::ehw::pla::ControllerFile;
use crate::error::FieldError;
use crate::learn::evolve::{Checkpoint, Draws, Evolution, State, VALIDATION_WORLDS};
use crate::learn::params::RunConfig;
use crate::sim::noisy::NoiseParams;
use crate::sim::params::ModelParams;
use crate::sim::task::Task;
use crate::sim::world::{self, RESTARTS, World};
use crate::sim::worldgen::{self, Recipe};

/// Longest name of a run in listed worlds that joins their names; longer, it is `worldsN`.
const MAX_JOINED_NAME: usize = 48;

/// Where a world came from, and its TOML text.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldSource {
    /// `convex` for a built-in world, else the path as given.
    pub spec: String,
    /// The TOML text.
    pub text: String,
    /// The name used when the file has none.
    pub default_name: String,
}

impl WorldSource {
    /// The built-in world `name` (a test or held-out world included), if there is one.
    pub fn builtin(name: &str) -> Option<Self> {
        world::builtin(name).map(|text| Self {
            spec: name.to_string(),
            text: text.to_string(),
            default_name: name.to_string(),
        })
    }

    /// The validated world.
    pub fn world(&self, model: &ModelParams) -> Result<World, FieldError> {
        World::from_toml(&self.text, &self.default_name, model)
    }

    /// The task in the validated world (its 64 new positions made).
    pub fn task(&self, model: ModelParams) -> Result<Task, FieldError> {
        Task::new(self.world(&model)?, model)
    }
}

/// Everything that defines a run; stored in the checkpoint so that a resumed run needs nothing
/// else. Its JSON is part of the checkpoint format.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// The one world of the paper's evolution; none when `training` says where.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub world: Option<WorldSource>,
    /// Training in many worlds (beyond the paper), instead of `world`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub training: Option<Training>,
    /// The seed of the GA.
    pub seed: u64,
    /// The robot and task, the GA and the training in generated worlds.
    pub config: RunConfig,
}

/// Where a run trains beyond one world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Training {
    /// The given worlds, all at once (`--worlds A,B,C`).
    Worlds(Vec<WorldSource>),
    /// Worlds drawn by the generator with this recipe (`--worlds generated`).
    Generated(Recipe),
}

/// Why a [`RunSpec`] defines no evolution: one line, the input at fault first.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RunError {
    /// A world that does not load.
    #[error("{spec}: {error}")]
    World {
        /// The world's spec ([`WorldSource::spec`]).
        spec: String,
        /// What is wrong with it.
        error: FieldError,
    },
    /// Parameters the evolution refuses.
    #[error("{input}: {error}")]
    Params {
        /// Where the run trains ([`RunSpec::source`]).
        input: String,
        /// The parameter and what is wrong with it.
        error: FieldError,
    },
    /// A run with neither a world nor training.
    #[error("run: names no world")]
    NoWorld,
}

impl RunSpec {
    /// The evolution the run defines: in one world (the paper), in the listed worlds, or in
    /// generated ones.
    pub fn evolution(&self) -> Result<Evolution, RunError> {
        let (model, ga, seed) = (self.config.model, self.config.ga, self.seed);
        let evolution = match (&self.world, &self.training) {
            (Some(world), None) => Evolution::new(task_in(world, model)?, ga, seed),
            (_, Some(Training::Worlds(list))) => {
                let tasks = list
                    .iter()
                    .map(|w| task_in(w, model))
                    .collect::<Result<Vec<_>, _>>()?;
                Evolution::in_worlds(tasks, ga, seed)
            }
            (_, Some(Training::Generated(recipe))) => {
                let draws = Draws {
                    recipe: recipe.clone(),
                    count: self.config.train.worlds,
                    every: self.config.train.redraw_every,
                    replay: self.config.train.replay,
                };
                Evolution::in_drawn_worlds(draws, model, ga, seed)
            }
            (None, None) => return Err(RunError::NoWorld),
        };
        let noise = self.config.train.noise;
        evolution
            .map(|e| {
                if noise > 0.0 {
                    e.with_noise(NoiseParams::at_level(noise))
                } else {
                    e
                }
            })
            .map_err(|error| RunError::Params {
                input: self.source(),
                error,
            })
    }

    /// The run's name in its default directory: the world's, `generated`, or the listed
    /// worlds' names joined by `+` (`worldsN` for N worlds, when that is longer than 48
    /// characters). `evolution` is the run's ([`RunSpec::evolution`]).
    pub fn name(&self, evolution: &Evolution) -> String {
        match &self.training {
            None => evolution.task().world().name.clone(),
            Some(Training::Generated(_)) => "generated".into(),
            Some(Training::Worlds(_)) => {
                let names: Vec<String> = evolution
                    .worlds_of_draw(0)
                    .iter()
                    .map(|t| t.world().name.clone())
                    .collect();
                let joined = names.join("+");
                if joined.len() <= MAX_JOINED_NAME {
                    joined
                } else {
                    format!("worlds{}", names.len())
                }
            }
        }
    }

    /// What names the run's worlds in its errors: the world's spec, `--worlds generated` or
    /// `--worlds`.
    pub fn source(&self) -> String {
        match (&self.world, &self.training) {
            (Some(w), _) => w.spec.clone(),
            (None, Some(Training::Generated(_))) => "--worlds generated".into(),
            (None, _) => "--worlds".into(),
        }
    }
}

/// The task in `world`, its error naming the world.
fn task_in(world: &WorldSource, model: ModelParams) -> Result<Task, RunError> {
    world.task(model).map_err(|error| RunError::World {
        spec: world.spec.clone(),
        error,
    })
}

/// A run's checkpoint file: its format, what defines the run and the state it stopped at.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckpointFile {
    /// [`CheckpointFile::FORMAT`].
    pub format: String,
    /// The version of the format ([`CheckpointFile::VERSION`]).
    pub version: u32,
    /// The version of gatebot that wrote it.
    pub gatebot_version: String,
    /// The model version that made the state; `None` only in files that lack it.
    #[serde(default)]
    pub model_version: Option<u32>,
    /// What defines the run.
    pub run: RunSpec,
    /// The state the run stopped at.
    pub state: Checkpoint,
}

impl CheckpointFile {
    /// The format's name.
    pub const FORMAT: &'static str = "gatebot-checkpoint";
    /// The format's version: 2 added `model_version`.
    pub const VERSION: u32 = 2;

    /// The checkpoint of `run` at `state`, by this gatebot and model.
    pub fn new(run: RunSpec, state: Checkpoint) -> Self {
        Self {
            format: Self::FORMAT.into(),
            version: Self::VERSION,
            gatebot_version: crate::VERSION.into(),
            model_version: Some(crate::MODEL_VERSION),
            run,
            state,
        }
    }

    /// Checks that this gatebot can resume from it: the format and its version, the model
    /// that made the state, and the run's configuration. (The state itself is checked by
    /// [`Evolution::resume`].)
    pub fn check(&self) -> Result<(), FieldError> {
        if self.format != Self::FORMAT || self.version != Self::VERSION {
            return Err(FieldError::new(
                "format",
                format!("expected {} version {}", Self::FORMAT, Self::VERSION),
            ));
        }
        // A state scored by another model would go on under this one's worlds and GA: the
        // run's history would mix two models.
        let model = crate::MODEL_VERSION;
        if self.model_version != Some(model) {
            let found = self
                .model_version
                .map_or("missing".into(), |v| v.to_string());
            return Err(FieldError::new(
                "model_version",
                format!("{found}, but this gatebot is model version {model}; start a new run"),
            ));
        }
        self.run.config.validate()
    }
}

/// The state whose best a run keeps: in generated worlds the champion
/// ([`Evolution::champion`], chosen by the validation worlds among the best of every draw),
/// scored in those worlds; in other runs `state` as it is.
pub fn kept(evolution: &Evolution, mut state: State) -> State {
    if let Some(champion) = evolution.champion(&state) {
        state.champion = Some(champion.clone());
        state.best = champion;
        state.sample = evolution.validation();
    }
    state
}

/// The checkpoint file in a run directory.
pub const CHECKPOINT: &str = "checkpoint.json";
/// The folder of a run directory that holds the generated worlds it trains in.
pub const GENERATED_DIR: &str = "worlds";

impl RunSpec {
    /// Whether the run trains in generated worlds.
    pub fn is_generated(&self) -> bool {
        matches!(self.training, Some(Training::Generated(_)))
    }

    /// `best.json`: the best controller of `state`, with what it did and where, for the run
    /// named `name`.
    pub fn best_file(&self, name: &str, state: &State) -> ControllerFile {
        let (pla, scored, generation) = &state.best;
        let eval = &scored.episode;
        let extra = json!({
            "world": name,
            "worlds": state.sample.len(),
            "seed": self.seed,
            "generation": generation,
            "fitness": eval.fitness,
            "reaches": eval.reaches,
            "steps": eval.steps,
            "outcome": eval.outcome.as_str(),
            "legs": scored.legs,
            "gatebot_version": crate::VERSION,
        });
        let Value::Object(extra) = extra else {
            unreachable!("json! of an object")
        };
        ControllerFile::new(pla, extra)
    }

    /// `run.json`: the configuration and the summary of the run named `name` at `state`, which
    /// writes `files`; `generated` are the world files it trained in, in a generated run.
    pub fn run_json(
        &self,
        name: &str,
        evolution: &Evolution,
        state: &State,
        files: &[&str],
        generated: &[String],
    ) -> Value {
        let (_, scored, best_generation) = &state.best;
        let eval = &scored.episode;
        let last = state.history.last();
        let targets = RESTARTS * state.sample.len();
        let mut summary = json!({
            "format": "gatebot-run",
            "gatebot_version": crate::VERSION,
            "world": name,
            "world_source": self.world.as_ref().map(|w| &w.spec),
            "seed": self.seed,
            "config": self.config,
            "summary": {
                "solved": eval.reaches as usize == targets,
                "generations": state.generation + 1,
                "best_generation": best_generation,
                "reaches": eval.reaches,
                "steps": eval.steps,
                "outcome": eval.outcome.as_str(),
                "fitness": eval.fitness,
                "legs": scored.legs,
                "score": scored.score,
                "evaluations": last.map(|g| g.evaluations),
                "robot_steps": last.map(|g| g.robot_steps),
            },
            "files": files,
        });
        if self.training.is_some() {
            // many worlds: reaches, legs, fitness and score are summed over the worlds the best
            // is scored in (the listed ones; for generated worlds, the validation worlds)
            summary["training"] = self.training_json(evolution, state, generated);
            summary["summary"]["worlds"] = json!(state.sample.len());
            summary["summary"]["targets"] = json!(targets);
            let scored_in: Vec<&String> = state.sample.iter().map(|t| &t.world().name).collect();
            summary["summary"]["scored_in"] = json!(scored_in);
        }
        summary
    }

    /// What `run.json` says of the training worlds, beyond one world.
    fn training_json(&self, evolution: &Evolution, state: &State, generated: &[String]) -> Value {
        match &self.training {
            None => Value::Null,
            Some(Training::Worlds(list)) => json!({
                "kind": "worlds",
                "worlds": list.iter().map(|w| &w.spec).collect::<Vec<_>>(),
            }),
            Some(Training::Generated(recipe)) => json!({
                "kind": "generated",
                "recipe": recipe,
                "worlds_per_draw": self.config.train.worlds,
                "redraw_every": self.config.train.redraw_every,
                "draws": evolution.draw_of(state.generation) + 1,
                "held_out_seeds_from": worldgen::HELD_OUT,
                "chosen_by": format!(
                    "the {VALIDATION_WORLDS} validation worlds, among the best of every draw"
                ),
                "worlds": generated,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::evolve::VALIDATION_WORLDS;
    use crate::learn::params::GaParams;

    fn builtin(name: &str) -> WorldSource {
        WorldSource::builtin(name).unwrap()
    }

    fn in_world(name: &str) -> RunSpec {
        RunSpec {
            world: Some(builtin(name)),
            training: None,
            seed: 7,
            config: RunConfig::default(),
        }
    }

    fn in_listed(names: &[&str]) -> RunSpec {
        RunSpec {
            world: None,
            training: Some(Training::Worlds(names.iter().map(|n| builtin(n)).collect())),
            ..in_world("convex")
        }
    }

    /// One generation of a population of 4, one world per draw.
    fn generated() -> RunSpec {
        let mut spec = RunSpec {
            world: None,
            training: Some(Training::Generated(Recipe::default())),
            ..in_world("convex")
        };
        spec.config.ga = GaParams {
            population: 4,
            tournament: 2,
            generations: 1,
            ..GaParams::default()
        };
        spec.config.train.worlds = 1;
        spec
    }

    fn round_trip(spec: &RunSpec) -> RunSpec {
        serde_json::from_str(&serde_json::to_string(spec).unwrap()).unwrap()
    }

    #[test]
    fn a_spec_round_trips_through_json_unchanged() {
        for spec in [
            in_world("convex"),
            in_listed(&["convex", "tall"]),
            generated(),
        ] {
            assert_eq!(round_trip(&spec), spec);
        }
    }

    /// The checkpoint format: the keys of a spec, and its training spelt in lower case.
    #[test]
    fn a_spec_is_written_as_checkpoints_hold_it() {
        let keys = |v: &serde_json::Value| {
            let mut keys: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
            keys.sort();
            keys
        };
        let one = serde_json::to_value(in_world("convex")).unwrap();
        assert_eq!(keys(&one), ["config", "seed", "world"]);
        assert_eq!(keys(&one["world"]), ["default_name", "spec", "text"]);
        let listed = serde_json::to_value(in_listed(&["convex"])).unwrap();
        assert!(listed.get("world").is_none());
        assert_eq!(listed["training"]["worlds"][0]["spec"], "convex");
        let drawn = serde_json::to_value(generated()).unwrap();
        assert!(drawn["training"]["generated"].is_object());
    }

    #[test]
    fn a_spec_of_an_earlier_checkpoint_still_reads() {
        let text = r#"{"world": {"spec": "w.toml", "text": "name = \"w\"\n", "default_name": "w"},
            "seed": 1, "config": {}}"#;
        let spec: RunSpec = serde_json::from_str(text).unwrap();
        assert_eq!(spec.world.unwrap().spec, "w.toml");
        assert_eq!((spec.seed, spec.config), (1, RunConfig::default()));
    }

    #[test]
    fn a_spec_refuses_unknown_fields() {
        let mut value = serde_json::to_value(in_world("convex")).unwrap();
        value["generations"] = 3.into();
        let err = serde_json::from_value::<RunSpec>(value).unwrap_err();
        assert!(
            err.to_string().contains("unknown field `generations`"),
            "{err}"
        );
    }

    #[test]
    fn a_run_is_named_by_its_worlds() {
        let spec = in_world("concave");
        assert_eq!(spec.name(&spec.evolution().unwrap()), "concave");
        let spec = in_listed(&["convex", "tall"]);
        assert_eq!(spec.name(&spec.evolution().unwrap()), "convex+tall");
        let spec = generated();
        assert_eq!(spec.name(&spec.evolution().unwrap()), "generated");
    }

    #[test]
    fn many_listed_worlds_are_counted_not_joined() {
        let six = [
            "convex", "concave", "complex", "open4", "corridor", "centre6",
        ];
        let spec = in_listed(&six);
        let name = spec.name(&spec.evolution().unwrap());
        assert_eq!(name, six.join("+"));
        assert!(name.len() <= MAX_JOINED_NAME);
        let spec = in_listed(&[&six[..], &["tall"]].concat());
        assert_eq!(spec.name(&spec.evolution().unwrap()), "worlds7");
    }

    #[test]
    fn a_spec_that_names_no_world_is_an_error_naming_run() {
        let spec = RunSpec {
            world: None,
            ..in_world("convex")
        };
        let err = spec.evolution().unwrap_err();
        assert_eq!(err, RunError::NoWorld);
        assert_eq!(err.to_string(), "run: names no world");
    }

    #[test]
    fn a_broken_world_is_an_error_naming_the_world() {
        let broken = WorldSource {
            spec: "worlds/bad.toml".into(),
            text: "arena = 3\n".into(),
            default_name: "bad".into(),
        };
        let spec = RunSpec {
            training: Some(Training::Worlds(vec![builtin("convex"), broken])),
            ..in_world("convex")
        };
        let err = spec.evolution().unwrap_err().to_string();
        assert!(err.starts_with("worlds/bad.toml: arena: "), "{err}");
    }

    #[test]
    fn refused_parameters_are_named_by_where_the_run_trains() {
        let mut spec = in_listed(&["convex"]);
        spec.config.ga.population = 1;
        let err = spec.evolution().unwrap_err().to_string();
        assert_eq!(err, "--worlds: ga.population: must be in 2..=10000");
        let mut spec = generated();
        spec.config.train.worlds = 0;
        let err = spec.evolution().unwrap_err().to_string();
        assert_eq!(
            err,
            "--worlds generated: train.worlds: must be in 1..=10000"
        );
        spec.world = Some(builtin("convex"));
        assert_eq!(spec.source(), "convex");
    }

    fn checkpoint() -> CheckpointFile {
        let state = Checkpoint {
            seed: 7,
            generation: 0,
            population: vec!["0".into()],
            history: Vec::new(),
            best: "0".into(),
            best_generation: 0,
            champion: None,
            replay: None,
        };
        CheckpointFile::new(in_listed(&["convex", "tall"]), state)
    }

    #[test]
    fn a_checkpoint_round_trips_and_this_gatebot_resumes_from_it() {
        let file = checkpoint();
        let text = serde_json::to_string(&file).unwrap();
        assert!(
            text.starts_with(r#"{"format":"gatebot-checkpoint","version":2,"#),
            "{text}"
        );
        let read: CheckpointFile = serde_json::from_str(&text).unwrap();
        assert_eq!(read, file);
        assert_eq!(read.check(), Ok(()));
    }

    #[test]
    fn a_checkpoint_of_another_format_model_or_config_is_refused() {
        let refused = |change: fn(&mut CheckpointFile)| {
            let mut file = checkpoint();
            change(&mut file);
            file.check().unwrap_err().to_string()
        };
        let model = crate::MODEL_VERSION;
        assert_eq!(
            refused(|f| f.version = 1),
            "format: expected gatebot-checkpoint version 2"
        );
        assert_eq!(
            refused(|f| f.model_version = None),
            format!(
                "model_version: missing, but this gatebot is model version {model}; start a new run"
            )
        );
        assert!(refused(|f| f.model_version = Some(0)).starts_with("model_version: 0, but"));
        assert_eq!(
            refused(|f| f.run.config.ga.population = 1),
            "ga.population: must be in 2..=10000"
        );
    }

    #[test]
    fn a_run_in_one_world_keeps_its_best() {
        let mut spec = generated();
        (spec.world, spec.training) = (Some(builtin("convex")), None);
        let evolution = spec.evolution().unwrap();
        let state = evolution.run(|_| {});
        let best = state.best.clone();
        let state = kept(&evolution, state);
        assert_eq!((state.best.0, state.best.2), (best.0, best.2));
        assert!(state.champion.is_none());
        assert_eq!(state.sample.len(), 1);
    }

    #[test]
    fn a_run_in_generated_worlds_keeps_the_champion_in_the_validation_worlds() {
        let spec = generated();
        let evolution = spec.evolution().unwrap();
        let state = kept(&evolution, evolution.run(|_| {}));
        assert_eq!(state.champion.as_ref(), Some(&state.best));
        assert_eq!(state.sample.len(), VALIDATION_WORLDS as usize);
    }
}
