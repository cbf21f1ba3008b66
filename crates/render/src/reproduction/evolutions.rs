//! Sections 1 and 2 of the write-up: evolution in `convex` and `concave` (§7.1, §7.2), seed
//! by seed, with the paper's figures.

use gatebot_core::experiments::plan::{Findings, TRAINED_ON, solved_at};
use gatebot_core::experiments::reproduce::{SeedRun, Spread};

use crate::document::{Block, table};

use super::FigureOf;
use super::text::{solved_text, spread_text};

/// Sections 1 and 2: evolution in `convex` and `concave`, seed by seed, with their figures.
pub(super) fn evolutions(doc: &mut Vec<Block>, findings: &Findings, figure: &FigureOf) {
    for (n, (name, title, figs)) in [
        (
            "convex",
            "Convex world (§7.1, Figs. 6–8)",
            &["fig6-convex.svg", "fig7-map.svg", "fig8-fitness.svg"][..],
        ),
        (
            TRAINED_ON,
            "Concave world (§7.2, Fig. 9)",
            &["fig9-concave.svg"][..],
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let runs = findings.runs_of(name);
        doc.push(Block::Subheading(format!("{}. {title}", n + 1)));
        doc.push(Block::Para(format!(
            "{}; generation of success {}; steps of the best at the end {}.",
            solved_text(runs),
            spread_text(solved_at(runs)),
            spread_text(Spread::of(runs.iter().map(|r| r.steps as f64)))
        )));
        doc.push(runs_table(runs));
        for f in figs {
            doc.extend(figure(f));
        }
    }
}

fn runs_table(runs: &[SeedRun]) -> Block {
    table(
        &[
            "seed",
            "all 64 at generation",
            "reaches",
            "steps",
            "outcome",
            "training robot steps",
        ],
        runs.iter()
            .map(|r| {
                vec![
                    r.seed.to_string(),
                    r.solved_at.map_or("—".into(), |g| g.to_string()),
                    r.reaches.to_string(),
                    r.steps.to_string(),
                    r.outcome.clone(),
                    r.training_steps.to_string(),
                ]
            })
            .collect(),
    )
}
