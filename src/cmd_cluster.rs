//! `gatebot job` and `gatebot slurm`: a reproduction's or a sweep's plan (`--plan-only`) run
//! as separate jobs. `job` runs one job of the plan and writes only its result file,
//! atomically; `slurm` writes the plan as Slurm job arrays — for a reproduction the
//! evolutions, then the random searches that spend their budgets; for a sweep its runs — and
//! a collect job after them (`reproduce`/`sweep --resume DIR --collect-only`), and submits
//! them with `--submit`.

use std::path::Path;
use std::process::Command;

use anyhow::Context;
use gatebot_core::experiments::jobs;

use crate::args::{JobArgs, SlurmArgs};
use crate::files::{create_dir, write_atomic};
use crate::input::bad;
use crate::plan_dir::{self, PlanIn, Ran, read_any_plan};

/// Runs the job of `args`.
pub fn job(args: &JobArgs) -> anyhow::Result<()> {
    let index = match args.index {
        Some(index) => index,
        None => array_task_id()?,
    };
    let plan = read_any_plan(&args.plan.dir)?;
    let pool = args.threads.pool()?;
    let (file, ran) = pool.install(|| plan_dir::run_job(&plan, &args.plan.dir, index))?;
    let what = match ran {
        Ran::Now => "finished",
        Ran::Before => "was finished already: nothing to do",
    };
    outln!("job {index} (jobs/{file}) {what}.")?;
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

/// One job array: its name (`gatebot-NAME`, `NAME.sbatch`) and its first and last job.
type Array = (&'static str, usize, usize);

pub fn slurm(args: &SlurmArgs) -> anyhow::Result<()> {
    check_slurm_word("--time", &args.time)?;
    if let Some(p) = &args.partition {
        check_slurm_word("--partition", p)?;
    }
    let plan = read_any_plan(&args.plan.dir)?;
    let dir = args
        .plan
        .dir
        .canonicalize()
        .with_context(|| format!("cannot resolve {}", args.plan.dir.display()))?;
    let exe = std::env::current_exe().context("cannot find the gatebot executable")?;
    let (arrays, collect) = arrays_of(&plan);
    let scripts = dir.join("slurm");
    let batch = Batch {
        exe: &exe,
        dir: &dir,
        args,
    };
    let files = write_scripts(&batch, &arrays, collect, &scripts)?;
    let jobs = arrays.last().map_or(0, |a| a.2 + 1);
    let listed: Vec<String> = arrays
        .iter()
        .map(|(name, first, last)| format!("{name}.sbatch (jobs {first}–{last})"))
        .collect();
    if !args.submit {
        outln!(
            "Wrote {}/: {} and collect.sbatch, each to run after the one before, and \
             submit.sh, which submits them so. Submit with `gatebot slurm {} --submit` or `sh \
             {}/submit.sh`.",
            scripts.display(),
            listed.join(", "),
            args.plan.dir.display(),
            scripts.display()
        )?;
        return Ok(());
    }
    let ids = submit_all(&scripts, &files)?;
    let names: Vec<String> = files
        .iter()
        .map(|f| format!("gatebot-{}", f.trim_end_matches(".sbatch")))
        .collect();
    let submitted: Vec<String> = names
        .iter()
        .zip(&ids)
        .map(|(n, id)| format!("{n} {id}"))
        .collect();
    outln!(
        "Submitted {jobs} jobs and a collect job, each array after the one before: {}. Watch \
         with `squeue --name={}`; logs are in {}/logs/.",
        submitted.join(", "),
        names.join(","),
        scripts.display()
    )?;
    Ok(())
}

/// The job arrays of `plan` in the order they run, each after the one before, and the
/// command whose `--resume DIR --collect-only` writes the report after them.
fn arrays_of(plan: &PlanIn) -> (Vec<Array>, &'static str) {
    match plan {
        PlanIn::Reproduction(plan) => {
            let all = jobs::all(plan);
            let runs = all.iter().filter(|j| j.after().is_none()).count();
            (
                vec![("runs", 0, runs - 1), ("searches", runs, all.len() - 1)],
                "reproduce",
            )
        }
        PlanIn::Sweep(grid) => (vec![("runs", 0, grid.runs() - 1)], "sweep"),
    }
}

/// Writes the array scripts, `collect.sbatch` and `submit.sh` into `scripts`; returns the
/// scripts in the order they are submitted.
fn write_scripts(
    batch: &Batch,
    arrays: &[Array],
    collect: &str,
    scripts: &Path,
) -> anyhow::Result<Vec<String>> {
    create_dir(scripts)?;
    create_dir(&scripts.join("logs"))?;
    let mut files = Vec::new();
    for &(name, first, last) in arrays {
        let file = format!("{name}.sbatch");
        let text = batch.array(name, first, last);
        write_atomic(&scripts.join(&file), text.as_bytes(), true)?;
        files.push(file);
    }
    let text = batch.collect(collect);
    write_atomic(&scripts.join("collect.sbatch"), text.as_bytes(), true)?;
    files.push("collect.sbatch".into());
    write_atomic(
        &scripts.join("submit.sh"),
        submit_script(&files).as_bytes(),
        true,
    )?;
    Ok(files)
}

/// Submits `files` in `scripts` in turn, each after the one before; returns their job ids.
fn submit_all(scripts: &Path, files: &[String]) -> anyhow::Result<Vec<String>> {
    let mut ids: Vec<String> = Vec::new();
    for file in files {
        let id = sbatch(scripts, file, ids.last().map(String::as_str))?;
        ids.push(id);
    }
    Ok(ids)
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

    /// The script that writes the report once every job has finished: `gatebot COMMAND
    /// --resume DIR --collect-only`.
    fn collect(&self, command: &str) -> String {
        let mut text = self.header("collect", "collect.out");
        text.push_str(&format!(
            "# Made by `gatebot slurm`: the report from the finished jobs.\nexec {} {command} \
             --resume {} --collect-only --threads {}\n",
            quoted(self.exe),
            quoted(self.dir),
            self.args.cpus_per_task
        ));
        text
    }
}

/// `submit.sh`: the scripts `files` submitted by hand, each after the one before.
fn submit_script(files: &[String]) -> String {
    let mut text = String::from(
        "#!/bin/sh\n# Made by `gatebot slurm`: submits the plan's jobs, each script after the \
         one before.\nset -e\ncd \"$(dirname \"$0\")\"\n",
    );
    let mut after = None;
    for (k, file) in files.iter().enumerate() {
        let dependency = after.map_or(String::new(), |a: usize| {
            format!(" --dependency=afterok:\"${{job{a}%%;*}}\"")
        });
        text.push_str(&format!("job{k}=$(sbatch --parsable{dependency} {file})\n"));
        text.push_str(&format!("echo \"{file}: job $job{k}\"\n"));
        after = Some(k);
    }
    text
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
