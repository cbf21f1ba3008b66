//! The legs of an episode as the trajectory figure draws them: a set of legs by number, each
//! leg's poses, and where a hit touched.

use std::fmt;

use gatebot_core::sim::geom::Vec2;
use gatebot_core::sim::robot::{Motion, Pose};
use gatebot_core::sim::task::{Task, Trajectory};
use gatebot_core::sim::world::RESTARTS;

/// A set of legs, numbered 1..=64 as the figure labels them (leg n is the n-th leg driven).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct LegSet(u64);

impl LegSet {
    /// Every leg.
    pub const ALL: LegSet = LegSet(u64::MAX);
    /// No leg.
    pub const NONE: LegSet = LegSet(0);

    /// The set with leg `n` added; `None` unless `n` is in 1..=64.
    pub fn with(self, n: u32) -> Option<Self> {
        (1..=RESTARTS as u32)
            .contains(&n)
            .then(|| LegSet(self.0 | 1 << (n - 1)))
    }

    /// Whether leg `n` (1..=64) is in the set.
    pub fn contains(self, n: u32) -> bool {
        (1..=RESTARTS as u32).contains(&n) && self.0 >> (n - 1) & 1 == 1
    }

    /// Whether every leg is in the set.
    pub fn is_all(self) -> bool {
        self == Self::ALL
    }

    /// The legs of the set that an episode of `driven` legs has: those in 1..=`driven`.
    pub fn up_to(self, driven: u32) -> Self {
        match driven {
            0 => Self::NONE,
            n if n >= RESTARTS as u32 => self,
            n => LegSet(self.0 & ((1u64 << n) - 1)),
        }
    }
}

impl Default for LegSet {
    fn default() -> Self {
        Self::ALL
    }
}

/// The legs as ranges, `1–8, 55`.
impl fmt::Display for LegSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut n = 1;
        let mut first = true;
        while n <= RESTARTS as u32 {
            if !self.contains(n) {
                n += 1;
                continue;
            }
            let mut end = n;
            while end < RESTARTS as u32 && self.contains(end + 1) {
                end += 1;
            }
            if !first {
                f.write_str(", ")?;
            }
            first = false;
            match end - n {
                0 => write!(f, "{n}")?,
                1 => write!(f, "{n}, {end}")?,
                _ => write!(f, "{n}–{end}")?,
            }
            n = end + 1;
        }
        if first {
            f.write_str("none")?;
        }
        Ok(())
    }
}

/// One leg of the episode: its number and the poses it passed through, starting pose first.
#[derive(Debug, Clone, PartialEq)]
pub struct Leg {
    /// 0 from the start, k after the k-th reach (the episode's own numbering; the figure
    /// labels this leg [`Leg::label`]).
    pub number: u32,
    /// The poses, the first one where the leg started.
    pub poses: Vec<Pose>,
}

impl Leg {
    /// The leg's number in the figure: 1 for the leg from the start, k + 1 for the leg from
    /// new position k.
    pub fn label(&self) -> u32 {
        self.number + 1
    }
}

/// The legs of a recorded episode, in order. Hit steps (which leave the robot in place) add
/// no pose.
pub fn legs(trajectory: &Trajectory) -> Vec<Leg> {
    let mut legs: Vec<Leg> = Vec::new();
    for step in &trajectory.steps {
        if legs.last().is_none_or(|l| l.number != step.leg) {
            legs.push(Leg {
                number: step.leg,
                poses: vec![step.from],
            });
        }
        if !step.hit {
            legs.last_mut().expect("a leg").poses.push(step.to);
        }
    }
    if legs.is_empty() {
        legs.push(Leg {
            number: 0,
            poses: vec![trajectory.start],
        });
    }
    legs
}

/// Where a hit happened: the pose at which the robot's disc first touches an edge while
/// performing `motion` from `from` (a fraction of a step along the exact arc), and the
/// contact point on that edge.
pub fn contact(task: &Task, from: &Pose, motion: Motion) -> (Pose, Vec2) {
    let model = task.model();
    let radius = model.robot_radius();
    let edges = task.scene().edges();
    let nearest = |p: Vec2| {
        edges
            .iter()
            .map(|e| (e.dist_to_point(p), e.closest_point(p)))
            .fold((f64::INFINITY, p), |a, b| if b.0 < a.0 { b } else { a })
    };
    let touches = |t: f64| nearest(task.scene().pose_after(from, motion, t).position()).0 <= radius;
    // the first of 64 samples that touches, then bisection to a micrometre
    let mut hi = 1.0;
    if let Some(k) = (1..=64).find(|&k| touches(k as f64 / 64.0)) {
        let mut lo = (k - 1) as f64 / 64.0;
        hi = k as f64 / 64.0;
        for _ in 0..40 {
            let mid = (lo + hi) / 2.0;
            if touches(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
    }
    let pose = task.scene().pose_after(from, motion, hi);
    (pose, nearest(pose.position()).1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leg_sets_hold_legs_1_to_64_and_name_them_as_ranges() {
        let set = [1, 2, 3, 4, 5, 6, 7, 8, 55]
            .into_iter()
            .fold(LegSet::NONE, |s, n| s.with(n).unwrap());
        assert!(set.contains(1) && set.contains(8) && set.contains(55));
        assert!(!set.contains(9) && !set.contains(0) && !set.contains(65));
        assert_eq!(set.to_string(), "1–8, 55");
        assert_eq!(LegSet::NONE.with(0), None);
        assert_eq!(LegSet::NONE.with(65), None);
        assert_eq!(LegSet::ALL.to_string(), "1–64");
        assert!(LegSet::ALL.is_all() && !set.is_all());
        assert_eq!(set.up_to(1).to_string(), "1");
        assert_eq!(set.up_to(6).to_string(), "1–6");
        assert_eq!(set.up_to(64), set);
        assert_eq!(set.up_to(0), LegSet::NONE);
        let late = LegSet::NONE.with(10).unwrap();
        assert_eq!(late.up_to(1).to_string(), "none");
    }
}
