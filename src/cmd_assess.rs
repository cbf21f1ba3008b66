//! `gatebot assess`: how a controller generalises. In each world of a list or a directory, the
//! 64 legs driven on their own (the generalisation measure), the paper's episode (reaches and
//! outcome) and the input states sensed; then the means over the worlds. With `--reality`,
//! how it transfers: each world's legs in reality from several seeds beside its legs in the
//! exact simulator. With `--hardware verilator` every motion in every world comes from a
//! Verilator model of the FPGA's fabric, the controller clocked in once through its
//! configuration chain; the worlds then run one after another, as one board drives them.

use gatebot_core::ehw::fpga;
use gatebot_core::experiments::assess::WorldAssessment;
use gatebot_core::experiments::transfer::Transfer;
use gatebot_core::sim::circuit::InTheLoop;
use gatebot_core::sim::task::{Controller, Task};
use gatebot_reality::RealityModel;
use gatebot_render::hardware::{self as render_hw, CircuitUse};
use gatebot_render::text;
use rayon::prelude::*;

use crate::args::{AssessArgs, Hardware};
use crate::hardware::Verilated;
use crate::input::{
    bad, load_config, load_reality, load_robot_controller, load_world_list, task_in,
};

pub fn assess(args: &AssessArgs) -> anyhow::Result<()> {
    let config = load_config(args.overrides.config.as_ref())?;
    let (_, pla, controller) = load_robot_controller(&args.input.controller)?;
    let sources = load_world_list(&args.worlds)?;
    let tasks = sources
        .iter()
        .map(|source| task_in(source, config.model))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let specs: Vec<String> = sources.iter().map(|s| s.spec.clone()).collect();
    if args.reality {
        return transfer(args, &tasks, &controller, &specs);
    }
    if let Some(Hardware::Verilator) = args.circuit.hardware {
        let bits = match fpga::fabric_bits(&pla) {
            Ok(b) => b,
            Err(e) => return bad(&args.input.controller, e),
        };
        let circuit = Verilated::start()?;
        circuit.load(&bits)?;
        let rows: Vec<WorldAssessment> = tasks
            .iter()
            .map(|task| {
                let wired = InTheLoop::new(task.scene().clone(), &circuit);
                let hil = task.in_simulator(task.world().clone(), wired);
                WorldAssessment::with_episode(&hil, &controller, hil.run(&controller, &mut ()))
            })
            .collect();
        let (clock_cycles, motions) = circuit.finish()?;
        let used = CircuitUse {
            hardware: "verilator",
            clock_cycles,
            motions,
        };
        return report(args, &rows, &specs, Some(&used));
    }
    let pool = crate::worker_pool(None)?;
    let rows: Vec<WorldAssessment> = pool.install(|| {
        tasks
            .par_iter()
            .map(|task| WorldAssessment::of(task, &controller))
            .collect()
    });
    report(args, &rows, &specs, None)
}

/// Prints the assessment (with what the circuit took, when one drove).
fn report(
    args: &AssessArgs,
    rows: &[WorldAssessment],
    specs: &[String],
    circuit: Option<&CircuitUse>,
) -> anyhow::Result<()> {
    if args.json {
        let mut summary = text::assessment_json(&args.input.controller, rows, specs);
        if let Some(used) = circuit {
            summary = render_hw::with_circuit(summary, used);
        }
        outln!("{}", serde_json::to_string_pretty(&summary)?)
    } else {
        outln!("{}", text::assessment_table(&args.input.controller, rows))?;
        match circuit {
            Some(used) => outln!("{}", render_hw::circuit_line(used)),
            None => Ok(()),
        }
    }
}

/// `assess --reality`: the transfer to reality in every world.
fn transfer(
    args: &AssessArgs,
    tasks: &[Task],
    controller: &Controller,
    specs: &[String],
) -> anyhow::Result<()> {
    let params = load_reality(args.overrides.config.as_ref())?;
    let level = f64::from(args.real.noise);
    let seeds: Vec<u64> = (1..=args.seeds).collect();
    let pool = crate::worker_pool(None)?;
    let rows: Vec<Transfer> = pool.install(|| {
        tasks
            .par_iter()
            .map(|task| {
                Transfer::measure(task, controller, &seeds, &RealityModel::new(params, level))
            })
            .collect()
    });
    if args.json {
        let summary = text::transfer_json(&args.input.controller, &rows, specs, args.real.noise);
        outln!("{}", serde_json::to_string_pretty(&summary)?)
    } else {
        outln!(
            "{}",
            text::transfer_table(&args.input.controller, &rows, args.real.noise)
        )
    }
}
