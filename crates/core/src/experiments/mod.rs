//! The experiments (paper §7 and beyond): what a reproduction runs ([`plan`]) and its jobs
//! ([`jobs`]), one seed's evolution reduced to its numbers, random search on a budget of robot
//! steps and the statistics that summarise seeds ([`reproduce`]), the replays of the evolved
//! controllers in worlds they never saw ([`replays`]), and the experiments of single commands:
//! a controller in one world ([`assess`], for `run` and `assess`) and a controller minimized,
//! with the states a world never shows it left free ([`minimization`]), and a controller's
//! transfer from the exact simulator to another model of the world ([`transfer`]), and the
//! reproduction's controllers in that model ([`sim_to_real`]), and its on-line runs, model-based
//! against model-free in the real world, with and without faults ([`online`]).
//!
//! It may use every other part of the core; nothing in the core uses it. It does no I/O: the
//! command line reads and writes the jobs, the render crate writes the findings up.

pub mod assess;
pub mod jobs;
pub mod minimization;
pub mod online;
pub mod plan;
pub mod replays;
pub mod reproduce;
pub mod sim_to_real;
pub mod sweep;
pub mod transfer;
