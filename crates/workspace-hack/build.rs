//! Empty: it is here so that the crate's build-dependencies (the proc-macros' `syn`, with
//! the features the tests' proc-macros turn on) are part of the binary's build.

fn main() {}
