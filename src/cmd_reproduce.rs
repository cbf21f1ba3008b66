//! `gatebot reproduce`: every experiment of the paper over many seeds (paper §7), with the
//! random-search baseline, replays on unseen worlds, the hand-coded controller and ablations.
//!
//! The plan is a list of runs (experiment × seed, then random search × seed). Each finished
//! run is written at once to `jobs/` in the output directory, with everything that defines it,
//! so `--resume` (or a rerun after a kill) keeps every finished run and a run is never reused
//! for a different definition. The tables and figures are then made from the runs.

use std::path::{Path, PathBuf};
use std::time::Instant;

use gatebot_core::experiments::jobs::{self, Job};
use gatebot_core::experiments::plan::{Findings, MAX_SEEDS, Plan};
use gatebot_core::experiments::replays::{Curve, Replays};
use gatebot_core::experiments::sim_to_real::SimToReal;
use gatebot_reality::{RealityModel, RealityParams};
use gatebot_render as render;
use indicatif::{ProgressBar, ProgressStyle};

use crate::args::ReproduceArgs;
use crate::files::{OutDir, create_dir, write_atomic};
use crate::input::bad;
use crate::plan_dir::reproduction::{missing_jobs, read_plan, reproduction_tasks, run_plan};
use crate::plan_dir::{prepare_out_dir, refuse_unfinished, write_list};

pub fn reproduce(args: &ReproduceArgs) -> anyhow::Result<()> {
    let (plan, held) = match &args.plan.resume {
        Some(dir) => {
            let held = OutDir::lock(dir)?;
            (read_plan(dir)?, held)
        }
        None => {
            if !(1..=MAX_SEEDS).contains(&args.seeds) {
                return bad("--seeds", format!("must be 1 to {MAX_SEEDS}"));
            }
            let mut plan = Plan::new(args.seeds, args.generations, args.quick);
            if let Some(n) = args.online_seeds {
                plan.online_seeds = n;
            }
            let out = args
                .plan
                .out
                .clone()
                .unwrap_or(PathBuf::from("runs/reproduce"));
            if let Err(e) = plan.check() {
                let flag = if e.field == "online_seeds" {
                    "--online-seeds"
                } else {
                    "--generations"
                };
                return bad(flag, e);
            }
            let held = prepare_out_dir(&out, &plan, args.plan.force)?;
            (plan, held)
        }
    };
    let out = held.path();
    if args.plan.plan_only {
        return write_job_list(&plan, out);
    }
    if args.plan.collect_only {
        refuse_unfinished(out, &missing_jobs(&plan, out)?, jobs::all(&plan).len())?;
    }
    let pool = args.plan.threads.pool()?;
    let started = Instant::now();
    let tasks = reproduction_tasks()?;
    let leg_reuse = !args.no_memo;
    let (runs, online, random) = pool.install(|| run_plan(&plan, &tasks, out, leg_reuse))?;
    let findings = Findings {
        plan,
        runs,
        random,
        online,
        tasks,
        seconds: started.elapsed().as_secs_f64(),
        resumed: args.plan.resume.is_some(),
        threads: pool.current_num_threads(),
        machine: machine(),
    };
    let headline = write_up(&findings, out)?;
    outln!(
        "{headline}\nWrote {}/: reproduction.json, reproduction.md, reproduction.html, \
         figures/ and jobs/.",
        out.display()
    )?;
    Ok(())
}

/// `--plan-only`: writes `job-list.json` beside the plan and says how to run the jobs.
fn write_job_list(plan: &Plan, out: &Path) -> anyhow::Result<()> {
    let all = jobs::all(plan);
    let list: Vec<serde_json::Value> = all
        .iter()
        .enumerate()
        .map(|(index, job)| {
            serde_json::json!({
                "index": index,
                "kind": match job {
                    Job::Evolution(_) => "evolution",
                    Job::Online(_) => "online",
                    Job::Search { .. } => "random-search",
                    Job::Adapt { .. } => "online-from-prior",
                },
                "file": format!("jobs/{}", job.file_name()),
                "after": job.after(),
            })
        })
        .collect();
    write_list(out, list)?;
    let count = |f: fn(&Job) -> bool| all.iter().filter(|j| f(j)).count();
    let searches = count(|j| matches!(j, Job::Search { .. }));
    let adaptations = count(|j| matches!(j, Job::Adapt { .. }));
    let online = count(|j| matches!(j, Job::Online(_)));
    let evolutions = count(|j| matches!(j, Job::Evolution(_)));
    outln!(
        "{} jobs: {evolutions} evolutions (0–{}), {online} on-line runs in reality ({}–{}), \
         then {searches} random searches and {adaptations} on-line runs from the prior, each \
         after its evolution. Run one with `gatebot job {dir} INDEX`, all on Slurm with \
         `gatebot slurm {dir} --submit`, then `gatebot reproduce --resume {dir} \
         --collect-only`.",
        all.len(),
        evolutions - 1,
        evolutions,
        evolutions + online - 1,
        dir = out.display()
    )?;
    Ok(())
}

/// Writes the write-up of `findings` into `out`: the JSON, Markdown, HTML and figures;
/// returns its one-line summary.
fn write_up(findings: &Findings, out: &Path) -> anyhow::Result<String> {
    let replays = Replays::measure(findings)?;
    let curve = Curve::measure(findings)?;
    let real = in_reality(findings)?;
    let write_up =
        render::reproduction::write_up(findings, &replays, curve.as_ref(), real.as_ref())?;
    create_dir(&out.join("figures"))?;
    for f in &write_up.figures {
        write_atomic(&out.join("figures").join(&f.file), f.svg.as_bytes(), false)?;
    }
    write_atomic(
        &out.join("reproduction.json"),
        write_up.json.as_bytes(),
        true,
    )?;
    write_atomic(
        &out.join("reproduction.md"),
        write_up.markdown.as_bytes(),
        true,
    )?;
    write_atomic(
        &out.join("reproduction.html"),
        write_up.html.as_bytes(),
        true,
    )?;
    Ok(write_up.headline)
}

/// The sim-to-real section's controllers driven in reality (its default parameters), with a
/// progress bar.
fn in_reality(findings: &Findings) -> anyhow::Result<Option<SimToReal>> {
    let bar = ProgressBar::new(SimToReal::cells(findings) as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "in reality [{bar:30}] {pos}/{len} controller × world × noise  {elapsed_precise} \
             ETA {eta}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    let real = SimToReal::measure(
        findings,
        |level| RealityModel::new(RealityParams::default(), level),
        || bar.inc(1),
    )?;
    bar.finish_and_clear();
    Ok(real)
}

/// The processor and system, for the record.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "an unknown processor".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!(
        "{cpu} ({cores} cores, {} {})",
        std::env::consts::OS,
        std::env::consts::ARCH
    )
}
