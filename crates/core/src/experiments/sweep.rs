//! A parameter sweep (`gatebot sweep --config-grid FILE`): evolution over seeds × built-in
//! worlds × every combination of the `[model]` and `[ga]` values a grid lists, as a plan of
//! independent jobs of the same kind as a reproduction's, so that `gatebot job` and the Slurm
//! arrays run it too. A grid is TOML:
//!
//! ```toml
//! seeds = 3                     # seeds 1 to 3, or a list: [1, 5, 9]
//! worlds = ["convex", "concave"]
//! generations = 200             # optional: the GA's default otherwise
//! [ga]
//! population = [20, 40]
//! [model]
//! ir_range = [0.2, 0.3]
//! ```
//!
//! Each point's parameters go through the run configuration's own reader, so a value out of
//! range is refused with the same message as in `--config`.

use serde::{Deserialize, Serialize};

use crate::error::FieldError;
use crate::experiments::reproduce::{self, Experiment, SeedRun};
use crate::learn::evolve::State;
use crate::learn::params::{ConfigError, GaParams, RunConfig};
use crate::sim::params::ModelParams;
use crate::sim::task::Task;
use crate::sim::world::{self, World};

/// Most runs of a sweep.
pub const MAX_RUNS: usize = 100_000;

/// One swept parameter: `ga.population`, and its values as TOML writes them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// `model.KEY` or `ga.KEY`.
    pub name: String,
    /// Its values, each as TOML text (`20`, `0.3`, `"paper"`).
    pub values: Vec<String>,
}

/// A sweep's grid, as its file gives it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// The seeds every point runs with.
    pub seeds: Vec<u64>,
    /// The built-in worlds every point evolves in, one run each.
    pub worlds: Vec<String>,
    /// Most generations of each run, if not the GA's default.
    pub generations: Option<u32>,
    /// The swept parameters, in the file's order.
    pub axes: Vec<Axis>,
}

/// The grid file's shape, before its values are checked.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GridFile {
    seeds: Seeds,
    worlds: Vec<String>,
    generations: Option<u32>,
    #[serde(default)]
    model: toml::Table,
    #[serde(default)]
    ga: toml::Table,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Seeds {
    Count(u64),
    List(Vec<u64>),
}

impl Grid {
    /// Reads a grid file: every field checked, every point's configuration read as
    /// `--config` reads one.
    pub fn from_toml(text: &str) -> Result<Self, FieldError> {
        let file: GridFile = toml::from_str(text)
            .map_err(|e| FieldError::new("grid", e.message().trim().replace('\n', " ")))?;
        let seeds = match file.seeds {
            Seeds::Count(n) if (1..=1000).contains(&n) => (1..=n).collect(),
            Seeds::Count(_) => return Err(FieldError::new("seeds", "must be 1 to 1000")),
            Seeds::List(list) => list,
        };
        let mut distinct = seeds.clone();
        distinct.sort_unstable();
        distinct.dedup();
        if seeds.is_empty() || distinct.len() != seeds.len() {
            return Err(FieldError::new(
                "seeds",
                "must be one or more different seeds",
            ));
        }
        if file.worlds.is_empty() {
            return Err(FieldError::new(
                "worlds",
                "must name one or more built-in worlds",
            ));
        }
        for (k, w) in file.worlds.iter().enumerate() {
            if world::builtin(w).is_none() {
                return Err(FieldError::new(
                    format!("worlds[{k}]"),
                    format!("{w:?} is not a built-in world (`gatebot worlds` lists them)"),
                ));
            }
        }
        let mut axes = Vec::new();
        for (table, entries) in [("model", &file.model), ("ga", &file.ga)] {
            for (key, value) in entries {
                let name = format!("{table}.{key}");
                let values = match value {
                    toml::Value::Array(values) if !values.is_empty() => values,
                    _ => {
                        return Err(FieldError::new(
                            name,
                            "must be a list of the values to sweep, e.g. [20, 40]",
                        ));
                    }
                };
                axes.push(Axis {
                    name,
                    values: values.iter().map(toml::Value::to_string).collect(),
                });
            }
        }
        let grid = Grid {
            seeds,
            worlds: file.worlds,
            generations: file.generations,
            axes,
        };
        if grid.runs() > MAX_RUNS {
            return Err(FieldError::new(
                "grid",
                format!("makes {} runs, more than {MAX_RUNS}", grid.runs()),
            ));
        }
        for point in grid.points() {
            grid.config(&point)?;
        }
        Ok(grid)
    }

    /// Every combination of the axes' values (the last axis changing fastest): per axis, the
    /// index of its value.
    pub fn points(&self) -> Vec<Vec<usize>> {
        let mut points = vec![Vec::new()];
        for axis in &self.axes {
            points = points
                .into_iter()
                .flat_map(|p| {
                    (0..axis.values.len()).map(move |v| {
                        let mut q = p.clone();
                        q.push(v);
                        q
                    })
                })
                .collect();
        }
        points
    }

    /// Runs of the sweep: points × worlds × seeds.
    pub fn runs(&self) -> usize {
        let points: usize = self.axes.iter().map(|a| a.values.len()).product();
        points * self.worlds.len() * self.seeds.len()
    }

    /// The run configuration of `point`: the defaults with its values, as `--config` reads
    /// them; an error names the axis.
    pub fn config(&self, point: &[usize]) -> Result<RunConfig, FieldError> {
        let mut model = String::from("[model]\n");
        let mut ga = String::from("[ga]\n");
        if let Some(g) = self.generations {
            ga.push_str(&format!("generations = {g}\n"));
        }
        for (axis, &v) in self.axes.iter().zip(point) {
            let (table, key) = axis.name.split_once('.').expect("axes are TABLE.KEY");
            let line = format!("{key} = {}\n", axis.values[v]);
            if table == "model" {
                model.push_str(&line);
            } else {
                ga.push_str(&line);
            }
        }
        RunConfig::from_toml(&format!("{model}{ga}")).map_err(|e| {
            let what = point_text(self, point);
            match e {
                ConfigError::Param(p) => {
                    FieldError::new(p.field, format!("{} (at {what})", p.reason))
                }
                other => FieldError::new(what, other.to_string()),
            }
        })
    }

    /// Every run of the sweep, numbered as its job array numbers them: per point, per world,
    /// per seed.
    pub fn jobs(&self) -> Result<Vec<SweepDef>, FieldError> {
        let mut jobs = Vec::new();
        for point in self.points() {
            let config = self.config(&point)?;
            for w in &self.worlds {
                for &seed in &self.seeds {
                    jobs.push(SweepDef {
                        model_version: crate::MODEL_VERSION,
                        point: point.clone(),
                        values: point_values(self, &point),
                        world: w.clone(),
                        world_text: world::builtin(w).expect("checked").into(),
                        model: config.model,
                        ga: config.ga,
                        seed,
                    });
                }
            }
        }
        Ok(jobs)
    }
}

/// `ga.population = 20, model.ir_range = 0.3`.
fn point_text(grid: &Grid, point: &[usize]) -> String {
    point_values(grid, point)
        .iter()
        .map(|(n, v)| format!("{n} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The (axis, value) pairs of `point`.
fn point_values(grid: &Grid, point: &[usize]) -> Vec<(String, String)> {
    grid.axes
        .iter()
        .zip(point)
        .map(|(a, &v)| (a.name.clone(), a.values[v].clone()))
        .collect()
}

/// What defines one run of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepDef {
    /// The model version it was made with.
    pub model_version: u32,
    /// Per axis, the index of its value.
    pub point: Vec<usize>,
    /// Per axis, its name and value.
    pub values: Vec<(String, String)>,
    /// The built-in world's name.
    pub world: String,
    /// Its TOML.
    pub world_text: String,
    /// The robot model of the point.
    pub model: ModelParams,
    /// The GA of the point.
    pub ga: GaParams,
    /// The seed.
    pub seed: u64,
}

impl SweepDef {
    /// Its result's file name in `jobs/`.
    pub fn file_name(&self) -> String {
        let point: Vec<String> = self.point.iter().map(usize::to_string).collect();
        format!("p{}-{}-seed{}.json", point.join("."), self.world, self.seed)
    }

    /// Runs the evolution, calling `after` after every generation.
    pub fn run(&self, after: impl FnMut(&State)) -> Result<SeedRun, FieldError> {
        let world = World::from_toml(&self.world_text, &self.world, &self.model)?;
        let task = Task::new(world, self.model)?;
        let experiment = Experiment {
            name: self.file_name().trim_end_matches(".json").into(),
            world: self.world.clone(),
            also: Vec::new(),
            what: String::new(),
            ga: self.ga,
            generated: None,
            noise: 0.0,
        };
        reproduce::evolve_seed(&task, Vec::new(), &experiment, self.seed, true, after)
    }
}

/// A finished run of a sweep, as `jobs/` keeps it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepJob {
    /// What defines it.
    pub definition: SweepDef,
    /// What it found.
    pub run: SeedRun,
}

/// A sweep's plan, stored in `plan.json`: its grid file's text.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepPlan {
    /// `gatebot-sweep-plan`.
    pub format: String,
    /// The plan file's version, 1.
    pub version: u32,
    /// The grid file, as it was given.
    pub grid: String,
}

impl SweepPlan {
    /// The `format` of a sweep's plan file.
    pub const FORMAT: &'static str = "gatebot-sweep-plan";

    /// The plan of the grid file `text`.
    pub fn new(text: &str) -> Self {
        Self {
            format: Self::FORMAT.into(),
            version: 1,
            grid: text.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GRID: &str = "seeds = 2\nworlds = [\"convex\"]\ngenerations = 3\n\
                        [ga]\npopulation = [10, 12]\nselection = [\"paper\", \"leg-credit\"]\n\
                        [model]\nmax_steps = [300]\n";

    #[test]
    fn a_grid_is_every_combination_of_its_values_by_world_and_seed() {
        let grid = Grid::from_toml(GRID).unwrap();
        assert_eq!(grid.seeds, [1, 2]);
        let names: Vec<&str> = grid.axes.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(names, ["model.max_steps", "ga.population", "ga.selection"]);
        assert_eq!(grid.points().len(), 4);
        assert_eq!(grid.runs(), 8);
        let jobs = grid.jobs().unwrap();
        assert_eq!(jobs.len(), 8);
        assert_eq!(jobs[0].ga.population, 10);
        assert_eq!(jobs[0].ga.generations, 3);
        assert_eq!(jobs[0].model.max_steps, 300);
        assert_eq!(jobs[7].ga.population, 12);
        assert_eq!(jobs[7].seed, 2);
        let mut files: Vec<String> = jobs.iter().map(SweepDef::file_name).collect();
        files.dedup();
        assert_eq!(files.len(), 8, "one file a run");
        // the same run as `evolve` with that configuration would make
        let run = jobs[1].run(|_| {}).unwrap();
        let again = jobs[1].run(|_| {}).unwrap();
        assert_eq!(run, again);
        assert_eq!(run.generations, 3);
    }

    #[test]
    fn a_bad_grid_names_its_field() {
        let cases = [
            ("seeds = 0\nworlds = [\"convex\"]\n", "seeds"),
            ("seeds = [1, 1]\nworlds = [\"convex\"]\n", "seeds"),
            ("seeds = 1\nworlds = [\"nowhere\"]\n", "worlds[0]"),
            (
                "seeds = 1\nworlds = [\"convex\"]\n[ga]\npopulation = 20\n",
                "ga.population",
            ),
            (
                "seeds = 1\nworlds = [\"convex\"]\n[ga]\npopulation = [20, 0]\n",
                "ga.population",
            ),
            (
                "seeds = 1\nworlds = [\"convex\"]\n[ga]\nfrob = [1]\n",
                "ga.frob",
            ),
            ("seeds = 1\nworld = [\"convex\"]\n", "grid"),
        ];
        for (text, field) in cases {
            let e = Grid::from_toml(text).unwrap_err();
            assert!(e.field.contains(field), "{text}: {e:?}");
        }
    }
}
