//! `gatebot.World`: a validated world (paper §2, §7) kept with the TOML text it came from, and
//! `gatebot.generate_world`, the world generator's world of a seed.

use gatebot_core::learn::run::WorldSource;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::world::{self, GROUPS};
use gatebot_core::sim::worldgen::{self, Recipe};
use pyo3::prelude::*;

use crate::{bad, toml_or_file};

/// A world: an arena, its obstacles, the start and the target (SPEC §4's TOML format).
#[pyclass(frozen, module = "gatebot")]
pub struct World {
    pub(crate) source: WorldSource,
    pub(crate) world: world::World,
}

impl World {
    /// The world of `source`, validated for the default robot; refused as the CLI refuses it.
    pub(crate) fn of(source: WorldSource) -> PyResult<Self> {
        let world = source
            .world(&ModelParams::default())
            .map_err(|e| bad(&source.spec, e))?;
        Ok(Self { source, world })
    }
}

#[pymethods]
impl World {
    /// The built-in world `name` (`gatebot.builtin_worlds()` lists them).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        match WorldSource::builtin(name) {
            Some(source) => Self::of(source),
            None => Err(bad(
                format!("world {name}"),
                format!("no such built-in world ({})", world::builtin_names()),
            )),
        }
    }

    /// A world from TOML: the text itself, or the path of a file holding it.
    #[staticmethod]
    fn from_toml(path_or_text: &str) -> PyResult<Self> {
        let (spec, text) = toml_or_file(path_or_text)?;
        let default_name = std::path::Path::new(&spec)
            .file_stem()
            .map_or_else(|| "world".to_string(), |s| s.to_string_lossy().into_owned());
        Self::of(WorldSource {
            spec,
            text,
            default_name,
        })
    }

    /// The world's name.
    #[getter]
    fn name(&self) -> &str {
        &self.world.name
    }

    /// Arena width (x extent), metres.
    #[getter]
    fn width(&self) -> f64 {
        self.world.width
    }

    /// Arena height (y extent), metres.
    #[getter]
    fn height(&self) -> f64 {
        self.world.height
    }

    /// Where every episode starts: `(x, y, heading)`, metres and radians.
    #[getter]
    fn start(&self) -> (f64, f64, f64) {
        let s = self.world.start;
        (s.x, s.y, s.heading)
    }

    /// The target's centre `(x, y)`, metres.
    #[getter]
    fn target(&self) -> (f64, f64) {
        (self.world.target.x, self.world.target.y)
    }

    /// The world's TOML text, as it was given.
    fn to_toml(&self) -> &str {
        &self.source.text
    }

    fn __repr__(&self) -> String {
        format!(
            "World({:?}, {} m × {} m, {} obstacles)",
            self.world.name,
            self.world.width,
            self.world.height,
            self.world.obstacles.len()
        )
    }
}

/// The world the generator makes of `seed` (named `gen-SEED`), from `recipe` (TOML text or a
/// file; the built-in mixture of families without one), as `gatebot worlds generate` writes it.
#[pyfunction]
#[pyo3(signature = (seed, recipe = None))]
pub fn generate_world(seed: u64, recipe: Option<&str>) -> PyResult<World> {
    let recipe = match recipe {
        None => Recipe::mixture(),
        Some(r) => {
            let (spec, text) = toml_or_file(r)?;
            Recipe::from_toml(&text).map_err(|e| bad(spec, e))?
        }
    };
    let model = ModelParams::default();
    let generated = worldgen::generate(&recipe, seed, &model).map_err(|e| bad("recipe", e))?;
    let text = generated.to_toml(&worldgen::header(seed));
    Ok(World {
        source: WorldSource {
            spec: generated.name.clone(),
            text,
            default_name: generated.name.clone(),
        },
        world: generated,
    })
}

/// Every built-in world's name: the paper's, the test worlds and the hand-made held-out ones.
#[pyfunction]
pub fn builtin_worlds() -> Vec<&'static str> {
    GROUPS
        .iter()
        .flat_map(|g| g.worlds.iter().map(|(n, _)| *n))
        .collect()
}
