//! `gatebot`: the command-line tool. It owns the flags, the file system, the terminal and the
//! thread pool; everything it computes comes from `gatebot-core`.

#![forbid(unsafe_code)]

/// `println!` that returns an error instead of panicking when standard output cannot be
/// written (a full disk, a closed pipe): `outln!(...)?`.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::files::write_stdout(format_args!($($arg)*))
    };
}

mod args;
mod cmd_assess;
mod cmd_bench;
mod cmd_cluster;
mod cmd_evolve;
mod cmd_export;
mod cmd_import;
mod cmd_map;
mod cmd_minimize;
mod cmd_online;
mod cmd_reproduce;
mod cmd_run;
mod cmd_sweep;
mod cmd_worlds;
mod figures;
mod files;
mod hardware;
mod input;
mod kinds;
mod plan_dir;

use std::io::Write as _;
use std::process::ExitCode;

use anyhow::Context as _;
use clap::{CommandFactory as _, Parser};

use crate::args::{Cli, Command};
use crate::input::BadInput;

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(err) => {
            if is_broken_pipe(&err) {
                return ExitCode::SUCCESS;
            }
            // stderr that cannot be written leaves only the exit code to tell
            let mut stderr = std::io::stderr();
            if let Some(bad) = err.downcast_ref::<BadInput>() {
                let _ = writeln!(stderr, "gatebot: {bad}");
                return ExitCode::from(2);
            }
            let _ = writeln!(stderr, "gatebot: {err:#}");
            ExitCode::from(1)
        }
    }
}

/// The worker threads of an evolution: `threads` of them, or one per core for `None`.
fn worker_pool(threads: Option<usize>) -> anyhow::Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .context("cannot start worker threads")
}

fn run() -> anyhow::Result<ExitCode> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(&e),
    };
    match cli.command {
        Command::Evolve(a) => cmd_evolve::evolve(&a),
        Command::Run(a) => cmd_run::run(&a),
        Command::Assess(a) => cmd_assess::assess(&a),
        Command::Worlds(a) => cmd_worlds::worlds(&a),
        Command::Bench(a) => cmd_bench::bench(&a),
        Command::Map(a) => cmd_map::map(&a),
        Command::Export(a) => cmd_export::export(&a),
        Command::Minimize(a) => cmd_minimize::minimize(&a),
        Command::Import(a) => cmd_import::import(&a),
        Command::Reproduce(a) => cmd_reproduce::reproduce(&a),
        Command::Sweep(a) => cmd_sweep::sweep(&a),
        Command::Online(a) => cmd_online::online(&a),
        // a reproduction's on-line jobs run in reality as `reproduce` runs them
        Command::Job(a) => cmd_cluster::job(&a),
        Command::Slurm(a) => cmd_cluster::slurm(&a),
    }?;
    Ok(ExitCode::SUCCESS)
}

/// What the flag parser refused: help and the version as clap prints them, every other
/// error as one line (the message, clap's tips, where to read more), exit 2.
fn usage_error(err: &clap::Error) -> anyhow::Result<ExitCode> {
    use clap::error::ErrorKind;
    match err.kind() {
        ErrorKind::DisplayHelp
        | ErrorKind::DisplayVersion
        | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            err.print().context("cannot write the help")?;
            Ok(ExitCode::from(u8::try_from(err.exit_code()).unwrap_or(2)))
        }
        _ => Err(BadInput(one_line(&err.render().to_string())).into()),
    }
}

/// clap's rendered error (`error: ...`, indented details, `tip: ...` lines, the usage and a
/// pointer to `--help`) as one line: `MESSAGE DETAILS (TIPS); see `gatebot CMD --help``.
fn one_line(rendered: &str) -> String {
    let mut lines = rendered.lines().map(str::trim).filter(|l| !l.is_empty());
    let mut message = lines
        .next()
        .unwrap_or_default()
        .trim_start_matches("error: ")
        .to_string();
    let mut tips = Vec::new();
    for line in lines {
        if let Some(tip) = line.strip_prefix("tip: ") {
            tips.push(tip);
        } else if !line.starts_with("Usage: ") && !line.starts_with("For more information") {
            message.push(' ');
            message.push_str(line);
        }
    }
    if !tips.is_empty() {
        message.push_str(&format!(" ({})", tips.join("; ")));
    }
    format!("{message}; see `{} --help`", command_path())
}

/// `gatebot SUBCOMMAND` when the first argument names one, else `gatebot`.
fn command_path() -> String {
    let first = std::env::args().nth(1).unwrap_or_default();
    let known = Cli::command()
        .get_subcommands()
        .any(|c| c.get_name() == first);
    if known {
        format!("gatebot {first}")
    } else {
        "gatebot".into()
    }
}

fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
