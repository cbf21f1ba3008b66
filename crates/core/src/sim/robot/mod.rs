//! The robot (paper §2, SPEC §2): a disc of diameter 25 cm with 10 one-bit IR sensors folded
//! into 6 proximity variables, a vision sensor giving the target's 90° sector, and two driven
//! wheels performing the 8 motions of the paper's Fig. 7 as exact differential-drive arcs.
//!
//! A [`Scene`] is a world made ready for simulation: its edges (walls and obstacles) and the
//! robot's geometry. [`Scene::sense`] gives the 8 input bits of the controller at a pose and
//! [`Scene::advance`] applies one motion with a swept-disc collision test: a step whose swept
//! disc touches an edge is a hit and leaves the robot where it was, so nothing tunnels. Both
//! take a [`Frame`], which carries the heading as a unit vector from step to step.
//!
//! One concept a file: [`Pose`] and [`Frame`] (`pose`), the 8 motions and their exact arcs
//! (`motion`), the IR rays' fold and the target's sector (`sensing`), the scene and its
//! reference step (`scene`), the broad phase (`grid`), and the fast step (`fast`, with the ray
//! fan of `fan`).

mod fan;
mod fast;
#[cfg(test)]
mod fixtures;
mod grid;
mod motion;
mod pose;
mod scene;
mod sensing;

pub use motion::Motion;
pub use pose::{Frame, Pose};
pub use scene::{Scene, Step};
pub use sensing::{FOLD, RAY_BEARINGS_DEG, fold_rays, target_sector};
