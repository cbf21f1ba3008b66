//! Section 8 of the write-up of `gatebot reproduce`, beyond the paper: the generalisation
//! curve. The controllers of the curve's experiments (evolved in 1, 4 and 16 generated worlds,
//! and in worlds drawn afresh) are replayed leg by leg in every world none of them trained
//! in — the built-in worlds, the test worlds and the hand-made held-out worlds — beside the
//! hand-coded controller and the controllers evolved in `concave` alone.

use gatebot_core::experiments::plan::TRAINED_ON;
use gatebot_core::experiments::replays::Curve;
use gatebot_core::experiments::reproduce::Spread;
use gatebot_core::sim::world;
use serde_json::{Value, json};

use crate::document::{Block, FigureFile, table};
use crate::{CurveFigure, CurvePoint};

/// The figure's file under `figures/`.
pub const FIGURE: &str = "fig-generalisation-curve.svg";

/// "seed 1" or "seeds 1–3".
fn seeds_text(seeds: &[u64]) -> String {
    match seeds {
        [one] => format!("seed {one}"),
        [first, .., last] => format!("seeds {first}–{last}"),
        [] => "no seeds".into(),
    }
}

/// What kind of world `world` is: `by hand`, `test` or `built-in`.
fn kind(world: &str) -> &'static str {
    if world::HOLDOUT.iter().any(|(n, _)| *n == world) {
        "by hand"
    } else if world::TEST.iter().any(|(n, _)| *n == world) {
        "test"
    } else {
        "built-in"
    }
}

/// The figure: legs per seed and their mean for each point, the references as lines.
pub fn figure(curve: &Curve) -> FigureFile {
    let figure = CurveFigure {
        title: format!(
            "Generalisation: {} worlds never trained in",
            curve.worlds.len()
        ),
        points: curve
            .points
            .iter()
            .map(|p| CurvePoint {
                label: p.label.clone(),
                values: p
                    .replays
                    .iter()
                    .map(|r| curve.share(r, false, false))
                    .collect(),
            })
            .collect(),
        references: vec![
            (
                "hand-coded".into(),
                curve.share(&curve.handcoded, false, false),
            ),
            (format!("{TRAINED_ON} alone"), curve.one_world_share(false)),
        ],
        x_label: "trained in (generated worlds)".into(),
        y_label: "legs completed in worlds never trained in".into(),
    };
    FigureFile {
        file: FIGURE.into(),
        caption: format!(
            "Beyond the paper: the share of the 64 legs completed, each driven on its own, in \
                 the {} worlds none of these controllers trained in, against what they trained in \
                 (one dot a seed; the mean joined); the hand-coded controller and the controllers \
                 evolved in `{TRAINED_ON}` alone (in the {} worlds besides it) as lines.",
            curve.worlds.len(),
            curve.worlds.len() - 1
        ),
        svg: crate::svg(&figure),
    }
}

/// Section 8: the curve as a table and a figure, and the default controllers world by
/// world.
pub fn section(curve: &Curve, doc: &mut Vec<Block>, figure: Option<Block>) {
    doc.push(Block::Subheading(
        "8. Beyond the paper: training in generated worlds".into(),
    ));
    doc.push(Block::Para(format!(
        "`gatebot evolve --worlds generated` evolves in worlds drawn by the world generator \
             from its built-in mixture of five families (sparse, clutter, corridors, packed \
             shapes, large arenas: `recipes/mixture.toml`), and keeps the best of its draws in \
             32 validation worlds. Here it runs with each of the settings below on {}, and \
             every controller is replayed in the {} worlds none of them trained in: the \
             built-in worlds, the test worlds and eight worlds made by hand by someone who \
             never saw the generator (`worlds/holdout/`). The run takes 1, 4 and 16 times a \
             one-world run for 1, 4 and 16 worlds, and 8 times for the drawn ones; 64 fixed \
             worlds are left out.",
        curve
            .points
            .first()
            .map_or("no seeds".into(), |p| seeds_text(&p.seeds)),
        curve.worlds.len()
    )));
    let mut rows: Vec<Vec<String>> = curve
        .points
        .iter()
        .map(|p| {
            let legs: Vec<f64> = p
                .replays
                .iter()
                .map(|r| curve.share(r, false, false))
                .collect();
            let episodes: Vec<f64> = p
                .replays
                .iter()
                .map(|r| curve.share(r, true, false))
                .collect();
            vec![
                format!("`{}`: {}", p.name, p.label),
                legs.iter()
                    .map(|v| format!("{v:.1}"))
                    .collect::<Vec<_>>()
                    .join(" "),
                format!("{:.1}%", Spread::of(legs).map_or(0.0, |s| s.mean)),
                format!("{:.1}%", Spread::of(episodes).map_or(0.0, |s| s.mean)),
            ]
        })
        .collect();
    rows.push(vec![
        "the hand-coded controller".into(),
        "—".into(),
        format!("{:.1}%", curve.share(&curve.handcoded, false, false)),
        format!("{:.1}%", curve.share(&curve.handcoded, true, false)),
    ]);
    rows.push(vec![
        format!(
            "evolved in `{TRAINED_ON}` alone (the {} other worlds)",
            curve.worlds.len() - 1
        ),
        "—".into(),
        format!("{:.1}%", curve.one_world_share(false)),
        format!("{:.1}%", curve.one_world_share(true)),
    ]);
    doc.push(table(
        &[
            "trained in",
            "legs, % per seed",
            "legs, mean",
            "targets in episodes, mean",
        ],
        rows,
    ));
    doc.extend(figure);
    let Some(drawn) = curve.points.last() else {
        return;
    };
    doc.push(Block::Para(format!(
        "World by world, the controllers of `{}` (legs of 64, per seed), beside the \
             hand-coded controller and the mean of the `{TRAINED_ON}` controllers:",
        drawn.name
    )));
    doc.push(table(
        &["world", "kind", "legs, per seed", "hand-coded", TRAINED_ON],
        curve
            .worlds
            .iter()
            .enumerate()
            .map(|(k, w)| {
                let one = Spread::of(curve.one_world.iter().map(|r| f64::from(r[k].legs)));
                vec![
                    format!("`{w}`"),
                    kind(w).into(),
                    drawn
                        .replays
                        .iter()
                        .map(|r| r[k].legs.to_string())
                        .collect::<Vec<_>>()
                        .join(" "),
                    curve.handcoded[k].legs.to_string(),
                    if *w == TRAINED_ON {
                        "trained in".into()
                    } else {
                        format!("{:.1}", one.map_or(0.0, |s| s.mean))
                    },
                ]
            })
            .collect(),
    ));
}

/// The curve in `reproduction.json`.
pub fn json(curve: &Curve) -> Value {
    json!({
        "worlds": curve.worlds,
        "points": curve.points.iter().map(|p| json!({
            "experiment": p.name,
            "trained_in": p.label,
            "seeds": p.seeds,
            "legs_percent": p.replays.iter().map(|r| curve.share(r, false, false)).collect::<Vec<_>>(),
            "episodes_percent": p.replays.iter().map(|r| curve.share(r, true, false)).collect::<Vec<_>>(),
            "legs": p.replays.iter().map(|r| r.iter().map(|x| x.legs).collect::<Vec<_>>()).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "handcoded_legs_percent": curve.share(&curve.handcoded, false, false),
        "handcoded_episodes_percent": curve.share(&curve.handcoded, true, false),
        "one_world_legs_percent": curve.one_world_share(false),
        "one_world_episodes_percent": curve.one_world_share(true),
    })
}
