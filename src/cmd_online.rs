//! `gatebot online`: the robot learns on-line in reality (issue 18, the paper's outlook §7.2):
//! model-based by default, model-free with `--model-free`, with an optional `--fault`. The
//! learning is the core's (`learn::online`), reality is `gatebot-reality`'s, the report the
//! render crate's; this module reads the flags and files, shows progress and writes `--out`.

use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

use gatebot_core::ehw::pla::Pla;
use gatebot_core::learn::online::{Mode, Online, OnlineObserver, OnlineParams, OnlineRun};
use gatebot_core::sim::fault::{Fault, Onset};
use gatebot_core::sim::task::Task;
use gatebot_core::sim::world::RESTARTS;
use gatebot_reality::RealityModel;
use gatebot_render::online::{LearnedMapFigure, OnlineSetup, TrialsFigure};
use gatebot_render::{self as render, online as report, text};
use indicatif::{ProgressBar, ProgressStyle};

use crate::args::OnlineArgs;
use crate::files::{OutDir, write_atomic};
use crate::input::{bad, load_config, load_reality, load_robot_controller, load_task};

/// Every file `online --out` writes.
const FILES: [&str; 9] = [
    "online.json",
    "learned-world.toml",
    "controller.json",
    "downloads.json",
    "trajectory.csv",
    "learned-map.svg",
    "learned-map.png",
    "legs.svg",
    "legs.png",
];

pub fn online(args: &OnlineArgs) -> anyhow::Result<()> {
    let config = load_config(args.config.as_ref())?;
    let reality = load_reality(args.config.as_ref())?;
    let task = load_task(&args.world, config.model)?;
    let params = OnlineParams {
        ga: config.ga,
        generations_per_update: args.generations_per_update,
        model_noise: args.model_noise,
        model_steps: args.model_steps,
        model_draws: args.model_draws,
        model_ir_noise: args.model_ir_noise,
        leg_reuse: !args.no_memo,
        max_legs: args
            .max_legs
            .unwrap_or(if args.model_free { 200_000 } else { 2_000 }),
        ..OnlineParams::default()
    };
    if args.model_free && params.max_legs < RESTARTS as u64 {
        return bad(
            "--max-legs",
            format!(
                "model-free tries each controller on {RESTARTS} legs: give at least {RESTARTS}, \
                 found {}",
                params.max_legs
            ),
        );
    }
    let fault = match &args.fault {
        Some(spec) => Some(read_fault(spec, &params, &task)?),
        None => None,
    };
    let start = match args.controller.as_str() {
        "random" => None,
        spec => Some(load_robot_controller(spec)?.1),
    };
    let held = match &args.out {
        Some(dir) => Some(OutDir::claim(dir, &FILES, args.replace.force)?),
        None => None,
    };
    let real = RealityModel::new(reality, f64::from(args.noise)).with_seed(args.seed);
    let pool = args.threads.pool()?;
    let mut progress = Progress::new(params.max_legs, args.model_free);
    let began = Instant::now();
    let mode = if args.model_free {
        Mode::ModelFree
    } else {
        Mode::ModelBased
    };
    let online = Online::new(&task, &real, params, args.seed)
        .starting_from(start)
        .with_fault(fault);
    let run = pool.install(|| online.run(mode, &mut progress));
    progress.bar.finish_and_clear();
    let setup = OnlineSetup {
        world: &args.world,
        seed: args.seed,
        noise: args.noise,
        start: &args.controller,
        control_period: reality.control_period,
    };
    let mut summary = report::online_json(&setup, &run);
    let seconds = began.elapsed().as_secs_f64();
    let per_motion = progress.in_model.as_secs_f64() / run.real_motions.max(1) as f64;
    if let serde_json::Value::Object(fields) = &mut summary {
        // the only numbers that are not the same on every run: the machine's time
        fields.insert("seconds".into(), seconds.into());
        fields.insert("model_seconds_per_real_motion".into(), per_motion.into());
    }
    let written = match &held {
        Some(held) => write_out(held.path(), &task, &setup, &run, &summary)?,
        None => Vec::new(),
    };
    if args.summary.json {
        outln!("{}", serde_json::to_string_pretty(&summary)?)
    } else {
        outln!(
            "{}{}",
            report::online_lines(&setup, &run),
            report::online_time_line(run.mode, seconds, per_motion).trim_end()
        )?;
        match &args.out {
            Some(dir) => outln!("{}", text::wrote_line(&written, &dir.display().to_string())),
            None => Ok(()),
        }
    }
}

/// The fault of `spec`, checked to start within the run: before its last leg, or its last
/// possible motion.
fn read_fault(spec: &str, params: &OnlineParams, task: &Task) -> anyhow::Result<Fault> {
    let fault = match Fault::parse(spec) {
        Ok(f) => f,
        Err(e) => return bad("--fault", e),
    };
    let last_motion = params.max_legs * u64::from(task.model().max_steps);
    match fault.onset {
        Onset::Leg(n) if n >= params.max_legs => bad(
            "--fault",
            format!(
                "fault.onset: leg {n} is after the run's end (--max-legs {})",
                params.max_legs
            ),
        ),
        Onset::Step(n) if n >= last_motion => bad(
            "--fault",
            format!(
                "fault.onset: motion {n} is after the run's end ({} legs of at most {} motions)",
                params.max_legs,
                task.model().max_steps
            ),
        ),
        _ => Ok(fault),
    }
}

/// The progress bar, and the time spent evolving in the model.
struct Progress {
    bar: ProgressBar,
    in_model: Duration,
    since: Option<Instant>,
}

impl Progress {
    fn new(max_legs: u64, model_free: bool) -> Self {
        let bar = ProgressBar::new(max_legs);
        bar.set_style(
            ProgressStyle::with_template(
                "{prefix} [{bar:30}] {pos}/{len} legs  {msg}  {elapsed_precise}",
            )
            .expect("a valid template")
            .progress_chars("=> "),
        );
        bar.set_prefix(if model_free {
            "model-free"
        } else {
            "model-based"
        });
        Self {
            bar,
            in_model: Duration::ZERO,
            since: None,
        }
    }
}

impl OnlineObserver for Progress {
    fn legs(&mut self, legs: u64, motions: u64) {
        self.bar.set_position(legs);
        self.bar.set_message(format!("{motions} real motions"));
    }

    fn model_starts(&mut self) {
        self.since = Some(Instant::now());
    }

    fn model_ends(&mut self) {
        if let Some(t) = self.since.take() {
            self.in_model += t.elapsed();
        }
    }
}

/// `online.json`, the final controller, every download, the real trajectory, the learned world
/// (model-based) and the figures; the names of the files written, in [`FILES`]' order.
fn write_out(
    dir: &Path,
    task: &Task,
    setup: &OnlineSetup,
    run: &OnlineRun,
    summary: &serde_json::Value,
) -> anyhow::Result<Vec<&'static str>> {
    let json = |v: &serde_json::Value| -> anyhow::Result<Vec<u8>> {
        let mut text = serde_json::to_string_pretty(v)?;
        text.push('\n');
        Ok(text.into_bytes())
    };
    write_atomic(&dir.join("online.json"), &json(summary)?, false)?;
    let file = |pla: &Pla| report::controller_file(pla, setup, run);
    write_atomic(
        &dir.join("controller.json"),
        &json(&serde_json::to_value(file(run.controller()))?)?,
        false,
    )?;
    let downloads: Vec<serde_json::Value> = run
        .downloads
        .iter()
        .map(|d| {
            serde_json::json!({
                "after_legs": d.after_legs,
                "after_motions": d.after_motions,
                "model_legs": d.model_legs,
                "controller": file(&d.pla),
            })
        })
        .collect();
    write_atomic(
        &dir.join("downloads.json"),
        &json(&downloads.into())?,
        false,
    )?;
    let mut csv =
        String::from("motion,leg,x,y,heading,believed_x,believed_y,believed_heading,hit\n");
    for (k, s) in run.trajectory.iter().enumerate() {
        writeln!(
            csv,
            "{k},{},{},{},{},{},{},{},{}",
            s.leg,
            s.pose.x,
            s.pose.y,
            s.pose.heading,
            s.believed.x,
            s.believed.y,
            s.believed.heading,
            u8::from(s.hit)
        )?;
    }
    write_atomic(&dir.join("trajectory.csv"), csv.as_bytes(), false)?;
    if let Some(learned) = &run.map {
        let world = learned.world(task.world());
        let header = format!(
            "The world the robot learned on-line in {} (seed {}, {}): its occupied cells.",
            setup.world,
            setup.seed,
            run.mode.as_str()
        );
        write_atomic(
            &dir.join("learned-world.toml"),
            world.to_toml(&header).as_bytes(),
            false,
        )?;
    }
    let record = run.record(64);
    let map = LearnedMapFigure { task, run: &record };
    write_atomic(
        &dir.join("learned-map.svg"),
        render::svg(&map).as_bytes(),
        false,
    )?;
    write_atomic(&dir.join("learned-map.png"), &render::png(&map)?, false)?;
    let trials = TrialsFigure { run: &record };
    write_atomic(
        &dir.join("legs.svg"),
        render::svg(&trials).as_bytes(),
        false,
    )?;
    write_atomic(&dir.join("legs.png"), &render::png(&trials)?, false)?;
    let learned = run.map.is_some();
    Ok(FILES
        .into_iter()
        .filter(|f| learned || *f != "learned-world.toml")
        .collect())
}
