//! # gatebot-python
//!
//! The `gatebot._gatebot` extension module: gatebot's worlds, controllers, tasks, evolution,
//! a leg driven a motion at a time and N legs stepped together, for Python (PyO3; built into
//! the `gatebot` wheel by maturin). The Python package `gatebot` (in `python/`) re-exports it
//! and adds the Gymnasium environment `gatebot/Navigate-v0` and its vector environment.
//!
//! Everything here is a thin layer over the core: a number Python sees is the number the CLI
//! prints, computed by the same functions (`gatebot run --json` is
//! [`gatebot_render::text::run_json`] of a [`WorldAssessment`], `gatebot evolve` is a
//! [`RunSpec`]'s evolution). Bad input raises `ValueError` with the CLI's one-line message
//! (without its `gatebot: ` prefix), never a panic.
//!
//! [`WorldAssessment`]: gatebot_core::experiments::assess::WorldAssessment
//! [`RunSpec`]: gatebot_core::learn::run::RunSpec

use gatebot_core::sim::robot::Motion;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

mod controller;
mod evolve;
mod leg;
mod legs;
mod task;
mod world;

/// A `ValueError` with the message `source: message`, as the CLI prints bad input.
fn bad(source: impl std::fmt::Display, message: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{source}: {message}"))
}

/// A file's text, or a `ValueError` naming the file.
fn read_text(path: &str) -> PyResult<String> {
    std::fs::read_to_string(path).map_err(|e| bad(path, e))
}

/// `text` itself when it reads as TOML text (it has a line break or an `=`), else the text
/// of the file it names, with the name to report errors under.
fn toml_or_file(text: &str) -> PyResult<(String, String)> {
    if text.contains(['\n', '=']) {
        Ok(("<text>".into(), text.to_string()))
    } else {
        Ok((text.to_string(), read_text(text)?))
    }
}

/// A JSON value as the Python object `json.loads` would make of it.
fn to_py<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => u.into_pyobject(py)?.into_any(),
            (None, Some(i)) => i.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(fields) => {
            let dict = PyDict::new(py);
            for (k, v) in fields {
                dict.set_item(k, to_py(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// A rayon pool of `threads` workers, or one per core for `None`.
fn pool(threads: Option<usize>) -> PyResult<rayon::ThreadPool> {
    if threads == Some(0) {
        return Err(bad("threads", "must be at least 1"));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| bad("threads", e))
}

#[pymodule]
fn _gatebot(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", gatebot_core::VERSION)?;
    m.add("RESTARTS", gatebot_core::sim::world::RESTARTS)?;
    m.add("ARCHITECTURE_BITS", controller::BITS)?;
    let motions: Vec<&str> = Motion::ALL.iter().map(|m| m.name()).collect();
    m.add("MOTIONS", PyTuple::new(m.py(), motions)?)?;
    m.add_class::<world::World>()?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<task::Task>()?;
    m.add_class::<leg::Leg>()?;
    m.add_class::<legs::Legs>()?;
    m.add_function(wrap_pyfunction!(world::generate_world, m)?)?;
    m.add_function(wrap_pyfunction!(world::builtin_worlds, m)?)?;
    m.add_function(wrap_pyfunction!(evolve::evolve, m)?)?;
    Ok(())
}
