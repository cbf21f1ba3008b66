//! `gatebot evolve`: the main job. Evolves a controller, with a progress bar on a terminal, a
//! checkpoint after every generation, and `run.json`, `best.json` and `generations.csv` in the
//! run directory.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context as _;
use gatebot_core::learn::evolve::{Evolution, State};
use gatebot_core::learn::run::{
    CHECKPOINT, CheckpointFile, GENERATED_DIR, RunSpec, Training, kept,
};
use gatebot_core::sim::task::{Controller, Trajectory};
use gatebot_core::sim::world::RESTARTS;
use gatebot_core::sim::worldgen;
use gatebot_render::text;
use indicatif::{ProgressBar, ProgressStyle};

use crate::args::EvolveArgs;
use crate::figures;
use crate::files::{OutDir, create_dir, write_atomic};
use crate::input::{
    BadInput, bad, load_config, load_generated_config, load_recipe, load_world, load_world_list,
    parse_legs, read_json, validate_config,
};

pub fn evolve(args: &EvolveArgs) -> anyhow::Result<()> {
    let legs = parse_legs(args.drawn.legs.as_deref())?;
    let (spec, resumed) = match &args.resume {
        Some(dir) => {
            let mut file = read_checkpoint(dir)?;
            if let Some(g) = args.generations {
                extend(&mut file, g)?;
            }
            (file.run, Some(file.state))
        }
        None => {
            let mut config = if args.worlds.as_deref() == Some("generated") {
                load_generated_config(args.config.as_ref())?
            } else {
                load_config(args.config.as_ref())?
            };
            if let Some(g) = args.generations {
                config.ga.generations = g;
            }
            if let Some(level) = args.train_noise {
                config.train.noise = level;
            }
            let source = args
                .config
                .as_ref()
                .map_or("--generations".into(), |p| p.display().to_string());
            validate_config(&config, &source)?;
            let (world, training) = match args.worlds.as_deref() {
                None => (Some(load_world(&args.world)?), None),
                Some("generated") => (
                    None,
                    Some(Training::Generated(load_recipe(args.recipe.as_ref())?)),
                ),
                Some(_) if args.recipe.is_some() => {
                    return bad("--recipe", "goes with --worlds generated only");
                }
                Some(list) => (None, Some(Training::Worlds(load_world_list(list)?))),
            };
            let spec = RunSpec {
                world,
                training,
                seed: args.seed,
                config,
            };
            (spec, None)
        }
    };
    let evolution = match (&args.resume, spec.evolution()) {
        (_, Ok(evolution)) => evolution.with_leg_reuse(!args.no_memo),
        (Some(dir), Err(e)) => {
            return bad(dir.join(CHECKPOINT).display(), format!("run.world: {e}"));
        }
        (None, Err(e)) => return Err(BadInput(e.to_string()).into()),
    };
    let name = spec.name(&evolution);
    let out = match (&args.resume, &args.out) {
        (Some(dir), _) | (None, Some(dir)) => dir.clone(),
        (None, None) => PathBuf::from(format!("runs/{name}-seed{}", spec.seed)),
    };
    let held = match &resumed {
        Some(_) => OutDir::lock(&out)?,
        None => claim_out_dir(&out, args.force)?,
    };
    let run = Run {
        evolution: &evolution,
        spec: &spec,
        name,
        out: held.path(),
        legs,
    };
    let start = match &resumed {
        Some(checkpoint) => match evolution.resume(checkpoint) {
            Ok(state) => Some(state),
            Err(e) => return bad(out.join(CHECKPOINT).display(), e),
        },
        None => None,
    };
    let pool = crate::worker_pool(args.threads)?;
    let started = Instant::now();
    let final_state = pool.install(|| run_with_progress(&run, start))?;
    // the checkpoint keeps the state as it is, so that a resumed run goes on exactly
    write_checkpoint(&run, &final_state, true)?;
    let final_state = pool.install(|| kept(&evolution, final_state));
    let elapsed = started.elapsed().as_secs_f64();

    let summary = write_outputs(&run, &final_state)?;
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&summary)?)?;
    } else {
        let threads = pool.current_num_threads();
        let out = run.out.display().to_string();
        let reused = evolution.reuse_stats();
        let timing = (elapsed, threads);
        let line = text::evolve_line(&spec, &run.name, &final_state, timing, reused, &out);
        outln!("{line}")?;
    }
    Ok(())
}

/// A run in progress: the evolution, what defines it, its name and directory, and the legs
/// its trajectory figure draws.
struct Run<'a> {
    evolution: &'a Evolution,
    spec: &'a RunSpec,
    name: String,
    out: &'a Path,
    legs: gatebot_render::LegSet,
}

impl Run<'_> {
    /// The directory of the generated worlds a run trains in.
    fn worlds_dir(&self) -> PathBuf {
        self.out.join(GENERATED_DIR)
    }

    /// Writes the generated worlds of `state`'s draw as world files, when they are new.
    fn write_worlds(&self, state: &State, written: &mut Option<u32>) -> anyhow::Result<()> {
        let draw = self.evolution.draw_of(state.generation);
        if !self.spec.is_generated() || *written == Some(draw) {
            return Ok(());
        }
        let dir = self.worlds_dir();
        create_dir(&dir)?;
        for task in state.sample.iter() {
            let world = task.world();
            let seed = world.name.trim_start_matches("gen-").parse().unwrap_or(0);
            let text = world.to_toml(&worldgen::header(seed));
            write_atomic(
                &dir.join(format!("{}.toml", world.name)),
                text.as_bytes(),
                false,
            )?;
        }
        *written = Some(draw);
        Ok(())
    }

    /// The generated world files of the run, in the order they were drawn (by seed).
    fn generated_files(&self) -> anyhow::Result<Vec<String>> {
        let dir = self.worlds_dir();
        let entries =
            std::fs::read_dir(&dir).with_context(|| format!("cannot read {}", dir.display()))?;
        let mut seeds: Vec<u64> = entries
            .filter_map(|e| e.ok())
            .filter_map(|e| {
                let name = e.file_name().to_string_lossy().into_owned();
                name.strip_prefix("gen-")?
                    .strip_suffix(".toml")?
                    .parse()
                    .ok()
            })
            .collect();
        seeds.sort_unstable();
        Ok(seeds
            .iter()
            .map(|s| format!("{GENERATED_DIR}/gen-{s}.toml"))
            .collect())
    }
}

/// Claims the run directory: refuses an earlier run, or any file a run writes, unless `force`.
fn claim_out_dir(out: &Path, force: bool) -> anyhow::Result<OutDir> {
    let taken = ["run.json", CHECKPOINT, "best.json"]
        .iter()
        .any(|f| out.join(f).exists());
    if taken && !force {
        return bad(
            out.display(),
            "holds a run already; use --resume to continue it or --force to replace it",
        );
    }
    let held = OutDir::claim(out, &output_files(), force)?;
    // the generated worlds of a replaced run are not this run's
    let worlds = out.join(GENERATED_DIR);
    if worlds.is_dir() {
        std::fs::remove_dir_all(&worlds)
            .with_context(|| format!("cannot remove {}", worlds.display()))?;
    }
    Ok(held)
}

/// Gives the checkpointed run a new generation limit (`--resume DIR --generations N`): the run
/// then ends as one started with that limit would, so the limit must be past the generations
/// done.
fn extend(file: &mut CheckpointFile, generations: u32) -> anyhow::Result<()> {
    let done = file.state.generation + 1;
    if generations <= file.state.generation {
        return bad(
            format!("--generations {generations}"),
            format!("the run has done {done} generations already; give more to extend it"),
        );
    }
    file.run.config.ga.generations = generations;
    validate_config(&file.run.config, "--generations")
}

/// The checkpoint of the run in `dir`, as bad input when this gatebot cannot resume from it.
fn read_checkpoint(dir: &Path) -> anyhow::Result<CheckpointFile> {
    let path = dir.join(CHECKPOINT);
    if !path.exists() {
        return bad(dir.display(), format!("no {CHECKPOINT} to resume from"));
    }
    let file: CheckpointFile = read_json(&path)?;
    match file.check() {
        Ok(()) => Ok(file),
        Err(e) => bad(path.display(), e),
    }
}

/// Runs to the end from generation 0, or from `start` when resuming, writing a checkpoint
/// after every generation.
fn run_with_progress(run: &Run, start: Option<State>) -> anyhow::Result<State> {
    let evolution = run.evolution;
    let generations = evolution.params().generations as u64;
    let bar = ProgressBar::new(generations);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{bar:30}] gen {pos}/{len}  {msg}  {elapsed_precise} ETA {eta}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    bar.set_prefix(format!("evolve {}", run.name));
    let mut failure: Option<anyhow::Error> = None;
    let mut last_sync = Instant::now();
    let mut written = None;
    let mut after = |state: &State| {
        let (best, targets) = (&state.best.1, RESTARTS * state.sample.len());
        bar.set_position(state.generation as u64 + 1);
        bar.set_message(match best.legs {
            Some(legs) => format!(
                "best {legs}/{targets} legs, {} reaches",
                best.episode.reaches
            ),
            None => format!(
                "best {}/{targets} reaches, fitness {:.3}",
                best.episode.reaches, best.episode.fitness
            ),
        });
        // a rename is atomic against a kill; syncing to disk (against power loss) costs
        // milliseconds, so it is done at most once a second
        let durable = last_sync.elapsed().as_secs_f64() >= 1.0;
        if durable {
            last_sync = Instant::now();
        }
        if failure.is_none()
            && let Err(e) = run
                .write_worlds(state, &mut written)
                .and_then(|()| write_checkpoint(run, state, durable))
        {
            failure = Some(e);
        }
    };
    let state = match start {
        Some(state) => {
            after(&state);
            evolution.run_from(state, &mut after)
        }
        None => evolution.run(&mut after),
    };
    bar.finish_and_clear();
    match failure {
        Some(e) => Err(e),
        None => Ok(state),
    }
}

/// The checkpoint, then `generations.csv` and `best.json` as they stand.
fn write_checkpoint(run: &Run, state: &State, durable: bool) -> anyhow::Result<()> {
    let (evolution, out) = (run.evolution, run.out);
    let file = CheckpointFile::new(run.spec.clone(), state.checkpoint(evolution.seed()));
    let mut text = serde_json::to_string(&file)?;
    text.push('\n');
    write_atomic(&out.join(CHECKPOINT), text.as_bytes(), durable)?;
    write_atomic(
        &out.join("generations.csv"),
        state.generations_csv().as_bytes(),
        false,
    )?;
    write_atomic(
        &out.join("best.json"),
        run.spec.best_file(&run.name, state).to_json().as_bytes(),
        false,
    )?;
    figures::write_curve(out, &state.history, false)
}

/// `best.json` (the kept controller), the figures, the report and `run.json`.
fn write_outputs(run: &Run, state: &State) -> anyhow::Result<serde_json::Value> {
    let best = run.spec.best_file(&run.name, state);
    write_atomic(&run.out.join("best.json"), best.to_json().as_bytes(), true)?;
    let generated = if run.spec.is_generated() {
        run.generated_files()?
    } else {
        Vec::new()
    };
    let summary = run
        .spec
        .run_json(&run.name, run.evolution, state, &output_files(), &generated);
    write_figures(run, state, &summary)?;
    let mut text = serde_json::to_string_pretty(&summary)?;
    text.push('\n');
    write_atomic(&run.out.join("run.json"), text.as_bytes(), true)?;
    Ok(summary)
}

/// Every file a run writes, in the order the summary names them.
fn output_files() -> Vec<&'static str> {
    let mut files = vec!["run.json", "best.json", "generations.csv", CHECKPOINT];
    files.extend(figures::TRAJECTORY);
    files.extend(figures::CURVE);
    files.extend(figures::MAP);
    files.push(figures::REPORT);
    files
}

/// The best individual's episode replayed and drawn, the curve, the map and the report; in
/// many worlds, the episode in the first world of the last draw.
fn write_figures(run: &Run, state: &State, summary: &serde_json::Value) -> anyhow::Result<()> {
    let out = run.out;
    let task = &state.sample[0];
    let controller = Controller::from_pla(&state.best.0).expect("individuals are robot-sized");
    let mut trajectory = Trajectory::default();
    task.run(&controller, &mut trajectory);
    let name = format!("best of generation {}", state.best.2);
    figures::write_trajectory(out, task, &trajectory, &name, run.legs)?;
    figures::write_curve(out, &state.history, true)?;
    let sensed = task.states_sensed(&controller);
    let world = &task.world().name;
    figures::write_map(out, controller.table(), Some((&sensed, world)))?;
    let mut report = gatebot_render::Report::new(task, &trajectory, &name, controller.table());
    report.sensed = Some(&sensed);
    report.history = &state.history;
    report.seed = Some(run.evolution.seed());
    report.config = gatebot_render::config_pairs(&summary["config"]);
    report.legs = run.legs;
    figures::write_report(out, &report)
}
