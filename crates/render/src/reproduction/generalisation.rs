//! Section 3 of the write-up: the `concave` controllers replayed in every world (§7.2,
//! Fig. 10), and the input states they never met in training.

use gatebot_core::experiments::plan::TRAINED_ON;
use gatebot_core::experiments::replays::Replays;
use gatebot_core::experiments::reproduce::{Spread, StateUse};

use crate::document::{Block, table};

use super::FigureOf;

/// Section 3: the `concave` controllers in every world.
pub(super) fn generalisation(doc: &mut Vec<Block>, replays: &Replays, figure: &FigureOf) {
    doc.push(Block::Subheading(
        "3. Generalisation (§7.2, Fig. 10)".into(),
    ));
    doc.push(Block::Para(format!(
        "Every controller evolved in `{TRAINED_ON}` (one per seed, solved or not), replayed \
         with no learning in every world, two ways: the paper's episode, where the first hit or \
         loop ends everything after it, and leg by leg, each of the 64 legs driven on its own \
         from its new position. Over the unseen worlds they reach {:.1}% of the targets leg by \
         leg and {:.1}% in episodes.",
        replays.unseen_percent(true),
        replays.unseen_percent(false)
    )));
    let list = |r: &[(u32, u32)], pick: fn(&(u32, u32)) -> u32| {
        r.iter()
            .map(|x| pick(x).to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    let mean = |r: &[(u32, u32)], pick: fn(&(u32, u32)) -> u32| {
        Spread::of(r.iter().map(|x| f64::from(pick(x)))).map_or(0.0, |s| s.mean)
    };
    doc.push(table(
        &[
            "world",
            "seen in training",
            "leg by leg, per seed",
            "mean",
            "episode reaches, per seed",
            "mean",
        ],
        replays
            .generalisation
            .iter()
            .map(|(w, r)| {
                vec![
                    format!("`{w}`"),
                    if w == TRAINED_ON { "yes" } else { "no" }.into(),
                    list(r, |x| x.1),
                    format!("{:.1}", mean(r, |x| x.1)),
                    list(r, |x| x.0),
                    format!("{:.1}", mean(r, |x| x.0)),
                ]
            })
            .collect(),
    ));
    doc.extend(figure("fig10-complex.svg"));
    input_states(doc, replays);
}

/// Section 3, continued: the legs in unseen worlds beside the input states met in training.
fn input_states(doc: &mut Vec<Block>, replays: &Replays) {
    let trained = Spread::of(replays.trained_states.iter().map(|&n| n as f64));
    let Some(trained) = trained else { return };
    doc.push(Block::Para(format!(
        "Where they fail: in `{TRAINED_ON}` the controllers sense on average {:.0} of the \
         256 input states (between {:.0} and {:.0}). In the unseen worlds, a leg that senses \
         an input state the controller never sensed in training fails {:.0}% of the time, a \
         leg that does not {:.0}%. In a state it never met, a controller does \
         whatever its rows happen to give; the paper foresaw it (§7: \"it is unlikely that the \
         robot will ever experience most of them in the simulation\").",
        trained.mean,
        trained.min,
        trained.max,
        replays.fail_percent(true),
        replays.fail_percent(false),
    )));
    let rows = Spread::of(replays.minimized_rows.iter().map(|&n| n as f64));
    doc.push(Block::Para(format!(
        "Those states are free for any circuit that drives the same training legs. Left free \
         and minimized exactly (fewest rows, then fewest AND fuses, as `gatebot minimize \
         --dont-care unseen` does with the states one episode never senses), the same \
         controllers keep every leg in `{TRAINED_ON}` and \
         need a median of {:.0} rows; on the unseen worlds they reach {:.1}% of the targets leg \
         by leg, against {:.1}% as evolved. {}",
        rows.map_or(0.0, |r| r.median),
        replays.minimized_percent(),
        replays.unseen_percent(true),
        if replays.minimized_percent() > replays.unseen_percent(true) {
            "The compact sum of products generalises better, as the paper argues (§7)."
        } else {
            "Here the compact sum of products does not generalise better."
        }
    )));
    let mean = |u: &[StateUse], f: fn(&StateUse) -> u32| {
        Spread::of(u.iter().map(|x| f64::from(f(x)))).map_or(0.0, |s| s.mean)
    };
    doc.push(table(
        &[
            "unseen world",
            "new input states, mean",
            "failed legs, mean",
            "of which through a new state",
            "reaching legs through a new state, mean",
            "minimized: legs reached, mean",
        ],
        replays
            .state_use
            .iter()
            .zip(&replays.minimized_legs)
            .map(|((w, u), (_, legs))| {
                let legs = Spread::of(legs.iter().map(|&l| f64::from(l)));
                vec![
                    format!("`{w}`"),
                    format!("{:.1}", mean(u, |x| x.new_states as u32)),
                    format!("{:.1}", mean(u, |x| x.failed)),
                    format!("{:.1}", mean(u, |x| x.failed_through_new)),
                    format!("{:.1}", mean(u, |x| x.reached_through_new)),
                    format!("{:.1}", legs.map_or(0.0, |s| s.mean)),
                ]
            })
            .collect(),
    ));
}
