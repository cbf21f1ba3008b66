//! Section 4 of the write-up: the hand-coded controller (Fig. 11) in every world.

use gatebot_core::experiments::replays::Replays;
use gatebot_core::sim::world::RESTARTS;

use crate::document::{Block, table};

use super::FigureOf;

/// Section 4: the hand-coded controller in every world.
pub(super) fn hand_coded(doc: &mut Vec<Block>, replays: &Replays, figure: &FigureOf) {
    doc.push(Block::Subheading(
        "4. The hand-coded controller (Fig. 11)".into(),
    ));
    doc.push(Block::Para(
        "The hand-coded controller of `controllers/handcoded.json` (mutually exclusive rows: \
         avoid when an obstacle is sensed, else turn towards the target) in every world."
            .into(),
    ));
    doc.push(table(
        &["world", "reaches", "steps", "outcome"],
        replays
            .handcoded
            .iter()
            .map(|(w, e)| {
                vec![
                    format!("`{w}`"),
                    format!("{}/{RESTARTS}", e.reaches),
                    e.steps.to_string(),
                    e.outcome.as_str().into(),
                ]
            })
            .collect(),
    ));
    doc.extend(figure("fig11-handcoded.svg"));
}
