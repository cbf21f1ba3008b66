//! `gatebot.Task`: the paper's task in one world (§6.2: the episode over the 64 new positions,
//! and each leg on its own) and a controller's evaluation in it, one at a time as `gatebot run
//! --json` reports it, or a whole batch of bit vectors on every core with the GIL released.

use std::sync::Arc;

use gatebot_core::experiments::assess::{self, WorldAssessment};
use gatebot_core::learn::params::RunConfig;
use gatebot_core::sim::task;
use gatebot_render::text;
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::controller::{BITS, Controller};
use crate::world::World;
use crate::{bad, pool, to_py, toml_or_file};

/// The task in a world, for a robot of the run configuration's `[model]`.
#[pyclass(frozen, module = "gatebot")]
pub struct Task {
    pub(crate) task: Arc<task::Task>,
}

/// The run configuration of `config` (TOML text or a file; the defaults without one), as
/// `--config` reads it.
pub(crate) fn run_config(config: Option<&str>) -> PyResult<RunConfig> {
    let Some(config) = config else {
        return Ok(RunConfig::default());
    };
    let (spec, text) = toml_or_file(config)?;
    RunConfig::from_toml(&text).map_err(|e| bad(spec, e))
}

impl Task {
    /// `table` evaluated here with the GIL released, as `gatebot run --json` reports a
    /// controller named `name`.
    fn run_json<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        table: task::Controller,
    ) -> PyResult<Bound<'py, PyAny>> {
        let task = Arc::clone(&self.task);
        let assessment = py.detach(move || WorldAssessment::of(&task, &table));
        to_py(py, &text::run_json(name, &assessment))
    }
}

#[pymethods]
impl Task {
    /// The task in `world`; `config` is a run configuration (TOML text or a file) whose
    /// `[model]` table changes the robot.
    #[new]
    #[pyo3(signature = (world, config = None))]
    fn new(world: &World, config: Option<&str>) -> PyResult<Self> {
        let config = run_config(config)?;
        let task = world
            .source
            .task(config.model)
            .map_err(|e| bad(&world.source.spec, e))?;
        Ok(Self {
            task: Arc::new(task),
        })
    }

    /// The world's name.
    #[getter]
    fn world(&self) -> &str {
        &self.task.world().name
    }

    /// Motions a leg may take before it counts as stuck (the model's MaxSteps).
    #[getter]
    fn max_steps(&self) -> u32 {
        self.task.model().max_steps
    }

    /// `controller`'s episode and legs here: a dict of the same fields and numbers as
    /// `gatebot run --json` (reaches, steps, outcome, fitness, leg_steps, distance, legs,
    /// input_states, …).
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        controller: &Controller,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run_json(py, &controller.name, controller.table.clone())
    }

    /// `controller` scored as the GA scores it (leg credit): every one of the 64 legs
    /// driven on its own. A dict: `fitness` (the paper's, of the episode read off the legs),
    /// `reaches` (the episode's), `legs` and `hits` (of the 64), and `steps`, the robot steps
    /// of all 64 legs — what `generations.csv` counts as `robot_steps`.
    fn assess<'py>(
        &self,
        py: Python<'py>,
        controller: &Controller,
    ) -> PyResult<Bound<'py, PyDict>> {
        let task = Arc::clone(&self.task);
        let table = controller.table.clone();
        let a = py.detach(move || task.assess(&table));
        let out = PyDict::new(py);
        out.set_item("fitness", a.episode.fitness)?;
        out.set_item("reaches", a.episode.reaches)?;
        out.set_item("legs", a.legs)?;
        out.set_item("hits", a.hits)?;
        out.set_item("steps", a.steps)?;
        Ok(out)
    }

    /// A motion table as a controller (a learner's: each of the 256 input states' motion
    /// code, 0–7), evaluated as `evaluate` evaluates a PLA's, under the name `table`.
    fn evaluate_table<'py>(
        &self,
        py: Python<'py>,
        table: PyReadonlyArray1<'py, u8>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let table = table.as_array();
        let table: [u8; 256] = table
            .iter()
            .copied()
            .collect::<Vec<u8>>()
            .try_into()
            .map_err(|t: Vec<u8>| {
                bad(
                    "table",
                    format!("256 motion codes expected, found {}", t.len()),
                )
            })?;
        if let Some(x) = table.iter().position(|&m| m > 7) {
            return Err(bad(
                "table",
                format!("state {x}: {} is not a motion code (0–7)", table[x]),
            ));
        }
        self.run_json(py, "table", task::Controller::from_table(table))
    }

    /// Many controllers at once: `bits` is an (N, 950) numpy array of bool, each row a
    /// controller's architecture bits. Evaluated in parallel on `threads` threads (every core
    /// by default) with the GIL released; the result is the same on any number of threads.
    /// Returns a dict of numpy arrays of length N: `reaches`, `legs`, `steps`, `fitness`,
    /// `leg_steps`, `distance`, `input_states`, and `outcome`, a list of str.
    #[pyo3(signature = (bits, threads = None))]
    fn evaluate_batch<'py>(
        &self,
        py: Python<'py>,
        bits: PyReadonlyArray2<'py, bool>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let array = bits.as_array();
        if array.ncols() != BITS {
            return Err(bad(
                "bits",
                format!(
                    "each row must hold {BITS} architecture bits, found {}",
                    array.ncols()
                ),
            ));
        }
        let tables = array
            .rows()
            .into_iter()
            .map(|row| {
                let pla = Controller::pla_of_bits(row.iter().copied())?;
                Ok(Controller::new("bits".into(), pla)?.table)
            })
            .collect::<PyResult<Vec<_>>>()?;
        let pool = pool(threads)?;
        let task = Arc::clone(&self.task);
        let rows: Vec<WorldAssessment> =
            py.detach(move || pool.install(|| assess::batch(&task, &tables)));
        let column =
            |f: &dyn Fn(&WorldAssessment) -> f64| -> Vec<f64> { rows.iter().map(f).collect() };
        let out = PyDict::new(py);
        let count = |f: fn(&WorldAssessment) -> u64| -> Vec<u64> { rows.iter().map(f).collect() };
        out.set_item(
            "reaches",
            PyArray1::from_vec(py, count(|a| a.episode.reaches.into())),
        )?;
        out.set_item("legs", PyArray1::from_vec(py, count(|a| a.legs.into())))?;
        out.set_item("steps", PyArray1::from_vec(py, count(|a| a.episode.steps)))?;
        out.set_item(
            "leg_steps",
            PyArray1::from_vec(py, count(|a| a.episode.leg_steps.into())),
        )?;
        out.set_item(
            "input_states",
            PyArray1::from_vec(py, count(|a| a.sensed.count() as u64)),
        )?;
        out.set_item(
            "fitness",
            PyArray1::from_vec(py, column(&|a| a.episode.fitness)),
        )?;
        out.set_item(
            "distance",
            PyArray1::from_vec(py, column(&|a| a.episode.distance)),
        )?;
        let outcomes: Vec<&str> = rows.iter().map(|a| a.episode.outcome.as_str()).collect();
        out.set_item("outcome", outcomes)?;
        Ok(out)
    }

    fn __repr__(&self) -> String {
        format!("Task({:?})", self.task.world().name)
    }
}
