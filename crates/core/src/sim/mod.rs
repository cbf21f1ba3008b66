//! The robot and its world (paper §2, §7): geometry, the robot's IR sensors, camera and eight
//! motions ([`robot`]), worlds, their rules and the generator of new ones, and the task: the
//! episode of 64 legs a controller drives and the fitness it earns ([`task`]). Two seams let
//! other models in: [`simulator`] (what an episode needs of a model) and [`world_model`] (a
//! task in a model of its world, drawn per key: the exact scene, training noise, faults).
//!
//! It uses the EHW (`ehw`: a controller is a PLA's truth table) and must not use learning or
//! the experiments (`learn`, `experiments`).

pub mod circuit;
pub mod fault;
pub mod geom;
pub mod lattice;
pub mod memo;
pub mod noisy;
pub mod params;
pub mod robot;
pub mod rules;
pub mod simulator;
pub mod task;
mod wide;
pub mod world;
pub mod world_model;
pub mod worldgen;
