//! The one error of a field: every error of a world file, a recipe, a parameter or a
//! checkpoint names the field it is about and why, so that the command-line tool can print one
//! line: `FILE: FIELD: reason`. It goes by this one name everywhere; errors of another shape
//! sit beside their module (`ControllerError` in `ehw::pla`, `ConfigError` in `learn::params`).
//!
//! Beside it, what every TOML file's errors share: [`line_column`] of a place, and
//! [`misplaced_key`], the hint for a top-level key written after a table header.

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

/// The hint for the TOML trap of a top-level key written after a table header, which puts it
/// inside that table (`restarts` after `[[obstacle]]` is an unknown field of the obstacle):
/// when `message` says ``unknown field `KEY` `` of a key in `top_level`, the error lies below
/// a table header, the hint names the key and the file's first header.
pub fn misplaced_key(
    text: &str,
    offset: usize,
    message: &str,
    top_level: &[&str],
) -> Option<String> {
    let key = message.strip_prefix("unknown field `")?.split('`').next()?;
    let before = text.get(..offset)?;
    if !top_level.contains(&key) || !before.lines().any(|l| table_header(l).is_some()) {
        return None;
    }
    let first = text.lines().find_map(table_header)?;
    Some(format!(
        "`{key}` must come before the first `{first}` (TOML puts the keys after a table \
         header inside that table)"
    ))
}

/// The header `[name]` or `[[name]]` that `line` is, without its comment: a name that starts
/// with a letter, so that a line of a multi-line array (`[0.5, 1.0],`) is none.
fn table_header(line: &str) -> Option<&str> {
    let line = line.trim();
    let close = if line.starts_with("[[") { "]]" } else { "]" };
    let end = line.find(close)? + close.len();
    let name = line[..end].trim_matches(['[', ']']).trim();
    let plain = name
        .chars()
        .all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | ' ' | '"'));
    let starts_with_letter = name.starts_with(|c: char| c.is_alphabetic() || c == '"');
    let literal = matches!(name, "true" | "false" | "inf" | "nan");
    let rest = line[end..].trim_start();
    (line.starts_with('[')
        && plain
        && starts_with_letter
        && !literal
        && (rest.is_empty() || rest.starts_with('#')))
    .then_some(&line[..end])
}

#[cfg(test)]
mod tests {
    use super::*;

    const WORLD_KEYS: [&str; 3] = ["arena", "restarts", "obstacle"];

    #[test]
    fn a_top_level_key_after_a_header_names_the_key_and_the_header() {
        let text =
            "arena = 1\n[[obstacle]] # the wall\npoints = []\nrestarts = [\n  [0.5, 1.0],\n]\n";
        let offset = text.find("restarts").unwrap();
        let message = "unknown field `restarts`, expected `points`";
        assert_eq!(
            misplaced_key(text, offset, message, &WORLD_KEYS).unwrap(),
            "`restarts` must come before the first `[[obstacle]]` (TOML puts the keys after a \
             table header inside that table)"
        );
    }

    #[test]
    fn other_keys_and_keys_above_every_header_get_no_hint() {
        let text = "restarts = [\n  [0.5, 1.0],\n]\ncolour = 1\n[[obstacle]]\n";
        let at = |key: &str| text.find(key).unwrap();
        let unknown = |key: &str| format!("unknown field `{key}`");
        assert_eq!(
            misplaced_key(text, at("colour"), &unknown("colour"), &WORLD_KEYS),
            None
        );
        let below = "[[obstacle]]\ncolour = 1\n";
        assert_eq!(
            misplaced_key(below, 13, &unknown("colour"), &WORLD_KEYS),
            None
        );
        assert_eq!(
            misplaced_key(text, at("colour"), &unknown("arena"), &WORLD_KEYS),
            None
        );
    }

    #[test]
    fn array_lines_are_not_headers() {
        for line in ["[0.5, 1.0],", "[true]", "[[1.0, 2.0]]", "[\"a\", 1]"] {
            assert_eq!(table_header(line), None, "{line}");
        }
        assert_eq!(table_header("  [ga]  # the GA"), Some("[ga]"));
        assert_eq!(table_header("[[obstacle]]"), Some("[[obstacle]]"));
    }
}
