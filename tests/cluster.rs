//! A reproduction run as separate jobs (`reproduce --plan-only`, `gatebot job`, `reproduce
//! --resume --collect-only`, `gatebot slurm`): the fast tier checks the plan, the job list, the
//! scripts and the refusals; the slow tier runs every job of a plan one by one, and the whole
//! plan on a real single-node Slurm (started by `scripts/slurm-local`; SKIPPED where it is
//! not running, failing under `CI=true`), each against a local run, byte for byte but for
//! the timing fields.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::common::{assert_ok, assert_one_line_error, command, gatebot, read_json, stdout};

/// The tiny plan of the reproduction tests: seed 1, 2 generations.
const TINY: [&str; 4] = ["--seeds", "1", "--generations", "2"];

/// The plan the jobs of the slow tier run: the quick plan cut to 2 generations (seeds 1 and
/// 2, and a sim-to-real section small enough to take seconds where the tiny plan's takes a
/// minute).
const QUICK_TWO: [&str; 3] = ["--quick", "--generations", "2"];

/// `reproduce.json` without the fields that differ between runs of the same plan.
fn results(mut r: Value) -> Value {
    for key in ["seconds", "resumed", "threads", "machine"] {
        r.as_object_mut().unwrap().remove(key);
    }
    r
}

/// Writes the plan of `plan` into `dir/out` and returns its job list.
fn plan_only(dir: &Path, out: &str, plan: &[&str]) -> Vec<Value> {
    let o = gatebot(
        dir,
        &[&["reproduce", "--plan-only", "--out", out], plan].concat(),
    );
    assert_ok(&o);
    let list = read_json(&dir.join(out).join("job-list.json"));
    let jobs = list["jobs"].as_array().unwrap().clone();
    assert!(
        stdout(&o).starts_with(&format!("{} jobs: ", jobs.len())),
        "{}",
        stdout(&o)
    );
    jobs
}

#[test]
fn a_plan_lists_its_jobs_and_runs_none() {
    let tmp = tempfile::tempdir().unwrap();
    let jobs = plan_only(tmp.path(), "p", &TINY);
    let dir = tmp.path().join("p");
    assert!(dir.join("plan.json").exists());
    assert_eq!(std::fs::read_dir(dir.join("jobs")).unwrap().count(), 0);
    assert!(!dir.join("reproduction.json").exists());
    for (i, job) in jobs.iter().enumerate() {
        assert_eq!(job["index"], i);
        let file = job["file"].as_str().unwrap();
        assert!(
            file.starts_with("jobs/") && file.ends_with(".json"),
            "{job}"
        );
    }
    // the jobs without a wait first; then a random search in convex and concave, each after
    // its own evolution, and the three faults' on-line runs from the generalist prior, after
    // its evolution
    let waiting: Vec<&Value> = jobs.iter().filter(|j| !j["after"].is_null()).collect();
    assert_eq!(waiting.len(), 2 + 3);
    assert_eq!(
        jobs.len() - waiting.len(),
        jobs.iter().position(|j| !j["after"].is_null()).unwrap()
    );
    let after = |j: &Value| {
        let file = jobs[j["after"].as_u64().unwrap() as usize]["file"].as_str();
        file.unwrap().trim_start_matches("jobs/").to_string()
    };
    let kinds: Vec<&str> = waiting
        .iter()
        .map(|j| j["kind"].as_str().unwrap())
        .collect();
    assert_eq!(
        kinds,
        [&["random-search"; 2][..], &["online-from-prior"; 3]].concat()
    );
    for s in &waiting[..2] {
        let file = format!("jobs/random-{}", after(s));
        assert_eq!(s["file"].as_str().unwrap(), file, "{s}");
    }
    for a in &waiting[2..] {
        assert_eq!(after(a), "generated-redrawn-seed1.json", "{a}");
        assert!(
            a["file"].as_str().unwrap().ends_with("-prior-seed1.json"),
            "{a}"
        );
    }
}

#[test]
fn a_job_out_of_order_or_range_is_refused_in_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let jobs = plan_only(tmp.path(), "p", &TINY);
    let last = jobs.len() - 1;
    let o = gatebot(tmp.path(), &["job", "p", &(last + 1).to_string()]);
    assert_one_line_error(&o, 2, &["INDEX", &format!("jobs 0 to {last}")]);
    let search = jobs.iter().find(|j| !j["after"].is_null()).unwrap();
    let o = gatebot(tmp.path(), &["job", "p", &search["index"].to_string()]);
    let after = search["after"].to_string();
    assert_one_line_error(&o, 2, &["needs job", &after, "finished first"]);
    let o = command(tmp.path())
        .args(["job", "p"])
        .env_remove("SLURM_ARRAY_TASK_ID")
        .output()
        .unwrap();
    assert_one_line_error(&o, 2, &["INDEX", "SLURM_ARRAY_TASK_ID"]);
    let o = command(tmp.path())
        .args(["job", "p"])
        .env("SLURM_ARRAY_TASK_ID", "x1")
        .output()
        .unwrap();
    assert_one_line_error(&o, 2, &["SLURM_ARRAY_TASK_ID", "x1"]);
    let o = gatebot(tmp.path(), &["job", "none", "0"]);
    assert_one_line_error(&o, 2, &["none", "plan.json"]);
    // collecting before the jobs finished names how many are missing, and writes nothing
    let o = gatebot(
        tmp.path(),
        &["reproduce", "--resume", "p", "--collect-only"],
    );
    assert_one_line_error(&o, 2, &[&format!("{} of {} jobs", jobs.len(), jobs.len())]);
    assert!(!tmp.path().join("p/reproduction.json").exists());
}

#[test]
fn slurm_writes_two_arrays_and_a_collect_job_after_them() {
    let tmp = tempfile::tempdir().unwrap();
    let jobs = plan_only(tmp.path(), "p", &TINY);
    let args = [
        "slurm",
        "p",
        "--partition",
        "short",
        "--time",
        "0:30:00",
        "--cpus-per-task",
        "3",
        "--max-parallel",
        "4",
    ];
    assert_ok(&gatebot(tmp.path(), &args));
    let slurm = tmp.path().join("p/slurm");
    let read = |f: &str| std::fs::read_to_string(slurm.join(f)).unwrap();
    let evolutions = jobs.iter().filter(|j| j["after"].is_null()).count();
    let e = read("runs.sbatch");
    for line in [
        "#SBATCH --partition=short",
        "#SBATCH --time=0:30:00",
        "#SBATCH --cpus-per-task=3",
        &format!("#SBATCH --array=0-{}%4", evolutions - 1),
        "\"$SLURM_ARRAY_TASK_ID\" --threads 3",
    ] {
        assert!(e.contains(line), "{line}: {e}");
    }
    let s = read("searches.sbatch");
    assert!(
        s.contains(&format!(
            "#SBATCH --array={evolutions}-{}%4",
            jobs.len() - 1
        )),
        "{s}"
    );
    assert!(read("collect.sbatch").contains("--collect-only"));
    let submit = read("submit.sh");
    assert!(submit.contains("--dependency=afterok"), "{submit}");
    for bad in [["--time", "1:00\n#SBATCH --x"], ["--partition", "a b"]] {
        let o = gatebot(tmp.path(), &[&["slurm", "p"], &bad[..]].concat());
        assert_one_line_error(&o, 2, &[bad[0]]);
    }
}

/// Every job of the quick plan cut to 2 generations run by index (one of them twice), then
/// collected: the report of a local run.
#[test]
#[ignore = "slow tier (a quick plan job by job and at once, about 30 s on 2 cores): cargo test -- --ignored"]
fn jobs_run_one_by_one_then_collected_make_the_local_report() {
    let tmp = tempfile::tempdir().unwrap();
    let jobs = plan_only(tmp.path(), "p", &QUICK_TWO);
    for i in 0..jobs.len() {
        assert_ok(&gatebot(
            tmp.path(),
            &["job", "p", &i.to_string(), "--threads", "1"],
        ));
    }
    let again = gatebot(tmp.path(), &["job", "p", "0"]);
    assert!(
        stdout(&again).contains("nothing to do"),
        "{}",
        stdout(&again)
    );
    let collect = ["reproduce", "--resume", "p", "--collect-only"];
    assert_ok(&gatebot(tmp.path(), &collect));
    assert_ok(&gatebot(
        tmp.path(),
        &[&["reproduce", "--out", "local"], &QUICK_TWO[..]].concat(),
    ));
    let read = |d: &str| results(read_json(&tmp.path().join(d).join("reproduction.json")));
    assert_eq!(read("p"), read("local"));
}

/// The single-node Slurm `scripts/slurm-local` starts, if it runs: `SLURM_CONF` set and
/// `sinfo` answering. Under `CI=true` it must.
fn slurm_running() -> bool {
    let up = std::env::var_os("SLURM_CONF").is_some()
        && Command::new("sinfo")
            .arg("-h")
            .output()
            .is_ok_and(|o| o.status.success());
    if !up {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true but no Slurm answers: .ci/run starts one with scripts/slurm-local"
        );
        eprintln!(
            "SKIPPED: no Slurm is running (start one with `scripts/slurm-local start DIR` and \
             export SLURM_CONF=DIR/slurm.conf)"
        );
    }
    up
}

/// Our jobs still in the queue, by the names `gatebot slurm` gives them.
fn queued() -> Vec<String> {
    let o = Command::new("squeue")
        .args([
            "-h",
            "-o",
            "%i %T",
            "--name=gatebot-runs,gatebot-searches,gatebot-collect",
        ])
        .output()
        .expect("squeue runs");
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(str::to_string)
        .collect()
}

/// Waits until none of our jobs is queued or running.
fn wait_for_queue(limit: Duration) {
    let start = Instant::now();
    while !queued().is_empty() {
        assert!(start.elapsed() < limit, "still queued: {:?}", queued());
        std::thread::sleep(Duration::from_secs(2));
    }
}

/// `gatebot slurm --submit` on a plan, and the reproduction.json it collects.
fn submit(dir: &Path, out: &str) -> PathBuf {
    let o = gatebot(
        dir,
        &[
            "slurm",
            out,
            "--submit",
            "--cpus-per-task",
            "1",
            "--time",
            "30",
        ],
    );
    assert_ok(&o);
    assert!(stdout(&o).starts_with("Submitted "), "{}", stdout(&o));
    dir.join(out).join("reproduction.json")
}

/// The quick reproduction through a real Slurm is the local one; a plan whose jobs were
/// cancelled half-way and submitted again ends the same too.
#[test]
#[ignore = "slow tier (a quick plan on Slurm twice and once locally, about a minute on 2 cores): cargo test -- --ignored"]
fn a_reproduction_on_slurm_is_the_local_one_even_after_scancel() {
    if !slurm_running() {
        return;
    }
    assert!(
        queued().is_empty(),
        "other gatebot jobs queued: {:?}",
        queued()
    );
    let tmp = tempfile::tempdir().unwrap();
    plan_only(tmp.path(), "slurm", &QUICK_TWO);
    let report = submit(tmp.path(), "slurm");
    assert_ok(&gatebot(
        tmp.path(),
        &[&["reproduce", "--out", "local"], &QUICK_TWO[..]].concat(),
    ));
    wait_for_queue(Duration::from_secs(900));
    let read = |p: &Path| results(read_json(p));
    let local = read(&tmp.path().join("local/reproduction.json"));
    assert!(report.exists(), "the collect job wrote no report");
    assert_eq!(read(&report), local);

    // cancelled once some jobs finished: the rest run when submitted again
    plan_only(tmp.path(), "cancelled", &QUICK_TWO);
    let report = submit(tmp.path(), "cancelled");
    let jobs = tmp.path().join("cancelled/jobs");
    let start = Instant::now();
    while std::fs::read_dir(&jobs).unwrap().count() < 2 {
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no job finished"
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    for name in ["gatebot-runs", "gatebot-searches", "gatebot-collect"] {
        let cancel = Command::new("scancel").args(["--name", name]).status();
        assert!(cancel.unwrap().success(), "scancel --name {name}");
    }
    wait_for_queue(Duration::from_secs(60));
    assert!(!report.exists(), "cancelled before the collect job ran");
    let report = submit(tmp.path(), "cancelled");
    wait_for_queue(Duration::from_secs(600));
    assert_eq!(read(&report), local);
}

/// A grid of two points in one world with one seed, two generations each.
const GRID: &str =
    "seeds = 1\nworlds = [\"convex\"]\ngenerations = 2\n[ga]\npopulation = [10, 12]\n";

#[test]
fn a_sweep_run_job_by_job_is_the_sweep_run_at_once() {
    let tmp = tempfile::tempdir().unwrap();
    let grid = crate::common::write(tmp.path(), "grid.toml", GRID);
    let at_once = ["sweep", "--config-grid", &grid, "--out", "once"];
    let o = gatebot(tmp.path(), &at_once);
    assert_ok(&o);
    assert!(stdout(&o).starts_with("2 runs"), "{}", stdout(&o));
    let csv = std::fs::read_to_string(tmp.path().join("once/sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert!(csv.starts_with("job,world,seed,ga.population,"), "{csv}");
    assert!(
        tmp.path()
            .join("once/figures/sweep-ga.population.svg")
            .exists()
    );
    let png = std::fs::read(tmp.path().join("once/figures/sweep-ga.population.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG"), "a PNG beside the SVG");
    assert!(
        stdout(&o).contains("jobs/ and 1 figure (SVG and PNG) in figures/."),
        "{}",
        stdout(&o)
    );
    let json = read_json(&tmp.path().join("once/sweep.json"));
    assert_eq!(json["runs"].as_array().unwrap().len(), 2);

    let plan = [
        "sweep",
        "--config-grid",
        &grid,
        "--out",
        "jobs",
        "--plan-only",
    ];
    let o = gatebot(tmp.path(), &plan);
    assert!(
        stdout(&o).starts_with("2 jobs (2 points × 1 worlds × 1 seeds)"),
        "{}",
        stdout(&o)
    );
    let collect = ["sweep", "--resume", "jobs", "--collect-only"];
    assert_one_line_error(&gatebot(tmp.path(), &collect), 2, &["2 of 2 jobs"]);
    for i in ["1", "0"] {
        assert_ok(&gatebot(tmp.path(), &["job", "jobs", i]));
    }
    assert_ok(&gatebot(tmp.path(), &collect));
    let read = |d: &str| std::fs::read(tmp.path().join(d).join("sweep.csv")).unwrap();
    assert_eq!(read("once"), read("jobs"));
    // one array of its runs and a collect job after it
    assert_ok(&gatebot(
        tmp.path(),
        &["slurm", "jobs", "--cpus-per-task", "1"],
    ));
    let runs = std::fs::read_to_string(tmp.path().join("jobs/slurm/runs.sbatch")).unwrap();
    assert!(runs.contains("#SBATCH --array=0-1\n"), "{runs}");
    let collect = std::fs::read_to_string(tmp.path().join("jobs/slurm/collect.sbatch")).unwrap();
    assert!(collect.contains("sweep --resume"), "{collect}");
}

#[test]
fn a_bad_grid_is_one_line_naming_the_file_and_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        (
            "seeds = 1\nworlds = [\"convex\"]\n[ga]\npopulation = [10, 0]\n",
            "ga.population",
        ),
        ("seeds = 1\nworlds = [\"atlantis\"]\n", "worlds[0]"),
        (
            "seeds = 1\nworlds = [\"convex\"]\n[model]\nir_range = 0.3\n",
            "model.ir_range",
        ),
        ("seeds = 1\n", "grid"),
    ];
    for (text, field) in cases {
        let grid = crate::common::write(tmp.path(), "grid.toml", text);
        let o = gatebot(
            tmp.path(),
            &["sweep", "--config-grid", &grid, "--out", "s", "--force"],
        );
        assert_one_line_error(&o, 2, &["grid.toml", field]);
        assert!(!tmp.path().join("s/plan.json").exists(), "{text}");
    }
}
