//! The experiments (paper §7 and beyond): what a reproduction runs, one seed's evolution reduced
//! to its numbers, random search on a budget of robot steps, replays of the evolved controllers
//! in worlds they never saw, and the statistics that summarise them over seeds.
//!
//! It may use every other part of the core; nothing in the core uses it.

pub mod reproduce;
