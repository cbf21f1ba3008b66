//! Integration tests of the gatebot CLI.

mod assess;
mod bad_input;
mod bad_input_corpus;
mod bench;
mod cluster;
mod common;
mod evolve;
mod export_cli;
mod fpga;
mod hardware;
mod help;
mod one_build;
mod online;
mod outputs;
mod reality;
mod reproduce;
mod resume;
mod run;
mod shape;
mod tools;
mod worlds;
#[cfg(unix)]
mod write_failures;
