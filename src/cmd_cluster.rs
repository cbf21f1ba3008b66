//! `gatebot job` and `gatebot slurm`: a reproduction's plan (`gatebot reproduce --plan-only`)
//! run as separate jobs. `job` runs one job of the plan and writes only its result file,
//! atomically; `slurm` writes the plan as two Slurm job arrays — the evolutions, then the
//! random searches that spend their budgets — and a collect job after them
//! (`reproduce --resume DIR --collect-only`), and submits them with `--submit`.

use std::path::Path;
use std::process::Command;

use anyhow::Context;
use gatebot_core::experiments::jobs;

use crate::args::{JobArgs, SlurmArgs};
use crate::cmd_reproduce::{Ran, read_plan, run_job};
use crate::files::{create_dir, write_atomic};
use crate::input::bad;

pub fn job(args: &JobArgs) -> anyhow::Result<()> {
    let index = match args.index {
        Some(index) => index,
        None => array_task_id()?,
    };
    let plan = read_plan(&args.dir)?;
    let pool = crate::worker_pool(args.threads)?;
    let (job, ran) = pool.install(|| run_job(&plan, &args.dir, index))?;
    let what = match ran {
        Ran::Now => "finished",
        Ran::Before => "was finished already: nothing to do",
    };
    outln!("job {index} (jobs/{}) {what}.", job.file_name())?;
    Ok(())
}

/// The index of this Slurm array task.
fn array_task_id() -> anyhow::Result<usize> {
    match std::env::var("SLURM_ARRAY_TASK_ID") {
        Ok(text) => match text.parse() {
            Ok(index) => Ok(index),
            Err(_) => bad("SLURM_ARRAY_TASK_ID", format!("not a job index: {text:?}")),
        },
        Err(_) => bad(
            "INDEX",
            "give a job index, or run as a Slurm array task (SLURM_ARRAY_TASK_ID)",
        ),
    }
}

/// The scripts `gatebot slurm` writes into `DIR/slurm/`, in the order they are submitted.
const SCRIPTS: [&str; 3] = ["evolutions.sbatch", "searches.sbatch", "collect.sbatch"];

pub fn slurm(args: &SlurmArgs) -> anyhow::Result<()> {
    check_slurm_word("--time", &args.time)?;
    if let Some(p) = &args.partition {
        check_slurm_word("--partition", p)?;
    }
    let plan = read_plan(&args.dir)?;
    let dir = args
        .dir
        .canonicalize()
        .with_context(|| format!("cannot resolve {}", args.dir.display()))?;
    let exe = std::env::current_exe().context("cannot find the gatebot executable")?;
    let all = jobs::all(&plan);
    let evolutions = all.iter().filter(|j| j.after().is_none()).count();
    let scripts = dir.join("slurm");
    create_dir(&scripts)?;
    create_dir(&scripts.join("logs"))?;
    let batch = Batch {
        exe: &exe,
        dir: &dir,
        args,
    };
    let texts = [
        batch.array("evolutions", 0, evolutions - 1),
        batch.array("searches", evolutions, all.len() - 1),
        batch.collect(),
    ];
    for (file, text) in SCRIPTS.iter().zip(&texts) {
        write_atomic(&scripts.join(file), text.as_bytes(), true)?;
    }
    write_atomic(&scripts.join("submit.sh"), submit_script().as_bytes(), true)?;
    if !args.submit {
        outln!(
            "Wrote {}/: {} (jobs 0–{}), {} (jobs {}–{}) and {}, and submit.sh, which submits \
             them each after the one before. Submit with `gatebot slurm {} --submit` or `sh \
             {}/submit.sh`.",
            scripts.display(),
            SCRIPTS[0],
            evolutions - 1,
            SCRIPTS[1],
            evolutions,
            all.len() - 1,
            SCRIPTS[2],
            args.dir.display(),
            scripts.display()
        )?;
        return Ok(());
    }
    let mut ids: Vec<String> = Vec::new();
    for file in SCRIPTS {
        let id = sbatch(&scripts, file, ids.last().map(String::as_str))?;
        ids.push(id);
    }
    outln!(
        "Submitted {} jobs: evolutions {}, random searches {} (after them), collect {} (after \
         those), which writes {}/reproduction.json. Watch with `squeue --name=gatebot-evolutions,\
         gatebot-searches,gatebot-collect`; logs are in {}/logs/.",
        all.len(),
        ids[0],
        ids[1],
        ids[2],
        dir.display(),
        scripts.display()
    )?;
    Ok(())
}

/// A value written into a script: letters, digits and `-_.,:` only, so it cannot break out
/// of its line.
fn check_slurm_word(flag: &str, value: &str) -> anyhow::Result<()> {
    let ok = |c: char| c.is_ascii_alphanumeric() || "-_.,:".contains(c);
    if value.is_empty() || !value.chars().all(ok) {
        return bad(
            flag,
            format!("{value:?}: letters, digits and -_.,: only, as Slurm takes it"),
        );
    }
    Ok(())
}

/// What every script of one plan shares.
struct Batch<'a> {
    exe: &'a Path,
    dir: &'a Path,
    args: &'a SlurmArgs,
}

impl Batch<'_> {
    /// The `#SBATCH` lines every job has, for the job named `gatebot-NAME` logging to `log`.
    fn header(&self, name: &str, log: &str) -> String {
        let mut text = format!(
            "#!/bin/bash\n#SBATCH --job-name=gatebot-{name}\n#SBATCH --cpus-per-task={}\n\
             #SBATCH --time={}\n",
            self.args.cpus_per_task, self.args.time
        );
        if let Some(p) = &self.args.partition {
            text.push_str(&format!("#SBATCH --partition={p}\n"));
        }
        text.push_str(&format!(
            "#SBATCH --output={}\n",
            self.dir.join("slurm/logs").join(log).display()
        ));
        text
    }

    /// The array script of jobs `first` to `last` of the plan.
    fn array(&self, name: &str, first: usize, last: usize) -> String {
        let limit = self
            .args
            .max_parallel
            .map_or(String::new(), |k| format!("%{k}"));
        let mut text = self.header(name, &format!("{name}-%a.out"));
        text.push_str(&format!("#SBATCH --array={first}-{last}{limit}\n"));
        text.push_str(&format!(
            "# Made by `gatebot slurm`: one array task a job of the reproduction's plan; a \
             finished job is not run again.\nexec {} job {} \"$SLURM_ARRAY_TASK_ID\" --threads \
             {}\n",
            quoted(self.exe),
            quoted(self.dir),
            self.args.cpus_per_task
        ));
        text
    }

    /// The script that writes the report once every job has finished.
    fn collect(&self) -> String {
        let mut text = self.header("collect", "collect.out");
        text.push_str(&format!(
            "# Made by `gatebot slurm`: the report from the finished jobs.\nexec {} reproduce \
             --resume {} --collect-only --threads {}\n",
            quoted(self.exe),
            quoted(self.dir),
            self.args.cpus_per_task
        ));
        text
    }
}

/// `submit.sh`: the three scripts submitted by hand, each after the one before.
fn submit_script() -> String {
    format!(
        "#!/bin/sh\n# Made by `gatebot slurm`: submits the plan's jobs, each array after the \
         one before.\nset -e\ncd \"$(dirname \"$0\")\"\nevolutions=$(sbatch --parsable {})\n\
         searches=$(sbatch --parsable --dependency=afterok:\"${{evolutions%%;*}}\" {})\n\
         collect=$(sbatch --parsable --dependency=afterok:\"${{searches%%;*}}\" {})\n\
         echo \"submitted: evolutions $evolutions, random searches $searches, collect \
         $collect\"\n",
        SCRIPTS[0], SCRIPTS[1], SCRIPTS[2]
    )
}

/// `path` in single quotes for a shell.
fn quoted(path: &Path) -> String {
    format!("'{}'", path.display().to_string().replace('\'', r"'\''"))
}

/// Submits `file` in `scripts` after job `after`, if any; returns its job id.
fn sbatch(scripts: &Path, file: &str, after: Option<&str>) -> anyhow::Result<String> {
    let mut command = Command::new("sbatch");
    command.current_dir(scripts).arg("--parsable");
    if let Some(id) = after {
        command.arg(format!("--dependency=afterok:{id}"));
    }
    let output = command
        .arg(file)
        .output()
        .context("cannot run sbatch (is Slurm installed, and sbatch on the PATH?)")?;
    let said = String::from_utf8_lossy(&output.stdout);
    if !output.status.success() {
        anyhow::bail!(
            "sbatch {file} failed: {}",
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    // `--parsable` prints `id` or `id;cluster`
    let id = said
        .trim()
        .split(';')
        .next()
        .unwrap_or_default()
        .to_string();
    if id.is_empty() {
        anyhow::bail!("sbatch {file} printed no job id");
    }
    Ok(id)
}
