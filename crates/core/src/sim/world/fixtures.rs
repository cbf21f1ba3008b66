//! What the world's tests share: a small world file, and its parser.

use crate::sim::params::ModelParams;

use super::format::World;
use crate::error::FieldError;

pub(super) const GOOD: &str = r#"
name = "tiny"
arena = { width = 4.0, height = 4.0 }
start = { x = 0.4, y = 3.6, heading_deg = 0.0 }
target = { x = 3.4, y = 2.0 }
[[obstacle]]
points = [[1.0, 1.0], [1.5, 1.0], [1.5, 1.5], [1.0, 1.5]]
"#;

pub(super) fn parse(text: &str) -> Result<World, FieldError> {
    World::from_toml(text, "file", &ModelParams::default())
}
