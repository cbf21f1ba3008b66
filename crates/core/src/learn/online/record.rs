//! What an on-line run did: its trials on the real robot, the controllers it downloaded, what
//! it learned ([`OnlineRun`]), and the same as plain data for a file ([`Record`]).

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::ehw::pla::Pla;
#[cfg(doc)]
use crate::learn::online::diagnosis::MotorCheck;
use crate::learn::online::map::{Agreement, LearnedMap};
use crate::learn::online::params::Mode;
use crate::sim::fault::Fault;
use crate::sim::robot::Pose;
use crate::sim::world::RESTARTS;

/// A trial on the real robot: one leg (model-based), or an individual's 64 legs, each from its
/// new position (model-free).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Trial {
    /// Legs driven.
    pub legs: u32,
    /// Legs that reached the target.
    pub reached: u32,
    /// Legs that ended on a hit.
    pub hits: u32,
    /// Real motions.
    pub motions: u64,
    /// Whether the fault was on at its end.
    pub faulty: bool,
}

/// A controller downloaded to the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Download {
    /// Real legs driven before it.
    pub after_legs: u64,
    /// Real motions before it.
    pub after_motions: u64,
    /// The controller.
    pub pla: Pla,
    /// Its legs in the model it was chosen in (of 64; model-free: in reality).
    pub model_legs: u32,
}

/// A real motion of a model-based run: where the robot was and where it believed it was.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RealStep {
    /// The leg.
    pub leg: u64,
    /// Its true pose after the motion.
    pub pose: Pose,
    /// The pose its odometry gave.
    pub believed: Pose,
    /// Whether it hit.
    pub hit: bool,
}

/// What an on-line run did.
#[derive(Debug, Clone, PartialEq)]
pub struct OnlineRun {
    /// How it learned.
    pub mode: Mode,
    /// The fault, if any.
    pub fault: Option<Fault>,
    /// Motions executed in the real world (the paper's "interactions").
    pub real_motions: u64,
    /// Real legs that ended on a hit.
    pub real_hits: u64,
    /// Controllers scored in the model (model-based).
    pub model_evaluations: u64,
    /// Robot steps in the model (model-based; a leg taken from the model's memo counts its
    /// steps).
    pub model_robot_steps: u64,
    /// Every trial, in order.
    pub trials: Vec<Trial>,
    /// Real legs up to the end of the first 64 in a row.
    pub legs_to_first_success: Option<u64>,
    /// Real motions up to the end of the first 64 legs in a row.
    pub real_motions_to_first_success: Option<u64>,
    /// The real leg and motion the fault started at.
    pub fault_onset: Option<(u64, u64)>,
    /// Real motions from the fault's onset to the end of 64 legs in a row, all after it.
    pub real_motions_to_recover: Option<u64>,
    /// Real motions from the fault's onset to the start of those 64 legs: the time it took to
    /// adapt, the demonstration not counted.
    pub real_motions_to_adapt: Option<u64>,
    /// The sensors the robot found failed (bit i = input xi), and the real motion it found the
    /// first; the circuit on the robot is rewired then (a download).
    pub diagnosed: Option<(u8, u64)>,
    /// Model-based: the real motion at which the robot found a motor weak ([`MotorCheck`]),
    /// and the wheels' gains (left, right) it measured at the end, with which its model's
    /// robot drove in the last update.
    pub weak_motor: Option<(u64, [f64; 2])>,
    /// The controllers downloaded, in order; the first is the one it started with.
    pub downloads: Vec<Download>,
    /// Model-based: the learned map at the end.
    pub map: Option<LearnedMap>,
    /// Model-based: how well the map agrees with the true world where the robot has been.
    pub agreement: Option<Agreement>,
    /// Model-based: every real motion.
    pub trajectory: Vec<RealStep>,
}

impl OnlineRun {
    /// The controller the robot ended with.
    pub fn controller(&self) -> &Pla {
        &self.downloads[self.downloads.len() - 1].pla
    }

    /// With a sensor fault: whether the final controller moves the same whatever the failed
    /// sensors read (its motion table unchanged when those inputs flip).
    pub fn ignores_failed(&self) -> Option<bool> {
        let mask = self.fault.map_or(0, |f| f.sensors());
        (mask != 0).then(|| {
            let table = self.controller().motion_table();
            (0..=255u8).all(|x| table[usize::from(x)] == table[usize::from(x & !mask)])
        })
    }

    /// With a fault: the real legs failed from its onset on.
    pub fn legs_lost_after_onset(&self) -> Option<u64> {
        self.fault_onset.map(|_| {
            let faulty = self.trials.iter().filter(|t| t.faulty);
            faulty.map(|t| u64::from(t.legs - t.reached)).sum()
        })
    }

    /// Model-based: how far the robot's odometry drifted from its true pose by the end of each
    /// real leg (each leg starts from the new position it is told).
    pub fn odometry_drift(&self) -> Option<Drift> {
        let mut ends: Vec<f64> = self
            .trajectory
            .iter()
            .enumerate()
            .filter(|&(i, s)| {
                self.trajectory
                    .get(i + 1)
                    .is_none_or(|next| next.leg != s.leg)
            })
            .map(|(_, s)| s.pose.position().dist(s.believed.position()))
            .collect();
        ends.sort_by(f64::total_cmp);
        let max = *ends.last()?;
        let n = ends.len();
        let median = if n % 2 == 1 {
            ends[n / 2]
        } else {
            0.5 * (ends[n / 2 - 1] + ends[n / 2])
        };
        Some(Drift { median, max })
    }

    /// Whether it completed 64 legs in a row (after the fault, with one).
    pub fn succeeded(&self) -> bool {
        match self.fault {
            None => self.legs_to_first_success.is_some(),
            Some(_) => self.real_motions_to_recover.is_some(),
        }
    }
}

/// An on-line run as plain data, for a file: its numbers and trials, when it downloaded, and
/// (model-based) what it learned; what its figures and a reproduction's on-line section read.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// How it learned.
    pub mode: Mode,
    /// The fault's spec, if any.
    pub fault: Option<String>,
    /// Whether it completed 64 legs in a row (after the fault, with one).
    pub succeeded: bool,
    /// Motions executed in the real world.
    pub real_motions: u64,
    /// Real legs that ended on a hit.
    pub real_hits: u64,
    /// Controllers scored in the model.
    pub model_evaluations: u64,
    /// Robot steps simulated in the model.
    pub model_robot_steps: u64,
    /// Real legs up to the end of the first 64 in a row.
    pub legs_to_first_success: Option<u64>,
    /// Real motions up to the end of the first 64 in a row.
    pub real_motions_to_first_success: Option<u64>,
    /// The real leg and motion the fault started at.
    pub fault_onset: Option<(u64, u64)>,
    /// Real motions from the fault's onset to the end of 64 legs in a row after it.
    pub real_motions_to_recover: Option<u64>,
    /// Real motions from the fault's onset to the start of those 64 legs.
    #[serde(default)]
    pub real_motions_to_adapt: Option<u64>,
    /// Real legs failed from the fault's onset on (none without a fault).
    #[serde(default)]
    pub legs_lost_after_onset: Option<u64>,
    /// Model-based: the distance between the believed and the true pose at the end of each
    /// real leg, m: its median and its largest.
    #[serde(default)]
    pub odometry_drift_m: Option<Drift>,
    /// The sensors found failed (bit i = input xi), and the real motion the first was.
    pub diagnosed: Option<(u8, u64)>,
    /// The real motion at which a motor was found weak, and the wheels' gains measured at the
    /// end.
    #[serde(default)]
    pub weak_motor: Option<(u64, [f64; 2])>,
    /// The final controller's architecture bits.
    pub controller: String,
    /// With a sensor fault: whether the final controller moves the same whatever the failed
    /// sensors read (its motion table unchanged when those inputs flip).
    pub ignores_failed: Option<bool>,
    /// Every trial, in order.
    pub trials: Vec<Trial>,
    /// The real legs driven before each download after the first.
    pub downloads: Vec<u64>,
    /// Model-based: the learned map and the last legs' paths.
    pub map: Option<MapRecord>,
}

/// How far the odometry drifted by the end of the real legs, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drift {
    /// The median over the legs.
    pub median: f64,
    /// The largest.
    pub max: f64,
}

/// What a model-based run learned, as its figure draws it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapRecord {
    /// Side of a cell, m.
    pub cell: f64,
    /// The occupied cells' centres.
    pub occupied: Vec<[f64; 2]>,
    /// Where the robot believes the target is.
    pub target: [f64; 2],
    /// How well the map agrees with the true world where the robot has been.
    pub agreement: Agreement,
    /// The real motions of the last legs: leg, true position, believed position.
    pub path: Vec<(u64, [f64; 2], [f64; 2])>,
}

impl OnlineRun {
    /// The run as a [`Record`], with the paths of its last `last_legs` legs.
    pub fn record(&self, last_legs: u64) -> Record {
        let last = self.trajectory.last().map_or(0, |s| s.leg);
        let first = last.saturating_sub(last_legs.saturating_sub(1));
        let learned = self.map.as_ref().zip(self.agreement);
        let map = learned.map(|(map, agreement)| MapRecord {
            cell: map.cell(),
            occupied: map.occupied_cells().iter().map(|p| [p.x, p.y]).collect(),
            target: [map.target().x, map.target().y],
            agreement,
            path: self
                .trajectory
                .iter()
                .filter(|s| s.leg >= first)
                .map(|s| (s.leg, [s.pose.x, s.pose.y], [s.believed.x, s.believed.y]))
                .collect(),
        });
        Record {
            mode: self.mode,
            fault: self.fault.map(|f| f.spec()),
            succeeded: self.succeeded(),
            real_motions: self.real_motions,
            real_hits: self.real_hits,
            model_evaluations: self.model_evaluations,
            model_robot_steps: self.model_robot_steps,
            legs_to_first_success: self.legs_to_first_success,
            real_motions_to_first_success: self.real_motions_to_first_success,
            fault_onset: self.fault_onset,
            real_motions_to_recover: self.real_motions_to_recover,
            real_motions_to_adapt: self.real_motions_to_adapt,
            legs_lost_after_onset: self.legs_lost_after_onset(),
            odometry_drift_m: self.odometry_drift(),
            diagnosed: self.diagnosed,
            weak_motor: self.weak_motor,
            controller: self.controller().to_bit_string(),
            ignores_failed: self.ignores_failed(),
            trials: self.trials.clone(),
            downloads: self
                .downloads
                .iter()
                .skip(1)
                .map(|d| d.after_legs)
                .collect(),
            map,
        }
    }
}

impl Record {
    /// Real legs driven.
    pub fn real_legs(&self) -> u64 {
        self.trials.iter().map(|t| u64::from(t.legs)).sum()
    }
}

/// Counts legs reached in a row, and the real motions before each of the last 64 of them.
#[derive(Debug, Default)]
pub(super) struct Streak {
    /// The motions before each leg of the run, the last 64 at most.
    starts: VecDeque<u64>,
}

impl Streak {
    /// A leg, which started after `before` motions, `reached` or not: when the run is 64 legs
    /// long or longer, the motions before the first of its last 64 (so that a run which
    /// began before a fault recovers once 64 of its legs are after it).
    fn leg(&mut self, before: u64, reached: bool) -> Option<u64> {
        if !reached {
            self.starts.clear();
            return None;
        }
        if self.starts.len() == RESTARTS {
            self.starts.pop_front();
        }
        self.starts.push_back(before);
        (self.starts.len() == RESTARTS).then(|| self.starts[0])
    }
}

impl OnlineRun {
    pub(super) fn empty(mode: Mode, fault: Option<Fault>) -> Self {
        Self {
            mode,
            fault,
            real_motions: 0,
            real_hits: 0,
            model_evaluations: 0,
            model_robot_steps: 0,
            trials: Vec::new(),
            legs_to_first_success: None,
            real_motions_to_first_success: None,
            fault_onset: None,
            real_motions_to_recover: None,
            real_motions_to_adapt: None,
            diagnosed: None,
            weak_motor: None,
            downloads: Vec::new(),
            map: None,
            agreement: None,
            trajectory: Vec::new(),
        }
    }

    /// Leg `leg`, started after `before` motions, `reached` or not, counted in `streak`;
    /// whether the run is over.
    pub(super) fn record_streak(
        &mut self,
        streak: &mut Streak,
        leg: u64,
        before: u64,
        reached: bool,
    ) -> bool {
        match streak.leg(before, reached) {
            Some(first_motions) => {
                let after_fault = self
                    .fault_onset
                    .is_some_and(|(_, onset)| first_motions >= onset);
                self.succeed(leg + 1, after_fault, first_motions)
            }
            None => false,
        }
    }

    /// 64 legs in a row, which began after `began` real motions, end after `legs` real legs,
    /// and all of them after the fault's onset or not: records the first success, and the
    /// recovery with the time to adapt; whether the run is over (with no fault, at the first
    /// success; with one, at the recovery).
    pub(super) fn succeed(&mut self, legs: u64, after_fault: bool, began: u64) -> bool {
        if self.legs_to_first_success.is_none() {
            self.legs_to_first_success = Some(legs);
            self.real_motions_to_first_success = Some(self.real_motions);
        }
        match (self.fault, self.fault_onset) {
            (None, _) => true,
            (Some(_), Some((_, onset))) if after_fault => {
                self.real_motions_to_recover = Some(self.real_motions - onset);
                self.real_motions_to_adapt = Some(began - onset);
                true
            }
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The window is the last 64 legs of the run: a run that began before a fault's onset
    /// (legs of 10 motions, the onset at motion 95) recovers with the 64 legs from leg 10 on,
    /// the first to start after the onset; a failed leg starts the count again.
    #[test]
    fn a_run_across_the_onset_recovers_with_its_last_64_legs() {
        let mut streak = Streak::default();
        let mut run = OnlineRun::empty(Mode::ModelBased, Fault::parse("blind:F@step=95").ok());
        run.fault_onset = Some((9, 95));
        let mut over = None;
        for leg in 0..200u64 {
            let before = 10 * leg;
            run.real_motions = before + 10;
            if run.record_streak(&mut streak, leg, before, true) {
                over = Some(leg);
                break;
            }
        }
        assert_eq!(run.legs_to_first_success, Some(64));
        assert_eq!(over, Some(10 + 63));
        assert_eq!(run.real_motions_to_adapt, Some(100 - 95));
        assert_eq!(run.real_motions_to_recover, Some(740 - 95));
        assert_eq!(streak.leg(0, false), None);
        assert!(streak.starts.is_empty());
    }
}
