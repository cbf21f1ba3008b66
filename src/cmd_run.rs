//! `gatebot run`: replays one controller in one world, with no learning, and reports what
//! happened (SPEC §4); `--out DIR` also keeps the trajectory (CSV and pictures) and a report.
//! With `--reality` the episode and legs run in the physics stand-in for the real world, and
//! `--out` adds the episode beside the exact simulator's (`transfer.svg`/`.png`, and in the
//! report); the pictures draw the world as its file has it, not as reality moved it each leg.
//! With `--hardware verilator` every motion comes from a Verilator model of the FPGA's fabric,
//! the controller clocked into it through its configuration chain (hardware in the loop): the
//! episode, legs and trajectory are the software's, and the summary says what the circuit took.

use std::fmt::Write as _;
use std::path::Path;

use gatebot_core::ehw::fpga;
use gatebot_core::experiments::assess::WorldAssessment;
use gatebot_core::sim::circuit::InTheLoop;
use gatebot_core::sim::task::Trajectory;
use gatebot_core::sim::world_model::WorldModel;
use gatebot_reality::RealityModel;
use gatebot_render::hardware::{self as render_hw, CircuitUse};
use gatebot_render::{TransferFigure, text};

use crate::args::{Hardware, RunArgs};
use crate::figures;
use crate::files::{OutDir, write_atomic};
use crate::hardware::Verilated;
use crate::input::{bad, load_config, load_reality, load_robot_controller, load_task, parse_legs};

pub fn run(args: &RunArgs) -> anyhow::Result<()> {
    let legs = parse_legs(args.drawn.legs.as_deref())?;
    let config = load_config(args.overrides.config.as_ref())?;
    let task = load_task(&args.world, config.model)?;
    let (_, pla, controller) = load_robot_controller(&args.input.controller)?;
    let mut trajectory = Trajectory::default();
    let mut circuit_use = None;
    let (assessment, summary) = if let Some(Hardware::Verilator) = args.circuit.hardware {
        let bits = match fpga::fabric_bits(&pla) {
            Ok(b) => b,
            Err(e) => return bad(&args.input.controller, e),
        };
        let circuit = Verilated::start()?;
        circuit.load(&bits)?;
        let wired = InTheLoop::new(task.scene().clone(), &circuit);
        let hil = task.in_simulator(task.world().clone(), wired);
        let episode = hil.run(&controller, &mut trajectory);
        let a = WorldAssessment::with_episode(&hil, &controller, episode);
        let (clock_cycles, motions) = circuit.finish()?;
        let used = CircuitUse {
            hardware: "verilator",
            clock_cycles,
            motions,
        };
        circuit_use = Some(used);
        let summary = render_hw::with_circuit(text::run_json(&args.input.controller, &a), &used);
        (a, summary)
    } else if args.reality {
        let params = load_reality(args.overrides.config.as_ref())?;
        let real = RealityModel::new(params, f64::from(args.real.noise)).task(&task, args.seed);
        let episode = real.run(&controller, &mut trajectory);
        let a = WorldAssessment::with_episode(&real, &controller, episode);
        let summary =
            text::reality_run_json(&args.input.controller, &a, args.real.noise, args.seed);
        (a, summary)
    } else {
        let episode = task.run(&controller, &mut trajectory);
        let a = WorldAssessment::with_episode(&task, &controller, episode);
        let summary = text::run_json(&args.input.controller, &a);
        (a, summary)
    };
    let written = files(args.reality);
    if let Some(dir) = &args.out {
        let held = OutDir::claim(dir, &written, args.replace.force)?;
        let dir = held.path();
        write_replay(dir, &summary, &trajectory)?;
        figures::write_trajectory(dir, &task, &trajectory, &args.input.controller, legs)?;
        let mut report = gatebot_render::Report::new(
            &task,
            &trajectory,
            &args.input.controller,
            controller.table(),
        );
        report.sensed = Some(&assessment.sensed);
        report.legs = legs;
        let mut exact = Trajectory::default();
        let names = [
            format!("{}, exact simulator", args.input.controller),
            format!(
                "{}, reality (noise {}, seed {})",
                args.input.controller, args.real.noise, args.seed
            ),
        ];
        if args.reality {
            task.run(&controller, &mut exact);
            let names = [names[0].as_str(), names[1].as_str()];
            let transfer = TransferFigure::new(&task, &exact, &trajectory, names);
            figures::write_transfer(dir, &transfer)?;
            report.transfer = Some(transfer);
        }
        figures::write_report(dir, &report)?;
    }
    if args.summary.json {
        outln!("{}", serde_json::to_string_pretty(&summary)?)
    } else {
        let line = if args.reality {
            text::reality_run_line(
                &args.input.controller,
                &assessment,
                args.real.noise,
                args.seed,
            )
        } else {
            text::run_line(&args.input.controller, &assessment)
        };
        outln!("{line}")?;
        if let Some(used) = &circuit_use {
            outln!("{}", render_hw::circuit_line(used))?;
        }
        match &args.out {
            Some(dir) => outln!("{}", text::wrote_line(&written, &dir.display().to_string())),
            None => Ok(()),
        }
    }
}

/// Every file `run --out` writes (in `reality`, also the transfer figure).
fn files(reality: bool) -> Vec<&'static str> {
    let mut files = vec!["summary.json", "trajectory.csv"];
    files.extend(figures::TRAJECTORY);
    if reality {
        files.extend(figures::TRANSFER);
    }
    files.push(figures::REPORT);
    files
}

/// `summary.json` and `trajectory.csv` (one line per step) in `dir`.
fn write_replay(dir: &Path, summary: &serde_json::Value, t: &Trajectory) -> anyhow::Result<()> {
    let mut text = serde_json::to_string_pretty(summary)?;
    text.push('\n');
    write_atomic(&dir.join("summary.json"), text.as_bytes(), false)?;
    let mut csv = String::from("step,leg,x,y,heading,inputs,motion,hit\n");
    for (k, s) in t.steps.iter().enumerate() {
        writeln!(
            csv,
            "{k},{},{},{},{},{},{},{}",
            s.leg, s.to.x, s.to.y, s.to.heading, s.inputs, s.motion as u8, s.hit as u8
        )?;
    }
    write_atomic(&dir.join("trajectory.csv"), csv.as_bytes(), false)
}
