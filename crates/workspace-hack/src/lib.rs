//! No code. This crate only depends, with features, on crates that the binary's build would
//! otherwise compile with fewer features than the workspace's tests do (see its
//! `Cargo.toml`); the binary depends on it, so that the README's two commands,
//! `cargo run --release -- evolve` and `cargo test --release --workspace`, compile each
//! dependency once.
