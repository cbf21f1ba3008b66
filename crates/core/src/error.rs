//! The one error of a field: every error of a world file, a recipe, a parameter or a
//! checkpoint names the field it is about and why, so that the command-line tool can print one
//! line: `FILE: FIELD: reason`. Each module names it for what it checks (`WorldError`,
//! `ParamError`, `RecipeError`, `CheckpointError`); errors of another shape sit beside their
//! module (`ControllerError` in `ehw::pla`, `ConfigError` in `learn::params`).

use thiserror::Error;

/// A field that is malformed or out of its range.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: {reason}")]
pub struct FieldError {
    /// The field, as a path into its file or config: `obstacle[2].points[1]`, `ga.population`.
    pub field: String,
    /// What is wrong with it.
    pub reason: String,
}

impl FieldError {
    /// The error of `field`, for `reason`.
    pub fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// The 1-based line and column of byte `offset` of `text`.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.chars().rev().take_while(|c| *c != '\n').count() + 1;
    (line, column)
}
