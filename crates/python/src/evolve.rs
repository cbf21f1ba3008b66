//! `gatebot.evolve`: the paper's evolution (§4, §6) in one world, as `gatebot evolve --world W
//! --seed N [--generations G] [--config FILE]` runs it — the same run definition, so the same
//! best bits — without its run directory: the best controller and the history come back.

use gatebot_core::learn::run::{RunSpec, kept};
use pyo3::prelude::*;

use crate::controller::Controller;
use crate::task::run_config;
use crate::world::World;
use crate::{bad, pool, to_py};

/// Evolves a controller in `world` from `seed` for `generations` generations (the
/// configuration's, 500 by default) and returns `(best, history)`: the controller
/// `best.json` would hold, and a dict per generation with the fields of `generations.csv`.
/// `config` is a run configuration (TOML text or a file). Runs on `threads` threads (every
/// core by default) with the GIL released; the result is the same on any number of threads.
#[pyfunction]
#[pyo3(signature = (world, seed = 1, generations = None, config = None, threads = None))]
pub fn evolve<'py>(
    py: Python<'py>,
    world: &World,
    seed: u64,
    generations: Option<u32>,
    config: Option<&str>,
    threads: Option<usize>,
) -> PyResult<(Controller, Bound<'py, PyAny>)> {
    let mut config = run_config(config)?;
    if let Some(g) = generations {
        config.ga.generations = g;
    }
    config.validate().map_err(|e| bad("generations", e))?;
    let spec = RunSpec {
        world: Some(world.source.clone()),
        training: None,
        seed,
        config,
    };
    let evolution = spec.evolution().map_err(|e| bad(&world.source.spec, e))?;
    let pool = pool(threads)?;
    let state = py.detach(|| pool.install(|| kept(&evolution, evolution.run(|_| {}))));
    let name = spec.name(&evolution);
    let best = spec
        .best_file(&name, &state)
        .to_pla()
        .map_err(|e| bad("best", e))?;
    let history = serde_json::to_value(&state.history).map_err(|e| bad("history", e))?;
    Ok((
        Controller::new(format!("best of {name}"), best)?,
        to_py(py, &history)?,
    ))
}
