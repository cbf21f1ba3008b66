//! The flags of every subcommand, as plain structs (SPEC §4).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// Gate-level evolvable hardware for a mobile robot: evolve the fuse bits of a programmable
/// logic array that drives a robot to a target around obstacles (Keymeulen et al., 1998).
#[derive(Debug, Parser)]
#[command(name = "gatebot", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Evolve a controller (the main job); with no arguments, on the built-in world `convex`.
    Evolve(EvolveArgs),
    /// Replay one controller in a world and print what happened.
    Run(RunArgs),
    /// Measure how a controller generalises: the legs it completes in each of many worlds.
    Assess(AssessArgs),
    /// List the built-in worlds, check a world file against the rules, or generate worlds.
    Worlds(WorldsArgs),
    /// Draw a controller's sensor→motion map (paper Fig. 7): map.svg/png and map-full.svg/png.
    Map(MapArgs),
    /// Measure the speed of the truth table, a robot step, the cost of a step as worlds grow
    /// (10 to 10,000 obstacles; 100 obstacles in 16 to 500 m), a paper-scale evolution, and
    /// the batch of 256 assessments Python's `Task.evaluate_batch` is measured against.
    Bench(BenchArgs),
    /// Write a controller as hardware: Verilog, the reconfigurable EHW fabric, its bitstream,
    /// or a Berkeley PLA.
    Export(ExportArgs),
    /// Minimize a controller exactly (fewest rows, then fewest AND fuses); writes
    /// minimized.json and minimized.pla.
    Minimize(MinimizeArgs),
    /// Turn a Berkeley (espresso) PLA file into a controller file.
    Import(ImportArgs),
    /// Reproduce the paper's experiments over many seeds, with baselines and ablations;
    /// writes reproduction.json, reproduction.md, reproduction.html and figures/.
    Reproduce(ReproduceArgs),
    /// Evolve over seeds × worlds × every combination of the `[model]` and `[ga]` values a grid
    /// file lists; writes sweep.csv, sweep.json and a figure per parameter.
    Sweep(SweepArgs),
    /// Learn on-line in reality (the physics stand-in): evolve in a model the robot learns from
    /// its own readings (or, with --model-free, try every individual on the real robot) until
    /// it completes 64 legs in a row; --fault breaks a sensor or a motor on the way.
    Online(OnlineArgs),
    /// Run one job of a reproduction's or a sweep's plan (a Slurm array task), writing only
    /// its result.
    Job(JobArgs),
    /// Write (and with --submit, submit) Slurm job arrays for a reproduction's or a sweep's
    /// plan and a collect job after them.
    Slurm(SlurmArgs),
}

#[derive(Debug, Args)]
pub struct EvolveArgs {
    /// World: a built-in name (`gatebot worlds` lists them) or a TOML file.
    #[arg(long, default_value = "convex", conflicts_with = "resume")]
    pub world: String,
    /// Train in many worlds at once instead: `generated` (worlds drawn by the generator,
    /// `[train]` in --config says how many and how often), or a comma-separated list of
    /// built-in names and TOML files, or a directory of them.
    #[arg(long, value_name = "generated|LIST|DIR", conflicts_with_all = ["world", "resume"])]
    pub worlds: Option<String>,
    /// The generator's recipe (TOML) for --worlds generated (default: the built-in mixture of
    /// five families, recipes/mixture.toml).
    #[arg(
        long,
        value_name = "FILE",
        requires = "worlds",
        conflicts_with = "resume"
    )]
    pub recipe: Option<PathBuf>,
    /// Seed of every random draw of the run.
    #[arg(long, default_value_t = 1, conflicts_with = "resume")]
    pub seed: u64,
    /// Most generations (overrides the config's `ga.generations`; default 500, 1000 with
    /// --worlds generated). With
    /// --resume, a new limit for the run: it ends as a run started with that limit would.
    #[arg(long)]
    pub generations: Option<u32>,
    /// Worker threads for evaluation (default: one per core). Results do not depend on it.
    #[arg(long, value_parser = thread_count)]
    pub threads: Option<usize>,
    /// Simulate every leg: no leg is taken from an earlier one whose controller chose the
    /// same motions in every state that leg sensed. The files are the same bits either way;
    /// only the time differs.
    #[arg(long)]
    pub no_memo: bool,
    /// Output directory (default: runs/WORLD-seedSEED/, runs/generated-seedSEED/ for
    /// --worlds generated).
    #[arg(long, value_name = "DIR", conflicts_with = "resume")]
    pub out: Option<PathBuf>,
    /// A TOML file with `[model]` and `[ga]` tables overriding the defaults.
    #[arg(long, value_name = "FILE", conflicts_with = "resume")]
    pub config: Option<PathBuf>,
    /// Continue the run whose checkpoint is in DIR; it ends with the files an uninterrupted
    /// run writes.
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    /// Train with noise (beyond the paper; Jakobi's envelope of noise, to harden controllers
    /// for reality): every evaluation in the exact simulator with the robot sensing from a
    /// pose a little off its own, each motion turned a little and the obstacles moved, at this
    /// level, 0 (none, the default) to 4; 1 is about reality's default noise. Overrides the
    /// config's `train.noise`.
    #[arg(long, value_name = "LEVEL", value_parser = noise_level, conflicts_with = "resume")]
    pub train_noise: Option<f64>,
    /// Replace an existing run in the output directory.
    #[arg(long, conflicts_with = "resume")]
    pub force: bool,
    /// Print the run summary (run.json) on stdout instead of the text summary.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub drawn: Legs,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub input: DrivenController,
    /// World: a built-in name or a TOML file.
    #[arg(long, default_value = "convex")]
    pub world: String,
    #[command(flatten)]
    pub overrides: ModelConfig,
    /// Also write summary.json, trajectory.csv, trajectory.svg/png and report.html into DIR.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub replace: Replace,
    #[command(flatten)]
    pub summary: JsonSummary,
    #[command(flatten)]
    pub drawn: Legs,
    /// Run in reality (a rapier2d physics stand-in with noisy sensors and motors) instead of
    /// the exact simulator.
    #[arg(long)]
    pub reality: bool,
    #[command(flatten)]
    pub real: RealityNoise,
    /// Seed of reality's random differences (obstacles moved, sensor and motor noise).
    #[arg(long, default_value_t = 1, requires = "reality")]
    pub seed: u64,
    #[command(flatten)]
    pub circuit: InTheLoop,
}

#[derive(Debug, Args)]
pub struct AssessArgs {
    #[command(flatten)]
    pub input: DrivenController,
    /// The worlds: a comma-separated list of built-in names and TOML files, or a directory
    /// of TOML files.
    #[arg(long, value_name = "LIST|DIR")]
    pub worlds: String,
    #[command(flatten)]
    pub overrides: ModelConfig,
    /// Print one JSON object: every world, and the means (with --reality, the transfer).
    #[arg(long)]
    pub json: bool,
    /// Measure the transfer to reality (the rapier2d stand-in): each world's legs in reality,
    /// from --seeds seeds, ÷ its legs in the exact simulator.
    #[arg(long)]
    pub reality: bool,
    #[command(flatten)]
    pub real: RealityNoise,
    /// Seeds of reality's random differences: 1 to N.
    #[arg(long, value_name = "N", default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..=1000), requires = "reality")]
    pub seeds: u64,
    #[command(flatten)]
    pub circuit: InTheLoop,
}

#[derive(Debug, Args)]
pub struct WorldsArgs {
    /// Validate this world file and check it against the worlds' rules (a warning per rule
    /// it breaks) instead of listing the built-in worlds.
    #[arg(long, value_name = "FILE", conflicts_with = "generate")]
    pub check: Option<PathBuf>,
    /// With --check: a broken rule is an error (exit 2), not a warning.
    #[arg(long, requires = "check")]
    pub strict: bool,
    /// Generate N worlds into --out: generator seeds SEED, SEED+1, ….
    #[arg(long, value_name = "N", requires = "out", value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub generate: Option<u32>,
    /// The first generator seed (default 2^40 = 1099511627776, the held-out range that
    /// training never draws from).
    #[arg(long, requires = "generate")]
    pub seed: Option<u64>,
    /// The generator's recipe (TOML; default: the built-in mixture of five families,
    /// recipes/mixture.toml).
    #[arg(long, value_name = "FILE", requires = "generate")]
    pub recipe: Option<PathBuf>,
    /// Directory to write the generated worlds into (gen-SEED.toml).
    #[arg(long, value_name = "DIR", requires = "generate")]
    pub out: Option<PathBuf>,
    /// Replace world files that already exist in --out.
    #[arg(long, requires = "generate")]
    pub force: bool,
    /// Print as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Generations of the paper-scale run (population 20, no early stop).
    #[arg(long, default_value_t = 300)]
    pub generations: u32,
    /// Generations of the default generated-world evolution, timed with leg reuse and
    /// without it (`evolve --worlds generated`, seed 1, cut short).
    #[arg(long, default_value_t = 50, value_name = "N")]
    pub generated_generations: u32,
    /// Time the generated-world evolution without leg reuse only.
    #[arg(long)]
    pub no_memo: bool,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Also write bench.json and the figure of the cost as worlds grow (scaling.svg/png)
    /// into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub replace: Replace,
}

#[derive(Debug, Args)]
pub struct MapArgs {
    #[command(flatten)]
    pub input: ControllerFile,
    /// Fade, in map-full, the input states the controller never senses in this world's 64
    /// legs (a built-in name or a TOML file).
    #[arg(long)]
    pub world: Option<String>,
    /// A TOML file whose `[model]` table overrides the robot model (with --world).
    #[arg(long, value_name = "FILE", requires = "world")]
    pub config: Option<PathBuf>,
    /// Directory to write the map into (default: runs/map-NAME/, NAME the controller's).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Replace the map files when DIR holds them already.
    #[arg(long)]
    pub force: bool,
}

/// What `gatebot export` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// The circuit as Verilog-2001, module gatebot_ctrl: one assign per output.
    Verilog,
    /// The reconfigurable EHW, module gatebot_ehw: fuse register, serial configuration chain,
    /// AND and OR arrays.
    Fabric,
    /// The architecture bits one per line, in shift order (for $readmemb).
    Bitstream,
    /// A Berkeley (espresso) PLA: one cube per row that drives an output.
    Pla,
    /// A buildable FPGA project in --out DIR: the 50-row fabric with a configuration port,
    /// booting as the controller; built into gatebot.bin and report.json when Yosys,
    /// nextpnr-ice40 and icepack are on PATH.
    Fpga,
}

/// What drives the robot's motions instead of the software truth table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Hardware {
    /// A Verilator model of the FPGA's fabric, the controller clocked in through its
    /// configuration chain.
    Verilator,
}

#[derive(Debug, Args)]
pub struct ExportArgs {
    #[command(flatten)]
    pub input: ControllerFile,
    /// What to write.
    #[arg(long, value_enum)]
    pub format: ExportFormat,
    /// Write to FILE (atomically) instead of stdout; with --format fpga, the project's
    /// directory.
    #[arg(short, long, value_name = "FILE", alias = "out")]
    pub output: Option<PathBuf>,
    /// Replace FILE (with --format fpga, the project's files) when it exists.
    #[arg(long, requires = "output")]
    pub force: bool,
    /// The board of --format fpga (default icebreaker, the iCE40 UP5K's iCEBreaker).
    #[arg(long, value_name = "NAME")]
    pub board: Option<String>,
}

/// Which input states `gatebot minimize` may treat as don't-cares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum DontCare {
    /// The input states never visited while running the controller in --world.
    Unseen,
}

#[derive(Debug, Args)]
pub struct MinimizeArgs {
    #[command(flatten)]
    pub input: ControllerFile,
    /// Treat these input states as don't-cares (the result may then act differently on them).
    #[arg(long, value_enum, requires = "world")]
    pub dont_care: Option<DontCare>,
    /// World for --dont-care unseen: a built-in name or a TOML file.
    #[arg(long, requires = "dont_care")]
    pub world: Option<String>,
    /// A TOML file whose `[model]` table overrides the robot model (with --dont-care).
    #[arg(long, value_name = "FILE", requires = "dont_care")]
    pub config: Option<PathBuf>,
    /// Directory to write minimized.json and minimized.pla into (default:
    /// runs/minimize-NAME/, NAME the controller's).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Replace those files when DIR holds them already.
    #[arg(long)]
    pub force: bool,
}

#[derive(Debug, Args)]
pub struct ImportArgs {
    /// Berkeley PLA file (espresso format, type f or fd).
    #[arg(long, value_name = "FILE")]
    pub pla: PathBuf,
    /// Controller file to write.
    #[arg(short, long, value_name = "FILE", alias = "out")]
    pub output: PathBuf,
    /// Replace FILE when it exists.
    #[arg(long)]
    pub force: bool,
}

#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Seeds per experiment (seeds 1..=N).
    #[arg(long, default_value_t = gatebot_core::experiments::plan::Plan::DEFAULT_SEEDS, conflicts_with_all = ["quick", "resume"])]
    pub seeds: u64,
    /// Most generations of each evolution (default 500).
    #[arg(long, conflicts_with = "resume")]
    pub generations: Option<u32>,
    /// A smoke test: 2 seeds and 60 generations.
    #[arg(long, conflicts_with = "resume")]
    pub quick: bool,
    /// Seeds of the on-line section, from the first (default: every seed; --quick: 1); 0
    /// leaves it out. A seed's on-line runs take about 30 CPU-minutes.
    #[arg(long, value_name = "N", conflicts_with = "resume")]
    pub online_seeds: Option<u64>,
    /// Simulate every leg of the evolutions and of the on-line runs' models: none taken from
    /// an earlier one whose controller chose the same motions in every state that leg sensed.
    /// The results are the same bits either way; only the time differs.
    #[arg(long)]
    pub no_memo: bool,
    #[command(flatten)]
    pub plan: PlanFlags,
}

/// The flags of a command that runs a plan of jobs (`reproduce`, `sweep`).
#[derive(Debug, Args)]
pub struct PlanFlags {
    /// Output directory (default: runs/reproduce/ or runs/sweep/).
    #[arg(long, value_name = "DIR", conflicts_with = "resume")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub threads: Threads,
    /// Continue the plan in DIR: finished runs are kept, the rest are run.
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    /// Replace an existing plan in the output directory.
    #[arg(long, conflicts_with = "resume")]
    pub force: bool,
    /// Only write the plan (plan.json, job-list.json, an empty jobs/) and say how many jobs
    /// it has, for `gatebot job` or `gatebot slurm` to run.
    #[arg(long, conflicts_with = "resume")]
    pub plan_only: bool,
    /// With --resume: write the results from the finished jobs, running none; an error when
    /// some are not finished.
    #[arg(long, requires = "resume")]
    pub collect_only: bool,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The grid: `seeds`, `worlds`, optional `generations`, and `[model]`/`[ga]` keys each
    /// with a list of values (see `docs/experiments.md`).
    #[arg(long, value_name = "FILE", conflicts_with = "resume")]
    pub config_grid: Option<PathBuf>,
    #[command(flatten)]
    pub plan: PlanFlags,
}

#[derive(Debug, Args)]
pub struct JobArgs {
    #[command(flatten)]
    pub plan: PlanDir,
    /// The job's index, 0 to one less than the plan's jobs (default: $SLURM_ARRAY_TASK_ID).
    pub index: Option<usize>,
    #[command(flatten)]
    pub threads: Threads,
}

#[derive(Debug, Args)]
pub struct SlurmArgs {
    #[command(flatten)]
    pub plan: PlanDir,
    /// The partition to run in (default: the cluster's default).
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit of each job, as sbatch takes it (minutes, or [D-]HH:MM:SS).
    #[arg(long, default_value = "2:00:00")]
    pub time: String,
    /// Cores of each job; it runs that many threads.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub cpus_per_task: u32,
    /// Most jobs of an array running at once (default: no limit).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub max_parallel: Option<u32>,
    /// Submit the scripts with sbatch (otherwise only write them).
    #[arg(long)]
    pub submit: bool,
}

/// `--threads N`: at least one (leave the flag out for one per core).
fn thread_count(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(0) => Err("must be at least 1 (leave --threads out for one per core)".into()),
        Ok(n) => Ok(n),
        Err(e) => Err(e.to_string()),
    }
}

/// A training noise level: a number in 0..=4.
fn noise_level(text: &str) -> Result<f64, String> {
    number_in(text, 0.0, 4.0)
}

/// A number from `low` to `high`, both included.
fn number_in(text: &str, low: f64, high: f64) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if (low..=high).contains(&x) => Ok(x),
        Ok(_) => Err(format!("must be a number in {low}..={high}")),
        Err(e) => Err(e.to_string()),
    }
}

/// A share in (0, 1].
fn share(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(share) if share > 0.0 && share <= 1.0 => Ok(share),
        Ok(_) => Err("must be a number in (0, 1]".into()),
        Err(e) => Err(e.to_string()),
    }
}

/// A relative error of the IR rays' range in [0, 0.3].
fn ir_noise(text: &str) -> Result<f64, String> {
    number_in(text, 0.0, 0.3)
}

#[derive(Debug, Args)]
pub struct OnlineArgs {
    /// World the robot acts in: a built-in name or a TOML file. It learns its obstacles and
    /// target itself; it is told the arena's size and the poses it is placed at.
    #[arg(long, default_value = "concave")]
    pub world: String,
    /// Seed of the GA and of reality's random differences.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Try every individual on the real robot instead of evolving in a learned model.
    #[arg(long)]
    pub model_free: bool,
    /// A failure from a leg or motion on, which the robot is not told of:
    /// `blind:F,FL@leg=16` (sensors read 0), `stuck1:R@step=2000` (read 1),
    /// `motor:left=0.7@leg=20` (a weak wheel, from the next leg placed). Sensors: L, FL, F, FR,
    /// R, B.
    #[arg(long, value_name = "SPEC")]
    pub fault: Option<String>,
    /// The controller the robot starts with: `random` (drawn from the seed), `handcoded`, or a
    /// controller file.
    #[arg(long, default_value = "random")]
    pub controller: String,
    /// Most real legs to drive before giving up (default: 2000 model-based, 200000
    /// model-free).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub max_legs: Option<u64>,
    /// Model-based: most generations evolved in the model after each failed leg (fewer once
    /// the model's best completes all 64 legs there).
    #[arg(long, value_name = "N", default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub generations_per_update: u32,
    /// Model-based: the share of MaxSteps within which a leg counts as completed in the model
    /// (the real robot is slower than the model; 1: the full MaxSteps).
    #[arg(long, value_name = "SHARE", default_value_t = 0.8, value_parser = share)]
    pub model_steps: f64,
    /// Model-based: training noise in the learned model (0: the exact simulator on the map;
    /// 1 as `evolve --train-noise 1`).
    #[arg(long, value_name = "LEVEL", default_value_t = 1.0, value_parser = noise_level)]
    pub model_noise: f64,
    /// Model-based: draws of the model's noise each controller is scored in each generation; a
    /// leg counts in the model only when completed in every draw.
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=16))]
    pub model_draws: u32,
    /// Model-based: the relative error of each IR ray's range in the model, drawn per leg as
    /// reality's thresholds differ from sensor to sensor (0: none; reality's is 0.1).
    #[arg(long, value_name = "SD", default_value_t = 0.1, value_parser = ir_noise)]
    pub model_ir_noise: f64,
    /// Reality's noise level: 0 the same physics with no noise, 1 the realistic envelope, 2
    /// double.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(0..=2))]
    pub noise: u8,
    /// A TOML file whose `[model]`, `[ga]` and `[reality]` tables override the defaults.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Write online.json, the final controller (controller.json), every controller downloaded
    /// (downloads.json), the real trajectory (trajectory.csv), the learned world as a world
    /// file (learned-world.toml), the learned map beside the true world (learned-map.svg/png)
    /// and the real legs over time (legs.svg/png) into DIR.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub replace: Replace,
    #[command(flatten)]
    pub summary: JsonSummary,
    #[command(flatten)]
    pub threads: Threads,
    /// Model-based: simulate every leg in the model, none taken from an earlier one whose
    /// controller chose the same motions in every state that leg sensed. The results are the
    /// same bits either way; only the time differs.
    #[arg(long)]
    pub no_memo: bool,
}

// The flags several subcommands share, each declared once and flattened into them. A flag
// that `requires` or `conflicts_with` another names a flag of the command it is part of.

/// `--threads` of a command whose results do not depend on its thread count.
#[derive(Debug, Args)]
pub struct Threads {
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long, value_parser = thread_count)]
    pub threads: Option<usize>,
}

impl Threads {
    /// The worker pool of these threads.
    pub fn pool(&self) -> anyhow::Result<rayon::ThreadPool> {
        crate::worker_pool(self.threads)
    }
}

/// `--force` of a command that writes its files into `--out DIR` only when asked to.
#[derive(Debug, Args)]
pub struct Replace {
    /// Replace those files when DIR holds them already.
    #[arg(long, requires = "out")]
    pub force: bool,
}

/// `--json` of a command that prints a summary (`run`, `online`).
#[derive(Debug, Args)]
pub struct JsonSummary {
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// `--controller` of a command that reads a controller's truth table (`map`, `export`,
/// `minimize`).
#[derive(Debug, Args)]
pub struct ControllerFile {
    /// Controller file (JSON), or `handcoded`.
    #[arg(long)]
    pub controller: String,
}

/// `--controller` of a command that drives the robot with it (`run`, `assess`).
#[derive(Debug, Args)]
pub struct DrivenController {
    /// Controller file (JSON), or `handcoded` for the built-in hand-coded controller.
    #[arg(long)]
    pub controller: String,
}

/// `--legs` of a command that draws a trajectory (`evolve`, `run`).
#[derive(Debug, Args)]
pub struct Legs {
    /// Draw only these legs in the trajectory figure and the report's (e.g. `1-8,55`; legs are
    /// numbered 1 to 64, leg 1 from the start, leg n from new position n − 1; default all).
    #[arg(long, value_name = "SPEC")]
    pub legs: Option<String>,
}

/// The plan directory `job` and `slurm` take.
#[derive(Debug, Args)]
pub struct PlanDir {
    /// A reproduction's or a sweep's directory (from `--plan-only`).
    pub dir: PathBuf,
}

/// `--config` of a command that drives a controller in the model or in reality (`run`,
/// `assess`).
#[derive(Debug, Args)]
pub struct ModelConfig {
    /// A TOML file whose `[model]` table overrides the robot model (and `[reality]`, reality).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
}

/// `--noise` of a command with `--reality`.
#[derive(Debug, Args)]
pub struct RealityNoise {
    /// Reality's noise level: 0 the same physics with no noise, 1 the realistic envelope, 2
    /// double.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(0..=2), requires = "reality")]
    pub noise: u8,
}

/// `--hardware` of a command with `--reality`.
#[derive(Debug, Args)]
pub struct InTheLoop {
    /// Take every motion from this circuit, the controller loaded into it through its
    /// configuration chain (hardware in the loop).
    #[arg(long, value_enum, conflicts_with = "reality")]
    pub hardware: Option<Hardware>,
}
