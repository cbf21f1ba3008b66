//! `gatebot minimize`: the fewest rows that compute a controller's function (exact two-level
//! minimization, `gatebot_core::ehw::minimize`), written as a controller file and a Berkeley PLA.
//! With `--dont-care unseen --world W`, the input states the controller never meets in W are
//! left free, which shows how much of the circuit the task really needs.

use gatebot_core::ehw::export::{self, Provenance};
use gatebot_core::ehw::minimize::{self, Function, Options};
use gatebot_core::ehw::pla::ControllerFile;
use gatebot_core::ehw::states::StateSet;
use gatebot_core::sim::task::Controller;
use serde_json::json;

use crate::args::{DontCare, MinimizeArgs};
use crate::files::{create_dir, write_atomic};
use crate::input::{bad, load_config, load_controller, load_task};

/// Fields of the original file that describe a run the minimized controller may not repeat
/// when don't-cares were used.
const RUN_FIELDS: [&str; 5] = ["fitness", "reaches", "steps", "outcome", "leg_steps"];

pub fn minimize(args: &MinimizeArgs) -> anyhow::Result<()> {
    let (file, pla) = load_controller(&args.controller)?;
    let mut function = match Function::from_pla(&pla) {
        Ok(f) => f,
        Err(e) => return bad(&args.controller, e),
    };
    // with don't-cares: the world, the states visited there, and the original run to compare
    let mut unseen = None;
    if args.dont_care == Some(DontCare::Unseen) {
        let spec = args.world.as_deref().expect("clap requires --world");
        let config = load_config(args.config.as_ref())?;
        let task = load_task(spec, config.model)?;
        let controller = match Controller::from_pla(&pla) {
            Ok(c) => c,
            Err(e) => return bad(&args.controller, e),
        };
        let mut visited = StateSet::default();
        let eval = task.run(&controller, &mut visited);
        function.set_dont_care_outside(&visited);
        unseen = Some((task, visited, eval));
    }

    let result = minimize::minimize(&function, &Options::default());
    let min = &result.pla;
    outln!(
        "{}: {} rows before ({} distinct rows drive an output, {} AND fuses).",
        args.controller,
        pla.rows(),
        minimize::live_rows(&pla),
        minimize::literals(&pla)
    )?;
    outln!(
        "Minimized: {} rows after ({} AND fuses); {} ({} prime implicants, {} search nodes).",
        min.rows(),
        minimize::literals(min),
        if result.exact {
            "exact: no PLA computing this function has fewer rows, nor, with as many rows, \
             fewer AND fuses"
        } else {
            "the search stopped at its limit: the best cover found, not proved minimum"
        },
        result.primes,
        result.nodes
    )?;

    let dont_care = match &unseen {
        None => {
            // the same function, checked on every input state
            anyhow::ensure!(
                min.truth_table() == pla.truth_table(),
                "internal error: the minimized controller computes another function"
            );
            "none".to_string()
        }
        Some((task, visited, eval)) => {
            let name = &task.world().name;
            let free = 256 - visited.count();
            outln!(
                "Don't-cares: {free} of the 256 input states were never visited in {name}; \
                 their outputs were left free."
            )?;
            outln!(
                "WARNING: the minimized controller may act differently from the original on \
                 those {free} unseen states (in other worlds, or from other positions)."
            )?;
            let controller = Controller::from_pla(min).expect("the same size");
            let again = task.evaluate(&controller);
            anyhow::ensure!(
                again == *eval,
                "internal error: the minimized controller drives another path in {name}"
            );
            outln!(
                "In {name} it drives the same path as the original: {} targets reached, {} \
                 steps, {} (checked).",
                eval.reaches,
                eval.steps,
                eval.outcome.as_str()
            )?;
            format!("unseen in {name}")
        }
    };

    let mut extra = file.extra.clone();
    extra.remove("terms");
    extra.remove("description");
    if unseen.is_some() {
        for k in RUN_FIELDS {
            extra.remove(k);
        }
    }
    extra.insert("minimized_from".into(), json!(args.controller));
    extra.insert("dont_care".into(), json!(dont_care));
    extra.insert("rows_before".into(), json!(pla.rows()));
    extra.insert("exact".into(), json!(result.exact));
    extra.insert("gatebot_version".into(), json!(gatebot_core::VERSION));
    let out_file = ControllerFile::new(min, extra);
    create_dir(&args.out)?;
    let json_path = args.out.join("minimized.json");
    let pla_path = args.out.join("minimized.pla");
    write_atomic(&json_path, out_file.to_json().as_bytes(), false)?;
    let provenance = Provenance::from_file(json_path.display().to_string(), &out_file);
    let pla_text = export::berkeley_pla(min, &provenance);
    write_atomic(&pla_path, pla_text.as_bytes(), false)?;
    outln!("Wrote {} and {}.", json_path.display(), pla_path.display())?;
    Ok(())
}
