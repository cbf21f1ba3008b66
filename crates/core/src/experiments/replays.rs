//! The replays of a reproduction: the controllers it evolved, driven again in worlds they
//! never saw. [`Replays`] holds the paper's generalisation test (every controller evolved in
//! [`TRAINED_ON`] in every built-in and test world, the input states it met there, the same
//! controllers minimized beyond those states, the several-worlds ablation and the hand-coded
//! controller); [`Curve`] the generalisation curve beyond the paper (controllers evolved in
//! generated worlds in every world none of them trained in). Both are numbers only; the
//! write-up is the render crate's.

use thiserror::Error;

use crate::ehw::handcoded;
use crate::ehw::minimize::MinimizeError;
use crate::ehw::pla::{ControllerError, Pla};
use crate::ehw::states::StateSet;
use crate::experiments::plan::{Findings, TRAINED_ON, controllers, curve_worlds, replay_worlds};
use crate::experiments::reproduce::{self, Spread, StateUse, percent_of_targets};
use crate::sim::task::{Controller, Evaluation, LegVisit};
use crate::sim::world::RESTARTS;

/// Why the replays could not be made: a run's best individual is not a robot's controller.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ReplayError {
    /// A best individual that is no robot-sized PLA.
    #[error(transparent)]
    Controller(#[from] ControllerError),
    /// A best individual the minimizer refuses.
    #[error(transparent)]
    Minimize(#[from] MinimizeError),
}

/// The paper's generalisation test: every controller evolved on [`TRAINED_ON`] in every
/// replay world, and the hand-coded controller in every world.
#[derive(Debug, Clone, PartialEq)]
pub struct Replays {
    /// Per world: its name, and for each seed's controller the reaches of its episode and the
    /// legs it completes on their own (`Task::assess`).
    pub generalisation: Vec<(String, Vec<(u32, u32)>)>,
    /// Per seed: how many of the 256 input states its controller sensed in training.
    pub trained_states: Vec<usize>,
    /// Per unseen world, per seed: its legs there beside the states it sensed in training.
    pub state_use: Vec<(String, Vec<StateUse>)>,
    /// Per seed: the rows of its controller minimized beyond the states it sensed in training
    /// ([`reproduce::minimized_beyond`]).
    pub minimized_rows: Vec<usize>,
    /// Per unseen world, per seed: the legs the minimized controller completes there.
    pub minimized_legs: Vec<(String, Vec<u32>)>,
    /// Per world, whether [`reproduce::SEVERAL_WORLDS`] trained in it, and per seed the legs
    /// its controller completes there.
    pub several: Vec<(String, bool, Vec<u32>)>,
    /// The hand-coded controller's episode in every world.
    pub handcoded: Vec<(String, Evaluation)>,
}

impl Replays {
    /// Drives the controllers of `findings` in every replay world.
    pub fn measure(findings: &Findings) -> Result<Self, ReplayError> {
        let plas = findings.best_plas(TRAINED_ON)?;
        let evolved = controllers(&plas)?;
        let hand = Controller::from_pla(&handcoded::pla())?;
        // every controller's 64 legs in every world, each driven once
        let visits: Vec<(&str, Vec<Vec<LegVisit>>)> = replay_worlds()
            .into_iter()
            .map(|name| {
                let task = &findings.tasks[name];
                (name, evolved.iter().map(|c| task.leg_visits(c)).collect())
            })
            .collect();
        let trained: Vec<StateSet> = visits
            .iter()
            .find(|(w, _)| *w == TRAINED_ON)
            .map_or(Vec::new(), |(_, legs)| {
                legs.iter().map(|l| LegVisit::sensed(l)).collect()
            });
        let minimized = plas
            .iter()
            .zip(&trained)
            .map(|(pla, t)| reproduce::minimized_beyond(pla, t))
            .collect::<Result<Vec<Pla>, _>>()?;
        let minimized_controllers = controllers(&minimized)?;
        let several_controllers = controllers(&findings.best_plas(reproduce::SEVERAL_WORLDS)?)?;
        let several_trained =
            findings
                .experiment(reproduce::SEVERAL_WORLDS)
                .map_or(Vec::new(), |e| {
                    std::iter::once(e.world.clone())
                        .chain(e.also.iter().cloned())
                        .collect()
                });
        let mut replays = Self {
            generalisation: Vec::new(),
            trained_states: trained.iter().map(StateSet::count).collect(),
            state_use: Vec::new(),
            minimized_rows: minimized.iter().map(Pla::rows).collect(),
            minimized_legs: Vec::new(),
            several: Vec::new(),
            handcoded: Vec::new(),
        };
        for (name, legs) in &visits {
            let task = &findings.tasks[*name];
            if *name != TRAINED_ON {
                let used = legs
                    .iter()
                    .zip(&trained)
                    .map(|(l, t)| reproduce::state_use(l, t))
                    .collect();
                replays.state_use.push((name.to_string(), used));
                let legs = minimized_controllers
                    .iter()
                    .map(|c| task.assess(c).legs)
                    .collect();
                replays.minimized_legs.push((name.to_string(), legs));
            }
            let reaches = legs
                .iter()
                .map(|l| (LegVisit::episode_reaches(l), LegVisit::reached_count(l)))
                .collect();
            replays.generalisation.push((name.to_string(), reaches));
            replays
                .handcoded
                .push((name.to_string(), task.evaluate(&hand)));
            if !several_controllers.is_empty() {
                let legs = several_controllers
                    .iter()
                    .map(|c| task.assess(c).legs)
                    .collect();
                let trained = several_trained.iter().any(|w| w == name);
                replays.several.push((name.to_string(), trained, legs));
            }
        }
        Ok(replays)
    }

    /// The worlds the controllers never saw, with their reaches.
    pub fn unseen(&self) -> impl Iterator<Item = &(String, Vec<(u32, u32)>)> {
        self.generalisation.iter().filter(|(w, _)| w != TRAINED_ON)
    }

    /// Of the legs in unseen worlds (over worlds and seeds) that sense an input state never
    /// sensed in training (`through_new`) or that do not, the share that fail, in percent.
    pub fn fail_percent(&self, through_new: bool) -> f64 {
        let uses = self.state_use.iter().flat_map(|(_, u)| u);
        let (failed, all) = uses.fold((0, 0), |(f, a), u| {
            let new = u.failed_through_new + u.reached_through_new;
            if through_new {
                (f + u.failed_through_new, a + new)
            } else {
                (
                    f + u.failed - u.failed_through_new,
                    a + RESTARTS as u32 - new,
                )
            }
        });
        if all == 0 {
            0.0
        } else {
            100.0 * f64::from(failed) / f64::from(all)
        }
    }

    /// Mean share of the 64 targets the [`reproduce::SEVERAL_WORLDS`] controllers reach leg by
    /// leg, over seeds and the worlds they trained in (`trained`) or never saw, in percent.
    pub fn several_percent(&self, trained: bool) -> f64 {
        let legs = self.several.iter().filter(|(_, t, _)| *t == trained);
        let all = legs.flat_map(|(_, _, l)| l).map(|&l| f64::from(l));
        percent_of_targets(all)
    }

    /// Mean share of the 64 targets the [`TRAINED_ON`] controllers reach leg by leg, over seeds
    /// and the worlds the [`reproduce::SEVERAL_WORLDS`] controllers never saw, in percent.
    pub fn one_world_percent_where_several_unseen(&self) -> f64 {
        let unseen: Vec<&String> = self
            .several
            .iter()
            .filter(|(_, t, _)| !t)
            .map(|(w, _, _)| w)
            .collect();
        let legs = self
            .generalisation
            .iter()
            .filter(|(w, _)| unseen.contains(&w));
        let all = legs.flat_map(|(_, r)| r).map(|&(_, l)| f64::from(l));
        percent_of_targets(all)
    }

    /// Mean share of the 64 targets the minimized controllers reach on unseen worlds, leg by
    /// leg, over worlds and seeds, in percent.
    pub fn minimized_percent(&self) -> f64 {
        let all = self.minimized_legs.iter().flat_map(|(_, l)| l);
        percent_of_targets(all.map(|&l| f64::from(l)))
    }

    /// Mean share of the 64 targets reached on unseen worlds, over worlds and seeds, in
    /// episodes (`legs` false) or leg by leg (`legs` true).
    pub fn unseen_percent(&self, legs: bool) -> f64 {
        let all: Vec<f64> = self
            .unseen()
            .flat_map(|(_, r)| r.iter().map(|&(e, l)| f64::from(if legs { l } else { e })))
            .collect();
        percent_of_targets(all)
    }
}

/// Legs and episode reaches of one controller in one world.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Replay {
    /// Legs completed, each driven on its own.
    pub legs: u32,
    /// Reaches of the paper's episode.
    pub reaches: u32,
}

impl Replay {
    /// The replay of the legs of one controller in one world ([`Task::leg_visits`](crate::sim::task::Task::leg_visits)).
    pub fn of_legs(legs: &[LegVisit]) -> Self {
        Replay {
            legs: LegVisit::reached_count(legs),
            reaches: LegVisit::episode_reaches(legs),
        }
    }
}

/// One experiment of the curve: its name, what it trained in, and per seed its replay in
/// every curve world (in [`curve_worlds`] order).
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// The experiment's name.
    pub name: String,
    /// What it trained in: `1 world`, `16 worlds`, `8 drawn every 10`.
    pub label: String,
    /// Its seeds.
    pub seeds: Vec<u64>,
    /// Per seed, its controller in every curve world.
    pub replays: Vec<Vec<Replay>>,
}

/// The generalisation curve and its references.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// The worlds none of the curve's controllers trained in ([`curve_worlds`]).
    pub worlds: Vec<&'static str>,
    /// One point per experiment trained in generated worlds without noise.
    pub points: Vec<Point>,
    /// The hand-coded controller in every curve world.
    pub handcoded: Vec<Replay>,
    /// Per [`TRAINED_ON`] seed, its controller in every curve world.
    pub one_world: Vec<Vec<Replay>>,
}

impl Curve {
    /// Drives the curve's controllers of `findings` in every curve world; `None` when the
    /// plan ran none of the curve's experiments.
    pub fn measure(findings: &Findings) -> Result<Option<Curve>, ReplayError> {
        let worlds = curve_worlds();
        let replay = |c: &Controller| -> Vec<Replay> {
            worlds
                .iter()
                .map(|w| Replay::of_legs(&findings.tasks[*w].leg_visits(c)))
                .collect()
        };
        let mut points = Vec::new();
        for (e, runs) in &findings.runs {
            let Some(t) = e.generated.filter(|_| e.noise == 0.0) else {
                continue;
            };
            let label = match (t.worlds, t.redraw_every) {
                (1, 0) => "1 world".into(),
                (n, 0) => format!("{n} worlds"),
                (n, every) => format!("{n} drawn every {every}"),
            };
            let plas = findings.best_plas(&e.name)?;
            points.push(Point {
                name: e.name.clone(),
                label,
                seeds: runs.iter().map(|r| r.seed).collect(),
                replays: controllers(&plas)?.iter().map(replay).collect(),
            });
        }
        if points.is_empty() {
            return Ok(None);
        }
        let concave = controllers(&findings.best_plas(TRAINED_ON)?)?;
        let hand = Controller::from_pla(&handcoded::pla())?;
        Ok(Some(Curve {
            handcoded: replay(&hand),
            one_world: concave.iter().map(replay).collect(),
            worlds,
            points,
        }))
    }

    /// Legs (or episode reaches) of `replays` in percent, over the curve worlds, leaving
    /// [`TRAINED_ON`] out when `unseen_by_one_world`.
    pub fn share(&self, replays: &[Replay], episodes: bool, unseen_by_one_world: bool) -> f64 {
        let counts = self
            .worlds
            .iter()
            .zip(replays)
            .filter(|(w, _)| !(unseen_by_one_world && **w == TRAINED_ON))
            .map(|(_, r)| if episodes { r.reaches } else { r.legs });
        percent_of_targets(counts.map(f64::from))
    }

    /// The mean over [`TRAINED_ON`] seeds of their share in the worlds besides it.
    pub fn one_world_share(&self, episodes: bool) -> f64 {
        let per_seed: Vec<f64> = self
            .one_world
            .iter()
            .map(|r| self.share(r, episodes, true))
            .collect();
        Spread::of(per_seed).map_or(0.0, |s| s.mean)
    }
}
