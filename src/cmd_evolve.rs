//! `gatebot evolve`: the main job. Evolves a controller, with a progress bar on a terminal, a
//! checkpoint after every generation, and `run.json`, `best.json` and `generations.csv` in the
//! run directory.

use std::path::{Path, PathBuf};
use std::time::Instant;

use gatebot_core::evolve::{Checkpoint, Evolution, State};
use gatebot_core::params::RunConfig;
use gatebot_core::pla::ControllerFile;
use gatebot_core::task::{Controller, Task, Trajectory};
use gatebot_core::world::RESTARTS;
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use serde_json::json;

use crate::args::EvolveArgs;
use crate::figures;
use crate::files::{create_dir, write_atomic};
use crate::input::{WorldSource, bad, load_config, read_json, validate_config};

/// The checkpoint file in a run directory.
const CHECKPOINT: &str = "checkpoint.json";

/// Everything that defines a run; stored in the checkpoint so that `--resume` needs nothing else.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RunSpec {
    world: WorldSource,
    seed: u64,
    config: RunConfig,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckpointFile {
    format: String,
    version: u32,
    gatebot_version: String,
    /// The model version that made the state; `None` only in files that lack it.
    #[serde(default)]
    model_version: Option<u32>,
    run: RunSpec,
    state: Checkpoint,
}

impl CheckpointFile {
    const FORMAT: &'static str = "gatebot-checkpoint";
    /// Version 2 added `model_version`.
    const VERSION: u32 = 2;
}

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
            let world = WorldSource::load(&args.world)?;
            let spec = RunSpec {
                world,
                seed: args.seed,
                config,
            };
            (spec, None)
        }
    };
    let world = match (&args.resume, spec.world.world(&spec.config.model)) {
        (Some(dir), Err(e)) => {
            return bad(dir.join(CHECKPOINT).display(), format!("run.world: {e}"));
        }
        (_, world) => world?,
    };
    let out = match (&args.resume, &args.out) {
        (Some(dir), _) | (None, Some(dir)) => dir.clone(),
        (None, None) => PathBuf::from(format!("runs/{}-seed{}", world.name, spec.seed)),
    };
    let task = match Task::new(world, spec.config.model) {
        Ok(t) => t,
        Err(e) => return bad(&spec.world.spec, e),
    };
    let evolution = match Evolution::new(task, spec.config.ga, spec.seed) {
        Ok(e) => e,
        Err(e) => return bad("config", e),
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
    let final_state = pool.install(|| run_with_progress(&evolution, &spec, &out, start))?;
    let elapsed = started.elapsed().as_secs_f64();
    let summary = write_outputs(&evolution, &spec, &final_state, &out)?;
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&summary)?)?;
    } else {
        print_summary(
            &evolution,
            &final_state,
            &out,
            elapsed,
            pool.current_num_threads(),
        )?;
    }
    Ok(())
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
    create_dir(out)
}

fn read_checkpoint(dir: &Path) -> anyhow::Result<CheckpointFile> {
    let path = dir.join(CHECKPOINT);
    if !path.exists() {
        return bad(dir.display(), format!("no {CHECKPOINT} to resume from"));
    }
    let file: CheckpointFile = read_json(&path)?;
    if file.format != CheckpointFile::FORMAT || file.version != CheckpointFile::VERSION {
        return bad(
            path.display(),
            format!(
                "format: expected {} version {}",
                CheckpointFile::FORMAT,
                CheckpointFile::VERSION
            ),
        );
    }
    // A state scored by another model would go on under this one's worlds and GA: the run's
    // history would mix two models.
    let model = gatebot_core::MODEL_VERSION;
    if file.model_version != Some(model) {
        let found = file
            .model_version
            .map_or("missing".into(), |v| v.to_string());
        return bad(
            path.display(),
            format!(
                "model_version: {found}, but this gatebot is model version {model}; \
                 start a new run"
            ),
        );
    }
    validate_config(&file.run.config, &path.display().to_string())?;
    Ok(file)
}

/// Runs to the end from generation 0, or from `start` when resuming, writing a checkpoint
/// after every generation.
fn run_with_progress(
    evolution: &Evolution,
    spec: &RunSpec,
    out: &Path,
    start: Option<State>,
) -> anyhow::Result<State> {
    let generations = evolution.params().generations as u64;
    let bar = ProgressBar::new(generations);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{bar:30}] gen {pos}/{len}  {msg}  {elapsed_precise} ETA {eta}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    bar.set_prefix(format!("evolve {}", evolution.task().world().name));
    let mut failure: Option<anyhow::Error> = None;
    let mut last_sync = Instant::now();
    let mut after = |state: &State| {
        let best = &state.best.1.episode;
        bar.set_position(state.generation as u64 + 1);
        bar.set_message(format!(
            "best {}/{RESTARTS} reaches, fitness {:.3}",
            best.reaches, best.fitness
        ));
        // a rename is atomic against a kill; syncing to disk (against power loss) costs
        // milliseconds, so it is done at most once a second
        let durable = last_sync.elapsed().as_secs_f64() >= 1.0;
        if durable {
            last_sync = Instant::now();
        }
        if failure.is_none()
            && let Err(e) = write_checkpoint(evolution, spec, state, out, durable)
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
fn write_checkpoint(
    evolution: &Evolution,
    spec: &RunSpec,
    state: &State,
    out: &Path,
    durable: bool,
) -> anyhow::Result<()> {
    let file = CheckpointFile {
        format: CheckpointFile::FORMAT.into(),
        version: CheckpointFile::VERSION,
        gatebot_version: gatebot_core::VERSION.into(),
        model_version: Some(gatebot_core::MODEL_VERSION),
        run: spec.clone(),
        state: state.checkpoint(evolution.seed()),
    };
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
        best_file(evolution, state).to_json().as_bytes(),
        false,
    )?;
    figures::write_curve(out, &state.history, false)
}

fn best_file(evolution: &Evolution, state: &State) -> ControllerFile {
    let (pla, scored, generation) = &state.best;
    let eval = &scored.episode;
    let extra = json!({
        "world": evolution.task().world().name,
        "seed": evolution.seed(),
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

fn write_outputs(
    evolution: &Evolution,
    spec: &RunSpec,
    state: &State,
    out: &Path,
) -> anyhow::Result<serde_json::Value> {
    write_checkpoint(evolution, spec, state, out, true)?;
    let (_, scored, best_generation) = &state.best;
    let eval = &scored.episode;
    let last = state.history.last().expect("at least one generation");
    let summary = json!({
        "format": "gatebot-run",
        "gatebot_version": gatebot_core::VERSION,
        "world": evolution.task().world().name,
        "world_source": spec.world.spec,
        "seed": spec.seed,
        "config": spec.config,
        "summary": {
            "solved": eval.reaches as usize == RESTARTS,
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
    write_figures(evolution, state, &summary, out)?;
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

/// The best individual's episode replayed and drawn, the curve, the map and the report.
fn write_figures(
    evolution: &Evolution,
    state: &State,
    summary: &serde_json::Value,
    out: &Path,
) -> anyhow::Result<()> {
    let task = evolution.task();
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
    report.seed = Some(evolution.seed());
    report.config = gatebot_render::config_pairs(&summary["config"]);
    figures::write_report(out, &report)
}

fn print_summary(
    evolution: &Evolution,
    state: &State,
    out: &Path,
    seconds: f64,
    threads: usize,
) -> anyhow::Result<()> {
    let (_, scored, generation) = &state.best;
    let eval = &scored.episode;
    let last = state.history.last().expect("at least one generation");
    let result = if eval.reaches as usize == RESTARTS {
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
    outln!(
        "Evolved on {} (seed {}): the best controller {result} (fitness {:.4}{legs}). \
         {} episodes, {} robot steps, {seconds:.1} s on {threads} thread{}. \
         Wrote {dir}/: run.json, best.json, generations.csv, {CHECKPOINT}, the pictures \
         (trajectory, fitness, map) and report.html.",
        evolution.task().world().name,
        evolution.seed(),
        eval.fitness,
        last.evaluations,
        last.robot_steps,
        if threads == 1 { "" } else { "s" },
        legs = scored.legs.map_or(String::new(), |l| format!(
            "; {l}/{RESTARTS} legs driven on their own"
        )),
        dir = out.display(),
    )
}
