//! Reading what users write: world files, controller files and run configs. The core parses
//! each; this module reads the files, and every failure is a [`BadInput`] of one line naming
//! the file and the field; the tool exits 2 on it.

use std::path::{Path, PathBuf};

use gatebot_core::ehw::handcoded;
use gatebot_core::ehw::pla::{ControllerFile, Pla};
use gatebot_core::learn::params::RunConfig;
use gatebot_core::learn::run::WorldSource;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::task::{Controller, Task};
use gatebot_core::sim::world::{self, RESTARTS};
use gatebot_core::sim::worldgen::Recipe;
use gatebot_reality::RealityParams;
use gatebot_render::LegSet;
use serde::de::DeserializeOwned;

use crate::kinds;

/// Bad input from the user: printed as one line, exit code 2.
#[derive(Debug)]
pub struct BadInput(pub String);

impl std::fmt::Display for BadInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// `Err(BadInput)` with the message `source: message`.
pub fn bad<T>(
    source: impl std::fmt::Display,
    message: impl std::fmt::Display,
) -> anyhow::Result<T> {
    Err(BadInput(format!("{source}: {message}")).into())
}

/// Largest input file gatebot reads (64 MiB): anything bigger is refused before reading.
const MAX_FILE_BYTES: u64 = 64 << 20;

/// Reads and parses a JSON file the user named (a checkpoint, a plan, a job); either failure
/// is bad input naming the file.
pub fn read_json<T: DeserializeOwned>(path: &Path) -> anyhow::Result<T> {
    let text = read_text(path)?;
    match serde_json::from_str(&text) {
        Ok(v) => Ok(v),
        Err(e) => bad(path.display(), e),
    }
}

/// Reads a text file the user named, as bad input when it cannot be read.
pub fn read_text(path: &Path) -> anyhow::Result<String> {
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) => return bad(path.display(), e),
    };
    if meta.len() > MAX_FILE_BYTES {
        return bad(
            path.display(),
            format!("larger than {MAX_FILE_BYTES} bytes"),
        );
    }
    match std::fs::read_to_string(path) {
        Ok(t) => Ok(t),
        Err(e) => bad(path.display(), e),
    }
}

/// A built-in name, or a path to a TOML file (given with `--world`).
pub fn load_world(spec: &str) -> anyhow::Result<WorldSource> {
    load_world_from_flag(spec, "--world")
}

/// A built-in name, or a path to a TOML file, given with `flag` (named when neither).
pub fn load_world_from_flag(spec: &str, flag: &str) -> anyhow::Result<WorldSource> {
    if let Some(source) = WorldSource::builtin(spec) {
        return Ok(source);
    }
    let path = Path::new(spec);
    if !path.exists() && !spec.contains(['/', '.']) {
        return bad(
            format!("{flag} {spec}"),
            format!(
                "no such file or built-in world ({})",
                world::builtin_names()
            ),
        );
    }
    Ok(WorldSource {
        spec: spec.to_string(),
        text: read_text(path)?,
        default_name: path
            .file_stem()
            .map_or_else(|| "world".to_string(), |s| s.to_string_lossy().into_owned()),
    })
}

/// The task in `source`'s world, as bad input naming the world when it is refused.
pub fn task_in(source: &WorldSource, model: ModelParams) -> anyhow::Result<Task> {
    source.task(model).or_else(|e| bad(&source.spec, e))
}

/// A controller file, or `handcoded`: its file record and PLA. A file of another kind that
/// gatebot knows is named as that kind, with what to give instead.
pub fn load_controller(spec: &str) -> anyhow::Result<(ControllerFile, Pla)> {
    if spec == "handcoded" {
        return Ok(ControllerFile::parse(handcoded::FILE)?);
    }
    let path = Path::new(spec);
    let text = read_text(path)?;
    match ControllerFile::parse(&text) {
        Ok(c) => Ok(c),
        Err(e) => match kinds::not_a_controller(path, &text) {
            Some(kind) => bad(spec, kind),
            None => bad(spec, e),
        },
    }
}

/// A controller the robot can run (8 inputs, 3 outputs), from a file or `handcoded`.
pub fn load_robot_controller(spec: &str) -> anyhow::Result<(ControllerFile, Pla, Controller)> {
    let (file, pla) = load_controller(spec)?;
    match Controller::from_pla(&pla) {
        Ok(c) => Ok((file, pla, c)),
        Err(e) => bad(spec, e),
    }
}

/// The task in the world `spec` (a built-in name or a file) for a robot of `model`.
pub fn load_task(spec: &str, model: ModelParams) -> anyhow::Result<Task> {
    task_in(&load_world(spec)?, model)
}

/// The run configuration: the defaults, or the file's values over them; validated.
pub fn load_config(path: Option<&PathBuf>) -> anyhow::Result<RunConfig> {
    let Some(path) = path else {
        return Ok(RunConfig::default());
    };
    match RunConfig::from_toml(&read_text(path)?) {
        Ok(config) => Ok(config),
        Err(e) => bad(path.display(), e),
    }
}

/// The run configuration of `evolve --worlds generated`: as [`load_config`], with
/// [`gatebot_core::learn::params::GENERATED_GENERATIONS`] where the file's `[ga]` table gives no `generations`.
pub fn load_generated_config(path: Option<&PathBuf>) -> anyhow::Result<RunConfig> {
    let Some(path) = path else {
        return Ok(RunConfig::for_generated_worlds(None)?);
    };
    match RunConfig::for_generated_worlds(Some(&read_text(path)?)) {
        Ok(config) => Ok(config),
        Err(e) => bad(path.display(), e),
    }
}

/// The `[reality]` table of the configuration file, or reality's defaults without one.
pub fn load_reality(path: Option<&PathBuf>) -> anyhow::Result<RealityParams> {
    let Some(path) = path else {
        return Ok(RealityParams::default());
    };
    match RealityParams::from_toml(&read_text(path)?) {
        Ok(params) => Ok(params),
        Err(e) => bad(path.display(), e),
    }
}

/// Checks a configuration that did not come straight from a file (a flag changed it, or a
/// checkpoint holds it); errors name `source` and the field.
pub fn validate_config(config: &RunConfig, source: &str) -> anyhow::Result<()> {
    match config.validate() {
        Ok(()) => Ok(()),
        Err(e) => bad(source, e),
    }
}

/// The worlds of a `--worlds` list: comma-separated built-in names, TOML files and
/// directories (every `*.toml` in one, by name).
pub fn load_world_list(list: &str) -> anyhow::Result<Vec<WorldSource>> {
    let mut worlds = Vec::new();
    for item in list.split(',').map(str::trim) {
        if item.is_empty() {
            return bad(
                format!("--worlds {list}"),
                "an empty name in the list (write A,B,C)",
            );
        }
        let dir = Path::new(item);
        if !dir.is_dir() {
            worlds.push(load_world_from_flag(item, "--worlds")?);
            continue;
        }
        let entries = match std::fs::read_dir(dir) {
            Ok(e) => e,
            Err(e) => return bad(dir.display(), e),
        };
        let mut files: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        if files.is_empty() {
            return bad(dir.display(), "holds no .toml world file");
        }
        files.sort();
        for f in files {
            worlds.push(load_world(&f.display().to_string())?);
        }
    }
    Ok(worlds)
}

/// The world generator's recipe: the built-in mixture ([`Recipe::mixture`]), or the file's
/// values over the defaults; validated.
pub fn load_recipe(path: Option<&PathBuf>) -> anyhow::Result<Recipe> {
    let Some(path) = path else {
        return Ok(Recipe::mixture());
    };
    match Recipe::from_toml(&read_text(path)?) {
        Ok(recipe) => Ok(recipe),
        Err(e) => bad(path.display(), e),
    }
}

/// The output directory of `command` (`map`, `minimize`) for the controller `spec`: `--out`
/// when given, else `runs/COMMAND-NAME/`, NAME being `handcoded` or the file's stem after its
/// directory's name (`runs/convex-seed1/best.json` is `convex-seed1-best`).
pub fn out_dir_for(out: Option<&PathBuf>, command: &str, spec: &str) -> PathBuf {
    if let Some(dir) = out {
        return dir.clone();
    }
    let path = Path::new(spec);
    let stem = path
        .file_stem()
        .map_or_else(|| "controller".into(), |s| s.to_string_lossy().into_owned());
    let name = match path.parent().and_then(Path::file_name) {
        Some(dir) => format!("{}-{stem}", dir.to_string_lossy()),
        None => stem,
    };
    PathBuf::from(format!("runs/{command}-{name}"))
}

/// The legs of `--legs SPEC`: comma-separated leg numbers and ranges `A-B`, each in 1..=64
/// (as the trajectory figure numbers them); no flag, every leg.
pub fn parse_legs(spec: Option<&str>) -> anyhow::Result<LegSet> {
    let Some(spec) = spec else {
        return Ok(LegSet::ALL);
    };
    let flag = format!("--legs {spec}");
    let number = |s: &str| match s.trim().parse::<u32>() {
        Ok(n) if (1..=RESTARTS as u32).contains(&n) => Ok(n),
        Ok(n) => bad(&flag, format!("leg {n} is not in 1-{RESTARTS}")),
        Err(_) => bad(
            &flag,
            format!(
                "`{}` is not a leg number (legs are 1 to {RESTARTS})",
                s.trim()
            ),
        ),
    };
    let mut legs = LegSet::NONE;
    for item in spec.split(',') {
        if item.trim().is_empty() {
            return bad(&flag, "an empty item in the list (write e.g. 1-8,55)");
        }
        let (first, last) = match item.split_once('-') {
            Some((a, b)) => (number(a)?, number(b)?),
            None => {
                let n = number(item)?;
                (n, n)
            }
        };
        if first > last {
            return bad(&flag, format!("the range {} runs backwards", item.trim()));
        }
        for n in first..=last {
            legs = legs.with(n).expect("checked to be in 1..=64");
        }
    }
    Ok(legs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leg_specs_parse_to_their_legs() {
        let legs = parse_legs(Some("1-8, 55")).unwrap();
        assert_eq!(legs.to_string(), "1–8, 55");
        assert_eq!(parse_legs(None).unwrap(), LegSet::ALL);
        assert_eq!(parse_legs(Some("64")).unwrap().to_string(), "64");
        for bad in ["", "0", "65", "1,,2", "8-1", "a", "1-", "-3", "1-2-3"] {
            let e = parse_legs(Some(bad)).unwrap_err();
            let text = e.downcast_ref::<BadInput>().expect("bad input").0.clone();
            assert!(text.starts_with(&format!("--legs {bad}: ")), "{text}");
        }
    }
}
