//! The genetic algorithm's parameters of paper §6.1 and training in generated worlds, as plain
//! data with the documented defaults, each checked once by `validate`; [`RunConfig::from_toml`]
//! reads them, with the robot model, from a run configuration file.

use serde::de::IgnoredAny;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::error::FieldError;
use crate::error::{line_column, misplaced_key};
use crate::sim::params::{ModelParams, probability};

/// Relative weights of the five mutation kinds of paper §6.1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MutationWeights {
    /// OR array: remove a connection.
    pub or_remove: f64,
    /// OR array: set a connection.
    pub or_set: f64,
    /// AND array: remove a connection (enlarges the row's support, so rarer).
    pub and_remove: f64,
    /// AND array: set a direct connection.
    pub and_set_direct: f64,
    /// AND array: set an inverse connection.
    pub and_set_inverse: f64,
}

impl Default for MutationWeights {
    fn default() -> Self {
        Self {
            or_remove: 1.0,
            or_set: 1.0,
            and_remove: 0.5,
            and_set_direct: 1.0,
            and_set_inverse: 1.0,
        }
    }
}

impl MutationWeights {
    /// All five weights equal.
    pub fn uniform() -> Self {
        Self {
            or_remove: 1.0,
            or_set: 1.0,
            and_remove: 1.0,
            and_set_direct: 1.0,
            and_set_inverse: 1.0,
        }
    }

    fn as_array(&self) -> [f64; 5] {
        [
            self.or_remove,
            self.or_set,
            self.and_remove,
            self.and_set_direct,
            self.and_set_inverse,
        ]
    }
}

/// How the paper's "mutation rate" is read (§6.1 gives the rate, 0.05, but not its unit).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MutationReading {
    /// Each row of an offspring is mutated with probability `mutation_rate`, by one of the
    /// five kinds drawn by weight.
    PerRow,
    /// The AND part and the OR part of each row are mutated independently, each with
    /// probability `mutation_rate`, by a kind of that array drawn by weight.
    PerArray,
}

/// What selection and elitism compare. The paper (§6.2) selects on its fitness, whose episode
/// ends at the first failed leg; leg credit also counts the legs after it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Selection {
    /// The paper's fitness alone: the episode's reaches plus Φ of its last leg. The first hit
    /// or loop ends the episode, so nothing after it counts.
    Paper,
    /// The paper's fitness plus one for each of the 64 legs the controller completes when
    /// every leg is driven on its own from its new position, so the legs after the first
    /// failure count too (a departure from the paper; see docs/model.md).
    LegCredit,
}

/// The genetic algorithm (paper §6.1, SPEC §2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaParams {
    /// Individuals per generation (paper: 20).
    pub population: usize,
    /// AND rows of each controller (paper: 50).
    pub rows: usize,
    /// Tournament size `s` (paper: 5).
    pub tournament: usize,
    /// Probability of a mutation, per row or per row and array as `mutation_reading` says
    /// (paper: 0.05, unit not given; default 0.1 per row and array, see docs/model.md).
    pub mutation_rate: f64,
    /// Weights of the five mutation kinds.
    pub mutation_weights: MutationWeights,
    /// What `mutation_rate` applies to.
    pub mutation_reading: MutationReading,
    /// Probability that an offspring is a row-wise crossover of two parents (default 0.5).
    pub crossover: f64,
    /// Whether the best individual survives unchanged.
    pub elitism: bool,
    /// What selection and elitism compare (default: leg credit).
    pub selection: Selection,
    /// Initialisation: probability of a direct AND fuse per (row, input) (paper: 0.3).
    pub init_direct: f64,
    /// Initialisation: probability of an inverse AND fuse per (row, input) (paper: 0.3).
    pub init_inverse: f64,
    /// Initialisation: probability of an OR fuse per (row, output) (paper: 0.5).
    pub init_or: f64,
    /// Most generations to run.
    pub generations: u32,
    /// Whether evolution stops as soon as the best reaches every target (off for benchmarks).
    pub stop_when_solved: bool,
}

impl Default for GaParams {
    fn default() -> Self {
        Self {
            population: 20,
            rows: 50,
            tournament: 5,
            mutation_rate: 0.1,
            mutation_weights: MutationWeights::default(),
            mutation_reading: MutationReading::PerArray,
            crossover: 0.5,
            elitism: true,
            selection: Selection::LegCredit,
            init_direct: 0.3,
            init_inverse: 0.3,
            init_or: 0.5,
            generations: 500,
            stop_when_solved: true,
        }
    }
}

impl GaParams {
    /// Checks every field's range.
    ///
    /// # Errors
    ///
    /// A [`FieldError`] naming the first field out of its range, in this order:
    /// `ga.population` (2..=10000), `ga.rows` (1..=[`Limits::MAX_ROWS`]), `ga.tournament`
    /// (1..=population), `ga.mutation_rate`, `ga.crossover`, `ga.init_direct`, `ga.init_inverse`
    /// and `ga.init_or` (probabilities), `ga.init_direct` again when `init_direct +
    /// init_inverse` exceeds 1, `ga.mutation_weights` (negative or not finite, no weight on
    /// the AND or the OR array, or an infinite sum), `ga.generations` (1..=1000000).
    ///
    /// [`Limits::MAX_ROWS`]: crate::ehw::pla::Limits::MAX_ROWS
    pub fn validate(&self) -> Result<(), FieldError> {
        if !(2..=10_000).contains(&self.population) {
            return Err(FieldError::new("ga.population", "must be in 2..=10000"));
        }
        if !(1..=crate::ehw::pla::Limits::MAX_ROWS).contains(&self.rows) {
            return Err(FieldError::new(
                "ga.rows",
                format!("must be in 1..={}", crate::ehw::pla::Limits::MAX_ROWS),
            ));
        }
        if !(1..=self.population).contains(&self.tournament) {
            return Err(FieldError::new(
                "ga.tournament",
                "must be in 1..=population",
            ));
        }
        for (field, p) in [
            ("ga.mutation_rate", self.mutation_rate),
            ("ga.crossover", self.crossover),
            ("ga.init_direct", self.init_direct),
            ("ga.init_inverse", self.init_inverse),
            ("ga.init_or", self.init_or),
        ] {
            probability(field, p)?;
        }
        if self.init_direct + self.init_inverse > 1.0 {
            return Err(FieldError::new(
                "ga.init_direct",
                "init_direct + init_inverse must not exceed 1",
            ));
        }
        let w = self.mutation_weights.as_array();
        let (and, or) = (w[2] + w[3] + w[4], w[0] + w[1]);
        if w.iter().any(|x| !x.is_finite() || *x < 0.0) || and <= 0.0 || or <= 0.0 {
            return Err(FieldError::new(
                "ga.mutation_weights",
                "weights must be finite and non-negative, with some weight on each array",
            ));
        }
        let total: f64 = w.iter().sum();
        if !total.is_finite() {
            // a drawn kind is a uniform number times the total: an infinite one picks the
            // last kind every time
            return Err(FieldError::new(
                "ga.mutation_weights",
                format!("the weights must have a finite sum, found {total}"),
            ));
        }
        if !(1..=1_000_000).contains(&self.generations) {
            return Err(FieldError::new("ga.generations", "must be in 1..=1000000"));
        }
        Ok(())
    }
}

/// A run configuration file: optional `[model]`, `[ga]` and `[train]` tables over the
/// defaults of [`ModelParams`], [`GaParams`] and [`TrainParams`]; unknown tables and keys are
/// errors.
///
/// ```
/// use gatebot_core::learn::params::{MutationReading, RunConfig};
///
/// let config = RunConfig::from_toml("[ga]\nmutation_reading = \"per-row\"\n").unwrap();
/// assert_eq!(config.ga.mutation_reading, MutationReading::PerRow);
/// assert_eq!(config.model, Default::default());
///
/// let err = RunConfig::from_toml("[ga]\npopulation = 1\n").unwrap_err();
/// assert_eq!(err.to_string(), "ga.population: must be in 2..=10000");
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunConfig {
    /// The robot and task.
    pub model: ModelParams,
    /// The genetic algorithm.
    pub ga: GaParams,
    /// Training beyond the paper: in generated worlds (`gatebot evolve --worlds generated`),
    /// with noise (`--train-noise`).
    pub train: TrainParams,
    /// The `[reality]` table, which the core lets be: `gatebot-reality` reads it from the
    /// same text (with [`config_toml_error`] for its errors). Never written back.
    #[serde(skip_serializing)]
    pub reality: Option<IgnoredAny>,
}

/// Training beyond the paper (`[train]`): in worlds drawn by the generator, and with noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainParams {
    /// Generated worlds each individual is scored in (default 8).
    pub worlds: u32,
    /// Generations between two draws of fresh worlds; 0 keeps the first draw (default 10).
    pub redraw_every: u32,
    /// The share of each new draw replayed from the worlds the run's champions failed most
    /// (prioritised level replay, `learn::replay`), 0 to 1; 0, the default, replays none.
    #[serde(skip_serializing_if = "is_zero")]
    pub replay: f64,
    /// Training noise: the level of `sim::noisy`'s envelope every evaluation runs in, 0 (the
    /// default, the paper's exact simulator) to 4; 1 is about reality's default noise.
    #[serde(skip_serializing_if = "is_zero")]
    pub noise: f64,
}

/// Whether a level is 0: a run without training noise stores none, as before there was any.
pub(crate) fn is_zero(level: &f64) -> bool {
    *level == 0.0
}

impl Default for TrainParams {
    fn default() -> Self {
        Self {
            worlds: 8,
            redraw_every: 10,
            replay: 0.0,
            noise: 0.0,
        }
    }
}

impl TrainParams {
    /// Checks every field's range.
    ///
    /// # Errors
    ///
    /// A [`FieldError`] naming the first field out of its range: `train.worlds` (1..=10000),
    /// `train.redraw_every` (0..=1000000), `train.replay` (0..=1), `train.noise` (0..=4).
    pub fn validate(&self) -> Result<(), FieldError> {
        if !(1..=10_000).contains(&self.worlds) {
            return Err(FieldError::new("train.worlds", "must be in 1..=10000"));
        }
        if self.redraw_every > 1_000_000 {
            return Err(FieldError::new(
                "train.redraw_every",
                "must be in 0..=1000000",
            ));
        }
        if !(0.0..=1.0).contains(&self.replay) {
            return Err(FieldError::new("train.replay", "must be a share in 0..=1"));
        }
        if !(0.0..=4.0).contains(&self.noise) {
            return Err(FieldError::new("train.noise", "must be a number in 0..=4"));
        }
        Ok(())
    }
}

/// Generations of a run in generated worlds when neither its configuration's `[ga]` table
/// nor `--generations` gives them: in the mixture of world families the GA is far from
/// converged at the paper's 500 and close to it at 1000 (`docs/experiments.md`).
pub const GENERATED_GENERATIONS: u32 = 1000;

impl RunConfig {
    /// Parses a run configuration's TOML text and validates it. A TOML error gives the line
    /// and column of `text` where it was found; a range error names the field.
    ///
    /// # Errors
    ///
    /// [`ConfigError::Toml`] when `text` is not TOML of a run configuration (bad syntax, an
    /// unknown table or key, a value of the wrong type), with the place where the parser
    /// stopped when it gives one; [`ConfigError::Param`] with [`RunConfig::validate`]'s error
    /// when a value is out of its range.
    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        let config: Self = toml::from_str(text).map_err(|e| config_toml_error(text, &e))?;
        config.validate()?;
        Ok(config)
    }

    /// The configuration of a run in generated worlds: the defaults, or [`RunConfig::from_toml`]
    /// of `text`, with [`GENERATED_GENERATIONS`] unless its `[ga]` table gives `generations`.
    ///
    /// # Errors
    ///
    /// [`RunConfig::from_toml`]'s, for `Some(text)`; never for `None`.
    pub fn for_generated_worlds(text: Option<&str>) -> Result<Self, ConfigError> {
        let Some(text) = text else {
            let mut config = Self::default();
            config.ga.generations = GENERATED_GENERATIONS;
            return Ok(config);
        };
        let mut config = Self::from_toml(text)?;
        let given = toml::from_str::<toml::Table>(text)
            .ok()
            .and_then(|t| t.get("ga")?.as_table()?.get("generations").cloned())
            .is_some();
        if !given {
            config.ga.generations = GENERATED_GENERATIONS;
        }
        Ok(config)
    }

    /// Checks the three tables: the model, then the GA, then training.
    ///
    /// # Errors
    ///
    /// The first [`FieldError`] of [`ModelParams::validate`] (`model.*`),
    /// [`GaParams::validate`] (`ga.*`) and [`TrainParams::validate`] (`train.*`).
    pub fn validate(&self) -> Result<(), FieldError> {
        self.model.validate()?;
        self.ga.validate()?;
        self.train.validate()
    }
}

/// The tables of a run configuration, which a table written inline (`train = { .. }`) names
/// as a key of the top level: below `[ga]` it would land in `[ga]`.
const TOP_LEVEL: [&str; 4] = ["model", "ga", "train", "reality"];

/// A TOML error on one line, with its line and column when the parser gives a place, and the
/// hint of [`misplaced_key`] when a table's key was written below another table's header. For
/// the crates that read their own table of a run configuration, as the core reads its own.
pub fn config_toml_error(text: &str, e: &toml::de::Error) -> ConfigError {
    let mut message = e.message().trim().replace('\n', " ");
    let hint = e
        .span()
        .and_then(|span| misplaced_key(text, span.start, &message, &TOP_LEVEL));
    if let Some(hint) = hint {
        message = format!("{message}; {hint}");
    }
    ConfigError::Toml {
        place: e.span().map(|span| line_column(text, span.start)),
        message,
    }
}

/// A run configuration (`[model]`, `[ga]` and `[train]` TOML) that does not parse or is out of
/// range.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// The text is not a run configuration: bad TOML syntax, an unknown table or key, a
    /// value of the wrong type. Shown as `line L, column C: message` where the parser gives
    /// a place, else as the message alone.
    #[error("{}{message}", at_place(*.place))]
    Toml {
        /// The 1-based line and column where the parser stopped, when it says.
        place: Option<(usize, usize)>,
        /// The parser's message on one line; it names the key when one is unknown, and
        /// where a table's key was written below another table's header it says so.
        message: String,
    },
    /// A parameter is out of its range.
    #[error(transparent)]
    Param(#[from] FieldError),
}

/// `line L, column C: `, or nothing without a place.
fn at_place(place: Option<(usize, usize)>) -> String {
    place.map_or_else(String::new, |(line, column)| {
        format!("line {line}, column {column}: ")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        GaParams::default().validate().unwrap();
    }

    /// Generated-world runs take 1000 generations unless `[ga]` gives them; the rest of a
    /// file is read as ever.
    #[test]
    fn generated_worlds_take_their_generations_unless_given() {
        let generations = |text: Option<&str>| {
            RunConfig::for_generated_worlds(text)
                .unwrap()
                .ga
                .generations
        };
        assert_eq!(generations(None), GENERATED_GENERATIONS);
        assert_eq!(
            generations(Some("[ga]\npopulation = 30")),
            GENERATED_GENERATIONS
        );
        assert_eq!(generations(Some("[ga]\ngenerations = 70")), 70);
        assert_eq!(RunConfig::from_toml("").unwrap().ga.generations, 500);
        let bad = RunConfig::for_generated_worlds(Some("[ga]\ngenerations = 0"));
        assert!(bad.unwrap_err().to_string().contains("ga.generations"));
    }

    #[test]
    fn bad_values_name_their_field() {
        let g = GaParams {
            tournament: 30,
            ..Default::default()
        };
        assert_eq!(g.validate().unwrap_err().field, "ga.tournament");
    }

    #[test]
    fn mutation_weights_whose_sum_overflows_are_refused() {
        let mut g = GaParams::default();
        g.mutation_weights.or_remove = f64::MAX;
        g.validate().unwrap();
        g.mutation_weights.or_set = f64::MAX;
        let err = g.validate().unwrap_err();
        assert_eq!(err.field, "ga.mutation_weights");
        assert!(err.reason.contains("finite sum"), "{err}");
    }

    #[test]
    fn an_empty_run_config_is_the_defaults() {
        assert_eq!(RunConfig::from_toml(""), Ok(RunConfig::default()));
    }

    #[test]
    fn run_config_toml_errors_give_line_and_column() {
        let err = RunConfig::from_toml("[ga]\npopulaton = 20\n").unwrap_err();
        let ConfigError::Toml { place, message } = &err else {
            panic!("a TOML error: {err:?}");
        };
        assert_eq!(*place, Some((2, 1)));
        assert!(
            message.starts_with("unknown field `populaton`"),
            "{message}"
        );
        assert!(
            err.to_string()
                .starts_with("line 2, column 1: unknown field")
        );
    }

    #[test]
    fn a_table_written_inline_below_another_gets_the_hint() {
        let err = RunConfig::from_toml("[ga]\npopulation = 20\ntrain = { worlds = 2 }\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("line 3, column 1: unknown field `train`"),
            "{err}"
        );
        assert!(
            err.ends_with("; `train` must come before the first `[ga]` (TOML puts the keys after a table header inside that table)"),
            "{err}"
        );
    }

    #[test]
    fn run_config_range_errors_name_the_field() {
        let err = RunConfig::from_toml("[model]\nmax_steps = 0\n").unwrap_err();
        assert_eq!(
            err,
            ConfigError::Param(FieldError::new("model.max_steps", "must be in 1..=1000000"))
        );
    }

    #[test]
    fn run_config_round_trips_through_toml() {
        let mut config = RunConfig::default();
        config.ga.mutation_reading = MutationReading::PerRow;
        config.ga.mutation_weights.and_remove = 0.1 + 0.2;
        config.model.step_length = 1.0 / 30.0;
        let text = toml::to_string(&config).unwrap();
        assert_eq!(RunConfig::from_toml(&text), Ok(config));
    }
}
