//! The reproduction's on-line section (the paper's outlook, §7.2 and its Conclusion):
//! model-based on-line evolution against model-free in the real world, in `concave`, without
//! a fault and with each kind of fault, from a random controller, and model-based with each
//! fault from the generalist prior (the reproduction's first generated-world controller), a
//! run per seed; and what the seeds say together — how many succeeded, the real motions to
//! 64 legs in a row (or to recover, and to adapt, after the fault) with the runs that did not
//! succeed ranked above every run that did, and the ratio of the medians. Running a definition
//! needs the real world, which the command line gives.

use serde::{Deserialize, Serialize};

use crate::ehw::pla::Pla;
use crate::learn::online::{Mode, Online, OnlineObserver, OnlineParams, Record};
use crate::learn::params::GaParams;
use crate::sim::fault::Fault;
use crate::sim::task::Task;
use crate::sim::world;
use crate::sim::world_model::WorldModel;

/// The world of the section, as the measure names it.
pub const WORLD: &str = "concave";

/// The faults of the section: a blinded front, a right sensor stuck at 1, a weak left wheel.
pub const FAULTS: [&str; 3] = [
    "blind:F,FL@leg=16",
    "stuck1:R@step=2000",
    "motor:left=0.7@leg=20",
];

/// The faults of the quick smoke test, early enough for its few legs.
pub const QUICK_FAULTS: [&str; 3] = [
    "blind:F,FL@leg=2",
    "stuck1:R@step=200",
    "motor:left=0.7@leg=2",
];

/// What defines an on-line run of the section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OnlineDef {
    /// The model version the run was made with.
    pub model_version: u32,
    /// The TOML of its world.
    pub world_text: String,
    /// How the robot learns.
    pub mode: Mode,
    /// The fault's spec, if any.
    pub fault: Option<String>,
    /// The seed (of the GA and of reality).
    pub seed: u64,
    /// Reality's noise level.
    pub noise: u8,
    /// The run's parameters.
    pub params: OnlineParams,
    /// The architecture bits of the controller the robot starts with, the generalist prior;
    /// none (as in a job written before it): a random controller drawn from the seed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prior: Option<String>,
}

impl OnlineDef {
    /// The run of `mode` with `fault` and `seed`, in [`WORLD`] at reality's default noise,
    /// with the GA's `population`, at most `max_legs` real legs and `generations_per_update`
    /// in the model.
    pub fn of(
        mode: Mode,
        fault: Option<&str>,
        seed: u64,
        (population, max_legs, generations_per_update): (usize, u64, u32),
    ) -> Self {
        let defaults = OnlineParams::default();
        Self {
            model_version: crate::MODEL_VERSION,
            world_text: world::builtin(WORLD).unwrap_or_default().into(),
            mode,
            fault: fault.map(String::from),
            seed,
            noise: 1,
            params: OnlineParams {
                ga: GaParams {
                    population,
                    ..defaults.ga
                },
                max_legs,
                generations_per_update,
                ..defaults
            },
            prior: None,
        }
    }

    /// The same run started from `prior`'s bits, a robot-sized controller.
    pub fn from_prior(self, prior: &Pla) -> Self {
        Self {
            prior: Some(prior.to_bit_string()),
            ..self
        }
    }

    /// The configuration it belongs to (see [`configuration`]).
    pub fn configuration(&self) -> String {
        configuration(self.mode, self.fault.as_deref(), self.prior.is_some())
    }

    /// Its job file's name in `jobs/` (see [`file_name`]).
    pub fn file_name(&self) -> String {
        file_name(&self.configuration(), self.seed)
    }

    /// Its job file's name once started from a prior ([`OnlineDef::from_prior`]).
    pub fn file_name_from_prior(&self) -> String {
        file_name(
            &configuration(self.mode, self.fault.as_deref(), true),
            self.seed,
        )
    }

    /// Runs it: `task` is [`WORLD`]'s, `real` the real world keyed per leg; with leg reuse in
    /// the model or without ([`OnlineParams::leg_reuse`]: the same bits).
    pub fn run(
        &self,
        task: &Task,
        real: &impl WorldModel,
        leg_reuse: bool,
        observer: &mut dyn OnlineObserver,
    ) -> Record {
        // the section's faults are the constants above, each tested to parse
        let fault = self
            .fault
            .as_deref()
            .map(|f| Fault::parse(f).expect("the section's faults parse"));
        let params = OnlineParams {
            leg_reuse,
            ..self.params
        };
        // a prior comes from a finished evolution's best, checked when it was read
        let prior = self.prior.as_deref().map(|bits| {
            Pla::robot_from_bit_string(bits).expect("the prior is a robot-sized controller")
        });
        Online::new(task, real, params, self.seed)
            .starting_from(prior)
            .with_fault(fault)
            .run(self.mode, observer)
            .record(64)
    }
}

/// The name of the configuration of runs in `mode` with `fault`, from the prior or from a
/// random controller: the mode, the fault's kind or `none`, and `-prior`.
pub fn configuration(mode: Mode, fault: Option<&str>, from_prior: bool) -> String {
    let kind = fault.and_then(|f| f.split(':').next()).unwrap_or("none");
    let prior = if from_prior { "-prior" } else { "" };
    format!("{}-{kind}{prior}", mode.as_str())
}

/// The job file's name in `jobs/` of the run of `configuration` with `seed`.
pub fn file_name(configuration: &str, seed: u64) -> String {
    format!("online-{configuration}-seed{seed}.json")
}

/// A finished on-line run, as `jobs/` keeps it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OnlineJob {
    /// What defines it.
    pub definition: OnlineDef,
    /// What it did.
    pub record: Record,
}

/// A quantile of real motions over seeds where some runs did not succeed: exact, or (when a
/// run that did not succeed enters it) only bounded below by the motions it drove.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// The quantile.
    Exact(f64),
    /// At least this.
    Above(f64),
}

impl Bound {
    /// Its value: the quantile, or the bound.
    pub fn value(self) -> f64 {
        match self {
            Bound::Exact(v) | Bound::Above(v) => v,
        }
    }
}

/// The `q` quantile (0–1, interpolated between order statistics) of `runs`, each the motions
/// it took and whether it succeeded: a run that did not succeed counts as at least the motions
/// it drove and at least every run that did succeed, ranked above them all.
pub fn quantile(runs: &[(u64, bool)], q: f64) -> Option<Bound> {
    if runs.is_empty() {
        return None;
    }
    let most = runs.iter().filter(|r| r.1).map(|r| r.0).max().unwrap_or(0);
    let mut sorted: Vec<(u64, bool)> = runs
        .iter()
        .map(|&(motions, succeeded)| {
            (
                if succeeded {
                    motions
                } else {
                    motions.max(most)
                },
                succeeded,
            )
        })
        .collect();
    sorted.sort_by_key(|&(motions, succeeded)| (!succeeded, motions));
    let at = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (sorted[at.floor() as usize], sorted[at.ceil() as usize]);
    let value = lo.0 as f64 + (hi.0 as f64 - lo.0 as f64) * (at - at.floor());
    Some(if lo.1 && hi.1 {
        Bound::Exact(value)
    } else {
        Bound::Above(value)
    })
}

/// The runs of one configuration of the section, in seed order.
#[derive(Debug, Clone, PartialEq)]
pub struct Configuration<'a> {
    /// Its name: mode and fault kind.
    pub name: String,
    /// Its runs.
    pub runs: Vec<&'a (OnlineDef, Record)>,
}

impl Configuration<'_> {
    /// Each run's real motions to its success (with a fault: from the onset to the recovery),
    /// and whether it succeeded; a run that did not, with the real motions it drove (after
    /// the onset, with a fault).
    pub fn motions(&self) -> Vec<(u64, bool)> {
        self.runs
            .iter()
            .map(|(_, r)| {
                let after_onset = r.real_motions - r.fault_onset.map_or(0, |o| o.1);
                match (
                    &r.fault,
                    r.real_motions_to_first_success,
                    r.real_motions_to_recover,
                ) {
                    (None, Some(m), _) => (m, true),
                    (Some(_), _, Some(m)) => (m, true),
                    (None, None, _) => (r.real_motions, false),
                    (Some(_), _, None) => (after_onset, false),
                }
            })
            .collect()
    }

    /// With a fault, each run's real motions from the onset to the download that then
    /// completed 64 legs in a row (what a robot owner waits), and whether it succeeded; a run
    /// that did not, with the real motions it drove after the onset. Empty without a fault.
    pub fn motions_to_adapt(&self) -> Vec<(u64, bool)> {
        self.runs
            .iter()
            .filter(|(_, r)| r.fault.is_some())
            .map(|(_, r)| match r.real_motions_to_adapt {
                Some(m) if r.succeeded => (m, true),
                // a run that ended before the onset drove none after it
                _ => (
                    r.real_motions - r.fault_onset.map_or(r.real_motions, |o| o.1),
                    false,
                ),
            })
            .collect()
    }

    /// How many succeeded.
    pub fn succeeded(&self) -> usize {
        self.runs.iter().filter(|(_, r)| r.succeeded).count()
    }
}

/// The section's runs grouped by configuration, in the order of
/// [`Plan::online`](crate::experiments::plan::Plan::online).
pub fn configurations(runs: &[(OnlineDef, Record)]) -> Vec<Configuration<'_>> {
    let mut grouped: Vec<Configuration> = Vec::new();
    for run in runs {
        let name = run.0.configuration();
        match grouped.last_mut() {
            Some(last) if last.name == name => last.runs.push(run),
            _ => grouped.push(Configuration {
                name,
                runs: vec![run],
            }),
        }
    }
    grouped
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_fault_of_the_section_parses() {
        for f in FAULTS.iter().chain(&QUICK_FAULTS) {
            assert!(Fault::parse(f).is_ok(), "{f}");
        }
    }

    #[test]
    fn a_run_that_did_not_succeed_ranks_above_those_that_did() {
        let runs = [(300, true), (100, true), (50, false), (200, true)];
        // sorted: 100, 200, 300, then the one that drove 50 and did not succeed
        assert_eq!(quantile(&runs, 0.0), Some(Bound::Exact(100.0)));
        assert_eq!(quantile(&runs, 0.5), Some(Bound::Exact(250.0)));
        assert_eq!(quantile(&runs, 1.0), Some(Bound::Above(300.0)));
        let most_failed = [(10, false), (20, false), (5, true)];
        assert_eq!(quantile(&most_failed, 0.5), Some(Bound::Above(10.0)));
        assert_eq!(quantile(&[], 0.5), None);
    }
}
