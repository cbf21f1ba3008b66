//! Learning (paper §4, §6): the genetic operators on the architecture bits ([`ga`]), the
//! generational loop with elitism, parallel scoring, checkpoints and training in many worlds
//! ([`evolve`]) with prioritised replay of the worlds it fails ([`replay`]), the GA's
//! parameters with the run configuration file ([`params`]), the definition of a run, stored
//! in its checkpoint, with the controller it keeps ([`run`]), and on-line evolution on the
//! robot, from the map it learns ([`online`]).
//!
//! It uses the EHW and the simulation (`ehw`, `sim`) and must not use the experiments.

pub mod evolve;
pub mod ga;
pub mod online;
pub mod params;
pub mod replay;
pub mod run;
