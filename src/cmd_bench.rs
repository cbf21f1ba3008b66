//! `gatebot bench`: the speed of the parts that matter, on this machine: the PLA truth table,
//! one robot step, the cost of a step as worlds grow (lattice worlds of 10 to 10,000 obstacles
//! at one density, and 100 obstacles in ever larger arenas), and a paper-scale evolution
//! (population 20, 300 generations, no early stop, every leg simulated) on one thread and on
//! all; the default generated-world evolution, cut short, with leg reuse and without it (the
//! same bits, checked); beside the step, the same step and a whole episode in reality; and the
//! batch that Python's `Task.evaluate_batch` runs, so that the package's overhead can be read
//! against it.

use std::hint::black_box;
use std::io::Write as _;
use std::time::Instant;

use gatebot_core::ehw::handcoded;
use gatebot_core::ehw::pla::Pla;
use gatebot_core::experiments::assess;
use gatebot_core::learn::evolve::{Draws, Evolution, State};
use gatebot_core::learn::ga;
use gatebot_core::learn::params::GaParams;
use gatebot_core::sim::lattice;
use gatebot_core::sim::memo::ReuseStats;
use gatebot_core::sim::params::ModelParams;
use gatebot_core::sim::robot::Scene;
use gatebot_core::sim::simulator::Simulator;
use gatebot_core::sim::task::{Controller, Task};
use gatebot_core::sim::world::World;
use gatebot_core::sim::world_model::WorldModel;
use gatebot_core::sim::worldgen::Recipe;
use gatebot_reality::{RealityModel, RealityParams};
use gatebot_render::{ScalingFigure, Sweep, text};
use serde_json::json;

use crate::args::BenchArgs;
use crate::figures;
use crate::files::OutDir;

pub fn bench(args: &BenchArgs) -> anyhow::Result<()> {
    // claimed before the measurements, so that a refusal comes at once
    let held = match &args.out {
        Some(dir) => Some(OutDir::claim(dir, &figures::BENCH, args.replace.force)?),
        None => None,
    };
    let model = ModelParams::default();
    let world = World::builtin("convex", &model)?;
    let task = Task::new(world, model)?;
    // progress on stderr: a failure to show it is no reason to stop the benchmark
    let say = |s: &str| {
        if !args.json {
            let _ = writeln!(std::io::stderr(), "{s}");
        }
    };

    say("truth table of a random 50-row PLA ...");
    let truth_table_ns = truth_table_ns()?;
    say(&format!("  {truth_table_ns:.1} ns"));

    say("robot step on convex (hand-coded controller) ...");
    let exact_step_ns = step_ns(&task);
    say(&format!("  {exact_step_ns:.1} ns"));

    say("the same step in reality (rapier2d, noise 1) ...");
    let reality = RealityModel::new(RealityParams::default(), 1.0).task(&task, 1);
    let reality_step_ns = step_ns(&reality);
    let (reality_episode_ms, reality_episode_steps) = episode_ms(&reality);
    say(&format!(
        "  {reality_step_ns:.0} ns ({:.0}× the exact simulator's); one episode of 64 legs \
         {reality_episode_ms:.0} ms ({reality_episode_steps} steps)",
        reality_step_ns / exact_step_ns
    ));

    say("cost of a step as worlds grow (lattice worlds, hand-coded controller) ...");
    let scaling = scaling(&model, |row| {
        say(&format!(
            "  {:>6} obstacles, {:>5.0} m arena: {:.1} ns/step (scene built in {:.1} ms)",
            row.obstacles, row.arena_m, row.ns_per_step, row.build_ms
        ))
    });

    let ga = GaParams {
        generations: args.generations,
        stop_when_solved: false,
        ..GaParams::default()
    };
    say(&format!(
        "evolution on convex: population {}, {} generations, 1 thread ...",
        ga.population, ga.generations
    ));
    let one = paper_run(&task, ga, 1)?;
    say(&format!(
        "  {:.2} s, {} robot steps, {:.1} ns/step",
        one.seconds,
        one.steps,
        one.ns_per_step()
    ));
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    say(&format!("the same on {threads} threads ..."));
    let all = paper_run(&task, ga, threads)?;
    say(&format!(
        "  {:.2} s, {:.1} ns/step",
        all.seconds,
        all.ns_per_step()
    ));
    let generated = GaParams {
        generations: args.generated_generations,
        ..GaParams::default()
    };
    say(&format!(
        "evolution in generated worlds (the default): {} generations, {threads} threads, \
         with leg reuse and without ...",
        generated.generations
    ));
    let reuse = generated_runs(&model, generated, threads, !args.no_memo)?;
    say(&reuse.line());
    say(&format!(
        "batch: {BATCH} assessments in concave from architecture bits, {threads} threads ..."
    ));
    let batch_seconds = batch_seconds(&model, threads)?;
    say(&format!("  {:.3} s", batch_seconds));
    let summary = json!({
        "gatebot_version": gatebot_core::VERSION,
        "truth_table_ns": truth_table_ns,
        "step_ns": exact_step_ns,
        "reality_step_ns": reality_step_ns,
        "reality_episode_ms": reality_episode_ms,
        "reality_episode_steps": reality_episode_steps,
        "ns_per_step": one.ns_per_step(),
        "steps_per_second": one.steps as f64 / one.seconds,
        "paper_run_seconds": one.seconds,
        "paper_run_steps": one.steps,
        "paper_run_generations": ga.generations,
        "threads": threads,
        "all_threads_seconds": all.seconds,
        "all_threads_ns_per_step": all.ns_per_step(),
        "all_threads_speedup": one.ns_per_step() / all.ns_per_step(),
        "generated": reuse.json(),
        "batch_assessments": BATCH,
        "batch_seconds": batch_seconds,
        "peak_rss_mb": peak_rss_mb(),
        "scaling": scaling.iter().map(|r| json!({
            "sweep": r.sweep,
            "obstacles": r.obstacles,
            "arena_m": r.arena_m,
            "ns_per_step": r.ns_per_step,
            "steps": r.steps,
            "build_ms": r.build_ms,
        })).collect::<Vec<_>>(),
    });
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&summary)?)?;
    } else {
        outln!(
            "truth table {truth_table_ns:.1} ns; robot step {exact_step_ns:.1} ns (in reality \
             {reality_step_ns:.0} ns, an episode {reality_episode_ms:.0} ms); paper run {:.2} s \
             ({:.1} ns/step) on 1 thread, {:.2} s on {threads}; peak RSS {:.1} MB",
            one.seconds,
            one.ns_per_step(),
            all.seconds,
            peak_rss_mb().unwrap_or(f64::NAN)
        )?;
        outln!(
            "generated worlds, {} generations: {}",
            generated.generations,
            reuse.line().trim_start()
        )?;
        outln!("cost of a step as worlds grow (hand-coded controller, lattice worlds):")?;
        outln!("  sweep      obstacles   arena m   ns/step")?;
        for r in &scaling {
            outln!(
                "  {:<9} {:>10} {:>9.0} {:>9.1}",
                r.sweep,
                r.obstacles,
                r.arena_m,
                r.ns_per_step
            )?;
        }
    }
    if let Some(held) = held {
        figures::write_bench(held.path(), &summary, &scaling_figure(&scaling))?;
        if !args.json {
            outln!(
                "{}",
                text::wrote_line(&figures::BENCH, &held.path().display().to_string())
            )?;
        }
    }
    Ok(())
}

/// The scaling table as a figure: the obstacle sweep and the arena sweep side by side.
fn scaling_figure(rows: &[ScalingRow]) -> ScalingFigure {
    let sweep = |name: &str, title: String, axis: &str, x: fn(&ScalingRow) -> f64| Sweep {
        title,
        axis: axis.into(),
        points: rows
            .iter()
            .filter(|r| r.sweep == name)
            .map(|r| (x(r), r.ns_per_step))
            .collect(),
    };
    ScalingFigure {
        title: "The cost of a robot step as worlds grow (hand-coded controller)".into(),
        sweeps: [
            sweep(
                "obstacles",
                format!("obstacles at {DENSITY} per m², the arena growing with them"),
                "obstacles",
                |r| r.obstacles as f64,
            ),
            sweep(
                "arena",
                "100 obstacles in an ever larger arena".into(),
                "arena side, m",
                |r| r.arena_m,
            ),
        ],
    }
}

/// Time of one `motion_table` of a random 50-row PLA: the median of 15 batches' means, so
/// that a batch slowed by another process does not count.
fn truth_table_ns() -> anyhow::Result<f64> {
    let ga = GaParams::default();
    let plas: Vec<Pla> = (0..64)
        .map(|i| ga::sample(7, i, &ga))
        .collect::<Result<_, _>>()?;
    let rounds = 5_000;
    let mut batches: Vec<f64> = (0..15)
        .map(|_| {
            let start = Instant::now();
            for r in 0..rounds {
                black_box(black_box(&plas[r % plas.len()]).motion_table());
            }
            start.elapsed().as_secs_f64() * 1e9 / rounds as f64
        })
        .collect();
    batches.sort_by(f64::total_cmp);
    Ok(batches[batches.len() / 2])
}

/// Mean time of one step (sense, look up, move with collision) over hand-coded episodes.
fn step_ns<S: Simulator>(task: &Task<S>) -> f64 {
    let controller = Controller::from_pla(&handcoded::pla()).expect("robot-sized");
    let (mut steps, start) = (0u64, Instant::now());
    while start.elapsed().as_secs_f64() < 1.0 {
        steps += black_box(task.evaluate(black_box(&controller))).steps;
    }
    start.elapsed().as_secs_f64() * 1e9 / steps as f64
}

/// Time of one whole episode (64 legs at most) of the hand-coded controller, ms, the median of
/// 5, and its steps.
fn episode_ms<S: Simulator>(task: &Task<S>) -> (f64, u64) {
    let controller = Controller::from_pla(&handcoded::pla()).expect("robot-sized");
    let mut steps = 0;
    let mut times: Vec<f64> = (0..5)
        .map(|_| {
            let start = Instant::now();
            steps = black_box(task.evaluate(black_box(&controller))).steps;
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], steps)
}

/// Obstacles per square metre of the obstacle sweep: about the built-in `convex`'s (9 in
/// 5 × 5 m).
const DENSITY: f64 = 0.4;

/// One world of the scaling table.
struct ScalingRow {
    /// `obstacles` (constant density) or `arena` (100 obstacles, growing arena).
    sweep: &'static str,
    obstacles: usize,
    arena_m: f64,
    ns_per_step: f64,
    /// Robot steps of one batch.
    steps: u64,
    /// Time to build the scene (edges and their grid), ms.
    build_ms: f64,
}

/// The cost of a step as worlds grow: lattice worlds of 10, 100, 1,000 and 10,000 obstacles at
/// [`DENSITY`], then 100 obstacles in arenas of 16 to 500 m.
fn scaling(model: &ModelParams, mut each: impl FnMut(&ScalingRow)) -> Vec<ScalingRow> {
    let obstacles =
        [10usize, 100, 1_000, 10_000].map(|n| ("obstacles", n, (n as f64 / DENSITY).sqrt()));
    let arenas = [16.0, 50.0, 160.0, 500.0].map(|side| ("arena", 100, side));
    obstacles
        .into_iter()
        .chain(arenas)
        .map(|(sweep, n, side)| {
            let row = scaling_row(model, sweep, n, side);
            each(&row);
            row
        })
        .collect()
}

/// Steps of one leg at most: 5 m of travel.
const LEG_STEPS: u32 = 100;

/// The hand-coded controller driven from the start and from each of the 64 new positions of the
/// lattice world of `obstacles` in `side` metres, for at most [`LEG_STEPS`] steps or until it
/// reaches the target or hits: ns per step, the median of 9 batches.
fn scaling_row(
    model: &ModelParams,
    sweep: &'static str,
    obstacles: usize,
    side: f64,
) -> ScalingRow {
    let world = lattice::lattice(obstacles, side, 16).expect("at least 3 × 3 cells");
    let start = Instant::now();
    let scene = Scene::new(world.edges(), world.target, model);
    let build_ms = start.elapsed().as_secs_f64() * 1e3;
    let controller = Controller::from_pla(&handcoded::pla()).expect("robot-sized");
    let poses: Vec<_> = std::iter::once(world.start)
        .chain(world.restarts.iter().flatten().copied())
        .collect();
    let reach2 = model.reach_radius * model.reach_radius;
    let batch = || {
        let mut steps = 0u64;
        for &pose in &poses {
            let mut robot = scene.place(pose);
            for _ in 0..LEG_STEPS {
                steps += 1;
                let (_, _, hit) = Simulator::step(&scene, &mut robot, |x| controller.motion(x));
                let to = robot.position() - world.target;
                if hit || to.dot(to) <= reach2 {
                    break;
                }
            }
        }
        black_box(steps)
    };
    let steps = batch();
    let mut times: Vec<f64> = (0..9)
        .map(|_| {
            let start = Instant::now();
            let mut total = 0;
            while start.elapsed().as_secs_f64() < 0.02 {
                total += batch();
            }
            start.elapsed().as_secs_f64() * 1e9 / total as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    ScalingRow {
        sweep,
        obstacles,
        arena_m: side,
        ns_per_step: times[times.len() / 2],
        steps,
        build_ms,
    }
}

struct RunTime {
    seconds: f64,
    steps: u64,
}

impl RunTime {
    fn ns_per_step(&self) -> f64 {
        self.seconds * 1e9 / self.steps as f64
    }
}

/// The paper-scale run with every leg simulated, so that its time over its robot steps is the
/// simulator's speed.
fn paper_run(task: &Task, ga: GaParams, threads: usize) -> anyhow::Result<RunTime> {
    let evolution = Evolution::new(task.clone(), ga, 1)?.with_leg_reuse(false);
    let pool = crate::worker_pool(Some(threads))?;
    let start = Instant::now();
    let state = pool.install(|| evolution.run(|_| {}));
    let seconds = start.elapsed().as_secs_f64();
    let steps = state.history.last().map_or(0, |h| h.robot_steps);
    Ok(RunTime { seconds, steps })
}

/// The default generated-world evolution cut short, timed without leg reuse and (unless
/// `with_reuse` is off) with it, and what reuse saved in each generation.
struct ReuseRuns {
    without_seconds: f64,
    /// The run with reuse: its time, and the legs and steps reused in each generation.
    with: Option<(f64, Vec<ReuseStats>)>,
}

impl ReuseRuns {
    fn total(&self) -> Option<ReuseStats> {
        let (_, generations) = self.with.as_ref()?;
        Some(
            generations
                .iter()
                .fold(ReuseStats::default(), |a, g| a.plus(*g)),
        )
    }

    fn line(&self) -> String {
        match (&self.with, self.total()) {
            (Some((seconds, _)), Some(total)) => format!(
                "  {seconds:.2} s with leg reuse, {:.2} s without ({:.2}×; the same bits): \
                 {:.1}% of legs and {:.1}% of robot steps reused",
                self.without_seconds,
                self.without_seconds / seconds,
                100.0 * total.leg_rate(),
                100.0 * total.step_rate()
            ),
            _ => format!("  {:.2} s without leg reuse", self.without_seconds),
        }
    }

    fn json(&self) -> serde_json::Value {
        let rates = |s: &ReuseStats| json!({"legs": s.leg_rate(), "steps": s.step_rate()});
        let with = self.with.as_ref().zip(self.total());
        json!({
            "without_reuse_seconds": self.without_seconds,
            "with_reuse_seconds": with.map(|((seconds, _), _)| *seconds),
            "speedup": with.map(|((seconds, _), _)| self.without_seconds / seconds),
            "reused": with.map(|(_, total)| json!({
                "legs": total.legs_reused,
                "legs_driven": total.legs_driven,
                "steps": total.steps_reused,
                "steps_driven": total.steps_driven,
                "leg_rate": total.leg_rate(),
                "step_rate": total.step_rate(),
            })),
            "reuse_by_generation": with.map(|((_, g), _)| g.iter().map(rates).collect::<Vec<_>>()),
        })
    }
}

/// [`ReuseRuns`] of `evolve --worlds generated --seed 1` with `ga`'s generations, on
/// `threads` threads; an error if the two runs differ in any bit of their history or best.
fn generated_runs(
    model: &ModelParams,
    ga: GaParams,
    threads: usize,
    with_reuse: bool,
) -> anyhow::Result<ReuseRuns> {
    let draws = Draws {
        recipe: Recipe::mixture(),
        count: 8,
        every: 10,
        replay: 0.0,
    };
    let evolution = Evolution::in_drawn_worlds(draws, *model, ga, 1)?;
    let pool = crate::worker_pool(Some(threads))?;
    let timed = |evolution: &Evolution, after: &mut (dyn FnMut(&State) + Send)| {
        let start = Instant::now();
        let state = pool.install(|| evolution.run(after));
        (start.elapsed().as_secs_f64(), state)
    };
    let plain = evolution.clone().with_leg_reuse(false);
    let (without_seconds, without) = timed(&plain, &mut |_| {});
    if !with_reuse {
        return Ok(ReuseRuns {
            without_seconds,
            with: None,
        });
    }
    let memo = evolution.with_leg_reuse(true);
    let mut generations = Vec::new();
    let mut before = ReuseStats::default();
    let (seconds, with) = timed(&memo, &mut |_| {
        let now = memo.reuse_stats();
        generations.push(now.minus(before));
        before = now;
    });
    let same = with.generations_csv() == without.generations_csv()
        && with.checkpoint(1) == without.checkpoint(1);
    anyhow::ensure!(
        same,
        "leg reuse changed the generated-world evolution: a bug, please report it"
    );
    Ok(ReuseRuns {
        without_seconds,
        with: Some((seconds, generations)),
    })
}

/// Assessments in the batch row: as many as `bench_batch.py` asks of `Task.evaluate_batch`.
const BATCH: usize = 256;

/// Time of the batch that `crates/python/examples/bench_batch.py` gives `Task.evaluate_batch`:
/// `BATCH` rows of 950 architecture bits (the hand-coded rows, then empty ones), each made a
/// controller and assessed in `concave` (its episode and its 64 legs) on `threads` threads;
/// the median of 5, in seconds.
fn batch_seconds(model: &ModelParams, threads: usize) -> anyhow::Result<f64> {
    let world = World::builtin("concave", model)?;
    let task = Task::new(world, *model)?;
    let handcoded = handcoded::pla();
    let mut row = vec![false; Pla::PAPER_ROWS * handcoded.row_width()];
    for (k, bit) in row.iter_mut().enumerate().take(handcoded.bit_len()) {
        *bit = handcoded.bit(k);
    }
    let rows = vec![row; BATCH];
    let pool = crate::worker_pool(Some(threads))?;
    let mut times = Vec::new();
    for _ in 0..5 {
        let start = Instant::now();
        let controllers = rows
            .iter()
            .map(|row| {
                let mut pla = Pla::empty(Pla::PAPER_ROWS, Pla::ROBOT_INPUTS, Pla::ROBOT_OUTPUTS)?;
                for (k, &bit) in row.iter().enumerate() {
                    pla.set_bit(k, bit);
                }
                Controller::from_pla(&pla)
            })
            .collect::<Result<Vec<_>, _>>()?;
        black_box(pool.install(|| assess::batch(&task, &controllers)));
        times.push(start.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}

/// Peak resident memory of this process (Linux), in MB.
fn peak_rss_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}
