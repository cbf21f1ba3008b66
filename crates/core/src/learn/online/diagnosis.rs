//! The robot's watch over itself (paper §7.2's outlook): its sensors against its learned map,
//! its motors against its wheel encoders.
//!
//! The robot notices a failed sensor by its model going wrong ([`SensorCheck`]): where the
//! rest of the map holds something well inside a sensor's range and it never reads 1, it is
//! blind; where the rest holds everything free and it never reads 0, it is stuck. Its readings
//! are then left out of the map.
//!
//! The motors: the robot notices a weak wheel by its encoders counting less travel than it
//! commanded, against the other wheel ([`MotorCheck`]); its model's robot then drives with
//! the wheels' gains it measured.

use std::collections::VecDeque;

use crate::learn::online::map::LearnedMap;
use crate::sim::geom::Vec2;
use crate::sim::params::ModelParams;
use crate::sim::robot::Pose;

/// How many checks in a row a sensor must fail, and read nothing else meanwhile, before
/// [`SensorCheck`] finds it failed.
const WINDOW: u32 = 64;

/// A proximity sensor's readings checked against what the rest of the map predicts: how many
/// predictions of 1 were counted since it last read 1 anywhere, and of 0 since it last read 0.
/// A blind sensor never reads 1, a stuck one never 0; a working sensor that merely disagrees
/// with the map reads the other bit somewhere, now and then, and starts its count again.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct History {
    /// Predictions of 1 counted since the sensor last read 1.
    ones_unseen: u32,
    /// Predictions of 0 counted since the sensor last read 0.
    zeros_unseen: u32,
    /// Where the latest check was counted: a check is counted only a cell's width from the
    /// last, so that a robot turning on the spot does not count one view many times.
    last: Option<Vec2>,
}

impl History {
    /// A reading, checked or not: either bit read ends the count of its own kind.
    fn read(&mut self, read: bool) {
        if read {
            self.ones_unseen = 0;
        } else {
            self.zeros_unseen = 0;
        }
    }

    /// A counted check that the map predicted `predicted` and the sensor read the other bit.
    fn disagreed(&mut self, predicted: bool) {
        let count = if predicted {
            &mut self.ones_unseen
        } else {
            &mut self.zeros_unseen
        };
        *count = (*count + 1).min(WINDOW);
    }

    /// Blind: [`WINDOW`] predictions of 1 counted, and not one 1 read since the first.
    fn blind(&self) -> bool {
        self.ones_unseen == WINDOW
    }

    /// Stuck at 1: [`WINDOW`] predictions of 0 counted, and not one 0 read since the first.
    fn stuck(&self) -> bool {
        self.zeros_unseen == WINDOW
    }
}

/// The robot's watch over its own proximity sensors: each reading against the map's
/// prediction ([`LearnedMap::predicted`]), and the sensors found failed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SensorCheck {
    histories: [History; 6],
}

impl SensorCheck {
    /// Checks the proximity bits of `inputs`, read at the believed `pose`, against `map`;
    /// returns the sensors newly found failed (bit i = input xi), which `map` no longer
    /// trusts.
    pub fn check(
        &mut self,
        map: &mut LearnedMap,
        pose: &Pose,
        inputs: u8,
        model: &ModelParams,
    ) -> u8 {
        let mut failed = 0;
        for bit in 0..6 {
            if map.trusted() & (1 << bit) == 0 {
                continue;
            }
            let read = inputs & (1 << bit) != 0;
            let h = &mut self.histories[bit];
            h.read(read);
            let Some(predicted) = map.predicted(pose, bit, model) else {
                continue;
            };
            if read == predicted || h.last.is_some_and(|p| p.dist(pose.position()) < map.cell()) {
                continue;
            }
            h.last = Some(pose.position());
            h.disagreed(predicted);
            if h.blind() || h.stuck() {
                failed |= 1 << bit;
            }
        }
        map.distrust(failed);
        failed
    }
}

/// Steady motions of each wheel that [`MotorCheck`] averages over.
const MOTOR_WINDOW: usize = 512;

/// How far apart the wheels' measured gains must be, as a share of the stronger's, for
/// [`MotorCheck`] to find a motor weak: far beyond the few per cent the wheels differ by
/// from leg to leg.
const MOTOR_TOLERANCE: f64 = 0.15;

/// The robot's watch over its motors: each wheel's travel as its encoder counted it against
/// the travel it was commanded, in the motions where it was commanded as in the leg's motion
/// before, so that it was already at speed and its lag does not count. A motor is found weak
/// when the wheels' mean gains over their last 512 such motions differ by more than 15% of
/// the stronger's; from then on the model's robot drives with the measured gains
/// ([`MotorCheck::gains`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MotorCheck {
    /// Each wheel's latest measured gains (counted ÷ commanded), oldest first.
    measured: [VecDeque<f64>; 2],
    /// Each wheel's travel commanded in the leg's motion before, if there was one.
    before: Option<[f64; 2]>,
    /// Whether a motor has been found weak.
    found: bool,
}

impl MotorCheck {
    /// The robot is placed for a new leg: its wheels start at rest.
    pub fn placed(&mut self) {
        self.before = None;
    }

    /// One motion: the travel each wheel (left, right) was `commanded` and the travel its
    /// encoder `counted`, m; true when a motor is found weak by it.
    pub fn record(&mut self, commanded: [f64; 2], counted: [f64; 2]) -> bool {
        for w in 0..2 {
            let steady = commanded[w] != 0.0 && self.before.is_some_and(|b| b[w] == commanded[w]);
            if steady {
                let measured = &mut self.measured[w];
                if measured.len() == MOTOR_WINDOW {
                    measured.pop_front();
                }
                measured.push_back(counted[w] / commanded[w]);
            }
        }
        self.before = Some(commanded);
        if self.found {
            return false;
        }
        self.found = self
            .means()
            .is_some_and(|[l, r]| (l - r).abs() > MOTOR_TOLERANCE * l.max(r));
        self.found
    }

    /// Each wheel's mean measured gain over a whole window, once both have one.
    fn means(&self) -> Option<[f64; 2]> {
        let full = self.measured.iter().all(|m| m.len() == MOTOR_WINDOW);
        full.then(|| {
            self.measured
                .each_ref()
                .map(|m| m.iter().sum::<f64>() / MOTOR_WINDOW as f64)
        })
    }

    /// The wheels' gains the model's robot drives with: 1 and 1 until a motor is found weak,
    /// then the measured means as shares of the stronger's, in [0, 1] (a wheel that does not
    /// turn at all is 0).
    pub fn gains(&self) -> [f64; 2] {
        match self.means() {
            Some([l, r]) if self.found && l.max(r) > 0.0 => {
                [l, r].map(|g| (g / l.max(r)).clamp(0.0, 1.0))
            }
            _ => [1.0; 2],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sensor is found blind only after [`WINDOW`] predictions of 1 with not one 1 read
    /// since the first of them, anywhere: one 1 read, checked or not, starts the count again.
    #[test]
    fn a_sensor_is_failed_only_when_it_never_reads_the_other_bit() {
        let mut h = History::default();
        for _ in 0..WINDOW - 1 {
            h.read(false);
            h.disagreed(true);
        }
        assert!(!h.blind());
        h.read(true);
        for _ in 0..WINDOW - 1 {
            h.read(false);
            h.disagreed(true);
            assert!(!h.blind() && !h.stuck());
        }
        h.disagreed(true);
        assert!(h.blind());
        // the zeros it read kept the other count at 0: it is not stuck
        assert!(!h.stuck());
    }

    /// The left wheel commanded 5 cm every motion at `gain`; the right commanded 5, 5, 0 in
    /// turn, losing a quarter of its travel to its lag when it starts and running on a quarter
    /// when it stops. Returns the motions at which the check found a motor weak.
    fn drive(check: &mut MotorCheck, gain: f64, motions: usize) -> Vec<usize> {
        let d = 0.05;
        check.placed();
        (0..motions)
            .filter(|k| {
                let (right, counted) = match k % 3 {
                    0 => (d, 0.75 * d),
                    1 => (d, d),
                    _ => (0.0, 0.25 * d),
                };
                check.record([d, right], [gain * d, counted])
            })
            .collect()
    }

    /// A motor is found weak once both wheels have a window of steady motions (commanded as
    /// the leg's motion before), and only when their gains differ by more than the tolerance;
    /// the lag of a wheel whose command changes is not counted.
    #[test]
    fn a_weak_motor_is_found_from_the_steady_motions_only() {
        let mut healthy = MotorCheck::default();
        assert!(drive(&mut healthy, 0.9, 4 * MOTOR_WINDOW).is_empty());
        assert_eq!(healthy.gains(), [1.0; 2]);
        let mut weak = MotorCheck::default();
        // the right wheel is steady once in three motions, from motion 1 on
        assert_eq!(
            drive(&mut weak, 0.7, 4 * MOTOR_WINDOW),
            [1 + 3 * (MOTOR_WINDOW - 1)]
        );
        let [left, right] = weak.gains();
        assert!((left - 0.7).abs() < 1e-12 && right == 1.0, "{left} {right}");
        // a new leg: its first motion is not steady
        weak.placed();
        weak.record([0.05, 0.05], [0.0, 0.0]);
        assert!((weak.gains()[0] - 0.7).abs() < 1e-12);
        // a wheel that does not turn at all
        let mut dead = MotorCheck::default();
        assert_eq!(drive(&mut dead, 0.0, 4 * MOTOR_WINDOW).len(), 1);
        assert_eq!(dead.gains(), [0.0, 1.0]);
    }
}
