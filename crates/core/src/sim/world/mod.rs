//! The robot's world (paper §2, §7; SPEC §3): a rectangular arena with walls, polygonal
//! obstacles (convex or concave), a start pose, the target (the coloured ball), and the 64 new
//! positions the robot is moved to after each reach.
//!
//! [`World::from_toml`] parses the TOML world format and validates it completely; every
//! rejection is a [`FieldError`](crate::error::FieldError) naming the field. The built-in
//! worlds `convex`, `concave` and `complex` follow the paper's worlds (a), (b) and (c) (Figs. 6, 9, 10).
//!
//! One concept a file: [`World`] with its TOML format and its validation (`format`), the
//! worlds gatebot ships (`shipped`), and the generated new positions (`restarts`).

#[cfg(test)]
mod fixtures;
mod format;
mod restarts;
mod shipped;

pub(crate) use format::toml_error;
pub use format::{MAX_HEADING_DEG, RESTARTS, World, polygon_edges};
pub use restarts::generate_restarts;
pub use shipped::{BUILTIN, GROUPS, Group, HOLDOUT, TEST, builtin, builtin_names, group};
