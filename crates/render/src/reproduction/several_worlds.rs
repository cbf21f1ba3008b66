//! Section 7 of the write-up, beyond the paper: training in several worlds at once.

use gatebot_core::experiments::plan::{Findings, TRAINED_ON};
use gatebot_core::experiments::replays::Replays;
use gatebot_core::experiments::reproduce::{self, Spread};

use crate::document::{Block, table};

/// Section 7, beyond the paper: training in several worlds at once.
pub(super) fn several_worlds(doc: &mut Vec<Block>, findings: &Findings, replays: &Replays) {
    let Some(e) = findings.experiment(reproduce::SEVERAL_WORLDS) else {
        return;
    };
    if replays.several.is_empty() {
        return;
    }
    doc.push(Block::Subheading(
        "7. Beyond the paper: training in several worlds".into(),
    ));
    let also: Vec<String> = e.also.iter().map(|w| format!("`{w}`")).collect();
    doc.push(Block::Para(format!(
        "The paper trains in one world. `{}` evolves in `{}` and also in {}: to each \
         individual's score it adds the legs it completes there, each of the 64 driven on its \
         own. It runs all {} generations (it does not stop when `{}` is solved). Its \
         controllers, replayed leg by leg, complete {:.1}% of the targets of the worlds they \
         never saw and {:.1}% of those they trained in. In those same unseen worlds, the `{}` \
         controllers, trained in one world, complete {:.1}%.",
        e.name,
        e.world,
        also.join(", "),
        e.ga.generations,
        e.world,
        replays.several_percent(false),
        replays.several_percent(true),
        TRAINED_ON,
        replays.one_world_percent_where_several_unseen(),
    )));
    doc.push(table(
        &["world", "trained in", "legs reached, per seed", "mean"],
        replays
            .several
            .iter()
            .map(|(w, trained, legs)| {
                let mean = Spread::of(legs.iter().map(|&l| f64::from(l)));
                vec![
                    format!("`{w}`"),
                    if *trained { "yes" } else { "no" }.into(),
                    legs.iter()
                        .map(|l| l.to_string())
                        .collect::<Vec<_>>()
                        .join(" "),
                    format!("{:.1}", mean.map_or(0.0, |s| s.mean)),
                ]
            })
            .collect(),
    ));
}
