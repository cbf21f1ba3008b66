//! Section 8 of the write-up of `gatebot reproduce`, beyond the paper: the generalisation
//! curve. The controllers of the curve's experiments (evolved in 1, 4 and 16 generated worlds,
//! and in worlds drawn afresh) are replayed leg by leg in every world none of them trained
//! in — the built-in worlds, the test worlds and the hand-made held-out worlds — beside the
//! hand-coded controller and the controllers evolved in `concave` alone.

use gatebot_core::ehw::handcoded;
use gatebot_core::experiments::reproduce::{self, Spread};
use gatebot_core::sim::task::{Controller, LegVisit};
use gatebot_core::sim::world;
use gatebot_render::{self as render, CurveFigure, CurvePoint};
use serde_json::{Value, json};

use crate::cmd_reproduce::{Findings, curve_worlds};
use crate::reproduction_doc::{Block, Figure, TRAINED_ON, percent_of_targets, table};

/// The figure's file under `figures/`.
pub const FIGURE: &str = "fig-generalisation-curve.svg";

/// Legs and episode reaches of one controller in one world.
#[derive(Debug, Clone, Copy)]
struct Replay {
    legs: u32,
    reaches: u32,
}

impl Replay {
    fn of(legs: &[LegVisit]) -> Self {
        Replay {
            legs: LegVisit::reached_count(legs),
            reaches: LegVisit::episode_reaches(legs),
        }
    }
}

/// One experiment of the curve: its name, what it trained in, and per seed its replay in
/// every curve world (in [`curve_worlds`] order).
struct Point {
    name: String,
    label: String,
    seeds: Vec<u64>,
    replays: Vec<Vec<Replay>>,
}

/// The whole curve and its references.
pub struct Curve {
    worlds: Vec<&'static str>,
    points: Vec<Point>,
    /// The hand-coded controller in every curve world.
    handcoded: Vec<Replay>,
    /// Per `concave` seed, its controller in every curve world.
    one_world: Vec<Vec<Replay>>,
}

/// "seed 1" or "seeds 1–3".
fn seeds_text(seeds: &[u64]) -> String {
    match seeds {
        [one] => format!("seed {one}"),
        [first, .., last] => format!("seeds {first}–{last}"),
        [] => "no seeds".into(),
    }
}

/// The mean share of the 64, in percent, of `values` (0 for none).
fn percent(values: impl IntoIterator<Item = u32>) -> f64 {
    percent_of_targets(values.into_iter().map(f64::from))
}

impl Curve {
    /// The curve of `findings`, or `None` when the plan ran none of its experiments.
    pub fn of(findings: &Findings) -> Option<Curve> {
        let worlds = curve_worlds();
        let replay = |c: &Controller| -> Vec<Replay> {
            worlds
                .iter()
                .map(|w| Replay::of(&findings.tasks[*w].leg_visits(c)))
                .collect()
        };
        let controllers = |runs: &[reproduce::SeedRun]| -> Vec<Controller> {
            runs.iter()
                .map(|r| {
                    let pla = r.best_pla().expect("checked when its job was read");
                    Controller::from_pla(&pla).expect("robot-sized")
                })
                .collect()
        };
        let points: Vec<Point> = findings
            .runs
            .iter()
            .filter(|(e, _)| e.generated.is_some())
            .map(|(e, runs)| Point {
                name: e.name.clone(),
                label: match e.generated {
                    Some(t) if t.redraw_every == 0 && t.worlds == 1 => "1 world".into(),
                    Some(t) if t.redraw_every == 0 => format!("{} worlds", t.worlds),
                    Some(t) => format!("{} drawn every {}", t.worlds, t.redraw_every),
                    None => unreachable!("filtered"),
                },
                seeds: runs.iter().map(|r| r.seed).collect(),
                replays: controllers(runs).iter().map(replay).collect(),
            })
            .collect();
        if points.is_empty() {
            return None;
        }
        let concave = findings
            .runs
            .iter()
            .find(|(e, _)| e.name == TRAINED_ON)
            .map_or(Vec::new(), |(_, r)| controllers(r));
        let hand = Controller::from_pla(&handcoded::pla()).expect("robot-sized");
        Some(Curve {
            worlds: worlds.clone(),
            points,
            handcoded: replay(&hand),
            one_world: concave.iter().map(replay).collect(),
        })
    }

    /// Legs (or episode reaches) of `replays` in percent, over the curve worlds, leaving
    /// `concave` out when `unseen_by_concave`.
    fn share(&self, replays: &[Replay], episodes: bool, unseen_by_concave: bool) -> f64 {
        percent(
            self.worlds
                .iter()
                .zip(replays)
                .filter(|(w, _)| !(unseen_by_concave && **w == TRAINED_ON))
                .map(|(_, r)| if episodes { r.reaches } else { r.legs }),
        )
    }

    fn one_world_share(&self, episodes: bool) -> f64 {
        let per_seed: Vec<f64> = self
            .one_world
            .iter()
            .map(|r| self.share(r, episodes, true))
            .collect();
        Spread::of(per_seed).map_or(0.0, |s| s.mean)
    }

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
    pub fn figure(&self) -> Figure {
        let figure = CurveFigure {
            title: format!(
                "Generalisation: {} worlds never trained in",
                self.worlds.len()
            ),
            points: self
                .points
                .iter()
                .map(|p| CurvePoint {
                    label: p.label.clone(),
                    values: p
                        .replays
                        .iter()
                        .map(|r| self.share(r, false, false))
                        .collect(),
                })
                .collect(),
            references: vec![
                (
                    "hand-coded".into(),
                    self.share(&self.handcoded, false, false),
                ),
                (format!("{TRAINED_ON} alone"), self.one_world_share(false)),
            ],
        };
        Figure {
            file: FIGURE.into(),
            caption: format!(
                "Beyond the paper: the share of the 64 legs completed, each driven on its own, in \
                 the {} worlds none of these controllers trained in, against what they trained in \
                 (one dot a seed; the mean joined); the hand-coded controller and the controllers \
                 evolved in `{TRAINED_ON}` alone (in the {} worlds besides it) as lines.",
                self.worlds.len(),
                self.worlds.len() - 1
            ),
            svg: render::svg(&figure),
        }
    }

    /// Section 8: the curve as a table and a figure, and the default controllers world by
    /// world.
    pub fn section(&self, doc: &mut Vec<Block>, figure: Option<Block>) {
        doc.push(Block::Subheading(
            "8. Beyond the paper: training in generated worlds".into(),
        ));
        doc.push(Block::Para(format!(
            "`gatebot evolve --worlds generated` evolves in worlds drawn by the world generator \
             (3–8 × 3–6 m arenas, 1–12 obstacles of seven shapes, the target in a corner, along \
             a wall or in the open), and keeps the best of its draws in 32 validation worlds. \
             Here it runs with each of the settings below on {}, and every controller is \
             replayed in the {} worlds none of them trained in: the built-in worlds, the test \
             worlds and eight worlds made by hand by someone who never saw the generator \
             (`worlds/holdout/`). The run takes 1, 4 and 16 times a one-world run for 1, 4 and \
             16 worlds, and 8 times for the drawn ones; 64 fixed worlds (about 13 minutes a \
             seed on 2 cores) are left out.",
            self.points
                .first()
                .map_or("no seeds".into(), |p| seeds_text(&p.seeds)),
            self.worlds.len()
        )));
        let mut rows: Vec<Vec<String>> = self
            .points
            .iter()
            .map(|p| {
                let legs: Vec<f64> = p
                    .replays
                    .iter()
                    .map(|r| self.share(r, false, false))
                    .collect();
                let episodes: Vec<f64> = p
                    .replays
                    .iter()
                    .map(|r| self.share(r, true, false))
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
            format!("{:.1}%", self.share(&self.handcoded, false, false)),
            format!("{:.1}%", self.share(&self.handcoded, true, false)),
        ]);
        rows.push(vec![
            format!(
                "evolved in `{TRAINED_ON}` alone (the {} other worlds)",
                self.worlds.len() - 1
            ),
            "—".into(),
            format!("{:.1}%", self.one_world_share(false)),
            format!("{:.1}%", self.one_world_share(true)),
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
        let Some(drawn) = self.points.last() else {
            return;
        };
        doc.push(Block::Para(format!(
            "World by world, the controllers of `{}` (legs of 64, per seed), beside the \
             hand-coded controller and the mean of the `{TRAINED_ON}` controllers:",
            drawn.name
        )));
        doc.push(table(
            &["world", "kind", "legs, per seed", "hand-coded", TRAINED_ON],
            self.worlds
                .iter()
                .enumerate()
                .map(|(k, w)| {
                    let one = Spread::of(self.one_world.iter().map(|r| f64::from(r[k].legs)));
                    vec![
                        format!("`{w}`"),
                        Self::kind(w).into(),
                        drawn
                            .replays
                            .iter()
                            .map(|r| r[k].legs.to_string())
                            .collect::<Vec<_>>()
                            .join(" "),
                        self.handcoded[k].legs.to_string(),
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
    pub fn json(&self) -> Value {
        json!({
            "worlds": self.worlds,
            "points": self.points.iter().map(|p| json!({
                "experiment": p.name,
                "trained_in": p.label,
                "seeds": p.seeds,
                "legs_percent": p.replays.iter().map(|r| self.share(r, false, false)).collect::<Vec<_>>(),
                "episodes_percent": p.replays.iter().map(|r| self.share(r, true, false)).collect::<Vec<_>>(),
                "legs": p.replays.iter().map(|r| r.iter().map(|x| x.legs).collect::<Vec<_>>()).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
            "handcoded_legs_percent": self.share(&self.handcoded, false, false),
            "handcoded_episodes_percent": self.share(&self.handcoded, true, false),
            "one_world_legs_percent": self.one_world_share(false),
            "one_world_episodes_percent": self.one_world_share(true),
        })
    }
}
