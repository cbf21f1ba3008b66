//! Typed errors of the core. Each names the field it is about, so that the command-line tool can
//! print one line: `FILE: FIELD: reason`.

use thiserror::Error;

/// A controller (PLA) that cannot be built or read.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ControllerError {
    /// The JSON text does not parse or lacks a required field.
    #[error("{0}")]
    Json(String),
    /// `format` is not `gatebot-controller`.
    #[error("format: expected \"gatebot-controller\", found {0:?}")]
    Format(String),
    /// `version` is not 1.
    #[error("version: expected 1, found {0}")]
    Version(u32),
    /// A size is out of its bounds.
    #[error("{field}: {value} is out of range {min}..={max}")]
    Size {
        /// `rows`, `inputs` or `outputs`.
        field: &'static str,
        /// The size asked for.
        value: usize,
        /// Smallest allowed.
        min: usize,
        /// Largest allowed.
        max: usize,
    },
    /// `bits` has the wrong length for the sizes.
    #[error("bits: expected {expected} characters (rows × (2·inputs + outputs)), found {found}")]
    BitsLength {
        /// rows × (2·inputs + outputs).
        expected: usize,
        /// Characters found.
        found: usize,
    },
    /// `bits` holds a character other than 0 and 1.
    #[error("bits: character {position} is not 0 or 1")]
    BitsCharacter {
        /// Index of the first bad character.
        position: usize,
    },
    /// A row connects an input or output beyond the array's size.
    #[error("row {row}: connects an input or output the array does not have")]
    RowOutOfRange {
        /// Index of the row.
        row: usize,
    },
    /// The robot needs 8 inputs and 3 outputs.
    #[error(
        "inputs/outputs: the robot needs 8 inputs and 3 outputs, this controller has {inputs} and {outputs}"
    )]
    NotRobotSized {
        /// Inputs of the controller.
        inputs: usize,
        /// Outputs of the controller.
        outputs: usize,
    },
}

/// A world file that is malformed or describes an impossible world.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: {reason}")]
pub struct WorldError {
    /// The field, as a path into the file: `obstacle[2].points[1]`, `start`, `arena.width`.
    pub field: String,
    /// What is wrong with it.
    pub reason: String,
}

impl WorldError {
    pub(crate) fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// Parameters that are out of their range.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: {reason}")]
pub struct ParamError {
    /// The parameter, as named in a config file: `ga.population`, `model.step_length`.
    pub field: String,
    /// What is wrong with it.
    pub reason: String,
}

impl ParamError {
    pub(crate) fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// A run configuration (`[model]` and `[ga]` TOML) that does not parse or is out of range.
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
        /// The parser's message on one line; it names the key when one is unknown.
        message: String,
    },
    /// A parameter is out of its range.
    #[error(transparent)]
    Param(#[from] ParamError),
}

/// `line L, column C: `, or nothing without a place.
fn at_place(place: Option<(usize, usize)>) -> String {
    place.map_or_else(String::new, |(line, column)| {
        format!("line {line}, column {column}: ")
    })
}

/// A checkpoint whose state does not fit the run it claims to continue.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: {reason}")]
pub struct CheckpointError {
    /// The field of the checkpoint's state: `population`, `history`, `generation`.
    pub field: String,
    /// What is wrong with it.
    pub reason: String,
}

impl CheckpointError {
    pub(crate) fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// A world recipe (the generator's TOML) that does not parse, is out of range, or from which
/// no world can be made.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: {reason}")]
pub struct RecipeError {
    /// The recipe's field: `arena_width`, `obstacles`, `shapes`; `line L` for bad syntax.
    pub field: String,
    /// What is wrong with it.
    pub reason: String,
}

impl RecipeError {
    pub(crate) fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            reason: reason.into(),
        }
    }
}
