//! `gatebot evolve`: the main job. Evolves a controller, with a progress bar on a terminal, a
//! checkpoint after every generation, and `run.json`, `best.json` and `generations.csv` in the
//! run directory.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context as _;
use gatebot_core::ehw::pla::ControllerFile;
use gatebot_core::learn::evolve::{Evolution, State};
use gatebot_core::learn::run::{CheckpointFile, RunSpec, Training, kept};
use gatebot_core::sim::task::{Controller, Trajectory};
use gatebot_core::sim::world::RESTARTS;
use gatebot_core::sim::worldgen;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use crate::args::EvolveArgs;
use crate::figures;
use crate::files::{create_dir, write_atomic};
use crate::input::{
    BadInput, bad, load_config, load_recipe, load_world, load_world_list, read_json,
    validate_config,
};

/// The checkpoint file in a run directory.
const CHECKPOINT: &str = "checkpoint.json";
/// The folder of a run directory that holds the generated worlds it trains in.
const GENERATED_DIR: &str = "worlds";

pub fn evolve(args: &EvolveArgs) -> anyhow::Result<()> {
    let (spec, resumed) = match &args.resume {
        Some(dir) => {
            let file = read_checkpoint(dir)?;
            (file.run, Some(file.state))
        }
        None => {
            let mut config = load_config(args.config.as_ref())?;
            if let Some(g) = args.generations {
                config.ga.generations = g;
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
        (_, Ok(evolution)) => evolution,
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
    let run = Run {
        evolution: &evolution,
        spec: &spec,
        name,
        out: &out,
    };
    let start = match &resumed {
        Some(checkpoint) => match evolution.resume(checkpoint) {
            Ok(state) => Some(state),
            Err(e) => return bad(out.join(CHECKPOINT).display(), e),
        },
        None => None,
    };
    if start.is_none() {
        prepare_out_dir(&out, args.force)?;
    }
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
        print_summary(&run, &final_state, elapsed, pool.current_num_threads())?;
    }
    Ok(())
}

/// A run in progress: the evolution, what defines it, its name and directory.
struct Run<'a> {
    evolution: &'a Evolution,
    spec: &'a RunSpec,
    name: String,
    out: &'a Path,
}

impl Run<'_> {
    /// The directory of the generated worlds a run trains in.
    fn worlds_dir(&self) -> PathBuf {
        self.out.join(GENERATED_DIR)
    }

    /// Whether the run trains in generated worlds.
    fn is_generated(&self) -> bool {
        matches!(self.spec.training, Some(Training::Generated(_)))
    }

    /// Writes the generated worlds of `state`'s draw as world files, when they are new.
    fn write_worlds(&self, state: &State, written: &mut Option<u32>) -> anyhow::Result<()> {
        let draw = self.evolution.draw_of(state.generation);
        if !self.is_generated() || *written == Some(draw) {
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

    /// What run.json says of the training worlds, beyond one world.
    fn training(&self, state: &State) -> anyhow::Result<serde_json::Value> {
        Ok(match &self.spec.training {
            None => serde_json::Value::Null,
            Some(Training::Worlds(list)) => json!({
                "kind": "worlds",
                "worlds": list.iter().map(|w| &w.spec).collect::<Vec<_>>(),
            }),
            Some(Training::Generated(recipe)) => json!({
                "kind": "generated",
                "recipe": recipe,
                "worlds_per_draw": self.spec.config.train.worlds,
                "redraw_every": self.spec.config.train.redraw_every,
                "draws": self.evolution.draw_of(state.generation) + 1,
                "held_out_seeds_from": worldgen::HELD_OUT,
                "chosen_by": format!(
                    "the {} validation worlds, among the best of every draw",
                    gatebot_core::learn::evolve::VALIDATION_WORLDS
                ),
                "worlds": self.generated_files()?,
            }),
        })
    }
}

/// Refuses to overwrite an earlier run unless `force`.
fn prepare_out_dir(out: &Path, force: bool) -> anyhow::Result<()> {
    let taken = ["run.json", CHECKPOINT, "best.json"]
        .iter()
        .any(|f| out.join(f).exists());
    if taken && !force {
        return bad(
            out.display(),
            "holds a run already; use --resume to continue it or --force to replace it",
        );
    }
    // the generated worlds of a replaced run are not this run's
    let worlds = out.join(GENERATED_DIR);
    if worlds.is_dir() {
        std::fs::remove_dir_all(&worlds)
            .with_context(|| format!("cannot remove {}", worlds.display()))?;
    }
    create_dir(out)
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
        best_file(run, state).to_json().as_bytes(),
        false,
    )?;
    figures::write_curve(out, &state.history, false)
}

fn best_file(run: &Run, state: &State) -> ControllerFile {
    let (pla, scored, generation) = &state.best;
    let eval = &scored.episode;
    let extra = json!({
        "world": run.name,
        "worlds": state.sample.len(),
        "seed": run.evolution.seed(),
        "generation": generation,
        "fitness": eval.fitness,
        "reaches": eval.reaches,
        "steps": eval.steps,
        "outcome": eval.outcome.as_str(),
        "legs": scored.legs,
        "gatebot_version": gatebot_core::VERSION,
    });
    let serde_json::Value::Object(extra) = extra else {
        unreachable!("json! of an object")
    };
    ControllerFile::new(pla, extra)
}

/// `best.json` (the kept controller), the figures, the report and `run.json`.
fn write_outputs(run: &Run, state: &State) -> anyhow::Result<serde_json::Value> {
    write_atomic(
        &run.out.join("best.json"),
        best_file(run, state).to_json().as_bytes(),
        true,
    )?;
    let (spec, out) = (run.spec, run.out);
    let (_, scored, best_generation) = &state.best;
    let eval = &scored.episode;
    let last = state.history.last().expect("at least one generation");
    let targets = RESTARTS * state.sample.len();
    let mut summary = json!({
        "format": "gatebot-run",
        "gatebot_version": gatebot_core::VERSION,
        "world": run.name,
        "world_source": spec.world.as_ref().map(|w| &w.spec),
        "seed": spec.seed,
        "config": spec.config,
        "summary": {
            "solved": eval.reaches as usize == targets,
            "generations": state.generation + 1,
            "best_generation": best_generation,
            "reaches": eval.reaches,
            "steps": eval.steps,
            "outcome": eval.outcome.as_str(),
            "fitness": eval.fitness,
            "legs": scored.legs,
            "score": scored.score,
            "evaluations": last.evaluations,
            "robot_steps": last.robot_steps,
        },
        "files": output_files(),
    });
    if spec.training.is_some() {
        // many worlds: reaches, legs, fitness and score are summed over the worlds the best
        // is scored in (the listed ones; for generated worlds, the validation worlds)
        summary["training"] = run.training(state)?;
        summary["summary"]["worlds"] = json!(state.sample.len());
        summary["summary"]["targets"] = json!(targets);
        summary["summary"]["scored_in"] = json!(
            state
                .sample
                .iter()
                .map(|t| &t.world().name)
                .collect::<Vec<_>>()
        );
    }
    write_figures(run, state, &summary)?;
    let mut text = serde_json::to_string_pretty(&summary)?;
    text.push('\n');
    write_atomic(&out.join("run.json"), text.as_bytes(), true)?;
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
    figures::write_trajectory(out, task, &trajectory, &name)?;
    figures::write_curve(out, &state.history, true)?;
    let sensed = task.states_sensed(&controller);
    let world = &task.world().name;
    figures::write_map(out, controller.table(), Some((&sensed, world)))?;
    let mut report = gatebot_render::Report::new(task, &trajectory, &name, controller.table());
    report.sensed = Some(&sensed);
    report.history = &state.history;
    report.seed = Some(run.evolution.seed());
    report.config = gatebot_render::config_pairs(&summary["config"]);
    figures::write_report(out, &report)
}

fn print_summary(run: &Run, state: &State, seconds: f64, threads: usize) -> anyhow::Result<()> {
    let (_, scored, generation) = &state.best;
    let eval = &scored.episode;
    let last = state.history.last().expect("at least one generation");
    let worlds = state.sample.len();
    let targets = RESTARTS * worlds;
    let result = if worlds > 1 {
        let scored_in = if run.is_generated() {
            "validation worlds (never trained in), which chose it among the best of every draw"
        } else {
            "training worlds"
        };
        format!(
            "(generation {generation}) completes {} of the {targets} legs of the {worlds} \
             {scored_in}, driven on their own, and reaches {} of their targets in episodes",
            scored.legs.map_or("?".into(), |l| l.to_string()),
            eval.reaches,
        )
    } else if eval.reaches as usize == RESTARTS {
        format!(
            "reached all {RESTARTS} targets at generation {generation}, in {} steps",
            eval.steps
        )
    } else {
        format!(
            "did not reach all targets in {} generations; the best (generation {generation}) \
             reached {} of {RESTARTS} and then was {} after {} steps",
            state.generation + 1,
            eval.reaches,
            match eval.outcome.as_str() {
                "hit" => "hit an obstacle",
                "stuck" => "stuck",
                other => other,
            },
            eval.steps
        )
    };
    let legs = match scored.legs {
        Some(l) if worlds == 1 => format!("; {l}/{RESTARTS} legs driven on their own"),
        _ => String::new(),
    };
    let place = match &run.spec.training {
        None => format!("on {}", run.name),
        Some(Training::Worlds(list)) => format!("in {} worlds at once", list.len()),
        Some(Training::Generated(_)) => format!(
            "in generated worlds, {} at a time, drawn afresh every {} generations",
            run.spec.config.train.worlds, run.spec.config.train.redraw_every
        ),
    };
    let worlds_dir = if run.is_generated() {
        format!(", the training worlds ({GENERATED_DIR}/)")
    } else {
        String::new()
    };
    outln!(
        "Evolved {place} (seed {}): the best controller {result} (fitness {:.4}{legs}). \
         {} episodes, {} robot steps, {seconds:.1} s on {threads} thread{}. \
         Wrote {dir}/: run.json, best.json, generations.csv, {CHECKPOINT}, the pictures \
         (trajectory, fitness, map){worlds_dir} and report.html.",
        run.evolution.seed(),
        eval.fitness,
        last.evaluations,
        last.robot_steps,
        if threads == 1 { "" } else { "s" },
        dir = run.out.display(),
    )
}
