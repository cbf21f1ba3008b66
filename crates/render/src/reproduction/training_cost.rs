//! Section 5 of the write-up: the robot steps spent in training, and random search on the
//! same budget.

use gatebot_core::experiments::plan::Findings;
use gatebot_core::experiments::reproduce::{RandomSearch, Spread};
use gatebot_core::sim::world::RESTARTS;

use crate::document::{Block, table};

use super::text::spread_text;

/// Section 5: robot steps spent in training, and random search on the same budget.
pub(super) fn training_cost(doc: &mut Vec<Block>, findings: &Findings) {
    doc.push(Block::Subheading(
        "5. Training cost, and random search on the same budget".into(),
    ));
    doc.push(Block::Para(
        "Robot steps simulated in training (every motion of every episode, and of the legs \
         driven for leg credit, of every generation; elites are not simulated again) until the \
         best reached all 64 targets, or in the whole run when it did not. Random search spends \
         the same number of robot steps, per seed, on fresh individuals drawn like the GA's \
         first generation."
            .into(),
    ));
    let mut rows = Vec::new();
    for (world, searches) in &findings.random {
        for (run, search) in findings.runs_of(world).iter().zip(searches) {
            rows.push(vec![
                format!("`{world}`"),
                run.seed.to_string(),
                run.training_steps.to_string(),
                if run.solved() {
                    format!("all {RESTARTS}")
                } else {
                    format!("{}", run.reaches)
                },
                search.evaluations.to_string(),
                search.best_reaches.to_string(),
            ]);
        }
    }
    doc.push(table(
        &[
            "world",
            "seed",
            "GA robot steps",
            "GA reaches",
            "random individuals",
            "random search best reaches",
        ],
        rows,
    ));
}

pub(super) fn random_text(findings: &Findings, world: &str) -> String {
    let Some((_, searches)) = findings.random.iter().find(|(w, _)| w == world) else {
        return "—".into();
    };
    let solved = searches.iter().filter(|s| s.solved_after.is_some()).count();
    format!(
        "{solved}/{} seeds find a controller reaching all {RESTARTS}; best reaches {}",
        searches.len(),
        spread_text(Spread::of(
            searches
                .iter()
                .map(|s: &RandomSearch| f64::from(s.best_reaches))
        ))
    )
}
