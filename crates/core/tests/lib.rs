//! Integration tests of gatebot-core.

mod builtin_worlds;
mod episode;
mod evolution;
mod export;
mod generated_worlds;
mod golden;
mod layering;
mod leg_reuse;
mod minimize;
mod pla_equivalence;
mod test_worlds;
mod world_validation;
