//! Section 6 of the write-up: the ablations, each design choice of the paper turned off or
//! changed alone.

use gatebot_core::experiments::plan::{Findings, TRAINED_ON, solved_at};
use gatebot_core::experiments::reproduce::{self, Experiment, SeedRun, Spread};

use crate::document::{Block, table};

use super::text::{solved_text, spread_text};

/// Section 6: the ablations.
pub(super) fn ablations(doc: &mut Vec<Block>, findings: &Findings) {
    doc.push(Block::Subheading(format!(
        "6. Ablations (in `{}`)",
        reproduce::ABLATION_WORLD
    )));
    doc.push(Block::Para(
        "Each design choice of the paper turned off or changed alone, everything else default; \
         `paper-fitness` drops leg credit, the one change to the paper's GA."
            .into(),
    ));
    doc.push(table(
        &[
            "variant",
            "change",
            "success",
            "generation of success",
            "reaches at the end",
        ],
        findings
            .runs
            .iter()
            .filter(|(e, _)| {
                e.world == reproduce::ABLATION_WORLD && e.also.is_empty() && e.noise == 0.0
            })
            .map(|(e, runs)| ablation_row(e, runs))
            .collect(),
    ));
}

fn ablation_row(e: &Experiment, runs: &[SeedRun]) -> Vec<String> {
    let change = if e.name == TRAINED_ON {
        "none (the defaults, with leg credit)".to_string()
    } else {
        e.what.clone()
    };
    vec![
        format!("`{}`", e.name),
        change,
        solved_text(runs),
        spread_text(solved_at(runs)),
        spread_text(Spread::of(runs.iter().map(|r| f64::from(r.reaches)))),
    ]
}
